//! Molds of the smooth body (issues 12 and 13, docs/molds.md "Molds of the smooth body").
//!
//! The mold is laid out exactly as the boxes' mold of the same design ([`super::build`]: the
//! block, the parting or bond plane, keys, bolts, sprues, vents, lost cores' prints, anchor
//! pins), and then every part that touches the body is rebuilt as a signed-distance field
//! ([`field::Expr`]) and meshed ([`contour`]):
//!
//! * a half is its block (with the keys' bosses and cones, less its bolts, pins' grooves,
//!   prints' sockets, sprues, vents, key pockets and sockets — boxes and circular cones) less
//!   the smooth body's filled outline `E` (the filleted union of its rounded boxes); a bonded
//!   piece's lid also carries the *bosses*, the smooth voids the bond plane opens, below it;
//! * a lost core is its smooth (rounded) void plus its print's box;
//! * the anchor pins stay the boxes' parts (they touch only the body's flat side faces);
//! * the cast part is the smooth solid (the top piece turned over about the bond plane),
//!   clipped at the bond plane, less the prints and the anchors' holes.
//!
//! All of them on one grid, whose planes hug every face of the boxes: the flat faces, the
//! parting and bond faces included, are exactly planar, and the cavity is the surface of the
//! same field the body's STL is meshed from. Checked before anything is written: each part a
//! closed, outward 2-manifold; the block less all parts (and the keys' gaps, exact) holds the
//! cast part plus the channels to [`AGREEMENT`]; each half lifts off the cast part (sampled
//! vertical lines meet the part and its cores in one interval reaching the plane); and the
//! halves' thinnest wall at the cavity (rays from the cavity's vertices into the half) is at
//! least `printed_wall`.

use super::contour::{self, Axis, Grid};
use super::field::Expr;
use super::{Mold, MoldPart, Role};
use crate::diagnostic::{Error, ErrorKind, Span};
use crate::geometry::boolean::Aabb;
use crate::geometry::smooth::{self, planar, sdf::SmoothField, Recipe};
use crate::geometry::{check, mass, Mesh};

/// Grid cells per the smallest radius of the smooth solid (the body's own mesh uses 4 and at
/// least 7 per fillet, for its facet angles; the mold's cavity needs its volume, not its angles).
pub const CELLS_PER_RADIUS: f64 = 3.0;

/// The coarsest grid spacing away from the body and the cones, m (only box faces there,
/// which the grid's planes hold exactly).
pub const COARSE: f64 = 1e-3;

/// Relative agreement required between the cavity (block less parts and key gaps) and the
/// cast part plus its channels.
pub const AGREEMENT: f64 = 1e-4;

/// What the smooth mold's meshing measured.
#[derive(Debug, Clone, PartialEq)]
pub struct SmoothMold {
    /// The requested radius of the smooth body, m.
    pub radius: f64,
    /// The fine grid spacing, m.
    pub spacing: f64,
    /// Grid nodes.
    pub nodes: usize,
    /// The block less every part and the keys' gaps, m³.
    pub cavity: f64,
    /// `cavity` over (cast part + channels) − 1.
    pub agreement: f64,
    /// The thinnest wall of a half at the cavity: part name, thickness (m), where (m).
    pub cavity_wall: Option<(String, f64, [f64; 3])>,
    /// Vertical lines sampled for undercuts.
    pub columns: usize,
}

fn smooth_error(span: Span, message: String, hint: &str) -> Error {
    Error::new(ErrorKind::Geometry, span, message).label("this part").hint(hint.to_string())
}

