//! Phase-plane figures (x1 horizontal, x2 vertical, as in the paper) with
//! the control `u(t)` below and a legend column on the right, drawn with
//! plotters to PNG and SVG.

use std::path::Path;

use cosim::Sample;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::clip::Rect;
use crate::overlay::{Overlays, Stroke};

/// Pixels of every figure.
pub const SIZE: (u32, u32) = (1280, 900);
/// Width of the legend column.
pub const LEGEND_WIDTH: u32 = 390;
/// Share of the left column taken by the phase plane.
const PHASE_SHARE: f64 = 0.7;

/// Trajectory colours (Okabe-Ito, distinguishable with colour-blindness).
pub const COLORS: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
];
/// Area fills: the switching region, the band.
const TONES: [RGBColor; 2] = [RGBColor(86, 180, 233), RGBColor(230, 159, 0)];
const CURVE: RGBColor = RGBColor(30, 30, 30);
/// Velocity limits.
const LIMIT: RGBColor = RGBColor(170, 20, 40);
pub const FONT: &str = "sans-serif";

/// One trajectory to draw.
pub struct Series<'a> {
    pub label: &'a str,
    pub samples: &'a [Sample],
}

/// What a figure shows.
pub struct Plot<'a> {
    pub title: &'a str,
    pub series: Vec<Series<'a>>,
    pub overlays: &'a Overlays,
    pub target: (f64, f64),
    /// `x1` and `x2` ranges.
    pub x: (f64, f64),
    pub y: (f64, f64),
}

pub type Fallible<T = ()> = Result<T, String>;

pub fn err<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

/// Writes `<stem>.png` and `<stem>.svg`.
pub fn render(plot: &Plot<'_>, stem: &Path) -> Fallible {
    let png = stem.with_extension("png");
    draw(BitMapBackend::new(&png, SIZE).into_drawing_area(), plot)
        .map_err(|e| format!("{}: {e}", png.display()))?;
    let svg = stem.with_extension("svg");
    draw(SVGBackend::new(&svg, SIZE).into_drawing_area(), plot)
        .map_err(|e| format!("{}: {e}", svg.display()))
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, plot: &Plot<'_>) -> Fallible {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(plot.title, (FONT, 26)).map_err(err)?;
    let (w, h) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w - LEGEND_WIDTH);
    let (top, bottom) = left.split_vertically((f64::from(h) * PHASE_SHARE) as u32);
    phase_plane(&top, plot)?;
    control(&bottom, plot)?;
    legend(&right, plot)?;
    root.present().map_err(err)
}

pub fn style(color: RGBColor, width: u32) -> ShapeStyle {
    color.stroke_width(width)
}

/// Tick labels without a spurious sign on zero and without float noise.
pub fn tick(v: &f64) -> String {
    let r = (v * 1e9).round() / 1e9;
    if r == 0.0 {
        "0".to_owned()
    } else {
        format!("{r}")
    }
}

/// The plotted rectangle of a plot.
fn rect(plot: &Plot<'_>) -> Rect {
    Rect {
        x: plot.x,
        y: plot.y,
    }
}

fn stroke_curve<DB, C>(
    chart: &mut ChartContext<'_, DB, C>,
    area: Rect,
    pts: &[(f64, f64)],
    stroke: Stroke,
    color: RGBColor,
) -> Fallible
where
    DB: DrawingBackend,
    C: plotters::coord::CoordTranslate<From = (f64, f64)>,
{
    for piece in area.polyline(pts) {
        let pts = piece.into_iter();
        match stroke {
            Stroke::Solid => chart
                .draw_series(LineSeries::new(pts, style(color, 2)))
                .map(|_| ()),
            Stroke::Dashed => chart
                .draw_series(DashedLineSeries::new(pts, 10, 6, style(color, 2)))
                .map(|_| ()),
            Stroke::Dotted => chart
                .draw_series(DashedLineSeries::new(pts, 3, 4, style(color, 2)))
                .map(|_| ()),
        }
        .map_err(err)?;
    }
    Ok(())
}

fn curve_color(run: Option<usize>) -> RGBColor {
    run.map_or(CURVE, |i| COLORS[i % COLORS.len()])
}

fn phase_plane<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot<'_>) -> Fallible {
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(plot.x.0..plot.x.1, plot.y.0..plot.y.1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("position x₁ (m)")
        .y_desc("velocity x₂ (m/s)")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .axis_desc_style((FONT, 19))
        .label_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(err)?;
    let o = plot.overlays;
    let area = rect(plot);
    for a in &o.areas {
        let fill = TONES[a.tone].mix(0.28).filled();
        let cut = a.polygons.iter().map(|p| area.polygon(p));
        chart
            .draw_series(cut.filter(|p| p.len() >= 3).map(|p| Polygon::new(p, fill)))
            .map_err(err)?;
    }
    // the axes through the target's frame: x2 = 0 and x1 = p_f
    let axis = style(RGBColor(150, 150, 150), 1);
    chart
        .draw_series(LineSeries::new([(plot.x.0, 0.0), (plot.x.1, 0.0)], axis))
        .map_err(err)?;
    for c in &o.curves {
        stroke_curve(&mut chart, area, &c.points, c.stroke, curve_color(c.run))?;
    }
    for l in &o.limits {
        for y in [l.y, -l.y] {
            let line = [(plot.x.0, y), (plot.x.1, y)];
            stroke_curve(&mut chart, area, &line, l.stroke, LIMIT)?;
        }
    }
    for (i, s) in plot.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts = s.samples.iter().map(|p| (p.position, p.velocity));
        chart
            .draw_series(LineSeries::new(pts, style(color, 2)))
            .map_err(err)?;
        if let Some(first) = s.samples.first() {
            chart
                .draw_series([Circle::new(
                    (first.position, first.velocity),
                    5,
                    color.filled(),
                )])
                .map_err(err)?;
        }
    }
    chart
        .draw_series([Cross::new(plot.target, 9, style(BLACK, 3))])
        .map_err(err)?;
    Ok(())
}

