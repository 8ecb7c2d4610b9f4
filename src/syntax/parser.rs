//! Text → AST. Runs the pest grammar (`grammar/softbot.pest`), turns pest's pairs into the
//! [`ast`](super::ast) with spans, and turns pest's errors into diagnostics in a user's words.
//!
//! Guards against hostile input come first: a size limit and a nesting-depth limit are
//! checked before pest runs, so no input can exhaust the stack. After a syntax error the
//! parser resumes at the next top-level item, so one run reports every broken item.

use std::collections::BTreeSet;
use std::sync::LazyLock;

use pest::error::InputLocation;
use pest::iterators::{Pair, Pairs};
use pest::pratt_parser::{Assoc, Op, PrattParser};
use pest::Parser;

use super::ast::*;
use crate::diagnostic::{Error, ErrorKind, Span};

#[derive(pest_derive::Parser)]
#[grammar = "../grammar/softbot.pest"]
struct Grammar;

/// The largest spec accepted, in bytes.
pub const MAX_SOURCE_BYTES: usize = 8 * 1024 * 1024;
/// The deepest nesting of `(` and `{` accepted.
pub const MAX_NESTING: usize = 64;
/// The most operators accepted in one expression.
pub const MAX_OPERATORS: usize = 512;
/// The deepest expression tree accepted (operators and parentheses together).
pub const MAX_EXPR_DEPTH: usize = 200;
/// Syntax errors reported before giving up on a file.
const MAX_SYNTAX_ERRORS: usize = 50;

static PRATT: LazyLock<PrattParser<Rule>> = LazyLock::new(|| {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg))
        .op(Op::infix(Rule::pow, Assoc::Right))
});

/// Parse a whole spec. Returns the items that parsed and every error found.
pub fn parse(source: &str) -> (File, Vec<Error>) {
    parse_at(source, 0)
}

/// Parse a spec whose spans start at byte `base` (an imported file: every source of a run has
/// its own range of offsets, so a span alone says which file it points into).
pub fn parse_at(source: &str, base: usize) -> (File, Vec<Error>) {
    let comments: Vec<Comment> =
        scan_comments(source).into_iter().map(|c| Comment { text: c.text, span: c.span.shift(base) }).collect();
    let whole = words(source);
    let mut errors = Vec::new();
    if source.len() > MAX_SOURCE_BYTES {
        errors.push(
            Error::new(
                ErrorKind::Limit,
                Span::new(0, 0),
                format!(
                    "this spec is {} bytes; softbot reads specs of at most {} bytes",
                    source.len(),
                    MAX_SOURCE_BYTES
                ),
            )
            .label("file too large")
            .hint("a spec describes a few segments: split generated data into smaller files"),
        );
        errors.iter_mut().for_each(|e| e.span = e.span.shift(base));
        return (File { items: vec![], dropped_names: whole, comments, complete: false }, errors);
    }
    if let Some(mut error) = check_nesting(source) {
        error.span = error.span.shift(base);
        return (File { items: vec![], dropped_names: whole, comments, complete: false }, vec![error]);
    }
    // Track the expected tokens (`;`, `}`, ...) for messages. The switch is process-global in
    // pest, so it is only ever turned on: toggling it would race with parses on other threads.
    pest::set_error_detail(true);
    let boundaries = item_boundaries(source);
    let mut items = Vec::new();
    let mut dropped = Vec::new();
    let mut out = Parsed { base, items: &mut items, dropped: &mut dropped };
    parse_range(source, 0, source.len(), &boundaries, &mut out, &mut errors);
    items.sort_by_key(|i: &Item| i.span().start);
    let mut dropped_names: Vec<String> =
        dropped.iter().flat_map(|s| words(&source[s.start - base..s.end - base])).collect();
    dropped_names.sort();
    dropped_names.dedup();
    let complete = errors.is_empty();
    (File { items, dropped_names, comments, complete }, errors)
}

