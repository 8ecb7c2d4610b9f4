//! The geometry stage on the bundled specs and on random prism unions (proptest): every mesh is
//! a closed, outward, 2-manifold solid whose mass properties from the triangles agree with the
//! closed forms to 1e-9, and with the exact cell decomposition for any overlap.

use proptest::prelude::*;
use proptest::test_runner::FileFailurePersistence;
use softbot::compile::{self, CompileOptions};
use softbot::geometry::{self, boolean, cells, check, mass, Aabb, Part};
use softbot::model::{Model, PrismValues};
use softbot::physics::{self, MassProperties};
use softbot::{frontend, solve};

fn specs() -> Vec<(String, Model)> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs");
    let mut paths: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    paths.sort();
    paths
        .iter()
        .map(|p| {
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            let checked = frontend::check(&p.display().to_string(), &std::fs::read_to_string(p).unwrap(), &[]);
            let model = checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)));
            (name, model)
        })
        .collect()
}

#[track_caller]
fn assert_agree(measured: &MassProperties<f64>, closed: &MassProperties<f64>, size: f64, what: &str) {
    let rel = |a: f64, b: f64, scale: f64| (a - b).abs() / scale;
    assert!(
        rel(measured.mass, closed.mass, closed.mass.abs()) <= 1e-9,
        "{what}: volume {} vs {}",
        measured.mass,
        closed.mass
    );
    for k in 0..3 {
        assert!(
            rel(measured.com[k], closed.com[k], size) <= 1e-9,
            "{what}: com {:?} vs {:?}",
            measured.com,
            closed.com
        );
    }
    let largest = (0..3).map(|k| closed.inertia[k][k].abs()).fold(0.0, f64::max);
    for i in 0..3 {
        for j in 0..3 {
            assert!(
                rel(measured.inertia[i][j], closed.inertia[i][j], largest) <= 1e-9,
                "{what}: inertia {:?} vs {:?}",
                measured.inertia,
                closed.inertia
            );
        }
    }
}

fn size_of(mesh: &geometry::Mesh) -> f64 {
    let (lo, hi) = mesh.bounds().unwrap();
    (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max)
}

/// The segment's own (unsnapped) closed forms, and for a body those of all its copies.
fn closed_forms(model: &Model, designs: &[Vec<f64>]) -> (Vec<MassProperties<f64>>, Vec<MassProperties<f64>>) {
    let segments = model.segments.iter().zip(designs).map(|(s, x)| physics::mass_properties(&s.prism_values(x), 1.0));
    let bodies = model.bodies.iter().map(|b| {
        // Every copy's prisms at its centre along x: `count` copies of one segment at
        // (i − (count − 1)/2) · length, or a mixed body's copies end to end by their lengths.
        let all: Vec<PrismValues<f64>> = b
            .copy_segments()
            .into_iter()
            .zip(b.offsets(&model.segments))
            .flat_map(|(s, shift)| {
                model.segments[s]
                    .prism_values(&designs[s])
                    .into_iter()
                    .map(move |v| PrismValues { xc: v.xc + shift, ..v })
            })
            .collect();
        if b.copies.is_empty() {
            for (i, shift) in b.offsets(&model.segments).into_iter().enumerate() {
                assert_eq!(shift, geometry::copy_shift(i as u32, b.count, model.segments[b.segment].length));
            }
        }
        physics::mass_properties(&all, 1.0)
    });
    (segments.collect(), bodies.collect())
}

