//! One run like the paper's Figs. 10–11: phase differences over the maintained gait episodes,
//! and the footfall diagram.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use quadgait_core::analysis::stance_intervals;

/// A touching swing's core inside its stance bar ([`crate::style::SWING_TOUCH_RGB`]).
const SWING_TOUCH: RGBColor = {
    let [r, g, b] = crate::style::SWING_TOUCH_RGB;
    RGBColor(r, g, b)
};
use crate::output::run_csv::{RunTrace, TimeMark};
use crate::style::gait_band;

/// Size of [`run_chart`]'s image, pixels.
pub const RUN_CHART_SIZE: (u32, u32) = (1400, 800);

/// [`run_chart`] draws at most this many points of each phase-difference series (longer runs are
/// decimated by a fixed stride), so a 5000 s run renders in seconds.
pub const RUN_CHART_MAX_POINTS: usize = 20_000;

const RUN_LAYOUT: Layout = Layout {
    size: RUN_CHART_SIZE,
    title_h: 40,
    legend_w: 190,
    margin: [10, 0, 14, 20],
    label_left: 80,
    label_bottom: 55,
};

/// Top of the footfall panel, pixels.
const RUN_SPLIT_Y: u32 = 560;

/// Legs of the footfall rows, top to bottom.
const FOOTFALL_LEGS: [(&str, usize); 4] = [("LF", 0), ("LH", 1), ("RF", 2), ("RH", 3)];

/// The lower panel's row of the gait band, above the footfall rows (LF at 3 … RH at 0).
const BAND_ROW: f64 = 4.3;

/// The lower panel's vertical range: the footfall rows and the gait band.
const LOWER_Y: std::ops::Range<f64> = -0.5..4.9;

/// The time axis `run_chart` draws `trace` over.
fn time_range(t: &[f64]) -> std::ops::Range<f64> {
    let (t_lo, t_hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    if t_hi > t_lo {
        t_lo..t_hi
    } else {
        (t_lo - 0.5)..(t_hi + 0.5)
    }
}

/// The pixel of [`run_chart`]'s image where the gait band shows time `t_s` of `trace` (for
/// checking the band's colours against the cycles).
pub fn gait_band_pixel(trace: &RunTrace, t_s: f64) -> (i32, i32) {
    let bottom = RUN_LAYOUT.frame(
        RUN_SPLIT_Y..RUN_LAYOUT.size.1,
        time_range(&trace.t_s),
        LOWER_Y,
    );
    bottom.px(t_s, BAND_ROW)
}

/// Draws one run like the paper's Figs. 10–11 as a 1400×800 PNG: on top the phase differences
/// Δφ of LH, RF and RH behind LF against time (0 to 2π), over a background shaded with the colour
/// and name of each maintained gait episode; below, the footfall diagram (rows LF, LH, RF, RH, a
/// dark bar while the leg stands). Long runs are decimated to at most [`RUN_CHART_MAX_POINTS`]
/// points per series and stance bars closer than a pixel are merged.
pub fn run_chart(path: &Path, trace: &RunTrace, title: &str) -> Result<(), ChartError> {
    let n = trace
        .t_s
        .len()
        .min(trace.dphi.len())
        .min(trace.stance.len());
    if n == 0 {
        return Err(ChartError::NoData {
            path: path.to_owned(),
            why: "the run has no samples".into(),
        });
    }
    let x_range = time_range(&trace.t_s[..n]);
    let l = RUN_LAYOUT;
    // Δφ is plotted in quarter cycles, so that the axis' integer ticks are 0, π/2, π, 3π/2, 2π.
    let top = l.frame(l.title_h..RUN_SPLIT_Y, x_range.clone(), -0.06..4.06);
    let bottom = l.frame(RUN_SPLIT_Y..l.size.1, x_range, LOWER_Y);
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (upper, lower) = body.split_vertically(RUN_SPLIT_Y - l.title_h);
        let upper = upper.split_horizontally(l.size.0 - l.legend_w);
        let lower = lower.split_horizontally(l.size.0 - l.legend_w);
        phase_panel(root, upper, trace, n, &top)?;
        footfall_panel(root, lower, trace, &bottom)
    })
}

/// A panel's chart area and its legend column.
type Panel<DB> = (DrawingArea<DB, Shift>, DrawingArea<DB, Shift>);

