//! Derived outputs of the two-fluid model (issue: "Outputs every step"):
//! bed pressure drop, pressures at the lab's taps, bed height, regime
//! measures, and time averages with their uncertainty (batch means).

use super::closures::cell_velocity;
use super::model::TwoFluidModel;

/// Gas fraction above which a cell belongs to a bubble [-].
pub const BUBBLE_GAS_FRACTION: f64 = 0.8;
/// Lateral-mean solids fraction that marks the bed surface [-].
pub const BED_SURFACE_ALPHA: f64 = 0.1;

impl TwoFluidModel {
    /// Lateral (area-weighted) mean of a cell field in row `k`.
    pub fn row_mean(&self, field: &[f64], k: usize) -> f64 {
        let g = self.grid();
        let nx = g.nx();
        let (mut s, mut a) = (0.0, 0.0);
        for i in 0..nx {
            let w = g.z_face_area(i);
            s += w * field[k * nx + i];
            a += w;
        }
        s / a
    }

    /// Lateral-mean gas pressure at height `z` [Pa], linear between cell
    /// centres, extrapolated linearly to the distributor face below the first
    /// centre, and 0 at the outlet face.
    pub fn pressure_at(&self, z: f64) -> f64 {
        let g = self.grid();
        let nz = g.nz();
        let p = &self.state().pressure;
        let centre = |k: usize| (g.zc(k), self.row_mean(p, k));
        if nz == 1 {
            return centre(0).1;
        }
        if z <= g.zc(0) {
            let (z0, p0) = centre(0);
            let (z1, p1) = centre(1);
            return p0 + (p1 - p0) * (z - z0) / (z1 - z0);
        }
        if z >= g.zc(nz - 1) {
            let (z0, p0) = centre(nz - 1);
            let top = g.z_faces()[nz];
            return p0 * (top - z) / (top - z0);
        }
        let k = (0..nz - 1).find(|&k| g.zc(k + 1) >= z).unwrap_or(nz - 2);
        let (z0, p0) = centre(k);
        let (z1, p1) = centre(k + 1);
        p0 + (p1 - p0) * (z - z0) / (z1 - z0)
    }

    /// Bed pressure drop [Pa]: distributor face to outlet, minus the gas
    /// column rho_g g L (so a fully supported bed gives W/A).
    pub fn pressure_drop(&self) -> f64 {
        let g = self.grid();
        let lz = g.lz();
        self.pressure_at(g.z_faces()[0]) - self.config().gas.density * self.config().gravity * lz
    }

    /// Pressure drop from the first tap at `z_tap` [m] to the outlet, minus the
    /// gas column above the tap, as the lab measures it [Pa].
    pub fn pressure_drop_from(&self, z_tap: f64) -> f64 {
        let top = self.grid().z_faces()[self.grid().nz()];
        self.pressure_at(z_tap) - self.config().gas.density * self.config().gravity * (top - z_tap)
    }

    /// Heights of the lab's pressure taps inside the domain [m]: every 3 cm
    /// from 3 to 30 cm, then every 10 cm (cases.md, facility).
    pub fn tap_heights(&self) -> Vec<f64> {
        let top = self.grid().z_faces()[self.grid().nz()];
        let mut z: Vec<f64> = (1..=10).map(|j| 0.03 * j as f64).collect();
        let mut h = 0.4;
        while h < top + 1e-12 {
            z.push(h);
            h += 0.1;
        }
        z.retain(|&h| h <= top + 1e-12);
        z
    }

    /// The weight per cross-section area that the side walls carry, from the
    /// viscous (and frictional) shear of every phase on them [Pa]: the sum
    /// over the z-faces next to a wall of -mu (w - 0) A / (dx/2), exactly the
    /// wall term of the momentum assembly (momentum.rs, no slip), divided by
    /// the column's cross-section. Positive where the phases slide down the
    /// walls. In a statistically steady bed, time-averaged, the distributor
    /// carries the rest: dP + wall support = W/A (a momentum balance of the
    /// whole column; the momentum flux through the outlet is negligible).
    pub fn wall_support(&self) -> f64 {
        use crate::boundary::{BoundaryKind, Side};
        let m = self.mesh();
        let (nx, nz) = (m.nx, m.nz);
        let mu = &self.closures().viscosity;
        let st = self.state();
        let mut force = 0.0;
        for (side, i, face_i, dist) in [
            (Side::West, 0, 0, m.dist_x[0]),
            (Side::East, nx - 1, nx, m.dist_x[nx]),
        ] {
            if m.side(side) != BoundaryKind::Wall {
                continue;
            }
            for k in 1..nz {
                let f = m.zface(i, k);
                // The w-CV's wall area: half of each row's x-face.
                let area = 0.5 * (m.area_x[m.xface(face_i, k - 1)] + m.area_x[m.xface(face_i, k)]);
                for (kp, w) in st.w.iter().enumerate() {
                    let mu_pair = 0.5 * (mu[kp][m.cell(i, k - 1)] + mu[kp][m.cell(i, k)]);
                    force -= mu_pair * area / dist * w[f];
                }
            }
        }
        let cross: f64 = (0..nx).map(|i| m.area_z[i]).sum();
        force / cross
    }

