//! The `body` entries of report.json, rendered from the solved segments: each body's copies
//! laid out at their solved lengths, its mass properties and stiffness, whether its copies
//! meet face to face, its body targets, its anchors and springs, and the joint solve's note.

use super::report::{body_targets, BodyAnchorReport, BodyReport, CopyReport, SpringReport};
use crate::geometry::anchors::Placed;
use crate::geometry::smooth::SmoothSolid;
use crate::model::{Body, Model, PrismValues, Quantity};
use crate::physics;
use crate::solve::design::{JointSolve, SolvedSegment};
use crate::solve::MAX_VARIABLES;

/// The note on a body's joint solve, if it needs one.
fn joint_note(joint: Option<&JointSolve>) -> Option<String> {
    match joint? {
        JointSolve::Solved { limits } if !limits.is_empty() => {
            Some(format!("body targets limited most by {}", limits.join(", ")))
        }
        JointSolve::TooManyVariables(n) => Some(format!(
            "the body's segments have {n} free variables together; the joint solve handles at most {MAX_VARIABLES}"
        )),
        _ => None,
    }
}

/// Every copy of `body` laid out: its segment's index, its centre's x and its prisms at the
/// solved design, in the body frame.
pub fn body_prisms(model: &Model, body: &Body, designs: &[SolvedSegment]) -> (Vec<f64>, Vec<PrismValues>) {
    let offsets = body.offsets(&model.segments);
    let mut prisms = Vec::new();
    for (&s, &dx) in body.copy_segments().iter().zip(&offsets) {
        prisms.extend(designs[s].prisms.iter().map(|p| PrismValues { xc: p.xc + dx, ..*p }));
    }
    (offsets, prisms)
}

