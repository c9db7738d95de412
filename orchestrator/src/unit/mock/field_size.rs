//! The structural sizes `nx`, `nz` of a mock unit that holds `[nz, nx]`
//! fields, shared by [`super::source::Source`] and [`super::relay::Relay`].

use super::MAX_MOCK_LEN;
use fmu_glue::{Dimension, UnitError, ValueRef};

/// Cells along x and z of a `[nz, nx]` field, with the value references of
/// the two UInt64 structural parameters that set them.
pub(crate) struct FieldSize {
    /// Cells along x.
    pub nx: u64,
    /// Cells along z.
    pub nz: u64,
    vr_nx: ValueRef,
    vr_nz: ValueRef,
}

impl FieldSize {
    /// `nx = 4`, `nz = 1`, set through `vr_nx` and `vr_nz`.
    pub fn new(vr_nx: ValueRef, vr_nz: ValueRef) -> Self {
        Self {
            nx: 4,
            nz: 1,
            vr_nx,
            vr_nz,
        }
    }

    /// Number of values in the field, `nx * nz`.
    pub fn n_values(&self) -> usize {
        (self.nx * self.nz) as usize
    }

    /// The dimensions `[nz, nx]` of a field variable sized by `vr_nx`, `vr_nz`.
    pub fn dimensions(vr_nx: ValueRef, vr_nz: ValueRef) -> Vec<Dimension> {
        vec![Dimension::Structural(vr_nz), Dimension::Structural(vr_nx)]
    }

    /// Sets `nx` or `nz` (before initialization only); at least one and at
    /// most [`MAX_MOCK_LEN`] values in all.
    pub fn set(&mut self, vr: ValueRef, value: u64, initialized: bool) -> Result<(), UnitError> {
        if vr != self.vr_nx && vr != self.vr_nz {
            return Err(UnitError::UnknownValueReference(vr));
        }
        if initialized {
            return Err(UnitError::NotAllowed("nx and nz are structural".into()));
        }
        let other = if vr == self.vr_nx { self.nz } else { self.nx };
        if value == 0 || value.saturating_mul(other) > MAX_MOCK_LEN {
            return Err(UnitError::InvalidValue {
                name: "nx/nz".into(),
                reason: format!("{value} gives more than {MAX_MOCK_LEN} values or none"),
            });
        }
        if vr == self.vr_nx {
            self.nx = value;
        } else {
            self.nz = value;
        }
        Ok(())
    }
}
