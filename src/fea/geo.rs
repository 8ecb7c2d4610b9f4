//! The solid of a segment as a gmsh `.geo` script: OpenCASCADE boxes, the union of the
//! positive prisms minus the union of the voids, and the mesh-size fields of one refinement
//! level.
//!
//! Lengths in the script are millimetres. The mesh is second-order tetrahedra with straight
//! edges (C3D10), from gmsh's Delaunay 3-D mesher: its HXT mesher was seen to leave duplicate
//! nodes, which crack the mesh (the mesh check in [`super::mesh`] catches that).

use std::fmt::Write;

use crate::model::{Prism, PrismValues};
use crate::shape::ShapeKind;

/// A primitive of the solid by its bounding box, in mm, and its shape (whose row of the
/// function table writes its gmsh statement from that box).
#[derive(Debug, Clone, PartialEq)]
pub struct SolidBox {
    pub name: String,
    pub shape: ShapeKind,
    /// +1 material, −1 a void.
    pub sign: f64,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// For a void: the index of the box it is cut from.
    pub parent: Option<usize>,
}

impl SolidBox {
    /// Prism `prism` of a segment at the design `p`.
    pub fn from_prism(prism: &Prism, p: &PrismValues<f64>, parent: Option<usize>) -> SolidBox {
        let mm = 1e3;
        let c = [p.xc * mm, p.yc * mm, p.zc * mm];
        let d = [p.l.abs() * mm, p.h.abs() * mm, p.w.abs() * mm];
        SolidBox {
            name: prism.name.clone(),
            shape: prism.shape,
            sign: p.sign,
            lo: [c[0] - d[0] / 2.0, c[1] - d[1] / 2.0, c[2] - d[2] / 2.0],
            hi: [c[0] + d[0] / 2.0, c[1] + d[1] / 2.0, c[2] + d[2] / 2.0],
            parent,
        }
    }
    pub fn size(&self, axis: usize) -> f64 {
        self.hi[axis] - self.lo[axis]
    }
    /// The box moved by `dx` mm along x.
    pub fn shifted(&self, dx: f64) -> SolidBox {
        let mut b = self.clone();
        b.lo[0] += dx;
        b.hi[0] += dx;
        b
    }
}

/// The mirror planes of a solid that the FEA uses to mesh only a part of it: `x = 0`
/// (fore-aft) and `z = 0` (bilateral).
///
/// Pulled or bent end to end, a solid symmetric about `x = 0` has `u_x` odd in x (after a
/// rigid shift), so the plane `x = 0` stays in place: the half `x ≥ 0` with `u_x = 0` there and
/// `δ/2` on its end carries the whole solid's force. Symmetric about `z = 0`, the axial case and
/// bending about z are even in z (`u_z = 0` on `z = 0`) and bending about y is odd (`u_x = u_y = 0`
/// on `z = 0`); the half `z ≥ 0` carries half the force and half the moment. Either way the
/// stiffness (force over the part's own end displacement or turn) is the whole solid's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
pub struct Symmetry {
    /// The solid is its own mirror image about `x = 0`: mesh `x ≥ 0` only.
    pub x: bool,
    /// … about `z = 0`: mesh `z ≥ 0` only.
    pub z: bool,
}

impl Symmetry {
    /// The mirror planes of the union of `boxes` (plus minus voids): each box's mirror image is
    /// a box of the same sign (to 1e-9 of the solid's size), which is enough for the solid to be
    /// its own mirror image.
    pub fn of(boxes: &[SolidBox]) -> Symmetry {
        let extent = boxes.iter().flat_map(|b| (0..3).map(|k| b.size(k))).fold(0.0, f64::max).max(1e-300);
        let tol = 1e-9 * extent;
        let mirrored_about = |axis: usize| {
            boxes.iter().all(|b| {
                let (lo, hi) = (-b.hi[axis], -b.lo[axis]);
                boxes.iter().any(|c| {
                    c.sign == b.sign
                        && (0..3).all(|k| {
                            let (l, h) = if k == axis { (lo, hi) } else { (b.lo[k], b.hi[k]) };
                            (c.lo[k] - l).abs() <= tol && (c.hi[k] - h).abs() <= tol
                        })
                })
            })
        };
        Symmetry { x: mirrored_about(0), z: mirrored_about(2) }
    }
    /// How many copies of the meshed part make the solid: 1, 2 or 4.
    pub fn copies(self) -> usize {
        (1 + usize::from(self.x)) * (1 + usize::from(self.z))
    }
    /// In words, for the report: `x = 0, z = 0 (a quarter meshed)`.
    pub fn describe(self) -> String {
        let planes: Vec<&str> = [(self.x, "x = 0"), (self.z, "z = 0")].iter().filter(|p| p.0).map(|p| p.1).collect();
        match self.copies() {
            1 => "none (the whole solid meshed)".into(),
            2 => format!("{} (a half meshed)", planes.join(", ")),
            _ => format!("{} (a quarter meshed)", planes.join(", ")),
        }
    }
}

