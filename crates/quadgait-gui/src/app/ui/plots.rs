//! The live plots under the 3D view: Δφ of LH, RF, RH behind LF; the toe forces; the footfall
//! diagram (like the paper's Figs. 10–11 and `quadgait plot`), over a chosen time span, and the
//! history they draw from.

use std::f64::consts::TAU;

use egui::{Color32, RichText};
use egui_plot::{Legend, Plot, PlotUi};

use super::UiState;
use super::envelope::{Columns, PHASE_MARGIN_RAD, Rects, envelope, phase_envelope, phase_rects};
use super::raster::{DataLayer, LayerKey, last_frame};
use super::underlay::Underlay;
use quadgait_core::analysis::{footfalls, phase_differences, stance_intervals};
use quadgait_core::model::Leg;
use quadgait_core::sim::StepSample;
use quadgait_run::run::script::RunEvent;
use quadgait_run::style::LEG_RGB;

mod gait_band;
pub use gait_band::label_slots;
use gait_band::{BAND_HEIGHT, event_marks, gait_band_plot, gait_legend};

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

    /// A series' min and max in each column.
    fn envelope(&self, v: &[f64]) -> Vec<Option<(f64, f64)>> {
        envelope(self.t_s(), &v[self.start..self.end], self.cols)
    }

    /// What a data image of plot `id` over this window would be drawn from, with the series
    /// `names` (any hidden in the legend left out); `None` before the plot's first frame.
    fn layer_key(&self, ctx: &egui::Context, id: &str, names: &[&str]) -> Option<LayerKey> {
        let (size_px, shown) = last_frame(ctx, plot_id(id), names);
        Some(LayerKey {
            samples: self.end - self.start,
            x_s: (self.x0_s(), self.x1_s()),
            size_px: size_px?,
            shown,
        })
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
        let mut layers = std::mem::take(&mut self.plot_layers);
        let mut underlays = Vec::new();
        let w = self.plot_window(columns.clamp(64, 4096));
        let avail = ui.available_height();
        underlays.extend(dphi_plot(
            ui,
            &w,
            avail * 0.5 - BAND_HEIGHT,
            &self.events,
            &mut layers.dphi,
        ));
        gait_band_plot(ui, &w, &self.cycles, &self.events, self.fall_spans_s());
        gait_legend(ui);
        let avail = ui.available_height();
        ui.columns(2, |cols| {
            underlays.extend(forces_plot(&mut cols[0], &w, avail, &mut layers.forces));
            underlays.extend(footfall_plot(
                &mut cols[1],
                &w,
                avail,
                &mut layers.footfalls,
            ));
        });
        self.plot_layers = layers;
        self.underlays.extend(underlays);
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

/// The three data plots' images, kept between frames.
pub struct PlotLayers {
    dphi: DataLayer,
    forces: DataLayer,
    footfalls: DataLayer,
}

impl Default for PlotLayers {
    fn default() -> Self {
        PlotLayers {
            dphi: DataLayer::new(0),
            forces: DataLayer::new(1),
            footfalls: DataLayer::new(2),
        }
    }
}

/// The egui id of plot `id`: fixed, so its memory (last frame's size, the legend's hidden
/// series) can be read before it is shown.
fn plot_id(id: &str) -> egui::Id {
    egui::Id::unique(("quadgait plot", id))
}

/// A legend entry with nothing drawn: the series itself is in the plot's data image.
fn legend_entry(p: &mut PlotUi, name: &str, colour: Color32) {
    p.add(Rects::new(name, Vec::new(), colour));
}

/// A data plot: its series are an underlay drawn on the plot's background
/// ([`DataLayer::underlay`]), so the plot paints no background of its own over them.
fn data_plot(id: &str, w: &Window, height: f32) -> Plot<'static> {
    fixed_plot(id, w, height).show_background(false)
}

