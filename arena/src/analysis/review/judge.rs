//! The perfect judges of `arena review`: minimax for tic-tac-toe, the solver for connect-four.

use rzero_engine::minimax::{Minimax, MinimaxError};
use rzero_engine::{Action, Game};
use rzero_games::connect4::{Connect4, Outcome, Solver};
use rzero_games::tictactoe::TicTacToe;

/// A game whose moves a perfect judge can rate.
pub trait Judged: Game + Default {
    /// The judge and its memory (one per thread).
    type Judge;

    /// A fresh judge.
    fn judge() -> Self::Judge;

    /// The outcome class, for the side to move, of each legal move of an unfinished `position`.
    fn move_outcomes(
        judge: &mut Self::Judge,
        position: &Self,
    ) -> Result<Vec<(Action, Outcome)>, MinimaxError>;

    /// The outcome class of `position` for its side to move.
    fn outcome(judge: &mut Self::Judge, position: &Self) -> Result<Outcome, MinimaxError>;
}

impl Judged for TicTacToe {
    type Judge = Minimax<TicTacToe>;

    fn judge() -> Self::Judge {
        Minimax::new()
    }

    fn move_outcomes(
        judge: &mut Self::Judge,
        position: &Self,
    ) -> Result<Vec<(Action, Outcome)>, MinimaxError> {
        let values = judge.action_values(position)?;
        Ok(values
            .into_iter()
            .map(|(a, v)| (a, Outcome::of_score(v as i32)))
            .collect())
    }

    fn outcome(judge: &mut Self::Judge, position: &Self) -> Result<Outcome, MinimaxError> {
        let value = judge.value(position)?;
        Ok(Outcome::of_score(value as i32))
    }
}

impl Judged for Connect4 {
    type Judge = Solver;

    fn judge() -> Solver {
        Solver::new()
    }

    fn move_outcomes(
        judge: &mut Solver,
        position: &Self,
    ) -> Result<Vec<(Action, Outcome)>, MinimaxError> {
        let columns = judge.outcome_columns(position).into_iter().enumerate();
        Ok(columns.filter_map(|(c, o)| o.map(|o| (c, o))).collect())
    }

    fn outcome(judge: &mut Solver, position: &Self) -> Result<Outcome, MinimaxError> {
        Ok(judge.solve_outcome(position))
    }
}
