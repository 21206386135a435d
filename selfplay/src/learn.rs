//! The training half of an iteration: gradient steps on batches from the replay window, and
//! diagnostics of the trained network (policy entropy, value sign accuracy).

use rand::rngs::SmallRng;
use rzero_engine::Symmetry;
use rzero_engine::network::{Batch, InferenceNet, NetError, Trainer};

use crate::config::TrainingSection;
use crate::replay::ReplayWindow;

/// Mean losses of an iteration's steps.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MeanLosses {
    /// Mean total loss.
    pub total: f64,
    /// Mean value loss.
    pub value: f64,
    /// Mean policy loss.
    pub policy: f64,
    /// Mean ownership loss (`None` without the head).
    pub ownership: Option<f64>,
    /// Mean score loss (`None` without the head).
    pub score: Option<f64>,
}

/// The network's policy entropy and value accuracy on a batch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Mean entropy of the masked policy, nats.
    pub entropy: f64,
    /// Share of positions whose value has the target's sign (|v| < 1/3 counts as a draw).
    pub value_accuracy: f64,
}

/// A batch of `training.batch_size` drawn from `window`, with `training`'s value targets;
/// `None` when the window is empty.
pub fn draw_batch(
    window: &ReplayWindow,
    rng: &mut SmallRng,
    training: &TrainingSection,
    symmetries: &[Symmetry],
) -> Option<Batch> {
    let target = |z, root_value| training.value_target(z, root_value);
    window.sample_batch(rng, training.batch_size, symmetries, target)
}

/// Runs `steps` gradient steps, calling `report` with the running means; `None` for no step.
pub fn train_steps(
    trainer: &mut Trainer,
    window: &ReplayWindow,
    rng: &mut SmallRng,
    training: &TrainingSection,
    symmetries: &[Symmetry],
    steps: usize,
    report: impl Fn(&MeanLosses),
) -> Result<Option<MeanLosses>, NetError> {
    let mut sum = MeanLosses::default();
    let mut done = 0;
    for _ in 0..steps {
        let Some(batch) = draw_batch(window, rng, training, symmetries) else {
            break;
        };
        let losses = trainer.step(&batch)?;
        sum.total += f64::from(losses.total);
        sum.value += f64::from(losses.value);
        sum.policy += f64::from(losses.policy);
        let add = |sum: &mut Option<f64>, loss: Option<f32>| {
            if let Some(loss) = loss {
                *sum = Some(sum.unwrap_or(0.0) + f64::from(loss));
            }
        };
        add(&mut sum.ownership, losses.ownership);
        add(&mut sum.score, losses.score);
        done += 1;
        report(&mean(&sum, done));
    }
    Ok((done > 0).then(|| mean(&sum, done)))
}

fn mean(sum: &MeanLosses, n: usize) -> MeanLosses {
    let n = n as f64;
    MeanLosses {
        total: sum.total / n,
        value: sum.value / n,
        policy: sum.policy / n,
        ownership: sum.ownership.map(|s| s / n),
        score: sum.score.map(|s| s / n),
    }
}

/// Entropy and value accuracy of `net` on `batch`.
pub fn diagnose(net: &InferenceNet, batch: &Batch) -> Diagnostics {
    let n = batch.len();
    let a = net.config().num_actions;
    let (logits, values) = net.predict(&batch.inputs, n);
    let mut entropy = 0.0;
    let mut correct = 0;
    for i in 0..n {
        let row = &logits[i * a..(i + 1) * a];
        entropy += masked_entropy(row, &batch.mask[i * a..(i + 1) * a]);
        correct += usize::from(outcome_class(values[i]) == outcome_class(batch.value[i]));
    }
    Diagnostics {
        entropy: entropy / n.max(1) as f64,
        value_accuracy: correct as f64 / n.max(1) as f64,
    }
}

/// -1, 0 or 1: the outcome a value in [-1, 1] points to.
fn outcome_class(v: f32) -> i8 {
    if v > 1.0 / 3.0 {
        1
    } else if v < -1.0 / 3.0 {
        -1
    } else {
        0
    }
}

/// Entropy (nats) of the softmax of `logits` over the `legal` entries.
fn masked_entropy(logits: &[f32], legal: &[bool]) -> f64 {
    let max = logits
        .iter()
        .zip(legal)
        .filter(|&(_, &l)| l)
        .map(|(&x, _)| f64::from(x))
        .fold(f64::NEG_INFINITY, f64::max);
    let exps: Vec<f64> = logits
        .iter()
        .zip(legal)
        .filter(|&(_, &l)| l)
        .map(|(&x, _)| (f64::from(x) - max).exp())
        .collect();
    let total: f64 = exps.iter().sum();
    exps.iter()
        .map(|&e| e / total)
        .filter(|&p| p > 0.0)
        .map(|p| -p * p.ln())
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entropy_of_uniform_legal_moves_is_ln_of_their_count() {
        let h = masked_entropy(&[0.0, 5.0, 0.0, 0.0], &[true, false, true, true]);
        assert!((h - 3f64.ln()).abs() < 1e-9);
        assert_eq!(outcome_class(0.9), 1);
        assert_eq!(outcome_class(-0.5), -1);
        assert_eq!(outcome_class(0.1), 0);
    }
}
