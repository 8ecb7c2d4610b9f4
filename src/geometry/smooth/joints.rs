//! The smooth solid of segments (issue 12): a segment's end planes stay flat, and a body is
//! a hard union of its segments' smooth solids.
//!
//! A [`Recipe`] is split into [`Part`]s, one per segment (copy), each with its end planes
//! x = ±L/2 (shifted in a body). Every piece whose x face lies on an end plane runs on past it
//! (its end there is not rounded, [`super::radii_cut`], [`super::field_cut`]) and the part's
//! solid is cut by the plane with a hard intersection, so the face where a segment is bonded to
//! the next (and where the FEA clamps and loads it) keeps its whole section. In the field each
//! part is a group ([`sdf::Group`]): filleted within, cut by its own voids and slab, and the
//! groups joined hard. How two neighbouring parts meet at their common plane ([`Joint`]):
//!
//! * **the same section** on both sides (the caterpillar's hitches end to end): both run on
//!   across the plane and overlap a little (a hard union of two solids that only touch would
//!   be zero on the whole contact face), so the surface continues flush, with no edge;
//! * **a section within the flat of the other's end face** (a hitch against a head's end
//!   wall): the smaller part's pieces are cut at the plane, the larger's end is rounded as any
//!   free end (its rim is free surface), and the two are joined by a circular fillet across the
//!   joint (the concave edge round the smaller section), of at most [`super::FILLET_GAP`] of the
//!   smaller pieces' length, so it stays clear of their own fillet at their other end;
//! * **anything else**: both cut at the plane and joined hard; the edges of that step are
//!   sharp, and the facet gate reports them (it exempts only the planes where no segment is
//!   bonded, [`Recipe::planes`]).

use super::{field_cut, sdf, section_breaks, spacing, Piece, Recipe, SmoothSolid, FILLET_GAP};
use crate::geometry::mass;
use crate::model::{PrismValues, Segment};

/// One segment's pieces in a [`Recipe`].
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// The index of its first piece (its pieces run to the next part's first).
    pub first: usize,
    /// Its end planes, x, m.
    pub ends: [f64; 2],
    /// The radius it asks for, m.
    pub radius: f64,
}

/// What one part's B-rep is built from: its own field (uncut, its pieces running on past its
/// cut ends), the slab it is cut by (±∞: not cut), its fillet onto the parts before it, and
/// the names of its positive boxes and voids (in the field's order).
#[derive(Debug, Clone, PartialEq)]
pub struct BrepPart {
    pub field: sdf::SmoothField,
    pub slab: [f64; 2],
    pub join: f64,
    pub positive: Vec<String>,
    pub voids: Vec<String>,
}

/// How two neighbouring parts meet at their common end plane (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Joint {
    /// Not bonded to anything: cut flat, a hard edge.
    Open,
    /// The same section on both sides: both run on, overlapping by this much (m).
    Flush(f64),
    /// The section of side `smaller` (0 the part before the plane, 1 the one after) lies
    /// within the flat of the other's: joined by a fillet of radius `fillet`.
    Step { smaller: usize, fillet: f64 },
    /// Neither: both cut at the plane, joined hard.
    Mismatch,
}

/// One part laid out: its pieces (parents local), which x ends are cut, its group's cut.
struct Laid {
    pieces: Vec<Piece>,
    radius: f64,
    cut: Vec<[bool; 2]>,
    group: sdf::Group,
    /// The slab the B-rep cuts it by (the planes themselves: a B-rep needs no overlap).
    brep_slab: [f64; 2],
}

impl Recipe {
    /// The smooth solid of `seg` (prism values `values`) with a requested `radius`: one part,
    /// its end planes x = ±L/2.
    pub fn segment(seg: &Segment, values: &[PrismValues<f64>], length: f64, radius: f64) -> Recipe {
        Recipe {
            pieces: super::pieces_of(seg, values, 0.0, 0),
            radius,
            parts: vec![Part { first: 0, ends: [-0.5 * length, 0.5 * length], radius }],
        }
    }

