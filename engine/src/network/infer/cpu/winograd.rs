//! 3x3 convolutions by Winograd's F(2x2, 3x3) on channels-last rows.
//!
//! The board is cut into tiles of 2x2 output cells. A tile's 4x4 input window is transformed
//! (`V = Bᵀ d B`), multiplied channel-wise by the transformed weights (`U = G g Gᵀ`) as 16
//! independent `[tiles, C_in] x [C_in, C_out]` matrix products, and transformed back
//! (`Y = Aᵀ M A`): 16 multiplies per 4 outputs instead of 36, so 2.25x fewer before the waste of
//! tiles hanging off an odd-sized board (connect-four's 6x7 is covered by 3x4 tiles: 1.97x fewer;
//! Go's 9x9 by 5x5: 1.82x). The transforms only add and subtract (the weights' halves are folded
//! in at load time), so results match the direct convolution to float rounding.
//!
//! Tiles are processed in blocks of [`BLOCK_TILES`] across positions: the block's transformed
//! inputs and products stay in the core's cache, and each matrix product is large enough to run
//! at full speed.

use super::kernels::{LANES, Rows, Vector, matmul};

/// Tiles per block.
pub const BLOCK_TILES: usize = 24;

/// Marks a window cell or an output cell that is off the board.
const OFF: u32 = u32::MAX;

/// How a board of one shape is cut into tiles: per tile, the cells of its 4x4 input window and
/// of its 2x2 outputs (row-major, [`OFF`] where off the board).
#[derive(Clone, Debug)]
pub struct TilePlan {
    inputs: Vec<[u32; 16]>,
    outputs: Vec<[u32; 4]>,
}

impl TilePlan {
    /// The tiles of a `height x width` board.
    pub fn new(height: usize, width: usize) -> TilePlan {
        let cell = |y: isize, x: isize| {
            let inside = (0..height as isize).contains(&y) && (0..width as isize).contains(&x);
            if inside {
                (y as usize * width + x as usize) as u32
            } else {
                OFF
            }
        };
        let mut plan = TilePlan {
            inputs: Vec::new(),
            outputs: Vec::new(),
        };
        for ty in 0..height.div_ceil(2) as isize {
            for tx in 0..width.div_ceil(2) as isize {
                let (y, x) = (2 * ty, 2 * tx);
                plan.inputs.push(std::array::from_fn(|i| {
                    cell(y - 1 + i as isize / 4, x - 1 + i as isize % 4)
                }));
                plan.outputs.push(std::array::from_fn(|o| {
                    cell(y + o as isize / 2, x + o as isize % 2)
                }));
            }
        }
        plan
    }

    /// Tiles per position.
    pub fn tiles(&self) -> usize {
        self.inputs.len()
    }
}

/// `U = G g Gᵀ` for every (output, input) channel pair of `[cout, cin, 3, 3]` weights, laid out
/// `[16, cin_p, cout_p]` (zero-padded), computed in double precision.
pub fn transform_weights(
    w: &[f32],
    cout: usize,
    cin: usize,
    cin_p: usize,
    cout_p: usize,
) -> Vec<f32> {
    const G: [[f64; 3]; 4] = [
        [1.0, 0.0, 0.0],
        [0.5, 0.5, 0.5],
        [0.5, -0.5, 0.5],
        [0.0, 0.0, 1.0],
    ];
    let mut u = vec![0.0; 16 * cin_p * cout_p];
    for o in 0..cout {
        for i in 0..cin {
            let g = |r: usize, c: usize| f64::from(w[((o * cin + i) * 3 + r) * 3 + c]);
            for a in 0..4 {
                for b in 0..4 {
                    let mut sum = 0.0;
                    for (r, ga) in G[a].iter().enumerate() {
                        for (c, gb) in G[b].iter().enumerate() {
                            sum += ga * g(r, c) * gb;
                        }
                    }
                    u[((a * 4 + b) * cin_p + i) * cout_p + o] = sum as f32;
                }
            }
        }
    }
    u
}

