//! The models a study runs, by name.

use pbi_param::ParameterError;

/// A model a study runs.
#[derive(
    Debug,
    Clone,
    Copy,
    PartialEq,
    Eq,
    Hash,
    PartialOrd,
    Ord,
    serde::Serialize,
    serde::Deserialize,
    schemars::JsonSchema,
)]
#[serde(rename_all = "lowercase")]
pub enum Model {
    /// Pedestrian-bridge interaction, the paper's model (`pbi-core`).
    Pbi,
    /// Moving force, Eq. 9 (`pbi-baselines`).
    Mf,
    /// Moving oscillator (`pbi-baselines`).
    Mo,
}

/// Every model, in the order reports list them.
pub const MODELS: [Model; 3] = [Model::Pbi, Model::Mf, Model::Mo];

/// [`MODELS`] as a list (a request's default).
pub(crate) fn all_models() -> Vec<Model> {
    MODELS.to_vec()
}

impl Model {
    /// Short name: `pbi`, `mf`, `mo`.
    pub fn name(self) -> &'static str {
        match self {
            Model::Pbi => "pbi",
            Model::Mf => "mf",
            Model::Mo => "mo",
        }
    }

    /// The model of this short name.
    pub fn named(name: &str) -> Option<Model> {
        MODELS.into_iter().find(|m| m.name() == name)
    }
}

impl AsRef<str> for Model {
    fn as_ref(&self) -> &str {
        self.name()
    }
}

impl std::fmt::Display for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The models of a list of names (`all` for every model), in the order given, repeats in a
/// row dropped; an error names `key`, the name and the models there are.
pub fn parse_models<S: AsRef<str>>(names: &[S], key: &str) -> Result<Vec<Model>, ParameterError> {
    let mut out = Vec::new();
    for name in names.iter().map(|n| n.as_ref().trim()) {
        match (name, Model::named(name)) {
            ("all", _) => out.extend(MODELS),
            (_, Some(m)) => out.push(m),
            (_, None) => {
                return Err(ParameterError::new(
                    key,
                    format!("\"{name}\""),
                    "the models are pbi, mf, mo (or all)",
                ));
            }
        }
    }
    out.dedup();
    Ok(out)
}