/// The mold `rough` (built from the boxes at the same design) with its halves, lost cores and
/// cast part rebuilt round the smooth solid of `recipe` (see the module doc).
pub fn smoothed(rough: &Mold, recipe: &Recipe, span: Span) -> Result<Mold, Vec<Error>> {
    let name = &rough.name;
    if rough.parts.iter().any(|p| p.role == Role::Core) {
        return Err(vec![smooth_error(
            span,
            format!("the smooth mold of `{name}` cannot hold an open void's core yet"),
            "mold the rough body (without --smooth), or close the void",
        )]);
    }
    if !rough.anchor_pins.is_empty() {
        // Measured on specs/caterpillar_smooth.softbot (session 6): with its 4 pins the rebuilt
        // parts leave 24 mm³ less cavity than the cast part, channels and seats' flash; the
        // pins' shanks and grooves are not yet rebuilt round the smooth body.
        return Err(vec![smooth_error(
            span,
            format!(
                "the smooth mold of `{name}` cannot form its {} SMA anchor hole(s) with pins yet",
                rough.anchor_pins.len()
            ),
            "mold the rough body (without --smooth or the `smooth` block), or give the anchors no hole (`hole` unset) and pierce them after demolding",
        )]);
    }
    let (field, radii) = smooth::field(&recipe.pieces, recipe.radius);
    let outline = SmoothField { voids: Vec::new(), ..field.clone() };
    let bond = rough.bond.as_ref().map(|b| (b.plane, b.turned));
    let place = |e: Expr| match bond {
        Some((s, true)) => Expr::Turned(s, Box::new(e)),
        _ => e,
    };
    let turn_box = |b: &Aabb| match bond {
        Some((s, true)) => {
            Aabb { lo: [b.lo[0], 2.0 * s - b.hi[1], -b.hi[2]], hi: [b.hi[0], 2.0 * s - b.lo[1], -b.lo[2]] }
        }
        _ => *b,
    };
    let big = 1.0;
    let clip = bond.map(|(s, _)| Expr::Box(Aabb { lo: [-big; 3], hi: [big, s, big] }));
    let clipped = |e: Expr| match &clip {
        Some(c) => Expr::Inter(vec![e, c.clone()]),
        None => e,
    };
    // The voids, in the mold's frame: the ones the bond plane opens are the lid's bosses.
    let voids: Vec<(Aabb, smooth::sdf::RoundedBox)> =
        field.voids.iter().map(|v| (turn_box(&Aabb { lo: v.lo, hi: v.hi }), *v)).collect();
    let opened = |b: &Aabb| bond.is_some_and(|(s, _)| b.lo[1] < s && b.hi[1] > s);
    let void_field = |v: &smooth::sdf::RoundedBox| SmoothField {
        positive: vec![*v],
        fillets: vec![0.0],
        voids: Vec::new(),
        fillet: 0.0,
        rim: 0.0,
        ..SmoothField::default()
    };
    // A box whose top face lies on the bond plane (the hitches' tops) would be rounded into
    // the plane, leaving feather edges of the mold between it, its fillets and the plane (and
    // an undercut): the part's last `straight` under the plane is cast straight, its section
    // there extruded up to the plane (the boxes' radius plus fillet, so the section is below
    // every rounding and blend of those boxes).
    let straight = match bond {
        Some((s, _)) => recipe
            .pieces
            .iter()
            .zip(&radii)
            .zip(field_fillets(&recipe.pieces, &field))
            .filter(|((p, _), _)| p.positive)
            .filter(|((p, _), _)| (turn_box(&Aabb { lo: p.lo, hi: p.hi }).hi[1] - s).abs() <= 1e-9)
            .map(|((_, &r), k)| r + k)
            .fold(0.0, f64::max),
        None => 0.0,
    };
    let straightened = |e: Expr| match bond {
        Some((s, _)) if straight > 0.0 => Expr::Straight(s - straight, Box::new(e)),
        _ => e,
    };
    let e = clipped(straightened(place(Expr::Smooth(outline))));
    let bosses: Vec<Expr> = voids
        .iter()
        .filter(|(b, _)| opened(b))
        .map(|(_, v)| clipped(straightened(place(Expr::Smooth(void_field(v))))))
        .collect();
    let find = |role: Role| rough.parts.iter().filter(move |p| p.role == role);
    let (lower, upper) = match (find(Role::Lower).next(), find(Role::Upper).next()) {
        (Some(l), Some(u)) => (l, u),
        _ => return Err(vec![Error::bug(span, format_args!("the mold of `{name}` has no halves"))]),
    };
    // The boxes of the rough cavity, which the smooth outline replaces in the halves' cuts.
    let lost: Vec<&MoldPart> = find(Role::LostCore).collect();
    let rough_cavity: Vec<Aabb> = rough
        .envelope
        .iter()
        .chain(upper.boxes.positive.iter().skip(1))
        .chain(lost.iter().filter_map(|c| c.boxes.positive.first()))
        .copied()
        .collect();
    let kept = |cut: &[Aabb]| -> Vec<Expr> {
        cut.iter().filter(|b| !rough_cavity.contains(b)).map(|b| Expr::Box(*b)).collect()
    };
    let mut lower_cut = kept(&lower.boxes.voids);
    lower_cut.push(e.clone());
    let lower_add: Vec<Expr> =
        lower.boxes.positive.iter().map(|b| Expr::Box(*b)).chain(lower.pins.iter().map(|f| Expr::Cone(*f))).collect();
    let lower_field = Expr::less(Expr::Union(lower_add), lower_cut);
    let mut upper_cut = kept(&upper.boxes.voids);
    upper_cut.extend(upper.sockets.iter().map(|f| Expr::Cone(*f)));
    upper_cut.push(e.clone());
    let upper_block = Expr::less(Expr::Box(upper.boxes.positive[0]), upper_cut);
    let upper_field = if bosses.is_empty() {
        upper_block
    } else {
        Expr::Union(std::iter::once(upper_block).chain(bosses.iter().cloned()).collect())
    };
    // Each lost core: its smooth void (matched by its box) and its prints.
    let mut cores = Vec::new();
    for core in &lost {
        let Some(void_box) = core.boxes.positive.first() else { continue };
        let centre = |b: &Aabb| [0, 1, 2].map(|k| 0.5 * (b.lo[k] + b.hi[k]));
        let matched = voids.iter().find(|(b, _)| {
            (0..3).all(|k| (centre(b)[k] - centre(void_box)[k]).abs() <= 1e-9 && b.hi[k] - b.lo[k] >= 0.0)
        });
        let Some((_, v)) = matched else {
            return Err(vec![Error::bug(
                span,
                format_args!("core `{}` matches no void of the smooth solid", core.name),
            )]);
        };
        let shape = Expr::Union(
            std::iter::once(place(Expr::Smooth(void_field(v))))
                .chain(core.boxes.positive.iter().skip(1).map(|b| Expr::Box(*b)))
                .collect(),
        );
        cores.push((core, shape));
    }
    let prints: Vec<Expr> = lost.iter().flat_map(|c| c.boxes.positive.iter().skip(1)).map(|b| Expr::Box(*b)).collect();
    let holes: Vec<Expr> = rough.anchor_pins.iter().map(|p| Expr::Box(p.hole)).collect();
    let cast = Expr::less(
        clipped(straightened(place(Expr::Smooth(field.clone())))),
        prints.iter().chain(&holes).cloned().collect(),
    );

    // The grid: fine round the body and the cones, thin pairs at every box face.
    let smallest = radii
        .iter()
        .copied()
        .chain(field.fillets.iter().copied())
        .chain([field.rim])
        .filter(|&r| r > 0.0)
        .fold(recipe.radius, f64::min)
        .max(0.25 * recipe.radius);
    let h = smallest / CELLS_PER_RADIUS;
    let parts_fields: Vec<&Expr> =
        [&lower_field, &upper_field].into_iter().chain(cores.iter().map(|(_, f)| f)).chain([&cast]).collect();
    let mut faces: [Vec<f64>; 3] = Default::default();
    let mut fine: [Vec<[f64; 2]>; 3] = Default::default();
    for f in &parts_fields {
        leaves(f, &mut faces, &mut fine, h);
    }
    let body = recipe.pieces.iter().filter(|p| p.positive).fold(None, |acc: Option<Aabb>, p| {
        let b = turn_box(&Aabb { lo: p.lo, hi: p.hi });
        Some(acc.map_or(b, |a| Aabb {
            lo: [0, 1, 2].map(|k| a.lo[k].min(b.lo[k])),
            hi: [0, 1, 2].map(|k| a.hi[k].max(b.hi[k])),
        }))
    });
    if let Some(b) = body {
        let m = recipe.radius + 4.0 * h;
        for (k, f) in fine.iter_mut().enumerate() {
            f.push([b.lo[k] - m, b.hi[k] + m]);
        }
    }
    if let Some((s, _)) = bond {
        faces[1].push(s);
    }
    let block = rough.block;
    let axes = [0, 1, 2]
        .map(|k| Axis::new(block.lo[k] - 2.0 * COARSE, block.hi[k] + 2.0 * COARSE, &faces[k], &fine[k], h, COARSE));
    let grid = Grid { axes };
    let meshed = |what: &str, f: &Expr, grid: &Grid| -> Result<(Mesh, f64), Vec<Error>> {
        let mesh = planar::decimate(&contour::mesh(f, grid));
        check::check(&mesh).map_err(|d| {
            vec![super::parts::meshing_bug(what, span, format_args!("the smooth part is not a valid solid: {d}"))]
        })?;
        let volume = mass::mass_properties(&mesh).mass;
        if volume <= 0.0 {
            return Err(vec![super::parts::meshing_bug(what, span, "the smooth part is not outward")]);
        }
        Ok((mesh, volume))
    };

    let mut mold = rough.clone();
    let mut parts = Vec::new();
    for p in &rough.parts {
        let f = match p.role {
            Role::Lower => &lower_field,
            Role::Upper => &upper_field,
            Role::LostCore => match cores.iter().find(|(c, _)| c.name == p.name) {
                Some((_, f)) => f,
                None => continue,
            },
            _ => {
                parts.push(p.clone());
                continue;
            }
        };
        let (mesh, volume) = meshed(&p.name, f, &grid)?;
        parts.push(MoldPart { mesh, volume, ..p.clone() });
    }
    let (cast_mesh, cast_volume) = meshed("the cast part", &cast, &grid)?;
    drop(cast_mesh);
    // The keys' gaps (pocket and socket less boss and pin), meshed on the grid round each key,
    // so that their cones' chords are the halves' own.
    let mut gaps = 0.0;
    for (i, pocket) in rough.key_pockets.iter().enumerate() {
        let mut add = vec![Expr::Box(*pocket)];
        let mut cut: Vec<Expr> =
            lower.boxes.positive.iter().skip(1).filter(|b| inside(b, pocket)).map(|b| Expr::Box(*b)).collect();
        let mut reach = *pocket;
        for f in upper.sockets.iter().filter(|f| within(f, pocket)) {
            add.push(Expr::Cone(*f));
            reach = hull(&reach, &f.bounds());
        }
        cut.extend(lower.pins.iter().filter(|f| within(f, pocket)).map(|f| Expr::Cone(*f)));
        let gap = Expr::less(Expr::Union(add), cut);
        let (_, v) = meshed(&format!("the gap of key {}", i + 1), &gap, &grid.window(reach.lo, reach.hi))?;
        gaps += v;
    }
    // The bolts' holes run through the block: neither cavity nor part.
    let bolts: f64 = rough.bolt_holes.iter().map(|b| volume(&meet(b, &block))).sum();
    let cavity = volume(&block) - parts.iter().map(|p| p.volume).sum::<f64>() - gaps - bolts;
    // The cores' seats (their clearance round each core in its socket, below the cavity) fill
    // with silicone as flash: the same boxes as the rough mold's, away from the smooth surface.
    let expected = cast_volume + rough.channel_volume + rough.seat_volume;
    let agreement = cavity / expected - 1.0;
    if agreement.abs() > AGREEMENT {
        return Err(vec![Error::bug(
            span,
            format_args!(
                "the smooth mold of `{name}` leaves {} mm^3 of cavity for {} mm^3 of part, channels and seats' flash",
                cavity * 1e9,
                expected * 1e9
            ),
        )]);
    }
    let occupied = Expr::Union(std::iter::once(e.clone()).chain(cores.iter().map(|(_, f)| f.clone())).collect());
    let columns = undercuts(name, span, &occupied, rough.parting, bond.is_some(), body, h)?;
    let mut cavity_wall: Option<(String, f64, [f64; 3])> = None;
    for (p, f) in parts.iter().filter(|p| matches!(p.role, Role::Lower | Role::Upper)).zip([&lower_field, &upper_field])
    {
        if let Some((t, at)) = thinnest_at(&p.mesh, f, &e, h) {
            if cavity_wall.as_ref().map_or(true, |w| t < w.1) {
                cavity_wall = Some((p.name.clone(), t, at));
            }
        }
    }
    if straight > 0.0 {
        mold.notes.push(format!(
            "the part's last {} mm under the bond plane is cast straight (its section there extruded up to the plane): \
             a box whose face lies on the plane is not rounded into it, which would leave feather edges of the mold",
            crate::numbers::fixed(straight * 1e3, 3)
        ));
    }
    if let Some((part, t, at)) = cavity_wall.as_ref().filter(|w| w.1 < rough.settings.printed_wall * (1.0 - 1e-9)) {
        let mm = |v: f64| crate::numbers::fixed(v * 1e3, 3);
        return Err(vec![smooth_error(
            span,
            format!(
                "mold part `{part}` of `{name}` has a {} mm wall at the smooth body's cavity, at ({}, {}, {}) mm, thinner than the {} mm printed-wall minimum",
                mm(*t),
                mm(at[0]),
                mm(at[1]),
                mm(at[2]),
                mm(rough.settings.printed_wall)
            ),
            "a smaller --smooth radius, or set `printed_wall` to what your printer holds",
        )]);
    }
    mold.parts = parts;
    mold.part_volume = cast_volume
        + rough.print_holes.iter().map(|h| volume(&h.hole)).sum::<f64>()
        + rough.anchor_pins.iter().map(|p| volume(&p.hole)).sum::<f64>();
    mold.cast_volume = cast_volume;
    mold.smooth = Some(SmoothMold {
        radius: recipe.radius,
        spacing: h,
        nodes: grid.nodes(),
        cavity,
        agreement,
        cavity_wall,
        columns,
    });
    Ok(mold)
}