/// The upper panel: Δφ of the first `n` samples over the shaded gait episodes, the marks, the
/// episodes' names, and its legend.
fn phase_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (area, legend): Panel<DB>,
    trace: &RunTrace,
    n: usize,
    top: &PlotArea,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut chart = RUN_LAYOUT.chart(&area, top.x.clone(), top.y.clone())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .y_labels(5)
        .y_label_formatter(&quarter_cycle_label)
        .x_labels(14)
        .x_desc("time (s)")
        .y_desc("Δφ behind LF (rad)")
        .light_line_style(TRANSPARENT)
        .bold_line_style(SEPARATOR_GREY)
        .label_style(font(14))
        .axis_desc_style(font(15))
        .draw()?;
    for e in &trace.episodes {
        let c = rgb(gait_rgb(Some(e.gait)));
        chart.draw_series(std::iter::once(Rectangle::new(
            [
                (e.start_s, top.y.start),
                (e.start_s + e.duration_s, top.y.end),
            ],
            c.mix(EPISODE_SHADE_ALPHA).filled(),
        )))?;
    }
    let quarter = std::f64::consts::FRAC_PI_2;
    let stride = n.div_ceil(RUN_CHART_MAX_POINTS).max(1);
    for (j, &colour) in DPHI_RGB.iter().enumerate() {
        chart.draw_series((0..n).step_by(stride).map(|i| {
            Circle::new(
                (trace.t_s[i], trace.dphi[i][j] / quarter),
                1,
                colour.filled(),
            )
        }))?;
    }
    // Marks on top of the points, so a change of θ' is visible where the phases are dense.
    draw_marks(root, &mut chart, trace, top)?;
    draw_episode_labels(root, trace, top)?;
    let mut entries: Vec<(Swatch, String)> = ["LH", "RF", "RH"]
        .iter()
        .zip(DPHI_RGB)
        .map(|(leg, c)| (Swatch::Dot(c), format!("Δφ {leg}")))
        .collect();
    let mut shown: Vec<Gait> = trace.episodes.iter().map(|e| e.gait).collect();
    shown.sort();
    shown.dedup();
    entries.extend(
        shown
            .into_iter()
            .map(|g| (Swatch::Shade(rgb(gait_rgb(Some(g)))), label(g))),
    );
    draw_legend(&legend, 20, "", &entries)?;
    Ok(())
}

/// The Δφ axis' label of a value in quarter cycles: 0, π/2, π, 3π/2, 2π at the integers.
fn quarter_cycle_label(v: &f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-6 {
        return String::new();
    }
    match k as i64 {
        0 => "0".into(),
        1 => "π/2".into(),
        2 => "π".into(),
        3 => "3π/2".into(),
        4 => "2π".into(),
        _ => String::new(),
    }
}

/// A dashed line at each mark in the panel's time range, its label beside it; labels of marks
/// close together go on rows above one another, not over one another.
fn draw_marks<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    trace: &RunTrace,
    top: &PlotArea,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut marks: Vec<&TimeMark> = trace
        .marks
        .iter()
        .filter(|m| top.x.contains(&m.t_s))
        .collect();
    marks.sort_by(|a, b| a.t_s.total_cmp(&b.t_s));
    let mut row_ends: Vec<i32> = Vec::new();
    for m in &marks {
        chart.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
            vec![(m.t_s, top.y.start), (m.t_s, top.y.end)],
            6,
            4,
            BLACK.stroke_width(2),
        )))?;
        let (x, y) = top.px(m.t_s, top.y.start);
        let width = 7 * m.label.chars().count() as i32 + 12;
        let row = row_ends
            .iter()
            .position(|&end| x + 7 > end)
            .unwrap_or(row_ends.len());
        if row == row_ends.len() {
            row_ends.push(0);
        }
        row_ends[row] = x + 7 + width;
        root.draw(&Text::new(
            m.label.clone(),
            (x + 7, y - 18 - 16 * row as i32),
            font(13).pos(Pos::new(HPos::Left, VPos::Top)),
        ))?;
    }
    Ok(())
}

/// Each episode's name (with its cycles where that fits) at its top left. An episode that began
/// before (or ends after) a `--window-s` is labelled inside the part of it the chart shows.
fn draw_episode_labels<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    trace: &RunTrace,
    top: &PlotArea,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for e in &trace.episodes {
        let text = format!("{} ({} cycles)", label(e.gait), e.cycles);
        let start_s = e.start_s.max(top.x.start);
        let end_s = (e.start_s + e.duration_s).min(top.x.end);
        let (x0, y0) = top.px(start_s, top.y.end);
        let (x1, _) = top.px(end_s, top.y.end);
        let fits = x1 - x0 >= 7 * text.len() as i32 + 6;
        let text = if fits { text } else { label(e.gait) };
        if x1 - x0 >= 7 * text.len() as i32 + 6 {
            root.draw(&Text::new(
                text,
                (x0 + 3, y0 + 4),
                font(12).pos(Pos::new(HPos::Left, VPos::Top)),
            ))?;
        }
    }
    Ok(())
}

