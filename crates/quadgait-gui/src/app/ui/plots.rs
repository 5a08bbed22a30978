//! The live plots under the 3D view: Δφ of LH, RF, RH behind LF; the toe forces; the footfall
//! diagram (like the paper's Figs. 10–11 and `quadgait plot`), over a chosen time span, and the
//! history they draw from.

use std::f64::consts::TAU;

use egui::{Color32, RichText};
use egui_plot::{Legend, Line, Plot, PlotPoint, PlotPoints, PlotUi, Text, VLine};

use super::UiState;
use super::envelope::{
    self, Columns, PHASE_MARGIN_RAD, Rects, envelope, envelope_line, phase_envelope, phase_rects,
};
use quadgait_core::analysis::{Cycle, Gait, footfalls, phase_differences, stance_intervals};
use quadgait_core::model::Leg;
use quadgait_core::sim::StepSample;
use quadgait_run::run::script::RunEvent;
use quadgait_run::style::{
    CHANGE_MARK_RGB, FELL_RGB, FORCE_RGB, LEG_RGB, gait_band, gait_label, gait_rgb,
};

/// Plot time spans on offer, seconds; `None` is the whole run.
pub const SPANS_S: [Option<f64>; 5] = [Some(5.0), Some(20.0), Some(60.0), Some(300.0), None];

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

    /// Index range of samples within the last `span_s` (all for `None`).
    pub(super) fn window(&self, span_s: Option<f64>) -> (usize, usize) {
        let end = self.t_s.len();
        let start = match (span_s, self.t_s.last()) {
            (Some(span), Some(&last)) => self.t_s.partition_point(|&t| t < last - span),
            _ => 0,
        };
        (start, end)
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

/// The samples a frame draws: indices `start..end` of the history, over the time axis split
/// into pixel columns.
struct Window<'a> {
    h: &'a History,
    start: usize,
    end: usize,
    cols: Columns,
}

impl Window<'_> {
    fn x0_s(&self) -> f64 {
        self.cols.x0_s
    }

    fn x1_s(&self) -> f64 {
        self.cols.x1_s
    }

    fn t_s(&self) -> &[f64] {
        &self.h.t_s[self.start..self.end]
    }

    /// A phase difference as one rectangle per column (and its copies a turn up and down).
    fn phase_rects(&self, v: &[f64]) -> Vec<[f64; 4]> {
        let env = phase_envelope(self.t_s(), &v[self.start..self.end], self.cols);
        env.iter()
            .enumerate()
            .filter_map(|(k, e)| e.map(|r| (k, r)))
            .flat_map(|(k, r)| phase_rects(self.cols.span_s(k), r))
            .collect()
    }

    /// A series as a line through each column's min and max.
    fn line(&self, v: &[f64]) -> PlotPoints<'static> {
        let env = envelope(self.t_s(), &v[self.start..self.end], self.cols);
        envelope_line(self.cols, &env).into()
    }

    /// The intervals where `flags` hold, with gaps shorter than a column closed: a row of the
    /// footfall diagram at the plot's resolution.
    fn bars(&self, flags: &[bool], row: f64, half_height: f64) -> Vec<[f64; 4]> {
        let t_s = self.t_s();
        let gap_s = (self.cols.x1_s - self.cols.x0_s) / self.cols.count as f64;
        let mut bars: Vec<[f64; 4]> = Vec::new();
        for (a, b) in stance_intervals(t_s, flags[self.start..self.end].iter().copied(), 0.0) {
            match bars.last_mut() {
                Some(last) if a - last[1] < gap_s => last[1] = b,
                _ => bars.push([a, b, row - half_height, row + half_height]),
            }
        }
        bars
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
        let columns = (ui.available_width() * ui.ctx().pixels_per_point()) as usize;
        let w = self.plot_window(columns.clamp(64, 4096));
        let avail = ui.available_height();
        dphi_plot(ui, &w, avail * 0.5 - BAND_HEIGHT, &self.events);
        gait_band_plot(ui, &w, &self.cycles, &self.events, self.fall_spans_s());
        gait_legend(ui);
        let avail = ui.available_height();
        ui.columns(2, |cols| {
            forces_plot(&mut cols[0], &w, avail);
            footfall_plot(&mut cols[1], &w, avail);
        });
    }

    fn plot_window(&self, columns: usize) -> Window<'_> {
        let h = &self.history;
        let (start, end) = h.window(self.span_s);
        let (x0, x1) = match (h.t_s.get(start), h.t_s.last()) {
            (Some(&a), Some(&b)) => (a, b.max(a + 1.0)),
            _ => (0.0, 1.0),
        };
        let x0 = match self.span_s {
            Some(span) => (x1 - span).max(0.0),
            None => x0,
        };
        Window {
            h,
            start,
            end,
            cols: Columns {
                x0_s: x0,
                x1_s: x1,
                count: columns,
            },
        }
    }
}

