//! The live plots under the 3D view: Δφ of LH, RF, RH behind LF; the toe forces; the footfall
//! diagram (like the paper's Figs. 10–11 and `quadgait plot`), over a chosen time span, and the
//! history they draw from.

use std::f64::consts::TAU;

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, PlotUi, Points, Text, VLine};

use super::UiState;
use quadgait_core::analysis::{Cycle, footfalls, phase_differences, stance_intervals};
use quadgait_core::model::Leg;
use quadgait_core::sim::StepSample;
use quadgait_run::run::script::RunEvent;
use quadgait_run::style::{CHANGE_MARK_RGB, FORCE_RGB, LEG_RGB, gait_band, gait_label};

/// Plot time spans on offer, seconds; `None` is the whole run.
pub const SPANS_S: [Option<f64>; 5] = [Some(5.0), Some(20.0), Some(60.0), Some(300.0), None];

/// Most points drawn per plotted series (the history is decimated to this). Every marker is a
/// handful of small triangles, which a software rasteriser pays for one by one: 4000 per
/// series cost 40 ms a frame on lavapipe.
pub const MAX_PLOT_POINTS: usize = 1500;

/// Most samples the plots keep (≈ 60 MB); see [`History::extend`].
pub const MAX_HISTORY: usize = 1_000_000;

/// Leg colours in the plots (LF, LH, RF, RH): [`quadgait_run::style::LEG_RGB`], like the PNG charts.
pub const LEG_COLOURS: [Color32; 4] = {
    let c = LEG_RGB;
    [
        Color32::from_rgb(c[0][0], c[0][1], c[0][2]),
        Color32::from_rgb(c[1][0], c[1][1], c[1][2]),
        Color32::from_rgb(c[2][0], c[2][1], c[2][2]),
        Color32::from_rgb(c[3][0], c[3][1], c[3][2]),
    ]
};

/// The footfall diagram's mark of a swing that touches ([`quadgait_run::style::SWING_TOUCH_RGB`]).
const SWING_TOUCH_COLOUR: Color32 = {
    let [r, g, b] = quadgait_run::style::SWING_TOUCH_RGB;
    Color32::from_rgb(r, g, b)
};

/// The run's series as the plots want them, appended from the worker's samples.
#[derive(Clone, Debug, Default)]
pub struct History {
    /// Sample times.
    pub t_s: Vec<f64>,
    /// Δφ of LH, RF, RH relative to LF, in [0, 2π).
    pub dphi: [Vec<f64>; 3],
    /// N_i.
    pub forces_n: [Vec<f64>; 4],
    /// Stance by toe force.
    pub stance: [Vec<bool>; 4],
    /// The toe touches while its phase is in swing (φ < π): the rule's premise broken.
    pub swing_touch: [Vec<bool>; 4],
}

impl History {
    /// Appends samples; past [`MAX_HISTORY`] the older half is thinned to every other sample, so
    /// an hours-long run keeps its whole-run view in bounded memory.
    pub fn extend(&mut self, samples: &[StepSample], contact_threshold_n: f64) {
        if self.t_s.len() + samples.len() > MAX_HISTORY {
            self.thin_older_half();
        }
        for s in samples {
            self.t_s.push(s.t_s);
            let d = phase_differences(s.phases);
            for (k, v) in d.iter().enumerate() {
                self.dphi[k].push(v.rem_euclid(TAU));
            }
            let st = footfalls(s.normal_forces_n, contact_threshold_n);
            for (i, stance) in st.into_iter().enumerate() {
                self.forces_n[i].push(s.normal_forces_n[i]);
                self.stance[i].push(stance);
                self.swing_touch[i].push(stance && s.phases[i].is_swing());
            }
        }
    }

    fn thin_older_half(&mut self) {
        let half = self.t_s.len() / 2;
        fn thin<T: Copy>(v: &mut Vec<T>, half: usize) {
            let recent = v.split_off(half);
            let mut kept: Vec<T> = v.iter().step_by(2).copied().collect();
            kept.extend(recent);
            *v = kept;
        }
        thin(&mut self.t_s, half);
        for v in &mut self.dphi {
            thin(v, half);
        }
        for v in &mut self.forces_n {
            thin(v, half);
        }
        for v in self.stance.iter_mut().chain(&mut self.swing_touch) {
            thin(v, half);
        }
    }

    /// Index range of samples within the last `span_s` (all for `None`), and a stride that keeps
    /// it under [`MAX_PLOT_POINTS`].
    pub(super) fn window(&self, span_s: Option<f64>) -> (usize, usize, usize) {
        let end = self.t_s.len();
        let start = match (span_s, self.t_s.last()) {
            (Some(span), Some(&last)) => self.t_s.partition_point(|&t| t < last - span),
            _ => 0,
        };
        let stride = (end - start).div_ceil(MAX_PLOT_POINTS).max(1);
        (start, end, stride)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t_s.len()
    }

