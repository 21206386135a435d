//! The inference form of a trained [`Net`]: batch norm folded into the convolutions.
//!
//! In eval mode batch norm is an affine map per channel, so it merges into the preceding
//! convolution's weights and a bias: one pass over the activations per layer instead of two,
//! and never an autodiff graph. On the CPU the folded weights are packed for the hand-written
//! kernels of [`super::cpu`]; on any other device (wgpu, CUDA, ROCm) they run as a plain Burn
//! tensor program on the device the weights live on, a batch at a time. KataGo's auxiliary
//! heads, which only analysis asks for, always run as that tensor program (on the CPU through
//! Burn's `flex` backend), so the packed kernels stay the search's two heads.

use std::sync::Arc;

use burn::module::Module;
use burn::nn::{BatchNorm, Linear};
use burn::tensor::activation::relu;
use burn::tensor::{Device, Tensor, TensorData};

use super::config::NetConfig;
use super::cpu::{CpuNet, HostConv, HostLinear, HostNet};
use super::device::is_cpu;
use super::kernels::Isa;
use super::layers::{Taps, add_per_position, global_pool, host_vec, input_rows, weight_matrix};
use super::model::{ConvBn, Net};
use crate::evaluators::Heads;

/// The network in inference form (eval-mode batch norm folded in). Cheap to clone: the weights
/// are shared.
#[derive(Clone, Debug)]
pub struct InferenceNet {
    config: NetConfig,
    device: Device,
    engine: Engine,
    /// The tensor program that runs the auxiliary heads, where the net has any.
    heads: Option<Arc<TensorNet>>,
}

/// How the folded network runs.
#[derive(Clone, Debug)]
enum Engine {
    /// Packed for the CPU kernels.
    Cpu(Arc<CpuNet>),
    /// As tensor operations on the weights' device.
    Tensors(Arc<TensorNet>),
}

impl InferenceNet {
    /// Folds `net` (in any mode: its running statistics are used) onto `device`: the CPU kernels
    /// for the CPU device, tensor operations elsewhere.
    pub fn from_net(net: &Net, device: &Device) -> InferenceNet {
        if is_cpu(device) {
            InferenceNet::on_cpu(net, Isa::detect())
        } else {
            InferenceNet::tensor_program(net, device)
        }
    }

    /// Folds `net` into a tensor program on `device`, whatever the device (the form every
    /// non-CPU device runs; on the CPU, a baseline for the kernels).
    pub fn tensor_program(net: &Net, device: &Device) -> InferenceNet {
        let host = folded(net);
        let program = Arc::new(TensorNet::new(&host, device));
        InferenceNet {
            config: net.config,
            device: device.clone(),
            heads: host.has_heads().then(|| program.clone()),
            engine: Engine::Tensors(program),
        }
    }

    /// Folds `net` for the CPU kernels of `isa`, which must be one of [`Isa::available`] (the
    /// default is the best, [`Isa::detect`]; benchmarks compare the others).
    pub fn on_cpu(net: &Net, isa: Isa) -> InferenceNet {
        assert!(
            Isa::available().contains(&isa),
            "this CPU cannot run the {isa:?} kernels"
        );
        let host = folded(net);
        InferenceNet {
            config: net.config,
            device: Device::flex(),
            heads: (host.has_heads()).then(|| Arc::new(TensorNet::new(&host, &Device::flex()))),
            engine: Engine::Cpu(Arc::new(CpuNet::with_isa(&host, isa))),
        }
    }

    /// The architecture.
    pub fn config(&self) -> &NetConfig {
        &self.config
    }

    /// The device the weights live on.
    pub fn device(&self) -> &Device {
        &self.device
    }

    /// Runs `n` encoded positions (`inputs.len() == n * planes * H * W`, each laid out as
    /// [`crate::Game::encode`] writes it) and returns the logits (`n * A`, row-major) and values
    /// (`n`) on the host.
    pub fn predict(&self, inputs: &[f32], n: usize) -> (Vec<f32>, Vec<f32>) {
        match &self.engine {
            Engine::Cpu(cpu) => {
                let (mut logits, mut values) = self.outputs(n);
                cpu.predict_into(inputs, n, &mut logits, &mut values);
                (logits, values)
            }
            Engine::Tensors(t) => t.predict(inputs, n, &self.device),
        }
    }

