//! Writes the worked example of docs/external-bridges.md to `docs/examples/two-span/` (or the
//! folder given): a two-span continuous deck as another program would export it, modes at
//! stations with their modal masses, including a torsional pair seen on an eccentric walking
//! line. `cargo run --release -p pbi-benches --example two_span_deck [DIR]`.
//!
//! * Vertical modes: fe-beam's two-span continuous beam, 2 × 22 m, 1200 kg/m, EI tuned to
//!   f₁ = 2.0 Hz, every 0.5 m; shapes scaled to a unit largest ordinate, with their modal mass.
//! * Torsional pair: St Venant torsion of the deck with fork supports at 0, 22 and 44 m,
//!   θ(x) = sin(πx/22) in each span, in phase (2.40 Hz) or in opposition (2.25 Hz; warping and
//!   the continuity over the middle support split the pair), seen on a walking line 1.2 m off
//!   the axis as a vertical displacement 1.2 θ(x) [m per rad]; polar mass 900 kg·m²/m, so the
//!   modal mass is ∫ I_p θ² dx = 19 800 kg·m².

use fe_beam::external::export_modal;
use fe_beam::{BeamSpec, BridgeSpec, Damping, Mesh, Support, Tuning};
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const SPAN_M: f64 = 22.0;
const ECCENTRICITY_M: f64 = 1.2;
const POLAR_MASS_KG_M2_PER_M: f64 = 900.0;

/// A mode column: frequency [Hz], label, modal mass [kg or kg·m²], ordinate at each station.
type Column = (f64, String, f64, Vec<f64>);

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir: PathBuf = std::env::args()
        .nth(1)
        .map_or_else(|| PathBuf::from("docs/examples/two-span"), PathBuf::from);
    std::fs::create_dir_all(&dir)?;
    let spec = BridgeSpec {
        name: "two-span deck 2 × 22 m".into(),
        beam: BeamSpec {
            spans_m: vec![SPAN_M, SPAN_M],
            supports: vec![Support::Pin {}, Support::Roller {}, Support::Roller {}],
            ..BeamSpec::simply_supported(SPAN_M, 1e9, 1200.0, Mesh::NodeSpacingM(0.5))
        },
        damping: Damping::Modal {
            ratios: vec![0.005],
        },
        tuning: Tuning {
            first_frequency_hz: Some(2.0),
        },
        measured: Default::default(),
        lateral: None,
    };
    let beam = spec.build()?;
    let vertical = 6;
    let (_, csv) = export_modal(&beam, vertical, Path::new("shapes.csv"))?;
    let freqs = beam.modes.frequencies_hz();
    // Rows: position, then the mass-normalised vertical ordinates.
    let rows: Vec<Vec<f64>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let mut columns: Vec<Column> = Vec::new();
    for j in 0..vertical {
        let phi: Vec<f64> = rows.iter().map(|r| r[j + 1]).collect();
        let peak = phi.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let scaled = phi.iter().map(|v| v / peak).collect();
        // A mass-normalised shape has modal mass 1 kg; scaled by 1/peak, 1/peak².
        columns.push((
            freqs[j],
            format!("vertical_{}", j + 1),
            1.0 / (peak * peak),
            scaled,
        ));
    }
    let modal_mass = POLAR_MASS_KG_M2_PER_M * 2.0 * SPAN_M / 2.0;
    for (f, label, sign) in [
        (2.25, "torsion_antisymmetric", -1.0),
        (2.40, "torsion_symmetric", 1.0),
    ] {
        let ordinates = rows
            .iter()
            .map(|r| {
                let x = r[0];
                let theta = (PI * x / SPAN_M).sin();
                ECCENTRICITY_M * if x <= SPAN_M { theta } else { sign * theta }
            })
            .collect();
        columns.push((f, label.to_string(), modal_mass, ordinates));
    }
    columns.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut out = String::from(
        "# Two-span deck 2 x 22 m: vertical modes and a torsional pair on a walking line 1.2 m off\n\
         # the axis; ordinates: vertical displacement of the walking line, largest 1 (vertical)\n\
         # or 1.2 m per rad (torsion). Written by benches/examples/two_span_deck.rs.\n",
    );
    out.push_str("position_m");
    for c in &columns {
        out.push_str(&format!(",{}", c.1));
    }
    out.push('\n');
    for (s, r) in rows.iter().enumerate() {
        out.push_str(&format!("{}", r[0]));
        for c in &columns {
            out.push_str(&format!(",{:.8}", c.3[s]));
        }
        out.push('\n');
    }
    std::fs::write(dir.join("shapes.csv"), out)?;
    let list = |f: &dyn Fn(&Column) -> String| columns.iter().map(f).collect::<Vec<_>>().join(", ");
    let vertical_columns: Vec<String> = columns
        .iter()
        .enumerate()
        .filter(|(_, c)| c.1.starts_with("vertical"))
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    for (file, name, extra) in [
        (
            "deck.toml",
            "two-span deck, torsional pair kept",
            String::new(),
        ),
        (
            "deck-vertical.toml",
            "two-span deck, torsional pair ignored",
            format!(
                "# The vertical modes only: the torsional pair left out.\ncolumns = [{}]\n",
                vertical_columns.join(", ")
            ),
        ),
    ] {
        let text = format!(
            "# Written by benches/examples/two_span_deck.rs (docs/external-bridges.md).\n\
             name = \"{name}\"\n\n[modal]\nshapes = \"shapes.csv\"\nfrequencies_hz = [{}]\n\
             damping_ratios = [0.005]\nmodal_masses_kg = [{}]\n{extra}response_position_m = 11.0\n",
            list(&|c| format!("{:.6}", c.0)),
            list(&|c| format!("{:.3}", c.2)),
        );
        std::fs::write(dir.join(file), text)?;
    }
    for (file, bridge) in [
        ("scenario.toml", "deck.toml"),
        ("scenario-vertical.toml", "deck-vertical.toml"),
    ] {
        let text = format!(
            "#:schema ../../reference/scenario.schema.json\n\
             # Subject SA at 2.25 Hz, 0.75 m steps, on the walking line (docs/external-bridges.md).\n\
             name = \"SA at 2.25 Hz on the two-span deck ({bridge})\"\n\n[bridge]\nfile = \"{bridge}\"\n\n\
             [pedestrian]\npreset = \"SA\"\n\n[walk]\npace_frequency_hz = 2.25\nstep_length_m = 0.75\n\
             placement = \"step_length\"\n\n[output]\nfree_vibration_s = 5\nresponse_position_m = 11.0\n\n\
             # MF with every mode (its default is the first mode only, as in the paper).\n[mf]\nall_modes = true\n"
        );
        std::fs::write(dir.join(file), text)?;
    }
    println!("wrote the two-span example to `{}`", dir.display());
    Ok(())
}
