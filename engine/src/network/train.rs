//! Training: the AlphaZero loss, an optimizer, one step at a time at the rate set from outside.
//!
//! Loss = `value_weight` x MSE(value, z) + cross-entropy(policy target, softmax over the legal
//! moves), with L2 weight decay in the optimizer; networks with the auxiliary heads add
//! `ownership_weight` x the mean over cells of the binary cross-entropy of each cell's owner
//! (KataGo's ownership loss) and `score_weight` x MSE(score / cells). Deterministic for a seed: the weights are drawn
//! from it and the CPU kernels are sequential.

use burn::module::Module;
use burn::optim::decay::WeightDecayConfig;
use burn::optim::momentum::MomentumConfig;
use burn::optim::{AdamWConfig, GradientsParams, ModuleOptimizer, SgdConfig};
use burn::tensor::activation::log_softmax;
use burn::tensor::{Bool, Device, Tensor, TensorData};
use serde::{Deserialize, Serialize};

use super::config::NetConfig;
use super::error::NetError;
use super::infer::InferenceNet;
use super::layers::{Taps, host_vec, input_rows};
use super::model::Net;

/// The optimizer and its own hyper-parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum OptimizerKind {
    /// SGD with (optionally Nesterov) momentum; weight decay is an L2 term in the gradient.
    Sgd { momentum: f64, nesterov: bool },
    /// AdamW; weight decay is decoupled from the gradient.
    AdamW {
        beta1: f32,
        beta2: f32,
        epsilon: f32,
    },
}

/// [`TrainConfig::ownership_weight`]'s default.
pub const DEFAULT_OWNERSHIP_WEIGHT: f64 = 1.5;
/// [`TrainConfig::score_weight`]'s default.
pub const DEFAULT_SCORE_WEIGHT: f64 = 0.5;

/// Training hyper-parameters.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainConfig {
    /// The optimizer.
    pub optimizer: OptimizerKind,
    /// Learning rate (a schedule sets it from outside: [`Trainer::set_learning_rate`]).
    pub learning_rate: f64,
    /// L2 penalty (SGD) or decoupled decay rate (AdamW).
    pub weight_decay: f64,
    /// Weight of the value MSE relative to the policy cross-entropy.
    pub value_weight: f64,
    /// Weight of the ownership head's loss (KataGo: 1.5 over the board's area, on the sum over
    /// cells, which is 1.5 on their mean).
    pub ownership_weight: f64,
    /// Weight of the score head's loss.
    pub score_weight: f64,
    /// Clip the global gradient norm to this, if set.
    pub clip_grad_norm: Option<f32>,
}

impl Default for TrainConfig {
    fn default() -> Self {
        TrainConfig {
            optimizer: OptimizerKind::AdamW {
                beta1: 0.9,
                beta2: 0.999,
                epsilon: 1e-8,
            },
            learning_rate: 2e-3,
            weight_decay: 1e-4,
            value_weight: 1.0,
            ownership_weight: DEFAULT_OWNERSHIP_WEIGHT,
            score_weight: DEFAULT_SCORE_WEIGHT,
            clip_grad_norm: None,
        }
    }
}

impl TrainConfig {
    /// Checks the values, so a bad configuration fails with a clear message before training.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.learning_rate.is_finite() && self.learning_rate > 0.0) {
            return Err(format!(
                "learning rate must be positive, got {}",
                self.learning_rate
            ));
        }
        if !(self.weight_decay.is_finite() && self.weight_decay >= 0.0) {
            return Err(format!(
                "weight decay must be >= 0, got {}",
                self.weight_decay
            ));
        }
        let weights = [
            ("value", self.value_weight),
            ("ownership", self.ownership_weight),
            ("score", self.score_weight),
        ];
        for (name, weight) in weights {
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(format!("{name} weight must be >= 0, got {weight}"));
            }
        }
        Ok(())
    }

    pub(crate) fn build_optimizer(&self) -> ModuleOptimizer {
        let decay = self.weight_decay as f32;
        let optim = match self.optimizer {
            OptimizerKind::Sgd { momentum, nesterov } => SgdConfig::new()
                .with_weight_decay((decay > 0.0).then_some(WeightDecayConfig { penalty: decay }))
                .with_momentum(Some(MomentumConfig {
                    momentum,
                    dampening: 0.0,
                    nesterov,
                }))
                .init(),
            OptimizerKind::AdamW {
                beta1,
                beta2,
                epsilon,
            } => AdamWConfig::new()
                .with_beta_1(beta1)
                .with_beta_2(beta2)
                .with_epsilon(epsilon)
                .with_weight_decay(decay)
                .init(),
        };
        match self.clip_grad_norm {
            Some(norm) => {
                optim.with_grad_clipping(burn::grad_clipping::GradientClipping::Norm(norm))
            }
            None => optim,
        }
    }
}

/// The target value for a position: the game's outcome `z`, mixed with the search's root value
/// `q` with weight `q_weight` in [0, 1] (0 = pure outcome).
pub fn value_target(z: f32, q: f32, q_weight: f32) -> f32 {
    (1.0 - q_weight) * z + q_weight * q
}

