//! Checkpoints: a directory with `model.safetensors` (weights and batch-norm statistics),
//! `meta.json` (what the weights are for) and optionally `optimizer.bpk` (optimizer state for an
//! exact resume).
//!
//! A checkpoint is written into a temporary sibling directory, synced, and renamed into place, so
//! a crash never leaves a half-written checkpoint under the real name. `meta.json` records a hash
//! of the weights file, so truncation or corruption is reported instead of loaded.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use burn::module::Module;
use burn::optim::ModuleOptimizer;
use burn::store::{ModuleSnapshot, SafetensorsStore};
use burn::tensor::{Device, Tensor};
use serde::{Deserialize, Serialize};

use super::config::{NetConfig, NetSize};
use super::error::NetError;
use super::model::Net;
use super::train::{TrainConfig, Trainer};
use crate::game::Game;
use crate::hash::fnv1a64;

/// Weights file name inside a checkpoint directory.
pub const WEIGHTS_FILE: &str = "model.safetensors";
/// Metadata file name inside a checkpoint directory.
pub const META_FILE: &str = "meta.json";
/// Optimizer state file name (Burn's burnpack format) inside a checkpoint directory.
pub const OPTIMIZER_FILE: &str = "optimizer.bpk";

/// What a checkpoint is: the game and its configuration, the architecture, where training was.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CheckpointMeta {
    /// [`Game::NAME`] of the game the network plays.
    pub game: String,
    /// The game's configuration, as JSON.
    pub game_config: serde_json::Value,
    /// The network architecture.
    pub net: NetConfig,
    /// Optimisation steps taken.
    pub step: u64,
    /// Training iteration (generation) that produced it.
    pub iteration: u64,
    /// Version of rzero that wrote it.
    pub rzero_version: String,
    /// Hash of the run configuration that produced it ([`config_hash`]).
    pub config_hash: String,
    /// FNV-1a hash of `model.safetensors` (hex), checked on load.
    pub weights_hash: String,
}

impl CheckpointMeta {
    /// Metadata for a network of `net` playing `game`, at `step` / `iteration`, produced by a
    /// run whose configuration hashes to `config_hash`. The weights hash is filled in on save.
    pub fn new<G: Game>(
        game: &G,
        net: NetConfig,
        step: u64,
        iteration: u64,
        config_hash: String,
    ) -> CheckpointMeta {
        CheckpointMeta {
            game: G::NAME.to_string(),
            game_config: serde_json::to_value(game.config()).unwrap_or(serde_json::Value::Null),
            net,
            step,
            iteration,
            rzero_version: env!("CARGO_PKG_VERSION").to_string(),
            config_hash,
            weights_hash: String::new(),
        }
    }
}

/// A stable hash of any serialisable configuration, as 16 hex digits: FNV-1a of its JSON form
/// with object keys sorted, so field order does not matter.
pub fn config_hash<T: Serialize>(config: &T) -> String {
    // serde_json's Value keeps object keys sorted, which makes the text canonical.
    let text = serde_json::to_value(config)
        .map(|v| v.to_string())
        .unwrap_or_default();
    format!("{:016x}", fnv1a64(text.as_bytes()))
}

/// Saves `net` (and `optimizer`, if given) as a checkpoint directory at `dir`, replacing any
/// previous one only once the new one is complete on disk.
pub fn save(
    dir: &Path,
    net: &Net,
    meta: &CheckpointMeta,
    optimizer: Option<&ModuleOptimizer>,
) -> Result<(), NetError> {
    // Burn's default header metadata is three keys from a hash map, written in another order
    // each time: with one key a checkpoint's bytes depend on its tensors alone.
    let mut store = SafetensorsStore::from_bytes(None)
        .clear_metadata()
        .metadata("format", "safetensors");
    // `valid` merges pending batch-norm statistics, which a plain visit of a training net misses.
    net.valid()
        .save_into(&mut store)
        .map_err(|e| serialise("weights", e))?;
    let weights = store.get_bytes().map_err(|e| serialise("weights", e))?;
    let mut meta = meta.clone();
    meta.weights_hash = format!("{:016x}", fnv1a64(&weights));
    let meta_json =
        serde_json::to_vec_pretty(&meta).map_err(|e| serialise("checkpoint metadata", e))?;
    let optimizer = optimizer
        .map(|o| o.into_bytes())
        .transpose()
        .map_err(|e| serialise("optimizer state", e))?;
    let mut files: Vec<(&str, &[u8])> = vec![(WEIGHTS_FILE, &weights), (META_FILE, &meta_json)];
    if let Some(bytes) = &optimizer {
        files.push((OPTIMIZER_FILE, bytes));
    }
    write_dir_atomically(dir, &files).map_err(io("write checkpoint", dir))
}

