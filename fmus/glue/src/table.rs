//! Each variable of a unit declared once: its FMI facts (name, causality,
//! type, unit, dimensions, start, description) together with where its value
//! lives (a getter and, for what may be set, a setter on the unit). From that
//! one declaration come the value references (the [`variables!`](crate::variables)
//! macro), the variable table of modelDescription.xml ([`Table::info`]) and the
//! get/set dispatch of [`CoSimUnit`](crate::CoSimUnit)
//! ([`dispatch_variables!`](crate::dispatch_variables)). See
//! `fmus/glue/VARIABLES.md` for a worked example.
//!
//! Start values of parameters and structural parameters are read from the
//! unit's `Default` through their getters, so the XML start is the built-in
//! default by construction; inputs state theirs (one value applied to every
//! element, or one per element at the default sizes).
//!
//! The table checks the type of each call, that a scalar gets exactly one
//! value and that an array gets as many values as its getter holds now (so an
//! input array is resized by the structural setters, never by the table);
//! setters validate the values and store them.

use crate::error::UnitError;
use crate::unit::UnitInfo;
use crate::variable::{Dimension, Start, ValueRef, VarType, Variable};

/// Reads a scalar of type `T` from the unit.
pub type Get<U, T> = fn(&U) -> Result<T, UnitError>;
/// Validates and stores a scalar of type `T` in the unit.
pub type Set<U, T> = fn(&mut U, T) -> Result<(), UnitError>;
/// Reads a Float64 array (row-major) from the unit.
pub type GetArray<U> = for<'a> fn(&'a U) -> Result<&'a [f64], UnitError>;
/// Validates and stores a Float64 array; the table has checked its length.
pub type SetArray<U> = for<'a> fn(&mut U, &'a [f64]) -> Result<(), UnitError>;
/// Computes a Float64 array (row-major) from the unit's state when it is read.
pub type Compute<U> = fn(&U) -> Result<Vec<f64>, UnitError>;

/// The getter and setter of a scalar place.
type Accessors<U, T> = (Get<U, T>, Option<Set<U, T>>);

/// Where a variable's value lives.
pub enum Place<U> {
    /// The independent variable: the FMI state machine answers it.
    Time,
    /// A Float64 scalar.
    Float64(Get<U, f64>, Option<Set<U, f64>>),
    /// A Float64 array.
    Float64Array(GetArray<U>, Option<SetArray<U>>),
    /// A Float64 array output computed when it is read (a quantity the
    /// model derives from its state rather than stores); declared with
    /// [`Declared::custom`] and [`Variable::output`].
    Float64Computed(Compute<U>),
    /// A UInt64 scalar.
    UInt64(Get<U, u64>, Option<Set<U, u64>>),
    /// A Boolean scalar.
    Boolean(Get<U, bool>, Option<Set<U, bool>>),
}

/// A type a scalar variable may have: its FMI type and its [`Place`].
pub trait Scalar: Sized {
    /// The FMI type.
    const TYPE: VarType;
    /// The place of a scalar of this type.
    fn place<U>(get: Get<U, Self>, set: Option<Set<U, Self>>) -> Place<U>;
}

/// `Scalar` for each FMI type, whose `Place` variant has the `VarType`'s name.
macro_rules! scalar {
    ($($t:ty => $variant:ident),*) => {$(
        impl Scalar for $t {
            const TYPE: VarType = VarType::$variant;
            fn place<U>(get: Get<U, $t>, set: Option<Set<U, $t>>) -> Place<U> {
                Place::$variant(get, set)
            }
        }
    )*};
}

scalar!(f64 => Float64, u64 => UInt64, bool => Boolean);

/// One declared variable: its FMI facts and where its value lives.
pub struct Declared<U> {
    pub variable: Variable,
    pub place: Place<U>,
    /// Start is read from the unit's `Default` when the table is built.
    start_from_default: bool,
}

