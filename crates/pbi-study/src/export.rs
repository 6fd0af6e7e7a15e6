//! `export`: a bridge in the forms other programs exchange, as a study: a [`Request`] (how
//! many modes, the folder) run on a bridge ([`run`]) into a [`Report`] of the files written:
//! `modal.toml` with `shapes.csv` (any bridge), and for an fe-beam bridge also
//! `matrices.toml` with the full model's `M.mtx`, `K.mtx` and `line.csv`
//! (docs/external-bridges.md).

use crate::StudyError;
use fe_beam::Bridge;
use pbi_param::ParameterError;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What to export, and where.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// Modes in the modal form (default: all the bridge keeps).
    pub modes: Option<usize>,
    /// The folder the files are written into (created; its files replaced whole).
    pub out: PathBuf,
}

/// What was written.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The folder.
    pub out: PathBuf,
    /// The files written into it, in order (the manifest besides).
    pub files: Vec<String>,
}

/// Writes the request's forms of `bridge` into its folder, every file made before any is
/// written.
pub fn run(bridge: &Bridge, request: &Request) -> Result<Report, StudyError> {
    let kept = bridge.modes.len();
    let modes = match request.modes {
        Some(k) if k == 0 || k > kept => {
            return Err(ParameterError::new(
                "modes",
                k,
                format!("must lie in 1..={kept}: the bridge keeps {kept} modes"),
            )
            .into());
        }
        Some(k) => k,
        None => kept,
    };
    crate::output::check_folder(&request.out, "out")?;
    let (modal, shapes) = fe_beam::external::export_modal(bridge, modes, Path::new("shapes.csv"))?;
    let out = &request.out;
    let mut files = vec![
        ("modal.toml", toml_text(&modal, &out.join("modal.toml"))?),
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
                direction: bridge.direction,
            },
            damping: Some(spec.damping.clone()),
        };
        files.extend([
            (
                "matrices.toml",
                toml_text(&matrices, &out.join("matrices.toml"))?,
            ),
            ("M.mtx", m),
            ("K.mtx", k),
            ("line.csv", line),
        ]);
    }
    crate::output::write_folder(&request.out, &files)?;
    Ok(Report {
        out: request.out.clone(),
        files: files.iter().map(|(n, _)| n.to_string()).collect(),
    })
}

/// `value` as the TOML of the file `path` will hold.
fn toml_text(value: &impl Serialize, path: &Path) -> Result<String, StudyError> {
    toml::to_string(value).map_err(|e| StudyError::Write {
        path: path.into(),
        io: std::io::Error::other(e),
    })
}
