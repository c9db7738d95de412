//! Red-black Gauss-Seidel smoothing on one level, and the level residual.
//!
//! Cell `(i, k)` is red when `i + k` is even. A forward sweep updates all red
//! cells, then all black ones; the backward sweep (black, then red) is its
//! adjoint, so pre-smoothing forward and post-smoothing backward make a
//! symmetric V-cycle (a valid CG preconditioner).
//!
//! Both colours are done in one pass through memory: the colour updated second
//! runs one row behind the first (it needs the first colour's new values on its
//! own row and the two neighbouring rows, which are done by then), which gives
//! exactly the two-pass result with half the memory traffic.

use super::hierarchy::Level;

/// Updates the cells of one colour (`colour` 0 = red, 1 = black) in row `k`:
/// `u_P = (f_P + sum_N T_N u_N) / A_PP`; with `OVER`, over-relaxed,
/// `u_P += omega (that - u_P)`. With `simd` (only where [`simd_available`]),
/// the bulk of the row goes through the AVX2 kernel, which does the same
/// operations in the same order (same bits).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn relax_row<const OVER: bool>(
    omega: f64,
    west: &[f64],
    south: &[f64],
    inv_diag: &[f64],
    f: &[f64],
    u: &mut [f64],
    nx: usize,
    k: usize,
    colour: usize,
    simd: bool,
) {
    let s = nx + 2;
    let row = (k + 1) * s;
    let first = 1 + ((k + colour) & 1);
    // The padded layout keeps every neighbour index inside the arrays:
    // p - s >= 1 and p + s + 1 < (nx + 2) (nz + 2) for interior p.
    let len = u.len();
    assert!(
        west.len() == len && south.len() == len && inv_diag.len() == len && f.len() == len,
        "level arrays must share the padded layout"
    );
    assert!(row >= s && row + 2 * s <= len);
    #[allow(unused_mut)]
    let mut i = first;
    #[cfg(target_arch = "x86_64")]
    if simd {
        // SAFETY: AVX2 is available (the caller checked `simd_available`),
        // and the bounds the kernel needs (row >= s, row + 2 s <= len, all
        // arrays of length len, 1 <= first) are asserted above.
        i = unsafe {
            relax_row_avx2::<OVER>(omega, west, south, inv_diag, f, u, s, row, first, nx)
        };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = simd;
    while i <= nx {
        let p = row + i;
        // SAFETY: s <= row, i in 1..=nx, and row + 2 s <= len, so p - s, p - 1,
        // p + 1 and p + s are all in 0..len, checked by the asserts above.
        unsafe {
            let v = *f.get_unchecked(p)
                + *west.get_unchecked(p) * *u.get_unchecked(p - 1)
                + *west.get_unchecked(p + 1) * *u.get_unchecked(p + 1)
                + *south.get_unchecked(p) * *u.get_unchecked(p - s)
                + *south.get_unchecked(p + s) * *u.get_unchecked(p + s);
            let gs = v * *inv_diag.get_unchecked(p);
            *u.get_unchecked_mut(p) = if OVER {
                let old = *u.get_unchecked(p);
                old + omega * (gs - old)
            } else {
                gs
            };
        }
        i += 2;
    }
}

/// Whether [`relax_row`]'s vector kernel can run on this CPU.
#[inline]
pub(crate) fn simd_available() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// The eight values `x[q..q + 8]` split by colour: `.0` holds the cells
/// `q, q + 4, q + 2, q + 6` (in that lane order), `.1` the cells in between,
/// `q + 1, q + 5, q + 3, q + 7` (the AVX2 kernels' shared load).
///
/// # Safety
///
/// AVX2 must be available and `x.add(q) .. x.add(q + 8)` readable.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) unsafe fn split_colours(
    x: *const f64,
    q: usize,
) -> (std::arch::x86_64::__m256d, std::arch::x86_64::__m256d) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract.
    unsafe {
        let a = _mm256_loadu_pd(x.add(q));
        let b = _mm256_loadu_pd(x.add(q + 4));
        (_mm256_unpacklo_pd(a, b), _mm256_unpackhi_pd(a, b))
    }
}