/// The fillet radius of each piece in the field (0 for a void).
fn field_fillets(pieces: &[smooth::Piece], field: &SmoothField) -> Vec<f64> {
    let mut per_box = field.fillets.iter();
    pieces.iter().map(|p| if p.positive { per_box.next().copied().unwrap_or(0.0) } else { 0.0 }).collect()
}

fn inside(a: &Aabb, b: &Aabb) -> bool {
    (0..3).all(|k| a.lo[k] >= b.lo[k] - 1e-12 && a.hi[k] <= b.hi[k] + 1e-12)
}

/// Whether the cone `f` stands on (or over) the pocket `b`.
fn within(f: &super::Frustum, b: &Aabb) -> bool {
    b.lo[0] <= f.centre[0] && f.centre[0] <= b.hi[0] && b.lo[2] <= f.centre[1] && f.centre[1] <= b.hi[2]
}

fn hull(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb { lo: [0, 1, 2].map(|k| a.lo[k].min(b.lo[k])), hi: [0, 1, 2].map(|k| a.hi[k].max(b.hi[k])) }
}

fn meet(a: &Aabb, b: &Aabb) -> Aabb {
    Aabb { lo: [0, 1, 2].map(|k| a.lo[k].max(b.lo[k])), hi: [0, 1, 2].map(|k| a.hi[k].min(b.hi[k])) }
}

