//! A 0-D charging model: the bed-averaged charge per mass of the dropped
//! (bulk) particles and of the wall-layer particles, each driven by the wall
//! flux (physics.md 3.3, 3.6 eqs. 5.14/5.15), for scene F without any CFD.
//!
//! Each compartment obeys the bulk balance of physics.md 3.4 with the chosen
//! flux law (J in per-mass units, see [`crate::enhanced_flux`]):
//!
//! ```text
//!   dchi/dt = r F(chi),   r = (S_wall / V) k  [1/s]
//!   Plain: F = chi_eq - chi;  5.14: F = chi_eq [1 - max(chi/chi_eq, chi/chi_lim)];
//!   5.15:  F = (chi_eq/chi_lim)(chi_lim - chi)
//! ```
//!
//! Every law is linear in chi on each side of chi = 0 (5.14 has its kink
//! there), so the step is the exact exponential of each linear piece, joined at
//! the crossing time when a charge of the opposite sign passes through zero:
//! the integrator has no time-step error at all, and any dt is stable.
//!
//! With parameters from a kinetics fit Q(t) = Q_eq (1 - exp(-t/tau))
//! (physics.md 3.7), [`ChargingCompartment::from_kinetics_fit`] reproduces the fit
//! exactly from zero charge.

use crate::enhanced_flux::WallFluxLaw;
use crate::error::{Result, TribochargingError};
use crate::trapping::{TrappingBed, WallLayerCharges};
use crate::validate::{finite, non_negative, nonzero, positive};

/// One bed-averaged compartment (dropped or wall particles).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChargingCompartment {
    /// The flux law.
    pub law: WallFluxLaw,
    /// Wall-collision rate r = (S_wall/V) k [1/s] (physics.md 3.4).
    pub rate: f64,
    /// Equilibrium charge per mass chi_eq [C/kg] (physics.md 3.3).
    pub chi_eq: f64,
    /// Inhibition limit chi_lim = q_wall of 5.14 / 5.15 [C/kg] (unused by Plain).
    pub chi_limit: f64,
}

/// A linear piece dchi/dt = lambda (target - chi).
#[derive(Debug, Clone, Copy)]
struct LinearPiece {
    lambda: f64,
    target: f64,
}

impl LinearPiece {
    fn advance(self, chi: f64, dt: f64) -> f64 {
        self.target + (chi - self.target) * (-self.lambda * dt).exp()
    }
}

impl ChargingCompartment {
    /// A compartment from the physics: rate = (S_wall/V) k with `surface_to_volume`
    /// [1/m] and charging velocity `k` [m/s].
    pub fn from_physics(
        law: WallFluxLaw,
        surface_to_volume: f64,
        k: f64,
        chi_eq: f64,
        chi_limit: f64,
    ) -> Result<Self> {
        let c = Self {
            law,
            rate: positive("surface_to_volume", surface_to_volume)?
                * non_negative("charging_velocity", k)?,
            chi_eq,
            chi_limit,
        };
        c.validate()?;
        Ok(c)
    }

    /// A compartment that reproduces a kinetics fit Q(t) = Q_eq (1 - exp(-t/tau))
    /// (physics.md 3.7) from zero charge: `q_eq_fit` [C/kg], `tau_fit` [s].
    ///
    /// - Plain: chi_eq = Q_eq, r = 1/tau (`chi_eq_model` unused).
    /// - 5.14 / 5.15: chi_lim = Q_eq and chi_eq = `chi_eq_model` (e.g. the condenser
    ///   value, ~15 x larger for MGB), r = Q_eq / (tau chi_eq), so that the
    ///   relaxation rate r chi_eq / chi_lim is 1/tau. Needs |chi_eq| >= |Q_eq|, same sign.
    pub fn from_kinetics_fit(
        law: WallFluxLaw,
        q_eq_fit: f64,
        tau_fit: f64,
        chi_eq_model: f64,
    ) -> Result<Self> {
        let q = nonzero("q_eq_fit", q_eq_fit)?;
        let tau = positive("tau_fit", tau_fit)?;
        let c = match law {
            WallFluxLaw::Plain => Self {
                law,
                rate: 1.0 / tau,
                chi_eq: q,
                chi_limit: q,
            },
            WallFluxLaw::Enhanced5_14 | WallFluxLaw::Reduced5_15 => {
                let chi_eq = nonzero("chi_eq_model", chi_eq_model)?;
                if chi_eq.signum() != q.signum() || chi_eq.abs() < q.abs() {
                    return Err(TribochargingError::OutOfValidity(format!(
                        "inhibited flux from a fit needs chi_eq of the same sign as Q_eq and |chi_eq| >= |Q_eq|, got chi_eq = {chi_eq:e}, Q_eq = {q:e} C/kg"
                    )));
                }
                Self {
                    law,
                    rate: q / (tau * chi_eq),
                    chi_eq,
                    chi_limit: q,
                }
            }
        };
        c.validate()?;
        Ok(c)
    }