/// Parse a lone expression (a `-D` value or a `--target` value).
pub fn parse_expr(source: &str) -> Result<Expr, Vec<Error>> {
    if source.len() > 4096 {
        return Err(vec![Error::new(ErrorKind::Limit, Span::new(0, 0), "value too long")]);
    }
    if let Some(error) = check_nesting(source) {
        return Err(vec![error]);
    }
    pest::set_error_detail(true);
    match Grammar::parse(Rule::expr_only, source) {
        Ok(mut pairs) => {
            let top = pairs.next().expect("expr_only has one pair");
            let expr = top.into_inner().next().expect("expr_only holds an expr");
            let mut b = Builder { offset: 0, errors: Vec::new() };
            let e = b.expr(expr);
            if b.errors.is_empty() {
                Ok(e)
            } else {
                Err(b.errors)
            }
        }
        Err(e) => Err(vec![syntax_error(source, 0, &e)]),
    }
}

/// What the recovering parser collects: the items that parsed and the ranges that did not.
struct Parsed<'a> {
    /// Where this source's offsets start (see [`parse_at`]).
    base: usize,
    items: &'a mut Vec<Item>,
    dropped: &'a mut Vec<Span>,
}

fn parse_range(
    source: &str,
    start: usize,
    end: usize,
    boundaries: &[usize],
    out: &mut Parsed<'_>,
    errors: &mut Vec<Error>,
) {
    if start >= end || source[start..end].trim().is_empty() {
        return;
    }
    if errors.len() >= MAX_SYNTAX_ERRORS {
        out.dropped.push(Span::new(start, end).shift(out.base));
        return;
    }
    match Grammar::parse(Rule::file, &source[start..end]) {
        Ok(mut pairs) => {
            let file = pairs.next().expect("file rule yields one pair");
            let mut b = Builder { offset: start + out.base, errors: Vec::new() };
            for pair in file.into_inner() {
                if pair.as_rule() != Rule::EOI {
                    out.items.push(b.item(pair));
                }
            }
            errors.append(&mut b.errors);
        }
        Err(e) => {
            let mut error = syntax_error(source, start, &e);
            let at = error.span.start;
            error.span = error.span.shift(out.base);
            errors.push(error);
            // Resume: what precedes the broken item, then what follows it.
            let before = boundaries.iter().rev().find(|b| **b > start && **b <= at).copied();
            let after = boundaries.iter().find(|b| **b > at && **b < end).copied();
            out.dropped.push(Span::new(before.unwrap_or(start), after.unwrap_or(end)).shift(out.base));
            if let Some(b0) = before {
                parse_range(source, start, b0, boundaries, out, errors);
            }
            if let Some(b1) = after {
                parse_range(source, b1, end, boundaries, out, errors);
            }
        }
    }
}

/// Byte offsets of lines that start a top-level item (`material`, `param`, `segment`, `body`,
/// `use`, `import`, `defaults`).
fn item_boundaries(source: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let mut line_start = 0;
    for line in source.split_inclusive('\n') {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        for kw in ["material", "param", "segment", "body", "use", "import", "defaults"] {
            if let Some(rest) = trimmed.strip_prefix(kw) {
                // `material M {` starts an item; `material = M;` inside a segment does not.
                let next = rest.trim_start_matches([' ', '\t']);
                let starts = match kw {
                    "import" => next.starts_with('"'),
                    "defaults" => next.starts_with('{'),
                    _ => {
                        rest.starts_with([' ', '\t']) && next.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
                    }
                };
                if starts {
                    out.push(line_start + indent);
                }
            }
        }
        // A misspelt item keyword at the start of a line (`parm L = ...`) starts an item too,
        // so recovery drops that item alone, not the one before it.
        if indent == 0 && !out.last().is_some_and(|b| *b == line_start) {
            let word: String = trimmed.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect();
            let rest = &trimmed[word.len()..];
            if !word.is_empty()
                && rest.starts_with([' ', '\t'])
                && crate::diagnostic::did_you_mean(
                    &word,
                    ["material", "param", "segment", "body", "import", "use", "defaults"],
                )
                .is_some()
            {
                out.push(line_start);
            }
        }
        line_start += line.len();
    }
    out
}

