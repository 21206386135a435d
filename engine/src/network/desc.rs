//! The network's description: its layers, listed once, and the folded form every inference
//! backend is built from (KataGo's `desc.h`).
//!
//! [`Layers`] lists the layers in forward order, whatever form a layer takes: the trainable
//! [`super::Net`] is `Layers` of Burn modules (so a checkpoint's tensor names are its field
//! names), [`HostNet`] is `Layers` of host arrays with batch norm folded into each convolution,
//! and each backend of [`super::infer`] builds its own form from a `HostNet`.
//!
//! Two kinds of head sit on the tower. The output heads, policy and value, are what the search
//! reads, and every form runs them. The auxiliary heads, KataGo's ownership and score, are
//! training targets that only analysis reads; an architecture has them where it asks
//! ([`super::NetSize::has_auxiliary_heads`]).

use burn::module::Module;
use burn::nn::{BatchNorm, Linear};

use super::config::NetConfig;
use super::layers::{ConvBn, host_vec};

/// The network's layers in forward order: stem, residual tower, output heads, auxiliary heads.
/// `C` is the form of a convolution, `L` that of a linear layer.
#[derive(Module, Debug)]
pub struct Layers<C, L> {
    /// 3x3 conv from the input planes to the tower width.
    pub stem: C,
    /// The residual tower.
    pub blocks: Vec<Block<C, L>>,
    /// Policy head 1x1 conv.
    pub policy_conv: C,
    /// Policy head linear layer to the action logits.
    pub policy_fc: L,
    /// Value head 1x1 conv.
    pub value_conv: C,
    /// Value head hidden linear layer.
    pub value_fc: L,
    /// Value head output layer (one unit, then tanh).
    pub value_out: L,
    /// Ownership head (auxiliary): a 1x1 convolution of the tower to one plane, then tanh.
    pub ownership: Option<C>,
    /// Score head (auxiliary): one linear unit on the value head's hidden layer.
    pub score_out: Option<L>,
    /// The architecture these layers were built for.
    #[module(skip)]
    pub config: NetConfig,
}

/// A residual block: two 3x3 convolutions with a skip connection, and global pooling between
/// them where the architecture asks ([`super::NetSize::global_pooling`]).
#[derive(Module, Debug)]
pub struct Block<C, L> {
    /// First layer (followed by ReLU).
    pub a: C,
    /// Second layer (its output is added to the block input before the ReLU).
    pub b: C,
    /// Global pooling: from each channel's mean and max over the board (`2C`) to a bias per
    /// channel added to every cell of the first layer's output.
    pub pool: Option<L>,
}

/// Makes the layers of one form of the net from their shapes ([`Layers::build`]).
pub trait MakeLayers {
    /// A convolution.
    type Conv;
    /// A linear layer.
    type Linear;
    /// A `k x k` convolution from `cin` to `cout` channels.
    fn conv(&mut self, cin: usize, cout: usize, k: usize) -> Self::Conv;
    /// A linear layer from `inputs` to `outputs` units.
    fn linear(&mut self, inputs: usize, outputs: usize) -> Self::Linear;
}

impl<C, L> Layers<C, L> {
    /// The layers of `config` (which must be valid, [`NetConfig::validate`]), each made by
    /// `make` from its shape, in forward order.
    pub fn build<M: MakeLayers<Conv = C, Linear = L>>(config: &NetConfig, make: &mut M) -> Self {
        let s = &config.size;
        let cells = config.input.cells();
        Layers {
            stem: make.conv(config.input.planes, s.channels, 3),
            blocks: (0..s.blocks)
                .map(|i| Block {
                    a: make.conv(s.channels, s.channels, 3),
                    b: make.conv(s.channels, s.channels, 3),
                    pool: s.pools(i).then(|| make.linear(2 * s.channels, s.channels)),
                })
                .collect(),
            policy_conv: make.conv(s.channels, s.policy_channels, 1),
            policy_fc: make.linear(s.policy_channels * cells, config.num_actions),
            value_conv: make.conv(s.channels, s.value_channels, 1),
            value_fc: make.linear(s.value_channels * cells, s.value_hidden),
            value_out: make.linear(s.value_hidden, 1),
            ownership: s.ownership.then(|| make.conv(s.channels, 1, 1)),
            score_out: s.score.then(|| make.linear(s.value_hidden, 1)),
            config: *config,
        }
    }

