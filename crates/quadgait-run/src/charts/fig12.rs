//! The paper's Fig. 12b: which gait each condition of a sweep maintained, against ω0 = θ'/T1.

use std::path::Path;

use plotters::prelude::*;

use super::*;
use crate::run::sweep::SweepRow;
use quadgait_core::controller::GaitParams;

/// Size of [`fig12_chart`]'s image, pixels.
pub const FIG12_SIZE: (u32, u32) = (1200, 500);

const FIG12_LAYOUT: Layout = Layout {
    size: FIG12_SIZE,
    title_h: 40,
    legend_w: 290,
    margin: [10, 0, 14, 20],
    label_left: 120,
    label_bottom: 60,
};

/// The y position of a gait's band in [`fig12_chart`] (`None`: the bottom "no gait" band).
fn fig12_band(gait: Option<Gait>) -> f64 {
    match gait {
        None => 0.0,
        Some(g) => {
            let i = Gait::ALL.iter().position(|&a| a == g).unwrap_or(0);
            (Gait::ALL.len() - i) as f64
        }
    }
}

fn fig12_frame(rows: &[SweepRow]) -> PlotArea {
    let (lo, hi) = rows
        .iter()
        .map(|r| r.omega0_deg_s)
        .filter(|w| w.is_finite())
        .chain([
            GaitParams::PAPER_WALK.omega0_deg_s(),
            GaitParams::PAPER_TROT.omega0_deg_s(),
        ])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), w| {
            (lo.min(w), hi.max(w))
        });
    let n = Gait::ALL.len() as f64;
    let l = FIG12_LAYOUT;
    l.frame(
        l.title_h..l.size.1,
        padded(lo, hi, 0.04, 1.0),
        -0.5..n + 0.5,
    )
}

/// Every gait a row maintained (its `gaits` and its `episodes`' keys).
fn maintained_gaits(row: &SweepRow) -> Vec<Gait> {
    let mut g: Vec<Gait> = row
        .gaits
        .iter()
        .copied()
        .chain(row.episodes.keys().copied())
        .collect();
    g.sort();
    g.dedup();
    g
}

/// The pixel centre at which [`fig12_chart`] draws the marker of a condition at `omega0_deg_s`
/// on `gait`'s band (`None`: the "no gait" band), for the same `rows`: for overlays and tests.
pub fn fig12_marker_px(rows: &[SweepRow], omega0_deg_s: f64, gait: Option<Gait>) -> (i32, i32) {
    fig12_frame(rows).px(omega0_deg_s, fig12_band(gait))
}

/// Draws the gaits maintained in each condition of a sweep against the unloaded angular velocity
/// ω0 = θ'/T1, like the paper's Fig. 12b, as a 1200×500 PNG: one band per gait (walk and trot at
/// the top), a filled dot in the gait's colour where it was maintained (> 5 LF cycles), a grey tick
/// on the bottom "no gait" band where none was, a red cross on that band where the robot fell,
/// and hollow black rings at the paper's walk (ω0 = 49.5 deg/s, Fig. 10) and trot (54.5 deg/s,
/// Fig. 11) for comparison.
pub fn fig12_chart(path: &Path, rows: &[SweepRow], title: &str) -> Result<(), ChartError> {
    let frame = fig12_frame(rows);
    let l = FIG12_LAYOUT;
    let r = marker_radius_px(rows, &frame);
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (chart_area, legend_area) = body.split_horizontally(l.size.0 - l.legend_w);
        let mut chart = l.chart(&chart_area, frame.x.clone(), frame.y.clone())?;
        chart
            .configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .x_labels(12)
            .y_labels(Gait::ALL.len() + 1)
            .y_label_formatter(&band_label)
            .x_desc(
                "unloaded angular velocity ω0 (deg/s): θ'/T1 for the paper's rule, ω for Tegotae",
            )
            .y_desc("gait maintained (> 5 LF cycles)")
            .label_style(font(14))
            .axis_desc_style(font(15))
            .draw()?;
        // Band separators.
        let (x0, x1) = (frame.x.start, frame.x.end);
        chart.draw_series((0..Gait::ALL.len()).map(|k| {
            let y = k as f64 + 0.5;
            PathElement::new(vec![(x0, y), (x1, y)], SEPARATOR_GREY.stroke_width(1))
        }))?;
        // The paper's conditions first, so that the sweep's own markers stay on top.
        for (w, g) in [
            (GaitParams::PAPER_WALK.omega0_deg_s(), Gait::Walk),
            (GaitParams::PAPER_TROT.omega0_deg_s(), Gait::Trot),
        ] {
            chart.draw_series(std::iter::once(Circle::new(
                (w, fig12_band(Some(g))),
                r + 4,
                BLACK.stroke_width(2),
            )))?;
        }
        draw_conditions(root, &mut chart, rows, &frame, r)?;
        draw_legend(
            &legend_area,
            20,
            "maintained (> 5 LF cycles)",
            &fig12_legend(),
        )?;
        Ok(())
    })
}

