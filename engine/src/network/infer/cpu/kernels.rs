//! Vector arithmetic and the matrix product at the heart of the CPU inference path.
//!
//! Every kernel is written once, generic over a [`Vector`] of [`LANES`] floats, and instantiated
//! three times: with AVX-512 registers or pairs of AVX2 registers (picked at run time where the
//! CPU has them) and with plain arrays that any CPU runs. The product keeps a tile of `R` rows by
//! `NB` vectors of output in registers and streams the shared dimension through them: per step,
//! `NB` weight loads and `R` broadcasts feed `R * NB` fused multiply-adds, so it runs at the
//! CPU's multiply-add rate. The tile is sized to the register file each vector type fills.

/// Floats per vector. Packed weight matrices pad their columns to a multiple of this.
pub const LANES: usize = 16;

/// `n` rounded up to whole vectors.
pub fn padded(n: usize) -> usize {
    n.div_ceil(LANES) * LANES
}

/// The instruction set the kernels run with.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Isa {
    /// 512-bit registers and fused multiply-add (x86-64 with AVX-512F).
    Avx512,
    /// Pairs of 256-bit registers and fused multiply-add (x86-64 with AVX2 and FMA).
    Avx2,
    /// Plain arrays, for any CPU.
    Portable,
}

impl Isa {
    /// The best the running CPU supports.
    pub fn detect() -> Isa {
        Isa::available()[0]
    }

    /// Every instruction set the running CPU supports, best first.
    pub fn available() -> Vec<Isa> {
        let mut found = Vec::new();
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                found.push(Isa::Avx512);
            }
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                found.push(Isa::Avx2);
            }
        }
        found.push(Isa::Portable);
        found
    }
}

/// `LANES` floats in a register (or an array standing in for one). Loads and stores take raw
/// pointers to `LANES` readable (writable) floats.
pub trait Vector: Copy {
    /// The machine registers one vector takes (of a file of 32 AVX-512, 16 AVX2 or 16 SSE
    /// registers): the product sizes its output tile so the accumulators stay in registers.
    const REGISTERS: usize;
    /// All zeros.
    fn zero() -> Self;
    /// `x` in every lane.
    fn splat(x: f32) -> Self;
    /// # Safety
    /// `p` points to `LANES` readable floats.
    unsafe fn load(p: *const f32) -> Self;
    /// # Safety
    /// `p` points to `LANES` writable floats.
    unsafe fn store(self, p: *mut f32);
    /// `self * b + c`.
    fn mul_add(self, b: Self, c: Self) -> Self;
    /// Lane-wise sum.
    fn add(self, b: Self) -> Self;
    /// Lane-wise difference.
    fn sub(self, b: Self) -> Self;
    /// Lane-wise `max(self, 0)`.
    fn relu(self) -> Self;
}

/// The portable vector: an array the compiler vectorises as it can.
#[derive(Clone, Copy)]
pub struct Lanes([f32; LANES]);

impl Lanes {
    #[inline(always)]
    fn map2(mut self, b: Lanes, f: impl Fn(f32, f32) -> f32) -> Lanes {
        for (x, y) in self.0.iter_mut().zip(b.0) {
            *x = f(*x, y);
        }
        self
    }
}

