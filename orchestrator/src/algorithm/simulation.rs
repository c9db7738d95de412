//! A run: instantiate the active units, configure and initialize them in
//! order, then repeat macro steps (with the chosen algorithm, multirate clocks,
//! retry on failure and fixed or adaptive step) until the stop time, feeding
//! the observers and writing checkpoints; or continue from a checkpoint.

use super::exchange::Exchange;
use super::macro_step::MacroStep;
use super::multirate::UnitClock;
use super::{jacobi, rokkam, step_size};
use crate::error::RunError;
use crate::number::num;
use crate::observer::checkpoint::{Checkpoint, UnitCheckpoint};
use crate::observer::csv::CsvObserver;
use crate::observer::output_lock::OutputLock;
use crate::observer::profile::ProfileObserver;
use crate::observer::progress::Progress;
use crate::observer::snapshot::SnapshotObserver;
use crate::observer::vtk::VtkObserver;
use crate::observer::{Observer, Sample};
use crate::scene::plan::{AlgorithmKind, Plan, DEFAULT_CHECKPOINT_DIR};
use crate::skipping::{SkipReport, UnitStats};
use crate::time::{ticks_to_seconds, Ticks};
use crate::unit::configure::{configure, Refusal, Scope};
use crate::unit::registry::Registry;
use crate::unit::{instantiate, Unit};
use atomic_write::write_atomic;
use fmu_glue::{Causality, StepReport, UnitError, ValueRef};
use std::collections::VecDeque;
use std::fmt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// How to run a plan.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Output folder instead of the scene's `output.dir`.
    pub out_dir: Option<PathBuf>,
    /// Continue from this checkpoint file.
    pub restart: Option<PathBuf>,
    /// Show the progress bar (if the scene allows it).
    pub progress: bool,
    /// Stop at this time [s] instead of the scene's stop time.
    pub stop_time: Option<f64>,
}

impl RunOptions {
    /// The folder a run of `plan` writes: `out_dir`, else the scene's `output.dir`.
    pub fn out_dir_for(&self, plan: &Plan) -> PathBuf {
        self.out_dir
            .clone()
            .unwrap_or_else(|| plan.outputs.dir.clone())
    }
}

/// What a run did.
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub scene: String,
    /// Time reached [s].
    pub t_end: f64,
    pub macro_steps: u64,
    /// Macro steps rejected and retried smaller.
    pub rejected: u64,
    pub skip: SkipReport,
    pub files: Vec<PathBuf>,
    pub checkpoints: Vec<PathBuf>,
    pub warnings: Vec<String>,
    pub wall: Duration,
    /// Units with a later start (`[[unit]] start`): name and start [s].
    pub starts: Vec<(String, f64)>,
}

impl fmt::Display for RunSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "scene '{}': reached t = {} s in {} macro steps ({} rejected and retried), wall {:.3} s", self.scene, num(self.t_end), self.macro_steps, self.rejected, self.wall.as_secs_f64())?;
        for u in &self.skip.units {
            writeln!(
                f,
                "  unit {}: {} steps, {:.3} s wall in steps",
                u.name,
                u.steps,
                (u.solve_wall + u.skip_wall).as_secs_f64()
            )?;
        }
        for (name, t) in &self.starts {
            writeln!(
                f,
                "  unit {name}: not stepped before t = {t} s (its `start`); until then the inputs it feeds kept their start values"
            )?;
        }
        writeln!(f, "skipped:")?;
        write!(f, "{}", self.skip)?;
        writeln!(f, "outputs:")?;
        for p in &self.files {
            writeln!(f, "  {}", p.display())?;
        }
        for p in &self.checkpoints {
            writeln!(f, "  checkpoint {}", p.display())?;
        }
        for w in &self.warnings {
            writeln!(f, "warning: {w}")?;
        }
        Ok(())
    }
}

/// A unit with its place in time and its exchange slots.
pub struct UnitRuntime {
    pub name: String,
    pub unit: Box<dyn Unit>,
    pub clock: UnitClock,
    /// The unit is not stepped before this time [ticks].
    pub start: Ticks,
    inputs: Vec<(ValueRef, usize)>,
    outputs: Vec<(ValueRef, usize)>,
    pub stats: UnitStats,
    pending: Option<(StepReport, Duration)>,
}

