//! The lab powders (cases.md, materials table).

/// One powder of the lab pilot.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Short name used in the CSVs.
    pub name: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Median diameter d50 [m].
    pub d50_m: f64,
    /// Sauter mean diameter d32 [m].
    pub d_sauter_m: f64,
    /// Particle density rho_s [kg/m^3].
    pub density_kg_per_m3: f64,
}

/// SGB, MGB, CGB, CB (cases.md).
pub const MATERIALS: [Material; 4] = [
    Material {
        name: "SGB",
        description: "small glass beads",
        d50_m: 83e-6,
        d_sauter_m: 81e-6,
        density_kg_per_m3: 2476.1,
    },
    Material {
        name: "MGB",
        description: "medium glass beads",
        d50_m: 267e-6,
        d_sauter_m: 264e-6,
        density_kg_per_m3: 2476.1,
    },
    Material {
        name: "CGB",
        description: "coarse glass beads",
        d50_m: 554e-6,
        d_sauter_m: 545e-6,
        density_kg_per_m3: 2476.1,
    },
    Material {
        name: "CB",
        description: "ceramic beads (ZrO2 ~70 %, SiO2 ~30 %)",
        d50_m: 100e-6,
        d_sauter_m: 99e-6,
        density_kg_per_m3: 3826.5,
    },
];

/// The material called `name` (exact match), if known.
pub fn material(name: &str) -> Option<&'static Material> {
    MATERIALS.iter().find(|m| m.name == name)
}

/// Column inner diameter D [m] (cases.md, facility).
pub const COLUMN_DIAMETER_M: f64 = 0.1;
/// Powder mass in every experiment [kg] (cases.md, facility).
pub const BED_MASS_KG: f64 = 2.0;
