//! The wall-layer trapping law, eq. 5.10 of the source (physics.md 3.6).
//!
//! A particle leaves the wall with speed v0 = e_w sqrt(3 Theta) and charge
//! q*_wall; a constant electrostatic force F stops it within one mean free path
//! lambda = 2 d_p / (3 a_p) when F lambda = m_p v0^2 / 2, i.e.
//! F = (9/4) e_w^2 Theta m_p a_p / d_p. With F = q*_wall |grad phi|_wall and the
//! slab estimate |grad phi|_wall = D a_p q_drop / (2 eps_m eps0) (a long uniformly
//! charged cylinder gives half of it), the wall layer at steady state obeys
//!
//! ```text
//!   q_drop q*_wall = C_trap 3 pi eps_m eps0 rho_p d_p^2 e_w^2 Theta / (4 D)       (slab)
//!   q_drop q*_wall = C_trap 3 pi eps_m eps0 rho_p d_p^2 e_w^2 Theta / (2 D)       (cylinder)
//! ```
//!
//! with q_drop [C/m^3 of particle volume] and q*_wall [C] of the same sign. It
//! holds only while |q*_eq| >= |q*_wall|; otherwise no wall layer forms and
//! q*_wall = q*_drop = q_drop pi d_p^3 / 6.
//!
//! Note the law has two branches that overlap in value: a small dropped charge
//! (no layer) and a large one (a layer) can give the same wall-particle charge.
//! [`TrappingBed::dropped_charge_density`] therefore takes the trapping branch
//! whenever it is valid; the round trip forward -> inverse is the identity on
//! the trapping branch, and on the no-layer branch whenever |q*_drop| > |q*_eq|
//! could not be trapped (the inverse's fallback).

use crate::collision::CondenserModel;
use crate::constants::VACUUM_PERMITTIVITY;
use crate::error::{Result, TribochargingError};
use crate::material::Particle;
use crate::validate::{finite, in_range, non_negative, nonzero, positive};
use crate::wall_flux::{equilibrium_particle_charge, EquilibriumChargeForm};
use std::f64::consts::PI;

/// Which estimate of the wall field of the charged bed (physics.md 3.6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WallFieldEstimate {
    /// 1-D slab of width D: |grad phi|_wall = D a_p q_drop / (2 eps_m eps0) (the source's default).
    #[default]
    Slab,
    /// Long uniformly charged cylinder of diameter D: D a_p q_drop / (4 eps_m eps0).
    Cylinder,
}

impl WallFieldEstimate {
    /// The denominator factor: 2 for the slab, 4 for the cylinder.
    fn denominator(self) -> f64 {
        match self {
            WallFieldEstimate::Slab => 2.0,
            WallFieldEstimate::Cylinder => 4.0,
        }
    }
}

/// The bed the trapping law is applied to (physics.md 3.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrappingBed {
    /// Column diameter D [m].
    pub column_diameter: f64,
    /// Solid volume fraction a_p [-] (cancels in the law; used by the force balance and Q_drop).
    pub alpha_p: f64,
    /// The particles (d_p [m], rho_p [kg/m^3]).
    pub particle: Particle,
    /// Particle-wall restitution e_w [-].
    pub wall_restitution: f64,
    /// Granular temperature Theta [m^2/s^2].
    pub granular_temperature: f64,
    /// Mixture relative permittivity eps_m [-].
    pub mixture_permittivity: f64,
    /// The system-independent constant C_trap [-] (default 1).
    pub c_trap: f64,
    /// Slab or cylinder field estimate.
    pub field_estimate: WallFieldEstimate,
    /// Equilibrium particle charge q*_eq [C] (e.g. from
    /// [`crate::wall_flux::equilibrium_particle_charge`]); bounds |q*_wall|.
    pub equilibrium_particle_charge: f64,
}

