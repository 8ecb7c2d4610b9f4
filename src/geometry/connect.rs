//! Connectivity and the axial load path of a solid (issue 10, defect 2).
//!
//! The closed forms take a segment for one body of silicone: `k_axial` is the paper's springs
//! in series along x through the material that is not a foot. A design in pieces — a neck
//! inside the section of an open tube touches no material, since the tube cuts the body's end
//! faces where the neck would press on them — still has mass properties and a "stiffness",
//! but it is not a robot. Two checks, on the exact cell decomposition of the snapped prism
//! boxes ([`super::cells`]), material cells joined across the faces they share:
//!
//! * **one piece**: all the material (feet included) is one connected solid;
//! * **a load path**: the material that is not a foot is one connected solid as well, so the
//!   axial load does not have to pass through a foot (which the stiffness model leaves out).
//!
//! A failure names the prisms of every piece but the largest (the "loose" prisms). The same
//! check runs in `softbot check` on a segment whose prisms are all fixed
//! ([`decided_at_check`]), and after solving on every segment and body ([`super::build`]).

use super::boolean::{self, Aabb, Part};
use super::cells;
use crate::diagnostic::{Error, ErrorKind, Span};
use crate::model::{Model, PrismValues, Segment};

/// One connected piece of material: its volume (m³) and the prisms (indices into the list
/// given) that hold some of it.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    pub volume: f64,
    pub prisms: Vec<usize>,
}

/// The connected pieces of the material of `prisms` (their boxes snapped as the mesher snaps
/// them; `per_copy` prisms to each copy: a void cuts only its own copy), counting only positive prisms `keep` accepts; the
/// largest first, then in the order of their first prism.
pub fn pieces(prisms: &[PrismValues<f64>], per_copy: usize, keep: impl Fn(&PrismValues<f64>) -> bool) -> Vec<Piece> {
    pieces_by(prisms, &equal_copies(prisms.len(), per_copy), keep, false)
}

/// [`pieces`] of a body whose copies differ: `copies` holds the number of prisms of each copy,
/// in order.
pub fn pieces_of_copies(
    prisms: &[PrismValues<f64>],
    copies: &[usize],
    keep: impl Fn(&PrismValues<f64>) -> bool,
) -> Vec<Piece> {
    pieces_by(prisms, copies, keep, false)
}

/// The sizes of `n` prisms cut into copies of `per_copy` each (the last may be short).
fn equal_copies(n: usize, per_copy: usize) -> Vec<usize> {
    let per_copy = per_copy.max(1);
    (0..n.div_ceil(per_copy)).map(|i| per_copy.min(n - i * per_copy)).collect()
}

/// [`pieces`], counting cells that touch along an edge or at a corner as joined too when
/// `touching` (where such pieces meet the mesh pinches, which the mesh check reports).
fn pieces_by(
    prisms: &[PrismValues<f64>],
    copies: &[usize],
    keep: impl Fn(&PrismValues<f64>) -> bool,
    touching: bool,
) -> Vec<Piece> {
    let mut boxes: Vec<Aabb> = prisms.iter().map(Aabb::of_prism).collect();
    boolean::snap(&mut boxes);
    let mut start = 0;
    let parts: Vec<Part> = copies
        .iter()
        .map(|&n| {
            let range = start.min(prisms.len())..(start + n).min(prisms.len());
            start += n;
            (&prisms[range.clone()], &boxes[range])
        })
        .map(|(copy, b)| Part {
            positive: copy.iter().zip(b).filter(|(p, _)| p.sign > 0.0 && keep(p)).map(|(_, b)| *b).collect(),
            voids: copy.iter().zip(b).filter(|(p, _)| p.sign < 0.0).map(|(_, b)| *b).collect(),
        })
        .collect();
    let g = cells::grid(&parts);
    let n = g.n;
    let index = |i: usize, j: usize, k: usize| (i * n[1] + j) * n[2] + k;
    // The cells a cell is joined to: across a face, or also along an edge or at a corner.
    let neighbours: Vec<[isize; 3]> = (0..27)
        .map(|c| [c / 9 - 1, (c / 3) % 3 - 1, c % 3 - 1])
        .filter(|d: &[isize; 3]| {
            let moved = d.iter().filter(|&&x| x != 0).count();
            moved > 0 && (touching || moved == 1)
        })
        .collect();
    let mut piece_of = vec![usize::MAX; g.solid.len()];
    let mut volumes = Vec::new();
    for start in 0..g.solid.len() {
        if !g.solid[start] || piece_of[start] != usize::MAX {
            continue;
        }
        let id = volumes.len();
        let mut volume = 0.0;
        piece_of[start] = id;
        let mut stack = vec![start];
        while let Some(c) = stack.pop() {
            let (i, j, k) = (c / (n[1] * n[2]), (c / n[2]) % n[1], c % n[2]);
            volume += (0..3).map(|a| g.axes[a][[i, j, k][a] + 1] - g.axes[a][[i, j, k][a]]).product::<f64>();
            for d in neighbours.iter() {
                let at = [i as isize + d[0], j as isize + d[1], k as isize + d[2]];
                if !g.at(at) {
                    continue;
                }
                let next = index(at[0] as usize, at[1] as usize, at[2] as usize);
                if piece_of[next] == usize::MAX {
                    piece_of[next] = id;
                    stack.push(next);
                }
            }
        }
        volumes.push(volume);
    }
    let mut out: Vec<Piece> = volumes.iter().map(|&volume| Piece { volume, prisms: Vec::new() }).collect();
    let cell_range = |b: &Aabb, a: usize| {
        let find = |v: f64| g.axes[a].binary_search_by(|c| c.total_cmp(&v)).unwrap_or_else(|i| i);
        find(b.lo[a])..find(b.hi[a])
    };
    for (p, (_, b)) in prisms.iter().zip(&boxes).enumerate().filter(|(_, (v, _))| v.sign > 0.0 && keep(v)) {
        for i in cell_range(b, 0) {
            for j in cell_range(b, 1) {
                for k in cell_range(b, 2) {
                    let id = piece_of[index(i, j, k)];
                    if id != usize::MAX && out[id].prisms.last() != Some(&p) && !out[id].prisms.contains(&p) {
                        out[id].prisms.push(p);
                    }
                }
            }
        }
    }
    out.sort_by(|a, b| b.volume.total_cmp(&a.volume).then(a.prisms.first().cmp(&b.prisms.first())));
    out
}

