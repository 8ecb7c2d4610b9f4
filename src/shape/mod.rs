//! Shapes: what a primitive of a segment is, behind one interface, so the stages that read a
//! solid (physics, the assumption checks, geometry, the scripts, the FEA's gmsh text) do not
//! each assume that every solid is an axis-aligned box.
//!
//! Two halves, after KCL's `std/shapes.rs` and its function table:
//!
//! * [`Shape`], generic over [`Scalar`] so dual numbers still give exact gradients, is what
//!   the closed forms need of a primitive at one design point: its mass, centroid and central
//!   moments of inertia ([`Shape::mass`], [`Shape::centroid`], [`Shape::gyration`]), where its
//!   section changes along x ([`Shape::x_faces`]) and its section at an x ([`Shape::section`])
//!   for the springs-in-series stiffness, and its bounds along each axis for the containment
//!   and overlap tests ([`Shape::bounds`]).
//! * [`ShapeKind`] names a primitive in the model and gives, through [`ShapeKind::info`], its
//!   fields (the names a spec writes, `h w l xc yc zc` for a box) and the text of the solid in
//!   OpenSCAD, CadQuery and gmsh.
//!
//! Only the box exists ([`cuboid`]); its implementation is the paper's rectangular prism. A
//! shape that is not a box implements the same trait: its mass properties by closed form, its
//! section as a function of x (with [`Shape::x_faces`] at every change of slope, so each slice
//! between faces is smooth), and a mesh of its own in geometry (boxes go through the exact
//! box-cell mesher; see docs/architecture.md, "Adding a shape").

pub mod cuboid;

use crate::model::Scalar;
pub use crate::model::ShapeKind;

/// The section of one primitive at a station x along the body, as the series-stiffness
/// model sums it over the primitives that span a slice.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Section<T> {
    /// m²: the area, unsigned.
    pub area: T,
    /// m: the area's centroid (y, z).
    pub centroid: [T; 2],
    /// m⁴: the second moments of area about the section's own centroid, about y
    /// (`∫ (z − z̄)² dA`) and about z (`∫ (y − ȳ)² dA`).
    pub second_moment: [T; 2],
    /// m: the section's extreme faces along y and along z, as (low, high).
    pub extent: [(T, T); 2],
}

/// A primitive solid at one design point (see the module doc).
///
/// The mass properties assume a shape symmetric about its three central planes parallel to
/// the axes, so its central products of inertia vanish and [`Shape::gyration`] gives the whole
/// central tensor.
pub trait Shape<T: Scalar> {
    /// +1 for material, −1 for a void cut from its parent.
    fn sign(&self) -> f64;
    /// A foot: it counts in the mass properties, not in the stiffness.
    fn is_foot(&self) -> bool;
    /// kg: the unsigned mass `ρ V` at density `rho`.
    fn mass(&self, rho: T) -> T;
    /// m: the centroid (x, y, z).
    fn centroid(&self) -> [T; 3];
    /// m²: the central moments of inertia per unit mass about x, y, z.
    fn gyration(&self) -> [T; 3];
    /// m: where the shape starts and ends along x.
    fn x_extent(&self) -> (T, T);
    /// The stations along x where the section starts, ends or changes its form; between two
    /// consecutive ones [`Shape::section`] is smooth in x. Ascending for a positive length. A
    /// shape of one section all along (a box) has only its two ends.
    fn x_faces(&self) -> Vec<T> {
        let (a, b) = self.x_extent();
        vec![a, b]
    }
    /// The section at `x`, a station within the shape's x-extent (an interior point of a
    /// slice between faces).
    fn section(&self, x: f64) -> Section<T>;
    /// m: the low and high bounds along x, y, z (the tight bounding box).
    fn bounds(&self) -> [(T, T); 3];
    /// m: the bounding box's lengths along x, y, z (as the shape's fields give them, so
    /// tolerances scale by the same numbers as the spec's).
    fn size(&self) -> [T; 3];
}

/// The bounds along x, y, z as (low, high, length).
pub fn extents<S: Shape<f64>>(s: &S) -> [(f64, f64, f64); 3] {
    let (b, d) = (s.bounds(), s.size());
    [0, 1, 2].map(|k| (b[k].0, b[k].1, d[k].abs()))
}

/// A solid's size and centre as script text (mm): `[l, h, w]` along x, y, z and `[xc, yc, zc]`.
pub type ScriptFields = ([String; 3], [String; 3]);

/// One shape's row of the function table.
#[derive(Debug, Clone, Copy)]
pub struct ShapeInfo {
    /// The name in the language and the docs.
    pub name: &'static str,
    /// The fields a spec sets, in the order the model stores them.
    pub fields: &'static [&'static str],
    /// The OpenSCAD statement of the solid.
    pub scad: fn(&ScriptFields) -> String,
    /// The CadQuery expression of the solid (a call of the script's helper for the shape).
    pub cadquery: fn(&ScriptFields) -> String,
    /// The helper function the CadQuery script defines for the shape.
    pub cadquery_helper: &'static str,
    /// The gmsh OpenCASCADE statement of the solid as volume `id`, from its bounds in mm
    /// already formatted (`lo`, `size` along x, y, z).
    pub gmsh: fn(id: usize, lo: [String; 3], size: [String; 3]) -> String,
    /// The MuJoCo geom's `type` and `size` attributes of the solid, from the half-lengths of
    /// its bounding box along MuJoCo's x, y, z already formatted (`half`).
    pub mujoco: fn(half: &str) -> String,
}

impl ShapeKind {
    pub const ALL: [ShapeKind; 1] = [ShapeKind::Box];

    /// This shape's row of the function table.
    pub fn info(self) -> &'static ShapeInfo {
        match self {
            ShapeKind::Box => &cuboid::INFO,
        }
    }
}
