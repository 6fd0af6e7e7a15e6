//! `pbi export`: a bridge in the forms other programs exchange.

use anyhow::Result;
use std::path::PathBuf;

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
    let bridge = super::bridge_or_paper_beam(args.bridge.as_deref())?;
    let request = pbi_study::export::Request {
        modes: args.modes,
        out: args.out,
    };
    let report = pbi_study::export::run(&bridge, &request)
        .map_err(|e| super::flagged(e, &[("modes", "--modes"), ("out", "--out")]))?;
    println!(
        "wrote {} in `{}`",
        report.files.join(", "),
        report.out.display()
    );
    Ok(())
}
