//! Checkpoints: bit-identical round trips, exact resume, and one-line errors for mismatches and
//! damaged files.

use std::fs;
use std::path::Path;

use rzero_engine::Game;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::{self, CheckpointMeta, META_FILE, WEIGHTS_FILE};
use rzero_engine::network::{
    Batch, InferenceNet, NetConfig, NetSize, OptimizerKind, TrainConfig, Trainer, config_hash,
};
use rzero_games::tictactoe::TicTacToe;

use super::common::{Scratch, batch_of, encode_all, random_positions};

fn setup() -> (TicTacToe, NetConfig, Batch, Vec<TicTacToe>) {
    let game = TicTacToe::default();
    let config = NetConfig::for_game(&game, NetSize::new(2, 16));
    let positions = random_positions(&game, 32, 5);
    let values: Vec<f32> = (0..32).map(|i| ((i % 3) as f32 - 1.0) * 0.5).collect();
    let batch = batch_of(&positions, &values, &config);
    (game, config, batch, positions)
}

fn outputs(net: &InferenceNet, positions: &[TicTacToe]) -> (Vec<f32>, Vec<f32>) {
    net.predict(&encode_all(positions, 18), positions.len())
}

fn load_error(dir: &Path, game: &TicTacToe, config: &NetConfig) -> String {
    match checkpoint::load(dir, game, config, &Device::flex()) {
        Ok(_) => panic!("loading {} should fail", dir.display()),
        Err(e) => e.to_string(),
    }
}

#[test]
fn save_load_round_trip_is_bit_identical_and_replaces_older() {
    let (game, config, batch, positions) = setup();
    let scratch = Scratch::new("round-trip");
    let dir = scratch.join("ckpt");
    let mut trainer = Trainer::new(config, TrainConfig::default(), 9).unwrap();
    trainer
        .save_checkpoint(&dir, &game, 0, "first".into())
        .unwrap();
    for _ in 0..3 {
        trainer.step(&batch).unwrap();
    }
    let hash = config_hash(&TrainConfig::default());
    trainer
        .save_checkpoint(&dir, &game, 4, hash.clone())
        .unwrap();

    let (net, meta) = checkpoint::load(&dir, &game, &config, &Device::flex()).unwrap();
    assert_eq!((meta.step, meta.iteration), (3, 4));
    assert_eq!((meta.game.as_str(), meta.config_hash), ("tictactoe", hash));
    assert_eq!(meta.rzero_version, env!("CARGO_PKG_VERSION"));
    let loaded = InferenceNet::from_net(&net, &Device::flex());
    assert_eq!(
        outputs(&loaded, &positions),
        outputs(&trainer.network(), &positions)
    );
    // Only the checkpoint itself is left beside it: no temporary or old directories.
    let siblings = fs::read_dir(&scratch.0).unwrap().count();
    assert_eq!(siblings, 1);
}

#[test]
fn resume_continues_exactly() {
    let (game, config, batch, _) = setup();
    let scratch = Scratch::new("resume");
    let dir = scratch.join("ckpt");
    for optimizer in [
        TrainConfig::default().optimizer,
        OptimizerKind::Sgd {
            momentum: 0.9,
            nesterov: true,
        },
    ] {
        let train = TrainConfig {
            optimizer,
            ..TrainConfig::default()
        };
        let mut a = Trainer::new(config, train, 2).unwrap();
        for _ in 0..2 {
            a.step(&batch).unwrap();
        }
        a.save_checkpoint(&dir, &game, 1, String::new()).unwrap();
        let (mut b, meta) =
            checkpoint::resume(&dir, &game, &config, train, &Device::flex()).unwrap();
        assert_eq!((meta.step, b.steps()), (2, 2));
        for _ in 0..3 {
            assert_eq!(
                a.step(&batch).unwrap(),
                b.step(&batch).unwrap(),
                "{optimizer:?}"
            );
        }
    }
}