/// The cells `first, first + 2, ...` of the padded row starting at `row`,
/// four updates (eight cells) at a time, as long as all eight are in the
/// row (`i + 6 <= nx`); returns the first cell left to the scalar loop.
///
/// Eight consecutive values `x[p..p + 8]` are loaded as two vectors `a`, `b`;
/// `unpacklo(a, b)` holds the cells `p, p + 4, p + 2, p + 6` (the colour's),
/// `unpackhi(a, b)` the cells in between. Every operand is permuted alike, so
/// each lane computes exactly the scalar expression of its cell, with the
/// same roundings (multiplications and additions, no fused multiply-add).
/// The new values are written as scalars, only to the colour's cells.
///
/// # Safety
///
/// AVX2 must be available; `west`, `south`, `inv_diag`, `f` and `u` must have
/// one length `len` with `s <= row`, `row + 2 s <= len`, `s = nx + 2` and
/// `first >= 1`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn relax_row_avx2<const OVER: bool>(
    omega: f64,
    west: &[f64],
    south: &[f64],
    inv_diag: &[f64],
    f: &[f64],
    u: &mut [f64],
    s: usize,
    row: usize,
    first: usize,
    nx: usize,
) -> usize {
    use std::arch::x86_64::*;
    // Colour cells (.0) and the cells in between (.1) of x[q..q + 8].
    let pair = |x: *const f64, q: usize| split_colours(x, q);
    let lo = |x: *const f64, q: usize| split_colours(x, q).0;
    let (wp, sp, dp, fp) = (west.as_ptr(), south.as_ptr(), inv_diag.as_ptr(), f.as_ptr());
    let up = u.as_mut_ptr();
    let mut i = first;
    // SAFETY: for p = row + i with i >= first >= 1 and i + 6 <= nx, the
    // lowest index read is p - s - 1 >= row - s >= 0 and the highest is
    // p + s + 7 = row + s + i + 7 <= row + s + nx + 1 < row + 2 s <= len; the
    // stores go to p, p + 2, p + 4, p + 6 <= row + nx < len. AVX2 is there
    // (the caller's contract).
    unsafe {
        let om = _mm256_set1_pd(omega);
        while i + 6 <= nx {
            let p = row + i;
            let (u_c, u_e) = pair(up, p);
            let (w_c, w_e) = pair(wp, p);
            let mut v = lo(fp, p);
            v = _mm256_add_pd(v, _mm256_mul_pd(w_c, lo(up, p - 1)));
            v = _mm256_add_pd(v, _mm256_mul_pd(w_e, u_e));
            v = _mm256_add_pd(v, _mm256_mul_pd(lo(sp, p), lo(up, p - s)));
            v = _mm256_add_pd(v, _mm256_mul_pd(lo(sp, p + s), lo(up, p + s)));
            let gs = _mm256_mul_pd(v, lo(dp, p));
            let new = if OVER {
                _mm256_add_pd(u_c, _mm256_mul_pd(om, _mm256_sub_pd(gs, u_c)))
            } else {
                gs
            };
            // Lanes: cells p, p + 4 (low half), p + 2, p + 6 (high half).
            let low = _mm256_castpd256_pd128(new);
            let high = _mm256_extractf128_pd::<1>(new);
            _mm_storel_pd(up.add(p), low);
            _mm_storeh_pd(up.add(p + 4), low);
            _mm_storel_pd(up.add(p + 2), high);
            _mm_storeh_pd(up.add(p + 6), high);
            i += 8;
        }
    }
    i
}

/// One red-black sweep: red then black when `forward`, black then red otherwise.
pub(crate) fn sweep(level: &mut Level, forward: bool) {
    sweeps(level, forward, 1);
}

/// `count` red-black sweeps in one pass through memory: sweep `s` trails
/// sweep `s - 1` by two rows, which is the closest that keeps every update
/// reading exactly the values it reads in `count` separate sweeps (same
/// result to the last bit), so the level's arrays stream through the cache
/// once instead of `count` times.
pub(crate) fn sweeps(level: &mut Level, forward: bool, count: usize) {
    for j in 0..sweep_steps(level, count) {
        sweep_step(level, forward, count, j);
    }
}

/// Number of steps of [`sweep_step`] that `count` pipelined sweeps take.
pub(crate) fn sweep_steps(level: &Level, count: usize) -> usize {
    if count == 0 {
        0
    } else {
        level.nz + 2 * count
    }
}

/// Step `j` of `count` pipelined sweeps: sweep `s` relaxes the first colour on
/// row `j - 2 s` and the second colour on row `j - 2 s - 1` (where those rows
/// exist). After step `j`, rows `< j - 2 count + 2` hold their final values.
pub(crate) fn sweep_step(level: &mut Level, forward: bool, count: usize, j: usize) {
    sweep_step_with(level, forward, count, j, simd_available());
}

