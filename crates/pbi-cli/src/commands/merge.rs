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
    use pbi_study::shard::{Merged, Request, refuse_shard_as_output};
    if let Some(plot) = &args.plot {
        let dirs: Vec<&Path> = args.shards.iter().map(|p| p.as_path()).collect();
        refuse_shard_as_output(&dirs, plot, "--plot")?;
    }
    let request = Request {
        shards: args.shards.clone(),
        out: args.out.clone(),
    };
    let merged = pbi_study::shard::run(&request)
        .map_err(|e| super::flagged(e, &[("out", "--out"), ("shards", "SHARDS")]))?;
    match &merged {
        Merged::MonteCarlo(report) => {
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
        }
        Merged::Sweep(rows) => {
            if let Some(dir) = &args.plot {
                super::sweep::plot_sweep(dir, rows)?;
            }
            eprintln!(
                "merged {} shards, {} rows, into `{}`",
                args.shards.len(),
                rows.len(),
                args.out.display()
            );
        }
    }
    Ok(())
}
