//! Physical parameters of the vehicle and the coefficients aᵢ, bᵢ of the
//! paper's restructured model.

use crate::config::{Check, ConfigError, Section};
use crate::real::{lit, Real};

/// Physical parameters (SI units).
///
/// [`Params::paper`] holds Table 3 of the paper; the values Table 3 omits
/// (g, rotor inertia, thrust and drag factors, rotor speed limits) are
/// documented on that function.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Params<T: Real> {
    /// Mass m (kg).
    pub mass: T,
    /// Arm length l, centre to rotor (m).
    pub arm_length: T,
    /// Moment of inertia Ix (kg·m²).
    pub ix: T,
    /// Moment of inertia Iy (kg·m²).
    pub iy: T,
    /// Moment of inertia Iz (kg·m²).
    pub iz: T,
    /// Rotor inertia Jr (kg·m²).
    pub jr: T,
    /// Rotational drag kφ (N·m·s/rad).
    pub k_phi: T,
    /// Rotational drag kθ (N·m·s/rad).
    pub k_theta: T,
    /// Rotational drag kψ (N·m·s/rad).
    pub k_psi: T,
    /// Translational drag kx (N·s/m).
    pub k_x: T,
    /// Translational drag ky (N·s/m).
    pub k_y: T,
    /// Translational drag kz (N·s/m).
    pub k_z: T,
    /// Gravitational acceleration g (m/s²).
    pub g: T,
    /// Rotor thrust factor b: thrust of one rotor = b·Ωᵢ² (N·s²).
    pub thrust_factor: T,
    /// Rotor drag factor d: reaction torque of one rotor = d·Ωᵢ² (N·m·s²).
    pub drag_factor: T,
    /// Lowest rotor speed the motors hold (rad/s).
    pub omega_min: T,
    /// Highest rotor speed (rad/s).
    pub omega_max: T,
}

/// The coefficients of the restructured model
///
/// ```text
/// φ̈ = a1·θ̇ψ̇ − a2·θ̇Ω − a3·φ̇ + b1(u2 + Δ1)
/// θ̈ = a4·φ̇ψ̇ − a5·φ̇Ω − a6·θ̇ + b2(u3 + Δ2)
/// ψ̈ = a7·φ̇θ̇ − a8·ψ̇ + b3(u4 + Δ3)
/// ẍ = −a9·ẋ + uₓ/m + Δ4,  ÿ = −a10·ẏ + u_y/m + Δ5,
/// z̈ = −a11·ż + (cosφ cosθ/m)·u1 − g + Δ6
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[allow(missing_docs)] // each field is the paper's symbol of the same name
pub struct Coeffs<T: Real> {
    pub a1: T,
    pub a2: T,
    pub a3: T,
    pub a4: T,
    pub a5: T,
    pub a6: T,
    pub a7: T,
    pub a8: T,
    pub a9: T,
    pub a10: T,
    pub a11: T,
    pub b1: T,
    pub b2: T,
    pub b3: T,
}

impl<T: Real> Params<T> {
    /// Table 3 of the paper: m = 2 kg, l = 0.2 m, Ix = Iy = 1.25 kg·m²,
    /// Iz = 2.5 kg·m², every drag coefficient k = 0.012.
    ///
    /// Table 3 is silent on the rest; these are our choices:
    /// - g = 9.81 m/s².
    /// - Jr = 6·10⁻⁵ kg·m², b = 3.13·10⁻⁵ N·s², d = 7.5·10⁻⁷ N·m·s²: values
    ///   common in the quadrotor literature for vehicles of about 2 kg
    ///   (hover at Ωᵢ ≈ 396 rad/s, d/b = 2.4 cm).
    /// - Ω ∈ [0, 700] rad/s: thrust-to-weight ≈ 3.1 at full speed.
    ///
    /// Note that Table 3's inertias are about 60 times those of a real 2 kg
    /// quadrotor; they are kept, as the paper's scenario is built on them.
    pub fn paper() -> Self {
        let k = lit(0.012);
        Self {
            mass: lit(2.0),
            arm_length: lit(0.2),
            ix: lit(1.25),
            iy: lit(1.25),
            iz: lit(2.5),
            jr: lit(6.0e-5),
            k_phi: k,
            k_theta: k,
            k_psi: k,
            k_x: k,
            k_y: k,
            k_z: k,
            g: lit(9.81),
            thrust_factor: lit(3.13e-5),
            drag_factor: lit(7.5e-7),
            omega_min: lit(0.0),
            omega_max: lit(700.0),
        }
    }

