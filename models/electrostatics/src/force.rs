//! The electrostatic (Lorentz) force on each solid phase (physics.md sec. 2):
//! `F_es,s = q_s alpha_s E = -q_s alpha_s grad phi` [N/m^3], added to the
//! momentum of solid s.

use crate::field::ElectricField;
use solver::{Field, Grid, Location};

/// Force per unit mixture volume on one solid phase, per cell [N/m^3].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PhaseForce {
    /// x (or r) component per cell [N/m^3].
    pub fx: Vec<f64>,
    /// z component per cell [N/m^3].
    pub fz: Vec<f64>,
}

/// `F_es,s = q_s alpha_s E` at cell centres for every phase, from per-phase
/// volume fractions `alpha_s` [-] and charge densities `q_s` [C/m^3 of
/// particle volume] (lengths checked by the caller).
pub fn lorentz_force<A: AsRef<[f64]>, Q: AsRef<[f64]>>(
    alpha_s: &[A],
    q_s: &[Q],
    e: &ElectricField,
) -> Vec<PhaseForce> {
    alpha_s
        .iter()
        .zip(q_s)
        .map(|(a, q)| {
            let (a, q) = (a.as_ref(), q.as_ref());
            let charge = a.iter().zip(q).map(|(a, q)| a * q);
            let (fx, fz) = charge
                .zip(e.ex.as_slice().iter().zip(e.ez.as_slice()))
                .map(|(c, (ex, ez))| (c * ex, c * ez))
                .unzip();
            PhaseForce { fx, fz }
        })
        .collect()
}

/// Force on one solid phase on faces [N/m^3]: the normal component on each
/// face, for momentum equations stored on faces (staggered velocities).
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseFaceForce {
    /// `F_x = (q_s alpha_s)_f E_x` on x-faces (FaceX) [N/m^3].
    pub fx_faces: Field,
    /// `F_z = (q_s alpha_s)_f E_z` on z-faces (FaceZ) [N/m^3].
    pub fz_faces: Field,
}

/// `F_es,s` on faces: the charge per mixture volume `q_s alpha_s` is
/// interpolated linearly in distance between the two cells of a face (exact
/// for a linear profile, also on stretched grids); a boundary face takes its
/// cell's value. `E` is the face-normal field of `e` (the discrete gradient
/// the Poisson fluxes use).
pub fn lorentz_force_on_faces<A: AsRef<[f64]>, Q: AsRef<[f64]>>(
    grid: &Grid,
    alpha_s: &[A],
    q_s: &[Q],
    e: &ElectricField,
) -> Vec<PhaseFaceForce> {
    let (nx, nz) = (grid.nx(), grid.nz());
    alpha_s
        .iter()
        .zip(q_s)
        .map(|(a, q)| {
            let c: Vec<f64> = a
                .as_ref()
                .iter()
                .zip(q.as_ref())
                .map(|(a, q)| a * q)
                .collect();
            let mut fx = Field::zeros(grid, Location::FaceX);
            let mut fz = Field::zeros(grid, Location::FaceZ);
            for k in 0..nz {
                for i in 0..=nx {
                    let cf = if i == 0 {
                        c[grid.idx(0, k)]
                    } else if i == nx {
                        c[grid.idx(nx - 1, k)]
                    } else {
                        let (dw, de) = (
                            grid.x_faces()[i] - grid.xc(i - 1),
                            grid.xc(i) - grid.x_faces()[i],
                        );
                        (de * c[grid.idx(i - 1, k)] + dw * c[grid.idx(i, k)]) / (dw + de)
                    };
                    *fx.at_mut(i, k) = cf * e.ex_faces.at(i, k);
                }
            }
            for k in 0..=nz {
                for i in 0..nx {
                    let cf = if k == 0 {
                        c[grid.idx(i, 0)]
                    } else if k == nz {
                        c[grid.idx(i, nz - 1)]
                    } else {
                        let (ds, dn) = (
                            grid.z_faces()[k] - grid.zc(k - 1),
                            grid.zc(k) - grid.z_faces()[k],
                        );
                        (dn * c[grid.idx(i, k - 1)] + ds * c[grid.idx(i, k)]) / (ds + dn)
                    };
                    *fz.at_mut(i, k) = cf * e.ez_faces.at(i, k);
                }
            }
            PhaseFaceForce {
                fx_faces: fx,
                fz_faces: fz,
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use solver::{Boundaries, Geometry};

    #[test]
    fn face_charge_is_exact_for_linear_profiles_on_stretched_grids() {
        let g = Grid::from_faces(
            Geometry::Planar,
            Grid::stretched_faces(6, 0.1, 1.3).unwrap(),
            Grid::stretched_faces(5, 0.5, 0.8).unwrap(),
            Boundaries::column(),
        )
        .unwrap();
        let n = g.n_cells();
        // Unit field on every face, so the face force is the face charge.
        let e = ElectricField {
            ex_faces: Field::constant(&g, Location::FaceX, 1.0),
            ez_faces: Field::constant(&g, Location::FaceZ, 1.0),
            ex: Field::constant(&g, Location::Cell, 1.0),
            ez: Field::constant(&g, Location::Cell, 1.0),
        };
        let alpha = vec![0.5; n];
        let mut q = vec![0.0; n];
        for k in 0..g.nz() {
            for i in 0..g.nx() {
                q[g.idx(i, k)] = 2.0 + 30.0 * g.xc(i) - 4.0 * g.zc(k);
            }
        }
        let f = &lorentz_force_on_faces(&g, &[&alpha], &[&q], &e)[0];
        for k in 0..g.nz() {
            for i in 1..g.nx() {
                let exact = 0.5 * (2.0 + 30.0 * g.x_faces()[i] - 4.0 * g.zc(k));
                assert!((f.fx_faces.at(i, k) - exact).abs() < 1e-13);
            }
        }
        for k in 1..g.nz() {
            for i in 0..g.nx() {
                let exact = 0.5 * (2.0 + 30.0 * g.xc(i) - 4.0 * g.z_faces()[k]);
                assert!((f.fz_faces.at(i, k) - exact).abs() < 1e-13);
            }
        }
        // Cell force: q alpha E.
        let fc = &lorentz_force(&[&alpha], &[&q], &e)[0];
        assert_eq!(fc.fx[7], 0.5 * q[7]);
    }
}
