//! Smooth solids of segments (issue 12, docs/smoothing.md "Segments and bodies"): a segment's
//! end faces are cut flat with their whole section, a body of equal segments is the hard union
//! of their smooth solids (flush across every joint, no ridge, mass N × the segment's), and a
//! step between two sections is filleted across the joint.

use softbot::geometry::smooth::{self, Part, Piece, Recipe};
use softbot::geometry::{check, Mesh};

const MM: f64 = 1e-3;

fn piece(name: &str, lo: [f64; 3], hi: [f64; 3], positive: bool, parent: Option<usize>) -> Piece {
    Piece {
        name: name.into(),
        lo: lo.map(|v| v * MM),
        hi: hi.map(|v| v * MM),
        positive,
        parent,
        open_x: false,
        foot: false,
    }
}

/// A hollow block between two end hitches, x from −L/2 to L/2 (mm), shifted by `dx` (mm), its
/// hitches `hitch` mm square and `l` mm long.
fn segment(dx: f64, first: usize, hitch: f64, l: f64) -> Vec<Piece> {
    let half = 8.0;
    let s = |mut p: Piece| {
        p.lo[0] += dx * MM;
        p.hi[0] += dx * MM;
        p.parent = p.parent.map(|q| q + first);
        p
    };
    let h = 0.5 * hitch;
    vec![
        s(piece("block", [-half + l, 0.0, -4.0], [half - l, 8.0, 4.0], true, None)),
        s(piece("cavity", [-half + l + 2.0, 2.0, -2.0], [half - l - 2.0, 6.0, 2.0], false, Some(0))),
        s(piece("hitch", [half - l, 4.0 - h, -h], [half, 4.0 + h, h], true, None)),
        s(piece("hitch[-x]", [-half, 4.0 - h, -h], [-half + l, 4.0 + h, h], true, None)),
    ]
}

fn body(hitches: &[f64], radius: f64) -> Recipe {
    let n = hitches.len();
    let mut pieces = Vec::new();
    let mut parts = Vec::new();
    for (i, &hitch) in hitches.iter().enumerate() {
        let dx = 16.0 * (i as f64 - 0.5 * (n as f64 - 1.0));
        let first = pieces.len();
        pieces.extend(segment(dx, first, hitch, 1.5));
        parts.push(Part { first, ends: [(dx - 8.0) * MM, (dx + 8.0) * MM], radius });
    }
    Recipe { pieces, radius, parts }
}

/// The area of the mesh's faces lying in the plane x = `c`.
fn area_in_plane(mesh: &Mesh, c: f64) -> f64 {
    (0..mesh.triangles.len())
        .filter(|&t| mesh.corners(t).iter().all(|p| (p[0] - c).abs() <= 1e-12))
        .map(|t| {
            let [a, b, p] = mesh.corners(t);
            let (u, v) = ([b[1] - a[1], b[2] - a[2]], [p[1] - a[1], p[2] - a[2]]);
            0.5 * (u[0] * v[1] - u[1] * v[0]).abs()
        })
        .sum()
}

#[test]
fn a_segments_end_faces_are_flat_and_hold_the_hitchs_whole_section() {
    let r = 1.0 * MM;
    let recipe = body(&[2.0], r);
    assert_eq!(recipe.planes(), vec![-8.0 * MM, 8.0 * MM]);
    let solid = recipe.solid(None);
    check::check(&solid.mesh).expect("a closed 2-manifold");
    // The hitch runs on past the end plane, so its x length no longer caps its radius: half of
    // its 2 mm side, 1 mm (rounded at both ends, its 1.5 mm length would cap it at 0.75 mm).
    assert!((solid.radii[2] - 1.0 * MM).abs() < 1e-12, "hitch radius {}", solid.radii[2]);
    // The end face: the hitch's section, a 2 mm square rounded at its radius, to the mesh's
    // chords (the face is exact; its rim is the rounded corners' polygon).
    let exact = (2.0 * MM).powi(2) - (4.0 - std::f64::consts::PI) * solid.radii[2].powi(2);
    for c in [-8.0 * MM, 8.0 * MM] {
        let a = area_in_plane(&solid.mesh, c);
        assert!((a - exact).abs() <= 2e-3 * exact, "end face at {c}: {a} vs {exact}");
    }
    // Off the end planes the facets stay within 20°; on them the edges are hard.
    let (angle, _) = smooth::worst_facets_off(&solid.mesh, &recipe.planes());
    assert!(angle <= smooth::MAX_FACET_ANGLE, "{angle}°");
    assert!(smooth::max_facet_angle(&solid.mesh) > 80.0);
}

