//! Two evaluations of the same arithmetic side by side: [`F2`] holds two f64
//! lanes and does each operation on both at once (SSE2 on x86-64, which every
//! x86-64 processor has; plain pairs elsewhere). Each lane is rounded exactly as
//! the scalar operation is (IEEE 754 add, subtract, multiply, divide and square
//! root are correctly rounded; no fused multiply-add is formed), so code written
//! once over [`Lane`] gives, in each lane of `F2`, the bits it gives in `f64`.
//! The loads of the implicit formulation use it to evaluate two differenced
//! columns, or two azimuths, in one pass (`residual.rs`).

use std::ops::{Add, Div, Mul, Neg, Sub};

/// `[e(0), e(1), e(2)]` for an expression `e` of the index, written out without
/// a closure: in the AVX build neither `std::array::from_fn` nor a closure
/// called three times is reliably inlined, and either leaves the lanes going
/// through memory.
macro_rules! each3 {
    (|$i:ident| $e:expr) => {
        [
            {
                let $i = 0;
                $e
            },
            {
                let $i = 1;
                $e
            },
            {
                let $i = 2;
                $e
            },
        ]
    };
}

/// `[e(0), .., e(5)]` (see [`each3`]).
macro_rules! each6 {
    (|$i:ident| $e:expr) => {
        [
            {
                let $i = 0;
                $e
            },
            {
                let $i = 1;
                $e
            },
            {
                let $i = 2;
                $e
            },
            {
                let $i = 3;
                $e
            },
            {
                let $i = 4;
                $e
            },
            {
                let $i = 5;
                $e
            },
        ]
    };
}
pub(crate) use {each3, each6};

/// A number type the loads are written over: `f64`, or two f64 lanes ([`F2`]).
/// Mixed operations with an `f64` scalar take the scalar on the right
/// (`x * k`): multiplication and addition commute exactly, so `k * x` and
/// `x * k` round the same.
pub trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Mul<f64, Output = Self>
    + Add<f64, Output = Self>
{
    /// The scalar in every lane.
    fn splat(x: f64) -> Self;
    fn sqrt(self) -> Self;
    /// (sin, cos) of each lane (libm's, lane by lane).
    fn sin_cos(self) -> (Self, Self);
    /// `a` in the lanes where `self > 0`, `b` in the others (NaN: `b`).
    fn if_positive(self, a: Self, b: Self) -> Self;
}

impl Lane for f64 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn if_positive(self, a: Self, b: Self) -> Self {
        if self > 0.0 { a } else { b }
    }
}

#[cfg(target_arch = "x86_64")]
mod imp {
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Two f64 lanes in one SSE2 register.
    #[derive(Clone, Copy, Debug)]
    pub struct F2(__m128d);

