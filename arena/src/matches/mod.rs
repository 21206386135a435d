//! Matches: many games between players, in parallel, every finished game appended to the
//! results file at once, an interrupted match resumed where it stopped, optionally stopped
//! early by an SPRT.
//!
//! - [`schedule`]: which games a match has: pairings, colours, openings, game numbers;
//! - [`openings`]: random openings, the same for both games of a pair;
//! - [`worker`]: the threads that play;
//! - [`stopping`]: the SPRT settings and its running state.

pub mod error;
pub mod openings;
pub mod options;
pub mod schedule;
pub mod stopping;
pub mod worker;

use std::collections::VecDeque;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::channel;

use indicatif::{ProgressBar, ProgressStyle};
use rzero_engine::Game;
use rzero_engine::hash::fnv1a64;

use crate::formats::records::{self, GameRecord, RecordError, completed_indices};
use crate::games::ArenaGame;
use crate::matches::schedule::{Job, jobs};
use crate::players::build;
use crate::spec::Kind;
pub use error::MatchError;
pub use options::MatchOptions;
pub use stopping::{SprtOptions, SprtReport, SprtState};
use worker::{Context, Finished, Gate, work};

/// What a match did.
#[derive(Clone, Debug)]
pub struct MatchReport {
    /// The match's id in the results file.
    pub match_id: String,
    /// Games played now.
    pub played: u64,
    /// Games skipped because the file already had them.
    pub skipped: u64,
    /// The SPRT's end state, if one ran.
    pub sprt: Option<SprtReport>,
    /// Every record of the results file afterwards (this match and any other).
    pub records: Vec<GameRecord>,
}

/// Plays the match from `start` and returns what happened.
pub fn run_match<G: ArenaGame>(
    start: &G,
    options: &MatchOptions,
) -> Result<MatchReport, MatchError> {
    options.check()?;
    for (i, spec) in options.players.iter().enumerate() {
        if !options.players[..i].contains(spec) && !matches!(spec.kind, Kind::Human) {
            build(spec, start, &options.device)?;
        }
    }
    let match_id = match_id(start, options);
    let existing = read_records(&options.out)?;
    let done = completed_indices(&existing, &match_id);
    let mut sprt = match &options.sprt {
        Some(o) => Some(SprtState::new(o, options.pairings.len())?),
        None => None,
    };
    if let Some(state) = &mut sprt {
        let mut mine: Vec<&GameRecord> =
            existing.iter().filter(|r| r.match_id == match_id).collect();
        mine.sort_by_key(|r| r.game_index);
        for r in mine {
            state.add(r)?;
        }
    }
    let all = jobs(&options.pairings, options.games);
    let total = all.len() as u64;
    let pending: VecDeque<Job> = all
        .into_iter()
        .filter(|j| !done.contains(&j.index))
        .collect();
    let skipped = total - pending.len() as u64;
    let decided = sprt.as_ref().is_some_and(SprtState::decided);
    let played = if decided || pending.is_empty() {
        0
    } else {
        play_all(start, options, &match_id, pending, &mut sprt)?
    };
    Ok(MatchReport {
        match_id,
        played,
        skipped,
        sprt: sprt.map(|s| s.report()),
        records: read_records(&options.out)?,
    })
}

/// A stable id of the match from what defines its games (not from the number of games, so a
/// match can be extended).
pub fn match_id<G: Game>(start: &G, options: &MatchOptions) -> String {
    let config = serde_json::to_string(start.config()).unwrap_or_default();
    let players: Vec<&str> = options.players.iter().map(|p| p.text.as_str()).collect();
    let text = format!(
        "{}|{config}|{}|{:?}|{}|{}",
        G::NAME,
        players.join("\u{1f}"),
        options.pairings,
        options.openings,
        options.seed
    );
    format!("m{:016x}", fnv1a64(text.as_bytes()))
}

/// The records of `path`, none if it does not exist; a cut-off last line is reported.
pub fn read_records(path: &Path) -> Result<Vec<GameRecord>, RecordError> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let report = records::read_all(path)?;
    for file in &report.truncated {
        eprintln!("arena: {}: skipped an unfinished last line", file.display());
    }
    Ok(report.records)
}

/// Where the SGF of game `index` goes: `RESULTS_sgf/<match>-<index>.sgf` beside the results.
pub fn sgf_path(out: &Path, match_id: &str, index: u64) -> PathBuf {
    let stem = out
        .file_stem()
        .map_or("results".into(), |s| s.to_string_lossy());
    out.with_file_name(format!("{stem}_sgf"))
        .join(format!("{match_id}-{index:06}.sgf"))
}

fn progress_bar(options: &MatchOptions, games: u64) -> ProgressBar {
    if !options.progress {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(games);
    let style = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:30}] {pos}/{len} games, ETA {eta} {msg}",
    )
    .map(|s| s.progress_chars("=> "));
    if let Ok(style) = style {
        bar.set_style(style);
    }
    bar
}

/// Runs the workers and records their games as they finish; the number of games recorded.
fn play_all<G: ArenaGame>(
    start: &G,
    options: &MatchOptions,
    match_id: &str,
    pending: VecDeque<Job>,
    sprt: &mut Option<SprtState>,
) -> Result<u64, MatchError> {
    let bar = progress_bar(options, pending.len() as u64);
    let workers = options.concurrency.min(pending.len());
    let gate = Gate::new(pending, workers);
    let stop = AtomicBool::new(false);
    let cx = Context {
        start,
        options,
        match_id,
        gate: &gate,
        stop: &stop,
    };
    let (send, results) = channel();
    std::thread::scope(|scope| {
        for _ in 0..workers {
            let send = send.clone();
            let cx = &cx;
            scope.spawn(move || work(cx, send));
        }
        drop(send);
        let mut played = 0;
        let mut error = None;
        for message in results {
            let saved = message.and_then(|f| save(options, match_id, &f, sprt).map(|()| f));
            match saved {
                Ok(_) => {
                    played += 1;
                    bar.inc(1);
                    if let Some(s) = sprt.as_ref() {
                        bar.set_message(format!("LLR {:.2}", s.report().llr));
                        if s.decided() {
                            stop.store(true, Ordering::Relaxed);
                        }
                    }
                }
                Err(e) => {
                    error.get_or_insert(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            gate.saved();
        }
        bar.finish_and_clear();
        error.map_or(Ok(played), Err)
    })
}

/// Appends a finished game to the results (and its SGF beside them) and feeds the SPRT.
fn save(
    options: &MatchOptions,
    match_id: &str,
    finished: &Finished,
    sprt: &mut Option<SprtState>,
) -> Result<(), MatchError> {
    let record = &finished.record;
    if let Some(sgf) = finished.sgf.clone() {
        let index = record.game_index;
        let text = sgf.map_err(|source| MatchError::Sgf { index, source })?;
        let path = sgf_path(&options.out, match_id, index);
        let written = path
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .and_then(|()| rzero_engine::atomic::write(&path, text.as_bytes()));
        written.map_err(|source| MatchError::Write { path, source })?;
    }
    records::append(&options.out, record)?;
    match sprt {
        // A game that was already over when the test decided is kept but not counted.
        Some(state) if !state.decided() => Ok(state.add(record)?),
        _ => Ok(()),
    }
}

/// [`run_match`] as a [`crate::games::WithGame`], for a game chosen at run time.
pub struct MatchTask<'a>(pub &'a MatchOptions);

impl<G: ArenaGame> crate::games::WithGame<G> for MatchTask<'_> {
    type Output = Result<MatchReport, MatchError>;

    fn run(self, start: G) -> Self::Output {
        run_match(&start, self.0)
    }
}