fn volume(b: &Aabb) -> f64 {
    (0..3).map(|k| (b.hi[k] - b.lo[k]).max(0.0)).product()
}

/// The face coordinates of every box of `f` and the fine ranges of its cones.
fn leaves(f: &Expr, faces: &mut [Vec<f64>; 3], fine: &mut [Vec<[f64; 2]>; 3], h: f64) {
    match f {
        Expr::Box(b) => {
            for (k, f) in faces.iter_mut().enumerate() {
                f.extend([b.lo[k], b.hi[k]]);
            }
        }
        Expr::Cone(c) => {
            let r = c.r0.max(c.r1) + 2.0 * h;
            fine[0].push([c.centre[0] - r, c.centre[0] + r]);
            fine[2].push([c.centre[1] - r, c.centre[1] + r]);
            fine[1].push([c.y0 - 2.0 * h, c.y1 + 2.0 * h]);
            faces[1].extend([c.y0, c.y1]);
        }
        Expr::Union(es) | Expr::Inter(es) => es.iter().for_each(|e| leaves(e, faces, fine, h)),
        Expr::Not(e) => leaves(e, faces, fine, h),
        Expr::Turned(..) | Expr::Straight(..) | Expr::Smooth(_) => {}
    }
}

/// Undercuts: on vertical lines every `2 h` over the body, sampled every `h / 2`, the body
/// and its cores below the plane `s` (and, for a one-block mold, above it) must be one
/// interval reaching the plane. Returns the number of lines sampled.
fn undercuts(
    name: &str,
    span: Span,
    occupied: &Expr,
    s: f64,
    bonded: bool,
    body: Option<Aabb>,
    h: f64,
) -> Result<usize, Vec<Error>> {
    let Some(b) = body else { return Ok(0) };
    let step = 2.0 * h;
    let (nx, nz) = (((b.hi[0] - b.lo[0]) / step).ceil() as usize, ((b.hi[2] - b.lo[2]) / step).ceil() as usize);
    let dy = 0.5 * h;
    let ny = ((b.hi[1] - b.lo[1] + 4.0 * h) / dy).ceil() as usize;
    for i in 0..=nx {
        for k in 0..=nz {
            let (x, z) = (b.lo[0] + step * i as f64, b.lo[2] + step * k as f64);
            let column = occupied.near([x - h, b.lo[1] - 2.0 * h, z - h], [x + h, b.hi[1] + 2.0 * h, z + h]);
            let inside: Vec<(f64, bool)> = (0..=ny)
                .map(|j| b.lo[1] - 2.0 * h + dy * j as f64)
                .map(|y| (y, column.eval([x, y, z]) < 0.0))
                .collect();
            // Below the plane: once material is met going up, it must last to the plane.
            let below: Vec<bool> = inside.iter().filter(|(y, _)| *y < s - dy).map(|&(_, v)| v).collect();
            let above: Vec<bool> = inside.iter().rev().filter(|(y, _)| *y > s + dy).map(|&(_, v)| v).collect();
            let broken = |run: &[bool]| run.windows(2).any(|w| w[0] && !w[1]);
            if broken(&below) || (!bonded && broken(&above)) {
                return Err(vec![smooth_error(
                    span,
                    format!(
                        "the smooth part of `{name}` has an undercut at (x, z) = ({}, {}) mm: a vertical line there leaves the part and enters it again",
                        crate::numbers::fixed(x * 1e3, 3),
                        crate::numbers::fixed(z * 1e3, 3)
                    ),
                    "a smaller --smooth radius, or mold the rough body",
                )]);
            }
        }
    }
    Ok((nx + 1) * (nz + 1))
}

