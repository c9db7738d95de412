//! Pressure-correction-like operators for tests and benchmarks: the face
//! coefficients of a bubbling fluidized bed (issue 9, item 3), seeded and
//! reproducible.
//!
//! The pressure correction of a two-fluid solver solves
//! `-div(sum_k alpha_k d_k grad p') = mass imbalance`, with `d_k` the
//! velocity-correction coefficient of phase `k` (about `1 / (drag + rho / dt)`).
//! In the packed bed the interphase drag is large, so the face coefficient
//! `sum_k alpha_k d_k` is orders of magnitude smaller there than in a bubble or
//! the freeboard. This module does not model the drag law; it reproduces the
//! shape of the resulting coefficient field:
//!
//! - solids fraction `alpha_s`: `alpha_bed` (0.6) below `bed_height`,
//!   0 above it (freeboard), and `alpha_bubble` (0.05) inside circular bubbles
//!   whose diameters are drawn uniformly from `bubble_diameter` (1 to 2 cm),
//!   placed at random (seeded SplitMix64) inside the bed until they cover
//!   `bubble_fraction` of its area (overlaps allowed: bubbles coalesce);
//! - cell coefficient `c(alpha_s) = contrast^((alpha_bubble - alpha_s) / (alpha_bed - alpha_bubble))`,
//!   capped at 1: 1 in bubbles and freeboard, `1 / contrast` in the dense bed,
//!   log-linear between (a stand-in for `sum_k alpha_k d_k` with a drag that
//!   grows exponentially with `alpha_s`);
//! - face coefficients: harmonic averages of the cell values
//!   ([`harmonic_face_coefficients`]), so neighbouring faces differ by up to
//!   `contrast` across a bubble or bed surface.
//!
//! Positions are physical (metres), so the same seed gives the same bed on
//! every grid of the same domain: convergence can be compared across `n`.

use crate::boundary::Boundaries;
use crate::error::SolverError;
use crate::field::Field;
use crate::grid::{Geometry, Grid};
use crate::operators::{harmonic_face_coefficients, DiffusionOperator, ScalarBc, SideBc};
use crate::random::SplitMix64;

/// A seeded bubbling-bed coefficient field (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct BubblingBed {
    /// Height of the bed surface above the bottom of the grid [m].
    pub bed_height: f64,
    /// Solids fraction of the dense bed [-].
    pub alpha_bed: f64,
    /// Solids fraction inside a bubble [-].
    pub alpha_bubble: f64,
    /// Range of bubble diameters [m].
    pub bubble_diameter: (f64, f64),
    /// Fraction of the bed area covered by bubbles (before overlaps) [-].
    pub bubble_fraction: f64,
    /// Coefficient ratio bubble / dense bed [-] (1e3 to 1e6 in a real bed).
    pub contrast: f64,
    /// Seed of the bubble positions and sizes.
    pub seed: u64,
    /// Upward shift of every bubble [m]: the same bed a moment later (the
    /// next outer iteration or time step of the CFD).
    pub rise: f64,
}

impl Default for BubblingBed {
    fn default() -> Self {
        Self {
            bed_height: 0.3,
            alpha_bed: 0.6,
            alpha_bubble: 0.05,
            bubble_diameter: (0.01, 0.02),
            bubble_fraction: 0.2,
            contrast: 1e4,
            seed: 9,
            rise: 0.0,
        }
    }
}

impl BubblingBed {
    /// The bubbles `(x, z, radius)` [m] in a domain `[x0, x1] x [z0, z1]`.
    pub fn bubbles(&self, x: (f64, f64), z: (f64, f64)) -> Vec<(f64, f64, f64)> {
        let mut rng = SplitMix64::new(self.seed);
        let top = (z.0 + self.bed_height).min(z.1);
        let bed_area = (x.1 - x.0) * (top - z.0);
        let mut covered = 0.0;
        let mut out = Vec::new();
        while covered < self.bubble_fraction * bed_area {
            let (d0, d1) = self.bubble_diameter;
            let r = 0.5 * (d0 + (d1 - d0) * rng.uniform());
            // Centres inside the bed, a radius away from its top.
            let cx = x.0 + (x.1 - x.0) * rng.uniform();
            let cz = z.0 + ((top - z.0) - r).max(0.0) * rng.uniform();
            covered += std::f64::consts::PI * r * r;
            out.push((cx, cz + self.rise, r));
        }
        out
    }

    /// Solids fraction at a point of the grid's domain.
    fn alpha_s(&self, bubbles: &[(f64, f64, f64)], z0: f64, x: f64, z: f64) -> f64 {
        if z - z0 >= self.bed_height {
            0.0
        } else if bubbles
            .iter()
            .any(|(bx, bz, r)| (x - bx).powi(2) + (z - bz).powi(2) < r * r)
        {
            self.alpha_bubble
        } else {
            self.alpha_bed
        }
    }

    /// Cell coefficient for a solids fraction.
    pub fn coefficient(&self, alpha_s: f64) -> f64 {
        let s = (self.alpha_bubble - alpha_s) / (self.alpha_bed - self.alpha_bubble);
        self.contrast.powf(s).min(1.0)
    }

