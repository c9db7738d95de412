//! Grid transfers between a level and the next coarser one.
//!
//! Prolongation `P` is bilinear-type interpolation from the (up to) four
//! nearest coarse centres, a product of 1-D weights per fine cell. The 1-D
//! weights are operator-dependent: between two coarse centres the correction
//! changes in proportion to the fine resistance `sum d / T` crossed (flux
//! continuity), which is linear interpolation in the cell-centre coordinates
//! for a constant coefficient (exact for linear functions on stretched grids)
//! and keeps the kink of the correction at a coefficient jump (bed surface).
//! Beyond the outermost coarse centre a fine centre is extrapolated towards
//! zero at a Dirichlet wall (the correction vanishes there) and held constant
//! at a Neumann side or an axis. The weights are stored in `f32`: they only
//! need to define some good interpolation, and `R = P^T` uses the same values.
//!
//! The span fractions behind each weight depend only on the grids and are
//! planned once (`WeightPlans`); [`Transfer::refresh`] recomputes the weights
//! in place from the fine level's face resistances when the coefficients change.
//!
//! Restriction is `R = P^T`: each fine residual is distributed to the coarse
//! cells with the interpolation weights. Away from Dirichlet walls the weights
//! of a fine cell sum to one, so `R` conserves the integrated residual (the
//! finite-volume right-hand side is an integral over cells, hence a sum, not a
//! mean), and with `R = P^T` the V-cycle is symmetric.
//!
//! Interpolation of order two and residual restriction of order one add up to
//! more than the operator's order two, the condition for a
//! mesh-independent cell-centred multigrid convergence factor.

use super::galerkin::BoxWeights;
use super::hierarchy::{Coarsening, Level, SideKind, SpanBlocks};
#[cfg(target_arch = "x86_64")]
use super::smoother::residual4_avx2;
use super::smoother::{residual_at, residual_at9, residual_at_unchecked, simd_available};
use crate::error::SolverError;

/// Calls `f::<ODD_ROW, CX>(args)` for fine row `k` of black-box weights
/// `bw`: `ODD_ROW` when the row lies between two coarse rows, `CX` when the
/// x direction is coarsened.
macro_rules! by_row_parity {
    ($bw:expr, $k:expr, $f:ident($($arg:expr),*)) => {
        match ($bw.cz && $k % 2 == 1, $bw.cx) {
            (false, false) => $f::<false, false>($($arg),*),
            (false, true) => $f::<false, true>($($arg),*),
            (true, false) => $f::<true, false>($($arg),*),
            (true, true) => $f::<true, true>($($arg),*),
        }
    };
}

/// Linear interpolation of one fine index from (up to) two coarse indices.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Interp {
    pub i0: usize,
    pub i1: usize,
    pub w0: f64,
    pub w1: f64,
}

/// Interpolation tables between a fine level and the next coarser one.
#[derive(Debug, Clone)]
pub(crate) struct Transfer {
    /// Coarse neighbours (and geometric weights) per fine column.
    pub x: Vec<Interp>,
    /// Coarse neighbours (and geometric weights) per fine row.
    pub z: Vec<Interp>,
    /// Operator-dependent x weights `[w0, w1]` per fine cell (row-major).
    pub wx: Vec<[f32; 2]>,
    /// Operator-dependent z weights `[w0, w1]` per fine cell (row-major).
    pub wz: Vec<[f32; 2]>,
    /// How the x weights of each fine column follow from the resistances.
    plan_x: WeightPlans,
    /// ... and the z weights of each fine row.
    plan_z: WeightPlans,
    /// Scratch: the z-pair resistance of every column of the current pair.
    total_row: Vec<f64>,
    /// Scratch: the x-pair resistances of the current row.
    total_x: Vec<f64>,
    /// Scratch: the z part resistances of the current row.
    part_row: Vec<f64>,
    /// Black-box interpolation with a Galerkin coarse operator (replaces the
    /// tensor-product weights above when present).
    boxw: Option<BoxWeights>,
    /// The fine columns `run.0..run.1` follow the standard coarsening
    /// pattern (see [`standard_run`]), which the vector row kernels use.
    run: (usize, usize),
}

/// The operator-dependent weights of one fine index (column or row).
#[derive(Debug, Clone, Copy)]
enum WeightRule {
    /// Between two coarse centres: `w1 = R(c0 -> x) / R(c0 -> c1)`, with the
    /// spans `part` and the pair `total` (an index into `totals`).
    Pair { part: (usize, usize), total: usize },
    /// Towards a Dirichlet wall: `w0 = R(wall -> x) / R(wall -> c0)`.
    Wall {
        part: (usize, usize),
        total: (usize, usize),
    },
    /// The geometric weights (a coarse centre on the fine one, or a Neumann side).
    Geometric,
}

/// Weight rules of one direction, with their span lists `(face, fraction)`:
/// the resistance between two positions is `sum fraction * R_face`.
#[derive(Debug, Clone)]
struct WeightPlans {
    rules: Vec<WeightRule>,
    spans: Vec<(usize, f64)>,
    /// Span ranges of the coarse-pair resistances `R(c0 -> c1)`.
    totals: Vec<(usize, usize)>,
    /// Pair rules whose part is a single span: `(index, face, fraction, total)`.
    single: Vec<(u32, u32, f64, u32)>,
    /// Indices of the other rules that are not geometric.
    general: Vec<u32>,
    /// `single` in blocks of four consecutive indices (the vector kernel's).
    single_blocks: Vec<SingleBlock>,
    /// The span lists of `totals` in blocks (the vector kernel's).
    total_blocks: SpanBlocks,
    /// The end of the cells, the largest face and the largest total of
    /// `single_blocks` (what their kernel checks).
    single_bounds: (usize, usize, usize),
    /// The entries of `single` outside `single_blocks`.
    single_rest: Vec<(u32, u32, f64, u32)>,
}

/// Four entries of [`WeightPlans::single`] for the indices `i..i + 4`, by
/// lane: the part's face and fraction, the pair total, the geometric weights.
#[derive(Debug, Clone)]
struct SingleBlock {
    i: usize,
    face: [u32; 4],
    total: [u32; 4],
    fraction: [f64; 4],
    w0: [f64; 4],
    w1: [f64; 4],
}

impl WeightPlans {
    fn empty() -> Self {
        Self {
            rules: Vec::new(),
            spans: Vec::new(),
            totals: Vec::new(),
            single: Vec::new(),
            general: Vec::new(),
            single_blocks: Vec::new(),
            single_rest: Vec::new(),
            total_blocks: SpanBlocks::default(),
            single_bounds: (0, 0, 0),
        }
    }

