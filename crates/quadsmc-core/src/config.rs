//! What goes wrong when a controller or a model is built from bad numbers:
//! [`ConfigError`] names the section, the field (with its component) and
//! the value, and `Check` holds the few rules every constructor applies:
//! every number finite and at most [`MAX_MAGNITUDE`], with the sign (and,
//! for a vehicle, the range) its field needs. A gains struct lists its
//! fields once ([`Fields`]): its check, the scenario files, Python and the
//! C ABI's messages all read that list.

use core::fmt;

use nalgebra::SVector;

use crate::real::Real;

/// Which struct a bad field belongs to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// [`crate::Params`], the vehicle.
    Params,
    /// A controller's gains ([`crate::PcGains`], [`crate::SbcGains`], …).
    Gains,
    /// PC's estimate boxes, [`crate::PcBounds`].
    Bounds,
    /// The adaptation options, [`crate::AdaptationOptions`].
    Adaptation,
    /// The output limits, [`crate::Limits`].
    Limits,
    /// The loop rates a controller is scaled for
    /// ([`crate::tuning::scaling::Scaling`]).
    Rates,
}

impl Section {
    /// The name used in messages: `params`, `gains`, `bounds`,
    /// `adaptation`, `limits` or `rates`.
    pub fn name(self) -> &'static str {
        match self {
            Self::Params => "params",
            Self::Gains => "gains",
            Self::Bounds => "bounds",
            Self::Adaptation => "adaptation",
            Self::Limits => "limits",
            Self::Rates => "rates",
        }
    }
}

/// What a bad value must be instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Problem {
    /// Finite (not NaN, not infinite).
    NotFinite,
    /// > 0.
    NotPositive,
    /// ≥ 0.
    Negative,
    /// Greater than the field named here (of the same section).
    NotAbove(&'static str),
    /// Below this bound.
    NotBelow(f64),
    /// At least this bound.
    TooSmall(f64),
    /// At most this bound.
    TooLarge(f64),
}

/// A field that a constructor refused: `section.field[index] = value`, and
/// what it must be. The value stays in the working precision `T`, so an f32
/// firmware's error path needs no f64 arithmetic.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConfigError<T: Real> {
    /// The struct the field belongs to.
    pub section: Section,
    /// The field's name, as in its struct.
    pub field: &'static str,
    /// The component of a vector field (0 = x or φ, …), `None` for a scalar.
    pub index: Option<u8>,
    /// The refused value.
    pub value: T,
    /// What it must be.
    pub problem: Problem,
}

impl<T: Real> ConfigError<T> {
    /// `field` or `field[i]`, without the section: the key a scenario file
    /// or a Python dict uses.
    pub fn path(&self) -> FieldPath {
        FieldPath {
            field: self.field,
            index: self.index,
        }
    }
}

/// A field name with its component, displayed as `field` or `field[i]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FieldPath {
    field: &'static str,
    index: Option<u8>,
}

impl fmt::Display for FieldPath {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index {
            Some(i) => write!(f, "{}[{i}]", self.field),
            None => f.write_str(self.field),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => f.write_str("must be finite"),
            Self::NotPositive => f.write_str("must be > 0"),
            Self::Negative => f.write_str("must be >= 0"),
            Self::NotAbove(other) => write!(f, "must exceed `{other}`"),
            Self::NotBelow(bound) => write!(f, "must be < {}", Bound(*bound)),
            Self::TooSmall(bound) => write!(f, "must be >= {}", Bound(*bound)),
            Self::TooLarge(bound) => write!(f, "must be <= {}", Bound(*bound)),
        }
    }
}

impl<T: Real> fmt::Display for ConfigError<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}.{} = {}: {}",
            self.section.name(),
            self.path(),
            Short(self.value),
            self.problem
        )
    }
}

/// A number for a message in its short form: as Rust writes it (the
/// shortest digits that read back to it) between 10⁻⁴ and 10⁶ in
/// magnitude, in scientific form beyond (`1e300`, not 301 digits).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Short<T>(pub T);

impl<T: Real> fmt::Display for Short<T> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let magnitude = x.abs();
        let plain = magnitude == T::zero()
            || (magnitude >= crate::real::lit(1e-4) && magnitude < crate::real::lit(1e6));
        if plain || !x.is_finite() {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A bound of a [`Problem`] in the short form of [`Short`], chosen by the
/// binary exponent of its bits (plain from 2⁻¹⁴ up to 2¹⁹, about 6·10⁻⁵
/// to 5·10⁵): no f64 arithmetic, which the f32 firmware may not hold, in the
/// core's one formatting code that is not generic.
struct Bound(f64);

impl fmt::Display for Bound {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let exponent = ((self.0.to_bits() >> 52) & 0x7ff) as i32 - 1023;
        if self.0.to_bits() << 1 == 0 || (-14..19).contains(&exponent) {
            write!(f, "{}", self.0)
        } else {
            write!(f, "{:e}", self.0)
        }
    }
}