fn check_geometry(name: &str, model: &Model, designs: &[Vec<f64>]) {
    let g = geometry::build(model, designs).unwrap_or_else(|e| panic!("{name}: {e:?}"));
    let (seg_closed, body_closed) = closed_forms(model, designs);
    for (solid, closed) in g.segments.iter().zip(&seg_closed).chain(g.bodies.iter().zip(&body_closed)) {
        let what = format!("{name}: {}", solid.name);
        let topology = check::check(&solid.mesh).unwrap_or_else(|d| panic!("{what}: {d}"));
        assert_eq!(topology, solid.topology);
        // Against the design's own closed forms, before snapping.
        assert_agree(&mass::mass_properties(&solid.mesh), closed, size_of(&solid.mesh), &what);
        assert_eq!(solid.copy_of_triangle.len(), solid.mesh.triangles.len());
        assert!(!solid.voids.is_empty(), "{what}: every bundled segment has voids");
        check::check(&solid.voids).unwrap_or_else(|d| panic!("{what} voids: {d}"));
    }
    for (body, solid) in model.bodies.iter().zip(&g.bodies) {
        let order = body.copy_segments();
        let offsets = body.offsets(&model.segments);
        let copies_mass: f64 = order.iter().map(|&s| g.segments[s].measured.mass).sum();
        assert!((solid.measured.mass - copies_mass).abs() <= 1e-9 * solid.measured.mass);
        let (lo, hi) = solid.mesh.bounds().unwrap();
        let (first, last) = (order[0], order[order.len() - 1]);
        let (slo, _) = g.segments[first].mesh.bounds().unwrap();
        let (_, shi) = g.segments[last].mesh.bounds().unwrap();
        assert!(
            (lo[0] - (slo[0] + offsets[0])).abs() < 1e-12
                && (hi[0] - (shi[0] + offsets[order.len() - 1])).abs() < 1e-12
        );
        assert_eq!(solid.copies.len(), body.count as usize);
        // Every copy has its triangles, and they lie within its slot along x.
        for (c, (&s, &centre)) in order.iter().zip(&offsets).enumerate() {
            let half = 0.5 * model.segments[s].length;
            let mut any = false;
            for (t, &copy) in solid.copy_of_triangle.iter().enumerate() {
                if copy as usize == c {
                    any = true;
                    for p in solid.mesh.corners(t) {
                        assert!(p[0] >= centre - half - 1e-12 && p[0] <= centre + half + 1e-12);
                    }
                }
            }
            assert!(any, "copy {c} of {} has no triangle", body.name);
        }
    }
}

#[test]
fn every_spec_meshes_at_its_start_point_but_one_whose_walls_vanish() {
    for (name, model) in specs() {
        let designs: Vec<Vec<f64>> = model.segments.iter().map(|s| s.start()).collect();
        if name != "detailed_pyramidal.softbot" {
            check_geometry(&name, &model, &designs);
            continue;
        }
        // At its start the ring's open void is exactly as wide as the end prism, so the
        // channel meets the outside along an edge: a wall of zero thickness, no manifold.
        let errors = geometry::build(&model, &designs).unwrap_err();
        assert_eq!(errors.len(), 1);
        let e = &errors[0];
        assert!(e.message.contains("touches itself only along an edge"), "{}", e.message);
        assert!(e.message.contains("`ring[-x]`") && e.message.contains("`end[-x]`"), "{}", e.message);
    }
}

#[test]
fn every_spec_meshes_at_its_solved_design() {
    for (name, model) in specs() {
        let options =
            CompileOptions { solve: solve::Options { starts: 3, ..Default::default() }, ..Default::default() };
        let compiled = compile::compile(&model, &name, &options, &mut |_, _, _| {});
        let designs = compiled.designs();
        check_geometry(&name, &model, &designs);
    }
}

#[test]
fn the_hitch_segment_is_one_piece_with_three_closed_cavities() {
    let (_, model) = specs().into_iter().find(|(n, _)| n == "flexible_hitch.softbot").unwrap();
    let designs: Vec<Vec<f64>> = model.segments.iter().map(|s| s.start()).collect();
    let g = geometry::build(&model, &designs).unwrap();
    // The body box with its cavity, the two hollow feet: the outside and three cavities.
    assert_eq!(g.segments[0].topology.shells, 4);
    assert_eq!(g.segments[0].topology.euler_characteristic, 8);
}

/// A box from integer grid corners (in mm) on a coarse lattice, so faces touch and coincide.
fn grid_box() -> impl Strategy<Value = Aabb> {
    (0i32..6, 0i32..6, 0i32..6, 1i32..5, 1i32..5, 1i32..5).prop_map(|(x, y, z, dx, dy, dz)| {
        let lo = [x, y, z].map(|c| f64::from(c) * 1e-3);
        Aabb { lo, hi: [lo[0] + f64::from(dx) * 1e-3, lo[1] + f64::from(dy) * 1e-3, lo[2] + f64::from(dz) * 1e-3] }
    })
}

/// A box anywhere in a 6 mm cube, any size.
fn free_box() -> impl Strategy<Value = Aabb> {
    (prop::array::uniform3(0.0f64..5.0), prop::array::uniform3(0.2f64..4.0)).prop_map(|(lo, d)| Aabb {
        lo: lo.map(|c| c * 1e-3),
        hi: [(lo[0] + d[0]) * 1e-3, (lo[1] + d[1]) * 1e-3, (lo[2] + d[2]) * 1e-3],
    })
}

fn any_box() -> impl Strategy<Value = Aabb> {
    prop_oneof![3 => grid_box(), 1 => free_box()]
}

