//! Smooth bodies (issue 12, docs/smoothing.md).

use softbot::compile::{self, CompileOptions};
use softbot::frontend;
use softbot::geometry::smooth::{self, Piece};
use softbot::geometry::{check, mass};
use softbot::model::Model;

fn model(name: &str) -> Model {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("specs").join(name);
    let checked = frontend::check(&p.display().to_string(), &std::fs::read_to_string(&p).unwrap(), &[]);
    checked.model.clone().unwrap_or_else(|| panic!("{}", checked.render(false)))
}

fn solved_pieces(name: &str) -> Vec<Piece> {
    let m = model(name);
    let c = compile::compile(&m, name, &CompileOptions::default(), &mut |_, _, _| {});
    let seg = &m.segments[0];
    let x: Vec<f64> = c.report.segments[0].variables.iter().map(|v| v.value).collect();
    smooth::pieces_of(seg, &seg.prism_values(&x), 0.0, 0)
}

#[test]
fn measure() {
    let pieces = solved_pieces("caterpillar.softbot");
    for h in [None, Some(0.1e-3)] {
        let t = std::time::Instant::now();
        let s = smooth::smooth(&pieces, 1.5e-3, h);
        let dt = t.elapsed().as_secs_f64();
        let topo = check::check(&s.mesh);
        let m = mass::mass_properties(&s.mesh);
        println!(
            "h {:?} spacing {} tris {} {:.3}s topo {:?} vol {} maxangle {} radii {:?} rim {}",
            h,
            s.spacing,
            s.mesh.triangles.len(),
            dt,
            topo.is_ok(),
            m.mass * 1e9,
            smooth::max_facet_angle(&s.mesh),
            s.radii,
            s.rim
        );
    }
}
