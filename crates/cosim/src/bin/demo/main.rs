//! `demo`: the paper's behaviours through the native co-simulation master.
//!
//! ```text
//! demo [--out DIR] [--fmu-dir DIR]
//! ```
//!
//! Runs the closed loops of every figure (`figures.rs`) through the two
//! `.fmu` files, prints a table (time to target against the time-optimal
//! oracle, settling, overshoot, sign changes of `u`), and writes into `DIR`
//! (`target/demo`): one CSV per run, `summary.md`, and a PNG and an SVG
//! phase-plane figure per figure with the switching curves and regions,
//! the adaptive estimate's figure (`adaptive.rs`) and the drive chain's
//! (`drive.rs`: the linear axis, and a rotary servo axis through the
//! rotational twins).

mod adaptive;
mod clip;
mod drive;
mod figures;
mod font;
mod overlay;
mod plot;
mod setup;
mod table;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use cosim::{Fmus, Trajectory};

use crate::figures::Figure;
use crate::plot::{Plot, Series};
use crate::setup::Level;
use crate::table::Row;

struct Args {
    out: PathBuf,
    fmu_dir: PathBuf,
}

fn parse_args() -> Result<Args, String> {
    let usage = "usage: demo [--out DIR] [--fmu-dir DIR]";
    let mut args = std::env::args().skip(1);
    let mut out = cosim::fmu_dir().with_file_name("demo");
    let mut fmu_dir = cosim::fmu_dir();
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().ok_or(usage)?.into(),
            "--fmu-dir" => fmu_dir = args.next().ok_or(usage)?.into(),
            _ => return Err(format!("unexpected argument {a:?}\n{usage}")),
        }
    }
    Ok(Args { out, fmu_dir })
}

/// `[lo, hi]` widened by `margin` of its width on each side.
fn widen(lo: f64, hi: f64, margin: f64) -> (f64, f64) {
    let pad = (hi - lo).max(0.2) * margin;
    (lo - pad, hi + pad)
}

/// The drawn ranges: the trajectories and the target, with a margin.
fn ranges(fig: &Figure, runs: &[Trajectory]) -> ((f64, f64), (f64, f64)) {
    let target = fig.reference().target;
    let (mut x0, mut x1, mut y0, mut y1) = (target.0, target.0, target.1, target.1);
    for s in runs.iter().flat_map(|r| &r.samples) {
        x0 = x0.min(s.position);
        x1 = x1.max(s.position);
        y0 = y0.min(s.velocity);
        y1 = y1.max(s.velocity);
    }
    (widen(x0, x1, 0.08), widen(y0, y1, 0.12))
}

fn write(path: &Path, text: &str) -> Result<(), String> {
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Runs, records and draws one figure; returns its table rows.
fn figure(fmus: &Fmus, fig: &Figure, out: &Path) -> Result<Vec<Row>, String> {
    let mut runs = Vec::new();
    let mut rows = Vec::new();
    for (i, run) in fig.runs.iter().enumerate() {
        let name = format!("{}_run{}", fig.id, i + 1);
        let scenario = run.setup.scenario(&name);
        let tr = cosim::simulate(fmus, &scenario).map_err(|e| format!("{name}: {e}"))?;
        write(&out.join(format!("{name}.csv")), &tr.to_csv())?;
        let json = serde_json::to_string_pretty(&scenario).map_err(|e| e.to_string())?;
        write(&out.join(format!("{name}.json")), &json)?;
        rows.push(Row::new(fig, run, &tr));
        runs.push(tr);
    }
    // a drawn level is known after the run: name it in the legend
    let labels: Vec<String> = fig
        .runs
        .iter()
        .zip(&runs)
        .map(|(r, t)| match (r.setup.plant, t.samples.first()) {
            (Level::Drawn { .. }, Some(s)) => format!("{}: nu = {:.3}", r.label, s.nu),
            _ => r.label.clone(),
        })
        .collect();
    let (x, y) = ranges(fig, &runs);
    let overlays = overlay::of(fig, y.0.abs().max(y.1.abs()));
    let title = format!("{}: {}", fig.paper, fig.title);
    let plot = Plot {
        title: &title,
        series: labels
            .iter()
            .zip(&runs)
            .map(|(label, t)| Series {
                label,
                samples: &t.samples,
            })
            .collect(),
        overlays: &overlays,
        target: fig.reference().target,
        x,
        y,
    };
    plot::render(&plot, &out.join(fig.id))?;
    Ok(rows)
}

fn run() -> Result<(), String> {
    let args = parse_args()?;
    let font = font::load()?;
    let fmus = Fmus::load(&args.fmu_dir).map_err(|e| e.to_string())?;
    std::fs::create_dir_all(&args.out)
        .map_err(|e| format!("cannot create {}: {e}", args.out.display()))?;
    println!(
        "Closed loops TimeOptimalController -> RandomFrictionPlant through the native FMI master \
         (mass 1 kg, force_max 1 N, Coulomb friction, Gauss-Seidel, h = {} s):\n",
        setup::STEP
    );
    let mut rows = Vec::new();
    for fig in figures::all() {
        rows.extend(figure(&fmus, &fig, &args.out)?);
    }
    rows.extend(adaptive::run(&fmus, &args.out)?);
    rows.extend(drive::run(&fmus, &drive::LINEAR, &args.out)?);
    // the rotary axis through the rotational twins
    let twins = Fmus::load_rotational(&args.fmu_dir).map_err(|e| e.to_string())?;
    rows.extend(drive::run(&twins, &drive::ROTARY, &args.out)?);
    print!("{}", table::text(&rows));
    write(&args.out.join("summary.md"), &table::markdown(&rows))?;
    println!(
        "\nwrote {}: per figure <id>.png and <id>.svg, per run <id>_runN.csv and .json, \
         summary.md (text drawn with {})",
        args.out.display(),
        font.display()
    );
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("demo: {e}");
            ExitCode::FAILURE
        }
    }
}
