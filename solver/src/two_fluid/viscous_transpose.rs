//! The transpose part of the viscous stress, div(mu (grad U)^T), as an
//! explicit (lagged) source of the face momentum equations.
//!
//! physics.md 1.1 writes the solids stress as
//! tau_s = mu_s (grad U_s + grad U_s^T - 2/3 div U_s I) + lam_s div U_s I
//! (and the gas's likewise with mu_g). [`super::momentum`] treats the
//! Laplacian part div(mu grad U) implicitly and the isotropic part
//! grad((lam - 2/3 mu) div U) explicitly; this module adds the rest,
//! integrated over each face's control volume with the same areas and the
//! same corner viscosities as the implicit part:
//!
//! ```text
//!   x-face (i, k):  [mu du/dx]_{cw}^{ce} A_cx + [mu_c dw/dx]_{k}^{k+1} A_ns
//!   z-face (i, k):  [mu dw/dz]_{cs}^{cn} A_z  + [mu_c du/dz]_{i}^{i+1} A_ew
//! ```
//!
//! with du/dx and dw/dz at cell centres, dw/dx and du/dz at cell corners
//! (from the face velocities on either side; boundary faces carry their
//! prescribed values, so a wall or the axis, where u = 0, has du/dz = 0).
//! In r-z the areas carry the 2 pi r, which makes the r-component
//! (1/r) d/dr(r mu du/dr) + d/dz(mu dw/dr): with the implicit part and its
//! hoop term -2 mu u / r^2 that is the full divergence of 2 mu S. For uniform
//! mu on a planar grid the sum is mu grad(div U) of the discrete divergence,
//! so it vanishes for a discretely solenoidal field (tested below).

use super::mesh::Mesh;

/// The transpose-stress source of the x-face (i, k), 1 <= i < nx, integrated
/// over its control volume [N] (per metre of depth in planar), for a phase
/// with effective viscosity `mu` at cells and face velocities `u`, `w`.
pub fn x_face_source(m: &Mesh, mu: &[f64], u: &[f64], w: &[f64], i: usize, k: usize) -> f64 {
    let nz = m.nz;
    let (cw, ce) = (m.cell(i - 1, k), m.cell(i, k));
    let acx = |ii: usize| m.centre_area_x(ii, k);
    let dudx = |ii: usize| (u[m.xface(ii + 1, k)] - u[m.xface(ii, k)]) / m.dx[ii];
    let normal = mu[ce] * dudx(i) * acx(i) - mu[cw] * dudx(i - 1) * acx(i - 1);
    // Corner at z-face level kk: the viscosity as the implicit part's
    // (four cells inside, the two of row k on the boundary).
    let corner = |kk: usize| {
        let mc = if kk > 0 && kk < nz {
            let (below, above) = (kk - 1, kk);
            0.25 * (mu[m.cell(i - 1, below)]
                + mu[m.cell(i, below)]
                + mu[m.cell(i - 1, above)]
                + mu[m.cell(i, above)])
        } else {
            0.5 * (mu[cw] + mu[ce])
        };
        mc * (w[m.zface(i, kk)] - w[m.zface(i - 1, kk)]) / m.dist_x[i]
    };
    let a_ns = 0.5 * (m.area_z[i - 1] + m.area_z[i]);
    normal + (corner(k + 1) - corner(k)) * a_ns
}

