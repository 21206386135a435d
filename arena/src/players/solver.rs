//! The perfect connect-four player: [`rzero_games::connect4::Solver::perfect_move`] as a [`Bot`].
//!
//! One solver and its transposition table serve every player of the process: what one move or
//! game learns speeds up the next (the positions after a proven move are mostly in the table).

use std::sync::{Mutex, OnceLock};

use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand::seq::SliceRandom;
use rzero_engine::Game;
use rzero_engine::bot::{Bot, BotError, Decision};
use rzero_games::connect4::{Connect4, Outcome, Solver};

fn shared() -> &'static Mutex<Solver> {
    static SOLVER: OnceLock<Mutex<Solver>> = OnceLock::new();
    SOLVER.get_or_init(|| Mutex::new(Solver::new()))
}

/// Plays a move keeping the best outcome (win, else draw), seeded uniformly among those the
/// solver tries; in a lost position, one of the moves that lose slowest, so that a fallible
/// opponent must still find the win.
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

/// The value for the side to move of a position whose outcome for it is `outcome`.
fn value_of(outcome: Outcome) -> f32 {
    match outcome {
        Outcome::Win => 1.0,
        Outcome::Draw => 0.0,
        Outcome::Loss => -1.0,
    }
}

impl Bot<Connect4> for Connect4Solver {
    fn name(&self) -> String {
        "solver".into()
    }

    fn choose(&mut self, game: &Connect4) -> Result<Decision, BotError> {
        let mut order: Vec<usize> = (0..game.num_actions()).collect();
        order.shuffle(&mut self.rng);
        let mut solver = shared().lock().unwrap_or_else(|e| e.into_inner());
        let (action, outcome) = solver
            .perfect_move(game, &order)
            .ok_or(BotError::GameOver)?;
        Ok(Decision {
            action,
            value: Some(value_of(outcome)),
            top: vec![(action, 1.0)],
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

    #[test]
    fn seeds_choose_among_the_winning_moves() {
        // Columns 2, 3 and 6 win; 1, 4, 5 and 7 lose.
        let game = Connect4::from_moves("64115442265757253615").unwrap();
        let winning = [1, 2, 5];
        let mut chosen = Vec::new();
        for seed in 0..16 {
            let decision = Connect4Solver::new(seed).choose(&game).unwrap();
            assert!(winning.contains(&decision.action), "seed {seed}");
            assert_eq!(decision.value, Some(1.0));
            chosen.push(decision.action);
        }
        chosen.sort_unstable();
        chosen.dedup();
        assert!(chosen.len() > 1, "always {chosen:?}");
    }
}