/// A fixed plot: the window's time axis, no dragging, zooming or scrolling.
fn fixed_plot(id: &str, w: &Window, height: f32) -> Plot<'static> {
    Plot::new(id)
        .height(height)
        .default_x_bounds(w.x0_s(), w.x1_s())
        .allow_drag(false)
        .allow_zoom(false)
        .allow_scroll(false)
}

fn set_bounds(p: &mut PlotUi, w: &Window, y: std::ops::RangeInclusive<f64>) {
    p.set_plot_bounds_x(w.x0_s()..=w.x1_s());
    p.set_plot_bounds_y(y);
}

/// The gait band's height, points.
const BAND_HEIGHT: f32 = 34.0;

fn rgb(c: [u8; 3]) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

/// A vertical line at each event in view: grey for a slider move, the force colour for a push.
/// The legend names the two kinds, not each event.
fn event_marks(p: &mut PlotUi, w: &Window, events: &[RunEvent]) {
    for (k, e) in events.iter().enumerate() {
        let t = e.at_s();
        if t < w.x0_s() || t > w.x1_s() {
            continue;
        }
        let (name, colour) = match e {
            RunEvent::Change(_) => ("change", rgb(CHANGE_MARK_RGB)),
            RunEvent::Push(_) => ("push", rgb(FORCE_RGB)),
        };
        p.vline(
            VLine::new(name, t)
                .id(("event", k))
                .color(colour)
                .width(1.5),
        );
    }
}

/// Average width of a label character in the band, points (for laying labels out apart).
const LABEL_CHAR_W: f32 = 6.5;

/// The events' labels, left to right, each only where it clears the one before it: a slider
/// dragged through many values, or pushes in quick succession, never print over each other.
pub fn label_slots(xs_px: &[f32], widths_px: &[f32], gap_px: f32) -> Vec<bool> {
    let mut next_free = f32::MIN;
    xs_px
        .iter()
        .zip(widths_px)
        .map(|(&x, &w)| {
            let fits = x >= next_free;
            if fits {
                next_free = x + w + gap_px;
            }
            fits
        })
        .collect()
}

/// One coloured segment per LF cycle, in the charts' gait colours, the fall in red from the
/// moment the body tipped over, and the events' marks with the labels that fit: which gait each
/// cycle was, and what was done when.
fn gait_band_plot(
    ui: &mut egui::Ui,
    w: &Window,
    cycles: &[Cycle],
    events: &[RunEvent],
    falls_s: &[(f64, f64)],
) {
    let first = cycles.partition_point(|c| c.end_s < w.x0_s());
    fixed_plot("gait band", w, BAND_HEIGHT)
        .show_axes([false, false])
        .show_grid([false, false])
        .show_x(false)
        .show_y(false)
        .show(ui, |p| {
            set_bounds(p, w, -1.0..=1.0);
            let mut by_colour: Vec<(Option<Gait>, Vec<[f64; 4]>)> = Vec::new();
            for seg in gait_band(&cycles[first..]) {
                let rect = [seg.start_s.max(w.x0_s()), seg.end_s, -0.45, 0.45];
                match by_colour.iter_mut().find(|(g, _)| *g == seg.gait) {
                    Some((_, rects)) => rects.push(rect),
                    None => by_colour.push((seg.gait, vec![rect])),
                }
            }
            for (gait, rects) in by_colour {
                let name = gait.map_or("no gait".into(), gait_label);
                p.add(Rects::new(name, rects, rgb(gait_rgb(gait))));
            }
            let falls: Vec<[f64; 4]> = falls_s
                .iter()
                .filter(|(a, b)| *b >= w.x0_s() && *a <= w.x1_s())
                .map(|&(a, b)| [a.max(w.x0_s()), b, -0.45, 0.45])
                .collect();
            if !falls.is_empty() {
                p.add(Rects::new("fell", falls, rgb(FELL_RGB)));
            }
            event_marks(p, w, events);
            let shown: Vec<&RunEvent> = events
                .iter()
                .filter(|e| (w.x0_s()..=w.x1_s()).contains(&e.at_s()))
                .collect();
            let xs: Vec<f32> = shown
                .iter()
                .map(|e| envelope::px(p.transform(), e.at_s(), 0.0).x)
                .collect();
            let widths: Vec<f32> = shown
                .iter()
                .map(|e| e.label().chars().count() as f32 * LABEL_CHAR_W)
                .collect();
            for (k, (e, fits)) in shown.iter().zip(label_slots(&xs, &widths, 4.0)).enumerate() {
                if fits {
                    p.text(
                        Text::new("event label", PlotPoint::new(e.at_s(), 0.0), e.label())
                            .id(("event label", k))
                            .anchor(egui::Align2::LEFT_CENTER)
                            .color(Color32::BLACK),
                    );
                }
            }
        });
}

