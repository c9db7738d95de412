//! Bit-exact little-endian encoding of unit states, for
//! [`CoSimUnit::serialize_state`](crate::CoSimUnit::serialize_state) /
//! `deserialize_state` implementations: the workspace's one byte codec, also
//! used by the orchestrator's mock units, observer states and checkpoint
//! files (u64 and f64 as 8 bytes LE, arrays, byte strings and text with a
//! u64 length before them).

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
    /// Length-prefixed bytes.
    pub fn bytes(&mut self, xs: &[u8]) -> &mut Self {
        self.u64(xs.len() as u64);
        self.bytes.extend_from_slice(xs);
        self
    }
    /// Length-prefixed UTF-8 text.
    pub fn str(&mut self, s: &str) -> &mut Self {
        self.bytes(s.as_bytes())
    }
    /// Bytes as they are, without a length (a file's magic number).
    pub fn raw(&mut self, xs: &[u8]) -> &mut Self {
        self.bytes.extend_from_slice(xs);
        self
    }
    /// What was written so far (e.g. to checksum it).
    pub fn as_slice(&self) -> &[u8] {
        &self.bytes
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
    /// Length-prefixed bytes (as written by [`StateWriter::bytes`]).
    pub fn bytes(&mut self) -> Result<&'a [u8], UnitError> {
        let n = self.u64()?;
        if n > self.bytes.len() as u64 {
            return Err(UnitError::InvalidState(
                "truncated state (length beyond the end)".into(),
            ));
        }
        self.take(n as usize)
    }
    /// Length-prefixed UTF-8 text.
    pub fn str(&mut self) -> Result<String, UnitError> {
        String::from_utf8(self.bytes()?.to_vec())
            .map_err(|_| UnitError::InvalidState("invalid UTF-8 text".into()))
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

/// The state of a unit whose state is a few scalars: `values` in order.
pub fn scalars_state(values: &[f64]) -> Vec<u8> {
    let mut w = StateWriter::new();
    for v in values {
        w.f64(*v);
    }
    w.finish()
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
    fn bytes_text_and_scalars_round_trip_and_every_cut_is_an_error() {
        let bytes = StateWriter::new()
            .raw(b"MAGIC")
            .str("ab")
            .bytes(&[1, 2, 3])
            .f64s(&[1.5, f64::NAN])
            .finish();
        assert_eq!(&bytes[..5], b"MAGIC");
        let mut r = StateReader::new(&bytes[5..]);
        assert_eq!(r.str().unwrap(), "ab");
        assert_eq!(r.bytes().unwrap(), &[1, 2, 3]);
        let v = r.f64s(None).unwrap();
        assert!(v[0] == 1.5 && v[1].is_nan());
        r.finish().unwrap();
        for cut in 5..bytes.len() {
            let mut r = StateReader::new(&bytes[5..cut]);
            let e = r
                .str()
                .and_then(|_| r.bytes().map(|_| ()))
                .and_then(|_| r.f64s(None))
                .unwrap_err();
            assert!(
                matches!(&e, UnitError::InvalidState(m) if m.starts_with("truncated state")),
                "cut at {cut}: {e}"
            );
        }
        let bad = StateWriter::new().bytes(&[0xff]).finish();
        let e = StateReader::new(&bad).str().unwrap_err().to_string();
        assert!(e.contains("UTF-8"), "{e}");
        let s = scalars_state(&[2.0, -0.0]);
        let [a, b] = read_scalars::<2>(&s).unwrap();
        assert!(a == 2.0 && b.to_bits() == (-0.0f64).to_bits());
        assert_eq!(
            read_scalars::<3>(&s),
            Err(UnitError::InvalidState("truncated state".into()))
        );
        assert_eq!(
            read_scalars::<1>(&s),
            Err(UnitError::InvalidState("8 trailing bytes".into()))
        );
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
