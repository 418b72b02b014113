//! A scenario table that replaces fields of a core gains struct
//! (`[controller.pc]`, `[controller.bounds]`, `[controller.bsmc]`): its
//! keys and shapes are the struct's own ([`Fields`]), read as the file is
//! parsed so that a bad key or shape is reported with its path, in serde's
//! words (`unknown field`, `invalid length`, `invalid type`).

use std::fmt;
use std::marker::PhantomData;

use quadsmc_core::{Fields, Shape};
use serde::de::{self, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::Deserialize;

/// The given fields of a `G`, in file order, each with its numbers.
#[derive(Debug)]
pub(super) struct Overrides<G> {
    given: Vec<(String, Vec<f64>, bool)>,
    of: PhantomData<G>,
}

impl<G: Fields<f64>> Overrides<G> {
    /// `base` with the given fields in place of its own.
    pub(super) fn apply(&self, base: G) -> G {
        let mut g = base;
        for (name, numbers, vector) in &self.given {
            // Cannot fail: the name and shape were checked against a `G`
            // when the file was read, and every `G` has the same fields.
            let _ = g.set(name, numbers, *vector);
        }
        g
    }
}

impl<'de, G: Fields<f64> + Default> Deserialize<'de> for Overrides<G> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        deserializer.deserialize_map(TableVisitor(PhantomData))
    }
}

struct TableVisitor<G>(PhantomData<G>);

impl<'de, G: Fields<f64> + Default> Visitor<'de> for TableVisitor<G> {
    type Value = Overrides<G>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a table of gains")
    }

    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Self::Value, A::Error> {
        let fields = G::default();
        let names = names(&fields);
        let mut given = Vec::new();
        while let Some(key) = map.next_key::<String>()? {
            let seed = NumbersSeed {
                key: &key,
                shape: fields.shape(&key),
                names: &names,
            };
            let (numbers, vector) = map.next_value_seed(seed)?;
            given.push((key, numbers, vector));
        }
        Ok(Overrides {
            given,
            of: PhantomData,
        })
    }
}

/// The field names of `g`, in order.
fn names<G: Fields<f64>>(g: &G) -> Vec<&'static str> {
    let mut names = Vec::new();
    g.clone_visit(&mut |field| names.push(field.name));
    names
}

/// The value of one key: refused (with the key in the error's path) when
/// the struct has no such field or the value is not of its shape.
struct NumbersSeed<'a> {
    key: &'a str,
    shape: Option<Shape>,
    names: &'a [&'static str],
}

impl<'de> DeserializeSeed<'de> for NumbersSeed<'_> {
    type Value = (Vec<f64>, bool);

    fn deserialize<D: Deserializer<'de>>(self, deserializer: D) -> Result<Self::Value, D::Error> {
        let Some(shape) = self.shape else {
            return Err(de::Error::custom(format!(
                "unknown field `{}`, {}",
                self.key,
                expected(self.names)
            )));
        };
        if shape.vector {
            deserializer.deserialize_seq(VectorVisitor(shape.len))
        } else {
            f64::deserialize(deserializer).map(|x| (vec![x], false))
        }
    }
}

/// serde's words for the fields a struct has: `expected `a` or `b``,
/// `expected one of `a`, `b`, `c``.
fn expected(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
    match quoted.as_slice() {
        [] => "there are no fields".to_string(),
        [one] => format!("expected {one}"),
        [a, b] => format!("expected {a} or {b}"),
        many => format!("expected one of {}", many.join(", ")),
    }
}

/// A vector field's numbers: exactly `.0` of them.
struct VectorVisitor(usize);

impl<'de> Visitor<'de> for VectorVisitor {
    type Value = (Vec<f64>, bool);

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "an array of length {}", self.0)
    }

    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
        let mut numbers = Vec::with_capacity(self.0);
        while let Some(x) = seq.next_element::<f64>()? {
            if numbers.len() == self.0 {
                return Err(de::Error::invalid_length(self.0 + 1, &self));
            }
            numbers.push(x);
        }
        if numbers.len() != self.0 {
            return Err(de::Error::invalid_length(numbers.len(), &self));
        }
        Ok((numbers, true))
    }
}