/// Reject nesting deeper than [`MAX_NESTING`] before pest recurses into it.
fn check_nesting(source: &str) -> Option<Error> {
    let mut depth = 0usize;
    let mut in_comment = false;
    let mut in_string = false;
    for (i, b) in source.bytes().enumerate() {
        match b {
            b'\n' => {
                in_comment = false;
                in_string = false;
            }
            _ if in_comment => {}
            b'"' => in_string = !in_string,
            _ if in_string => {}
            b'/' if source.as_bytes().get(i + 1) == Some(&b'/') => in_comment = true,
            b'(' | b'{' => {
                depth += 1;
                if depth > MAX_NESTING {
                    return Some(
                        Error::new(
                            ErrorKind::Limit,
                            Span::new(i, i + 1),
                            format!("brackets nested more than {MAX_NESTING} deep"),
                        )
                        .label("too deep")
                        .hint("name a part of the expression with `param` or `let`"),
                    );
                }
            }
            b')' | b'}' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    None
}

/// Every `//` comment, in order (a `//` inside a quoted import path does not start one).
pub fn scan_comments(source: &str) -> Vec<Comment> {
    let mut out = Vec::new();
    let mut offset = 0;
    for line in source.split_inclusive('\n') {
        if let Some(i) = comment_start(line) {
            let text = line[i..].trim_end_matches(['\n', '\r']).trim_end();
            out.push(Comment { text: text.to_string(), span: Span::new(offset + i, offset + i + text.len()) });
        }
        offset += line.len();
    }
    out
}

/// The identifiers in a piece of text (comments included: they cost nothing here).
fn words(text: &str) -> Vec<String> {
    let mut out: Vec<String> = text
        .split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .filter(|w| w.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_'))
        .map(str::to_string)
        .collect();
    out.sort();
    out.dedup();
    out
}

/// Where a `//` comment starts on one line, outside double quotes.
fn comment_start(line: &str) -> Option<usize> {
    let mut quoted = false;
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'/' if !quoted && bytes.get(i + 1) == Some(&b'/') => return Some(i),
            _ => {}
        }
    }
    None
}

// ---- syntax errors in words -----------------------------------------------------------------

fn rule_words(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::EOI => "end of file",
        Rule::item | Rule::material | Rule::param | Rule::segment | Rule::body | Rule::defaults => {
            "`material`, `param`, `segment`, `body`, `import`, `use` or `defaults`"
        }
        Rule::import | Rule::kw_import => "`import`",
        Rule::use_item | Rule::kw_use => "`use`",
        Rule::kw_defaults => "`defaults`",
        Rule::kw_from => "`from`",
        Rule::with_block | Rule::kw_with => "`with { ... }`",
        Rule::string | Rule::string_text => "a file name in double quotes",
        Rule::free_setting => "a setting (`name = value;`)",
        Rule::kw_material => "`material`",
        Rule::kw_param => "`param`",
        Rule::kw_segment => "`segment`",
        Rule::kw_body => "`body`",
        Rule::ident | Rule::quantity => "a name",
        Rule::setting => "a setting (`name = value;`)",
        Rule::copies | Rule::kw_segments => "`segments = ...;`",
        Rule::copy | Rule::copy_count => "a segment (`middle`, `4 * middle`)",
        Rule::copy_with => "`with { PARAM = value; }`",
        Rule::copy_as | Rule::kw_as => "`as NAME`",
        Rule::statement
        | Rule::symmetry
        | Rule::let_stmt
        | Rule::prism
        | Rule::wall
        | Rule::constraint
        | Rule::target
        | Rule::kw_symmetry
        | Rule::kw_let
        | Rule::kw_prism
        | Rule::kw_wall
        | Rule::kw_constraint
        | Rule::kw_target => "a statement (`prism`, `let`, `wall`, `constraint`, `target`, ...)",
        Rule::field => "a prism field (`h = ...;`)",
        Rule::sign => "the prism's sign, `+` (material) or `-` (void)",
        Rule::parent | Rule::kw_in => "`in PARENT`",
        Rule::open | Rule::kw_open => "`open x`",
        Rule::foot | Rule::kw_foot => "`foot`",
        Rule::wall_side => "a wall side (`top >= 3mm`)",
        Rule::relation => "`>=`, `<=` or `==`",
        Rule::weight | Rule::kw_weight => "`weight`",
        Rule::tolerance | Rule::kw_tolerance => "`tolerance`",
        Rule::free | Rule::kw_free => "`free MIN..MAX`",
        Rule::kw_start => "`start`",
        Rule::expr
        | Rule::expr_only
        | Rule::primary
        | Rule::group
        | Rule::call
        | Rule::path
        | Rule::quantity_literal
        | Rule::number
        | Rule::neg
        | Rule::prefix => "an expression",
        Rule::infix | Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::pow => "an operator",
        Rule::unit | Rule::unit_first | Rule::unit_next | Rule::unit_atom | Rule::known_unit => "a unit",
        Rule::unit_exp | Rule::unit_int => "an integer exponent",
        _ => return None,
    })
}

