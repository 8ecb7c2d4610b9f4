//! The CalculiX input deck of one mesh and the reaction forces read back from its `.dat`.
//!
//! Units: mm, N, MPa. Boundary conditions as in the paper's FEA: `u_x = 0` on the `x_min`
//! face and a prescribed `u_x` on the `x_max` face, both faces free in y and z, plus the three
//! least constraints against rigid-body motion (translation in y and z, rotation about x) at
//! two nodes of the `x_min` face — statically determinate, so they carry no force.
//!
//! One step per load case:
//! 1. axial: `u_x = δ` on `x_max`; `k = Σ RF_x / δ`;
//! 2. bending about z: `u_x = θ (y − y₀)` on `x_max` (the face turned by θ about the line
//!    `y = y₀` parallel to z);
//! 3. bending about y: `u_x = θ (z − z₀)`.
//!
//! The turned face also pushes or pulls unless `y₀` is the neutral axis, so the bending
//! stiffness is condensed from the 2×2 stiffness of the face's two motions:
//! `k_bend = K_θθ − K_θδ² / K_δδ` — the moment per radian at zero net axial force.

use std::fmt::Write;

use super::geo::Symmetry;
use super::mesh::Mesh;
use crate::diagnostic::Error;

/// The prescribed end-face displacement of the axial case, as a fraction of the length.
pub const STRAIN: f64 = 0.01;
/// The prescribed rotation of the bending cases, rad.
pub const THETA: f64 = 0.01;

/// The equation solver ccx uses (`*STATIC, SOLVER=...`): the direct SPOOLES (ccx's default in
/// the Debian build) or its built-in iterative solver with diagonal scaling, as right and 7×
/// leaner in memory but 1.7× slower (docs/performance.md, "The speed levers"). Its other
/// iterative solver, ITERATIVE CHOLESKY, is not offered: it stops with the reaction force 14 %
/// off on these nearly incompressible solids.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Solver {
    #[default]
    Spooles,
    IterativeScaling,
}

impl Solver {
    /// The name `--fea-solver` takes.
    pub fn name(self) -> &'static str {
        match self {
            Solver::Spooles => "spooles",
            Solver::IterativeScaling => "iterative-scaling",
        }
    }
    pub fn from_name(name: &str) -> Option<Solver> {
        [Solver::Spooles, Solver::IterativeScaling].into_iter().find(|s| s.name() == name)
    }
    /// The `*STATIC` line of a step.
    fn keyword(self) -> &'static str {
        match self {
            Solver::Spooles => "*STATIC",
            Solver::IterativeScaling => "*STATIC, SOLVER=ITERATIVE SCALING",
        }
    }
}

/// One load case (one step of the deck).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Case {
    Axial,
    /// Rotation about z through `y = y₀` (mm): vertical bending, `k_bend_z`.
    BendZ {
        y0: f64,
    },
    /// Rotation about y through `z = z₀` (mm): lateral bending, `k_bend_y`.
    BendY {
        z0: f64,
    },
}

/// A deck and what is needed to read its results.
#[derive(Debug, Clone, PartialEq)]
pub struct Deck {
    pub text: String,
    pub cases: Vec<Case>,
    /// The x_max face's nodes with their positions (mm).
    pub xmax: Vec<(u64, [f64; 3])>,
    /// δ of the axial case, mm.
    pub delta: f64,
    pub xmin_nodes: usize,
    /// Only `z ≥ 0` is meshed ([`Symmetry`]): bending about y is odd in z, so it has no
    /// coupling to the axial motion to condense (the part's own net force is not the solid's).
    pub z_symmetric: bool,
}

/// Why no deck can be made.
#[derive(Debug, Clone, PartialEq)]
pub enum DeckError {
    /// An end face has too few nodes to be held (no material at x_min or x_max).
    NoEndFace,
}

/// A number as CalculiX reads it: at most 20 characters a field, so 14 significant digits.
fn num(v: f64) -> String {
    if v == 0.0 {
        "0.0".into()
    } else {
        format!("{v:.13e}")
    }
}

fn bc(out: &mut String, id: u64, dof: usize, value: f64) {
    let _ = writeln!(out, "{id}, {dof}, {dof}, {}", num(value));
}

