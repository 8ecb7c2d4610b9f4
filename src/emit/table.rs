//! The Table-2-style text `compile` and `eval` print: target, achieved and relative error per
//! quantity, the paper's mean error, constraint status and the solved prisms in mm.

use std::fmt::Write;

use super::report::{CopyReport, Report, SegmentReport, Targets};
use crate::model::{Dim, Quantity};

/// A value in the unit a designer reads for its quantity (its row's [`DisplayUnit`](crate::model::DisplayUnit)).
pub fn show(q: Quantity, v: f64) -> String {
    crate::numbers::quantity(v, &q.info().display)
}

/// "mass … g, com (…) mm, principal inertia […] kg m^2", for a segment or a body.
fn mass_line(mass: f64, com: &[f64; 3], principal: &[f64; 3]) -> String {
    format!(
        "mass {} g, com ({}, {}, {}) mm, principal inertia [{}, {}, {}] kg m^2",
        crate::numbers::fixed(mass * 1e3, 4),
        crate::numbers::fixed(com[0] * 1e3, 3),
        crate::numbers::fixed(com[1] * 1e3, 3),
        crate::numbers::fixed(com[2] * 1e3, 3),
        crate::numbers::exponent(principal[0], 4),
        crate::numbers::exponent(principal[1], 4),
        crate::numbers::exponent(principal[2], 4)
    )
}

/// A mixed body's copies, runs of one segment counted: `head, 4 × middle, tail`.
fn copy_runs(copies: &[CopyReport]) -> String {
    let mut runs: Vec<(usize, &str)> = Vec::new();
    for c in copies {
        match runs.last_mut() {
            Some((n, s)) if *s == c.segment => *n += 1,
            _ => runs.push((1, &c.segment)),
        }
    }
    let runs: Vec<String> =
        runs.iter().map(|(n, s)| if *n == 1 { s.to_string() } else { format!("{n} × {s}") }).collect();
    runs.join(", ")
}

fn pct(e: f64) -> String {
    format!("{} %", crate::numbers::fixed(100.0 * e, 4))
}

/// Target, achieved, error and met, one row per target.
fn targets(out: &mut String, targets: &Targets) {
    let _ = writeln!(out, "  {:<10} {:>18} {:>18} {:>12}  met", "quantity", "target", "achieved", "error");
    for (name, t) in &targets.0 {
        let q = Quantity::from_name(name).expect("report names are quantity names");
        let achieved = t.achieved.map_or("undefined".to_string(), |a| show(q, a));
        let err = t.rel_error.map_or("-".to_string(), pct);
        let _ = writeln!(
            out,
            "  {:<10} {:>18} {:>18} {:>12}  {}",
            name,
            show(q, t.target),
            achieved,
            err,
            if t.met { "yes" } else { "NO" }
        );
    }
}

fn segment(out: &mut String, s: &SegmentReport, seconds: Option<f64>) {
    let _ = writeln!(
        out,
        "segment {} — {} (density {}, E {})",
        s.name,
        s.material.name,
        super::summary::si(s.material.density, Dim::DENSITY),
        super::summary::si(s.material.youngs_modulus, Dim::PRESSURE)
    );
    if let Some(solver) = &s.solver {
        let time = seconds.map(|t| format!(", {} ms", crate::numbers::fixed(t * 1e3, 1))).unwrap_or_default();
        let _ = writeln!(
            out,
            "  solved: {} starts ({} feasible), {} iterations, {} evaluations{time}",
            solver.starts, solver.feasible_starts, solver.iterations, solver.evaluations
        );
    } else {
        let _ = writeln!(out, "  evaluated at the spec's start point (not solved)");
    }
    targets(out, &s.targets);
    if let Some(m) = s.mean_rel_error {
        let _ = writeln!(out, "  mean relative error (the paper's metric): {}", pct(m));
    }
    if let Some(q) = &s.quantities {
        let k = |v: Option<f64>, unit: &str| {
            v.map_or("undefined".to_string(), |v| format!("{} {unit}", crate::numbers::exponent(v, 4)))
        };
        let _ = writeln!(out, "  quantities: {}", mass_line(q.mass, &q.com, &q.principal_inertia));
        let _ = writeln!(
            out,
            "              k_axial {}, k_bend_y {}, k_bend_z {}",
            k(q.k_axial, "N/m"),
            k(q.k_bend_y, "N m"),
            k(q.k_bend_z, "N m")
        );
    }
    let violated = s.constraints.iter().filter(|c| c.violation > 0.0).count();
    let active: Vec<String> = s
        .constraints
        .iter()
        .filter(|c| c.active && c.relation != "==")
        .map(|c| match c.multiplier {
            Some(l) if l > 1e-12 => format!("{} (λ {})", c.name, crate::numbers::exponent(l, 2)),
            _ => c.name.clone(),
        })
        .collect();
    let _ = writeln!(
        out,
        "  constraints: {} — {}, {} active{}",
        s.constraints.len(),
        if violated == 0 { "all met".to_string() } else { format!("{violated} VIOLATED") },
        active.len(),
        if active.is_empty() { String::new() } else { format!(": {}", active.join("; ")) }
    );
    let bounds: Vec<String> =
        s.variables.iter().filter_map(|v| v.at_bound.map(|b| format!("{} at its {b} bound", v.name))).collect();
    if !bounds.is_empty() {
        let _ = writeln!(out, "  variables at a bound: {}", bounds.join("; "));
    }
    let _ = writeln!(out, "  prisms (mm):");
    let _ = writeln!(
        out,
        "    {:<18} {:>4} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}",
        "name", "sign", "h", "w", "l", "xc", "yc", "zc"
    );
    for p in &s.prisms {
        let mm = |v: f64| {
            let t = crate::numbers::fixed(v * 1e3, 4);
            if t == "-0.0000" {
                "0.0000".to_string()
            } else {
                t
            }
        };
        let _ = writeln!(
            out,
            "    {:<18} {:>4} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9}{}",
            p.name,
            if p.sign > 0 { "+" } else { "-" },
            mm(p.h),
            mm(p.w),
            mm(p.l),
            mm(p.xc),
            mm(p.yc),
            mm(p.zc),
            if p.foot { "  foot" } else { "" }
        );
    }
    anchors(out, s);
    super::sensitivity::table_block(out, &s.tolerance_sensitivity);
    for n in &s.notes {
        let _ = writeln!(out, "  note: {n}");
    }
}

