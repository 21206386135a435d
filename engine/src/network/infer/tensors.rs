//! The tensor-program backend: the folded net ([`HostNet`]) as Burn tensors on a device, run
//! by the forward pass the trainable net uses ([`crate::network::model`]), a batch at a time. It
//! runs on every device but the CPU, and the auxiliary heads on the CPU too.

use burn::tensor::{Device, Tensor, TensorData};

use crate::evaluators::AuxiliaryHeads;
use crate::network::desc::{HostConv, HostLinear, HostNet, Layers};
use crate::network::layers::{RowConv, RowLinear, Taps, host_vec, input_rows, weight_matrix};

/// A convolution as a `[k * k * C_in, C_out]` matrix and a bias, batch norm folded in.
#[derive(Clone, Debug)]
pub struct FusedConv {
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
}

impl RowConv for FusedConv {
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
pub struct Dense {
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
}

impl RowLinear for Dense {
    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        x.matmul(self.weight.clone()) + self.bias.clone()
    }
}

/// The folded network as tensors on a device.
#[derive(Debug)]
pub struct TensorNet {
    layers: Layers<FusedConv, Dense>,
    /// The gather for a full chunk of positions, built once.
    chunk_taps: Taps,
}

impl TensorNet {
    /// `net` uploaded to `device`.
    pub fn new(net: &HostNet, device: &Device) -> TensorNet {
        TensorNet {
            layers: net.map_layers(|c| FusedConv::new(c, device), |l| Dense::new(l, device)),
            chunk_taps: Taps::new(
                Taps::chunk_positions(&net.config, device),
                &net.config,
                device,
            ),
        }
    }

    /// [`super::InferenceNet::predict`] in chunks that keep each layer's data in cache.
    pub fn predict(&self, inputs: &[f32], n: usize, device: &Device) -> (Vec<f32>, Vec<f32>) {
        let config = &self.layers.config;
        let s = config.input;
        let per = self.chunk_taps.len();
        let (mut logits, mut values) = (Vec::new(), Vec::new());
        for chunk in inputs[..n * s.len()].chunks(per * s.len()) {
            let m = chunk.len() / s.len();
            let tail;
            let taps = if m == per {
                &self.chunk_taps
            } else {
                tail = Taps::new(m, config, device);
                &tail
            };
            let (l, v) = self.output_heads(input_rows(chunk, m, s, device), taps);
            // One read back per chunk (each waits for the device): `[m, A + 1]` rows.
            let rows = host_vec(Tensor::cat(vec![l, v], 1));
            for row in rows.chunks_exact(config.num_actions + 1) {
                let (l, v) = row.split_at(config.num_actions);
                logits.extend_from_slice(l);
                values.extend_from_slice(v);
            }
        }
        (logits, values)
    }

    /// The output heads, policy logits `[N, A]` and values in [-1, 1] `[N, 1]`, of
    /// `taps.len()` positions given as `[N * cells, planes]` rows.
    fn output_heads(&self, x: Tensor<2>, taps: &Taps) -> (Tensor<2>, Tensor<2>) {
        let net = &self.layers;
        let x = net.tower(x, taps);
        let hidden = net.value_hidden(x.clone(), taps);
        (net.policy_logits(x, taps), net.values(hidden))
    }

    /// [`super::InferenceNet::auxiliary_heads`]: ownership and the score head (trained on the
    /// margin over the board's cells, so scaled back to points).
    pub fn auxiliary_heads(
        &self,
        inputs: &[f32],
        n: usize,
        device: &Device,
    ) -> Vec<AuxiliaryHeads> {
        let net = &self.layers;
        let s = net.config.input;
        let cells = s.cells();
        let taps = Taps::new(n, &net.config, device);
        let x = net.tower(input_rows(&inputs[..n * s.len()], n, s, device), &taps);
        let ownership = net.owners(x.clone(), &taps).map(host_vec);
        let score = (net.score_out.is_some())
            .then(|| net.value_hidden(x, &taps))
            .and_then(|hidden| net.score(hidden))
            .map(host_vec);
        (0..n)
            .map(|i| AuxiliaryHeads {
                ownership: ownership
                    .as_ref()
                    .map(|o| o[i * cells..(i + 1) * cells].to_vec()),
                score: score.as_ref().map(|s| s[i] * cells as f32),
            })
            .collect()
    }
}
