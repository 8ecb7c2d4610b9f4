//! The cores: removable bars for open voids (split at their widest section when they narrow
//! outward), cores with a print for closed voids (pulled out where the core is a straight bar
//! of its print's section, else lost). How each is seated in the mold: [`super::seats`].

use super::*;

/// A removable core of open voids.
pub(super) struct OpenCore {
    pub(super) name: String,
    /// Along x, from its cut face (or its −x end) outward.
    pub(super) boxes: Vec<Aabb>,
}

/// The cores of the open voids: chains of open voids touching end to end, run out past the
/// part's ends by `socket`, split at their widest section when they narrow outward.
pub(super) fn open_cores(
    name: &str,
    span: Span,
    pieces: &[Piece],
    voids: &[&Piece],
    envelope: &[Aabb],
    bounds: &Aabb,
    socket: f64,
) -> (Vec<OpenCore>, Vec<Error>) {
    let open: Vec<&Piece> = voids.iter().copied().filter(|v| v.open_x).collect();
    let mut group_of: Vec<usize> = (0..open.len()).collect();
    pub(super) fn root(g: &mut [usize], mut i: usize) -> usize {
        while g[i] != i {
            g[i] = g[g[i]];
            i = g[i];
        }
        i
    }
    let overlap_yz = |a: &Aabb, b: &Aabb| (1..3).all(|k| a.lo[k] < b.hi[k] && b.lo[k] < a.hi[k]);
    for a in 0..open.len() {
        for b in a + 1..open.len() {
            let (p, q) = (&open[a].b, &open[b].b);
            let touch = p.hi[0] == q.lo[0] || q.hi[0] == p.lo[0] || (p.lo[0] < q.hi[0] && q.lo[0] < p.hi[0]);
            if touch && overlap_yz(p, q) {
                let (ra, rb) = (root(&mut group_of, a), root(&mut group_of, b));
                group_of[ra.max(rb)] = ra.min(rb);
            }
        }
    }
    let mut groups: Vec<Vec<&Piece>> = Vec::new();
    let mut index_of = std::collections::BTreeMap::new();
    for (i, v) in open.iter().enumerate() {
        let r = root(&mut group_of, i);
        let g = *index_of.entry(r).or_insert_with(|| {
            groups.push(Vec::new());
            groups.len() - 1
        });
        groups[g].push(*v);
    }
    let mut cores = Vec::new();
    let mut errors = Vec::new();
    let labels = Labels::new(envelope, &voids.iter().map(|v| v.b).collect::<Vec<_>>(), &[], &[]);
    for mut group in groups {
        group.sort_by(|a, b| a.b.lo[0].total_cmp(&b.b.lo[0]));
        let first = group[0].name.clone();
        let error = |why: String, hint: &str| {
            let label = &group[0].label;
            let e = mold_error(
                group[0].span,
                format!("the open void `{label}` of `{name}` {why}"),
                "this void",
                hint.to_string(),
            );
            in_part(e, span)
        };
        // A chain: each box starts where the previous ends.
        if group.windows(2).any(|w| w[0].b.hi[0] != w[1].b.lo[0]) {
            errors.push(error(
                "overlaps another open void along x: its core would not be one bar".into(),
                "make the open voids meet end to end",
            ));
            continue;
        }
        let mut boxes: Vec<Aabb> = group.iter().map(|v| v.b).collect();
        // Nothing may close the tube between its ends and the part's.
        let ends = [
            Aabb {
                lo: [bounds.lo[0], boxes[0].lo[1], boxes[0].lo[2]],
                hi: [boxes[0].lo[0], boxes[0].hi[1], boxes[0].hi[2]],
            },
            {
                let l = boxes[boxes.len() - 1];
                Aabb { lo: [l.hi[0], l.lo[1], l.lo[2]], hi: [bounds.hi[0], l.hi[1], l.hi[2]] }
            },
        ];
        if let Some(end) = ends.iter().find(|e| e.is_solid() && region_has(&labels, e, SILICONE)) {
            let closer =
                pieces.iter().find(|p| p.positive && (0..3).all(|k| p.b.lo[k] < end.hi[k] && end.lo[k] < p.b.hi[k]));
            errors.push(error(
                format!(
                    "does not open at the part's ends: {} closes it",
                    closer.map_or("material".to_string(), |p| format!("prism `{}`", p.label))
                ),
                "an open void's core must slide out of the part's end; remove what closes it, or make the void closed",
            ));
            continue;
        }
        boxes[0].lo[0] = bounds.lo[0] - socket;
        let last = boxes.len() - 1;
        boxes[last].hi[0] = bounds.hi[0] + socket;
        // Widest section, and nesting outward from it.
        let widest = boxes.iter().map(section).fold(0.0, f64::max);
        let run: Vec<usize> = (0..boxes.len()).filter(|&i| section(&boxes[i]) >= widest * (1.0 - 1e-12)).collect();
        let (a, b) = (run[0], run[run.len() - 1]);
        let contains =
            |outer: &Aabb, inner: &Aabb| (1..3).all(|k| outer.lo[k] <= inner.lo[k] && inner.hi[k] <= outer.hi[k]);
        let nested = (a..b).all(|i| contains(&boxes[a], &boxes[i + 1]) && contains(&boxes[i + 1], &boxes[a]))
            && (0..a).all(|i| contains(&boxes[i + 1], &boxes[i]))
            && (b..last).all(|i| contains(&boxes[i], &boxes[i + 1]));
        if !nested {
            errors.push(error(
                "narrows and widens again along x: no core can be pulled out of it".into(),
                "a payload tube must shrink away from its widest section (the paper's ordering constraint); mold \
                 a body whose tubes step at the joints segment by segment (`softbot mold SPEC --only SEGMENT`)",
            ));
            continue;
        }
        if boxes.iter().all(|c| section(c) >= widest * (1.0 - 1e-12)) {
            // A straight bar lies on its broadest face.
            cores.push(OpenCore { name: format!("{first}_core"), boxes });
        } else {
            let cut = 0.5 * (boxes[a].lo[0] + boxes[b].hi[0]);
            let mut left = Vec::new();
            let mut right = Vec::new();
            for c in &boxes {
                if c.lo[0] < cut {
                    let mut l = *c;
                    l.hi[0] = l.hi[0].min(cut);
                    left.push(l);
                }
                if c.hi[0] > cut {
                    let mut r = *c;
                    r.lo[0] = r.lo[0].max(cut);
                    right.push(r);
                }
            }
            // Each piece listed from its cut face outward.
            left.reverse();
            cores.push(OpenCore { name: format!("{first}_core_a"), boxes: left });
            cores.push(OpenCore { name: format!("{first}_core_b"), boxes: right });
        }
    }
    (cores, errors)
}

