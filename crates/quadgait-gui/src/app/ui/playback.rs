//! Playback: pause, step, reset, fast-forward, the speed, the keyboard for them, and scrubbing
//! back. The worker sends a render snapshot every [`KEYFRAME_STEPS`] steps; dragging the time
//! slider pauses the run and shows the robot as it was at that keyframe, and resuming from there
//! asks the worker to re-simulate the run up to that step (`SimCommand::ResumeFrom`), which
//! reproduces it bit for bit, and to go on from it.

use super::{Action, UiState};
use crate::app::worker::{KEYFRAME_CAP, KEYFRAME_STEPS, SPEEDS, SimCommand, nearest_keyframe};
use quadgait_core::sim::{Snapshot, StepSample};

/// Each leg's phase unwrapped over every step sample the UI was given: whole turns since the
/// run started (the legs' step count, which the web page reports; per frame the phase can
/// advance by more than half a turn, per 10 ms sample it cannot).
#[derive(Clone, Debug, Default)]
pub struct PhaseTurns {
    /// Turns per leg, LF, LH, RF, RH.
    pub turns: [f64; 4],
    last: Option<[f64; 4]>,
}

impl PhaseTurns {
    /// Adds the samples' phase advances.
    pub fn extend(&mut self, samples: &[StepSample]) {
        use std::f64::consts::{PI, TAU};
        for s in samples {
            let now = s.phases.map(|p| p.0);
            if let Some(was) = self.last {
                for ((turn, n), w) in self.turns.iter_mut().zip(now).zip(was) {
                    *turn += ((n - w + PI).rem_euclid(TAU) - PI) / TAU;
                }
            }
            self.last = Some(now);
        }
    }
}

/// The keyframes of the run shown, and where the user scrubbed to.
#[derive(Default)]
pub struct Timeline {
    /// Render snapshots, oldest first, at most [`KEYFRAME_CAP`].
    pub keyframes: Vec<Snapshot>,
    /// The keyframe shown instead of the live state, while scrubbing.
    pub scrub: Option<usize>,
    /// The worker's latest snapshot while a keyframe is shown: shown again on "back to live".
    pub latest: Option<Snapshot>,
}

impl Timeline {
    /// Adds the worker's new keyframes, dropping the oldest beyond the cap (the scrub index
    /// follows its keyframe).
    pub fn extend(&mut self, keyframes: Vec<Snapshot>) {
        self.keyframes.extend(keyframes);
        let excess = self.keyframes.len().saturating_sub(KEYFRAME_CAP);
        if excess > 0 {
            self.keyframes.drain(..excess);
            self.scrub = self.scrub.map(|i| i.saturating_sub(excess));
        }
    }

    /// Showing a past keyframe rather than the live state.
    pub fn scrubbing(&self) -> bool {
        self.scrub.is_some()
    }
}

impl UiState {
    /// Shows the keyframe nearest to `t_s` (the run pauses; nothing is re-simulated yet).
    /// Returns the pause to send if the run was going.
    pub fn scrub_to(&mut self, t_s: f64) -> Option<Action> {
        let i = nearest_keyframe(&self.timeline.keyframes, t_s)?;
        if !self.timeline.scrubbing() {
            self.timeline.latest = self.snapshot.take();
        }
        self.timeline.scrub = Some(i);
        self.snapshot = Some(self.timeline.keyframes[i].clone());
        (!self.paused).then(|| {
            self.paused = true;
            Action::Sim(SimCommand::Pause)
        })
    }

    /// Back to the live state, where the run was paused.
    pub fn back_to_live(&mut self) {
        if self.timeline.scrub.take().is_some() {
            self.snapshot = self.timeline.latest.take().or(self.snapshot.take());
        }
    }

    /// Goes on from the keyframe shown: the worker re-simulates up to it and runs on.
    fn resume_from_scrub(&mut self, actions: &mut Vec<Action>) {
        if let Some(i) = self.timeline.scrub.take() {
            let step = self.timeline.keyframes[i].step_index;
            self.timeline.latest = None;
            actions.push(Action::Sim(SimCommand::ResumeFrom(step)));
        }
        self.paused = false;
        actions.push(Action::Sim(SimCommand::Resume));
    }