fn describe_found(source: &str, at: usize) -> String {
    let rest = &source[at.min(source.len())..];
    let Some(c) = rest.chars().next() else {
        return "the end of the file".to_string();
    };
    if c.is_alphanumeric() || c == '_' {
        let word: String = rest.chars().take_while(|c| c.is_alphanumeric() || *c == '_' || *c == '.').collect();
        format!("`{word}`")
    } else if c.is_control() {
        format!("the character {:?}", c)
    } else {
        format!("`{c}`")
    }
}

fn syntax_error(source: &str, offset: usize, e: &pest::error::Error<Rule>) -> Error {
    let local = match e.location {
        InputLocation::Pos(p) => p,
        InputLocation::Span((s, _)) => s,
    };
    let at = offset + local;
    let mut expected: BTreeSet<String> = BTreeSet::new();
    if let pest::error::ErrorVariant::ParsingError { positives, .. } = &e.variant {
        // In a body (where `segments` can start a statement), a target is a body's target,
        // not one of a segment's statements.
        let in_body = positives.contains(&Rule::kw_segments);
        expected.extend(positives.iter().filter_map(|r| match r {
            Rule::target | Rule::kw_target if in_body => Some("`target`".to_string()),
            r => rule_words(*r).map(str::to_string),
        }));
    }
    if let Some(attempts) = e.parse_attempts() {
        for token in attempts.expected_tokens() {
            // Literal tokens display as themselves; rule-based ones are named above.
            let token = token.to_string();
            if !["//", "_", "\u{FEFF}"].contains(&token.as_str())
                && !token.trim().is_empty()
                && !token.contains("..")
                && token != "BUILTIN_RULE"
                && !token.chars().all(|c| c.is_alphabetic())
            {
                expected.insert(format!("`{token}`"));
            }
        }
    }
    // Operator tokens are noise next to "an operator"/"an expression"; keep what a user needs.
    if expected.contains("an expression") || expected.contains("an operator") {
        expected.retain(|t| !matches!(t.as_str(), "`+`" | "`-`" | "`*`" | "`/`" | "`^`" | "`(`" | "`.`" | "`%`"));
    }
    let list: Vec<String> = expected.into_iter().collect();
    let wanted = match list.len() {
        0 => "`material`, `param`, `segment`, `body`, `import`, `use` or `defaults`".to_string(),
        1 => list[0].clone(),
        n => format!("{} or {}", list[..n - 1].join(", "), list[n - 1]),
    };
    let found = describe_found(source, at);
    if list.iter().any(|t| t == "`;`") {
        // A missing `;` is best shown right after the text it should end.
        let before = source[..at.min(source.len())].trim_end();
        let end = before.len();
        let last = before.chars().next_back().map_or(0, char::len_utf8);
        return Error::new(
            ErrorKind::Syntax,
            Span::new(end - last, end),
            format!("expected {wanted} after this, found {found}"),
        )
        .label(format!("expected {wanted} after this"))
        .hint("every setting, field and statement ends with `;`");
    }
    let char_len = source[at.min(source.len())..].chars().next().map_or(0, char::len_utf8);
    let e = Error::new(ErrorKind::Syntax, Span::new(at, at + char_len), format!("expected {wanted}, found {found}"))
        .label(format!("expected {wanted}"));
    // A misspelt keyword (`mould { ... }`, `prsim`): say which one.
    let word = found.trim_matches('`');
    match crate::diagnostic::did_you_mean(word, KEYWORDS) {
        Some(k) if word.chars().all(|c| c.is_alphanumeric() || c == '_') => e.hint(format!("did you mean `{k}`?")),
        _ => e,
    }
}