/// The deck of `mesh` with Young's modulus `e_mpa` (MPa) and Poisson's ratio `nu`.
///
/// `mesh` is the part of the solid that `symmetry` says ([`Symmetry`]): with `x`, its x_min
/// face is the plane `x = 0`, held at `u_x = 0` as every x_min face is; with `z`, the plane
/// `z = 0` (set ZSYM) has `u_z = 0` for the cases even in z (axial, bending about z) and
/// `u_x = u_y = 0` for the odd one (bending about y, which then turns about `z₀ = 0`), and the
/// rigid-body constraints shrink to the one motion the plane leaves free.
pub fn deck(
    title: &str,
    mesh: &Mesh,
    e_mpa: f64,
    nu: f64,
    cases: &[Case],
    symmetry: Symmetry,
    solver: Solver,
) -> Result<Deck, DeckError> {
    let (lo, hi) = mesh.bounds();
    let xmin = mesh.nodes_at_x(lo[0]);
    let zsym = if symmetry.z { mesh.nodes_at(2, 0.0) } else { Vec::new() };
    let xmax_ids = mesh.nodes_at_x(hi[0]);
    if xmin.len() < 3 || xmax_ids.len() < 3 {
        return Err(DeckError::NoEndFace);
    }
    let pos = |id: u64| mesh.position(id).expect("face nodes are mesh nodes");
    let xmax: Vec<(u64, [f64; 3])> = xmax_ids.iter().map(|&id| (id, pos(id))).collect();
    // Rigid-body constraints: node a nearest the x_min face's centre holds y and z; node b,
    // the node of that face farthest from a in y (or in z when the face is flat in y), holds
    // the rotation about x.
    let n = xmin.len() as f64;
    let centre = xmin.iter().fold([0.0; 3], |c, &id| {
        let p = pos(id);
        [c[0], c[1] + p[1] / n, c[2] + p[2] / n]
    });
    let d2 = |p: [f64; 3], q: [f64; 3]| (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2);
    let a = *xmin.iter().min_by(|&&p, &&q| d2(pos(p), centre).total_cmp(&d2(pos(q), centre))).expect("nodes");
    let pa = pos(a);
    let b_y =
        *xmin.iter().max_by(|&&p, &&q| (pos(p)[1] - pa[1]).abs().total_cmp(&(pos(q)[1] - pa[1]).abs())).expect("nodes");
    let b_z =
        *xmin.iter().max_by(|&&p, &&q| (pos(p)[2] - pa[2]).abs().total_cmp(&(pos(q)[2] - pa[2]).abs())).expect("nodes");
    let (b, b_dof) = if (pos(b_y)[1] - pa[1]).abs() >= (pos(b_z)[2] - pa[2]).abs() { (b_y, 3) } else { (b_z, 2) };

    let delta = STRAIN * (hi[0] - lo[0]);
    let mut t = String::with_capacity(mesh.nodes.len() * 60 + mesh.elements.len() * 70);
    let _ = writeln!(t, "** {title}: generated by softbot. Units mm, N, MPa. Run: ccx -i JOBNAME");
    let _ = writeln!(t, "*NODE, NSET=NALL");
    for (id, p) in &mesh.nodes {
        let _ = writeln!(t, "{id}, {}, {}, {}", num(p[0]), num(p[1]), num(p[2]));
    }
    let _ = writeln!(t, "*ELEMENT, TYPE=C3D10, ELSET=EALL");
    for (id, nodes) in &mesh.elements {
        let _ = write!(t, "{id}");
        for n in nodes {
            let _ = write!(t, ", {n}");
        }
        t.push('\n');
    }
    let set = |t: &mut String, name: &str, ids: &[u64]| {
        let _ = writeln!(t, "*NSET, NSET={name}");
        for chunk in ids.chunks(12) {
            let line: Vec<String> = chunk.iter().map(|i| i.to_string()).collect();
            let _ = writeln!(t, "{},", line.join(", "));
        }
    };
    set(&mut t, "XMIN", &xmin);
    set(&mut t, "XMAX", &xmax_ids);
    if symmetry.z {
        set(&mut t, "ZSYM", &zsym);
    }
    let _ = writeln!(t, "*MATERIAL, NAME=SILICONE\n*ELASTIC\n{}, {}", num(e_mpa), num(nu));
    let _ = writeln!(t, "*SOLID SECTION, ELSET=EALL, MATERIAL=SILICONE");
    for (i, case) in cases.iter().enumerate() {
        let what = match case {
            Case::Axial => format!("axial: u_x = {delta:?} mm on x_max"),
            Case::BendZ { y0 } => format!("bending about z: u_x = {THETA:?} (y - {y0:?}) on x_max"),
            Case::BendY { z0 } => format!("bending about y: u_x = {THETA:?} (z - {z0:?}) on x_max"),
        };
        let _ = writeln!(t, "** step {}: {what}", i + 1);
        let _ = writeln!(t, "*STEP\n{}", solver.keyword());
        let _ = writeln!(t, "{}", if i == 0 { "*BOUNDARY" } else { "*BOUNDARY, OP=NEW" });
        let _ = writeln!(t, "XMIN, 1, 1, 0.0");
        match (symmetry.z, case) {
            (false, _) => {
                bc(&mut t, a, 2, 0.0);
                bc(&mut t, a, 3, 0.0);
                bc(&mut t, b, b_dof, 0.0);
            }
            (true, Case::BendY { .. }) => {
                let _ = writeln!(t, "ZSYM, 1, 2, 0.0");
                bc(&mut t, a, 3, 0.0);
            }
            (true, _) => {
                let _ = writeln!(t, "ZSYM, 3, 3, 0.0");
                bc(&mut t, a, 2, 0.0);
            }
        }
        match case {
            Case::Axial => {
                let _ = writeln!(t, "XMAX, 1, 1, {}", num(delta));
            }
            Case::BendZ { y0 } => xmax.iter().for_each(|(id, p)| bc(&mut t, *id, 1, THETA * (p[1] - y0))),
            Case::BendY { z0 } => xmax.iter().for_each(|(id, p)| bc(&mut t, *id, 1, THETA * (p[2] - z0))),
        }
        let _ = writeln!(t, "*NODE PRINT, NSET=XMAX, TOTALS=YES\nRF");
        let _ = writeln!(t, "*NODE FILE\nU, RF\n*EL FILE\nS");
        let _ = writeln!(t, "*END STEP");
    }
    Ok(Deck { text: t, cases: cases.to_vec(), xmax, delta, xmin_nodes: xmin.len(), z_symmetric: symmetry.z })
}

