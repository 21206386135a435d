//! The checkpoints of a run, listed with their metadata, and picked by stride (as the arena's
//! ladder and accuracy curve choose them).

use std::path::{Path, PathBuf};

use super::metrics::{self, IterationMetrics, MetricsError};
use super::{RunDir, RunDirError, io_err};
use crate::network::checkpoint::{CheckpointMeta, read_meta};

/// A checkpoint of a run.
#[derive(Clone, Debug)]
pub struct Checkpoint {
    /// Its directory.
    pub dir: PathBuf,
    /// Its metadata.
    pub meta: CheckpointMeta,
}

/// Every checkpoint directory (with its metadata) under `dir`, in name (= iteration) order;
/// an error if there is none.
pub fn list(dir: &Path) -> Result<Vec<Checkpoint>, RunDirError> {
    let entries = std::fs::read_dir(dir).map_err(io_err(dir))?;
    let mut dirs: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.join("meta.json").is_file())
        .filter(|p| {
            !p.file_name()
                .is_some_and(|n| n.to_string_lossy().starts_with('.'))
        })
        .collect();
    dirs.sort();
    if dirs.is_empty() {
        return Err(RunDirError::NoCheckpoints(dir.to_owned()));
    }
    dirs.into_iter()
        .map(|dir| {
            let meta = read_meta(&dir)?;
            Ok(Checkpoint { dir, meta })
        })
        .collect()
}

/// Every `n`-th of `items` from the first, and the last one (a run's newest checkpoint).
pub fn every_nth<T>(items: Vec<T>, n: usize) -> Vec<T> {
    let last = items.len().saturating_sub(1);
    let n = n.max(1);
    items
        .into_iter()
        .enumerate()
        .filter(|(i, _)| i % n == 0 || *i == last)
        .map(|(_, item)| item)
        .collect()
}

/// The run's metrics record of each checkpoint's iteration (a bare record where the metrics
/// have none), so charts can place checkpoints by iteration or core-hours.
pub fn metrics_of(
    run: &RunDir,
    checkpoints: &[Checkpoint],
) -> Result<Vec<IterationMetrics>, MetricsError> {
    let records = metrics::read(&run.metrics_jsonl())?;
    Ok(checkpoints
        .iter()
        .map(|c| {
            let iteration = c.meta.iteration;
            records
                .iter()
                .find(|m| m.iteration == iteration)
                .cloned()
                .unwrap_or(IterationMetrics {
                    iteration,
                    ..IterationMetrics::default()
                })
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::every_nth;

    #[test]
    fn every_nth_keeps_the_first_of_each_stride_and_the_last() {
        assert_eq!(every_nth((0..7).collect(), 3), vec![0, 3, 6]);
        assert_eq!(every_nth((0..8).collect(), 3), vec![0, 3, 6, 7]);
        assert_eq!(every_nth((0..3).collect(), 1), vec![0, 1, 2]);
        assert_eq!(every_nth(Vec::<u8>::new(), 2), Vec::<u8>::new());
    }
}
