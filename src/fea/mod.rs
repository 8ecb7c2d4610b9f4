//! The FEA stage: verify a solved design's stiffness by the finite-element method, with gmsh
//! and CalculiX run as subprocesses on files this stage writes.
//!
//! ```text
//! Job (the solid: signed boxes, E, ν)
//!   → geo     the .geo script: OpenCASCADE boxes, union of + minus −, size fields of a level
//!   → gmsh    mesh it: second-order tetrahedra (C3D10), Delaunay, exported as .inp
//!   → mesh    read it back, check it (no duplicate nodes), find the end faces
//!   → ccx     the CalculiX deck (ends held to planes, as the paper's FEA), solve, read RF_x
//! ```
//!
//! [`analyse`] refines level by level (the first two at once) until the axial stiffness changes
//! by less than the tolerance (1 %), stopping early when a mesh would exceed the node cap (memory grows with
//! the mesh: ~150k nodes took ~6 GB). [`analyse_all`] runs independent jobs in parallel when
//! there are cores for it. Everything is written into a [`Staging`] folder that becomes
//! `OUTDIR/fea` only when the run completes, so Ctrl-C (see [`tools::interrupted`]) leaves
//! neither stray processes nor partial files.

pub mod agreement;
pub mod ccx;
pub mod extrapolate;
pub mod geo;
pub mod mesh;
pub mod report;
pub mod tools;

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use serde::Serialize;

use std::fmt::Write as _;

use crate::diagnostic::{Error, ErrorKind, Span};
use crate::geometry::smooth;
use crate::model::{Model, Quantity, Segment};
use crate::solve::design::SolvedSegment;
use geo::{Level, SolidBox, Symmetry};
use tools::Tool;

/// A solid to analyse: signed boxes (mm) and an isotropic linear-elastic material.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    /// The file stem of its files (letters, digits, `_`, `-`, `.`).
    pub name: String,
    pub boxes: Vec<SolidBox>,
    /// Pa
    pub youngs: f64,
    pub poisson: f64,
    /// A smooth solid (`--smooth`): the CadQuery script that writes its B-rep as `solid.step`
    /// ([`crate::geometry::smooth::brep`]), meshed in place of the boxes (which still set the
    /// element sizes and the mirror planes).
    pub brep: Option<String>,
}

/// The B-rep file a smooth job's script writes.
pub const BREP_FILE: &str = "solid.step";

/// The CadQuery script that writes the B-rep of the smooth solid `recipe` as [`BREP_FILE`].
pub fn brep_script(recipe: &smooth::Recipe, what: &str) -> String {
    let mut script = String::from("import cadquery as cq\n\n");
    script.push_str(&smooth::brep::script("solid", what, recipe));
    let _ = writeln!(script, "if __name__ == \"__main__\":");
    let _ = writeln!(script, "    cq.exporters.export(solid(), \"{BREP_FILE}\")");
    script
}

/// Which prisms of a segment make the solid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Solid {
    /// The prisms that count for stiffness: the feet left out, as in the closed forms.
    #[default]
    Body,
    /// Every prism, feet included.
    Whole,
}

fn file_stem(name: &str) -> String {
    let s: String =
        name.chars().map(|c| if c.is_ascii_alphanumeric() || "_-.".contains(c) { c } else { '_' }).collect();
    if s.is_empty() || s.starts_with('.') {
        format!("s{s}")
    } else {
        s
    }
}

impl Job {
    /// The solid of `segment` at design point `x`.
    pub fn from_segment(segment: &Segment, x: &[f64], solid: Solid) -> Job {
        let values = segment.prism_values(x);
        let keep: Vec<usize> = (0..values.len()).filter(|&i| solid == Solid::Whole || !values[i].foot).collect();
        let index = |old: usize| keep.iter().position(|&k| k == old);
        let boxes = keep
            .iter()
            .map(|&i| SolidBox::from_prism(&segment.prisms[i], &values[i], segment.prisms[i].parent.and_then(index)))
            .collect();
        let suffix = if solid == Solid::Whole { "-whole" } else { "" };
        Job {
            name: file_stem(&format!("{}{suffix}", segment.name)),
            boxes,
            youngs: segment.material.youngs_modulus,
            poisson: segment.material.poisson,
            brep: None,
        }
    }

