//! Shards: the walks of a sweep, or the realisations of a Monte Carlo, split into N contiguous
//! parts that run apart (a Slurm job array, docs/sweeps.md) and merge into exactly the files of
//! one run. Each shard writes a [`ShardInfo`] beside its results; a merge checks that it holds
//! the N shards of one plan, each once.

use crate::{FileError, StudyError};
use pbi_param::{KeyPath, ParameterError};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Part K (1-based) of N of a study's jobs (walks or realisations).
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shard {
    /// K, from 1.
    #[schemars(range(min = 1))]
    pub index: usize,
    /// N.
    #[schemars(range(min = 1))]
    pub count: usize,
}

impl Shard {
    /// Parses `K/N` with 1 ≤ K ≤ N; an error names `key`.
    pub fn parse(text: &str, key: impl Into<KeyPath>) -> Result<Shard, ParameterError> {
        let key = key.into();
        let bad = || {
            ParameterError::new(
                key.clone(),
                format!("\"{text}\""),
                "give K/N with 1 ≤ K ≤ N, e.g. 3/8",
            )
        };
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        let shard = Shard { index, count };
        shard.check(key.clone()).map_err(|_| bad())?;
        Ok(shard)
    }

    /// Checks 1 ≤ K ≤ N (a shard built in code or read from JSON); an error names `key`.
    pub fn check(&self, key: impl Into<KeyPath>) -> Result<(), ParameterError> {
        if self.index == 0 || self.index > self.count {
            return Err(ParameterError::new(
                key,
                format!("{}/{}", self.index, self.count),
                "give K/N with 1 ≤ K ≤ N, e.g. 3/8",
            ));
        }
        Ok(())
    }

    /// The contiguous block of `total` jobs this shard runs: shards in order concatenate to
    /// all jobs in order.
    pub fn range(&self, total: usize) -> std::ops::Range<usize> {
        let part = |k: usize| k * total / self.count;
        part(self.index - 1)..part(self.index)
    }
}

/// What a shard writes beside its results (`shard.json`), for a merge.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct ShardInfo {
    /// This shard.
    pub shard: Shard,
    /// Fingerprint of the plan (all shards of one study share it).
    pub plan: String,
    /// Jobs of the whole study (walks, or realisations).
    pub jobs: usize,
    /// Rows (results) this shard holds: a merge checks them.
    pub rows: usize,
}

/// FNV-1a of a plan's canonical description and the pbi version (a shard of another version
/// may compute other rows), as 16 hex digits.
pub(crate) fn fingerprint(description: &str) -> String {
    fingerprint_bytes(format!("pbi {}|{description}", env!("CARGO_PKG_VERSION")).as_bytes())
}

/// FNV-1a of `bytes`, as 16 hex digits.
pub(crate) fn fingerprint_bytes(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{hash:016x}")
}

/// Checks that a shard folder holds the rows its `shard.json` says it wrote.
pub(crate) fn check_rows(dir: &Path, info: &ShardInfo, rows: usize) -> Result<(), StudyError> {
    if rows != info.rows {
        return Err(StudyError::Shards(format!(
            "`{}`: shard {}/{} holds {rows} rows, its `shard.json` says it wrote {}",
            dir.display(),
            info.shard.index,
            info.shard.count,
            info.rows
        )));
    }
    Ok(())
}

/// Reads `path` as JSON of `T`; `what` says what it should be, for the error.
pub(crate) fn read_json<T: serde::de::DeserializeOwned>(
    path: &Path,
    what: &str,
) -> Result<T, FileError> {
    serde_json::from_str(&FileError::read(path)?)
        .map_err(|e| FileError::at(path, None, format!("not {what}: {e}")))
}