/// The words that start an item, a statement or a block.
const KEYWORDS: [&str; 15] = [
    "import",
    "use",
    "defaults",
    "material",
    "param",
    "segment",
    "body",
    "symmetry",
    "let",
    "prism",
    "wall",
    "constraint",
    "target",
    "anchor",
    "mold",
];

// ---- pairs → AST ----------------------------------------------------------------------

struct Builder {
    offset: usize,
    errors: Vec<Error>,
}

impl Builder {
    fn span(&self, pair: &Pair<Rule>) -> Span {
        let s = pair.as_span();
        Span::new(s.start() + self.offset, s.end() + self.offset)
    }

    fn ident(&self, pair: Pair<Rule>) -> Ident {
        debug_assert_eq!(pair.as_rule(), Rule::ident);
        Ident { name: pair.as_str().to_string(), span: self.span(&pair) }
    }

    fn item(&mut self, pair: Pair<Rule>) -> Item {
        let span = self.span(&pair);
        let rule = pair.as_rule();
        let mut inner = skip_keywords(pair.into_inner());
        match rule {
            Rule::material | Rule::body => {
                let name = self.ident(inner.next().expect("block name"));
                let mut settings = Vec::new();
                let mut molds = Vec::new();
                let mut targets = Vec::new();
                let mut copies = Vec::new();
                for p in inner {
                    match p.as_rule() {
                        Rule::mold => molds.push(self.mold(p)),
                        Rule::copies => copies.push(self.copies(p)),
                        Rule::target => {
                            if let Statement::Target(t) = self.statement(p) {
                                targets.push(t);
                            }
                        }
                        _ => settings.push(self.setting(p)),
                    }
                }
                let block = Block { name, settings, molds, targets, copies, span };
                if rule == Rule::material {
                    Item::Material(block)
                } else {
                    Item::Body(block)
                }
            }
            Rule::param => {
                let name = self.ident(inner.next().expect("param name"));
                let value = self.expr(inner.next().expect("param value"));
                Item::Param(Param { name, value, span })
            }
            Rule::segment => {
                let name = self.ident(inner.next().expect("segment name"));
                let statements = inner.map(|p| self.statement(p)).collect();
                Item::Segment(Segment { name, statements, span })
            }
            Rule::import => {
                let path = self.path_lit(inner.next().expect("import path"));
                Item::Import(Import { path, span })
            }
            Rule::use_item => {
                let name = self.ident(inner.next().expect("used segment"));
                let path = self.path_lit(inner.next().expect("use path"));
                let with = inner.next().map(|w| {
                    let wspan = self.span(&w);
                    let statements = skip_keywords(w.into_inner()).map(|p| self.statement(p)).collect();
                    With { statements, span: wspan }
                });
                Item::Use(Use { name, path, with, span })
            }
            Rule::defaults => {
                let settings = inner.map(|p| self.setting(p)).collect();
                Item::Defaults(Defaults { settings, span })
            }
            other => unreachable!("not an item: {other:?}"),
        }
    }

    fn path_lit(&self, pair: Pair<Rule>) -> PathLit {
        debug_assert_eq!(pair.as_rule(), Rule::string);
        let span = self.span(&pair);
        let text = pair.into_inner().next().map_or(String::new(), |t| t.as_str().to_string());
        PathLit { text, span }
    }

    fn setting(&mut self, pair: Pair<Rule>) -> Setting {
        let span = self.span(&pair);
        let mut inner = pair.into_inner();
        let key = self.ident(inner.next().expect("setting key"));
        let value = self.expr(inner.next().expect("setting value"));
        Setting { key, value, span }
    }

