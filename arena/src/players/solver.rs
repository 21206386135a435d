//! The perfect connect-four player: [`rzero_games::connect4::Solver`] as a [`Bot`].
//!
//! Early positions take the solver a long time (tens of seconds around ply 4 on one core), so
//! one solver and its transposition table serve every player of the process: what one game
//! learns speeds up the next. The empty board is not searched: its column scores are known
//! (Pons: -2 -1 0 1 0 -1 -2, so only the centre wins).

use std::sync::{Mutex, OnceLock};

use rand::rngs::SmallRng;
use rand::{Rng, SeedableRng};
use rzero_engine::bot::{Bot, BotError, Decision};
use rzero_engine::{Game, Player};
use rzero_games::connect4::{Connect4, Outcome, Solver};

/// The centre column, the first player's only winning move.
const CENTRE: usize = 3;

fn shared() -> &'static Mutex<Solver> {
    static SOLVER: OnceLock<Mutex<Solver>> = OnceLock::new();
    SOLVER.get_or_init(|| Mutex::new(Solver::new()))
}

/// Plays uniformly among the moves that keep the best outcome (win, else draw), seeded; in a
/// lost position, among the moves that lose slowest, so that a fallible opponent must still
/// find the win.
#[derive(Debug)]
pub struct Connect4Solver {
    rng: SmallRng,
}

impl Connect4Solver {
    /// A perfect player whose choice among equally good moves follows from `seed`.
    pub fn new(seed: u64) -> Connect4Solver {
        Connect4Solver {
            rng: SmallRng::seed_from_u64(seed),
        }
    }
}

/// The value for the side to move of a position whose opponent's outcome is `outcome`.
fn value_against(outcome: Outcome) -> f32 {
    match outcome {
        Outcome::Win => -1.0,
        Outcome::Draw => 0.0,
        Outcome::Loss => 1.0,
    }
}

/// The best moves of `game` and its value for the side to move.
fn solve(game: &Connect4) -> (Vec<usize>, f32) {
    if game.ply() == 0 && game.to_move() == Player::First {
        return (vec![CENTRE], 1.0);
    }
    let mut solver = shared().lock().unwrap_or_else(|e| e.into_inner());
    let best = solver.outcome_actions(game);
    let mut child = *game;
    child.play(best[0]);
    let value = value_against(solver.solve_outcome(&child));
    if value < 0.0 {
        // Every move loses: the exact scores tell which lose last.
        return (solver.best_actions(game), value);
    }
    (best, value)
}

impl Bot<Connect4> for Connect4Solver {
    fn name(&self) -> String {
        "solver".into()
    }

    fn choose(&mut self, game: &Connect4) -> Result<Decision, BotError> {
        if game.status().is_over() {
            return Err(BotError::GameOver);
        }
        let (best, value) = solve(game);
        let action = best[self.rng.random_range(0..best.len())];
        let share = 1.0 / best.len() as f32;
        Ok(Decision {
            action,
            value: Some(value),
            top: best.iter().map(|&a| (a, share)).collect(),
            pv: vec![action],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The position after `moves` (columns 1-7).
    fn position(moves: &str) -> Connect4 {
        let mut game = Connect4::default();
        for m in moves.split_whitespace() {
            let action = game.parse_action(m).unwrap();
            game.play(action);
        }
        game
    }

    #[test]
    fn a_lost_solver_plays_the_slowest_loss() {
        // First to move, lost: column 4 holds out longest (Pons score -4), every other move
        // loses far sooner (-16).
        let game = position("5 2 4 6 4 4 2 4 5 4");
        let scores = Solver::new().analyze(&game);
        let playable: Vec<i32> = scores.iter().flatten().copied().collect();
        let (worst, best) = (playable.iter().min(), playable.iter().max());
        assert!(best < Some(&0) && worst < best, "{scores:?}");
        for seed in 0..8 {
            let decision = Connect4Solver::new(seed).choose(&game).unwrap();
            assert_eq!(scores[decision.action], best.copied(), "seed {seed}");
            assert_eq!(decision.value, Some(-1.0));
        }
    }
}
