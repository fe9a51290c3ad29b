//! Figures with plotters (PNG and SVG). Text is drawn with the DejaVu Sans font embedded in the
//! binary (`assets/DejaVuSans.ttf`, Bitstream Vera licence in `assets/LICENSE`), registered with
//! plotters' `ab_glyph` backend: no system font library is needed.
//!
//! A [`Figure`] is a grid of [`Panel`]s, each a set of labelled [`Series`]; [`Figure::save`]
//! writes `<base>.png` and `<base>.svg` atomically.

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::atomic;
use crate::error::{CliError, Result};

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static REGISTER: Once = Once::new();

/// Registers the embedded font as `sans-serif` (idempotent).
pub fn register_font() {
    REGISTER.call_once(|| {
        // The bytes are a valid TTF committed with the crate; a failure would show at the first
        // text as a plot error, never as a panic.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// One curve.
#[derive(Debug, Clone)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Points (x, y); non-finite points are skipped.
    pub points: Vec<(f64, f64)>,
    /// Colour index in the palette (0 is black).
    pub color: usize,
    /// Dashed (used for the desired curves).
    pub dashed: bool,
}

/// One subplot.
#[derive(Debug, Clone)]
pub struct Panel {
    /// Subplot title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Curves.
    pub series: Vec<Series>,
    /// Put the legend in the lower left corner (default: upper right).
    pub legend_lower_left: bool,
}

/// A titled grid of panels.
#[derive(Debug, Clone)]
pub struct Figure {
    /// Figure title.
    pub title: String,
    /// Grid rows.
    pub rows: usize,
    /// Grid columns.
    pub cols: usize,
    /// Panels, row by row.
    pub panels: Vec<Panel>,
    /// Pixel size.
    pub size: (u32, u32),
}

/// Palette: black for the reference, then distinguishable colours.
pub fn color(i: usize) -> RGBColor {
    const P: [RGBColor; 8] = [
        RGBColor(0, 0, 0),
        RGBColor(31, 119, 180),
        RGBColor(255, 127, 14),
        RGBColor(44, 160, 44),
        RGBColor(214, 39, 40),
        RGBColor(148, 103, 189),
        RGBColor(140, 86, 75),
        RGBColor(227, 119, 194),
    ];
    P[i % P.len()]
}

fn range(panel: &Panel, axis: usize) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &panel.series {
        for p in &s.points {
            let v = if axis == 0 { p.0 } else { p.1 };
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    let pad = if span > 0.0 {
        if axis == 0 { 0.0 } else { 0.05 * span }
    } else {
        0.5 * lo.abs().max(1e-9)
    };
    (lo - pad, hi + pad)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    let (x0, x1) = range(panel, 0);
    let (y0, y1) = range(panel, 1);
    let mut chart = ChartBuilder::on(area)
        .caption(&panel.title, ("sans-serif", 18))
        .margin(8)
        .x_label_area_size(38)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(WHITE.mix(0.0))
        .draw()
        .map_err(|e| e.to_string())?;
    for s in &panel.series {
        let c = color(s.color);
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .copied()
            .filter(|p| p.0.is_finite() && p.1.is_finite())
            .collect();
        let style = c.stroke_width(2);
        let anno = if s.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts, 6, 4, style))
                .map_err(|e| e.to_string())?
        } else {
            chart
                .draw_series(LineSeries::new(pts, style))
                .map_err(|e| e.to_string())?
        };
        anno.label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", 12))
        .position(if panel.legend_lower_left {
            SeriesLabelPosition::LowerLeft
        } else {
            SeriesLabelPosition::UpperRight
        })
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

fn draw_figure<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(&fig.title, ("sans-serif", 24))
        .map_err(|e| e.to_string())?;
    let areas = root.split_evenly((fig.rows, fig.cols));
    for (area, panel) in areas.iter().zip(&fig.panels) {
        draw_panel(area, panel)?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

impl Figure {
    /// Writes `<base>.png` and `<base>.svg` (each to a temporary file renamed into place).
    pub fn save(&self, base: &Path) -> Result<()> {
        save_png_and_svg(base, |tmp, png| {
            if png {
                draw_figure(BitMapBackend::new(tmp, self.size).into_drawing_area(), self)
            } else {
                draw_figure(SVGBackend::new(tmp, self.size).into_drawing_area(), self)
            }
        })
    }
}

/// Writes `<base>.png` and `<base>.svg`: `render(tmp, png)` draws into a temporary file, which
/// is renamed into place on success and removed on failure (no half-written figure).
pub(crate) fn save_png_and_svg(
    base: &Path,
    render: impl Fn(&Path, bool) -> std::result::Result<(), String>,
) -> Result<()> {
    register_font();
    for ext in ["png", "svg"] {
        let path = base.with_extension(ext);
        atomic::ensure_parent(&path)?;
        let tmp = atomic::temp_path(&path);
        if let Err(message) = render(&tmp, ext == "png") {
            let _ = std::fs::remove_file(&tmp);
            return Err(CliError::Plot {
                path: path.display().to_string(),
                message,
            });
        }
        atomic::commit(&tmp, &path)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn figure_writes_png_and_svg_with_text() {
        let dir = std::env::temp_dir().join(format!("dualtrack-plot-{}", std::process::id()));
        let fig = Figure {
            title: "test figure".into(),
            rows: 1,
            cols: 2,
            size: (640, 320),
            panels: (0..2)
                .map(|k| Panel {
                    title: format!("panel {k}"),
                    x_label: "t (s)".into(),
                    y_label: "q (rad)".into(),
                    series: vec![Series {
                        label: "sin".into(),
                        points: (0..50)
                            .map(|i| (i as f64 * 0.1, (i as f64 * 0.1).sin()))
                            .collect(),
                        color: k,
                        dashed: k == 0,
                    }],
                    legend_lower_left: k == 1,
                })
                .collect(),
        };
        fig.save(&dir.join("fig")).unwrap();
        let svg = std::fs::read_to_string(dir.join("fig.svg")).unwrap();
        assert!(svg.contains("panel 1") && svg.contains("q (rad)"));
        let png = std::fs::read(dir.join("fig.png")).unwrap();
        assert_eq!(&png[1..4], b"PNG");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