impl Vector for Lanes {
    // Four SSE registers where the compiler has nothing wider.
    const REGISTERS: usize = 4;
    #[inline(always)]
    fn zero() -> Self {
        Lanes([0.0; LANES])
    }
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Lanes([x; LANES])
    }
    #[inline(always)]
    unsafe fn load(p: *const f32) -> Self {
        // SAFETY: the caller guarantees LANES readable floats.
        Lanes(unsafe { p.cast::<[f32; LANES]>().read_unaligned() })
    }
    #[inline(always)]
    unsafe fn store(self, p: *mut f32) {
        // SAFETY: the caller guarantees LANES writable floats.
        unsafe { p.cast::<[f32; LANES]>().write_unaligned(self.0) }
    }
    #[inline(always)]
    fn mul_add(self, b: Self, c: Self) -> Self {
        // Not `f32::mul_add`: without hardware FMA that is a slow library call.
        self.map2(b, |x, y| x * y).add(c)
    }
    #[inline(always)]
    fn add(self, b: Self) -> Self {
        self.map2(b, |x, y| x + y)
    }
    #[inline(always)]
    fn sub(self, b: Self) -> Self {
        self.map2(b, |x, y| x - y)
    }
    #[inline(always)]
    fn relu(self) -> Self {
        self.map2(self, |x, _| x.max(0.0))
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx512::Zmm;

#[cfg(target_arch = "x86_64")]
mod avx512 {
    use std::arch::x86_64::*;

    use super::Vector;

    /// An AVX-512 register. Only used inside functions compiled for AVX-512F, after
    /// [`super::Isa::detect`] found it.
    #[derive(Clone, Copy)]
    pub struct Zmm(__m512);

    // SAFETY (every method): the kernels use this type only where `Isa::detect` found AVX-512F
    // (inlined into functions compiled for it, or in tests, as plain calls).
    impl Vector for Zmm {
        const REGISTERS: usize = 1;
        #[inline(always)]
        fn zero() -> Self {
            Zmm(unsafe { _mm512_setzero_ps() })
        }
        #[inline(always)]
        fn splat(x: f32) -> Self {
            Zmm(unsafe { _mm512_set1_ps(x) })
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> Self {
            Zmm(unsafe { _mm512_loadu_ps(p) })
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f32) {
            unsafe { _mm512_storeu_ps(p, self.0) }
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            Zmm(unsafe { _mm512_fmadd_ps(self.0, b.0, c.0) })
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            Zmm(unsafe { _mm512_add_ps(self.0, b.0) })
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            Zmm(unsafe { _mm512_sub_ps(self.0, b.0) })
        }
        #[inline(always)]
        fn relu(self) -> Self {
            Zmm(unsafe { _mm512_max_ps(self.0, _mm512_setzero_ps()) })
        }
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx2::Ymm2;

#[cfg(target_arch = "x86_64")]
mod avx2 {
    use std::arch::x86_64::*;

    use super::Vector;

    /// Two AVX2 registers, low and high eight lanes. Only used inside functions compiled for AVX2
    /// and FMA, after [`super::Isa::detect`] found them.
    #[derive(Clone, Copy)]
    pub struct Ymm2(__m256, __m256);

    // SAFETY (every method): the kernels use this type only where `Isa::detect` found AVX2 and
    // FMA (inlined into functions compiled for them, or in tests, as plain calls).
    impl Vector for Ymm2 {
        const REGISTERS: usize = 2;
        #[inline(always)]
        fn zero() -> Self {
            unsafe { Ymm2(_mm256_setzero_ps(), _mm256_setzero_ps()) }
        }
        #[inline(always)]
        fn splat(x: f32) -> Self {
            unsafe { Ymm2(_mm256_set1_ps(x), _mm256_set1_ps(x)) }
        }
        #[inline(always)]
        unsafe fn load(p: *const f32) -> Self {
            unsafe { Ymm2(_mm256_loadu_ps(p), _mm256_loadu_ps(p.add(8))) }
        }
        #[inline(always)]
        unsafe fn store(self, p: *mut f32) {
            unsafe {
                _mm256_storeu_ps(p, self.0);
                _mm256_storeu_ps(p.add(8), self.1);
            }
        }
        #[inline(always)]
        fn mul_add(self, b: Self, c: Self) -> Self {
            unsafe {
                Ymm2(
                    _mm256_fmadd_ps(self.0, b.0, c.0),
                    _mm256_fmadd_ps(self.1, b.1, c.1),
                )
            }
        }
        #[inline(always)]
        fn add(self, b: Self) -> Self {
            unsafe { Ymm2(_mm256_add_ps(self.0, b.0), _mm256_add_ps(self.1, b.1)) }
        }
        #[inline(always)]
        fn sub(self, b: Self) -> Self {
            unsafe { Ymm2(_mm256_sub_ps(self.0, b.0), _mm256_sub_ps(self.1, b.1)) }
        }
        #[inline(always)]
        fn relu(self) -> Self {
            unsafe {
                let zero = _mm256_setzero_ps();
                Ymm2(_mm256_max_ps(self.0, zero), _mm256_max_ps(self.1, zero))
            }
        }
    }
}

/// A matrix operand: `rows` rows of which row `r` starts at `ptr + r * stride`.
#[derive(Clone, Copy)]
pub struct Rows<'a> {
    /// The data.
    pub data: &'a [f32],
    /// Floats from one row's start to the next.
    pub stride: usize,
}

/// `out = a * w` for `rows` rows of `a` (`k` columns each) and `w` a `[k, cols]` row-major matrix
/// (`cols` a multiple of [`LANES`]); `out` rows are `stride` apart.
#[inline(always)]
pub fn matmul<V: Vector>(
    a: Rows,
    rows: usize,
    k: usize,
    w: &[f32],
    cols: usize,
    out: &mut [f32],
    out_stride: usize,
) {
    // Once per product, so the kernels below can index without checks.
    assert!(cols.is_multiple_of(LANES) && w.len() >= k * cols);
    assert!(rows == 0 || a.data.len() >= (rows - 1) * a.stride + k);
    assert!(rows == 0 || out.len() >= (rows - 1) * out_stride + cols);
    let mut col = 0;
    while col < cols {
        // At most 24 of 32 AVX-512 registers, or 12 of 16 AVX2 (SSE) registers, hold
        // accumulators; the rest hold the weights and the broadcast.
        let vectors = match (V::REGISTERS, (cols - col) / LANES) {
            (1, 1) => col_panel::<V, 12, 1>(a, rows, k, w, cols, col, out, out_stride),
            (1, 2) => col_panel::<V, 12, 2>(a, rows, k, w, cols, col, out, out_stride),
            (1, 3) => col_panel::<V, 8, 3>(a, rows, k, w, cols, col, out, out_stride),
            (1, _) => col_panel::<V, 6, 4>(a, rows, k, w, cols, col, out, out_stride),
            (2, 1) => col_panel::<V, 6, 1>(a, rows, k, w, cols, col, out, out_stride),
            (2, _) => col_panel::<V, 3, 2>(a, rows, k, w, cols, col, out, out_stride),
            _ => col_panel::<V, 3, 1>(a, rows, k, w, cols, col, out, out_stride),
        };
        col += LANES * vectors;
    }
}

/// Columns `col..col + NB * LANES` of the product, `R` rows at a time (then one at a time);
/// returns `NB`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn col_panel<V: Vector, const R: usize, const NB: usize>(
    a: Rows,
    rows: usize,
    k: usize,
    w: &[f32],
    cols: usize,
    col: usize,
    out: &mut [f32],
    out_stride: usize,
) -> usize {
    let (a_ptr, w_ptr, out_ptr) = (a.data.as_ptr(), w[col..].as_ptr(), out.as_mut_ptr());
    let mut r = 0;
    while r < rows {
        // SAFETY: `matmul` checked the operands' lengths; rows `r..r + R` (or `r`) are below
        // `rows`, and columns `col..col + NB * LANES` below `cols`.
        unsafe {
            let (row, dst) = (a_ptr.add(r * a.stride), out_ptr.add(r * out_stride + col));
            if r + R <= rows {
                tile::<V, R, NB>(row, a.stride, k, w_ptr, cols, dst, out_stride);
                r += R;
            } else {
                tile::<V, 1, NB>(row, a.stride, k, w_ptr, cols, dst, out_stride);
                r += 1;
            }
        }
    }
    NB
}

/// One `R x (NB * LANES)` output tile: `R * NB` accumulators in registers.
///
/// # Safety
/// `a` has `R` rows of `k` floats `lda` apart, `w` `k` rows of `NB * LANES` floats `ldw`
/// apart, `out` `R` rows of `NB * LANES` writable floats `ldo` apart.
#[inline(always)]
unsafe fn tile<V: Vector, const R: usize, const NB: usize>(
    a: *const f32,
    lda: usize,
    k: usize,
    w: *const f32,
    ldw: usize,
    out: *mut f32,
    ldo: usize,
) {
    let mut acc = [[V::zero(); NB]; R];
    for kk in 0..k {
        // SAFETY: within the bounds the caller guarantees.
        unsafe {
            let wk = w.add(kk * ldw);
            let mut wv = [V::zero(); NB];
            for (j, wv) in wv.iter_mut().enumerate() {
                *wv = V::load(wk.add(j * LANES));
            }
            for (r, acc) in acc.iter_mut().enumerate() {
                let x = V::splat(*a.add(r * lda + kk));
                for (acc, &wv) in acc.iter_mut().zip(&wv) {
                    *acc = x.mul_add(wv, *acc);
                }
            }
        }
    }
    for (r, acc) in acc.iter().enumerate() {
        for (j, acc) in acc.iter().enumerate() {
            // SAFETY: within the bounds the caller guarantees.
            unsafe { acc.store(out.add(r * ldo + j * LANES)) };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn reference(a: &[f32], rows: usize, k: usize, w: &[f32], cols: usize) -> Vec<f32> {
        let mut out = vec![0.0; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                out[r * cols + c] = (0..k).map(|i| a[r * k + i] * w[i * cols + c]).sum();
            }
        }
        out
    }

    #[test]
    fn matmul_matches_the_definition_for_every_tile_shape() {
        let value = |i: usize| ((i * 7919 % 101) as f32 - 50.0) / 25.0;
        for cols in [16, 32, 48, 64, 80, 128] {
            for (rows, k) in [(1, 1), (5, 3), (13, 64), (25, 17)] {
                let a: Vec<f32> = (0..rows * k).map(value).collect();
                let w: Vec<f32> = (0..k * cols).map(|i| value(i + 3)).collect();
                let want = reference(&a, rows, k, &w, cols);
                for isa in Isa::available() {
                    let mut out = vec![f32::NAN; rows * cols];
                    let a = Rows {
                        data: &a,
                        stride: k,
                    };
                    // Outside a function compiled for the ISA the vector methods are calls, not
                    // inlined instructions: slow, but the same arithmetic.
                    match isa {
                        #[cfg(target_arch = "x86_64")]
                        Isa::Avx512 => matmul::<Zmm>(a, rows, k, &w, cols, &mut out, cols),
                        #[cfg(target_arch = "x86_64")]
                        Isa::Avx2 => matmul::<Ymm2>(a, rows, k, &w, cols, &mut out, cols),
                        _ => matmul::<Lanes>(a, rows, k, &w, cols, &mut out, cols),
                    }
                    for (x, y) in out.iter().zip(&want) {
                        assert!((x - y).abs() < 1e-4 * (1.0 + y.abs()), "{isa:?} {x} vs {y}");
                    }
                }
            }
        }
    }
}
