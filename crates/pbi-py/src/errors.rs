//! Errors as Python exceptions: every error of pbi becomes one of the classes of
//! `pbi.errors` (a `PbiError`), carrying what the Rust error knows as attributes: the key
//! path as the scenario writes it, the value, what is allowed, the file and line.

use pbi::study::{FileError, ScenarioProblem, StudyError};
use pbi::{ModelError, ParameterError};
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;

/// An error on its way to Python: the class (in `pbi.errors`), the message and the details
/// (boxed: it travels in every `Result` of the bindings).
#[derive(Debug)]
pub struct Failure(Box<Details>);

#[derive(Debug, Default)]
struct Details {
    class: &'static str,
    message: String,
    key: Option<String>,
    value: Option<String>,
    allowed: Option<String>,
    file: Option<String>,
    line: Option<usize>,
}

impl Failure {
    /// A wrong value the caller gave (`InputError`), at `key`.
    pub fn input(key: &str, value: impl std::fmt::Display, allowed: &str) -> Failure {
        Failure::from(ParameterError::new(key, value, allowed))
    }

    /// A wrong key or table the caller gave (`InputError`): `key` and what is wrong with it.
    pub fn at(key: &str, message: &str) -> Failure {
        let mut f = Failure::new("InputError", format!("`{key}`: {message}"));
        f.0.key = Some(key.to_string());
        f.0.allowed = Some(message.to_string());
        f
    }

    /// An error of the bindings' own (`PbiError`).
    pub fn other(message: impl std::fmt::Display) -> Failure {
        Failure::new("PbiError", message)
    }

    fn new(class: &'static str, message: impl std::fmt::Display) -> Failure {
        Failure(Box::new(Details {
            class,
            message: message.to_string(),
            ..Details::default()
        }))
    }

    fn with_parameter(mut self, p: &ParameterError) -> Failure {
        self.0.key = Some(p.key.to_string());
        self.0.value = Some(p.value.clone());
        self.0.allowed = Some(p.allowed.clone());
        self
    }

    fn in_file(mut self, path: &std::path::Path, line: Option<usize>) -> Failure {
        self.0.file = Some(path.display().to_string());
        self.0.line = line;
        self
    }
}

impl From<ParameterError> for Failure {
    fn from(p: ParameterError) -> Failure {
        Failure::new("InputError", &p).with_parameter(&p)
    }
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Failure {
        let (class, file, line) = match &e {
            FileError::Read { path, .. } => ("FileError", path, None),
            FileError::Syntax { path, .. } => ("FileError", path, None),
            FileError::Bridge { path, .. } | FileError::Pedestrian { path, .. } => {
                ("InputError", path, None)
            }
            FileError::Content { path, line, .. } => ("InputError", path, *line),
        };
        let mut f = Failure::new(class, &e).in_file(file, line);
        if let FileError::Bridge {
            error: pbi::BeamError::Parameter(p),
            ..
        } = &e
        {
            f = f.with_parameter(p);
        }
        f
    }
}

impl From<ModelError> for Failure {
    fn from(e: ModelError) -> Failure {
        use pbi::BeamError;
        if let Some(p) = e.parameter() {
            return Failure::new("InputError", &e).with_parameter(p);
        }
        match &e {
            // What the caller gave is wrong: a mechanism, a point off the deck, a table.
            ModelError::Beam(BeamError::File { path, line, .. }) => {
                Failure::new("InputError", &e).in_file(std::path::Path::new(path), *line)
            }
            ModelError::Beam(BeamError::Mechanism { .. } | BeamError::OffDeck { .. })
            | ModelError::Pedestrian(_) => Failure::new("InputError", &e),
            _ => Failure::new("ModelError", &e),
        }
    }
}

impl From<pbi::BeamError> for Failure {
    fn from(e: pbi::BeamError) -> Failure {
        Failure::from(ModelError::from(e))
    }
}