    /// The restructured model's coefficients.
    ///
    /// a1 = (Iy − Iz)/Ix, a2 = Jr/Ix, a3 = kφ/Ix, b1 = l/Ix;
    /// a4 = (Iz − Ix)/Iy, a5 = −Jr/Iy, a6 = kθ/Iy, b2 = l/Iy;
    /// a7 = (Ix − Iy)/Iz, a8 = kψ/Iz, b3 = 1/Iz; a9 = kx/m, a10 = ky/m, a11 = kz/m.
    ///
    /// a5 is negative: the physical model has `+ (Jr/Iy)·φ̇Ω` in θ̈ while the
    /// restructured one writes `− a5·φ̇Ω`, so the two agree only with
    /// a5 = −Jr/Iy.
    pub fn coeffs(&self) -> Coeffs<T> {
        Coeffs {
            a1: (self.iy - self.iz) / self.ix,
            a2: self.jr / self.ix,
            a3: self.k_phi / self.ix,
            a4: (self.iz - self.ix) / self.iy,
            a5: -self.jr / self.iy,
            a6: self.k_theta / self.iy,
            a7: (self.ix - self.iy) / self.iz,
            a8: self.k_psi / self.iz,
            a9: self.k_x / self.mass,
            a10: self.k_y / self.mass,
            a11: self.k_z / self.mass,
            b1: self.arm_length / self.ix,
            b2: self.arm_length / self.iy,
            b3: T::one() / self.iz,
        }
    }

