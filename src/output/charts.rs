//! PNG charts of sweeps and runs, drawn with `plotters` on its bitmap backend: the gait-versus-ω0
//! chart of the paper's Fig. 12b ([`fig12_chart`]), heat maps of the gait held over one or two
//! swept keys ([`heatmap_chart`]), and the phase-difference and footfall plot of one run, like the
//! paper's Figs. 10–11 ([`read_run_csv`], [`run_chart`]).
//!
//! This module owns the chart layout, the fixed colour of each gait ([`gait_rgb`]) and the text
//! font: DejaVu Sans (`assets/fonts/`, Bitstream Vera licence) is compiled in and registered with
//! plotters' `ab_glyph` renderer, so charts never touch the system's fonts or fontconfig and look
//! the same on every machine.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::analysis::{DEFAULT_TOLERANCE_RAD, Episode, Gait, GaitAnalyzer};
use crate::controller::Phase;
use crate::output::{RUN_CSV_HEADER, RUN_CSV_POSE_COLUMNS};
use crate::run::sweep::SweepRow;
use crate::sim::StepSample;

/// ω0 of the paper's walk (Fig. 10: θ' = 0.99°, T1 = 20 ms), deg/s.
pub const PAPER_WALK_OMEGA0_DEG_S: f64 = 0.99 / 0.020;

/// ω0 of the paper's trot (Fig. 11: θ' = 1.09°, T1 = 20 ms), deg/s.
pub const PAPER_TROT_OMEGA0_DEG_S: f64 = 1.09 / 0.020;

/// Size of [`fig12_chart`]'s image, pixels.
pub const FIG12_SIZE: (u32, u32) = (1200, 500);

/// Size of [`heatmap_chart`]'s image with two keys, pixels.
pub const HEATMAP_SIZE_2D: (u32, u32) = (1200, 700);

/// Size of [`heatmap_chart`]'s image with one key (a single strip), pixels.
pub const HEATMAP_SIZE_1D: (u32, u32) = (1200, 320);

/// Size of [`run_chart`]'s image, pixels.
pub const RUN_CHART_SIZE: (u32, u32) = (1400, 800);

/// [`run_chart`] draws at most this many points of each phase-difference series (longer runs are
/// decimated by a fixed stride), so a 5000 s run renders in seconds.
pub const RUN_CHART_MAX_POINTS: usize = 20_000;

/// Background of every chart.
pub const BACKGROUND_RGB: [u8; 3] = [255, 255, 255];

/// Fill of a heat-map cell whose condition maintained no gait.
pub const NO_GAIT_RGB: [u8; 3] = [222, 222, 222];

/// Opacity of the gait shading behind [`run_chart`]'s phase differences.
pub const EPISODE_SHADE_ALPHA: f64 = 0.2;

/// The family name under which the embedded font is registered with plotters.
const FONT: &str = "sans-serif";

pub(crate) static DEJAVU_SANS: &[u8] = include_bytes!(concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/assets/fonts/DejaVuSans.ttf"
));

/// Errors drawing or writing a chart, or reading its data; each names the file.
#[derive(Debug, thiserror::Error)]
pub enum ChartError {
    /// The embedded font could not be parsed (a corrupt build).
    #[error("cannot draw {path}: the embedded font DejaVuSans.ttf could not be loaded")]
    Font {
        /// The chart being drawn.
        path: PathBuf,
    },
    /// There is nothing to plot.
    #[error("cannot draw {path}: {why}")]
    NoData {
        /// The chart being drawn.
        path: PathBuf,
        /// What is missing.
        why: String,
    },
    /// A heat map's key is missing from a row.
    #[error("cannot draw {path}: sweep row {row} has no key {key}")]
    Key {
        /// The chart being drawn.
        path: PathBuf,
        /// The key.
        key: String,
        /// Index of the row that lacks it.
        row: usize,
    },
    /// plotters failed while drawing.
    #[error("cannot draw {path}: {why}")]
    Draw {
        /// The chart being drawn.
        path: PathBuf,
        /// plotters' message.
        why: String,
    },
    /// The PNG could not be encoded or written.
    #[error("cannot write {path}: {why}")]
    Write {
        /// The chart file.
        path: PathBuf,
        /// Why.
        why: String,
    },
    /// A run CSV could not be read or parsed.
    #[error("cannot read {path}: {why}")]
    Read {
        /// The CSV file.
        path: PathBuf,
        /// Why, with the line where one applies.
        why: String,
    },
}

/// The fixed colour of a gait in every chart (`None`: no gait maintained).
pub fn gait_rgb(gait: Option<Gait>) -> [u8; 3] {
    match gait {
        Some(Gait::Walk) => [31, 119, 180],
        Some(Gait::Trot) => [255, 127, 14],
        Some(Gait::Pace) => [44, 160, 44],
        Some(Gait::Bound) => [148, 103, 189],
        Some(Gait::Pronk) => [140, 86, 75],
        Some(Gait::DiagonalWalk) => [23, 190, 207],
        None => NO_GAIT_RGB,
    }
}

fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

const FELL_RED: RGBColor = RGBColor(214, 39, 40);
const FELL_OUTLINE: RGBColor = RGBColor(120, 0, 0);
const TICK_GREY: RGBColor = RGBColor(110, 110, 110);
const SEPARATOR_GREY: RGBColor = RGBColor(225, 225, 225);
const STANCE_DARK: RGBColor = RGBColor(45, 45, 45);
/// Each leg's colour (LF, LH, RF, RH) in every plot: these charts and the app's live plots use
/// the same, so a saved figure reads like the screen.
pub const LEG_RGB: [[u8; 3]; 4] = [[220, 60, 50], [40, 150, 60], [50, 100, 220], [200, 140, 20]];
/// Δφ of LH, RF, RH behind LF, each in its leg's colour.
const DPHI_RGB: [RGBColor; 3] = [
    RGBColor(LEG_RGB[1][0], LEG_RGB[1][1], LEG_RGB[1][2]),
    RGBColor(LEG_RGB[2][0], LEG_RGB[2][1], LEG_RGB[2][2]),
    RGBColor(LEG_RGB[3][0], LEG_RGB[3][1], LEG_RGB[3][2]),
];

/// A gait's name for labels ("diagonal walk" rather than the CSV's "diagonal_walk").
fn label(gait: Gait) -> String {
    gait.name().replace('_', " ")
}

/// Registers the embedded font once per process.
fn ensure_font(path: &Path) -> Result<(), ChartError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(ChartError::Font {
            path: path.to_owned(),
        })
    }
}

fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from((FONT, size).into_font())
}

/// The fixed parts of a chart's layout, pixels: a title band on top, a legend column on the right,
/// and around each plotting area a margin and the label areas of the left and bottom axes.
#[derive(Clone, Copy, Debug)]
struct Layout {
    size: (u32, u32),
    title_h: u32,
    legend_w: u32,
    /// top, bottom, left, right.
    margin: [u32; 4],
    label_left: u32,
    label_bottom: u32,
}

impl Layout {
    /// The plotting area's pixel rectangle when the panel spans rows `panel` of the image body.
    fn frame(&self, panel: Range<u32>, x: Range<f64>, y: Range<f64>) -> Frame {
        let [mt, mb, ml, mr] = self.margin.map(|m| m as i32);
        Frame {
            left: ml + self.label_left as i32,
            right: (self.size.0 - self.legend_w) as i32 - mr,
            top: panel.start as i32 + mt,
            bottom: panel.end as i32 - mb - self.label_bottom as i32,
            x,
            y,
        }
    }

    fn chart<'a, DB: DrawingBackend>(
        &self,
        area: &'a DrawingArea<DB, Shift>,
        x: Range<f64>,
        y: Range<f64>,
    ) -> Result<Chart<'a, DB>, DrawingAreaErrorKind<DB::ErrorType>> {
        let [mt, mb, ml, mr] = self.margin;
        ChartBuilder::on(area)
            .margin_top(mt)
            .margin_bottom(mb)
            .margin_left(ml)
            .margin_right(mr)
            .set_label_area_size(LabelAreaPosition::Left, self.label_left)
            .set_label_area_size(LabelAreaPosition::Bottom, self.label_bottom)
            .build_cartesian_2d(x, y)
    }
}

/// A chart with f64 axes on a backend.
type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A plotting area: its pixel rectangle (right and bottom exclusive) and data ranges, mapping
/// data to pixels exactly as plotters' chart does.
#[derive(Clone, Debug)]
struct Frame {
    left: i32,
    right: i32,
    top: i32,
    bottom: i32,
    x: Range<f64>,
    y: Range<f64>,
}

impl Frame {
    fn px(&self, x: f64, y: f64) -> (i32, i32) {
        Cartesian2d::<RangedCoordf64, RangedCoordf64>::new(
            self.x.clone(),
            self.y.clone(),
            (self.left..self.right - 1, self.bottom - 1..self.top),
        )
        .translate(&(x, y))
    }
}

/// One legend entry's symbol.
#[derive(Clone, Copy, Debug)]
enum Swatch {
    Dot(RGBColor),
    Ring(RGBColor),
    Cross(RGBColor),
    Tick(RGBColor),
    Block(RGBColor),
    Outline(RGBColor),
    Shade(RGBColor),
}

