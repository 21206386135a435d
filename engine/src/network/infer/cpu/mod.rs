//! The CPU backend: the folded net ([`HostNet`]) packed once at load time for rzero's kernels
//! ([`kernels`]), the 3x3 tower run by Winograd's F(2x2, 3x3) ([`winograd`]), and every buffer
//! reused across layers and calls (one set per thread). It runs the output heads only.
//!
//! Activations are channels-last rows (`[positions * cells, C]`, channels padded to whole
//! vectors with zeros that stay zero), as in [`crate::network::layers`]. Per chunk of positions:
//! the stem (a 3x3 convolution from few input planes, as one product over gathered
//! neighbourhoods), the residual tower (bias, skip connection and ReLU applied as each output
//! tile is written), the output heads' 1x1 convolutions as one product, then their linear
//! layers.

mod kernels;
mod winograd;

use std::cell::RefCell;

pub use self::kernels::Isa;
use self::kernels::{LANES, Rows, Vector, matmul, padded};
use self::winograd::{Conv3x3, TilePlan, Workspace, transform_weights};
use crate::network::config::NetConfig;
use crate::network::desc::{Block, HostConv, HostLinear, HostNet};

/// Board cells per chunk of positions: each layer's activations stay in a core's cache.
const CHUNK_CELLS: usize = 1024;

/// A `[k, cols]` weight matrix (columns padded to whole vectors) and its bias.
#[derive(Clone, Debug)]
struct Packed {
    w: Vec<f32>,
    bias: Vec<f32>,
    k: usize,
    cols: usize,
}

impl Packed {
    /// From `[k, n]` row-major weights and `[n]` bias.
    fn new(w: &[f32], bias: &[f32], k: usize, n: usize) -> Packed {
        let cols = padded(n);
        let mut packed = vec![0.0; k * cols];
        for (dst, src) in packed.chunks_exact_mut(cols).zip(w.chunks_exact(n)) {
            dst[..n].copy_from_slice(src);
        }
        Packed {
            w: packed,
            bias: zero_padded(bias, cols),
            k,
            cols,
        }
    }

    /// `out = a * w` for `rows` rows of `a` (`stride` apart), `out` rows `cols` apart.
    #[inline(always)]
    fn apply<V: Vector>(&self, a: &[f32], stride: usize, rows: usize, out: &mut [f32]) {
        let a = Rows { data: a, stride };
        matmul::<V>(a, rows, self.k, &self.w, self.cols, out, self.cols);
    }
}

/// The network packed for the CPU kernels.
pub struct CpuNet {
    isa: Isa,
    config: NetConfig,
    /// Tower channels, padded.
    channels: usize,
    /// Stem as a `[9 * planes, channels]` matrix over gathered neighbourhoods.
    stem: Packed,
    /// For each cell, its 3x3 neighbourhood's cells in (dy, dx) order (`u32::MAX` off the board).
    neighbours: Vec<[u32; 9]>,
    /// The residual tower, each global pooling layer `[2C, channels]`.
    blocks: Vec<Block<Conv3x3, Packed>>,
    plan: TilePlan,
    /// The output heads' 1x1 convolutions as one: policy channels, then value channels.
    head_convs: Packed,
    policy_fc: Packed,
    value_fc: Packed,
    value_out: Vec<f32>,
    value_out_bias: f32,
}

impl std::fmt::Debug for CpuNet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "CpuNet({:?}, {})",
            self.isa,
            self.config.describe_tower()
        )
    }
}

/// A chunk of positions and where its outputs go.
struct Chunk<'a> {
    /// `m` encoded positions.
    inputs: &'a [f32],
    m: usize,
    /// `m * A` logits.
    logits: &'a mut [f32],
    /// `m` values.
    values: &'a mut [f32],
}