    /// The parts (one uncut part of every piece when the recipe has none).
    fn parts_or_whole(&self) -> Vec<Part> {
        if self.parts.is_empty() {
            vec![Part { first: 0, ends: [f64::NEG_INFINITY, f64::INFINITY], radius: self.radius }]
        } else {
            self.parts.clone()
        }
    }

    fn tolerance(&self) -> f64 {
        let scale = self.pieces.iter().flat_map(|p| (0..3).map(move |k| p.size(k))).fold(0.0, f64::max);
        1e-9 * scale.max(f64::MIN_POSITIVE)
    }

    /// Each part's pieces (parents made local).
    fn local(&self, parts: &[Part]) -> Vec<Vec<Piece>> {
        parts
            .iter()
            .enumerate()
            .map(|(g, part)| {
                let end = parts.get(g + 1).map_or(self.pieces.len(), |p| p.first);
                self.pieces[part.first..end]
                    .iter()
                    .map(|p| Piece { parent: p.parent.map(|q| q - part.first), ..p.clone() })
                    .collect()
            })
            .collect()
    }

    /// How part `g` and part `g + 1` meet.
    fn joint(&self, parts: &[Part], local: &[Vec<Piece>], g: usize) -> Joint {
        let tol = self.tolerance();
        let (a, b) = (&parts[g], &parts[g + 1]);
        let x = a.ends[1];
        if (b.ends[0] - x).abs() > tol {
            return Joint::Open;
        }
        let reaching = |pieces: &[Piece], hi: bool| -> Vec<Piece> {
            pieces.iter().filter(|p| ((if hi { p.hi[0] } else { p.lo[0] }) - x).abs() <= tol).cloned().collect()
        };
        let (sa, sb) = (reaching(&local[g], true), reaching(&local[g + 1], false));
        if sa.is_empty() || sb.is_empty() {
            return Joint::Open;
        }
        let same = |p: &Piece, q: &Piece| {
            p.positive == q.positive
                && (1..3).all(|k| (p.lo[k] - q.lo[k]).abs() <= tol && (p.hi[k] - q.hi[k]).abs() <= tol)
        };
        let covered = |s: &[Piece], t: &[Piece]| s.iter().all(|p| t.iter().any(|q| same(p, q)));
        let shortest = sa.iter().chain(&sb).map(|p| p.size(0)).fold(f64::INFINITY, f64::min);
        if a.radius == b.radius && covered(&sa, &sb) && covered(&sb, &sa) {
            return Joint::Flush(0.05 * a.radius.min(shortest));
        }
        // Every piece of `s` within the flat of a positive piece of `t` (its radius and the
        // fillet in from its rim), and no void at the plane on either side.
        let within = |s: &[Piece], t: &[Piece], inset: f64| {
            s.iter().chain(t).all(|p| p.positive)
                && s.iter()
                    .all(|p| t.iter().any(|q| (1..3).all(|k| q.lo[k] + inset <= p.lo[k] && p.hi[k] <= q.hi[k] - inset)))
        };
        for (smaller, s, t, big) in [(0, &sa, &sb, b), (1, &sb, &sa, a)] {
            let fillet =
                a.radius.min(b.radius).min(FILLET_GAP * s.iter().map(|p| p.size(0)).fold(f64::INFINITY, f64::min));
            if within(s, t, big.radius + fillet) {
                return Joint::Step { smaller, fillet };
            }
        }
        Joint::Mismatch
    }

