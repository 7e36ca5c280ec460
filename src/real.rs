//! The floating-point scalar the whole crate is generic over.
//!
//! Every physical quantity is a [`Real`]: `f64` is the default everywhere. `f32` compiles
//! and runs, but a stiff EOS eats its 7 digits: with aluminium's `p_inf = 21.5` GPa, a
//! pressure of 1e5 Pa comes back from a round trip through the energy as 98304 Pa, so
//! `f32` is only for states where `p` is comparable to `p_inf`.

use std::fmt::{Debug, Display, LowerExp};
use std::ops::{AddAssign, DivAssign, MulAssign, SubAssign};

/// A real scalar: [`num_traits::Float`] plus what nalgebra's fixed-size matrix arithmetic
/// needs (`Scalar` and the compound assignments).
///
/// It is implemented for every type that has those properties, so `f32` and `f64` are
/// `Real` without further code.
pub trait Real:
    num_traits::Float
    + nalgebra::Scalar
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
    + Display
    + LowerExp
    + Debug
    + Send
    + Sync
    + 'static
{
    /// Converts an `f64` constant of the crate (a material parameter, `1/3`, …) to `Self`.
    ///
    /// For `f32` and `f64` the conversion always succeeds (values beyond `f32::MAX` round
    /// to infinity, which every constructor then rejects as non-finite).
    #[inline]
    fn lit(x: f64) -> Self {
        <Self as num_traits::NumCast>::from(x).unwrap_or_else(Self::nan)
    }

    /// The real cube root, `x^(1/3)`, within 1 ulp of the correctly rounded value
    /// (tested against `f64::cbrt` in `tests/real.rs`), and exactly 1 at 1.
    ///
    /// The shear energy takes one per evaluation (`Gbar = G / (det G)^(1/3)`), several
    /// times per cell and step. The standard library's `cbrt` is, on this toolchain, the
    /// portable `libm` code with a software fused multiply–add (about 220 instructions);
    /// this one is a bit-level first guess (about 3 % off) refined by two Halley steps
    /// `y <- y (y^3 + 2x) / (2y^3 + x)` (cubic convergence: 3e-2, about 1e-5, then
    /// round-off) and a last Newton correction that rounds it: about 30 instructions and
    /// three dependent divisions. Zero, negative, subnormal and non-finite inputs take
    /// the standard library's path.
    #[inline]
    fn cube_root(self) -> Self {
        let x = self.to_f64_lossy();
        if !(x.is_normal() && x > 0.0) {
            return self.cbrt();
        }
        cube_root_of_normal(self)
    }

    /// The reciprocal cube root, `x^(-1/3)`, within 2 ulp of `1/cbrt` (`tests/real.rs`, 2e6
    /// points from 1e-300 to 1e300) and exactly 1 at 1. Against the exact value the same
    /// arithmetic, replayed outside the crate with a 60-digit reference on 5000 points,
    /// was within 1.2 ulp.
    ///
    /// The shear energy scales the Finger tensor by `(det G)^(-1/3)`: as `1/cube_root`
    /// that takes four dependent divisions, this takes none. A bit-level first guess (a
    /// third of the bit pattern subtracted from about 4/3 of that of 1; 3.4 % off at
    /// worst) is refined by three steps of the third-order iteration
    /// `r <- r (1 + e/3 + 2e^2/9)`, `e = 1 - x r^3` (the series of `(1 - e)^(-1/3)`):
    /// the relative error goes 3.4e-2, 1.9e-4, 3.4e-11, then round-off (1.6e-16).
    /// Zero, negative, subnormal and non-finite inputs take `1/cbrt`.
    #[inline]
    fn inverse_cube_root(self) -> Self {
        if !is_positive_normal(self) {
            return self.cbrt().recip();
        }
        inverse_cube_root_of_normal(self)
    }

    /// This value as an `f64`, for error reports.
    #[inline]
    fn to_f64_lossy(self) -> f64 {
        num_traits::ToPrimitive::to_f64(&self).unwrap_or(f64::NAN)
    }
}

impl<T> Real for T where
    T: num_traits::Float
        + nalgebra::Scalar
        + AddAssign
        + SubAssign
        + MulAssign
        + DivAssign
        + Display
        + LowerExp
        + Debug
        + Send
        + Sync
        + 'static
{
}

/// [`Real::inverse_cube_root`] of a positive normal `x`: the bit-level guess and the three
/// steps, without a branch. Any other input gives a meaningless number (never a panic);
/// [`is_positive_normal`] tells which.
#[inline(always)]
pub(crate) fn inverse_cube_root_of_normal<T: Real>(x: T) -> T {
    let bits = x.to_f64_lossy().to_bits();
    let guess = f64::from_bits(0x553e_f000_0000_0000_u64.wrapping_sub(bits / 3));
    let (one, third, two_ninths) = (T::one(), T::lit(1.0 / 3.0), T::lit(2.0 / 9.0));
    let mut r = T::lit(guess);
    for _ in 0..3 {
        let e = one - x * r * r * r;
        r += r * (e * (third + e * two_ninths));
    }
    r
}

/// [`Real::cube_root`] of a positive normal `x`: the bit-level guess, the two Halley
/// steps and the last Newton correction, without a branch. Any other input gives a
/// meaningless number (never a panic); [`is_positive_normal`] tells which.
#[inline(always)]
pub(crate) fn cube_root_of_normal<T: Real>(x: T) -> T {
    // Dividing the biased exponent (and mantissa bits) by 3 and re-biasing gives a
    // first guess within a few per cent (Kahan's constant for 64-bit floats).
    let guess = f64::from_bits(x.to_f64_lossy().to_bits() / 3 + 0x2a9f_7893_782d_a1ce);
    let two = T::lit(2.0);
    let mut y = T::lit(guess);
    for _ in 0..2 {
        let y3 = y * y * y;
        // The ratio first: `y (y^3 + 2x)` would leave the range near its ends.
        y *= (y3 + two * x) / (two * y3 + x);
    }
    y - (y * y * y - x) / (T::lit(3.0) * y * y)
}

/// Whether `x` is positive and normal: the inputs of [`inverse_cube_root_of_normal`]
/// and [`cube_root_of_normal`].
#[inline(always)]
pub(crate) fn is_positive_normal<T: Real>(x: T) -> bool {
    let x = x.to_f64_lossy();
    x.is_normal() && x > 0.0
}

/// Whether every one of `values` is finite, by one floating-point comparison: `x * 0` is
/// a zero for finite `x` and NaN for an infinite or NaN `x`, and a NaN survives the sum.
/// The state conversions and the relaxations test their values with it before running
/// their named checks: LLVM compiles each `x.is_finite() && x > 0` to about 17 integer
/// instructions.
#[inline(always)]
pub(crate) fn all_finite<T: Real, const N: usize>(values: [T; N]) -> bool {
    values.iter().fold(T::zero(), |sum, &x| sum + x * T::zero()) == T::zero()
}