    /// The plans for one direction: `faces` the fine faces, `fine` / `coarse`
    /// the cell centres, `interp` the geometric interpolation per fine index.
    fn new(faces: &[f64], fine: &[f64], coarse: &[f64], interp: &[Interp]) -> Self {
        let n = fine.len();
        let mut plans = Self {
            rules: Vec::with_capacity(n),
            spans: Vec::new(),
            totals: Vec::new(),
            single: Vec::new(),
            general: Vec::new(),
            single_blocks: Vec::new(),
            single_rest: Vec::new(),
            total_blocks: SpanBlocks::default(),
            single_bounds: (0, 0, 0),
        };
        let mut last_pair = None;
        for (i, w) in interp.iter().enumerate() {
            // Spans near fine centre i: its own coarse centre is within about
            // one fine cell, the neighbouring coarse centre within about three.
            let near = i.saturating_sub(1)..=(i + 2).min(n);
            let range = i.saturating_sub(3)..=(i + 4).min(n);
            let x = fine[i];
            let c0 = coarse[w.i0];
            let rule = if w.i1 != w.i0 {
                let pair = (w.i0.min(w.i1), w.i0.max(w.i1));
                // Neighbouring fine cells share a coarse pair: one total for both.
                if last_pair != Some(pair) {
                    let t = plans.push_spans(faces, fine, range, c0, coarse[w.i1]);
                    plans.totals.push(t);
                    last_pair = Some(pair);
                }
                let part = plans.push_spans(faces, fine, near, c0, x);
                WeightRule::Pair {
                    part,
                    total: plans.totals.len() - 1,
                }
            } else if w.w0 < 1.0 {
                let wall = if x < c0 { faces[0] } else { faces[n] };
                let part = plans.push_spans(faces, fine, near, wall, x);
                let total = plans.push_spans(faces, fine, range, wall, c0);
                WeightRule::Wall { part, total }
            } else {
                WeightRule::Geometric
            };
            plans.rules.push(rule);
        }
        for (i, rule) in plans.rules.iter().enumerate() {
            match *rule {
                WeightRule::Pair { part, total } if part.1 == part.0 + 1 => {
                    let (j, f) = plans.spans[part.0];
                    plans.single.push((i as u32, j as u32, f, total as u32));
                }
                WeightRule::Geometric => {}
                _ => plans.general.push(i as u32),
            }
        }
        let single = &plans.single;
        let mut b = 0;
        while b < single.len() {
            let i = single[b].0;
            if b + 4 <= single.len() && (1..4).all(|l| single[b + l].0 == i + l as u32) {
                let lane = |l: usize| single[b + l];
                let geo = |l: usize| interp[i as usize + l];
                plans.single_blocks.push(SingleBlock {
                    i: i as usize,
                    face: std::array::from_fn(|l| lane(l).1),
                    total: std::array::from_fn(|l| lane(l).3),
                    fraction: std::array::from_fn(|l| lane(l).2),
                    w0: std::array::from_fn(|l| geo(l).w0),
                    w1: std::array::from_fn(|l| geo(l).w1),
                });
                b += 4;
            } else {
                plans.single_rest.push(single[b]);
                b += 1;
            }
        }
        let lists: Vec<&[(usize, f64)]> = plans
            .totals
            .iter()
            .map(|&(a, b)| &plans.spans[a..b])
            .collect();
        plans.total_blocks = SpanBlocks::new(&lists, 0);
        plans.single_bounds = plans.single_blocks.iter().fold((0, 0, 0), |(c, f, t), b| {
            let max = |v: &[u32; 4]| v.iter().fold(0, |m, &x| m.max(x as usize));
            (c.max(b.i + 4), f.max(max(&b.face)), t.max(max(&b.total)))
        });
        plans
    }

    /// Appends the fine spans between positions `a` and `b` (face `j` spans
    /// centre `j - 1` to centre `j`, or a boundary face to its centre), among
    /// the faces `range`, with the overlapping fraction of each; returns their
    /// range in `spans`.
    fn push_spans(
        &mut self,
        faces: &[f64],
        centres: &[f64],
        range: std::ops::RangeInclusive<usize>,
        a: f64,
        b: f64,
    ) -> (usize, usize) {
        let n = centres.len();
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        let start = self.spans.len();
        for j in range {
            let s0 = if j == 0 { faces[0] } else { centres[j - 1] };
            let s1 = if j == n { faces[n] } else { centres[j] };
            let overlap = hi.min(s1) - lo.max(s0);
            if overlap > 1e-14 * (s1 - s0) {
                self.spans.push((j, overlap / (s1 - s0)));
            }
        }
        (start, self.spans.len())
    }

    /// Resistance of the spans `range` with face resistances `r`.
    #[inline]
    fn resistance(&self, range: (usize, usize), r: impl Fn(usize) -> f64) -> f64 {
        self.spans[range.0..range.1]
            .iter()
            .map(|&(j, w)| w * r(j))
            .sum()
    }
}

impl Transfer {
    /// Tables for `fine -> coarse`; `kinds` are the side kinds (west, east,
    /// south, north). The weights are those of `fine`'s current values.
    ///
    /// With `galerkin`, `P` is the black-box interpolation of `galerkin.rs`
    /// instead, and [`Transfer::coarsen`] makes the Galerkin coarse operator.
    pub fn new(fine: &Level, coarse: &Level, kinds: &[SideKind; 4], galerkin: bool) -> Self {
        if galerkin {
            let base = |nf: usize, nc: usize| -> Vec<Interp> {
                (0..nf)
                    .map(|i| {
                        let i0 = if nc < nf { i / 2 } else { i };
                        Interp {
                            i0,
                            i1: i0 + 1,
                            w0: 1.0,
                            w1: 0.0,
                        }
                    })
                    .collect()
            };
            return Self {
                x: base(fine.nx, coarse.nx),
                z: base(fine.nz, coarse.nz),
                wx: Vec::new(),
                wz: Vec::new(),
                plan_x: WeightPlans::empty(),
                plan_z: WeightPlans::empty(),
                total_row: Vec::new(),
                total_x: Vec::new(),
                part_row: Vec::new(),
                boxw: Some(BoxWeights::new(fine, coarse)),
                run: (0, 0),
            };
        }
        let x = interp_1d(&fine.x_faces, &coarse.x_faces, kinds[0], kinds[1]);
        let z = interp_1d(&fine.z_faces, &coarse.z_faces, kinds[2], kinds[3]);
        let (nx, nz) = (fine.nx, fine.nz);
        let plan_x = WeightPlans::new(
            &fine.x_faces,
            &centres(&fine.x_faces),
            &centres(&coarse.x_faces),
            &x,
        );
        let plan_z = WeightPlans::new(
            &fine.z_faces,
            &centres(&fine.z_faces),
            &centres(&coarse.z_faces),
            &z,
        );
        // Geometric weights, kept where a rule says so (refresh skips them).
        let mut wx = vec![[0.0f32; 2]; nx * nz];
        let mut wz = vec![[0.0f32; 2]; nx * nz];
        for k in 0..nz {
            for i in 0..nx {
                wx[k * nx + i] = [x[i].w0 as f32, x[i].w1 as f32];
                wz[k * nx + i] = [z[k].w0 as f32, z[k].w1 as f32];
            }
        }
        // The row kernels index the coarse level through these tables
        // without bounds checks: every coarse index must be a coarse cell.
        assert!(
            x.iter().all(|w| w.i0 < coarse.nx && w.i1 < coarse.nx)
                && z.iter().all(|w| w.i0 < coarse.nz && w.i1 < coarse.nz),
            "interpolation tables must stay inside the coarse grid"
        );
        let run = standard_run(&x);
        let mut t = Self {
            run,
            total_x: vec![0.0; plan_x.totals.len()],
            x,
            z,
            wx,
            wz,
            plan_x,
            plan_z,
            total_row: vec![0.0; nx],
            part_row: vec![0.0; nx],
            boxw: None,
        };
        t.refresh(fine);
        t
    }

    /// Recomputes the operator-dependent weights from `fine`'s current face
    /// resistances, in place (same grids as at construction).
    pub fn refresh(&mut self, fine: &Level) {
        self.refresh_with(fine, simd_available());
    }