    /// Every part laid out: which piece ends are cut, each group's slab and join.
    fn layout(&self) -> Vec<Laid> {
        let parts = self.parts_or_whole();
        let local = self.local(&parts);
        let joints: Vec<Joint> = (0..parts.len().saturating_sub(1)).map(|g| self.joint(&parts, &local, g)).collect();
        let tol = self.tolerance();
        parts
            .iter()
            .zip(local)
            .enumerate()
            .map(|(g, (part, pieces))| {
                // The joint at each end of this part (`Open` for the body's own ends), and
                // which side of it this part is.
                let at = [
                    (g.checked_sub(1).map_or(Joint::Open, |j| joints[j]), 1),
                    (joints.get(g).copied().unwrap_or(Joint::Open), 0),
                ];
                let cut_here = |end: usize| match at[end].0 {
                    Joint::Step { smaller, .. } => smaller == at[end].1,
                    _ => part.ends[end].is_finite(),
                };
                let cut = pieces
                    .iter()
                    .map(|p| {
                        [0, 1].map(|end| {
                            cut_here(end) && ((if end == 0 { p.lo[0] } else { p.hi[0] }) - part.ends[end]).abs() <= tol
                        })
                    })
                    .collect();
                let side = |end: usize| {
                    let sign = if end == 0 { -1.0 } else { 1.0 };
                    match at[end].0 {
                        Joint::Flush(overlap) => part.ends[end] + sign * overlap,
                        _ => part.ends[end],
                    }
                };
                let join = match at[0].0 {
                    Joint::Step { fillet, .. } => fillet,
                    _ => 0.0,
                };
                Laid {
                    pieces,
                    radius: part.radius,
                    cut,
                    group: sdf::Group { slab: [side(0), side(1)], rim: 0.0, join },
                    brep_slab: part.ends,
                }
            })
            .collect()
    }

    /// The planes where the solid has hard edges: the parts' end planes bonded to no other
    /// part (a segment's two ends, a body's first and last). The facet gate exempts the edges
    /// in them.
    pub fn planes(&self) -> Vec<f64> {
        let parts = self.parts_or_whole();
        let local = self.local(&parts);
        let mut planes = Vec::new();
        for g in 0..parts.len() {
            let before = g.checked_sub(1).map_or(Joint::Open, |j| self.joint(&parts, &local, j));
            let after = if g + 1 < parts.len() { self.joint(&parts, &local, g) } else { Joint::Open };
            for (end, joint) in [(0, before), (1, after)] {
                let x = parts[g].ends[end];
                if joint == Joint::Open && x.is_finite() && !planes.contains(&x) {
                    planes.push(x);
                }
            }
        }
        planes
    }

    /// The smooth solid's field and the radius each piece got (in the recipe's order).
    pub fn field(&self) -> (sdf::SmoothField, Vec<f64>) {
        self.fields().0
    }

    /// The field, the radii, and per part its field alone (local pieces, uncut) with the slab
    /// the B-rep cuts it by.
    #[allow(clippy::type_complexity)]
    fn fields(&self) -> ((sdf::SmoothField, Vec<f64>), Vec<(sdf::SmoothField, [f64; 2])>) {
        let mut out = sdf::SmoothField::default();
        let mut radii = Vec::new();
        let mut each = Vec::new();
        for (g, laid) in self.layout().into_iter().enumerate() {
            let (f, r) = field_cut(&laid.pieces, laid.radius, &laid.cut);
            out.groups.extend(std::iter::repeat(g).take(f.positive.len()));
            out.void_groups.extend(std::iter::repeat(g).take(f.voids.len()));
            out.positive.extend(&f.positive);
            out.fillets.extend(&f.fillets);
            out.voids.extend(&f.voids);
            out.fillet = out.fillet.max(f.fillet).max(laid.group.join);
            out.rim = out.rim.max(f.rim);
            out.cuts.push(sdf::Group { rim: f.rim, ..laid.group });
            radii.extend(r);
            each.push((f, laid.brep_slab));
        }
        out.planes = self.planes();
        ((out, radii), each)
    }