    /// Checks the fields: rate >= 0, finite charges; for the inhibited laws
    /// non-zero chi_eq and chi_lim of one sign (and |chi_eq| >= |chi_lim| for 5.15).
    pub fn validate(&self) -> Result<()> {
        non_negative("rate", self.rate)?;
        finite("chi_eq", self.chi_eq)?;
        finite("chi_limit", self.chi_limit)?;
        if self.law != WallFluxLaw::Plain {
            nonzero("chi_eq", self.chi_eq)?;
            nonzero("chi_limit", self.chi_limit)?;
            if self.chi_eq.signum() != self.chi_limit.signum() {
                return Err(TribochargingError::OutOfValidity(format!(
                    "chi_eq = {:e} and chi_limit = {:e} must have the same sign",
                    self.chi_eq, self.chi_limit
                )));
            }
            if self.law == WallFluxLaw::Reduced5_15 && self.chi_eq.abs() < self.chi_limit.abs() {
                return Err(TribochargingError::OutOfValidity(format!(
                    "eq. 5.15 needs |chi_eq| >= |chi_limit|, got {:e} and {:e}",
                    self.chi_eq, self.chi_limit
                )));
            }
        }
        Ok(())
    }

    /// dchi/dt [C/(kg s)] at charge `chi` [C/kg].
    pub fn charging_rate(&self, chi: f64) -> f64 {
        let p = self.piece(chi);
        p.lambda * (p.target - chi)
    }

    /// The linear piece that holds at `chi` (and on its side of zero).
    fn piece(&self, chi: f64) -> LinearPiece {
        match self.law {
            WallFluxLaw::Plain => LinearPiece {
                lambda: self.rate,
                target: self.chi_eq,
            },
            WallFluxLaw::Reduced5_15 => LinearPiece {
                lambda: self.rate * self.chi_eq / self.chi_limit,
                target: self.chi_limit,
            },
            WallFluxLaw::Enhanced5_14 => {
                // max(chi/chi_eq, chi/chi_lim) = chi / c, c the smaller-magnitude of
                // the two for chi of their sign (or 0), the larger for the opposite sign.
                let (small, large) = if self.chi_eq.abs() <= self.chi_limit.abs() {
                    (self.chi_eq, self.chi_limit)
                } else {
                    (self.chi_limit, self.chi_eq)
                };
                let c = if chi * self.chi_eq >= 0.0 {
                    small
                } else {
                    large
                };
                LinearPiece {
                    lambda: self.rate * self.chi_eq / c,
                    target: c,
                }
            }
        }
    }

    /// The exact solution after `dt` [s] from `chi` [C/kg].
    pub fn advance(&self, chi: f64, dt: f64) -> f64 {
        let piece = self.piece(chi);
        if self.law == WallFluxLaw::Enhanced5_14 && chi * self.chi_eq < 0.0 && piece.lambda > 0.0 {
            // Opposite sign: the charge passes through zero at t0, then the other piece holds.
            let t0 = ((piece.target - chi) / piece.target).ln() / piece.lambda;
            if dt > t0 {
                return self.piece(0.0).advance(0.0, dt - t0);
            }
        }
        piece.advance(chi, dt)
    }