/// The core of closed void `v`: the void plus a square print through the thinner of its top
/// and bottom walls, down `socket` into the lower half's floor, or up through the upper half to
/// the block's top `top` (where a head will hang it); and the hole the print leaves in the wall.
/// `None` when neither wall is solid silicone all the way out.
pub(super) fn lost_core(
    v: &Piece,
    envelope: &[Aabb],
    voids: &[Aabb],
    s: &MoldSettings,
    socket: f64,
    top: f64,
) -> Option<(Vec<Aabb>, Aabb)> {
    let b = v.b;
    // The print's span on axis k: centred on the void, the void's own faces where it is as
    // wide (so faces meet exactly).
    let span_on = |k: usize| -> [f64; 2] {
        if s.core_print >= b.hi[k] - b.lo[k] {
            [b.lo[k], b.hi[k]]
        } else {
            let c = 0.5 * (b.lo[k] + b.hi[k]);
            [c - 0.5 * s.core_print, c + 0.5 * s.core_print]
        }
    };
    let (px, pz) = (span_on(0), span_on(2));
    let all = bounding(envelope).expect("material");
    let column = Aabb { lo: [px[0], all.lo[1] - 1.0, pz[0]], hi: [px[1], all.hi[1] + 1.0, pz[1]] };
    let labels = Labels::new(envelope, voids, &[], &[column]);
    let (i0, i1) = labels.range(0, column.lo[0], column.hi[0]);
    let (k0, k1) = labels.range(2, column.lo[2], column.hi[2]);
    let slab = |j: usize| -> Option<u8> {
        let mut kinds = (i0..i1).flat_map(|i| (k0..k1).map(move |k| (i, k))).map(|(i, k)| labels.at(i, j, k));
        let first = kinds.next()?;
        kinds.all(|c| c == first).then_some(first)
    };
    let (jt, _) = labels.range(1, b.hi[1], b.hi[1]);
    let (jb, _) = labels.range(1, b.lo[1], b.lo[1]);
    // Up from the void's top: slabs of silicone until the outside.
    let walk = |mut j: isize, step: isize| -> Option<f64> {
        while j >= 0 && (j as usize) < labels.n[1] {
            match slab(j as usize) {
                Some(SILICONE) => j += step,
                Some(EMPTY) => return Some(labels.axes[1][if step > 0 { j as usize } else { j as usize + 1 }]),
                _ => return None,
            }
        }
        Some(labels.axes[1][if step > 0 { labels.n[1] } else { 0 }])
    };
    let up = walk(jt as isize, 1).map(|y| (y - b.hi[1], y));
    let down = walk(jb as isize - 1, -1).map(|y| (b.lo[1] - y, y));
    let footprint = |lo: f64, hi: f64| Aabb { lo: [px[0], lo, pz[0]], hi: [px[1], hi, pz[1]] };
    match (up, down) {
        (Some((du, yu)), d) if d.map_or(true, |(dd, _)| du <= dd) => {
            Some((vec![b, footprint(b.hi[1], top)], footprint(b.hi[1], yu)))
        }
        (_, Some((_, yd))) => Some((vec![b, footprint(yd - socket, b.lo[1])], footprint(yd, b.lo[1]))),
        _ => None,
    }
}

