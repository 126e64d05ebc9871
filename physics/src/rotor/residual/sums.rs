//! The modal sums of the deformation at the span points, kept apart from the
//! loads so that a linearization can move one coordinate by a step without
//! summing the series again: the differenced columns of q_l and q̇_l change
//! each sum by the step times mode l's shape (and the foreshortening gradient
//! by the step times a column of G), O(N) per point instead of O(N²).

use super::super::jet::Jet;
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
        for (i, p) in points.iter().enumerate() {
            let mut j = [Jet::default(); 6];
            for (k, s) in p.shapes.iter().enumerate() {
                let qk = Jet::new(q[k], qd[k], qdd[k]);
                j[0] = j[0] + qk.scale(s.v);
                j[1] = j[1] + qk.scale(s.w);
                j[2] = j[2] + qk.scale(s.dv);
                j[3] = j[3] + qk.scale(s.dw);
                j[4] = j[4] + qk.scale(s.phi);
            }
            for k in 0..n {
                let row = &p.foreshortening[k * n..(k + 1) * n];
                sums.g[i * n + k] = row.iter().zip(q).map(|(a, b)| a * b).sum();
                sums.gd[i * n + k] = row.iter().zip(qd).map(|(a, b)| a * b).sum();
            }
            sums.jets.push(j);
        }
        sums.foreshortening(q, qd, qdd);
        sums.trig = sums.jets.iter().map(trig).collect();
        sums
    }

    /// u from g and ġ (G symmetric): u = −½ q·g, u̇ = −q̇·g, ü = −(q̈·g + q̇·ġ).
    fn foreshortening(&mut self, q: &[f64], qd: &[f64], qdd: &[f64]) {
        let n = self.n;
        for (i, j) in self.jets.iter_mut().enumerate() {
            let (g, gd) = (&self.g[i * n..(i + 1) * n], &self.gd[i * n..(i + 1) * n]);
            let (mut v, mut d, mut dd) = (0.0, 0.0, 0.0);
            for k in 0..n {
                v += q[k] * g[k];
                d += qd[k] * g[k];
                dd += qdd[k] * g[k] + qd[k] * gd[k];
            }
            j[5] = Jet::new(-0.5 * v, -d, -dd);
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

/// sin, cos of the values of v', w', φ.
fn trig(j: &[Jet; 6]) -> [f64; 6] {
    let (sa, ca) = j[2].v.sin_cos();
    let (sb, cb) = j[3].v.sin_cos();
    let (sp, cp) = j[4].v.sin_cos();
    [sa, ca, sb, cb, sp, cp]
}