    /// A body's `segments = ...;` list.
    fn copies(&mut self, pair: Pair<Rule>) -> CopyList {
        let span = self.span(&pair);
        let copies = skip_keywords(pair.into_inner())
            .map(|c| {
                let span = self.span(&c);
                let mut count = None;
                let mut segment = None;
                let mut overrides = Vec::new();
                let mut name = None;
                for p in c.into_inner() {
                    match p.as_rule() {
                        Rule::copy_count => count = Some((p.as_str().to_string(), self.span(&p))),
                        Rule::ident => segment = Some(self.ident(p)),
                        Rule::copy_as => name = skip_keywords(p.into_inner()).next().map(|n| self.ident(n)),
                        _ => overrides = skip_keywords(p.into_inner()).map(|s| self.setting(s)).collect(),
                    }
                }
                Copy { count, segment: segment.expect("copy segment"), overrides, name, span }
            })
            .collect();
        CopyList { copies, span }
    }

    fn mold(&mut self, pair: Pair<Rule>) -> Mold {
        let span = self.span(&pair);
        let settings = skip_keywords(pair.into_inner()).map(|p| self.setting(p)).collect();
        Mold { settings, span }
    }

    fn statement(&mut self, pair: Pair<Rule>) -> Statement {
        let span = self.span(&pair);
        match pair.as_rule() {
            Rule::setting => Statement::Setting(self.setting(pair)),
            Rule::free_setting => {
                let mut inner = pair.into_inner();
                let name = self.ident(inner.next().expect("setting key"));
                let value = self.value(inner.next().expect("free value"));
                Statement::FreeSetting(Let { name, value, span })
            }
            Rule::mold => Statement::Mold(self.mold(pair)),
            Rule::anchor => {
                let mut inner = skip_keywords(pair.into_inner());
                let name = self.ident(inner.next().expect("anchor name"));
                let settings = inner.map(|p| self.setting(p)).collect();
                Statement::Anchor(Anchor { name, settings, span })
            }
            Rule::symmetry => {
                let planes = skip_keywords(pair.into_inner()).map(|p| self.ident(p)).collect();
                Statement::Symmetry { planes, span }
            }
            Rule::let_stmt => {
                let mut inner = skip_keywords(pair.into_inner());
                let name = self.ident(inner.next().expect("let name"));
                let value = self.value(inner.next().expect("let value"));
                Statement::Let(Let { name, value, span })
            }
            Rule::prism => Statement::Prism(self.prism(pair)),
            Rule::wall => {
                let mut inner = skip_keywords(pair.into_inner());
                let void = self.ident(inner.next().expect("wall void"));
                let min = self.expr(inner.next().expect("wall min"));
                let sides = inner
                    .map(|p| {
                        let span = self.span(&p);
                        let mut i = p.into_inner();
                        let side = self.ident(i.next().expect("side"));
                        let min = self.expr(i.next().expect("side min"));
                        WallSide { side, min, span }
                    })
                    .collect();
                Statement::Wall(Wall { void, min, sides, span })
            }
            Rule::constraint => {
                let mut inner = skip_keywords(pair.into_inner());
                let lhs = self.expr(inner.next().expect("lhs"));
                let relation = match inner.next().expect("relation").as_str() {
                    ">=" => Relation::Ge,
                    "<=" => Relation::Le,
                    _ => Relation::Eq,
                };
                let rhs = self.expr(inner.next().expect("rhs"));
                Statement::Constraint(Constraint { lhs, relation, rhs, span })
            }
            Rule::target => {
                let mut inner = skip_keywords(pair.into_inner());
                let q = inner.next().expect("quantity");
                let quantity = Ident { name: q.as_str().to_string(), span: self.span(&q) };
                let value = self.expr(inner.next().expect("target value"));
                let mut target = Target { quantity, value, weight: None, tolerance: None, span };
                for option in inner {
                    let rule = option.as_rule();
                    let e = self.expr(skip_keywords(option.into_inner()).next().expect("option value"));
                    let slot = if rule == Rule::weight { &mut target.weight } else { &mut target.tolerance };
                    if slot.is_some() {
                        self.errors.push(
                            Error::new(ErrorKind::Syntax, e.span, "this option is given twice")
                                .label("second value")
                                .hint("give `weight` and `tolerance` at most once each"),
                        );
                    }
                    *slot = Some(e);
                }
                Statement::Target(target)
            }
            other => unreachable!("not a statement: {other:?}"),
        }
    }

