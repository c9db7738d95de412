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