/// One convolution's transformed weights and bias (batch norm folded in).
#[derive(Clone, Debug)]
pub struct Conv3x3 {
    /// `[16, cin_p, cout_p]`.
    pub u: Vec<f32>,
    /// `[cout_p]`.
    pub bias: Vec<f32>,
    /// Input channels, padded to whole vectors.
    pub cin_p: usize,
    /// Output channels, padded to whole vectors.
    pub cout_p: usize,
}

/// Scratch for one block: transformed inputs `[16, BLOCK_TILES, cin_p]` and products
/// `[16, BLOCK_TILES, cout_p]`.
pub struct Workspace<'a> {
    /// Transformed inputs.
    pub v: &'a mut [f32],
    /// Products.
    pub m: &'a mut [f32],
}

impl Conv3x3 {
    /// Floats of [`Workspace::v`] and [`Workspace::m`] this layer needs.
    pub fn workspace(&self) -> (usize, usize) {
        (
            16 * BLOCK_TILES * self.cin_p,
            16 * BLOCK_TILES * self.cout_p,
        )
    }

    /// `out = relu(conv(x) + bias [+ out])` for `positions` boards of `cells` cells as rows
    /// (`x` rows `cin_p` apart, `out` rows `cout_p` apart); with `residual`, `out` holds the
    /// skip connection on entry.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn forward<V: Vector>(
        &self,
        plan: &TilePlan,
        cells: usize,
        positions: usize,
        x: &[f32],
        out: &mut [f32],
        residual: bool,
        ws: &mut Workspace,
    ) {
        let total = positions * plan.tiles();
        let (cin_p, cout_p) = (self.cin_p, self.cout_p);
        // Once per layer, so the tiles below can index without checks (the plan's cells are on
        // a board of `cells` cells).
        let (v, m) = self.workspace();
        assert!(x.len() >= positions * cells * cin_p && out.len() >= positions * cells * cout_p);
        assert!(ws.v.len() >= v && ws.m.len() >= m);
        for first in (0..total).step_by(BLOCK_TILES) {
            let count = (total - first).min(BLOCK_TILES);
            for b in 0..count {
                let g = first + b;
                let base = g / plan.tiles() * cells;
                let window = &plan.inputs[g % plan.tiles()];
                input_tile::<V>(x, cin_p, base, window, ws.v, b);
            }
            // Whole register tiles where the block allows (the extra rows are stale but finite
            // and their products unused).
            let rows = count.next_multiple_of(12).min(BLOCK_TILES);
            for xi in 0..16 {
                let a = Rows {
                    data: &ws.v[xi * BLOCK_TILES * cin_p..],
                    stride: cin_p,
                };
                let w = &self.u[xi * cin_p * cout_p..(xi + 1) * cin_p * cout_p];
                let m = &mut ws.m[xi * BLOCK_TILES * cout_p..];
                matmul::<V>(a, rows, cin_p, w, cout_p, m, cout_p);
            }
            for b in 0..count {
                let g = first + b;
                let base = g / plan.tiles() * cells;
                let outputs = &plan.outputs[g % plan.tiles()];
                self.output_tile::<V>(ws.m, b, base, outputs, out, residual);
            }
        }
    }

    /// `Y = Aᵀ M A` of block tile `b`, plus bias (and the skip connection), through ReLU into
    /// the output rows of its on-board cells.
    #[inline(always)]
    fn output_tile<V: Vector>(
        &self,
        m: &[f32],
        b: usize,
        base: usize,
        outputs: &[u32; 4],
        out: &mut [f32],
        residual: bool,
    ) {
        let cout_p = self.cout_p;
        for q in (0..cout_p).step_by(LANES) {
            // SAFETY: `m` holds 16 x BLOCK_TILES rows of `cout_p` floats and `q + LANES <=
            // cout_p`; an on-board output cell's row lies inside `out`, `cout_p` floats long.
            unsafe {
                let mut mt = [V::zero(); 16];
                for (xi, mt) in mt.iter_mut().enumerate() {
                    *mt = V::load(m.as_ptr().add((xi * BLOCK_TILES + b) * cout_p + q));
                }
                let y = output_transform(&mt);
                let bias = V::load(self.bias.as_ptr().add(q));
                for (&cell, y) in outputs.iter().zip(y) {
                    if cell == OFF {
                        continue;
                    }
                    let dst = out.as_mut_ptr().add((base + cell as usize) * cout_p + q);
                    let mut sum = y.add(bias);
                    if residual {
                        sum = sum.add(V::load(dst));
                    }
                    sum.relu().store(dst);
                }
            }
        }
    }
}