/// The shards' results in shard order, after checking that they are the N shards of one plan
/// (a `what`: sweep, Monte Carlo), each once.
pub(crate) fn in_order<T>(
    mut parts: Vec<(ShardInfo, T, &Path)>,
    what: &str,
) -> Result<Vec<T>, StudyError> {
    let Some(first) = parts.first().map(|p| p.0.clone()) else {
        return Err(StudyError::Shards(
            "a merge needs the directories of the shards".into(),
        ));
    };
    for (info, _, dir) in &parts {
        if info.plan != first.plan || info.shard.count != first.shard.count {
            return Err(StudyError::Shards(format!(
                "`{}` is shard {}/{} of plan {}, but `{}` is of plan {} in {} shards: not the same {what}",
                dir.display(),
                info.shard.index,
                info.shard.count,
                info.plan,
                parts[0].2.display(),
                first.plan,
                first.shard.count
            )));
        }
    }
    parts.sort_by_key(|p| p.0.shard.index);
    let have: Vec<usize> = parts.iter().map(|p| p.0.shard.index).collect();
    let want: Vec<usize> = (1..=first.shard.count).collect();
    if have != want {
        return Err(StudyError::Shards(format!(
            "the shards given are {have:?} of {}: each of 1..={} is needed exactly once",
            first.shard.count, first.shard.count
        )));
    }
    Ok(parts.into_iter().map(|p| p.1).collect())
}

/// A merge: the shard folders of one study, and the folder for the files of one whole run.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The shards' output folders, in any order.
    pub shards: Vec<std::path::PathBuf>,
    /// The folder the merged files are written into (not one of the shards).
    pub out: std::path::PathBuf,
}

/// Merges the request's shards and writes the files of one whole run into its `out`
/// ([`merge`], then [`Merged::write`]), `out` checked first.
pub fn run(request: &Request) -> Result<Merged, StudyError> {
    let dirs: Vec<&Path> = request.shards.iter().map(|p| p.as_path()).collect();
    crate::output::check_folder(&request.out, "out")?;
    refuse_shard_as_output(&dirs, &request.out, "out")?;
    let merged = merge(&dirs)?;
    merged.write(&request.out)?;
    Ok(merged)
}

/// The merge of a study's shard folders: a sweep's rows or a Monte Carlo's report.
#[derive(Debug, Clone)]
pub enum Merged {
    /// The rows of a sweep.
    Sweep(Vec<crate::sweep::SweepRow>),
    /// The report of a Monte Carlo.
    MonteCarlo(crate::monte_carlo::MonteCarloReport),
}

/// Merges shard folders of one study, a sweep or a Monte Carlo (told apart by the first
/// folder's files); every one must be a folder.
pub fn merge(dirs: &[&Path]) -> Result<Merged, StudyError> {
    if let Some(dir) = dirs.iter().find(|d| !d.is_dir()) {
        return Err(ParameterError::new(
            "shards",
            format!("`{}`", dir.display()),
            "not a folder (give the shards' output folders)",
        )
        .into());
    }
    let Some(first) = dirs.first() else {
        return Err(
            ParameterError::new("shards", "none", "give the shards' output folders").into(),
        );
    };
    Ok(if first.join("realisations.json").exists() {
        Merged::MonteCarlo(crate::monte_carlo::merge(dirs)?)
    } else {
        Merged::Sweep(crate::sweep::merge(dirs)?)
    })
}

impl Merged {
    /// Writes the files one run of the study writes into `dir`.
    pub fn write(&self, dir: &Path) -> Result<(), StudyError> {
        match self {
            Merged::Sweep(rows) => crate::sweep::write_sweep(dir, rows),
            Merged::MonteCarlo(report) => crate::monte_carlo::write_report(dir, report),
        }
    }
}

/// Refuses an output `target` (named `key` in the error) that is one of the shard folders:
/// the merge would overwrite what it reads.
pub fn refuse_shard_as_output(dirs: &[&Path], target: &Path, key: &str) -> Result<(), StudyError> {
    let same = |a: &Path| {
        a.canonicalize()
            .ok()
            .is_some_and(|a| target.canonicalize().ok() == Some(a))
    };
    match dirs.iter().find(|d| same(d)) {
        Some(dir) => Err(ParameterError::new(
            key,
            format!("`{}`", dir.display()),
            "is one of the shards: write the merge elsewhere",
        )
        .into()),
        None => Ok(()),
    }
}