    /// Checks that every parameter is finite and inside its range (SI
    /// units), and that `omega_max` exceeds `omega_min`; the error names
    /// the first field that is not:
    ///
    /// | field | range |
    /// |---|---|
    /// | `mass` | [10⁻⁴, 10³] kg |
    /// | `arm_length` | [10⁻³, 10] m |
    /// | `ix`, `iy`, `iz` | [10⁻⁹, 10⁴] kg·m² |
    /// | `jr` | [0, 1] kg·m² |
    /// | `k_phi`, `k_theta`, `k_psi`, `k_x`, `k_y`, `k_z` | [0, 10³] |
    /// | `g` | [0.1, 100] m/s² |
    /// | `thrust_factor` | [10⁻¹², 1] N·s² |
    /// | `drag_factor` | [10⁻¹⁴, 1] N·m·s² |
    /// | `omega_min` | [0, 10⁵] rad/s |
    /// | `omega_max` | [1, 10⁵] rad/s |
    ///
    /// Wide enough for every quadrotor from a 0.1 g insect-scale robot to
    /// a one-tonne lifter (the Crazyflie and the x500 sit well inside);
    /// narrow enough that the model's coefficients (ratios such as l/Ix,
    /// Jr/Ix, k/m) and the laws' products stay finite in f32 for every
    /// input within [`crate::control::inputs::MAX_INPUT_MAGNITUDE`].
    /// (Written out field by field so that each bound is a constant of
    /// the working precision: a loop over a table of f64 bounds converted
    /// them at run time, f64 code the f32 firmware may not hold.)
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Section::Params);
        check.within("mass", self.mass, 1e-4, 1e3)?;
        check.within("arm_length", self.arm_length, 1e-3, 10.0)?;
        check.within("ix", self.ix, 1e-9, 1e4)?;
        check.within("iy", self.iy, 1e-9, 1e4)?;
        check.within("iz", self.iz, 1e-9, 1e4)?;
        check.within("jr", self.jr, 0.0, 1.0)?;
        check.within("k_phi", self.k_phi, 0.0, 1e3)?;
        check.within("k_theta", self.k_theta, 0.0, 1e3)?;
        check.within("k_psi", self.k_psi, 0.0, 1e3)?;
        check.within("k_x", self.k_x, 0.0, 1e3)?;
        check.within("k_y", self.k_y, 0.0, 1e3)?;
        check.within("k_z", self.k_z, 0.0, 1e3)?;
        check.within("g", self.g, 0.1, 100.0)?;
        check.within("thrust_factor", self.thrust_factor, 1e-12, 1.0)?;
        check.within("drag_factor", self.drag_factor, 1e-14, 1.0)?;
        check.within("omega_min", self.omega_min, 0.0, 1e5)?;
        check.within("omega_max", self.omega_max, 1.0, 1e5)?;
        check.above(
            "omega_max",
            None,
            self.omega_max,
            "omega_min",
            self.omega_min,
        )
    }

    /// Every parameter with its field name, in declaration order.
    pub fn fields(&self) -> [(&'static str, T); 17] {
        let mut copy = *self;
        copy.fields_mut().map(|(name, value)| (name, *value))
    }

    /// Every parameter, mutable, with its field name, in declaration order.
    pub fn fields_mut(&mut self) -> [(&'static str, &mut T); 17] {
        [
            ("mass", &mut self.mass),
            ("arm_length", &mut self.arm_length),
            ("ix", &mut self.ix),
            ("iy", &mut self.iy),
            ("iz", &mut self.iz),
            ("jr", &mut self.jr),
            ("k_phi", &mut self.k_phi),
            ("k_theta", &mut self.k_theta),
            ("k_psi", &mut self.k_psi),
            ("k_x", &mut self.k_x),
            ("k_y", &mut self.k_y),
            ("k_z", &mut self.k_z),
            ("g", &mut self.g),
            ("thrust_factor", &mut self.thrust_factor),
            ("drag_factor", &mut self.drag_factor),
            ("omega_min", &mut self.omega_min),
            ("omega_max", &mut self.omega_max),
        ]
    }

    /// The parameter of a field name, if there is one.
    pub fn get(&self, name: &str) -> Option<T> {
        self.fields()
            .into_iter()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| v)
    }

    /// The weight m·g (N), the thrust that holds a level hover.
    pub fn weight(&self) -> T {
        self.mass * self.g
    }

    /// The rotor speed at which four rotors together carry the weight,
    /// √(m·g/(4b)) (rad/s).
    pub fn hover_speed(&self) -> T {
        (self.weight() / (lit::<T>(4.0) * self.thrust_factor)).sqrt()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::config::Problem;

    #[test]
    fn each_field_is_held_to_its_range() {
        let ranges: [(&str, f64, f64); 17] = [
            ("mass", 1e-4, 1e3),
            ("arm_length", 1e-3, 10.0),
            ("ix", 1e-9, 1e4),
            ("iy", 1e-9, 1e4),
            ("iz", 1e-9, 1e4),
            ("jr", 0.0, 1.0),
            ("k_phi", 0.0, 1e3),
            ("k_theta", 0.0, 1e3),
            ("k_psi", 0.0, 1e3),
            ("k_x", 0.0, 1e3),
            ("k_y", 0.0, 1e3),
            ("k_z", 0.0, 1e3),
            ("g", 0.1, 100.0),
            ("thrust_factor", 1e-12, 1.0),
            ("drag_factor", 1e-14, 1.0),
            ("omega_min", 0.0, 1e5),
            ("omega_max", 1.0, 1e5),
        ];
        let paper = Params::<f64>::paper();
        assert!(paper.validate().is_ok());
        for (field, min, max) in ranges {
            let with = |v: f64| {
                let mut p = paper;
                for (name, value) in p.fields_mut() {
                    if name == field {
                        *value = v;
                    }
                }
                // omega_min stays below omega_max at its own bounds.
                if field == "omega_min" {
                    p.omega_max = 1e5;
                }
                p.validate()
            };
            // omega_min at its own top would not be below omega_max.
            let top = if field == "omega_min" { max / 2.0 } else { max };
            assert!(with(min).is_ok() && with(top).is_ok(), "{field}");
            let high = with(max * 1.001).unwrap_err();
            assert_eq!((high.field, high.problem), (field, Problem::TooLarge(max)));
            if min > 0.0 {
                let low = with(min * 0.999).unwrap_err();
                assert_eq!((low.field, low.problem), (field, Problem::TooSmall(min)));
            }
        }
    }
}
