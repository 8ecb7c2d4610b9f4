//! softbot — a compiler from a declarative soft-robot design spec to a manufacturable body,
//! after McHugh, Saunders & Rife, "Dynamics-based design of a soft robot" (IMECE 2009).
//!
//! The compiler is a pipeline of plain data, one public function per arrow in [`pipeline`]:
//!
//! ```text
//! text ─parse→ syntax tree ─analyse→ model::Model ─solve→ solve::design::SolvedDesign
//!      ─build_geometry→ meshes and molds ─verify→ FEA entries ─emit→ report.json and every file
//! ```
//!
//! Each stage is a module, and a module uses only the modules before it (docs/architecture.md,
//! enforced by tests/architecture.rs):
//!
//! ```text
//! diagnostic  errors and their rendering            numbers   values in a designer's unit
//! model       the checked spec, SI, plain data      syntax    text → AST with spans, the formatter
//! semantic    names, units, symmetry, checks → Model
//! physics     closed-form mass properties, inertia and stiffness
//! geometry    boxes, watertight meshes, anchors and molds of a design, checked against physics
//! solve       lower each segment to a constrained problem and match its targets → SolvedDesign
//! fea         a design's stiffness by FEA (gmsh + CalculiX subprocesses) → FEA entries
//! emit        the report built from those values; the table, STL, glTF, OpenSCAD, CadQuery, MJCF
//! frontend    parse + analyse with imports and the check-time warnings
//! compile     the solve arrow with `--target` overrides, and the report rendered from it
//! input       the checks on the CLI's other inputs (`--target`, `--only`, formats, ...)
//! pipeline    one function per arrow; FEA in the loop
//! batch       many jobs of one spec at once (`softbot batch`, the Python package in python/)
//! ```
//!
//! Every stage reports problems as [`diagnostic::Error`]s; none of them prints or panics on
//! user input. [`input`] checks what a user asks for besides the spec (`--target`, `--only`,
//! `--format`, ...), so the CLI in src/cli/ only parses, calls and renders.

pub mod batch;
pub mod compile;
pub mod diagnostic;
pub mod emit;
pub mod fea;
pub mod frontend;
pub mod geometry;
pub mod input;
pub mod model;
pub mod numbers;
pub mod physics;
pub mod pipeline;
pub mod semantic;
pub mod shape;
pub mod smoothing;
pub mod solve;
pub mod syntax;