    // SAFETY (every `unsafe` block below): SSE2 is part of the x86-64 baseline,
    // so these intrinsics are available on every x86-64 target.
    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            unsafe { F2(_mm_set_pd(b, a)) }
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            let mut out = [0.0; 2];
            unsafe { _mm_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        #[inline(always)]
        pub fn splat(x: f64) -> Self {
            unsafe { F2(_mm_set1_pd(x)) }
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            unsafe { F2(_mm_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        pub fn if_positive(self, a: Self, b: Self) -> Self {
            unsafe {
                let mask = _mm_cmpgt_pd(self.0, _mm_setzero_pd());
                F2(_mm_or_pd(_mm_and_pd(mask, a.0), _mm_andnot_pd(mask, b.0)))
            }
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $op:ident) => {
            impl $tr for F2 {
                type Output = F2;
                #[inline(always)]
                fn $f(self, o: F2) -> F2 {
                    unsafe { F2($op(self.0, o.0)) }
                }
            }
        };
    }
    binary!(Add, add, _mm_add_pd);
    binary!(Sub, sub, _mm_sub_pd);
    binary!(Mul, mul, _mm_mul_pd);
    binary!(Div, div, _mm_div_pd);

    impl Neg for F2 {
        type Output = F2;
        #[inline(always)]
        fn neg(self) -> F2 {
            // Flip the sign bits, as scalar negation does (also of 0 and NaN).
            unsafe { F2(_mm_xor_pd(self.0, _mm_set1_pd(-0.0))) }
        }
    }
}

#[cfg(not(target_arch = "x86_64"))]
mod imp {
    use std::ops::{Add, Div, Mul, Neg, Sub};

    /// Two f64 lanes.
    #[derive(Clone, Copy, Debug)]
    pub struct F2([f64; 2]);

    impl F2 {
        #[inline(always)]
        pub fn new(a: f64, b: f64) -> Self {
            F2([a, b])
        }
        #[inline(always)]
        pub fn lanes(self) -> [f64; 2] {
            self.0
        }
        #[inline(always)]
        pub fn splat(x: f64) -> Self {
            F2([x, x])
        }
        #[inline(always)]
        pub fn sqrt(self) -> Self {
            F2(self.0.map(f64::sqrt))
        }
        #[inline(always)]
        pub fn if_positive(self, a: Self, b: Self) -> Self {
            F2(std::array::from_fn(|i| {
                if self.0[i] > 0.0 { a.0[i] } else { b.0[i] }
            }))
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $op:tt) => {
            impl $tr for F2 {
                type Output = F2;
                #[inline(always)]
                fn $f(self, o: F2) -> F2 {
                    F2([self.0[0] $op o.0[0], self.0[1] $op o.0[1]])
                }
            }
        };
    }
    binary!(Add, add, +);
    binary!(Sub, sub, -);
    binary!(Mul, mul, *);
    binary!(Div, div, /);

    impl Neg for F2 {
        type Output = F2;
        #[inline(always)]
        fn neg(self) -> F2 {
            F2([-self.0[0], -self.0[1]])
        }
    }
}

pub use imp::F2;

impl Mul<f64> for F2 {
    type Output = F2;
    #[inline(always)]
    fn mul(self, k: f64) -> F2 {
        self * F2::splat(k)
    }
}

impl Add<f64> for F2 {
    type Output = F2;
    #[inline(always)]
    fn add(self, k: f64) -> F2 {
        self + F2::splat(k)
    }
}

impl Lane for F2 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F2::splat(x)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F2::sqrt(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        let [a, b] = self.lanes();
        if a.to_bits() == b.to_bits() {
            let (s, c) = a.sin_cos();
            return (F2::splat(s), F2::splat(c));
        }
        let ((sa, ca), (sb, cb)) = (a.sin_cos(), b.sin_cos());
        (F2::new(sa, sb), F2::new(ca, cb))
    }
    #[inline(always)]
    fn if_positive(self, a: Self, b: Self) -> Self {
        F2::if_positive(self, a, b)
    }
}

/// A lane type of several f64 lanes, filled and read lane by lane.
pub trait Wide: Lane {
    /// The number of lanes.
    const N: usize;
    /// Lane i is `f(i)`.
    fn gather(f: impl Fn(usize) -> f64) -> Self;
    /// Lane `i`.
    fn lane(self, i: usize) -> f64;
    /// The lanes into `out[..N]`.
    fn store(self, out: &mut [f64]);
}

impl Wide for F2 {
    const N: usize = 2;
    #[inline(always)]
    fn gather(f: impl Fn(usize) -> f64) -> Self {
        F2::new(f(0), f(1))
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.lanes()[i]
    }
    #[inline(always)]
    fn store(self, out: &mut [f64]) {
        out[..2].copy_from_slice(&self.lanes());
    }
}

/// Whether this processor runs [`F4`] (AVX); checked once, then cached by std.
#[inline]
pub fn have_f4() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

#[cfg(target_arch = "x86_64")]
pub(crate) use wide4::F4;

/// Four f64 lanes in one AVX register. Only code inside a function compiled
/// with `#[target_feature(enable = "avx")]`, called after [`have_f4`], may use
/// it: its operations are inlined there and use AVX instructions.
#[cfg(target_arch = "x86_64")]
mod wide4 {
    use std::arch::x86_64::*;
    use std::ops::{Add, Div, Mul, Neg, Sub};

    use super::{Lane, Wide};

    #[derive(Clone, Copy, Debug)]
    pub(crate) struct F4(__m256d);

    // SAFETY (every `unsafe` block below): F4 values exist only in code that
    // runs after `have_f4()` returned true (see the module's doc), so AVX is
    // available.
    impl F4 {
        #[inline(always)]
        pub fn lanes(self) -> [f64; 4] {
            let mut out = [0.0; 4];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
    }

    macro_rules! binary {
        ($tr:ident, $f:ident, $op:ident) => {
            impl $tr for F4 {
                type Output = F4;
                #[inline(always)]
                fn $f(self, o: F4) -> F4 {
                    unsafe { F4($op(self.0, o.0)) }
                }
            }
        };
    }
    binary!(Add, add, _mm256_add_pd);
    binary!(Sub, sub, _mm256_sub_pd);
    binary!(Mul, mul, _mm256_mul_pd);
    binary!(Div, div, _mm256_div_pd);

    impl Neg for F4 {
        type Output = F4;
        #[inline(always)]
        fn neg(self) -> F4 {
            unsafe { F4(_mm256_xor_pd(self.0, _mm256_set1_pd(-0.0))) }
        }
    }

    impl Mul<f64> for F4 {
        type Output = F4;
        #[inline(always)]
        fn mul(self, k: f64) -> F4 {
            self * <F4 as Lane>::splat(k)
        }
    }

    impl Add<f64> for F4 {
        type Output = F4;
        #[inline(always)]
        fn add(self, k: f64) -> F4 {
            self + <F4 as Lane>::splat(k)
        }
    }

    impl Lane for F4 {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            unsafe { F4(_mm256_set1_pd(x)) }
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            unsafe { F4(_mm256_sqrt_pd(self.0)) }
        }
        #[inline(always)]
        fn sin_cos(self) -> (Self, Self) {
            let [a, b, c, d] = self.lanes();
            if [b, c, d].iter().all(|x| x.to_bits() == a.to_bits()) {
                // One angle in every lane (the azimuth of a linearization's
                // columns): the same bits from one call.
                let (s, c) = a.sin_cos();
                return (Self::splat(s), Self::splat(c));
            }
            let (sa, ca) = a.sin_cos();
            let (sb, cb) = b.sin_cos();
            let (sc, cc) = c.sin_cos();
            let (sd, cd) = d.sin_cos();
            unsafe {
                (
                    F4(_mm256_set_pd(sd, sc, sb, sa)),
                    F4(_mm256_set_pd(cd, cc, cb, ca)),
                )
            }
        }
        #[inline(always)]
        fn if_positive(self, a: Self, b: Self) -> Self {
            unsafe {
                let mask = _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, _mm256_setzero_pd());
                F4(_mm256_blendv_pd(b.0, a.0, mask))
            }
        }
    }

    impl Wide for F4 {
        const N: usize = 4;
        #[inline(always)]
        fn gather(f: impl Fn(usize) -> f64) -> Self {
            unsafe { F4(_mm256_set_pd(f(3), f(2), f(1), f(0))) }
        }
        #[inline(always)]
        fn lane(self, i: usize) -> f64 {
            self.lanes()[i]
        }
        #[inline(always)]
        fn store(self, out: &mut [f64]) {
            let out = &mut out[..4];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each lane of every operation has the bits of the scalar operation, over
    /// operands that round (thirds, square roots of non-squares, huge and tiny
    /// magnitudes, signed zeros, subnormals, infinities, NaN).
    #[test]
    fn each_lane_rounds_as_the_scalar_operation() {
        let xs = [
            1.0 / 3.0,
            -2.0f64.sqrt(),
            1e300,
            -1e-300,
            0.0,
            -0.0,
            5e-324,
            f64::INFINITY,
            f64::NAN,
            7.25,
            -0.1,
        ];
        let bits = |x: f64| x.to_bits();
        for &a in &xs {
            for &b in &xs {
                let (pa, pb) = (F2::new(a, b), F2::new(b, a));
                let check = |v: F2, s0: f64, s1: f64| {
                    let [l0, l1] = v.lanes();
                    assert_eq!((bits(l0), bits(l1)), (bits(s0), bits(s1)), "{a:e} {b:e}");
                };
                check(pa + pb, a + b, b + a);
                check(pa - pb, a - b, b - a);
                check(pa * pb, a * b, b * a);
                check(pa / pb, a / b, b / a);
                check(-pa, -a, -b);
                check(pa * 3.7, a * 3.7, b * 3.7);
                check(pa + 0.3, a + 0.3, b + 0.3);
                check(Lane::sqrt(pa), a.sqrt(), b.sqrt());
                let (s, c) = Lane::sin_cos(pa);
                check(s, a.sin_cos().0, b.sin_cos().0);
                check(c, a.sin_cos().1, b.sin_cos().1);
                let (ia, ib) = (Lane::if_positive(a, b, 9.0), Lane::if_positive(b, a, 9.0));
                check(pa.if_positive(pb, F2::splat(9.0)), ia, ib);
            }
        }
    }

    /// The same for four lanes (AVX), where the processor has it.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn each_of_four_lanes_rounds_as_the_scalar_operation() {
        if !have_f4() {
            eprintln!("no AVX here: F4 is not used");
            return;
        }
        // SAFETY: AVX is available (checked above).
        unsafe { four_lanes() }
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn four_lanes() {
        let xs = [
            1.0 / 3.0,
            -2.0f64.sqrt(),
            1e300,
            -0.0,
            5e-324,
            f64::NAN,
            0.0,
            -7.1,
        ];
        let bits = |x: f64| x.to_bits();
        for w in xs.windows(4) {
            for v in xs.windows(4).rev() {
                let (a, b) = (F4::gather(|i| w[i]), F4::gather(|i| v[i]));
                let check = |r: F4, f: &dyn Fn(f64, f64) -> f64| {
                    for i in 0..4 {
                        assert_eq!(bits(r.lane(i)), bits(f(w[i], v[i])), "{} {}", w[i], v[i]);
                    }
                };
                check(a + b, &|x, y| x + y);
                check(a - b, &|x, y| x - y);
                check(a * b, &|x, y| x * y);
                check(a / b, &|x, y| x / y);
                check(-a, &|x, _| -x);
                check(a * 1.7, &|x, _| x * 1.7);
                check(Lane::sqrt(a), &|x, _| x.sqrt());
                check(Lane::sin_cos(a).0, &|x, _| x.sin_cos().0);
                check(Lane::sin_cos(a).1, &|x, _| x.sin_cos().1);
                check(a.if_positive(b, F4::splat(9.0)), &|x, y| {
                    Lane::if_positive(x, y, 9.0)
                });
            }
        }
    }
}