    /// Lateral-mean total solids fraction per row [-].
    pub fn solids_profile(&self) -> Vec<f64> {
        let nz = self.grid().nz();
        let n = self.grid().n_cells();
        let st = self.state();
        let total: Vec<f64> = (0..n).map(|c| 1.0 - st.alpha[0][c]).collect();
        (0..nz).map(|k| self.row_mean(&total, k)).collect()
    }

    /// Bed height [m]: the highest height at which the lateral-mean total
    /// solids fraction `profile` (instantaneous, or time-averaged by the
    /// caller) falls below [`BED_SURFACE_ALPHA`], interpolated between centres.
    pub fn bed_height_of(&self, profile: &[f64]) -> f64 {
        let g = self.grid();
        let nz = g.nz();
        for k in (0..nz).rev() {
            if profile[k] >= BED_SURFACE_ALPHA {
                if k + 1 == nz {
                    return g.z_faces()[nz];
                }
                let (a0, a1) = (profile[k], profile[k + 1]);
                let t = (a0 - BED_SURFACE_ALPHA) / (a0 - a1);
                return g.zc(k) + t * (g.zc(k + 1) - g.zc(k));
            }
        }
        0.0
    }

    /// Instantaneous bed height [m] (see [`Self::bed_height_of`]).
    pub fn bed_height(&self) -> f64 {
        self.bed_height_of(&self.solids_profile())
    }

    /// Regime measures inside the bed (below the bed height): the variance of
    /// the total solids fraction over its cells (volume-weighted) and the
    /// number of bubbles, connected regions (4-neighbour) of a_g > 0.8.
    pub fn regime(&self) -> (f64, usize) {
        let g = self.grid();
        let (nx, nz) = (g.nx(), g.nz());
        let h = self.bed_height();
        let st = self.state();
        let rows = (0..nz).filter(|&k| g.zc(k) < h).count();
        let (mut s1, mut s2, mut vol) = (0.0, 0.0, 0.0);
        for k in 0..rows {
            for i in 0..nx {
                let v = g.cell_volume(i, k);
                let a = 1.0 - st.alpha[0][k * nx + i];
                s1 += v * a;
                s2 += v * a * a;
                vol += v;
            }
        }
        let variance = if vol > 0.0 {
            (s2 / vol - (s1 / vol).powi(2)).max(0.0)
        } else {
            0.0
        };
        let mut label = vec![false; nx * rows];
        let mut bubbles = 0;
        let mut stack = Vec::new();
        for start in 0..nx * rows {
            if label[start] || st.alpha[0][start] <= BUBBLE_GAS_FRACTION {
                continue;
            }
            bubbles += 1;
            label[start] = true;
            stack.push(start);
            while let Some(c) = stack.pop() {
                let (i, k) = (c % nx, c / nx);
                let mut visit = |n: usize| {
                    if !label[n] && st.alpha[0][n] > BUBBLE_GAS_FRACTION {
                        label[n] = true;
                        stack.push(n);
                    }
                };
                if i > 0 {
                    visit(c - 1);
                }
                if i + 1 < nx {
                    visit(c + 1);
                }
                if k > 0 {
                    visit(c - nx);
                }
                if k + 1 < rows {
                    visit(c + nx);
                }
            }
        }
        (variance, bubbles)
    }

    /// Cell-centre velocity components of phase `k` (0 gas, s + 1 solid s) [m/s].
    pub fn cell_velocities(&self, k: usize) -> (Vec<f64>, Vec<f64>) {
        let n = self.grid().n_cells();
        let mesh = self.mesh();
        let st = self.state();
        let mut ux = vec![0.0; n];
        let mut uz = vec![0.0; n];
        for c in 0..n {
            let (a, b) = cell_velocity(mesh, &st.u[k], &st.w[k], c);
            ux[c] = a;
            uz[c] = b;
        }
        (ux, uz)
    }
}

