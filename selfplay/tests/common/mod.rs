//! Helpers shared by the integration tests.
#![allow(dead_code)] // The scale-out bench includes this module and uses only part of it.

use std::path::Path;

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::{Game, legal_mask};
use rzero_selfplay::replay::Sample;

/// Samples of every position of `games` uniformly random games: real encodings and legal masks,
/// a uniform policy over the legal moves, and the real outcome for the side to move.
pub fn random_samples<G: Game>(start: &G, games: usize, seed: u64) -> Vec<Sample> {
    let mut rng = SmallRng::seed_from_u64(seed);
    let mut buf = Vec::new();
    let mut samples = Vec::new();
    for id in 0..games {
        let mut game = start.clone();
        let mut positions = Vec::new();
        while let Some(action) = game.random_action(&mut rng, &mut buf) {
            positions.push(game.clone());
            game.play(action);
        }
        let status = game.status();
        for pos in positions {
            samples.push(sample_of(
                &pos,
                status.value_for(pos.to_move()).unwrap(),
                id as u64,
            ));
        }
    }
    samples
}

/// A sample of `game` with a uniform policy over its legal moves.
pub fn sample_of<G: Game>(game: &G, z: f32, game_id: u64) -> Sample {
    let mut planes = vec![0.0; game.shape().len()];
    game.encode(&mut planes);
    let mut mask = vec![false; game.num_actions()];
    legal_mask(game, &mut mask, &mut Vec::new());
    let legal = mask.iter().filter(|&&m| m).count() as f32;
    let policy = mask
        .iter()
        .map(|&m| if m { 1.0 / legal } else { 0.0 })
        .collect();
    Sample::new(&planes, &mask, policy, z, 0.0, game_id, game.ply() as u32)
}

/// A fresh temporary directory.
pub fn tempdir() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary directory")
}

/// Writes `text` to `dir/name` and returns the path.
pub fn write_file(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

/// A tiny tic-tac-toe run for the end-to-end tests: a one-block net, a few games of a few
/// simulations per iteration, a checkpoint and an evaluation after every iteration.
pub const TINY_TICTACTOE: &str = "\
[run]
iterations = 4
seed = 7
[search]
simulations = 16
cheap_simulations = 4
full_search_fraction = 0.75
leaves_per_batch = 2
[network]
blocks = 1
channels = 8
value_hidden = 16
[replay]
window_min = 500
window_max = 2000
window_growth = 200
[training]
batch_size = 32
checkpoint_every = 1
[selfplay]
games_per_iteration = 40
parallel_games = 8
threads = 2
[evaluation]
every = 1
games = 4
uct_simulations = 50
";
