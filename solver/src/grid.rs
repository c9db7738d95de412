//! Structured 2-D grids, planar (x-z) or axisymmetric (r-z), with their metric.
//!
//! The grid is defined by its face coordinates along each axis, so uniform and
//! stretched spacing are the same thing. Cell volumes and face areas carry the
//! metric: in planar geometry they are per unit depth (m^2 and m), in
//! axisymmetric geometry they are for the full revolution (2 pi), in m^3 and m^2.

use crate::boundary::{Boundaries, BoundaryKind, Side};
use crate::error::SolverError;
use std::f64::consts::PI;

/// Coordinate system of a 2-D grid.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Geometry {
    /// Cartesian x (horizontal) and z (vertical), per unit depth in y.
    Planar,
    /// Cylindrical r (radial, x-index) and z, axisymmetric, full revolution.
    Axisymmetric,
}

/// A structured grid of `nx * nz` cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    geometry: Geometry,
    /// Face coordinates along x (or r) [m], length nx + 1, strictly increasing.
    x_faces: Vec<f64>,
    /// Face coordinates along z [m], length nz + 1, strictly increasing.
    z_faces: Vec<f64>,
    boundaries: Boundaries,
}

fn check_faces(name: &str, faces: &[f64]) -> Result<(), SolverError> {
    if faces.len() < 2 {
        return Err(SolverError::InvalidGrid(format!(
            "{name} needs at least one cell (two face coordinates), got {}",
            faces.len()
        )));
    }
    if let Some(bad) = faces.iter().find(|v| !v.is_finite()) {
        return Err(SolverError::InvalidGrid(format!(
            "{name} face coordinate {bad} is not finite"
        )));
    }
    for (j, w) in faces.windows(2).enumerate() {
        if w[1] <= w[0] {
            return Err(SolverError::InvalidGrid(format!(
                "{name} face coordinates must strictly increase: face {} = {} >= face {} = {}",
                j,
                w[0],
                j + 1,
                w[1]
            )));
        }
    }
    Ok(())
}

impl Grid {
    /// A uniform grid of `nx * nz` cells covering `[x0, x0 + lx] x [0, lz]`
    /// (`x0 = 0`; for an axisymmetric grid the x axis is r from the axis).
    ///
    /// Lengths in m. Errors on zero cells or non-positive / non-finite lengths.
    pub fn uniform(
        geometry: Geometry,
        nx: usize,
        nz: usize,
        lx: f64,
        lz: f64,
        boundaries: Boundaries,
    ) -> Result<Self, SolverError> {
        if nx == 0 || nz == 0 {
            return Err(SolverError::InvalidGrid(format!(
                "cell counts must be positive, got nx = {nx}, nz = {nz}"
            )));
        }
        if !(lx.is_finite() && lx > 0.0 && lz.is_finite() && lz > 0.0) {
            return Err(SolverError::InvalidGrid(format!(
                "domain lengths must be positive and finite, got lx = {lx} m, lz = {lz} m"
            )));
        }
        let x_faces = (0..=nx).map(|i| lx * i as f64 / nx as f64).collect();
        let z_faces = (0..=nz).map(|k| lz * k as f64 / nz as f64).collect();
        Self::from_faces(geometry, x_faces, z_faces, boundaries)
    }

    /// A grid from explicit (possibly stretched) face coordinates [m].
    ///
    /// An axisymmetric grid must have r >= 0; a west side at r = 0 must be
    /// [`BoundaryKind::Axis`], and `Axis` is only allowed there.
    pub fn from_faces(
        geometry: Geometry,
        x_faces: Vec<f64>,
        z_faces: Vec<f64>,
        boundaries: Boundaries,
    ) -> Result<Self, SolverError> {
        check_faces("x", &x_faces)?;
        check_faces("z", &z_faces)?;
        for side in [Side::East, Side::South, Side::North] {
            if boundaries.get(side) == BoundaryKind::Axis {
                return Err(SolverError::InvalidBoundary(format!(
                    "{side:?} side cannot be an axis: only the west side of an axisymmetric grid can"
                )));
            }
        }
        match geometry {
            Geometry::Planar => {
                if boundaries.west == BoundaryKind::Axis {
                    return Err(SolverError::InvalidBoundary(
                        "a planar grid has no axis; use Symmetry for a mirror plane".into(),
                    ));
                }
            }
            Geometry::Axisymmetric => {
                if x_faces[0] < 0.0 {
                    return Err(SolverError::InvalidGrid(format!(
                        "axisymmetric grid needs r >= 0, first r face is {}",
                        x_faces[0]
                    )));
                }
                let on_axis = x_faces[0] == 0.0;
                if on_axis != (boundaries.west == BoundaryKind::Axis) {
                    return Err(SolverError::InvalidBoundary(format!(
                        "axisymmetric grid: the west side is {} but its kind is {:?} (use Axis exactly when r0 = 0)",
                        if on_axis { "on the axis r = 0" } else { "off the axis" },
                        boundaries.west
                    )));
                }
            }
        }
        Ok(Self {
            geometry,
            x_faces,
            z_faces,
            boundaries,
        })
    }

