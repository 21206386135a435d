//! Random rollouts: the value of a position is the mean result of random games from it.

use rand::SeedableRng;
use rand::rngs::SmallRng;

use super::Evaluator;
use crate::game::{Action, Game};

/// Uniform priors, and for the value the mean result (for the side to move) of `rollouts`
/// games played on with [`Game::random_action`] to the end. Seeded, so reproducible; a rollout
/// allocates nothing once the scratch state exists.
#[derive(Clone, Debug)]
pub struct RolloutEvaluator<G> {
    rollouts: usize,
    rng: SmallRng,
    scratch: Option<G>,
    /// The rollouts' legal moves.
    buf: Vec<Action>,
    /// The priors' legal moves (apart, as the rollouts run while the priors are filled).
    legal: Vec<Action>,
}

impl<G: Game> RolloutEvaluator<G> {
    /// `rollouts` random games per position (at least 1), random numbers seeded by `seed`.
    pub fn new(rollouts: usize, seed: u64) -> Self {
        RolloutEvaluator {
            rollouts: rollouts.max(1),
            rng: SmallRng::seed_from_u64(seed),
            scratch: None,
            buf: Vec::new(),
            legal: Vec::new(),
        }
    }

    /// Rollouts per position.
    pub fn rollouts(&self) -> usize {
        self.rollouts
    }

    /// The mean result of the rollouts from `game`, for its side to move.
    fn value(&mut self, game: &G) -> f32 {
        let me = game.to_move();
        let scratch = match &mut self.scratch {
            Some(s) => s,
            none => none.insert(game.clone()),
        };
        let mut total = 0.0;
        for _ in 0..self.rollouts {
            scratch.clone_from(game);
            while let Some(action) = scratch.random_action(&mut self.rng, &mut self.buf) {
                scratch.play(action);
            }
            total += scratch.status().value_for(me).unwrap_or(0.0);
        }
        total / self.rollouts as f32
    }
}

impl<G: Game> Evaluator<G> for RolloutEvaluator<G> {
    fn evaluate(&mut self, positions: &[G], priors: &mut [f32], values: &mut [f32]) {
        let mut legal = std::mem::take(&mut self.legal);
        super::evaluate_uniform(positions, priors, values, &mut legal, |game| {
            self.value(game)
        });
        self.legal = legal;
    }
}
