//! The checkpoint file: everything needed to continue a run bit for bit — the
//! time, each unit's clock and serialized state, the exchanged values and each
//! observer's state — with the scene's fingerprint so that a checkpoint is not
//! restarted with a different scene, and an FNV-1a checksum of all of it at
//! the end, so that a corrupted file (one flipped bit, a truncated copy) is
//! refused rather than restarted from. Written atomically.

use crate::scene::plan::fnv1a;
use crate::time::Ticks;
use fmu_glue::state_bytes::{StateReader, StateWriter};
use fmu_glue::UnitError;

const MAGIC: &[u8; 8] = b"TRIBOCKP";
/// Format 2: format 1 followed by the checksum (u64 LE) of everything before it.
const VERSION: u64 = 2;

/// One unit in a checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct UnitCheckpoint {
    pub name: String,
    pub since: u64,
    pub reached: Ticks,
    pub steps: u64,
    pub skipped: u64,
    pub state: Vec<u8>,
}

/// A whole checkpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct Checkpoint {
    pub fingerprint: u64,
    pub t: Ticks,
    pub macro_steps: u64,
    pub rejected: u64,
    pub next_checkpoint: Ticks,
    pub units: Vec<UnitCheckpoint>,
    pub slots: Vec<Vec<f64>>,
    pub observers: Vec<Vec<u8>>,
}

impl Checkpoint {
    /// Encodes to bytes.
    pub fn encode(&self) -> Vec<u8> {
        let mut w = StateWriter::new();
        w.raw(MAGIC);
        w.u64(VERSION);
        w.u64(self.fingerprint);
        w.u64(self.t);
        w.u64(self.macro_steps);
        w.u64(self.rejected);
        w.u64(self.next_checkpoint);
        w.u64(self.units.len() as u64);
        for u in &self.units {
            w.str(&u.name);
            w.u64(u.since);
            w.u64(u.reached);
            w.u64(u.steps);
            w.u64(u.skipped);
            w.bytes(&u.state);
        }
        w.u64(self.slots.len() as u64);
        for s in &self.slots {
            w.f64s(s);
        }
        w.u64(self.observers.len() as u64);
        for o in &self.observers {
            w.bytes(o);
        }
        let sum = fnv1a(w.as_slice());
        w.u64(sum);
        w.finish()
    }

    /// Decodes; a message says what is wrong with a corrupt file.
    pub fn decode(bytes: &[u8]) -> Result<Self, String> {
        if bytes.len() < 8 || &bytes[..8] != MAGIC {
            return Err("not a tribobed checkpoint".into());
        }
        let version = StateReader::new(&bytes[8..])
            .u64()
            .map_err(|e| e.to_string())?;
        if version != VERSION {
            return Err(format!(
                "checkpoint format {version}, this build reads {VERSION}"
            ));
        }
        if bytes.len() < 24 {
            return Err("truncated".into());
        }
        let (content, tail) = bytes.split_at(bytes.len() - 8);
        let mut sum = [0u8; 8];
        sum.copy_from_slice(tail);
        if fnv1a(content) != u64::from_le_bytes(sum) {
            return Err(
                "corrupted or truncated (the checksum differs): the file was changed or cut short"
                    .into(),
            );
        }
        Self::decode_fields(&content[16..]).map_err(|e| e.to_string())
    }

    /// The fields after the magic number and the version, checksum removed.
    fn decode_fields(content: &[u8]) -> Result<Self, UnitError> {
        let mut r = StateReader::new(content);
        let fingerprint = r.u64()?;
        let t = r.u64()?;
        let macro_steps = r.u64()?;
        let rejected = r.u64()?;
        let next_checkpoint = r.u64()?;
        let n = r.u64()?;
        let mut units = Vec::new();
        for _ in 0..n.min(1 << 20) {
            units.push(UnitCheckpoint {
                name: r.str()?,
                since: r.u64()?,
                reached: r.u64()?,
                steps: r.u64()?,
                skipped: r.u64()?,
                state: r.bytes()?.to_vec(),
            });
        }
        let n = r.u64()?;
        let mut slots = Vec::new();
        for _ in 0..n.min(1 << 20) {
            slots.push(r.f64s(None)?);
        }
        let n = r.u64()?;
        let mut observers = Vec::new();
        for _ in 0..n.min(1 << 20) {
            observers.push(r.bytes()?.to_vec());
        }
        r.finish()?;
        Ok(Self {
            fingerprint,
            t,
            macro_steps,
            rejected,
            next_checkpoint,
            units,
            slots,
            observers,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_corruption() {
        let c = Checkpoint {
            fingerprint: 42,
            t: 1_000,
            macro_steps: 3,
            rejected: 1,
            next_checkpoint: 2_000,
            units: vec![UnitCheckpoint {
                name: "a".into(),
                since: 1,
                reached: 900,
                steps: 2,
                skipped: 0,
                state: vec![1, 2, 3],
            }],
            slots: vec![vec![0.5, -1.0]],
            observers: vec![vec![9; 4]],
        };
        let b = c.encode();
        assert_eq!(Checkpoint::decode(&b).unwrap(), c);
        let why = |bytes: &[u8]| Checkpoint::decode(bytes).unwrap_err();
        let checksum = "corrupted or truncated (the checksum differs)";
        for (cut, message) in [
            (0, "not a tribobed checkpoint"),
            (7, "not a tribobed checkpoint"),
            (8, "invalid state: truncated state"),
            (20, "truncated"),
            (b.len() - 1, checksum),
        ] {
            let e = why(&b[..cut]);
            assert!(e.starts_with(message), "cut at {cut}: {e}");
        }
        let mut extra = b.clone();
        extra.push(0);
        assert!(why(&extra).starts_with(checksum));
        // Any one flipped bit, in the header, a unit's state, a slot or the
        // checksum itself, is refused: as another file in the magic number,
        // as another format in the version, by the checksum elsewhere.
        for byte in 0..b.len() {
            for bit in [0, 3, 7] {
                let mut bad = b.clone();
                bad[byte] ^= 1 << bit;
                let e = why(&bad);
                let expected = match byte {
                    0..=7 => "not a tribobed checkpoint",
                    8..=15 => "checkpoint format ",
                    _ => checksum,
                };
                assert!(
                    e.starts_with(expected),
                    "flip of bit {bit} in byte {byte}: {e}"
                );
            }
        }
        // Past the magic and format number, the error says why.
        let mut bad = b.clone();
        bad[b.len() / 2] ^= 1;
        let e = Checkpoint::decode(&bad).unwrap_err();
        assert!(e.contains("checksum"), "{e}");
    }
}
