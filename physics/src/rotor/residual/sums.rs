//! The modal sums of the deformation at the span points, kept apart from the
//! loads so that a linearization can move one coordinate by a step without
//! summing the series again: the differenced columns of q_l and q̇_l change
//! each sum by the step times mode l's shape (and the foreshortening gradient
//! by the step times a column of G), O(N) per point instead of O(N²).

use super::super::jet::{Jet, JetOf};
#[cfg(target_arch = "x86_64")]
use super::super::lanes::F4;
use super::super::lanes::{F2, Lane, Wide, each6, have_f4};
use super::super::model::RotorModel;

/// At each span point: v, w, v', w', φ and the foreshortening
/// u = −½ qᵀG q as jets in ψ, with g = G q and ġ = G q̇.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct ModalSums {
    n: usize,
    /// Per point [v, w, v', w', φ, u].
    pub(super) jets: Vec<[Jet; 6]>,
    /// Per point g_k = Σ_l G_kl q_l (points × N).
    pub(super) g: Vec<f64>,
    /// Per point ġ_k = Σ_l G_kl q̇_l (points × N).
    gd: Vec<f64>,
    /// Per point sin and cos of the values of v', w' and φ, which a step in
    /// q̇ or in the conditions leaves as they are.
    pub(super) trig: Vec<[f64; 6]>,
}

impl ModalSums {
    pub(super) fn n_modes(&self) -> usize {
        self.n
    }

    pub(super) fn new(model: &RotorModel, q: &[f64], qd: &[f64], qdd: &[f64]) -> Self {
        let n = model.n_modes();
        let points = model.points();
        let mut sums = Self {
            n,
            jets: Vec::with_capacity(points.len()),
            g: vec![0.0; points.len() * n],
            gd: vec![0.0; points.len() * n],
            trig: Vec::new(),
        };
        for i in 0..points.len() {
            let (g, gd) = (
                &mut sums.g[i * n..(i + 1) * n],
                &mut sums.gd[i * n..(i + 1) * n],
            );
            sums.jets.push(point_sums(model, i, q, qd, qdd, g, gd));
        }
        sums.trig = sums.jets.iter().map(trig).collect();
        sums
    }

    /// [`new`](Self::new) at each of `states` (`states[l]` = (q, q̇, q̈)), each
    /// bit for bit [`new`](Self::new)'s, four at a time in [`F4`] lanes where
    /// the processor has AVX, two at a time in [`F2`] otherwise.
    pub(super) fn new_many(model: &RotorModel, states: &[[&[f64]; 3]]) -> Vec<Self> {
        let f4 = have_f4();
        let mut out = Vec::with_capacity(states.len());
        let mut i = 0;
        while i < states.len() {
            let rest = states.len() - i;
            let w = if f4 && rest >= 4 { 4 } else { rest.min(2) };
            let group = &states[i..i + w];
            match w {
                #[cfg(target_arch = "x86_64")]
                // SAFETY: `have_f4()` said this processor has AVX.
                4 => unsafe { new_f4(model, group, &mut out) },
                2 => new_wide::<F2>(model, group, &mut out),
                _ => {
                    let [q, qd, qdd] = group[0];
                    out.push(Self::new(model, q, qd, qdd));
                }
            }
            i += w;
        }
        out
    }

    /// u from g and ġ (G symmetric): [`foreshortening_jet`] at each point.
    fn foreshortening(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = self.n;
        for (i, j) in self.jets.iter_mut().enumerate() {
            let (g, gd) = (&self.g[i * n..(i + 1) * n], &self.gd[i * n..(i + 1) * n]);
            j[5] = foreshortening_jet(q, qd, qdd, g, gd);
        }
    }

    /// The sums after q_l (`rate` false) or q̇_l (`rate` true) moved by `h`,
    /// written into `out` (whose buffers are reused: a linearization moves each
    /// of 2N coordinates twice); `q`, `qd`, `qdd` are the moved coordinates.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn moved_into(
        &self,
        out: &mut Self,
        model: &RotorModel,
        l: usize,
        h: f64,
        rate: bool,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) {
        let n = self.n;
        out.n = n;
        out.jets.clone_from(&self.jets);
        out.g.clone_from(&self.g);
        out.gd.clone_from(&self.gd);
        out.trig.clone_from(&self.trig);
        let s = out;
        for (i, p) in model.points().iter().enumerate() {
            let sh = &p.shapes[l];
            let j = &mut s.jets[i];
            let step = |x: &mut Jet, c: f64| {
                if rate {
                    x.d += h * c;
                } else {
                    x.v += h * c;
                }
            };
            step(&mut j[0], sh.v);
            step(&mut j[1], sh.w);
            step(&mut j[2], sh.dv);
            step(&mut j[3], sh.dw);
            step(&mut j[4], sh.phi);
            let target = if rate { &mut s.gd } else { &mut s.g };
            for k in 0..n {
                target[i * n + k] += h * p.foreshortening[k * n + l];
            }
        }
        s.foreshortening(q, qd, qdd);
        if !rate {
            for (t, j) in s.trig.iter_mut().zip(&s.jets) {
                *t = trig(j);
            }
        }
    }
}