/// What is being checked, for the messages.
pub struct Subject<'a> {
    /// `segment `S`` or `body `B``.
    pub what: &'a str,
    pub span: Span,
    /// Each prism's name (`neck[-x]`, `neck of copy 2`) and declaration.
    pub names: &'a [String],
    pub spans: &'a [Span],
    /// `at the start point`, `at the solved design`, or empty when every value is fixed.
    pub when: &'a str,
}

/// The connectivity diagnostics of `prisms` (`per_copy` to a copy): the solid in
/// pieces, or else a load path along x broken but for the feet.
pub fn check(subject: &Subject, prisms: &[PrismValues<f64>], per_copy: usize) -> Option<Error> {
    check_copies(subject, prisms, &equal_copies(prisms.len(), per_copy))
}

/// [`check`] of a body whose copies differ: `copies` holds the number of prisms of each copy.
pub fn check_copies(subject: &Subject, prisms: &[PrismValues<f64>], copies: &[usize]) -> Option<Error> {
    let all = pieces_of_copies(prisms, copies, |_| true);
    if all.len() > 1 {
        return Some(loose(
            subject,
            &all,
            format!("the solid of {} is in {} pieces{}", subject.what, all.len(), subject.when),
            ["touches no other material", "touch no other material"],
            "every prism must share a face with the rest of the solid; an open void runs the full length of its \
             parent and cuts its end faces, so a prism that meets it inside the void's section touches nothing. \
             Move or grow the loose prisms until they overlap their neighbours in y and z, or remove them",
        ));
    }
    let carrying = pieces_of_copies(prisms, copies, |p| !p.foot);
    if carrying.len() > 1 {
        return Some(loose(
            subject,
            &carrying,
            format!(
                "the load path along x of {} is broken{}: its material outside the feet is in {} pieces",
                subject.what,
                subject.when,
                carrying.len()
            ),
            ["joins the rest only through a foot", "join the rest only through a foot"],
            "k_axial counts no foot (feet carry no axial load in the model): join these prisms to the rest \
             without passing through a foot",
        ));
    }
    None
}

/// `verb`: what the loose prisms do, for one prism and for several.
fn loose(subject: &Subject, pieces: &[Piece], message: String, verb: [&str; 2], hint: &str) -> Error {
    let main = &pieces[0];
    let name = |p: usize| format!("`{}`", subject.names.get(p).map_or("?", String::as_str));
    // Prisms of the smaller pieces; one that also holds part of the main piece is split.
    let mut loose: Vec<usize> = Vec::new();
    for piece in &pieces[1..] {
        for &p in &piece.prisms {
            if !loose.contains(&p) {
                loose.push(p);
            }
        }
    }
    let described: Vec<String> = loose
        .iter()
        .map(|&p| if main.prisms.contains(&p) { format!("part of {}", name(p)) } else { name(p) })
        .collect();
    let span_of = |p: usize| subject.spans.get(p).copied().unwrap_or(subject.span);
    let first = loose.first().copied();
    let mut e = Error::new(
        ErrorKind::Geometry,
        first.map_or(subject.span, span_of),
        format!("{message}: {} {}", described.join(", "), verb[usize::from(loose.len() > 1)]),
    )
    .label(format!("{} {}", first.map_or("this".into(), name), verb[0]));
    let mut labelled = vec![e.span];
    for &p in loose.iter().skip(1) {
        if !labelled.contains(&span_of(p)) {
            labelled.push(span_of(p));
            e = e.related(span_of(p), format!("{} {}", name(p), verb[0]));
        }
    }
    let main_names: Vec<String> = main.prisms.iter().take(4).map(|&p| name(p)).collect();
    if let Some(&p) = main.prisms.first() {
        if !labelled.contains(&span_of(p)) {
            e = e.related(
                span_of(p),
                format!(
                    "the largest piece: {}{}",
                    main_names.join(", "),
                    if main.prisms.len() > 4 { ", ..." } else { "" }
                ),
            );
        }
    }
    e.hint(hint)
}

