//! Heat-map figures (success rate over a 2-D grid), one panel per controller, PNG and SVG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::Result;
use crate::plots::save_png_and_svg;

/// One heat-map panel: `values[ix][iy]` in [0, 1] on the cells of `x_edges` x `y_edges`.
#[derive(Debug, Clone)]
pub struct HeatPanel {
    /// Panel title.
    pub title: String,
    /// x-axis label.
    pub x_label: String,
    /// y-axis label.
    pub y_label: String,
    /// Cell edges along x (len = nx + 1).
    pub x_edges: Vec<f64>,
    /// Cell edges along y (len = ny + 1).
    pub y_edges: Vec<f64>,
    /// Cell values, `[ix][iy]`, in [0, 1].
    pub values: Vec<Vec<f64>>,
}

/// Red (0) to green (1).
fn shade(v: f64) -> RGBColor {
    let v = v.clamp(0.0, 1.0);
    RGBColor(
        (215.0 * (1.0 - v) + 30.0 * v) as u8,
        (48.0 * (1.0 - v) + 160.0 * v) as u8,
        (39.0 * (1.0 - v) + 60.0 * v) as u8,
    )
}

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    title: &str,
    panels: &[HeatPanel],
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let root = root
        .titled(title, ("sans-serif", 24))
        .map_err(|e| e.to_string())?;
    let cols = panels.len().clamp(1, 2);
    let rows = panels.len().div_ceil(cols);
    for (area, p) in root.split_evenly((rows, cols)).iter().zip(panels) {
        let (x0, x1) = (p.x_edges[0], *p.x_edges.last().unwrap_or(&1.0));
        let (y0, y1) = (p.y_edges[0], *p.y_edges.last().unwrap_or(&1.0));
        let mut chart = ChartBuilder::on(area)
            .caption(&p.title, ("sans-serif", 18))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(p.x_label.as_str())
            .y_desc(p.y_label.as_str())
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .draw()
            .map_err(|e| e.to_string())?;
        for (ix, col) in p.values.iter().enumerate() {
            for (iy, &v) in col.iter().enumerate() {
                let (a, b) = (
                    (p.x_edges[ix], p.y_edges[iy]),
                    (p.x_edges[ix + 1], p.y_edges[iy + 1]),
                );
                chart
                    .draw_series(std::iter::once(Rectangle::new([a, b], shade(v).filled())))
                    .map_err(|e| e.to_string())?;
                let c = ((a.0 + b.0) / 2.0, (a.1 + b.1) / 2.0);
                chart
                    .draw_series(std::iter::once(Text::new(
                        format!("{:.0}%", 100.0 * v),
                        c,
                        ("sans-serif", 14).into_font().color(&WHITE).pos(
                            plotters::style::text_anchor::Pos::new(
                                plotters::style::text_anchor::HPos::Center,
                                plotters::style::text_anchor::VPos::Center,
                            ),
                        ),
                    )))
                    .map_err(|e| e.to_string())?;
            }
        }
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

/// Writes `<base>.png` and `<base>.svg` atomically.
pub fn save(base: &Path, title: &str, panels: &[HeatPanel]) -> Result<()> {
    let cols = panels.len().clamp(1, 2) as u32;
    let rows = panels.len().div_ceil(2).max(1) as u32;
    let size = (560 * cols, 460 * rows + 40);
    save_png_and_svg(base, |tmp, png| {
        if png {
            draw(
                BitMapBackend::new(tmp, size).into_drawing_area(),
                title,
                panels,
            )
        } else {
            draw(
                SVGBackend::new(tmp, size).into_drawing_area(),
                title,
                panels,
            )
        }
    })
}
