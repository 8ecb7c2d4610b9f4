//! `report.json`: target vs achieved for every segment, the quantities, the solved prisms, the
//! constraints with their status and multipliers, and how the solver ran. All values SI.
//! The schema is documented in docs/report.md; keep the two in step.

use serde::ser::SerializeMap;
use serde::{Serialize, Serializer};

use crate::fea::report::{FeaReport, LoopReport};
use crate::model::{BendAxis, ClosedForm, ConstraintKind, Quantity, Relation, Segment, Target, Tolerance};
use crate::physics;
use crate::solve::design::{Outcome, Side, SolvedSegment};
use crate::solve::{check_target, LowerError, MAX_VARIABLES};

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    pub spec: String,
    pub segments: Vec<SegmentReport>,
    /// One entry per `body` of the spec.
    pub body: Vec<BodyReport>,
    /// The casting molds, when asked for (`softbot mold`, `compile --mold`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub molds: Vec<super::mold::MoldReport>,
    /// How the report was made (the command line's `compile`, `verify`, `mold`); absent from
    /// library calls that do not say.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<RunReport>,
}

/// How a report was made: enough to make it again. No timestamps, so a re-run is identical.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunReport {
    /// `compile`, `verify` or `mold`.
    pub command: String,
    /// The spec's file name.
    pub spec_file: String,
    /// SHA-256 of the spec file's bytes, lowercase hex (what `sha256sum` prints).
    pub spec_sha256: String,
    pub softbot_version: String,
    /// The flags that shape the design and the report, in a fixed order (not the output
    /// folder, nor the output formats).
    pub flags: Vec<String>,
    /// The multistart's seed and number of starts.
    pub seed: u64,
    pub starts: usize,
}

/// A body: `count` solved segments joined end to end along x, centred on x = 0.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyReport {
    pub name: String,
    pub segment: String,
    pub count: u32,
    /// m, along x
    pub length: f64,
    /// x of each segment's centre in the body frame (m)
    pub segment_offsets: Vec<f64>,
    pub mass: f64,
    pub com: [f64; 3],
    /// kg m² about the body's centre of mass
    pub inertia_tensor: [[f64; 3]; 3],
    pub principal_inertia: [f64; 3],
    /// N/m, the segment's stiffness model over the joined body's slices (= k_segment / count
    /// when the segments meet face to face)
    pub k_axial: Option<f64>,
    /// N/m, 1 / Σ 1/k_i over the segments (the paper's Eq. 1–2)
    pub k_axial_series_of_segments: Option<f64>,
    /// A mixed body's copies in order along x: each one's segment and centre (absent for a
    /// body of one segment).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub copies: Vec<CopyReport>,
    /// The segments meet face to face: no gap, no overlap.
    pub joints_ok: bool,
    /// Body-level targets against the body's quantities (k_axial: the copies' in series);
    /// absent when the body has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub targets: Option<Targets>,
    /// Every body target within its tolerance (absent when the body has none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub targets_met: Option<bool>,
    pub notes: Vec<String>,
    /// Every copy's SMA anchors in the body frame (absent when the segment has none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub anchors: Vec<BodyAnchorReport>,
    /// A spring from each anchor of copy i to the same-named anchor of copy i + 1.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub springs: Vec<SpringReport>,
    /// The body's smooth solid beside its rough model (absent when no segment is smooth).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<super::smooth::BodySmoothReport>,
}

/// One copy of a mixed body.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CopyReport {
    pub segment: String,
    /// m: x of the copy's centre in the body frame
    pub offset: f64,
}

/// An anchor of one copy of a body's segment.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BodyAnchorReport {
    /// `COPY/ANCHOR`, the copy named `SEGMENT_i` (i from 1), as in the GLB: `hitch_segment_2/sma[-x]`.
    pub name: String,
    /// m, body frame
    pub position: [f64; 3],
}

/// An SMA spring between the same-named anchors of neighbouring copies.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpringReport {
    pub from: String,
    pub to: String,
    /// m: the anchors' distance in the undeformed body
    pub rest_length: f64,
}