    /// The smooth solid of `segment` at design `x` with rounding `radius` (m): its B-rep
    /// built by CadQuery from the same pieces the smooth mesh was made of.
    pub fn smooth(segment: &Segment, x: &[f64], solid: Solid, radius: f64) -> Job {
        let recipe = smooth::Recipe::segment(segment, &segment.prism_values(x), segment.length_at(x), radius);
        let recipe = if solid == Solid::Whole { recipe } else { recipe.carrying() };
        let script = brep_script(&recipe, &format!("Segment {}", segment.name));
        Job { brep: Some(script), ..Job::from_segment(segment, x, solid) }
    }

    /// `n` copies of this solid joined end to end along x, `pitch` (m) apart: a body of `n`
    /// segments (the paper's Eq. 2 says its stiffness is the segment's over `n`).
    pub fn chain(&self, n: usize, pitch: f64) -> Job {
        let mut boxes = Vec::new();
        for i in 0..n {
            let dx = (i as f64 - (n as f64 - 1.0) / 2.0) * pitch * 1e3;
            let base = boxes.len();
            for b in &self.boxes {
                let mut c = b.shifted(dx);
                c.parent = b.parent.map(|p| p + base);
                c.name = format!("{}#{}", b.name, i + 1);
                boxes.push(c);
            }
        }
        Job { name: format!("{}-x{n}", self.name), boxes, brep: None, ..self.clone() }
    }

    /// A solid box `l × h × w` (m): the patch test's solid.
    pub fn solid_box(name: &str, l: f64, h: f64, w: f64, youngs: f64, poisson: f64) -> Job {
        let (l, h, w) = (l * 1e3, h * 1e3, w * 1e3);
        let b = SolidBox {
            name: name.into(),
            shape: crate::shape::ShapeKind::Box,
            sign: 1.0,
            lo: [-l / 2.0, 0.0, -w / 2.0],
            hi: [l / 2.0, h, w / 2.0],
            parent: None,
        };
        Job { name: file_stem(name), boxes: vec![b], youngs, poisson, brep: None }
    }
}

/// Settings of an FEA run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Options {
    /// The first and the last mesh level to try ([`Level::new`]).
    pub min_level: u32,
    pub max_level: u32,
    /// Converged when k_axial changes by less than this between two levels.
    pub tolerance: f64,
    /// Also solve the two bending cases (two more steps).
    pub bending: bool,
    /// The largest mesh (nodes) to solve; memory grows with it (~40 kB per node).
    pub max_nodes: usize,
    /// Cores for the FEA: jobs run in parallel up to this, each ccx gets the rest as threads.
    pub cores: usize,
    pub solid: Solid,
    /// Mesh only the part of a mirror-symmetric solid that [`Symmetry`] allows (a quarter of
    /// every bundled design): the same stiffness from a quarter of the nodes.
    pub symmetry: bool,
    /// Grade the mesh towards the re-entrant edges where a thin prism meets a larger one
    /// ([`Level::graded`]) and answer with the extrapolation of two graded levels
    /// ([`extrapolate::graded`]); a solid without such edges is refined uniformly either way.
    pub grading: bool,
    /// The uniform level of the rest of the solid on a graded level, and the growth of the
    /// element size away from the singular edges ([`Level::graded_on`]; 1 and
    /// [`geo::GROWTH`] unless a convergence study asks otherwise).
    pub rest_level: u32,
    pub growth: f64,
    /// ccx's equation solver.
    pub solver: ccx::Solver,
    /// Solve the first two levels at once, each on half the threads ([`analyse`]): the default,
    /// measured against one after the other in docs/performance.md ("The speed levers").
    pub parallel_levels: bool,
}

/// Bytes of memory ccx needs per mesh node, measured (150k nodes, ~6 GB), with a margin.
pub const BYTES_PER_NODE: u64 = 45_000;