    /// No samples yet.
    pub fn is_empty(&self) -> bool {
        self.t_s.is_empty()
    }
}

/// The samples a frame draws: indices `start..end` of the history, every `stride`-th, over the
/// time axis `x0_s..=x1_s`.
struct Window<'a> {
    h: &'a History,
    start: usize,
    end: usize,
    stride: usize,
    x0_s: f64,
    x1_s: f64,
}

impl Window<'_> {
    fn series(&self, v: &[f64]) -> PlotPoints<'static> {
        (self.start..self.end)
            .step_by(self.stride)
            .map(|i| [self.h.t_s[i], v[i]])
            .collect()
    }
}

impl UiState {
    /// The span buttons, then the three plots.
    pub(super) fn plots(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.label("span");
            for span in SPANS_S {
                let name = span.map_or("whole run".into(), |s| format!("{s:.0} s"));
                if ui.selectable_label(self.span_s == span, name).clicked() {
                    self.span_s = span;
                }
            }
            ui.label(RichText::new(format!("{} samples", self.history.len())).weak());
        });
        let w = self.plot_window();
        let avail = ui.available_height();
        dphi_plot(ui, &w, avail * 0.5 - BAND_HEIGHT, &self.events);
        gait_band_plot(ui, &w, &self.cycles, &self.events);
        let avail = ui.available_height();
        ui.columns(2, |cols| {
            forces_plot(&mut cols[0], &w, avail);
            footfall_plot(&mut cols[1], &w, avail);
        });
    }

    fn plot_window(&self) -> Window<'_> {
        let h = &self.history;
        let (start, end, stride) = h.window(self.span_s);
        let (x0, x1) = match (h.t_s.get(start), h.t_s.last()) {
            (Some(&a), Some(&b)) => (a, b.max(a + 1.0)),
            _ => (0.0, 1.0),
        };
        let x0 = match self.span_s {
            Some(span) => x0.min(x1 - span).max(0.0).min(x1 - span),
            None => x0,
        };
        Window {
            h,
            start,
            end,
            stride,
            x0_s: x0,
            x1_s: x1,
        }
    }
}

/// A fixed plot: the window's time axis, no dragging, zooming or scrolling.
fn fixed_plot(id: &str, w: &Window, height: f32) -> Plot<'static> {
    Plot::new(id)
        .height(height)
        .default_x_bounds(w.x0_s, w.x1_s)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
}

fn set_bounds(p: &mut PlotUi, w: &Window, y: std::ops::RangeInclusive<f64>) {
    p.set_plot_bounds_x(w.x0_s..=w.x1_s);
    p.set_plot_bounds_y(y);
}

/// The gait band's height, points.
const BAND_HEIGHT: f32 = 34.0;

fn rgb(c: [u8; 3]) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

/// A vertical line at each event in view: grey for a slider move, the force colour for a push.
fn event_marks(p: &mut PlotUi, w: &Window, events: &[RunEvent]) {
    for (k, e) in events.iter().enumerate() {
        let t = e.at_s();
        if t < w.x0_s || t > w.x1_s {
            continue;
        }
        let colour = match e {
            RunEvent::Change(_) => rgb(CHANGE_MARK_RGB),
            RunEvent::Push(_) => rgb(FORCE_RGB),
        };
        p.vline(
            VLine::new(e.label(), t)
                .id(("event", k))
                .color(colour)
                .width(1.5),
        );
    }
}

/// One coloured segment per LF cycle, in the charts' gait colours, with the events' marks and
/// their labels: which gait each cycle was, and what was done when.
fn gait_band_plot(ui: &mut egui::Ui, w: &Window, cycles: &[Cycle], events: &[RunEvent]) {
    let first = cycles.partition_point(|c| c.end_s < w.x0_s);
    fixed_plot("gait band", w, BAND_HEIGHT)
        .show_axes([false, false])
        .show_grid([false, false])
        .show_x(false)
        .show_y(false)
        .show(ui, |p| {
            set_bounds(p, w, -1.0..=1.0);
            for (k, seg) in gait_band(&cycles[first..]).into_iter().enumerate() {
                let name = seg.gait.map_or("no gait".into(), gait_label);
                p.line(
                    Line::new(name, vec![[seg.start_s.max(w.x0_s), 0.0], [seg.end_s, 0.0]])
                        .id(("band", k))
                        .width(BAND_HEIGHT * 0.45)
                        .color(rgb(seg.rgb())),
                );
            }
            event_marks(p, w, events);
            for (k, e) in events.iter().enumerate() {
                if (w.x0_s..=w.x1_s).contains(&e.at_s()) {
                    p.text(
                        Text::new(e.label(), PlotPoint::new(e.at_s(), 0.0), e.label())
                            .id(("event label", k))
                            .anchor(egui::Align2::LEFT_CENTER)
                            .color(Color32::BLACK),
                    );
                }
            }
        });
}