/// The underlay of a data plot shown with `response`, from `layer` for `key` (`None` before the
/// plot's first frame).
fn data_underlay<R>(
    ui: &egui::Ui,
    response: &egui_plot::PlotResponse<R>,
    layer: &mut DataLayer,
    key: Option<LayerKey>,
    y: (f64, f64),
    draw: impl FnOnce(&mut super::raster::Canvas, &[bool]),
) -> Option<Underlay> {
    let key = key?;
    let shown = key.shown.clone();
    let background = ui.visuals().extreme_bg_color;
    let frame = *response.transform.frame();
    Some(layer.underlay(
        key,
        y,
        background,
        |c| draw(c, &shown),
        frame,
        ui.ctx().pixels_per_point(),
    ))
}

/// A fixed plot: the window's time axis, no dragging, zooming or scrolling.
fn fixed_plot(id: &str, w: &Window, height: f32) -> Plot<'static> {
    Plot::new(id)
        .id(plot_id(id))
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

fn dphi_plot(
    ui: &mut egui::Ui,
    w: &Window,
    height: f32,
    events: &[RunEvent],
    layer: &mut DataLayer,
) -> Option<Underlay> {
    let (lo, hi) = (-PHASE_MARGIN_RAD, TAU + PHASE_MARGIN_RAD);
    let names = [
        Leg::ALL[1].label(),
        Leg::ALL[2].label(),
        Leg::ALL[3].label(),
    ];
    let key = w.layer_key(ui.ctx(), "dphi", &names);
    let response = data_plot("dphi", w, height)
        .legend(Legend::default())
        .default_y_bounds(lo, hi)
        .y_grid_spacer(half_pi_marks)
        .y_axis_formatter(|m, _| half_pi_label(m.value))
        .y_axis_label("Δφ behind LF")
        .show(ui, |p| {
            set_bounds(p, w, lo..=hi);
            event_marks(p, w, events);
            for (k, name) in names.iter().enumerate() {
                legend_entry(p, name, LEG_COLOURS[k + 1]);
            }
        });
    data_underlay(ui, &response, layer, key, (lo, hi), |c, shown| {
        for (k, dphi) in w.h.dphi.iter().enumerate().filter(|(k, _)| shown[*k]) {
            for r in w.phase_rects(dphi) {
                c.fill_rect(r, LEG_COLOURS[k + 1], 2.0);
            }
        }
    })
}

fn forces_plot(
    ui: &mut egui::Ui,
    w: &Window,
    height: f32,
    layer: &mut DataLayer,
) -> Option<Underlay> {
    let names = Leg::ALL.map(|l| l.label());
    let key = w.layer_key(ui.ctx(), "forces", &names);
    let y = (-0.5, 10.0);
    let response = data_plot("forces", w, height)
        .legend(Legend::default())
        .y_axis_label("N (newtons)")
        .show(ui, |p| {
            set_bounds(p, w, y.0..=y.1);
            for (i, name) in names.iter().enumerate() {
                legend_entry(p, name, LEG_COLOURS[i]);
            }
        });
    data_underlay(ui, &response, layer, key, y, |c, shown| {
        for (i, forces) in w.h.forces_n.iter().enumerate().filter(|(i, _)| shown[*i]) {
            c.envelope_line(w.cols, &w.envelope(forces), LEG_COLOURS[i], 1.5);
        }
    })
}

/// One bar per stance interval, a row per leg (LF on top), and inside it a white core where a
/// swing touches the floor; intervals closer than a pixel column merge.
fn footfall_plot(
    ui: &mut egui::Ui,
    w: &Window,
    height: f32,
    layer: &mut DataLayer,
) -> Option<Underlay> {
    let key = w.layer_key(ui.ctx(), "footfalls", &[]);
    let y = (-0.6, 3.6);
    let response = data_plot("footfalls", w, height)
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
            set_bounds(p, w, y.0..=y.1);
        });
    data_underlay(ui, &response, layer, key, y, |c, _| {
        for (i, stance) in w.h.stance.iter().enumerate() {
            let row = (3 - i) as f64;
            for r in w.bars(stance, row, 0.25) {
                c.fill_rect(r, LEG_COLOURS[i], 1.5);
            }
            for r in w.bars(&w.h.swing_touch[i], row, 0.08) {
                c.fill_rect(r, SWING_TOUCH_COLOUR, 1.5);
            }
        }
    })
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