fn values_of(boxes: &[Aabb], sign: f64) -> Vec<PrismValues<f64>> {
    boxes
        .iter()
        .map(|b| PrismValues {
            sign,
            foot: false,
            l: b.hi[0] - b.lo[0],
            h: b.hi[1] - b.lo[1],
            w: b.hi[2] - b.lo[2],
            xc: 0.5 * (b.lo[0] + b.hi[0]),
            yc: 0.5 * (b.lo[1] + b.hi[1]),
            zc: 0.5 * (b.lo[2] + b.hi[2]),
        })
        .collect()
}

/// Whether the solid of `parts` touches itself only along an edge or at a corner, by brute
/// force over the grid of its material cells: at some grid vertex the eight cells around it
/// split into more than one face-connected group of material cells, or of empty ones.
fn pinched(parts: &[Part]) -> bool {
    let cells = cells::material_cells(parts);
    let mut axes: [Vec<f64>; 3] = Default::default();
    for (k, axis) in axes.iter_mut().enumerate() {
        *axis = cells.iter().flat_map(|b| [b.lo[k], b.hi[k]]).collect();
        axis.sort_by(f64::total_cmp);
        axis.dedup();
    }
    let n = [axes[0].len() + 1, axes[1].len() + 1, axes[2].len() + 1];
    // Cells of the grid padded by one empty layer on every side: cell c spans
    // [axes[c - 1], axes[c]].
    let mut solid = vec![false; n[0] * n[1] * n[2]];
    let find = |k: usize, v: f64| axes[k].binary_search_by(|c| c.total_cmp(&v)).unwrap();
    for b in &cells {
        for i in find(0, b.lo[0])..find(0, b.hi[0]) {
            for j in find(1, b.lo[1])..find(1, b.hi[1]) {
                for k in find(2, b.lo[2])..find(2, b.hi[2]) {
                    solid[((i + 1) * n[1] + j + 1) * n[2] + k + 1] = true;
                }
            }
        }
    }
    for i in 0..axes[0].len() {
        for j in 0..axes[1].len() {
            for k in 0..axes[2].len() {
                // The eight cells around grid vertex (i, j, k).
                let mut s = [false; 8];
                for (c, item) in s.iter_mut().enumerate() {
                    let cell = [i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)];
                    *item = solid[(cell[0] * n[1] + cell[1]) * n[2] + cell[2]];
                }
                // Group material cells by shared faces (cells differing in one bit).
                let groups = |want: bool| {
                    let mut seen = [false; 8];
                    let mut count = 0;
                    for start in 0..8 {
                        if s[start] != want || seen[start] {
                            continue;
                        }
                        count += 1;
                        let mut stack = vec![start];
                        seen[start] = true;
                        while let Some(c) = stack.pop() {
                            for bit in [1, 2, 4] {
                                let d = c ^ bit;
                                if s[d] == want && !seen[d] {
                                    seen[d] = true;
                                    stack.push(d);
                                }
                            }
                        }
                    }
                    count
                };
                // A manifold neighbourhood has one face-connected group of material cells and
                // one of empty cells (or none of either).
                if groups(true) > 1 || groups(false) > 1 {
                    return true;
                }
            }
        }
    }
    false
}