fn dphi_plot(ui: &mut egui::Ui, w: &Window, height: f32, events: &[RunEvent]) {
    fixed_plot("dphi", w, height)
        .legend(Legend::default())
        .include_y(0.0)
        .include_y(TAU)
        .default_y_bounds(0.0, TAU)
        .y_axis_label("Δφ vs LF (rad)")
        .show(ui, |p| {
            set_bounds(p, w, 0.0..=TAU);
            event_marks(p, w, events);
            for (k, dphi) in w.h.dphi.iter().enumerate() {
                p.points(
                    Points::new(Leg::ALL[k + 1].label(), w.series(dphi))
                        .color(LEG_COLOURS[k + 1])
                        .radius(1.5),
                );
            }
        });
}

fn forces_plot(ui: &mut egui::Ui, w: &Window, height: f32) {
    fixed_plot("forces", w, height)
        .legend(Legend::default())
        .y_axis_label("N (newtons)")
        .show(ui, |p| {
            set_bounds(p, w, -0.5..=10.0);
            for (i, forces) in w.h.forces_n.iter().enumerate() {
                p.line(Line::new(Leg::ALL[i].label(), w.series(forces)).color(LEG_COLOURS[i]));
            }
        });
}

/// One thick bar per stance interval, a row per leg (LF on top), at full resolution (a few
/// dozen shapes).
fn footfall_plot(ui: &mut egui::Ui, w: &Window, height: f32) {
    fixed_plot("footfalls", w, height)
        .y_axis_label("stance")
        .show_grid([true, false])
        .y_axis_formatter(|m, _| {
            let i = m.value.round() as i64;
            if (0..4).contains(&i) && (m.value - i as f64).abs() < 1e-6 {
                Leg::ALL[3 - i as usize].label().into()
            } else {
                String::new()
            }
        })
        .show(ui, |p| {
            set_bounds(p, w, -0.6..=3.6);
            for (i, stance) in w.h.stance.iter().enumerate() {
                let row = (3 - i) as f64;
                let t_s = &w.h.t_s[w.start..w.end];
                let intervals = stance_intervals(t_s, stance[w.start..w.end].iter().copied(), 0.0);
                for (k, (a, b)) in intervals.into_iter().enumerate() {
                    p.line(
                        Line::new(Leg::ALL[i].label(), vec![[a, row], [b, row]])
                            .id(("stance", i, k))
                            .width(7.0)
                            .color(LEG_COLOURS[i]),
                    );
                }
                // A swing that touches: a white core inside the bar, so a dragging foot shows
                // as a striped bar instead of passing for a stance.
                let touches = w.h.swing_touch[i][w.start..w.end].iter().copied();
                for (k, (a, b)) in stance_intervals(t_s, touches, 0.0).into_iter().enumerate() {
                    p.line(
                        Line::new("swing touching", vec![[a, row], [b, row]])
                            .id(("swing touching", i, k))
                            .width(3.0)
                            .color(SWING_TOUCH_COLOUR),
                    );
                }
            }
        });
}

#[cfg(test)]
mod tests {
    use super::*;
    use quadgait_core::controller::Phase;

    fn sample(t_s: f64) -> StepSample {
        StepSample {
            t_s,
            phases: [Phase(0.0), Phase(1.0), Phase(2.0), Phase(3.0)],
            normal_forces_n: [1.0, 0.0, 2.0, 0.0],
            body_position_m: glam::DVec3::ZERO,
            body_up_z: 1.0,
            body_heading_xy: glam::DVec2::X,
            external_force_n: glam::DVec3::ZERO,
            legs: None,
        }
    }

    #[test]
    fn a_long_history_is_thinned_not_grown() {
        let mut h = History::default();
        let batch: Vec<StepSample> = (0..1000).map(|i| sample(i as f64 * 0.01)).collect();
        for k in 0..1500 {
            let b: Vec<StepSample> = batch
                .iter()
                .map(|s| sample(s.t_s + k as f64 * 10.0))
                .collect();
            h.extend(&b, 0.05);
        }
        assert!(h.len() <= MAX_HISTORY, "{}", h.len());
        assert_eq!(h.t_s[0], 0.0, "the start of the run is kept");
        let n = h.len();
        assert!(
            (h.t_s[n - 1] - h.t_s[n - 2] - 0.01).abs() < 1e-9,
            "recent samples at full rate"
        );
        assert!(h.t_s.windows(2).all(|w| w[1] > w[0]), "still in time order");
        assert_eq!(h.stance[0].len(), n);
    }
}
