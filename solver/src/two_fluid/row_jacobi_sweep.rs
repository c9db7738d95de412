//! The momentum sweep in row-Jacobi order: Jacobi along each row of faces,
//! Gauss-Seidel from row to row (each row takes the row below as just
//! solved, the row above and its own neighbours as they were).
//!
//! Why: the lexicographic Gauss-Seidel sweep ([`super::momentum::sweep_xz`])
//! solves each face with the one just solved beside it, a chain that no
//! vector unit can shorten; it runs at ~3.4 instructions per cycle and ~94
//! instructions per cell for both families (docs/two-fluid.md "Twelfth
//! session"). Here each row is two plain loops over slices: first the
//! right-hand sides of all its faces (from values the row does not change),
//! then the drag-coupled solve of each face. The AVX2 copy vectorises both.
//!
//! The order changes the iterate of the two sweeps an outer iteration
//! makes, not the equations: the outer iterations converge to the same
//! tolerance on the same discrete equations. It converges like
//! Gauss-Seidel where the transient and drag terms dominate the face's
//! diagonal (gas Courant 0.5: the convective neighbours weigh at most
//! half of `a0`).

use super::mesh::Mesh;
use super::momentum::FaceSystem;
use super::partial_elimination::{solve_coupled, MAX_PHASES};

/// One row-Jacobi sweep of the x-face and one of the z-face equations
/// (the two families share no unknown); the outlet faces, if any, see the
/// outlet pressure 0. The solids' rows above [`FaceSystem::solid_faces`]
/// solve the gas alone, as [`super::momentum::sweep_xz`] does.
pub fn sweep_xz_row_jacobi(
    m: &Mesh,
    (sys_x, sys_z): (&FaceSystem, &FaceSystem),
    p: &[f64],
    (u, w): (&mut [Vec<f64>], &mut [Vec<f64>]),
) {
    // Compiled for AVX2 where the CPU has it (crate::simd).
    sweep_dispatched(m, (sys_x, sys_z), p, (u, w))
}

crate::simd::avx2_variant!(fn sweep_dispatched = sweep_body(
    m: &Mesh,
    systems: (&FaceSystem, &FaceSystem),
    p: &[f64],
    velocities: (&mut [Vec<f64>], &mut [Vec<f64>]),
));

#[inline(always)]
fn sweep_body(
    m: &Mesh,
    (sys_x, sys_z): (&FaceSystem, &FaceSystem),
    p: &[f64],
    (u, w): (&mut [Vec<f64>], &mut [Vec<f64>]),
) {
    let (nx, nz) = (m.nx, m.nz);
    let n_p = u.len();
    assert!(
        (1..=MAX_PHASES).contains(&n_p) && w.len() == n_p,
        "one x- and one z-face velocity array per phase"
    );
    super::momentum::assert_sweep_shapes(sys_x, u, (nx + 1) * nz);
    super::momentum::assert_sweep_shapes(sys_z, w, nx * (nz + 1));
    assert_eq!(p.len(), nx * nz, "pressure must have one entry per cell");
    let live_x = sys_x.solid_rows(nx + 1, nz);
    let live_z = sys_z.solid_rows(nx, nz + 1);
    // The right-hand sides of one row, per phase.
    let mut rhs = vec![0.0; n_p * (nx + 1)];
    for k in 0..nz {
        let n = if k < live_x { n_p } else { 1 };
        x_row(m, sys_x, p, u, k, n, &mut rhs);
        let kz = k + 1;
        if sys_z.active[m.zface(0, kz)] {
            let n = if kz < live_z { n_p } else { 1 };
            z_row(m, sys_z, p, w, kz, n, &mut rhs);
        }
    }
}

