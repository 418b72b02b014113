//! The scalar every type of the crate is generic over.

use crate::math::Elementary;

/// The scalar bound every type of the crate is generic over: f32 or f64
/// (the elementary functions come from [`Elementary`], f32-native for
/// f32; `LowerExp` writes large and small numbers of a message in
/// scientific form).
pub trait Real: nalgebra::RealField + Copy + Elementary + core::fmt::LowerExp {}
impl<T: nalgebra::RealField + Copy + Elementary + core::fmt::LowerExp> Real for T {}

/// A literal of the paper (written in f64) in the working precision `T`.
#[inline(always)]
pub(crate) fn lit<T: Real>(x: f64) -> T {
    nalgebra::convert(x)
}