    /// [`Transfer::refresh`] with the AVX2 kernels (`simd`, only where
    /// [`simd_available`]; the same operations per weight, so the same bits)
    /// or the scalar loops alone.
    pub(crate) fn refresh_with(&mut self, fine: &Level, simd: bool) {
        if let Some(b) = self.boxw.as_mut() {
            b.refresh(fine);
            return;
        }
        let simd = simd && simd_available();
        let (nx, nz) = (fine.nx, fine.nz);
        let px = &self.plan_x;
        let tot = &mut self.total_x;
        for k in 0..nz {
            let r = &fine.rx[k * (nx + 1)..(k + 1) * (nx + 1)];
            let w = &mut self.wx[k * nx..(k + 1) * nx];
            // Pair totals of this row first, then every cell's own part.
            // Most cells: a pair rule whose part is one span.
            let single = if simd {
                // SAFETY: AVX2 is there (checked above); the kernels assert
                // the bounds they need.
                #[cfg(target_arch = "x86_64")]
                unsafe {
                    totals_avx2(r, &px.total_blocks, tot);
                }
                #[cfg(not(target_arch = "x86_64"))]
                for &(o, _, _) in &px.total_blocks.blocks {
                    for t in o as usize..o as usize + 4 {
                        tot[t] = px.resistance(px.totals[t], |j| r[j]);
                    }
                }
                for &t in &px.total_blocks.rest {
                    let t = t as usize;
                    tot[t] = px.resistance(px.totals[t], |j| r[j]);
                }
                // SAFETY: as above.
                #[cfg(target_arch = "x86_64")]
                unsafe {
                    singles_avx2((&px.single_blocks, px.single_bounds), r, tot, w);
                }
                #[cfg(not(target_arch = "x86_64"))]
                for b in &px.single_blocks {
                    for l in 0..4 {
                        let i = b.i + l;
                        let part = b.fraction[l] * r[b.face[l] as usize];
                        w[i] = pair_weights(part, tot[b.total[l] as usize], &self.x[i]);
                    }
                }
                &px.single_rest
            } else {
                for (t, range) in tot.iter_mut().zip(&px.totals) {
                    *t = px.resistance(*range, |j| r[j]);
                }
                &px.single
            };
            for &(i, j, f, total) in single {
                let i = i as usize;
                w[i] = pair_weights(f * r[j as usize], tot[total as usize], &self.x[i]);
            }
            for &i in &px.general {
                let i = i as usize;
                w[i] = match px.rules[i] {
                    WeightRule::Pair { part, total } => {
                        pair_weights(px.resistance(part, |j| r[j]), tot[total], &self.x[i])
                    }
                    WeightRule::Wall { part, total } => wall_weights(
                        px.resistance(part, |j| r[j]),
                        px.resistance(total, |j| r[j]),
                        &self.x[i],
                    ),
                    WeightRule::Geometric => continue,
                };
            }
        }
        let pz = &self.plan_z;
        let mut cached = usize::MAX;
        let rz = &fine.rz;
        for k in 0..nz {
            let z = &self.z[k];
            let w = &mut self.wz[k * nx..(k + 1) * nx];
            match pz.rules[k] {
                WeightRule::Pair { part, total } if simd => {
                    let fresh = cached != total;
                    cached = total;
                    let (a, b) = pz.totals[total];
                    let spans = (&pz.spans[a..b], &pz.spans[part.0..part.1]);
                    // SAFETY: AVX2 is there (checked above); the kernel
                    // asserts the bounds it needs.
                    #[cfg(target_arch = "x86_64")]
                    let i = unsafe { z_pair_avx2(rz, nx, spans, fresh, &mut self.total_row, z, w) };
                    #[cfg(not(target_arch = "x86_64"))]
                    let i = 0;
                    for i in i..nx {
                        let r = |(j, f): &(usize, f64)| f * rz[j * nx + i];
                        if fresh {
                            let mut t = 0.0;
                            for s in spans.0 {
                                t += r(s);
                            }
                            self.total_row[i] = t;
                        }
                        let mut p = 0.0;
                        for s in spans.1 {
                            p += r(s);
                        }
                        w[i] = pair_weights(p, self.total_row[i], z);
                    }
                }
                WeightRule::Pair { part, total } => {
                    if cached != total {
                        cached = total;
                        let (a, b) = pz.totals[total];
                        self.total_row.iter_mut().for_each(|t| *t = 0.0);
                        for &(j, f) in &pz.spans[a..b] {
                            let row = &rz[j * nx..(j + 1) * nx];
                            for (t, r) in self.total_row.iter_mut().zip(row) {
                                *t += f * r;
                            }
                        }
                    }
                    let (a, b) = part;
                    let part_row = &mut self.part_row;
                    part_row.iter_mut().for_each(|p| *p = 0.0);
                    for &(j, f) in &pz.spans[a..b] {
                        let row = &rz[j * nx..(j + 1) * nx];
                        for (p, r) in part_row.iter_mut().zip(row) {
                            *p += f * r;
                        }
                    }
                    for ((wi, p), t) in w.iter_mut().zip(part_row.iter()).zip(&self.total_row) {
                        *wi = pair_weights(*p, *t, z);
                    }
                }
                WeightRule::Wall { part, total } => {
                    for (i, wi) in w.iter_mut().enumerate() {
                        let r = |j: usize| rz[j * nx + i];
                        *wi = wall_weights(pz.resistance(part, r), pz.resistance(total, r), z);
                    }
                }
                WeightRule::Geometric => {}
            }
        }
    }
}

impl Transfer {
    /// Fills the coarse level's operator from `fine`'s current values (and,
    /// for a Galerkin transfer, these weights, so [`Transfer::refresh`] first):
    /// the Galerkin product, or the series/parallel re-discretisation of `plan`.
    pub fn coarsen(
        &mut self,
        fine: &Level,
        plan: &mut Coarsening,
        coarse: &mut Level,
    ) -> Result<(), SolverError> {
        self.coarsen_with(fine, plan, coarse, simd_available())
    }

    /// [`Transfer::coarsen`], the re-discretisation with its AVX2 kernels
    /// (`simd`, see [`Level::coarsen_into_with`]) or without.
    pub(crate) fn coarsen_with(
        &mut self,
        fine: &Level,
        plan: &mut Coarsening,
        coarse: &mut Level,
        simd: bool,
    ) -> Result<(), SolverError> {
        match self.boxw.as_mut() {
            Some(b) => {
                b.galerkin(fine, coarse);
                coarse.check_diagonal()
            }
            None => fine.coarsen_into_with(plan, coarse, simd),
        }
    }
}

/// `[1 - w1, w1]` with `w1 = part / total` (between two coarse centres), or
/// the geometric weights where the path is blocked (infinite or zero resistance).
#[inline]
fn pair_weights(part: f64, total: f64, w: &Interp) -> [f32; 2] {
    let w1 = part / total;
    // Selects, not branches (the row loops vectorise): `total` is >= 0 or
    // +inf (a sum of resistances), and NaN fails every comparison.
    let flux = (total < f64::INFINITY) & (0.0..=1.0).contains(&w1);
    let (a, b) = if flux { (1.0 - w1, w1) } else { (w.w0, w.w1) };
    [a as f32, b as f32]
}

/// `[part / total, 0]` towards a Dirichlet wall, or the geometric weights.
#[inline]
fn wall_weights(part: f64, total: f64, w: &Interp) -> [f32; 2] {
    let w0 = part / total;
    // Selects, as in `pair_weights`.
    let flux = (total < f64::INFINITY) & (0.0..=1.0).contains(&w0);
    let (a, b) = if flux { (w0, 0.0) } else { (w.w0, w.w1) };
    [a as f32, b as f32]
}