    /// Per part, what its B-rep is built from ([`crate::geometry::smooth::brep`]).
    pub fn parts_for_brep(&self) -> Vec<BrepPart> {
        let ((field, _), each) = self.fields();
        let parts = self.parts_or_whole();
        let local = self.local(&parts);
        each.into_iter()
            .zip(&field.cuts)
            .zip(local)
            .map(|(((f, slab), c), pieces)| {
                let names =
                    |positive: bool| pieces.iter().filter(|p| p.positive == positive).map(|p| p.name.clone()).collect();
                BrepPart { field: f, slab, join: c.join, positive: names(true), voids: names(false) }
            })
            .collect()
    }

    /// The recipe of the load-carrying solid: every piece but the feet and their voids.
    pub fn carrying(&self) -> Recipe {
        let keep: Vec<bool> =
            self.pieces.iter().map(|p| !p.foot && !matches!(p.parent, Some(q) if self.pieces[q].foot)).collect();
        let before = |i: usize| keep[..i].iter().filter(|&&k| k).count();
        Recipe {
            pieces: super::carrying(&self.pieces),
            radius: self.radius,
            parts: self.parts.iter().map(|p| Part { first: before(p.first), ..p.clone() }).collect(),
        }
    }

    /// The solid meshed at grid spacing `h` (or [`spacing`]'s for its radii and fillets).
    /// The default grid spacing of this solid: a fraction of its smallest radius, fillet and rim
    /// ([`spacing`]).
    pub fn default_spacing(&self) -> f64 {
        let (field, radii) = self.field();
        self.spacing_of(&field, &radii)
    }

    fn spacing_of(&self, field: &sdf::SmoothField, radii: &[f64]) -> f64 {
        let smallest_fillet = field
            .fillets
            .iter()
            .chain(field.cuts.iter().map(|c| &c.join))
            .copied()
            .filter(|&k| k > 0.0)
            .fold(self.radius, f64::min);
        let rim = field.cuts.iter().map(|c| c.rim).filter(|&r| r > 0.0).fold(field.rim, f64::min);
        let radius = self.parts.iter().map(|p| p.radius).fold(self.radius, f64::min);
        spacing(radii, rim, radius, smallest_fillet)
    }

    pub fn solid(&self, h: Option<f64>) -> SmoothSolid {
        let (field, radii) = self.field();
        let rim = field.cuts.iter().map(|c| c.rim).filter(|&r| r > 0.0).fold(field.rim, f64::min);
        let h = h.unwrap_or_else(|| self.spacing_of(&field, &radii));
        let (lo, hi) = super::bounds(&self.pieces);
        let grid = super::nets::Grid::covering(lo, hi, 2.0 * h, h);
        let mesh = super::nets::mesh(&field, &grid);
        let measured = mass::mass_properties(&mesh);
        // Per piece, in the pieces' order (0 for a void), from the field's per positive box.
        let mut per_box = field.fillets.iter();
        let fillets =
            self.pieces.iter().map(|p| if p.positive { per_box.next().copied().unwrap_or(0.0) } else { 0.0 }).collect();
        SmoothSolid {
            mesh,
            radii,
            fillets,
            radius: self.radius,
            rim,
            spacing: h,
            measured,
            decimated: false,
            planes: field.planes,
        }
    }

    /// `∫ dx / A(x)` over the smooth solid of this (load-carrying) recipe, the sections cut from
    /// its field at a grid spacing of `h` / [`super::SECTION_REFINEMENT`].
    pub fn series(&self, h: f64) -> Result<f64, crate::physics::SliceError> {
        let (field, radii) = self.field();
        let breaks = section_breaks(&self.pieces, &radii, self.radius);
        let (lo, hi) = super::bounds(&self.pieces);
        let hs = h / super::SECTION_REFINEMENT;
        super::quantities::series_integral(&breaks, &|xs| {
            xs.iter().map(|&x| super::slices::section_area(&field, x, [lo[1], lo[2]], [hi[1], hi[2]], hs)).collect()
        })
    }
}
