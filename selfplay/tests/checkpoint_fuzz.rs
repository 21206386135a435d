//! Checkpoints fed arbitrary and damaged bytes as `meta.json`, `model.safetensors` and
//! `optimizer.bpk`: loading them (as players do) and resuming from them (as a run does) fails with
//! one line or works, never panics, and leaves every file as it was.
//!
//! Damaged weights get a matching hash in `meta.json`, so the safetensors reader itself sees the
//! damage. `meta.json` is damaged only where loading checks its architecture against the game's:
//! a damaged architecture that is trusted (as `az:` players trust it) could ask for any amount of
//! memory.
//!
//! Run with `cargo test --release -p rzero-selfplay --test integration checkpoint_fuzz::`.

use std::sync::OnceLock;

use proptest::prelude::*;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::network::checkpoint::{
    self, CheckpointMeta, META_FILE, OPTIMIZER_FILE, WEIGHTS_FILE,
};
use rzero_engine::network::{Batch, NetConfig, NetSize, TrainConfig, Trainer};
use rzero_games::tictactoe::TicTacToe;

use crate::fuzz::{damaged, noise, snapshot};

/// A checkpoint's three files, saved after one training step so the optimizer has state.
struct Files {
    meta: Vec<u8>,
    weights: Vec<u8>,
    optimizer: Vec<u8>,
}

fn config() -> NetConfig {
    NetConfig::for_game(&TicTacToe::default(), NetSize::new(1, 4))
}

/// The files of one checkpoint, made once.
fn real_files() -> &'static Files {
    static FILES: OnceLock<Files> = OnceLock::new();
    FILES.get_or_init(make_files)
}

/// One training position: the empty board, a uniform policy, a draw.
fn batch() -> Batch {
    Batch {
        inputs: vec![0.0; 18],
        policy: vec![1.0 / 9.0; 9],
        value: vec![0.0],
        mask: vec![true; 9],
        ..Batch::default()
    }
}

fn make_files() -> Files {
    let game = TicTacToe::default();
    let config = config();
    let mut trainer = Trainer::new(config, TrainConfig::default(), 3).unwrap();
    trainer.step(&batch()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("ckpt");
    trainer
        .save_checkpoint(&path, &game, 1, "x".into())
        .unwrap();
    let read = |name: &str| std::fs::read(path.join(name)).unwrap();
    Files {
        meta: read(META_FILE),
        weights: read(WEIGHTS_FILE),
        optimizer: read(OPTIMIZER_FILE),
    }
}

/// A file damaged, or replaced by arbitrary bytes.
fn damaged_or_noise(bytes: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    prop_oneof![3 => damaged(bytes), 1 => noise(300)]
}

/// `meta` with its weights hash set to match `weights`.
fn meta_for(meta: &[u8], weights: &[u8]) -> Vec<u8> {
    let mut meta: CheckpointMeta = serde_json::from_slice(meta).unwrap();
    meta.weights_hash = format!("{:016x}", rzero_engine::hash::fnv1a64(weights));
    serde_json::to_vec(&meta).unwrap()
}

/// Writes the three files into a checkpoint directory, loads and resumes it (and trains a step
/// on what resumed), and checks that any error is one line and that nothing changed on disk.
fn load_all(meta: &[u8], weights: &[u8], optimizer: &[u8]) -> Result<(), TestCaseError> {
    let (game, config) = (TicTacToe::default(), config());
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("ckpt");
    std::fs::create_dir(&dir).unwrap();
    for (name, bytes) in [
        (META_FILE, meta),
        (WEIGHTS_FILE, weights),
        (OPTIMIZER_FILE, optimizer),
    ] {
        std::fs::write(dir.join(name), bytes).unwrap();
    }
    let before = snapshot(root.path());
    let resumed = checkpoint::resume(
        &dir,
        &game,
        &config,
        TrainConfig::default(),
        &Device::flex(),
    );
    let errors = [
        checkpoint::read_meta(&dir).err(),
        checkpoint::load(&dir, &game, &config, &Device::flex()).err(),
        resumed.as_ref().err().cloned(),
    ];
    for e in errors.into_iter().flatten() {
        prop_assert!(!e.to_string().contains('\n'), "{}", e);
    }
    if let Ok((mut trainer, _)) = resumed {
        let _ = trainer.step(&batch());
    }
    prop_assert_eq!(snapshot(root.path()), before);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn damaged_metadata_fails_or_loads(meta in damaged_or_noise(real_files().meta.clone())) {
        let real = real_files();
        load_all(&meta, &real.weights, &real.optimizer)?;
    }

    #[test]
    fn damaged_weights_fail_or_load(weights in damaged_or_noise(real_files().weights.clone())) {
        let real = real_files();
        load_all(&meta_for(&real.meta, &weights), &weights, &real.optimizer)?;
    }

    #[test]
    fn damaged_optimizer_state_fails_or_resumes(optimizer in damaged_or_noise(real_files().optimizer.clone())) {
        let real = real_files();
        load_all(&real.meta, &real.weights, &optimizer)?;
    }
}

/// Writes `optimizer` beside the real weights and metadata and returns the resume error.
fn resume_error(meta: &[u8], weights: &[u8], optimizer: &[u8]) -> String {
    let root = tempfile::tempdir().unwrap();
    for (name, bytes) in [
        (META_FILE, meta),
        (WEIGHTS_FILE, weights),
        (OPTIMIZER_FILE, optimizer),
    ] {
        std::fs::write(root.path().join(name), bytes).unwrap();
    }
    let game = TicTacToe::default();
    match checkpoint::resume(
        root.path(),
        &game,
        &config(),
        TrainConfig::default(),
        &Device::flex(),
    ) {
        Ok(_) => panic!("resuming should fail"),
        Err(e) => e.to_string(),
    }
}

/// Found by the properties above: Burn panicked on optimizer state whose tensor had lost its
/// parameter id.
#[test]
fn optimizer_state_without_parameter_ids_is_refused() {
    use rzero_engine::network::burn::store::burn_pack::{Bytes, DType, Tensor, Writer};
    let bytes = Bytes::from_bytes_vec(vec![0; 8]);
    let tensor = Tensor::new("0.moment_1".into(), DType::F32, [2], None, bytes);
    let pack = Writer::new(vec![tensor]).into_bytes().unwrap().to_vec();
    let real = real_files();
    let e = resume_error(&real.meta, &real.weights, &pack);
    assert!(e.ends_with("tensor 0.moment_1 has no parameter id"), "{e}");
}

/// Found by the properties above: a renamed tensor gave Burn's many-line loading summary.
#[test]
fn a_missing_tensor_is_named_in_one_line() {
    let real = real_files();
    let name = b"value_conv.bn.running_var";
    let at = real.weights.windows(name.len()).position(|w| w == name);
    let mut weights = real.weights.clone();
    weights[at.unwrap()] = b' ';
    let e = resume_error(&meta_for(&real.meta, &weights), &weights, &real.optimizer);
    assert!(
        e.ends_with("missing tensor value_conv.bn.running_var"),
        "{e}"
    );
}
