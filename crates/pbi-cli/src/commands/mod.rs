//! One module per command: its arguments (clap) and what it does with them.

pub mod compare;
pub mod export;
pub mod identify;
pub mod merge;
pub mod modes;
pub mod run;
pub mod spectrogram;
pub mod sweep;

use anyhow::Result;
use fe_beam::{Bridge, BridgeSpec};
use std::path::Path;

/// A model on the command line (`--models pbi,mf` or `all`).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModelArg {
    /// Pedestrian-bridge interaction (the paper's model).
    Pbi,
    /// Moving force (Eq. 9).
    Mf,
    /// Moving oscillator.
    Mo,
    /// All three.
    All,
}

/// The models' names in the order given, `all` expanded, repeats in a row dropped.
pub fn model_names(models: &[ModelArg]) -> Vec<&'static str> {
    let mut out = Vec::new();
    for m in models {
        match m {
            ModelArg::Pbi => out.push("pbi"),
            ModelArg::Mf => out.push("mf"),
            ModelArg::Mo => out.push("mo"),
            ModelArg::All => out.extend(pbi_study::MODELS),
        }
    }
    out.dedup();
    out
}

/// A subject of Table 1 on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
#[value(rename_all = "UPPER")]
pub enum Subject {
    /// m_p = 56 kg, c_p = 212.5 N·s/m, k_p = 14 000 N/m, ẇ(t₀) = 0.30 m/s.
    SA,
    /// m_p = 97 kg, c_p = 501.4 N·s/m, k_p = 20 000 N/m, ẇ(t₀) = 0.38 m/s.
    SB,
    /// m_p = 72 kg, c_p = 273.2 N·s/m, k_p = 18 000 N/m, ẇ(t₀) = 0.22 m/s.
    SC,
}

impl Subject {
    /// The preset's name.
    pub fn name(self) -> &'static str {
        match self {
            Subject::SA => "SA",
            Subject::SB => "SB",
            Subject::SC => "SC",
        }
    }
}

/// The bridge of a bridge file, or the paper's beam when none is given.
pub fn bridge_or_paper_beam(path: Option<&Path>) -> Result<Bridge> {
    Ok(match path {
        Some(p) => pbi_study::load_bridge(p)?,
        None => BridgeSpec::paper_beam().build()?,
    })
}