    /// One backward-Euler step of `dt` [s] from `chi` [C/kg]:
    /// chi' = chi + dt r F(chi'), with F's linear piece chosen from the sign
    /// of chi' (5.14: the piece on chi's side first, the other one if its
    /// solution lands across zero). The integrator of the field unit
    /// (physics.md 3.5, [`crate::transport`]); [`Self::advance`] is exact.
    pub fn advance_backward_euler(&self, chi: f64, dt: f64) -> f64 {
        let solve = |p: LinearPiece| (chi + dt * p.lambda * p.target) / (1.0 + dt * p.lambda);
        let first = self.piece(chi);
        let x = solve(first);
        if self.law == WallFluxLaw::Enhanced5_14
            && (x * self.chi_eq < 0.0) != (chi * self.chi_eq < 0.0)
        {
            solve(self.piece(x))
        } else {
            x
        }
    }

    /// Relaxation time [s] of the piece that holds from zero charge (tau of the fit).
    pub fn relaxation_time(&self) -> f64 {
        1.0 / self.piece(0.0).lambda
    }

    /// The steady charge per mass [C/kg] reached from zero charge.
    pub fn steady_state(&self) -> f64 {
        self.piece(0.0).target
    }
}

/// Configuration of the 0-D model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZeroDConfig {
    /// The dropped (bulk) particles.
    pub dropped: ChargingCompartment,
    /// The wall-layer particles.
    pub wall: ChargingCompartment,
    /// Mass of the dropped particles [kg] (for the total charge).
    pub dropped_mass: f64,
    /// Mass of the wall-layer particles [kg].
    pub wall_mass: f64,
}

impl ZeroDConfig {
    /// Checks both compartments and the masses.
    pub fn validate(&self) -> Result<()> {
        self.dropped.validate()?;
        self.wall.validate()?;
        non_negative("dropped_mass", self.dropped_mass)?;
        non_negative("wall_mass", self.wall_mass)?;
        Ok(())
    }
}

/// The state: plain f64s, so a co-simulation unit can serialise it as is.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ZeroDState {
    /// Simulated time [s].
    pub time: f64,
    /// Bed-averaged charge per mass of the dropped particles [C/kg].
    pub chi_dropped: f64,
    /// Bed-averaged charge per mass of the wall-layer particles [C/kg].
    pub chi_wall: f64,
}

impl ZeroDState {
    /// Number of values in [`ZeroDState::to_array`].
    pub const LEN: usize = 3;

    /// `[time, chi_dropped, chi_wall]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.time, self.chi_dropped, self.chi_wall]
    }

    /// The inverse of [`ZeroDState::to_array`]; errors on non-finite values.
    pub fn from_array(values: [f64; 3]) -> Result<Self> {
        Ok(Self {
            time: finite("time", values[0])?,
            chi_dropped: finite("chi_dropped", values[1])?,
            chi_wall: finite("chi_wall", values[2])?,
        })
    }
}

/// The 0-D charging model.
#[derive(Debug, Clone, PartialEq)]
pub struct ZeroDModel {
    config: ZeroDConfig,
    state: ZeroDState,
}

impl ZeroDModel {
    /// A model starting from zero charge at t = 0.
    pub fn new(config: ZeroDConfig) -> Result<Self> {
        Self::with_state(config, ZeroDState::default())
    }

    /// A model starting from `state`.
    pub fn with_state(config: ZeroDConfig, state: ZeroDState) -> Result<Self> {
        config.validate()?;
        let state = ZeroDState::from_array(state.to_array())?;
        Ok(Self { config, state })
    }

    /// The configuration.
    pub fn config(&self) -> &ZeroDConfig {
        &self.config
    }

    /// Replaces the configuration (e.g. a new k from the granular temperature).
    pub fn set_config(&mut self, config: ZeroDConfig) -> Result<()> {
        config.validate()?;
        self.config = config;
        Ok(())
    }

    /// The current state.
    pub fn state(&self) -> ZeroDState {
        self.state
    }

    /// Overwrites the state (e.g. restored by a co-simulation master).
    pub fn set_state(&mut self, state: ZeroDState) -> Result<()> {
        self.state = ZeroDState::from_array(state.to_array())?;
        Ok(())
    }