/// The node cap that fits in `available` bytes of memory for `jobs` parallel solves.
pub fn node_cap(available: u64, jobs: usize) -> usize {
    ((available / jobs.max(1) as u64) / BYTES_PER_NODE).clamp(5_000, 400_000) as usize
}

/// MemAvailable from /proc/meminfo, bytes.
pub fn available_memory() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

impl Default for Options {
    fn default() -> Options {
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        let memory = available_memory().unwrap_or(4 << 30);
        Options {
            min_level: 1,
            max_level: 5,
            tolerance: 0.01,
            bending: false,
            max_nodes: node_cap(memory, 1),
            cores,
            solid: Solid::Body,
            symmetry: true,
            grading: true,
            rest_level: 1,
            growth: geo::GROWTH,
            solver: ccx::Solver::default(),
            parallel_levels: true,
        }
    }
}

/// One mesh level's result. Lengths SI.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LevelResult {
    pub level: u32,
    pub n_thin: f64,
    pub n_wall: f64,
    /// The element size asked for away from thin prisms, m.
    pub element_size: f64,
    /// The shortest and longest element edge of the mesh, m.
    pub h_min: f64,
    pub h_max: f64,
    /// The element size at the singular edges of a graded level, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub edge_size: Option<f64>,
    pub nodes: usize,
    pub elements: usize,
    /// N/m
    pub k_axial: f64,
    /// N·m/rad, when bending was solved.
    pub k_bend_y: Option<f64>,
    pub k_bend_z: Option<f64>,
    /// Wall-clock seconds of gmsh and of ccx.
    #[serde(skip)]
    pub mesh_seconds: f64,
    #[serde(skip)]
    pub solve_seconds: f64,
}

/// The outcome of [`analyse`]: every level solved, the last one the answer.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FeaResult {
    pub job: String,
    pub levels: Vec<LevelResult>,
    /// The last two levels agree to within the tolerance.
    pub converged: bool,
    /// |k_L − k_{L−1}| / k_L of the last two levels.
    pub change: Option<f64>,
    /// Why refinement stopped.
    pub stop: String,
    /// The files of the final level, relative to the staging folder.
    pub files: Vec<String>,
    /// An estimate of k_axial at a zero element size from the last three levels, when defined
    /// (informative: the answer stays the finest level's, see [`extrapolate`]).
    pub extrapolation: Option<extrapolate::Extrapolation>,
    /// The mirror planes used: only the part of the solid on their positive side was meshed.
    pub symmetry: Symmetry,
}

impl FeaResult {
    pub fn last(&self) -> &LevelResult {
        self.levels.last().expect("a result has at least one level")
    }
    /// The answer: the graded extrapolation when there is one, else the finest level's k.
    pub fn k_axial(&self) -> f64 {
        self.answer().map_or(self.last().k_axial, |e| e.k_axial)
    }
    /// The bending stiffnesses of the answer (N·m/rad), when bending was solved.
    pub fn k_bend(&self) -> (Option<f64>, Option<f64>) {
        match self.answer() {
            Some(e) => (e.k_bend_y, e.k_bend_z),
            None => (self.last().k_bend_y, self.last().k_bend_z),
        }
    }
    fn answer(&self) -> Option<&extrapolate::Extrapolation> {
        self.extrapolation.as_ref().filter(|e| e.answer)
    }
    pub fn seconds(&self) -> f64 {
        self.levels.iter().map(|l| l.mesh_seconds + l.solve_seconds).sum()
    }
}

/// The paths of gmsh and ccx.
#[derive(Debug, Clone, PartialEq)]
pub struct Tools {
    pub gmsh: PathBuf,
    pub ccx: PathBuf,
}

