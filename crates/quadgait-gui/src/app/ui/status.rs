//! What state the run is in, at a glance: the status bar (time, rates, running / paused / failed /
//! fell) and the gait heading; and the record of falls that the gait band paints red.

use egui::{Color32, RichText};

use super::UiState;
use crate::app::worker::Status;
use quadgait_core::analysis::{MAINTAINED_MIN_CYCLES, gait_name};
use quadgait_core::sim::StepSample;
use quadgait_run::style::FELL_RGB;

fn fell_colour() -> Color32 {
    let [r, g, b] = FELL_RGB;
    Color32::from_rgb(r, g, b)
}

/// The spans during which the body lay tipped over (`StepSample::fallen`: tilted past the fall
/// angle), in time order; the last one is open while the body still lies so. A robot pulled onto
/// its side and righted again has one closed span.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Falls {
    /// `(from, to)` in simulated seconds.
    pub spans_s: Vec<(f64, f64)>,
    /// The body lies tipped over now (the last span is open).
    pub now: bool,
}

impl Falls {
    /// Takes in the samples' tilt.
    pub fn extend(&mut self, samples: &[StepSample]) {
        for s in samples {
            match (s.fallen(), self.now) {
                (true, true) => {
                    if let Some(last) = self.spans_s.last_mut() {
                        last.1 = s.t_s;
                    }
                }
                (true, false) => {
                    self.spans_s.push((s.t_s, s.t_s));
                    self.now = true;
                }
                (false, _) => self.now = false,
            }
        }
    }
}

impl UiState {
    /// Whether the body lies tipped over now.
    pub fn fallen(&self) -> bool {
        self.falls.now
    }

    /// The spans in which the body lay tipped over.
    pub fn fall_spans_s(&self) -> &[(f64, f64)] {
        &self.falls.spans_s
    }

    pub(super) fn status_bar(&self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            let t = self.snapshot.as_ref().map_or(0.0, |s| s.t_s);
            ui.label(RichText::new(format!("t = {t:8.2} s")).monospace());
            ui.separator();
            if self.offscreen {
                ui.label("offscreen capture (quadgait capture)");
            } else {
                ui.label(format!("{:.2}× real time", self.real_time_factor));
                ui.separator();
                ui.label(format!("{:.0} steps/s", self.steps_per_s));
                ui.separator();
                ui.label(format!("frame {:.1} ms", self.frame_ms));
                ui.separator();
                self.run_state(ui);
            }
            if self.fallen() {
                ui.separator();
                ui.label(
                    RichText::new("fell: the body is tipped over — Backspace resets")
                        .color(fell_colour())
                        .strong(),
                );
            }
        });
    }

    fn run_state(&self, ui: &mut egui::Ui) {
        match &self.status {
            Status::Running => {
                ui.label(RichText::new("running").color(Color32::from_rgb(40, 150, 60)))
            }
            Status::Paused => {
                ui.label(RichText::new("paused").color(Color32::from_rgb(200, 140, 20)))
            }
            Status::Faulted(why) => ui.label(
                RichText::new(format!("simulation failed: {why} — Backspace resets"))
                    .color(Color32::from_rgb(220, 50, 40))
                    .strong(),
            ),
        };
    }

    /// The gait now, its cycles, and whether it is maintained; "fell" while the body lies
    /// tipped over (the phases of a robot on its side match no gait, which is not the point).
    pub(super) fn gait_heading(&mut self, ui: &mut egui::Ui) {
        ui.heading("Gait");
        if self.fallen() {
            ui.label(
                RichText::new("fell")
                    .size(22.0)
                    .strong()
                    .color(fell_colour()),
            );
            return;
        }
        let gait = gait_name(self.gait.gait);
        ui.horizontal(|ui| {
            ui.label(RichText::new(gait).size(22.0).strong());
            if self.gait.gait.is_some() {
                ui.label(format!("{} cycles", self.gait.cycles));
                if self.gait.cycles >= MAINTAINED_MIN_CYCLES {
                    egui::Frame::new()
                        .fill(Color32::from_rgb(40, 150, 60))
                        .corner_radius(4.0)
                        .inner_margin(egui::Margin::symmetric(6, 2))
                        .show(ui, |ui| {
                            ui.label(RichText::new("maintained").color(Color32::WHITE).strong())
                        });
                }
            }
        });
    }
}
