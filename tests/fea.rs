//! FEA validation with the real tools: gmsh and CalculiX (`ccx`) as subprocesses.
//!
//! These tests need gmsh and ccx, so they run only when `SOFTBOT_FEA_TESTS=1` is set
//! (`.ci/run` installs both tools and sets it): plain `cargo test` on a machine with only Rust
//! skips them. With the variable set, a missing tool FAILS the test — it never skips silently.
//! Meshes are coarse (levels 1–2) so the whole file runs in well under five minutes on two
//! cores; the fine-mesh figures are in docs/physics.md.
//!
//! ```sh
//! SOFTBOT_FEA_TESTS=1 cargo test --release --test fea
//! ```

use softbot::fea::{self, Job, Options, Tools};

/// The tools, or `None` when the FEA tests are not asked for; a panic when they are asked for
/// and a tool is missing.
fn tools() -> Option<Tools> {
    if std::env::var("SOFTBOT_FEA_TESTS").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("SOFTBOT_FEA_TESTS is not set: skipping the FEA test (gmsh and ccx not required)");
        return None;
    }
    match Tools::find() {
        Ok(t) => Some(t),
        Err(errors) => {
            let msgs: Vec<String> = errors.iter().map(|e| format!("{} ({})", e.message, e.hints.join("; "))).collect();
            panic!("SOFTBOT_FEA_TESTS is set but the FEA tools are missing: {}", msgs.join("; "));
        }
    }
}

fn options(min: u32, max: u32) -> Options {
    Options { min_level: min, max_level: max, cores: 2, ..Options::default() }
}

fn scratch(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("softbot-fea-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn patch_test_a_box_with_sliding_ends_gives_ea_over_l() {
    let Some(tools) = tools() else { return };
    // 10 × 10 × 40 mm, E = 0.15 MPa: EA/L = 375 N/m; bending EI/L = E h⁴/12 / L.
    let (e, l, a) = (0.15e6, 40e-3, 10e-3);
    for nu in [0.49, 0.3] {
        let job = Job::solid_box("box", l, a, a, e, nu);
        let mut o = options(1, 1);
        o.bending = true;
        let dir = scratch(&format!("box{nu}"));
        let r = fea::analyse(&job, &tools, &o, 2, &dir, &|_| {}).unwrap();
        let k = r.k_axial();
        let ea_l = e * a * a / l;
        eprintln!("nu {nu}: k_FEA {k} N/m, EA/L {ea_l}, ratio {}", k / ea_l);
        assert!((k / ea_l - 1.0).abs() < 1e-4, "k_FEA / (EA/L) = {}", k / ea_l);
        let ei_l = e * a.powi(4) / 12.0 / l;
        let last = r.last();
        for kb in [last.k_bend_y.unwrap(), last.k_bend_z.unwrap()] {
            eprintln!("  bending {kb} N m, EI/L {ei_l}, ratio {}", kb / ei_l);
            assert!((kb / ei_l - 1.0).abs() < 1e-4, "k_bend / (EI/L) = {}", kb / ei_l);
        }
        assert!(r.files.iter().any(|f| f == "box.geo") && r.files.iter().any(|f| f == "box.frd"), "{:?}", r.files);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