    /// A geometrically stretched face distribution on `[0, length]` with `n`
    /// cells, each cell `ratio` times the previous one (ratio > 0; 1 is uniform).
    pub fn stretched_faces(n: usize, length: f64, ratio: f64) -> Result<Vec<f64>, SolverError> {
        if n == 0 || !(length.is_finite() && length > 0.0) || !(ratio.is_finite() && ratio > 0.0) {
            return Err(SolverError::InvalidGrid(format!(
                "stretched faces need n > 0, length > 0, ratio > 0; got n = {n}, length = {length}, ratio = {ratio}"
            )));
        }
        let mut widths: Vec<f64> = (0..n).map(|j| ratio.powi(j as i32)).collect();
        let total: f64 = widths.iter().sum();
        widths.iter_mut().for_each(|w| *w *= length / total);
        let mut faces = Vec::with_capacity(n + 1);
        let mut x = 0.0;
        faces.push(0.0);
        for w in &widths[..n - 1] {
            x += w;
            faces.push(x);
        }
        faces.push(length);
        Ok(faces)
    }

    /// Coordinate system.
    pub fn geometry(&self) -> Geometry {
        self.geometry
    }
    /// Boundary kinds per side.
    pub fn boundaries(&self) -> &Boundaries {
        &self.boundaries
    }
    /// Number of cells along x (r).
    pub fn nx(&self) -> usize {
        self.x_faces.len() - 1
    }
    /// Number of cells along z.
    pub fn nz(&self) -> usize {
        self.z_faces.len() - 1
    }
    /// Total number of cells.
    pub fn n_cells(&self) -> usize {
        self.nx() * self.nz()
    }
    /// Row-major cell index of cell `(i, k)`.
    #[inline]
    pub fn idx(&self, i: usize, k: usize) -> usize {
        k * self.nx() + i
    }
    /// Face coordinates along x (r) [m].
    pub fn x_faces(&self) -> &[f64] {
        &self.x_faces
    }
    /// Face coordinates along z [m].
    pub fn z_faces(&self) -> &[f64] {
        &self.z_faces
    }
    /// Cell-centre x (r) of column `i` [m].
    #[inline]
    pub fn xc(&self, i: usize) -> f64 {
        0.5 * (self.x_faces[i] + self.x_faces[i + 1])
    }
    /// Cell-centre z of row `k` [m].
    #[inline]
    pub fn zc(&self, k: usize) -> f64 {
        0.5 * (self.z_faces[k] + self.z_faces[k + 1])
    }
    /// Cell width along x (r) of column `i` [m].
    #[inline]
    pub fn dx(&self, i: usize) -> f64 {
        self.x_faces[i + 1] - self.x_faces[i]
    }
    /// Cell height of row `k` [m].
    #[inline]
    pub fn dz(&self, k: usize) -> f64 {
        self.z_faces[k + 1] - self.z_faces[k]
    }
    /// Domain width along x (r) [m].
    pub fn lx(&self) -> f64 {
        self.x_faces[self.nx()] - self.x_faces[0]
    }
    /// Domain height [m].
    pub fn lz(&self) -> f64 {
        self.z_faces[self.nz()] - self.z_faces[0]
    }

    /// Area of the z-normal face (horizontal extent) of column `i`:
    /// planar dx [m per m depth], axisymmetric pi (r_e^2 - r_w^2) [m^2].
    #[inline]
    pub fn z_face_area(&self, i: usize) -> f64 {
        match self.geometry {
            Geometry::Planar => self.dx(i),
            Geometry::Axisymmetric => PI * (self.x_faces[i + 1].powi(2) - self.x_faces[i].powi(2)),
        }
    }

    /// Area of the x-normal face at x-face index `i` (0..=nx) in row `k`:
    /// planar dz [m per m depth], axisymmetric 2 pi r_i dz [m^2] (zero on the axis).
    #[inline]
    pub fn x_face_area(&self, i: usize, k: usize) -> f64 {
        match self.geometry {
            Geometry::Planar => self.dz(k),
            Geometry::Axisymmetric => 2.0 * PI * self.x_faces[i] * self.dz(k),
        }
    }