/// `V = Bᵀ d B` of the 4x4 window at `window` (cells of the position at row `base`, rows
/// `cin_p` apart in `x`), written as row `b` of each of the 16 matrices in `v`.
#[inline(always)]
fn input_tile<V: Vector>(
    x: &[f32],
    cin_p: usize,
    base: usize,
    window: &[u32; 16],
    v: &mut [f32],
    b: usize,
) {
    for q in (0..cin_p).step_by(LANES) {
        // SAFETY: an on-board window cell's row lies inside `x`; `v` holds 16 x BLOCK_TILES rows
        // of `cin_p` floats and `q + LANES <= cin_p`.
        unsafe {
            let mut d = [V::zero(); 16];
            for (d, &cell) in d.iter_mut().zip(window) {
                if cell != OFF {
                    *d = V::load(x.as_ptr().add((base + cell as usize) * cin_p + q));
                }
            }
            let t = input_transform(&d);
            for (xi, t) in t.iter().enumerate() {
                t.store(v.as_mut_ptr().add((xi * BLOCK_TILES + b) * cin_p + q));
            }
        }
    }
}

/// `Bᵀ (a0, a1, a2, a3)`.
#[inline(always)]
fn bt<V: Vector>([a0, a1, a2, a3]: [V; 4]) -> [V; 4] {
    [a0.sub(a2), a1.add(a2), a2.sub(a1), a1.sub(a3)]
}

/// `Aᵀ (a0, a1, a2, a3)`.
#[inline(always)]
fn at<V: Vector>([a0, a1, a2, a3]: [V; 4]) -> [V; 2] {
    [a0.add(a1).add(a2), a1.sub(a2).sub(a3)]
}

/// `Bᵀ d B` of a row-major 4x4 `d`. (Loops, not closures: a closure would be compiled
/// without the caller's vector instructions.)
#[inline(always)]
fn input_transform<V: Vector>(d: &[V; 16]) -> [V; 16] {
    let mut t = [V::zero(); 16];
    for j in 0..4 {
        let col = bt([d[j], d[4 + j], d[8 + j], d[12 + j]]);
        for i in 0..4 {
            t[i * 4 + j] = col[i];
        }
    }
    let mut v = [V::zero(); 16];
    for i in 0..4 {
        let row = bt([t[i * 4], t[i * 4 + 1], t[i * 4 + 2], t[i * 4 + 3]]);
        for j in 0..4 {
            v[i * 4 + j] = row[j];
        }
    }
    v
}

/// `Aᵀ m A` of a row-major 4x4 `m`, as a row-major 2x2.
#[inline(always)]
fn output_transform<V: Vector>(m: &[V; 16]) -> [V; 4] {
    let mut s = [V::zero(); 8];
    for j in 0..4 {
        let col = at([m[j], m[4 + j], m[8 + j], m[12 + j]]);
        s[j] = col[0];
        s[4 + j] = col[1];
    }
    let mut y = [V::zero(); 4];
    for i in 0..2 {
        let row = at([s[i * 4], s[i * 4 + 1], s[i * 4 + 2], s[i * 4 + 3]]);
        y[i * 2] = row[0];
        y[i * 2 + 1] = row[1];
    }
    y
}
