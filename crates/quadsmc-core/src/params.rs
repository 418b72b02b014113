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

/// The parameters that may be 0 (the others must be > 0).
const NON_NEGATIVE: [&str; 8] = [
    "jr",
    "k_phi",
    "k_theta",
    "k_psi",
    "k_x",
    "k_y",
    "k_z",
    "omega_min",
];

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

    /// Checks that every parameter is finite, that masses, lengths,
    /// inertias, g, the rotor factors and `omega_max` are positive, that
    /// drags, the rotor inertia and `omega_min` are non-negative and that
    /// `omega_max` exceeds `omega_min`; the error names the first field that
    /// is not.
    pub fn validate(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Section::Params);
        for (field, value) in self.fields() {
            if NON_NEGATIVE.contains(&field) {
                check.non_negative(field, value)?;
            } else {
                check.positive(field, value)?;
            }
        }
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
