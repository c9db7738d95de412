//! The four lab powders (cases.md "Materials").

use crate::glass;

/// One powder of the lab pilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Powder {
    /// Short name used in the CSVs and scenes.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Median diameter d50 [m].
    pub d50: f64,
    /// Sauter mean diameter d32 [m].
    pub d_sauter: f64,
    /// Span of the size distribution (d90 - d10) / d50 [-].
    pub span: f64,
    /// Particle density rho_s [kg/m^3].
    pub density: f64,
    /// Geldart group.
    pub geldart: &'static str,
    /// Measured specific surface S_p [1/m].
    pub specific_surface: f64,
}

/// Small glass beads.
pub const SGB: Powder = Powder {
    name: "SGB",
    description: "small glass beads",
    d50: 83e-6,
    d_sauter: 81e-6,
    span: 0.55,
    density: glass::DENSITY,
    geldart: "A/B border",
    specific_surface: 73958.0,
};

/// Medium glass beads (scenes A and F).
pub const MGB: Powder = Powder {
    name: "MGB",
    description: "medium glass beads",
    d50: 267e-6,
    d_sauter: 264e-6,
    span: 0.43,
    density: glass::DENSITY,
    geldart: "B",
    specific_surface: 22950.0,
};

/// Coarse glass beads.
pub const CGB: Powder = Powder {
    name: "CGB",
    description: "coarse glass beads",
    d50: 554e-6,
    d_sauter: 545e-6,
    span: 0.49,
    density: glass::DENSITY,
    geldart: "B",
    specific_surface: 11120.0,
};

/// Ceramic beads.
pub const CB: Powder = Powder {
    name: "CB",
    description: "ceramic beads (ZrO2 ~70 %, SiO2 ~30 %)",
    d50: 100e-6,
    d_sauter: 99e-6,
    span: 0.48,
    density: 3826.5,
    geldart: "B",
    specific_surface: 60849.0,
};

/// SGB, MGB, CGB, CB.
pub const POWDERS: [Powder; 4] = [SGB, MGB, CGB, CB];

/// The powder called `name` (exact match), if known.
pub fn powder(name: &str) -> Option<&'static Powder> {
    POWDERS.iter().find(|p| p.name == name)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_each_powder_by_name_and_no_other() {
        for p in &POWDERS {
            assert_eq!(powder(p.name), Some(p));
        }
        assert_eq!(powder("mgb"), None);
        assert_eq!(powder("XYZ"), None);
    }

    #[test]
    fn values_of_cases_md() {
        assert_eq!(MGB.d_sauter, 264e-6);
        assert_eq!(MGB.density, 2476.1);
        assert_eq!(CB.density, 3826.5);
        assert_eq!(SGB.specific_surface, 73958.0);
    }
}
