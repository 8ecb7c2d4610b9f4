//! Every integration test of `cargo test` in one binary (issue 11): each `tests/NAME.rs` is a
//! module here, so the suite links once instead of once per file. `tests/fea.rs` (gmsh and
//! CalculiX, `--features fea-tests`) is its own binary. A new test file must be added below
//! (Cargo.toml has `autotests = false`); `every_test_file_is_a_module` fails otherwise.

mod advice;
mod anchors;
mod architecture;
mod batch;
mod bodies;
mod cases;
mod cli;
mod frontend;
mod geometry;
mod html;
mod mold_properties;
mod molds;
mod outputs;
mod properties;
mod robust;
mod smooth;
mod smooth_body;
mod smooth_molds;
mod solve;
mod specs;
mod stiffness_model;

/// No test file is left out of the build: every `tests/*.rs` but this one and `fea.rs` is a
/// module above.
#[test]
fn every_test_file_is_a_module() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests");
    let this = std::fs::read_to_string(dir.join("it.rs")).unwrap();
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.extension().is_some_and(|e| e == "rs") && !["it", "fea"].contains(&stem.as_str()) {
            assert!(
                this.contains(&format!("\nmod {stem};\n")),
                "tests/{stem}.rs is not a module of tests/it.rs: add `mod {stem};`"
            );
        }
    }
}
