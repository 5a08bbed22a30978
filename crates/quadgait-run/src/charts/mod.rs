//! PNG charts of sweeps and runs, drawn with `plotters` on its bitmap backend: the gait-versus-ω0
//! chart of the paper's Fig. 12b (`fig12`), heat maps of the gait held over one or two swept keys
//! (`heatmap`), and the phase-difference and footfall plot of one run, like the paper's Figs. 10–11
//! (`run`, from a run CSV read by [`crate::output::run_csv`]).
//!
//! This module owns what the three share: the layout of a title band, plotting areas and a legend
//! column, the legend's swatches, and the PNG writing. Colours and the font are
//! [`crate::style`]'s; the font is registered with plotters' `ab_glyph` renderer, so charts never
//! touch fontconfig.

mod fig12;
mod heatmap;
mod run;

use crate::style::{LEG_RGB, NO_GAIT_RGB, gait_rgb};
pub use fig12::{FIG12_SIZE, fig12_chart, fig12_marker_px};
pub use heatmap::{HEATMAP_SIZE_1D, HEATMAP_SIZE_2D, heatmap_cell_px, heatmap_chart};
pub use run::{RUN_CHART_MAX_POINTS, RUN_CHART_SIZE, gait_band_pixel, run_chart};

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::style::{self, gait_label as label};
use quadgait_core::analysis::Gait;

/// Background of every chart.
pub const BACKGROUND_RGB: [u8; 3] = [255, 255, 255];

/// Opacity of the gait shading behind [`run_chart`]'s phase differences.
pub const EPISODE_SHADE_ALPHA: f64 = 0.2;

/// The family name under which the embedded font is registered with plotters.
const FONT: &str = "sans-serif";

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
    /// The chart's name does not end in `.png`: the input's fault (exit 2).
    #[error("cannot write {path}: a chart's file name must end in .png")]
    NotPng {
        /// The chart file.
        path: PathBuf,
    },
    /// The PNG could not be encoded or written.
    #[error("cannot write {path}: {why}")]
    Write {
        /// The chart file.
        path: PathBuf,
        /// Why.
        why: String,
    },
}

impl ChartError {
    /// Whether the input was wrong (a name the chart cannot have) rather than the drawing.
    pub fn is_input(&self) -> bool {
        matches!(self, ChartError::NotPng { .. })
    }
}

const fn rgb(c: [u8; 3]) -> RGBColor {
    RGBColor(c[0], c[1], c[2])
}

const FELL_RED: RGBColor = RGBColor(214, 39, 40);
const FELL_OUTLINE: RGBColor = RGBColor(120, 0, 0);
const TICK_GREY: RGBColor = RGBColor(110, 110, 110);
const SEPARATOR_GREY: RGBColor = RGBColor(225, 225, 225);
const STANCE_DARK: RGBColor = RGBColor(45, 45, 45);
/// Δφ of LH, RF, RH behind LF, each in its leg's colour.
const DPHI_RGB: [RGBColor; 3] = [rgb(LEG_RGB[1]), rgb(LEG_RGB[2]), rgb(LEG_RGB[3])];

/// Registers the embedded font once per process.
fn ensure_font(path: &Path) -> Result<(), ChartError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, style::DEJAVU_SANS).is_ok()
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
    fn frame(&self, panel: Range<u32>, x: Range<f64>, y: Range<f64>) -> PlotArea {
        let [mt, mb, ml, mr] = self.margin.map(|m| m as i32);
        PlotArea {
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
struct PlotArea {
    left: i32,
    right: i32,
    top: i32,
    bottom: i32,
    x: Range<f64>,
    y: Range<f64>,
}

impl PlotArea {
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

/// Draws with `draw` into a new bitmap of `size` and writes it to `path` as PNG: to a temp file
/// in the same folder, renamed over `path` only when the whole image is written and only over a
/// regular file or a new path, so a failed drawing or a full disk leaves no broken chart and never
/// replaces a link or a device. The temp file is removed on every failure.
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
        return Err(ChartError::NotPng {
            path: path.to_owned(),
        });
    }
    // The temp name ends in .png too: plotters picks the encoder by extension.
    let tmp =
        crate::output::TempFile::beside(path, ".png").map_err(|e| write_err(e.to_string()))?;
    ensure_font(path)?;
    std::fs::File::create(tmp.path()).map_err(|e| write_err(e.to_string()))?;
    let root = BitMapBackend::new(tmp.path(), size).into_drawing_area();
    let drawn = root.fill(&rgb(BACKGROUND_RGB)).and_then(|()| draw(&root));
    if let Err(e) = drawn {
        return Err(ChartError::Draw {
            path: path.to_owned(),
            why: backend_why(&e),
        });
    }
    root.present().map_err(|e| write_err(backend_why(&e)))?;
    drop(root);
    tmp.commit().map_err(|e| write_err(e.to_string()))?;
    Ok(())
}

/// The bitmap backend's error type (plotters names it only through the backend).
type BitmapError = <BitMapBackend<'static> as DrawingBackend>::ErrorType;

/// A drawing failure in words: the I/O or encoder error itself ("No space left on device"),
/// not the backend's Debug text (`ImageError(IoError(Custom {…}))`) its Display prints.
fn backend_why(e: &DrawingAreaErrorKind<BitmapError>) -> String {
    use plotters::drawing::DrawingAreaErrorKind as Area;
    use plotters_backend::DrawingErrorKind as Backend;
    match e {
        Area::BackendError(Backend::DrawingError(BitmapError::IOError(io))) => io.to_string(),
        Area::BackendError(Backend::DrawingError(BitmapError::ImageError(img))) => img.to_string(),
        Area::BackendError(Backend::FontError(f)) => format!("font: {f}"),
        Area::LayoutError => "the chart's layout does not fit".into(),
        _ => "the bitmap backend failed".into(),
    }
}

/// `[lo, hi]` widened by `pad` of its span on each side (at least `min_pad`).
fn padded(lo: f64, hi: f64, pad: f64, min_pad: f64) -> Range<f64> {
    let p = ((hi - lo) * pad).max(min_pad);
    (lo - p)..(hi + p)
}
