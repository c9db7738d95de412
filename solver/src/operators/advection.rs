//! Advection: upwind-biased face values of a cell-centred scalar with a TVD
//! limiter (flux-limited, bounded for explicit updates at Courant <= 1/2).
//!
//! The face value on the upwind side `U` of a face, with `UU` the cell behind
//! it and `D` the cell across, is
//!
//! ```text
//!   phi_f = phi_U + (1/2) psi(r) (phi_D - phi_U),   r = (phi_U - phi_UU) / (phi_D - phi_U)
//! ```
//!
//! (Sweby 1984). psi = 0 is first-order upwind; van Leer and superbee lie in
//! the second-order TVD region, so the scheme creates no new extrema.

/// A flux limiter psi(r).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Limiter {
    /// psi = 0: first-order upwind (the reference; most diffusive).
    Upwind,
    /// psi = (r + |r|) / (1 + |r|) (van Leer 1974; the default).
    #[default]
    VanLeer,
    /// psi = max(0, min(2r, 1), min(r, 2)) (Roe 1985; the least diffusive TVD limiter).
    Superbee,
    /// psi = max(0, min(r, 1)).
    Minmod,
}

impl Limiter {
    /// psi(r) [-].
    #[inline]
    pub fn psi(self, r: f64) -> f64 {
        match self {
            Limiter::Upwind => 0.0,
            Limiter::VanLeer => (r + r.abs()) / (1.0 + r.abs()),
            Limiter::Superbee => 0.0f64.max((2.0 * r).min(1.0)).max(r.min(2.0)),
            Limiter::Minmod => 0.0f64.max(r.min(1.0)),
        }
    }

    /// The limited face value from the upwind-upwind, upwind and downwind
    /// cell values (`phi_uu` may equal `phi_u` at a boundary: then r = 0 and
    /// the face takes the upwind value).
    #[inline]
    pub fn face_value(self, phi_uu: f64, phi_u: f64, phi_d: f64) -> f64 {
        if self == Limiter::Upwind {
            return phi_u;
        }
        let jump = phi_d - phi_u;
        if jump == 0.0 {
            return phi_u;
        }
        let r = (phi_u - phi_uu) / jump;
        phi_u + 0.5 * self.psi(r) * jump
    }
}

/// Face values of a cell field `phi` (row-major, `nx * nz`) on the x-faces
/// (`(nx+1) * nz`) and z-faces (`nx * (nz+1)`), upwinded by the sign of the
/// face velocities `ux`, `uz`. Boundary faces take the adjacent cell's value
/// for outflow and `inflow_value` for inflow.
#[allow(clippy::too_many_arguments)]
pub fn face_values(
    limiter: Limiter,
    nx: usize,
    nz: usize,
    phi: &[f64],
    ux: &[f64],
    uz: &[f64],
    inflow_value: f64,
    out_x: &mut [f64],
    out_z: &mut [f64],
) {
    let mut candidates = UpwindCandidates::new(nx, nz);
    candidates.compute(limiter, phi, inflow_value);
    candidates.select(ux, uz, out_x, out_z);
}

/// Both possible limited face values of a cell field on every face: the one
/// for a flow in the positive direction (from the lower-index cell) and the
/// one for the negative direction. They depend on the field alone, so a
/// field held fixed while the velocities iterate (a^n through a step's outer
/// iterations) needs them once; [`UpwindCandidates::select`] then picks by
/// the velocity sign what [`face_values`] would compute.
#[derive(Debug, Clone)]
pub struct UpwindCandidates {
    nx: usize,
    nz: usize,
    /// Face values for u >= 0 and u < 0 on the x-faces (`(nx+1) * nz`).
    pos_x: Vec<f64>,
    neg_x: Vec<f64>,
    /// The same on the z-faces (`nx * (nz+1)`).
    pos_z: Vec<f64>,
    neg_z: Vec<f64>,
}

impl UpwindCandidates {
    /// Zeroed candidates for an `nx` x `nz` grid.
    pub fn new(nx: usize, nz: usize) -> Self {
        let (n_x, n_z) = ((nx + 1) * nz, nx * (nz + 1));
        Self {
            nx,
            nz,
            pos_x: vec![0.0; n_x],
            neg_x: vec![0.0; n_x],
            pos_z: vec![0.0; n_z],
            neg_z: vec![0.0; n_z],
        }
    }

    /// Fills both candidates of every face from `phi` (row-major, `nx * nz`);
    /// a boundary face's inflow candidate is `inflow_value`, its outflow
    /// candidate the adjacent cell's value.
    pub fn compute(&mut self, limiter: Limiter, phi: &[f64], inflow_value: f64) {
        self.compute_rows(limiter, phi, inflow_value, self.nz);
    }