/// Draws a legend column: a heading, then one entry per line.
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    top: i32,
    heading: &str,
    entries: &[(Swatch, String)],
) -> Result<i32, DrawingAreaErrorKind<DB::ErrorType>> {
    let left_pos = Pos::new(HPos::Left, VPos::Center);
    let mut y = top;
    if !heading.is_empty() {
        area.draw(&Text::new(
            heading.to_owned(),
            (10, y),
            font(14).pos(left_pos),
        ))?;
        y += 24;
    }
    for (swatch, text) in entries {
        let c = (24, y);
        match *swatch {
            Swatch::Dot(col) => area.draw(&Circle::new(c, 6, col.filled()))?,
            Swatch::Ring(col) => area.draw(&Circle::new(c, 9, col.stroke_width(2)))?,
            Swatch::Cross(col) => area.draw(&Cross::new(c, 6, col.stroke_width(2)))?,
            Swatch::Tick(col) => area.draw(&Rectangle::new(
                [(c.0 - 1, c.1 - 7), (c.0 + 1, c.1 + 7)],
                col.filled(),
            ))?,
            Swatch::Block(col) => area.draw(&Rectangle::new(
                [(c.0 - 10, c.1 - 7), (c.0 + 10, c.1 + 7)],
                col.filled(),
            ))?,
            Swatch::Outline(col) => {
                for k in 0..3 {
                    area.draw(&Rectangle::new(
                        [(c.0 - 10 + k, c.1 - 7 + k), (c.0 + 10 - k, c.1 + 7 - k)],
                        col.stroke_width(1),
                    ))?;
                }
            }
            Swatch::Shade(col) => area.draw(&Rectangle::new(
                [(c.0 - 10, c.1 - 7), (c.0 + 10, c.1 + 7)],
                col.mix(EPISODE_SHADE_ALPHA).filled(),
            ))?,
        }
        area.draw(&Text::new(text.clone(), (42, y), font(13).pos(left_pos)))?;
        y += 22;
    }
    Ok(y)
}

/// Draws a title centred in the title band.
fn draw_title<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let (w, h) = area.dim_in_pixel();
    area.draw(&Text::new(
        title.to_owned(),
        (w as i32 / 2, h as i32 / 2),
        font(20).pos(Pos::new(HPos::Center, VPos::Center)),
    ))
}

/// Draws with `draw` into a new bitmap of `size` and writes it to `path` as PNG. The file is
/// created first, so an unwritable path fails before any drawing; a failed drawing leaves no file.
fn render<F>(path: &Path, size: (u32, u32), draw: F) -> Result<(), ChartError>
where
    F: FnOnce(
        &DrawingArea<BitMapBackend<'_>, Shift>,
    ) -> Result<
        (),
        DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>,
    >,
{
    let write_err = |why: String| ChartError::Write {
        path: path.to_owned(),
        why,
    };
    let is_png = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("png"));
    if !is_png {
        return Err(write_err("a chart's file name must end in .png".into()));
    }
    ensure_font(path)?;
    std::fs::File::create(path).map_err(|e| write_err(e.to_string()))?;
    let root = BitMapBackend::new(path, size).into_drawing_area();
    let drawn = root.fill(&rgb(BACKGROUND_RGB)).and_then(|()| draw(&root));
    if let Err(e) = drawn {
        // Dropping the backend saves what it has; remove that partial image.
        drop(root);
        let _ = std::fs::remove_file(path);
        return Err(ChartError::Draw {
            path: path.to_owned(),
            why: e.to_string(),
        });
    }
    root.present().map_err(|e| write_err(e.to_string()))
}

/// `[lo, hi]` widened by `pad` of its span on each side (at least `min_pad`).
fn padded(lo: f64, hi: f64, pad: f64, min_pad: f64) -> Range<f64> {
    let p = ((hi - lo) * pad).max(min_pad);
    (lo - p)..(hi + p)
}

// ---------------------------------------------------------------------------------------------
// Fig. 12: gaits maintained against ω0
// ---------------------------------------------------------------------------------------------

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

fn fig12_frame(rows: &[SweepRow]) -> Frame {
    let (lo, hi) = rows
        .iter()
        .map(|r| r.omega0_deg_s)
        .filter(|w| w.is_finite())
        .chain([PAPER_WALK_OMEGA0_DEG_S, PAPER_TROT_OMEGA0_DEG_S])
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
    // Dot radius: as large as 6 px while neighbouring conditions keep a pixel between them.
    let r = ((min_gap_px - 2.0) / 2.0).floor().clamp(1.0, 6.0) as i32;
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (chart_area, legend_area) = body.split_horizontally(l.size.0 - l.legend_w);
        let mut chart = l.chart(&chart_area, frame.x.clone(), frame.y.clone())?;
        let band_label = |v: &f64| -> String {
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
        };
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
            (PAPER_WALK_OMEGA0_DEG_S, Gait::Walk),
            (PAPER_TROT_OMEGA0_DEG_S, Gait::Trot),
        ] {
            chart.draw_series(std::iter::once(Circle::new(
                (w, fig12_band(Some(g))),
                r + 4,
                BLACK.stroke_width(2),
            )))?;
        }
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
        draw_legend(&legend_area, 20, "maintained (> 5 LF cycles)", &entries)?;
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// Heat maps over one or two swept keys
// ---------------------------------------------------------------------------------------------

const HEATMAP_LAYOUT_2D: Layout = Layout {
    size: HEATMAP_SIZE_2D,
    title_h: 40,
    legend_w: 260,
    margin: [10, 0, 14, 20],
    label_left: 90,
    label_bottom: 60,
};