    /// Advances both compartments by `dt` [s] (exact for any dt >= 0).
    pub fn step(&mut self, dt: f64) -> Result<()> {
        let dt = non_negative("dt", dt)?;
        self.state.chi_dropped = self.config.dropped.advance(self.state.chi_dropped, dt);
        self.state.chi_wall = self.config.wall.advance(self.state.chi_wall, dt);
        self.state.time += dt;
        Ok(())
    }

    /// Total charge of the dropped particles [C].
    pub fn dropped_charge(&self) -> f64 {
        self.state.chi_dropped * self.config.dropped_mass
    }

    /// Total charge of the wall-layer particles [C].
    pub fn wall_charge(&self) -> f64 {
        self.state.chi_wall * self.config.wall_mass
    }

    /// The trapping law (physics.md 3.6) applied to the current dropped charge:
    /// the wall-layer particle charge it implies, for comparison with `chi_wall`.
    pub fn trapping_law_wall_charge(&self, bed: &TrappingBed) -> Result<WallLayerCharges> {
        bed.wall_layer_charge(self.state.chi_dropped * bed.particle.density)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MGB at RH 5 %: Q_eq = -0.222 uC/kg dropped, tau ~ 225 s (physics.md 3.4, 3.7);
    /// chi_eq of the condenser model -1.2e-3 C/kg.
    fn fitted(law: WallFluxLaw) -> ChargingCompartment {
        ChargingCompartment::from_kinetics_fit(law, -0.222e-6, 225.0, -1.2e-3).unwrap()
    }

    #[test]
    fn reaches_one_minus_e_to_the_minus_5_at_five_tau() {
        // The integrator is the exact exponential of each linear piece, so the only
        // error is round-off: a few ulps per step. 1e-12 relative over 1000 steps.
        let tau = 225.0;
        let q_eq = -0.222e-6;
        for law in [
            WallFluxLaw::Reduced5_15,
            WallFluxLaw::Enhanced5_14,
            WallFluxLaw::Plain,
        ] {
            let c = fitted(law);
            assert!((c.relaxation_time() - tau).abs() < 1e-12 * tau);
            assert!((c.steady_state() - q_eq).abs() < 1e-20);
            for steps in [1usize, 7, 1000] {
                let config = ZeroDConfig {
                    dropped: c,
                    wall: c,
                    dropped_mass: 1.98,
                    wall_mass: 0.02,
                };
                let mut m = ZeroDModel::new(config).unwrap();
                for _ in 0..steps {
                    m.step(5.0 * tau / steps as f64).unwrap();
                }
                let expect = q_eq * (1.0 - (-5.0f64).exp());
                let got = m.state().chi_dropped;
                assert!(
                    ((got - expect) / expect).abs() < 1e-12,
                    "{law:?} {steps}: {got} vs {expect}"
                );
                assert!((m.state().time - 5.0 * tau).abs() < 1e-9);
                // And the whole curve: Q(t) = Q_eq (1 - exp(-t/tau)).
                let mut m = ZeroDModel::new(config).unwrap();
                let mut t = 0.0;
                for j in 0..50 {
                    let dt = 3.0 + (j % 5) as f64 * 10.0;
                    m.step(dt).unwrap();
                    t += dt;
                    let e = q_eq * (1.0 - (-t / tau).exp());
                    assert!((m.state().chi_dropped - e).abs() < 1e-12 * q_eq.abs());
                }
            }
        }
    }

    /// Classical RK4 with `n` steps, independent of the model's piecewise solution.
    fn rk4(c: &ChargingCompartment, chi0: f64, t: f64, n: usize) -> f64 {
        let h = t / n as f64;
        let mut y = chi0;
        for _ in 0..n {
            let k1 = c.charging_rate(y);
            let k2 = c.charging_rate(y + 0.5 * h * k1);
            let k3 = c.charging_rate(y + 0.5 * h * k2);
            let k4 = c.charging_rate(y + h * k3);
            y += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        y
    }

    #[test]
    fn exact_steps_agree_with_a_converging_rk4() {
        let c = fitted(WallFluxLaw::Enhanced5_14);
        let tau = c.relaxation_time();
        // Smooth piece (same-sign start): RK4 converges to the exact step at 4th order.
        let chi0 = -0.05e-6;
        let exact = c.advance(chi0, 2.0 * tau);
        let e1 = (rk4(&c, chi0, 2.0 * tau, 20) - exact).abs();
        let e2 = (rk4(&c, chi0, 2.0 * tau, 40) - exact).abs();
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.1, "RK4 order {order}");
        // Across the kink of 5.14 (a positively charged start, chi_eq < 0): the charge
        // relaxes towards chi_eq with the plain rate until it passes zero, then stops at chi_lim.
        let chi0 = 0.5e-6;
        let exact = c.advance(chi0, 3.0 * tau);
        let fine = rk4(&c, chi0, 3.0 * tau, 200_000);
        assert!(
            (fine - exact).abs() < 1e-9 * c.chi_limit.abs(),
            "{fine} vs {exact}"
        );
        // Splitting the interval at arbitrary points changes nothing (semigroup property).
        let split = c.advance(c.advance(c.advance(chi0, 1.0), 37.0), 3.0 * tau - 38.0);
        assert!(
            (split - exact).abs() < 1e-13 * c.chi_limit.abs(),
            "{split} vs {exact}"
        );
    }

    #[test]
    fn state_round_trip_trapping_and_errors() {
        let c = fitted(WallFluxLaw::Reduced5_15);
        let config = ZeroDConfig {
            dropped: c,
            wall: ChargingCompartment::from_kinetics_fit(
                WallFluxLaw::Reduced5_15,
                -70e-6,
                300.0,
                -1.2e-3,
            )
            .unwrap(),
            dropped_mass: 1.98,
            wall_mass: 0.02,
        };
        let mut m = ZeroDModel::new(config).unwrap();
        m.step(100.0).unwrap();
        let s = m.state();
        assert_eq!(ZeroDState::from_array(s.to_array()).unwrap(), s);
        assert!((m.dropped_charge() - s.chi_dropped * 1.98).abs() < 1e-25);
        assert!(m.wall_charge() < 0.0);
        assert!(matches!(m.step(-1.0), Err(e) if e.to_string().contains("invalid parameter `dt`")));
        assert!(matches!(
            m.step(f64::NAN),
            Err(e) if e.to_string().contains("invalid parameter `dt`")
        ));
        assert!(matches!(
            ZeroDState::from_array([0.0, f64::NAN, 0.0]),
            Err(e) if e.to_string().contains("invalid parameter `chi_dropped`")
        ));
        // Fit values that 5.15 cannot reproduce.
        assert!(matches!(
            ChargingCompartment::from_kinetics_fit( WallFluxLaw::Reduced5_15, -1e-2, 100.0, -1.2e-3 ),
            Err(e) if e.to_string().contains("outside the validity range: inhibited flux from a fit needs chi_eq of the same sign")
        ));
        assert!(matches!(
            ChargingCompartment::from_kinetics_fit( WallFluxLaw::Reduced5_15, 1e-6, 100.0, -1.2e-3 ),
            Err(e) if e.to_string().contains("outside the validity range: inhibited flux from a fit needs chi_eq of the same sign")
        ));
        assert!(matches!(
            ChargingCompartment::from_kinetics_fit(WallFluxLaw::Plain, -1e-6, 0.0, 0.0),
            Err(e) if e.to_string().contains("invalid parameter `tau_fit`")
        ));
        let mut bad = config;
        bad.dropped.rate = -1.0;
        assert!(matches!(
            m.set_config(bad),
            Err(e) if e.to_string().contains("invalid parameter `rate`")
        ));
        // Physics route: r = (S/V) k.
        let p = ChargingCompartment::from_physics(WallFluxLaw::Plain, 40.0, 2e-8, -1.2e-3, -1.2e-3)
            .unwrap();
        assert!((p.relaxation_time() - 1.0 / (40.0 * 2e-8)).abs() < 1e-6);
    }
}
