//! Per-iteration metrics: appended to `metrics.jsonl` (one JSON object a line, synced), and the
//! whole `metrics.csv` rewritten atomically from it.
//!
//! A process killed mid-append leaves a last line without its newline: readers skip it and the
//! next append cuts it off first. An iteration redone after a resume appends a second record;
//! readers keep the last one per iteration.

use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use crate::atomic;
use serde::{Deserialize, Serialize};

/// One iteration's record. Cumulative fields say so; `None` means not measured.
#[derive(Clone, PartialEq, Debug, Default, Serialize, Deserialize)]
pub struct IterationMetrics {
    /// The iteration (0-based).
    pub iteration: u64,
    /// Wall time of this iteration, seconds.
    pub iteration_seconds: f64,
    /// Of that, seconds of self-play.
    pub selfplay_seconds: Option<f64>,
    /// Seconds of training (and its diagnostics).
    pub train_seconds: Option<f64>,
    /// Seconds of evaluation (0 on iterations without one).
    pub eval_seconds: Option<f64>,
    /// Wall time of the run so far, seconds (cumulative).
    pub wall_seconds: f64,
    /// Wall time times threads, hours (cumulative).
    pub core_hours: f64,
    /// Self-play games of this iteration.
    pub games: u64,
    /// Samples generated this iteration.
    pub samples: u64,
    /// Games per second of self-play.
    pub games_per_second: f64,
    /// Samples per second of self-play.
    pub samples_per_second: f64,
    /// Mean plies per game.
    pub mean_game_length: f64,
    /// Games won by the first player.
    pub first_wins: u64,
    /// Games won by the second player.
    pub second_wins: u64,
    /// Drawn games.
    pub draws: u64,
    /// Learning rate used.
    pub learning_rate: Option<f64>,
    /// Mean training loss (value + policy + regularization).
    pub loss_total: Option<f64>,
    /// Mean value loss.
    pub loss_value: Option<f64>,
    /// Mean policy loss (cross-entropy).
    pub loss_policy: Option<f64>,
    /// Mean entropy of the network's policy on training positions, nats.
    pub policy_entropy: Option<f64>,
    /// Share of training positions where the value's sign matches the target's.
    pub value_accuracy: Option<f64>,
    /// Mean positions per network call during self-play.
    pub mean_batch_size: Option<f64>,
    /// Share of self-play time spent in the network forward pass.
    pub forward_share: Option<f64>,
    /// Score (wins + draws/2 per game) against the previous checkpoint.
    pub score_vs_previous: Option<f64>,
    /// Score against the UCT reference player.
    pub score_vs_uct: Option<f64>,
    /// Share of solved positions where the network's move is optimal.
    pub solver_optimal_share: Option<f64>,
    /// Whether gating kept the new network.
    pub accepted: Option<bool>,
    /// Elo relative to the first checkpoint.
    pub elo: Option<f64>,
    /// Scaled-out runs: actors whose chunks this iteration's new samples came from.
    pub actors: Option<u64>,
    /// Scaled-out runs: mean staleness of the new samples, in iterations (this iteration minus
    /// the one whose network played them; 0 in a single-process run).
    pub staleness_mean: Option<f64>,
    /// Scaled-out runs: the largest staleness among the new samples.
    pub staleness_max: Option<u64>,
    /// Scaled-out runs: actor chunks skipped (damaged, another game's, or too stale).
    pub chunks_skipped: Option<u64>,
    /// Mean ownership loss (networks with the ownership head).
    pub loss_ownership: Option<f64>,
    /// Mean score loss (networks with the score head).
    pub loss_score: Option<f64>,
}

/// The CSV columns, in the struct's order (a test checks they match its fields).
pub const COLUMNS: [&str; 34] = [
    "iteration",
    "iteration_seconds",
    "selfplay_seconds",
    "train_seconds",
    "eval_seconds",
    "wall_seconds",
    "core_hours",
    "games",
    "samples",
    "games_per_second",
    "samples_per_second",
    "mean_game_length",
    "first_wins",
    "second_wins",
    "draws",
    "learning_rate",
    "loss_total",
    "loss_value",
    "loss_policy",
    "policy_entropy",
    "value_accuracy",
    "mean_batch_size",
    "forward_share",
    "score_vs_previous",
    "score_vs_uct",
    "solver_optimal_share",
    "accepted",
    "elo",
    "actors",
    "staleness_mean",
    "staleness_max",
    "chunks_skipped",
    "loss_ownership",
    "loss_score",
];