fn serialise(what: &'static str, why: impl std::fmt::Display) -> NetError {
    NetError::Serialise {
        what,
        why: why.to_string(),
    }
}

/// Wraps an I/O error on `path` while doing `what`.
fn io(what: &'static str, path: &Path) -> impl FnOnce(std::io::Error) -> NetError {
    let path = path.to_owned();
    move |source| NetError::Io {
        what,
        path,
        source: source.into(),
    }
}

/// Marks `path` (a file of kind `what`) corrupt for a reason.
fn corrupt(what: &'static str, path: &Path) -> impl Fn(String) -> NetError {
    let path = path.to_owned();
    move |why| NetError::Corrupt {
        what,
        path: path.clone(),
        why,
    }
}

/// Reads a checkpoint's metadata.
pub fn read_meta(dir: &Path) -> Result<CheckpointMeta, NetError> {
    let path = dir.join(META_FILE);
    let text = fs::read(&path).map_err(io("read checkpoint", &path))?;
    serde_json::from_slice(&text).map_err(|e| corrupt("checkpoint metadata", &path)(e.to_string()))
}

/// Loads the checkpoint at `dir` onto `device` (no autodiff), checking that it was made for
/// `game`'s name and configuration and for the architecture `expected`.
pub fn load<G: Game>(
    dir: &Path,
    game: &G,
    expected: &NetConfig,
    device: &Device,
) -> Result<(Net, CheckpointMeta), NetError> {
    let meta = read_meta(dir)?;
    check_meta(&meta, game, expected)?;
    let net = load_weights(dir, &meta, device)?;
    Ok((net, meta))
}

