//! The adaptive estimate's figure (beyond the paper; docs/guide.md,
//! "Adaptive estimate"): one 1 m rest-to-rest move with the boundary layer
//! and the minimax rule (no overshoot) on the uniform support `[0.2, 0.4]`,
//! the plant's level 0.3. Panel (a): the controller's outputs `nu_hat`,
//! `nu_mean ± nu_std` against the true level as the posterior narrows;
//! panel (b): the phase plane of the adaptive loop against the same loop
//! without adaptation, with their arrival times against `T*`.

use std::path::Path;

use cosim::{ClosedLoop, Fmus, Sample, Trajectory};
use plotters::coord::Shift;
use plotters::prelude::*;
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;

use crate::figures::{Figure, Overlay, Run};
use crate::overlay::Stroke;
use crate::plot::{
    COLORS, FONT, Fallible, Group, LEGEND_WIDTH, SIZE, Swatch, draw_legend, err, style, tick,
};
use crate::setup::{Level, STEP, Setup};
use crate::table::Row;

/// File name stem.
pub const ID: &str = "adaptive_estimate";
/// How long a run goes on after arrival (s), as the other figures.
const AFTER_ARRIVAL: f64 = 0.5;

/// The controller's view of the level at one communication point.
#[derive(Debug, Clone, Copy)]
struct Estimate {
    t: f64,
    nu_hat: f64,
    nu_mean: f64,
    nu_std: f64,
}

fn setup(adaptive: bool) -> Setup {
    Setup {
        structure: Structure::BoundaryLayer,
        rule: Rule::MinimaxNoOvershoot,
        plant: Level::Known(0.3),
        offset: 0.1,
        adaptive,
        ..Setup::new((-1.0, 0.0))
    }
}

/// The figure's two loops (the table's rows come from them).
fn figure() -> Figure {
    Figure {
        id: ID,
        paper: "adaptive (extension)",
        title: "Adaptive estimate (extension): boundary layer, minimax, nu in [0.2, 0.4], nu = 0.3",
        runs: vec![
            Run {
                label: "adaptive minimax (adaptation = posterior)".to_owned(),
                setup: setup(true),
            },
            Run {
                label: "minimax without adaptation (nu_hat = 0.2)".to_owned(),
                setup: setup(false),
            },
        ],
        overlay: Overlay::default(),
    }
}

/// Runs one loop like [`cosim::simulate`], reading the controller's
/// `nu_hat`, `nu_mean`, `nu_std` at every communication point too.
fn record(fmus: &Fmus, run: &Run, name: &str) -> Result<(Trajectory, Vec<Estimate>), String> {
    let scenario = run.setup.scenario(name);
    let fail = |e: cosim::Error| format!("{name}: {e}");
    let mut lp = ClosedLoop::new(fmus, &scenario).map_err(fail)?;
    let vrs = ["nu_hat", "nu_mean", "nu_std"]
        .map(|v| lp.controller().fmu().vr(v))
        .into_iter()
        .collect::<Result<Vec<u32>, _>>()
        .map_err(fail)?;
    let mut samples: Vec<Sample> = Vec::new();
    let mut estimates = Vec::new();
    let mut arrival = None;
    for k in 0..=scenario.steps() {
        let s = lp.exchange().map_err(fail)?;
        let mut v = [0.0; 3];
        lp.controller().get_real(&vrs, &mut v).map_err(fail)?;
        estimates.push(Estimate {
            t: s.t,
            nu_hat: v[0],
            nu_mean: v[1],
            nu_std: v[2],
        });
        samples.push(s);
        if s.reached && arrival.is_none() {
            arrival = Some(s.t);
        }
        if k == scenario.steps() || arrival.is_some_and(|a| s.t >= a + AFTER_ARRIVAL) {
            break;
        }
        lp.advance(&s).map_err(fail)?;
    }
    lp.controller().terminate().map_err(fail)?;
    lp.plant().terminate().map_err(fail)?;
    Ok((
        Trajectory {
            scenario: scenario.name,
            samples,
        },
        estimates,
    ))
}