impl From<pbi::PedestrianError> for Failure {
    fn from(e: pbi::PedestrianError) -> Failure {
        Failure::from(ModelError::from(e))
    }
}

impl From<StudyError> for Failure {
    fn from(e: StudyError) -> Failure {
        let class = match &e {
            StudyError::File(_) => {
                let StudyError::File(f) = e else {
                    unreachable!()
                };
                return Failure::from(f);
            }
            StudyError::Bridge(_) => {
                let StudyError::Bridge(error) = e else {
                    unreachable!()
                };
                return Failure::from(*error);
            }
            StudyError::Interrupted => "KeyboardInterrupt",
            StudyError::Shards(_) => "ShardError",
            StudyError::Write { .. } => "OutputError",
            StudyError::NotFinite { .. } => "ModelError",
            StudyError::Model { error, .. }
            | StudyError::Walk { error, .. }
            | StudyError::Walkers { error, .. }
                if error.parameter().is_none() =>
            {
                "ModelError"
            }
            _ => "InputError",
        };
        let mut f = Failure::new(class, &e);
        if let Some(p) = e.parameter() {
            f = f.with_parameter(p);
        }
        if let StudyError::Scenario { file, problem } = &e {
            f.0.file = file.as_ref().map(|p| p.display().to_string());
            match &**problem {
                ScenarioProblem::Conflict { key, .. }
                | ScenarioProblem::Missing { key, .. }
                | ScenarioProblem::Preset { key, .. }
                | ScenarioProblem::Bridge { key, .. } => f.0.key = Some(key.to_string()),
                ScenarioProblem::File(inner) => {
                    let (FileError::Read { path, .. }
                    | FileError::Syntax { path, .. }
                    | FileError::Bridge { path, .. }
                    | FileError::Pedestrian { path, .. }
                    | FileError::Content { path, .. }) = inner;
                    f.0.file = Some(path.display().to_string());
                }
                _ => {}
            }
        }
        if let StudyError::Write { path, .. } = &e {
            f.0.file = Some(path.display().to_string());
        }
        f
    }
}

impl From<Failure> for PyErr {
    fn from(f: Failure) -> PyErr {
        let f = *f.0;
        if f.class == "KeyboardInterrupt" {
            return PyKeyboardInterrupt::new_err(f.message);
        }
        Python::attach(|py| {
            let raise = || -> PyResult<PyErr> {
                let class = py.import("pbi.errors")?.getattr(f.class)?;
                let error = class.call1((f.message.clone(),))?;
                error.setattr("key", f.key.clone())?;
                error.setattr("value", f.value.clone())?;
                error.setattr("allowed", f.allowed.clone())?;
                error.setattr("file", f.file.clone())?;
                error.setattr("line", f.line)?;
                Ok(PyErr::from_value(error))
            };
            raise().unwrap_or_else(|e| e)
        })
    }
}

/// A study's error with the keys of its request renamed to the keywords that gave them
/// (`renames` pairs a request's key with the keyword: `("modes", "n")`; a key below it,
/// `standing.positions_m[3]`, keeps its rest).
pub fn keyword(e: StudyError, renames: &[(&str, &str)]) -> Failure {
    if let Some(p) = e.parameter() {
        let key = p.key.to_string();
        for (from, to) in renames {
            if let Some(rest) = key.strip_prefix(from)
                && (rest.is_empty() || rest.starts_with(['.', '[']))
            {
                let renamed = ParameterError::new(format!("{to}{rest}"), &p.value, &p.allowed);
                return Failure::from(renamed);
            }
        }
    }
    Failure::from(e)
}

/// `?` on any pbi error inside a function returning `PyResult`.
pub trait OrRaise<T> {
    /// The value, or the error as its `pbi.errors` exception.
    fn or_raise(self) -> PyResult<T>;
}

impl<T, E: Into<Failure>> OrRaise<T> for Result<T, E> {
    fn or_raise(self) -> PyResult<T> {
        self.map_err(|e| PyErr::from(e.into()))
    }
}