impl Tools {
    /// Find both on PATH; every missing one is an error saying how to install it.
    pub fn find() -> Result<Tools, Vec<Error>> {
        tools::find_all().map(|(gmsh, ccx)| Tools { gmsh, ccx })
    }
    /// `gmsh 4.8.4, CalculiX 2.20`, as the tools report themselves.
    pub fn versions(&self) -> String {
        let out = |p: &Path, arg: &str| {
            std::process::Command::new(p)
                .arg(arg)
                .stdin(std::process::Stdio::null())
                .output()
                .map(|o| format!("{}{}", String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr)))
                .unwrap_or_default()
        };
        let gmsh =
            out(&self.gmsh, "--version").lines().map(str::trim).find(|l| !l.is_empty()).unwrap_or("?").to_string();
        let ccx = out(&self.ccx, "-v");
        let ccx = ccx.split("Version").nth(1).map(|s| s.trim().to_string()).unwrap_or_else(|| "?".into());
        format!("gmsh {gmsh}, CalculiX {ccx}")
    }
}

fn tool_error(msg: impl Into<String>) -> Error {
    Error::new(ErrorKind::Tool, Span::default(), msg)
}

fn io_error(what: &str, path: &Path, e: std::io::Error) -> Error {
    tool_error(format!("cannot {what} {}: {e}", path.display()))
}

/// Mesh and solve `job` at one `level` in `dir`; `progress(status)`.
pub fn run_level(
    job: &Job,
    tools: &Tools,
    level: Level,
    options: &Options,
    threads: usize,
    dir: &Path,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<Option<LevelResult>, Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_error("create", dir, e))?;
    let name = &job.name;
    let sizes = geo::sizes(&job.boxes, level);
    let symmetry = if options.symmetry { Symmetry::of(&job.boxes) } else { Symmetry::default() };
    let brep = job.brep.is_some().then_some(BREP_FILE);
    if brep.is_some() {
        let from = dir.parent().unwrap_or(dir).join(BREP_FILE);
        std::fs::copy(&from, dir.join(BREP_FILE)).map_err(|e| io_error("copy", &from, e))?;
    }
    let script = geo::script(name, &job.boxes, &sizes, level, symmetry, brep);
    let geo_path = dir.join(format!("{name}.geo"));
    std::fs::write(&geo_path, script).map_err(|e| io_error("write", &geo_path, e))?;
    progress(&format!("level {} meshing", level.index));
    let mesh_file = format!("{name}-mesh.inp");
    let info = tools::run(
        Tool::Gmsh,
        &tools.gmsh,
        &["-3", "-nt", "1", "-format", "inp", "-o", &mesh_file, &format!("{name}.geo")],
        dir,
        &[],
        "gmsh.log",
        &mut |_| {},
    )?;
    let mesh_seconds = info.seconds;
    let mesh_path = dir.join(&mesh_file);
    let text = std::fs::read_to_string(&mesh_path).map_err(|e| io_error("read", &mesh_path, e))?;
    let mesh = mesh::parse_inp(&text).map_err(|e| tool_error(format!("gmsh's mesh of {name}: {e}")))?;
    mesh.check_duplicates().map_err(|e| {
        tool_error(format!("gmsh's mesh of {name}: {e}"))
            .hint("the .geo asks for the Delaunay mesher (Mesh.Algorithm3D = 1)")
    })?;
    if mesh.nodes.len() > options.max_nodes {
        return Ok(None);
    }
    let (lo_e, hi_e) = mesh.edge_range();
    let (_, hi) = mesh.bounds();
    let mut cases = vec![ccx::Case::Axial];
    if options.bending {
        // About the x_max face's mean node position; the condensation makes the choice moot.
        let face: Vec<[f64; 3]> = mesh.nodes_at_x(hi[0]).iter().filter_map(|&id| mesh.position(id)).collect();
        let n = face.len().max(1) as f64;
        let y0 = face.iter().map(|p| p[1]).sum::<f64>() / n;
        let z0 = if symmetry.z { 0.0 } else { face.iter().map(|p| p[2]).sum::<f64>() / n };
        cases.push(ccx::Case::BendZ { y0 });
        cases.push(ccx::Case::BendY { z0 });
    }
    let deck = ccx::deck(name, &mesh, job.youngs * 1e-6, job.poisson, &cases, symmetry, options.solver)
        .map_err(|_| tool_error(format!("the mesh of {name} has no end faces at x_min and x_max to hold")))?;
    let deck_path = dir.join(format!("{name}.inp"));
    std::fs::write(&deck_path, &deck.text).map_err(|e| io_error("write", &deck_path, e))?;
    drop(text);
    let nodes = mesh.nodes.len();
    let status = format!("level {} solving {} nodes", level.index, nodes);
    progress(&status);
    let threads = threads.max(1).to_string();
    let env = [("OMP_NUM_THREADS", threads.clone()), ("CCX_NPROC_EQUATION_SOLVER", threads)];
    let info = tools::run(Tool::Ccx, &tools.ccx, &["-i", name], dir, &env, "ccx.log", &mut |t| {
        if t.as_millis() % 1000 < 50 {
            progress(&format!("{status} ({} s)", t.as_secs()));
        }
    })?;
    let dat_path = dir.join(format!("{name}.dat"));
    let dat = std::fs::read_to_string(&dat_path).map_err(|e| io_error("read", &dat_path, e))?;
    let blocks = ccx::parse_dat(&dat, name)?;
    let k = ccx::stiffness(&deck, &blocks, name)?;
    if !(k.k_axial.is_finite() && k.k_axial > 0.0) {
        return Err(tool_error(format!("ccx gave {name} a stiffness of {} N/m", k.k_axial))
            .hint("the solid may fall apart (a gap between prisms) or the solve may have failed: see ccx.log"));
    }
    // Leave only what a user opens: the script, the meshes, the results and the logs.
    for ext in ["sta", "cvg", "12d"] {
        let _ = std::fs::remove_file(dir.join(format!("{name}.{ext}")));
    }
    let _ = std::fs::remove_file(dir.join("spooles.out"));
    Ok(Some(LevelResult {
        level: level.index,
        n_thin: level.n_thin,
        n_wall: level.n_wall,
        element_size: sizes.h * 1e-3,
        edge_size: (!sizes.edges.is_empty()).then_some(sizes.edge_size * 1e-3),
        h_min: lo_e * 1e-3,
        h_max: hi_e * 1e-3,
        nodes,
        elements: mesh.elements.len(),
        k_axial: k.k_axial,
        k_bend_y: k.k_bend_y,
        k_bend_z: k.k_bend_z,
        mesh_seconds,
        solve_seconds: info.seconds,
    }))
}