/// The largest magnitude of any number a controller is built from (a gain,
/// an estimate box, an adaptation option, a limit, a loop rate, a
/// parameter): 10⁶, the same bound as its inputs'
/// ([`crate::control::inputs::MAX_INPUT_MAGNITUDE`]). Vehicle
/// parameters have tighter ranges of their own ([`crate::Params::validate`]).
pub const MAX_MAGNITUDE: f64 = 1e6;

impl<T: Real> core::error::Error for ConfigError<T> {}

/// The checks of one section, each returning the error that names the
/// field.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Check(pub(crate) Section);

impl Check {
    fn error<T: Real>(
        self,
        field: &'static str,
        index: Option<u8>,
        value: T,
        problem: Problem,
    ) -> ConfigError<T> {
        ConfigError {
            section: self.0,
            field,
            index,
            value,
            problem,
        }
    }

    fn at<T: Real>(
        self,
        field: &'static str,
        index: Option<u8>,
        value: T,
        rule: fn(T) -> Option<Problem>,
    ) -> Result<(), ConfigError<T>> {
        if !value.is_finite() {
            return Err(self.error(field, index, value, Problem::NotFinite));
        }
        match rule(value) {
            Some(problem) => Err(self.error(field, index, value, problem)),
            None if value > crate::real::lit(MAX_MAGNITUDE) => {
                Err(self.error(field, index, value, Problem::TooLarge(MAX_MAGNITUDE)))
            }
            None => Ok(()),
        }
    }

    /// At most `max` (`value` already checked finite).
    #[inline(always)]
    pub(crate) fn at_most<T: Real>(
        self,
        field: &'static str,
        value: T,
        max: f64,
    ) -> Result<(), ConfigError<T>> {
        if value > crate::real::lit(max) {
            Err(self.error(field, None, value, Problem::TooLarge(max)))
        } else {
            Ok(())
        }
    }

    /// Finite and within [`min`, `max`] (`min` 0: ≥ 0, reported as
    /// [`Problem::Negative`]; `min` > 0: > 0 first, [`Problem::NotPositive`]),
    /// `max` in place of [`MAX_MAGNITUDE`].
    #[inline(always)]
    pub(crate) fn within<T: Real>(
        self,
        field: &'static str,
        value: T,
        min: f64,
        max: f64,
    ) -> Result<(), ConfigError<T>> {
        let problem = if !value.is_finite() {
            Problem::NotFinite
        } else if min == 0.0 && value < T::zero() {
            Problem::Negative
        } else if min > 0.0 && value <= T::zero() {
            Problem::NotPositive
        } else if value < crate::real::lit(min) {
            Problem::TooSmall(min)
        } else if value > crate::real::lit(max) {
            Problem::TooLarge(max)
        } else {
            return Ok(());
        };
        Err(self.error(field, None, value, problem))
    }

    /// Finite and > 0.
    pub(crate) fn positive<T: Real>(
        self,
        field: &'static str,
        value: T,
    ) -> Result<(), ConfigError<T>> {
        self.at(field, None, value, positive_rule)
    }

    /// Finite and ≥ 0.
    pub(crate) fn non_negative<T: Real>(
        self,
        field: &'static str,
        value: T,
    ) -> Result<(), ConfigError<T>> {
        self.at(field, None, value, non_negative_rule)
    }

    /// Every component finite and > 0.
    pub(crate) fn positive_each<T: Real>(
        self,
        field: &'static str,
        values: &[T],
    ) -> Result<(), ConfigError<T>> {
        self.each(field, values, positive_rule)
    }

    fn each<T: Real>(
        self,
        field: &'static str,
        values: &[T],
        rule: fn(T) -> Option<Problem>,
    ) -> Result<(), ConfigError<T>> {
        for (i, v) in values.iter().enumerate() {
            self.at(field, u8::try_from(i).ok(), *v, rule)?;
        }
        Ok(())
    }

    /// `value` (already checked finite), component `index` of `field`,
    /// must exceed `lower`, the value of the field named `lower_field`.
    pub(crate) fn above<T: Real>(
        self,
        field: &'static str,
        index: Option<u8>,
        value: T,
        lower_field: &'static str,
        lower: T,
    ) -> Result<(), ConfigError<T>> {
        if value > lower {
            Ok(())
        } else {
            Err(self.error(field, index, value, Problem::NotAbove(lower_field)))
        }
    }