/// [`pair_weights`] of four cells: `w1 = part / total`, the flux weights
/// `[1 - w1, w1]` where `total < inf` and `0 <= w1 <= 1` (ordered
/// comparisons: false for NaN, as the scalar ones), else the geometric
/// `[g0, g1]`; rounded to `f32` as `as f32` does (to nearest). Returns the
/// `w0` and `w1` of the four lanes.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn pair_weights4(
    part: std::arch::x86_64::__m256d,
    total: std::arch::x86_64::__m256d,
    g0: std::arch::x86_64::__m256d,
    g1: std::arch::x86_64::__m256d,
) -> (std::arch::x86_64::__m128, std::arch::x86_64::__m128) {
    use std::arch::x86_64::*;
    let one = _mm256_set1_pd(1.0);
    let w1 = _mm256_div_pd(part, total);
    let flux = _mm256_and_pd(
        _mm256_cmp_pd::<_CMP_LT_OQ>(total, _mm256_set1_pd(f64::INFINITY)),
        _mm256_and_pd(
            _mm256_cmp_pd::<_CMP_GE_OQ>(w1, _mm256_setzero_pd()),
            _mm256_cmp_pd::<_CMP_LE_OQ>(w1, one),
        ),
    );
    let a = _mm256_blendv_pd(g0, _mm256_sub_pd(one, w1), flux);
    let b = _mm256_blendv_pd(g1, w1, flux);
    (_mm256_cvtpd_ps(a), _mm256_cvtpd_ps(b))
}

/// Stores the `[w0, w1]` pairs of four cells at `w[0..4]`.
///
/// # Safety
///
/// AVX2 must be available and `w.add(0..4)` writable.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[inline]
unsafe fn store_pairs(
    w: *mut [f32; 2],
    a: std::arch::x86_64::__m128,
    b: std::arch::x86_64::__m128,
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract ([f32; 2] is two packed f32).
    unsafe {
        let w = w.cast::<f32>();
        _mm_storeu_ps(w, _mm_unpacklo_ps(a, b));
        _mm_storeu_ps(w.add(4), _mm_unpackhi_ps(a, b));
    }
}

/// The x weights of the [`SingleBlock`]s in fine row `r` (face
/// resistances) with the row's pair totals `tot`: each lane the scalar
/// `pair_weights(f * r[j], tot[total], ..)` of its cell. `bounds`:
/// [`WeightPlans::single_bounds`] of the blocks.
///
/// # Safety
///
/// AVX2 must be available, and `bounds` those of `blocks`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn singles_avx2(
    (blocks, bounds): (&[SingleBlock], (usize, usize, usize)),
    r: &[f64],
    tot: &[f64],
    w: &mut [[f32; 2]],
) {
    use std::arch::x86_64::*;
    let (cells, faces, totals) = bounds;
    assert!(blocks.is_empty() || (cells <= w.len() && faces < r.len() && totals < tot.len()));
    // SAFETY: the blocks' cells index `w`, their faces `r` and their totals
    // `tot` (asserted); AVX2 is there.
    unsafe {
        let at = |v: &[f64], j: &[u32; 4]| {
            let g = |l: usize| *v.get_unchecked(j[l] as usize);
            _mm256_setr_pd(g(0), g(1), g(2), g(3))
        };
        let ld = |v: &[f64; 4]| _mm256_loadu_pd(v.as_ptr());
        for b in blocks {
            let part = _mm256_mul_pd(ld(&b.fraction), at(r, &b.face));
            let (a, c) = pair_weights4(part, at(tot, &b.total), ld(&b.w0), ld(&b.w1));
            store_pairs(w.as_mut_ptr().add(b.i), a, c);
        }
    }
}

/// The pair totals of the blocks of `b` ([`WeightPlans::total_blocks`]) in
/// fine row `r`: each lane the scalar `resistance` of its total, a sum
/// from -0 (as `Iterator::sum`) of `w * r[j]` in list order.
///
/// # Safety
///
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn totals_avx2(r: &[f64], b: &SpanBlocks, tot: &mut [f64]) {
    use std::arch::x86_64::*;
    assert!(
        b.max_face < r.len()
            && b.blocks.iter().all(|&(o, len, at)| {
                o as usize + 4 <= tot.len() && (at + len) as usize <= b.steps.len()
            })
    );
    // SAFETY: the faces index `r`, the blocks' outputs are in `tot` and
    // their steps in `b.steps` (asserted); AVX2 is there.
    unsafe {
        for &(o, len, at) in &b.blocks {
            let mut t = _mm256_set1_pd(-0.0);
            for (j, w) in b.steps.get_unchecked(at as usize..(at + len) as usize) {
                let g = |l: usize| *r.get_unchecked(j[l] as usize);
                let rj = _mm256_setr_pd(g(0), g(1), g(2), g(3));
                t = _mm256_add_pd(t, _mm256_mul_pd(_mm256_loadu_pd(w.as_ptr()), rj));
            }
            _mm256_storeu_pd(tot.as_mut_ptr().add(o as usize), t);
        }
    }
}

/// The z weights of a fine row under a pair rule, four columns at a time
/// (`i + 4 <= nx`): with `fresh`, first the pair totals into `total_row`
/// (spans `spans.0`), else the kept ones; the parts (spans `spans.1`);
/// then [`pair_weights`]. Each sum starts at 0 and adds `f * r` span by
/// span, as the scalar rows do. Returns the first column left.
///
/// # Safety
///
/// AVX2 must be available.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::type_complexity)]
unsafe fn z_pair_avx2(
    rz: &[f64],
    nx: usize,
    spans: (&[(usize, f64)], &[(usize, f64)]),
    fresh: bool,
    total_row: &mut [f64],
    z: &Interp,
    w: &mut [[f32; 2]],
) -> usize {
    use std::arch::x86_64::*;
    let fits = |s: &[(usize, f64)]| s.iter().all(|&(j, _)| (j + 1) * nx <= rz.len());
    assert!(total_row.len() == nx && w.len() == nx && fits(spans.0) && fits(spans.1));
    let mut i = 0;
    // SAFETY: the rows read are in rz (asserted), the columns i..i + 4 <= nx
    // in every row and in `total_row` and `w`; AVX2 is there.
    unsafe {
        let sum = |s: &[(usize, f64)], i: usize| {
            let mut v = _mm256_setzero_pd();
            for &(j, f) in s {
                let r = _mm256_loadu_pd(rz.as_ptr().add(j * nx + i));
                v = _mm256_add_pd(v, _mm256_mul_pd(_mm256_set1_pd(f), r));
            }
            v
        };
        let (g0, g1) = (_mm256_set1_pd(z.w0), _mm256_set1_pd(z.w1));
        while i + 4 <= nx {
            let t = if fresh {
                let t = sum(spans.0, i);
                _mm256_storeu_pd(total_row.as_mut_ptr().add(i), t);
                t
            } else {
                _mm256_loadu_pd(total_row.as_ptr().add(i))
            };
            let (a, b) = pair_weights4(sum(spans.1, i), t, g0, g1);
            store_pairs(w.as_mut_ptr().add(i), a, b);
            i += 4;
        }
    }
    i
}

