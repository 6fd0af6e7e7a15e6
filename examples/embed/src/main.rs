//! Runs a scenario file through the three models and prints one line per model, as a
//! program of one's own would, depending on the `pbi` facade crate alone:
//!
//! ```sh
//! cargo run --release --manifest-path examples/embed/Cargo.toml -- docs/examples/two-span/scenario.toml
//! ```

use pbi::study::{MODELS, RunSummary, load_scenario};
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .ok_or("give a scenario file, e.g. docs/examples/two-span/scenario.toml")?;
    let scenario = load_scenario(Some(&path))?;
    let walkers = scenario.run_walkers()?;
    println!("{}: {} walker(s)", scenario.name, walkers.len());
    for model in MODELS {
        let s = RunSummary::of(model, &scenario.simulate(model, &walkers)?, scenario.signal)?;
        println!(
            "{model}: peak {:.4} m/s² at {:.2} s, max 1 s RMS {:.4} m/s², {}",
            s.peak_accel_m_s2,
            s.t_peak_s,
            s.max_rms_1s_m_s2,
            s.comfort_class.label()
        );
    }
    Ok(())
}