    /// The cell coefficients on `grid` (cell centres decide bubble membership).
    pub fn cell_coefficients(&self, grid: &Grid) -> Field {
        let xf = grid.x_faces();
        let zf = grid.z_faces();
        let bubbles = self.bubbles((xf[0], xf[xf.len() - 1]), (zf[0], zf[zf.len() - 1]));
        Field::from_fn_cells(grid, |x, z| {
            self.coefficient(self.alpha_s(&bubbles, zf[0], x, z))
        })
    }

    /// Face coefficients `(FaceX, FaceZ)` on `grid`, as flat arrays for
    /// [`DiffusionOperator::set_face_coefficients`].
    pub fn face_coefficients(&self, grid: &Grid) -> Result<(Vec<f64>, Vec<f64>), SolverError> {
        let (kx, kz) = harmonic_face_coefficients(grid, &self.cell_coefficients(grid))?;
        Ok((kx.into_vec(), kz.into_vec()))
    }

    /// The pressure-correction operator on `grid`: these coefficients,
    /// zero gradient on every side but the top (north), which is the pressure
    /// outlet (`p' = 0`).
    pub fn operator(&self, grid: &Grid) -> Result<DiffusionOperator, SolverError> {
        let (kx, kz) = harmonic_face_coefficients(grid, &self.cell_coefficients(grid))?;
        DiffusionOperator::assemble(grid, kx, kz, outlet_bc())
    }
}

/// Row-major cell field of a rough, deterministic mass imbalance in [-1, 1)
/// per unit volume, times the cell volumes: a pressure-correction right-hand side.
pub fn mass_imbalance(grid: &Grid, seed: u64) -> Vec<f64> {
    let mut rng = SplitMix64::new(seed);
    let mut b = Vec::with_capacity(grid.n_cells());
    for k in 0..grid.nz() {
        for i in 0..grid.nx() {
            b.push((2.0 * rng.uniform() - 1.0) * grid.cell_volume(i, k));
        }
    }
    b
}

/// Zero gradient on west, east and south, `p' = 0` at the north (outlet).
pub fn outlet_bc() -> ScalarBc {
    ScalarBc {
        west: SideBc::zero_gradient(),
        east: SideBc::zero_gradient(),
        south: SideBc::zero_gradient(),
        north: SideBc::zero_value(),
    }
}

/// The 0.12 m (planar) or 0.06 m radius (r-z) x 0.5 m column with `39 m x
/// 167 m` cells, x (r) cells stretched by `1.1^(1/m)` from a wall cell of
/// aspect ratio dz/dx = 10 (the planar grid's west wall; the r-z grid's
/// outer wall, the axis west), uniform in z: `m = 1` is the pressure
/// bench's stretched grid, `m = 2, 4` its refinements (the same wall aspect
/// ratio). `m` must be at least 1.
pub fn stretched_column(m: usize, rz: bool) -> Result<Grid, SolverError> {
    if m == 0 {
        return Err(SolverError::InvalidValue(
            "stretched column refinement m must be at least 1".into(),
        ));
    }
    let ratio = 1.1f64.powf(1.0 / m as f64);
    let (nx, nz) = (39 * m, 167 * m);
    let z = Grid::stretched_faces(nz, 0.5, 1.0)?;
    if rz {
        // Small cells at the outer wall r = R: mirror the stretched faces.
        let r_max = 0.06;
        let f = Grid::stretched_faces(nx, r_max, ratio)?;
        let x: Vec<f64> = f.iter().rev().map(|v| r_max - v).collect();
        Grid::from_faces(
            Geometry::Axisymmetric,
            x,
            z,
            Boundaries::axisymmetric_column(),
        )
    } else {
        Grid::from_faces(
            Geometry::Planar,
            Grid::stretched_faces(nx, 0.12, ratio)?,
            z,
            Boundaries::column(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry};

    #[test]
    fn field_has_the_documented_shape() {
        let bed = BubblingBed::default();
        let g = Grid::uniform(Geometry::Planar, 60, 250, 0.12, 0.5, Boundaries::column()).unwrap();
        let c = bed.cell_coefficients(&g);
        let v = c.as_slice();
        let (lo, hi) = v
            .iter()
            .fold((f64::MAX, 0.0f64), |(a, b), x| (a.min(*x), b.max(*x)));
        assert_eq!(hi, 1.0);
        assert!((lo * bed.contrast - 1.0).abs() < 1e-12, "dense bed {lo}");
        // Freeboard is gas; the bed holds bubbles covering a fair part of it.
        assert!((0..60).all(|i| c.at(i, 249) == 1.0));
        let bed_cells = 60 * 150;
        let in_bubbles = (0..150)
            .flat_map(|k| (0..60).map(move |i| (i, k)))
            .filter(|&(i, k)| c.at(i, k) == 1.0)
            .count();
        let share = in_bubbles as f64 / bed_cells as f64;
        assert!(share > 0.08 && share < 0.25, "bubble share {share}");
        // Seeded: the same seed, the same field; another seed, another.
        assert_eq!(bed.cell_coefficients(&g), c);
        let other = BubblingBed {
            seed: 10,
            ..bed.clone()
        };
        assert_ne!(other.cell_coefficients(&g), c);
        for (r0, r1) in bed
            .bubbles((0.0, 0.12), (0.0, 0.5))
            .iter()
            .map(|b| (b.2, b.2))
        {
            assert!((0.005..=0.01).contains(&r0) && r1 == r0);
        }
    }
}