/// x-row k: the right-hand sides of faces i = 1..nx - 1 per phase, term
/// by term over the row (b + a_e u_e - pcoef dp, then a_s u_s, a_n u_n and
/// a_w u_w: the Gauss-Seidel sweep's terms in its order, the row's own
/// neighbours as they were), then the coupled solve of each face. Each
/// pass is a loop over a few slices, which the AVX2 copy vectorises (one
/// loop over all of them does not: measured, twice the instructions).
#[inline(always)]
fn x_row(
    m: &Mesh,
    sys: &FaceSystem,
    p: &[f64],
    u: &mut [Vec<f64>],
    k: usize,
    n: usize,
    rhs: &mut [f64],
) {
    let (nx, nz) = (m.nx, m.nz);
    let stride = nx + 1;
    let len = nx - 1;
    let f0 = k * stride + 1;
    let faces = f0..f0 + len;
    let (p_w, p_e) = (&p[k * nx..k * nx + len], &p[k * nx + 1..k * nx + nx]);
    for kp in 0..n {
        let uk = &u[kp];
        let r = &mut rhs[kp * stride..kp * stride + len];
        let (b, ae, pc) = (
            &sys.b[kp][faces.clone()],
            &sys.ae[kp][faces.clone()],
            &sys.pcoef[kp][faces.clone()],
        );
        let u_e = &uk[f0 + 1..f0 + 1 + len];
        for j in 0..len {
            let dp = p_e[j] - p_w[j];
            r[j] = b[j] + ae[j] * u_e[j] - pc[j] * dp;
        }
        if k > 0 {
            let a_s = &sys.a_s[kp][faces.clone()];
            let u_s = &uk[f0 - stride..f0 - stride + len];
            for j in 0..len {
                r[j] += a_s[j] * u_s[j];
            }
        }
        if k + 1 < nz {
            let an = &sys.an[kp][faces.clone()];
            let u_n = &uk[f0 + stride..f0 + stride + len];
            for j in 0..len {
                r[j] += an[j] * u_n[j];
            }
        }
        let (aw, u_w) = (&sys.aw[kp][faces.clone()], &uk[f0 - 1..f0 - 1 + len]);
        for j in 0..len {
            r[j] += aw[j] * u_w[j];
        }
    }
    solve_row(sys, u, f0, len, n, rhs, stride);
}

/// z-row k (1 <= k <= nz; the outlet row k = nz sees p = 0 above): as
/// [`x_row`], faces i = 0..nx (b + a_s u_s - pcoef dp, then a_n u_n below
/// the outlet, a_e u_e but at the east wall, a_w u_w but at the west one:
/// the Gauss-Seidel sweep's order).
#[inline(always)]
fn z_row(
    m: &Mesh,
    sys: &FaceSystem,
    p: &[f64],
    w: &mut [Vec<f64>],
    k: usize,
    n: usize,
    rhs: &mut [f64],
) {
    let (nx, nz) = (m.nx, m.nz);
    let stride = nx + 1;
    let f0 = k * nx;
    let faces = f0..f0 + nx;
    let p_s = &p[(k - 1) * nx..k * nx];
    for kp in 0..n {
        let wk = &w[kp];
        let r = &mut rhs[kp * stride..kp * stride + nx];
        let (b, a_s, pc) = (
            &sys.b[kp][faces.clone()],
            &sys.a_s[kp][faces.clone()],
            &sys.pcoef[kp][faces.clone()],
        );
        let w_s = &wk[f0 - nx..f0];
        if k < nz {
            let p_n = &p[k * nx..(k + 1) * nx];
            for j in 0..nx {
                let dp = p_n[j] - p_s[j];
                r[j] = b[j] + a_s[j] * w_s[j] - pc[j] * dp;
            }
            let an = &sys.an[kp][faces.clone()];
            let w_n = &wk[f0 + nx..f0 + 2 * nx];
            for j in 0..nx {
                r[j] += an[j] * w_n[j];
            }
        } else {
            for j in 0..nx {
                let dp = 0.0 - p_s[j];
                r[j] = b[j] + a_s[j] * w_s[j] - pc[j] * dp;
            }
        }
        // East neighbours of faces 0..nx - 1, west ones of faces 1..nx.
        let (ae, aw) = (&sys.ae[kp][faces.clone()], &sys.aw[kp][faces.clone()]);
        let row = &wk[faces.clone()];
        for j in 0..nx - 1 {
            r[j] += ae[j] * row[j + 1];
        }
        for j in 1..nx {
            r[j] += aw[j] * row[j - 1];
        }
    }
    solve_row(sys, w, f0, nx, n, rhs, stride);
}

