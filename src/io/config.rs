//! Reading configuration files (the only file I/O of the pure modules' inputs).

use std::path::Path;

use crate::model::{HelicopterParams, ParamsError};

/// A configuration file that could not be read or is invalid.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read {path}: {source} (check the path and permissions)")]
    Read {
        /// The path.
        path: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The helicopter file is invalid.
    #[error(transparent)]
    Params(#[from] ParamsError),
    /// Another TOML file is invalid.
    #[error("{path}: {message}")]
    Parse {
        /// The path.
        path: String,
        /// What is wrong (names the key and line).
        message: String,
    },
}

/// Reads a text file, with an error naming it.
pub fn read_text(path: &Path) -> Result<String, ConfigError> {
    std::fs::read_to_string(path).map_err(|source| ConfigError::Read {
        path: path.display().to_string(),
        source,
    })
}

/// Loads helicopter parameters from `path`, or the bundled UH-60A when `None`.
pub fn load_helicopter(path: Option<&Path>) -> Result<HelicopterParams, ConfigError> {
    match path {
        None => Ok(HelicopterParams::uh60a()),
        Some(p) => Ok(HelicopterParams::from_toml_str(
            &read_text(p)?,
            &p.display().to_string(),
        )?),
    }
}

/// Parses any `deny_unknown_fields` TOML type, naming `source_name` in errors.
pub fn parse_toml<T: serde::de::DeserializeOwned>(
    text: &str,
    source_name: &str,
) -> Result<T, ConfigError> {
    toml::from_str(text).map_err(|e| ConfigError::Parse {
        path: source_name.to_string(),
        message: e.to_string(),
    })
}

/// A helicopter parameter file's name and text, as recorded with a run.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigSource {
    /// The file's path, or the bundled file's name.
    pub name: String,
    /// Its text.
    pub text: String,
}

impl ConfigSource {
    /// The file at `path`, or the bundled UH-60A when none is given.
    pub fn load(path: Option<&Path>) -> Result<Self, ConfigError> {
        Ok(match path {
            Some(p) => Self {
                name: p.display().to_string(),
                text: read_text(p)?,
            },
            None => Self::bundled(),
        })
    }

    /// The bundled UH-60A (`assets/helicopters/uh60a.toml`).
    pub fn bundled() -> Self {
        Self {
            name: "assets/helicopters/uh60a.toml (bundled)".to_string(),
            text: crate::model::UH60A_TOML.to_string(),
        }
    }

    /// The parameters it holds.
    pub fn params(&self) -> Result<HelicopterParams, ConfigError> {
        Ok(HelicopterParams::from_toml_str(&self.text, &self.name)?)
    }
}