/// Whether a wall layer exists.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WallLayerRegime {
    /// The trapping law holds with equality: q_drop q*_wall = C_trap K.
    Trapped,
    /// |q*_wall| from the law would exceed |q*_eq|: no wall layer,
    /// q*_wall = q*_drop (physics.md 3.6 fallback).
    NoWallLayer,
}

/// The dropped and wall-layer charges related by the trapping law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallLayerCharges {
    /// Which branch of the law applies.
    pub regime: WallLayerRegime,
    /// Dropped particles' charge per particle volume q_drop [C/m^3].
    pub dropped_charge_density: f64,
    /// Dropped particle charge q*_drop = q_drop pi d_p^3 / 6 [C].
    pub dropped_particle_charge: f64,
    /// Wall-layer particle charge q*_wall [C].
    pub wall_particle_charge: f64,
}

impl TrappingBed {
    /// An example bed of the size the lab data give (used by the tests and the
    /// 0-D checks): MGB (264 um glass beads) at the settled a_p = 0.4164 in the
    /// 0.1 m PMMA column, e_w = 0.9, Theta = 1e-2 m^2/s^2, Tan et al.'s linear
    /// eps_m = 4.2264 a_p + 0.7976 (physics.md sec. 2), C_trap = 1 and the
    /// condenser q*_eq of glass in PMMA (physics.md 3.3).
    pub fn mgb_example(field_estimate: WallFieldEstimate) -> Result<Self> {
        let particle = Particle::glass_bead(264e-6)?;
        let alpha_p = 0.4164;
        Ok(Self {
            column_diameter: 0.1,
            alpha_p,
            particle,
            wall_restitution: 0.9,
            granular_temperature: 1e-2,
            mixture_permittivity: 4.2264 * alpha_p + 0.7976,
            c_trap: 1.0,
            field_estimate,
            equilibrium_particle_charge: equilibrium_particle_charge(
                EquilibriumChargeForm::Condenser,
                particle.diameter,
                &CondenserModel::glass_in_pmma(),
            )?,
        })
    }

    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        positive("column_diameter", self.column_diameter)?;
        in_range(
            "alpha_p",
            self.alpha_p,
            f64::MIN_POSITIVE,
            1.0,
            "must lie in (0, 1)",
        )?;
        self.particle.validate()?;
        positive("wall_restitution", self.wall_restitution)?;
        non_negative("granular_temperature", self.granular_temperature)?;
        positive("mixture_permittivity", self.mixture_permittivity)?;
        positive("c_trap", self.c_trap)?;
        finite(
            "equilibrium_particle_charge",
            self.equilibrium_particle_charge,
        )?;
        Ok(())
    }

    /// The right-hand side of the law, C_trap 9 eps_m eps0 m_p e_w^2 Theta / (2 D d_p)
    /// (slab; twice that for the cylinder) [C^2/m^3] = q_drop q*_wall at equality.
    pub fn trapping_product(&self) -> Result<f64> {
        self.validate()?;
        let p = &self.particle;
        let slab = 9.0
            * self.mixture_permittivity
            * VACUUM_PERMITTIVITY
            * p.mass()
            * self.wall_restitution.powi(2)
            * self.granular_temperature
            / (2.0 * self.column_diameter * p.diameter);
        Ok(self.c_trap * slab * self.field_estimate.denominator() / 2.0)
    }

    /// Wall field magnitude |grad phi|_wall [V/m] of the bed for dropped charge
    /// density `q_drop` [C/m^3] (slab: D a_p q_drop / (2 eps_m eps0); cylinder: half).
    pub fn wall_field(&self, q_drop: f64) -> Result<f64> {
        self.validate()?;
        let q = finite("q_drop", q_drop)?;
        Ok(self.column_diameter * self.alpha_p * q.abs()
            / (self.field_estimate.denominator() * self.mixture_permittivity * VACUUM_PERMITTIVITY))
    }

    /// Launch speed v0 = e_w sqrt(3 Theta) [m/s] of a particle leaving the wall.
    pub fn launch_speed(&self) -> f64 {
        self.wall_restitution * (3.0 * self.granular_temperature).sqrt()
    }

    /// Mean free path lambda = 2 d_p / (3 a_p) [m].
    pub fn mean_free_path(&self) -> f64 {
        2.0 * self.particle.diameter / (3.0 * self.alpha_p)
    }

    /// Force that stops the particle exactly at lambda,
    /// F = (9/4) e_w^2 Theta m_p a_p / d_p [N].
    pub fn stopping_force(&self) -> Result<f64> {
        self.validate()?;
        Ok(2.25
            * self.wall_restitution.powi(2)
            * self.granular_temperature
            * self.particle.mass()
            * self.alpha_p
            / self.particle.diameter)
    }

    /// Refuses a charge `q` (named `name`, in `unit`) strictly of the opposite
    /// sign to a non-zero q*_eq: the trapping law relates charges of the sign of
    /// the equilibrium charge (physics.md 3.6); zero is allowed.
    fn check_sign(&self, name: &str, q: f64, unit: &str) -> Result<()> {
        let q_eq = self.equilibrium_particle_charge;
        if q != 0.0 && q_eq != 0.0 && q.signum() != q_eq.signum() {
            return Err(TribochargingError::OutOfValidity(format!(
                "trapping law: {name} = {q:e} {unit} and the equilibrium particle charge q*_eq = {q_eq:e} C have opposite signs (a wall layer charges with the sign of q*_eq; zero is allowed)"
            )));
        }
        Ok(())
    }

    /// The wall-layer particle charge for dropped charge density `q_drop`
    /// [C/m^3] (physics.md 3.6, eq. 5.10), with the validity fallback. A
    /// `q_drop` strictly of the opposite sign to q*_eq is an error (zero is allowed).
    pub fn wall_layer_charge(&self, q_drop: f64) -> Result<WallLayerCharges> {
        let k = self.trapping_product()?;
        let q_drop = finite("q_drop", q_drop)?;
        self.check_sign("q_drop", q_drop, "C/m^3")?;
        let q_star_drop = q_drop * self.particle.volume();
        let q_eq = self.equilibrium_particle_charge.abs();
        // |q*_wall| = K / |q_drop| <= |q*_eq|  <=>  K <= |q*_eq| |q_drop| (no division by 0).
        if k <= q_eq * q_drop.abs() && q_drop != 0.0 {
            Ok(WallLayerCharges {
                regime: WallLayerRegime::Trapped,
                dropped_charge_density: q_drop,
                dropped_particle_charge: q_star_drop,
                wall_particle_charge: k / q_drop,
            })
        } else {
            Ok(WallLayerCharges {
                regime: WallLayerRegime::NoWallLayer,
                dropped_charge_density: q_drop,
                dropped_particle_charge: q_star_drop,
                wall_particle_charge: q_star_drop,
            })
        }
    }

    /// The inverse: the dropped charge density for wall-layer particle charge
    /// `q_wall` [C] (physics.md 3.6). Uses the trapping branch
    /// q_drop = C_trap K / q*_wall when |q*_eq| >= |q*_wall|; otherwise no wall
    /// layer can carry q*_wall and the fallback q*_drop = q*_wall applies. A
    /// `q_wall` of the opposite sign to q*_eq is an error.
    pub fn dropped_charge_density(&self, q_wall: f64) -> Result<WallLayerCharges> {
        let k = self.trapping_product()?;
        let q_wall = nonzero("q_wall", q_wall)?;
        self.check_sign("q_wall", q_wall, "C")?;
        let v = self.particle.volume();
        if q_wall.abs() <= self.equilibrium_particle_charge.abs() && k > 0.0 {
            let q_drop = k / q_wall;
            Ok(WallLayerCharges {
                regime: WallLayerRegime::Trapped,
                dropped_charge_density: q_drop,
                dropped_particle_charge: q_drop * v,
                wall_particle_charge: q_wall,
            })
        } else {
            Ok(WallLayerCharges {
                regime: WallLayerRegime::NoWallLayer,
                dropped_charge_density: q_wall / v,
                dropped_particle_charge: q_wall,
                wall_particle_charge: q_wall,
            })
        }
    }

    /// C_trap that makes measured dropped charge density `q_drop` [C/m^3] and
    /// wall particle charge `q_wall` [C] satisfy the law with equality
    /// (calibration from experiments, physics.md 3.6).
    pub fn calibrate_c_trap(&self, q_drop: f64, q_wall: f64) -> Result<f64> {
        let q_drop = nonzero("q_drop", q_drop)?;
        let q_wall = nonzero("q_wall", q_wall)?;
        if q_drop.signum() != q_wall.signum() {
            return Err(TribochargingError::OutOfValidity(format!(
                "trapping law: q_drop = {q_drop:e} C/m^3 and q_wall = {q_wall:e} C must have the same sign"
            )));
        }
        let unit = Self {
            c_trap: 1.0,
            ..*self
        }
        .trapping_product()?;
        positive("trapping_product", unit)?;
        Ok(q_drop * q_wall / unit)
    }
}