fn overlaps(a: &Aabb, b: &Aabb) -> bool {
    (0..3).all(|k| a.lo[k].max(b.lo[k]) < a.hi[k].min(b.hi[k]))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: Some(Box::new(FileFailurePersistence::Direct("tests/geometry.proptest-regressions"))), ..ProptestConfig::default() })]

    /// Any union of boxes minus any union of voids, overlapping, touching or flush: the mesh
    /// is valid (unless the solid touches itself only along an edge or at a corner, which the
    /// check must then report) and its mass properties are those of the exact cell
    /// decomposition.
    #[test]
    fn random_unions_match_the_cell_decomposition(
        positive in prop::collection::vec(any_box(), 1..7),
        voids in prop::collection::vec(any_box(), 0..4),
    ) {
        let mut boxes: Vec<Aabb> = positive.iter().chain(&voids).copied().collect();
        boolean::snap(&mut boxes);
        let part = Part { positive: boxes[..positive.len()].to_vec(), voids: boxes[positive.len()..].to_vec() };
        let parts = [part];
        let mesh = boolean::solid(&parts);
        let exact = cells::measures(&parts);
        if exact.volume == 0.0 {
            prop_assert!(mesh.is_empty());
            return Ok(());
        }
        match check::check(&mesh) {
            Ok(_) => {}
            Err(check::Defect::NonManifoldEdge { .. } | check::Defect::NonManifoldVertex { .. }) => {
                prop_assert!(pinched(&parts), "reported a pinch where the cells have none");
                return Ok(());
            }
            Err(d) => return Err(TestCaseError::fail(d.to_string())),
        }
        prop_assert!(!pinched(&parts), "a pinch the check missed");
        let cell_values = values_of(&cells::material_cells(&parts), 1.0);
        assert_agree(&mass::mass_properties(&mesh), &physics::mass_properties(&cell_values, 1.0), size_of(&mesh), "random union");
        prop_assert!((mesh.area() - exact.area).abs() <= 1e-9 * exact.area, "area {} vs {}", mesh.area(), exact.area);
    }

    /// Prisms the closed forms describe (positives disjoint, each void inside its own parent,
    /// voids disjoint): the mesh's mass properties are the closed forms', to 1e-9.
    #[test]
    fn random_designs_match_the_closed_forms(
        candidates in prop::collection::vec(any_box(), 1..8),
        cuts in prop::collection::vec((0usize..8, prop::array::uniform3(0.05f64..0.45), prop::array::uniform3(0.05f64..0.45)), 0..5),
    ) {
        let mut positive: Vec<Aabb> = Vec::new();
        for b in candidates {
            if !positive.iter().any(|p| overlaps(p, &b)) {
                positive.push(b);
            }
        }
        // A void inset from its parent by fractions of its size on each side (flush cuts come
        // from the grid boxes above touching each other).
        let mut voids: Vec<Aabb> = Vec::new();
        for (i, lo_f, hi_f) in cuts {
            let p = positive[i % positive.len()];
            let d = [0, 1, 2].map(|k| p.hi[k] - p.lo[k]);
            let v = Aabb { lo: [0, 1, 2].map(|k| p.lo[k] + lo_f[k] * d[k]), hi: [0, 1, 2].map(|k| p.hi[k] - hi_f[k] * d[k]) };
            if !voids.iter().any(|w| overlaps(w, &v)) {
                voids.push(v);
            }
        }
        let mut boxes: Vec<Aabb> = positive.iter().chain(&voids).copied().collect();
        boolean::snap(&mut boxes);
        let parts = [Part { positive: boxes[..positive.len()].to_vec(), voids: boxes[positive.len()..].to_vec() }];
        let mesh = boolean::solid(&parts);
        if pinched(&parts) {
            return Ok(());
        }
        check::check(&mesh).map_err(|d| TestCaseError::fail(d.to_string()))?;
        // The closed forms of the snapped boxes (snapping moves a face by at most 2^-20 of the
        // largest coordinate; the specs' test above holds the mesh to the unsnapped design).
        let mut values = values_of(&boxes[..positive.len()], 1.0);
        values.extend(values_of(&boxes[positive.len()..], -1.0));
        assert_agree(&mass::mass_properties(&mesh), &physics::mass_properties(&values, 1.0), size_of(&mesh), "random design");
    }
}