/// The anchors of a segment (segment frame, mm) and what their holes change.
fn anchors(out: &mut String, s: &crate::emit::report::SegmentReport) {
    if s.anchors.is_empty() {
        return;
    }
    let _ = writeln!(out, "  anchors (mm, segment frame):");
    for a in &s.anchors {
        let [x, y, z] = a.position.map(|v| v * 1e3);
        let hole = match &a.hole {
            Some(h) => format!(
                "  hole {} x {} mm{}",
                crate::numbers::fixed(h.side * 1e3, 3),
                crate::numbers::fixed(h.depth * 1e3, 3),
                h.opens.as_ref().map(|o| format!(", opens {o}")).unwrap_or_default()
            ),
            None => String::new(),
        };
        let _ = writeln!(
            out,
            "    {:<18} ({}, {}, {}){hole}",
            a.name,
            crate::numbers::fixed(x, 4),
            crate::numbers::fixed(y, 4),
            crate::numbers::fixed(z, 4)
        );
    }
    if let Some(e) = &s.hole_effect {
        let [dx, dy, dz] = e.com_change.map(|v| v * 1e3);
        let [i1, i2, i3] = e.principal_inertia_change;
        let _ = writeln!(
            out,
            "  holes: volume {} mm^3, mass {} g, com {}, {}, {} mm, principal inertia {}, {}, {} kg m^2",
            crate::numbers::fixed(e.volume * 1e9, 4),
            crate::numbers::signed_exponent(e.mass_change * 1e3, 4),
            crate::numbers::signed_exponent(dx, 3),
            crate::numbers::signed_exponent(dy, 3),
            crate::numbers::signed_exponent(dz, 3),
            crate::numbers::signed_exponent(i1, 3),
            crate::numbers::signed_exponent(i2, 3),
            crate::numbers::signed_exponent(i3, 3)
        );
    }
}

/// The whole table; `seconds` (per segment) are shown when known.
pub fn table(report: &Report, seconds: &[Option<f64>]) -> String {
    let mut out = String::new();
    for (i, s) in report.segments.iter().enumerate() {
        if i > 0 {
            out.push('\n');
        }
        segment(&mut out, s, seconds.get(i).copied().flatten());
    }
    for b in &report.body {
        let k = |v: Option<f64>| v.map_or("undefined".to_string(), |v| format!("{} N/m", crate::numbers::fixed(v, 3)));
        if b.copies.is_empty() {
            let _ = writeln!(
                out,
                "\nbody {} — {} × segment {}, {} mm long",
                b.name,
                b.count,
                b.segment,
                crate::numbers::fixed(b.length * 1e3, 3)
            );
            let _ = writeln!(out, "  {}", mass_line(b.mass, &b.com, &b.principal_inertia));
            let _ = writeln!(
                out,
                "  k_axial {} (springs in series over the body; k_segment / {} = {})",
                k(b.k_axial),
                b.count,
                k(b.k_axial_series_of_segments)
            );
        } else {
            let _ = writeln!(
                out,
                "\nbody {} — {}, {} mm long",
                b.name,
                copy_runs(&b.copies),
                crate::numbers::fixed(b.length * 1e3, 3)
            );
            let _ = writeln!(out, "  {}", mass_line(b.mass, &b.com, &b.principal_inertia));
            let _ = writeln!(
                out,
                "  k_axial {} (springs in series over the body; the copies' k in series = {})",
                k(b.k_axial),
                k(b.k_axial_series_of_segments)
            );
        }
        if let Some(t) = &b.targets {
            let _ = writeln!(out, "  body targets (solved jointly with its segments):");
            targets(&mut out, t);
        }
        if let Some(s) = &b.smooth {
            out.push_str(&super::smooth::body_table(s));
        }
        let _ = writeln!(out, "  joints: {}", if b.joints_ok { "segments meet face to face" } else { "BROKEN" });
        if let Some(first) = b.springs.first() {
            let _ = writeln!(
                out,
                "  SMA springs: {} between {} anchors, rest length {} mm (e.g. {} -> {})",
                b.springs.len(),
                b.anchors.len(),
                crate::numbers::fixed(first.rest_length * 1e3, 4),
                first.from,
                first.to
            );
        }
        for n in &b.notes {
            let _ = writeln!(out, "  note: {n}");
        }
    }
    out
}
