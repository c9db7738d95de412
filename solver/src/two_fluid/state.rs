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
        alpha.push(vec![0.0; n_cells]);
        alpha.extend(alpha_s.iter().cloned());
        let mut state = Self {
            alpha,
            u: vec![vec![0.0; n_xfaces]; n_phases],
            w: vec![vec![0.0; n_zfaces]; n_phases],
            pressure: vec![0.0; n_cells],
            theta: theta.to_vec(),
        };
        state.update_gas_fraction();
        state
    }

    /// Number of phases (gas + solids).
    pub fn n_phases(&self) -> usize {
        self.alpha.len()
    }

    /// Recomputes a_g = 1 - sum_s a_s in every cell.
    pub fn update_gas_fraction(&mut self) {
        let (gas, solids) = self.alpha.split_at_mut(1);
        let gas = &mut gas[0];
        let Some((first, rest)) = solids.split_first() else {
            gas.iter_mut().for_each(|g| *g = 1.0);
            return;
        };
        // Phase by phase, each a pass over contiguous arrays: the sum
        // a_1 + a_2 + ... in phase order, then 1 - sum.
        gas.copy_from_slice(first);
        for a in rest {
            for (g, a) in gas.iter_mut().zip(a) {
                *g += a;
            }
        }
        for g in gas.iter_mut() {
            *g = 1.0 - *g;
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The phase-by-phase passes give, to the bit, 1 minus the phase sum
    /// taken cell by cell in phase order, for 0 to 3 solid phases
    /// (signed zeros, subnormal traces and round-off-prone values included).
    #[test]
    fn gas_fraction_is_one_minus_the_phase_sum_to_the_bit() {
        let values = [0.0, -0.0, 1e-310, 0.1, 0.2, 0.3, 1.0 / 3.0, 0.57, 0.6];
        let n = values.len() * values.len();
        for n_s in 0..=3 {
            let alpha_s: Vec<Vec<f64>> = (0..n_s)
                .map(|s| {
                    (0..n)
                        .map(|c| values[(c * (s + 1) + s) % values.len()] / (s + 1) as f64)
                        .collect()
                })
                .collect();
            let state = FlowState::at_rest(n, 0, 0, &alpha_s, &[]);
            for c in 0..n {
                let sum: f64 = alpha_s.iter().map(|a| a[c]).sum();
                assert_eq!(
                    state.alpha[0][c].to_bits(),
                    (1.0 - sum).to_bits(),
                    "{n_s} solids, cell {c}"
                );
            }
        }
    }
}
