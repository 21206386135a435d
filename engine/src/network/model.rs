//! The trainable two-headed residual network (AlphaGo Zero layout) as a Burn module, with
//! KataGo's optional ownership and score heads as auxiliary training targets.
//!
//! Convolution weights are stored as `[out, in, k, k]` (the usual layout, so the saved file reads
//! like any conv net's) and run as matrix products on channels-last rows ([`super::layers`]).
//! The heads' linear layers therefore see each position's features cell-major:
//! `(cell, channel)`, not `(channel, cell)`.
//!
//! Weights are drawn from the caller's seed with our own generator rather than Burn's global one,
//! so two networks built with the same seed are identical even when built concurrently, and
//! parameter ids are derived from parameter paths so optimizer state survives a reload.

use burn::module::{Module, ModuleMapper, Param, ParamId};
use burn::nn::{BatchNorm, BatchNormConfig, Linear};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor, TensorData};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, Normal};

use super::config::NetConfig;
use super::layers::{Taps, add_per_position, global_pool, host_vec, input_rows, weight_matrix};
use crate::hash::fnv1a64;

/// A convolution without bias followed by batch normalisation.
#[derive(Module, Debug)]
pub struct ConvBn {
    /// Convolution weights `[out, in, k, k]`, k = 1 or 3 (no bias: the norm's shift replaces it).
    pub weight: Param<Tensor<4>>,
    /// Batch norm over the convolution's output channels.
    pub bn: BatchNorm,
}

impl ConvBn {
    fn forward(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let weight = self.weight.val();
        let y = if weight.dims()[2] == 1 {
            x.matmul(weight_matrix(weight))
        } else {
            taps.conv3x3(x, &weight_matrix(weight))
        };
        batch_norm_rows(&self.bn, y)
    }
}

/// Batch norm of `[rows, C]` activations over the rows. On an autodiff device it normalises with
/// the batch statistics and updates the running ones (momentum as in [`BatchNorm`], unbiased
/// running variance); elsewhere it applies the running statistics. Written out here because the
/// generic kernel transposes its input to channels-first twice per pass.
pub fn batch_norm_rows(bn: &BatchNorm, x: Tensor<2>) -> Tensor<2> {
    let gamma = bn.gamma.val().unsqueeze::<2>();
    let beta = bn.beta.val().unsqueeze::<2>();
    if !x.device().is_autodiff() {
        let var = bn.running_var.value().unsqueeze::<2>();
        let scale = gamma * (var + bn.epsilon).sqrt().recip();
        let shift = beta - bn.running_mean.value().unsqueeze::<2>() * scale.clone();
        return x * scale + shift;
    }
    let rows = x.dims()[0] as f64;
    let mean = x.clone().mean_dim(0);
    let centered = x - mean.clone();
    let var = centered.clone().square().mean_dim(0);
    let scale = (var.clone() + bn.epsilon).sqrt().recip() * gamma;
    let update = |state: &burn::module::RunningState<Tensor<1>>, batch: Tensor<2>| {
        let old = state.value_sync();
        let new = batch
            .detach()
            .reshape([old.dims()[0]])
            .to_device(&old.device());
        state.update(old * (1.0 - bn.momentum) + new * bn.momentum);
    };
    update(&bn.running_mean, mean);
    update(&bn.running_var, var * (rows / (rows - 1.0).max(1.0)));
    centered * scale + beta
}

/// Two 3x3 conv-BN layers with a skip connection, and global pooling between them where the
/// architecture asks ([`super::NetSize::global_pooling`]).
#[derive(Module, Debug)]
pub struct ResBlock {
    /// First layer (followed by ReLU).
    pub a: ConvBn,
    /// Second layer (its output is added to the block input before the ReLU).
    pub b: ConvBn,
    /// Global pooling: from each channel's mean and max over the board (`2C`) to a bias per
    /// channel added to every cell of the first layer's output.
    pub pool: Option<Linear>,
}

impl ResBlock {
    fn forward(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let mut h = relu(self.a.forward(x.clone(), taps));
        if let Some(pool) = &self.pool {
            let bias = pool.forward(global_pool(h.clone(), taps.len()));
            h = add_per_position(h, bias);
        }
        relu(self.b.forward(h, taps) + x)
    }
}

/// The trainable network: stem, residual tower, policy head and value head.
#[derive(Module, Debug)]
pub struct Net {
    /// 3x3 conv from the input planes to the tower width.
    pub stem: ConvBn,
    /// The residual tower.
    pub blocks: Vec<ResBlock>,
    /// Policy head 1x1 conv.
    pub policy_conv: ConvBn,
    /// Policy head linear layer to the action logits.
    pub policy_fc: Linear,
    /// Value head 1x1 conv.
    pub value_conv: ConvBn,
    /// Value head hidden linear layer.
    pub value_fc: Linear,
    /// Value head output layer (one unit, then tanh).
    pub value_out: Linear,
    /// Ownership head: a 1x1 convolution of the tower to one plane, then tanh.
    pub ownership: Option<ConvBn>,
    /// Score head: one linear unit on the value head's hidden layer.
    pub score_out: Option<Linear>,
    /// The architecture this network was built for.
    #[module(skip)]
    pub config: NetConfig,
}

/// Outputs of a forward pass: policy logits `[N, A]` and values in [-1, 1] `[N, 1]`, and the
/// auxiliary heads' where the network has them.
pub struct NetOutput {
    /// Unnormalised action scores.
    pub logits: Tensor<2>,
    /// Position values for the side to move.
    pub value: Tensor<2>,
    /// Each cell's final owner for the side to move, in [-1, 1], `[N, cells]`.
    pub ownership: Option<Tensor<2>>,
    /// The final score margin for the side to move over the board's cells, `[N, 1]`.
    pub score: Option<Tensor<2>>,
}

