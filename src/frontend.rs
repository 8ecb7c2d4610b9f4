//! The front end as one call: bytes of a spec (and `-D` overrides) → a model or diagnostics.
//! Used by every command of the CLI, by the tests and by the examples.

use crate::diagnostic::{Diagnostics, Error, ErrorKind, Span};
use crate::model::Model;
use crate::semantic::{self, Override};
use crate::syntax;

/// The result of checking a spec: the model (when valid) and every diagnostic, each set
/// paired with the source it points into (the spec, or the text of a `-D` argument).
#[derive(Debug)]
pub struct Checked {
    pub model: Option<Model>,
    pub diagnostics: Vec<Diagnostics>,
}

impl Checked {
    pub fn has_errors(&self) -> bool {
        self.model.is_none() || self.diagnostics.iter().any(Diagnostics::has_errors)
    }
    /// Render every diagnostic (plain text unless `color`).
    pub fn render(&self, color: bool) -> String {
        self.diagnostics.iter().map(|d| d.render(color)).collect()
    }
}

/// Decode a spec's bytes as UTF-8, or explain where it is not.
pub fn decode(name: &str, bytes: &[u8]) -> Result<String, Diagnostics> {
    match std::str::from_utf8(bytes) {
        Ok(text) => Ok(text.to_string()),
        Err(e) => {
            let at = e.valid_up_to();
            let lossy = String::from_utf8_lossy(bytes).into_owned();
            let len = lossy[at..].chars().next().map_or(0, char::len_utf8);
            let error = Error::new(ErrorKind::Syntax, Span::new(at, at + len), "this file is not UTF-8 text")
                .label(format!("invalid byte at offset {at}"))
                .hint("a .softbot spec is a UTF-8 text file; is this the right file?");
            Err(Diagnostics::new(name, lossy, vec![error]))
        }
    }
}

/// Parse and analyze `text` (named `name` in diagnostics) with `-D NAME=VALUE` overrides.
pub fn check(name: &str, text: &str, defines: &[String]) -> Checked {
    let (file, errors) = syntax::parse(text);
    check_parsed(name, text, &file, errors, defines)
}

/// [`check`] of a spec already parsed into `file` with `errors` (a batch parses once and
/// analyzes once per set of overrides).
pub fn check_parsed(
    name: &str,
    text: &str,
    file: &syntax::ast::File,
    errors: Vec<Error>,
    defines: &[String],
) -> Checked {
    let mut errors = errors;
    let mut diagnostics = Vec::new();
    let mut overrides = Vec::new();
    let mut bad_override = false;
    for d in defines {
        match semantic::parse_override(d) {
            Ok(o) => overrides.push(o),
            Err(errors) => {
                bad_override = true;
                diagnostics.push(Diagnostics::new(format!("-D {d}"), d.clone(), errors));
            }
        }
    }
    let analysis = semantic::analyze(file, &overrides);
    let syntax_failed = errors.iter().any(Error::is_error);
    errors.extend(analysis.errors);
    errors.sort_by_key(|e| (e.span.start, e.span.end));
    errors.dedup();
    if !errors.is_empty() {
        diagnostics.insert(0, Diagnostics::new(name, text.to_string(), errors));
    }
    for (i, e) in analysis.override_errors {
        let o: &Override = &overrides[i];
        diagnostics.push(Diagnostics::new(format!("-D {}", o.text), o.text.clone(), vec![e]));
    }
    let model = if syntax_failed || bad_override { None } else { analysis.model };
    Checked { model, diagnostics }
}