const HEATMAP_LAYOUT_1D: Layout = Layout {
    size: HEATMAP_SIZE_1D,
    title_h: 40,
    legend_w: 260,
    margin: [10, 0, 14, 20],
    label_left: 30,
    label_bottom: 60,
};

/// A row's value of a swept key: `theta_deg`, or the named entry of `params`.
fn key_value(row: &SweepRow, key: &str) -> Option<f64> {
    if key == "theta_deg" {
        Some(row.theta_deg)
    } else {
        row.params.iter().find(|(k, _)| k == key).map(|(_, v)| *v)
    }
}

/// The distinct values of one heat-map axis and the cell edges around them (midpoints between
/// neighbours, half a gap beyond the ends).
#[derive(Clone, Debug)]
struct CellAxis {
    values: Vec<f64>,
    edges: Vec<f64>,
}

impl CellAxis {
    fn new(mut values: Vec<f64>) -> Self {
        values.sort_by(f64::total_cmp);
        values.dedup_by(|a, b| same_value(*a, *b));
        let edges = match values.as_slice() {
            [] => vec![0.0, 1.0],
            [v] => {
                let h = (v.abs() * 0.05).max(0.5);
                vec![v - h, v + h]
            }
            vs => {
                let n = vs.len();
                let mut e = Vec::with_capacity(n + 1);
                e.push(vs[0] - (vs[1] - vs[0]) / 2.0);
                e.extend(vs.windows(2).map(|w| (w[0] + w[1]) / 2.0));
                e.push(vs[n - 1] + (vs[n - 1] - vs[n - 2]) / 2.0);
                e
            }
        };
        CellAxis { values, edges }
    }

    fn index(&self, v: f64) -> Option<usize> {
        self.values.iter().position(|&a| same_value(a, v))
    }

    fn range(&self) -> Range<f64> {
        let lo = self.edges.first().copied().unwrap_or(0.0);
        let hi = self.edges.last().copied().unwrap_or(1.0);
        lo..hi
    }
}

