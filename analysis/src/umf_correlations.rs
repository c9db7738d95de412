//! Minimum fluidization velocity correlations (physics.md 1.8).
//!
//! ```text
//! Ar    = rho_g (rho_s - rho_g) d^3 g / mu_g^2
//! Re_mf = sqrt(33.7^2 + 0.0408 Ar) - 33.7     (Wen & Yu)
//! Re_mf = sqrt(31.6^2 + 0.0425 Ar) - 31.6     (Thonglimp)
//! U_mf  = Re_mf mu_g / (rho_g d)
//! ```

use materials::GRAVITY;

/// Archimedes number Ar [-] for particle diameter `d_m` [m], densities [kg/m^3] and gas
/// viscosity [Pa s] (physics.md 1.8).
pub fn archimedes_number(rho_g: f64, rho_s: f64, d_m: f64, mu_g: f64) -> f64 {
    rho_g * (rho_s - rho_g) * d_m.powi(3) * GRAVITY / (mu_g * mu_g)
}

/// Which Re_mf(Ar) correlation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UmfCorrelation {
    /// Wen & Yu (1966): C1 = 33.7, C2 = 0.0408.
    WenYu,
    /// Thonglimp et al. (1984): C1 = 31.6, C2 = 0.0425.
    Thonglimp,
}

impl UmfCorrelation {
    /// The constants (C1, C2) of Re_mf = sqrt(C1^2 + C2 Ar) - C1.
    pub fn constants(self) -> (f64, f64) {
        match self {
            UmfCorrelation::WenYu => (33.7, 0.0408),
            UmfCorrelation::Thonglimp => (31.6, 0.0425),
        }
    }

    /// Name for tables.
    pub fn name(self) -> &'static str {
        match self {
            UmfCorrelation::WenYu => "Wen-Yu",
            UmfCorrelation::Thonglimp => "Thonglimp",
        }
    }

    /// Re_mf [-] at Archimedes number `ar`. Written as C2 Ar / (sqrt(C1^2 + C2 Ar) + C1),
    /// algebraically equal to sqrt(C1^2 + C2 Ar) - C1 but free of cancellation at small Ar.
    pub fn reynolds_mf(self, ar: f64) -> f64 {
        let (c1, c2) = self.constants();
        c2 * ar / ((c1 * c1 + c2 * ar).sqrt() + c1)
    }

    /// U_mf [m/s] for gas density [kg/m^3], solid density [kg/m^3], diameter [m] and gas
    /// viscosity [Pa s].
    pub fn u_mf(self, rho_g: f64, rho_s: f64, d_m: f64, mu_g: f64) -> f64 {
        let re = self.reynolds_mf(archimedes_number(rho_g, rho_s, d_m, mu_g));
        re * mu_g / (rho_g * d_m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mgb_by_hand() {
        // MGB, d32 264 um, rho_s 2476.1, air 1.18 / 1.8e-5, computed by hand:
        // Ar = 1.18 * 2474.92 * (264e-6)^3 * 9.81 / (1.8e-5)^2 = 1626.97
        let ar = archimedes_number(1.18, 2476.1, 264e-6, 1.8e-5);
        let by_hand = 1.18 * 2474.92 * 264e-6_f64.powi(3) * 9.81 / 3.24e-10;
        assert!((ar - by_hand).abs() < 1e-9 * by_hand);
        assert!((ar - 1626.97).abs() < 0.01, "{ar}");
        // Wen-Yu: sqrt(1135.69 + 0.0408 Ar) - 33.7; Thonglimp: sqrt(998.56 + 0.0425 Ar) - 31.6.
        let re_wy = (33.7f64 * 33.7 + 0.0408 * ar).sqrt() - 33.7;
        let re_th = (31.6f64 * 31.6 + 0.0425 * ar).sqrt() - 31.6;
        assert!((UmfCorrelation::WenYu.reynolds_mf(ar) - re_wy).abs() < 1e-12);
        assert!((UmfCorrelation::Thonglimp.reynolds_mf(ar) - re_th).abs() < 1e-12);
        // U_mf = Re mu / (rho d): 0.97089 * 1.8e-5 / (1.18 * 264e-6) = 0.056099 m/s;
        // Thonglimp: Re 1.07577, U_mf 0.062159 m/s.
        let u = UmfCorrelation::WenYu.u_mf(1.18, 2476.1, 264e-6, 1.8e-5);
        assert!((u - re_wy * 1.8e-5 / (1.18 * 264e-6)).abs() < 1e-14);
        assert!((u - 0.056099).abs() < 1e-6, "{u}");
        let u = UmfCorrelation::Thonglimp.u_mf(1.18, 2476.1, 264e-6, 1.8e-5);
        assert!((u - 0.062159).abs() < 1e-6, "{u}");
    }

    #[test]
    fn limits() {
        // Small Ar: Re_mf -> C2 Ar / (2 C1) (Carman-Kozeny-like regime); large Ar:
        // Re_mf -> sqrt(C2 Ar).
        for c in [UmfCorrelation::WenYu, UmfCorrelation::Thonglimp] {
            let (c1, c2) = c.constants();
            let ar = 1e-6;
            assert!((c.reynolds_mf(ar) / (c2 * ar / (2.0 * c1)) - 1.0).abs() < 1e-9);
            let ar = 1e18;
            assert!((c.reynolds_mf(ar) / (c2 * ar).sqrt() - 1.0).abs() < 1e-5);
        }
    }
}
