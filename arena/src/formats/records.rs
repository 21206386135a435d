//! Game records: one JSON object per line in a results file.
//!
//! [`append`] writes a whole line and fsyncs it before returning, so a match that is killed keeps
//! every game that finished. A kill during the write can leave an unterminated last line;
//! [`read_all`] skips and reports it, and the next [`append`] cuts it off first (an unterminated
//! line that still parses is kept and terminated instead).

use std::collections::{BTreeSet, HashMap, HashSet};
use std::path::{Path, PathBuf};

use rzero_engine::atomic;
use serde::{Deserialize, Serialize};

use crate::statistics::elo::PairResult;

/// One of the two players of a game, in the order they are listed in the record.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// [`GameRecord::player_a`].
    A,
    /// [`GameRecord::player_b`].
    B,
}

/// The result by move order (e.g. a Black win in Go is a first-mover win).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// The player who moved first won.
    FirstMoverWin,
    /// The player who moved second won.
    SecondMoverWin,
    /// Nobody won.
    Draw,
}

impl Outcome {
    /// Player A's score (1, 0.5 or 0) when `first_mover` moved first.
    pub fn score_for_a(self, first_mover: Side) -> f64 {
        match (self, first_mover) {
            (Outcome::Draw, _) => 0.5,
            (Outcome::FirstMoverWin, Side::A) | (Outcome::SecondMoverWin, Side::B) => 1.0,
            _ => 0.0,
        }
    }
}

/// How a game ended.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum EndReason {
    /// The game's rules ended it.
    Normal,
    /// A player sent a move the game rejects.
    IllegalMove {
        /// Who sent it.
        by: Side,
        /// The move as sent.
        r#move: String,
    },
    /// A player's engine failed.
    Crash {
        /// Whose engine.
        by: Side,
        /// What went wrong.
        message: String,
    },
    /// A player ran out of time.
    Time {
        /// Who.
        by: Side,
    },
    /// A player resigned.
    Resignation {
        /// Who.
        by: Side,
    },
    /// The arena stopped the game at its move limit and scored it.
    MoveLimit,
}

/// Everything about one finished game.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GameRecord {
    /// Match this game belongs to.
    pub match_id: String,
    /// Index of the game within its match (0-based).
    pub game_index: u64,
    /// Game name (`go`, `connect4`, ...).
    pub game: String,
    /// The game's configuration (board size, komi, ...).
    pub config: serde_json::Value,
    /// First listed player's spec.
    pub player_a: String,
    /// Second listed player's spec.
    pub player_b: String,
    /// Who moved first.
    pub first_mover: Side,
    /// Forced opening plies, in the game's notation (a prefix of `moves`).
    pub opening: Vec<String>,
    /// All moves in the game's notation, the opening included.
    pub moves: Vec<String>,
    /// The result by move order.
    pub outcome: Outcome,
    /// Player A's score: 1, 0.5 or 0 (see [`Outcome::score_for_a`]); ratings use this.
    pub score_a: f64,
    /// How the game ended.
    pub reason: EndReason,
    /// Thinking time per move given to each player, if the match was timed.
    pub seconds_per_move: Option<f64>,
    /// How the end position counts, for a Go game played out (absent elsewhere).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub counts: Option<Counts>,
}

/// How the end of a Go game played out counts, by the rules and as players count it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Counts {
    /// The rules' count, which decided the game: Tromp-Taylor area with komi, every stone on
    /// the board alive (`B+3.5`).
    pub rules: String,
    /// rzero's `final_score`: the area once the stones Monte Carlo ownership finds dead are
    /// taken off.
    pub estimate: String,
    /// The external GTP engine's own `final_score` (GNU Go's), where one played and gave it.
    pub engine: Option<String>,
    /// Where the engine cleaned up (KGS's cleanup phase): the number of moves played when both
    /// players first passed. Those two passes are not in `moves`, which go on from there with
    /// the game resumed, the engine capturing the stones it found dead before passing again.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cleanup: Option<usize>,
}