/// Axis ticks: at the swept values themselves when there are at most `max` of them, else at the
/// multiples of a round step (1, 2 or 5 × 10^k) within the values' span.
fn ticks(values: &[f64], max: usize) -> Vec<f64> {
    let max = max.max(2);
    let (Some(&lo), Some(&hi)) = (values.first(), values.last()) else {
        return Vec::new();
    };
    if values.len() <= max || hi <= lo {
        return values.to_vec();
    }
    let raw = (hi - lo) / (max - 1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw * (1.0 - 1e-9))
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// A swept value as a tick label: at most six decimals, trailing zeros dropped.
fn tick_label(v: &f64) -> String {
    let mut s = format!("{v:.6}");
    while s.contains('.') && (s.ends_with('0') || s.ends_with('.')) {
        s.pop();
    }
    if s == "-0" { "0".into() } else { s }
}

fn same_value(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// A heat map's geometry: its layout, axes, frame and the rows of each cell.
struct Heatmap {
    layout: Layout,
    x: CellAxis,
    y: Option<CellAxis>,
    frame: Frame,
    /// (x index, y index, row indices in input order).
    cells: Vec<(usize, usize, Vec<usize>)>,
}

impl Heatmap {
    fn new(
        path: &Path,
        rows: &[SweepRow],
        x_key: &str,
        y_key: Option<&str>,
    ) -> Result<Self, ChartError> {
        if rows.is_empty() {
            return Err(ChartError::NoData {
                path: path.to_owned(),
                why: "the sweep has no rows".into(),
            });
        }
        let value = |i: usize, row: &SweepRow, key: &str| {
            key_value(row, key).ok_or_else(|| ChartError::Key {
                path: path.to_owned(),
                key: key.to_owned(),
                row: i,
            })
        };
        let mut xy: Vec<(f64, Option<f64>)> = Vec::with_capacity(rows.len());
        for (i, row) in rows.iter().enumerate() {
            let x = value(i, row, x_key)?;
            let y = y_key.map(|k| value(i, row, k)).transpose()?;
            xy.push((x, y));
        }
        let x = CellAxis::new(xy.iter().map(|p| p.0).collect());
        let y = y_key.map(|_| CellAxis::new(xy.iter().filter_map(|p| p.1).collect()));
        let layout = if y.is_some() {
            HEATMAP_LAYOUT_2D
        } else {
            HEATMAP_LAYOUT_1D
        };
        let y_range = y.as_ref().map_or(0.0..1.0, CellAxis::range);
        let frame = layout.frame(layout.title_h..layout.size.1, x.range(), y_range);
        let mut cells: Vec<(usize, usize, Vec<usize>)> = Vec::new();
        for (i, (xv, yv)) in xy.iter().enumerate() {
            let xi = x.index(*xv).unwrap_or(0);
            let yi = match (&y, yv) {
                (Some(axis), Some(v)) => axis.index(*v).unwrap_or(0),
                _ => 0,
            };
            match cells.iter_mut().find(|c| c.0 == xi && c.1 == yi) {
                Some(c) => c.2.push(i),
                None => cells.push((xi, yi, vec![i])),
            }
        }
        Ok(Heatmap {
            layout,
            x,
            y,
            frame,
            cells,
        })
    }

    /// Data rectangle of cell (xi, yi): x edges and y edges.
    fn cell(&self, xi: usize, yi: usize) -> (f64, f64, f64, f64) {
        let (y0, y1) = match &self.y {
            Some(a) => (a.edges[yi], a.edges[yi + 1]),
            None => (0.0, 1.0),
        };
        (self.x.edges[xi], self.x.edges[xi + 1], y0, y1)
    }

    /// Pixel rectangle [left, top, right, bottom] of a data rectangle.
    fn px_rect(&self, (x0, x1, y0, y1): (f64, f64, f64, f64)) -> [i32; 4] {
        let (l, b) = self.frame.px(x0, y0);
        let (r, t) = self.frame.px(x1, y1);
        [l, t, r, b]
    }
}

/// Fill of one heat-map cell: the gait's colour over white, opaque for the sweep's longest
/// episode and paler for shorter ones (35 % at the six-cycle minimum), grey for no gait.
fn cell_colour(dominant: Option<(Gait, usize)>, max_cycles: usize) -> RGBColor {
    match dominant {
        None => rgb(NO_GAIT_RGB),
        Some((g, cycles)) => {
            let lo = crate::analysis::MAINTAINED_MIN_CYCLES as f64;
            let hi = (max_cycles as f64).max(lo);
            let t = if hi > lo {
                ((cycles as f64).max(lo) / lo).ln() / (hi / lo).ln()
            } else {
                1.0
            };
            let a = 0.35 + 0.65 * t.clamp(0.0, 1.0);
            let c = gait_rgb(Some(g));
            let mix = |i: usize| (255.0 * (1.0 - a) + c[i] as f64 * a).round() as u8;
            RGBColor(mix(0), mix(1), mix(2))
        }
    }
}

/// The pixel rectangle `[left, top, right, bottom]` (inclusive) of the cell that [`heatmap_chart`]
/// draws for the condition at `x_value` (and `y_value` on a two-key map), for the same arguments;
/// `None` when no row has those values or a key is missing. When several rows share a cell,
/// [`heatmap_chart`] stacks them as horizontal stripes of this rectangle, in input order.
pub fn heatmap_cell_px(
    rows: &[SweepRow],
    x_key: &str,
    y_key: Option<&str>,
    x_value: f64,
    y_value: Option<f64>,
) -> Option<[i32; 4]> {
    let map = Heatmap::new(Path::new(""), rows, x_key, y_key).ok()?;
    let xi = map.x.index(x_value)?;
    let yi = match (&map.y, y_value) {
        (Some(axis), Some(v)) => axis.index(v)?,
        (None, None) => 0,
        _ => return None,
    };
    map.cells
        .iter()
        .find(|c| c.0 == xi && c.1 == yi)
        .map(|_| map.px_rect(map.cell(xi, yi)))
}

/// Draws the gait held by each condition of a sweep as a grid over one swept key (`y_key` None:
/// a single strip) or two: a key's value is the row's `theta_deg` for "theta_deg", else its entry
/// in `params`. Each cell is filled with the fixed colour ([`gait_rgb`]) of the gait of the row's
/// longest maintained episode ([`SweepRow::dominant`]), paler the fewer LF cycles that episode
/// held, with the cycle count printed where the cell is large enough; grey where no gait was
/// maintained, outlined in dark red where the robot fell; white where no condition was run.
/// A PNG of 1200×700 (two keys) or 1200×320 (one key), axis labels being the key names. The
/// paper's Fig. 12 is the one-key case over θ'.
pub fn heatmap_chart(
    path: &Path,
    rows: &[SweepRow],
    x_key: &str,
    y_key: Option<&str>,
    title: &str,
) -> Result<(), ChartError> {
    let map = Heatmap::new(path, rows, x_key, y_key)?;
    let l = map.layout;
    let max_cycles = rows
        .iter()
        .filter_map(|r| r.dominant().map(|d| d.1.longest_cycles))
        .max()
        .unwrap_or(0);
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (chart_area, legend_area) = body.split_horizontally(l.size.0 - l.legend_w);
        let mut chart = l.chart(&chart_area, map.frame.x.clone(), map.frame.y.clone())?;
        let mut mesh = chart.configure_mesh();
        // Ticks at the swept values themselves, drawn below; plotters' own labels are off.
        mesh.disable_x_mesh()
            .disable_y_mesh()
            .x_labels(0)
            .y_labels(0)
            .x_desc(x_key)
            .label_style(font(14))
            .axis_desc_style(font(15));
        if let Some(k) = y_key {
            mesh.y_desc(k);
        }
        mesh.draw()?;
        let f = &map.frame;
        let tick = font(14);
        for v in ticks(&map.x.values, 12) {
            let (x, _) = f.px(v, f.y.start);
            root.draw(&PathElement::new(
                vec![(x, f.bottom), (x, f.bottom + 5)],
                BLACK.stroke_width(1),
            ))?;
            root.draw(&Text::new(
                tick_label(&v),
                (x, f.bottom + 8),
                tick.pos(Pos::new(HPos::Center, VPos::Top)),
            ))?;
        }
        if let Some(axis) = &map.y {
            for v in ticks(&axis.values, 16) {
                let (_, y) = f.px(f.x.start, v);
                root.draw(&PathElement::new(
                    vec![(f.left - 6, y), (f.left - 1, y)],
                    BLACK.stroke_width(1),
                ))?;
                root.draw(&Text::new(
                    tick_label(&v),
                    (f.left - 9, y),
                    tick.pos(Pos::new(HPos::Right, VPos::Center)),
                ))?;
            }
        }
        let mut fell_rects: Vec<[i32; 4]> = Vec::new();
        let mut numbers: Vec<([i32; 4], usize, RGBColor)> = Vec::new();
        for (xi, yi, members) in &map.cells {
            let (x0, x1, y0, y1) = map.cell(*xi, *yi);
            let n = members.len() as f64;
            for (k, &ri) in members.iter().enumerate() {
                let row = &rows[ri];
                let dom = row.dominant().map(|(g, s)| (g, s.longest_cycles));
                let colour = cell_colour(dom, max_cycles);
                // Stripes from the top down, in input order.
                let s1 = y1 - (y1 - y0) * k as f64 / n;
                let s0 = y1 - (y1 - y0) * (k + 1) as f64 / n;
                chart.draw_series(std::iter::once(Rectangle::new(
                    [(x0, s0), (x1, s1)],
                    colour.filled(),
                )))?;
                let rect = map.px_rect((x0, x1, s0, s1));
                if row.fell {
                    fell_rects.push(rect);
                }
                if let Some((_, cycles)) = dom {
                    let luma =
                        0.299 * colour.0 as f64 + 0.587 * colour.1 as f64 + 0.114 * colour.2 as f64;
                    let ink = if luma < 110.0 { WHITE } else { BLACK };
                    numbers.push((rect, cycles, ink));
                }
            }
        }
        for [left, top, right, bottom] in fell_rects {
            // Up to 3 px, thinner on narrow cells so that the fill still shows.
            let width = ((right - left).min(bottom - top) / 6).clamp(1, 3);
            for k in 0..width {
                root.draw(&Rectangle::new(
                    [(left + k, top + k), (right - k, bottom - k)],
                    FELL_OUTLINE.stroke_width(1),
                ))?;
            }
        }
        for ([left, top, right, bottom], cycles, ink) in numbers {
            let text = cycles.to_string();
            if right - left >= 9 * text.len() as i32 + 8 && bottom - top >= 18 {
                root.draw(&Text::new(
                    text,
                    ((left + right) / 2, (top + bottom) / 2),
                    font(12)
                        .color(&ink)
                        .pos(Pos::new(HPos::Center, VPos::Center)),
                ))?;
            }
        }
        let mut entries: Vec<(Swatch, String)> = Gait::ALL
            .iter()
            .map(|&g| (Swatch::Block(rgb(gait_rgb(Some(g)))), label(g)))
            .collect();
        entries.push((Swatch::Block(rgb(NO_GAIT_RGB)), "no gait maintained".into()));
        entries.push((Swatch::Outline(FELL_OUTLINE), "fell".into()));
        let y = draw_legend(&legend_area, 20, "gait of the longest episode", &entries)?;
        let note = format!("paler: fewer LF cycles (6 .. {})", max_cycles.max(6));
        legend_area.draw(&Text::new(
            note,
            (10, y + 6),
            font(12).pos(Pos::new(HPos::Left, VPos::Center)),
        ))?;
        Ok(())
    })
}

