//! Evaluators that need no network: uniform priors, optionally with random rollouts for the
//! value (the classic Monte Carlo evaluation of UCT).

mod rollout;
mod uniform;

pub use rollout::RolloutEvaluator;
pub use uniform::UniformEvaluator;

use crate::game::{Action, Game};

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