impl Net {
    /// A freshly initialised network of `config` on `device` (He-normal weights from `seed`).
    /// `config` must be valid ([`NetConfig::validate`]).
    pub fn new(config: &NetConfig, seed: u64, device: &Device) -> Net {
        let mut b = Builder {
            rng: SmallRng::seed_from_u64(seed),
            device,
        };
        let s = &config.size;
        let cells = config.input.cells();
        let net = Net {
            stem: b.conv_bn(config.input.planes, s.channels, 3),
            blocks: (0..s.blocks)
                .map(|i| ResBlock {
                    a: b.conv_bn(s.channels, s.channels, 3),
                    b: b.conv_bn(s.channels, s.channels, 3),
                    pool: s.pools(i).then(|| b.linear(2 * s.channels, s.channels)),
                })
                .collect(),
            policy_conv: b.conv_bn(s.channels, s.policy_channels, 1),
            policy_fc: b.linear(s.policy_channels * cells, config.num_actions),
            value_conv: b.conv_bn(s.channels, s.value_channels, 1),
            value_fc: b.linear(s.value_channels * cells, s.value_hidden),
            value_out: b.linear(s.value_hidden, 1),
            ownership: s.ownership.then(|| b.conv_bn(s.channels, 1, 1)),
            score_out: s.score.then(|| b.linear(s.value_hidden, 1)),
            config: *config,
        };
        net.with_stable_ids()
    }

    /// Forward pass on `taps.len()` positions given as `[N * cells, planes]` rows
    /// ([`super::layers::input_rows`]). Batch norm uses (and updates) batch statistics on an
    /// autodiff device and the running statistics elsewhere ([`batch_norm_rows`]).
    pub fn forward(&self, x: Tensor<2>, taps: &Taps) -> NetOutput {
        let n = taps.len();
        let mut x = relu(self.stem.forward(x, taps));
        for block in &self.blocks {
            x = block.forward(x, taps);
        }
        let per_position = |t: Tensor<2>| {
            let c = t.dims()[1];
            t.reshape([n, self.config.input.cells() * c])
        };
        let p = per_position(relu(self.policy_conv.forward(x.clone(), taps)));
        let ownership =
            (self.ownership.as_ref()).map(|o| per_position(o.forward(x.clone(), taps)).tanh());
        let v = per_position(relu(self.value_conv.forward(x, taps)));
        let v = relu(self.value_fc.forward(v));
        NetOutput {
            logits: self.policy_fc.forward(p),
            score: self.score_out.as_ref().map(|s| s.forward(v.clone())),
            value: self.value_out.forward(v).tanh(),
            ownership,
        }
    }

    /// Eval-mode logits (`n * A`) and values (`n`) of `n` encoded positions, on the host,
    /// with batch norm unfolded: a reference for [`super::InferenceNet`].
    pub fn predict(&self, inputs: &[f32], n: usize) -> (Vec<f32>, Vec<f32>) {
        let net = self.valid();
        let device = net.devices().first().cloned().unwrap_or_else(Device::flex);
        let taps = Taps::new(n, &self.config, &device);
        let x = input_rows(inputs, n, self.config.input, &device);
        let out = net.forward(x, &taps);
        (host_vec(out.logits), host_vec(out.value))
    }

    /// Replaces every parameter id by one derived from the parameter's path, so the same
    /// architecture always has the same ids (optimizer state is keyed by them).
    pub fn with_stable_ids(self) -> Net {
        self.map(&mut StableIds { path: Vec::new() })
    }
}

/// Draws initial weights.
struct Builder<'a> {
    rng: SmallRng,
    device: &'a Device,
}

impl Builder<'_> {
    /// He-normal values for a layer with `fan_in` inputs.
    fn he<const D: usize>(&mut self, shape: [usize; D], fan_in: usize) -> Param<Tensor<D>> {
        let std = (2.0 / fan_in as f32).sqrt();
        let normal = Normal::new(0.0, std).expect("a positive standard deviation");
        let len = shape.iter().product();
        let values: Vec<f32> = (0..len).map(|_| normal.sample(&mut self.rng)).collect();
        Param::from_tensor(Tensor::from_data(
            TensorData::new(values, shape),
            self.device,
        ))
    }

    fn conv_bn(&mut self, cin: usize, cout: usize, k: usize) -> ConvBn {
        ConvBn {
            weight: self.he([cout, cin, k, k], cin * k * k),
            bn: BatchNormConfig::new(cout).init(self.device),
        }
    }

    fn linear(&mut self, inputs: usize, outputs: usize) -> Linear {
        let zeros = Tensor::zeros([outputs], self.device);
        Linear {
            weight: self.he([inputs, outputs], inputs),
            bias: Some(Param::from_tensor(zeros)),
        }
    }
}

/// Maps each float parameter to an id hashed from its path.
struct StableIds {
    path: Vec<String>,
}

impl ModuleMapper for StableIds {
    fn enter_module(&mut self, name: &str, _container_type: &str) {
        self.path.push(name.to_string());
    }

    fn exit_module(&mut self, _name: &str, _container_type: &str) {
        self.path.pop();
    }

    fn map_float<const D: usize>(&mut self, param: Param<Tensor<D>>) -> Param<Tensor<D>> {
        let (_, value, mapper) = param.consume();
        let id = fnv1a64(self.path.join(".").as_bytes());
        Param::from_mapped_value(ParamId::from(id), value, mapper)
    }
}