/// A mesh-refinement level: element size `a / n_thin` around each thin prism (`a` its smaller
/// cross-section edge) and `t / n_wall` elsewhere (`t` the thinnest wall); graded levels also
/// mesh the re-entrant edges where a thin prism meets a larger one at `a / n_edge`, the size
/// growing by [`GROWTH`] per unit distance away from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    pub index: u32,
    pub n_thin: f64,
    pub n_wall: f64,
    /// 0: not graded.
    pub n_edge: f64,
    /// How fast the element size grows away from a singular edge ([`GROWTH`] unless a
    /// convergence study asks otherwise).
    pub growth: f64,
}

/// How fast the element size grows away from a singular edge (mm per mm). On the flexible
/// hitch 0.15 instead of 0.3 lowers k by 0.18 % for twice the nodes (docs/physics.md): 0.3 is
/// the cheaper side of a 1 % budget.
pub const GROWTH: f64 = 0.3;

impl Level {
    /// Level 1 is (2, 1); each level adds 1 to `n_thin` and 1/3 to `n_wall`.
    pub fn new(index: u32) -> Level {
        let i = f64::from(index.max(1) - 1);
        Level { index: index.max(1), n_thin: 2.0 + i, n_wall: 1.0 + i / 3.0, n_edge: 0.0, growth: GROWTH }
    }
    /// Graded level `index`: the coarse level 1 everywhere but at the singular edges, meshed at
    /// `a / n_edge` with `n_edge = 16 · 2^(index − 1)`: successive levels differ only there, so
    /// two of them extrapolate to a zero edge size ([`super::extrapolate::graded`]).
    pub fn graded(index: u32) -> Level {
        Level::graded_on(index, 1, GROWTH)
    }
    /// Graded level `index` on the uniform level `rest` elsewhere, the size growing by `growth`
    /// away from the edges: the default is `(1, GROWTH)`; finer `rest` and smaller `growth`
    /// measure the error the graded pair leaves (docs/physics.md, "The converged stiffness").
    pub fn graded_on(index: u32, rest: u32, growth: f64) -> Level {
        let index = index.max(1);
        Level { index, n_edge: 16.0 * 2f64.powi(index as i32 - 1), growth, ..Level::new(rest) }
    }
}

/// A region (mm) meshed finer than the rest.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// element size inside, mm
    pub size: f64,
    /// the transition layer around it, mm
    pub thickness: f64,
}

/// A straight edge (mm) where a thin prism meets a larger one (a hitch's footprint on an end
/// wall): a re-entrant edge, along which the strain is singular.
#[derive(Debug, Clone, PartialEq)]
pub struct SingularEdge {
    pub from: [f64; 3],
    pub to: [f64; 3],
    /// The smaller cross-section edge of the thin prism, mm.
    pub a: f64,
}

impl SingularEdge {
    /// A gmsh MathEval expression of the distance (mm) from `(x, y, z)` to this edge, an
    /// axis-aligned segment: along its axis the distance outside `[from, to]`, `(|c − a| + |c − b|
    /// − (b − a)) / 2`, across it the plain offsets.
    fn distance(&self) -> String {
        let terms: Vec<String> = ["x", "y", "z"]
            .iter()
            .enumerate()
            .map(|(k, c)| {
                let (a, b) = (self.from[k].min(self.to[k]), self.from[k].max(self.to[k]));
                if b - a > 0.0 {
                    format!("((Fabs({c}-({})) + Fabs({c}-({})) - {}) / 2)^2", num(a), num(b), num(b - a))
                } else {
                    format!("({c}-({}))^2", num(a))
                }
            })
            .collect();
        format!("Sqrt({})", terms.join(" + "))
    }
}