/// [`new_wide`] in four lanes, compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
unsafe fn new_f4(model: &RotorModel, states: &[[&[f64]; 3]], out: &mut Vec<ModalSums>) {
    new_wide::<F4>(model, states, out);
}

/// The sums of `S::N` states in the lanes of `S`, appended to `out`.
#[inline(always)]
fn new_wide<S: Wide>(model: &RotorModel, states: &[[&[f64]; 3]], out: &mut Vec<ModalSums>) {
    let n = model.n_modes();
    let points = model.points();
    let lanes = |k: usize| -> Vec<S> { (0..n).map(|l| S::gather(|i| states[i][k][l])).collect() };
    let (q, qd, qdd) = (lanes(0), lanes(1), lanes(2));
    let first = out.len();
    for _ in 0..S::N {
        out.push(ModalSums {
            n,
            jets: Vec::with_capacity(points.len()),
            g: vec![0.0; points.len() * n],
            gd: vec![0.0; points.len() * n],
            trig: Vec::with_capacity(points.len()),
        });
    }
    let (mut g, mut gd) = (vec![S::splat(0.0); n], vec![S::splat(0.0); n]);
    let (mut gl, mut gdl) = (vec![[0.0; 4]; n], vec![[0.0; 4]; n]);
    for i in 0..points.len() {
        let jets = point_sums(model, i, &q, &qd, &qdd, &mut g, &mut gd);
        // Each value's lanes, then each lane's values.
        let mut vals = [[0.0; 4]; 18];
        for (k, j) in jets.iter().enumerate() {
            j.v.store(&mut vals[3 * k]);
            j.d.store(&mut vals[3 * k + 1]);
            j.dd.store(&mut vals[3 * k + 2]);
        }
        for k in 0..n {
            g[k].store(&mut gl[k]);
            gd[k].store(&mut gdl[k]);
        }
        for (lane, sums) in out[first..].iter_mut().enumerate() {
            let v = |k: usize| vals[k][lane];
            let j: [Jet; 6] = each6!(|k| Jet::new(v(3 * k), v(3 * k + 1), v(3 * k + 2)));
            sums.trig.push(trig(&j));
            sums.jets.push(j);
            for k in 0..n {
                sums.g[i * n + k] = gl[k][lane];
                sums.gd[i * n + k] = gdl[k][lane];
            }
        }
    }
}

/// At span point `i`: [v, w, v', w', φ, u] as jets, and g = G q, ġ = G q̇ into
/// `g`, `gd` (N each), over a lane type (the sums as `f64` iterator sums
/// form them: from −0.0, in order).
fn point_sums<S: Lane>(
    model: &RotorModel,
    i: usize,
    q: &[S],
    qd: &[S],
    qdd: &[S],
    g: &mut [S],
    gd: &mut [S],
) -> [JetOf<S>; 6] {
    let n = model.n_modes();
    let p = &model.points()[i];
    let zero = JetOf::constant(S::splat(0.0));
    let mut j = [zero; 6];
    for (k, s) in p.shapes.iter().enumerate() {
        let qk = JetOf::new(q[k], qd[k], qdd[k]);
        j[0] = j[0] + qk.scale(s.v);
        j[1] = j[1] + qk.scale(s.w);
        j[2] = j[2] + qk.scale(s.dv);
        j[3] = j[3] + qk.scale(s.dw);
        j[4] = j[4] + qk.scale(s.phi);
    }
    for k in 0..n {
        let row = &p.foreshortening[k * n..(k + 1) * n];
        let (mut a, mut b) = (S::splat(-0.0), S::splat(-0.0));
        for ((r, x), y) in row.iter().zip(q).zip(qd) {
            a = a + *x * *r;
            b = b + *y * *r;
        }
        (g[k], gd[k]) = (a, b);
    }
    j[5] = foreshortening_jet(q, qd, qdd, g, gd);
    j
}

/// u = −½ q·g, u̇ = −q̇·g, ü = −(q̈·g + q̇·ġ) as a jet (G symmetric).
#[inline(always)]
fn foreshortening_jet<S: Lane>(q: &[S], qd: &[S], qdd: &[S], g: &[S], gd: &[S]) -> JetOf<S> {
    let z = S::splat(0.0);
    let (mut v, mut d, mut dd) = (z, z, z);
    for k in 0..q.len() {
        v = v + q[k] * g[k];
        d = d + qd[k] * g[k];
        dd = dd + (qdd[k] * g[k] + qd[k] * gd[k]);
    }
    JetOf::new(v * -0.5, -d, -dd)
}

/// sin, cos of the values of v', w', φ.
fn trig(j: &[Jet; 6]) -> [f64; 6] {
    let (sa, ca) = j[2].v.sin_cos();
    let (sb, cb) = j[3].v.sin_cos();
    let (sp, cp) = j[4].v.sin_cos();
    [sa, ca, sb, cb, sp, cp]
}
