//! What a game knows exactly: named sets of benchmark positions and a perfect judge of moves,
//! so that move accuracy is measured the same way for every game that has them (tic-tac-toe
//! through minimax over its reachable positions, connect-four through Pons' sets and its
//! solver) and skipped for the others, without asking which game it is.

use rayon::prelude::*;

use crate::game::{Action, Game};
use crate::minimax::{Minimax, MinimaxError};

/// A position and every optimal move in it: the moves that keep its game-theoretic outcome
/// class (win, draw or loss for the side to move).
#[derive(Clone, Debug)]
pub struct Problem<G> {
    /// The position.
    pub position: G,
    /// The moves that keep its outcome class.
    pub optimal: Vec<Action>,
}

/// Named solved positions.
#[derive(Clone, Debug)]
pub struct ProblemSet<G> {
    /// The set's title ([`Oracle::set_title`]).
    pub name: String,
    /// Its positions.
    pub problems: Vec<Problem<G>>,
}

/// Which benchmark positions self-play's in-run evaluation scores the network on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EvalSample {
    /// The set ([`Oracle::SETS`]).
    pub set: &'static str,
    /// How many of its positions, sampled at random (all when the set has no more).
    pub positions: usize,
}

/// Why solved positions could not be had; one line.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum OracleError {
    /// The game has no set of that name.
    #[error("{game} has no solved set '{set}' (known: {known})")]
    UnknownSet {
        /// The game's name.
        game: &'static str,
        /// The name asked for.
        set: String,
        /// The names it has, comma-separated (empty: none).
        known: String,
    },
    /// The game has no perfect judge.
    #[error("{0} has no perfect solver")]
    NoJudge(&'static str),
    /// The exact solver gave up.
    #[error(transparent)]
    Minimax(#[from] MinimaxError),
    /// A set's data does not load (the message names it).
    #[error("{0}")]
    Data(String),
}

/// A perfect judge of moves.
pub trait Judge<G>: Send {
    /// The moves that keep `position`'s outcome class, for the side to move.
    fn optimal_moves(&mut self, position: &G) -> Result<Vec<Action>, OracleError>;
}

impl<G: Game> Judge<G> for Minimax<G> {
    fn optimal_moves(&mut self, position: &G) -> Result<Vec<Action>, OracleError> {
        // Minimax values are exactly win, draw or loss, so its best moves are the
        // outcome-keeping ones.
        Ok(self.best_actions(position)?)
    }
}

/// A game's exact knowledge. A game without any keeps the defaults: no sets, no judge.
pub trait Oracle: Game {
    /// The names of its benchmark sets, easiest first.
    const SETS: &'static [&'static str] = &[];

    /// The positions self-play's in-run evaluation samples, if any.
    const EVAL_SAMPLE: Option<EvalSample> = None;

    /// The positions of set `name` (one of [`Oracle::SETS`]), not yet judged.
    fn set_positions(name: &str) -> Result<Vec<Self>, OracleError> {
        Err(unknown_set::<Self>(name))
    }

    /// The set's title for tables (its name, unless the game says more).
    fn set_title(name: &str) -> String {
        name.to_owned()
    }

    /// A fresh perfect judge, `None` for a game without one.
    fn judge() -> Option<Box<dyn Judge<Self>>> {
        None
    }
}

/// The error for a set `name` that `G` does not have.
pub fn unknown_set<G: Oracle>(name: &str) -> OracleError {
    OracleError::UnknownSet {
        game: G::NAME,
        set: name.to_owned(),
        known: G::SETS.join(", "),
    }
}

/// `positions` with their optimal moves, judged on the rayon pool (a judge per thread), as
/// the set titled `name`.
pub fn solve<G: Oracle>(name: String, positions: Vec<G>) -> Result<ProblemSet<G>, OracleError> {
    G::judge().ok_or(OracleError::NoJudge(G::NAME))?;
    let problems = positions
        .into_par_iter()
        .map_init(
            || G::judge().expect("the game has a judge"),
            |judge, position| {
                let optimal = judge.optimal_moves(&position)?;
                Ok(Problem { position, optimal })
            },
        )
        .collect::<Result<_, OracleError>>()?;
    Ok(ProblemSet { name, problems })
}

/// The first `limit` positions of set `name` (all when `None`), judged.
pub fn problem_set<G: Oracle>(
    name: &str,
    limit: Option<usize>,
) -> Result<ProblemSet<G>, OracleError> {
    let mut positions = G::set_positions(name)?;
    positions.truncate(limit.unwrap_or(usize::MAX));
    solve(G::set_title(name), positions)
}