/// Whether two GTP scores are the same count: `B+40` and GNU Go's `B+40.0` are.
fn same_score(a: &str, b: &str) -> bool {
    // Black's margin: `B+3.5` is 3.5, `W+3.5` is -3.5, `0` a draw.
    let margin = |score: &str| -> Option<f64> {
        if score == "0" {
            return Some(0.0);
        }
        let (side, points) = score.split_once('+')?;
        let points: f64 = points.parse().ok()?;
        match side {
            "B" => Some(points),
            "W" => Some(-points),
            _ => None,
        }
    };
    a == b || margin(a).is_some_and(|m| Some(m) == margin(b))
}

/// How the counts of `records` agree: of the games with an engine's count (and how many of them
/// the engine cleaned up), how many it gives exactly as the rules' count and as rzero's
/// `final_score`, and how many with the same winner. `None` when no game has an engine's count.
pub fn count_agreement(records: &[GameRecord]) -> Option<String> {
    let counted: Vec<(&Counts, &str)> = records
        .iter()
        .filter_map(|r| r.counts.as_ref())
        .filter_map(|c| Some((c, c.engine.as_deref()?)))
        .collect();
    if counted.is_empty() {
        return None;
    }
    let winner = |score: &str| score.chars().next().filter(|&c| c == 'B' || c == 'W');
    let agree = |pick: fn(&Counts) -> &str| {
        let same = counted.iter().filter(|(c, e)| same_score(pick(c), e));
        let same = same.count();
        let winners = counted.iter().filter(|(c, e)| winner(pick(c)) == winner(e));
        (same, winners.count())
    };
    let (rules, rules_winner) = agree(|c| &c.rules);
    let (estimate, estimate_winner) = agree(|c| &c.estimate);
    let cleaned = counted.iter().filter(|(c, _)| c.cleanup.is_some()).count();
    Some(format!(
        "counts of {} games played out ({cleaned} cleaned up by the engine): the engine's \
         final_score equals the rules' count in {rules} (the same winner in {rules_winner}) and \
         rzero's final_score in {estimate} (the same winner in {estimate_winner})",
        counted.len()
    ))
}

/// What [`read_all`] or [`read_merged`] found.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReadReport {
    /// The records, in file order, each `(match_id, game_index)` once.
    pub records: Vec<GameRecord>,
    /// Files whose unterminated last line did not parse and was skipped.
    pub truncated: Vec<PathBuf>,
    /// Records skipped because an earlier one had the same `(match_id, game_index)`.
    pub duplicates: usize,
}

/// Why records could not be written, read or tallied.
#[derive(Debug, thiserror::Error)]
pub enum RecordError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The failure.
        source: std::io::Error,
    },
    /// A complete (newline-terminated) line is not a record.
    #[error("{path}:{line}: not a game record: {message}")]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// The parse error.
        message: String,
    },
    /// A record is inconsistent (score not matching the outcome, bad time).
    #[error("match {match_id} game {game_index}: {message}")]
    Invalid {
        /// The record's match.
        match_id: String,
        /// The record's index.
        game_index: u64,
        /// What is wrong.
        message: String,
    },
}

fn io_error(path: &Path) -> impl FnOnce(std::io::Error) -> RecordError + '_ {
    move |source| RecordError::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Checks what serde cannot: the score follows from the outcome, the time is a real duration.
fn check(record: &GameRecord) -> Result<(), RecordError> {
    let invalid = |message: String| RecordError::Invalid {
        match_id: record.match_id.clone(),
        game_index: record.game_index,
        message,
    };
    let want = record.outcome.score_for_a(record.first_mover);
    if record.score_a != want {
        return Err(invalid(format!(
            "score_a {} does not match outcome {:?} with {:?} moving first (want {want})",
            record.score_a, record.outcome, record.first_mover
        )));
    }
    match record.seconds_per_move {
        Some(s) if !(s.is_finite() && s >= 0.0) => {
            Err(invalid(format!("seconds_per_move {s} is not a duration")))
        }
        _ => Ok(()),
    }
}