/// The drag-coupled solve of faces `f0..f0 + len` of the first `n` phases
/// from their right-hand sides (`rhs[kp * stride + j]` for face f0 + j), as
/// [`solve_coupled`] solves each face; the gas alone and gas + one solid
/// in loops of their own.
#[inline(always)]
fn solve_row(
    sys: &FaceSystem,
    vel: &mut [Vec<f64>],
    f0: usize,
    len: usize,
    n: usize,
    rhs: &[f64],
    stride: usize,
) {
    let faces = f0..f0 + len;
    match n {
        1 => {
            let (ap, r) = (&sys.ap[0][faces.clone()], &rhs[..len]);
            let v = &mut vel[0][faces];
            for j in 0..len {
                // solve_coupled with no solid: r times 1 / a.
                let inv = 1.0 / ap[j];
                v[j] = r[j] * inv;
            }
        }
        2 => {
            let (ap0, ap1) = (&sys.ap[0][faces.clone()], &sys.ap[1][faces.clone()]);
            let drag = &sys.drag[0][faces.clone()];
            let (r0, r1) = (&rhs[..len], &rhs[stride..stride + len]);
            let (g, s) = vel.split_at_mut(1);
            let (v0, v1) = (&mut g[0][faces.clone()], &mut s[0][faces]);
            for j in 0..len {
                // solve_coupled's gas + one solid.
                let (a0, a1, kd) = (ap0[j], ap1[j], drag[j]);
                let (ag, as_) = (a0 + kd, a1 + kd);
                let inv_det = 1.0 / (a0 * a1 + kd * (a0 + a1));
                v0[j] = (r0[j] * as_ + kd * r1[j]) * inv_det;
                v1[j] = (ag * r1[j] + kd * r0[j]) * inv_det;
            }
        }
        _ => {
            for j in 0..len {
                let f = f0 + j;
                let mut a = [0.0; MAX_PHASES];
                let mut r = [0.0; MAX_PHASES];
                let mut bd = [0.0; MAX_PHASES];
                let mut out = [0.0; MAX_PHASES];
                for kp in 0..n {
                    a[kp] = sys.ap[kp][f];
                    r[kp] = rhs[kp * stride + j];
                }
                for s in 0..n - 1 {
                    bd[s] = sys.drag[s][f];
                }
                solve_coupled(&a[..n], &bd[..n - 1], &r[..n], &mut out[..n]);
                for kp in 0..n {
                    vel[kp][f] = out[kp];
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::SplitMix64;
    use crate::{Boundaries, Geometry, Grid};

    /// A face system of `n_p` phases with random coefficients, the solids'
    /// faces past `solid_faces` left as the assembly leaves the freeboard
    /// (identity rows), `active` by `is_active`.
    fn system(
        n_faces: usize,
        n_p: usize,
        solid_faces: usize,
        is_active: impl Fn(usize) -> bool,
        rng: &mut SplitMix64,
    ) -> FaceSystem {
        let mut sys = crate::two_fluid::test_fixtures::random_face_system(n_faces, n_p, rng);
        for f in 0..n_faces {
            sys.active[f] = is_active(f);
        }
        sys.solid_faces = solid_faces;
        sys
    }

    /// The sweep face by face: each row's faces from a copy of the state
    /// before the row (their own row as it was), the row below as just
    /// solved, each face's phases by `solve_coupled`; the terms in the
    /// order the row loops add them.
    fn reference(
        m: &Mesh,
        (sx, sz): (&FaceSystem, &FaceSystem),
        p: &[f64],
        (u, w): (&mut [Vec<f64>], &mut [Vec<f64>]),
    ) {
        let (nx, nz) = (m.nx, m.nz);
        let n_p = u.len();
        let stride = nx + 1;
        let (live_x, live_z) = (sx.solid_rows(nx + 1, nz), sz.solid_rows(nx, nz + 1));
        let solve = |sys: &FaceSystem, f: usize, n: usize, r: &[f64], out: &mut [Vec<f64>]| {
            let a: Vec<f64> = (0..n).map(|kp| sys.ap[kp][f]).collect();
            let d: Vec<f64> = (0..n - 1).map(|s| sys.drag[s][f]).collect();
            let mut v = vec![0.0; n];
            solve_coupled(&a, &d, r, &mut v);
            for kp in 0..n {
                out[kp][f] = v[kp];
            }
        };
        for k in 0..nz {
            let n = if k < live_x { n_p } else { 1 };
            let old = u.to_vec();
            for i in 1..nx {
                let f = k * stride + i;
                let dp = p[k * nx + i] - p[k * nx + i - 1];
                let r: Vec<f64> = (0..n)
                    .map(|kp| {
                        let mut r =
                            sx.b[kp][f] + sx.ae[kp][f] * old[kp][f + 1] - sx.pcoef[kp][f] * dp;
                        if k > 0 {
                            r += sx.a_s[kp][f] * u[kp][f - stride];
                        }
                        if k + 1 < nz {
                            r += sx.an[kp][f] * u[kp][f + stride];
                        }
                        r + sx.aw[kp][f] * old[kp][f - 1]
                    })
                    .collect();
                solve(sx, f, n, &r, u);
            }
            let kz = k + 1;
            if !sz.active[kz * nx] {
                continue;
            }
            let n = if kz < live_z { n_p } else { 1 };
            let old = w.to_vec();
            for i in 0..nx {
                let f = kz * nx + i;
                let p_n = if kz < nz { p[kz * nx + i] } else { 0.0 };
                let dp = p_n - p[(kz - 1) * nx + i];
                let r: Vec<f64> = (0..n)
                    .map(|kp| {
                        let mut r =
                            sz.b[kp][f] + sz.a_s[kp][f] * w[kp][f - nx] - sz.pcoef[kp][f] * dp;
                        if kz < nz {
                            r += sz.an[kp][f] * w[kp][f + nx];
                        }
                        if i + 1 < nx {
                            r += sz.ae[kp][f] * old[kp][f + 1];
                        }
                        if i > 0 {
                            r += sz.aw[kp][f] * old[kp][f - 1];
                        }
                        r
                    })
                    .collect();
                solve(sz, f, n, &r, w);
            }
        }
    }

    /// The row loops give the face-by-face sweep bit for bit: the gas
    /// alone, gas + one solid and gas + three solids, the solids live in
    /// part of the column or all of it, with an outlet and in a closed box.
    #[test]
    fn the_row_loops_are_the_face_by_face_sweep_to_the_bit() {
        let (nx, nz) = (6, 7);
        let mut rng = SplitMix64::new(41);
        for sides in [Boundaries::column(), Boundaries::closed_box()] {
            let grid = Grid::uniform(Geometry::Planar, nx, nz, 0.06, 0.07, sides).unwrap();
            let m = Mesh::new(&grid);
            let outlet = m.has_outlet();
            let p: Vec<f64> = (0..nx * nz).map(|_| 100.0 * rng.uniform()).collect();
            for n_p in [1, 2, 4] {
                for live in [3, nz] {
                    let sx = system(
                        m.n_xfaces(),
                        n_p,
                        live * (nx + 1),
                        |f| f % (nx + 1) != 0 && f % (nx + 1) != nx,
                        &mut rng,
                    );
                    let sz = system(
                        m.n_zfaces(),
                        n_p,
                        (live + 1).min(nz + 1) * nx,
                        |f| f >= nx && (f < nz * nx || outlet),
                        &mut rng,
                    );
                    let field = |n: usize, rng: &mut SplitMix64| -> Vec<Vec<f64>> {
                        (0..n_p)
                            .map(|_| (0..n).map(|_| rng.uniform() - 0.5).collect())
                            .collect()
                    };
                    let (mut u, mut w) =
                        (field(m.n_xfaces(), &mut rng), field(m.n_zfaces(), &mut rng));
                    let (mut u2, mut w2) = (u.clone(), w.clone());
                    let before = (u.clone(), w.clone());
                    for _ in 0..2 {
                        sweep_xz_row_jacobi(&m, (&sx, &sz), &p, (&mut u, &mut w));
                        reference(&m, (&sx, &sz), &p, (&mut u2, &mut w2));
                    }
                    let bits = |v: &[Vec<f64>]| -> Vec<Vec<u64>> {
                        v.iter()
                            .map(|p| p.iter().map(|x| x.to_bits()).collect())
                            .collect()
                    };
                    let what = format!("{n_p} phases, {live} live rows, outlet {outlet}");
                    assert_eq!(bits(&u), bits(&u2), "u, {what}");
                    assert_eq!(bits(&w), bits(&w2), "w, {what}");
                    // The sweeps moved the interior faces.
                    assert_ne!(u[0][m.xface(2, 3)], before.0[0][m.xface(2, 3)]);
                    assert_ne!(w[0][m.zface(2, 3)], before.1[0][m.zface(2, 3)]);
                }
            }
        }
    }

    /// Row-Jacobi sweeps converge to the face equations' solution, as
    /// Gauss-Seidel ones do: on a diagonally dominant system (the transient
    /// term weighs more than the neighbours, as at gas Courant 0.5) 60
    /// sweeps of each order agree to 1e-12.
    #[test]
    fn row_jacobi_and_gauss_seidel_sweeps_reach_the_same_solution() {
        let (nx, nz) = (6, 7);
        let mut rng = SplitMix64::new(43);
        let grid =
            Grid::uniform(Geometry::Planar, nx, nz, 0.06, 0.07, Boundaries::column()).unwrap();
        let m = Mesh::new(&grid);
        let p: Vec<f64> = (0..nx * nz).map(|_| 100.0 * rng.uniform()).collect();
        let mut sx = system(
            m.n_xfaces(),
            2,
            m.n_xfaces(),
            |f| f % (nx + 1) != 0 && f % (nx + 1) != nx,
            &mut rng,
        );
        let mut sz = system(m.n_zfaces(), 2, m.n_zfaces(), |f| f >= nx, &mut rng);
        for sys in [&mut sx, &mut sz] {
            for kp in 0..2 {
                for f in 0..sys.ap[kp].len() {
                    sys.ap[kp][f] *= 2.0;
                }
            }
        }
        let zero = |n: usize| vec![vec![0.0; n]; 2];
        let (mut u, mut w) = (zero(m.n_xfaces()), zero(m.n_zfaces()));
        let (mut u2, mut w2) = (u.clone(), w.clone());
        for _ in 0..60 {
            sweep_xz_row_jacobi(&m, (&sx, &sz), &p, (&mut u, &mut w));
            crate::two_fluid::momentum::sweep_xz(&m, (&sx, &sz), &p, (&mut u2, &mut w2));
        }
        let diff = |a: &[Vec<f64>], b: &[Vec<f64>]| {
            a.iter()
                .flatten()
                .zip(b.iter().flatten())
                .map(|(x, y)| (x - y).abs())
                .fold(0.0, f64::max)
        };
        let scale = u2
            .iter()
            .flatten()
            .chain(w2.iter().flatten())
            .fold(0.0, |m: f64, v| m.max(v.abs()));
        let (du, dw) = (diff(&u, &u2), diff(&w, &w2));
        println!(
            "after 60 sweeps: |u_rj - u_gs| {du:.2e}, |w_rj - w_gs| {dw:.2e}, scale {scale:.2e}"
        );
        assert!(scale > 1e-3);
        assert!(du <= 1e-12 * scale && dw <= 1e-12 * scale, "{du:e} {dw:e}");
    }
}