/// The names of a segment's prisms, mirror copies included (`foot[-z]`).
pub fn prism_names(seg: &Segment) -> Vec<String> {
    seg.prisms.iter().map(|p| p.name.clone()).collect()
}

/// The connectivity diagnostics `softbot check` can give: for each segment whose prisms are
/// all fixed (no field depends on a free variable), at those values. Segments with free
/// prisms, and bodies (whose joints the geometry stage checks first), are checked after
/// solving.
pub fn decided_at_check(model: &Model) -> Vec<Error> {
    let fixed = |seg: &Segment| {
        seg.prisms.iter().all(|p| {
            let mut vars = Vec::new();
            for e in [&p.h, &p.w, &p.l, &p.xc, &p.yc, &p.zc] {
                e.variables(&mut vars);
            }
            vars.is_empty()
        })
    };
    let buildable = |values: &[PrismValues<f64>]| {
        values.iter().all(|v| {
            [v.h, v.w, v.l].iter().all(|d| d.is_finite() && *d > 0.0)
                && [v.xc, v.yc, v.zc].iter().all(|c| c.is_finite())
        })
    };
    let mut out = Vec::new();
    for seg in &model.segments {
        let values = seg.prism_values(&seg.start());
        if !fixed(seg) || !buildable(&values) {
            continue;
        }
        let names = prism_names(seg);
        let spans: Vec<Span> = seg.prisms.iter().map(|p| p.span).collect();
        let what = format!("segment `{}`", seg.name);
        let subject = Subject { what: &what, span: seg.span, names: &names, spans: &spans, when: "" };
        // Pieces that touch along an edge or at a corner pinch the mesh: `compile` says so.
        if pieces_by(&values, &[values.len()], |_| true, true).len() < pieces(&values, values.len(), |_| true).len() {
            continue;
        }
        out.extend(check(&subject, &values, values.len()));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prism(sign: f64, foot: bool, lo: [f64; 3], hi: [f64; 3]) -> PrismValues<f64> {
        Aabb { lo, hi }.to_prism(&PrismValues { sign, foot, h: 0.0, w: 0.0, l: 0.0, xc: 0.0, yc: 0.0, zc: 0.0 })
    }

    #[test]
    fn a_neck_inside_a_tube_section_is_a_second_piece() {
        let tube = prism(1.0, false, [-1.0, 0.0, 0.0], [1.0, 3.0, 3.0]);
        let bore = prism(-1.0, false, [-1.0, 1.0, 1.0], [1.0, 2.0, 2.0]);
        let neck = prism(1.0, false, [1.0, 1.2, 1.2], [1.5, 1.8, 1.8]);
        let p = pieces(&[tube, bore, neck], 3, |_| true);
        assert_eq!(p.iter().map(|p| p.prisms.clone()).collect::<Vec<_>>(), vec![vec![0], vec![2]]);
        // Without the bore the neck presses on the tube's end face: one piece.
        assert_eq!(pieces(&[tube, neck], 2, |_| true).len(), 1);
    }

    #[test]
    fn two_blocks_joined_only_by_a_foot_break_the_load_path() {
        let a = prism(1.0, false, [0.0, 1.0, 0.0], [1.0, 2.0, 1.0]);
        let b = prism(1.0, false, [2.0, 1.0, 0.0], [3.0, 2.0, 1.0]);
        let foot = prism(1.0, true, [0.0, 0.0, 0.0], [3.0, 1.0, 1.0]);
        let values = [a, b, foot];
        assert_eq!(pieces(&values, 3, |_| true).len(), 1);
        assert_eq!(pieces(&values, 3, |p| !p.foot).len(), 2);
        let names: Vec<String> = ["a", "b", "foot"].map(String::from).to_vec();
        let spans = [Span::default(); 3];
        let s = Subject { what: "segment `s`", span: Span::default(), names: &names, spans: &spans, when: "" };
        let e = check(&s, &values, 3).expect("a broken load path");
        assert!(e.message.contains("load path along x") && e.message.contains("`b`"), "{}", e.message);
    }

    #[test]
    fn edge_contact_does_not_connect() {
        let a = prism(1.0, false, [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]);
        let b = prism(1.0, false, [1.0, 1.0, 0.0], [2.0, 2.0, 1.0]);
        assert_eq!(pieces(&[a, b], 2, |_| true).len(), 2);
    }
}