/// One thread's buffers, grown on demand and kept across calls.
#[derive(Default)]
struct Scratch {
    gathered: Vec<f32>,
    x: Vec<f32>,
    h: Vec<f32>,
    v: Vec<f32>,
    m: Vec<f32>,
    head_convs: Vec<f32>,
    policy: Vec<f32>,
    value: Vec<f32>,
    logits: Vec<f32>,
    hidden: Vec<f32>,
    pooled: Vec<f32>,
    pool_bias: Vec<f32>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::default();
}

/// The first `len` floats of `buf`, grown (with zeros) if shorter.
fn take(buf: &mut Vec<f32>, len: usize) -> &mut [f32] {
    if buf.len() < len {
        buf.resize(len, 0.0);
    }
    &mut buf[..len]
}

impl CpuNet {
    /// Packs `net` for the kernels of `isa` (which the CPU must support).
    pub fn with_isa(net: &HostNet, isa: Isa) -> CpuNet {
        let c = net.config;
        let planes = c.input.planes;
        let s = &c.size;
        let channels = padded(s.channels);
        let mut conv3 = |conv: &HostConv| Conv3x3 {
            u: transform_weights(&conv.weight, conv.dims[0], conv.dims[1], channels, channels),
            bias: zero_padded(&conv.bias, channels),
            cin_p: channels,
            cout_p: channels,
        };
        // The stem's `[cout, planes, 3, 3]` weights as a (tap, plane)-major matrix.
        let stem_w: Vec<f32> = (0..9 * planes)
            .flat_map(|row| {
                let (tap, p) = (row / planes, row % planes);
                (0..s.channels).map(move |o| (o, p, tap))
            })
            .map(|(o, p, tap)| net.stem.weight[(o * planes + p) * 9 + tap])
            .collect();
        // The output heads' 1x1 convolutions as one `[channels, pc + vc]` matrix.
        let (pc, vc) = (s.policy_channels, s.value_channels);
        let mut head_w = vec![0.0; channels * (pc + vc)];
        for i in 0..s.channels {
            for o in 0..pc {
                head_w[i * (pc + vc) + o] = net.policy_conv.weight[o * s.channels + i];
            }
            for o in 0..vc {
                head_w[i * (pc + vc) + pc + o] = net.value_conv.weight[o * s.channels + i];
            }
        }
        let head_b: Vec<f32> = net
            .policy_conv
            .bias
            .iter()
            .chain(&net.value_conv.bias)
            .copied()
            .collect();
        let mut linear = |l: &HostLinear| Packed::new(&l.weight, &l.bias, l.dims[0], l.dims[1]);
        CpuNet {
            isa,
            config: c,
            channels,
            stem: Packed::new(&stem_w, &net.stem.bias, 9 * planes, s.channels),
            neighbours: neighbours(c.input.height, c.input.width),
            blocks: (net.blocks.iter())
                .map(|b| b.map_layers(&mut conv3, &mut linear))
                .collect(),
            plan: TilePlan::new(c.input.height, c.input.width),
            head_convs: Packed::new(&head_w, &head_b, channels, pc + vc),
            policy_fc: linear(&net.policy_fc),
            value_fc: linear(&net.value_fc),
            value_out: net.value_out.weight.clone(),
            value_out_bias: net.value_out.bias[0],
        }
    }