// ---------------------------------------------------------------------------------------------
// One run: phase differences and footfalls (Figs. 10-11)
// ---------------------------------------------------------------------------------------------

/// One run read back from its CSV, ready to chart: per step the time, the phase differences of
/// LH, RF, RH behind LF and which legs stand, and the maintained gait episodes.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunTrace {
    /// Time of each step, s.
    pub t_s: Vec<f64>,
    /// Δφ of LH, RF, RH behind LF at each step, radians in [0, 2π).
    pub dphi: Vec<[f64; 3]>,
    /// Whether each toe (LF, LH, RF, RH) was in stance (force above the threshold) at each step.
    pub stance: Vec<[bool; 4]>,
    /// Maintained episodes (more than five LF cycles), in time order.
    pub episodes: Vec<Episode>,
    /// Moments to mark with a vertical line and a label, e.g. where `run --change` moved θ'
    /// (the run CSV does not record the parameters, so the plot is told).
    pub marks: Vec<TimeMark>,
}

/// A labelled moment on a run chart.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeMark {
    /// When, seconds of simulated time.
    pub t_s: f64,
    /// What happened then.
    pub label: String,
}

/// Reads a run CSV (header [`RUN_CSV_HEADER`], as `quadgait run --out` writes it) into a
/// [`RunTrace`]: stance where a toe's force exceeds `contact_threshold_n`, and the episodes that a
/// [`GaitAnalyzer`] with the default 30° tolerance finds maintained in the rebuilt samples. A
/// malformed last line (a run killed mid-write) is skipped; one anywhere else is an error.
pub fn read_run_csv(path: &Path, contact_threshold_n: f64) -> Result<RunTrace, ChartError> {
    let mut analyzer = GaitAnalyzer::new(DEFAULT_TOLERANCE_RAD, contact_threshold_n);
    let mut trace = RunTrace::default();
    for_each_run_sample(path, |sample, dphi| {
        analyzer.push(sample);
        trace.t_s.push(sample.t_s);
        trace.dphi.push(dphi);
        trace
            .stance
            .push(sample.normal_forces_n.map(|n| n > contact_threshold_n));
    })?;
    trace.episodes = analyzer.maintained();
    Ok(trace)
}