/// The element sizes of one level.
#[derive(Debug, Clone, PartialEq)]
pub struct Sizes {
    /// The thinnest wall (or half the thinnest solid section), mm.
    pub wall: f64,
    /// The element size away from thin prisms, mm.
    pub h: f64,
    pub refinements: Vec<Refinement>,
    /// The re-entrant edges where a thin prism meets a larger one, meshed at `edge_size` (mm)
    /// growing by `growth` per mm away from them (none on a level that is not graded).
    pub edges: Vec<SingularEdge>,
    pub edge_size: f64,
    pub growth: f64,
}

/// The thinnest wall of the solid (mm): the least distance from a void's face to its parent's
/// face on the same side, over the sides where the void does not run through (open ends); half
/// the smaller cross-section edge of the thinnest positive box when there is no void.
pub fn thinnest_wall(boxes: &[SolidBox]) -> f64 {
    let mut wall = f64::INFINITY;
    for b in boxes.iter().filter(|b| b.sign < 0.0) {
        let Some(parent) = b.parent.and_then(|i| boxes.get(i)) else { continue };
        for axis in 0..3 {
            let tol = 1e-6 * parent.size(axis);
            for t in [b.lo[axis] - parent.lo[axis], parent.hi[axis] - b.hi[axis]] {
                if t > tol {
                    wall = wall.min(t);
                }
            }
        }
    }
    if wall.is_finite() {
        return wall;
    }
    boxes.iter().filter(|b| b.sign > 0.0).map(|b| 0.5 * b.size(1).min(b.size(2))).fold(f64::INFINITY, f64::min)
}

/// The element sizes of `level`: a positive box whose smaller cross-section edge `a` is below
/// the thinnest wall is thin, and is meshed at `a / n_thin` within `a` of it.
pub fn sizes(boxes: &[SolidBox], level: Level) -> Sizes {
    let wall = thinnest_wall(boxes);
    let h = wall / level.n_wall;
    let refinements = boxes
        .iter()
        .filter(|b| b.sign > 0.0)
        .filter_map(|b| {
            let a = b.size(1).min(b.size(2));
            (a < wall).then(|| Refinement {
                lo: [b.lo[0] - a, b.lo[1] - a, b.lo[2] - a],
                hi: [b.hi[0] + a, b.hi[1] + a, b.hi[2] + a],
                size: a / level.n_thin,
                thickness: a,
            })
        })
        .collect();
    let edges = if level.n_edge > 0.0 { singular_edges(boxes, wall) } else { Vec::new() };
    let edge_size = edges.iter().map(|e| e.a / level.n_edge).fold(f64::INFINITY, f64::min);
    Sizes {
        wall,
        h,
        refinements,
        edge_size: if edges.is_empty() { 0.0 } else { edge_size },
        edges,
        growth: level.growth,
    }
}

/// The re-entrant edges where a thin positive box (cross-section edge below `wall`) leaves a
/// larger one through one of its x-faces: the four sides of the thin box's footprint on that
/// face.
pub fn singular_edges(boxes: &[SolidBox], wall: f64) -> Vec<SingularEdge> {
    let thin = |b: &SolidBox| b.size(1).min(b.size(2)) < wall;
    let mut edges = Vec::new();
    for b in boxes.iter().filter(|b| b.sign > 0.0 && thin(b)) {
        let tol = 1e-6 * b.size(0).max(wall);
        for c in boxes.iter().filter(|c| c.sign > 0.0 && !thin(c)) {
            // the footprint of b on c's section
            let (y0, y1) = (b.lo[1].max(c.lo[1]), b.hi[1].min(c.hi[1]));
            let (z0, z1) = (b.lo[2].max(c.lo[2]), b.hi[2].min(c.hi[2]));
            if !(y1 > y0 && z1 > z0) {
                continue;
            }
            for (f, leaves) in [(c.hi[0], b.hi[0] > c.hi[0] + tol), (c.lo[0], b.lo[0] < c.lo[0] - tol)] {
                if !(leaves && b.lo[0] <= f + tol && f - tol <= b.hi[0]) {
                    continue;
                }
                for (from, to) in [
                    ([f, y0, z0], [f, y1, z0]),
                    ([f, y0, z1], [f, y1, z1]),
                    ([f, y0, z0], [f, y0, z1]),
                    ([f, y1, z0], [f, y1, z1]),
                ] {
                    edges.push(SingularEdge { from, to, a: b.size(1).min(b.size(2)) });
                }
            }
        }
    }
    edges
}