/// A time average with its standard error from batch means: the samples
/// (value, dt) are grouped into consecutive batches of equal duration, and
/// the spread of the batch means gives the uncertainty of the mean even when
/// successive samples are correlated (as long as a batch outlasts the
/// correlation time).
#[derive(Debug, Clone, Default)]
pub struct BatchMeans {
    samples: Vec<(f64, f64)>,
}

impl BatchMeans {
    /// Adds a sample held for `dt` [s].
    pub fn push(&mut self, value: f64, dt: f64) {
        if dt > 0.0 && value.is_finite() {
            self.samples.push((value, dt));
        }
    }
    /// Total duration [s].
    pub fn duration(&self) -> f64 {
        self.samples.iter().map(|s| s.1).sum()
    }
    /// Time-weighted mean.
    pub fn mean(&self) -> f64 {
        let d = self.duration();
        if d == 0.0 {
            return f64::NAN;
        }
        self.samples.iter().map(|s| s.0 * s.1).sum::<f64>() / d
    }
    /// Time-weighted standard deviation of the samples.
    pub fn std_dev(&self) -> f64 {
        let m = self.mean();
        let d = self.duration();
        (self
            .samples
            .iter()
            .map(|s| (s.0 - m).powi(2) * s.1)
            .sum::<f64>()
            / d)
            .sqrt()
    }
    /// The means over consecutive windows of `width` seconds, each held for
    /// its window (the last, partial one for what it covers); a sample that
    /// straddles a boundary is split between the two windows. Its
    /// [`Self::std_dev`] is the standard deviation of the signal low-passed
    /// to `width`: with per-step samples it compares runs of different time
    /// steps on the same time scale (a run with 10x shorter steps samples
    /// 10x higher frequencies). `width` must be positive and finite; else
    /// the samples are returned unchanged.
    pub fn binned(&self, width: f64) -> BatchMeans {
        if !(width.is_finite() && width > 0.0) {
            return self.clone();
        }
        BatchMeans {
            samples: self.window_means(width, usize::MAX),
        }
    }

    /// (mean, standard error) from `n_batches` batches of equal duration
    /// (standard error NaN with fewer than 2 batches).
    pub fn mean_and_error(&self, n_batches: usize) -> (f64, f64) {
        let d = self.duration();
        if n_batches < 2 || d == 0.0 {
            return (self.mean(), f64::NAN);
        }
        let means = self.window_means(d / n_batches as f64, n_batches);
        let nb = means.len() as f64;
        let mean = means.iter().map(|m| m.0).sum::<f64>() / nb;
        let var = means.iter().map(|m| (m.0 - mean).powi(2)).sum::<f64>() / (nb - 1.0);
        (self.mean(), (var / nb).sqrt())
    }

    /// (standard deviation, its standard error) from `n_batches` batches of
    /// equal duration: the batch means of the squared deviation from the
    /// overall mean give the variance and its error, and the error of the
    /// standard deviation follows as err(var) / (2 std) (NaN with fewer than
    /// 2 batches). A regime measure such as the dP std of a bubbling bed
    /// carries ~10 % of sampling error over 10 s; compare two runs' stds
    /// within their errors.
    pub fn std_dev_and_error(&self, n_batches: usize) -> (f64, f64) {
        let m = self.mean();
        let squares = BatchMeans {
            samples: self
                .samples
                .iter()
                .map(|&(v, dt)| ((v - m).powi(2), dt))
                .collect(),
        };
        let (var, var_err) = squares.mean_and_error(n_batches);
        let std = var.sqrt();
        (std, var_err / (2.0 * std))
    }

