//! `pbi merge`: the shards of a sweep, or of a Monte Carlo, joined into the files of one run.

use anyhow::Result;
use std::path::{Path, PathBuf};

/// Join the outputs of `pbi sweep --shard K/N` or `pbi run --shard K/N` (one directory per
/// shard) into exactly the files one unsharded run writes.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The shards' output directories, any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Where to write `sweep.csv`, `sweep.json`, `summary.csv`, `summary.json` (a sweep) or
    /// `monte-carlo.csv`, `monte-carlo.json` (a Monte Carlo).
    #[arg(long)]
    out: PathBuf,
    /// Also draw the merged study's figures into DIR (those `pbi sweep --plot` or `pbi run
    /// --plot` draw for a whole run).
    #[arg(long, value_name = "DIR")]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    let dirs: Vec<&Path> = args.shards.iter().map(|p| p.as_path()).collect();
    super::folder_flag(&args.out, "--out")?;
    for dir in &dirs {
        if !dir.is_dir() {
            anyhow::bail!(
                "`{}`: not a folder (give the shards' `--out` folders)",
                dir.display()
            );
        }
        let same = |a: &Path, b: &Path| {
            a.canonicalize()
                .ok()
                .is_some_and(|a| b.canonicalize().ok() == Some(a))
        };
        if same(dir, &args.out) || args.plot.as_deref().is_some_and(|p| same(dir, p)) {
            anyhow::bail!(
                "`--out` (or `--plot`) = `{}` is one of the shards: write the merge elsewhere",
                dir.display()
            );
        }
    }
    if dirs[0].join("realisations.json").exists() {
        let report = pbi_study::monte_carlo::merge(&dirs)?;
        pbi_study::monte_carlo::write_report(&args.out, &report)?;
        if let Some(dir) = &args.plot {
            super::run::plot_monte_carlo(
                dir,
                &report.scenario,
                report.realisations,
                &report.models,
            )?;
        }
        eprintln!(
            "merged {} shards, {} realisations of {} model(s), into `{}`",
            args.shards.len(),
            report.realisations,
            report.models.len(),
            args.out.display()
        );
        return Ok(());
    }
    let rows = pbi_study::sweep::merge(&dirs)?;
    pbi_study::sweep::write_sweep(&args.out, &rows)?;
    if let Some(dir) = &args.plot {
        super::sweep::plot_sweep(dir, &rows)?;
    }
    eprintln!(
        "merged {} shards, {} rows, into `{}`",
        args.shards.len(),
        rows.len(),
        args.out.display()
    );
    Ok(())
}