/// A lost core: its name and its boxes (the void, then its print).
pub(super) type LostCore = (String, Vec<Aabb>);

/// The lost cores of the closed voids among `voids` (named `VOID_core`), with the holes their
/// prints leave (`all_voids`: every void's box, in which a print must not run); a diagnostic
/// for each void no print can reach. `(socket, top)`: how deep a print goes into the lower
/// half, and the block's top an upward print runs to.
pub(super) fn lost_cores(
    name: &str,
    span: Span,
    voids: &[&Piece],
    all_voids: &[Aabb],
    envelope: &[Aabb],
    s: &MoldSettings,
    (socket, top): (f64, f64),
) -> Result<(Vec<LostCore>, Vec<PrintHole>), Vec<Error>> {
    let mut lost = Vec::new();
    let mut holes = Vec::new();
    let mut errors = Vec::new();
    for v in voids.iter().filter(|v| !v.open_x) {
        match lost_core(v, envelope, all_voids, s, socket, top) {
            Some((core, hole)) => {
                lost.push((format!("{}_core", v.name), core));
                holes.push(PrintHole { void: v.label.clone(), hole });
            }
            None => errors.push(in_part(
                mold_error(
                    v.span,
                    format!(
                        "the closed void `{}` of `{name}` cannot be held by a core print: material above and below \
                         it is not solid silicone all the way out",
                        v.label
                    ),
                    "this void",
                    "a lost core needs a straight vertical path of material from the void to the outside; open \
                     the void (`open x`) or move it"
                        .into(),
                ),
                span,
            )),
        }
    }
    if errors.is_empty() {
        Ok((lost, holes))
    } else {
        Err(errors)
    }
}