/// A unit failed inside a macro step.
#[derive(Debug)]
pub struct StepFailure {
    /// Index of the unit (stepping order).
    pub unit: usize,
    pub error: UnitError,
}

impl UnitRuntime {
    /// Sets every connected input from the exchange (one copy per input).
    pub fn write_inputs(&mut self, ex: &Exchange) -> Result<(), UnitError> {
        for (vr, slot) in &self.inputs {
            self.unit.set_float64(*vr, ex.get(*slot))?;
        }
        Ok(())
    }

    /// Steps from the time reached to `end` [ticks].
    pub fn step(&mut self, end: Ticks) -> Result<(), UnitError> {
        let t = ticks_to_seconds(self.clock.reached);
        let dt = ticks_to_seconds(end - self.clock.reached);
        let clock = Instant::now();
        let report = self.unit.do_step(t, dt)?;
        self.pending = Some((report, clock.elapsed()));
        Ok(())
    }

    /// Reads every needed output into the exchange (one copy per output).
    pub fn read_outputs(&mut self, ex: &mut Exchange) -> Result<(), UnitError> {
        for (vr, slot) in &self.outputs {
            self.unit.get_float64(*vr, ex.get_mut(*slot))?;
        }
        Ok(())
    }

    /// Whether the unit's start time has come for a macro step beginning at `t`.
    pub fn started(&self, t: Ticks) -> bool {
        t >= self.start
    }

    fn commit(&mut self, end: Ticks, stepped: bool) {
        // Before its start a unit's clock follows the run without stepping.
        let waiting = !stepped && end <= self.start;
        self.clock.advance(end, stepped || waiting);
        if let Some((report, wall)) = self.pending.take() {
            self.stats.steps += 1;
            if report.skipped {
                self.stats.skipped += 1;
                self.stats.skip_wall += wall;
            } else {
                self.stats.solve_wall += wall;
            }
        }
    }
}

/// A simulation in progress.
pub struct Simulation {
    plan: Plan,
    units: Vec<UnitRuntime>,
    exchange: Exchange,
    observers: Vec<Box<dyn Observer>>,
    t: Ticks,
    stop: Ticks,
    macro_steps: u64,
    rejected: u64,
    next_checkpoint: Option<Ticks>,
    out_dir: PathBuf,
    adaptive_slot: Option<usize>,
    checkpoints: VecDeque<PathBuf>,
    /// Whether the units and the exchange hold the last accepted macro step
    /// after a failed one (their saved states restored).
    at_accepted_step: bool,
    restarted: bool,
    /// Finished results of an earlier run that this restart rewrites.
    replaced: Vec<PathBuf>,
    /// Temporary files of interrupted writers removed at the start.
    swept: Vec<PathBuf>,
    /// The exclusive hold on `out_dir` (released when the simulation is dropped).
    _lock: OutputLock,
}

fn unit_err(u: &UnitRuntime, action: &str, e: UnitError) -> RunError {
    RunError::unit(&u.name, action, e)
}

