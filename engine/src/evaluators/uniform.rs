//! Uniform priors and a neutral value.

use super::Evaluator;
use crate::game::{Action, Game};

/// Uniform priors over the legal moves and value 0: search guided by the rules alone.
#[derive(Clone, Debug, Default)]
pub struct UniformEvaluator {
    buf: Vec<Action>,
}

impl UniformEvaluator {
    /// A new evaluator.
    pub fn new() -> Self {
        UniformEvaluator::default()
    }
}

impl<G: Game> Evaluator<G> for UniformEvaluator {
    fn evaluate(&mut self, positions: &[G], priors: &mut [f32], values: &mut [f32]) {
        super::evaluate_uniform(positions, priors, values, &mut self.buf, |_| 0.0);
    }
}