    /// [`Self::compute`] on the faces of the first `rows` cell rows only:
    /// their x-faces and the z-faces below each of them (and the top
    /// boundary's with every row); the other candidates are left as they
    /// are, for a caller that selects only these ([`Self::select_rows`]).
    pub fn compute_rows(&mut self, limiter: Limiter, phi: &[f64], inflow_value: f64, rows: usize) {
        // Compiled for AVX2 where the CPU has it (the same bits: crate::simd).
        compute_rows_dispatched(self, limiter, phi, inflow_value, rows)
    }

    /// [`Self::compute_rows`]'s body.
    #[inline(always)]
    fn compute_rows_inline(
        &mut self,
        limiter: Limiter,
        phi: &[f64],
        inflow_value: f64,
        rows: usize,
    ) {
        let rows = rows.min(self.nz);
        // One copy of the passes per limiter, each with its psi inlined.
        match limiter {
            Limiter::Upwind => self.compute_with(phi, inflow_value, rows, |_, u, _| u),
            Limiter::VanLeer => self.compute_with(phi, inflow_value, rows, |uu, u, d| {
                limited_value(Limiter::VanLeer, uu, u, d)
            }),
            Limiter::Superbee => self.compute_with(phi, inflow_value, rows, |uu, u, d| {
                limited_value(Limiter::Superbee, uu, u, d)
            }),
            Limiter::Minmod => self.compute_with(phi, inflow_value, rows, |uu, u, d| {
                limited_value(Limiter::Minmod, uu, u, d)
            }),
        }
    }

    /// The z-face rows of the first `rows` cell rows: those below each of
    /// them, and the top boundary's too when every row is included.
    fn z_face_rows(&self, rows: usize) -> usize {
        if rows >= self.nz {
            self.nz + 1
        } else {
            rows
        }
    }

    /// [`Self::compute`] with the limited face value `value(phi_UU, phi_U,
    /// phi_D)`: the faces next to the boundaries (whose stencil the boundary
    /// cuts) one by one, the others, where all four cells exist, as whole
    /// runs of faces without a branch, which vectorise.
    #[inline(always)]
    fn compute_with(
        &mut self,
        phi: &[f64],
        inflow_value: f64,
        rows: usize,
        value: impl Fn(f64, f64, f64) -> f64 + Copy,
    ) {
        let (nx, nz) = (self.nx, self.nz);
        assert_eq!(phi.len(), nx * nz, "cell field of the wrong size");
        let z_rows = self.z_face_rows(rows);
        // Faces f with 2 <= f <= n - 2 of a line of n cells have the full
        // stencil; the others are the edge faces.
        let edge = |f: usize, n: usize| f < 2 || f + 1 >= n;
        for k in 0..rows {
            let c = &phi[k * nx..(k + 1) * nx];
            let faces = k * (nx + 1)..(k + 1) * (nx + 1);
            let (pos, neg) = (&mut self.pos_x[faces.clone()], &mut self.neg_x[faces]);
            for f in (0..=nx).filter(|&f| edge(f, nx)) {
                (pos[f], neg[f]) = edge_candidates(value, |j| c[j], f, nx, inflow_value);
            }
            for f in 2..nx.saturating_sub(1) {
                pos[f] = value(c[f - 2], c[f - 1], c[f]);
                neg[f] = value(c[f + 1], c[f], c[f - 1]);
            }
        }
        for f in 0..z_rows {
            let faces = f * nx..(f + 1) * nx;
            let (pos, neg) = (&mut self.pos_z[faces.clone()], &mut self.neg_z[faces]);
            if edge(f, nz) {
                for i in 0..nx {
                    let column = |j: usize| phi[j * nx + i];
                    (pos[i], neg[i]) = edge_candidates(value, column, f, nz, inflow_value);
                }
                continue;
            }
            let row = |j: usize| &phi[j * nx..(j + 1) * nx];
            let (uu, u, d, dd) = (row(f - 2), row(f - 1), row(f), row(f + 1));
            for i in 0..nx {
                pos[i] = value(uu[i], u[i], d[i]);
                neg[i] = value(dd[i], d[i], u[i]);
            }
        }
    }

    /// The face values for the face velocities `ux`, `uz`: the positive
    /// candidate where u >= 0 (u > 0 on the west and south boundary faces,
    /// whose positive candidate is the inflow value), else the negative one.
    pub fn select(&self, ux: &[f64], uz: &[f64], out_x: &mut [f64], out_z: &mut [f64]) {
        self.select_rows(ux, uz, (out_x, out_z), self.nz);
    }

