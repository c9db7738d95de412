//! The exchange: one buffer per variable that crosses between units or is
//! observed. A unit's outputs are read into their buffers once after each of
//! its steps, and its inputs written from them once before each step, so each
//! array crosses the unit boundary once per step.

use crate::scene::plan::VarRef;
use fmu_glue::{Start, UnitInfo, ValueRef};
use std::collections::HashMap;

/// Buffers of exchanged values, addressed by slot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Exchange {
    slots: Vec<Vec<f64>>,
    index: HashMap<(usize, ValueRef), usize>,
}

impl Exchange {
    /// The slot of a variable, created on first use with the variable's start
    /// value (broadcast) or zeros.
    pub fn slot(&mut self, var: &VarRef, info: &UnitInfo) -> usize {
        if let Some(&s) = self.index.get(&(var.unit, var.vr)) {
            return s;
        }
        let len = var.len();
        let start = info
            .variables
            .iter()
            .find(|v| v.vr == var.vr)
            .map(|v| &v.start);
        let init = match start {
            Some(Start::Float64(s)) if s.len() == len => s.clone(),
            Some(Start::Float64(s)) if s.len() == 1 => vec![s[0]; len],
            _ => vec![0.0; len],
        };
        self.slots.push(init);
        let s = self.slots.len() - 1;
        self.index.insert((var.unit, var.vr), s);
        s
    }

    /// The values of a slot.
    pub fn get(&self, slot: usize) -> &[f64] {
        &self.slots[slot]
    }

    /// Mutable values of a slot.
    pub fn get_mut(&mut self, slot: usize) -> &mut [f64] {
        &mut self.slots[slot]
    }

    /// Every slot (for checkpoints and retries).
    pub fn slots(&self) -> &[Vec<f64>] {
        &self.slots
    }

    /// Replaces every slot's values; lengths must match.
    pub fn restore(&mut self, slots: &[Vec<f64>]) -> Result<(), String> {
        if slots.len() != self.slots.len() {
            return Err(format!(
                "{} exchanged variables saved, the scene has {}",
                slots.len(),
                self.slots.len()
            ));
        }
        for (i, (dst, src)) in self.slots.iter_mut().zip(slots).enumerate() {
            if dst.len() != src.len() {
                return Err(format!(
                    "exchanged variable {i} has {} values saved, {} expected",
                    src.len(),
                    dst.len()
                ));
            }
            dst.copy_from_slice(src);
        }
        Ok(())
    }
}