    /// Logits (`n * A`) and values (`n`) of `n` encoded positions, written into `logits` and
    /// `values`, in chunks that keep each layer in cache.
    pub fn predict_into(&self, inputs: &[f32], n: usize, logits: &mut [f32], values: &mut [f32]) {
        let (len, a) = (self.config.input.len(), self.config.num_actions);
        let per = (CHUNK_CELLS / self.config.input.cells()).max(1);
        SCRATCH.with_borrow_mut(|s| {
            for start in (0..n).step_by(per) {
                let m = per.min(n - start);
                let job = Chunk {
                    inputs: &inputs[start * len..(start + m) * len],
                    m,
                    logits: &mut logits[start * a..(start + m) * a],
                    values: &mut values[start..start + m],
                };
                match self.isa {
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `Isa::Avx512` is only detected on CPUs with AVX-512F.
                    Isa::Avx512 => unsafe { self.chunk_avx512(job, s) },
                    #[cfg(target_arch = "x86_64")]
                    // SAFETY: `Isa::Avx2` is only detected on CPUs with AVX2 and FMA.
                    Isa::Avx2 => unsafe { self.chunk_avx2(job, s) },
                    _ => self.chunk::<kernels::Lanes>(job, s),
                }
            }
        });
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    fn chunk_avx512(&self, job: Chunk, s: &mut Scratch) {
        self.chunk::<kernels::Zmm>(job, s);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn chunk_avx2(&self, job: Chunk, s: &mut Scratch) {
        self.chunk::<kernels::Ymm2>(job, s);
    }

    /// The forward pass of one chunk.
    #[inline(always)]
    fn chunk<V: Vector>(&self, job: Chunk, s: &mut Scratch) {
        let Chunk {
            inputs,
            m,
            logits,
            values,
        } = job;
        let cells = self.config.input.cells();
        let rows = m * cells;
        let c = self.channels;
        let x = take(&mut s.x, rows * c);
        self.stem::<V>(inputs, m, take(&mut s.gathered, rows * self.stem.k), x);
        let h = take(&mut s.h, rows * c);
        if let Some(first) = self.blocks.first() {
            let (v, mm) = first.a.workspace();
            let mut ws = Workspace {
                v: take(&mut s.v, v),
                m: take(&mut s.m, mm),
            };
            let pooled = take(&mut s.pooled, m * 2 * self.config.size.channels);
            let bias = take(&mut s.pool_bias, m * c);
            for Block { a, b, pool } in &self.blocks {
                a.forward::<V>(&self.plan, cells, m, x, h, false, &mut ws);
                if let Some(pool) = pool {
                    self.pool::<V>(pool, h, m, pooled, bias);
                }
                b.forward::<V>(&self.plan, cells, m, h, x, true, &mut ws);
            }
        }
        let heads = take(&mut s.head_convs, rows * self.head_convs.cols);
        self.head_convs.apply::<V>(x, c, rows, heads);
        bias_relu::<V>(heads, rows, &self.head_convs.bias, true);
        let size = &self.config.size;
        let (pc, vc) = (size.policy_channels, size.value_channels);
        let policy = take(&mut s.policy, m * cells * pc);
        let value = take(&mut s.value, m * cells * vc);
        for (r, row) in heads.chunks_exact(self.head_convs.cols).enumerate() {
            policy[r * pc..(r + 1) * pc].copy_from_slice(&row[..pc]);
            value[r * vc..(r + 1) * vc].copy_from_slice(&row[pc..pc + vc]);
        }
        let a = self.config.num_actions;
        let out = take(&mut s.logits, m * self.policy_fc.cols);
        self.policy_fc.apply::<V>(policy, cells * pc, m, out);
        bias_relu::<V>(out, m, &self.policy_fc.bias, false);
        for (dst, src) in logits
            .chunks_exact_mut(a)
            .zip(out.chunks_exact(self.policy_fc.cols))
        {
            dst.copy_from_slice(&src[..a]);
        }
        let hidden = take(&mut s.hidden, m * self.value_fc.cols);
        self.value_fc.apply::<V>(value, cells * vc, m, hidden);
        bias_relu::<V>(hidden, m, &self.value_fc.bias, true);
        for (v, row) in values
            .iter_mut()
            .zip(hidden.chunks_exact(self.value_fc.cols))
        {
            let dot: f32 = row.iter().zip(&self.value_out).map(|(h, w)| h * w).sum();
            *v = (dot + self.value_out_bias).tanh();
        }
    }

    /// Global pooling ([`crate::network::NetSize::global_pooling`]): each of the `m` positions' channel
    /// means and maxes over its cells in `h` go through `pool`, whose output is added to every
    /// cell of that position (padded channels get zero: `pool`'s padded columns are zero).
    #[inline(always)]
    fn pool<V: Vector>(
        &self,
        pool: &Packed,
        h: &mut [f32],
        m: usize,
        pooled: &mut [f32],
        bias: &mut [f32],
    ) {
        let (cells, c) = (self.config.input.cells(), self.channels);
        let real = self.config.size.channels;
        for (g, position) in pooled
            .chunks_exact_mut(2 * real)
            .zip(h.chunks_exact(cells * c))
        {
            let (mean, max) = g.split_at_mut(real);
            mean.fill(0.0);
            max.fill(f32::NEG_INFINITY);
            for row in position.chunks_exact(c) {
                for ((s, hi), v) in mean.iter_mut().zip(max.iter_mut()).zip(row) {
                    *s += v;
                    *hi = hi.max(*v);
                }
            }
            mean.iter_mut().for_each(|s| *s /= cells as f32);
        }
        pool.apply::<V>(pooled, 2 * real, m, bias);
        bias_relu::<V>(bias, m, &pool.bias, false);
        for (b, position) in bias.chunks_exact(c).zip(h.chunks_exact_mut(cells * c)) {
            for row in position.chunks_exact_mut(c) {
                row.iter_mut().zip(b).for_each(|(x, y)| *x += y);
            }
        }
    }

    /// `x = relu(stem(inputs))`: each cell's 3x3 neighbourhood of input planes gathered into a
    /// row of `gathered` (zeros off the board), then one product.
    #[inline(always)]
    fn stem<V: Vector>(&self, inputs: &[f32], m: usize, gathered: &mut [f32], x: &mut [f32]) {
        let (planes, cells) = (self.config.input.planes, self.config.input.cells());
        let k = self.stem.k;
        for (pos, input) in inputs.chunks_exact(planes * cells).take(m).enumerate() {
            for (cell, taps) in self.neighbours.iter().enumerate() {
                let row = &mut gathered[(pos * cells + cell) * k..(pos * cells + cell + 1) * k];
                for (tap, &from) in taps.iter().enumerate() {
                    let dst = &mut row[tap * planes..(tap + 1) * planes];
                    if from == u32::MAX {
                        dst.fill(0.0);
                    } else {
                        for (p, d) in dst.iter_mut().enumerate() {
                            *d = input[p * cells + from as usize];
                        }
                    }
                }
            }
        }
        let rows = m * cells;
        self.stem.apply::<V>(gathered, k, rows, x);
        bias_relu::<V>(x, rows, &self.stem.bias, true);
    }
}

/// Adds `bias` to each of `rows` rows of `data` (rows `bias.len()` apart), then ReLU if `relu`.
#[inline(always)]
fn bias_relu<V: Vector>(data: &mut [f32], rows: usize, bias: &[f32], relu: bool) {
    let cols = bias.len();
    for row in data[..rows * cols].chunks_exact_mut(cols) {
        for q in (0..cols).step_by(LANES) {
            // SAFETY: `q + LANES <= cols`, the length of `row` and `bias`.
            unsafe {
                let p = row.as_mut_ptr().add(q);
                let y = V::load(p).add(V::load(bias.as_ptr().add(q)));
                if relu { y.relu() } else { y }.store(p);
            }
        }
    }
}

/// For each cell of a `height x width` board, its 3x3 neighbourhood in (dy, dx) order, the
/// order [`crate::network::layers`] gathers in (`u32::MAX` off the board).
fn neighbours(height: usize, width: usize) -> Vec<[u32; 9]> {
    let (h, w) = (height as isize, width as isize);
    (0..h * w)
        .map(|cell| {
            let (y, x) = (cell / w, cell % w);
            std::array::from_fn(|tap| {
                let (sy, sx) = (y + tap as isize / 3 - 1, x + tap as isize % 3 - 1);
                if (0..h).contains(&sy) && (0..w).contains(&sx) {
                    (sy * w + sx) as u32
                } else {
                    u32::MAX
                }
            })
        })
        .collect()
}

/// `v` followed by zeros, `len` long.
fn zero_padded(v: &[f32], len: usize) -> Vec<f32> {
    let mut out = vec![0.0; len];
    out[..v.len()].copy_from_slice(v);
    out
}