impl Simulation {
    /// Instantiates and initializes the active units of `plan` (and restores
    /// a checkpoint if asked).
    pub fn new(plan: Plan, registry: &Registry, options: &RunOptions) -> Result<Self, RunError> {
        let out_dir = options.out_dir_for(&plan);
        let stop = match options.stop_time {
            Some(s) => {
                let t =
                    crate::time::seconds_to_ticks(s).map_err(|m| RunError::io("--stop-time", m))?;
                if t <= plan.start {
                    return Err(RunError::io(
                        "--stop-time",
                        "the stop time must be after the start time",
                    ));
                }
                t
            }
            None => plan.stop,
        };
        // Every output must be writable below the folder this run writes,
        // known before the first step (not found out after the last).
        let problems = crate::scene::output_paths::problems(&plan, &out_dir, true);
        if !problems.is_empty() {
            return Err(RunError::OutputPaths {
                dir: out_dir,
                problems: problems
                    .into_iter()
                    .map(|(key, m)| format!("`{key}`: {m}"))
                    .collect(),
            });
        }
        // The folder is this simulation's while it exists (a restart rewrites
        // the streams in it; the observers and checkpoints write there).
        std::fs::create_dir_all(&out_dir).map_err(|e| RunError::io(&out_dir, e))?;
        let lock = OutputLock::acquire(&out_dir)?;
        // The folder is ours: temporary files of writers that were
        // interrupted (their process is gone) go now.
        let swept = crate::observer::stale_temp::sweep(&out_dir);
        let mut exchange = Exchange::default();
        let mut units: Vec<UnitRuntime> = Vec::new();
        // Slots: connection sources, observed variables, the adaptive step.
        let mut outputs_of: Vec<Vec<(ValueRef, usize)>> = vec![Vec::new(); plan.units.len()];
        let mut need = |ex: &mut Exchange, var: &crate::scene::plan::VarRef| {
            let s = ex.slot(var, &plan.units[var.unit].info);
            if !outputs_of[var.unit].contains(&(var.vr, s)) {
                outputs_of[var.unit].push((var.vr, s));
            }
            s
        };
        let mut inputs_of: Vec<Vec<(ValueRef, usize)>> = vec![Vec::new(); plan.units.len()];
        for c in &plan.connections {
            let s = need(&mut exchange, &c.from);
            inputs_of[c.to.unit].push((c.to.vr, s));
        }
        let mut observers: Vec<Box<dyn Observer>> = Vec::new();
        for c in &plan.outputs.csv {
            let slots = c
                .columns
                .iter()
                .map(|(_, p)| need(&mut exchange, p.var()))
                .collect();
            let units = c
                .columns
                .iter()
                .map(|(_, p)| plan.unit_of(p.var()).map(str::to_string))
                .collect();
            observers.push(Box::new(CsvObserver::new(
                c, &out_dir, slots, plan.start, units,
            )));
        }
        for v in &plan.outputs.vtk {
            let slots = v
                .variables
                .iter()
                .map(|var| need(&mut exchange, var))
                .collect();
            let unit = v
                .variables
                .first()
                .and_then(|var| plan.unit_of(var))
                .map(str::to_string);
            observers.push(Box::new(VtkObserver::new(
                v, &out_dir, slots, plan.start, unit,
            )));
        }
        let snapshots = &plan.outputs.snapshots;
        if !snapshots.fields.is_empty() {
            let slots = snapshots
                .fields
                .iter()
                .map(|f| need(&mut exchange, &f.variable))
                .collect();
            observers.push(Box::new(SnapshotObserver::new(snapshots, &out_dir, slots)));
        }
        for p in &plan.outputs.profiles {
            let s = need(&mut exchange, &p.variable);
            let w = p.weight.as_ref().map(|w| need(&mut exchange, w));
            let unit = plan.unit_of(&p.variable).map(str::to_string);
            observers.push(Box::new(ProfileObserver::new(p, &out_dir, s, w, unit)));
        }
        let adaptive_slot = plan.adaptive.as_ref().map(|a| need(&mut exchange, &a.from));

        // Instantiate and configure, in stepping order.
        let start_s = ticks_to_seconds(plan.start);
        for &ui in &plan.order {
            let up = &plan.units[ui];
            let mut unit = instantiate(up, registry)?;
            let name = up.name.clone();
            let fail = |action: &str, e: UnitError| RunError::unit(&name, action, e);
            configure(unit.as_mut(), up, start_s, Scope::RUN, |refusal| {
                Err(match refusal {
                    Refusal::Parameter(_, e) => fail("setting a parameter", e),
                    Refusal::Initialization(e) => fail("entering initialization", e),
                })
            })?;
            for (vr, v) in &up.input_defaults {
                unit.set_float64(*vr, v)
                    .map_err(|e| fail("setting an input default", e))?;
            }
            units.push(UnitRuntime {
                name: up.name.clone(),
                unit,
                clock: UnitClock::new(up.every, plan.start),
                start: up.start.unwrap_or(plan.start).max(plan.start),
                inputs: std::mem::take(&mut inputs_of[ui]),
                outputs: std::mem::take(&mut outputs_of[ui]),
                stats: UnitStats {
                    name: up.name.clone(),
                    ..Default::default()
                },
                pending: None,
            });
        }
        // Initial exchange, in order: each unit sees the initial outputs of the
        // units before it (and start values of later ones). A unit with a
        // later start publishes nothing until its first step.
        for u in &mut units {
            u.write_inputs(&exchange)
                .map_err(|e| RunError::unit(&u.name, "setting initial inputs", e))?;
            u.unit
                .exit_initialization()
                .map_err(|e| RunError::unit(&u.name, "leaving initialization", e))?;
            if u.started(plan.start) {
                u.read_outputs(&mut exchange)
                    .map_err(|e| RunError::unit(&u.name, "reading initial outputs", e))?;
            }
        }
        let next_checkpoint = plan.checkpoint.as_ref().map(|c| plan.start + c.every);
        let mut sim = Self {
            t: plan.start,
            stop,
            plan,
            units,
            exchange,
            observers,
            macro_steps: 0,
            rejected: 0,
            next_checkpoint,
            out_dir,
            adaptive_slot,
            checkpoints: VecDeque::new(),
            at_accepted_step: false,
            restarted: false,
            replaced: Vec::new(),
            swept,
            _lock: lock,
        };
        if let Some(path) = &options.restart {
            sim.restore(path)?;
        }
        Ok(sim)
    }

