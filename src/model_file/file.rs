//! Saving and loading model files: atomic writes, and loads that check everything
//! before trusting (or allocating for) anything the file says.

use std::fs::File;
use std::io::{self, Read};
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::DeserializeOwned;
use serde_json::error::Category;

use super::model::CalibrationModel;
use super::validate::{ModelError, validate};
use super::{FORMAT_NAME, MAX_FILE_BYTES, MAX_NEURONS, SCHEMA_VERSION};
use crate::fsio::{Overwrite, WriteError, write_atomic};
use crate::location::Location;

/// Why a model file could not be loaded.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file could not be opened or read.
    #[error("{at}: cannot read model file: {source}")]
    Io {
        /// The file.
        at: Location,
        /// The underlying error.
        source: io::Error,
    },
    /// The file is larger than any model fogcal writes.
    #[error(
        "{at}: {bytes} bytes; a model file has at most {MAX_FILE_BYTES} bytes \
         ({MAX_NEURONS} neurons)"
    )]
    TooLarge {
        /// The file.
        at: Location,
        /// Its size.
        bytes: u64,
    },
    /// The file ends in the middle of the JSON document.
    #[error("{at}: the model file ends early ({message}); was it truncated?")]
    Truncated {
        /// Where the file ends.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// The file is not JSON.
    #[error("{at}: not a JSON model file: {message}")]
    NotJson {
        /// Where parsing failed.
        at: Location,
        /// The parser's message.
        message: String,
    },
    /// The JSON is not a fogcal model (its `format` is missing or different).
    #[error("{at}: format = {found}: expected \"{FORMAT_NAME}\" (not a fogcal model file)")]
    Format {
        /// The file.
        at: Location,
        /// The `format` found, JSON-quoted, or `missing`.
        found: String,
    },
    /// A schema version this fogcal cannot read.
    #[error(
        "{at}: schema_version = {found}: this fogcal reads version {SCHEMA_VERSION} \
         (a newer fogcal may read it)"
    )]
    Version {
        /// The file.
        at: Location,
        /// The version found.
        found: u64,
    },
    /// The file claims more neurons than fogcal accepts.
    #[error("{at}: network.neurons = {claimed}: expected at most {MAX_NEURONS}")]
    TooManyNeurons {
        /// The file.
        at: Location,
        /// The claimed count.
        claimed: u64,
    },
    /// A field is missing, of the wrong type, or out of `f64` range (JSON has no NaN or
    /// infinity, so `null`, strings and `1e999` end up here).
    #[error("{at}: {field}: {message}")]
    Field {
        /// Where the field is.
        at: Location,
        /// Its path, e.g. `network.weights[17]`.
        field: String,
        /// What is wrong.
        message: String,
    },
    /// The model breaks a rule of the format.
    #[error("{at}: {source}")]
    Invalid {
        /// The file.
        at: Location,
        /// The rule broken, with the field's path.
        source: Box<ModelError>,
    },
}

/// Why a model could not be saved.
#[derive(Debug, thiserror::Error)]
pub enum SaveError {
    /// The model could not be turned into JSON.
    #[error("{}: cannot encode the model as JSON: {source}", path.display())]
    Encode {
        /// The destination.
        path: PathBuf,
        /// The encoder's error.
        source: serde_json::Error,
    },
    /// The file could not be written (or exists and may not be replaced).
    #[error(transparent)]
    Write(#[from] WriteError),
}

impl CalibrationModel {
    /// Write the model as pretty-printed JSON to `path`, atomically; an existing file
    /// is replaced only with [`Overwrite::Allow`]. Every `f64` is written in its
    /// shortest round-trip form, so [`load`](Self::load) gives back identical bits.
    pub fn save(&self, path: &Path, overwrite: Overwrite) -> Result<(), SaveError> {
        let mut bytes = serde_json::to_vec_pretty(self).map_err(|source| SaveError::Encode {
            path: path.to_path_buf(),
            source,
        })?;
        bytes.push(b'\n');
        write_atomic(path, &bytes, overwrite)?;
        Ok(())
    }