/// Write the B-rep of a smooth solid, `dir/solid.step`, by running its CadQuery `script` there.
fn build_brep(script: &str, dir: &Path, progress: &dyn Fn(&str)) -> Result<(), Error> {
    std::fs::create_dir_all(dir).map_err(|e| io_error("create", dir, e))?;
    let python = tools::find(Tool::Python)?;
    let path = dir.join("solid.py");
    std::fs::write(&path, script).map_err(|e| io_error("write", &path, e))?;
    progress("building the smooth B-rep (CadQuery)");
    tools::run(Tool::Python, &python, &["solid.py"], dir, &[], "cadquery.log", &mut |_| {})?;
    if !dir.join(BREP_FILE).is_file() {
        return Err(tool_error(format!("CadQuery wrote no {BREP_FILE} in {}", dir.display()))
            .hint("see cadquery.log there; the smooth solid's script is solid.py"));
    }
    Ok(())
}

/// Refine `job` from `options.min_level` until k_axial changes by less than the tolerance,
/// the last level or the node cap. The final level's files end up in `dir`.
///
/// Every answer needs two levels at least (the graded pair, or a change between two uniform
/// levels), so with [`Options::parallel_levels`] the first two levels are meshed and solved at
/// once, each ccx on half the threads (at least one; docs/performance.md, "The speed levers");
/// later levels, when needed, one at a time.
pub fn analyse(
    job: &Job,
    tools: &Tools,
    options: &Options,
    threads: usize,
    dir: &Path,
    progress: &(dyn Fn(&str) + Sync),
) -> Result<FeaResult, Error> {
    let mut levels: Vec<LevelResult> = Vec::new();
    let mut stop = format!("reached the last level, {}", options.max_level);
    let mut converged = false;
    let mut change = None;
    let mut best_dir: Option<PathBuf> = None;
    let graded = options.grading && !geo::singular_edges(&job.boxes, geo::thinnest_wall(&job.boxes)).is_empty();
    let mut extrapolation = None;
    // A smooth solid has no re-entrant edge (each is filleted): uniform levels.
    let graded = graded && job.brep.is_none();
    if let Some(script) = &job.brep {
        build_brep(script, dir, progress)?;
    }
    let first = options.min_level.max(1);
    let last = options.max_level.max(first);
    let solve = |index: u32, threads: usize, options: &Options| {
        let level =
            if graded { Level::graded_on(index, options.rest_level, options.growth) } else { Level::new(index) };
        let level_dir = dir.join(format!(".level{index}"));
        run_level(job, tools, level, options, threads, &level_dir, progress).map(|r| (r, level_dir))
    };
    let mut early = Vec::new();
    if options.parallel_levels && last > first {
        // Two solves share the memory: each gets half the node cap (a level over it is solved
        // again alone below). On one thread (segments already running side by side, as
        // caterpillar_mixed's three on two cores) both still go at once: the small segments
        // finish first and leave their core to the large one's second level.
        let half = (threads / 2).max(1);
        let shared = Options { max_nodes: options.max_nodes / 2, ..options.clone() };
        let (a, b) = std::thread::scope(|s| {
            let second = s.spawn(|| solve(first + 1, threads.saturating_sub(half).max(1), &shared));
            (solve(first, half, &shared), second.join().expect("no level panics"))
        });
        early = vec![a, b];
    }
    let mut early = early.into_iter();
    for index in first..=last {
        let (r, level_dir) = match early.next().transpose()? {
            Some((Some(r), level_dir)) => (Some(r), level_dir),
            _ => solve(index, threads, options)?,
        };
        let Some(r) = r else {
            let _ = std::fs::remove_dir_all(&level_dir);
            if levels.is_empty() {
                return Err(tool_error(format!(
                    "the coarsest mesh of {} (level {index}) has more nodes than the cap of {}",
                    job.name, options.max_nodes
                ))
                .hint("free memory or raise the cap with --fea-max-nodes"));
            }
            stop = format!("level {index} would exceed the cap of {} nodes (memory)", options.max_nodes);
            break;
        };
        if let Some(prev) = levels.last() {
            let c = (r.k_axial - prev.k_axial).abs() / r.k_axial;
            change = Some(c);
            converged = c < options.tolerance;
        }
        let k = r.k_axial;
        levels.push(r);
        if let Some(old) = best_dir.replace(level_dir) {
            let _ = std::fs::remove_dir_all(old);
        }
        if graded {
            // Converged when the finest level is within the tolerance of the extrapolation.
            extrapolation = extrapolate::graded(&levels);
            converged = extrapolation.as_ref().is_some_and(|e| (k - e.k_axial).abs() < options.tolerance * e.k_axial);
            if converged {
                stop = format!(
                    "level {index} is within {} % of the extrapolation to a zero edge size",
                    options.tolerance * 100.0
                );
                break;
            }
        } else if converged {
            stop = format!("k changed by less than {} % at level {index}", options.tolerance * 100.0);
            break;
        }
    }
    // A level solved ahead and not needed (the cap hit before it): its files go.
    for (_, level_dir) in early.flatten() {
        let _ = std::fs::remove_dir_all(level_dir);
    }
    // Move the final level's files up into `dir`.
    let mut files = Vec::new();
    if let Some(d) = best_dir {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(&d)
            .map_err(|e| io_error("read", &d, e))?
            .filter_map(|e| e.ok().map(|e| e.path()))
            .collect();
        entries.sort();
        for p in entries {
            let Some(file) = p.file_name().map(|f| f.to_string_lossy().into_owned()) else { continue };
            let to = dir.join(&file);
            std::fs::rename(&p, &to).map_err(|e| io_error("move", &p, e))?;
            files.push(file);
        }
        let _ = std::fs::remove_dir_all(&d);
    }
    let extrapolation = extrapolation.or_else(|| extrapolate::richardson(&levels));
    let symmetry = if options.symmetry { Symmetry::of(&job.boxes) } else { Symmetry::default() };
    Ok(FeaResult { job: job.name.clone(), levels, converged, change, stop, files, extrapolation, symmetry })
}

