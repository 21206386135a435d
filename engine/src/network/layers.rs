//! Convolutions as matrix products on channels-last rows.
//!
//! Activations are kept as a `[N * H * W, C]` matrix (one row per board cell, cells of a position
//! contiguous). A 3x3 convolution gathers, for every cell, the rows of its nine neighbours (a
//! zero row off the board) into a `[rows, 9 * C]` matrix and multiplies it by the `[9 * C, C_out]`
//! weight matrix; a 1x1 convolution is a plain product. Each layer is one large matrix product
//! instead of one per image (`docs/performance.md` compares the two), made of ordinary tensor
//! ops, so any device runs it and autodiff trains it.
//! Batch norm over rows normalises per channel, exactly as over NCHW images. On the CPU the rows
//! go through in cache-sized chunks; on a GPU in chunks as large as a device buffer allows.
//!
//! [`RowConv`] and [`RowLinear`] are the two kinds of layer the Burn tensor program runs, so the
//! trainable net ([`ConvBn`], Burn's `Linear`) and the folded inference net share one forward
//! pass ([`super::model`]).

use burn::module::{Module, Param};
use burn::nn::{BatchNorm, Linear};
use burn::tensor::{Device, Int, Tensor, TensorData};

use super::config::NetConfig;
use super::device::is_cpu;
use crate::game::Shape;

/// Gathered rows per matrix product on the CPU: big enough for an efficient product, small
/// enough that the gathered `[rows, 9 * C]` block stays in a core's cache.
pub const CHUNK_ROWS: usize = 2048;

/// The largest gathered block on other devices, which want few, large dispatches but cap each
/// buffer: wgpu's default binding limit is 128 MiB (lavapipe refuses a 226 MB gather), so half
/// of that. A 9x9 Go net of 48 channels takes 479 positions per product, one of 256 channels 89.
pub const DEVICE_GATHER_BYTES: usize = 64 << 20;

/// The neighbour gather of a batch of `n` positions, split into chunks of whole positions.
#[derive(Clone, Debug)]
pub struct Taps {
    n: usize,
    cells: usize,
    per_chunk: usize,
    full: Tensor<1, Int>,
    last: Option<Tensor<1, Int>>,
}

impl Taps {
    /// The gather for `n` positions of `config`'s network on `device`.
    pub fn new(n: usize, config: &NetConfig, device: &Device) -> Taps {
        let shape = config.input;
        let cells = shape.cells();
        let per_chunk = Taps::chunk_positions(config, device).min(n.max(1));
        let rest = n % per_chunk;
        Taps {
            n,
            cells,
            per_chunk,
            full: gather_indices(per_chunk, shape, device),
            last: (rest > 0 && n > per_chunk).then(|| gather_indices(rest, shape, device)),
        }
    }

    /// Whole positions per chunk for `config`'s network on `device`, at least one:
    /// [`CHUNK_ROWS`] cells' worth on the CPU, elsewhere as many as keep the widest layer's
    /// gather within [`DEVICE_GATHER_BYTES`].
    pub fn chunk_positions(config: &NetConfig, device: &Device) -> usize {
        let rows = if is_cpu(device) {
            CHUNK_ROWS
        } else {
            let width = config.size.channels.max(config.input.planes);
            DEVICE_GATHER_BYTES / (9 * width * size_of::<f32>())
        };
        (rows / config.input.cells()).max(1)
    }

    /// Positions in the batch.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Whether the batch is empty.
    pub fn is_empty(&self) -> bool {
        self.n == 0
    }

    /// Positions per chunk (the last one may have fewer).
    pub fn positions_per_chunk(&self) -> usize {
        self.per_chunk
    }

    /// 3x3 convolution (no bias) of rows `x` `[n * cells, C]` with a `[9 * C, C_out]` matrix.
    pub fn conv3x3(&self, x: Tensor<2>, weight: &Tensor<2>) -> Tensor<2> {
        let [rows, c] = x.dims();
        debug_assert_eq!(rows, self.n * self.cells, "gather built for another batch");
        let zero = Tensor::<2>::zeros([1, c], &x.device());
        let chunk = self.per_chunk * self.cells;
        if rows <= chunk {
            return gather(x, zero, &self.full, c).matmul(weight.clone());
        }
        let parts = (0..rows.div_ceil(chunk))
            .map(|k| {
                let range = k * chunk..((k + 1) * chunk).min(rows);
                let index = match &self.last {
                    Some(last) if range.len() < chunk => last,
                    _ => &self.full,
                };
                let part = x.clone().slice([range, 0..c]);
                gather(part, zero.clone(), index, c).matmul(weight.clone())
            })
            .collect();
        Tensor::cat(parts, 0)
    }
}

/// Rows of `x` (plus a zero row) picked by `index`, as `[rows, 9 * c]`.
fn gather(x: Tensor<2>, zero: Tensor<2>, index: &Tensor<1, Int>, c: usize) -> Tensor<2> {
    let rows = x.dims()[0];
    Tensor::cat(vec![x, zero], 0)
        .select(0, index.clone())
        .reshape([rows, 9 * c])
}

