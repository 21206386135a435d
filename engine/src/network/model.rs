//! The trainable two-headed residual network (AlphaGo Zero layout) as a Burn module, with
//! KataGo's optional auxiliary heads (ownership, score) as training targets, and the forward pass
//! of the Burn tensor program, which the trainable net and the folded inference net
//! ([`super::infer`]) share.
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
use burn::nn::{BatchNormConfig, Linear};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor, TensorData};
use rand::SeedableRng;
use rand::rngs::SmallRng;
use rand_distr::{Distribution, Normal};

use super::config::NetConfig;
use super::desc::{Block, Layers, MakeLayers};
use super::layers::{
    ConvBn, RowConv, RowLinear, Taps, add_per_position, global_pool, host_vec, input_rows,
};
use crate::hash::fnv1a64;

/// The trainable network: the layers of [`Layers`] as Burn modules.
pub type Net = Layers<ConvBn, Linear>;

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

impl<C: RowConv, L: RowLinear> Block<C, L> {
    fn forward(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let mut h = relu(self.a.forward(x.clone(), taps));
        if let Some(pool) = &self.pool {
            let bias = pool.forward(global_pool(h.clone(), taps.len()));
            h = add_per_position(h, bias);
        }
        relu(self.b.forward(h, taps) + x)
    }
}

/// The forward pass on `taps.len()` positions given as `[N * cells, planes]` rows
/// ([`super::layers::input_rows`]), in parts: the tower, then each head on its features.
impl<C: RowConv, L: RowLinear> Layers<C, L> {
    /// Every head's outputs.
    pub fn forward(&self, x: Tensor<2>, taps: &Taps) -> NetOutput {
        let x = self.tower(x, taps);
        let hidden = self.value_hidden(x.clone(), taps);
        NetOutput {
            logits: self.policy_logits(x.clone(), taps),
            ownership: self.owners(x, taps),
            score: self.score(hidden.clone()),
            value: self.values(hidden),
        }
    }

    /// The stem and the residual tower: `[N * cells, C]` features.
    pub fn tower(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let mut x = relu(self.stem.forward(x, taps));
        for block in &self.blocks {
            x = block.forward(x, taps);
        }
        x
    }

    /// The policy head on the tower's features: logits `[N, A]`.
    pub fn policy_logits(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let p = relu(self.policy_conv.forward(x, taps));
        self.policy_fc.forward(self.per_position(p, taps))
    }

    /// The value head's hidden layer on the tower's features, `[N, hidden]`.
    pub fn value_hidden(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let v = relu(self.value_conv.forward(x, taps));
        relu(self.value_fc.forward(self.per_position(v, taps)))
    }

    /// The value head's output on its hidden layer: values in [-1, 1], `[N, 1]`.
    pub fn values(&self, hidden: Tensor<2>) -> Tensor<2> {
        self.value_out.forward(hidden).tanh()
    }

    /// The ownership head on the tower's features, `[N, cells]`, where the net has it.
    pub fn owners(&self, x: Tensor<2>, taps: &Taps) -> Option<Tensor<2>> {
        let o = self.ownership.as_ref()?.forward(x, taps);
        Some(self.per_position(o, taps).tanh())
    }

    /// The score head on the value head's hidden layer, `[N, 1]`, where the net has it.
    pub fn score(&self, hidden: Tensor<2>) -> Option<Tensor<2>> {
        Some(self.score_out.as_ref()?.forward(hidden))
    }

    /// `[N * cells, c]` rows as `[N, cells * c]`, a position per row.
    fn per_position(&self, t: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let c = t.dims()[1];
        t.reshape([taps.len(), self.config.input.cells() * c])
    }
}

impl Net {
    /// A freshly initialised network of `config` on `device` (He-normal weights from `seed`).
    /// `config` must be valid ([`NetConfig::validate`]).
    pub fn new(config: &NetConfig, seed: u64, device: &Device) -> Net {
        let mut b = Builder {
            rng: SmallRng::seed_from_u64(seed),
            device,
        };
        Layers::build(config, &mut b).with_stable_ids()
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
}

impl MakeLayers for Builder<'_> {
    type Conv = ConvBn;
    type Linear = Linear;

    fn conv(&mut self, cin: usize, cout: usize, k: usize) -> ConvBn {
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
