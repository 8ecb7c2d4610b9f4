//! report.json as report.html reads it: the fields the page draws, read back from the JSON
//! text (so `softbot report report.json` redraws an old run exactly as `compile` drew it).
//! Fields a report may lack (an older run, a run without FEA or molds) default to empty.
//! The schema is docs/report.md; every value is SI.

use serde::{Deserialize, Deserializer};

/// A number that report.json may hold as `null` (serde_json writes a non-finite f64 so: a
/// design evaluated where an expression is undefined); read back as NaN, drawn as nothing.
fn or_nan<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// Three such numbers.
fn or_nan3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = <[Option<f64>; 3]>::deserialize(d)?;
    Ok(v.map(|x| x.unwrap_or(f64::NAN)))
}

#[derive(Debug, Clone, Deserialize)]
pub struct Report {
    pub spec: String,
    #[serde(default)]
    pub segments: Vec<Segment>,
    #[serde(default)]
    pub body: Vec<Body>,
    #[serde(default)]
    pub molds: Vec<Mold>,
    #[serde(default)]
    pub run: Option<Run>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Run {
    pub command: String,
    pub spec_file: String,
    pub spec_sha256: String,
    pub softbot_version: String,
    #[serde(default)]
    pub flags: Vec<String>,
    pub seed: u64,
    pub starts: usize,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Material {
    pub name: String,
    pub density: f64,
    pub youngs_modulus: f64,
    pub poisson: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Target {
    pub target: f64,
    pub achieved: Option<f64>,
    pub rel_error: Option<f64>,
    pub tolerance_kind: String,
    pub tolerance: f64,
    pub met: bool,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Quantities {
    #[serde(deserialize_with = "or_nan")]
    pub mass: f64,
    #[serde(deserialize_with = "or_nan3")]
    pub com: [f64; 3],
    #[serde(deserialize_with = "or_nan3")]
    pub principal_inertia: [f64; 3],
    pub k_axial: Option<f64>,
    pub k_bend_y: Option<f64>,
    pub k_bend_z: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Variable {
    pub name: String,
    /// Absent from reports written before the unit was recorded: the page then says "SI".
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(deserialize_with = "or_nan")]
    pub value: f64,
    pub min: f64,
    pub max: f64,
    pub at_bound: Option<String>,
    pub multiplier: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Prism {
    pub name: String,
    pub sign: i8,
    pub foot: bool,
    pub parent: Option<String>,
    pub mirror_of: Option<String>,
    #[serde(deserialize_with = "or_nan")]
    pub h: f64,
    #[serde(deserialize_with = "or_nan")]
    pub w: f64,
    #[serde(deserialize_with = "or_nan")]
    pub l: f64,
    #[serde(deserialize_with = "or_nan")]
    pub xc: f64,
    #[serde(deserialize_with = "or_nan")]
    pub yc: f64,
    #[serde(deserialize_with = "or_nan")]
    pub zc: f64,
}

impl Prism {
    /// Every size and centre is a number (a report may hold `null` for an undefined one).
    pub fn finite(&self) -> bool {
        [self.h, self.w, self.l, self.xc, self.yc, self.zc].iter().all(|v| v.is_finite())
    }

    /// The box's lowest and highest corner (x, y, z), m: l along x, h along y, w along z.
    pub fn corners(&self) -> super::svg::Corners {
        let (c, s) = ([self.xc, self.yc, self.zc], [self.l, self.h, self.w]);
        ([0, 1, 2].map(|k| c[k] - s[k] / 2.0), [0, 1, 2].map(|k| c[k] + s[k] / 2.0))
    }
}

#[derive(Debug, Clone, Deserialize)]
pub struct Constraint {
    pub name: String,
    pub kind: String,
    pub relation: String,
    #[serde(default)]
    pub unit: Option<String>,
    #[serde(deserialize_with = "or_nan")]
    pub value: f64,
    #[serde(deserialize_with = "or_nan")]
    pub bound: f64,
    pub active: bool,
    #[serde(deserialize_with = "or_nan")]
    pub violation: f64,
    pub multiplier: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Solver {
    pub method: String,
    pub starts: usize,
    pub feasible_starts: usize,
    pub iterations: usize,
    pub evaluations: usize,
    pub status: String,
    pub objective: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Anchor {
    pub name: String,
    #[serde(deserialize_with = "or_nan3")]
    pub position: [f64; 3],
}

#[derive(Debug, Clone, Deserialize)]
pub struct Segment {
    pub name: String,
    pub material: Material,
    /// Keyed by quantity name; the page lists them in the report's order (mass, com_x, ...).
    #[serde(default)]
    pub targets: std::collections::BTreeMap<String, Target>,
    pub mean_rel_error: Option<f64>,
    pub met: bool,
    pub feasible: bool,
    pub quantities: Option<Quantities>,
    #[serde(default)]
    pub variables: Vec<Variable>,
    #[serde(default)]
    pub prisms: Vec<Prism>,
    #[serde(default)]
    pub constraints: Vec<Constraint>,
    pub solver: Option<Solver>,
    #[serde(default)]
    pub notes: Vec<String>,
    #[serde(default)]
    pub fea: Option<Fea>,
    #[serde(default)]
    pub anchors: Vec<Anchor>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Body {
    pub name: String,
    pub segment: String,
    pub count: u32,
    #[serde(deserialize_with = "or_nan")]
    pub length: f64,
    pub segment_offsets: Vec<f64>,
    #[serde(deserialize_with = "or_nan")]
    pub mass: f64,
    #[serde(deserialize_with = "or_nan3")]
    pub com: [f64; 3],
    #[serde(deserialize_with = "or_nan3")]
    pub principal_inertia: [f64; 3],
    pub k_axial: Option<f64>,
    pub k_axial_series_of_segments: Option<f64>,
    pub joints_ok: bool,
    #[serde(default)]
    pub notes: Vec<String>,
    #[serde(default)]
    pub anchors: Vec<Anchor>,
    #[serde(default)]
    pub springs: Vec<Spring>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Spring {
    pub from: String,
    pub to: String,
    pub rest_length: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct ClosedForms {
    pub series: Option<f64>,
    #[serde(rename = "series+junction")]
    pub series_junction: Option<f64>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Level {
    pub level: u32,
    pub nodes: usize,
    pub elements: usize,
    pub k_axial: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct LoopStep {
    pub iteration: usize,
    pub solved_for: f64,
    pub k_model: f64,
    pub k_fea: f64,
    pub level: u32,
    pub c: f64,
    pub rel_error: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct FeaLoop {
    pub target: f64,
    pub tolerance: f64,
    pub converged: bool,
    pub iterations: Vec<LoopStep>,
    pub account: String,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Fea {
    pub solid: String,
    pub tools: String,
    pub method: String,
    pub boundary_conditions: String,
    pub k_axial: f64,
    pub level: u32,
    pub k_axial_target: Option<f64>,
    pub target_rel_error: Option<f64>,
    pub stiffness_model: String,
    pub closed_form: ClosedForms,
    pub ratio_series: Option<f64>,
    #[serde(rename = "ratio_series+junction")]
    pub ratio_series_junction: Option<f64>,
    pub converged: bool,
    pub change: Option<f64>,
    pub stop: String,
    #[serde(default)]
    pub levels: Vec<Level>,
    #[serde(rename = "loop", default)]
    pub fea_loop: Option<FeaLoop>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct MoldPart {
    pub name: String,
    pub role: String,
    pub stl: String,
    pub volume: f64,
    /// Absent from reports written before the bounds were recorded.
    #[serde(default)]
    pub bounds: Option<[[f64; 3]; 2]>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Channel {
    pub at: [f64; 3],
    pub side: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Key {
    pub at: [f64; 3],
    pub size: [f64; 3],
}

#[derive(Debug, Clone, Deserialize)]
pub struct PrintHole {
    pub void: String,
    pub at: [f64; 3],
    pub size: [f64; 3],
}

#[derive(Debug, Clone, Deserialize)]
pub struct Silicone {
    pub part_volume: f64,
    pub cast_volume: f64,
    pub channel_volume: f64,
    pub total_ml: f64,
    pub density: f64,
    pub total_g: f64,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Mold {
    pub name: String,
    pub parting: f64,
    pub parting_from: String,
    pub block_size: [f64; 3],
    pub wall: f64,
    pub clearance: f64,
    pub parts: Vec<MoldPart>,
    #[serde(default)]
    pub sprues: Vec<Channel>,
    #[serde(default)]
    pub vents: Vec<Channel>,
    #[serde(default)]
    pub key_pockets: Vec<Key>,
    #[serde(default)]
    pub print_holes: Vec<PrintHole>,
    pub silicone: Silicone,
    #[serde(default)]
    pub notes: Vec<String>,
}