    /// The finished results of an earlier run that this restart replaces
    /// (rewrites from the checkpoint's time on), for a notice before the
    /// first step; empty when not restarted or nothing was finished.
    pub fn replaced_results(&self) -> &[PathBuf] {
        &self.replaced
    }

    /// Temporary files of interrupted writers (processes that no longer
    /// run) removed from the output folder at the start.
    pub fn swept_temporaries(&self) -> &[PathBuf] {
        &self.swept
    }

    /// The finished result files of this plan's outputs present in the
    /// output folder.
    fn finished_results(&self) -> Vec<PathBuf> {
        let o = &self.plan.outputs;
        let names = o
            .csv
            .iter()
            .map(|c| c.file.clone())
            .chain(o.profiles.iter().map(|p| p.file.clone()))
            .chain(o.vtk.iter().map(|v| format!("{}.pvd", v.name)));
        names
            .map(|n| self.out_dir.join(n))
            .filter(|p| p.is_file())
            .collect()
    }

    /// The time the run stops at [ticks] (the scene's, or `--stop-time`).
    pub fn stop(&self) -> Ticks {
        self.stop
    }

    /// The plan being run.
    pub fn plan(&self) -> &Plan {
        &self.plan
    }

    /// The time reached [ticks].
    pub fn time(&self) -> Ticks {
        self.t
    }

    /// The units, in stepping order.
    pub fn units(&mut self) -> &mut [UnitRuntime] {
        &mut self.units
    }

    /// The exchanged values.
    pub fn exchange(&self) -> &Exchange {
        &self.exchange
    }

    fn restore(&mut self, path: &Path) -> Result<(), RunError> {
        let bad = |m: String| RunError::Checkpoint {
            path: path.to_path_buf(),
            message: m,
        };
        let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
        let c = Checkpoint::decode(&bytes).map_err(bad)?;
        if c.fingerprint != self.plan.fingerprint() {
            return Err(bad("it was written by a different scene (units, parameters, connections, algorithm or outputs changed)".into()));
        }
        if c.t >= self.stop {
            return Err(bad(format!(
                "it is at t = {} s, not before the stop time {} s",
                ticks_to_seconds(c.t),
                ticks_to_seconds(self.stop)
            )));
        }
        if c.units.len() != self.units.len() || c.observers.len() != self.observers.len() {
            return Err(bad("it does not match the scene's units and outputs".into()));
        }
        for (u, s) in self.units.iter_mut().zip(&c.units) {
            if u.name != s.name {
                return Err(bad(format!(
                    "unit '{}' expected, found '{}'",
                    u.name, s.name
                )));
            }
            u.unit
                .restore_state(&s.state)
                .map_err(|e| unit_err(u, "restoring its state", e))?;
            u.clock.since = s.since;
            u.clock.reached = s.reached;
            u.stats.steps = s.steps;
            u.stats.skipped = s.skipped;
        }
        self.exchange.restore(&c.slots).map_err(bad)?;
        // A finished run's results (the files, not their `.partial`
        // streams) are rewritten from the checkpoint's time on: say so.
        self.replaced = self.finished_results();
        for (o, s) in self.observers.iter_mut().zip(&c.observers) {
            o.restore(s)?;
        }
        self.t = c.t;
        self.macro_steps = c.macro_steps;
        self.rejected = c.rejected;
        self.next_checkpoint = self.plan.checkpoint.as_ref().map(|_| c.next_checkpoint);
        self.restarted = true;
        self.adopt_earlier_checkpoints();
        Ok(())
    }