/// A segment's SMA anchor at the design.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnchorReport {
    pub name: String,
    pub mirror_of: Option<String>,
    /// m, from the segment's centre of mass (the spec's x, y, z, mirrored)
    pub offset: [f64; 3],
    /// m, segment frame: the centre of mass plus the offset
    pub position: [f64; 3],
    pub hole: Option<HoleReport>,
}

/// A square hole for a spring's end, from the outer surface inward.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HoleReport {
    /// m, the square's side
    pub side: f64,
    /// m, from the surface
    pub depth: f64,
    /// `+x`, `-z`, ...: the way the hole opens; `null` when it could not be placed (see the
    /// compile diagnostics)
    pub opens: Option<String>,
    /// m, from the anchor to that surface
    pub to_surface: Option<f64>,
    /// m, the hole's box centre and size (l, h, w), segment frame
    pub center: Option<[f64; 3]>,
    pub size: Option<[f64; 3]>,
}

/// What cutting every anchor hole changes (computed with the anchors' layout, in geometry).
pub use crate::geometry::anchors::HoleEffect as HoleEffectReport;

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MaterialReport {
    pub name: String,
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TargetReport {
    pub target: f64,
    pub achieved: Option<f64>,
    pub rel_error: Option<f64>,
    /// `relative` or `absolute`, with `tolerance` in that sense (absolute in SI).
    pub tolerance_kind: &'static str,
    pub tolerance: f64,
    pub weight: f64,
    pub met: bool,
}

/// Targets keyed by quantity name, in the fixed order of [`crate::model::Quantity::ALL`].
#[derive(Debug, Clone, PartialEq)]
pub struct Targets(pub Vec<(String, TargetReport)>);

impl Serialize for Targets {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct QuantitiesReport {
    pub mass: f64,
    pub com: [f64; 3],
    pub inertia_tensor: [[f64; 3]; 3],
    pub principal_inertia: [f64; 3],
    /// `null` when the body falls apart along x (a slice with no material).
    pub k_axial: Option<f64>,
    pub k_bend_y: Option<f64>,
    pub k_bend_z: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PrismReport {
    pub name: String,
    pub sign: i8,
    pub foot: bool,
    pub parent: Option<String>,
    pub mirror_of: Option<String>,
    pub h: f64,
    pub w: f64,
    pub l: f64,
    pub xc: f64,
    pub yc: f64,
    pub zc: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct VariableReport {
    pub name: String,
    /// The SI unit of `value`, `min` and `max` (`m`, `kg`, `1`, ...).
    pub unit: String,
    pub value: f64,
    pub min: f64,
    pub max: f64,
    /// `lower`, `upper` or `null`
    pub at_bound: Option<&'static str>,
    /// KKT multiplier of the active bound (objective units per unit-box step), if active.
    pub multiplier: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ConstraintReport {
    pub name: String,
    /// `wall`, `mirror`, `positive`, `ordering`, `user`
    pub kind: &'static str,
    /// `>=` or `==`
    pub relation: &'static str,
    /// The SI unit of `value`, `bound` and `violation`.
    pub unit: String,
    /// The left-hand side at the design (a wall's thickness), SI.
    pub value: f64,
    /// The right-hand side at the design (a wall's minimum), SI.
    pub bound: f64,
    pub active: bool,
    /// How far it is violated, SI (0 when met).
    pub violation: f64,
    /// KKT multiplier when active: how much the objective would gain per unit of relaxation.
    pub multiplier: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SolverReport {
    pub method: &'static str,
    pub starts: usize,
    pub feasible_starts: usize,
    pub iterations: usize,
    pub evaluations: usize,
    /// Wall-clock seconds with `--timings`; `null` otherwise, so reports are reproducible.
    pub seconds: Option<f64>,
    pub status: String,
    pub objective: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SegmentReport {
    pub name: String,
    pub material: MaterialReport,
    pub targets: Targets,
    /// The paper's metric: the mean over the targets of |achieved − target| / target.
    pub mean_rel_error: Option<f64>,
    /// Every target within its tolerance and every constraint met.
    pub met: bool,
    /// Every constraint met (to 1e-9 m for lengths).
    pub feasible: bool,
    pub quantities: Option<QuantitiesReport>,
    pub variables: Vec<VariableReport>,
    pub prisms: Vec<PrismReport>,
    pub constraints: Vec<ConstraintReport>,
    /// `null` for `softbot eval` (no solve).
    pub solver: Option<SolverReport>,
    /// Plain-language findings: unmet targets and what limits them, broken assumptions.
    pub notes: Vec<String>,
    /// The finite-element check of the stiffness (`softbot verify`, `compile --fea`,
    /// `--fea-loop`); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fea: Option<FeaReport>,
    /// The SMA anchors at the design, mirror copies included (absent when there are none).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub anchors: Vec<AnchorReport>,
    /// The change the anchor holes make (absent when no anchor has a hole).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hole_effect: Option<HoleEffectReport>,
    /// Each target quantity's spread under the printer's tolerance, before and after the
    /// robust phase (absent for a design that was not solved).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub tolerance_sensitivity: Option<super::sensitivity::SensitivityReport>,
    /// The smooth solid (`compile --smooth`, docs/smoothing.md); absent otherwise.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub smooth: Option<super::smooth::SmoothReport>,
}

/// SHA-256 of `bytes` in lowercase hex, as `sha256sum` prints it.
pub fn sha256_hex(bytes: &[u8]) -> String {
    use sha2::Digest;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

impl QuantitiesReport {
    /// The closed-form quantities `q` as the report gives them (principal moments added, a
    /// stiffness that is not a number left out).
    pub fn of(q: &physics::Quantities<f64>) -> QuantitiesReport {
        QuantitiesReport {
            mass: q.mass,
            com: q.com,
            inertia_tensor: q.inertia,
            principal_inertia: physics::principal_moments(&q.inertia),
            k_axial: q.k_axial.ok(),
            k_bend_y: q.k_bend_y.ok(),
            k_bend_z: q.k_bend_z.ok(),
        }
    }

    /// The reported value of quantity `q` (`None`: a stiffness that is not a number): one arm
    /// per closed form of the quantity table, so a quantity computed a new way needs its field.
    pub fn get(&self, q: Quantity) -> Option<f64> {
        match q.info().closed_form {
            ClosedForm::Mass => Some(self.mass),
            ClosedForm::Com(i) => Some(self.com[i]),
            ClosedForm::Moment(i) => Some(self.inertia_tensor[i][i]),
            ClosedForm::AxialStiffness => self.k_axial,
            ClosedForm::BendingStiffness(BendAxis::Y) => self.k_bend_y,
            ClosedForm::BendingStiffness(BendAxis::Z) => self.k_bend_z,
        }
    }
}

fn kind_name(k: &ConstraintKind) -> &'static str {
    match k {
        ConstraintKind::Wall { .. } => "wall",
        ConstraintKind::Mirror { .. } => "mirror",
        ConstraintKind::Positive { .. } => "positive",
        ConstraintKind::Ordering => "ordering",
        ConstraintKind::Contact { .. } => "contact",
        ConstraintKind::User => "user",
    }
}

/// Target against achieved for `targets` at quantities `q`, in the order of
/// [`crate::model::Quantity::ALL`]; the mean relative error; whether every target is met.
fn target_reports(
    targets: &[Target],
    q: &physics::Quantities<f64>,
) -> (Vec<(String, TargetReport)>, Option<f64>, bool) {
    let mut entries = Vec::new();
    let mut sum = 0.0;
    let mut count = 0usize;
    let mut all_met = true;
    let mut ordered: Vec<&Target> = targets.iter().collect();
    ordered.sort_by_key(|t| t.quantity);
    for t in ordered {
        let c = check_target(t, q);
        if let Some(e) = c.rel_error {
            sum += e;
            count += 1;
        }
        all_met &= c.met;
        let (tolerance_kind, tolerance) = match t.tolerance {
            Tolerance::Relative(r) => ("relative", r),
            Tolerance::Absolute(a) => ("absolute", a),
        };
        entries.push((
            t.quantity.name().to_string(),
            TargetReport {
                target: t.value,
                achieved: c.achieved,
                rel_error: c.rel_error,
                tolerance_kind,
                tolerance,
                weight: t.weight,
                met: c.met,
            },
        ));
    }
    (entries, (count > 0).then(|| sum / count as f64), all_met)
}

/// A body's targets against its quantities (k_axial: its copies' in series), whether all are
/// met, and a note naming those that are not.
pub fn body_targets(targets: &[Target], q: &physics::Quantities<f64>) -> (Targets, bool, Option<String>) {
    let (entries, _, met) = target_reports(targets, q);
    let note = (!met).then(|| format!("body targets not met: {}", off_targets(&entries).join(", ")));
    (Targets(entries), met, note)
}

/// The unmet targets of `entries`, each with its signed error: `k_axial +3.20 %`.
fn off_targets(entries: &[(String, TargetReport)]) -> Vec<String> {
    entries
        .iter()
        .filter(|(_, t)| !t.met)
        .map(|(n, t)| match (t.achieved, t.rel_error) {
            (Some(a), Some(e)) => {
                format!("{n} {} %", crate::numbers::signed_fixed(100.0 * e * (a - t.target).signum(), 2))
            }
            _ => format!("{n} undefined"),
        })
        .collect()
}

/// The note on a segment whose constraints could not even be lowered.
fn unsolvable_note(seg: &Segment, e: &LowerError) -> String {
    match e {
        LowerError::Conflicting(idx) => {
            let names: Vec<String> = idx.iter().map(|i| format!("`{}`", seg.constraints[*i].name)).collect();
            format!("no design satisfies the constraints: these equalities contradict each other: {}", names.join(", "))
        }
        LowerError::TooManyVariables(n) => {
            format!("{n} free variables; the solver handles at most {}", MAX_VARIABLES)
        }
    }
}

/// The report of segment `seg` at its solved design and its FEA entry (`None`: not
/// analysed): rendered from the values, nothing computed again but the notes' words
/// (`timings`: the solver's seconds kept). After `--fea-loop` (the entry's `fea_loop`), the
/// stiffnesses the loop matched are judged by their FEA values against the real targets.
pub fn segment(seg: &Segment, design: &SolvedSegment, fea: Option<&FeaReport>, timings: bool) -> SegmentReport {
    let (targets, x, q, prism_values) = (&design.targets, &design.x, &design.quantities, &design.prisms);
    let solution = design.solution();
    let mut notes = Vec::new();

    let (entries, mean_rel_error, all_met) = target_reports(targets, q);

    let quantities = q.mass.is_finite().then(|| QuantitiesReport::of(q));
    if let Err(e) = q.k_axial {
        notes.push(format!("axial stiffness is not defined: {e}"));
    }
    if q.mass.is_finite() {
        let off = physics::off_diagonal_ratio(&q.inertia);
        if off > 1e-9 {
            notes.push(format!("the inertia tensor is not diagonal (largest product of inertia {} of the largest moment): the principal axes are tilted", crate::numbers::exponent(off, 2)));
        }
    }

    let constraints: Vec<ConstraintReport> = seg
        .constraints
        .iter()
        .zip(&design.constraints)
        .map(|(c, status)| ConstraintReport {
            name: c.name.clone(),
            kind: kind_name(&c.kind),
            relation: if c.relation == Relation::Eq { "==" } else { ">=" },
            unit: c.dim.to_string(),
            value: status.value,
            bound: status.bound,
            active: status.active,
            violation: status.violation,
            multiplier: status.multiplier,
        })
        .collect();
    let feasible = design.feasible;

    let variables: Vec<VariableReport> = seg
        .variables
        .iter()
        .zip(x)
        .zip(&design.bounds)
        .map(|((v, &value), b)| VariableReport {
            name: v.name.clone(),
            unit: v.dim.to_string(),
            value,
            min: v.min,
            max: v.max,
            at_bound: b.at.map(Side::name),
            multiplier: b.multiplier,
        })
        .collect();

    let prisms = seg
        .prisms
        .iter()
        .zip(prism_values)
        .map(|(p, v)| PrismReport {
            name: p.name.clone(),
            sign: p.sign,
            foot: p.foot,
            parent: p.parent.map(|i| seg.prisms[i].name.clone()),
            mirror_of: p.mirror_of.map(|i| seg.prisms[i].name.clone()),
            h: v.h,
            w: v.w,
            l: v.l,
            xc: v.xc,
            yc: v.yc,
            zc: v.zc,
        })
        .collect();

    // The closed forms' assumptions.
    for v in &design.assumptions {
        let name = |i: usize| seg.prisms.get(i).map_or("?".to_string(), |p| p.name.clone());
        let what = match v.kind {
            physics::ViolationKind::Overlap => format!("prisms `{}` and `{}` overlap", name(v.a), name(v.b)),
            physics::ViolationKind::VoidOutsideParent => {
                format!("void `{}` is not inside its parent `{}`", name(v.a), name(v.b))
            }
            physics::ViolationKind::VoidsOverlap => format!("voids `{}` and `{}` overlap", name(v.a), name(v.b)),
        };
        notes.push(format!("{what} by {} mm^3: the closed forms count that volume twice, so the quantities above are not those of the solid", crate::numbers::fixed(v.volume * 1e9, 3)));
    }

    notes.extend(stiffness_validity_notes(seg, &design.validity));

    let solver = solution.map(|s| SolverReport {
        method: s.method.describe(),
        starts: s.starts,
        feasible_starts: s.feasible_starts,
        iterations: s.iterations,
        evaluations: s.evaluations,
        seconds: timings.then_some(s.seconds),
        status: s.status.clone(),
        objective: s.objective,
    });

    if !feasible {
        let violated: Vec<String> = constraints
            .iter()
            .filter(|c| c.violation > 0.0)
            .map(|c| format!("`{}` (by {} m)", c.name, crate::numbers::exponent(c.violation, 3)))
            .collect();
        notes.push(if let Some(s) = solution.filter(|s| !s.conflict.is_empty()) {
            format!("no design satisfies the constraints: these cannot hold together: {}", s.conflict.join(", "))
        } else if solution.is_some() {
            format!(
                "no design found satisfies the constraints; the least violated design breaks {}",
                violated.join(", ")
            )
        } else {
            format!("the start point breaks {}", violated.join(", "))
        });
    }
    let met = all_met && feasible;
    let (anchors, hole_effect, anchor_notes) = anchor_reports(seg, design.anchors.as_ref());
    notes.extend(anchor_notes);
    if let Some(advice) = &design.advice {
        let off = off_targets(&entries);
        notes.push(format!("targets not met: {}; {}", off.join(", "), super::advice::words(seg, advice)));
    }
    // A segment that could not be solved is neither met nor (when its constraints cannot be
    // lowered) feasible, whatever its start point gives.
    let (met, feasible) = match &design.outcome {
        Outcome::Unsolvable(e) => {
            notes.push(unsolvable_note(seg, e));
            (false, false)
        }
        Outcome::JointUnsolvable => (false, feasible),
        Outcome::Solved(_) | Outcome::Evaluated => (met, feasible),
    };
    // The smooth solid (`compile --smooth`), beside the rough one; a target it misses makes
    // the segment's targets unmet.
    let smooth = design.smooth.as_ref().map(|s| super::smooth::report(seg, targets, q, s));
    let met = match &design.smooth {
        Some(s) if !targets.iter().all(|t| check_target(t, &s.evaluation.quantities).met) => {
            notes.push(format!(
                "the smooth solid (radius {} mm) misses a target beyond its tolerance (see `smooth`)",
                crate::numbers::fixed(s.evaluation.solid.radius * 1e3, 3)
            ));
            false
        }
        _ => met,
    };

    let mut entries = entries;
    let (mut mean_rel_error, mut met) = (mean_rel_error, met);
    if let Some(l) = fea.and_then(|f| f.fea_loop.as_ref()) {
        let radius = design.smooth.as_ref().map(|s| s.evaluation.solid.radius);
        (mean_rel_error, met) = judged_by_fea(seg, l, radius, &mut entries, &mut notes, feasible);
    }

    SegmentReport {
        name: seg.name.clone(),
        material: MaterialReport {
            name: seg.material.name.clone(),
            density: seg.material.density,
            youngs_modulus: seg.material.youngs_modulus,
            poisson: seg.material.poisson,
        },
        targets: Targets(entries),
        mean_rel_error,
        met,
        feasible,
        quantities,
        variables,
        prisms,
        constraints,
        solver,
        notes,
        fea: fea.cloned(),
        anchors,
        hole_effect,
        tolerance_sensitivity: design.tolerance_sensitivity.clone(),
        smooth,
    }
}

/// The targets `--fea-loop` matched by FEA (k_axial, and k_bend_y / k_bend_z when they are
/// targets) judged by the loop's last step `l` against the real targets; the mean error and
/// whether the segment is met again from `entries`; the advice dropped when every target is
/// then met, and a note on how k_axial was judged.
fn judged_by_fea(
    seg: &Segment,
    l: &LoopReport,
    smooth_radius: Option<f64>,
    entries: &mut [(String, TargetReport)],
    notes: &mut Vec<String>,
    feasible: bool,
) -> (Option<f64>, bool) {
    let Some(step) = l.iterations.last() else { return (None, false) };
    let tolerance = l.tolerance;
    let judged = std::iter::once((Quantity::KAxial.name(), l.target, step.k_fea, step.rel_error))
        .chain(step.bending.iter().map(|b| (b.quantity, b.target, b.k_fea, b.rel_error)));
    for (quantity, target, k_fea, rel_error) in judged {
        if let Some((_, t)) = entries.iter_mut().find(|(n, _)| n == quantity) {
            t.target = target;
            t.achieved = Some(k_fea);
            t.rel_error = Some(rel_error.abs());
            t.tolerance_kind = "relative";
            t.tolerance = tolerance;
            t.met = rel_error.abs() <= tolerance;
        }
    }
    let errors: Vec<f64> = entries.iter().filter_map(|(_, t)| t.rel_error).collect();
    let mean_rel_error = (!errors.is_empty()).then(|| errors.iter().sum::<f64>() / errors.len() as f64);
    let all_met = entries.iter().all(|(_, t)| t.met);
    notes.retain(|n| !(n.starts_with("targets not met") && all_met));
    notes.push(format!(
        "k_axial is matched by FEA (--fea-loop): its target {} N/m is judged against k_FEA = {} N/m (mesh level {}) \
         within {} %; the {} gives {} N/m here, solved for the corrected target {} N/m",
        l.target,
        crate::numbers::fixed(step.k_fea, 3),
        step.level,
        100.0 * tolerance,
        match smooth_radius {
            Some(r) => format!("smooth solid's stiffness model (radius {} mm)", crate::numbers::fixed(r * 1e3, 3)),
            None => format!("closed form ({})", seg.stiffness_model.name()),
        },
        crate::numbers::fixed(step.k_model, 3),
        crate::numbers::fixed(step.solved_for, 3)
    ));
    (mean_rel_error, all_met && feasible)
}

/// The anchors of `seg` at the design (`anchors`: their layout, from the solve stage), what
/// their holes change, and notes on anchors that fail their checks (the diagnostics come from
/// `compile`'s geometry stage).
fn anchor_reports(
    seg: &Segment,
    anchors: Option<&crate::geometry::anchors::AtDesign>,
) -> (Vec<AnchorReport>, Option<HoleEffectReport>, Vec<String>) {
    let Some(at) = anchors else {
        return (Vec::new(), None, Vec::new());
    };
    let layout = &at.layout;
    let notes = layout.errors.iter().map(|e| format!("anchor check: {}", e.message)).collect();
    let reports = seg
        .anchors
        .iter()
        .zip(&layout.anchors)
        .map(|(a, placed)| AnchorReport {
            name: a.name.clone(),
            mirror_of: a.mirror_of.map(|i| seg.anchors[i].name.clone()),
            offset: a.offset,
            position: placed.position,
            hole: a.hole.map(|h| {
                let mid = |b: &crate::geometry::Aabb| [0, 1, 2].map(|k| 0.5 * (b.lo[k] + b.hi[k]));
                let size = |b: &crate::geometry::Aabb| [0, 1, 2].map(|k| b.hi[k] - b.lo[k]);
                HoleReport {
                    side: h.diameter,
                    depth: h.depth,
                    opens: placed.hole.map(|p| p.direction()),
                    to_surface: placed.hole.map(|p| p.to_surface),
                    center: placed.hole.map(|p| mid(&p.aabb)),
                    size: placed.hole.map(|p| size(&p.aabb)),
                }
            }),
        })
        .collect();
    (reports, at.effect, notes)
}

/// Warnings, before any FEA, where the solved design leaves the stiffness closed forms'
/// validity (src/physics/validity.rs), naming the prisms.
fn stiffness_validity_notes(seg: &Segment, outside: &[physics::validity::Outside]) -> Vec<String> {
    use physics::validity::{OutsideKind, MAX_SECTION_RATIO, MAX_SPAN_RATIO};
    let names = |ids: &[usize]| ids.iter().map(|&i| format!("`{}`", seg.prisms[i].name)).collect::<Vec<_>>().join(" ");
    outside
        .iter()
        .map(|v| {
            let at = format!("between x = {}..{} mm ({}) and {}..{} mm ({})", crate::numbers::fixed(v.x[0] * 1e3, 2), crate::numbers::fixed(v.x[1] * 1e3, 2),
                names(&v.first), crate::numbers::fixed(v.x[1] * 1e3, 2), crate::numbers::fixed(v.x[2] * 1e3, 2),
                names(&v.second)
            );
            match v.kind {
                OutsideKind::NoOverlap { overlap } => format!("warning: the stiffness closed forms do not hold here: {at} the material shares {} % of the smaller section, so the load does not pass straight on and the part is softer than k_axial says; check it with `softbot verify` or line the walls up", crate::numbers::fixed(overlap * 100.0, 0)),
                OutsideKind::Plate { span, ratio } => format!("warning: the stiffness closed forms do not hold here: the load crosses a plate in bending: the slice at x = {}..{} mm ({}) carries it {} mm sideways between the sections on either side, {} times its thickness (validated up to {MAX_SPAN_RATIO}), so the part is softer than k_axial and k_bend say; check it with `softbot verify` or line the walls up", crate::numbers::fixed(v.x[1] * 1e3, 2), crate::numbers::fixed(v.x[2] * 1e3, 2),
                    names(&v.second), crate::numbers::fixed(span * 1e3, 2), crate::numbers::fixed(ratio, 1)),
                OutsideKind::Jump { ratio } => format!("warning: the stiffness closed forms are not validated here: {at} the section grows {}-fold (validated up to {}); check it with `softbot verify`", crate::numbers::fixed(ratio, 0), crate::numbers::fixed(MAX_SECTION_RATIO, 0)),
                OutsideKind::HeldEnd { length, footprint } => format!("warning: the junction term does not hold here: the end slice x = {}..{} mm ({}) is the larger side of its junction with {} and only {} mm long against that section's {} mm half-width; its face is a loaded end face, held flat, so the load enters it over the whole face instead of spreading from the smaller section as into a half-space, and the part is stiffer than k_axial (series+junction) says, between it and the series value (docs/physics.md, \"A thin end wall\"); check it with `softbot verify`",
                    crate::numbers::fixed(v.x[0].min(v.x[1]) * 1e3, 2), crate::numbers::fixed(if v.x[1] > v.x[0] { v.x[1] } else { v.x[2] } * 1e3, 2), names(&v.first), names(&v.second), crate::numbers::fixed(length * 1e3, 2), crate::numbers::fixed(footprint * 1e3, 2)),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::PrismValues;

    #[test]
    fn the_report_gives_every_quantity_as_the_physics_does() {
        let b = |h: f64, w: f64, l: f64, xc: f64, yc: f64| PrismValues {
            sign: 1.0,
            foot: false,
            h,
            w,
            l,
            xc,
            yc,
            zc: 0.1 * xc,
        };
        let prisms = [b(0.01, 0.02, 0.03, 0.0, 0.005), b(0.004, 0.01, 0.02, 0.025, 0.003)];
        let q = physics::quantities(&prisms, 1070.0, 1e5);
        let r = QuantitiesReport::of(&q);
        for quantity in Quantity::ALL {
            assert_eq!(r.get(quantity), q.get(quantity), "{}", quantity.name());
            assert!(r.get(quantity).is_some_and(|v| v != 0.0), "{}", quantity.name());
        }
    }
}