    /// [`Self::select`] on the faces of the first `rows` cell rows (those
    /// [`Self::compute_rows`] fills), and zero on the faces above them: a
    /// field that is zero, or below what counts as a value, above those
    /// rows (the solids above the live rows of the two-fluid model).
    pub fn select_rows(
        &self,
        ux: &[f64],
        uz: &[f64],
        (out_x, out_z): (&mut [f64], &mut [f64]),
        rows: usize,
    ) {
        let (nx, rows) = (self.nx, rows.min(self.nz));
        let z_rows = self.z_face_rows(rows);
        let pick = |u: f64, inflow_face: bool, pos: f64, neg: f64| {
            if u > 0.0 || (u == 0.0 && !inflow_face) {
                pos
            } else {
                neg
            }
        };
        let row = nx + 1;
        for k in 0..rows {
            let r = k * row..(k + 1) * row;
            let (u, o) = (&ux[r.clone()], &mut out_x[r.clone()]);
            let (p, n) = (&self.pos_x[r.clone()], &self.neg_x[r]);
            for f in 0..row {
                o[f] = pick(u[f], f == 0, p[f], n[f]);
            }
        }
        out_x[rows * row..].iter_mut().for_each(|v| *v = 0.0);
        out_z[z_rows * nx..].iter_mut().for_each(|v| *v = 0.0);
        for f in 0..z_rows {
            let r = f * nx..(f + 1) * nx;
            let (u, o) = (&uz[r.clone()], &mut out_z[r.clone()]);
            let (p, n) = (&self.pos_z[r.clone()], &self.neg_z[r]);
            for i in 0..nx {
                o[i] = pick(u[i], f == 0, p[i], n[i]);
            }
        }
    }
}

/// [`UpwindCandidates::compute_rows`] as a free function, for
/// [`crate::simd::avx2_variant`].
#[inline(always)]
fn compute_rows_body(
    c: &mut UpwindCandidates,
    limiter: Limiter,
    phi: &[f64],
    inflow_value: f64,
    rows: usize,
) {
    c.compute_rows_inline(limiter, phi, inflow_value, rows)
}

crate::simd::avx2_variant!(fn compute_rows_dispatched = compute_rows_body(
    c: &mut UpwindCandidates,
    limiter: Limiter,
    phi: &[f64],
    inflow_value: f64,
    rows: usize,
));

/// [`Limiter::face_value`] without a branch on the data: the limited value
/// is computed whatever the jump and discarded where the jump is zero (its
/// 0 / 0 then gives NaN, not a trap), so a run of faces vectorises. The same
/// bits as `face_value` (`limiter` is a constant where it is inlined).
#[inline(always)]
fn limited_value(limiter: Limiter, phi_uu: f64, phi_u: f64, phi_d: f64) -> f64 {
    let jump = phi_d - phi_u;
    let r = (phi_u - phi_uu) / jump;
    let limited = phi_u + 0.5 * limiter.psi(r) * jump;
    if jump == 0.0 {
        phi_u
    } else {
        limited
    }
}