    /// After a restart: the checkpoints the earlier run left in the folder, up
    /// to the restart time and oldest first, join the ones this run writes, so
    /// that `keep` counts them all (later ones belong to the abandoned
    /// continuation and are rewritten, identical, as the run passes them).
    fn adopt_earlier_checkpoints(&mut self) {
        let Some(cp) = &self.plan.checkpoint else {
            return;
        };
        let dir = self.out_dir.join(&cp.dir);
        let Ok(entries) = std::fs::read_dir(&dir) else {
            return;
        };
        let mut found: Vec<(Ticks, PathBuf)> = entries
            .filter_map(|e| e.ok())
            .filter_map(|e| {
                let name = e.file_name().into_string().ok()?;
                let t: Ticks = name
                    .strip_prefix("checkpoint_")?
                    .strip_suffix(".ckpt")?
                    .parse()
                    .ok()?;
                (t <= self.t).then(|| (t, e.path()))
            })
            .collect();
        found.sort();
        self.checkpoints = found.into_iter().map(|(_, p)| p).collect();
    }

    /// The checkpoint of the current state, with `next` as the next
    /// checkpoint time.
    fn checkpoint_now(&mut self, next: Ticks) -> Result<Checkpoint, RunError> {
        let mut units = Vec::new();
        for u in &mut self.units {
            let state = u
                .unit
                .save_state()
                .map_err(|e| RunError::unit(&u.name, "saving its state", e))?;
            units.push(UnitCheckpoint {
                name: u.name.clone(),
                since: u.clock.since,
                reached: u.clock.reached,
                steps: u.stats.steps,
                skipped: u.stats.skipped,
                state,
            });
        }
        let mut observers = Vec::new();
        for o in &mut self.observers {
            observers.push(o.save()?);
        }
        Ok(Checkpoint {
            fingerprint: self.plan.fingerprint(),
            t: self.t,
            macro_steps: self.macro_steps,
            rejected: self.rejected,
            next_checkpoint: next,
            units,
            slots: self.exchange.slots().to_vec(),
            observers,
        })
    }

    fn write_checkpoint(&mut self) -> Result<(), RunError> {
        let Some(cp) = self.plan.checkpoint.clone() else {
            return Ok(());
        };
        let mut next = self.next_checkpoint.unwrap_or(self.t);
        while next <= self.t {
            next += cp.every;
        }
        self.next_checkpoint = Some(next);
        let c = self.checkpoint_now(next)?;
        let path = self.checkpoint_path(&cp.dir);
        write_atomic(&path, &c.encode())?;
        self.checkpoints.push_back(path);
        while self.checkpoints.len() > cp.keep as usize {
            if let Some(old) = self.checkpoints.pop_front() {
                let _ = std::fs::remove_file(old);
            }
        }
        Ok(())
    }

    /// The checkpoint file of the current time in the folder `dir` of the
    /// output folder.
    fn checkpoint_path(&self, dir: &str) -> PathBuf {
        self.out_dir
            .join(dir)
            .join(format!("checkpoint_{:020}.ckpt", self.t))
    }

    /// Restores the units' saved states (those that were due) and the
    /// exchange after a failed macro step attempt.
    fn restore_saved(
        &mut self,
        states: &[Option<Vec<u8>>],
        exchange: &Exchange,
    ) -> Result<(), RunError> {
        for (u, s) in self.units.iter_mut().zip(states) {
            if let Some(s) = s {
                u.unit
                    .restore_state(s)
                    .map_err(|e| unit_err(u, "restoring its state for a retry", e))?;
                u.pending = None;
            }
        }
        self.exchange = exchange.clone();
        Ok(())
    }