/// The markers' radius: as large as 6 px while neighbouring conditions keep a pixel between
/// them.
fn marker_radius_px(rows: &[SweepRow], frame: &PlotArea) -> i32 {
    let mut omegas: Vec<f64> = rows
        .iter()
        .map(|r| r.omega0_deg_s)
        .filter(|w| w.is_finite())
        .collect();
    omegas.sort_by(f64::total_cmp);
    omegas.dedup();
    let min_gap_px = omegas
        .windows(2)
        .map(|w| (frame.px(w[1], 0.0).0 - frame.px(w[0], 0.0).0) as f64)
        .fold(f64::INFINITY, f64::min);
    ((min_gap_px - 2.0) / 2.0).floor().clamp(1.0, 6.0) as i32
}

/// A band's name at its integer row: "no gait" at 0, then each gait's.
fn band_label(v: &f64) -> String {
    let k = v.round();
    if (v - k).abs() > 1e-6 {
        return String::new();
    }
    if k == 0.0 {
        return "no gait".into();
    }
    Gait::ALL
        .iter()
        .find(|&&g| fig12_band(Some(g)) == k)
        .map(|&g| label(g))
        .unwrap_or_default()
}

/// Each condition's markers: a dot per maintained gait, else a grey tick on the "no gait" band,
/// and a red cross there where it fell.
fn draw_conditions<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    chart: &mut Chart<'_, DB>,
    rows: &[SweepRow],
    frame: &PlotArea,
    r: i32,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    for row in rows.iter().filter(|r| r.omega0_deg_s.is_finite()) {
        let w = row.omega0_deg_s;
        let gaits = maintained_gaits(row);
        if gaits.is_empty() {
            let (x, y) = frame.px(w, 0.0);
            root.draw(&Rectangle::new(
                [(x - 1, y - r - 2), (x + 1, y + r + 2)],
                TICK_GREY.filled(),
            ))?;
        }
        for g in gaits {
            chart.draw_series(std::iter::once(Circle::new(
                (w, fig12_band(Some(g))),
                r,
                rgb(gait_rgb(Some(g))).filled(),
            )))?;
        }
        if row.fell {
            chart.draw_series(std::iter::once(Cross::new(
                (w, 0.0),
                r + 2,
                FELL_RED.stroke_width(2),
            )))?;
        }
    }
    Ok(())
}

/// The legend: each gait, no gait, fell, the paper's conditions.
fn fig12_legend() -> Vec<(Swatch, String)> {
    let mut entries: Vec<(Swatch, String)> = Gait::ALL
        .iter()
        .map(|&g| (Swatch::Dot(rgb(gait_rgb(Some(g)))), label(g)))
        .collect();
    entries.push((Swatch::Tick(TICK_GREY), "no gait maintained".into()));
    entries.push((
        Swatch::Cross(FELL_RED),
        "fell (tipped over or diverged)".into(),
    ));
    entries.push((
        Swatch::Ring(BLACK),
        "paper (Takei et al., Figs. 10-11)".into(),
    ));
    entries
}

// ---------------------------------------------------------------------------------------------
// Heat maps over one or two swept keys
// ---------------------------------------------------------------------------------------------
