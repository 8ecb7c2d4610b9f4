//! report.html: the design to look at, drawn from report.json alone (so `softbot report
//! report.json` redraws an old run as `softbot compile` drew it). One self-contained file —
//! inline SVG and one style sheet, no script, no network, no external file — with light,
//! dark and print styles: per segment three orthographic views to scale and an isometric
//! view, the target table in the paper's Table 2 layout, the design variables within their
//! bounds, the active constraints and the advice in words, the FEA check; per body its
//! drawings; per mold the assembly, each part, the silicone and the casting steps; the run.
//!
//! - [`data`]: report.json as the page reads it;
//! - [`svg`]: figures, panels to scale, dimension lines;
//! - [`views`]: the orthographic and isometric drawings;
//! - [`plots`]: the variables' bars, the mesh convergence, the FEA loop;
//! - [`molds`]: the mold drawings;
//! - [`page`]: the sections and tables.

pub mod data;
pub mod molds;
pub mod page;
pub mod plots;
pub mod svg;
pub mod views;

/// The page of a report.json's text; an error says where the text is not a report.
pub fn page_from_json(text: &str) -> Result<String, serde_json::Error> {
    let report: data::Report = serde_json::from_str(text)?;
    Ok(page::page(&report))
}

/// Read report.json's `text` (named `name` in diagnostics) and draw its page; a text that is
/// not a report is a diagnostic pointing at the line and column serde_json stopped at.
pub fn page_from_file(name: &str, text: &str) -> Result<String, crate::diagnostic::Diagnostics> {
    page_from_json(text).map_err(|e| {
        let offset = offset(text, e.line(), e.column());
        let end = text[offset..].chars().next().map_or(offset, |c| offset + c.len_utf8());
        let error = crate::diagnostic::Error::new(
            crate::diagnostic::ErrorKind::Input,
            crate::diagnostic::Span::new(offset, end),
            format!("this is not a softbot report.json: {e}"),
        )
        .label("here")
        .hint("give the report.json that `softbot compile`, `verify` or `mold` wrote (docs/report.md)");
        crate::diagnostic::Diagnostics::new(name, text.to_string(), vec![error])
    })
}

