//! `pbi merge`: the shards of a sweep joined into the files of one run.

use anyhow::Result;
use std::path::{Path, PathBuf};

/// Join the outputs of `pbi sweep --shard K/N` (one directory per shard) into exactly the
/// files one unsharded run writes.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shards' output directories, any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Where to write `sweep.csv`, `sweep.json`, `summary.csv`, `summary.json`.
    #[arg(long)]
    out: PathBuf,
}

pub fn run(args: Args) -> Result<()> {
    let dirs: Vec<&Path> = args.shards.iter().map(|p| p.as_path()).collect();
    let rows = pbi_study::sweep::merge(&dirs)?;
    pbi_study::sweep::write_sweep(&args.out, &rows)?;
    eprintln!(
        "merged {} shards, {} rows, into `{}`",
        args.shards.len(),
        rows.len(),
        args.out.display()
    );
    Ok(())
}
