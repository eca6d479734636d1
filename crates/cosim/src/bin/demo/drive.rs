//! The drive chain's figure (docs/guide.md, "Telling the controller about
//! the drive chain"): one 1 m rest-to-rest move with the boundary layer and
//! the minimax rule (no overshoot) on the uniform support `[0.2, 0.4]`, the
//! plant's level 0.3, through a drive chain on the plant (10 ms dead time,
//! a 50 ms current-loop lag, noisy position and velocity readings, the
//! controller connected to the readings). Two loops: the controller not
//! told the chain (its chain parameters 0) and told it (the plant's
//! values). Panels: the phase plane of the true state, and the position
//! error, the velocity and the control over time, with `T*`.

use std::path::Path;

use cosim::{ClosedLoop, Fmus, Sample, Scenario, Trajectory};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;

use crate::figures::{Figure, Overlay, Run};
use crate::overlay::Stroke;
use crate::plot::{
    COLORS, FONT, Fallible, Group, LEGEND_WIDTH, Swatch, draw_legend, err, style, tick,
};
use crate::setup::{Level, Setup};
use crate::table::Row;

/// File name stem.
pub const ID: &str = "drive_chain";
/// Pixels: taller than the other figures, for four panels.
const SIZE: (u32, u32) = (1280, 1100);
/// The length of both runs (s): long enough to show the untold loop's
/// limit cycle after the told loop has settled.
const DURATION: f64 = 4.0;

/// The plant's drive chain, and what the told controller is told.
#[derive(Debug, Clone, Copy)]
struct Chain {
    /// `dead_time` (s).
    dead_time: f64,
    /// `actuator_time_constant` (s).
    lag: f64,
    /// `position_noise` (m).
    position_noise: f64,
    /// `velocity_noise` (m/s).
    velocity_noise: f64,
}

const CHAIN: Chain = Chain {
    dead_time: 0.01,
    lag: 0.05,
    position_noise: 1e-6,
    velocity_noise: 1e-3,
};