/// Streams a run CSV's rows as [`StepSample`]s (with the row's Δφ) to `each`; the one reader
/// behind `plot` and `summarize`. The header is [`RUN_CSV_HEADER`], optionally followed by
/// [`RUN_CSV_POSE_COLUMNS`] (written by `tools/mujoco_check.py`); without them the samples'
/// body stays at the origin, level, heading +x. Returns whether the pose columns were there.
/// A malformed last line (a run killed mid-write) is skipped; one anywhere else is an error.
pub fn for_each_run_sample(
    path: &Path,
    mut each: impl FnMut(&StepSample, [f64; 3]),
) -> Result<bool, ChartError> {
    let err = |why: String| ChartError::Read {
        path: path.to_owned(),
        why,
    };
    let mut rdr = csv::ReaderBuilder::new()
        .flexible(true)
        .from_path(path)
        .map_err(|e| err(e.to_string()))?;
    let header = rdr.headers().map_err(|e| err(e.to_string()))?;
    let base = RUN_CSV_HEADER.len();
    let has_pose = header.len() == base + RUN_CSV_POSE_COLUMNS.len()
        && header.iter().skip(base).eq(RUN_CSV_POSE_COLUMNS);
    if !header.iter().take(base).eq(RUN_CSV_HEADER) || !(header.len() == base || has_pose) {
        return Err(err(format!(
            "header is not the run CSV's ({}, optionally then {})",
            RUN_CSV_HEADER.join(","),
            RUN_CSV_POSE_COLUMNS.join(",")
        )));
    }
    let columns = header.len();
    let mut pending: Option<String> = None;
    let mut rec = csv::StringRecord::new();
    loop {
        let line = rdr.position().line();
        match rdr.read_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {
                if let Some(why) = pending.take() {
                    return Err(err(why));
                }
                let line = rec.position().map_or(line, |p| p.line());
                match parse_run_record(&rec, columns) {
                    Ok((sample, dphi)) => each(&sample, dphi),
                    Err(why) => pending = Some(format!("line {line}: {why}")),
                }
            }
            Err(e) if e.is_io_error() => return Err(err(e.to_string())),
            Err(e) => {
                if let Some(why) = pending.take() {
                    return Err(err(why));
                }
                pending = Some(e.to_string());
            }
        }
    }
    Ok(has_pose)
}

fn parse_run_record(
    rec: &csv::StringRecord,
    columns: usize,
) -> Result<(StepSample, [f64; 3]), String> {
    if rec.len() != columns {
        return Err(format!("{} columns, expected {columns}", rec.len()));
    }
    let name = |i: usize| {
        RUN_CSV_HEADER
            .iter()
            .chain(RUN_CSV_POSE_COLUMNS.iter())
            .nth(i)
            .copied()
            .unwrap_or("?")
    };
    let mut v = [0.0; 12 + RUN_CSV_POSE_COLUMNS.len()];
    // Every column but `gait` (the 13th) is a number.
    for (slot, i) in v.iter_mut().zip((0..columns).filter(|&i| i != 12)) {
        let cell = rec.get(i).unwrap_or("");
        *slot = cell
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| format!("{} '{cell}' is not a finite number", name(i)))?;
    }
    let (position, up_z, heading) = if columns > RUN_CSV_HEADER.len() {
        let [x, y, z, up, heading] = [v[12], v[13], v[14], v[15], v[16]];
        (
            glam::DVec3::new(x, y, z),
            up,
            glam::DVec2::new(heading.cos(), heading.sin()),
        )
    } else {
        (glam::DVec3::ZERO, 1.0, glam::DVec2::X)
    };
    let sample = StepSample {
        t_s: v[0],
        phases: [v[1], v[2], v[3], v[4]].map(Phase::wrap),
        normal_forces_n: [v[8], v[9], v[10], v[11]],
        body_position_m: position,
        body_up_z: up_z,
        body_heading_xy: heading,
    };
    Ok((sample, [v[5], v[6], v[7]]))
}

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

