//! softbot — a compiler from a declarative soft-robot design spec to a manufacturable body,
//! after McHugh, Saunders & Rife, "Dynamics-based design of a soft robot" (IMECE 2009).
//!
//! The compiler is a pipeline; data flows one way, each stage a module:
//!
//! ```text
//! grammar/softbot.pest
//!   → syntax    text → AST with spans (and the canonical formatter)
//!   → semantic  names, units, expressions, symmetry, checks → model::Model (SI, plain data)
//!   → physics   closed-form mass properties, inertia and stiffness
//!   → solve     lower each segment to a constrained problem and match its targets (Gauss-Newton SQP, SLSQP)
//!   → fea       verify the stiffness by FEA (gmsh + CalculiX subprocesses), FEA-in-the-loop
//!   → geometry  watertight meshes of the solved segments and bodies, checked against the physics
//!   → emit      report.json, the target-vs-achieved table, the check summary; STL, glTF, OpenSCAD, CadQuery
//! ```
//!
//! [`batch`] runs the front end and the solver for many jobs of one spec at once (`softbot
//! batch`, the Python package in python/).
//!
//! Every stage reports problems as [`diagnostic::Error`]s; none of them prints or panics on
//! user input.

pub mod batch;
pub mod compile;
pub mod diagnostic;
pub mod emit;
pub mod fea;
pub mod frontend;
pub mod geometry;
pub mod model;
pub mod physics;
pub mod semantic;
pub mod smoothing;
pub mod solve;
pub mod syntax;
