//! Position evaluators: what the search asks at a leaf, and the ones that need no network
//! (uniform priors, optionally with random rollouts for the value: the classic Monte Carlo
//! evaluation of UCT); the network's own lives in `network`.
//!
//! The contract is batched from the start: the search hands over many leaves at once so a neural
//! network sees large batches, and a cheap evaluator simply loops.

mod rollout;
mod uniform;

pub use rollout::RolloutEvaluator;
pub use uniform::UniformEvaluator;

use crate::game::{Action, Game};

/// Evaluates batches of ongoing positions.
pub trait Evaluator<G: Game> {
    /// For each `positions[i]` (none of them finished), writes prior probabilities over the action
    /// space into `priors[i * A..(i + 1) * A]` (`A = num_actions()`; zero on illegal actions,
    /// summing to 1 over the legal ones) and a value in [-1, 1] for the side to move into
    /// `values[i]`.
    fn evaluate(&mut self, positions: &[G], priors: &mut [f32], values: &mut [f32]);

    /// What KataGo's auxiliary heads predict for each of `positions` (finished ones included):
    /// `None`, the default, for an evaluator without them. Off the search's hot path: GTP's
    /// analysis and `final_status_list` ask for it, a few positions at a time.
    fn auxiliary_heads(&mut self, positions: &[G]) -> Option<Vec<AuxiliaryHeads>> {
        let _ = positions;
        None
    }
}

/// A network's auxiliary predictions for one position, for the side to move.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AuxiliaryHeads {
    /// Each cell's final owner in [-1, 1] (1: the side to move), in the encoding's cell order
    /// (Go: action order); `None` without an ownership head.
    pub ownership: Option<Vec<f32>>,
    /// The final score margin in points (Go: area difference with komi), `None` without a score
    /// head.
    pub score: Option<f32>,
}

/// Writes uniform priors for each of `positions` into its row of `priors`, and `value` of each
/// into `values`.
fn evaluate_uniform<G: Game>(
    positions: &[G],
    priors: &mut [f32],
    values: &mut [f32],
    buf: &mut Vec<Action>,
    mut value: impl FnMut(&G) -> f32,
) {
    let Some(first) = positions.first() else {
        return;
    };
    let a = first.num_actions();
    for (i, game) in positions.iter().enumerate() {
        uniform_priors(game, &mut priors[i * a..(i + 1) * a], buf);
        values[i] = value(game);
    }
}

/// Writes uniform priors over the legal actions of `game` into `priors` (zero elsewhere).
fn uniform_priors<G: Game>(game: &G, priors: &mut [f32], buf: &mut Vec<Action>) {
    priors.fill(0.0);
    game.legal_actions(buf);
    let p = 1.0 / buf.len().max(1) as f32;
    for &a in buf.iter() {
        priors[a] = p;
    }
}