/// Analyse every job, up to `options.cores` at a time (each ccx gets the cores left over as
/// threads), job `i` in `dir/<job name>`. `progress(job, status)` may be called from any thread.
pub fn analyse_all(
    jobs: &[Job],
    tools: &Tools,
    options: &Options,
    dir: &Path,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Vec<Result<FeaResult, Error>> {
    let workers = options.cores.max(1).min(jobs.len().max(1));
    let threads = (options.cores.max(1) / workers).max(1);
    let mut per_job = options.clone();
    per_job.max_nodes = options.max_nodes.min(node_cap(available_memory().unwrap_or(u64::MAX / 2), workers));
    let next = AtomicUsize::new(0);
    let results: Mutex<Vec<Option<Result<FeaResult, Error>>>> = Mutex::new(vec![None; jobs.len()]);
    std::thread::scope(|s| {
        for _ in 0..workers {
            s.spawn(|| loop {
                let i = next.fetch_add(1, Ordering::SeqCst);
                let Some(job) = jobs.get(i) else { break };
                let r = if tools::interrupted() {
                    Err(tools::interrupted_error())
                } else {
                    analyse(job, tools, &per_job, threads, &dir.join(&job.name), &|m| progress(&job.name, m))
                };
                results.lock().expect("no worker panics")[i] = Some(r);
            });
        }
    });
    results.into_inner().expect("no worker panics").into_iter().map(|r| r.expect("every job ran")).collect()
}

/// A folder in OUTDIR that becomes `OUTDIR/fea` when [`Staging::commit`]ted, and is removed
/// when dropped otherwise (an error or Ctrl-C): no partial results are left behind.
#[derive(Debug)]
pub struct Staging {
    tmp: PathBuf,
    dest: PathBuf,
    done: bool,
}

impl Staging {
    pub fn new(out: &Path) -> Result<Staging, Error> {
        std::fs::create_dir_all(out).map_err(|e| io_error("create", out, e))?;
        let tmp = out.join(format!(".fea.tmp{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        std::fs::create_dir_all(&tmp).map_err(|e| io_error("create", &tmp, e))?;
        Ok(Staging { tmp, dest: out.join("fea"), done: false })
    }
    pub fn dir(&self) -> &Path {
        &self.tmp
    }
    /// Where the files will be once committed.
    pub fn dest(&self) -> &Path {
        &self.dest
    }
    /// Replace `OUTDIR/fea` with the staged files.
    pub fn commit(mut self) -> Result<(), Error> {
        if self.dest.exists() {
            std::fs::remove_dir_all(&self.dest).map_err(|e| io_error("replace", &self.dest, e))?;
        }
        std::fs::rename(&self.tmp, &self.dest).map_err(|e| io_error("move", &self.tmp, e))?;
        self.done = true;
        Ok(())
    }
}

impl Drop for Staging {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.tmp);
        }
    }
}