    /// The same layers in another form: each convolution through `conv`, each linear layer
    /// through `linear`.
    pub fn map_layers<C2, L2>(
        &self,
        mut conv: impl FnMut(&C) -> C2,
        mut linear: impl FnMut(&L) -> L2,
    ) -> Layers<C2, L2> {
        Layers {
            stem: conv(&self.stem),
            blocks: (self.blocks.iter())
                .map(|b| b.map_layers(&mut conv, &mut linear))
                .collect(),
            policy_conv: conv(&self.policy_conv),
            policy_fc: linear(&self.policy_fc),
            value_conv: conv(&self.value_conv),
            value_fc: linear(&self.value_fc),
            value_out: linear(&self.value_out),
            ownership: self.ownership.as_ref().map(&mut conv),
            score_out: self.score_out.as_ref().map(&mut linear),
            config: self.config,
        }
    }
}

impl<C, L> Block<C, L> {
    /// The same block in another form ([`Layers::map_layers`]).
    pub fn map_layers<C2, L2>(
        &self,
        conv: &mut impl FnMut(&C) -> C2,
        linear: &mut impl FnMut(&L) -> L2,
    ) -> Block<C2, L2> {
        Block {
            a: conv(&self.a),
            b: conv(&self.b),
            pool: self.pool.as_ref().map(linear),
        }
    }
}

/// A convolution with batch norm folded in, on the host.
#[derive(Clone, Debug)]
pub struct HostConv {
    /// Weights, `[cout, cin, k, k]`.
    pub weight: Vec<f32>,
    /// Bias, `[cout]`.
    pub bias: Vec<f32>,
    /// `[cout, cin, k, k]`.
    pub dims: [usize; 4],
}

/// A linear layer on the host.
#[derive(Clone, Debug)]
pub struct HostLinear {
    /// Weights, `[in, out]`.
    pub weight: Vec<f32>,
    /// Bias, `[out]`.
    pub bias: Vec<f32>,
    /// `[in, out]`.
    pub dims: [usize; 2],
}

/// The net in inference form, on the host and backend-neutral: batch norm folded into the
/// convolutions. In eval mode batch norm is an affine map per channel, so it merges into the
/// preceding convolution's weights and a bias: one pass over the activations per layer instead
/// of two, and never an autodiff graph.
pub type HostNet = Layers<HostConv, HostLinear>;

impl HostNet {
    /// `net`'s layers (in any mode: its running statistics are used) with batch norm folded in.
    pub fn fold(net: &Layers<ConvBn, Linear>) -> HostNet {
        net.valid().map_layers(fold_conv, host_linear)
    }
}

/// Merges eval-mode batch norm into the convolution before it: `w' = w * s`,
/// `b' = beta - mean * s` with `s = gamma / sqrt(var + eps)` per output channel.
fn fold_conv(layer: &ConvBn) -> HostConv {
    let weight = layer.weight.val();
    let dims = weight.dims();
    let mut w = host_vec(weight);
    let (scale, bias) = bn_affine(&layer.bn);
    let per_out = w.len() / dims[0];
    for (row, s) in w.chunks_exact_mut(per_out).zip(&scale) {
        row.iter_mut().for_each(|x| *x *= s);
    }
    HostConv {
        weight: w,
        bias,
        dims,
    }
}

/// Eval-mode batch norm as a per-channel `(scale, shift)`.
fn bn_affine(bn: &BatchNorm) -> (Vec<f32>, Vec<f32>) {
    let gamma = host_vec(bn.gamma.val());
    let beta = host_vec(bn.beta.val());
    let mean = host_vec(bn.running_mean.value());
    let var = host_vec(bn.running_var.value());
    let scale: Vec<f32> = (0..gamma.len())
        .map(|c| gamma[c] / (var[c] + bn.epsilon as f32).sqrt())
        .collect();
    let shift = (0..gamma.len())
        .map(|c| beta[c] - mean[c] * scale[c])
        .collect();
    (scale, shift)
}

fn host_linear(layer: &Linear) -> HostLinear {
    let weight = layer.weight.val();
    let dims = weight.dims();
    let bias = match &layer.bias {
        Some(b) => host_vec(b.val()),
        None => vec![0.0; dims[1]],
    };
    HostLinear {
        weight: host_vec(weight),
        bias,
        dims,
    }
}