/// One training batch, flat and row-major.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Batch {
    /// Encoded positions, `N x planes x H x W`.
    pub inputs: Vec<f32>,
    /// Policy targets, `N x A`, each row a distribution over the legal moves.
    pub policy: Vec<f32>,
    /// Value targets in [-1, 1] from the side to move's view, `N`.
    pub value: Vec<f32>,
    /// Legal moves, `N x A`.
    pub mask: Vec<bool>,
    /// Ownership targets, `N x cells`, each in [-1, 1] for the side to move: what a network
    /// with an ownership head trains on (not read otherwise).
    pub ownership: Vec<f32>,
    /// Score targets, `N`: the final margin for the side to move over the board's cells (not
    /// read without a score head).
    pub score: Vec<f32>,
}

impl Batch {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.value.len()
    }

    /// Whether the batch has no samples.
    pub fn is_empty(&self) -> bool {
        self.value.is_empty()
    }

    /// Checks the lengths against an architecture, and that every sample has a legal move and
    /// no policy target on an illegal one.
    pub fn check(&self, config: &NetConfig) -> Result<(), NetError> {
        let n = self.len();
        let (len, a) = (config.input.len(), config.num_actions);
        let s = &config.size;
        let cells = config.input.cells();
        let mut fields = vec![
            ("inputs", self.inputs.len(), n * len),
            ("policy", self.policy.len(), n * a),
            ("mask", self.mask.len(), n * a),
        ];
        // Targets of heads the network lacks are not read.
        if s.ownership {
            fields.push(("ownership", self.ownership.len(), n * cells));
        }
        if s.score {
            fields.push(("score", self.score.len(), n));
        }
        if n == 0 {
            return Err(NetError::Batch("empty training batch".into()));
        }
        for (name, got, want) in fields {
            if got != want {
                return Err(NetError::Batch(format!(
                    "batch of {n} has {got} {name} values, expected {want}"
                )));
            }
        }
        let rows = self.mask.chunks_exact(a).zip(self.policy.chunks_exact(a));
        for (i, (mask, policy)) in rows.enumerate() {
            if !mask.contains(&true) {
                return Err(NetError::Batch(format!(
                    "sample {i} of the batch has no legal move"
                )));
            }
            if let Some(m) = (0..a).find(|&m| !mask[m] && policy[m] != 0.0) {
                return Err(NetError::Batch(format!(
                    "sample {i} of the batch has policy target {} on illegal move {m}",
                    policy[m]
                )));
            }
        }
        Ok(())
    }
}

/// Losses of one step, averaged over the batch (before the step's update).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Losses {
    /// `value_weight * value + policy + ownership_weight * ownership + score_weight * score`.
    pub total: f32,
    /// Mean squared error of the value head.
    pub value: f32,
    /// Cross-entropy of the policy head against the targets.
    pub policy: f32,
    /// The ownership head's binary cross-entropy, mean over cells (`None` without the head).
    pub ownership: Option<f32>,
    /// Mean squared error of the score head (`None` without the head).
    pub score: Option<f32>,
}

/// Binary cross-entropy between predicted and target owners in [-1, 1] (read as the chance
/// `(1 + x) / 2` that the side to move owns the cell), averaged over cells and positions.
fn ownership_loss(predicted: Tensor<2>, target: Tensor<2>) -> Tensor<1> {
    // Clamped so a saturated tanh does not give log(0).
    let p = predicted
        .add_scalar(1.0)
        .mul_scalar(0.5)
        .clamp(1e-6, 1.0 - 1e-6);
    let t = target.add_scalar(1.0).mul_scalar(0.5);
    let one_minus = |x: Tensor<2>| x.neg().add_scalar(1.0);
    let ce = t.clone() * p.clone().log() + one_minus(t) * one_minus(p).log();
    ce.mean().neg().reshape([1])
}

/// A network being trained, with its optimizer state and step count.
pub struct Trainer {
    net: Net,
    optim: ModuleOptimizer,
    config: TrainConfig,
    device: Device,
    step: u64,
    /// The neighbour gather of the last batch size seen.
    taps: Option<Taps>,
}

impl Trainer {
    /// A new network of `net_config` drawn from `seed`, trained on the CPU.
    pub fn new(net_config: NetConfig, config: TrainConfig, seed: u64) -> Result<Trainer, NetError> {
        Trainer::on_device(net_config, config, seed, Device::flex())
    }

    /// Like [`Trainer::new`], on `device` (autodiff is enabled on it).
    pub fn on_device(
        net_config: NetConfig,
        config: TrainConfig,
        seed: u64,
        device: Device,
    ) -> Result<Trainer, NetError> {
        net_config.validate().map_err(NetError::Config)?;
        let device = device.autodiff();
        let net = Net::new(&net_config, seed, &device);
        Trainer::from_parts(net, config, None, 0)
    }