/// [`sweep_step`], with the vector kernel (`simd`, only where
/// [`simd_available`]) or the scalar loop alone (the same bits).
fn sweep_step_with(level: &mut Level, forward: bool, count: usize, j: usize, simd: bool) {
    let simd = simd && simd_available();
    let (first, second) = if forward { (0, 1) } else { (1, 0) };
    let (nx, nz) = (level.nx, level.nz);
    let Level {
        west,
        south,
        inv_diag,
        f,
        u,
        red_omega,
        ..
    } = level;
    let omega = *red_omega;
    // Red (colour 0) is over-relaxed where asked; black stays plain
    // Gauss-Seidel, so a forward sweep still leaves zero black residuals.
    let row = |colour: usize, k: usize, u: &mut Vec<f64>| {
        if colour == 0 && omega != 1.0 {
            relax_row::<true>(omega, west, south, inv_diag, f, u, nx, k, colour, simd);
        } else {
            relax_row::<false>(omega, west, south, inv_diag, f, u, nx, k, colour, simd);
        }
    };
    for s in 0..count {
        let Some(k) = j.checked_sub(2 * s) else {
            break;
        };
        if k < nz {
            row(first, k, u);
        }
        if k >= 1 && k - 1 < nz {
            row(second, k - 1, u);
        }
    }
}

/// Exact solves of the x-lines (rows) `k` with `k % 2 == parity`, the
/// z-neighbours held at their current values (zebra line Gauss-Seidel), with
/// the factors of [`Level::factor_lines`]. The forward pass stores `g` in `u`
/// (a row's right-hand side reads only the neighbouring rows). `NINE`: a
/// nine-point level, whose diagonal couplings also reach only the
/// neighbouring rows, so the zebra order is the same.
fn x_lines<const NINE: bool>(level: &mut Level, parity: usize) {
    let (nx, nz, s) = (level.nx, level.nz, level.stride());
    let Level {
        west,
        south,
        sw,
        se,
        f,
        u,
        lx_e,
        lx_inv,
        ..
    } = level;
    for k in (parity..nz).step_by(2) {
        let q0 = (k + 1) * s + 1;
        let mut g = 0.0;
        for q in q0..q0 + nx {
            let mut r = f[q] + south[q] * u[q - s] + south[q + s] * u[q + s];
            if NINE {
                r += sw[q] * u[q - s - 1]
                    + se[q] * u[q - s + 1]
                    + sw[q + s + 1] * u[q + s + 1]
                    + se[q + s - 1] * u[q + s - 1];
            }
            g = (r + west[q] * g) * lx_inv[q];
            u[q] = g;
        }
        let mut next = 0.0;
        for q in (q0..q0 + nx).rev() {
            next = u[q] + lx_e[q] * next;
            u[q] = next;
        }
    }
}

/// Exact solves of the z-lines (columns) `i` with `i % 2 == parity`, all
/// columns of that parity together row by row (contiguous memory). `NINE`:
/// as in [`x_lines`], the diagonal couplings reach only the neighbouring
/// columns.
fn z_lines<const NINE: bool>(level: &mut Level, parity: usize) {
    let (nx, nz, s) = (level.nx, level.nz, level.stride());
    let Level {
        west,
        south,
        sw,
        se,
        f,
        u,
        lz_e,
        lz_inv,
        ..
    } = level;
    for k in 0..nz {
        let q0 = (k + 1) * s + 1;
        for q in (q0 + parity..q0 + nx).step_by(2) {
            let mut r = f[q] + west[q] * u[q - 1] + west[q + 1] * u[q + 1];
            if NINE {
                r += sw[q] * u[q - s - 1]
                    + se[q] * u[q - s + 1]
                    + sw[q + s + 1] * u[q + s + 1]
                    + se[q + s - 1] * u[q + s - 1];
            }
            u[q] = (r + south[q] * u[q - s]) * lz_inv[q];
        }
    }
    for k in (0..nz).rev() {
        let q0 = (k + 1) * s + 1;
        for q in (q0 + parity..q0 + nx).step_by(2) {
            u[q] += lz_e[q] * u[q + s];
        }
    }
}