    /// [`InferenceNet::predict`] with the batch split over up to `threads` threads (the rayon
    /// pool's, which keep their buffers between calls), each running its share through the
    /// network. A device other than the CPU takes the batch whole.
    pub fn predict_threads(
        &self,
        inputs: &[f32],
        n: usize,
        threads: usize,
    ) -> (Vec<f32>, Vec<f32>) {
        let threads = threads.clamp(1, n.max(1));
        if threads == 1 || !is_cpu(&self.device) {
            return self.predict(inputs, n);
        }
        let (len, a) = (self.config.input.len(), self.config.num_actions);
        let (mut logits, mut values) = self.outputs(n);
        let per = n.div_ceil(threads);
        let parts = inputs[..n * len]
            .chunks(per * len)
            .zip(logits.chunks_mut(per * a))
            .zip(values.chunks_mut(per));
        rayon::scope(|scope| {
            for ((input, logits), values) in parts {
                scope.spawn(move |_| {
                    let (l, v) = self.predict(input, values.len());
                    logits.copy_from_slice(&l);
                    values.copy_from_slice(&v);
                });
            }
        });
        (logits, values)
    }

    /// The auxiliary heads' predictions for `n` encoded positions (laid out as for
    /// [`InferenceNet::predict`]), the score in points; `None` for a net without those heads.
    pub fn heads(&self, inputs: &[f32], n: usize) -> Option<Vec<Heads>> {
        let program = self.heads.as_ref()?;
        let device = match &self.engine {
            Engine::Cpu(_) => Device::flex(),
            Engine::Tensors(_) => self.device.clone(),
        };
        Some(program.heads(inputs, n, &device))
    }

    fn outputs(&self, n: usize) -> (Vec<f32>, Vec<f32>) {
        (vec![0.0; n * self.config.num_actions], vec![0.0; n])
    }
}

/// `net`'s layers on the host, batch norm folded in.
fn folded(net: &Net) -> HostNet {
    let net = net.valid();
    HostNet {
        config: net.config,
        stem: fold(&net.stem),
        blocks: net
            .blocks
            .iter()
            .map(|b| (fold(&b.a), fold(&b.b)))
            .collect(),
        pools: (net.blocks.iter())
            .map(|b| b.pool.as_ref().map(linear))
            .collect(),
        policy_conv: fold(&net.policy_conv),
        value_conv: fold(&net.value_conv),
        policy_fc: linear(&net.policy_fc),
        value_fc: linear(&net.value_fc),
        value_out: linear(&net.value_out),
        ownership: net.ownership.as_ref().map(fold),
        score_out: net.score_out.as_ref().map(linear),
    }
}

