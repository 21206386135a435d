//! An exact solver for small games: negamax over every reachable position, memoized by
//! [`Game::hash`]. It visits the whole game tree once (no pruning), so after solving the
//! initial position it knows the value of every reachable position: tic-tac-toe's 5,478.

use std::collections::{HashMap, HashSet};
use std::marker::PhantomData;

use crate::game::{Action, Game};

/// Why a position could not be solved.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MinimaxError {
    /// The memo table hit its limit: the game is too large for exact solving.
    #[error("the game is too large to solve exactly: more than {0} positions")]
    TooLarge(usize),
    /// Moves were asked for in a finished game.
    #[error("the game is over: there is no move to choose")]
    GameOver,
}

/// Perfect-play values of positions of `G`: +1 won, 0 drawn, -1 lost for the side to move.
#[derive(Clone, Debug)]
pub struct Minimax<G> {
    table: HashMap<u64, i8>,
    limit: usize,
    _game: PhantomData<fn() -> G>,
}

impl<G: Game> Default for Minimax<G> {
    fn default() -> Self {
        Minimax::with_limit(Self::DEFAULT_LIMIT)
    }
}

impl<G: Game> Minimax<G> {
    /// The default bound on memoized positions (about 200 MB of table).
    pub const DEFAULT_LIMIT: usize = 10_000_000;

    /// A solver that memoizes up to [`Minimax::DEFAULT_LIMIT`] positions.
    pub fn new() -> Self {
        Minimax::default()
    }

    /// A solver that gives up (with [`MinimaxError::TooLarge`]) beyond `limit` positions.
    pub fn with_limit(limit: usize) -> Self {
        Minimax {
            table: HashMap::new(),
            limit,
            _game: PhantomData,
        }
    }

    /// Positions solved so far (finished ones included).
    pub fn solved(&self) -> usize {
        self.table.len()
    }

    /// The perfect-play value of `game` for its side to move: 1, 0 or -1.
    pub fn value(&mut self, game: &G) -> Result<f32, MinimaxError> {
        self.solve(game).map(f32::from)
    }

    /// Every legal action with its perfect-play value for the side to move, in action order.
    pub fn action_values(&mut self, game: &G) -> Result<Vec<(Action, f32)>, MinimaxError> {
        if game.status().is_over() {
            return Err(MinimaxError::GameOver);
        }
        let mut legal = Vec::new();
        game.legal_actions(&mut legal);
        legal
            .into_iter()
            .map(|a| Ok((a, f32::from(self.child_value(game, a)?))))
            .collect()
    }

    /// The optimal actions (all of them, in action order).
    pub fn best_actions(&mut self, game: &G) -> Result<Vec<Action>, MinimaxError> {
        let values = self.action_values(game)?;
        let best = values
            .iter()
            .map(|&(_, v)| v)
            .fold(f32::NEG_INFINITY, f32::max);
        Ok(values
            .into_iter()
            .filter(|&(_, v)| v == best)
            .map(|(a, _)| a)
            .collect())
    }

    /// A perfect line from `game` to the end, taking the first optimal action at each step.
    pub fn principal_variation(&mut self, game: &G) -> Result<Vec<Action>, MinimaxError> {
        let mut line = Vec::new();
        let mut g = game.clone();
        while !g.status().is_over() {
            let a = self.best_actions(&g)?[0];
            g.play(a);
            line.push(a);
        }
        Ok(line)
    }

    /// Value of playing `action` in `game`, for the side to move in `game`.
    fn child_value(&mut self, game: &G, action: Action) -> Result<i8, MinimaxError> {
        let mut child = game.clone();
        child.play(action);
        let v = self.solve(&child)?;
        Ok(if child.to_move() == game.to_move() {
            v
        } else {
            -v
        })
    }

    fn solve(&mut self, game: &G) -> Result<i8, MinimaxError> {
        let key = game.hash();
        if let Some(&v) = self.table.get(&key) {
            return Ok(v);
        }
        let value = match game.status().value_for(game.to_move()) {
            Some(v) => v as i8,
            None => {
                let mut legal = Vec::new();
                game.legal_actions(&mut legal);
                let mut best = -1;
                for a in legal {
                    best = best.max(self.child_value(game, a)?);
                }
                best
            }
        };
        if self.table.len() >= self.limit {
            return Err(MinimaxError::TooLarge(self.limit));
        }
        self.table.insert(key, value);
        Ok(value)
    }
}

/// Every non-terminal position reachable from `game`, each once.
pub fn reachable<G: Game>(game: &G) -> Vec<G> {
    let mut seen = HashSet::new();
    let mut stack = vec![game.clone()];
    let mut out = Vec::new();
    let mut buf = Vec::new();
    while let Some(position) = stack.pop() {
        let key = (position.hash(), position.ply());
        if position.status().is_over() || !seen.insert(key) {
            continue;
        }
        position.legal_actions(&mut buf);
        for &action in &buf {
            let mut child = position.clone();
            child.play(action);
            stack.push(child);
        }
        out.push(position);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::search::toy::{Nim, NimConfig};

    #[test]
    fn nim_values_follow_the_multiples_of_four() {
        let mut solver = Minimax::new();
        for pile in 1..=30 {
            let v = solver.value(&Nim::new(NimConfig { pile })).unwrap();
            assert_eq!(v, if pile % 4 == 0 { -1.0 } else { 1.0 }, "pile {pile}");
        }
        let best = solver
            .best_actions(&Nim::new(NimConfig { pile: 10 }))
            .unwrap();
        assert_eq!(best, vec![1], "take two from ten");
    }

    #[test]
    fn limits_and_finished_games_are_errors() {
        let mut small = Minimax::with_limit(5);
        let game = Nim::new(NimConfig { pile: 30 });
        assert_eq!(small.value(&game), Err(MinimaxError::TooLarge(5)));
        let over = Nim::new(NimConfig { pile: 0 });
        assert_eq!(
            Minimax::new().best_actions(&over),
            Err(MinimaxError::GameOver)
        );
        assert_eq!(Minimax::new().value(&over), Ok(-1.0));
    }
}