fn write(path: &Path, text: &str) -> Fallible {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Runs, records and draws the figure; returns its table rows.
pub fn run(fmus: &Fmus, out: &Path) -> Result<Vec<Row>, String> {
    let fig = figure();
    let mut runs = Vec::new();
    let mut rows = Vec::new();
    let mut adaptive = Vec::new();
    for (i, run) in fig.runs.iter().enumerate() {
        let name = format!("{ID}_run{}", i + 1);
        let (tr, est) = record(fmus, run, &name)?;
        let json =
            serde_json::to_string_pretty(&run.setup.scenario(&name)).map_err(|e| e.to_string())?;
        write(&out.join(format!("{name}.json")), &json)?;
        write(&out.join(format!("{name}.csv")), &tr.to_csv())?;
        if run.setup.adaptive {
            let mut csv = String::from("t,nu_hat,nu_mean,nu_std\n");
            for e in &est {
                csv.push_str(&format!(
                    "{},{},{},{}\n",
                    e.t, e.nu_hat, e.nu_mean, e.nu_std
                ));
            }
            write(&out.join(format!("{name}_estimate.csv")), &csv)?;
            adaptive = est;
        }
        rows.push(Row::new(&fig, run, &tr));
        runs.push(tr);
    }
    let stem = out.join(ID);
    let png = stem.with_extension("png");
    draw(
        BitMapBackend::new(&png, SIZE).into_drawing_area(),
        &fig,
        &runs,
        &rows,
        &adaptive,
    )
    .map_err(|e| format!("{}: {e}", png.display()))?;
    let svg = stem.with_extension("svg");
    draw(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        &fig,
        &runs,
        &rows,
        &adaptive,
    )
    .map_err(|e| format!("{}: {e}", svg.display()))?;
    Ok(rows)
}

/// The true level, the posterior's band and mean, the estimate.
const TRUE: RGBColor = RGBColor(30, 30, 30);
const BAND: RGBColor = RGBColor(86, 180, 233);

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    runs: &[Trajectory],
    rows: &[Row],
    est: &[Estimate],
) -> Fallible {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(fig.title, (FONT, 26)).map_err(err)?;
    let (w, h) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w - LEGEND_WIDTH);
    let (top, bottom) = left.split_vertically(h / 2);
    estimate(&top, fig, est)?;
    phase_plane(&bottom, fig, runs)?;
    draw_legend(&right, &legend(fig, rows))?;
    root.present().map_err(err)
}

fn mesh<DB: DrawingBackend, X, Y>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<X, Y>>,
    x_desc: &str,
    y_desc: &str,
) -> Fallible
where
    X: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
    Y: plotters::coord::ranged1d::Ranged<ValueType = f64>
        + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .axis_desc_style((FONT, 19))
        .label_style((FONT, 15))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(err)
}

/// Panel (a): the estimate over time, on a logarithmic time axis (the
/// posterior narrows within the first tenth of a second of motion).
fn estimate<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    est: &[Estimate],
) -> Fallible {
    let Level::Known(nu) = fig.reference().plant else {
        unreachable!("a known level")
    };
    let support = fig.reference().support;
    let t_end = est.last().map_or(1.0, |e| e.t);
    let (t0, y) = (STEP, (support.0 - 0.02, support.1 + 0.02));
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .caption("(a) the estimate", (FONT, 19))
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d((t0..t_end).log_scale(), y.0..y.1)
        .map_err(err)?;
    mesh(
        &mut chart,
        "time t (s, logarithmic)",
        "friction level ν (1)",
    )?;
    let shown: Vec<&Estimate> = est.iter().filter(|e| e.t >= t0).collect();
    let clamp = |v: f64| v.clamp(y.0, y.1);
    let mut band: Vec<(f64, f64)> = shown
        .iter()
        .map(|e| (e.t, clamp(e.nu_mean + e.nu_std)))
        .collect();
    band.extend(
        shown
            .iter()
            .rev()
            .map(|e| (e.t, clamp(e.nu_mean - e.nu_std))),
    );
    chart
        .draw_series([Polygon::new(band, BAND.mix(0.35).filled())])
        .map_err(err)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(t0, nu), (t_end, nu)],
            10,
            6,
            style(TRUE, 2),
        ))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            shown.iter().map(|e| (e.t, e.nu_mean)),
            style(COLORS[2], 2),
        ))
        .map_err(err)?;
    chart
        .draw_series(LineSeries::new(
            shown.iter().map(|e| (e.t, e.nu_hat)),
            style(COLORS[0], 2),
        ))
        .map_err(err)?;
    Ok(())
}