/// The transpose-stress source of the interior z-face (i, k), 1 <= k < nz,
/// integrated over its control volume [N] (per metre of depth in planar).
pub fn z_face_source(m: &Mesh, mu: &[f64], u: &[f64], w: &[f64], i: usize, k: usize) -> f64 {
    let nx = m.nx;
    let (cs, cn) = (m.cell(i, k - 1), m.cell(i, k));
    let dwdz = |kk: usize| (w[m.zface(i, kk + 1)] - w[m.zface(i, kk)]) / m.dz[kk];
    let normal = (mu[cn] * dwdz(k) - mu[cs] * dwdz(k - 1)) * m.area_z[i];
    // Corner at x-face ii, with the implicit part's viscosity and area: the
    // mean of the rows' pairs inside, the adjacent pair on the boundary.
    let pair = |ii: usize| 0.5 * (mu[m.cell(ii, k - 1)] + mu[m.cell(ii, k)]);
    let corner = |ii: usize| {
        let mc = if ii > 0 && ii < nx {
            0.5 * (pair(ii - 1) + pair(ii))
        } else if ii == 0 {
            pair(0)
        } else {
            pair(nx - 1)
        };
        let area = 0.5 * (m.area_x[m.xface(ii, k - 1)] + m.area_x[m.xface(ii, k)]);
        mc * (u[m.xface(ii, k)] - u[m.xface(ii, k - 1)]) / m.dist_z[k] * area
    };
    normal + corner(i + 1) - corner(i)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Boundaries, Geometry, Grid};

    /// Face velocities of a closed box from a corner stream function psi
    /// (zero on the boundary): u = dpsi/dz, w = -dpsi/dx, discretely
    /// solenoidal in every cell.
    fn solenoidal(m: &Mesh, psi: impl Fn(f64, f64) -> f64) -> (Vec<f64>, Vec<f64>) {
        let (nx, nz) = (m.nx, m.nz);
        let mut zf = vec![0.0; nz + 1];
        for k in 0..nz {
            zf[k + 1] = zf[k] + m.dz[k];
        }
        let corner = |i: usize, k: usize| psi(m.xf[i], zf[k]);
        let mut u = vec![0.0; m.n_xfaces()];
        let mut w = vec![0.0; m.n_zfaces()];
        for k in 0..nz {
            for i in 0..=nx {
                u[m.xface(i, k)] = (corner(i, k + 1) - corner(i, k)) / m.dz[k];
            }
        }
        for k in 0..=nz {
            for i in 0..nx {
                w[m.zface(i, k)] = -(corner(i + 1, k) - corner(i, k)) / m.dx[i];
            }
        }
        (u, w)
    }

    fn mesh(nx: usize, nz: usize) -> Mesh {
        let grid =
            Grid::uniform(Geometry::Planar, nx, nz, 0.3, 0.2, Boundaries::closed_box()).unwrap();
        Mesh::new(&grid)
    }

    #[test]
    fn uniform_viscosity_and_a_solenoidal_field_give_no_transpose_stress() {
        let m = mesh(9, 7);
        let (u, w) = solenoidal(&m, |x, z| {
            let s = (x * (0.3 - x) * z * (0.2 - z)).powi(2);
            s * (1.0 + 3.0 * x + 5.0 * z * x)
        });
        let mu = vec![0.7; m.n_cells()];
        let scale = u.iter().chain(&w).fold(0.0f64, |a, v| a.max(v.abs())) * 0.7;
        assert!(scale > 0.0);
        for k in 0..m.nz {
            for i in 1..m.nx {
                let s = x_face_source(&m, &mu, &u, &w, i, k);
                assert!(s.abs() < 1e-13 * scale, "x-face ({i}, {k}): {s:e}");
            }
        }
        for k in 1..m.nz {
            for i in 0..m.nx {
                let s = z_face_source(&m, &mu, &u, &w, i, k);
                assert!(s.abs() < 1e-13 * scale, "z-face ({i}, {k}): {s:e}");
            }
        }
    }

    /// A linear shear u = 0, w = G x with viscosity mu(x) = mu0 + mu1 x:
    /// div(mu grad U^T) has x-component d/dz(mu dw/dx) = 0 and z-component
    /// d/dx(mu du/dz) = 0, while for u = G z, w = 0 the x-component is
    /// d/dx(mu du/dx) + d/dz(mu dw/dx) = 0 and the z-component
    /// d/dx(mu du/dz) = mu1 G: the discrete source matches mu1 G V exactly
    /// (linear fields, second-order stencils) away from the walls.
    #[test]
    fn a_shear_across_a_viscosity_gradient_gives_its_exact_source() {
        let m = mesh(10, 8);
        let (mu0, mu1, g) = (0.2, 3.0, 1.5);
        let mu: Vec<f64> = (0..m.n_cells())
            .map(|c| mu0 + mu1 * m.xc[c % m.nx])
            .collect();
        let mut zc = vec![0.0; m.nz];
        let mut z = 0.0;
        for k in 0..m.nz {
            zc[k] = z + 0.5 * m.dz[k];
            z += m.dz[k];
        }
        // u = G z on the x-faces, w = 0.
        let mut u = vec![0.0; m.n_xfaces()];
        for k in 0..m.nz {
            for i in 0..=m.nx {
                u[m.xface(i, k)] = g * zc[k];
            }
        }
        let w = vec![0.0; m.n_zfaces()];
        for k in 1..m.nz {
            for i in 1..m.nx - 1 {
                let v = m.volume_w[m.zface(i, k)];
                let s = z_face_source(&m, &mu, &u, &w, i, k);
                assert!(
                    (s - mu1 * g * v).abs() < 1e-12 * mu1 * g * v,
                    "z-face ({i}, {k}): {s:e} vs {:e}",
                    mu1 * g * v
                );
            }
        }
        for k in 1..m.nz - 1 {
            for i in 1..m.nx {
                let s = x_face_source(&m, &mu, &u, &w, i, k);
                assert!(s.abs() < 1e-12, "x-face ({i}, {k}): {s:e}");
            }
        }
    }
}
