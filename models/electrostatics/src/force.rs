//! The electrostatic (Lorentz) force on each solid phase (physics.md sec. 2):
//! `F_es,s = q_s alpha_s E = -q_s alpha_s grad phi` [N/m^3], added to the
//! momentum of solid s.

use crate::field::ElectricField;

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
