//! Physical dimensions as integer exponents of length, mass and time.

use std::fmt;

use serde::{Deserialize, Serialize};

/// m^length · kg^mass · s^time
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub struct Dim {
    pub length: i8,
    pub mass: i8,
    pub time: i8,
}

// Checked arithmetic on exponents returns Option, so the operator traits do not fit.
#[allow(clippy::should_implement_trait)]
impl Dim {
    pub const NONE: Dim = Dim::new(0, 0, 0);
    pub const LENGTH: Dim = Dim::new(1, 0, 0);
    pub const MASS: Dim = Dim::new(0, 1, 0);
    pub const DENSITY: Dim = Dim::new(-3, 1, 0);
    pub const PRESSURE: Dim = Dim::new(-1, 1, -2);
    /// N/m
    pub const STIFFNESS: Dim = Dim::new(0, 1, -2);
    /// N·m per radian
    pub const BENDING_STIFFNESS: Dim = Dim::new(2, 1, -2);
    /// kg·m²
    pub const INERTIA: Dim = Dim::new(2, 1, 0);

    pub const fn new(length: i8, mass: i8, time: i8) -> Dim {
        Dim { length, mass, time }
    }

    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }

    /// Exponents added, or `None` on overflow.
    pub fn mul(self, o: Dim) -> Option<Dim> {
        Some(Dim::new(
            self.length.checked_add(o.length)?,
            self.mass.checked_add(o.mass)?,
            self.time.checked_add(o.time)?,
        ))
    }

    pub fn div(self, o: Dim) -> Option<Dim> {
        Some(Dim::new(
            self.length.checked_sub(o.length)?,
            self.mass.checked_sub(o.mass)?,
            self.time.checked_sub(o.time)?,
        ))
    }

    pub fn powi(self, n: i64) -> Option<Dim> {
        let f = |e: i8| i8::try_from(i64::from(e).checked_mul(n)?).ok();
        Some(Dim::new(f(self.length)?, f(self.mass)?, f(self.time)?))
    }

    /// Half the exponents, if all are even (the dimension of a square root).
    pub fn sqrt(self) -> Option<Dim> {
        let h = |e: i8| (e % 2 == 0).then_some(e / 2);
        Some(Dim::new(h(self.length)?, h(self.mass)?, h(self.time)?))
    }

    /// The kind of quantity, in words ("a length", "a density", ...).
    pub fn describe(self) -> String {
        match self.well_known() {
            Some((words, _)) => words.to_string(),
            None => format!("a quantity in {self}"),
        }
    }

    /// A unit a user would write for this dimension.
    pub fn example_unit(self) -> String {
        match self.well_known() {
            Some((_, unit)) => unit.to_string(),
            None => self.to_string(),
        }
    }

    fn well_known(self) -> Option<(&'static str, &'static str)> {
        Some(match (self.length, self.mass, self.time) {
            (0, 0, 0) => ("a plain number", ""),
            (1, 0, 0) => ("a length", "mm"),
            (2, 0, 0) => ("an area", "mm^2"),
            (3, 0, 0) => ("a volume", "mm^3"),
            (0, 1, 0) => ("a mass", "g"),
            (-3, 1, 0) => ("a density", "kg/m^3"),
            (-1, 1, -2) => ("a pressure or modulus", "MPa"),
            (0, 1, -2) => ("a stiffness", "N/m"),
            (2, 1, -2) => ("a bending stiffness", "N m"),
            (2, 1, 0) => ("a moment of inertia", "kg m^2"),
            (1, 1, -2) => ("a force", "N"),
            _ => return None,
        })
    }
}

impl fmt::Display for Dim {
    /// SI base units: `kg m^-3`, `m`, `1`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut parts = Vec::new();
        for (name, e) in [("kg", self.mass), ("m", self.length), ("s", self.time)] {
            match e {
                0 => {}
                1 => parts.push(name.to_string()),
                e => parts.push(format!("{name}^{e}")),
            }
        }
        if parts.is_empty() {
            f.write_str("1")
        } else {
            f.write_str(&parts.join(" "))
        }
    }
}
