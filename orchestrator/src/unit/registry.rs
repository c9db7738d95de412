//! The native unit registry: a scene's `native = "name"` maps to a constructor.

use super::mock;
use fmu_glue::CoSimUnit;
use std::collections::BTreeMap;

/// Builds a fresh unit with its built-in defaults.
pub type Constructor = fn() -> Box<dyn CoSimUnit>;

/// Known native units, and units that are planned but not built yet.
#[derive(Clone)]
pub struct Registry {
    units: BTreeMap<String, Constructor>,
    planned: BTreeMap<String, String>,
}

impl Registry {
    /// An empty registry.
    pub fn empty() -> Self {
        Self {
            units: BTreeMap::new(),
            planned: BTreeMap::new(),
        }
    }

    /// Every built-in unit: the physics units that exist and the mock units.
    pub fn builtin() -> Self {
        let mut r = Self::empty();
        // The physics units (the same code their FMUs wrap).
        r.register("electrostatics", || {
            Box::new(fmu_electrostatics::ElectrostaticsUnit::default())
        });
        r.register("tribocharging", || {
            Box::new(fmu_tribocharging::TribochargingUnit::default())
        });
        r.register("tribocharge_field", || {
            Box::new(fmu_tribocharge_field::TribochargeFieldUnit::default())
        });
        r.register("cfd", || Box::new(fmu_cfd::CfdUnit::default()));
        r.register("mock_source", || Box::new(mock::source::Source::default()));
        r.register("mock_relay", || Box::new(mock::relay::Relay::default()));
        r.register("mock_integrator", || {
            Box::new(mock::integrator::Integrator::default())
        });
        r.register("mock_gain", || Box::new(mock::gain::Gain::default()));
        r.register("mock_counter", || {
            Box::new(mock::counter::Counter::default())
        });
        r.register("mock_cfd", || Box::new(mock::cfd::MockCfd::default()));
        r.register("mock_stiff", || Box::new(mock::stiff::Stiff::default()));
        r.register("mock_bed", || Box::new(mock::bed::MockBed::default()));
        r
    }

    /// Adds (or replaces) a unit.
    pub fn register(&mut self, name: &str, constructor: Constructor) {
        self.planned.remove(name);
        self.units.insert(name.to_string(), constructor);
    }

    /// Declares a unit that is planned but not available, with the message
    /// validation shows when a scene uses it.
    pub fn plan(&mut self, name: &str, message: &str) {
        if !self.units.contains_key(name) {
            self.planned.insert(name.to_string(), message.to_string());
        }
    }

    /// The constructor of a unit.
    pub fn get(&self, name: &str) -> Option<Constructor> {
        self.units.get(name).copied()
    }

    /// Why a known-but-missing unit cannot be used.
    pub fn planned(&self, name: &str) -> Option<&str> {
        self.planned.get(name).map(String::as_str)
    }

    /// Names of the available units.
    pub fn names(&self) -> Vec<&str> {
        self.units.keys().map(String::as_str).collect()
    }
}

impl Default for Registry {
    fn default() -> Self {
        Self::builtin()
    }
}
