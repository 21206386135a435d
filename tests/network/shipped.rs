//! The inference net equals the plain eval-mode network on every shipped model (on the CPU
//! here; on a GPU in [`super::device`]).

use std::path::{Path, PathBuf};

use rzero_engine::Game;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::{InferenceNet, checkpoint};
use rzero_games::connect4::Connect4;
use rzero_games::go::Go;
use rzero_games::tictactoe::TicTacToe;

use super::common::{encode_all, random_positions};

/// Every directory under `dir` holding a `model.safetensors`.
fn model_dirs(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            model_dirs(&path, out);
        } else if path
            .file_name()
            .is_some_and(|n| n == checkpoint::WEIGHTS_FILE)
        {
            out.push(dir.to_path_buf());
        }
    }
}

/// Loads the model at `dir` for `G` (configured as its metadata says) on the CPU and on
/// `device`, and compares the inference net on `device`, on one and two threads, with the
/// unfolded network on the CPU on `n` positions.
fn check<G: Game>(dir: &Path, meta: &checkpoint::CheckpointMeta, device: &Device, n: usize) {
    let game = G::new(serde_json::from_value(meta.game_config.clone()).unwrap());
    let (net, _) = checkpoint::load(dir, &game, &meta.net, &Device::flex()).unwrap();
    let positions = random_positions(&game, n, 5);
    let inputs = encode_all(&positions, game.shape().len());
    let (want_p, want_v) = net.predict(&inputs, n);
    let (net, _) = checkpoint::load(dir, &game, &meta.net, device).unwrap();
    let fast = InferenceNet::from_net(&net, device);
    for threads in [1, 2] {
        let (p, v) = fast.predict_threads(&inputs, n, threads);
        let (dp, dv) = (worst(&p, &want_p), worst(&v, &want_v));
        assert!(
            dp < 1e-4 && dv < 1e-4,
            "{}: logits off by {dp}, values by {dv}",
            dir.display()
        );
    }
}

/// The largest difference between `got` and `want`, relative to `1 + |want|`.
pub fn worst(got: &[f32], want: &[f32]) -> f32 {
    assert_eq!(got.len(), want.len());
    got.iter()
        .zip(want)
        .map(|(x, y)| (x - y).abs() / (1.0 + y.abs()))
        .fold(0.0f32, f32::max)
}

/// [`check`] on every model under `arena/models`, on `n` positions each.
pub fn check_shipped_models(device: &Device, n: usize) {
    let mut dirs = Vec::new();
    model_dirs(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("arena/models"),
        &mut dirs,
    );
    assert!(dirs.len() >= 4, "found only {dirs:?}");
    for dir in &dirs {
        let meta = checkpoint::read_meta(dir).unwrap();
        match meta.game.as_str() {
            "tictactoe" => check::<TicTacToe>(dir, &meta, device, n),
            "connect4" => check::<Connect4>(dir, &meta, device, n),
            "go" => check::<Go>(dir, &meta, device, n),
            other => panic!("no test for a {other} model"),
        }
    }
}

#[test]
fn fast_inference_matches_the_plain_net_on_every_shipped_model() {
    check_shipped_models(&Device::flex(), 300);
}