/// The longest run `a..b` of fine columns with the standard full-coarsening
/// pattern: column `i` between coarse columns `i / 2` and `i / 2 - 1` (even
/// `i`) or `i / 2 + 1` (odd `i`), so that four consecutive fine columns from
/// an even one read four consecutive coarse ones. `(0, 0)` if none.
fn standard_run(x: &[Interp]) -> (usize, usize) {
    let fits = |i: usize| {
        let m = i / 2;
        x[i].i0 == m
            && if i % 2 == 1 {
                x[i].i1 == m + 1
            } else {
                m >= 1 && x[i].i1 == m - 1
            }
    };
    let (mut best, mut start) = ((0, 0), None);
    for i in 0..=x.len() {
        match (i < x.len() && fits(i), start) {
            (true, None) => start = Some(i),
            (false, Some(a)) => {
                if i - a > best.1 - best.0 {
                    best = (a, i);
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

fn centres(faces: &[f64]) -> Vec<f64> {
    faces.windows(2).map(|w| 0.5 * (w[0] + w[1])).collect()
}

fn interp_1d(fine: &[f64], coarse: &[f64], lo: SideKind, hi: SideKind) -> Vec<Interp> {
    let xf = centres(fine);
    let xc = centres(coarse);
    let nf = xf.len();
    let nc = xc.len();
    let coarsened = nc < nf;
    let (start, end) = (fine[0], fine[nf]);
    (0..nf)
        .map(|i| {
            let ic = if coarsened { i / 2 } else { i };
            let (x, c) = (xf[i], xc[ic]);
            let tol = 1e-12 * (end - start);
            let single = |w0: f64| Interp {
                i0: ic,
                i1: ic,
                w0,
                w1: 0.0,
            };
            if (x - c).abs() <= tol {
                single(1.0)
            } else if x > c {
                if ic + 1 < nc {
                    let w1 = (x - c) / (xc[ic + 1] - c);
                    Interp {
                        i0: ic,
                        i1: ic + 1,
                        w0: 1.0 - w1,
                        w1,
                    }
                } else if hi == SideKind::Dirichlet {
                    single((end - x) / (end - c))
                } else {
                    single(1.0)
                }
            } else if ic > 0 {
                let w1 = (c - x) / (c - xc[ic - 1]);
                Interp {
                    i0: ic,
                    i1: ic - 1,
                    w0: 1.0 - w1,
                    w1,
                }
            } else if lo == SideKind::Dirichlet {
                single((x - start) / (c - start))
            } else {
                single(1.0)
            }
        })
        .collect()
}

/// What a restriction carries to the coarse level.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Restricted {
    /// The right-hand side, `R fine.f`.
    Rhs,
    /// The residual, `R (fine.f - A fine.u)`.
    Residual,
    /// The residual of the red cells (`i + k` even) only: right after a
    /// forward red-black sweep the black residuals are zero (to rounding).
    RedResidual,
}

/// How a prolongation meets the fine iterate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Prolonged {
    /// `fine.u = P coarse.u`.
    Replace,
    /// `fine.u += scale P coarse.u`.
    AddScaled(f64),
}

impl Prolonged {
    /// `(add, scale)` of the row kernels.
    #[inline]
    fn add_scale(self) -> (bool, f64) {
        match self {
            Self::Replace => (false, 1.0),
            Self::AddScaled(scale) => (true, scale),
        }
    }
}

impl Transfer {
    /// `coarse.f = R v` with `v` what `of` names (see [`Restricted`]).
    pub(crate) fn restrict(&self, fine: &Level, coarse: &mut Level, of: Restricted) {
        coarse.f.iter_mut().for_each(|v| *v = 0.0);
        for k in 0..fine.nz {
            self.restrict_row(fine, coarse, k, of);
        }
    }

    /// Adds the contribution of fine row `k` to `coarse.f` (see
    /// [`Transfer::restrict`]); needs the final values of `fine.u` on rows
    /// `k - 1 ..= k + 1`.
    pub(crate) fn restrict_row(&self, fine: &Level, coarse: &mut Level, k: usize, of: Restricted) {
        self.restrict_row_with(fine, coarse, k, of, simd_available());
    }

    /// [`Transfer::restrict_row`], with the vector kernel for the red
    /// residuals on the standard run of columns (`simd`, only where
    /// [`simd_available`]) or the scalar loop alone (the same bits).
    fn restrict_row_with(
        &self,
        fine: &Level,
        coarse: &mut Level,
        k: usize,
        of: Restricted,
        simd: bool,
    ) {
        if let Some(bw) = &self.boxw {
            return restrict_row_box(fine, coarse, self, bw, k, of);
        }
        let nx = fine.nx;
        let red_only = of == Restricted::RedResidual;
        let (first, step) = if red_only { (k & 1, 2) } else { (0, 1) };
        let (base, cs) = (fine.at(0, k), coarse.stride());
        let z = self.z[k];
        let (r0, r1) = ((z.i0 + 1) * cs + 1, (z.i1 + 1) * cs + 1);
        let (wx, wz, xs) = (
            &self.wx[k * nx..(k + 1) * nx],
            &self.wz[k * nx..(k + 1) * nx],
            &self.x[..nx],
        );
        let cf = &mut coarse.f;
        // Bounds of the unchecked accesses below: the tables point inside
        // the coarse grid (checked in `new`), whose padded rows r0, r1 start
        // inside `cf`; fine cell `base + i` is interior, so its residual's
        // neighbours are inside the fine level's arrays.
        assert!(
            k < fine.nz
                && cf.len() == cs * (coarse.nz + 2)
                && fine.u.len() == fine.stride() * (fine.nz + 2)
                && [&fine.west, &fine.south, &fine.diag, &fine.f]
                    .iter()
                    .all(|v| v.len() == fine.u.len())
        );
        let scalar = |cf: &mut [f64], mut i: usize, end: usize| {
            while i < end {
                // SAFETY: see the assert above; i < end <= nx = xs.len() =
                // wx.len() = wz.len().
                unsafe {
                    let r = if of == Restricted::Rhs {
                        *fine.f.get_unchecked(base + i)
                    } else {
                        residual_at_unchecked(fine, base + i)
                    };
                    let x = *xs.get_unchecked(i);
                    let [x0, x1] = wx.get_unchecked(i).map(f64::from);
                    let [z0, z1] = wz.get_unchecked(i).map(f64::from);
                    let (a, b) = (x0 * r, x1 * r);
                    *cf.get_unchecked_mut(r0 + x.i0) += z0 * a;
                    *cf.get_unchecked_mut(r0 + x.i1) += z0 * b;
                    *cf.get_unchecked_mut(r1 + x.i0) += z1 * a;
                    *cf.get_unchecked_mut(r1 + x.i1) += z1 * b;
                }
                i += step;
            }
        };
        // Vector blocks: four red cells i, i + 2, i + 4, i + 6 of the run,
        // with the pairs of cells i ..= i + 7 in the row's tables. Rows on
        // a single coarse row (r0 == r1) stay scalar: their second pair of
        // updates goes to the same coarse cells.
        let start = self.run.0 + ((self.run.0 + first) & 1);
        let end = self.run.1.min(nx.saturating_sub(1));
        let blocks = if end > start + 6 {
            (end - start - 7) / 8 + 1
        } else {
            0
        };
        if !(red_only && simd && simd_available()) || r0 == r1 || blocks == 0 {
            return scalar(cf, first, nx);
        }
        scalar(cf, first, start);
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX2 is available (checked above). For a block at fine
        // cell i (i >= start, i + 7 < nx) the fine reads span base + i - s - 1
        // ..= base + i + s + 7 < (k + 3) s <= len (k < nz), and the weight
        // pairs of cells i ..= i + 7 are in the row's tables. All four red
        // cells are in the standard run, so the coarse cells touched
        // (m - 1 ..= m + 3 with i = 2 m + first, see the kernel) are the
        // i0 / i1 of those cells, coarse cells of the rows r0 and r1, inside
        // `cf` (assert above and `new`).
        unsafe {
            restrict_red_avx2(
                fine,
                cf.as_mut_ptr(),
                (r0, r1),
                (wx.as_ptr().cast(), wz.as_ptr().cast()),
                base,
                first,
                (start, blocks),
            );
        }
        scalar(cf, start + 8 * blocks, nx);
    }

    /// `fine.u = P coarse.u` or `fine.u += scale P coarse.u` (see [`Prolonged`]).
    pub(crate) fn prolong(&self, coarse: &Level, fine: &mut Level, how: Prolonged) {
        for k in 0..fine.nz {
            self.prolong_row(coarse, fine, k, how);
        }
    }

    /// Row `k` of [`Transfer::prolong`], with the same per-cell weights as
    /// the restriction.
    pub(crate) fn prolong_row(&self, coarse: &Level, fine: &mut Level, k: usize, how: Prolonged) {
        self.prolong_row_with(coarse, fine, k, how, simd_available());
    }

    /// [`Transfer::prolong_row`], with the vector kernel on the standard
    /// run of columns (`simd`, only where [`simd_available`]) or the scalar
    /// loop alone (the same bits).
    fn prolong_row_with(
        &self,
        coarse: &Level,
        fine: &mut Level,
        k: usize,
        how: Prolonged,
        simd: bool,
    ) {
        let (add, scale) = how.add_scale();
        if let Some(bw) = &self.boxw {
            return by_row_parity!(bw, k, prolong_box(coarse, fine, self, bw, k, add, scale));
        }
        let nx = fine.nx;
        let uc = &coarse.u;
        let base = fine.at(0, k);
        let u = &mut fine.u[base..base + nx];
        let cs = coarse.stride();
        let z = self.z[k];
        let (r0, r1) = ((z.i0 + 1) * cs + 1, (z.i1 + 1) * cs + 1);
        let (wx, wz, xs) = (
            &self.wx[k * nx..(k + 1) * nx],
            &self.wz[k * nx..(k + 1) * nx],
            &self.x[..nx],
        );
        // The tables point inside the coarse grid (checked in `new`).
        assert!(uc.len() == cs * (coarse.nz + 2));
        let scalar = |u: &mut [f64], range: std::ops::Range<usize>| {
            for i in range {
                // SAFETY: i < nx = u.len() = xs.len() = wx.len() = wz.len()
                // (the ranges below stay in 0..nx); the coarse indices are
                // inside `uc` (assert above and `new`).
                unsafe {
                    let x = *xs.get_unchecked(i);
                    let [x0, x1] = wx.get_unchecked(i).map(f64::from);
                    let [z0, z1] = wz.get_unchecked(i).map(f64::from);
                    let g = |q: usize| *uc.get_unchecked(q);
                    let v = scale
                        * (z0 * (x0 * g(r0 + x.i0) + x1 * g(r0 + x.i1))
                            + z1 * (x0 * g(r1 + x.i0) + x1 * g(r1 + x.i1)));
                    let ui = u.get_unchecked_mut(i);
                    if add {
                        *ui += v;
                    } else {
                        *ui = v;
                    }
                }
            }
        };
        // Vector blocks of four columns from an even one inside the run.
        let start = (self.run.0 + 1) & !1;
        let blocks = self.run.1.saturating_sub(start) / 4;
        if !(simd && simd_available()) || blocks == 0 {
            return scalar(u, 0..nx);
        }
        let end = start + 4 * blocks;
        scalar(u, 0..start);
        #[cfg(target_arch = "x86_64")]
        // SAFETY: AVX2 is available (checked above). Columns start..end are
        // in the standard run (2 <= start, end <= nx), so for the block at
        // i = 2 m the coarse columns m - 1 ..= m + 2 are coarse cells
        // (m - 1 = the i1 of column i, m + 2 that of column i + 3), inside
        // `uc` on the padded rows r0 and r1 (assert above); wx and wz hold
        // the pairs of columns i ..= i + 3 < nx, u their values.
        unsafe {
            prolong_avx2(
                uc.as_ptr(),
                (r0, r1),
                wx.as_ptr().cast(),
                wz.as_ptr().cast(),
                u.as_mut_ptr(),
                (start, end),
                add,
                scale,
            );
        }
        scalar(u, end..nx);
    }
}

/// [`Transfer::restrict_row_with`]'s vector blocks for the red residuals
/// of fine row `k` (`par = k % 2`, red cells `i = 2 m + par`): `blocks`
/// blocks of four red cells from `i = start`, each a 4-lane residual (the
/// eight cells `p..p + 8` deinterleaved as in the smoother, lanes `i, i + 4,
/// i + 2, i + 6`, then put in order), times the weights.
///
/// In the standard run red cell `2 m + par` adds `A_m = z x0 r` to coarse
/// column `m` and `B_m = z x1 r` to column `m - 1` (par 0) or `m + 1` (par
/// 1). The scalar loop adds them cell by cell, so coarse column `c` gets
/// `A_c` then `B_(c+1)` (par 0), or `B_(c-1)` then `A_c` (par 1). A block
/// adds to four consecutive coarse columns in that order, with the value
/// of the previous block's last lane shifted in (`-0.0` before the first
/// block, the exact identity of `+`), and the last block's last lane is
/// added after the loop, before the scalar cells that follow. Same sums,
/// same order, same roundings (no FMA).
///
/// # Safety
///
/// AVX2 must be available, and the ranges of [`Transfer::restrict_row_with`]'s
/// SAFETY note must hold for every block.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn restrict_red_avx2(
    fine: &Level,
    cf: *mut f64,
    (r0, r1): (usize, usize),
    (wx, wz): (*const f64, *const f64),
    base: usize,
    par: usize,
    (start, blocks): (usize, usize),
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract covers every access below.
    unsafe {
        let pair = |x: *const f64, q: usize| super::smoother::split_colours(x, q);
        // [w0, w1] pairs of cells i, i + 4, i + 2, i + 6 -> w0 of i, i + 2,
        // i + 4, i + 6, then their w1.
        let split = _mm256_setr_epi32(0, 4, 2, 6, 1, 5, 3, 7);
        macro_rules! weights {
            ($w:expr, $i:expr) => {{
                let (pairs, _) = pair($w, $i);
                let w = _mm256_permutevar8x32_ps(_mm256_castpd_ps(pairs), split);
                (
                    _mm256_cvtps_pd(_mm256_castps256_ps128(w)),
                    _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(w)),
                )
            }};
        }
        // [prev_3, cur_0, cur_1, cur_2].
        macro_rules! shifted {
            ($prev:expr, $cur:expr) => {
                _mm256_shuffle_pd::<0b0101>(_mm256_permute2f128_pd::<0x21>($prev, $cur), $cur)
            };
        }
        let mut prev = [_mm256_set1_pd(-0.0); 2];
        let mut m = 0;
        for b in 0..blocks {
            let i = start + 8 * b;
            let p = base + i;
            m = i / 2;
            let r = residual4_avx2(fine, p);
            let (x0, x1) = weights!(wx, i);
            let (z0, z1) = weights!(wz, i);
            let (a, bb) = (_mm256_mul_pd(x0, r), _mm256_mul_pd(x1, r));
            for (j, (row, z)) in [(r0, z0), (r1, z1)].into_iter().enumerate() {
                let prev = &mut prev[j];
                let (za, zb) = (_mm256_mul_pd(z, a), _mm256_mul_pd(z, bb));
                if par == 0 {
                    let q = cf.add(row + m - 1);
                    let c = _mm256_add_pd(_mm256_loadu_pd(q), shifted!(*prev, za));
                    _mm256_storeu_pd(q, _mm256_add_pd(c, zb));
                    *prev = za;
                } else {
                    let q = cf.add(row + m);
                    let c = _mm256_add_pd(_mm256_loadu_pd(q), shifted!(*prev, zb));
                    _mm256_storeu_pd(q, _mm256_add_pd(c, za));
                    *prev = zb;
                }
            }
        }
        // The last block's last lane: A to column m + 3 (par 0) or B to
        // column m + 4 (par 1).
        let last = |v: __m256d| {
            let h = _mm256_extractf128_pd::<1>(v);
            _mm_cvtsd_f64(_mm_unpackhi_pd(h, h))
        };
        let q = m + 3 + par;
        *cf.add(r0 + q) += last(prev[0]);
        *cf.add(r1 + q) += last(prev[1]);
    }
}

/// [`Transfer::prolong_row_with`]'s vector blocks: fine columns `i..i + 4`
/// (from an even `i = 2 m` in the standard run) interpolate from the coarse
/// columns `m - 1 ..= m + 2` of the padded coarse rows starting at `r0`
/// and `r1`: `i0 = m, m, m + 1, m + 1` and `i1 = m - 1, m + 1, m, m + 2`,
/// two permutations of one load per row. Each lane computes the scalar
/// expression of its column with the same roundings (no FMA).
///
/// # Safety
///
/// AVX2 must be available; `uc[r + m - 1 .. r + m + 3]` (for `r` = `r0`,
/// `r1`), `wx[2 i .. 2 i + 8]`, `wz[2 i .. 2 i + 8]` and `u[i .. i + 4]`
/// must be readable (and `u` writable) for every block start `i = 2 m` in
/// `range` (`range.0 >= 2` even, `range.1 - range.0` a multiple of 4).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
#[allow(clippy::too_many_arguments)]
unsafe fn prolong_avx2(
    uc: *const f64,
    (r0, r1): (usize, usize),
    wx: *const f32,
    wz: *const f32,
    u: *mut f64,
    (start, end): (usize, usize),
    add: bool,
    scale: f64,
) {
    use std::arch::x86_64::*;
    // SAFETY: the caller's contract covers every access below.
    unsafe {
        // [w0, w1] pairs of four columns -> w0 of the four, then w1 of the four.
        let split = _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7);
        let sc = _mm256_set1_pd(scale);
        let mut i = start;
        while i < end {
            let m = i / 2;
            let c0 = _mm256_loadu_pd(uc.add(r0 + m - 1));
            let c1 = _mm256_loadu_pd(uc.add(r1 + m - 1));
            // Lanes [m - 1, m, m + 1, m + 2] -> i0 = [1, 1, 2, 2], i1 = [0, 2, 1, 3].
            let a00 = _mm256_permute4x64_pd::<0b10_10_01_01>(c0);
            let a01 = _mm256_permute4x64_pd::<0b11_01_10_00>(c0);
            let a10 = _mm256_permute4x64_pd::<0b10_10_01_01>(c1);
            let a11 = _mm256_permute4x64_pd::<0b11_01_10_00>(c1);
            let xw = _mm256_permutevar8x32_ps(_mm256_loadu_ps(wx.add(2 * i)), split);
            let zw = _mm256_permutevar8x32_ps(_mm256_loadu_ps(wz.add(2 * i)), split);
            let x0 = _mm256_cvtps_pd(_mm256_castps256_ps128(xw));
            let x1 = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(xw));
            let z0 = _mm256_cvtps_pd(_mm256_castps256_ps128(zw));
            let z1 = _mm256_cvtps_pd(_mm256_extractf128_ps::<1>(zw));
            let t0 = _mm256_add_pd(_mm256_mul_pd(x0, a00), _mm256_mul_pd(x1, a01));
            let t1 = _mm256_add_pd(_mm256_mul_pd(x0, a10), _mm256_mul_pd(x1, a11));
            let v = _mm256_mul_pd(
                sc,
                _mm256_add_pd(_mm256_mul_pd(z0, t0), _mm256_mul_pd(z1, t1)),
            );
            let out = if add {
                _mm256_add_pd(_mm256_loadu_pd(u.add(i)), v)
            } else {
                v
            };
            _mm256_storeu_pd(u.add(i), out);
            i += 4;
        }
    }
}