    fn prism(&mut self, pair: Pair<Rule>) -> Prism {
        let span = self.span(&pair);
        let mut inner = skip_keywords(pair.into_inner());
        let name = self.ident(inner.next().expect("prism name"));
        let sign_pair = inner.next().expect("sign");
        let sign = if sign_pair.as_str() == "+" { Sign::Plus } else { Sign::Minus };
        let sign_span = self.span(&sign_pair);
        let mut prism = Prism { name, sign, sign_span, parent: None, open: None, foot: None, fields: vec![], span };
        for p in inner {
            let pspan = self.span(&p);
            match p.as_rule() {
                Rule::parent => {
                    let id = self.ident(skip_keywords(p.into_inner()).next().expect("parent"));
                    if prism.parent.replace(id).is_some() {
                        self.dup_modifier(pspan, "in");
                    }
                }
                Rule::open => {
                    let id = self.ident(skip_keywords(p.into_inner()).next().expect("axis"));
                    if prism.open.replace(id).is_some() {
                        self.dup_modifier(pspan, "open");
                    }
                }
                Rule::foot => {
                    if prism.foot.replace(pspan).is_some() {
                        self.dup_modifier(pspan, "foot");
                    }
                }
                Rule::field => {
                    let mut i = p.into_inner();
                    let key = self.ident(i.next().expect("field key"));
                    let value = self.value(i.next().expect("field value"));
                    prism.fields.push(Field { key, value, span: pspan });
                }
                other => unreachable!("not in a prism: {other:?}"),
            }
        }
        prism
    }

    fn dup_modifier(&mut self, span: Span, what: &str) {
        self.errors.push(
            Error::new(ErrorKind::Syntax, span, format!("`{what}` is given twice for this prism")).label("again here"),
        );
    }

    fn value(&mut self, pair: Pair<Rule>) -> Value {
        if pair.as_rule() == Rule::free {
            let span = self.span(&pair);
            let mut inner = skip_keywords(pair.into_inner());
            let min = self.expr(inner.next().expect("min"));
            let max = self.expr(inner.next().expect("max"));
            let start = inner.next().map(|p| self.expr(p));
            Value::Free(Free { min, max, start, span })
        } else {
            Value::Fixed(self.expr(pair))
        }
    }

    fn expr(&mut self, pair: Pair<Rule>) -> Expr {
        debug_assert_eq!(pair.as_rule(), Rule::expr);
        let span = self.span(&pair);
        let operators = pair
            .clone()
            .into_inner()
            .filter(|p| matches!(p.as_rule(), Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::pow | Rule::neg))
            .count();
        if operators > MAX_OPERATORS {
            self.errors.push(
                Error::new(
                    ErrorKind::Limit,
                    span,
                    format!("this expression has {operators} operators; the limit is {MAX_OPERATORS}"),
                )
                .label("too long")
                .hint("name parts of it with `param` or `let`"),
            );
            return Expr { kind: ExprKind::Number { text: "0".into(), unit: None }, span };
        }
        let expr = self.pratt(pair.into_inner());
        if depth(&expr) > MAX_EXPR_DEPTH {
            self.errors.push(
                Error::new(
                    ErrorKind::Limit,
                    span,
                    format!("this expression is nested more than {MAX_EXPR_DEPTH} deep"),
                )
                .label("too deep")
                .hint("name parts of it with `param` or `let`"),
            );
            return Expr { kind: ExprKind::Number { text: "0".into(), unit: None }, span };
        }
        expr
    }

    fn pratt(&mut self, pairs: Pairs<Rule>) -> Expr {
        let offset = self.offset;
        // The closures need the builder mutably for nested expressions; collect their errors.
        let errors = std::cell::RefCell::new(Vec::new());
        let result = PRATT
            .map_primary(|p| {
                let mut sub = Builder { offset, errors: Vec::new() };
                let e = sub.primary(p);
                errors.borrow_mut().append(&mut sub.errors);
                e
            })
            .map_prefix(|op, rhs| {
                let span = Span::new(op.as_span().start() + offset, rhs.span.end);
                Expr { kind: ExprKind::Neg(Box::new(rhs)), span }
            })
            .map_infix(|lhs, op, rhs| {
                let op = match op.as_rule() {
                    Rule::add => BinOp::Add,
                    Rule::sub => BinOp::Sub,
                    Rule::mul => BinOp::Mul,
                    Rule::div => BinOp::Div,
                    _ => BinOp::Pow,
                };
                let span = lhs.span.to(rhs.span);
                Expr { kind: ExprKind::Binary(op, Box::new(lhs), Box::new(rhs)), span }
            })
            .parse(pairs);
        self.errors.append(&mut errors.into_inner());
        result
    }