    pub(super) fn shortcuts(&mut self, ctx: &egui::Context, actions: &mut Vec<Action>) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let (space, right, left, back, f11) = ctx.input(|i| {
            (
                i.key_pressed(egui::Key::Space),
                i.key_pressed(egui::Key::ArrowRight),
                i.key_pressed(egui::Key::ArrowLeft),
                i.key_pressed(egui::Key::Backspace),
                i.key_pressed(egui::Key::F11),
            )
        });
        if f11 {
            actions.push(Action::ToggleFullscreen);
        }
        if space {
            self.toggle_pause(actions);
        }
        let shown_t = self.snapshot.as_ref().map(|s| s.t_s);
        let keyframe_s = 0.01 * KEYFRAME_STEPS as f64;
        match (right, left, shown_t) {
            (true, _, Some(t)) if self.timeline.scrubbing() => {
                actions.extend(self.scrub_to(t + keyframe_s));
            }
            (true, _, _) if self.paused => actions.push(Action::Sim(SimCommand::Step)),
            (_, true, Some(t)) => actions.extend(self.scrub_to(t - keyframe_s)),
            _ => {}
        }
        if back {
            self.back_to_live();
            actions.push(Action::Sim(SimCommand::Reset));
        }
    }

    /// Space and the pause button: pause, resume, or, while scrubbing, resume from the keyframe
    /// shown.
    pub(super) fn toggle_pause(&mut self, actions: &mut Vec<Action>) {
        if self.timeline.scrubbing() || self.paused {
            self.resume_from_scrub(actions);
        } else {
            self.paused = true;
            actions.push(Action::Sim(SimCommand::Pause));
        }
    }

    /// Pause, step, reset, fast-forward, the speed and the time slider.
    pub(super) fn simulation_controls(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        ui.heading("Simulation");
        ui.horizontal(|ui| {
            let label = match (self.timeline.scrubbing(), self.paused) {
                (true, _) => "resume from here",
                (false, true) => "resume",
                (false, false) => "pause",
            };
            if ui.button(label).on_hover_text("Space").clicked() {
                self.toggle_pause(actions);
            }
            if ui
                .add_enabled(
                    self.paused && !self.timeline.scrubbing(),
                    egui::Button::new("step"),
                )
                .on_hover_text("→")
                .clicked()
            {
                actions.push(Action::Sim(SimCommand::Step));
            }
            if ui.button("reset").on_hover_text("Backspace").clicked() {
                self.back_to_live();
                actions.push(Action::Sim(SimCommand::Reset));
            }
        });
        self.time_slider(ui, actions);
        let ff = if self.fast_forward {
            "fast-forwarding…"
        } else {
            "▶▶ to a maintained gait"
        };
        if ui
            .add_enabled(!self.fast_forward, egui::Button::new(ff))
            .on_hover_text("run at max speed until the gait label says maintained, then return")
            .clicked()
        {
            actions.push(Action::Sim(SimCommand::FastForward));
        }
        egui::ComboBox::from_label("speed")
            .selected_text(self.speed.label())
            .show_ui(ui, |ui| {
                for s in SPEEDS {
                    if ui.selectable_label(self.speed == s, s.label()).clicked() {
                        self.speed = s;
                        actions.push(Action::Sim(SimCommand::SetSpeed(s)));
                    }
                }
            });
    }

    /// The run's time axis: drag back to see the robot as it was (← and → by 0.1 s).
    fn time_slider(&mut self, ui: &mut egui::Ui, actions: &mut Vec<Action>) {
        let (Some(first), Some(last)) = (
            self.timeline.keyframes.first().map(|k| k.t_s),
            self.timeline.keyframes.last().map(|k| k.t_s),
        ) else {
            return;
        };
        let live_t = self
            .timeline
            .latest
            .as_ref()
            .or(self.snapshot.as_ref())
            .map_or(last, |s| s.t_s);
        let shown_t = self.snapshot.as_ref().map_or(last, |s| s.t_s);
        let mut t = shown_t;
        ui.horizontal(|ui| {
            // The range reaches the time shown (the live state runs up to a keyframe ahead of
            // the last one), so the slider never clamps it: a clamp would read as a scrub.
            let slider = egui::Slider::new(&mut t, first..=last.max(shown_t).max(first + 1e-3))
                .text("t, s")
                // No rounding and no clamping: either would change the shown time each frame
                // (egui's slider sets a rounded or clamped value back), which reads as a scrub.
                .clamping(egui::SliderClamping::Never)
                .custom_formatter(|t, _| format!("{t:.1}"));
            let response = ui.add(slider).on_hover_text(
                "scrub back: drag to see the robot as it was (← →: 0.1 s); \
                 \"resume from here\" re-simulates the run up to that moment and goes on from it",
            );
            if response.changed() && t != shown_t {
                actions.extend(self.scrub_to(t));
            }
            if ui
                .add_enabled(self.timeline.scrubbing(), egui::Button::new("live"))
                .on_hover_text(format!(
                    "back to t = {live_t:.1} s, where the run is paused"
                ))
                .clicked()
            {
                self.back_to_live();
            }
        });
    }
}
