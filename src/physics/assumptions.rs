//! The assumptions of the closed forms, checked on a design: positive shapes do not overlap,
//! every void lies inside its parent, voids do not overlap. Exact for boxes, whose bounds are
//! the shapes themselves.

use std::fmt;

use serde::{Deserialize, Serialize};

use super::CONTACT_TOL;
use crate::shape::{extents, Shape};

/// Which assumption of the closed forms a design breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ViolationKind {
    /// Two positive prisms share interior volume: it would be counted twice.
    Overlap,
    /// A void is not inside its parent: it removes material that is not there (or that
    /// belongs to another prism).
    VoidOutsideParent,
    /// Two voids share interior volume: it would be removed twice.
    VoidsOverlap,
}

/// A broken assumption between prisms `a` and `b` (indices into the prism list).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Violation {
    pub kind: ViolationKind,
    /// The first prism: for [`ViolationKind::VoidOutsideParent`], the void.
    pub a: usize,
    /// The second prism: for [`ViolationKind::VoidOutsideParent`], the parent, or `a` itself
    /// when the void names no (valid) parent.
    pub b: usize,
    /// m³: the shared volume, or for a void outside its parent the part of the void outside it.
    pub volume: f64,
}

impl fmt::Display for Violation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mm3 = self.volume * 1e9;
        match self.kind {
            ViolationKind::Overlap => {
                write!(f, "prisms {} and {} overlap by {mm3} mm³", self.a, self.b)
            }
            ViolationKind::VoidOutsideParent if self.a == self.b => {
                write!(f, "void {} has no parent prism to be cut from", self.a)
            }
            ViolationKind::VoidOutsideParent => {
                write!(f, "void {} sticks out of its parent {} by {mm3} mm³", self.a, self.b)
            }
            ViolationKind::VoidsOverlap => {
                write!(f, "voids {} and {} overlap by {mm3} mm³", self.a, self.b)
            }
        }
    }
}

/// The volume two prisms share, or 0 when along some axis they overlap by no more than
/// [`CONTACT_TOL`] of the larger extent (touching faces).
fn shared_volume<S: Shape<f64>>(p: &S, q: &S) -> f64 {
    let (ep, eq) = (extents(p), extents(q));
    let mut volume = 1.0;
    for axis in 0..3 {
        let (lo_p, hi_p, len_p) = ep[axis];
        let (lo_q, hi_q, len_q) = eq[axis];
        let overlap = hi_p.min(hi_q) - lo_p.max(lo_q);
        if overlap <= CONTACT_TOL * len_p.max(len_q) {
            return 0.0;
        }
        volume *= overlap;
    }
    volume
}

/// Whether `inner` lies inside `outer` on every axis, within [`CONTACT_TOL`] of the larger
/// extent.
fn contains<S: Shape<f64>>(outer: &S, inner: &S) -> bool {
    let (eo, ei) = (extents(outer), extents(inner));
    (0..3).all(|axis| {
        let (lo_o, hi_o, len_o) = eo[axis];
        let (lo_i, hi_i, len_i) = ei[axis];
        let tol = CONTACT_TOL * len_o.max(len_i);
        lo_i >= lo_o - tol && hi_i <= hi_o + tol
    })
}

fn volume<S: Shape<f64>>(p: &S) -> f64 {
    p.mass(1.0).abs()
}

/// Where a design breaks the assumptions of the closed forms: two positive prisms sharing
/// interior volume, a void (`sign < 0`) not inside its parent (`parents[i]`; a void without
/// one, or with an index out of range, is reported against itself), two voids sharing
/// volume. Faces that touch, to a relative [`CONTACT_TOL`], are fine. The list is ordered by
/// the first prism's index, then the second's.
pub fn check_assumptions<S: Shape<f64>>(prisms: &[S], parents: &[Option<usize>]) -> Vec<Violation> {
    let mut out = Vec::new();
    for (a, p) in prisms.iter().enumerate() {
        let void = p.sign() < 0.0;
        if void {
            let parent = parents.get(a).copied().flatten().filter(|&b| b < prisms.len() && b != a);
            match parent {
                None => out.push(Violation { kind: ViolationKind::VoidOutsideParent, a, b: a, volume: volume(p) }),
                Some(b) if !contains(&prisms[b], p) => out.push(Violation {
                    kind: ViolationKind::VoidOutsideParent,
                    a,
                    b,
                    volume: (volume(p) - shared_volume(p, &prisms[b])).max(0.0),
                }),
                Some(_) => {}
            }
        }
        for (b, q) in prisms.iter().enumerate().skip(a + 1) {
            let kind = match (void, q.sign() < 0.0) {
                (false, false) => ViolationKind::Overlap,
                (true, true) => ViolationKind::VoidsOverlap,
                _ => continue,
            };
            let shared = shared_volume(p, q);
            if shared > 0.0 {
                out.push(Violation { kind, a, b, volume: shared });
            }
        }
    }
    out
}