/// The byte offset of 1-based `line` and `column` (serde_json's count of bytes) in `text`,
/// clamped to the text and to a character boundary.
fn offset(text: &str, line: usize, column: usize) -> usize {
    let start: usize = text.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum();
    let mut at = (start + column.saturating_sub(1)).min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

/// The style sheet: light by default, dark with `prefers-color-scheme`, plain for print.
pub const CSS: &str = r#"
:root{--bg:#fff;--fg:#1b1f24;--muted:#5b6470;--rule:#d0d5dc;--mat:#c9d3df;--mat2:#b5c2d1;--mat3:#9fb0c4;--foot:#d9cfb8;--void:#8a2be2;--accent:#0b63c5;--ok:#137333;--bad:#b3261e;--warn:#b3261e;--com:#c2185b;--anchor:#e07000;--sprue:#1e6fd9;--vent:#1d8f4e;--hole:#e07000;--band:rgba(11,99,197,.12)}
@media (prefers-color-scheme:dark){:root{--bg:#15181c;--fg:#e6e9ed;--muted:#a3abb5;--rule:#3a414a;--mat:#3b4a5c;--mat2:#4b5d73;--mat3:#2e3b4a;--foot:#5a523f;--void:#c79bff;--accent:#7fb5ff;--ok:#6fd08c;--bad:#ff8a80;--warn:#ff8a80;--com:#ff6fa8;--anchor:#ffb060;--sprue:#7fb5ff;--vent:#6fd08c;--hole:#ffb060;--band:rgba(127,181,255,.15)}}
*{box-sizing:border-box}
body{margin:0;background:var(--bg);color:var(--fg);font:15px/1.45 system-ui,-apple-system,"Segoe UI",Roboto,"DejaVu Sans",sans-serif}
main{max-width:960px;margin:0 auto;padding:16px 20px 48px}
h1{font-size:1.6em;margin:.4em 0}h2{font-size:1.3em;border-bottom:1px solid var(--rule);padding-bottom:4px;margin-top:2em}h3{font-size:1.05em;margin:1.4em 0 .4em}
code{font-family:ui-monospace,"DejaVu Sans Mono",monospace;font-size:.92em}.hash{word-break:break-all}
table{border-collapse:collapse;margin:.8em 0;width:100%;font-variant-numeric:tabular-nums}caption{text-align:left;font-weight:600;padding:4px 0}
th,td{border-bottom:1px solid var(--rule);padding:3px 8px;text-align:left;vertical-align:top}td{text-align:right}thead th{text-align:right}thead th:first-child{text-align:left}
.ok{color:var(--ok);font-weight:600}.bad{color:var(--bad);font-weight:600}.warn{color:var(--warn)}
figure{margin:1em 0;break-inside:avoid}figcaption{color:var(--muted);font-size:.9em}
svg{max-width:100%;height:auto;display:block}
svg text{fill:var(--fg);font-size:11px;font-family:system-ui,"DejaVu Sans",sans-serif}
svg .viewname{font-weight:600;font-size:12px}svg .axis{fill:var(--muted)}svg .label.warn{fill:var(--warn)}svg .dimtext{font-size:10.5px}
.prism{fill:var(--mat);fill-opacity:.55;stroke:var(--fg);stroke-width:1}.prism.foot{fill:var(--foot)}
.void{fill:none;stroke:var(--void);stroke-width:1.2;stroke-dasharray:4 3}
.centroid{stroke:var(--muted);stroke-width:.8;fill:none}.dim,.leader,.tick{stroke:var(--muted);stroke-width:.8}.arrow{fill:var(--muted)}.grid{stroke:var(--rule);stroke-width:.6}
.com circle{fill:none;stroke:var(--com);stroke-width:1.6}.com path{stroke:var(--com);stroke-width:1.2}
.anchor circle{fill:var(--anchor)}.anchor path{fill:none;stroke:var(--anchor);stroke-width:1.2}.spring{stroke:var(--anchor);stroke-width:.8;stroke-dasharray:2 2}
.face-x{fill:var(--mat2);stroke:var(--fg);stroke-width:.6}.face-y{fill:var(--mat);stroke:var(--fg);stroke-width:.6}.face-z{fill:var(--mat3);stroke:var(--fg);stroke-width:.6}.void-edge{fill:none;stroke:var(--void);stroke-width:.8;stroke-dasharray:3 2}
.track{fill:var(--rule)}.mark{fill:var(--accent)}.mark.at-bound{fill:var(--bad)}
.frame{fill:none;stroke:var(--muted)}.curve{fill:none;stroke:var(--accent);stroke-width:1.6}.curve.model{stroke-dasharray:5 3}.point{fill:var(--accent)}.band{fill:var(--band)}
line.series{stroke:var(--void);stroke-dasharray:6 3}line.junction{stroke:var(--ok);stroke-dasharray:2 2}line.target{stroke:var(--com)}
.block{fill:none;stroke:var(--fg);stroke-width:1.2}.half{fill:var(--rule);fill-opacity:.5;stroke:var(--fg)}.core{fill:var(--sprue);fill-opacity:.25;stroke:var(--sprue)}
.cast{fill:var(--mat);fill-opacity:.7;stroke:var(--fg);stroke-width:.6}.sprue{fill:var(--sprue);fill-opacity:.6}.vent{fill:var(--vent);fill-opacity:.6}.key{fill:none;stroke:var(--muted)}.printhole{fill:var(--hole)}
.parting{stroke:var(--bad);stroke-width:1;stroke-dasharray:8 3 2 3}
nav ul{columns:2;padding-left:1.2em}ul.notes li,ul.constraints li{margin:.2em 0}
@media print{:root{--bg:#fff;--fg:#000;--muted:#333;--rule:#999;--mat:#d5dde7;--mat2:#b5c2d1;--mat3:#9fb0c4;--foot:#e6dcc4;--void:#6a1bb2;--accent:#0b63c5;--ok:#137333;--bad:#b3261e;--warn:#b3261e;--com:#c2185b;--anchor:#c05a00;--sprue:#1e6fd9;--vent:#1d8f4e;--hole:#c05a00;--band:rgba(11,99,197,.12)}main{max-width:none;padding:0}a{color:inherit;text-decoration:none}nav{display:none}section{break-before:auto}h2{break-after:avoid}table{break-inside:avoid}}
"#;
