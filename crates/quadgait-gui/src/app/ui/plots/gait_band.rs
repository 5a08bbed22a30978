//! The gait band under the Δφ plot: one segment per LF cycle in its gait's colour, the fall, the
//! events' marks and labels, and the legend of every colour it can show.

use egui::{Color32, RichText};
use egui_plot::{PlotPoint, PlotUi, Text, VLine};

use super::super::envelope::{self, Rects};
use super::{Window, fixed_plot, set_bounds};
use quadgait_core::analysis::{Cycle, Gait};
use quadgait_run::run::script::RunEvent;
use quadgait_run::style::{CHANGE_MARK_RGB, FELL_RGB, FORCE_RGB, gait_band, gait_label, gait_rgb};

/// The gait band's height, points.
pub(super) const BAND_HEIGHT: f32 = 34.0;

fn rgb(c: [u8; 3]) -> Color32 {
    Color32::from_rgb(c[0], c[1], c[2])
}

/// A vertical line at each event in view: grey for a slider move, the force colour for a push.
/// The legend names the two kinds, not each event.
pub(super) fn event_marks(p: &mut PlotUi, w: &Window, events: &[RunEvent]) {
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
pub(super) fn gait_band_plot(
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
pub(super) fn gait_legend(ui: &mut egui::Ui) {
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
