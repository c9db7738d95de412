//! Configuring a unit from its plan, in the one order that both `check` (on
//! a native instance, to report refused values at the scene's line) and the
//! run use: UInt64 parameters (structural first, they size the arrays) and
//! Boolean parameters, then the scalar Float64 parameters, then
//! initialization mode (the unit allocates its arrays there), then the
//! array Float64 parameters.

use super::Unit;
use crate::scene::plan::UnitPlan;
use fmu_glue::{Causality, UnitError, UnitInfo, ValueRef};

/// The calls configuring makes. Only the run's [`Unit`] answers them (a
/// native unit behind the FMI state machine, or an FMU), so neither `check`
/// nor the run can configure a bare [`fmu_glue::CoSimUnit`] around the state machine.
pub trait Settable {
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError>;
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError>;
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError>;
    /// Enters initialization mode at `start_time` [s].
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError>;
}

impl Settable for dyn Unit {
    fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        Unit::set_uint64(self, vr, value)
    }
    fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        Unit::set_boolean(self, vr, value)
    }
    fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        Unit::set_float64(self, vr, values)
    }
    fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
        Unit::enter_initialization(self, start_time)
    }
}

/// How far [`configure`] goes, in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Stage {
    /// The UInt64 and Boolean parameters only.
    Discrete,
    /// Then the scalar Float64 parameters.
    Scalars,
    /// Then initialization mode and the array Float64 parameters: all of
    /// it, as the run does.
    Arrays,
}

/// What [`configure`] applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Scope {
    /// Set the structural parameters too (`check` leaves them out of a unit
    /// too large to build, and tries each alone on a fresh instance).
    pub structural: bool,
    /// The last stage applied.
    pub through: Stage,
}

impl Scope {
    /// Everything, as the run configures a unit.
    pub const RUN: Scope = Scope {
        structural: true,
        through: Stage::Arrays,
    };
}

/// A call the unit refused.
#[derive(Debug, Clone, PartialEq)]
pub enum Refusal {
    /// Setting this parameter.
    Parameter(ValueRef, UnitError),
    /// Entering initialization mode (the array parameters are then not set).
    Initialization(UnitError),
}

/// True if `vr` is a structural parameter of the unit.
pub fn is_structural(info: &UnitInfo, vr: ValueRef) -> bool {
    info.variables
        .iter()
        .any(|v| v.vr == vr && v.causality == Causality::StructuralParameter)
}

