//! The scalar trait: `f32` and `f64`, with the float functions routed through `std` or `libm`.

use core::fmt::{Debug, Display};
use core::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

mod sealed {
    pub trait Sealed {}
    impl Sealed for f32 {}
    impl Sealed for f64 {}
}

/// A real scalar the library computes with: implemented for `f32` and `f64` only (sealed).
///
/// The float functions come from `std` when the `std` feature is on and from the `libm` crate
/// otherwise, so the same code runs on a desktop and on a bare-metal microcontroller. On a
/// Cortex-M4F only `f32` has hardware support; `f64` works there but is emulated in software.
pub trait Real:
    sealed::Sealed
    + Copy
    + Default
    + PartialOrd
    + Debug
    + Display
    + Send
    + Sync
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + SubAssign
    + MulAssign
    + DivAssign
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// 2.
    const TWO: Self;
    /// 1/2.
    const HALF: Self;
    /// Machine epsilon.
    const EPSILON: Self;
    /// π.
    const PI: Self;
    /// The smallest positive normal number.
    const MIN_POSITIVE: Self;
    /// Conversion from `f64` (rounding for `f32`).
    fn from_f64(x: f64) -> Self;
    /// Conversion to `f64` (exact).
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Sine.
    fn sin(self) -> Self;
    /// Cosine.
    fn cos(self) -> Self;
    /// Four-quadrant arctangent of `self / x`.
    fn atan2(self, x: Self) -> Self;
    /// `true` unless NaN or infinite.
    fn is_finite(self) -> bool;
    /// The larger of two numbers (NaN-ignoring like `f64::max`).
    fn max(self, other: Self) -> Self;
    /// The smaller of two numbers (NaN-ignoring like `f64::min`).
    fn min(self, other: Self) -> Self;
    /// Conversion from a small integer (exact).
    #[inline]
    fn from_usize(n: usize) -> Self {
        Self::from_f64(n as f64)
    }
}

#[cfg(not(any(feature = "std", feature = "libm")))]
compile_error!("study-core needs either the `std` or the `libm` feature for its float functions");

macro_rules! impl_real {
    ($t:ident, $sqrt:ident, $sin:ident, $cos:ident, $atan2:ident, $fabs:ident) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            const EPSILON: Self = $t::EPSILON;
            const PI: Self = core::$t::consts::PI;
            const MIN_POSITIVE: Self = $t::MIN_POSITIVE;
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sqrt(self) -> Self {
                #[cfg(feature = "std")]
                {
                    $t::sqrt(self)
                }
                #[cfg(all(not(feature = "std"), feature = "libm"))]
                {
                    libm::$sqrt(self)
                }
            }
            #[inline]
            fn abs(self) -> Self {
                #[cfg(feature = "std")]
                {
                    $t::abs(self)
                }
                #[cfg(all(not(feature = "std"), feature = "libm"))]
                {
                    libm::$fabs(self)
                }
            }
            #[inline]
            fn sin(self) -> Self {
                #[cfg(feature = "std")]
                {
                    $t::sin(self)
                }
                #[cfg(all(not(feature = "std"), feature = "libm"))]
                {
                    libm::$sin(self)
                }
            }
            #[inline]
            fn cos(self) -> Self {
                #[cfg(feature = "std")]
                {
                    $t::cos(self)
                }
                #[cfg(all(not(feature = "std"), feature = "libm"))]
                {
                    libm::$cos(self)
                }
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                #[cfg(feature = "std")]
                {
                    $t::atan2(self, x)
                }
                #[cfg(all(not(feature = "std"), feature = "libm"))]
                {
                    libm::$atan2(self, x)
                }
            }
            #[inline]
            fn is_finite(self) -> bool {
                $t::is_finite(self)
            }
            #[inline]
            fn max(self, other: Self) -> Self {
                $t::max(self, other)
            }
            #[inline]
            fn min(self, other: Self) -> Self {
                $t::min(self, other)
            }
        }
    };
}

impl_real!(f64, sqrt, sin, cos, atan2, fabs);
impl_real!(f32, sqrtf, sinf, cosf, atan2f, fabsf);
