//! The flow state: volume fractions, face velocities, pressure and granular
//! temperature, one contiguous array per field and phase.

/// Phase index 0 is the gas; solid phase `s` (0-based) is phase `s + 1`.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowState {
    /// Volume fraction a_k per phase and cell [-]; a_g = 1 - sum a_s.
    pub alpha: Vec<Vec<f64>>,
    /// x (or r) velocity on the x-faces per phase [m/s], `(nx+1)*nz`.
    pub u: Vec<Vec<f64>>,
    /// z velocity on the z-faces per phase [m/s], `nx*(nz+1)`.
    pub w: Vec<Vec<f64>>,
    /// Gas pressure at cell centres, relative to the outlet [Pa].
    pub pressure: Vec<f64>,
    /// Granular temperature Theta per solid phase and cell [m^2/s^2].
    pub theta: Vec<Vec<f64>>,
}

impl FlowState {
    /// A state at rest with the given solids fractions and Theta.
    pub fn at_rest(
        n_cells: usize,
        n_xfaces: usize,
        n_zfaces: usize,
        alpha_s: &[Vec<f64>],
        theta: &[Vec<f64>],
    ) -> Self {
        let n_phases = alpha_s.len() + 1;
        let mut alpha = Vec::with_capacity(n_phases);
        let gas: Vec<f64> = (0..n_cells)
            .map(|c| 1.0 - alpha_s.iter().map(|a| a[c]).sum::<f64>())
            .collect();
        alpha.push(gas);
        alpha.extend(alpha_s.iter().cloned());
        Self {
            alpha,
            u: vec![vec![0.0; n_xfaces]; n_phases],
            w: vec![vec![0.0; n_zfaces]; n_phases],
            pressure: vec![0.0; n_cells],
            theta: theta.to_vec(),
        }
    }

    /// Number of phases (gas + solids).
    pub fn n_phases(&self) -> usize {
        self.alpha.len()
    }

    /// Recomputes a_g = 1 - sum_s a_s in every cell.
    pub fn update_gas_fraction(&mut self) {
        let (gas, solids) = self.alpha.split_at_mut(1);
        if let [solid] = solids {
            // One solid phase (the common case), as one vectorisable pass:
            // 1 - a_s is what the sum below gives for one phase, to the bit.
            for (g, a) in gas[0].iter_mut().zip(solid.iter()) {
                *g = 1.0 - a;
            }
            return;
        }
        for (c, g) in gas[0].iter_mut().enumerate() {
            *g = 1.0 - solids.iter().map(|a| a[c]).sum::<f64>();
        }
    }

    /// Copies every field from `other` (same sizes; no allocation).
    pub fn copy_from(&mut self, other: &FlowState) {
        for (a, b) in self.alpha.iter_mut().zip(&other.alpha) {
            a.copy_from_slice(b);
        }
        for (a, b) in self.u.iter_mut().zip(&other.u) {
            a.copy_from_slice(b);
        }
        for (a, b) in self.w.iter_mut().zip(&other.w) {
            a.copy_from_slice(b);
        }
        self.pressure.copy_from_slice(&other.pressure);
        for (a, b) in self.theta.iter_mut().zip(&other.theta) {
            a.copy_from_slice(b);
        }
    }
}