/// Sets the parameters of `plan` on `unit` and enters initialization mode at
/// `start_time` [s], as far as `scope` says. Each refusal goes to `refused`:
/// an error it returns stops configuring (the run stops at the first), `Ok`
/// goes on (`check` collects them all). The plan's input defaults are not
/// set here: they are inputs, set once the unit is initializing.
pub fn configure<U: Settable + ?Sized, E>(
    unit: &mut U,
    plan: &UnitPlan,
    start_time: f64,
    scope: Scope,
    mut refused: impl FnMut(Refusal) -> Result<(), E>,
) -> Result<(), E> {
    for (vr, v) in &plan.uint_params {
        if scope.structural || !is_structural(&plan.info, *vr) {
            if let Err(e) = unit.set_uint64(*vr, *v) {
                refused(Refusal::Parameter(*vr, e))?;
            }
        }
    }
    for (vr, v) in &plan.bool_params {
        if let Err(e) = unit.set_boolean(*vr, *v) {
            refused(Refusal::Parameter(*vr, e))?;
        }
    }
    if scope.through == Stage::Discrete {
        return Ok(());
    }
    // Scalars before initialization (the unit may use them there); arrays
    // after (they are allocated by enter_initialization).
    let is_array = |vr: ValueRef| {
        plan.info
            .variables
            .iter()
            .any(|v| v.vr == vr && !v.dimensions.is_empty())
    };
    let (arrays, scalars): (Vec<_>, Vec<_>) =
        plan.float_params.iter().partition(|(vr, _)| is_array(*vr));
    for (vr, v) in scalars {
        if let Err(e) = unit.set_float64(*vr, v) {
            refused(Refusal::Parameter(*vr, e))?;
        }
    }
    if scope.through == Stage::Scalars {
        return Ok(());
    }
    if let Err(e) = unit.enter_initialization(start_time) {
        return refused(Refusal::Initialization(e));
    }
    for (vr, v) in arrays {
        if let Err(e) = unit.set_float64(*vr, v) {
            refused(Refusal::Parameter(*vr, e))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::plan::UnitSource;
    use fmu_glue::{Dimension, Variable};

    /// Records the calls, refusing those on `refuse` and initialization if
    /// `refuse_init`.
    #[derive(Default)]
    struct Recorder {
        calls: Vec<String>,
        refuse: Vec<ValueRef>,
        refuse_init: bool,
    }

    impl Recorder {
        fn call(&mut self, what: String, vr: ValueRef) -> Result<(), UnitError> {
            self.calls.push(what);
            if self.refuse.contains(&vr) {
                return Err(UnitError::InvalidValue {
                    name: format!("vr {vr}"),
                    reason: "refused".into(),
                });
            }
            Ok(())
        }
    }

    impl Settable for Recorder {
        fn set_uint64(&mut self, vr: ValueRef, value: u64) -> Result<(), UnitError> {
            self.call(format!("u{vr}={value}"), vr)
        }
        fn set_boolean(&mut self, vr: ValueRef, value: bool) -> Result<(), UnitError> {
            self.call(format!("b{vr}={value}"), vr)
        }
        fn set_float64(&mut self, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
            self.call(format!("f{vr}x{}", values.len()), vr)
        }
        fn enter_initialization(&mut self, start_time: f64) -> Result<(), UnitError> {
            self.calls.push(format!("init@{start_time}"));
            if self.refuse_init {
                return Err(UnitError::NotAllowed("init".into()));
            }
            Ok(())
        }
    }

    /// nx (vr 0, structural), an array field (vr 1, nx values), a scalar
    /// (vr 2), a UInt64 parameter (vr 3) and a Boolean (vr 4).
    fn plan() -> UnitPlan {
        let mut field = Variable::parameter(1, "field", 0.0, None, "array");
        field.dimensions = vec![Dimension::Structural(0)];
        let mut count = Variable::structural(3, "count", 1, "not structural");
        count.causality = Causality::Parameter;
        let info = UnitInfo {
            model_name: "test".into(),
            instantiation_token: String::new(),
            description: String::new(),
            default_step: 1.0,
            variables: vec![
                Variable::structural(0, "nx", 2, "size"),
                field,
                Variable::parameter(2, "scalar", 0.0, None, "scalar"),
                count,
            ],
        };
        UnitPlan {
            name: "u".into(),
            source: UnitSource::Native("test".into()),
            every: 1,
            start: None,
            info,
            uint_params: vec![(0, 3), (3, 7)],
            float_params: vec![(1, vec![1.0; 3]), (2, vec![0.5])],
            bool_params: vec![(4, true)],
            input_defaults: vec![(9, vec![1.0])],
            active: true,
        }
    }

    fn calls(unit: &mut Recorder, scope: Scope) -> Vec<Refusal> {
        let mut refusals = Vec::new();
        let _ = configure(unit, &plan(), 2.0, scope, |r| {
            refusals.push(r);
            Ok::<(), ()>(())
        });
        refusals
    }

    #[test]
    fn run_order_scalars_before_initialization_arrays_after() {
        let mut unit = Recorder::default();
        assert!(calls(&mut unit, Scope::RUN).is_empty());
        // The input default (vr 9) is not a parameter: not set here.
        assert_eq!(
            unit.calls,
            ["u0=3", "u3=7", "b4=true", "f2x1", "init@2", "f1x3"]
        );
    }

    #[test]
    fn scope_leaves_out_structural_parameters_and_later_stages() {
        let mut unit = Recorder::default();
        let scope = Scope {
            structural: false,
            through: Stage::Scalars,
        };
        calls(&mut unit, scope);
        assert_eq!(unit.calls, ["u3=7", "b4=true", "f2x1"]);
        let mut unit = Recorder::default();
        let scope = Scope {
            structural: true,
            through: Stage::Discrete,
        };
        calls(&mut unit, scope);
        assert_eq!(unit.calls, ["u0=3", "u3=7", "b4=true"]);
    }

    #[test]
    fn every_refusal_is_reported_and_a_refused_initialization_ends_it() {
        let mut unit = Recorder {
            refuse: vec![3, 2],
            refuse_init: true,
            ..Default::default()
        };
        let refusals = calls(&mut unit, Scope::RUN);
        assert_eq!(unit.calls, ["u0=3", "u3=7", "b4=true", "f2x1", "init@2"]);
        assert!(matches!(
            refusals[0],
            Refusal::Parameter(3, UnitError::InvalidValue { .. })
        ));
        assert!(matches!(refusals[1], Refusal::Parameter(2, _)));
        assert!(matches!(refusals[2], Refusal::Initialization(_)));
        assert_eq!(refusals.len(), 3);
    }

    #[test]
    fn an_error_from_the_caller_stops_at_the_first_refusal() {
        let mut unit = Recorder {
            refuse: vec![0],
            ..Default::default()
        };
        let r = configure(&mut unit, &plan(), 0.0, Scope::RUN, |r| match r {
            Refusal::Parameter(vr, _) => Err(vr),
            Refusal::Initialization(_) => Err(u32::MAX),
        });
        assert_eq!(r, Err(0));
        assert_eq!(unit.calls, ["u0=3"]);
    }

    /// A unit that accepts every call: whatever is refused below is refused
    /// by the FMI state machine around it.
    struct Lenient(UnitInfo);

    impl fmu_glue::CoSimUnit for Lenient {
        fn info(&self) -> UnitInfo {
            self.0.clone()
        }
        fn set_float64(&mut self, _: ValueRef, _: &[f64]) -> Result<(), UnitError> {
            Ok(())
        }
        fn get_float64(&self, _: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
            out.fill(0.0);
            Ok(())
        }
        fn set_uint64(&mut self, _: ValueRef, _: u64) -> Result<(), UnitError> {
            Ok(())
        }
        fn get_uint64(&self, _: ValueRef) -> Result<u64, UnitError> {
            Ok(3)
        }
        fn set_boolean(&mut self, _: ValueRef, _: bool) -> Result<(), UnitError> {
            Ok(())
        }
        fn enter_initialization(&mut self, _: f64) -> Result<(), UnitError> {
            Ok(())
        }
        fn do_step(&mut self, _: f64, _: f64) -> Result<fmu_glue::StepReport, UnitError> {
            Ok(fmu_glue::StepReport::default())
        }
        fn serialize_state(&self) -> Vec<u8> {
            Vec::new()
        }
        fn deserialize_state(&mut self, _: &[u8]) -> Result<(), UnitError> {
            Ok(())
        }
    }

    #[test]
    fn configuring_goes_through_the_fmi_state_machine() {
        use crate::unit::native::NativeUnit;
        use fmu_glue::CoSimUnit;
        let mut p = plan();
        let mut flag = Variable::parameter(4, "flag", 0.0, None, "flag");
        flag.ty = fmu_glue::VarType::Boolean;
        flag.start = fmu_glue::Start::Boolean(false);
        p.info.variables.push(flag);
        // The unit alone takes a size of 0 and a size after initialization.
        let mut bare = Lenient(p.info.clone());
        assert!(bare.set_uint64(0, 0).is_ok());
        bare.enter_initialization(0.0).unwrap();
        assert!(bare.set_uint64(0, 5).is_ok());
        // Configured as check and the run configure it (through NativeUnit),
        // the same calls are refused as an FMU refuses them.
        let mut native = NativeUnit::new(Box::new(Lenient(p.info.clone())));
        let unit: &mut dyn Unit = &mut native;
        let mut refusals = Vec::new();
        p.uint_params[0].1 = 0;
        let _ = configure(unit, &p, 0.0, Scope::RUN, |r| {
            refusals.push(r);
            Ok::<(), ()>(())
        });
        assert!(
            matches!(&refusals[..], [Refusal::Parameter(0, UnitError::NotAllowed(m))]
                if m == "'nx' sizes arrays and must be > 0"),
            "{refusals:?}"
        );
        // In initialization mode now: a structural parameter is refused.
        let e = unit.set_uint64(0, 5).unwrap_err();
        assert_eq!(
            e,
            UnitError::NotAllowed(
                "'nx' (StructuralParameter) cannot be set in state InitializationMode".into()
            )
        );
    }
}