/// The mesh's connected pieces of material, counted from the triangles alone: components of
/// triangles sharing a vertex, each an outer shell (positive enclosed volume) or the surface of
/// a cavity inside one (negative); the pieces are the outer shells.
fn outer_shells(mesh: &geometry::Mesh) -> usize {
    let mut root: Vec<usize> = (0..mesh.vertices.len()).collect();
    fn find(r: &mut [usize], mut i: usize) -> usize {
        while r[i] != i {
            r[i] = r[r[i]];
            i = r[i];
        }
        i
    }
    for t in &mesh.triangles {
        for e in [(t[0], t[1]), (t[1], t[2])] {
            let (a, b) = (find(&mut root, e.0 as usize), find(&mut root, e.1 as usize));
            root[a.max(b)] = a.min(b);
        }
    }
    let mut volume = std::collections::BTreeMap::<usize, f64>::new();
    for t in &mesh.triangles {
        let [a, b, c] = t.map(|v| mesh.vertices[v as usize]);
        let cross = [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
        let six_v = cross[0] * c[0] + cross[1] * c[1] + cross[2] * c[2];
        *volume.entry(find(&mut root, t[0] as usize)).or_default() += six_v;
    }
    volume.values().filter(|&&v| v > 0.0).count()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, failure_persistence: Some(Box::new(FileFailurePersistence::Direct("tests/geometry.proptest-regressions"))), ..ProptestConfig::default() })]

    /// Random designs, some in pieces, some with feet: the connectivity check's pieces are the
    /// mesh's outer shells, counted independently from its triangles; and a design whose
    /// material outside the feet is in pieces is reported as a broken load path.
    #[test]
    fn connectivity_agrees_with_the_mesh_shells(
        positive in prop::collection::vec((any_box(), prop::bool::weighted(0.25)), 1..6),
        voids in prop::collection::vec(any_box(), 0..3),
    ) {
        let mut values: Vec<PrismValues<f64>> = positive
            .iter()
            .map(|(b, foot)| PrismValues { foot: *foot, ..values_of(&[*b], 1.0)[0] })
            .collect();
        values.extend(values_of(&voids, -1.0));
        let pieces = geometry::connect::pieces(&values, values.len(), |_| true);
        let (snapped, parts) = geometry::snapped(&values, &[0.0]);
        let mesh = boolean::solid(&parts);
        if mesh.is_empty() || pinched(&parts) {
            return Ok(());
        }
        check::check(&mesh).map_err(|d| TestCaseError::fail(d.to_string()))?;
        prop_assert_eq!(pieces.len(), outer_shells(&mesh));
        let volume: f64 = pieces.iter().map(|p| p.volume).sum();
        prop_assert!((volume - cells::measures(&parts).volume).abs() <= 1e-12 * volume);
        let names: Vec<String> = (0..values.len()).map(|i| format!("p{i}")).collect();
        let spans = vec![softbot::diagnostic::Span::default(); values.len()];
        let subject = geometry::connect::Subject { what: "segment `s`", span: Default::default(), names: &names, spans: &spans, when: "" };
        let carrying = geometry::connect::pieces(&values, values.len(), |p| !p.foot).len();
        match geometry::connect::check(&subject, &snapped, values.len()) {
            None => prop_assert!(pieces.len() == 1 && carrying <= 1),
            Some(e) if pieces.len() > 1 => prop_assert!(e.message.contains(&format!("in {} pieces", pieces.len())), "{}", e.message),
            Some(e) => prop_assert!(carrying > 1 && e.message.contains("load path"), "{}", e.message),
        }
    }
}

/// The coplanar unions that made manifold-rust 0.19.6 fail (docs/geometry.md): the mesher
/// gets each exactly.
#[test]
fn the_unions_manifold_rust_got_wrong_mesh_exactly() {
    let mm = |lo: [f64; 3], hi: [f64; 3]| Aabb { lo: lo.map(|c| c * 1e-3), hi: hi.map(|c| c * 1e-3) };
    let cases = [
        // Two zero-area triangles and a split vertex.
        vec![mm([3., 3., 2.], [4., 5., 4.]), mm([3., 2., 3.], [4., 6., 4.])],
        // A degenerate triangle from the robust engine.
        vec![mm([0., 4., 2.], [2., 7., 5.]), mm([0., 5., 3.], [4., 9., 4.]), mm([2., 3., 2.], [3., 6., 5.])],
    ];
    for positive in cases {
        let parts = [Part { positive, voids: vec![] }];
        let mesh = boolean::solid(&parts);
        assert_eq!(check::check(&mesh).unwrap().shells, 1);
        let exact = cells::measures(&parts);
        assert!((mesh.area() - exact.area).abs() <= 1e-12 * exact.area);
        let cell_values = values_of(&cells::material_cells(&parts), 1.0);
        assert_agree(
            &mass::mass_properties(&mesh),
            &physics::mass_properties(&cell_values, 1.0),
            size_of(&mesh),
            "case",
        );
    }
    // manifold-rust: 86.333 mm^2 of surface in two shells. The solid is 29 mm^3 with 84 mm^2
    // of surface, and it pinches along the edge x = 4, z = 3 mm for y = 6 .. 7 mm, which the
    // check reports.
    let parts = [Part {
        positive: vec![mm([1., 3., 3.], [5., 6., 4.]), mm([0., 5., 3.], [4., 8., 4.]), mm([4., 3., 0.], [5., 7., 3.])],
        voids: vec![mm([4., 3., 0.], [5., 7., 1.])],
    }];
    let mesh = boolean::solid(&parts);
    assert!((mesh.area() - 84e-6).abs() < 1e-15 && (mass::mass_properties(&mesh).mass - 29e-9).abs() < 1e-18);
    let Err(check::Defect::NonManifoldEdge { from, to }) = check::check(&mesh) else { panic!("no pinch reported") };
    for v in [from, to] {
        let p = mesh.vertices[v as usize].map(|c| c * 1e3);
        assert!(
            (p[0] - 4.0).abs() < 1e-9 && (p[2] - 3.0).abs() < 1e-9 && (6.0 - 1e-9..=7.0 + 1e-9).contains(&p[1]),
            "{p:?}"
        );
    }
    assert!(pinched(&parts));
}
