//! `selfplay --method td0`: the tabular TD(0) baseline ([`rzero_engine::td`]) on tic-tac-toe,
//! measured every `eval_every` games against the exact solver.
//!
//! The run directory holds `td0.json` (the table, rewritten atomically at every measurement, so
//! a rerun with the same `--out` continues from it) and `td0.csv`, one line per measurement:
//! games trained, states known, the share of the 4,520 non-terminal positions where every move
//! the greedy player may pick is optimal, and its losses in `EVAL_GAMES` games against a random
//! perfect player (half with each colour).

use std::path::{Path, PathBuf};

use rzero_engine::bot::{Bot, MinimaxBot};
use rzero_engine::minimax::{Minimax, reachable};
use rzero_engine::report::progress;
use rzero_engine::td::{TABLE_FILE, TdBot, TdConfig, TdLearner, ValueTable};
use rzero_engine::{Game, Player, Status};
use rzero_games::tictactoe::TicTacToe;

use crate::error::Error;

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

/// Trains, measuring every `eval_every` games; returns the measurements of this call.
pub fn run(task: &TdRun, progress: bool) -> Result<Vec<TdScore>, Error> {
    let game = TicTacToe::default();
    let fail = Error::Td;
    std::fs::create_dir_all(&task.out)
        .map_err(|e| fail(format!("cannot create {}: {e}", task.out.display())))?;
    let table_path = task.out.join(TABLE_FILE);
    let (table, mut done) = if table_path.is_file() {
        ValueTable::load(&table_path, TicTacToe::NAME).map_err(fail)?
    } else {
        (ValueTable::new(), 0)
    };
    let mut judge = Judge::new(&game, task.seed)?;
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
            .map_err(fail)?;
        append_csv(&task.out.join(CSV_FILE), &score)?;
        scores.push(score);
    }
    bar.finish_and_clear();
    Ok(scores)
}

/// The ground truth the greedy player is measured against.
struct Judge {
    positions: Vec<TicTacToe>,
    optimal: Vec<Vec<usize>>,
    /// Plays an optimal move, at random among them.
    perfect: MinimaxBot<TicTacToe>,
}

impl Judge {
    fn new(game: &TicTacToe, seed: u64) -> Result<Judge, Error> {
        let positions = reachable(game);
        let mut solver = Minimax::new();
        let optimal = positions
            .iter()
            .map(|p| solver.best_actions(p))
            .collect::<Result<_, _>>()
            .map_err(|e| Error::Td(e.to_string()))?;
        let perfect = MinimaxBot::new(Some(seed));
        Ok(Judge {
            positions,
            optimal,
            perfect,
        })
    }

    fn score(&mut self, table: &ValueTable, games: u64, seed: u64) -> Result<TdScore, Error> {
        let mut buf = Vec::new();
        let hits = self
            .positions
            .iter()
            .zip(&self.optimal)
            .filter(|(p, best)| {
                table
                    .best_moves(*p, &mut buf)
                    .is_some_and(|(moves, _)| moves.iter().all(|m| best.contains(m)))
            })
            .count();
        let mut losses = 0;
        for g in 0..EVAL_GAMES {
            let mut td = TdBot::new(table.clone(), seed ^ g);
            let td_first = g % 2 == 0;
            let status = play(&mut td, &mut self.perfect, td_first)?;
            let td_side = if td_first {
                Player::First
            } else {
                Player::Second
            };
            losses += u64::from(status.value_for(td_side) == Some(-1.0));
        }
        Ok(TdScore {
            games,
            states: table.len(),
            optimal_share: hits as f64 / self.positions.len() as f64,
            losses,
        })
    }
}

/// One game of tic-tac-toe between two bots; `a_first` says who opens.
fn play(
    a: &mut dyn Bot<TicTacToe>,
    b: &mut dyn Bot<TicTacToe>,
    a_first: bool,
) -> Result<Status, Error> {
    let mut game = TicTacToe::default();
    let mut a_moves = a_first;
    while !game.status().is_over() {
        let bot: &mut dyn Bot<TicTacToe> = if a_moves { &mut *a } else { &mut *b };
        let decision = bot.choose(&game).map_err(|e| Error::Td(e.to_string()))?;
        game.play(decision.action);
        a_moves = !a_moves;
    }
    Ok(game.status())
}

fn append_csv(path: &Path, score: &TdScore) -> Result<(), Error> {
    let io = |e: std::io::Error| Error::Td(format!("cannot write {}: {e}", path.display()));
    let mut text = if path.is_file() {
        std::fs::read_to_string(path).map_err(io)?
    } else {
        format!("{CSV_HEADER}\n")
    };
    text.push_str(&format!(
        "{},{},{:.6},{},{EVAL_GAMES}\n",
        score.games, score.states, score.optimal_share, score.losses
    ));
    rzero_engine::atomic::write(path, text.as_bytes()).map_err(io)
}
