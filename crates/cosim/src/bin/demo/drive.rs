//! The drive chain's figures: one rest-to-rest move with the boundary layer
//! and the minimax rule (no overshoot) on the uniform support `[0.2, 0.4]`,
//! the plant's level 0.3, through a drive chain on the plant, the
//! controller connected to the readings. Two loops: the controller not
//! told the chain (its chain parameters 0) and told it. Panels: the phase
//! plane of the true state, and the position error, the velocity and the
//! control over time, with `T*`. Two figures:
//!
//! * [`LINEAR`] (docs/guide.md, "Telling the controller about the drive
//!   chain"): the paper's axis over 1 m, a 10 ms dead time, a 50 ms
//!   current-loop lag, noisy position and velocity readings;
//! * [`ROTARY`] (docs/guide.md, "A rotary drive"): the rotational twins on
//!   the motor side of a geared servo axis, a 90° load move (`5π` rad at
//!   the motor), a 4 ms dead time, a 5 ms lag, an encoder and no speed
//!   sensor.

use std::path::Path;

use cosim::{ClosedLoop, Fmus, Sample, Scenario, Trajectory, Value};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use rtoc::control::decision::Rule;
use rtoc::control::law::Structure;
use rtoc::control::oracle::{Mechanics, chain_bound};

use crate::figures::{Figure, Overlay, Run};
use crate::overlay::Stroke;
use crate::plot::{
    COLORS, FONT, Fallible, Group, LEGEND_WIDTH, Swatch, draw_legend, err, style, tick,
};
use crate::setup::{Level, Setup};
use crate::table::Row;

/// Pixels: taller than the other figures, for four panels.
const SIZE: (u32, u32) = (1280, 1100);