/// [`Transfer::restrict_row`] with black-box weights: each fine residual goes to its
/// (up to) four coarse points; only the weights that can be nonzero are
/// used (a coarse point has one, an edge point two, an interior point four).
fn restrict_row_box(
    fine: &Level,
    coarse: &mut Level,
    t: &Transfer,
    bw: &BoxWeights,
    k: usize,
    what: Restricted,
) {
    let nine = fine.is_nine_point();
    let args = (bw, k, what == Restricted::RedResidual);
    if what == Restricted::Rhs {
        restrict_box_row(fine, coarse, t, args, |p| fine.f[p]);
    } else if nine {
        restrict_box_row(fine, coarse, t, args, |p| residual_at9(fine, p));
    } else {
        restrict_box_row(fine, coarse, t, args, |p| residual_at(fine, p));
    }
}

/// [`restrict_row_box`] of the values `value(p)` (right-hand side or
/// residual at padded fine index `p`), for the parity of the row.
#[inline(always)]
fn restrict_box_row(
    fine: &Level,
    coarse: &mut Level,
    t: &Transfer,
    (bw, k, red_only): (&BoxWeights, usize, bool),
    value: impl Fn(usize) -> f64,
) {
    by_row_parity!(bw, k, restrict_box(fine, coarse, t, bw, k, red_only, value))
}

