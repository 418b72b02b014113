//! The sliding surfaces PC and ASMC share, and their gains: on every
//! channel q with tracking error e = q − q_d,
//!
//! ```text
//! s = ė + λ·e        (the surface: on s = 0, e decays as e^{−λt})
//! ṡ = −c·s           (the reaching law the equivalent control imposes)
//! ```
//!
//! so the nominal error dynamics are (p + λ)(p + c).

use nalgebra::Vector3;

use crate::config::{Field, Fields, Section, Sign};
use crate::real::{lit, Real};

/// c and λ of every channel. Table 3 gives c; λ is ours (see each field).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct SurfaceGains<T: Real> {
    /// [c_φ, c_θ, c_ψ] = [15, 18, 10] (Table 3), rate of ṡ = −c·s (1/s).
    pub c_att: Vector3<T>,
    /// [c_x, c_y, c_z] = [20, 40, 10] (Table 3) (1/s).
    pub c_pos: Vector3<T>,
    /// [λ_φ, λ_θ, λ_ψ] (1/s), not in Table 3. We take 10: on s = 0 the angle
    /// error decays as e^{−λt}, and 10 rad/s keeps the attitude loop ten
    /// times faster than the position slope λ_pos, the usual separation of
    /// a cascade.
    pub lambda_att: Vector3<T>,
    /// [λ_x, λ_y, λ_z] (1/s), not in Table 3. We take 1: a 1 s position
    /// time constant on the surface, a tenth of the attitude slope.
    pub lambda_pos: Vector3<T>,
}

impl<T: Real> SurfaceGains<T> {
    /// Table 3's c with our λ.
    pub fn paper() -> Self {
        Self {
            c_att: Vector3::new(lit(15.0), lit(18.0), lit(10.0)),
            c_pos: Vector3::new(lit(20.0), lit(40.0), lit(10.0)),
            lambda_att: Vector3::repeat(lit(10.0)),
            lambda_pos: Vector3::repeat(lit(1.0)),
        }
    }
}

impl<T: Real> Fields<T> for SurfaceGains<T> {
    const SECTION: Section = Section::Gains;

    /// Every c and λ > 0.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>)) {
        f(Field::vector("c_att", Sign::Positive, &mut self.c_att));
        f(Field::vector("c_pos", Sign::Positive, &mut self.c_pos));
        f(Field::vector(
            "lambda_att",
            Sign::Positive,
            &mut self.lambda_att,
        ));
        f(Field::vector(
            "lambda_pos",
            Sign::Positive,
            &mut self.lambda_pos,
        ));
    }
}
