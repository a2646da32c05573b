//! Scalar and vector abstractions so the lecture's vector formulas work for `f32` (rendering,
//! simulation) and `f64` (tracking) and in 2, 3 and 4 dimensions.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use glam::{DVec2, DVec3, DVec4, Vec2, Vec3, Vec4};

mod sealed {
    pub trait Sealed {}
}

/// A floating-point scalar: `f32` or `f64`.
pub trait Real:
    sealed::Sealed
    + Copy
    + Debug
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Send
    + Sync
    + 'static
{
    /// 0.
    const ZERO: Self;
    /// 1.
    const ONE: Self;
    /// Relative tolerance below which lengths, determinants and pivots count as zero:
    /// 64 machine epsilons (about 7.6e-6 for `f32`, 1.4e-14 for `f64`).
    const TOLERANCE: Self;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// Arc cosine (radians).
    fn acos(self) -> Self;
    /// Neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// Widening conversion, for error reports.
    fn to_f64(self) -> f64;
    /// Narrowing conversion (exact for `f64`).
    fn from_f64(v: f64) -> Self;
    /// The larger of two values.
    fn max(self, other: Self) -> Self;
    /// The smaller of two values.
    fn min(self, other: Self) -> Self;
    /// Sine (radians).
    fn sin(self) -> Self;
    /// Cosine (radians).
    fn cos(self) -> Self;
    /// Largest integer not above `self`.
    fn floor(self) -> Self;
    /// eˣ.
    fn exp(self) -> Self;
}

macro_rules! impl_real {
    ($t:ty) => {
        impl sealed::Sealed for $t {}
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TOLERANCE: Self = 64.0 * <$t>::EPSILON;
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            fn to_f64(self) -> f64 {
                self as f64
            }
            fn from_f64(v: f64) -> Self {
                v as $t
            }
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
            fn min(self, other: Self) -> Self {
                <$t>::min(self, other)
            }
            fn sin(self) -> Self {
                <$t>::sin(self)
            }
            fn cos(self) -> Self {
                <$t>::cos(self)
            }
            fn floor(self) -> Self {
                <$t>::floor(self)
            }
            fn exp(self) -> Self {
                <$t>::exp(self)
            }
        }
    };
}
impl_real!(f32);
impl_real!(f64);

/// A glam vector type (`Vec2`, `Vec3`, `Vec4`, `DVec2`, `DVec3`, `DVec4`) seen through the
/// operations the lecture defines for vectors of any dimension n (Skript 1.1).
pub trait Vector:
    sealed::Sealed
    + Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<<Self as Vector>::Scalar, Output = Self>
    + Neg<Output = Self>
    + 'static
{
    /// The scalar type.
    type Scalar: Real;
    /// The dimension n.
    const DIM: usize;
    /// The zero vector.
    const ZERO: Self;
    /// Dot product Σ vᵢ wᵢ (Skript 1.1.4).
    fn dot(self, other: Self) -> Self::Scalar;
    /// All components finite.
    fn is_finite(self) -> bool;
    /// Component `i` (0-based), `None` past the dimension.
    fn get(self, i: usize) -> Option<Self::Scalar>;
    /// Component-wise minimum.
    fn min_components(self, other: Self) -> Self;
    /// Component-wise maximum.
    fn max_components(self, other: Self) -> Self;
}

macro_rules! impl_vector {
    ($v:ty, $s:ty, $n:expr) => {
        impl sealed::Sealed for $v {}
        impl Vector for $v {
            type Scalar = $s;
            const DIM: usize = $n;
            const ZERO: Self = <$v>::ZERO;
            fn dot(self, other: Self) -> $s {
                <$v>::dot(self, other)
            }
            fn is_finite(self) -> bool {
                <$v>::is_finite(self)
            }
            fn get(self, i: usize) -> Option<$s> {
                self.to_array().get(i).copied()
            }
            fn min_components(self, other: Self) -> Self {
                <$v>::min(self, other)
            }
            fn max_components(self, other: Self) -> Self {
                <$v>::max(self, other)
            }
        }
    };
}
impl_vector!(Vec2, f32, 2);
impl_vector!(Vec3, f32, 3);
impl_vector!(Vec4, f32, 4);
impl_vector!(DVec2, f64, 2);
impl_vector!(DVec3, f64, 3);
impl_vector!(DVec4, f64, 4);

/// A 2D glam vector (`Vec2`, `DVec2`), for the operations that only exist in the plane.
pub trait Vector2: Vector {
    /// The 2D cross product v_x w_y − v_y w_x (the z of the 3D cross product).
    fn perp_dot(self, other: Self) -> Self::Scalar;
}

impl Vector2 for Vec2 {
    fn perp_dot(self, other: Self) -> f32 {
        Vec2::perp_dot(self, other)
    }
}

impl Vector2 for DVec2 {
    fn perp_dot(self, other: Self) -> f64 {
        DVec2::perp_dot(self, other)
    }
}