/// Stance intervals of leg `leg`, merged across gaps shorter than `min_gap_s`.
fn stance_runs(trace: &RunTrace, leg: usize, min_gap_s: f64) -> Vec<(f64, f64)> {
    let mut runs: Vec<(f64, f64)> = Vec::new();
    let n = trace.t_s.len().min(trace.stance.len());
    let mut start: Option<f64> = None;
    for i in 0..n {
        let t = trace.t_s[i];
        match (trace.stance[i][leg], start) {
            (true, None) => start = Some(t),
            (false, Some(s)) => {
                push_run(&mut runs, (s, t), min_gap_s);
                start = None;
            }
            _ => {}
        }
    }
    if let (Some(s), Some(&t)) = (start, trace.t_s[..n].last()) {
        push_run(&mut runs, (s, t), min_gap_s);
    }
    runs
}

fn push_run(runs: &mut Vec<(f64, f64)>, run: (f64, f64), min_gap_s: f64) {
    match runs.last_mut() {
        Some(last) if run.0 - last.1 < min_gap_s => last.1 = run.1,
        _ => runs.push(run),
    }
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
    let t = &trace.t_s[..n];
    let (t_lo, t_hi) = t
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &x| {
            (lo.min(x), hi.max(x))
        });
    let x_range = if t_hi > t_lo {
        t_lo..t_hi
    } else {
        (t_lo - 0.5)..(t_hi + 0.5)
    };
    let l = RUN_LAYOUT;
    let quarter = std::f64::consts::FRAC_PI_2;
    // Δφ is plotted in quarter cycles, so that the axis' integer ticks are 0, π/2, π, 3π/2, 2π.
    let top = l.frame(l.title_h..RUN_SPLIT_Y, x_range.clone(), -0.06..4.06);
    let bottom = l.frame(RUN_SPLIT_Y..l.size.1, x_range.clone(), -0.5..3.5);
    let px_s = (x_range.end - x_range.start) / f64::from((top.right - top.left).max(1));
    let stride = n.div_ceil(RUN_CHART_MAX_POINTS).max(1);
    render(path, l.size, |root| {
        let (title_area, body) = root.split_vertically(l.title_h);
        draw_title(&title_area, title)?;
        let (upper, lower) = body.split_vertically(RUN_SPLIT_Y - l.title_h);
        let (upper_chart, upper_legend) = upper.split_horizontally(l.size.0 - l.legend_w);
        let (lower_chart, lower_legend) = lower.split_horizontally(l.size.0 - l.legend_w);

        let mut chart = l.chart(&upper_chart, top.x.clone(), top.y.clone())?;
        let pi_label = |v: &f64| -> String {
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
        };
        chart
            .configure_mesh()
            .disable_x_mesh()
            .y_labels(5)
            .y_label_formatter(&pi_label)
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
        for (j, &colour) in DPHI_RGB.iter().enumerate() {
            chart.draw_series(
                (0..n)
                    .step_by(stride)
                    .map(|i| Circle::new((t[i], trace.dphi[i][j] / quarter), 1, colour.filled())),
            )?;
        }
        // Marks on top of the points, so a change of θ' is visible where the phases are dense.
        let marks: Vec<&TimeMark> = trace
            .marks
            .iter()
            .filter(|m| top.x.contains(&m.t_s))
            .collect();
        for m in &marks {
            chart.draw_series(std::iter::once(plotters::element::DashedPathElement::new(
                vec![(m.t_s, top.y.start), (m.t_s, top.y.end)],
                6,
                4,
                BLACK.stroke_width(2),
            )))?;
            let (x, y) = top.px(m.t_s, top.y.start);
            root.draw(&Text::new(
                m.label.clone(),
                (x + 7, y - 18),
                font(13).pos(Pos::new(HPos::Left, VPos::Top)),
            ))?;
        }
        for e in &trace.episodes {
            let text = format!("{} ({} cycles)", label(e.gait), e.cycles);
            // An episode that began before (or ends after) a `--window-s` is labelled inside
            // the part of it the chart shows.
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
        draw_legend(&upper_legend, 20, "", &entries)?;

        let mut feet = l.chart(&lower_chart, bottom.x.clone(), bottom.y.clone())?;
        let leg_label = |v: &f64| -> String {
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
        };
        feet.configure_mesh()
            .disable_x_mesh()
            .disable_y_mesh()
            .y_labels(4)
            .y_label_formatter(&leg_label)
            .x_labels(14)
            .x_desc("time (s)")
            .label_style(font(14))
            .axis_desc_style(font(15))
            .draw()?;
        for (row, (_, leg)) in FOOTFALL_LEGS.iter().enumerate() {
            let y = (3 - row) as f64;
            feet.draw_series(
                stance_runs(trace, *leg, px_s).into_iter().map(|(a, b)| {
                    Rectangle::new([(a, y - 0.3), (b, y + 0.3)], STANCE_DARK.filled())
                }),
            )?;
        }
        draw_legend(
            &lower_legend,
            20,
            "",
            &[(Swatch::Block(STANCE_DARK), "stance".into())],
        )?;
        Ok(())
    })
}