/// The lower panel: a stance bar per leg and row (a touching swing's core inside it), the gait
/// band above them, and its legend.
fn footfall_panel<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    (area, legend): Panel<DB>,
    trace: &RunTrace,
    bottom: &PlotArea,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let mut feet = RUN_LAYOUT.chart(&area, bottom.x.clone(), bottom.y.clone())?;
    feet.configure_mesh()
        .disable_x_mesh()
        .disable_y_mesh()
        .y_labels(6)
        .y_label_formatter(&footfall_row_label)
        .x_labels(14)
        .x_desc("time (s)")
        .label_style(font(14))
        .axis_desc_style(font(15))
        .draw()?;
    let px_s = (bottom.x.end - bottom.x.start) / f64::from((bottom.right - bottom.left).max(1));
    for (row, (_, leg)) in FOOTFALL_LEGS.iter().enumerate() {
        let y = (3 - row) as f64;
        let bars = |on: &mut dyn Iterator<Item = bool>, half: f64, colour: RGBColor| {
            stance_intervals(&trace.t_s, on, px_s)
                .into_iter()
                .map(move |(a, b)| Rectangle::new([(a, y - half), (b, y + half)], colour.filled()))
        };
        feet.draw_series(bars(
            &mut trace.stance.iter().map(|s| s[*leg]),
            0.3,
            STANCE_DARK,
        ))?;
        let mut touching = trace.swing_touch.iter().map(|s| s[*leg]);
        feet.draw_series(bars(&mut touching, 0.1, SWING_TOUCH))?;
    }
    draw_gait_band(&mut feet, trace, &bottom.x)?;
    let (x, y) = bottom.px(bottom.x.start, BAND_ROW);
    root.draw(&Text::new(
        "gait",
        (x - 8, y),
        font(14).pos(Pos::new(HPos::Right, VPos::Center)),
    ))?;
    draw_legend(&legend, 20, "", &footfall_legend(trace))?;
    Ok(())
}

/// The footfall rows' labels, LF at 3 down to RH at 0.
fn footfall_row_label(v: &f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-6 {
        return String::new();
    }
    FOOTFALL_LEGS
        .iter()
        .enumerate()
        .find(|(row, _)| (3 - *row as i64) as f64 == k)
        .map(|(_, (name, _))| (*name).to_owned())
        .unwrap_or_default()
}

/// The lower legend: stance, a touching swing where there is one, each cycle gait of the band.
fn footfall_legend(trace: &RunTrace) -> Vec<(Swatch, String)> {
    let mut entries = vec![(Swatch::Block(STANCE_DARK), "stance".into())];
    if trace.swing_touch.iter().any(|s| s.iter().any(|t| *t)) {
        entries.push((Swatch::Outline(STANCE_DARK), "swing touching".into()));
    }
    let mut band_gaits: Vec<Option<Gait>> = trace.cycles.iter().map(|c| c.gait).collect();
    band_gaits.sort();
    band_gaits.dedup();
    entries.extend(band_gaits.into_iter().map(|g| {
        let name = g.map_or("cycle: no gait".into(), |g| format!("cycle: {}", label(g)));
        (Swatch::Block(rgb(gait_rgb(g))), name)
    }));
    entries
}

/// One bar per LF cycle in its gait's colour (merged where neighbours match), and a tick at
/// each mark, on the lower panel's band row.
fn draw_gait_band<DB: DrawingBackend>(
    feet: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    trace: &RunTrace,
    x: &std::ops::Range<f64>,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    feet.draw_series(gait_band(&trace.cycles).into_iter().map(|seg| {
        Rectangle::new(
            [
                (seg.start_s.max(x.start), BAND_ROW - 0.3),
                (seg.end_s.min(x.end), BAND_ROW + 0.3),
            ],
            rgb(seg.rgb()).filled(),
        )
    }))?;
    feet.draw_series(trace.marks.iter().filter(|m| x.contains(&m.t_s)).map(|m| {
        PathElement::new(
            vec![(m.t_s, BAND_ROW - 0.45), (m.t_s, BAND_ROW + 0.45)],
            BLACK.stroke_width(2),
        )
    }))?;
    Ok(())
}