impl<U> Declared<U> {
    /// Any variable with any place (for what the constructors below do not
    /// cover); its `start` is taken as given.
    pub fn new(variable: Variable, place: Place<U>) -> Self {
        Self {
            variable,
            place,
            start_from_default: false,
        }
    }

    /// Any variable, written out by `variable` for value reference `vr`
    /// (its `start` is taken as given), with any place.
    pub fn custom(
        vr: ValueRef,
        variable: impl FnOnce(ValueRef) -> Variable,
        place: Place<U>,
    ) -> Self {
        Self::new(variable(vr), place)
    }

    fn from_default(variable: Variable, place: Place<U>) -> Self {
        Self {
            variable,
            place,
            start_from_default: true,
        }
    }

    /// The independent variable `time` [s].
    pub fn time(vr: ValueRef) -> Self {
        Self::new(Variable::time(vr), Place::Time)
    }

    /// A UInt64 structural parameter (grid size, phase count).
    pub fn structural(
        vr: ValueRef,
        name: &str,
        description: &str,
        get: Get<U, u64>,
        set: Set<U, u64>,
    ) -> Self {
        Self::from_default(
            Variable::structural(vr, name, 0, description),
            Place::UInt64(get, Some(set)),
        )
    }

    /// A scalar parameter (variability fixed) of type `T`: a Float64
    /// quantity, a UInt64 code (a choice among options) or a Boolean switch;
    /// `unit` is None for codes and switches.
    pub fn parameter<T: Scalar>(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        description: &str,
        get: Get<U, T>,
        set: Set<U, T>,
    ) -> Self {
        let mut v = Variable::parameter(vr, name, 0.0, unit, description);
        v.ty = T::TYPE;
        Self::from_default(v, T::place(get, Some(set)))
    }

    /// A Float64 array input; `start` as in [`Variable::input`].
    #[allow(clippy::too_many_arguments)]
    pub fn input(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        dimensions: Vec<Dimension>,
        start: Vec<f64>,
        description: &str,
        get: GetArray<U>,
        set: SetArray<U>,
    ) -> Self {
        Self::new(
            Variable::input(vr, name, start, unit, dimensions, description),
            Place::Float64Array(get, Some(set)),
        )
    }

    /// A Float64 array parameter (variability fixed; a [`parameter`](Self::parameter)
    /// with `dimensions`, e.g. one value per phase); its start is the whole
    /// default array, read from `Default`.
    pub fn array_parameter(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        description: &str,
        dimensions: Vec<Dimension>,
        get: GetArray<U>,
        set: SetArray<U>,
    ) -> Self {
        let mut v = Variable::parameter(vr, name, 0.0, unit, description);
        v.dimensions = dimensions;
        Self::from_default(v, Place::Float64Array(get, Some(set)))
    }

    /// A Float64 array output.
    pub fn output(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        dimensions: Vec<Dimension>,
        description: &str,
        get: GetArray<U>,
    ) -> Self {
        Self::new(
            Variable::output(vr, name, unit, dimensions, description),
            Place::Float64Array(get, None),
        )
    }

    /// A scalar Float64 output.
    pub fn scalar_output(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        description: &str,
        get: Get<U, f64>,
    ) -> Self {
        Self::new(
            Variable::output(vr, name, unit, vec![], description),
            Place::Float64(get, None),
        )
    }

    /// A discrete UInt64 output (a counter).
    pub fn uint64_output(vr: ValueRef, name: &str, description: &str, get: Get<U, u64>) -> Self {
        Self::new(
            Variable::discrete_output(vr, name, VarType::UInt64, description),
            Place::UInt64(get, None),
        )
    }

    /// A discrete Boolean output (a flag).
    pub fn boolean_output(vr: ValueRef, name: &str, description: &str, get: Get<U, bool>) -> Self {
        Self::new(
            Variable::discrete_output(vr, name, VarType::Boolean, description),
            Place::Boolean(get, None),
        )
    }
}