#[test]
fn mismatched_checkpoints_fail_with_one_clear_line() {
    let (game, config, _, _) = setup();
    let scratch = Scratch::new("mismatch");
    let dir = scratch.join("ckpt");
    let trainer = Trainer::new(config, TrainConfig::default(), 1).unwrap();
    trainer
        .save_checkpoint(&dir, &game, 0, String::new())
        .unwrap();

    let bigger = NetConfig::for_game(&game, NetSize::new(3, 32));
    assert_eq!(
        load_error(&dir, &game, &bigger),
        "checkpoint has 2 blocks x 16 channels, config asks for 3 x 32"
    );
    let mut wide_head = config;
    wide_head.size.value_hidden = 32;
    assert!(load_error(&dir, &game, &wide_head).starts_with("checkpoint has heads"));

    // A checkpoint written for another game (its metadata says so).
    let mut meta: CheckpointMeta = checkpoint::read_meta(&dir).unwrap();
    meta.game = "connect4".into();
    fs::write(dir.join(META_FILE), serde_json::to_vec(&meta).unwrap()).unwrap();
    assert_eq!(
        load_error(&dir, &game, &config),
        "checkpoint is for connect4, not tictactoe"
    );
    meta.game = "tictactoe".into();
    meta.game_config = serde_json::json!({"size": 4});
    fs::write(dir.join(META_FILE), serde_json::to_vec(&meta).unwrap()).unwrap();
    assert_eq!(
        load_error(&dir, &game, &config),
        r#"checkpoint is for tictactoe with config {"size":4}, which this build does not know"#
    );
}

#[test]
fn damaged_files_fail_with_one_clear_line() {
    let (game, config, _, _) = setup();
    let scratch = Scratch::new("damaged");
    let dir = scratch.join("ckpt");
    let missing = scratch.join("nothing-here");
    assert!(load_error(&missing, &game, &config).starts_with("cannot read checkpoint"));

    let trainer = Trainer::new(config, TrainConfig::default(), 1).unwrap();
    trainer
        .save_checkpoint(&dir, &game, 0, String::new())
        .unwrap();
    let weights = fs::read(dir.join(WEIGHTS_FILE)).unwrap();
    let meta_text = fs::read(dir.join(META_FILE)).unwrap();
    let one_line = |e: &str| !e.contains('\n');

    // Truncated, and one flipped byte: caught by the recorded hash.
    fs::write(dir.join(WEIGHTS_FILE), &weights[..weights.len() / 2]).unwrap();
    let e = load_error(&dir, &game, &config);
    assert!(e.starts_with("corrupt weights file") && one_line(&e), "{e}");
    let mut flipped = weights.clone();
    let last = flipped.len() - 1;
    flipped[last] ^= 0x40;
    fs::write(dir.join(WEIGHTS_FILE), &flipped).unwrap();
    assert!(load_error(&dir, &game, &config).starts_with("corrupt weights file"));

    // Damage the hash cannot see (the metadata was rewritten to match): the parser reports it.
    for bad in [
        &weights[..weights.len() / 2],
        &weights[..7],
        &b"not a safetensors file"[..],
    ] {
        fs::write(dir.join(WEIGHTS_FILE), bad).unwrap();
        let mut meta: CheckpointMeta = serde_json::from_slice(&meta_text).unwrap();
        meta.weights_hash = format!("{:016x}", rzero_engine::hash::fnv1a64(bad));
        fs::write(dir.join(META_FILE), serde_json::to_vec(&meta).unwrap()).unwrap();
        let e = load_error(&dir, &game, &config);
        assert!(e.starts_with("corrupt weights file") && one_line(&e), "{e}");
    }

    fs::write(dir.join(META_FILE), b"{ not json").unwrap();
    assert!(load_error(&dir, &game, &config).starts_with("corrupt checkpoint metadata"));
    assert_eq!(TicTacToe::NAME, "tictactoe");
}