/// One alternating zebra line sweep: even then odd x-lines, then even then odd
/// z-lines when `forward`; the exact reverse (its adjoint) otherwise, so that
/// forward pre- and backward post-smoothing make a symmetric cycle. Robust
/// where cells are much longer in one direction than the other (stretched
/// grids), whichever direction that is. Five- and nine-point levels.
pub(crate) fn line_sweep(level: &mut Level, forward: bool) {
    if level.is_nine_point() {
        line_sweep_of::<true>(level, forward);
    } else {
        line_sweep_of::<false>(level, forward);
    }
}

fn line_sweep_of<const NINE: bool>(level: &mut Level, forward: bool) {
    if forward {
        x_lines::<NINE>(level, 0);
        x_lines::<NINE>(level, 1);
        z_lines::<NINE>(level, 0);
        z_lines::<NINE>(level, 1);
    } else {
        z_lines::<NINE>(level, 1);
        z_lines::<NINE>(level, 0);
        x_lines::<NINE>(level, 1);
        x_lines::<NINE>(level, 0);
    }
}

/// Residual `f - A u` at cell `p` (padded index) of a level.
#[inline(always)]
pub(crate) fn residual_at(level: &Level, p: usize) -> f64 {
    let s = level.stride();
    let (w, so, u) = (&level.west, &level.south, &level.u);
    level.f[p] - level.diag[p] * u[p]
        + w[p] * u[p - 1]
        + w[p + 1] * u[p + 1]
        + so[p] * u[p - s]
        + so[p + s] * u[p + s]
}

/// [`residual_at`] without bounds checks, for the hot transfer loops.
///
/// # Safety
///
/// `p` must be an interior cell of the padded layout (`p - stride` and
/// `p + stride + 1` inside it), and `f`, `diag`, `west`, `south` and `u`
/// must all have the padded length.
#[inline(always)]
pub(crate) unsafe fn residual_at_unchecked(level: &Level, p: usize) -> f64 {
    let s = level.stride();
    let g = |v: &Vec<f64>, q: usize| *v.get_unchecked(q);
    let (w, so, u) = (&level.west, &level.south, &level.u);
    g(&level.f, p) - g(&level.diag, p) * g(u, p)
        + g(w, p) * g(u, p - 1)
        + g(w, p + 1) * g(u, p + 1)
        + g(so, p) * g(u, p - s)
        + g(so, p + s) * g(u, p + s)
}

/// Residual `f - A u` at cell `p` of a nine-point level.
#[inline(always)]
pub(crate) fn residual_at9(level: &Level, p: usize) -> f64 {
    let s = level.stride();
    let (sw, se, u) = (&level.sw, &level.se, &level.u);
    residual_at(level, p)
        + sw[p] * u[p - s - 1]
        + se[p] * u[p - s + 1]
        + sw[p + s + 1] * u[p + s + 1]
        + se[p + s - 1] * u[p + s - 1]
}

/// One Gauss-Seidel sweep of a nine-point level in four colours (cell
/// `(i, k)` has colour `(i mod 2) + 2 (k mod 2)`; no two cells of one colour
/// are neighbours in a nine-point stencil): colours 0 to 3 when `forward`,
/// 3 to 0 otherwise (the adjoint, for symmetric cycles).
///
/// In one pass through memory, with exactly the four-pass result: a cell's
/// neighbours of other colours on its own row have the other colour of that
/// row, and those on the rows above and below have the colours of the other
/// row parity. So both colours of a row are relaxed together, and a row of
/// the second parity follows as soon as the rows on both sides of it are done
/// (forward: even row `2j`, then odd row `2j - 1`; backward: odd row
/// `2j + 1`, then even row `2j`).
pub(crate) fn colour_sweep(level: &mut Level, forward: bool) {
    let nz = level.nz;
    // Rows of the leading parity (even forward, odd backward) go first; the
    // row below each follows it.
    let lead = usize::from(!forward);
    for m in (lead..=nz).step_by(2) {
        if m < nz {
            colour_row(level, m, forward);
        }
        if m >= 1 {
            colour_row(level, m - 1, forward);
        }
    }
}