/// The facts of a model that are not variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelFacts {
    pub model_name: &'static str,
    pub instantiation_token: &'static str,
    pub description: &'static str,
    /// Default communication step [s].
    pub default_step: f64,
}

/// A unit's declared variables, in value-reference order.
pub struct Table<U> {
    facts: ModelFacts,
    entries: Vec<Declared<U>>,
}

impl<U: Default> Table<U> {
    /// The table; parameters' start values are read from `U::default()`.
    pub fn new(facts: ModelFacts, mut entries: Vec<Declared<U>>) -> Self {
        let d = U::default();
        for e in entries.iter_mut().filter(|e| e.start_from_default) {
            // A getter that fails on the default unit leaves the start out;
            // validate_info then reports the parameter without a start.
            e.variable.start = match &e.place {
                Place::Float64(get, _) => get(&d).map_or(Start::None, |x| Start::Float64(vec![x])),
                Place::UInt64(get, _) => get(&d).map_or(Start::None, Start::UInt64),
                Place::Boolean(get, _) => get(&d).map_or(Start::None, Start::Boolean),
                Place::Float64Array(get, _) => {
                    get(&d).map_or(Start::None, |x| Start::Float64(x.to_vec()))
                }
                Place::Time | Place::Float64Computed(_) => Start::None,
            };
        }
        Self { facts, entries }
    }
}

impl<U> Table<U> {
    /// The variable table and model facts (modelDescription.xml).
    pub fn info(&self) -> UnitInfo {
        UnitInfo {
            model_name: self.facts.model_name.into(),
            instantiation_token: self.facts.instantiation_token.into(),
            description: self.facts.description.into(),
            default_step: self.facts.default_step,
            variables: self.entries.iter().map(|e| e.variable.clone()).collect(),
        }
    }

    fn entry(&self, vr: ValueRef) -> Result<&Declared<U>, UnitError> {
        self.entries
            .iter()
            .find(|e| e.variable.vr == vr)
            .ok_or(UnitError::UnknownValueReference(vr))
    }

    fn wrong_length(&self, vr: ValueRef, expected: usize, got: usize) -> UnitError {
        UnitError::WrongLength {
            name: self
                .entry(vr)
                .map_or_else(|_| format!("vr {vr}"), |e| e.variable.name.clone()),
            vr,
            expected,
            got,
        }
    }

