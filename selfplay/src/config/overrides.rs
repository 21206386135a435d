//! Command-line flags that win over the config file.

use rzero_engine::network::DeviceChoice;

use super::{Config, ConfigError, GameKind};

/// The flags that override configuration keys; `None` leaves the key as it is.
#[derive(Clone, PartialEq, Debug, Default)]
pub struct Overrides {
    /// `--game` → `game.name`.
    pub game: Option<GameKind>,
    /// `--size` → `game.size`.
    pub size: Option<usize>,
    /// `--komi` → `game.komi`.
    pub komi: Option<f64>,
    /// `--iterations` → `run.iterations` (and `run.hours = 0`).
    pub iterations: Option<u64>,
    /// `--hours` → `run.hours` (and `run.iterations = 0`).
    pub hours: Option<f64>,
    /// `--threads` → `selfplay.threads`.
    pub threads: Option<usize>,
    /// `--device` → `run.device`.
    pub device: Option<DeviceChoice>,
    /// `--seed` → `run.seed`.
    pub seed: Option<u64>,
}

impl Overrides {
    /// Writes every given flag into `config`. The budget flags replace each other: `--iterations`
    /// alone means no time limit and `--hours` alone means no iteration limit.
    pub fn apply(&self, config: &mut Config) -> Result<(), ConfigError> {
        if let Some(game) = self.game {
            config.game.name = game;
        }
        if let Some(size) = self.size {
            config.game.size = size;
        }
        if let Some(komi) = self.komi {
            if config.game.name != GameKind::Go {
                let game = config.game.name;
                return Err(ConfigError::Invalid(format!(
                    "--komi applies to go only, not {game}"
                )));
            }
            config.game.komi = komi;
        }
        match (self.iterations, self.hours) {
            (Some(_), Some(_)) => {
                let msg = "--iterations and --hours cannot be combined";
                return Err(ConfigError::Invalid(msg.into()));
            }
            (Some(n), None) => (config.run.iterations, config.run.hours) = (n, 0.0),
            (None, Some(h)) => (config.run.iterations, config.run.hours) = (0, h),
            (None, None) => {}
        }
        if let Some(threads) = self.threads {
            config.selfplay.threads = threads;
        }
        if let Some(device) = self.device {
            config.run.device = device;
        }
        if let Some(seed) = self.seed {
            config.run.seed = seed;
        }
        Ok(())
    }

    /// The flag that set configuration key `key`, if one did (for error messages).
    pub fn flag_for(&self, key: &str) -> Option<String> {
        let given = [
            ("game.name", "--game", self.game.map(|g| g.to_string())),
            ("game.size", "--size", self.size.map(|s| s.to_string())),
            ("game.komi", "--komi", self.komi.map(|k| k.to_string())),
            (
                "run.iterations",
                "--iterations",
                self.iterations.map(|n| n.to_string()),
            ),
            ("run.hours", "--hours", self.hours.map(|h| h.to_string())),
            (
                "selfplay.threads",
                "--threads",
                self.threads.map(|t| t.to_string()),
            ),
            ("run.seed", "--seed", self.seed.map(|s| s.to_string())),
        ];
        given
            .into_iter()
            .find(|(k, _, value)| *k == key && value.is_some())
            .map(|(_, flag, value)| format!("{flag} {}", value.unwrap_or_default()))
    }
}