/// The parameters both FMUs take under the same names.
fn parameters(c: &Chain) -> [(&'static str, f64); 4] {
    [
        ("dead_time", c.dead_time),
        ("actuator_time_constant", c.lag),
        ("position_noise", c.position_noise),
        ("velocity_noise", c.velocity_noise),
    ]
}

fn setup() -> Setup {
    Setup {
        structure: Structure::BoundaryLayer,
        rule: Rule::MinimaxNoOvershoot,
        plant: Level::Known(0.3),
        offset: 0.1,
        ..Setup::new((-1.0, 0.0))
    }
}

/// The figure's two loops (the table's rows come from them).
fn figure() -> Figure {
    Figure {
        id: ID,
        paper: "drive chain (extension)",
        title: "Drive chain (extension): dead time 10 ms, lag 50 ms, noisy readings; \
                boundary layer, minimax, nu = 0.3",
        runs: vec![
            Run {
                label: "controller not told the chain".to_owned(),
                setup: setup(),
            },
            Run {
                label: "controller told the chain".to_owned(),
                setup: setup(),
            },
        ],
        overlay: Overlay::default(),
    }
}

/// The loop's scenario: the plant with the chain, the controller told it
/// or not, a fixed duration (the untold loop reports `reached` while it
/// still cycles).
fn scenario(run: &Run, told: bool, name: &str) -> Scenario {
    let mut s = run.setup.scenario(name);
    for (p, v) in parameters(&CHAIN) {
        s = s.plant(p, v);
        if told {
            s = s.controller(p, v);
        }
    }
    s.stop_time = DURATION;
    s.after_arrival = None;
    s
}

/// The controller's estimate at one communication point.
#[derive(Debug, Clone, Copy)]
struct Estimate {
    t: f64,
    position: f64,
    velocity: f64,
}

/// Runs one loop to its stop time, reading the controller's
/// `position_estimate`, `velocity_estimate` at every point too.
fn record(fmus: &Fmus, scenario: &Scenario) -> Result<(Trajectory, Vec<Estimate>), String> {
    let name = &scenario.name;
    let fail = |e: cosim::Error| format!("{name}: {e}");
    let mut lp = ClosedLoop::new(fmus, scenario).map_err(fail)?;
    let vrs = [
        lp.controller()
            .fmu()
            .vr("position_estimate")
            .map_err(fail)?,
        lp.controller()
            .fmu()
            .vr("velocity_estimate")
            .map_err(fail)?,
    ];
    let mut samples: Vec<Sample> = Vec::new();
    let mut estimates = Vec::new();
    for k in 0..=scenario.steps() {
        let s = lp.exchange().map_err(fail)?;
        let mut v = [0.0; 2];
        lp.controller().get_real(&vrs, &mut v).map_err(fail)?;
        estimates.push(Estimate {
            t: s.t,
            position: v[0],
            velocity: v[1],
        });
        samples.push(s);
        if k < scenario.steps() {
            lp.advance(&s).map_err(fail)?;
        }
    }
    lp.controller().terminate().map_err(fail)?;
    lp.plant().terminate().map_err(fail)?;
    let tr = Trajectory {
        scenario: scenario.name.clone(),
        samples,
    };
    Ok((tr, estimates))
}

fn write(path: &Path, text: &str) -> Fallible {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Runs, records and draws the figure; returns its table rows.
pub fn run(fmus: &Fmus, out: &Path) -> Result<Vec<Row>, String> {
    let fig = figure();
    let mut runs = Vec::new();
    let mut rows = Vec::new();
    for (i, run) in fig.runs.iter().enumerate() {
        let name = format!("{ID}_run{}", i + 1);
        let scenario = scenario(run, i == 1, &name);
        let (tr, est) = record(fmus, &scenario)?;
        let json = serde_json::to_string_pretty(&scenario).map_err(|e| e.to_string())?;
        write(&out.join(format!("{name}.json")), &json)?;
        write(&out.join(format!("{name}.csv")), &tr.to_csv())?;
        let mut csv = String::from("t,position_estimate,velocity_estimate\n");
        for e in &est {
            csv.push_str(&format!("{},{},{}\n", e.t, e.position, e.velocity));
        }
        write(&out.join(format!("{name}_estimate.csv")), &csv)?;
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
    )
    .map_err(|e| format!("{}: {e}", png.display()))?;
    let svg = stem.with_extension("svg");
    draw(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        &fig,
        &runs,
        &rows,
    )
    .map_err(|e| format!("{}: {e}", svg.display()))?;
    Ok(rows)
}

/// `T*`'s mark in the time plots.
const T_STAR: RGBColor = RGBColor(120, 120, 120);
/// The position error's window in the time plot (mm): the last
/// centimetres of the approach, the overshoot and the cycle around the
/// target, where the loops differ.
const ERROR_WINDOW_MM: f64 = 50.0;

fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    fig: &Figure,
    runs: &[Trajectory],
    rows: &[Row],
) -> Fallible {
    root.fill(&WHITE).map_err(err)?;
    let root = root.titled(fig.title, (FONT, 24)).map_err(err)?;
    let (w, h) = root.dim_in_pixel();
    let (left, right) = root.split_horizontally(w - LEGEND_WIDTH);
    let (top, bottom) = left.split_vertically(h * 2 / 5);
    let (whole, near) = top.split_horizontally((w - LEGEND_WIDTH) / 2);
    let target = fig.reference().target;
    let all = |_: &Sample| true;
    phase_plane(&whole, "(a) the move", target, runs, &all)?;
    // the zoom: what happens once the told loop could have arrived
    let t_star = rows.first().and_then(|r| r.t_star).unwrap_or(0.0);
    let late = |s: &Sample| s.t >= t_star;
    phase_plane(&near, "(b) at the target, t ≥ T*", target, runs, &late)?;
    let time = bottom.split_evenly((3, 1));
    let mm = |s: &Sample| (1e3 * (s.position - target.0)).clamp(-ERROR_WINDOW_MM, ERROR_WINDOW_MM);
    let mut v = (0.0_f64, 0.0_f64);
    for s in runs.iter().flat_map(|r| &r.samples) {
        v = (v.0.min(s.velocity), v.1.max(s.velocity));
    }
    let v = crate::widen(v.0, v.1, 0.06);
    let error_range = (-ERROR_WINDOW_MM * 1.05, ERROR_WINDOW_MM * 1.05);
    over_time(
        &time[0],
        "(c) position error (clipped to ±50 mm)",
        "x₁ − p_f (mm)",
        error_range,
        runs,
        t_star,
        &|s, _| mm(s),
    )?;
    over_time(
        &time[1],
        "(d) velocity",
        "x₂ (m/s)",
        v,
        runs,
        t_star,
        &|s, _| s.velocity,
    )?;
    // u is held over each step: drawn as a staircase
    over_time(
        &time[2],
        "(e) control",
        "u (1)",
        (-1.15, 1.15),
        runs,
        t_star,
        &|s, held| held.map_or(s.u, |p| p.u),
    )?;
    draw_legend(&right, &legend(fig, runs, rows))?;
    root.present().map_err(err)
}

fn mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    x_desc: &str,
    y_desc: &str,
    y_labels: usize,
) -> Fallible {
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
        .y_labels(y_labels)
        .axis_desc_style((FONT, 17))
        .label_style((FONT, 14))
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(210, 210, 210))
        .draw()
        .map_err(err)
}

