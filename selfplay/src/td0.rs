//! `selfplay td0`: the tabular TD(0) baseline ([`rzero_engine::td`]) on tic-tac-toe,
//! measured every `eval_every` games against the exact solver.
//!
//! The run directory holds `td0.json` (the table, rewritten atomically at every measurement, so
//! a rerun with the same `--out` continues from it) and `td0.csv`, one line per measurement:
//! games trained, states known, the share of the 4,520 non-terminal positions where every move
//! the greedy player may pick is optimal, and its losses in `EVAL_GAMES` games against a random
//! perfect player (half with each colour).

use std::path::{Path, PathBuf};

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rzero_engine::Game;
use rzero_engine::bot::MinimaxBot;
use rzero_engine::contest::{BotSeat, Contestant, Ending, Loss, play_pairs};
use rzero_engine::oracle::{OracleError, Problem, problem_set};
use rzero_engine::report::progress;
use rzero_engine::td::{TABLE_FILE, TableError, TdBot, TdConfig, TdLearner, ValueTable};
use rzero_games::tictactoe::TicTacToe;

/// The measurements' file name in the run directory.
pub const CSV_FILE: &str = "td0.csv";
/// Games against the perfect player per measurement.
const EVAL_GAMES: u64 = 100;
const CSV_HEADER: &str = "games,states,optimal_share,losses_vs_perfect,eval_games";

/// What a TD(0) run does.
#[derive(Clone, Debug, PartialEq)]
pub struct TdRun {
    /// The run directory (created if missing; an existing table there is continued).
    pub out: PathBuf,
    /// Games to train in all, counting those already in the table.
    pub games: u64,
    /// Measure (and save) every this many games.
    pub eval_every: u64,
    /// Step size and exploration.
    pub config: TdConfig,
    /// Seed of the moves and ties.
    pub seed: u64,
}

/// One measurement of the greedy player.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TdScore {
    /// Games trained so far.
    pub games: u64,
    /// States with a learned value.
    pub states: usize,
    /// Share of non-terminal positions where every greedy choice is optimal.
    pub optimal_share: f64,
    /// Losses against the perfect player in [`EVAL_GAMES`] games.
    pub losses: u64,
}

/// Why a TD(0) run failed; one line.
#[derive(Debug, thiserror::Error)]
pub enum TdError {
    /// A file of the run directory cannot be written or read.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The table cannot be read or written (the message names the file).
    #[error(transparent)]
    Table(#[from] TableError),
    /// The solved positions could not be had.
    #[error(transparent)]
    Oracle(#[from] OracleError),
    /// A player failed in a measurement game.
    #[error("a measurement game was lost: {0}")]
    Game(#[from] Loss),
}

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TdError + '_ {
    move |source| TdError::Io {
        path: path.to_owned(),
        source,
    }
}

/// Trains, measuring every `eval_every` games; returns the measurements of this call.
pub fn run(task: &TdRun, progress: bool) -> Result<Vec<TdScore>, TdError> {
    let game = TicTacToe::default();
    std::fs::create_dir_all(&task.out).map_err(io_err(&task.out))?;
    let table_path = task.out.join(TABLE_FILE);
    let (table, mut done) = if table_path.is_file() {
        ValueTable::load(&table_path, TicTacToe::NAME).map_err(TdError::Table)?
    } else {
        (ValueTable::new(), 0)
    };
    let mut judge = Judge::new(task.seed)?;
    let mut learner = TdLearner::new(table, task.config, task.seed ^ done);
    let left = task.games.saturating_sub(done);
    let bar = progress::bar(
        left,
        progress,
        "td0 [{bar:30}] {pos}/{len} games, ETA {eta}  {msg}",
    );
    let mut scores = Vec::new();
    while done < task.games {
        let n = task.eval_every.max(1).min(task.games - done);
        for _ in 0..n {
            learner.self_play(&game);
        }
        done += n;
        bar.inc(n);
        let score = judge.score(&learner.table, done, task.seed)?;
        bar.set_message(format!(
            "optimal {:.1}%, {} losses",
            100.0 * score.optimal_share,
            score.losses
        ));
        learner
            .table
            .save(&table_path, TicTacToe::NAME, done)
            .map_err(TdError::Table)?;
        append_csv(&task.out.join(CSV_FILE), &score)?;
        scores.push(score);
    }
    bar.finish_and_clear();
    Ok(scores)
}

/// The ground truth the greedy player is measured against.
struct Judge {
    problems: Vec<Problem<TicTacToe>>,
    /// Plays an optimal move, at random among them.
    perfect: MinimaxBot<TicTacToe>,
}

impl Judge {
    fn new(seed: u64) -> Result<Judge, TdError> {
        Ok(Judge {
            problems: problem_set::<TicTacToe>("all", None)?.problems,
            perfect: MinimaxBot::new(Some(seed)),
        })
    }

    fn score(&mut self, table: &ValueTable, games: u64, seed: u64) -> Result<TdScore, TdError> {
        let mut buf = Vec::new();
        let hits = self
            .problems
            .iter()
            .filter(|p| {
                table
                    .best_moves(&p.position, &mut buf)
                    .is_some_and(|(moves, _)| moves.iter().all(|m| p.optimal.contains(m)))
            })
            .count();
        let mut td = TdBot::new(table.clone(), seed);
        let seats: [&mut dyn Contestant<TicTacToe>; 2] =
            [&mut BotSeat(&mut td), &mut BotSeat(&mut self.perfect)];
        let games_played = play_pairs(
            &TicTacToe::default(),
            seats,
            EVAL_GAMES as usize,
            0,
            &mut SmallRng::seed_from_u64(seed),
        );
        let mut losses = 0;
        for game in &games_played {
            if let Ending::Lost { why, .. } = &game.played.ending {
                return Err(why.clone().into());
            }
            losses += u64::from(game.a_points() == 0.0);
        }
        Ok(TdScore {
            games,
            states: table.len(),
            optimal_share: hits as f64 / self.problems.len() as f64,
            losses,
        })
    }
}

fn append_csv(path: &Path, score: &TdScore) -> Result<(), TdError> {
    let mut text = if path.is_file() {
        std::fs::read_to_string(path).map_err(io_err(path))?
    } else {
        format!("{CSV_HEADER}\n")
    };
    text.push_str(&format!(
        "{},{},{:.6},{},{EVAL_GAMES}\n",
        score.games, score.states, score.optimal_share, score.losses
    ));
    rzero_engine::atomic::write(path, text.as_bytes()).map_err(io_err(path))
}