fn num(v: f64) -> String {
    // Shortest round-trip form: the geometry is exactly the solved design.
    let s = format!("{v:?}");
    if s == "-0.0" {
        "0.0".into()
    } else {
        s
    }
}

/// The `.geo` script of the solid `boxes` meshed at `sizes`.
/// With `symmetry`, only the part `x ≥ 0` and/or `z ≥ 0` is meshed (see [`Symmetry`]).
/// With `brep`, the solid is that B-rep file (mm) instead of the boxes' union.
pub fn script(
    title: &str,
    boxes: &[SolidBox],
    sizes: &Sizes,
    level: Level,
    symmetry: Symmetry,
    brep: Option<&str>,
) -> String {
    let mut g = String::new();
    let _ = writeln!(g, "// {title}: generated by softbot; open in gmsh, or mesh with `gmsh -3 -format inp FILE`.");
    let graded = match (level.n_edge > 0.0, level.growth == GROWTH) {
        (true, true) => format!(", graded: n_edge {}", level.n_edge),
        (true, false) => format!(", graded: n_edge {}, growth {}", level.n_edge, level.growth),
        (false, _) => String::new(),
    };
    let _ = writeln!(
        g,
        "// Lengths in mm. Mesh level {} (n_thin {}, n_wall {}{graded}).",
        level.index, level.n_thin, level.n_wall
    );
    let _ = writeln!(g, "SetFactory(\"OpenCASCADE\");");
    let _ = writeln!(g, "General.NumThreads = 1; // deterministic meshes");
    if let Some(file) = brep {
        let _ = writeln!(g, "Geometry.OCCTargetUnit = \"MM\";");
        let _ = writeln!(g, "solid() = ShapeFromFile(\"{file}\"); // the smooth solid, B-rep fillets (CadQuery)");
    }
    let (mut plus, mut minus) = (Vec::new(), Vec::new());
    for (i, b) in boxes.iter().enumerate().filter(|_| brep.is_none()) {
        let id = i + 1;
        let solid = (b.shape.info().gmsh)(id, b.lo.map(num), [0, 1, 2].map(|k| num(b.size(k))));
        let _ = writeln!(g, "{solid} // {} {}", if b.sign > 0.0 { "+" } else { "-" }, b.name);
        if b.sign > 0.0 {
            plus.push(id);
        } else {
            minus.push(id);
        }
    }
    let list = |v: &[usize]| v.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ");
    if brep.is_some() {
    } else if plus.len() > 1 {
        let _ = writeln!(
            g,
            "solid() = BooleanUnion{{ Volume{{{}}}; Delete; }}{{ Volume{{{}}}; Delete; }};",
            plus[0],
            list(&plus[1..])
        );
    } else {
        let _ = writeln!(g, "solid() = {{{}}};", list(&plus));
    }
    if !minus.is_empty() {
        let _ = writeln!(
            g,
            "solid() = BooleanDifference{{ Volume{{solid()}}; Delete; }}{{ Volume{{{}}}; Delete; }};",
            list(&minus)
        );
    }
    if symmetry.x || symmetry.z {
        // The part on the positive side of the mirror planes, cut out by a box around it.
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for b in boxes {
            for k in 0..3 {
                lo[k] = lo[k].min(b.lo[k]);
                hi[k] = hi[k].max(b.hi[k]);
            }
        }
        let pad = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
        let from = |k: usize, cut: bool| if cut { 0.0 } else { lo[k] - pad };
        let c = [from(0, symmetry.x), lo[1] - pad, from(2, symmetry.z)];
        // A fresh tag: the booleans above may have numbered their result past the boxes.
        let _ = writeln!(g, "clip = newv;");
        let _ = writeln!(
            g,
            "Box(clip) = {{{}, {}, {}, {}, {}, {}}}; // the part meshed: x >= 0 {}, z >= 0 {} (mirror symmetry)",
            num(c[0]),
            num(c[1]),
            num(c[2]),
            num(hi[0] + pad - c[0]),
            num(hi[1] + pad - c[1]),
            num(hi[2] + pad - c[2]),
            symmetry.x,
            symmetry.z
        );
        let _ =
            writeln!(g, "solid() = BooleanIntersection{{ Volume{{solid()}}; Delete; }}{{ Volume{{clip}}; Delete; }};");
    }
    let _ = writeln!(g, "Physical Volume(\"solid\", 1) = {{solid()}};");
    let _ = writeln!(g, "// Element size: the thinnest wall {} mm / n_wall.", num(sizes.wall));
    let _ = writeln!(g, "Mesh.CharacteristicLengthMax = {};", num(sizes.h));
    if !sizes.refinements.is_empty() {
        let mut ids = Vec::new();
        for (i, r) in sizes.refinements.iter().enumerate() {
            let id = i + 1;
            ids.push(id);
            let _ = writeln!(g, "Field[{id}] = Box; // a thin prism, meshed at a / n_thin");
            let _ = writeln!(g, "Field[{id}].VIn = {};", num(r.size));
            let _ = writeln!(g, "Field[{id}].VOut = {};", num(sizes.h));
            for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
                let _ = writeln!(g, "Field[{id}].{axis}Min = {};", num(r.lo[k]));
                let _ = writeln!(g, "Field[{id}].{axis}Max = {};", num(r.hi[k]));
            }
            let _ = writeln!(g, "Field[{id}].Thickness = {};", num(r.thickness));
        }
        for e in &sizes.edges {
            let id = ids.len() + 1;
            ids.push(id);
            let _ = writeln!(g, "Field[{id}] = MathEval; // a re-entrant edge: graded towards it");
            let _ =
                writeln!(g, "Field[{id}].F = \"{} + {} * {}\";", num(sizes.edge_size), num(sizes.growth), e.distance());
        }
        let min = ids.len() + 1;
        let _ = writeln!(g, "Field[{min}] = Min;");
        let _ = writeln!(g, "Field[{min}].FieldsList = {{{}}};", list(&ids));
        let _ = writeln!(g, "Background Field = {min};");
    }
    let _ = writeln!(g, "Mesh.Algorithm = 6; // Frontal-Delaunay surfaces");
    let _ = writeln!(g, "Mesh.Algorithm3D = 1; // Delaunay (HXT left duplicate nodes)");
    let _ = writeln!(g, "Mesh.ElementOrder = 2; // C3D10");
    let _ = writeln!(g, "Mesh.SecondOrderLinear = 1; // straight edges");
    let _ = writeln!(g, "Mesh.SaveAll = 0; // only the physical volume");
    g
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bx(name: &str, sign: f64, lo: [f64; 3], hi: [f64; 3], parent: Option<usize>) -> SolidBox {
        SolidBox { name: name.into(), shape: ShapeKind::Box, sign, lo, hi, parent }
    }

    #[test]
    fn walls_and_thin_prisms() {
        // a 20 × 10 × 10 box with a closed void leaving walls of 2 (x), 3 (y) and 4 (z), and a
        // 1 × 1.5 hitch on its +x face
        let boxes = vec![
            bx("body", 1.0, [-10.0, 0.0, -5.0], [10.0, 10.0, 5.0], None),
            bx("cavity", -1.0, [-8.0, 3.0, -1.0], [8.0, 7.0, 1.0], Some(0)),
            bx("hitch", 1.0, [10.0, 4.0, -0.75], [12.0, 5.0, 0.75], None),
        ];
        assert_eq!(thinnest_wall(&boxes), 2.0);
        let s = sizes(&boxes, Level::new(1));
        assert_eq!(s.h, 2.0);
        assert_eq!(s.refinements.len(), 1);
        assert_eq!(s.refinements[0].size, 0.5);
        assert_eq!(s.refinements[0].lo, [9.0, 3.0, -1.75]);
        let s3 = sizes(&boxes, Level::new(4));
        assert_eq!((s3.h, s3.refinements[0].size), (1.0, 0.2));
        let g = script("t", &boxes, &s, Level::new(1), Symmetry::default(), None);
        assert!(g.contains("Box(2) = {-8.0, 3.0, -1.0, 16.0, 4.0, 2.0}; // - cavity"), "{g}");
        assert!(g.contains("BooleanUnion{ Volume{1}; Delete; }{ Volume{3}; Delete; }"), "{g}");
        assert!(g.contains("BooleanDifference{ Volume{solid()}; Delete; }{ Volume{2}; Delete; }"), "{g}");
        assert!(g.contains("Field[1].VIn = 0.5;"), "{g}");
        assert!(g.contains("Mesh.Algorithm3D = 1;"), "{g}");
        assert!(!g.contains("MathEval"), "a uniform level is not graded: {g}");
        // The hitch leaves the body through its +x face: the four sides of its footprint there.
        let edges = singular_edges(&boxes, 2.0);
        assert_eq!(edges.len(), 4);
        assert!(edges.iter().all(|e| e.from[0] == 10.0 && e.to[0] == 10.0 && e.a == 1.0), "{edges:?}");
        assert!(edges.contains(&SingularEdge { from: [10.0, 4.0, -0.75], to: [10.0, 5.0, -0.75], a: 1.0 }));
        let graded = sizes(&boxes, Level::graded(2));
        assert_eq!((graded.h, graded.edge_size, graded.edges.len()), (2.0, 1.0 / 32.0, 4));
        let g2 = script("t", &boxes, &graded, Level::graded(2), Symmetry::default(), None);
        assert!(g2.contains("Field[2] = MathEval;"), "{g2}");
        assert!(
            g2.contains(
                "Field[2].F = \"0.03125 + 0.3 * Sqrt((x-(10.0))^2 + ((Fabs(y-(4.0)) + Fabs(y-(5.0)) - 1.0) / 2)^2 + (z-(-0.75))^2)\";"
            ),
            "{g2}"
        );
        assert!(g2.contains("Field[6].FieldsList = {1, 2, 3, 4, 5};"), "{g2}");
    }

    #[test]
    fn mirror_planes_are_found_and_only_the_positive_part_is_meshed() {
        let block = bx("block", 1.0, [-6.0, 0.0, -4.0], [6.0, 8.0, 4.0], None);
        let hitch = bx("hitch", 1.0, [6.0, 3.0, -1.0], [8.0, 5.0, 1.0], None);
        let aft = bx("hitch[-x]", 1.0, [-8.0, 3.0, -1.0], [-6.0, 5.0, 1.0], None);
        let both = vec![block.clone(), hitch.clone(), aft.clone()];
        assert_eq!(Symmetry::of(&both), Symmetry { x: true, z: true });
        assert_eq!(Symmetry::of(&both).copies(), 4);
        // one hitch only: still bilateral, no longer fore-aft
        let one = vec![block.clone(), hitch.clone()];
        assert_eq!(Symmetry::of(&one), Symmetry { x: false, z: true });
        // a void off the mid-plane breaks the bilateral symmetry
        let off = vec![block, hitch, aft, bx("pocket", -1.0, [-1.0, 1.0, 0.5], [1.0, 2.0, 1.5], Some(0))];
        assert_eq!(Symmetry::of(&off), Symmetry { x: true, z: false });
        let g = script("q", &both, &sizes(&both, Level::new(1)), Level::new(1), Symmetry::of(&both), None);
        assert!(g.contains("clip = newv;\nBox(clip) = {0.0, -16.0, 0.0, 24.0, 40.0, 20.0};"), "{g}");
        assert!(
            g.contains("solid() = BooleanIntersection{ Volume{solid()}; Delete; }{ Volume{clip}; Delete; };"),
            "{g}"
        );
        assert_eq!(Symmetry::of(&both).describe(), "x = 0, z = 0 (a quarter meshed)");
    }

    #[test]
    fn an_open_void_has_no_end_walls_and_a_solid_box_uses_half_its_section() {
        let tube = vec![
            bx("tube", 1.0, [0.0, 0.0, 0.0], [30.0, 10.0, 8.0], None),
            bx("bore", -1.0, [0.0, 2.5, 2.0], [30.0, 7.5, 6.0], Some(0)),
        ];
        assert_eq!(thinnest_wall(&tube), 2.0);
        let solid = vec![bx("box", 1.0, [0.0; 3], [40.0, 10.0, 10.0], None)];
        assert_eq!(thinnest_wall(&solid), 5.0);
        assert!(sizes(&solid, Level::new(1)).refinements.is_empty());
        let g = script("box", &solid, &sizes(&solid, Level::new(1)), Level::new(1), Symmetry::default(), None);
        assert!(g.contains("solid() = {1};"), "{g}");
        assert!(!g.contains("Boolean"), "{g}");
        assert!(!g.contains("Field"), "{g}");
    }
}