    /// A trainer continuing from `net` (moved to its device with autodiff), optionally with saved
    /// optimizer state, at step `step`.
    pub(crate) fn from_parts(
        net: Net,
        config: TrainConfig,
        optim: Option<ModuleOptimizer>,
        step: u64,
    ) -> Result<Trainer, NetError> {
        config.validate().map_err(NetError::Config)?;
        let device = net
            .devices()
            .first()
            .cloned()
            .unwrap_or_else(Device::flex)
            .autodiff();
        let net = net.train().fork(&device).with_stable_ids();
        Ok(Trainer {
            net,
            optim: optim.unwrap_or_else(|| config.build_optimizer()),
            config,
            device,
            step,
            taps: None,
        })
    }

    /// Runs one optimisation step on `batch` and returns its losses.
    pub fn step(&mut self, batch: &Batch) -> Result<Losses, NetError> {
        batch.check(&self.net.config)?;
        let (total, losses) = self.loss(batch);
        if !losses.total.is_finite() {
            return Err(NetError::Diverged {
                step: self.step,
                loss: losses.total,
            });
        }
        let grads = GradientsParams::from_grads(total.backward(), &self.net);
        let lr = self.config.learning_rate;
        self.net = self.optim.step(lr, self.net.clone(), grads);
        self.step += 1;
        Ok(losses)
    }

    /// The loss of the current network on a checked `batch`, as a tensor to differentiate and
    /// as numbers.
    fn loss(&mut self, batch: &Batch) -> (Tensor<1>, Losses) {
        let (n, a, s) = (
            batch.len(),
            self.net.config.num_actions,
            self.net.config.input,
        );
        let d = &self.device;
        if self.taps.as_ref().is_none_or(|t| t.len() != n) {
            self.taps = Some(Taps::new(n, &self.net.config, d));
        }
        let taps = self.taps.as_ref().expect("just built");
        let x = input_rows(&batch.inputs, n, s, d);
        let target_p = Tensor::<2>::from_data(TensorData::new(batch.policy.clone(), [n, a]), d);
        let target_v = Tensor::<1>::from_data(TensorData::new(batch.value.clone(), [n]), d);
        let illegal: Vec<bool> = batch.mask.iter().map(|&m| !m).collect();
        let illegal = Tensor::<2, Bool>::from_data(TensorData::new(illegal, [n, a]), d);

        let out = self.net.forward(x, taps);
        let logp = log_softmax(out.logits.mask_fill(illegal, -1.0e9), 1);
        let policy = (target_p * logp).sum_dim(1).mean().neg();
        let value = (out.value.reshape([n]) - target_v).square().mean();
        let zero = || Tensor::<1>::zeros([1], d);
        let ownership = match out.ownership {
            Some(predicted) => {
                let cells = self.net.config.input.cells();
                let target = TensorData::new(batch.ownership.clone(), [n, cells]);
                ownership_loss(predicted, Tensor::from_data(target, d))
            }
            None => zero(),
        };
        let score = match out.score {
            Some(predicted) => {
                let target = Tensor::<1>::from_data(TensorData::new(batch.score.clone(), [n]), d);
                (predicted.reshape([n]) - target).square().mean()
            }
            None => zero(),
        };
        let c = &self.config;
        let total = value.clone().mul_scalar(c.value_weight)
            + policy.clone()
            + ownership.clone().mul_scalar(c.ownership_weight)
            + score.clone().mul_scalar(c.score_weight);
        // One read back (each waits for the device).
        let parts = vec![total.clone(), value, policy, ownership, score];
        let numbers = host_vec(Tensor::cat(parts, 0).detach());
        let losses = Losses {
            total: numbers[0],
            value: numbers[1],
            policy: numbers[2],
            ownership: self.net.config.size.ownership.then_some(numbers[3]),
            score: self.net.config.size.score.then_some(numbers[4]),
        };
        (total, losses)
    }

    /// The inference form of the current weights, on the training device without autodiff.
    pub fn network(&self) -> InferenceNet {
        InferenceNet::from_net(&self.net, &self.device.clone().inner())
    }

    /// The trainable network.
    pub fn net(&self) -> &Net {
        &self.net
    }

    /// The optimizer (for saving its state).
    pub fn optimizer(&self) -> &ModuleOptimizer {
        &self.optim
    }

    /// The training configuration.
    pub fn config(&self) -> &TrainConfig {
        &self.config
    }

    /// Steps taken so far.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// The learning rate the next step will use.
    pub fn learning_rate(&self) -> f64 {
        self.config.learning_rate
    }

    /// Sets the learning rate from the next step on; the weights and the optimizer's state are
    /// kept, so the schedule (self-play's `[training]` one, per iteration) drives it.
    pub fn set_learning_rate(&mut self, learning_rate: f64) -> Result<(), NetError> {
        let config = TrainConfig {
            learning_rate,
            ..self.config
        };
        config.validate().map_err(NetError::Config)?;
        self.config = config;
        Ok(())
    }
}
