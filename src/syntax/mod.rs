//! Syntax: `.softbot` text → [`ast::File`] with spans, and back to canonical text
//! ([`format`], the `softbot fmt` command).

pub mod ast;
mod format;
mod parser;

pub use format::{format, format_expr};
pub use parser::{parse, parse_at, parse_expr, scan_comments, MAX_NESTING, MAX_SOURCE_BYTES};