    fn primary(&mut self, pair: Pair<Rule>) -> Expr {
        let span = self.span(&pair);
        match pair.as_rule() {
            Rule::group => {
                let inner = pair.into_inner().next().expect("group holds an expr");
                let mut e = self.expr(inner);
                e.span = span;
                e
            }
            Rule::call => {
                let mut inner = pair.into_inner();
                let func = self.ident(inner.next().expect("function name"));
                let args = inner.map(|p| self.expr(p)).collect();
                Expr { kind: ExprKind::Call { func, args }, span }
            }
            Rule::path => {
                let parts = pair.into_inner().map(|p| self.ident(p)).collect();
                Expr { kind: ExprKind::Path(parts), span }
            }
            Rule::quantity_literal => {
                let mut inner = pair.into_inner();
                let number = inner.next().expect("number");
                let unit = inner.next().map(|u| self.unit(u));
                Expr { kind: ExprKind::Number { text: number.as_str().to_string(), unit }, span }
            }
            other => unreachable!("not a primary: {other:?}"),
        }
    }

    fn unit(&mut self, pair: Pair<Rule>) -> Unit {
        let span = self.span(&pair);
        let mut factors = Vec::new();
        let mut divide = false;
        for p in pair.into_inner() {
            match p.as_rule() {
                Rule::unit_op => divide = p.as_str().contains('/'),
                Rule::unit_first | Rule::unit_next => {
                    let mut i = p.into_inner();
                    let atom = i.next().expect("unit atom");
                    let name = Ident { name: atom.as_str().to_string(), span: self.span(&atom) };
                    let power = match i.next() {
                        Some(exp) => {
                            let text = exp.into_inner().next().expect("exponent").as_str();
                            text.parse::<i32>().unwrap_or(i32::MAX).clamp(-99, 99)
                        }
                        None => 1,
                    };
                    factors.push(UnitFactor { name, power, divide });
                }
                other => unreachable!("not in a unit: {other:?}"),
            }
        }
        Unit { factors, span }
    }
}

/// Keyword pairs carry no information beyond their position in the rule.
fn skip_keywords(pairs: Pairs<'_, Rule>) -> impl Iterator<Item = Pair<'_, Rule>> {
    pairs.filter(|p| {
        !matches!(
            p.as_rule(),
            Rule::kw_material
                | Rule::kw_param
                | Rule::kw_segment
                | Rule::kw_body
                | Rule::kw_symmetry
                | Rule::kw_let
                | Rule::kw_prism
                | Rule::kw_wall
                | Rule::kw_constraint
                | Rule::kw_target
                | Rule::kw_free
                | Rule::kw_start
                | Rule::kw_in
                | Rule::kw_open
                | Rule::kw_foot
                | Rule::kw_weight
                | Rule::kw_tolerance
                | Rule::kw_mold
                | Rule::kw_anchor
                | Rule::kw_import
                | Rule::kw_use
                | Rule::kw_from
                | Rule::kw_with
                | Rule::kw_defaults
                | Rule::kw_segments
                | Rule::kw_as
        )
    })
}

/// Depth of an expression tree, walking iteratively (the tree is not yet known to be shallow).
fn depth(expr: &Expr) -> usize {
    let mut max = 0;
    let mut stack = vec![(expr, 1usize)];
    while let Some((e, d)) = stack.pop() {
        max = max.max(d);
        match &e.kind {
            ExprKind::Number { .. } | ExprKind::Path(_) => {}
            ExprKind::Neg(a) => stack.push((a, d + 1)),
            ExprKind::Binary(_, a, b) => {
                stack.push((a, d + 1));
                stack.push((b, d + 1));
            }
            ExprKind::Call { args, .. } => stack.extend(args.iter().map(|a| (a, d + 1))),
        }
    }
    max
}
