//! The fuzz targets' findings and seeds replayed on stable: every file of
//! `fuzz/regressions/TARGET/` and `fuzz/seeds/TARGET/` through the target's function
//! (`pbi_testing::from_bytes`), which must not panic. A crash that fuzzing finds is fixed and its
//! input kept here.

use pbi_testing::from_bytes::{TARGETS, inputs};
use std::path::Path;

#[test]
fn every_fuzz_finding_and_seed_is_read_or_refused_without_a_panic() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let mut replayed = 0;
    for (name, target) in TARGETS {
        for kind in ["regressions", "seeds"] {
            for path in inputs(&root.join(kind).join(name)) {
                let bytes = std::fs::read(&path).unwrap();
                let outcome = std::panic::catch_unwind(|| target(&bytes));
                assert!(outcome.is_ok(), "{name}: {} panicked", path.display());
                replayed += 1;
            }
        }
    }
    assert!(replayed >= TARGETS.len(), "only {replayed} inputs");
}

/// The targets are the ones `fuzz/Cargo.toml` builds, each with a seed.
#[test]
fn every_fuzz_target_has_a_binary_and_a_seed() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz");
    let manifest = std::fs::read_to_string(root.join("Cargo.toml")).unwrap();
    for (name, _) in TARGETS {
        assert!(manifest.contains(&format!("name = \"{name}\"")), "{name}");
        let source = std::fs::read_to_string(root.join(format!("fuzz_targets/{name}.rs"))).unwrap();
        assert!(source.contains(&format!("from_bytes::{name}(")), "{name}");
        assert!(
            !inputs(&root.join("seeds").join(name)).is_empty(),
            "{name} has no seed"
        );
    }
}