    /// After a failed step that left the run at its last accepted macro
    /// step: writes a checkpoint of that step (into the scene's checkpoint
    /// folder, `checkpoints` without one; kept whatever `keep` says) and adds
    /// its path to the error, so the run can be continued with `--restart`
    /// once the cause is fixed. The observers' streams stay `.partial`, with
    /// every row up to that step.
    fn fail(&mut self, err: RunError) -> RunError {
        let RunError::StepFailed {
            unit,
            t,
            dt,
            retries,
            message,
            ..
        } = err
        else {
            return err;
        };
        let t_ok = ticks_to_seconds(self.t);
        let recovery = if !self.at_accepted_step {
            String::new()
        } else {
            let dir = self
                .plan
                .checkpoint
                .as_ref()
                .map_or(DEFAULT_CHECKPOINT_DIR, |c| c.dir.as_str())
                .to_string();
            let next = self.next_checkpoint.unwrap_or(self.t);
            let path = self.checkpoint_path(&dir);
            match self
                .checkpoint_now(next)
                .and_then(|c| Ok(write_atomic(&path, &c.encode())?))
            {
                Ok(()) => format!(
                    "; the outputs hold every step up to t = {} s, and {} restarts from there (--restart)",
                    num(t_ok),
                    path.display()
                ),
                Err(e) => format!("; no failure checkpoint could be written: {e}"),
            }
        };
        RunError::StepFailed {
            unit,
            t,
            dt,
            retries,
            message,
            recovery,
        }
    }

    fn next_step(&self) -> Result<Ticks, RunError> {
        let h = self.next_step_unclipped()?;
        // Land exactly on the next unit start, so a unit starts at its time.
        let to_start = self
            .units
            .iter()
            .filter(|u| u.start > self.t)
            .map(|u| u.start - self.t)
            .min();
        Ok(to_start.map_or(h, |d| h.min(d)))
    }

    fn next_step_unclipped(&self) -> Result<Ticks, RunError> {
        match (&self.plan.adaptive, self.adaptive_slot) {
            (Some(a), Some(slot)) => {
                let published = self.exchange.get(slot)[0];
                step_size::adaptive(self.t, self.stop, a, published).map_err(|m| {
                    RunError::StepFailed {
                        unit: self.plan.units[a.from.unit].name.clone(),
                        t: ticks_to_seconds(self.t),
                        dt: 0.0,
                        retries: 0,
                        message: m,
                        recovery: String::new(),
                    }
                })
            }
            _ => Ok(step_size::fixed(
                self.t,
                self.plan.start,
                self.plan.step,
                self.stop,
            )),
        }
    }

    /// One macro step (with retries); returns its length.
    pub fn macro_step(&mut self) -> Result<Ticks, RunError> {
        let mut h = self.next_step()?;
        let retry_on = self.plan.retry.max_retries > 0;
        let min_step = self.plan.adaptive.as_ref().map_or(1, |a| a.min_step);
        let mut attempt = 0;
        loop {
            let end = self.t + h;
            let due: Vec<bool> = self
                .units
                .iter()
                .map(|u| u.started(self.t) && u.clock.due(end, self.stop))
                .collect();
            // Saved every macro step: a retry restores it, and so does a final
            // failure, so that the run stops at its last accepted step (and its
            // failure checkpoint, `run`, is that step's state).
            let saved = {
                let mut states = Vec::new();
                for (i, u) in self.units.iter_mut().enumerate() {
                    states.push(if due[i] {
                        Some(
                            u.unit
                                .save_state()
                                .map_err(|e| unit_err(u, "saving its state", e))?,
                        )
                    } else {
                        None
                    });
                }
                (states, self.exchange.clone())
            };
            let step = MacroStep {
                units: &mut self.units,
                exchange: &mut self.exchange,
                due: &due,
                end,
            };
            let result = match self.plan.algorithm {
                AlgorithmKind::Rokkam => rokkam::macro_step(step),
                AlgorithmKind::Jacobi => jacobi::macro_step(step),
            };
            match result {
                Ok(()) => {
                    for (i, u) in self.units.iter_mut().enumerate() {
                        u.commit(end, due[i]);
                    }
                    self.t = end;
                    self.macro_steps += 1;
                    return Ok(h);
                }
                Err(StepFailure { unit, error }) => {
                    let u = &self.units[unit];
                    let (t, dt) = (
                        ticks_to_seconds(u.clock.reached),
                        ticks_to_seconds(end - u.clock.reached),
                    );
                    let UnitError::StepFailed(message) = error else {
                        let err =
                            RunError::unit(&u.name, format!("stepping from t = {t} s"), error);
                        self.at_accepted_step = self.restore_saved(&saved.0, &saved.1).is_ok();
                        return Err(err);
                    };
                    let smaller = if retry_on {
                        step_size::retry(h, attempt, &self.plan.retry, min_step)
                    } else {
                        None
                    };
                    let Some(smaller) = smaller else {
                        let err = RunError::StepFailed {
                            unit: u.name.clone(),
                            t,
                            dt,
                            retries: attempt,
                            message,
                            recovery: String::new(),
                        };
                        self.at_accepted_step = self.restore_saved(&saved.0, &saved.1).is_ok();
                        return Err(err);
                    };
                    self.restore_saved(&saved.0, &saved.1)?;
                    self.rejected += 1;
                    attempt += 1;
                    h = smaller;
                }
            }
        }
    }

