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

/// An angle wrapped to (−π, π]: x − 2π·⌈(x − π)/2π⌉, and x itself, to the
/// bit, when it is already inside. The rounding of the product can leave
/// the result an ulp past π; one more turn brings it inside.
#[inline]
pub fn wrap_angle<T: Real>(x: T) -> T {
    let pi = T::pi();
    if x > pi || x <= -pi {
        let two_pi: T = lit(core::f64::consts::TAU);
        let wrapped = x - two_pi * ((x - pi) / two_pi).ceil();
        if wrapped > pi {
            wrapped - two_pi
        } else {
            wrapped
        }
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn wrap_keeps_inside_angles_and_maps_the_seam() {
        for x in [0.0, 1.0, -1.0, PI, -PI + 1e-12, 3.0] {
            assert_eq!(wrap_angle(x), x);
        }
        assert_eq!(wrap_angle(-PI), PI);
        let deg = PI / 180.0;
        // Vehicle at −179°, reference at +179°: ψ − ψd = −358°, wrapped +2°.
        let e = wrap_angle(-179.0 * deg - 179.0 * deg);
        assert!((e - 2.0 * deg).abs() < 1e-12, "{e}");
        assert!((wrap_angle(7.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-5.5 * PI) - 0.5 * PI).abs() < 1e-12);
    }
}
