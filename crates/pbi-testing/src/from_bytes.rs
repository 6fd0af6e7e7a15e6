//! Every reader of pbi driven from raw bytes, as the fuzz targets drive them (`fuzz/`, `cargo
//! fuzz run NAME`) and as the regression test replays what they found
//! (`fuzz/regressions/NAME/*`, on stable): each writes the bytes to a file in a private
//! temporary folder beside valid companion files, and calls the reader the command calls, so
//! that the path a user's file takes is the path fuzzed. A reader may refuse the bytes (that is
//! the point); it must not panic, abort or hang.
//!
//! The names are the fuzz targets': [`TARGETS`].

use pbi_study::Model;
use std::path::{Path, PathBuf};

/// A reader driven from bytes.
pub type Target = fn(&[u8]);

/// The fuzz targets, by name, with the function each runs.
pub const TARGETS: &[(&str, Target)] = &[
    ("scenario", scenario),
    ("bridge", bridge),
    ("sweep_file", sweep_file),
    ("measured_csv", measured_csv),
    ("heel_strikes", heel_strikes),
    ("imu_trial", imu_trial),
    ("matrix_market", matrix_market),
    ("modal_csv", modal_csv),
];

/// A folder of this process and thread, with the companion files every target may name.
fn folder() -> PathBuf {
    thread_local! {
        static DIR: PathBuf = {
            let dir = std::env::temp_dir().join(format!(
                "pbi-from-bytes-{}-{:?}",
                std::process::id(),
                std::thread::current().id()
            ))
            .to_string_lossy()
            .replace(['(', ')'], "");
            let dir = PathBuf::from(dir);
            std::fs::create_dir_all(&dir).expect("a temporary folder");
            let write = |name: &str, text: &str| {
                std::fs::write(dir.join(name), text).expect("a companion file")
            };
            write("shapes.csv", "position_m,mode_1\n0,0\n5,1\n10,0\n");
            write(
                "M.mtx",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 2\n1 1 1000\n2 2 1000\n",
            );
            write(
                "K.mtx",
                "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 2e6\n2 1 -1e6\n2 2 2e6\n",
            );
            write("line.csv", "dof,position_m\n0,0\n1,3\n2,6\n0,9\n");
            write("modal.toml", "[modal]\nshapes = \"fuzzed.csv\"\nfrequencies_hz = [2.0]\ndamping_ratios = [0.01]\n");
            write(
                "matrices.toml",
                "[matrices]\nmass = \"fuzzed.mtx\"\nstiffness = \"fuzzed.mtx\"\nwalking_line = \"line.csv\"\n",
            );
            write("record.csv", "time_s,accel_m_s2\n0,0\n0.01,1\n0.02,0\n");
            dir
        };
    }
    DIR.with(Clone::clone)
}

fn file(name: &str, bytes: &[u8]) -> PathBuf {
    let path = folder().join(name);
    std::fs::write(&path, bytes).expect("the fuzzed file");
    path
}

/// A scenario file, read, checked and built into its walkers and every model.
pub fn scenario(bytes: &[u8]) {
    let path = file("fuzzed.toml", bytes);
    let Ok(s) = pbi_study::load_scenario(Some(&path)) else {
        return;
    };
    if s.run_walkers().is_ok() {
        for model in [Model::Pbi, Model::Mf, Model::Mo] {
            let _ = s.model(model);
        }
    }
}

/// A bridge file of any kind (its companions: `shapes.csv`, `M.mtx`, `K.mtx`, `line.csv`).
pub fn bridge(bytes: &[u8]) {
    let _ = pbi_study::load_bridge(&file("fuzzed.toml", bytes));
}

/// A sweep file, read and its grid parsed.
pub fn sweep_file(bytes: &[u8]) {
    if let Ok(f) = pbi_study::sweep::SweepFile::load(&file("fuzzed.toml", bytes))
        && let Some(ratios) = &f.ratios
    {
        let _ = pbi_study::sweep::parse_grid(ratios, "ratios");
    }
}

/// A measured record (`time_s,accel_m_s2`), with and without a given rate.
pub fn measured_csv(bytes: &[u8]) {
    let path = file("fuzzed.csv", bytes);
    let _ = pbi_study::measured::read_record(&path, "accel_m_s2", 2);
    let _ = pbi_study::measured::read_record_at(&path, "accel_m_s2", 2, Some(100.0));
}

/// A heel-strike file (`time_s`).
pub fn heel_strikes(bytes: &[u8]) {
    let _ = pbi_study::measured::read_heel_strikes(&file("fuzzed.csv", bytes));
}

/// An IMU trial: the bytes up to the first NUL are `N-M.json`, the rest `N-M_lb.txt`.
pub fn imu_trial(bytes: &[u8]) {
    let cut = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    let json = file("1-1.json", &bytes[..cut]);
    file("1-1_lb.txt", bytes.get(cut + 1..).unwrap_or(&[]));
    if let Ok(trial) = pbi_study::imu::read_trial(&json) {
        let fs = trial.sample_rate_hz;
        if fs.is_finite() && fs > 0.0 {
            let _ = pbi_study::imu::detect_heel_strikes(&trial.vertical_m_s2, fs, 0.3);
        }
    }
}

/// A Matrix Market file, alone and as both matrices of a matrix bridge.
pub fn matrix_market(bytes: &[u8]) {
    let path = file("fuzzed.mtx", bytes);
    let _ = fe_beam::external::read_matrix_market(&path);
    let _ = pbi_study::load_bridge(&folder().join("matrices.toml"));
}

/// A modal bridge's shapes file (`modal.toml` names it).
pub fn modal_csv(bytes: &[u8]) {
    file("fuzzed.csv", bytes);
    let _ = pbi_study::load_bridge(&folder().join("modal.toml"));
}

/// The files in `dir` (a regression folder), sorted; none when it does not exist.
pub fn inputs(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| d.filter_map(|e| e.ok().map(|e| e.path())).collect())
        .unwrap_or_default();
    out.retain(|p| p.is_file());
    out.sort();
    out
}