/// Both colours of row `k` of a nine-point level: even then odd cells when
/// `forward`, odd then even otherwise.
fn colour_row(level: &mut Level, k: usize, forward: bool) {
    let (nx, nz, s) = (level.nx, level.nz, level.stride());
    let Level {
        west,
        south,
        sw,
        se,
        inv_diag,
        f,
        u,
        ..
    } = level;
    let len = u.len();
    assert!(
        [
            west.len(),
            south.len(),
            sw.len(),
            se.len(),
            inv_diag.len(),
            f.len()
        ]
        .iter()
        .all(|l| *l == len)
            && len == s * (nz + 2)
            && k < nz,
        "level arrays must share the padded layout"
    );
    let order = if forward { [0, 1] } else { [1, 0] };
    let row = (k + 1) * s + 1;
    for ci in order {
        for p in (row + ci..row + nx).step_by(2) {
            // SAFETY: p is an interior cell of the padded layout
            // (row >= s + 1, p < row + nx <= (nz + 1) s - 1), so
            // p - s - 1 >= 0 and p + s + 1 < (nz + 2) s = len.
            unsafe {
                let g = |v: &Vec<f64>, q: usize| *v.get_unchecked(q);
                let x = g(f, p)
                    + g(west, p) * g(u, p - 1)
                    + g(west, p + 1) * g(u, p + 1)
                    + g(south, p) * g(u, p - s)
                    + g(south, p + s) * g(u, p + s)
                    + g(sw, p) * g(u, p - s - 1)
                    + g(se, p) * g(u, p - s + 1)
                    + g(sw, p + s + 1) * g(u, p + s + 1)
                    + g(se, p + s - 1) * g(u, p + s - 1);
                *u.get_unchecked_mut(p) = x * g(inv_diag, p);
            }
        }
    }
}

/// Squared 2-norm of the residual `f - A u` over the level's cells; with
/// `zero_colour = Some(c)` the cells of colour `c` (0 red, 1 black) are known
/// to have zero residual (they were relaxed last) and are skipped.
pub(crate) fn residual_norm_sq(level: &Level, zero_colour: Option<usize>) -> f64 {
    (0..level.nz)
        .map(|k| residual_row_sq(level, k, zero_colour))
        .sum()
}

/// Row `k`'s part of [`residual_norm_sq`].
pub(crate) fn residual_row_sq(level: &Level, k: usize, zero_colour: Option<usize>) -> f64 {
    residual_row_sq_with(level, k, zero_colour, simd_available())
}