/// Resumes training from the checkpoint at `dir` (see [`load`] for the checks) on `device`,
/// with its optimizer state when it has one. A checkpoint written on any device resumes on any
/// other: its files hold host data only.
pub fn resume<G: Game>(
    dir: &Path,
    game: &G,
    expected: &NetConfig,
    config: TrainConfig,
    device: &Device,
) -> Result<(Trainer, CheckpointMeta), NetError> {
    let (net, meta) = load(dir, game, expected, device)?;
    let path = dir.join(OPTIMIZER_FILE);
    let corrupt = corrupt("optimizer state", &path);
    let optim = match fs::read(&path) {
        Ok(bytes) => {
            check_optimizer_state(&bytes).map_err(&corrupt)?;
            Some(
                config
                    .build_optimizer()
                    .from_bytes(burn::tensor::Bytes::from_bytes_vec(bytes))
                    .map_err(|e| corrupt(e.to_string()))?,
            )
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => None,
        Err(e) => return Err(io("read", &path)(e)),
    };
    let trainer = Trainer::from_parts(net, config, optim, meta.step)?;
    Ok((trainer, meta))
}

/// Refuses optimizer state that Burn's loader panics on (a tensor without a parameter id) or
/// would misread (bytes that do not fill the tensor's shape).
fn check_optimizer_state(bytes: &[u8]) -> Result<(), String> {
    use burn::store::burn_pack::{Bytes, DType, Reader};
    let tensors = Reader::from_bytes(Bytes::from_bytes_vec(bytes.to_vec()))
        .and_then(Reader::into_tensors)
        .map_err(|e| e.to_string())?;
    for t in tensors {
        if t.param_id.is_none() {
            return Err(format!("tensor {} has no parameter id", t.name));
        }
        let want = t
            .shape
            .iter()
            .try_fold(t.dtype.size(), |n, &d| n.checked_mul(d));
        if !matches!(t.dtype, DType::QFloat(_)) && want != Some(t.byte_len()) {
            return Err(format!(
                "tensor {} has {} bytes for its shape",
                t.name,
                t.byte_len()
            ));
        }
    }
    Ok(())
}

/// The game configuration a checkpoint was trained under; an error for another game's
/// checkpoint, or one whose configuration this game cannot read back exactly.
pub fn trained_config<G: Game>(meta: &CheckpointMeta) -> Result<G::Config, NetError> {
    if meta.game != G::NAME {
        return Err(NetError::Mismatch(format!(
            "checkpoint is for {}, not {}",
            meta.game,
            G::NAME
        )));
    }
    let stored: G::Config = serde_json::from_value(meta.game_config.clone()).map_err(|e| {
        NetError::Mismatch(format!(
            "checkpoint's {} config {} is unreadable: {e}",
            meta.game, meta.game_config
        ))
    })?;
    // A stored config that does not serialize back to itself has fields this game lacks.
    if serde_json::to_value(&stored).ok().as_ref() != Some(&meta.game_config) {
        return Err(NetError::Mismatch(format!(
            "checkpoint is for {} with config {}, which this build does not know",
            meta.game, meta.game_config
        )));
    }
    Ok(stored)
}

/// Fails with one line naming the first mismatch between a checkpoint and what is asked for.
pub fn check_meta<G: Game>(
    meta: &CheckpointMeta,
    game: &G,
    expected: &NetConfig,
) -> Result<(), NetError> {
    let stored = trained_config::<G>(meta)?;
    if G::network_key(&stored) != G::network_key(game.config()) {
        let config = serde_json::to_value(game.config()).unwrap_or(serde_json::Value::Null);
        return Err(NetError::Mismatch(format!(
            "checkpoint is for {} with config {}, not {}",
            meta.game, meta.game_config, config
        )));
    }
    check_architecture(&meta.net, expected)
}

/// Fails with one line naming how the architectures `found` and `expected` differ.
pub fn check_architecture(found: &NetConfig, expected: &NetConfig) -> Result<(), NetError> {
    let (f, e) = (&found.size, &expected.size);
    let message = if (f.blocks, f.channels) != (e.blocks, e.channels) {
        format!(
            "checkpoint has {} blocks x {} channels, config asks for {} x {}",
            f.blocks, f.channels, e.blocks, e.channels
        )
    } else if (f.ownership, f.score) != (e.ownership, e.score) {
        let heads = |s: &NetSize| match (s.ownership, s.score) {
            (false, false) => "no auxiliary heads",
            (true, false) => "an ownership head",
            (false, true) => "a score head",
            (true, true) => "ownership and score heads",
        };
        format!("checkpoint has {}, config asks for {}", heads(f), heads(e))
    } else if f != e {
        format!(
            "checkpoint has heads (policy {} ch, value {} ch, {} hidden), config asks for ({}, {}, {})",
            f.policy_channels,
            f.value_channels,
            f.value_hidden,
            e.policy_channels,
            e.value_channels,
            e.value_hidden
        )
    } else if found != expected {
        format!(
            "checkpoint takes {:?} inputs and {} actions, the game has {:?} and {}",
            found.input, found.num_actions, expected.input, expected.num_actions
        )
    } else {
        return Ok(());
    };
    Err(NetError::Mismatch(message))
}

fn load_weights(dir: &Path, meta: &CheckpointMeta, device: &Device) -> Result<Net, NetError> {
    let path = dir.join(WEIGHTS_FILE);
    let corrupt = corrupt("weights file", &path);
    let bytes = fs::read(&path).map_err(io("read weights file", &path))?;
    let hash = format!("{:016x}", fnv1a64(&bytes));
    if hash != meta.weights_hash {
        return Err(corrupt(format!(
            "hash {hash} does not match {} in {META_FILE} ({} bytes)",
            meta.weights_hash,
            bytes.len()
        )));
    }
    meta.net.validate().map_err(&corrupt)?;
    // The seed is irrelevant: every tensor is overwritten by the file.
    let mut net = Net::new(&meta.net, 0, device);
    // Partial: a missing tensor comes back in `result` (one line below), not as a long summary.
    let mut store = SafetensorsStore::from_bytes(Some(bytes)).allow_partial(true);
    let result = net
        .load_from(&mut store)
        .map_err(|e| corrupt(e.to_string()))?;
    if !result.errors.is_empty() || !result.missing.is_empty() {
        let first = result.errors.first().map(|e| e.to_string()).or_else(|| {
            result
                .missing
                .first()
                .map(|(m, _)| format!("missing tensor {m}"))
        });
        return Err(corrupt(first.unwrap_or_default()));
    }
    check_finite(&net).map_err(corrupt)?;
    Ok(net.with_stable_ids())
}

/// Fails if any weight is NaN or infinite.
fn check_finite(net: &Net) -> Result<(), String> {
    struct Finite(bool);
    impl burn::module::ModuleVisitor for Finite {
        fn visit_float<const D: usize>(&mut self, param: &burn::module::Param<Tensor<D>>) {
            let sum = param.val().abs().sum().into_scalar::<f32>();
            self.0 &= sum.is_finite();
        }
    }
    let mut v = Finite(true);
    net.visit(&mut v);
    if v.0 {
        Ok(())
    } else {
        Err("weights contain NaN or infinity".into())
    }
}

/// Writes `files` into a fresh temporary directory beside `dir`, syncs them, and renames the
/// directory to `dir` (moving an existing `dir` aside first and deleting it after).
fn write_dir_atomically(dir: &Path, files: &[(&str, &[u8])]) -> std::io::Result<()> {
    let parent = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&parent)?;
    let name = dir
        .file_name()
        .ok_or_else(|| std::io::Error::other("checkpoint path has no directory name"))?
        .to_string_lossy()
        .into_owned();
    let unique = format!("{}-{}", std::process::id(), nanos());
    let tmp = parent.join(format!(".{name}.tmp-{unique}"));
    let written = write_files(&tmp, files).and_then(|()| {
        let old = parent.join(format!(".{name}.old-{unique}"));
        let replacing = dir.exists();
        if replacing {
            fs::rename(dir, &old)?;
        }
        if let Err(e) = fs::rename(&tmp, dir) {
            if replacing {
                let _ = fs::rename(&old, dir);
            }
            return Err(e);
        }
        sync_dir(&parent)?;
        if replacing {
            fs::remove_dir_all(&old)?;
        }
        Ok(())
    });
    if written.is_err() {
        let _ = fs::remove_dir_all(&tmp);
    }
    written
}

fn write_files(tmp: &Path, files: &[(&str, &[u8])]) -> std::io::Result<()> {
    fs::create_dir(tmp)?;
    for (name, bytes) in files {
        let mut f = fs::File::create(tmp.join(name))?;
        f.write_all(bytes)?;
        f.sync_all()?;
    }
    sync_dir(tmp)
}

fn sync_dir(dir: &Path) -> std::io::Result<()> {
    fs::File::open(dir)?.sync_all()
}

fn nanos() -> u128 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos())
}

impl Trainer {
    /// Saves the network, its optimizer state and metadata for `game` at `dir`, recording
    /// `iteration` and the producing run's `config_hash`.
    pub fn save_checkpoint<G: Game>(
        &self,
        dir: &Path,
        game: &G,
        iteration: u64,
        config_hash: String,
    ) -> Result<(), NetError> {
        let meta = CheckpointMeta::new(
            game,
            self.net().config,
            self.steps(),
            iteration,
            config_hash,
        );
        save(dir, self.net(), &meta, Some(self.optimizer()))
    }
}
