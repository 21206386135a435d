//! `arena ladder RUN_DIR`: rates every checkpoint of a self-play run against its neighbours and
//! fixed references, and charts Elo against iteration and training time.
//!
//! Pairings: each checkpoint against the next, each checkpoint against each reference, and each
//! reference against the next. Results go to `RUN_DIR/ladder.jsonl` (so an interrupted ladder
//! resumes, and a later one with more checkpoints reuses every game already played); the chart
//! is `RUN_DIR/plots/ladder/strength.png`, drawn by the self-play plots with the ladder's Elo
//! (relative to the first checkpoint) in place of the run's own.

use std::path::PathBuf;

use clap::builder::RangedU64ValueParser;
use rzero_engine::network::burn::tensor::Device;
use rzero_engine::report::plot::plot_records;
use rzero_engine::run::RunDir;
use rzero_engine::run::checkpoints::{self, Checkpoint, every_nth};
use rzero_engine::run::metrics::IterationMetrics;

use crate::analysis::error::AnalysisError;
use crate::formats::ratings::{rate, ratings_table};
use crate::games::{self, GameChoice};
use crate::matches::{MatchOptions, MatchReport, MatchTask};
use crate::spec::{PlayerSpec, parse_all};

/// What to run: the flags of `arena ladder`.
#[derive(Clone, Debug, clap::Args)]
pub struct LadderOptions {
    /// The self-play run directory.
    pub run: PathBuf,
    /// Games per pairing.
    #[arg(long, default_value_t = 20)]
    pub games: u64,
    /// Simulations per move of the checkpoints.
    #[arg(long, default_value_t = 200)]
    pub sims: u32,
    /// Reference players (default: random, mcts:sims=1000 and solver where there is one).
    #[arg(long, num_args = 1.., value_name = "SPEC")]
    pub refs: Option<Vec<String>>,
    /// Random first plies of each pair of games.
    #[arg(long, default_value_t = 2)]
    pub openings: usize,
    /// Games played at once.
    #[arg(long, default_value_t = 1)]
    pub concurrency: usize,
    /// Rate every N-th checkpoint only (in iteration order; the latest always).
    #[arg(long, default_value_t = 1, value_parser = RangedU64ValueParser::<usize>::new().range(1..))]
    pub every: usize,
    /// Show a progress bar.
    #[arg(skip = true)]
    pub progress: bool,
}

/// What the ladder did.
#[derive(Debug)]
pub struct LadderReport {
    /// The ratings table of every game in the ladder file.
    pub table: String,
    /// The results file.
    pub results: PathBuf,
    /// The charts written, or why none could be.
    pub plots: Result<Vec<PathBuf>, AnalysisError>,
    /// The match itself.
    pub matches: MatchReport,
}

/// Runs the ladder, the networks on `device`.
pub fn run_ladder(options: &LadderOptions, device: &Device) -> Result<LadderReport, AnalysisError> {
    let run = RunDir::open(&options.run)?;
    let checkpoints = every_nth(checkpoints::list(&run.checkpoints_dir())?, options.every);
    let first = &checkpoints[0].meta;
    let game = games::from_config(&first.game, &first.game_config)?;
    let mut texts: Vec<String> = checkpoints
        .iter()
        .map(|c| format!("az:{}:sims={}", c.dir.display(), options.sims))
        .collect();
    texts.extend(options.refs.clone().unwrap_or_else(|| default_refs(&game)));
    let players = parse_all(&texts)?;
    let pairings = ladder_pairings(checkpoints.len(), players.len() - checkpoints.len());
    let results = run.root().join("ladder.jsonl");
    let match_options = MatchOptions {
        players: players.clone(),
        pairings,
        games: options.games,
        openings: options.openings,
        concurrency: options.concurrency,
        sprt: None,
        out: results.clone(),
        seed: 0,
        progress: options.progress,
        device: device.clone(),
    };
    let report = game.run(MatchTask(&match_options))?;
    let table = ratings_table(&report.records, None)?;
    let plots = plot(&run, &checkpoints, &players, &report);
    Ok(LadderReport {
        table,
        results,
        plots,
        matches: report,
    })
}

/// The references of a ladder for `game`.
fn default_refs(game: &GameChoice) -> Vec<String> {
    let mut refs = vec!["random".to_string(), "mcts:sims=1000".to_string()];
    if !matches!(game, GameChoice::Go(_)) {
        refs.push("solver".into());
    }
    refs
}

/// Neighbouring checkpoints, every checkpoint against every reference, neighbouring references.
/// Checkpoints are players `0..checkpoints`, references follow.
pub fn ladder_pairings(checkpoints: usize, refs: usize) -> Vec<(usize, usize)> {
    let n = checkpoints + refs;
    let mut pairs: Vec<(usize, usize)> = (1..checkpoints).map(|i| (i - 1, i)).collect();
    for c in 0..checkpoints {
        pairs.extend((checkpoints..n).map(|r| (c, r)));
    }
    pairs.extend((checkpoints + 1..n).map(|r| (r - 1, r)));
    pairs
}

/// Charts the checkpoints' Elo by iteration and by core-hours (from the run's metrics).
fn plot(
    run: &RunDir,
    checkpoints: &[Checkpoint],
    players: &[PlayerSpec],
    report: &MatchReport,
) -> Result<Vec<PathBuf>, AnalysisError> {
    let ratings = rate(&report.records, None)?;
    let records: Vec<IterationMetrics> = checkpoints::metrics_of(run, checkpoints)?
        .into_iter()
        .zip(players)
        .filter_map(|(mut m, p)| {
            m.elo = Some(ratings.get(&p.text)?.elo);
            Some(m)
        })
        .collect();
    Ok(plot_records(&records, &run.plots_dir().join("ladder"))?)
}