impl IterationMetrics {
    /// Fills the per-second rates from the counts and `iteration_seconds` (0 for no time).
    pub fn compute_rates(&mut self, plies: u64) {
        let per_second = |n: u64| {
            if self.iteration_seconds > 0.0 {
                n as f64 / self.iteration_seconds
            } else {
                0.0
            }
        };
        self.games_per_second = per_second(self.games);
        self.samples_per_second = per_second(self.samples);
        self.mean_game_length = if self.games > 0 {
            plies as f64 / self.games as f64
        } else {
            0.0
        };
    }
}

/// Why metrics could not be written or read; always one line.
#[derive(Debug, thiserror::Error)]
pub enum MetricsError {
    /// An I/O error.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The OS error.
        source: io::Error,
    },
    /// A complete line is not a record.
    #[error("{}:{line}: {message}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The parse error.
        message: String,
    },
}

fn io_err(path: &Path) -> impl FnOnce(io::Error) -> MetricsError + '_ {
    move |source| MetricsError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Appends `record` as one line, then flushes and syncs, after cutting off a torn last line.
pub fn append(path: &Path, record: &IterationMetrics) -> Result<(), MetricsError> {
    let json = serde_json::to_string(record).expect("metrics serialize to JSON");
    atomic::append_line(path, format!("{json}\n").as_bytes(), |_| false).map_err(io_err(path))
}

/// Reads every record, the last one per iteration, sorted by iteration. A torn last line is
/// skipped; any other bad line is an error. A missing file has no records.
pub fn read(path: &Path) -> Result<Vec<IterationMetrics>, MetricsError> {
    let text = match fs::read_to_string(path) {
        Ok(text) => text,
        Err(e) if e.kind() == io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(io_err(path)(e)),
    };
    // Whatever follows the last newline is a torn append: skip it.
    let complete = text.rfind('\n').map_or(0, |i| i + 1);
    let mut records: Vec<IterationMetrics> = Vec::new();
    for (i, line) in text[..complete].lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let record = serde_json::from_str(line).map_err(|e| MetricsError::Corrupt {
            path: path.to_owned(),
            line: i + 1,
            message: e.to_string(),
        })?;
        records.push(record);
    }
    // Stable sort, then keep the last record of each iteration.
    records.sort_by_key(|r| r.iteration);
    let mut kept: Vec<IterationMetrics> = Vec::with_capacity(records.len());
    for record in records {
        match kept.last_mut() {
            Some(last) if last.iteration == record.iteration => *last = record,
            _ => kept.push(record),
        }
    }
    Ok(kept)
}

/// The records as CSV: a header of [`COLUMNS`], then one row each; missing values are empty.
pub fn to_csv(records: &[IterationMetrics]) -> String {
    let mut out = COLUMNS.join(",");
    out.push('\n');
    for record in records {
        let value = serde_json::to_value(record).expect("metrics serialize to JSON");
        let cells: Vec<String> = COLUMNS
            .iter()
            .map(|&c| match &value[c] {
                serde_json::Value::Null => String::new(),
                other => other.to_string(),
            })
            .collect();
        out.push_str(&cells.join(","));
        out.push('\n');
    }
    out
}

/// Rewrites `csv` atomically from the records in `jsonl`; returns the records.
pub fn sync_csv(jsonl: &Path, csv: &Path) -> Result<Vec<IterationMetrics>, MetricsError> {
    let records = read(jsonl)?;
    atomic::write(csv, to_csv(&records).as_bytes()).map_err(io_err(csv))?;
    Ok(records)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn columns_are_the_struct_fields_in_order() {
        let full = IterationMetrics {
            accepted: Some(true),
            ..IterationMetrics::default()
        };
        let json = serde_json::to_string(&full).unwrap();
        let mut at = 0;
        for column in COLUMNS {
            let found = json[at..].find(&format!("\"{column}\":"));
            at += found.unwrap_or_else(|| panic!("{column} missing or out of order"));
        }
        let value = serde_json::to_value(&full).unwrap();
        assert_eq!(value.as_object().unwrap().len(), COLUMNS.len());
    }

    #[test]
    fn records_of_runs_without_phase_timings_still_parse() {
        let record = IterationMetrics {
            iteration: 7,
            selfplay_seconds: Some(1.0),
            ..IterationMetrics::default()
        };
        let mut value = serde_json::to_value(&record).unwrap();
        for key in ["selfplay_seconds", "train_seconds", "eval_seconds"] {
            value.as_object_mut().unwrap().remove(key);
        }
        let old: IterationMetrics = serde_json::from_value(value).unwrap();
        let expected = IterationMetrics {
            selfplay_seconds: None,
            ..record
        };
        assert_eq!(old, expected);
    }
}
