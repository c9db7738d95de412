//! The typed variable table of a unit.

/// An FMI value reference.
pub type ValueRef = u32;

/// FMI 3.0 causality.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Fixed or tunable parameter.
    Parameter,
    /// Parameter that sizes arrays (set before initialization only).
    StructuralParameter,
    /// Input from another unit.
    Input,
    /// Output to other units.
    Output,
    /// Internal, readable.
    Local,
    /// The independent variable (time).
    Independent,
}

/// FMI 3.0 variability.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 3.0 `initial` attribute.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Value type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum VarType {
    Float64,
    UInt64,
    Boolean,
}

/// Start value(s) as written to the XML; equal to the unit's built-in default.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    None,
    Float64(Vec<f64>),
    UInt64(u64),
    Boolean(bool),
}

/// One array dimension: a fixed size, or the current value of a structural
/// parameter (by value reference).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dimension {
    Fixed(u64),
    Structural(ValueRef),
}

impl Dimension {
    /// An array's dimensions, each the current value of one of the
    /// structural parameters `sizes` (slowest first).
    pub fn shape(sizes: &[ValueRef]) -> Vec<Dimension> {
        sizes.iter().map(|&v| Dimension::Structural(v)).collect()
    }
}

/// One variable of a unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub vr: ValueRef,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub ty: VarType,
    /// SI unit, e.g. "V", "C/m3", "m2/s2"; None for dimensionless or counts.
    pub unit: Option<String>,
    pub description: String,
    pub start: Start,
    /// Empty for a scalar; row-major dimensions for an array (slowest first).
    pub dimensions: Vec<Dimension>,
}

impl Variable {
    /// A variable with no unit, start, dimensions or `initial`; the
    /// constructors below fill in what their kind has.
    fn kind(
        (vr, name, description): (ValueRef, &str, &str),
        causality: Causality,
        variability: Variability,
        ty: VarType,
    ) -> Self {
        Self {
            name: name.into(),
            vr,
            causality,
            variability,
            initial: None,
            ty,
            unit: None,
            description: description.into(),
            start: Start::None,
            dimensions: Vec::new(),
        }
    }

    /// The independent variable `time` [s] (causality independent,
    /// variability continuous, no start). The glue answers reads of it from
    /// the FMU's own clock.
    pub fn time(vr: ValueRef) -> Self {
        let id = (vr, "time", "Simulation time");
        Self {
            unit: Some("s".into()),
            ..Self::kind(
                id,
                Causality::Independent,
                Variability::Continuous,
                VarType::Float64,
            )
        }
    }

    /// A UInt64 structural parameter (grid size, phase count): variability
    /// fixed, initial exact, start = the unit's default.
    pub fn structural(vr: ValueRef, name: &str, default: u64, description: &str) -> Self {
        let id = (vr, name, description);
        Self {
            initial: Some(Initial::Exact),
            start: Start::UInt64(default),
            ..Self::kind(
                id,
                Causality::StructuralParameter,
                Variability::Fixed,
                VarType::UInt64,
            )
        }
    }

    /// A scalar Float64 parameter (variability fixed, initial exact).
    pub fn parameter(
        vr: ValueRef,
        name: &str,
        default: f64,
        unit: Option<&str>,
        description: &str,
    ) -> Self {
        let id = (vr, name, description);
        Self {
            initial: Some(Initial::Exact),
            unit: unit.map(str::to_string),
            start: Start::Float64(vec![default]),
            ..Self::kind(
                id,
                Causality::Parameter,
                Variability::Fixed,
                VarType::Float64,
            )
        }
    }

    /// A Float64 input (variability continuous, initial exact). `start` has
    /// one value (applied to every element) or one value per element at the
    /// default sizes.
    pub fn input(
        vr: ValueRef,
        name: &str,
        start: Vec<f64>,
        unit: Option<&str>,
        dimensions: Vec<Dimension>,
        description: &str,
    ) -> Self {
        let id = (vr, name, description);
        Self {
            start: Start::Float64(start),
            ..Self::continuous(id, Causality::Input, unit, dimensions)
        }
    }

    /// A Float64 output computed by the unit (variability continuous,
    /// initial calculated, no start).
    pub fn output(
        vr: ValueRef,
        name: &str,
        unit: Option<&str>,
        dimensions: Vec<Dimension>,
        description: &str,
    ) -> Self {
        let id = (vr, name, description);
        Self {
            initial: Some(Initial::Calculated),
            ..Self::continuous(id, Causality::Output, unit, dimensions)
        }
    }

    /// A continuous Float64 (an input or an output) with its unit and
    /// dimensions; no start or `initial`.
    fn continuous(
        id: (ValueRef, &str, &str),
        causality: Causality,
        unit: Option<&str>,
        dimensions: Vec<Dimension>,
    ) -> Self {
        Self {
            unit: unit.map(str::to_string),
            dimensions,
            ..Self::kind(id, causality, Variability::Continuous, VarType::Float64)
        }
    }

    /// A discrete output of another type (UInt64 counters, Boolean flags):
    /// variability discrete, initial calculated.
    pub fn discrete_output(vr: ValueRef, name: &str, ty: VarType, description: &str) -> Self {
        let id = (vr, name, description);
        Self {
            initial: Some(Initial::Calculated),
            ..Self::kind(id, Causality::Output, Variability::Discrete, ty)
        }
    }

    /// Number of scalar values the variable holds, given the current value
    /// of each structural parameter (`structural(vr)`); None if a dimension
    /// refers to an unknown structural parameter or the product overflows.
    pub fn len_with(&self, mut structural: impl FnMut(ValueRef) -> Option<u64>) -> Option<usize> {
        let mut n: u64 = 1;
        for d in &self.dimensions {
            let size = match *d {
                Dimension::Fixed(s) => s,
                Dimension::Structural(vr) => structural(vr)?,
            };
            n = n.checked_mul(size)?;
        }
        usize::try_from(n).ok()
    }

    /// True for an array variable (one or more dimensions).
    pub fn is_array(&self) -> bool {
        !self.dimensions.is_empty()
    }
}