/// Panel (b): the two loops in the phase plane.
fn phase_plane<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    fig: &Figure,
    runs: &[Trajectory],
) -> Fallible {
    let target = fig.reference().target;
    let (mut x, mut y) = ((target.0, target.0), (target.1, target.1));
    for s in runs.iter().flat_map(|r| &r.samples) {
        x = (x.0.min(s.position), x.1.max(s.position));
        y = (y.0.min(s.velocity), y.1.max(s.velocity));
    }
    let (x, y) = (crate::widen(x.0, x.1, 0.08), crate::widen(y.0, y.1, 0.12));
    let mut chart = ChartBuilder::on(area)
        .margin(12)
        .caption("(b) the trajectories", (FONT, 19))
        .x_label_area_size(48)
        .y_label_area_size(70)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    mesh(&mut chart, "position x₁ (m)", "velocity x₂ (m/s)")?;
    let axis = style(RGBColor(150, 150, 150), 1);
    chart
        .draw_series(LineSeries::new([(x.0, 0.0), (x.1, 0.0)], axis))
        .map_err(err)?;
    for (i, r) in runs.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts = r.samples.iter().map(|p| (p.position, p.velocity));
        if i == 0 {
            chart
                .draw_series(LineSeries::new(pts, style(color, 2)))
                .map_err(err)?;
        } else {
            chart
                .draw_series(DashedLineSeries::new(pts, 10, 6, style(color, 2)))
                .map_err(err)?;
        }
        if let Some(first) = r.samples.first() {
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
        .draw_series([Cross::new(target, 9, style(BLACK, 3))])
        .map_err(err)?;
    Ok(())
}

fn legend(fig: &Figure, rows: &[Row]) -> Vec<Group> {
    let Level::Known(nu) = fig.reference().plant else {
        unreachable!("a known level")
    };
    let credibility = 0.999;
    let estimate = vec![
        (
            Swatch::Line(TRUE, Stroke::Dashed),
            format!("true level ν = {nu}"),
        ),
        (
            Swatch::Line(COLORS[0], Stroke::Solid),
            format!("nu_hat: the posterior's lower bound at credibility {credibility}"),
        ),
        (Swatch::Line(COLORS[2], Stroke::Solid), "nu_mean".to_owned()),
        (Swatch::Fill(BAND), "nu_mean ± nu_std".to_owned()),
    ];
    let mut trajectories = Vec::new();
    for (i, (run, row)) in fig.runs.iter().zip(rows).enumerate() {
        let stroke = if i == 0 {
            Stroke::Solid
        } else {
            Stroke::Dashed
        };
        let times = match (row.arrival, row.t_star) {
            (Some(t), Some(ts)) => format!(": T = {t:.3} s, T/T* = {:.4}", t / ts),
            _ => String::new(),
        };
        trajectories.push((
            Swatch::Line(COLORS[i % COLORS.len()], stroke),
            format!("{}{times}", run.label),
        ));
    }
    let target = fig.reference().target;
    trajectories.push((
        Swatch::Cross,
        format!("target ({} m, {} m/s)", target.0, target.1),
    ));
    if let Some(ts) = rows.first().and_then(|r| r.t_star) {
        trajectories.push((
            Swatch::Line(WHITE, Stroke::Solid),
            format!("T* = {ts:.3} s (time-optimal for the true level)"),
        ));
    }
    vec![
        Group {
            heading: "(a) Controller outputs".to_owned(),
            entries: estimate,
            bold: false,
        },
        Group {
            heading: "(b) Trajectories (dot = start)".to_owned(),
            entries: trajectories,
            bold: true,
        },
    ]
}