/// [`restrict_row_box`] for a row between two coarse rows (`ODD_ROW`) or
/// on one, with the x direction coarsened (`CX`) or not.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn restrict_box<const ODD_ROW: bool, const CX: bool>(
    fine: &Level,
    coarse: &mut Level,
    t: &Transfer,
    bw: &BoxWeights,
    k: usize,
    red_only: bool,
    value: impl Fn(usize) -> f64,
) {
    let cs = coarse.stride();
    let nx = fine.nx;
    let base = fine.at(0, k);
    let row0 = (t.z[k].i0 + 1) * cs + 1;
    let w = &bw.w[base..base + nx];
    let cf = &mut coarse.f;
    let mut add = |i: usize, odd_col: bool| {
        let r = value(base + i);
        let q = row0 + t.x[i].i0;
        let wi = w[i];
        cf[q] += wi[0] * r;
        if odd_col {
            cf[q + 1] += wi[1] * r;
        }
        if ODD_ROW {
            cf[q + cs] += wi[2] * r;
            if odd_col {
                cf[q + cs + 1] += wi[3] * r;
            }
        }
    };
    if red_only {
        // One parity per row: the red cells of row k start at i = k % 2.
        let first = k & 1;
        let odd_col = CX && first == 1;
        for i in (first..nx).step_by(2) {
            add(i, odd_col);
        }
    } else if CX {
        for i in (0..nx).step_by(2) {
            add(i, false);
            if i + 1 < nx {
                add(i + 1, true);
            }
        }
    } else {
        (0..nx).for_each(|i| add(i, false));
    }
}

