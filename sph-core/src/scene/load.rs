//! Reading and writing scene files.

use super::{Problems, Scene};
use thiserror::Error;

/// Why a scene file could not be used.
#[derive(Debug, Error)]
pub enum SceneError {
    /// Not valid TOML, or not the scene's shape: unknown key, wrong type,
    /// unknown enum string. The message names line, column and key.
    #[error("{0}")]
    Parse(String),
    /// Well-formed, but with invalid values; every problem is listed.
    #[error("invalid scene:\n{0}")]
    Invalid(Problems),
}

impl Scene {
    /// Parses and validates a scene.
    pub fn from_toml_str(text: &str) -> Result<Self, SceneError> {
        let scene: Scene = toml::from_str(text).map_err(|e| SceneError::Parse(e.to_string()))?;
        scene.validate().map_err(SceneError::Invalid)?;
        Ok(scene)
    }

    /// The scene as TOML; [`from_toml_str`](Self::from_toml_str) reads it
    /// back to an equal scene.
    pub fn to_toml_string(&self) -> Result<String, SceneError> {
        toml::to_string(self)
            .map_err(|e| SceneError::Parse(format!("cannot write scene as TOML: {e}")))
    }
}