#[test]
fn a_body_of_equal_segments_is_their_hard_union_flush_across_the_joints() {
    let r = 1.0 * MM;
    let one = body(&[2.0], r).solid(None);
    let three = body(&[2.0, 2.0, 2.0], r);
    // Only the body's own two ends are cut flat; its joints are not exempt from the gate.
    assert_eq!(three.planes(), vec![-24.0 * MM, 24.0 * MM]);
    let solid = three.solid(None);
    check::check(&solid.mesh).expect("a closed 2-manifold");
    let rel = (solid.measured.mass - 3.0 * one.measured.mass).abs() / (3.0 * one.measured.mass);
    assert!(rel <= 1e-5, "body volume vs 3 segments: {rel:e}");
    // No ridge where two hitches meet face to face: the facets stay within 20° everywhere off
    // the two ends (a filleted union of the two hitches bulged by (√2 − 1)·k there).
    let (angle, at) = smooth::worst_facets_off(&solid.mesh, &three.planes());
    assert!(angle <= smooth::MAX_FACET_ANGLE, "{angle}° at {at:?}");
    // The joint's section is the hitch's: no material added round it.
    let joint = 8.0 * MM;
    let near: Vec<&[f64; 3]> = solid.mesh.vertices.iter().filter(|p| (p[0] - joint).abs() < 0.2 * MM).collect();
    let reach = near.iter().map(|p| (p[2]).abs()).fold(0.0, f64::max);
    assert!(reach <= 1.0 * MM * (1.0 + 1e-6), "the joint reaches |z| = {} mm", reach / MM);
}

#[test]
fn a_step_between_two_sections_is_filleted_across_the_joint() {
    // A 2 mm hitch against a 6 mm one: the smaller is cut at the joint, the larger's end is
    // rounded, and a fillet joins them round the smaller section.
    let r = 1.0 * MM;
    let recipe = body(&[2.0, 6.0], r);
    let (field, _) = recipe.field();
    let joins: Vec<f64> = field.cuts.iter().map(|c| c.join).collect();
    assert_eq!(joins[0], 0.0);
    assert!(joins[1] > 0.0 && joins[1] <= smooth::FILLET_GAP * 1.5 * MM + 1e-12, "{joins:?}");
    let solid = recipe.solid(None);
    check::check(&solid.mesh).expect("a closed 2-manifold");
    let (angle, at) = smooth::worst_facets_off(&solid.mesh, &recipe.planes());
    println!("step joint: fillet {} mm, facets meet at {angle:.1}° at {at:?}", joins[1] / MM);
    assert!(angle <= smooth::MAX_FACET_ANGLE, "{angle}° at {at:?}");
}

#[test]
fn a_tube_narrowing_into_a_ring_keeps_its_channel_open_and_its_step_rounded() {
    // A tube (open along x) with a narrower ring tube on each end, as the pyramidal layouts'
    // payload channel: the tube's void ends, rounded, on the ring's face instead of boring into
    // the ring, and the ring's void runs on into the tube's.
    let r = 1.0 * MM;
    let mut core_void = piece("core_void", [-6.0, 3.0, -4.0], [6.0, 11.0, 4.0], false, Some(0));
    core_void.open_x = true;
    let mut ring_void = piece("ring_void", [6.0, 5.0, -2.0], [10.0, 9.0, 2.0], false, Some(2));
    ring_void.open_x = true;
    let mut ring_void_mx = piece("ring_void[-x]", [-10.0, 5.0, -2.0], [-6.0, 9.0, 2.0], false, Some(4));
    ring_void_mx.open_x = true;
    let pieces = vec![
        piece("core", [-6.0, 0.0, -7.0], [6.0, 14.0, 7.0], true, None),
        core_void,
        piece("ring", [6.0, 2.0, -5.0], [10.0, 12.0, 5.0], true, None),
        ring_void,
        piece("ring[-x]", [-10.0, 2.0, -5.0], [-6.0, 12.0, 5.0], true, None),
        ring_void_mx,
    ];
    let recipe = Recipe { pieces, radius: r, parts: vec![Part { first: 0, ends: [-10.0 * MM, 10.0 * MM], radius: r }] };
    let (field, _) = recipe.field();
    for i in 0..=200 {
        let x = (-10.0 + 0.1 * f64::from(i)) * MM;
        assert!(field.distance([x, 7.0 * MM, 0.0]) > 0.0, "the channel is closed at x = {} mm", x / MM);
    }
    let solid = recipe.solid(None);
    check::check(&solid.mesh).expect("a closed 2-manifold");
    // Inside, where the tube's void ends on the ring's face and the ring's runs on into it,
    // the facets stay within 20° (the two voids' edge rounded: 64.4° with a hard union of the
    // voids). (Not so at the cut end of a hollow ring: 73.2° at
    // (9.96, 12.0, −4.0) mm, one cell in from the end plane where its top face's rounding
    // starts, docs/smoothing.md "Not done yet": the facet gate refuses that solid.)
    let inside: Vec<usize> = (0..solid.mesh.triangles.len())
        .filter(|&t| solid.mesh.corners(t).iter().all(|p| p[0].abs() <= 9.0 * MM))
        .collect();
    let mesh = Mesh {
        vertices: solid.mesh.vertices.clone(),
        triangles: inside.iter().map(|&t| solid.mesh.triangles[t]).collect(),
    };
    let (angle, at) = smooth::worst_facets(&mesh);
    assert!(angle <= smooth::MAX_FACET_ANGLE, "{angle}° at {at:?}");
}