/// Young's modulus of a printed PLA core, Pa (3–3.5 GPa is typical; the stiffer end).
pub const E_PLA: f64 = 3.5e9;
/// Young's modulus of a steel rod that can stand in for a slender core, Pa.
pub const E_STEEL: f64 = 200e9;
/// Density of a printed PLA core, kg/m³.
pub const RHO_PLA: f64 = 1240.0;
/// The side load a core must bear at its free end while the mold is closed and poured (a
/// light touch, the pour stream of a viscous silicone): 0.05 N, about 5 gram-force.
pub const CASTING_LOAD: f64 = 0.05;

/// A core too slender to stay straight: its name, its free length, the tip deflection under
/// [`CASTING_LOAD`] in PLA and in steel, and under its own weight in the silicone (PLA), m.
#[derive(Debug, Clone, PartialEq)]
pub struct Slender {
    pub core: String,
    pub length: f64,
    pub deflection: f64,
    pub steel: f64,
    pub own_weight: f64,
}

/// The open cores of `mold` whose free end moves more than the mold's `tolerance` under
/// [`CASTING_LOAD`] (printed in PLA), in a silicone of density `rho`. A split core is a cantilever from its socket in
/// the block's end wall (`socket` deep) to its cut face, whose tip deflection under a load `F`
/// at the tip is exact for the piecewise prismatic bar: δ = F / (3 E) Σ_i ((L − a_i)³ −
/// (L − b_i)³) / I_i over its boxes [a_i, b_i] from the socket, in the weaker of the two
/// bending directions; a straight core held in both end walls is a fixed–fixed beam loaded at
/// its middle, δ = F L³ / (192 E I) at its narrowest section. Its own weight in the silicone,
/// w = (ρ_PLA − ρ) g A, bends a cantilever w L⁴ / (8 E I) (narrowest section).
pub fn slender_cores(mold: &Mold, rho: f64) -> Vec<Slender> {
    let socket = 0.5 * mold.settings.wall;
    let mut out = Vec::new();
    for c in mold.parts.iter().filter(|p| p.role == Role::Core) {
        let boxes = &c.boxes.positive;
        let Some(b) = bounding(boxes) else { continue };
        let split = c.name.ends_with("_core_a") || c.name.ends_with("_core_b");
        let inertia = |x: &Aabb| {
            let (h, w) = (x.hi[1] - x.lo[1], x.hi[2] - x.lo[2]);
            (w * h.powi(3) / 12.0).min(h * w.powi(3) / 12.0)
        };
        let narrowest = boxes.iter().min_by(|p, q| inertia(p).total_cmp(&inertia(q))).copied().unwrap_or(b);
        let (i_min, area) = (inertia(&narrowest), section(&narrowest));
        let length = (b.hi[0] - b.lo[0] - if split { socket } else { 2.0 * socket }).max(0.0);
        let compliance = if split {
            // Listed from the cut face outward: the last box runs into the socket.
            let at_lo = boxes.last().is_some_and(|l| l.lo[0] <= b.lo[0]);
            let (outer, dir) = if at_lo { (b.lo[0] + socket, 1.0) } else { (b.hi[0] - socket, -1.0) };
            let from = |x: f64| (dir * (x - outer)).clamp(0.0, length);
            boxes
                .iter()
                .map(|x| {
                    let (a, e) = (from(x.lo[0]).min(from(x.hi[0])), from(x.lo[0]).max(from(x.hi[0])));
                    ((length - a).powi(3) - (length - e).powi(3)) / (3.0 * inertia(x))
                })
                .sum::<f64>()
        } else {
            length.powi(3) / (192.0 * i_min)
        };
        let deflection = CASTING_LOAD * compliance / E_PLA;
        if deflection > mold.settings.tolerance {
            let w = (RHO_PLA - rho).max(0.0) * 9.81 * area;
            out.push(Slender {
                core: c.name.clone(),
                length,
                deflection,
                steel: CASTING_LOAD * compliance / E_STEEL,
                own_weight: w * length.powi(4) / (8.0 * E_PLA * i_min),
            });
        }
    }
    out
}