/// Merges eval-mode batch norm into the convolution before it: `w' = w * s`,
/// `b' = beta - mean * s` with `s = gamma / sqrt(var + eps)` per output channel.
fn fold(layer: &ConvBn) -> HostConv {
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

fn linear(layer: &Linear) -> HostLinear {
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

/// A convolution as a `[k * k * C_in, C_out]` matrix and a bias, batch norm folded in.
#[derive(Clone, Debug)]
struct FusedConv {
    weight: Tensor<2>,
    bias: Tensor<2>,
    three_by_three: bool,
}

impl FusedConv {
    fn new(conv: &HostConv, device: &Device) -> FusedConv {
        let w = Tensor::<4>::from_data(TensorData::new(conv.weight.clone(), conv.dims), device);
        FusedConv {
            weight: weight_matrix(w),
            bias: Tensor::from_data(
                TensorData::new(conv.bias.clone(), [1, conv.dims[0]]),
                device,
            ),
            three_by_three: conv.dims[2] == 3,
        }
    }

    fn forward(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let y = if self.three_by_three {
            taps.conv3x3(x, &self.weight)
        } else {
            x.matmul(self.weight.clone())
        };
        y + self.bias.clone()
    }
}

/// A linear layer's weight `[in, out]` and bias `[1, out]`.
#[derive(Clone, Debug)]
struct Dense {
    weight: Tensor<2>,
    bias: Tensor<2>,
}

impl Dense {
    fn new(layer: &HostLinear, device: &Device) -> Dense {
        Dense {
            weight: Tensor::from_data(TensorData::new(layer.weight.clone(), layer.dims), device),
            bias: Tensor::from_data(
                TensorData::new(layer.bias.clone(), [1, layer.dims[1]]),
                device,
            ),
        }
    }

    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        x.matmul(self.weight.clone()) + self.bias.clone()
    }
}

/// The folded network as tensors on a device.
#[derive(Debug)]
struct TensorNet {
    config: NetConfig,
    stem: FusedConv,
    blocks: Vec<(FusedConv, FusedConv)>,
    pools: Vec<Option<Dense>>,
    policy_conv: FusedConv,
    policy_fc: Dense,
    value_conv: FusedConv,
    value_fc: Dense,
    value_out: Dense,
    ownership: Option<FusedConv>,
    score_out: Option<Dense>,
    /// The gather for a full chunk of positions, built once.
    chunk_taps: Taps,
}

impl TensorNet {
    fn new(f: &HostNet, device: &Device) -> TensorNet {
        let conv = |c: &HostConv| FusedConv::new(c, device);
        TensorNet {
            config: f.config,
            stem: conv(&f.stem),
            blocks: f.blocks.iter().map(|(a, b)| (conv(a), conv(b))).collect(),
            pools: (f.pools.iter())
                .map(|p| p.as_ref().map(|l| Dense::new(l, device)))
                .collect(),
            policy_conv: conv(&f.policy_conv),
            policy_fc: Dense::new(&f.policy_fc, device),
            value_conv: conv(&f.value_conv),
            value_fc: Dense::new(&f.value_fc, device),
            value_out: Dense::new(&f.value_out, device),
            ownership: f.ownership.as_ref().map(conv),
            score_out: f.score_out.as_ref().map(|l| Dense::new(l, device)),
            chunk_taps: Taps::new(Taps::chunk_positions(&f.config, device), &f.config, device),
        }
    }

    /// Policy logits `[N, A]` and values in [-1, 1] `[N, 1]` for `taps.len()` positions given as
    /// `[N * cells, planes]` rows.
    fn forward(&self, x: Tensor<2>, taps: &Taps) -> (Tensor<2>, Tensor<2>) {
        let n = taps.len();
        let x = self.tower(x, taps);
        let cells = self.config.input.cells();
        let p = relu(self.policy_conv.forward(x.clone(), taps));
        let p = p.reshape([n, cells * self.config.size.policy_channels]);
        let v = self.value_hidden(x, taps);
        (self.policy_fc.forward(p), self.value_out.forward(v).tanh())
    }

    /// The stem and the residual tower: `[N * cells, C]` features.
    fn tower(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let mut x = relu(self.stem.forward(x, taps));
        for ((a, b), pool) in self.blocks.iter().zip(&self.pools) {
            let mut h = relu(a.forward(x.clone(), taps));
            if let Some(pool) = pool {
                let bias = pool.forward(global_pool(h.clone(), taps.len()));
                h = add_per_position(h, bias);
            }
            x = relu(b.forward(h, taps) + x);
        }
        x
    }

    /// The value head's hidden layer `[N, hidden]` on the tower's features.
    fn value_hidden(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2> {
        let cells = self.config.input.cells();
        let v = relu(self.value_conv.forward(x, taps));
        let v = v.reshape([taps.len(), cells * self.config.size.value_channels]);
        relu(self.value_fc.forward(v))
    }

    /// [`InferenceNet::heads`]: ownership (tanh of its 1x1 convolution) and the score head (trained
    /// on the margin over the board's cells, so scaled back to points).
    fn heads(&self, inputs: &[f32], n: usize, device: &Device) -> Vec<Heads> {
        let s = self.config.input;
        let cells = s.cells();
        let taps = Taps::new(n, &self.config, device);
        let x = self.tower(input_rows(&inputs[..n * s.len()], n, s, device), &taps);
        let ownership =
            (self.ownership.as_ref()).map(|o| host_vec(o.forward(x.clone(), &taps).tanh()));
        let score =
            (self.score_out.as_ref()).map(|d| host_vec(d.forward(self.value_hidden(x, &taps))));
        (0..n)
            .map(|i| Heads {
                ownership: ownership
                    .as_ref()
                    .map(|o| o[i * cells..(i + 1) * cells].to_vec()),
                score: score.as_ref().map(|s| s[i] * cells as f32),
            })
            .collect()
    }

    /// [`InferenceNet::predict`] in chunks that keep each layer's data in cache.
    fn predict(&self, inputs: &[f32], n: usize, device: &Device) -> (Vec<f32>, Vec<f32>) {
        let s = self.config.input;
        let per = self.chunk_taps.len();
        let (mut logits, mut values) = (Vec::new(), Vec::new());
        for chunk in inputs[..n * s.len()].chunks(per * s.len()) {
            let m = chunk.len() / s.len();
            let tail;
            let taps = if m == per {
                &self.chunk_taps
            } else {
                tail = Taps::new(m, &self.config, device);
                &tail
            };
            let (l, v) = self.forward(input_rows(chunk, m, s, device), taps);
            // One read back per chunk (each waits for the device): `[m, A + 1]` rows.
            let rows = host_vec(Tensor::cat(vec![l, v], 1));
            for row in rows.chunks_exact(self.config.num_actions + 1) {
                let (l, v) = row.split_at(self.config.num_actions);
                logits.extend_from_slice(l);
                values.extend_from_slice(v);
            }
        }
        (logits, values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::game::Shape;
    use crate::network::{NetSize, TrainConfig, Trainer};

    /// A net of `size` for `input` with a few training steps behind it, so batch norm's running
    /// statistics are not the identity.
    fn trained(input: Shape, actions: usize, size: NetSize) -> Net {
        let config = NetConfig {
            input,
            num_actions: actions,
            size,
        };
        let mut trainer = Trainer::new(config, TrainConfig::default(), 3).expect("valid");
        let n = 32;
        let inputs: Vec<f32> = (0..n * input.len())
            .map(|i| ((i * 7 + i / 5) % 3 == 0) as u8 as f32)
            .collect();
        let batch = crate::network::Batch {
            inputs,
            policy: (0..n * actions)
                .map(|i| if i % actions == 0 { 1.0 } else { 0.0 })
                .collect(),
            value: (0..n).map(|i| (i % 3) as f32 - 1.0).collect(),
            mask: vec![true; n * actions],
            ..Default::default()
        };
        for _ in 0..3 {
            trainer.step(&batch).expect("finite");
        }
        trainer.net().valid()
    }

    #[test]
    fn every_engine_matches_the_plain_net() {
        let shape = |planes, height, width| Shape {
            planes,
            height,
            width,
        };
        let mut odd = NetSize::new(2, 40);
        (odd.policy_channels, odd.value_channels, odd.value_hidden) = (3, 5, 20);
        let pooled = |blocks, channels| NetSize {
            global_pooling: true,
            ..NetSize::new(blocks, channels)
        };
        let nets = [
            (shape(2, 6, 7), 7, NetSize::new(2, 64)),
            (shape(17, 9, 9), 82, NetSize::new(1, 64)),
            (shape(2, 3, 3), 9, NetSize::new(2, 32)),
            (shape(3, 5, 4), 11, odd),
            (shape(17, 7, 7), 50, pooled(4, 32)),
            (shape(3, 5, 4), 11, pooled(2, 40)),
        ];
        for (input, actions, size) in nets {
            let net = trained(input, actions, size);
            let n = 70;
            let inputs: Vec<f32> = (0..n * input.len())
                .map(|i| ((i * 13 + i / 7) % 4 == 0) as u8 as f32)
                .collect();
            let (want_p, want_v) = net.predict(&inputs, n);
            let mut engines: Vec<InferenceNet> = Isa::available()
                .into_iter()
                .map(|isa| InferenceNet::on_cpu(&net, isa))
                .collect();
            engines.push(InferenceNet::tensor_program(&net, &Device::flex()));
            for engine in engines {
                for threads in [1, 3] {
                    let (p, v) = engine.predict_threads(&inputs, n, threads);
                    let close = |a: &[f32], b: &[f32]| {
                        a.iter()
                            .zip(b)
                            .all(|(x, y)| (x - y).abs() < 1e-4 * (1.0 + y.abs()))
                    };
                    assert_eq!((p.len(), v.len()), (want_p.len(), want_v.len()));
                    assert!(
                        close(&p, &want_p) && close(&v, &want_v),
                        "{input:?} {size:?} {:?}",
                        engine.engine
                    );
                }
            }
        }
    }

    #[test]
    fn the_auxiliary_heads_match_the_plain_net_and_are_absent_without_them() {
        let input = Shape {
            planes: 3,
            height: 5,
            width: 5,
        };
        let size = NetSize {
            ownership: true,
            score: true,
            ..NetSize::new(1, 16)
        };
        let config = NetConfig {
            input,
            num_actions: 26,
            size,
        };
        let net = Net::new(&config, 7, &Device::flex());
        let n = 3;
        let inputs: Vec<f32> = (0..n * input.len())
            .map(|i| ((i * 5 + i / 3) % 3 == 0) as u8 as f32)
            .collect();
        let device = Device::flex();
        let taps = Taps::new(n, &config, &device);
        let want = net.forward(input_rows(&inputs, n, input, &device), &taps);
        let (owners, scores) = (
            host_vec(want.ownership.unwrap()),
            host_vec(want.score.unwrap()),
        );
        let engines = [
            InferenceNet::from_net(&net, &device),
            InferenceNet::tensor_program(&net, &device),
        ];
        for engine in engines {
            let heads = engine.heads(&inputs, n).expect("the net has heads");
            assert_eq!(heads.len(), n);
            for (i, h) in heads.iter().enumerate() {
                let ownership = h.ownership.as_ref().expect("an ownership head");
                for (got, want) in ownership.iter().zip(&owners[i * 25..(i + 1) * 25]) {
                    assert!((got - want).abs() < 1e-4, "{got} vs {want}");
                }
                let score = h.score.expect("a score head");
                assert!(
                    (score - 25.0 * scores[i]).abs() < 1e-3,
                    "{score} vs {}",
                    scores[i]
                );
            }
        }
        let plain = Net::new(
            &NetConfig {
                size: NetSize::new(1, 16),
                ..config
            },
            7,
            &device,
        );
        assert!(
            InferenceNet::from_net(&plain, &device)
                .heads(&inputs, n)
                .is_none()
        );
    }
}
