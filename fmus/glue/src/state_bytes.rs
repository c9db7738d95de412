//! Bit-exact little-endian encoding of unit states, for
//! [`CoSimUnit::serialize_state`](crate::CoSimUnit::serialize_state) /
//! `deserialize_state` implementations.

use crate::error::UnitError;

/// Appends values to a state buffer.
#[derive(Debug, Default)]
pub struct StateWriter {
    bytes: Vec<u8>,
}

impl StateWriter {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn u64(&mut self, x: u64) -> &mut Self {
        self.bytes.extend_from_slice(&x.to_le_bytes());
        self
    }
    pub fn f64(&mut self, x: f64) -> &mut Self {
        self.bytes.extend_from_slice(&x.to_bits().to_le_bytes());
        self
    }
    pub fn bool(&mut self, x: bool) -> &mut Self {
        self.bytes.push(x as u8);
        self
    }
    /// Length-prefixed f64 array.
    pub fn f64s(&mut self, xs: &[f64]) -> &mut Self {
        self.u64(xs.len() as u64);
        for &x in xs {
            self.f64(x);
        }
        self
    }
    pub fn finish(&mut self) -> Vec<u8> {
        std::mem::take(&mut self.bytes)
    }
}

/// Reads values back in the order they were written.
#[derive(Debug)]
pub struct StateReader<'a> {
    bytes: &'a [u8],
}

impl<'a> StateReader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Self { bytes }
    }
    fn take(&mut self, n: usize) -> Result<&'a [u8], UnitError> {
        if self.bytes.len() < n {
            return Err(UnitError::InvalidState("truncated state".into()));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }
    /// Reads the grid sizes (nx, nz, n_phases) a state was saved with and
    /// refuses a state of other sizes than `expected`, this instance's.
    pub fn expect_sizes(&mut self, expected: (u64, u64, u64)) -> Result<(), UnitError> {
        let dims = (self.u64()?, self.u64()?, self.u64()?);
        if dims != expected {
            return Err(UnitError::InvalidState(format!(
                "state is for (nx, nz, n_phases) = {dims:?}, this instance has {expected:?}"
            )));
        }
        Ok(())
    }
    pub fn u64(&mut self) -> Result<u64, UnitError> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8")))
    }
    pub fn f64(&mut self) -> Result<f64, UnitError> {
        Ok(f64::from_bits(self.u64()?))
    }
    pub fn bool(&mut self) -> Result<bool, UnitError> {
        match self.take(1)?[0] {
            0 => Ok(false),
            1 => Ok(true),
            b => Err(UnitError::InvalidState(format!("bad boolean byte {b}"))),
        }
    }
    /// A length-prefixed f64 array; `expected` (if given) must match.
    pub fn f64s(&mut self, expected: Option<usize>) -> Result<Vec<f64>, UnitError> {
        let n = self.u64()? as usize;
        if let Some(e) = expected {
            if n != e {
                return Err(UnitError::InvalidState(format!(
                    "array of {n} values, this instance needs {e} (other structural parameters?)"
                )));
            }
        }
        if self.bytes.len() / 8 < n {
            return Err(UnitError::InvalidState("truncated state".into()));
        }
        (0..n).map(|_| self.f64()).collect()
    }
    /// Fails unless every byte was read.
    pub fn finish(self) -> Result<(), UnitError> {
        if self.bytes.is_empty() {
            Ok(())
        } else {
            Err(UnitError::InvalidState(format!(
                "{} trailing bytes",
                self.bytes.len()
            )))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_is_bit_exact_including_signed_zero_and_subnormals() {
        let xs = [0.1, -0.0, f64::MIN_POSITIVE / 3.0, 1e300, -7.25];
        let bytes = StateWriter::new()
            .u64(42)
            .f64s(&xs)
            .bool(true)
            .f64(2.5)
            .finish();
        let mut r = StateReader::new(&bytes);
        assert_eq!(r.u64().unwrap(), 42);
        let ys = r.f64s(Some(xs.len())).unwrap();
        assert!(xs.iter().zip(&ys).all(|(a, b)| a.to_bits() == b.to_bits()));
        assert!(r.bool().unwrap());
        assert_eq!(r.f64().unwrap(), 2.5);
        r.finish().unwrap();
    }

    #[test]
    fn truncated_wrong_length_and_trailing_bytes_are_errors() {
        let bytes = StateWriter::new().f64s(&[1.0, 2.0]).finish();
        assert!(matches!(
            StateReader::new(&bytes[..bytes.len() - 1]) .f64s(None),
            Err(e) if e.to_string().contains("invalid state: truncated state")
        ));
        assert!(matches!(
            StateReader::new(&bytes).f64s(Some(3)),
            Err(e) if e.to_string().contains("invalid state: array of 2 values, this instance needs 3")
        ));
        let mut r = StateReader::new(&bytes);
        r.u64().unwrap();
        assert!(matches!(
            r.finish(),
            Err(e) if e.to_string().contains("invalid state: 16 trailing bytes")
        ));
    }
}
