//! The trainer's side of the run directory ([`rzero_engine::run`] holds its layout): creating a
//! run from a [`Config`], and the rules of resuming one.

use std::path::{Path, PathBuf};

use rzero_engine::run::{RunDir, RunDirError, RunState};

use crate::config::{Config, ConfigError, Overrides};

/// A run opened for resuming.
#[derive(Debug)]
pub struct Resumed {
    /// The directory.
    pub run: RunDir,
    /// Its configuration (with any budget flags applied).
    pub config: Config,
    /// Its state at the latest checkpoint.
    pub state: RunState,
    /// Temporary files left by an interrupted process, now removed.
    pub cleaned: Vec<PathBuf>,
}

/// The state of a run of `config` that has not started.
pub fn initial_state(config: &Config) -> RunState {
    RunState::new(config.game.name.name(), config.hash_hex(), config.run.seed)
}

/// Creates a new run of `config` in `root` (which may exist if empty).
pub fn create(root: &Path, config: &Config) -> Result<RunDir, RunDirError> {
    RunDir::create(root, &config.to_toml(), &initial_state(config))
}

/// Reads and validates the run's `config.toml`.
pub fn read_config(run: &RunDir) -> Result<Config, RunDirError> {
    Config::read(&run.config_path()).map_err(|e| corrupt_config(run, e))
}

fn corrupt_config(run: &RunDir, e: ConfigError) -> RunDirError {
    RunDirError::Corrupt {
        path: run.config_path(),
        message: e.to_string(),
    }
}

/// Opens a run to continue it: reads its config and state, checks that `overrides` do not
/// contradict the run (game, size, komi and seed are fixed), applies the budget and thread
/// flags, rewrites the config, and removes stale temporary files.
pub fn resume(root: &Path, overrides: &Overrides) -> Result<Resumed, RunDirError> {
    let run = RunDir::open(root)?;
    let mut config = read_config(&run)?;
    let state = run.read_state()?;
    if state.game != config.game.name.name() {
        let message = format!(
            "state is for {}, config for {}",
            state.game, config.game.name
        );
        return Err(RunDirError::Corrupt {
            path: run.state_path(),
            message,
        });
    }
    check_fixed(root, &config, overrides)?;
    overrides
        .apply(&mut config)
        .and_then(|()| config.validate())
        .map_err(|e| corrupt_config(&run, e))?;
    run.write_config(&config.to_toml())?;
    let cleaned = run.clean_stale()?;
    Ok(Resumed {
        run,
        config,
        state,
        cleaned,
    })
}

/// Refuses flags that would change what a resumed run is.
fn check_fixed(root: &Path, config: &Config, o: &Overrides) -> Result<(), RunDirError> {
    let fixed = [
        (
            "game.name",
            config.game.name.to_string(),
            o.game.map(|g| g.to_string()),
        ),
        (
            "game.size",
            config.game.size.to_string(),
            o.size.map(|s| s.to_string()),
        ),
        (
            "game.komi",
            config.game.komi.to_string(),
            o.komi.map(|k| k.to_string()),
        ),
        (
            "run.seed",
            config.run.seed.to_string(),
            o.seed.map(|s| s.to_string()),
        ),
    ];
    for (key, run, requested) in fixed {
        if let Some(requested) = requested.filter(|r| *r != run) {
            return Err(RunDirError::Mismatch {
                path: root.to_owned(),
                key,
                run,
                requested,
            });
        }
    }
    Ok(())
}