/// Run the FEA of every solved segment of `designs` (`designs[i]` for segment i) whose
/// closed-form stiffness is defined, and leave the files in `OUTDIR/fea/<segment>/`. Returns
/// each segment's `fea` entry (`None`: not analysed), a value for emit to put into the report.
/// On any error — a missing tool, a failed run, Ctrl-C — no file is left and every error is
/// returned.
pub fn verify(
    model: &Model,
    designs: &[SolvedSegment],
    options: &Options,
    out: &Path,
    timings: bool,
    progress: &(dyn Fn(&str, &str) + Sync),
) -> Result<Vec<Option<report::FeaReport>>, Vec<Error>> {
    let tools = Tools::find()?;
    let versions = tools.versions();
    let staging = Staging::new(out).map_err(|e| vec![e])?;
    let mut jobs = Vec::new();
    let mut owners = Vec::new();
    for (i, (seg, design)) in model.segments.iter().zip(designs).enumerate() {
        if !design.quantities.mass.is_finite() || design.quantities.k_axial.is_err() {
            continue;
        }
        jobs.push(match &design.smooth {
            Some(sm) => Job::smooth(seg, &sm.x, options.solid, sm.evaluation.solid.radius),
            None => Job::from_segment(seg, &design.x, options.solid),
        });
        owners.push(i);
    }
    let results = analyse_all(&jobs, &tools, options, staging.dir(), progress);
    if tools::interrupted() {
        return Err(vec![tools::interrupted_error()]);
    }
    let mut errors = Vec::new();
    let mut entries = vec![None; designs.len()];
    for (i, (job, r)) in owners.into_iter().zip(jobs.iter().zip(results)) {
        match r {
            Ok(r) => {
                let (seg, design) = (&model.segments[i], &designs[i]);
                let k_target = design.targets.iter().find(|t| t.quantity == Quantity::KAxial).map(|t| t.value);
                let prefix = format!("fea/{}", job.name);
                let cx = report::Context { solid: options.solid, tools: &versions, files_prefix: &prefix, timings };
                entries[i] = Some(match &design.smooth {
                    Some(sm) => report::smooth_fea_report(seg, sm, k_target, &r, cx),
                    None => report::fea_report(seg, &design.x, k_target, &r, cx),
                });
            }
            Err(e) => errors.push(e),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    staging.commit().map_err(|e| vec![e])?;
    Ok(entries)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn staging_is_removed_unless_committed() {
        let out = std::env::temp_dir().join(format!("softbot-staging-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&out);
        {
            let s = Staging::new(&out).unwrap();
            std::fs::write(s.dir().join("partial.frd"), "x").unwrap();
        }
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0, "a dropped staging folder leaves nothing");
        std::fs::create_dir_all(out.join("fea/old")).unwrap();
        let s = Staging::new(&out).unwrap();
        std::fs::write(s.dir().join("new.frd"), "x").unwrap();
        s.commit().unwrap();
        assert!(out.join("fea/new.frd").is_file() && !out.join("fea/old").exists());
        let names: Vec<_> = std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name()).collect();
        assert_eq!(names, vec![std::ffi::OsString::from("fea")]);
        let _ = std::fs::remove_dir_all(&out);
    }

    #[test]
    fn jobs_leave_out_the_feet_and_chain_end_to_end() {
        let text =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/specs/flexible_hitch.softbot")).unwrap();
        let model = crate::frontend::check("spec", &text, &[]).model.unwrap();
        let seg = &model.segments[0];
        let body = Job::from_segment(seg, &seg.start(), Solid::Body);
        let names: Vec<&str> = body.boxes.iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["body", "cavity", "hitch", "hitch[-x]"]);
        assert_eq!(body.boxes[1].parent, Some(0));
        assert_eq!((body.youngs, body.poisson), (0.26e6, 0.49));
        let whole = Job::from_segment(seg, &seg.start(), Solid::Whole);
        assert_eq!(whole.boxes.len(), seg.prisms.len());
        assert_eq!(whole.name, "hitch_segment-whole");
        // the hitches span the segment length, 38.6 mm
        let (lo, hi) = body.boxes.iter().fold((f64::MAX, f64::MIN), |(l, h), b| (l.min(b.lo[0]), h.max(b.hi[0])));
        assert!((hi - lo - 38.6).abs() < 1e-9);
        let three = body.chain(3, seg.length);
        assert_eq!(three.boxes.len(), 12);
        assert_eq!(three.boxes[5].parent, Some(4));
        let (lo3, hi3) = three.boxes.iter().fold((f64::MAX, f64::MIN), |(l, h), b| (l.min(b.lo[0]), h.max(b.hi[0])));
        assert!((hi3 - lo3 - 3.0 * 38.6).abs() < 1e-9 && (lo3 + hi3).abs() < 1e-9);
    }

    #[test]
    fn the_node_cap_follows_memory() {
        assert_eq!(node_cap(6_750_000_000, 1), 150_000);
        assert_eq!(node_cap(6_750_000_000, 2), 75_000);
        assert_eq!(node_cap(0, 1), 5_000);
        assert_eq!(file_stem("a b/c"), "a_b_c");
        assert_eq!(file_stem(".x"), "s.x");
    }
}