    /// Read and check a model file: size (at most [`MAX_FILE_BYTES`]), JSON syntax,
    /// `format` and `schema_version`, the claimed neuron count (at most
    /// [`MAX_NEURONS`]), then every field and rule of the format.
    pub fn load(path: &Path) -> Result<Self, LoadError> {
        let at = || Location::file(path);
        let io_err = |source| LoadError::Io { at: at(), source };
        let file = File::open(path).map_err(io_err)?;
        let bytes = file.metadata().map_err(io_err)?.len();
        if bytes > MAX_FILE_BYTES {
            return Err(LoadError::TooLarge { at: at(), bytes });
        }
        // Read at most one byte past the cap, in case the file grows meanwhile.
        let mut text = Vec::new();
        file.take(MAX_FILE_BYTES + 1)
            .read_to_end(&mut text)
            .map_err(io_err)?;
        if text.len() as u64 > MAX_FILE_BYTES {
            return Err(LoadError::TooLarge {
                at: at(),
                bytes: text.len() as u64,
            });
        }
        Self::from_json(&text, path)
    }

    /// Check and decode the bytes of a model file as [`load`](Self::load) does;
    /// `file` names the origin in errors.
    pub fn from_json(text: &[u8], file: &Path) -> Result<Self, LoadError> {
        let at = || Location::file(file);
        // Pass 1: what kind of file is this? (Other fields are skipped unallocated.)
        let envelope: Envelope = parse(text, file)?;
        match envelope.format {
            Some(f) if f == FORMAT_NAME => {}
            Some(f) => {
                return Err(LoadError::Format {
                    at: at(),
                    found: format!("{f:?}"),
                });
            }
            None => {
                return Err(LoadError::Format {
                    at: at(),
                    found: "missing".to_owned(),
                });
            }
        }
        match envelope.schema_version {
            Some(v) if v == u64::from(SCHEMA_VERSION) => {}
            Some(found) => return Err(LoadError::Version { at: at(), found }),
            None => {
                return Err(LoadError::Field {
                    at: at(),
                    field: "schema_version".to_owned(),
                    message: "missing field".to_owned(),
                });
            }
        }
        // Pass 2: the claimed size, before any array is read.
        let sizes: Sizes = parse(text, file)?;
        if sizes.network.neurons > MAX_NEURONS as u64 {
            return Err(LoadError::TooManyNeurons {
                at: at(),
                claimed: sizes.network.neurons,
            });
        }
        // Pass 3: everything (arrays capped at MAX_NEURONS entries while reading).
        let model: CalibrationModel = parse(text, file)?;
        validate(&model).map_err(|e| LoadError::Invalid {
            at: at(),
            source: Box::new(e),
        })?;
        Ok(model)
    }
}

/// The fields that say whether a file is a fogcal model, and which version.
#[derive(Deserialize)]
struct Envelope {
    format: Option<String>,
    schema_version: Option<u64>,
}

/// The size the file claims.
#[derive(Deserialize)]
struct Sizes {
    network: ClaimedNetwork,
}

#[derive(Deserialize)]
struct ClaimedNetwork {
    neurons: u64,
}

/// Decode `text` as `T`, turning the parser's error into a [`LoadError`] with the
/// field path and the line and column in `file`.
fn parse<T: DeserializeOwned>(text: &[u8], file: &Path) -> Result<T, LoadError> {
    let mut de = serde_json::Deserializer::from_slice(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        json_error(&inner, field, file)
    })?;
    de.end().map_err(|e| json_error(&e, ".".to_owned(), file))?;
    Ok(value)
}

fn json_error(e: &serde_json::Error, field: String, file: &Path) -> LoadError {
    let at = Location::cell(file, e.line() as u64, format!("{}", e.column()));
    // serde_json appends " at line L column C"; the location says that already.
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    let message = full.strip_suffix(&suffix).unwrap_or(&full).to_owned();
    match e.classify() {
        Category::Eof => LoadError::Truncated { at, message },
        // A bad number (such as 1e999) inside a known field is that field's problem.
        Category::Syntax | Category::Io if field == "." => LoadError::NotJson { at, message },
        Category::Syntax | Category::Io | Category::Data => LoadError::Field { at, field, message },
    }
}