/// Both candidates on face `f` (0..=n) of a line of `n` cells whose values
/// `at(j)` gives: the boundary faces take `inflow_value` for inflow and the
/// adjacent cell for outflow; a face next to a boundary face has no cell
/// behind its upwind cell and takes the upwind cell there instead (r = 0).
#[inline(always)]
fn edge_candidates(
    value: impl Fn(f64, f64, f64) -> f64,
    at: impl Fn(usize) -> f64,
    f: usize,
    n: usize,
    inflow_value: f64,
) -> (f64, f64) {
    if f == 0 {
        (inflow_value, at(0))
    } else if f == n {
        (at(n - 1), inflow_value)
    } else {
        let uu = if f >= 2 { at(f - 2) } else { at(f - 1) };
        let dd = if f + 1 < n { at(f + 1) } else { at(f) };
        (value(uu, at(f - 1), at(f)), value(dd, at(f), at(f - 1)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limiters_are_tvd_and_second_order() {
        for lim in [Limiter::VanLeer, Limiter::Superbee, Limiter::Minmod] {
            // psi(1) = 1 (second order on smooth data), psi(r <= 0) = 0.
            assert_eq!(lim.psi(1.0), 1.0, "{lim:?}");
            assert_eq!(lim.psi(-0.5), 0.0);
            assert_eq!(lim.psi(0.0), 0.0);
            // Sweby region: 0 <= psi <= min(2r, 2).
            for j in 1..200 {
                let r = j as f64 * 0.05;
                let p = lim.psi(r);
                assert!(
                    p >= 0.0 && p <= (2.0 * r).min(2.0) + 1e-15,
                    "{lim:?} r {r} psi {p}"
                );
            }
        }
        assert_eq!(Limiter::Upwind.psi(1.0), 0.0);
    }

    #[test]
    fn face_value_is_bounded_by_neighbours() {
        for lim in [Limiter::VanLeer, Limiter::Superbee] {
            for &(uu, u, d) in &[
                (0.0, 0.5, 1.0),
                (1.0, 0.2, 0.3),
                (0.3, 0.3, 0.9),
                (0.0, 1.0, 0.0),
            ] {
                let f: f64 = lim.face_value(uu, u, d);
                assert!(f >= u.min(d) - 1e-15 && f <= u.max(d) + 1e-15);
            }
        }
        // Linear data: exact midpoint value.
        assert!((Limiter::VanLeer.face_value(0.0, 1.0, 2.0) - 1.5).abs() < 1e-15);
    }

    #[test]
    fn field_face_values_follow_velocity_sign() {
        // The x-face values of a 4 x 1 row (inflow value 9) with uniform
        // velocity `u`.
        let x_faces = |limiter: Limiter, u: f64| {
            let phi = [0.0, 1.0, 2.0, 3.0];
            let (mut fx, mut fz) = ([0.0; 5], [0.0; 8]);
            face_values(
                limiter, 4, 1, &phi, &[u; 5], &[0.0; 8], 9.0, &mut fx, &mut fz,
            );
            fx
        };
        let fx = x_faces(Limiter::VanLeer, 1.0);
        assert_eq!(fx[0], 9.0); // inflow
        assert_eq!(fx[1], 0.0); // first face: r = 0 -> upwind
        assert!((fx[2] - 1.5).abs() < 1e-15);
        assert_eq!(fx[4], 3.0); // outflow
        let fx = x_faces(Limiter::Upwind, -1.0);
        assert_eq!(fx[2], 2.0);
        assert_eq!(fx[4], 9.0);
    }

    #[test]
    fn candidates_pick_what_a_direct_upwinding_would() {
        // A 3 x 2 field, inflow value 9; face velocities +1, -1 and exact
        // zeros (both signs). At u = 0 the west/south boundary face takes the
        // cell (no inflow), an interior face the positive-direction value.
        let (nx, nz) = (3, 2);
        let phi = [0.1, 0.5, 0.2, 0.9, 0.3, 0.7];
        let mut cand = UpwindCandidates::new(nx, nz);
        cand.compute(Limiter::VanLeer, &phi, 9.0);
        let c = |i: usize, k: usize| phi[k * nx + i];
        for u in [1.0, -1.0, 0.0, -0.0] {
            let (ux, uz) = ([u; 8], [u; 9]);
            let (mut fx, mut fz) = ([0.0; 8], [0.0; 9]);
            cand.select(&ux, &uz, &mut fx, &mut fz);
            for k in 0..nz {
                let row = &fx[k * (nx + 1)..(k + 1) * (nx + 1)];
                let west = if u > 0.0 { 9.0 } else { c(0, k) };
                let east = if u < 0.0 { 9.0 } else { c(nx - 1, k) };
                assert_eq!((row[0], row[nx]), (west, east), "u {u} row {k}");
                // Interior face 1 (between cells 0 and 1): van Leer from the
                // upwind side, the upwind cell's value when r <= 0.
                let expect = if u >= 0.0 {
                    Limiter::VanLeer.face_value(c(0, k), c(0, k), c(1, k))
                } else {
                    Limiter::VanLeer.face_value(c(2, k), c(1, k), c(0, k))
                };
                assert_eq!(row[1], expect, "u {u} row {k}");
            }
            for i in 0..nx {
                let south = if u > 0.0 { 9.0 } else { c(i, 0) };
                let north = if u < 0.0 { 9.0 } else { c(i, nz - 1) };
                assert_eq!((fz[i], fz[nz * nx + i]), (south, north), "u {u} column {i}");
                let mid = if u >= 0.0 { c(i, 0) } else { c(i, 1) };
                assert_eq!(fz[nx + i], mid, "u {u} column {i}");
            }
        }
    }

    /// The candidates of every face, by every limiter, on grids of 1 to 6
    /// cells each way (so the faces next to the boundaries and the interior
    /// runs all occur), are bit for bit the face values of a direct
    /// face-by-face upwinding with `Limiter::face_value`; the field has equal
    /// neighbours (zero jumps) and steps of both signs.
    #[test]
    fn candidates_are_the_face_by_face_values_to_the_bit() {
        let mut rng = crate::random::SplitMix64::new(5);
        for (nx, nz) in (1..=6).flat_map(|nx| (1..=6).map(move |nz| (nx, nz))) {
            let phi: Vec<f64> = (0..nx * nz)
                .map(|_| {
                    let v = rng.uniform();
                    if v < 0.3 {
                        0.5
                    } else {
                        v
                    }
                })
                .collect();
            let c = |i: usize, k: usize| phi[k * nx + i];
            // The upwinded value of a line of n cells at face f for flow in
            // the positive (`pos`) or negative direction.
            let direct =
                |lim: Limiter, at: &dyn Fn(usize) -> f64, f: usize, n: usize, pos: bool| {
                    let inflow = 9.0;
                    match (f, pos) {
                        (0, true) => inflow,
                        (0, false) => at(0),
                        (f, true) if f == n => at(n - 1),
                        (f, false) if f == n => inflow,
                        // Next to a boundary face the missing cell behind the
                        // upwind one is the upwind one itself (r = 0).
                        (f, true) => {
                            let uu = if f >= 2 { f - 2 } else { f - 1 };
                            lim.face_value(at(uu), at(f - 1), at(f))
                        }
                        (f, false) => {
                            let dd = if f + 1 < n { f + 1 } else { f };
                            lim.face_value(at(dd), at(f), at(f - 1))
                        }
                    }
                };
            for lim in [
                Limiter::Upwind,
                Limiter::VanLeer,
                Limiter::Superbee,
                Limiter::Minmod,
            ] {
                let mut cand = UpwindCandidates::new(nx, nz);
                cand.compute(lim, &phi, 9.0);
                for k in 0..nz {
                    let line = |j: usize| c(j, k);
                    for f in 0..=nx {
                        let idx = k * (nx + 1) + f;
                        let got = (cand.pos_x[idx].to_bits(), cand.neg_x[idx].to_bits());
                        let want = (
                            direct(lim, &line, f, nx, true).to_bits(),
                            direct(lim, &line, f, nx, false).to_bits(),
                        );
                        assert_eq!(got, want, "{lim:?} {nx} x {nz}: x-face {f} of row {k}");
                    }
                }
                for i in 0..nx {
                    let line = |j: usize| c(i, j);
                    for f in 0..=nz {
                        let idx = f * nx + i;
                        let got = (cand.pos_z[idx].to_bits(), cand.neg_z[idx].to_bits());
                        let want = (
                            direct(lim, &line, f, nz, true).to_bits(),
                            direct(lim, &line, f, nz, false).to_bits(),
                        );
                        assert_eq!(got, want, "{lim:?} {nx} x {nz}: z-face {f} of column {i}");
                    }
                }
            }
        }
    }

    /// The candidates and the selection of the first `rows` cell rows are
    /// those of the whole grid there, and the selection is zero on every
    /// face above them (the z-faces from the top of row `rows - 1` up).
    #[test]
    fn the_first_rows_are_the_whole_grids_and_zero_above() {
        let (nx, nz) = (5, 7);
        let mut rng = crate::random::SplitMix64::new(11);
        let phi: Vec<f64> = (0..nx * nz).map(|_| rng.uniform()).collect();
        let ux: Vec<f64> = (0..(nx + 1) * nz).map(|_| rng.uniform() - 0.5).collect();
        let uz: Vec<f64> = (0..nx * (nz + 1)).map(|_| rng.uniform() - 0.5).collect();
        let mut whole = UpwindCandidates::new(nx, nz);
        whole.compute(Limiter::VanLeer, &phi, 0.0);
        let (mut wx, mut wz) = (vec![0.0; ux.len()], vec![0.0; uz.len()]);
        whole.select(&ux, &uz, &mut wx, &mut wz);
        for rows in [0, 1, 3, nz - 1, nz] {
            let mut part = UpwindCandidates::new(nx, nz);
            part.compute_rows(Limiter::VanLeer, &phi, 0.0, rows);
            let (mut px, mut pz) = (vec![7.0; ux.len()], vec![7.0; uz.len()]);
            part.select_rows(&ux, &uz, (&mut px, &mut pz), rows);
            let x_live = rows * (nx + 1);
            let z_live = if rows == nz { (nz + 1) * nx } else { rows * nx };
            assert_eq!(px[..x_live], wx[..x_live], "{rows} rows: x-faces");
            assert_eq!(pz[..z_live], wz[..z_live], "{rows} rows: z-faces");
            assert!(px[x_live..].iter().chain(&pz[z_live..]).all(|v| *v == 0.0));
        }
    }
}