/// Total dropped charge Q_drop = q_drop (pi/4) D^2 a_p H [C] of a bed of
/// height H [m] (physics.md 3.6).
pub fn dropped_total_charge(
    q_drop: f64,
    column_diameter: f64,
    alpha_p: f64,
    bed_height: f64,
) -> Result<f64> {
    Ok(finite("q_drop", q_drop)? * PI / 4.0
        * positive("column_diameter", column_diameter)?.powi(2)
        * in_range("alpha_p", alpha_p, 0.0, 1.0, "must lie in [0, 1)")?
        * non_negative("bed_height", bed_height)?)
}

/// Total wall-layer charge Q_wall = q*_wall N_wall [C] for N_wall wall particles.
pub fn wall_total_charge(q_wall: f64, wall_particle_count: f64) -> Result<f64> {
    Ok(finite("q_wall", q_wall)? * non_negative("wall_particle_count", wall_particle_count)?)
}

/// Number of wall-layer particles N_wall = m_wall / m_p for a collected wall
/// mass `wall_mass` [kg].
pub fn wall_particle_count(wall_mass: f64, particle: &Particle) -> Result<f64> {
    particle.validate()?;
    Ok(non_negative("wall_mass", wall_mass)? / particle.mass())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn mgb_bed(field_estimate: WallFieldEstimate) -> TrappingBed {
        TrappingBed::mgb_example(field_estimate).unwrap()
    }

    #[test]
    fn product_matches_both_forms_of_the_law() {
        let b = mgb_bed(WallFieldEstimate::Slab);
        let p = &b.particle;
        let k = b.trapping_product().unwrap();
        let eps = b.mixture_permittivity * VACUUM_PERMITTIVITY;
        let form2 = 3.0 * PI * eps * p.density * p.diameter.powi(2) * 0.81 * 1e-2 / (4.0 * 0.1);
        assert!(((k - form2) / form2).abs() < 1e-13);
        let c = mgb_bed(WallFieldEstimate::Cylinder)
            .trapping_product()
            .unwrap();
        assert!((c / k - 2.0).abs() < 1e-14);
    }

    #[test]
    fn forward_then_inverse_is_the_identity() {
        for est in [WallFieldEstimate::Slab, WallFieldEstimate::Cylinder] {
            let b = mgb_bed(est);
            let k = b.trapping_product().unwrap();
            let q_min = k / b.equilibrium_particle_charge.abs(); // smallest trapped |q_drop|
            for factor in [1.0, 1.5, 10.0, 1e3] {
                for sign in [-1.0, 1.0] {
                    // The mirror bed (positive q*_eq) for positive charges.
                    let b = TrappingBed {
                        equilibrium_particle_charge: -sign * b.equilibrium_particle_charge,
                        ..b
                    };
                    let q_drop = sign * factor * q_min;
                    let fwd = b.wall_layer_charge(q_drop).unwrap();
                    assert_eq!(fwd.regime, WallLayerRegime::Trapped);
                    assert_eq!(fwd.wall_particle_charge.signum(), sign);
                    assert!(
                        fwd.wall_particle_charge.abs()
                            <= b.equilibrium_particle_charge.abs() * (1.0 + 1e-15)
                    );
                    let inv = b.dropped_charge_density(fwd.wall_particle_charge).unwrap();
                    assert_eq!(inv.regime, WallLayerRegime::Trapped);
                    assert!(((inv.dropped_charge_density - q_drop) / q_drop).abs() < 1e-14);
                }
            }
            // No-layer branch whose wall charge exceeds q*_eq (needs a small q*_eq:
            // with the MGB values this branch never reaches |q*_eq|): the inverse falls back too.
            let small_eq = TrappingBed {
                equilibrium_particle_charge: -1e-15,
                ..b
            };
            let q_min = k / 1e-15;
            let v = b.particle.volume();
            let q_drop = -0.01 * q_min;
            assert!(q_drop.abs() * v > 1e-15);
            let fwd = small_eq.wall_layer_charge(q_drop).unwrap();
            assert_eq!(fwd.regime, WallLayerRegime::NoWallLayer);
            assert!((fwd.wall_particle_charge - q_drop * v).abs() < 1e-14 * (q_drop * v).abs());
            let inv = small_eq
                .dropped_charge_density(fwd.wall_particle_charge)
                .unwrap();
            assert_eq!(inv.regime, WallLayerRegime::NoWallLayer);
            assert!(((inv.dropped_charge_density - q_drop) / q_drop).abs() < 1e-14);
        }
    }

    #[test]
    fn equality_is_the_force_balance() {
        // physics.md 3.6, first lines: v0 = e_w sqrt(3 Theta), lambda = 2 d_p/(3 a_p),
        // F = q*_wall |grad phi|_wall, slab |grad phi| = D a_p q_drop/(2 eps_m eps0): F lambda = m v0^2/2.
        for est in [WallFieldEstimate::Slab, WallFieldEstimate::Cylinder] {
            let b = mgb_bed(est);
            let p = &b.particle;
            let q_drop = -0.222e-6 * p.density * 50.0; // well inside the trapped branch
            let w = b.wall_layer_charge(q_drop).unwrap();
            assert_eq!(w.regime, WallLayerRegime::Trapped);
            let denominator = if est == WallFieldEstimate::Slab {
                2.0
            } else {
                4.0
            };
            let grad_phi = 0.1 * b.alpha_p * q_drop.abs()
                / (denominator * b.mixture_permittivity * VACUUM_PERMITTIVITY);
            let force = w.wall_particle_charge.abs() * grad_phi;
            let lambda = 2.0 * p.diameter / (3.0 * b.alpha_p);
            let v0 = 0.9 * (3.0 * 1e-2_f64).sqrt();
            let kinetic = 0.5 * p.mass() * v0 * v0;
            assert!(
                ((force * lambda - kinetic) / kinetic).abs() < 1e-13,
                "{} vs {kinetic}",
                force * lambda
            );
            // And the closed form F = (9/4) e_w^2 Theta m_p a_p / d_p.
            let f2 = b.stopping_force().unwrap();
            assert!(((force - f2) / f2).abs() < 1e-13);
            assert!(((b.wall_field(q_drop).unwrap() - grad_phi) / grad_phi).abs() < 1e-14);
            assert!(
                (b.mean_free_path() * b.stopping_force().unwrap()
                    - 0.5 * p.mass() * b.launch_speed().powi(2))
                .abs()
                    < 1e-13 * kinetic
            );
        }
    }

    #[test]
    fn fallback_when_the_law_would_exceed_q_eq() {
        let b = mgb_bed(WallFieldEstimate::Slab);
        // Zero bed charge: no field, no layer, q*_wall = q*_drop = 0.
        let z = b.wall_layer_charge(0.0).unwrap();
        assert_eq!(z.regime, WallLayerRegime::NoWallLayer);
        assert_eq!(z.wall_particle_charge, 0.0);
        let small = b.wall_layer_charge(-1e-9).unwrap();
        assert_eq!(small.regime, WallLayerRegime::NoWallLayer);
        assert_eq!(small.wall_particle_charge, small.dropped_particle_charge);
        // A wall charge beyond q*_eq cannot be trapped.
        let over = b
            .dropped_charge_density(2.0 * b.equilibrium_particle_charge)
            .unwrap();
        assert_eq!(over.regime, WallLayerRegime::NoWallLayer);
        assert!(matches!(
            b.dropped_charge_density(0.0),
            Err(e) if e.to_string().contains("invalid parameter `q_wall`")
        ));
    }

    #[test]
    fn opposite_signs_to_the_equilibrium_charge_are_refused() {
        let b = mgb_bed(WallFieldEstimate::Slab);
        assert!(b.equilibrium_particle_charge < 0.0);
        let q_min = b.trapping_product().unwrap() / b.equilibrium_particle_charge.abs();
        // Positive bed charge, negative q*_eq: an error naming both, for either branch.
        for q_drop in [1e-9, 10.0 * q_min] {
            let e = b.wall_layer_charge(q_drop).unwrap_err().to_string();
            assert!(e.contains("q_drop") && e.contains("q*_eq"), "{e}");
        }
        let e = b.dropped_charge_density(1e-15).unwrap_err().to_string();
        assert!(e.contains("q_wall") && e.contains("opposite"), "{e}");
        // Zero is allowed: zero bed charge, no layer; and a zero q*_eq refuses nothing.
        assert_eq!(b.wall_layer_charge(0.0).unwrap().wall_particle_charge, 0.0);
        assert_eq!(b.wall_layer_charge(-0.0).unwrap().wall_particle_charge, 0.0);
        let zero_eq = TrappingBed {
            equilibrium_particle_charge: 0.0,
            ..b
        };
        let w = zero_eq.wall_layer_charge(1e-9).unwrap();
        assert_eq!(w.regime, WallLayerRegime::NoWallLayer);
    }

    #[test]
    fn calibration_and_totals() {
        let b = mgb_bed(WallFieldEstimate::Slab);
        let q_drop = -0.222e-6 * b.particle.density;
        let q_wall = -0.222e-6 * 300.0 * b.particle.mass();
        let c = b.calibrate_c_trap(q_drop, q_wall).unwrap();
        let calibrated = TrappingBed { c_trap: c, ..b };
        let w = calibrated.wall_layer_charge(q_drop).unwrap();
        assert_eq!(w.regime, WallLayerRegime::Trapped);
        assert!(((w.wall_particle_charge - q_wall) / q_wall).abs() < 1e-13);
        println!("MGB, Theta 1e-2, slab: C_trap for a wall layer charged 300 x the bulk = {c:.4}");
        assert!(matches!(
            b.calibrate_c_trap(q_drop, -q_wall),
            Err(e) if e.to_string().contains("outside the validity range: trapping law: q_drop")
        ));
        let q = dropped_total_charge(q_drop, 0.1, 0.4164, 0.247).unwrap();
        assert!((q - q_drop * PI / 4.0 * 0.01 * 0.4164 * 0.247).abs() < 1e-20);
        let n = wall_particle_count(0.02, &b.particle).unwrap();
        assert!(
            (wall_total_charge(q_wall, n).unwrap() - q_wall * 0.02 / b.particle.mass()).abs()
                < 1e-20
        );
        let mut bad = b;
        bad.column_diameter = -0.1;
        assert!(matches!(
            bad.wall_layer_charge(1.0),
            Err(e) if e.to_string().contains("invalid parameter `column_diameter`")
        ));
        bad = b;
        bad.c_trap = f64::NAN;
        assert!(matches!(
            bad.trapping_product(),
            Err(e) if e.to_string().contains("invalid parameter `c_trap`")
        ));
    }
}