/// The loops' true state `(x1 − p_f, x2)` over the samples `shown` keeps.
fn phase_plane<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    target: (f64, f64),
    runs: &[Trajectory],
    shown: &dyn Fn(&Sample) -> bool,
) -> Fallible {
    let error = |s: &Sample| s.position - target.0;
    let (mut x, mut y) = ((0.0_f64, 0.0_f64), (target.1, target.1));
    for s in runs.iter().flat_map(|r| &r.samples).filter(|s| shown(s)) {
        x = (x.0.min(error(s)), x.1.max(error(s)));
        y = (y.0.min(s.velocity), y.1.max(s.velocity));
    }
    let pad = |(lo, hi): (f64, f64), m: f64| {
        let d = (hi - lo).max(1e-3) * m;
        (lo - d, hi + d)
    };
    let (x, y) = (pad(x, 0.08), pad(y, 0.1));
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .caption(caption, (FONT, 18))
        .x_label_area_size(44)
        .y_label_area_size(64)
        .build_cartesian_2d(x.0..x.1, y.0..y.1)
        .map_err(err)?;
    mesh(
        &mut chart,
        "position error x₁ − p_f (m)",
        "velocity x₂ (m/s)",
        8,
    )?;
    let axis = style(RGBColor(150, 150, 150), 1);
    chart
        .draw_series(LineSeries::new([(x.0, 0.0), (x.1, 0.0)], axis))
        .map_err(err)?;
    for (i, r) in runs.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts: Vec<(f64, f64)> = r
            .samples
            .iter()
            .filter(|s| shown(s))
            .map(|s| (error(s), s.velocity))
            .collect();
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), style(color, 2)))
            .map_err(err)?;
        if let Some(&first) = pts.first() {
            chart
                .draw_series([Circle::new(first, 5, color.filled())])
                .map_err(err)?;
        }
    }
    chart
        .draw_series([Cross::new((0.0, target.1), 9, style(BLACK, 3))])
        .map_err(err)?;
    Ok(())
}

