//! Targets of a segment or a body: each names a quantity of the table in `crate::model`
//! (`Quantity::info`), with a value of its dimension, a weight and a tolerance.

use super::*;

impl<'a> Checker<'a> {
    /// The targets of a segment or a body.
    pub(in crate::semantic) fn targets(&mut self, declared: &[&'a ast::Target]) -> Vec<model::Target> {
        let mut out: Vec<model::Target> = Vec::new();
        let mut seen: HashMap<Quantity, Span> = HashMap::new();
        for &t in declared {
            let Some(q) = Quantity::from_name(&t.quantity.name) else {
                let names: Vec<&str> = Quantity::ALL.iter().map(|q| q.name()).collect();
                let mut e =
                    Error::new(ErrorKind::Name, t.quantity.span, format!("unknown quantity `{}`", t.quantity.name))
                        .label("not a quantity");
                let dotted = t.quantity.name.replace('.', "_");
                e = match did_you_mean(&dotted, names.iter().copied()) {
                    Some(m) => {
                        e.hint(format!("did you mean `{}`?", Quantity::from_name(m).map_or(m, |q| q.info().spec_name)))
                    }
                    None => e.hint(format!("targets: {}", Quantity::spec_names())),
                };
                self.err(e);
                continue;
            };
            if let Some(first) = seen.insert(q, t.quantity.span) {
                self.err(
                    Error::new(ErrorKind::Name, t.quantity.span, format!("`{}` has two targets", t.quantity.name))
                        .label("second target")
                        .related(first, "first target"),
                );
                continue;
            }
            let Some(value) = self.lower_const(&t.value, q.dim(), &t.quantity.name) else {
                continue;
            };
            let weight = match &t.weight {
                None => 1.0,
                Some(w) => match self.lower_const(w, Dim::NONE, "weight") {
                    Some(v) if v >= 0.0 => v,
                    Some(v) => {
                        self.err(
                            Error::new(ErrorKind::Value, w.span, "a weight cannot be negative").label(format!("{v}")),
                        );
                        continue;
                    }
                    None => continue,
                },
            };
            let tolerance = match &t.tolerance {
                None => Tolerance::Relative(DEFAULT_TOLERANCE),
                Some(tol) => {
                    let Some(tt) = self.lower(tol) else { continue };
                    let v = tt.expr.as_const();
                    let tolerance = if tt.dim.is_none() {
                        v.map(Tolerance::Relative)
                    } else if tt.dim == q.dim() {
                        v.map(Tolerance::Absolute)
                    } else {
                        self.err(
                            Error::new(
                                ErrorKind::Dimension,
                                tol.span,
                                format!(
                                    "a tolerance is relative (`0.1%`) or {} like its target, not {}",
                                    q.dim().describe(),
                                    tt.dim.describe()
                                ),
                            )
                            .label(format!("this is {}", tt.dim.describe())),
                        );
                        continue;
                    };
                    match tolerance {
                        Some(Tolerance::Relative(r) | Tolerance::Absolute(r)) if r > 0.0 => tolerance.expect("matched"),
                        Some(_) => {
                            self.err(
                                Error::new(ErrorKind::Value, tol.span, "a tolerance must be positive")
                                    .label("not positive"),
                            );
                            continue;
                        }
                        None => {
                            self.err(
                                Error::new(ErrorKind::Value, tol.span, "a tolerance must be a fixed value")
                                    .label("depends on a free variable"),
                            );
                            continue;
                        }
                    }
                }
            };
            if value == 0.0 && matches!(tolerance, Tolerance::Relative(_)) {
                self.err(
                    Error::new(ErrorKind::Value, t.value.span, "a relative error is undefined for a zero target")
                        .label("target is zero")
                        .hint(format!("give an absolute tolerance, e.g. `tolerance 0.01 {}`", q.dim().example_unit())),
                );
                continue;
            }
            out.push(model::Target { quantity: q, value, weight, tolerance, span: t.span });
        }
        out
    }
}