/// Appends `record` as one JSON line to `path` (created if missing) and syncs it to disk.
pub fn append(path: &Path, record: &GameRecord) -> Result<(), RecordError> {
    check(record)?;
    let mut line = serde_json::to_vec(record).expect("a checked GameRecord serializes");
    line.push(b'\n');
    let created = !path.exists();
    let parses = |bytes: &[u8]| serde_json::from_slice::<GameRecord>(bytes).is_ok();
    atomic::append_line(path, &line, parses).map_err(io_error(path))?;
    if created {
        // Best effort: not every platform opens directories.
        let _ = atomic::sync_parent(path);
    }
    Ok(())
}

/// Reads every record of one results file.
pub fn read_all(path: &Path) -> Result<ReadReport, RecordError> {
    read_merged(&[path])
}

/// Reads and merges several results files (say, one per machine); a game found twice is kept once.
pub fn read_merged<P: AsRef<Path>>(paths: &[P]) -> Result<ReadReport, RecordError> {
    let mut report = ReadReport::default();
    let mut seen = HashSet::new();
    for path in paths {
        let path = path.as_ref();
        let (records, truncated) = read_file(path)?;
        if truncated {
            report.truncated.push(path.to_path_buf());
        }
        for r in records {
            if seen.insert((r.match_id.clone(), r.game_index)) {
                report.records.push(r);
            } else {
                report.duplicates += 1;
            }
        }
    }
    Ok(report)
}

/// The records of one file, and whether its unterminated last line was skipped.
fn read_file(path: &Path) -> Result<(Vec<GameRecord>, bool), RecordError> {
    let bytes = std::fs::read(path).map_err(io_error(path))?;
    let mut records = Vec::new();
    let mut truncated = false;
    // After the final newline comes one more (empty, if the file is complete) segment.
    let mut lines = bytes.split(|&b| b == b'\n').enumerate().peekable();
    while let Some((i, line)) = lines.next() {
        let unterminated = lines.peek().is_none();
        if line.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let parsed = serde_json::from_slice::<GameRecord>(line)
            .map_err(|e| e.to_string())
            .and_then(|r| check(&r).map(|()| r).map_err(|e| e.to_string()));
        match parsed {
            Ok(r) => records.push(r),
            Err(_) if unterminated => truncated = true,
            Err(message) => {
                return Err(RecordError::Corrupt {
                    path: path.to_path_buf(),
                    line: i + 1,
                    message,
                });
            }
        }
    }
    Ok((records, truncated))
}

/// Tallies the records into per-pair results for [`crate::statistics::elo::fit_ratings`], players named by
/// their specs. Games of a player against itself say nothing about ratings and are left out.
pub fn pairwise(records: &[GameRecord]) -> Result<Vec<PairResult>, RecordError> {
    let mut index: HashMap<(&str, &str), usize> = HashMap::new();
    let mut out: Vec<PairResult> = Vec::new();
    for r in records.iter().filter(|r| r.player_a != r.player_b) {
        check(r)?;
        let (a, b) = (r.player_a.as_str(), r.player_b.as_str());
        let (slot, score) = if let Some(&i) = index.get(&(a, b)) {
            (i, r.score_a)
        } else if let Some(&i) = index.get(&(b, a)) {
            (i, 1.0 - r.score_a)
        } else {
            index.insert((a, b), out.len());
            out.push(PairResult {
                a: a.into(),
                b: b.into(),
                a_wins: 0,
                draws: 0,
                a_losses: 0,
            });
            (out.len() - 1, r.score_a)
        };
        let pair = &mut out[slot];
        match score {
            1.0 => pair.a_wins += 1,
            0.0 => pair.a_losses += 1,
            _ => pair.draws += 1,
        }
    }
    Ok(out)
}

/// The game indices of `match_id` already played, so a resumed match plays only the others.
pub fn completed_indices(records: &[GameRecord], match_id: &str) -> BTreeSet<u64> {
    records
        .iter()
        .filter(|r| r.match_id == match_id)
        .map(|r| r.game_index)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::same_score;

    #[test]
    fn scores_compare_as_counts() {
        assert!(same_score("B+40", "B+40.0"));
        assert!(same_score("W+3.5", "W+3.5"));
        assert!(same_score("0", "0"));
        assert!(!same_score("B+40", "W+40.0"));
        assert!(!same_score("B+3.5", "B+4.5"));
        assert!(!same_score("B+R", "B+R.0"));
    }
}
