//! The learner's local copy of a run and the store: uploading what the training loop writes
//! ([`Mirror`]) and fetching a run to resume it elsewhere ([`fetch_run`]).

use std::path::{Path, PathBuf};
use std::sync::Arc;

use rzero_engine::run::{RunDir, RunState};

use super::ingest::sources_path;
use super::key_of;
use super::lease::Lease;
use crate::error::Error;
use crate::replay::read_header;
use crate::store::Store;
use crate::training_loop::{Publish, Written};

/// Uploads a learner's run files to its store as they are written; `state.json` goes last, so
/// the store always describes a complete checkpoint. Every upload first checks that the lease
/// is still held.
pub struct Mirror {
    /// The store.
    pub store: Arc<Store>,
    /// The learner's lease.
    pub lease: Lease,
}

impl Publish for Mirror {
    fn publish(&mut self, run: &RunDir, what: Written) -> Result<(), Error> {
        self.lease.check()?;
        let store = &self.store;
        let files = match what {
            Written::Chunk(i) => vec![sources_path(run, i), run.chunk_path(i)],
            Written::Metrics => vec![run.metrics_jsonl(), run.metrics_csv()],
            Written::Checkpoint(i) => {
                let mut files = files_in(&run.checkpoint_dir(i))?;
                files.extend([run.latest_path(), run.state_path()]);
                files
            }
        };
        for path in files {
            upload(store, run.root(), &path)?;
        }
        Ok(())
    }

    fn checkpoint_every_iteration(&self) -> bool {
        true
    }
}

/// Uploads the file `path` of the run in `root` (nothing when it does not exist).
pub fn upload(store: &Store, root: &Path, path: &Path) -> Result<(), Error> {
    let bytes = match std::fs::read(path) {
        Ok(bytes) => bytes,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(source) => {
            let path = path.to_owned();
            return Err(Error::Io { path, source });
        }
    };
    Ok(store.put(&key_of(root, path), bytes)?)
}

fn files_in(dir: &Path) -> Result<Vec<PathBuf>, Error> {
    let io = |source| Error::Io {
        path: dir.to_owned(),
        source,
    };
    let mut files = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(io)? {
        let path = entry.map_err(io)?.path();
        if path.is_file() {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Copies the run in `store`, whose `state.json` holds `state_bytes`, into the empty folder
/// `root`: its configuration, state, latest checkpoint, metrics, every iteration's sources and
/// the newest chunks up to the replay window's size.
pub fn fetch_run(store: &Store, root: &Path, state_bytes: Vec<u8>) -> Result<(), Error> {
    let state: RunState = serde_json::from_slice(&state_bytes)
        .map_err(|e| Error::Role(format!("{}/state.json: {e}", store.url())))?;
    let run_files = ["config.toml", "latest", "metrics.jsonl", "metrics.csv"];
    for name in run_files {
        fetch(store, root, name)?;
    }
    if let Some(name) = &state.checkpoint {
        let dir = format!("checkpoints/{name}");
        for file in store.list(&dir)? {
            fetch(store, root, &format!("{dir}/{file}"))?;
        }
    }
    let replay = store.list("replay")?;
    let mut chunks = Vec::new();
    for name in &replay {
        if name.ends_with(".sources") {
            fetch(store, root, &format!("replay/{name}"))?;
        } else if let Some(i) = chunk_iteration(name).filter(|&i| i < state.iteration) {
            chunks.push((i, name));
        }
    }
    chunks.sort_by_key(|&(i, _)| std::cmp::Reverse(i));
    write_file(&root.join("state.json"), &state_bytes)?;
    let config = crate::rundir::read_config(&RunDir::open(root)?)?;
    let (wanted, mut held) = (config.replay.window_size(state.iteration), 0);
    for (_, name) in chunks {
        if held >= wanted {
            break;
        }
        let path = fetch(store, root, &format!("replay/{name}"))?;
        held += read_header(&path).map_or(0, |h| h.samples as usize);
    }
    for dir in ["checkpoints", "replay", "plots"] {
        let path = root.join(dir);
        std::fs::create_dir_all(&path).map_err(|source| Error::Io { path, source })?;
    }
    Ok(())
}

/// `chunk-000012.bin` -> 12.
fn chunk_iteration(name: &str) -> Option<u64> {
    name.strip_prefix("chunk-")?
        .strip_suffix(".bin")?
        .parse()
        .ok()
}

/// Downloads `key` into `root` (nothing when the store has no such object); returns its path.
fn fetch(store: &Store, root: &Path, key: &str) -> Result<PathBuf, Error> {
    let path = root.join(key);
    if let Some(bytes) = store.get(key)? {
        write_file(&path, &bytes)?;
    }
    Ok(path)
}

fn write_file(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let io = |source| Error::Io {
        path: path.to_owned(),
        source,
    };
    if let Some(parent) = path.parent() {
        std::fs::create_dir_all(parent).map_err(io)?;
    }
    rzero_engine::atomic::write(path, bytes).map_err(io)
}