    /// `value` (already checked finite) must be below `bound`.
    pub(crate) fn below<T: Real>(
        self,
        field: &'static str,
        value: T,
        bound: f64,
    ) -> Result<(), ConfigError<T>> {
        if value < crate::real::lit(bound) {
            Ok(())
        } else {
            Err(self.error(field, None, value, Problem::NotBelow(bound)))
        }
    }
}

/// The sign every number of a field must have (besides finite and at
/// most [`MAX_MAGNITUDE`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sign {
    /// > 0.
    Positive,
    /// ≥ 0.
    NonNegative,
}

/// One field of a [`Fields`] struct: its name, the sign of its numbers and
/// the numbers themselves (one for a scalar, whose messages carry no
/// index).
#[derive(Debug)]
pub struct Field<'a, T> {
    /// The name, as in the struct, the scenario file, Python and C.
    pub name: &'static str,
    /// What sign each number must have.
    pub sign: Sign,
    /// The numbers.
    pub numbers: &'a mut [T],
    /// Whether it is a vector (`name[i]` in messages) or a scalar.
    pub vector: bool,
}

impl<'a, T> Field<'a, T> {
    /// A scalar field.
    pub fn scalar(name: &'static str, sign: Sign, x: &'a mut T) -> Self {
        Self {
            name,
            sign,
            numbers: core::slice::from_mut(x),
            vector: false,
        }
    }

    /// A vector field.
    pub fn vector<const N: usize>(
        name: &'static str,
        sign: Sign,
        v: &'a mut SVector<T, N>,
    ) -> Self {
        Self {
            name,
            sign,
            numbers: v.as_mut_slice(),
            vector: true,
        }
    }

    /// Its shape.
    pub fn shape(&self) -> Shape {
        Shape {
            len: self.numbers.len(),
            vector: self.vector,
        }
    }
}

/// Why [`Fields::set`] refused a field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetError {
    /// No field has that name.
    Unknown,
    /// The field is not of the given shape: it is this one.
    Shape(Shape),
}

/// What a field holds: `len` numbers, as a vector or (one) as a scalar.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shape {
    /// How many numbers.
    pub len: usize,
    /// A vector (a list in a file or a dict) or a scalar (a number).
    pub vector: bool,
}

/// A configuration struct of named fields of numbers (a controller's gains
/// or boxes), listed once by [`Fields::visit`]: the check of every number
/// ([`Fields::check`]), the keys of a scenario file's table and of a Python
/// dict ([`Fields::shape`], [`Fields::set`]) and the names of the C ABI's
/// messages all read that list.
pub trait Fields<T: Real>: Copy {
    /// The section its errors name.
    const SECTION: Section;

    /// Calls `f` on every field, in declaration order.
    fn visit(&mut self, f: &mut dyn FnMut(Field<'_, T>));

    /// The first field whose number is not finite, above [`MAX_MAGNITUDE`]
    /// or of the wrong sign, named with its component.
    fn check(&self) -> Result<(), ConfigError<T>> {
        let check = Check(Self::SECTION);
        let mut first = Ok(());
        self.clone_visit(&mut |field| {
            if first.is_err() {
                return;
            }
            let rule = match field.sign {
                Sign::Positive => positive_rule,
                Sign::NonNegative => non_negative_rule,
            };
            first = if field.vector {
                check.each(field.name, field.numbers, rule)
            } else {
                field
                    .numbers
                    .iter()
                    .try_for_each(|x| check.at(field.name, None, *x, rule))
            };
        });
        first
    }

    /// The shape of the field `name`, if there is one.
    fn shape(&self, name: &str) -> Option<Shape> {
        let mut found = None;
        self.clone_visit(&mut |field| {
            if field.name == name {
                found = Some(field.shape());
            }
        });
        found
    }

    /// The field `name` set to `numbers`, given as a vector or a scalar:
    /// refused unless the field is of that shape.
    fn set(&mut self, name: &str, numbers: &[T], vector: bool) -> Result<(), SetError> {
        let mut result = Err(SetError::Unknown);
        self.visit(&mut |field| {
            if field.name != name {
                return;
            }
            let given = Shape {
                len: numbers.len(),
                vector,
            };
            result = if field.shape() == given {
                field.numbers.copy_from_slice(numbers);
                Ok(())
            } else {
                Err(SetError::Shape(field.shape()))
            };
        });
        result
    }

    /// Calls `f` on every field of a copy: the names and numbers to read.
    fn clone_visit(&self, f: &mut dyn FnMut(Field<'_, T>)) {
        let mut copy = *self;
        copy.visit(f);
    }
}

fn positive_rule<T: Real>(v: T) -> Option<Problem> {
    (v <= T::zero()).then_some(Problem::NotPositive)
}

fn non_negative_rule<T: Real>(v: T) -> Option<Problem> {
    (v < T::zero()).then_some(Problem::Negative)
}
