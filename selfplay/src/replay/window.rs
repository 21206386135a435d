//! The replay window: the most recent samples, bounded, sampled uniformly with augmentation.

use std::collections::VecDeque;
use std::path::{Path, PathBuf};

use rand::Rng;
use rzero_engine::Symmetry;
use rzero_engine::network::Batch;

use super::{ChunkSpec, ReplayError, Sample, read_chunk};

/// At most `capacity` of the most recent samples; adding more drops the oldest.
#[derive(Clone, Debug)]
pub struct ReplayWindow {
    spec: ChunkSpec,
    capacity: usize,
    /// Oldest first.
    samples: VecDeque<Sample>,
}

impl ReplayWindow {
    /// An empty window for samples of `spec`, holding at most `capacity`.
    pub fn new(spec: ChunkSpec, capacity: usize) -> ReplayWindow {
        ReplayWindow {
            spec,
            capacity,
            samples: VecDeque::new(),
        }
    }

    /// Samples held.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether no sample is held.
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// The most samples held.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// The samples' game and encoding.
    pub fn spec(&self) -> &ChunkSpec {
        &self.spec
    }

    /// Changes the capacity (the window grows with the run), dropping the oldest if needed.
    pub fn set_capacity(&mut self, capacity: usize) {
        self.capacity = capacity;
        self.trim();
    }

    /// Adds samples (oldest first), dropping the oldest held beyond the capacity.
    pub fn extend(&mut self, samples: impl IntoIterator<Item = Sample>) {
        for sample in samples {
            self.samples.push_back(sample);
            if self.samples.len() > self.capacity {
                self.samples.pop_front();
            }
        }
    }

    /// The samples, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &Sample> {
        self.samples.iter()
    }

    fn trim(&mut self) {
        let excess = self.samples.len().saturating_sub(self.capacity);
        self.samples.drain(..excess);
    }

    /// A training batch of `size` samples drawn uniformly with replacement, each transformed by
    /// a symmetry drawn uniformly from `symmetries` (none when it is empty), its value target
    /// `value_target(z, root_value)` (e.g. `TrainingSection::value_target`); `None` when the
    /// window is empty.
    pub fn sample_batch<R: Rng + ?Sized>(
        &self,
        rng: &mut R,
        size: usize,
        symmetries: &[Symmetry],
        value_target: impl Fn(f32, f32) -> f32,
    ) -> Option<Batch> {
        if self.samples.is_empty() {
            return None;
        }
        let (p, a) = (self.spec.shape.len(), self.spec.num_actions);
        let cells = self.spec.shape.cells();
        let mut batch = Batch {
            inputs: vec![0.0; size * p],
            policy: vec![0.0; size * a],
            value: Vec::with_capacity(size),
            mask: vec![false; size * a],
            ownership: vec![0.0; size * cells],
            score: Vec::with_capacity(size),
        };
        let mut planes = vec![0.0; p];
        let mut mask = vec![false; a];
        let mut owners = vec![0.0; cells];
        for i in 0..size {
            let sample = &self.samples[rng.random_range(0..self.samples.len())];
            let (dp, dm, dpol) = (
                &mut batch.inputs[i * p..(i + 1) * p],
                &mut batch.mask[i * a..(i + 1) * a],
                &mut batch.policy[i * a..(i + 1) * a],
            );
            let down = &mut batch.ownership[i * cells..(i + 1) * cells];
            let has_owners = !sample.ownership.is_empty();
            if has_owners {
                let owner = sample.ownership.iter().map(|&o| f32::from(o));
                owners.iter_mut().zip(owner).for_each(|(d, o)| *d = o);
            }
            if symmetries.is_empty() {
                sample.planes_into(dp);
                sample.mask_into(dm);
                dpol.copy_from_slice(&sample.policy);
                if has_owners {
                    down.copy_from_slice(&owners);
                }
            } else {
                let sym = &symmetries[rng.random_range(0..symmetries.len())];
                sample.planes_into(&mut planes);
                sample.mask_into(&mut mask);
                sym.apply_planes(&planes, dp);
                sym.apply_actions(&mask, dm);
                sym.apply_actions(&sample.policy, dpol);
                if has_owners {
                    sym.apply_planes(&owners, down);
                }
            }
            batch.value.push(value_target(sample.z, sample.root_value));
            batch
                .score
                .push(sample.score.map_or(0.0, |s| s / cells as f32));
        }
        Some(batch)
    }

    /// Rebuilds a window from the chunks in `dir` of iterations before `before`, newest first
    /// until `capacity` samples are held. Unreadable chunks (damaged, another game) are skipped;
    /// the messages come back so the caller can warn.
    pub fn load_recent(
        dir: &Path,
        spec: ChunkSpec,
        capacity: usize,
        before: u64,
    ) -> Result<(ReplayWindow, Vec<String>), ReplayError> {
        let mut chunks = list_chunks(dir)?;
        chunks.retain(|(iteration, _)| *iteration < before);
        chunks.sort_by_key(|(iteration, _)| std::cmp::Reverse(*iteration));
        let mut loaded = Vec::new();
        let mut warnings = Vec::new();
        let mut held = 0;
        for (_, path) in chunks {
            if held >= capacity {
                break;
            }
            match read_chunk(&path, &spec) {
                Ok(chunk) => {
                    held += chunk.samples.len();
                    loaded.push(chunk.samples);
                }
                Err(e) => warnings.push(format!("skipping {e}")),
            }
        }
        let mut window = ReplayWindow::new(spec, capacity);
        for samples in loaded.into_iter().rev() {
            window.extend(samples);
        }
        Ok((window, warnings))
    }
}

/// The chunk files of `dir` (`chunk-000012.bin`) with their iterations, in no order.
pub fn list_chunks(dir: &Path) -> Result<Vec<(u64, PathBuf)>, ReplayError> {
    let io = |source| ReplayError::Io {
        path: dir.to_owned(),
        source,
    };
    let entries = match std::fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io(e)),
    };
    let mut chunks = Vec::new();
    for entry in entries {
        let path = entry.map_err(io)?.path();
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned());
        let iteration = name.as_deref().and_then(|n| {
            let digits = n.strip_prefix("chunk-")?.strip_suffix(".bin")?;
            digits.parse().ok()
        });
        if let Some(iteration) = iteration {
            chunks.push((iteration, path));
        }
    }
    Ok(chunks)
}
