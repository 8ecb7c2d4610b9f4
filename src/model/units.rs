//! The units the language knows: each a scale to SI and a dimension (shared by the syntax
//! stage's formatter and the semantic stage).

use crate::model::Dim;

/// Every unit name, with its SI scale and dimension.
pub const UNITS: &[(&str, f64, Dim)] = &[
    ("m", 1.0, Dim::LENGTH),
    ("cm", 1e-2, Dim::LENGTH),
    ("mm", 1e-3, Dim::LENGTH),
    ("kg", 1.0, Dim::MASS),
    ("g", 1e-3, Dim::MASS),
    ("N", 1.0, Dim::new(1, 1, -2)),
    ("Pa", 1.0, Dim::PRESSURE),
    ("kPa", 1e3, Dim::PRESSURE),
    ("MPa", 1e6, Dim::PRESSURE),
    ("GPa", 1e9, Dim::PRESSURE),
    ("s", 1.0, Dim::new(0, 0, 1)),
    ("ms", 1e-3, Dim::new(0, 0, 1)),
    ("%", 1e-2, Dim::NONE),
];

/// Scale and dimension of a unit name.
pub fn lookup(name: &str) -> Option<(f64, Dim)> {
    UNITS.iter().find(|(n, _, _)| *n == name).map(|(_, s, d)| (*s, *d))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_scale_to_si() {
        assert_eq!(lookup("mm"), Some((1e-3, Dim::LENGTH)));
        assert_eq!(lookup("MPa"), Some((1e6, Dim::PRESSURE)));
        assert_eq!(lookup("furlong"), None);
    }
}