/// The body reports of `model` (at the solved lengths) from its solved segments, each body's
/// joint solve and its smooth solid (`smooth[i]`, when the segments are smooth).
pub fn bodies(
    model: &Model,
    designs: &[SolvedSegment],
    joints: &[Option<JointSolve>],
    smooth: &[Option<SmoothSolid>],
) -> Vec<BodyReport> {
    model
        .bodies
        .iter()
        .zip(joints.iter().chain(std::iter::repeat(&None)))
        .enumerate()
        .map(|(i, (b, joint))| {
            let order = b.copy_segments();
            let seg = &model.segments[b.segment];
            let (offsets, prisms) = body_prisms(model, b, designs);
            let mp = physics::mass_properties(&prisms, seg.material.density);
            let k = physics::axial_stiffness_model(
                &prisms,
                seg.material.youngs_modulus,
                seg.material.poisson,
                seg.stiffness_model,
            )
            .ok();
            let k_of = |s: usize| {
                let q = &designs[s].quantities;
                q.mass.is_finite().then_some(()).and(q.k_axial.ok())
            };
            let k_series = if b.copies.is_empty() {
                k_of(b.segment).map(|k| k / f64::from(b.count))
            } else {
                order.iter().map(|&s| k_of(s)).collect::<Option<Vec<f64>>>().map(|ks| physics::body::series_stiffness(&ks))
            };
            let mut notes = Vec::new();
            let mut joints_ok = true;
            // Each segment must span exactly [-length/2, length/2] along x to meet its neighbours.
            for s in b.distinct_segments() {
                let seg = &model.segments[s];
                let body_prisms: Vec<&PrismValues> =
                    designs[s].prisms.iter().filter(|p| p.sign > 0.0 && !p.foot).collect();
                let lo = body_prisms.iter().map(|p| p.xc - p.l / 2.0).fold(f64::INFINITY, f64::min);
                let hi = body_prisms.iter().map(|p| p.xc + p.l / 2.0).fold(f64::NEG_INFINITY, f64::max);
                let half = seg.length / 2.0;
                let tol = 1e-9 * seg.length;
                if !((lo + half).abs() <= tol && (hi - half).abs() <= tol) {
                    joints_ok = false;
                    notes.push(format!("segment `{}` spans x = {} .. {} mm but its length is {} mm: copies {} their neighbours",
                        seg.name, crate::numbers::fixed(lo * 1e3, 6), crate::numbers::fixed(hi * 1e3, 6), crate::numbers::fixed(seg.length * 1e3, 6),
                        if hi - lo < seg.length { "leave a gap to" } else { "overlap" }
                    ));
                }
            }
            // Neighbours' facing end sections share area.
            let values = |s: usize| &designs[s].prisms;
            for (i, pair) in order.windows(2).enumerate() {
                let (a, c) = (&model.segments[pair[0]], &model.segments[pair[1]]);
                if joints_ok && crate::geometry::joints::shared_end_area(a, values(pair[0]), c, values(pair[1])) <= 0.0 {
                    joints_ok = false;
                    notes.push(format!(
                        "copies {} (`{}`) and {} (`{}`) do not meet face to face: their facing end sections share no area",
                        i + 1,
                        a.name,
                        i + 2,
                        c.name
                    ));
                }
            }
            let copy_of_prism: Vec<usize> =
                order.iter().enumerate().flat_map(|(i, &s)| std::iter::repeat(i).take(designs[s].prisms.len())).collect();
            let overlaps = physics::check_assumptions(&prisms, &vec![None; prisms.len()])
                .into_iter()
                .filter(|v| v.kind == physics::ViolationKind::Overlap)
                .filter(|v| copy_of_prism[v.a] != copy_of_prism[v.b])
                .count();
            if overlaps > 0 {
                joints_ok = false;
                notes.push(format!("{overlaps} prism pairs of neighbouring segments overlap"));
            }
            let sizes: Vec<usize> = order.iter().map(|&s| designs[s].prisms.len()).collect();
            let carrying = crate::geometry::connect::pieces_of_copies(&prisms, &sizes, |p| !p.foot).len();
            if carrying > 1 {
                joints_ok = false;
                notes.push(format!("the material outside the feet is in {carrying} pieces: no load path along x"));
            }
            let inertia = mp.inertia;
            let (anchors, springs) = body_anchors(model, &order, &offsets, designs);
            let undefined = physics::SliceError { x0: 0.0, x1: 0.0, area: 0.0 };
            let quantities = physics::Quantities {
                mass: mp.mass,
                com: mp.com,
                inertia,
                k_axial: k_series.ok_or(undefined),
                k_bend_y: Err(undefined),
                k_bend_z: Err(undefined),
            };
            if let (true, Some(whole), Some(series)) =
                (b.targets.iter().any(|t| t.quantity == Quantity::KAxial), k, k_series)
            {
                if (whole - series).abs() > 0.02 * series {
                    notes.push(format!("the body's k_axial target is met by its copies in series ({} N/m); the joined body's \
                         slices give {} N/m ({} %): the joints between unlike ends add junction compliance \
                         the segments' own k leave out (docs/physics.md)", crate::numbers::fixed(series, 3), crate::numbers::fixed(whole, 3), crate::numbers::signed_fixed(100.0 * (whole - series) / series, 1)));
                }
            }
            let (targets, targets_met) = if b.targets.is_empty() {
                (None, None)
            } else {
                let (t, met, note) = body_targets(&b.targets, &quantities);
                notes.extend(note);
                (Some(t), Some(met))
            };
            // What limits the body's targets matters only when they are not met.
            notes.extend(joint_note(joint.as_ref()).filter(|n| targets_met == Some(false) || !n.starts_with("body targets limited")));
            let smooth = smooth.get(i).and_then(Option::as_ref).map(|solid| {
                super::smooth::body_report(solid, &order, designs, seg.material.density, &quantities, &b.targets)
            });
            BodyReport {
                smooth,
                name: b.name.clone(),
                segment: seg.name.clone(),
                count: b.count,
                length: if b.copies.is_empty() { seg.length * f64::from(b.count) } else { b.length(&model.segments) },
                segment_offsets: offsets.clone(),
                copies: if b.copies.is_empty() {
                    Vec::new()
                } else {
                    order
                        .iter()
                        .zip(&offsets)
                        .map(|(&s, &x)| CopyReport { segment: model.segments[s].name.clone(), offset: x })
                        .collect()
                },
                mass: mp.mass,
                com: mp.com,
                inertia_tensor: inertia,
                principal_inertia: physics::principal_moments(&inertia),
                k_axial: k,
                k_axial_series_of_segments: k_series,
                joints_ok,
                targets,
                targets_met,
                notes,
                anchors,
                springs,
            }
        })
        .collect()
}

/// Every copy's anchors in the body frame, and a spring from each anchor of copy i to the
/// same-named anchor of copy i + 1 where both have it (rest length: their distance).
fn body_anchors(
    model: &Model,
    order: &[usize],
    offsets: &[f64],
    designs: &[SolvedSegment],
) -> (Vec<BodyAnchorReport>, Vec<SpringReport>) {
    let placed = |s: usize| designs[s].anchors.as_ref().map_or(&[][..], |a| &a.layout.anchors[..]);
    let name = |i: usize, a: &Placed| format!("{}_{}/{}", model.segments[order[i]].name, i + 1, a.name);
    let at = |i: usize, a: &Placed| [a.position[0] + offsets[i], a.position[1], a.position[2]];
    let mut out = Vec::new();
    let mut springs = Vec::new();
    for (i, &s) in order.iter().enumerate() {
        for a in placed(s) {
            out.push(BodyAnchorReport { name: name(i, a), position: at(i, a) });
            let Some(&next) = order.get(i + 1) else { continue };
            if let Some(b) = placed(next).iter().find(|b| b.name == a.name) {
                let (p, q) = (at(i, a), at(i + 1, b));
                let rest_length = (0..3).map(|k| (q[k] - p[k]).powi(2)).sum::<f64>().sqrt();
                springs.push(SpringReport { from: name(i, a), to: name(i + 1, b), rest_length });
            }
        }
    }
    (out, springs)
}
