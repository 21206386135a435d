//! `arena accuracy`: the share of optimal moves a player picks on solved positions.
//!
//! A move is optimal when it keeps the position's game-theoretic outcome class (win, draw or
//! loss for the side to move), so any of several winning moves counts. Tic-tac-toe is judged on
//! all 4,520 reachable non-terminal positions (minimax); connect-four on Pons' six benchmark
//! sets (compiled in from `data/connect4/`), with the outcome-preserving moves found by the solver.
//! The positions and their judges are the games' [`rzero_engine::oracle::Oracle`]s.

use std::path::Path;

use rzero_engine::network::burn::tensor::Device;
use rzero_engine::oracle::{self, problem_set};
use rzero_engine::report::progress;
use rzero_games::connect4::Connect4;
use rzero_games::connect4::pons::{PonsSet, SETS};
use rzero_games::tictactoe::TicTacToe;

use crate::analysis::error::AnalysisError;
use crate::games::ArenaGame;
use crate::players::{Turn, build};
use crate::spec::PlayerSpec;

pub use rzero_engine::oracle::{Problem, ProblemSet};

/// Every reachable non-terminal tic-tac-toe position with its minimax-optimal moves.
pub fn tictactoe_set() -> Result<ProblemSet<TicTacToe>, AnalysisError> {
    Ok(problem_set("all", None)?)
}

/// The first `limit` positions of Pons' set `set` (compiled in, or read from `data`), solved
/// on the rayon pool.
pub fn connect4_set(
    set: &PonsSet,
    data: Option<&Path>,
    limit: usize,
) -> Result<ProblemSet<Connect4>, AnalysisError> {
    let mut positions = match data {
        Some(dir) => set.read_from(dir),
        None => set.positions(),
    }?;
    positions.truncate(limit);
    let games = positions.into_iter().map(|p| p.game).collect();
    Ok(oracle::solve(set.title(), games)?)
}

/// Pons' sets named in `names` (all six, easiest first, when empty), the first `positions` of
/// each, compiled in or read from the folder `data`.
pub fn connect4_sets(
    data: Option<&Path>,
    names: &[String],
    positions: usize,
) -> Result<Vec<ProblemSet<Connect4>>, AnalysisError> {
    let sets: Vec<&PonsSet> = if names.is_empty() {
        SETS.iter().collect()
    } else {
        names
            .iter()
            .map(|name| PonsSet::named(name))
            .collect::<Result<_, _>>()?
    };
    sets.into_iter()
        .map(|set| connect4_set(set, data, positions))
        .collect()
}

/// How a player did on a set.
#[derive(Clone, Debug, PartialEq)]
pub struct Score {
    /// The player's spec.
    pub player: String,
    /// The set's name.
    pub set: String,
    /// Positions where it played an optimal move.
    pub hits: usize,
    /// Positions in the set.
    pub total: usize,
}

impl Score {
    /// The share of optimal moves.
    pub fn share(&self) -> f64 {
        self.hits as f64 / self.total.max(1) as f64
    }

    /// The 95% Wilson score interval of the share.
    pub fn interval(&self) -> (f64, f64) {
        let (n, p, z) = (self.total.max(1) as f64, self.share(), 1.96_f64);
        let centre = (p + z * z / (2.0 * n)) / (1.0 + z * z / n);
        let half = z / (1.0 + z * z / n) * (p * (1.0 - p) / n + z * z / (4.0 * n * n)).sqrt();
        (centre - half, centre + half)
    }

    /// One table row: player, set, hits/total, share and interval in percent.
    pub fn line(&self) -> String {
        let (lo, hi) = self.interval();
        format!(
            "{:<28} {:<28} {:>5}/{:<5} {:>7.2}%  [{:.2}, {:.2}]",
            self.player,
            self.set,
            self.hits,
            self.total,
            100.0 * self.share(),
            100.0 * lo,
            100.0 * hi
        )
    }
}

/// Plays `spec` on every position of `set`, each as a fresh game seeded by its index, its
/// network (if it has one) on `device`.
pub fn score<G: ArenaGame>(
    spec: &PlayerSpec,
    set: &ProblemSet<G>,
    progress: bool,
    device: &Device,
) -> Result<Score, AnalysisError> {
    let first = &set
        .problems
        .first()
        .ok_or(AnalysisError::EmptySet)?
        .position;
    let mut player = build(spec, first, device)?;
    let template = "{msg} [{bar:30}] {pos}/{len}, ETA {eta}";
    let bar = progress::bar(set.problems.len() as u64, progress, template);
    bar.set_message(format!("{spec} on {}", set.name));
    let mut hits = 0;
    for (i, problem) in set.problems.iter().enumerate() {
        let fail = |source| AnalysisError::Failed {
            spec: spec.to_string(),
            source,
        };
        player.new_game(&problem.position, i as u64).map_err(fail)?;
        if let Turn::Play(decision) = player.turn(&problem.position).map_err(fail)? {
            hits += usize::from(problem.optimal.contains(&decision.action));
        }
        bar.inc(1);
    }
    bar.finish_and_clear();
    Ok(Score {
        player: spec.text.clone(),
        set: set.name.clone(),
        hits,
        total: set.problems.len(),
    })
}