/// For each cell of `n` positions, the rows of its 3x3 neighbourhood in (dy, dx) order; the
/// index one past the last row (the appended zero row) stands for cells off the board.
fn gather_indices(n: usize, shape: Shape, device: &Device) -> Tensor<1, Int> {
    let (h, w) = (shape.height as isize, shape.width as isize);
    let cells = shape.cells();
    let off_board = (n * cells) as i64;
    let mut index = Vec::with_capacity(9 * n * cells);
    for row in 0..n * cells {
        let base = (row / cells * cells) as i64;
        let (y, x) = ((row % cells) as isize / w, (row % cells) as isize % w);
        for (dy, dx) in (-1..=1).flat_map(|dy| (-1..=1).map(move |dx| (dy, dx))) {
            let (sy, sx) = (y + dy, x + dx);
            let inside = (0..h).contains(&sy) && (0..w).contains(&sx);
            index.push(if inside {
                base + (sy * w + sx) as i64
            } else {
                off_board
            });
        }
    }
    let len = index.len();
    Tensor::from_data(TensorData::new(index, [len]), device)
}

/// Converts `[C_out, C_in, k, k]` convolution weights into the `[k * k * C_in, C_out]` matrix
/// the row layout multiplies by (tap-major, matching [`Taps`]' gather order).
pub fn weight_matrix(weight: Tensor<4>) -> Tensor<2> {
    let [cout, cin, kh, kw] = weight.dims();
    weight.permute([2, 3, 1, 0]).reshape([kh * kw * cin, cout])
}

/// Host-side transpose of `n` encoded positions from (planes, cells) to rows of (cells, planes).
pub fn to_rows(inputs: &[f32], n: usize, shape: Shape, out: &mut Vec<f32>) {
    let (planes, cells) = (shape.planes, shape.cells());
    out.clear();
    out.resize(n * shape.len(), 0.0);
    for (src, dst) in inputs
        .chunks_exact(shape.len())
        .zip(out.chunks_exact_mut(shape.len()))
    {
        for p in 0..planes {
            for cell in 0..cells {
                dst[cell * planes + p] = src[p * cells + cell];
            }
        }
    }
}

/// Uploads `n` encoded positions as a `[n * cells, planes]` row matrix.
pub fn input_rows(inputs: &[f32], n: usize, shape: Shape, device: &Device) -> Tensor<2> {
    let mut rows = Vec::new();
    to_rows(inputs, n, shape, &mut rows);
    Tensor::from_data(
        TensorData::new(rows, [n * shape.cells(), shape.planes]),
        device,
    )
}

/// Reads a float tensor back to the host.
pub fn host_vec<const D: usize>(t: Tensor<D>) -> Vec<f32> {
    t.into_data()
        .try_into_vec::<f32>()
        .expect("network tensors are f32")
}

/// Global pooling of `h`, `[n * cells, C]` rows of `n` positions: each position's mean and max
/// of every channel over its cells, as `[n, 2C]` (the means, then the maxes).
pub fn global_pool(h: Tensor<2>, n: usize) -> Tensor<2> {
    let [rows, c] = h.dims();
    let per_position = h.reshape([n, rows / n.max(1), c]);
    let mean = per_position.clone().mean_dim(1);
    let max = per_position.max_dim(1);
    Tensor::cat(vec![mean, max], 2).reshape([n, 2 * c])
}

/// `h` (`[n * cells, C]`) with `bias[i]` (`[n, C]`) added to every cell of position `i`.
pub fn add_per_position(h: Tensor<2>, bias: Tensor<2>) -> Tensor<2> {
    let [rows, c] = h.dims();
    let n = bias.dims()[0];
    let per_position = h.reshape([n, rows / n.max(1), c]);
    (per_position + bias.unsqueeze_dim::<3>(1)).reshape([rows, c])
}

/// A convolution of channels-last rows, as the Burn tensor program runs it.
pub trait RowConv {
    /// The convolution of `x` (`[n * cells, C_in]` rows of `taps.len()` positions), with its
    /// bias or batch norm: `[n * cells, C_out]`.
    fn forward(&self, x: Tensor<2>, taps: &Taps) -> Tensor<2>;
}

/// A linear layer of `[rows, in]` to `[rows, out]`, as the Burn tensor program runs it.
pub trait RowLinear {
    /// `x` times the weights, plus the bias.
    fn forward(&self, x: Tensor<2>) -> Tensor<2>;
}

impl RowLinear for Linear {
    fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        Linear::forward(self, x)
    }
}

/// A convolution without bias followed by batch normalisation: the trainable net's convolution.
#[derive(Module, Debug)]
pub struct ConvBn {
    /// Convolution weights `[out, in, k, k]`, k = 1 or 3 (no bias: the norm's shift replaces it).
    pub weight: Param<Tensor<4>>,
    /// Batch norm over the convolution's output channels.
    pub bn: BatchNorm,
}

impl RowConv for ConvBn {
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
