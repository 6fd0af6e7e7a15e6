//! Errors as Python exceptions: every error of pbi becomes one of the classes of
//! `pbi.errors` (a `PbiError`), carrying what the Rust error knows as attributes: the key
//! path as the scenario writes it, the value, what is allowed, the file and line.

use pbi::param::ParameterError;
use pbi::study::{FileError, ScenarioProblem, StudyError};
use pbi::types::ModelError;
use pyo3::exceptions::PyKeyboardInterrupt;
use pyo3::prelude::*;

/// The classes of `pbi.errors` (defined there once, with the builtin each also is:
/// `InputError` a `ValueError`, `FileError` an `OSError`, `MissingFileError` a
/// `FileNotFoundError`, …), imported by type.
mod classes {
    pyo3::import_exception!(pbi.errors, PbiError);
    pyo3::import_exception!(pbi.errors, InputError);
    pyo3::import_exception!(pbi.errors, InputTypeError);
    pyo3::import_exception!(pbi.errors, FileError);
    pyo3::import_exception!(pbi.errors, MissingFileError);
    pyo3::import_exception!(pbi.errors, ModelError);
    pyo3::import_exception!(pbi.errors, ShardError);
    pyo3::import_exception!(pbi.errors, OutputError);
}

/// Which exception an error raises.
#[derive(Debug, Default, Clone, Copy, PartialEq, Eq)]
enum Class {
    #[default]
    Pbi,
    Input,
    /// An argument of the wrong Python type: `InputTypeError`, also a `TypeError`.
    InputType,
    File,
    /// A file that does not exist: `MissingFileError`, also a `FileNotFoundError`.
    MissingFile,
    Model,
    Shard,
    Output,
    Interrupt,
}

/// An error on its way to Python: the class (in `pbi.errors`), the message and the details
/// (boxed: it travels in every `Result` of the bindings).
#[derive(Debug)]
pub struct Failure(Box<Details>);

#[derive(Debug, Default)]
struct Details {
    class: Class,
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
        let mut f = Failure::new(Class::Input, format!("`{key}`: {message}"));
        f.0.key = Some(key.to_string());
        f.0.allowed = Some(message.to_string());
        f
    }

    /// An argument of the wrong Python type, keyed (`InputTypeError`).
    pub fn input_type(key: &str, value: impl std::fmt::Display, allowed: &str) -> Failure {
        let mut f = Failure::input(key, value, allowed);
        f.0.class = Class::InputType;
        f
    }

    /// An error of the bindings' own (`PbiError`).
    pub fn other(message: impl std::fmt::Display) -> Failure {
        Failure::new(Class::Pbi, message)
    }

    fn new(class: Class, message: impl std::fmt::Display) -> Failure {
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

    pub(crate) fn in_file(mut self, path: &std::path::Path, line: Option<usize>) -> Failure {
        self.0.file = Some(path.display().to_string());
        self.0.line = line;
        self
    }
}

impl From<ParameterError> for Failure {
    fn from(p: ParameterError) -> Failure {
        Failure::new(Class::Input, &p).with_parameter(&p)
    }
}

impl From<FileError> for Failure {
    fn from(e: FileError) -> Failure {
        let (class, file, line) = match &e {
            FileError::Read { path, io } if io.kind() == std::io::ErrorKind::NotFound => {
                (Class::MissingFile, path, None)
            }
            FileError::Read { path, .. } => (Class::File, path, None),
            FileError::Syntax { path, .. } => (Class::File, path, None),
            FileError::Bridge { path, .. } | FileError::Pedestrian { path, .. } => {
                (Class::Input, path, None)
            }
            FileError::Content { path, line, .. } => (Class::Input, path, *line),
        };
        let mut f = Failure::new(class, &e).in_file(file, line);
        if let FileError::Bridge {
            error: pbi::fe_beam::BeamError::Parameter(p),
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
        use pbi::fe_beam::BeamError;
        if let Some(p) = e.parameter() {
            return Failure::new(Class::Input, &e).with_parameter(p);
        }
        match &e {
            // What the caller gave is wrong: a mechanism, a point off the deck, a table.
            ModelError::Beam(BeamError::File { path, line, .. }) => {
                Failure::new(Class::Input, &e).in_file(std::path::Path::new(path), *line)
            }
            ModelError::Beam(BeamError::Mechanism { .. } | BeamError::OffDeck { .. })
            | ModelError::Pedestrian(_) => Failure::new(Class::Input, &e),
            _ => Failure::new(Class::Model, &e),
        }
    }
}

impl From<pbi::fe_beam::BeamError> for Failure {
    fn from(e: pbi::fe_beam::BeamError) -> Failure {
        Failure::from(ModelError::from(e))
    }
}

impl From<pbi::biodyn::PedestrianError> for Failure {
    fn from(e: pbi::biodyn::PedestrianError) -> Failure {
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
            StudyError::Interrupted => Class::Interrupt,
            StudyError::Shards(_) => Class::Shard,
            StudyError::Write { .. } => Class::Output,
            StudyError::NotFinite { .. } => Class::Model,
            StudyError::Model { error, .. }
            | StudyError::Walk { error, .. }
            | StudyError::Walkers { error, .. }
                if error.parameter().is_none() =>
            {
                Class::Model
            }
            _ => Class::Input,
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
        let message = f.message.clone();
        let error = match f.class {
            Class::Interrupt => return PyKeyboardInterrupt::new_err(message),
            Class::Pbi => classes::PbiError::new_err(message),
            Class::Input => classes::InputError::new_err(message),
            Class::InputType => classes::InputTypeError::new_err(message),
            Class::File => classes::FileError::new_err(message),
            Class::MissingFile => classes::MissingFileError::new_err(message),
            Class::Model => classes::ModelError::new_err(message),
            Class::Shard => classes::ShardError::new_err(message),
            Class::Output => classes::OutputError::new_err(message),
        };
        Python::attach(|py| {
            let value = error.value(py);
            let set = || -> PyResult<()> {
                // An OSError's own attributes, as Python code reads them.
                if matches!(f.class, Class::File | Class::MissingFile | Class::Output) {
                    value.setattr("filename", f.file.clone())?;
                }
                if f.class == Class::MissingFile {
                    value.setattr("errno", 2)?; // ENOENT
                    value.setattr("strerror", "No such file or directory")?;
                }
                value.setattr("key", f.key)?;
                value.setattr("value", f.value)?;
                value.setattr("allowed", f.allowed)?;
                value.setattr("file", f.file)?;
                value.setattr("line", f.line)
            };
            match set() {
                Ok(()) => error,
                Err(e) => e,
            }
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

/// A sweep's refused setting: one from the sweep file names the file; one the caller gave, its
/// keyword (the scatter's coefficients are `step_time_cv` and `kick_cv` here, under
/// `variability` in a file).
pub fn sweep_setting(
    e: pbi::study::sweep::SettingError,
    file: Option<&std::path::Path>,
) -> Failure {
    use pbi::study::sweep::Setting;
    if e.from_file {
        let f = Failure::from(e.error);
        return match file {
            Some(path) => f.in_file(path, None),
            None => f,
        };
    }
    let renames: &[(&str, &str)] = match e.setting {
        Setting::StepTimeCv => &[("variability.step_time_cv", "step_time_cv")],
        Setting::KickCv => &[("variability.heel_strike_velocity_cv", "kick_cv")],
        _ => &[],
    };
    keyword(e.error, renames)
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