/// [`Transfer::prolong_row`] with black-box weights (only those that can be nonzero),
/// for a row between two coarse rows (`ODD_ROW`) or on one, with the x
/// direction coarsened (`CX`) or not.
#[inline(always)]
fn prolong_box<const ODD_ROW: bool, const CX: bool>(
    coarse: &Level,
    fine: &mut Level,
    t: &Transfer,
    bw: &BoxWeights,
    k: usize,
    add: bool,
    scale: f64,
) {
    let cs = coarse.stride();
    let nx = fine.nx;
    let uc = &coarse.u;
    let base = fine.at(0, k);
    let row0 = (t.z[k].i0 + 1) * cs + 1;
    let w = &bw.w[base..base + nx];
    let u = &mut fine.u[base..base + nx];
    for i in 0..nx {
        let q = row0 + t.x[i].i0;
        let wi = w[i];
        let odd_col = CX && i % 2 == 1;
        let mut v = wi[0] * uc[q];
        if odd_col {
            v += wi[1] * uc[q + 1];
        }
        if ODD_ROW {
            v += wi[2] * uc[q + cs];
            if odd_col {
                v += wi[3] * uc[q + cs + 1];
            }
        }
        let v = scale * v;
        if add {
            u[i] += v;
        } else {
            u[i] = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The operator-dependent weights of fine index `i` for face transmissibilities `t`.
    fn flux_weights(
        faces: &[f64],
        fine: &[f64],
        coarse: &[f64],
        i: usize,
        interp: &[Interp],
        t: &impl Fn(usize) -> f64,
    ) -> [f32; 2] {
        let plans = WeightPlans::new(faces, fine, coarse, interp);
        let r = |j: usize| 1.0 / t(j);
        let total = match plans.rules[i] {
            WeightRule::Pair { total, .. } => plans.resistance(plans.totals[total], r),
            _ => 0.0,
        };
        match plans.rules[i] {
            WeightRule::Pair { part, .. } => {
                pair_weights(plans.resistance(part, r), total, &interp[i])
            }
            WeightRule::Wall { part, total } => wall_weights(
                plans.resistance(part, r),
                plans.resistance(total, r),
                &interp[i],
            ),
            WeightRule::Geometric => [interp[i].w0 as f32, interp[i].w1 as f32],
        }
    }

    #[test]
    fn simd_transfers_equal_scalar_transfers_bit_for_bit() {
        use super::super::smoother::tests::random_level;
        let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        let mut seed = 100;
        let kinds = [
            [SideKind::Dirichlet; 4],
            [SideKind::Neumann; 4],
            [
                SideKind::Dirichlet,
                SideKind::Neumann,
                SideKind::Neumann,
                SideKind::Dirichlet,
            ],
        ];
        // Even and odd sizes, rows shorter than one vector block, every
        // remainder of the blocks.
        for (nx, nz) in [
            (6, 5),
            (9, 8),
            (16, 16),
            (37, 22),
            (40, 31),
            (33, 33),
            (75, 10),
        ] {
            for kind in &kinds {
                seed += 1;
                let mut fine = random_level(nx, nz, seed);
                let (mut coarse, mut plan) = fine.coarse_structure(false).unwrap();
                let mut t = Transfer::new(&fine, &coarse, kind, false);
                t.coarsen(&fine, &mut plan, &mut coarse).unwrap();
                if nx >= 16 {
                    assert!(t.run.1 - t.run.0 >= nx - 3, "{nx}: run {:?}", t.run);
                }
                for q in 0..coarse.u.len() {
                    coarse.u[q] = ((q * 7919) % 23) as f64 * 0.1 - 1.1;
                }
                for of in [
                    Restricted::RedResidual,
                    Restricted::Residual,
                    Restricted::Rhs,
                ] {
                    let (mut simd, mut scalar) = (coarse.clone(), coarse.clone());
                    simd.f.iter_mut().for_each(|v| *v = 0.0);
                    scalar.f.iter_mut().for_each(|v| *v = 0.0);
                    for k in 0..nz {
                        t.restrict_row_with(&fine, &mut simd, k, of, true);
                        t.restrict_row_with(&fine, &mut scalar, k, of, false);
                    }
                    assert!(simd.f.iter().any(|v| *v != 0.0));
                    assert!(same(&simd.f, &scalar.f), "{nx}x{nz} {kind:?} {of:?}");
                    // The public entry uses the vector kernel where it can.
                    t.restrict(&fine, &mut coarse, of);
                    assert!(same(&coarse.f, &scalar.f));
                }
                for how in [
                    Prolonged::Replace,
                    Prolonged::AddScaled(1.0),
                    Prolonged::AddScaled(0.7),
                ] {
                    let (mut simd, mut scalar) = (fine.clone(), fine.clone());
                    for k in 0..nz {
                        t.prolong_row_with(&coarse, &mut simd, k, how, true);
                        t.prolong_row_with(&coarse, &mut scalar, k, how, false);
                    }
                    assert_ne!(simd.u, fine.u);
                    assert!(same(&simd.u, &scalar.u), "{nx}x{nz} {kind:?} {how:?}");
                    t.prolong(&coarse, &mut fine, how);
                    assert!(same(&fine.u, &scalar.u));
                }
            }
        }
    }

    #[test]
    fn flux_weights_follow_the_resistance_across_a_jump() {
        // Uniform faces 0..8 (cells of width 1), coarse cells of two. Fine cell 3
        // (centre 3.5) lies between coarse centres 3 and 5; fine face 4 (at the
        // centre-to-centre span 3.5 .. 4.5) conducts 5x less than the others.
        let fine: Vec<f64> = (0..=8).map(f64::from).collect();
        let coarse: Vec<f64> = (0..=4).map(|j| 2.0 * f64::from(j)).collect();
        let t = interp_1d(&fine, &coarse, SideKind::Neumann, SideKind::Neumann);
        let trans = |j: usize| if j == 4 { 0.2 } else { 1.0 };
        let (xf, xc) = (centres(&fine), centres(&coarse));
        assert_eq!((t[3].i0, t[3].i1), (1, 2));
        let w = flux_weights(&fine, &xf, &xc, 3, &t, &trans);
        // From coarse centre 3 to 3.5: half of span 3 (2.5..3.5), resistance 0.5.
        // From 3 to 5: half of span 3, all of span 4 (1 / 0.2 = 5), half of span 5: 6.
        let w1 = 0.5 / 6.0;
        assert!((f64::from(w[1]) - w1).abs() < 1e-7 && (f64::from(w[0]) - (1.0 - w1)).abs() < 1e-7);
        // Fine cell 4 (centre 4.5), on the other side of the low-conductance span.
        let w = flux_weights(&fine, &xf, &xc, 4, &t, &trans);
        assert_eq!((t[4].i0, t[4].i1), (2, 1));
        let w1 = 0.5 / 6.0; // from coarse centre 5 back to 4.5: half of span 5
        assert!((f64::from(w[1]) - w1).abs() < 1e-7);
    }

    #[test]
    fn interpolation_is_exact_for_linear_functions_inside() {
        // Stretched fine faces, odd count: interior fine centres interpolate a
        // linear function exactly from the coarse centres.
        let fine: Vec<f64> = (0..=9).map(|j| (j as f64 / 9.0).powf(1.3)).collect();
        let coarse: Vec<f64> = vec![fine[0], fine[2], fine[4], fine[6], fine[8], fine[9]];
        let t = interp_1d(&fine, &coarse, SideKind::Neumann, SideKind::Neumann);
        let xc = centres(&coarse);
        let xf = centres(&fine);
        let lin = |x: f64| 2.0 - 3.0 * x;
        for (i, w) in t.iter().enumerate() {
            assert!((w.w0 + w.w1 - 1.0).abs() < 1e-14);
            let inside = xf[i] >= xc[0] && xf[i] <= xc[xc.len() - 1];
            if inside {
                let v = w.w0 * lin(xc[w.i0]) + w.w1 * lin(xc[w.i1]);
                assert!((v - lin(xf[i])).abs() < 1e-13, "fine {i}");
            }
        }
        // Flux weights for a constant coefficient (T = k A / d on every span)
        // are the linear weights.
        let span = |j: usize| {
            let lo = if j == 0 { fine[0] } else { xf[j - 1] };
            let hi = if j == xf.len() { fine[xf.len()] } else { xf[j] };
            hi - lo
        };
        let t_const = |j: usize| 2.0 / span(j);
        for (i, w) in t.iter().enumerate() {
            let fw = flux_weights(&fine, &xf, &xc, i, &t, &t_const);
            assert!(
                (f64::from(fw[0]) - w.w0).abs() < 1e-6 && (f64::from(fw[1]) - w.w1).abs() < 1e-6
            );
        }
        // Dirichlet: the first fine centre is extrapolated towards zero at the wall.
        let d = interp_1d(&fine, &coarse, SideKind::Dirichlet, SideKind::Dirichlet);
        let expect = (xf[0] - fine[0]) / (xc[0] - fine[0]);
        assert!((d[0].w0 - expect).abs() < 1e-14 && d[0].w1 == 0.0);
    }
}
