//! A tiny byte codec for mock unit states (little-endian f64 and u64).

use fmu_glue::UnitError;

/// Appends values to a state buffer.
#[derive(Default)]
pub struct StateWriter(pub Vec<u8>);

impl StateWriter {
    /// Appends one u64.
    pub fn u64(&mut self, v: u64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Appends one f64.
    pub fn f64(&mut self, v: f64) -> &mut Self {
        self.0.extend_from_slice(&v.to_le_bytes());
        self
    }
    /// Appends a length-prefixed f64 array.
    pub fn f64s(&mut self, v: &[f64]) -> &mut Self {
        self.u64(v.len() as u64);
        for x in v {
            self.f64(*x);
        }
        self
    }
}

/// Reads values back from a state buffer.
pub struct StateReader<'a> {
    bytes: &'a [u8],
}

impl<'a> StateReader<'a> {
    /// Starts reading.
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }
    fn take8(&mut self) -> Result<[u8; 8], UnitError> {
        if self.bytes.len() < 8 {
            return Err(UnitError::InvalidState("state is truncated".into()));
        }
        let (head, rest) = self.bytes.split_at(8);
        self.bytes = rest;
        let mut a = [0u8; 8];
        a.copy_from_slice(head);
        Ok(a)
    }
    /// Reads one u64.
    pub fn u64(&mut self) -> Result<u64, UnitError> {
        Ok(u64::from_le_bytes(self.take8()?))
    }
    /// Reads one f64.
    pub fn f64(&mut self) -> Result<f64, UnitError> {
        Ok(f64::from_le_bytes(self.take8()?))
    }
    /// Reads a length-prefixed f64 array of the expected length.
    pub fn f64s(&mut self, expected: usize) -> Result<Vec<f64>, UnitError> {
        let n = self.u64()? as usize;
        if n != expected {
            return Err(UnitError::InvalidState(format!(
                "state holds {n} values, the unit has {expected}"
            )));
        }
        (0..n).map(|_| self.f64()).collect()
    }
    /// Fails unless every byte was read.
    pub fn finish(self) -> Result<(), UnitError> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err(UnitError::InvalidState(format!(
                "{} unexpected bytes at the end of the state",
                self.bytes.len()
            )))
        }
    }
}

/// The state of a unit whose state is a few scalars: `values` in order.
pub fn scalars_state(values: &[f64]) -> Vec<u8> {
    let mut w = StateWriter::default();
    for v in values {
        w.f64(*v);
    }
    w.0
}

/// Reads back a state written by [`scalars_state`] with `N` values; fails if
/// it holds fewer or more.
pub fn read_scalars<const N: usize>(state: &[u8]) -> Result<[f64; N], UnitError> {
    let mut r = StateReader::new(state);
    let mut values = [0.0; N];
    for v in &mut values {
        *v = r.f64()?;
    }
    r.finish()?;
    Ok(values)
}