/// One drive-chain figure.
pub struct Drive {
    /// File name stem.
    pub id: &'static str,
    /// The table's figure column.
    paper: &'static str,
    title: &'static str,
    /// The move (the same for both loops).
    setup: fn() -> Setup,
    /// The plant's chain, in the translational names (the loop renames
    /// them for the rotational twins).
    plant: fn() -> Vec<(&'static str, Value)>,
    /// What the told controller is told.
    told: fn() -> Vec<(&'static str, Value)>,
    /// The legend's lines on the chain.
    chain: &'static [&'static str],
    /// The length of both runs (s): long enough to show the untold loop's
    /// cycle after the told loop has settled.
    duration: f64,
    /// The units of position, of the position error (a thousandth of it)
    /// and of velocity.
    units: (&'static str, &'static str, &'static str),
    /// The position error's window in the time plot (in the thousandth
    /// unit): the last part of the approach, the overshoot and the cycle
    /// around the target, where the loops differ.
    error_window: f64,
}

/// The law both figures run, from `start` to rest at the origin.
fn law(start: (f64, f64)) -> Setup {
    Setup {
        structure: Structure::BoundaryLayer,
        rule: Rule::MinimaxNoOvershoot,
        plant: Level::Known(0.3),
        offset: 0.1,
        ..Setup::new(start)
    }
}

/// The linear axis: 10 ms dead time, a 50 ms lag, a position reading with
/// 1 µm of noise, a velocity reading with 1 mm/s; told the same four.
fn linear_chain() -> Vec<(&'static str, Value)> {
    vec![
        ("dead_time", 0.01.into()),
        ("actuator_time_constant", 0.05.into()),
        ("position_noise", 1e-6.into()),
        ("velocity_noise", 1e-3.into()),
    ]
}

pub const LINEAR: Drive = Drive {
    id: "drive_chain",
    paper: "drive chain (extension)",
    title: "Drive chain (extension): dead time 10 ms, lag 50 ms, noisy readings; \
            boundary layer, minimax, nu = 0.3",
    setup: || law((-1.0, 0.0)),
    plant: linear_chain,
    told: linear_chain,
    chain: &[
        "dead time 10 ms, current-loop lag 50 ms",
        "readings: position noise 1 µm, velocity noise 1 mm/s",
        "told: the same four values on the controller; not told: 0",
    ],
    duration: 4.0,
    units: ("m", "mm", "m/s"),
    error_window: 50.0,
};

/// The servo axis on the motor side: gear ratio 10, rotor 2e-4 kg.m2, load
/// 0.018 kg.m2 (`J = J_motor + J_load/n²`), peak torque 1.2 N.m.
const GEAR: f64 = 10.0;
const INERTIA: f64 = 2e-4 + 0.018 / (GEAR * GEAR);
const TORQUE_MAX: f64 = 1.2;
/// The encoder's resolution at the motor: 2^17 counts a revolution (rad).
const ENCODER: f64 = 2.0 * std::f64::consts::PI / 131_072.0;

/// 90° at the load, `n·π/2` at the motor, from rest to rest, in the motor's
/// tolerances (1e-3 rad, 1e-2 rad/s).
fn rotary_move() -> Setup {
    Setup {
        mass: INERTIA,
        force_max: TORQUE_MAX,
        tolerance: (1e-3, 1e-2),
        ..law((-GEAR * std::f64::consts::FRAC_PI_2, 0.0))
    }
}

/// A 4 ms fieldbus dead time, a 5 ms current loop, the encoder's rounding
/// (the speed reading exact: the untold controller reads the plant's
/// speed, a sensor the axis does not have).
fn rotary_plant() -> Vec<(&'static str, Value)> {
    vec![
        ("dead_time", 0.004.into()),
        ("actuator_time_constant", 0.005.into()),
        ("encoder_resolution", ENCODER.into()),
    ]
}

/// Told: the chain, no speed sensor, the encoder as a reading's noise.
fn rotary_told() -> Vec<(&'static str, Value)> {
    vec![
        ("dead_time", 0.004.into()),
        ("actuator_time_constant", 0.005.into()),
        ("velocity_input", false.into()),
        ("position_noise", (ENCODER / 12.0_f64.sqrt()).into()),
    ]
}

pub const ROTARY: Drive = Drive {
    id: "rotary_drive",
    paper: "rotary drive (extension)",
    title: "Rotary drive (extension): gear 10, 90° at the load; dead time 4 ms, lag 5 ms, \
            encoder; minimax, nu = 0.3",
    setup: rotary_move,
    plant: rotary_plant,
    told: rotary_told,
    chain: &[
        "motor side: J = 3.8e-4 kg.m², torque_max 1.2 N.m, move 5π rad",
        "dead time 4 ms, current-loop lag 5 ms",
        "encoder 2^17 counts/rev, no speed sensor",
        "told: the chain, velocity_input = false, angle_noise = r/√12",
        "not told: 0; it reads the plant's exact speed",
    ],
    duration: 0.6,
    units: ("rad", "mrad", "rad/s"),
    error_window: 1000.0,
};

impl Drive {
    /// The figure's two loops (the table's rows come from them).
    fn figure(&self) -> Figure {
        Figure {
            id: self.id,
            paper: self.paper,
            title: self.title,
            runs: vec![
                Run {
                    label: "controller not told the chain".to_owned(),
                    setup: (self.setup)(),
                },
                Run {
                    label: "controller told the chain".to_owned(),
                    setup: (self.setup)(),
                },
            ],
            overlay: Overlay::default(),
        }
    }

    /// The loop's scenario: the plant with the chain, the controller told
    /// it or not, a fixed duration (the untold loop may report `reached`
    /// while it still cycles).
    fn scenario(&self, run: &Run, told: bool, name: &str) -> Scenario {
        let mut s = run.setup.scenario(name);
        for (p, v) in (self.plant)() {
            s = s.plant(p, v);
        }
        if told {
            for (p, v) in (self.told)() {
                s = s.controller(p, v);
            }
        }
        s.stop_time = self.duration;
        s.after_arrival = None;
        s
    }
}

impl Drive {
    /// `T_bound` of the move: the least time behind the plant's dead time
    /// and lag at the plant's level (Coulomb friction, stiction 1).
    fn t_bound(&self, setup: &Setup) -> Result<f64, String> {
        let chain = (self.plant)();
        let value = |name: &str| {
            chain
                .iter()
                .find(|(p, _)| *p == name)
                .map_or(0.0, |(_, v)| match v {
                    Value::Real(x) => *x,
                    _ => 0.0,
                })
        };
        let nu = match setup.plant {
            Level::Known(nu) => nu,
            _ => return Err(format!("{}: T_bound needs a known plant level", self.id)),
        };
        let mech = Mechanics {
            a_max: setup.a_max(),
            shape: setup.shape(),
            stiction: 1.0,
        };
        let distance = (setup.target.0 - setup.start.0).abs();
        chain_bound(
            &mech,
            nu,
            value("actuator_time_constant"),
            value("dead_time"),
            distance,
        )
        .map(|b| b.t_bound)
        .map_err(|e| format!("{}: T_bound: {e}", self.id))
    }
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
            .vr(fmus.axis.name("position_estimate"))
            .map_err(fail)?,
        lp.controller()
            .fmu()
            .vr(fmus.axis.name("velocity_estimate"))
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

/// Runs, records and draws the figure `drive` through `fmus`; returns its
/// table rows.
pub fn run(fmus: &Fmus, drive: &Drive, out: &Path) -> Result<Vec<Row>, String> {
    let fig = drive.figure();
    let mut runs = Vec::new();
    let mut rows = Vec::new();
    for (i, run) in fig.runs.iter().enumerate() {
        let name = format!("{}_run{}", drive.id, i + 1);
        let scenario = drive.scenario(run, i == 1, &name);
        let (tr, est) = record(fmus, &scenario)?;
        let json = serde_json::to_string_pretty(&scenario).map_err(|e| e.to_string())?;
        write(&out.join(format!("{name}.json")), &json)?;
        write(&out.join(format!("{name}.csv")), &tr.to_csv())?;
        let mut csv = format!(
            "t,{},{}\n",
            fmus.axis.name("position_estimate"),
            fmus.axis.name("velocity_estimate")
        );
        for e in &est {
            csv.push_str(&format!("{},{},{}\n", e.t, e.position, e.velocity));
        }
        write(&out.join(format!("{name}_estimate.csv")), &csv)?;
        let mut row = Row::new(&fig, run, &tr);
        row.t_bound = Some(drive.t_bound(&run.setup)?);
        rows.push(row);
        runs.push(tr);
    }
    let stem = out.join(drive.id);
    let png = stem.with_extension("png");
    draw(
        BitMapBackend::new(&png, SIZE).into_drawing_area(),
        drive,
        &fig,
        &runs,
        &rows,
    )
    .map_err(|e| format!("{}: {e}", png.display()))?;
    let svg = stem.with_extension("svg");
    draw(
        SVGBackend::new(&svg, SIZE).into_drawing_area(),
        drive,
        &fig,
        &runs,
        &rows,
    )
    .map_err(|e| format!("{}: {e}", svg.display()))?;
    Ok(rows)
}

/// `T*`'s mark in the time plots.
const T_STAR: RGBColor = RGBColor(120, 120, 120);
/// `T_bound`'s mark.
const T_BOUND: RGBColor = RGBColor(0, 0, 0);
fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    drive: &Drive,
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
    phase_plane(&whole, "(a) the move", drive, target, runs, &all)?;
    // the zoom: what happens once the told loop could have arrived
    let t_star = rows.first().and_then(|r| r.t_star).unwrap_or(0.0);
    let t_bound = rows.first().and_then(|r| r.t_bound);
    let late = |s: &Sample| s.t >= t_star;
    phase_plane(
        &near,
        "(b) at the target, t ≥ T*",
        drive,
        target,
        runs,
        &late,
    )?;
    let time = bottom.split_evenly((3, 1));
    let (_, small, speed) = drive.units;
    let window = drive.error_window;
    let milli = |s: &Sample| (1e3 * (s.position - target.0)).clamp(-window, window);
    let mut v = (0.0_f64, 0.0_f64);
    for s in runs.iter().flat_map(|r| &r.samples) {
        v = (v.0.min(s.velocity), v.1.max(s.velocity));
    }
    let v = crate::widen(v.0, v.1, 0.06);
    let error_range = (-window * 1.05, window * 1.05);
    over_time(
        &time[0],
        &format!("(c) position error (clipped to ±{window} {small})"),
        &format!("x₁ − p_f ({small})"),
        error_range,
        runs,
        (t_star, t_bound, drive.duration),
        &|s, _| milli(s),
    )?;
    over_time(
        &time[1],
        "(d) velocity",
        &format!("x₂ ({speed})"),
        v,
        runs,
        (t_star, t_bound, drive.duration),
        &|s, _| s.velocity,
    )?;
    // u is held over each step: drawn as a staircase
    over_time(
        &time[2],
        "(e) control",
        "u (1)",
        (-1.15, 1.15),
        runs,
        (t_star, t_bound, drive.duration),
        &|s, held| held.map_or(s.u, |p| p.u),
    )?;
    draw_legend(&right, &legend(drive, fig, runs, rows))?;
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
    drive: &Drive,
    target: (f64, f64),
    runs: &[Trajectory],
    shown: &dyn Fn(&Sample) -> bool,
) -> Fallible {
    let (position, _, speed) = drive.units;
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
        &format!("position error x₁ − p_f ({position})"),
        &format!("velocity x₂ ({speed})"),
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
    (t_star, t_bound, t_end): (f64, Option<f64>, f64),
    value: &dyn Fn(&Sample, Option<&Sample>) -> f64,
) -> Fallible {
    let held = caption.contains("control");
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
    if let Some(tb) = t_bound {
        chart
            .draw_series(DashedLineSeries::new(
                [(tb, y.0), (tb, y.1)],
                10,
                5,
                style(T_BOUND, 2),
            ))
            .map_err(err)?;
    }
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

/// The largest `|x1 − p_f|` over the last quarter of a run (the last
/// second of the 4 s runs): the amplitude of a cycle around the target.
fn last_quarter_amplitude(tr: &Trajectory, target: f64, duration: f64) -> f64 {
    tr.samples
        .iter()
        .filter(|s| s.t >= 0.75 * duration)
        .map(|s| (s.position - target).abs())
        .fold(0.0, f64::max)
}

fn legend(drive: &Drive, fig: &Figure, runs: &[Trajectory], rows: &[Row]) -> Vec<Group> {
    let target = fig.reference().target;
    let (position, small, speed) = drive.units;
    let quarter = 0.25 * drive.duration;
    let mut loops = Vec::new();
    for (i, ((run, row), tr)) in fig.runs.iter().zip(rows).zip(runs).enumerate() {
        let settled = match row.settled {
            Some(Some(t)) => format!("settled from {t:.3} s"),
            _ => format!(
                "does not settle (±{:.1} {small} in the last {})",
                1e3 * last_quarter_amplitude(tr, target.0, drive.duration),
                if quarter == 1.0 {
                    "second".to_owned()
                } else {
                    format!("{quarter} s")
                }
            ),
        };
        let times = match (row.arrival, row.t_star) {
            (Some(t), Some(ts)) => match (row.settled, row.t_bound) {
                (Some(Some(st)), Some(tb)) => format!(
                    "T = {t:.3} s, T/T* = {:.3}, settled/T_bound = {:.3}",
                    t / ts,
                    st / tb
                ),
                _ => format!("T = {t:.3} s, T/T* = {:.3}", t / ts),
            },
            _ => "never reached".to_owned(),
        };
        loops.push((
            Swatch::Line(COLORS[i % COLORS.len()], Stroke::Solid),
            format!(
                "{}: {times}, {settled}, overshoot {:.1} {small}, {} sign changes of u",
                run.label,
                1e3 * row.overshoot.unwrap_or(0.0),
                row.sign_changes
            ),
        ));
    }
    loops.push((
        Swatch::Cross,
        format!("target ({} {position}, {} {speed})", target.0, target.1),
    ));
    if let Some(ts) = rows.first().and_then(|r| r.t_star) {
        loops.push((
            Swatch::Line(T_STAR, Stroke::Dotted),
            format!("T* = {ts:.3} s (time-optimal for the true level, without the chain)"),
        ));
    }
    if let Some(tb) = rows.first().and_then(|r| r.t_bound) {
        loops.push((
            Swatch::Line(T_BOUND, Stroke::Dashed),
            format!("T_bound = {tb:.3} s (the least time behind the chain, at the true level)"),
        ));
    }
    let none = || Swatch::Line(WHITE, Stroke::Solid);
    let chain = drive
        .chain
        .iter()
        .map(|line| (none(), (*line).to_owned()))
        .collect();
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