/// The thinnest wall of a half `mesh` (field `f`) at the cavity (`outline`'s surface): from
/// each vertex on it, the distance into the half along the cavity's normal until the half
/// ends (a vertex where the half does not begin along that normal, on an edge of the cavity
/// with the parting face or a socket, is left to the boxes' wall check).
fn thinnest_at(mesh: &Mesh, f: &Expr, outline: &Expr, h: f64) -> Option<(f64, [f64; 3])> {
    let mut best: Option<(f64, [f64; 3])> = None;
    let e = 1e-3 * h;
    for &v in &mesh.vertices {
        if outline.eval(v).abs() > 1e-3 * h {
            continue;
        }
        // Out of the body, into the half.
        let g = [0, 1, 2].map(|a| {
            let (mut p, mut m) = (v, v);
            p[a] += e;
            m[a] -= e;
            (outline.eval(p) - outline.eval(m)) / (2.0 * e)
        });
        let len = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
        if len < 1e-9 {
            continue;
        }
        let n = g.map(|c| c / len);
        let at = |t: f64| [0, 1, 2].map(|a| v[a] + t * n[a]);
        let mut t = 0.05 * h;
        if f.eval(at(t)) >= 0.0 {
            continue;
        }
        loop {
            let d = f.eval(at(t));
            if d >= 0.0 || t > 0.05 {
                break;
            }
            t += (-d).max(0.02 * h);
        }
        if best.map_or(true, |b| t < b.0) {
            best = Some((t, v));
        }
    }
    best
}

/// Every mold of `molds` whose segment or body has a smooth solid in `recipes` (per segment,
/// per body, in the model's order) rebuilt round it ([`smoothed`]).
pub fn smooth_molds(
    model: &crate::model::Model,
    molds: &mut [(Mold, f64)],
    recipes: &(Vec<Option<Recipe>>, Vec<Option<Recipe>>),
) -> Result<(), Vec<Error>> {
    let mut errors = Vec::new();
    for (mold, _) in molds.iter_mut() {
        let of = mold.bond.as_ref().map_or(mold.name.clone(), |b| b.of.clone());
        let segment = model.segments.iter().zip(&recipes.0).find(|(s, _)| s.name == of).map(|(s, r)| (s.span, r));
        let body = model.bodies.iter().zip(&recipes.1).find(|(b, _)| b.name == of).map(|(b, r)| (b.span, r));
        let Some((span, Some(recipe))) = segment.or(body) else { continue };
        match smoothed(mold, recipe, span) {
            Ok(m) => *mold = m,
            Err(mut e) => errors.append(&mut e),
        }
    }
    if errors.is_empty() {
        Ok(())
    } else {
        Err(errors)
    }
}