    /// Runs to the stop time; observers write their files.
    pub fn run(&mut self, progress: bool) -> Result<RunSummary, RunError> {
        let wall = Instant::now();
        std::fs::create_dir_all(&self.out_dir).map_err(|e| RunError::io(&self.out_dir, e))?;
        let bar = Progress::new(
            self.plan.start,
            self.stop,
            progress && self.plan.outputs.progress,
        );
        if !self.restarted {
            let s = Sample {
                t: self.t,
                dt: 0,
                last: false,
                exchange: &self.exchange,
            };
            for o in &mut self.observers {
                o.start(&s)?;
            }
        }
        while self.t < self.stop {
            let h = match self.macro_step() {
                Ok(h) => h,
                Err(e) => return Err(self.fail(e)),
            };
            let s = Sample {
                t: self.t,
                dt: h,
                last: self.t >= self.stop,
                exchange: &self.exchange,
            };
            for o in &mut self.observers {
                o.observe(&s)?;
            }
            bar.update(self.t);
            if self.next_checkpoint.is_some_and(|n| self.t >= n) {
                self.write_checkpoint()?;
            }
            if let Some(signal) = crate::interrupt::requested() {
                bar.finish();
                return Err(RunError::Interrupted {
                    signal,
                    t: ticks_to_seconds(self.t),
                });
            }
        }
        bar.finish();
        let mut files = Vec::new();
        let mut warnings = Vec::new();
        for o in &mut self.observers {
            let (f, w) = o.finish()?;
            files.extend(f);
            warnings.extend(w);
        }
        if self.plan.units.iter().all(|u| !u.active) {
            warnings.push("no output reads any unit: nothing was computed (add [[output.csv]] or another observer)".into());
        }
        let _ = Causality::Output;
        Ok(RunSummary {
            scene: self.plan.name.clone(),
            t_end: ticks_to_seconds(self.t),
            macro_steps: self.macro_steps,
            rejected: self.rejected,
            skip: SkipReport {
                not_instantiated: self.plan.skipped_units.clone(),
                units: self.units.iter().map(|u| u.stats.clone()).collect(),
            },
            files,
            checkpoints: self.checkpoints.iter().cloned().collect(),
            warnings,
            wall: wall.elapsed(),
            starts: self
                .units
                .iter()
                .filter(|u| u.start > self.plan.start)
                .map(|u| (u.name.clone(), ticks_to_seconds(u.start)))
                .collect(),
        })
    }
}

/// Checks, instantiates and runs a scene file with the built-in units.
pub fn run_file(path: &Path, options: &RunOptions) -> Result<RunSummary, RunError> {
    let registry = Registry::builtin();
    let plan = crate::scene::check_file_with(path, &registry)?;
    let mut sim = Simulation::new(plan, &registry, options)?;
    sim.run(options.progress)
}