    /// Reads Float64 variable `vr` into `out` (its current length).
    pub fn get_float64(&self, unit: &U, vr: ValueRef, out: &mut [f64]) -> Result<(), UnitError> {
        match &self.entry(vr)?.place {
            Place::Float64(get, _) => match out {
                [o] => {
                    *o = get(unit)?;
                    Ok(())
                }
                _ => Err(self.wrong_length(vr, 1, out.len())),
            },
            Place::Float64Array(get, _) => self.copy_out(vr, get(unit)?, out),
            Place::Float64Computed(compute) => self.copy_out(vr, &compute(unit)?, out),
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    fn copy_out(&self, vr: ValueRef, src: &[f64], out: &mut [f64]) -> Result<(), UnitError> {
        if src.len() != out.len() {
            return Err(self.wrong_length(vr, src.len(), out.len()));
        }
        out.copy_from_slice(src);
        Ok(())
    }

    /// Sets Float64 variable `vr`.
    pub fn set_float64(&self, unit: &mut U, vr: ValueRef, values: &[f64]) -> Result<(), UnitError> {
        match &self.entry(vr)?.place {
            Place::Float64(_, Some(set)) => match values {
                [x] => set(unit, *x),
                _ => Err(self.wrong_length(vr, 1, values.len())),
            },
            Place::Float64Array(get, Some(set)) => {
                let expected = get(unit)?.len();
                if values.len() != expected {
                    return Err(self.wrong_length(vr, expected, values.len()));
                }
                set(unit, values)
            }
            _ => Err(UnitError::UnknownValueReference(vr)),
        }
    }

    /// The getter and setter of a scalar of type `T`, picked by `pick`.
    fn scalar<T>(
        &self,
        vr: ValueRef,
        pick: fn(&Place<U>) -> Option<Accessors<U, T>>,
    ) -> Result<Accessors<U, T>, UnitError> {
        pick(&self.entry(vr)?.place).ok_or(UnitError::UnknownValueReference(vr))
    }

    fn uint64(p: &Place<U>) -> Option<Accessors<U, u64>> {
        match p {
            Place::UInt64(get, set) => Some((*get, *set)),
            _ => None,
        }
    }

    fn boolean(p: &Place<U>) -> Option<Accessors<U, bool>> {
        match p {
            Place::Boolean(get, set) => Some((*get, *set)),
            _ => None,
        }
    }

    /// Reads UInt64 variable `vr`.
    pub fn get_uint64(&self, unit: &U, vr: ValueRef) -> Result<u64, UnitError> {
        (self.scalar(vr, Self::uint64)?.0)(unit)
    }

    /// Sets UInt64 variable `vr`.
    pub fn set_uint64(&self, unit: &mut U, vr: ValueRef, value: u64) -> Result<(), UnitError> {
        let set = self.scalar(vr, Self::uint64)?.1;
        set.ok_or(UnitError::UnknownValueReference(vr))?(unit, value)
    }

    /// Reads Boolean variable `vr`.
    pub fn get_boolean(&self, unit: &U, vr: ValueRef) -> Result<bool, UnitError> {
        (self.scalar(vr, Self::boolean)?.0)(unit)
    }

    /// Sets Boolean variable `vr`.
    pub fn set_boolean(&self, unit: &mut U, vr: ValueRef, value: bool) -> Result<(), UnitError> {
        let set = self.scalar(vr, Self::boolean)?.1;
        set.ok_or(UnitError::UnknownValueReference(vr))?(unit, value)
    }
}

/// Declares a unit's variables once: generates `pub mod vr` (one constant per
/// variable) and `UNIT::variable_table()`, the [`Table`] built once.
///
/// ```text
/// fmu_glue::variables! {
///     unit Decay, facts ModelFacts { model_name: "decay", .. };
///     TIME = 0 => time();
///     K = 1 => parameter("k", Some("1/s"), "Decay rate", |u| Ok(u.k), |u, k| u.set_k(k));
///     X = 2 => scalar_output("x", None, "State", |u| Ok(u.x));
/// }
/// ```
///
/// Each line is `NAME = VR => CONSTRUCTOR(args...)`, where `CONSTRUCTOR` is
/// one of [`Declared`]'s and `args` are its arguments after the value
/// reference; dimensions name other variables as `vr::NAME`.
#[macro_export]
macro_rules! variables {
    (
        unit $unit:ty, facts $facts:expr;
        $( $(#[$doc:meta])* $name:ident = $vr:literal => $ctor:ident ( $($arg:tt)* ) ; )*
    ) => {
        /// Value references (one per declared variable).
        pub mod vr {
            $( $(#[$doc])* pub const $name: $crate::ValueRef = $vr; )*
        }

        impl $unit {
            /// The declared variables (built once).
            pub fn variable_table() -> &'static $crate::table::Table<$unit> {
                static TABLE: ::std::sync::OnceLock<$crate::table::Table<$unit>> =
                    ::std::sync::OnceLock::new();
                TABLE.get_or_init(|| {
                    $crate::table::Table::new(
                        $facts,
                        vec![ $( $crate::table::Declared::<$unit>::$ctor(vr::$name, $($arg)*) ),* ],
                    )
                })
            }
        }
    };
}

/// Inside `impl CoSimUnit for UNIT`: `info` and the get/set methods, from
/// `UNIT::variable_table()` (see [`variables!`](crate::variables)).
#[macro_export]
macro_rules! dispatch_variables {
    () => {
        fn info(&self) -> $crate::UnitInfo {
            Self::variable_table().info()
        }
        fn set_float64(
            &mut self,
            vr: $crate::ValueRef,
            values: &[f64],
        ) -> Result<(), $crate::UnitError> {
            Self::variable_table().set_float64(self, vr, values)
        }
        fn get_float64(
            &self,
            vr: $crate::ValueRef,
            out: &mut [f64],
        ) -> Result<(), $crate::UnitError> {
            Self::variable_table().get_float64(self, vr, out)
        }
        fn set_uint64(
            &mut self,
            vr: $crate::ValueRef,
            value: u64,
        ) -> Result<(), $crate::UnitError> {
            Self::variable_table().set_uint64(self, vr, value)
        }
        fn get_uint64(&self, vr: $crate::ValueRef) -> Result<u64, $crate::UnitError> {
            Self::variable_table().get_uint64(self, vr)
        }
        fn set_boolean(
            &mut self,
            vr: $crate::ValueRef,
            value: bool,
        ) -> Result<(), $crate::UnitError> {
            Self::variable_table().set_boolean(self, vr, value)
        }
        fn get_boolean(&self, vr: $crate::ValueRef) -> Result<bool, $crate::UnitError> {
            Self::variable_table().get_boolean(self, vr)
        }
    };
}

#[cfg(test)]
mod tests {
    use crate::{Dimension, ModelFacts, Place, Start, UnitError, Variable};

    #[derive(Default)]
    struct Toy {
        n: u64,
        k: f64,
        on: bool,
        input: Vec<f64>,
        weights: Vec<f64>,
    }

    impl Toy {
        fn with_n() -> Self {
            Self {
                n: 2,
                k: 0.5,
                on: true,
                input: vec![0.0; 2],
                weights: vec![1.0, 2.0],
            }
        }
    }

    crate::variables! {
        unit Toy, facts ModelFacts {
            model_name: "toy",
            instantiation_token: "{toy}",
            description: "a toy",
            default_step: 1.0,
        };
        TIME = 0 => time();
        N = 1 => structural("n", "size", |u| Ok(u.n), |u, n| {
            u.n = n;
            u.input = vec![0.0; n as usize];
            Ok(())
        });
        K = 2 => parameter("k", Some("1/s"), "rate", |u| Ok(u.k), |u, k| {
            if k < 0.0 {
                return Err(UnitError::InvalidValue { name: "k".into(), reason: "< 0".into() });
            }
            u.k = k;
            Ok(())
        });
        ON = 3 => parameter("on", None, "flag", |u| Ok(u.on), |u, b| {
            u.on = b;
            Ok(())
        });
        INPUT = 4 => input("input", None, vec![Dimension::Structural(vr::N)], vec![0.0], "array", |u| Ok(&u.input), |u, v| {
            u.input.copy_from_slice(v);
            Ok(())
        });
        SUM = 5 => scalar_output("sum", None, "sum of input", |u| Ok(u.input.iter().sum()));
        SQUARES = 6 => custom(|r| Variable::output(r, "squares", None, vec![Dimension::Structural(vr::N)], "input squared"), Place::Float64Computed(|u| Ok(u.input.iter().map(|x| x * x).collect())));
        WEIGHTS = 7 => array_parameter("weights", Some("kg"), "per element", vec![Dimension::Structural(vr::N)], |u| Ok(&u.weights), |u, v| {
            u.weights.copy_from_slice(v);
            Ok(())
        });
    }

    #[test]
    fn one_declaration_gives_references_table_and_dispatch() {
        let t = Toy::variable_table();
        let info = t.info();
        assert_eq!(info.model_name, "toy");
        let names: Vec<&str> = info.variables.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(
            names,
            ["time", "n", "k", "on", "input", "sum", "squares", "weights"]
        );
        assert_eq!(info.variables[1].vr, vr::N);
        // Starts come from Default.
        assert_eq!(info.variables[1].start, Start::UInt64(0));
        assert_eq!(info.variables[2].start, Start::Float64(vec![0.0]));
        assert_eq!(info.variables[3].start, Start::Boolean(false));
        assert_eq!(info.variables[4].start, Start::Float64(vec![0.0]));
        // A computed output has no start; an array parameter the default array.
        assert_eq!(info.variables[6].start, Start::None);
        assert_eq!(info.variables[7].start, Start::Float64(vec![]));
        assert_eq!(info.variables[7].dimensions, [Dimension::Structural(vr::N)]);

        let mut u = Toy::with_n();
        t.set_uint64(&mut u, vr::N, 3).unwrap();
        t.set_float64(&mut u, vr::INPUT, &[1.0, 2.0, 3.0]).unwrap();
        let mut out = [0.0];
        t.get_float64(&u, vr::SUM, &mut out).unwrap();
        assert_eq!(out, [6.0]);
        let mut squares = [0.0; 3];
        t.get_float64(&u, vr::SQUARES, &mut squares).unwrap();
        assert_eq!(squares, [1.0, 4.0, 9.0]);
        assert!(matches!(
            t.get_float64(&u, vr::SQUARES, &mut out).unwrap_err(),
            UnitError::WrongLength {
                expected: 3,
                got: 1,
                ..
            }
        ));
        assert!(matches!(
            t.set_float64(&mut u, vr::SQUARES, &[1.0; 3]).unwrap_err(),
            UnitError::UnknownValueReference(vr::SQUARES)
        ));
        t.set_float64(&mut u, vr::WEIGHTS, &[3.0, 4.0]).unwrap();
        assert_eq!(u.weights, [3.0, 4.0]);
        t.set_boolean(&mut u, vr::ON, false).unwrap();
        assert!(!t.get_boolean(&u, vr::ON).unwrap());
        t.set_float64(&mut u, vr::K, &[2.0]).unwrap();
        assert_eq!(u.k, 2.0);
    }

    #[test]
    fn wrong_types_lengths_and_values_are_refused_with_the_reason() {
        let t = Toy::variable_table();
        let mut u = Toy::with_n();
        let wrong_len = t.set_float64(&mut u, vr::INPUT, &[1.0]).unwrap_err();
        assert_eq!(
            wrong_len,
            UnitError::WrongLength {
                name: "input".into(),
                vr: vr::INPUT,
                expected: 2,
                got: 1
            }
        );
        let scalar = t.set_float64(&mut u, vr::K, &[1.0, 2.0]).unwrap_err();
        assert!(matches!(
            scalar,
            UnitError::WrongLength {
                expected: 1,
                got: 2,
                ..
            }
        ));
        assert!(matches!(
            t.set_float64(&mut u, vr::K, &[-1.0]).unwrap_err(),
            UnitError::InvalidValue { .. }
        ));
        assert_eq!(u.k, 0.5, "a refused value is not stored");
        // An output cannot be set; a Boolean is not a Float64; unknown vr.
        for err in [
            t.set_float64(&mut u, vr::SUM, &[1.0]).unwrap_err(),
            t.set_float64(&mut u, vr::ON, &[1.0]).unwrap_err(),
            t.get_uint64(&u, vr::K).unwrap_err(),
            t.set_boolean(&mut u, 99, true).unwrap_err(),
        ] {
            assert!(matches!(err, UnitError::UnknownValueReference(_)), "{err}");
        }
        let mut two = [0.0; 2];
        assert!(matches!(
            t.get_float64(&u, vr::SUM, &mut two).unwrap_err(),
            UnitError::WrongLength {
                expected: 1,
                got: 2,
                ..
            }
        ));
    }
}
