//! A run's configuration: TOML sections, per-game presets, command-line overrides, a stable hash.
//!
//! Resolution order: the preset of the game (and size), then the user's file on top of it (only
//! the keys it names), then the flags. The result is validated and written to the run directory.

mod load;
mod overrides;
mod presets;
mod sections;
mod validate;

use rzero_engine::network::{DeviceChoice, NetSize};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use load::resolve;
pub use overrides::Overrides;
pub use rzero_games::GameKind;
pub use sections::{
    EvaluationSection, GameSection, LrSchedule, Optimizer, ReplaySection, RunSection, SearchKind,
    SearchSection, SelfPlaySection, TrainingSection,
};

use rzero_engine::hash::fnv1a64;

/// The whole configuration of a training run.
#[derive(Clone, PartialEq, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// `[game]`.
    pub game: GameSection,
    /// `[run]`.
    pub run: RunSection,
    /// `[search]`.
    pub search: SearchSection,
    /// `[network]`.
    pub network: NetSize,
    /// `[replay]`.
    pub replay: ReplaySection,
    /// `[training]`.
    pub training: TrainingSection,
    /// `[selfplay]`.
    pub selfplay: SelfPlaySection,
    /// `[evaluation]`.
    pub evaluation: EvaluationSection,
}

/// Why a configuration could not be read or is unusable; always one line.
#[derive(Debug, thiserror::Error)]
pub enum ConfigError {
    /// The file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The file is not valid TOML, or a key or value in it is wrong.
    #[error("{}: {message}", path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong, naming the key.
        message: String,
    },
    /// A value (from a preset, a flag or a file) breaks a rule.
    #[error("{0}")]
    Invalid(String),
}

impl Config {
    /// The preset for `game` on a `size` board (`None`: the game's default size), validated.
    pub fn preset(game: GameKind, size: Option<usize>) -> Result<Config, ConfigError> {
        let config = presets::preset(game, size);
        config.validate()?;
        Ok(config)
    }

    /// Checks every value, naming the first bad key.
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate::validate(self).map_err(|bad| ConfigError::Invalid(bad.to_string()))
    }

    /// Parses a complete configuration (as written by [`Config::to_toml`]) and validates it.
    /// `path` is only used in messages.
    pub fn from_toml(text: &str, path: &Path) -> Result<Config, ConfigError> {
        let config: Config = toml::from_str(text).map_err(|e| load::file_error(path, text, &e))?;
        config.validate().map_err(|e| ConfigError::File {
            path: path.to_owned(),
            message: e.to_string(),
        })?;
        Ok(config)
    }

    /// Reads and validates a complete configuration file.
    pub fn read(path: &Path) -> Result<Config, ConfigError> {
        let text = load::read_text(path)?;
        Config::from_toml(&text, path)
    }

    /// The configuration as TOML, with a header comment.
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).expect("a Config always serializes to TOML");
        format!(
            "# Effective configuration of this rzero run, written by `selfplay`.\n\
             # Hash {}. Each key is documented in selfplay/src/config/sections.rs.\n\n{body}",
            self.hash_hex()
        )
    }

    /// A stable 64-bit hash of everything that shapes what the run learns, for checkpoint
    /// metadata. The budget (`run.iterations`, `run.hours`), `run.device` and
    /// `selfplay.threads` are left out, so extending a run or moving it to another machine keeps
    /// its hash.
    pub fn hash(&self) -> u64 {
        let mut canonical = self.clone();
        canonical.run.iterations = 0;
        canonical.run.hours = 0.0;
        canonical.run.device = DeviceChoice::Cpu;
        canonical.selfplay.threads = 0;
        let json = serde_json::to_string(&canonical).expect("a Config always serializes to JSON");
        fnv1a64(json.as_bytes())
    }

    /// [`Config::hash`] as 16 hex digits.
    pub fn hash_hex(&self) -> String {
        format!("{:016x}", self.hash())
    }

    /// The Go rules configuration (meaningful when `game.name` is `go`).
    pub fn go_config(&self) -> rzero_games::go::GoConfig {
        rzero_games::go::GoConfig {
            size: self.game.size,
            komi: self.game.komi as f32,
            inputs: self.game.inputs,
            ..rzero_games::go::GoConfig::default()
        }
    }
}