/// The node-wise forces of one step: (node, [fx, fy, fz]).
pub type NodeForces = Vec<(u64, [f64; 3])>;

/// The node-wise forces of each `*NODE PRINT` block of a `.dat`, in order (one per step):
/// (node, [fx, fy, fz]). `name`: the job's, for the error when ccx wrote what is not one.
pub fn parse_dat(text: &str, name: &str) -> Result<Vec<NodeForces>, Error> {
    let mut blocks: Vec<NodeForces> = Vec::new();
    let mut in_block = false;
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if l.starts_with("forces (fx,fy,fz)") {
            blocks.push(Vec::new());
            in_block = true;
            continue;
        }
        if l.is_empty() {
            continue;
        }
        if !in_block {
            continue;
        }
        let f: Vec<&str> = l.split_whitespace().collect();
        let row = (f.len() == 4).then(|| {
            let id = f[0].parse::<u64>().ok()?;
            let v: Vec<f64> = f[1..].iter().filter_map(|s| s.parse().ok()).collect();
            (v.len() == 3).then(|| (id, [v[0], v[1], v[2]]))
        });
        match row.flatten() {
            Some(r) => blocks.last_mut().expect("in a block").push(r),
            None if f.first().is_some_and(|w| w.chars().all(|c| c.is_ascii_digit())) => {
                return Err(unreadable(name, format_args!("line {} of the .dat is not a node force: `{l}`", i + 1)))
            }
            None => in_block = false,
        }
    }
    Ok(blocks)
}

/// Stiffnesses from a deck's reaction forces, SI: (k_axial N/m, k_bend_z, k_bend_y N·m/rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stiffness {
    pub k_axial: f64,
    pub k_bend_y: Option<f64>,
    pub k_bend_z: Option<f64>,
}

/// ccx's results for job `name` do not say what the deck asked: `why`.
fn unreadable(name: &str, why: impl std::fmt::Display) -> Error {
    super::tool_error(format!("ccx's results for {name}: {why}"))
}