fn control<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot<'_>) -> Fallible {
    let t_end = plot
        .series
        .iter()
        .filter_map(|s| s.samples.last())
        .map(|s| s.t)
        .fold(0.0, f64::max)
        .max(1e-3);
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(0.0..t_end, -1.15..1.15)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc("time t (s)")
        .y_desc("control u (1)")
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .axis_desc_style((FONT, 19))
        .label_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .y_labels(5)
        .draw()
        .map_err(err)?;
    for (i, s) in plot.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        // u is held over each step: draw it as a staircase
        let mut pts = Vec::with_capacity(2 * s.samples.len());
        for w in s.samples.windows(2) {
            pts.push((w[0].t, w[0].u));
            pts.push((w[1].t, w[0].u));
        }
        chart
            .draw_series(LineSeries::new(pts, style(color, 1)))
            .map_err(err)?;
    }
    Ok(())
}

/// A legend entry's sample.
pub enum Swatch {
    Line(RGBColor, Stroke),
    Fill(RGBColor),
    Cross,
}

/// A headed group of legend entries; the lines of a `bold` group (the
/// trajectories) are drawn wider.
pub struct Group {
    pub heading: String,
    pub entries: Vec<(Swatch, String)>,
    pub bold: bool,
}

fn groups(plot: &Plot<'_>) -> [Group; 2] {
    let mut runs = Vec::new();
    for (i, s) in plot.series.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        runs.push((Swatch::Line(color, Stroke::Solid), s.label.to_owned()));
    }
    runs.push((
        Swatch::Cross,
        format!("target ({} m, {} m/s)", plot.target.0, plot.target.1),
    ));
    let mut curves = Vec::new();
    let o = plot.overlays;
    for c in &o.curves {
        curves.push((Swatch::Line(curve_color(c.run), c.stroke), c.label.clone()));
    }
    for l in &o.limits {
        curves.push((Swatch::Line(LIMIT, l.stroke), l.label.clone()));
    }
    for a in &o.areas {
        curves.push((Swatch::Fill(TONES[a.tone]), a.label.clone()));
    }
    [
        Group {
            heading: "Trajectories (dot = start)".to_owned(),
            entries: runs,
            bold: true,
        },
        Group {
            heading: "Curves and regions".to_owned(),
            entries: curves,
            bold: false,
        },
    ]
}

/// Splits a legend text into lines of at most `width` characters.
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines = vec![String::new()];
    for word in text.split(' ') {
        let line = lines.last_mut().expect("one line");
        if !line.is_empty() && line.len() + 1 + word.len() > width {
            lines.push(word.to_owned());
        } else {
            if !line.is_empty() {
                line.push(' ');
            }
            line.push_str(word);
        }
    }
    lines
}

fn legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>, plot: &Plot<'_>) -> Fallible {
    draw_legend(area, &groups(plot))
}

/// Draws the non-empty `groups` down a legend column.
pub fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    groups: &[Group],
) -> Fallible {
    let text = (FONT, 16).into_font().color(&BLACK);
    let mut y = 20;
    let x = 10;
    for g in groups.iter().filter(|g| !g.entries.is_empty()) {
        y += 10;
        area.draw(&Text::new(
            g.heading.as_str(),
            (x, y),
            (FONT, 17).into_font().style(FontStyle::Bold),
        ))
        .map_err(err)?;
        y += 30;
        for (swatch, label) in &g.entries {
            let mid = y + 9;
            match *swatch {
                Swatch::Line(color, stroke) => {
                    let pts = [(x, mid), (x + 40, mid)];
                    let s = style(color, if g.bold { 3 } else { 2 });
                    match stroke {
                        Stroke::Solid => area.draw(&PathElement::new(pts, s)),
                        Stroke::Dashed => area.draw(&DashedPathElement::new(pts, 10, 6, s)),
                        Stroke::Dotted => area.draw(&DashedPathElement::new(pts, 3, 4, s)),
                    }
                    .map_err(err)?;
                }
                Swatch::Fill(color) => area
                    .draw(&Rectangle::new(
                        [(x, mid - 8), (x + 40, mid + 8)],
                        color.mix(0.28).filled(),
                    ))
                    .map_err(err)?,
                Swatch::Cross => area
                    .draw(&Cross::new((x + 20, mid), 9, style(BLACK, 3)))
                    .map_err(err)?,
            }
            for line in wrap(label, 34) {
                area.draw(&Text::new(line, (x + 52, y), text.clone()))
                    .map_err(err)?;
                y += 21;
            }
            y += 8;
        }
    }
    Ok(())
}