/// Every colour the gait band can show, named: each gait the classifier emits, no gait, fell.
fn gait_legend(ui: &mut egui::Ui) {
    ui.horizontal_wrapped(|ui| {
        ui.spacing_mut().item_spacing.x = 4.0;
        let swatch = |ui: &mut egui::Ui, colour: [u8; 3], name: &str| {
            ui.label(RichText::new("■").color(rgb(colour)));
            ui.label(RichText::new(name).small());
            ui.add_space(6.0);
        };
        for g in Gait::ALL {
            swatch(ui, gait_rgb(Some(g)), &gait_label(g));
        }
        swatch(ui, gait_rgb(None), "no gait");
        swatch(ui, FELL_RGB, "fell");
    });
}

/// π/2 steps on the Δφ axis, labelled 0, π/2, π, 3π/2, 2π.
fn half_pi_marks(input: egui_plot::GridInput) -> Vec<egui_plot::GridMark> {
    let (lo, hi) = input.bounds;
    let step = std::f64::consts::FRAC_PI_2;
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last)
        .map(|k| egui_plot::GridMark {
            value: k as f64 * step,
            step_size: if k % 2 == 0 { 2.0 * step } else { step },
        })
        .collect()
}

/// The label of a multiple of π/2.
pub fn half_pi_label(value_rad: f64) -> String {
    let k = (value_rad / std::f64::consts::FRAC_PI_2).round() as i64;
    match k {
        0 => "0".into(),
        1 => "π/2".into(),
        2 => "π".into(),
        4 => "2π".into(),
        k if k % 2 == 0 => format!("{}π", k / 2),
        k => format!("{k}π/2"),
    }
}

fn dphi_plot(ui: &mut egui::Ui, w: &Window, height: f32, events: &[RunEvent]) {
    let (lo, hi) = (-PHASE_MARGIN_RAD, TAU + PHASE_MARGIN_RAD);
    fixed_plot("dphi", w, height)
        .legend(Legend::default())
        .default_y_bounds(lo, hi)
        .y_grid_spacer(half_pi_marks)
        .y_axis_formatter(|m, _| half_pi_label(m.value))
        .y_axis_label("Δφ behind LF")
        .show(ui, |p| {
            set_bounds(p, w, lo..=hi);
            event_marks(p, w, events);
            for (k, dphi) in w.h.dphi.iter().enumerate() {
                p.add(
                    Rects::new(
                        Leg::ALL[k + 1].label(),
                        w.phase_rects(dphi),
                        LEG_COLOURS[k + 1],
                    )
                    .min_px(2.0),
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
                p.line(Line::new(Leg::ALL[i].label(), w.line(forces)).color(LEG_COLOURS[i]));
            }
        });
}

/// One bar per stance interval, a row per leg (LF on top), and inside it a white core where a
/// swing touches the floor; intervals closer than a pixel column merge.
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
            let mut touching = Vec::new();
            for (i, stance) in w.h.stance.iter().enumerate() {
                let row = (3 - i) as f64;
                p.add(Rects::new(
                    Leg::ALL[i].label(),
                    w.bars(stance, row, 0.25),
                    LEG_COLOURS[i],
                ));
                touching.extend(w.bars(&w.h.swing_touch[i], row, 0.08));
            }
            p.add(Rects::new("swing touching", touching, SWING_TOUCH_COLOUR));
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
