//! Scrubbing back: the worker keeps a render snapshot every [`KEYFRAME_STEPS`] steps for the UI
//! to show the robot as it was, and a log of every input that acted on the run (slider moves,
//! pushes, the mouse pull), so that resuming from a past step re-simulates the run from its start
//! with the same inputs at the same steps. The simulation is bit-deterministic (the same steps
//! from the same start give the same bits, `tests/it/demo.rs`), so the state reached equals the
//! state recorded then, byte for byte, and at ≈ 200× real time a 1000 s run replays in ~5 s.

use quadgait_core::controller::GaitParams;
use quadgait_core::controller::tegotae::TegotaeParams;
use quadgait_core::sim::{Push, Snapshot};

use super::{Instant, Ray, WorkerState};

/// Steps between two kept render snapshots: 0.1 s at the paper's 10 ms step, the scrub's
/// resolution (and the steps a resume can start from).
pub const KEYFRAME_STEPS: u64 = 10;

/// Most keyframes the UI keeps: 2000 s at [`KEYFRAME_STEPS`], about 30 MB of snapshots; older
/// ones are dropped, so a longer run scrubs back over its last 2000 s.
pub const KEYFRAME_CAP: usize = 20_000;

/// Something that acted on the run between two steps, as the worker applied it.
#[derive(Clone, Debug)]
pub(super) enum Input {
    Params(GaitParams),
    Tegotae(TegotaeParams),
    Push(Push),
    Grab(Ray),
    DragTo(Ray),
    Release,
}

/// The inputs of the current run, each with the step index it was applied before.
#[derive(Default)]
pub(super) struct InputLog {
    inputs: Vec<(u64, Input)>,
    /// A test probe ran on the simulation: what it did is not in the log, so the run cannot be
    /// re-simulated.
    pub(super) unreplayable: bool,
    /// The rule's parameters and the Tegotae values the run started with.
    pub(super) start: Option<(GaitParams, Option<TegotaeParams>)>,
}

impl WorkerState {
    /// Applies `input` now and logs it at the current step.
    pub(super) fn apply_input(&mut self, input: Input) {
        let step = self.session.sim().step_index();
        self.log.inputs.push((step, input.clone()));
        match input {
            Input::Params(p) => self.set_params(p),
            Input::Tegotae(p) => {
                self.tegotae = Some(p);
                self.apply_tegotae();
            }
            Input::Push(p) => self.push(p),
            Input::Grab(ray) => self.grab(ray),
            Input::DragTo(ray) => self.drag_to(ray),
            Input::Release => self.release(),
        }
    }

    /// A render snapshot for the scrub, every [`KEYFRAME_STEPS`] steps.
    pub(super) fn keep_keyframe(&mut self) {
        let sim = self.session.sim();
        if sim.step_index().is_multiple_of(KEYFRAME_STEPS) {
            if self.pending_keyframes.len() >= KEYFRAME_CAP {
                self.pending_keyframes.drain(..KEYFRAME_CAP / 2);
            }
            self.pending_keyframes.push(sim.snapshot());
        }
    }

    /// Re-simulates the run from its start to `step` with the inputs logged before it, then
    /// pauses there; the inputs from `step` on are forgotten (the run goes on from there anew).
    /// The UI gets the replayed run as a new run (its plots, cycles and keyframes refilled).
    pub(super) fn resume_from(&mut self, step: u64) {
        if self.log.unreplayable {
            self.notices
                .push("cannot go back: a test probe changed this run".into());
            return;
        }
        if step > self.session.sim().step_index() {
            return;
        }
        let started = Instant::now();
        let inputs = std::mem::take(&mut self.log.inputs);
        let (params, tegotae) = self.log.start.unwrap_or((self.start_params, self.tegotae));
        self.session.sim_mut().set_params(params);
        self.tegotae = tegotae;
        self.reset();
        let mut pending = inputs.into_iter().filter(|(at, _)| *at < step).peekable();
        while self.fault.is_none() && self.session.sim().step_index() < step {
            let now = self.session.sim().step_index();
            while let Some((_, input)) = pending.next_if(|(at, _)| *at <= now) {
                self.apply_input(input);
            }
            self.step_once();
        }
        self.paused = true;
        self.notices.push(format!(
            "went back to t = {:.1} s (re-simulated in {:.1} s)",
            self.session.sim().time_s(),
            started.elapsed().as_secs_f64()
        ));
    }

    /// Called by every reset: a new run starts with an empty log from the current parameters.
    pub(super) fn start_log(&mut self) {
        let start = (self.session.sim().params(), self.tegotae);
        self.log.inputs.clear();
        self.log.start = Some(start);
    }
}

/// The keyframe nearest to `t_s` among `keyframes` (sorted by time), if any.
pub fn nearest_keyframe(keyframes: &[Snapshot], t_s: f64) -> Option<usize> {
    if keyframes.is_empty() {
        return None;
    }
    let i = keyframes.partition_point(|k| k.t_s < t_s);
    let candidates = [i.saturating_sub(1), i.min(keyframes.len() - 1)];
    candidates.into_iter().min_by(|a, b| {
        let da = (keyframes[*a].t_s - t_s).abs();
        let db = (keyframes[*b].t_s - t_s).abs();
        da.total_cmp(&db)
    })
}