    /// Volume of cell `(i, k)`: planar dx dz [m^2 per m depth], axisymmetric
    /// pi (r_e^2 - r_w^2) dz [m^3].
    #[inline]
    pub fn cell_volume(&self, i: usize, k: usize) -> f64 {
        self.z_face_area(i) * self.dz(k)
    }

    /// Sum of all cell volumes (the domain volume in the grid's metric).
    pub fn total_volume(&self) -> f64 {
        let mut v = 0.0;
        for k in 0..self.nz() {
            for i in 0..self.nx() {
                v += self.cell_volume(i, k);
            }
        }
        v
    }

    /// Distance between the centres of columns `i - 1` and `i` (1 <= i < nx),
    /// or from the centre of the boundary column to its face (i = 0 or nx) [m].
    #[inline]
    pub fn x_face_distance(&self, i: usize) -> f64 {
        let nx = self.nx();
        if i == 0 {
            self.xc(0) - self.x_faces[0]
        } else if i == nx {
            self.x_faces[nx] - self.xc(nx - 1)
        } else {
            self.xc(i) - self.xc(i - 1)
        }
    }

    /// Distance between the centres of rows `k - 1` and `k`, or centre-to-face at
    /// the bottom (k = 0) and top (k = nz) [m].
    #[inline]
    pub fn z_face_distance(&self, k: usize) -> f64 {
        let nz = self.nz();
        if k == 0 {
            self.zc(0) - self.z_faces[0]
        } else if k == nz {
            self.z_faces[nz] - self.zc(nz - 1)
        } else {
            self.zc(k) - self.zc(k - 1)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn planar_volume_is_area() {
        let g = Grid::uniform(Geometry::Planar, 7, 5, 0.3, 0.2, Boundaries::closed_box()).unwrap();
        assert!((g.total_volume() - 0.06).abs() < 1e-15);
    }

    #[test]
    fn axisymmetric_volume_is_cylinder_and_divergence_theorem_holds() {
        let r = 0.05;
        let h = 0.5;
        let g = Grid::uniform(
            Geometry::Axisymmetric,
            9,
            11,
            r,
            h,
            Boundaries::axisymmetric_column(),
        )
        .unwrap();
        let exact = PI * r * r * h;
        assert!((g.total_volume() - exact).abs() < 1e-14 * exact);
        // Outer lateral area = 2 pi R H.
        let lateral: f64 = (0..g.nz()).map(|k| g.x_face_area(g.nx(), k)).sum();
        assert!((lateral - 2.0 * PI * r * h).abs() < 1e-14);
        // Axis face has zero area.
        assert_eq!(g.x_face_area(0, 3), 0.0);
    }

    #[test]
    fn stretched_faces_cover_length_and_ratio() {
        let f = Grid::stretched_faces(10, 2.0, 1.1).unwrap();
        assert_eq!(f.len(), 11);
        assert_eq!(f[10], 2.0);
        let w0 = f[1] - f[0];
        let w1 = f[2] - f[1];
        assert!((w1 / w0 - 1.1).abs() < 1e-12);
    }

    #[test]
    fn bad_grids_are_errors() {
        let b = Boundaries::closed_box();
        assert!(matches!(
            Grid::uniform(Geometry::Planar, 0, 5, 1.0, 1.0, b),
            Err(e) if e.to_string().contains("invalid grid: cell counts must be")
        ));
        assert!(matches!(
            Grid::uniform(Geometry::Planar, 5, 5, -1.0, 1.0, b),
            Err(e) if e.to_string().contains("invalid grid: domain lengths must be")
        ));
        assert!(matches!(
            Grid::uniform(Geometry::Planar, 5, 5, f64::NAN, 1.0, b),
            Err(e) if e.to_string().contains("invalid grid: domain lengths must be")
        ));
        assert!(matches!(
            Grid::from_faces(Geometry::Planar, vec![0.0, 1.0, 0.5], vec![0.0, 1.0], b),
            Err(e) if e.to_string().contains("invalid grid: x face coordinates must")
        ));
        // Axisymmetric with a wall at r = 0 is inconsistent.
        assert!(matches!(
            Grid::uniform(Geometry::Axisymmetric, 4, 4, 1.0, 1.0, b),
            Err(e) if e.to_string().contains("invalid boundary condition: axisymmetric grid: the west side is on the axis")
        ));
        assert!(matches!(
            Grid::stretched_faces(4, 1.0, 0.0),
            Err(e) if e.to_string().contains("invalid grid: stretched faces need")
        ));
    }
}
