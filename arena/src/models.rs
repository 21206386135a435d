//! Networks shipped inside the binaries, and the default opponent of `play`.
//!
//! Each model's directory also holds its training config, metrics and model card. To add one:
//! copy its checkpoint directory (`meta.json` and `model.safetensors`) to `arena/models/NAME/`
//! and add `shipped!("GAME", BOARD_SIZE, "NAME", "AZ_OPTIONS")` to [`MODELS`], strongest first
//! for its game.
//!
//! At run time the files are unpacked once into the temporary directory and loaded like any
//! checkpoint, with the same game and weight-hash checks.

use std::path::PathBuf;

use rzero_engine::hash::fnv1a64;
use rzero_engine::network::checkpoint::{META_FILE, WEIGHTS_FILE};

use crate::games::GameChoice;

/// Why a shipped model could not be written out.
#[derive(Debug, thiserror::Error)]
#[error("cannot unpack model {name}: {source}")]
pub struct UnpackError {
    /// The model's name.
    pub name: &'static str,
    /// Why.
    pub source: std::io::Error,
}

/// A checkpoint compiled into the binary.
#[derive(Clone, Copy, Debug)]
pub struct ShippedModel {
    /// The game it plays (`Game::NAME`).
    pub game: &'static str,
    /// The board it plays on ([`GameChoice::size`]): the Go board side, fixed for the others.
    pub size: usize,
    /// A short name, unique in the registry.
    pub name: &'static str,
    /// The checkpoint's `meta.json`.
    pub meta: &'static [u8],
    /// The checkpoint's `model.safetensors`.
    pub weights: &'static [u8],
    /// The `az` options it plays with (`sims=400`).
    pub options: &'static str,
}

impl ShippedModel {
    /// The komi it was trained and measured at (`game_config.komi` in its `meta.json`); `None`
    /// for games without komi.
    pub fn komi(&self) -> Option<f32> {
        let meta: serde_json::Value = serde_json::from_slice(self.meta).ok()?;
        Some(meta["game_config"]["komi"].as_f64()? as f32)
    }
}

/// The model whose checkpoint is `arena/models/$dir/`, compiled in.
macro_rules! shipped {
    ($game:literal, $size:literal, $dir:literal, $options:literal) => {
        ShippedModel {
            game: $game,
            size: $size,
            name: $dir,
            meta: include_bytes!(concat!("../models/", $dir, "/meta.json")),
            weights: include_bytes!(concat!("../models/", $dir, "/model.safetensors")),
            options: $options,
        }
    };
}

/// The shipped models, strongest first within each game.
pub const MODELS: &[ShippedModel] = &[
    shipped!("tictactoe", 3, "tictactoe", "sims=400"),
    // c4l. Averaging over the mirror: c4g scored 98.0% instead of 90.5% with it against 10x UCT
    // at 400 sims; c4l's one opening hole closes from about 1,600 sims on (README).
    shipped!("connect4", 7, "connect4", "sims=10000,sym=average"),
    shipped!("go", 7, "go7", "sims=3200"),
    shipped!("go", 9, "go9", "sims=3200"),
];

/// Rollout UCT simulations for about a second per move on one core, by game, for when no
/// model ships (the measurement: docs/performance.md, "Figures behind the defaults").
const MCTS_FALLBACK: [(&str, u32); 2] = [("connect4", 500_000), ("go", 40_000)];

/// The strongest shipped model for `game` on its board.
pub fn strongest(game: &GameChoice) -> Option<&'static ShippedModel> {
    MODELS
        .iter()
        .find(|m| m.game == game.name() && m.size == game.size())
}

/// Writes `model`'s files into a directory of the temporary folder (once per weights hash)
/// and returns it.
pub fn unpack(model: &ShippedModel) -> Result<PathBuf, UnpackError> {
    let hash = fnv1a64(model.weights);
    let dir = std::env::temp_dir().join(format!("rzero-model-{}-{hash:016x}", model.name));
    let fail = |source| UnpackError {
        name: model.name,
        source,
    };
    std::fs::create_dir_all(&dir).map_err(fail)?;
    for (file, bytes) in [(META_FILE, model.meta), (WEIGHTS_FILE, model.weights)] {
        let path = dir.join(file);
        // Another process may have unpacked it already; a damaged copy is replaced.
        if std::fs::read(&path).ok().as_deref() != Some(bytes) {
            rzero_engine::atomic::write(&path, bytes).map_err(fail)?;
        }
    }
    Ok(dir)
}

/// The spec of the strongest player `play` offers for `game`: the strongest shipped model, else
/// perfect play where it is instant (tic-tac-toe), else rollout UCT at about a second a move.
pub fn default_player(game: &GameChoice) -> Result<String, UnpackError> {
    if let Some(model) = strongest(game) {
        let dir = unpack(model)?;
        return Ok(format!("az:{}:{}", dir.display(), model.options));
    }
    if matches!(game, GameChoice::TicTacToe) {
        return Ok("solver".into());
    }
    let sims = MCTS_FALLBACK
        .iter()
        .find(|(g, _)| *g == game.name())
        .map_or(10_000, |&(_, s)| s);
    Ok(format!("mcts:sims={sims}"))
}