/// Evaluate the stiffnesses of `deck` (of job `name`) from the node forces of its steps.
pub fn stiffness(deck: &Deck, blocks: &[NodeForces], name: &str) -> Result<Stiffness, Error> {
    let bad = |why: String| unreadable(name, why);
    if blocks.len() != deck.cases.len() {
        return Err(bad(format!("the .dat has {} force blocks for {} steps", blocks.len(), deck.cases.len())));
    }
    let position: std::collections::HashMap<u64, [f64; 3]> = deck.xmax.iter().copied().collect();
    let mut k_dd = None;
    let (mut k_y, mut k_z) = (None, None);
    for (case, block) in deck.cases.iter().zip(blocks) {
        if block.len() != deck.xmax.len() {
            return Err(bad(format!("{} node forces for the {} nodes of x_max", block.len(), deck.xmax.len())));
        }
        let mut force = 0.0;
        let mut moment = 0.0;
        for (id, f) in block {
            let p = position.get(id).ok_or_else(|| bad(format!("node {id} is not on x_max")))?;
            force += f[0];
            moment += match case {
                Case::Axial => 0.0,
                Case::BendZ { y0 } => f[0] * (p[1] - y0),
                Case::BendY { z0 } => f[0] * (p[2] - z0),
            };
        }
        match case {
            Case::Axial => k_dd = Some(force / deck.delta),
            Case::BendZ { .. } | Case::BendY { .. } => {
                let kdd = k_dd.ok_or_else(|| bad("the axial step must come first".into()))?;
                let odd = deck.z_symmetric && matches!(case, Case::BendY { .. });
                let (k_tt, k_td) = (moment / THETA, if odd { 0.0 } else { force / THETA });
                let k = (k_tt - k_td * k_td / kdd) * 1e-3; // N mm → N m
                if matches!(case, Case::BendZ { .. }) {
                    k_z = Some(k);
                } else {
                    k_y = Some(k);
                }
            }
        }
    }
    let k_axial = k_dd.ok_or_else(|| bad("no axial step".into()))? * 1e3; // N/mm → N/m
    Ok(Stiffness { k_axial, k_bend_y: k_y, k_bend_z: k_z })
}

#[cfg(test)]
mod tests {
    use super::*;

    const DAT: &str = "
 forces (fx,fy,fz) for set XMAX and time  0.1000000E+01

        13  1.000000E+00  0.000000E+00  0.000000E+00
        14  2.000000E+00  1.000000E-17  0.000000E+00

 total force (fx,fy,fz) for set XMAX and time  0.1000000E+01

        3.000000E+00  0.000000E+00  0.000000E+00

 forces (fx,fy,fz) for set XMAX and time  0.2000000E+01

        13 -1.000000E-02  0.000000E+00  0.000000E+00
        14  3.000000E-02  0.000000E+00  0.000000E+00

 total force (fx,fy,fz) for set XMAX and time  0.2000000E+01

        2.000000E-02  0.000000E+00  0.000000E+00
";

    #[test]
    fn reads_node_forces_per_step_and_condenses_bending() {
        let blocks = parse_dat(DAT, "job").unwrap();
        assert_eq!(blocks.len(), 2);
        assert_eq!(blocks[0], vec![(13, [1.0, 0.0, 0.0]), (14, [2.0, 1e-17, 0.0])]);
        let deck = Deck {
            text: String::new(),
            cases: vec![Case::Axial, Case::BendZ { y0: 0.0 }],
            xmax: vec![(13, [10.0, -1.0, 0.0]), (14, [10.0, 1.0, 0.0])],
            delta: 0.1,
            xmin_nodes: 3,
            z_symmetric: false,
        };
        let k = stiffness(&deck, &blocks, "job").unwrap();
        assert!((k.k_axial - 3.0 / 0.1 * 1e3).abs() < 1e-9);
        // K_θθ = (0.01 + 0.03)/0.01 = 4 N mm, K_θδ = 0.02/0.01 = 2 N, K_δδ = 30 N/mm
        let expect = (4.0 - 4.0 / 30.0) * 1e-3;
        assert!((k.k_bend_z.unwrap() - expect).abs() < 1e-12, "{k:?}");
        assert_eq!(k.k_bend_y, None);
    }

    #[test]
    fn a_truncated_dat_is_an_error() {
        assert!(stiffness(
            &Deck {
                text: String::new(),
                cases: vec![Case::Axial],
                xmax: vec![],
                delta: 1.0,
                xmin_nodes: 0,
                z_symmetric: false
            },
            &[],
            "job"
        )
        .is_err());
        let e = parse_dat(" forces (fx,fy,fz) for set XMAX\n 12 1.0 x 3\n", "job").unwrap_err();
        assert_eq!(e.message, "ccx's results for job: line 2 of the .dat is not a node force: `12 1.0 x 3`");
    }
}