/// One quantity of both loops over time, `T*` marked; `value` gets the
/// sample and, for a held quantity, the previous sample (the staircase's
/// riser).
fn over_time<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    y_desc: &str,
    y: (f64, f64),
    runs: &[Trajectory],
    t_star: f64,
    value: &dyn Fn(&Sample, Option<&Sample>) -> f64,
) -> Fallible {
    let held = caption.contains("control");
    let t_end = DURATION;
    let mut chart = ChartBuilder::on(area)
        .margin(8)
        .caption(caption, (FONT, 17))
        .x_label_area_size(40)
        .y_label_area_size(64)
        .build_cartesian_2d(0.0..t_end, y.0..y.1)
        .map_err(err)?;
    mesh(&mut chart, "time t (s)", y_desc, 5)?;
    let axis = style(RGBColor(150, 150, 150), 1);
    chart
        .draw_series(LineSeries::new([(0.0, 0.0), (t_end, 0.0)], axis))
        .map_err(err)?;
    chart
        .draw_series(DashedLineSeries::new(
            [(t_star, y.0), (t_star, y.1)],
            3,
            4,
            style(T_STAR, 2),
        ))
        .map_err(err)?;
    for (i, r) in runs.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let mut pts = Vec::with_capacity(2 * r.samples.len());
        for (k, s) in r.samples.iter().enumerate() {
            if held && k > 0 {
                pts.push((s.t, value(s, Some(&r.samples[k - 1]))));
            }
            pts.push((s.t, value(s, None)));
        }
        chart
            .draw_series(LineSeries::new(pts, style(color, if held { 1 } else { 2 })))
            .map_err(err)?;
    }
    Ok(())
}

/// The largest `|x1 − p_f|` (m) over the last second of a run: the
/// amplitude of a cycle around the target.
fn last_second_amplitude(tr: &Trajectory, target: f64) -> f64 {
    tr.samples
        .iter()
        .filter(|s| s.t >= DURATION - 1.0)
        .map(|s| (s.position - target).abs())
        .fold(0.0, f64::max)
}

fn legend(fig: &Figure, runs: &[Trajectory], rows: &[Row]) -> Vec<Group> {
    let target = fig.reference().target;
    let mut loops = Vec::new();
    for (i, ((run, row), tr)) in fig.runs.iter().zip(rows).zip(runs).enumerate() {
        let settled = match row.settled {
            Some(Some(t)) => format!("settled from {t:.3} s"),
            _ => format!(
                "does not settle (±{:.1} mm in the last second)",
                1e3 * last_second_amplitude(tr, target.0)
            ),
        };
        let times = match (row.arrival, row.t_star) {
            (Some(t), Some(ts)) => format!("T = {t:.3} s, T/T* = {:.3}", t / ts),
            _ => "never reached".to_owned(),
        };
        loops.push((
            Swatch::Line(COLORS[i % COLORS.len()], Stroke::Solid),
            format!(
                "{}: {times}, {settled}, overshoot {:.1} mm, {} sign changes of u",
                run.label,
                1e3 * row.overshoot.unwrap_or(0.0),
                row.sign_changes
            ),
        ));
    }
    loops.push((
        Swatch::Cross,
        format!("target ({} m, {} m/s)", target.0, target.1),
    ));
    if let Some(ts) = rows.first().and_then(|r| r.t_star) {
        loops.push((
            Swatch::Line(T_STAR, Stroke::Dotted),
            format!("T* = {ts:.3} s (time-optimal for the true level, without the chain)"),
        ));
    }
    let c = CHAIN;
    let none = || Swatch::Line(WHITE, Stroke::Solid);
    let chain = vec![
        (
            none(),
            format!(
                "dead time {} ms, current-loop lag {} ms",
                1e3 * c.dead_time,
                1e3 * c.lag
            ),
        ),
        (
            none(),
            format!(
                "readings: position noise {} µm, velocity noise {} mm/s",
                1e6 * c.position_noise,
                1e3 * c.velocity_noise
            ),
        ),
        (
            none(),
            "told: the same four values on the controller; not told: 0".to_owned(),
        ),
    ];
    vec![
        Group {
            heading: "Loops (true state; dot = start, in (b) at T*)".to_owned(),
            entries: loops,
            bold: true,
        },
        Group {
            heading: "The plant's drive chain".to_owned(),
            entries: chain,
            bold: false,
        },
    ]
}