/// [`residual_row_sq`], with the vector kernel for one colour (`simd`, only
/// where [`simd_available`]) or the scalar loop alone (the same bits).
fn residual_row_sq_with(level: &Level, k: usize, zero_colour: Option<usize>, simd: bool) -> f64 {
    assert!(
        k < level.nz
            && level.u.len() == level.stride() * (level.nz + 2)
            && [&level.west, &level.south, &level.diag, &level.f]
                .iter()
                .all(|v| v.len() == level.u.len()),
        "level arrays must share the padded layout"
    );
    let mut sum = 0.0;
    let step = if zero_colour.is_some() { 2 } else { 1 };
    let row = level.at(0, k);
    // First cell whose colour is not the zero one: colour of (i, k) is (i + k) % 2.
    let mut i = zero_colour.map_or(0, |c| (k + c + 1) & 1);
    #[cfg(target_arch = "x86_64")]
    if simd && zero_colour.is_some() && simd_available() {
        // SAFETY: AVX2 is available; every block's cells i, i + 2, i + 4,
        // i + 6 (i + 6 < nx) are interior and read p - s - 1 ..= p + s + 7
        // with p = row + i, inside the padded arrays (asserted above).
        unsafe {
            (sum, i) = residual_sq_avx2(level, row, i, sum);
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = simd;
    while i < level.nx {
        // SAFETY: row + i is an interior cell (i < nx, k < nz) and the
        // arrays have the padded length (asserted above).
        let r = unsafe { residual_at_unchecked(level, row + i) };
        sum += r * r;
        i += step;
    }
    sum
}

/// Residuals `f - A u` of the four cells `p, p + 2, p + 4, p + 6` of a
/// five-point level, in that order: the scalar expression of
/// [`residual_at`] in every lane, same operations, same order (no FMA). The
/// eight cells `p..p + 8` are loaded as two vectors and deinterleaved
/// (`unpacklo` holds the lanes `p, p + 4, p + 2, p + 6`), then permuted.
///
/// # Safety
///
/// AVX2 must be available, and `p - stride - 1 ..= p + stride + 7` must be
/// inside the level's padded arrays (`f`, `diag`, `west`, `south`, `u`).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
pub(crate) unsafe fn residual4_avx2(level: &Level, p: usize) -> std::arch::x86_64::__m256d {
    use std::arch::x86_64::*;
    let s = level.stride();
    let (fp, dp, wp, sp, up) = (
        level.f.as_ptr(),
        level.diag.as_ptr(),
        level.west.as_ptr(),
        level.south.as_ptr(),
        level.u.as_ptr(),
    );
    // SAFETY: the caller's contract covers every access below.
    unsafe {
        let pair = |x: *const f64, q: usize| split_colours(x, q);
        let lo = |x: *const f64, q: usize| split_colours(x, q).0;
        let (u_c, u_e) = pair(up, p);
        let (w_c, w_e) = pair(wp, p);
        let mut r = _mm256_sub_pd(lo(fp, p), _mm256_mul_pd(lo(dp, p), u_c));
        r = _mm256_add_pd(r, _mm256_mul_pd(w_c, lo(up, p - 1)));
        r = _mm256_add_pd(r, _mm256_mul_pd(w_e, u_e));
        r = _mm256_add_pd(r, _mm256_mul_pd(lo(sp, p), lo(up, p - s)));
        r = _mm256_add_pd(r, _mm256_mul_pd(lo(sp, p + s), lo(up, p + s)));
        // Lanes p, p + 4, p + 2, p + 6 -> p, p + 2, p + 4, p + 6.
        _mm256_permute4x64_pd::<0b11_01_10_00>(r)
    }
}

/// [`residual_row_sq_with`]'s vector blocks: from cell `i` of the padded
/// row starting at `row`, every other cell, four at a time while all four
/// are in the row (`i + 6 < nx`); their squares are added to `sum` one by
/// one in cell order (the scalar loop's sum). Returns the sum and the first
/// cell left.
///
/// # Safety
///
/// AVX2 must be available; `row` must start an interior row of the level
/// (`row = at(0, k)`, `k < nz`) and the level's arrays have the padded length.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn residual_sq_avx2(level: &Level, row: usize, mut i: usize, mut sum: f64) -> (f64, usize) {
    use std::arch::x86_64::*;
    // SAFETY: p = row + i with i + 6 < nx reads p - s - 1 >= 0 ..= p + s + 7
    // <= row + s + nx < len, inside the padded arrays (caller's contract).
    unsafe {
        while i + 6 < level.nx {
            let r = residual4_avx2(level, row + i);
            let sq = _mm256_mul_pd(r, r);
            let (a, b) = (_mm256_castpd256_pd128(sq), _mm256_extractf128_pd::<1>(sq));
            sum += _mm_cvtsd_f64(a);
            sum += _mm_cvtsd_f64(_mm_unpackhi_pd(a, a));
            sum += _mm_cvtsd_f64(b);
            sum += _mm_cvtsd_f64(_mm_unpackhi_pd(b, b));
            i += 8;
        }
    }
    (sum, i)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::field::Field;
    use crate::grid::{Geometry, Grid};
    use crate::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
    use crate::Boundaries;

    fn level(nx: usize, nz: usize) -> (DiffusionOperator, Level) {
        let g =
            Grid::uniform(Geometry::Planar, nx, nz, 1.0, 0.7, Boundaries::closed_box()).unwrap();
        let c = Field::from_fn_cells(&g, |x, z| 1.0 + x * z);
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        let op =
            DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_value())).unwrap();
        let l = Level::finest(&op).unwrap();
        (op, l)
    }

    /// The four-colour sweep as four separate passes (the definition).
    fn four_pass_colour_sweep(level: &mut Level, forward: bool) {
        let order = if forward { [0, 1, 2, 3] } else { [3, 2, 1, 0] };
        for c in order {
            for k in ((c >> 1)..level.nz).step_by(2) {
                for i in ((c & 1)..level.nx).step_by(2) {
                    let p = level.at(i, k);
                    // f - A u + A_PP u_P = f + sum of the couplings.
                    let x = super::residual_at9(level, p) + level.diag[p] * level.u[p];
                    level.u[p] = x * level.inv_diag[p];
                }
            }
        }
    }

    #[test]
    fn one_pass_colour_sweep_equals_four_colour_passes() {
        use super::super::hierarchy::SideKind;
        use super::super::transfer::Transfer;
        // Nine-point Galerkin coarse levels of even and odd sizes.
        for (nx, nz) in [(14, 11), (13, 16), (9, 9)] {
            let (_, fine) = level(nx, nz);
            let (mut c, mut plan) = fine.coarse_structure(true).unwrap();
            let mut t = Transfer::new(&fine, &c, &[SideKind::Dirichlet; 4], true);
            t.coarsen(&fine, &mut plan, &mut c).unwrap();
            assert!(c.is_nine_point());
            for k in 0..c.nz {
                for i in 0..c.nx {
                    let q = c.at(i, k);
                    c.f[q] = ((q * 7919) % 13) as f64 - 6.0;
                    c.u[q] = ((q * 104_729) % 11) as f64 * 0.1;
                }
            }
            for forward in [true, false] {
                let (mut one, mut four) = (c.clone(), c.clone());
                colour_sweep(&mut one, forward);
                four_pass_colour_sweep(&mut four, forward);
                // Same updates in the same order (the reference sums a
                // cell's couplings in another order: rounding only).
                let diff = one.u.iter().zip(&four.u).map(|(a, b)| (a - b).abs());
                let diff = diff.fold(0.0, f64::max);
                assert!(diff < 1e-13, "{nx}x{nz} forward {forward}: {diff}");
                assert_ne!(one.u, c.u);
            }
        }
    }

    /// Residual at every cell of rows (`x_lines`) or columns of `parity`.
    fn line_residual(level: &Level, rows: bool, parity: usize) -> f64 {
        let mut worst = 0.0f64;
        for k in 0..level.nz {
            for i in 0..level.nx {
                if (if rows { k } else { i }) % 2 == parity {
                    let p = level.at(i, k);
                    let r = if level.is_nine_point() {
                        residual_at9(level, p)
                    } else {
                        residual_at(level, p)
                    };
                    worst = worst.max(r.abs());
                }
            }
        }
        worst
    }

    #[test]
    fn line_solves_zero_the_residual_on_their_lines_on_five_and_nine_point_levels() {
        use super::super::hierarchy::SideKind;
        use super::super::transfer::Transfer;
        for (nx, nz) in [(14, 11), (13, 16)] {
            let (_, fine) = level(nx, nz);
            let (mut c, mut plan) = fine.coarse_structure(true).unwrap();
            let mut t = Transfer::new(&fine, &c, &[SideKind::Dirichlet; 4], true);
            t.coarsen(&fine, &mut plan, &mut c).unwrap();
            for mut l in [fine, c] {
                l.factor_lines();
                for k in 0..l.nz {
                    for i in 0..l.nx {
                        let q = l.at(i, k);
                        l.f[q] = ((q * 7919) % 13) as f64 - 6.0;
                        l.u[q] = ((q * 104_729) % 11) as f64 * 0.1;
                    }
                }
                let scale = l.f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
                for parity in [0, 1] {
                    let before = line_residual(&l, true, parity);
                    if l.is_nine_point() {
                        x_lines::<true>(&mut l, parity);
                    } else {
                        x_lines::<false>(&mut l, parity);
                    }
                    let after = line_residual(&l, true, parity);
                    assert!(
                        after < 1e-12 * scale && before > 1e-3 * scale,
                        "x {parity}: {after}"
                    );
                    if l.is_nine_point() {
                        z_lines::<true>(&mut l, parity);
                    } else {
                        z_lines::<false>(&mut l, parity);
                    }
                    let after = line_residual(&l, false, parity);
                    assert!(after < 1e-12 * scale, "z {parity}: {after}");
                }
            }
        }
    }

    /// A level with pseudo-random coefficients (contrast ~100), right-hand
    /// side and iterate; `seed` varies them.
    pub(crate) fn random_level(nx: usize, nz: usize, seed: u64) -> Level {
        let hash = move |a: f64, b: f64| {
            let mut h = a.to_bits() ^ b.to_bits().rotate_left(29) ^ seed;
            h ^= h >> 33;
            h = h.wrapping_mul(0xff51_afd7_ed55_8ccd);
            h ^= h >> 33;
            (h >> 11) as f64 / (1u64 << 53) as f64
        };
        let g =
            Grid::uniform(Geometry::Planar, nx, nz, 1.0, 0.7, Boundaries::closed_box()).unwrap();
        let c = Field::from_fn_cells(&g, |x, z| 10f64.powf(2.0 * hash(x, z)));
        let (kx, kz) = harmonic_face_coefficients(&g, &c).unwrap();
        let op =
            DiffusionOperator::assemble(&g, kx, kz, ScalarBc::all(SideBc::zero_value())).unwrap();
        let mut l = Level::finest(&op).unwrap();
        for k in 0..nz {
            for i in 0..nx {
                let q = l.at(i, k);
                l.f[q] = hash(q as f64, 1.5) - 0.5;
                l.u[q] = hash(q as f64, -2.5) - 0.5;
            }
        }
        l
    }

    #[test]
    fn simd_sweeps_equal_scalar_sweeps_bit_for_bit() {
        if !simd_available() {
            eprintln!("no AVX2 here: only the scalar path runs");
        }
        let mut seed = 1;
        // Even and odd sizes, rows shorter than one vector block (nx < 7)
        // and rows with every remainder of the 8-cell blocks.
        for (nx, nz) in [
            (5, 4),
            (6, 7),
            (16, 9),
            (37, 22),
            (40, 31),
            (33, 33),
            (71, 8),
        ] {
            for omega in [1.0, 1.3] {
                for forward in [true, false] {
                    for count in [1, 2, 3] {
                        seed += 1;
                        let mut l = random_level(nx, nz, seed);
                        l.red_omega = omega;
                        let (mut simd, mut scalar) = (l.clone(), l.clone());
                        for j in 0..sweep_steps(&l, count) {
                            sweep_step_with(&mut simd, forward, count, j, true);
                            sweep_step_with(&mut scalar, forward, count, j, false);
                        }
                        assert_ne!(simd.u, l.u);
                        let same = simd
                            .u
                            .iter()
                            .zip(&scalar.u)
                            .all(|(a, b)| a.to_bits() == b.to_bits());
                        assert!(
                            same,
                            "{nx}x{nz} omega {omega} forward {forward} count {count}"
                        );
                        // The public entry uses the vector kernel where it can.
                        sweeps(&mut l, forward, count);
                        assert!(l
                            .u
                            .iter()
                            .zip(&scalar.u)
                            .all(|(a, b)| a.to_bits() == b.to_bits()));
                        // The fused residual norm of one colour, and of all cells.
                        for k in 0..nz {
                            for zero in [Some(0), Some(1), None] {
                                let a = residual_row_sq_with(&l, k, zero, true);
                                let b = residual_row_sq_with(&l, k, zero, false);
                                assert_eq!(a.to_bits(), b.to_bits(), "{nx}x{nz} row {k}");
                                assert_eq!(a.to_bits(), residual_row_sq(&l, k, zero).to_bits());
                            }
                        }
                    }
                }
            }
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)]
    fn fused_sweep_equals_two_colour_passes_and_zeroes_last_colour_residual() {
        let (op, mut l) = level(7, 5);
        let n = op.len();
        let b: Vec<f64> = (0..n).map(|p| ((p * 7919) % 13) as f64 - 6.0).collect();
        for k in 0..l.nz {
            for i in 0..l.nx {
                let q = l.at(i, k);
                l.f[q] = b[k * l.nx + i];
            }
        }
        sweep(&mut l, true);
        // Reference: plain two-pass red-black GS on the unpadded operator.
        // The cells of one colour are not neighbours, so relaxing a colour
        // is x_P += r_P / A_PP with one residual r = b - A x for all of them.
        let mut x = vec![0.0; n];
        let nx = l.nx;
        let mut r = vec![0.0; n];
        for colour in 0..2 {
            op.residual(&x, &b, &mut r);
            for p in (0..n).filter(|p| (p % nx + p / nx) % 2 == colour) {
                x[p] += r[p] / op.diag[p];
            }
        }
        for p in 0..n {
            let q = l.at(p % nx, p / nx);
            assert!(
                (l.u[q] - x[p]).abs() < 1e-13 * x[p].abs().max(1.0),
                "cell {p}"
            );
            // Black cells were updated last: their residual vanishes.
            if (p % nx + p / nx) % 2 == 1 {
                assert!(residual_at(&l, q).abs() < 1e-12);
            }
        }
        // Fused multi-sweeps equal repeated single sweeps, bit for bit.
        for forward in [true, false] {
            let mut one = l.clone();
            let mut fused = l.clone();
            for _ in 0..3 {
                sweep(&mut one, forward);
            }
            sweeps(&mut fused, forward, 3);
            assert_eq!(one.u, fused.u);
        }
        // Residual norm agrees with the operator's own residual.
        let mut r = vec![0.0; n];
        op.residual(&x, &b, &mut r);
        let rn: f64 = r.iter().map(|v| v * v).sum();
        assert!((residual_norm_sq(&l, None) - rn).abs() < 1e-12 * rn);
        assert!((residual_norm_sq(&l, Some(1)) - rn).abs() < 1e-12 * rn);
    }
}
