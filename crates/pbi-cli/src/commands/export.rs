//! `pbi export`: a bridge in the forms other programs exchange.

use anyhow::{Result, bail};
use std::path::{Path, PathBuf};

/// Write a bridge in the forms other programs exchange: `DIR/modal.toml` with
/// `DIR/shapes.csv` (any bridge), and for an fe-beam bridge also `DIR/matrices.toml` with
/// the full model's `M.mtx`, `K.mtx` and `line.csv` (docs/external-bridges.md).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bridge file (TOML); the paper's beam when omitted.
    bridge: Option<PathBuf>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
    /// Number of modes in the modal form (default: all).
    #[arg(long)]
    modes: Option<usize>,
}

pub fn run(args: Args) -> Result<()> {
    let Args {
        bridge: path,
        out,
        modes,
    } = args;
    let out = out.as_path();
    let bridge = super::bridge_or_paper_beam(path.as_deref())?;
    if modes == Some(0) {
        bail!("`--modes` = 0: export at least one mode");
    }
    if let Some(k) = modes
        && k > bridge.modes.len()
    {
        bail!(
            "`--modes` = {k}: the bridge has {} modes",
            bridge.modes.len()
        );
    }
    super::folder_flag(out, "--out")?;
    let k = modes.unwrap_or(bridge.modes.len());
    let (modal, shapes) = fe_beam::external::export_modal(&bridge, k, Path::new("shapes.csv"))?;
    let mut files = vec![
        ("modal.toml", toml::to_string(&modal)?),
        ("shapes.csv", shapes),
    ];
    if let Some(spec) = bridge.beam_spec() {
        let (m, k, line) = fe_beam::external::export_full_matrices(spec)?;
        let matrices = fe_beam::MatrixBridgeSpec {
            name: format!("{} (full model)", bridge.name),
            matrices: fe_beam::external::MatrixSection {
                mass: "M.mtx".into(),
                stiffness: "K.mtx".into(),
                damping: None,
                walking_line: "line.csv".into(),
                max_frequency_hz: None,
                interpolation: fe_beam::Interpolation::Cubic,
                response_position_m: Some(bridge.response_position_m),
            },
            damping: Some(spec.damping.clone()),
        };
        files.extend([
            ("matrices.toml", toml::to_string(&matrices)?),
            ("M.mtx", m),
            ("K.mtx", k),
            ("line.csv", line),
        ]);
    }
    // Into the folder only once every file is made; the manifest completes it.
    pbi_study::output::write_folder(out, &files)?;
    let names: Vec<&str> = files.iter().map(|(n, _)| *n).collect();
    println!("wrote {} in `{}`", names.join(", "), out.display());
    Ok(())
}