    /// (time mean, duration) of consecutive windows of `width` seconds
    /// (window `j` ends at `(j + 1) width`), a sample that straddles a window
    /// end split between the two; at most `max_windows` windows, the last
    /// one taking the rest. A window closes when it lacks less than `1e-6
    /// width` (the running sum of many steps drifts by rounding), and a
    /// trailing window shorter than that is left out.
    fn window_means(&self, width: f64, max_windows: usize) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        let (mut acc, mut w, mut t) = (0.0, 0.0, 0.0);
        for &(v, dt) in &self.samples {
            let mut rest = dt;
            while rest > 0.0 {
                let last = out.len() + 1 >= max_windows;
                let room = if last {
                    f64::INFINITY
                } else {
                    width * (out.len() + 1) as f64 - t
                };
                let take = rest.min(room);
                acc += v * take;
                w += take;
                t += take;
                rest -= take;
                if !last && room - take <= 1e-6 * width {
                    out.push((acc / w, w));
                    (acc, w) = (0.0, 0.0);
                }
            }
        }
        if w > 1e-6 * width {
            out.push((acc / w, w));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The std of independent Gaussian samples comes with the error of a
    /// sample std, sigma / sqrt(2 N); a signal whose amplitude doubles
    /// halfway gets an error of the size of that change.
    #[test]
    fn std_dev_error_matches_the_sampling_error() {
        // Box-Muller on a 64-bit LCG (deterministic).
        let mut state: u64 = 12345;
        let mut uniform = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let (sigma, n) = (3.0, 20_000);
        let mut b = BatchMeans::default();
        for _ in 0..n {
            let (u1, u2) = (uniform(), uniform());
            let g = (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos();
            b.push(10.0 + sigma * g, 1e-3);
        }
        let (std, err) = b.std_dev_and_error(20);
        let expected = sigma / (2.0 * n as f64).sqrt();
        assert!((std - b.std_dev()).abs() < 1e-12);
        assert!(
            err > 0.5 * expected && err < 1.6 * expected,
            "{err} vs {expected}"
        );
        assert!((std - sigma).abs() < 4.0 * expected, "{std}");
        let mut c = BatchMeans::default();
        for k in 0..10_000 {
            let amplitude = if k < 5_000 { 1.0 } else { 2.0 };
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            c.push(amplitude * sign, 1e-3);
        }
        let (std, err) = c.std_dev_and_error(10);
        // std sqrt(2.5); five batch variances of 1 and five of 4: their
        // mean's error sqrt(2.5 / 10), so err(std) = 1 / (2 sqrt(10)).
        assert!((std - 2.5f64.sqrt()).abs() < 1e-9);
        assert!((err - 0.5 / 10f64.sqrt()).abs() < 1e-9, "{err}");
        assert!(c.std_dev_and_error(1).1.is_nan());
    }

    /// Binning to 10 ms keeps a 2 Hz oscillation (its std 1/sqrt(2) of the
    /// amplitude) and removes an alternating +-3 between 1-ms steps; the
    /// mean and the duration are unchanged.
    #[test]
    fn binned_samples_low_pass_the_signal() {
        let mut b = BatchMeans::default();
        let dt = 1e-3;
        for n in 0..10_000 {
            let t = (n as f64 + 0.5) * dt;
            let fast = if n % 2 == 0 { 3.0 } else { -3.0 };
            b.push((2.0 * std::f64::consts::PI * 2.0 * t).sin() + fast, dt);
        }
        let slow_std = 1.0 / 2f64.sqrt();
        assert!((b.std_dev() - (slow_std.powi(2) + 9.0).sqrt()).abs() < 1e-3);
        let binned = b.binned(0.01);
        assert_eq!(binned.samples.len(), 1000);
        assert!((binned.duration() - b.duration()).abs() < 1e-9);
        assert!((binned.mean() - b.mean()).abs() < 1e-12);
        // A 10-ms box filter damps 2 Hz by sinc(0.02 pi) = 0.99934.
        assert!(
            (binned.std_dev() - slow_std).abs() < 2e-3,
            "{}",
            binned.std_dev()
        );
        // Samples straddling the window ends (3 ms into 10 ms windows).
        let mut c = BatchMeans::default();
        for n in 0..10 {
            c.push(n as f64, 3e-3);
        }
        let d = c.binned(0.01);
        assert_eq!(d.samples.len(), 3);
        assert!(
            (d.samples[0].0 - (0.0 + 1.0 + 2.0 + 3.0 * (1.0 / 3.0)) * 3e-3 / 0.01).abs() < 1e-9
        );
        assert!((d.duration() - 0.03).abs() < 1e-12);
        assert_eq!(c.binned(f64::NAN).samples.len(), 10);
    }

    #[test]
    fn batch_means_of_independent_batches() {
        let mut b = BatchMeans::default();
        // Four batches of 1 s with means 1, 2, 3, 4: mean 2.5, SE = std(1..4)/2.
        for v in [1.0, 2.0, 3.0, 4.0] {
            for _ in 0..10 {
                b.push(v, 0.1);
            }
        }
        let (m, e) = b.mean_and_error(4);
        assert!((m - 2.5).abs() < 1e-12);
        let sd = (((1.5f64).powi(2) * 2.0 + 0.25 * 2.0) / 3.0).sqrt();
        assert!((e - sd / 2.0).abs() < 1e-9, "{e} vs {}", sd / 2.0);
    }
}
