//! `bench`: the control-quality benchmark and the compute cost of the built
//! FMUs (instructions per co-simulation step, counted with callgrind).

use std::fmt::Write as _;
use std::process::Command;

use crate::util::{Result, cargo, output, root, run, target_dir};

/// The cases of the per-step cost, with their targets (instructions).
const CASES: [(&str, &str, u64); 15] = [
    (
        "controller_coulomb_bang_bang",
        "controller, Coulomb, bang-bang",
        1000,
    ),
    (
        "controller_stribeck_boundary_layer",
        "controller, Stribeck, boundary layer",
        2000,
    ),
    (
        "controller_coulomb_bang_bang_adaptive",
        "controller, Coulomb, bang-bang, adaptive",
        4000,
    ),
    (
        "controller_stribeck_boundary_layer_adaptive",
        "controller, Stribeck, boundary layer, adaptive",
        4000,
    ),
    (
        "controller_coulomb_bang_bang_drive_chain",
        "controller, Coulomb, bang-bang, drive chain (10 ms dead time, 20 ms lag, filter)",
        8000, // behind a lag the chain's own law runs (docs/benchmarks.md)
    ),
    (
        "controller_coulomb_boundary_layer_drive_chain",
        "controller, Coulomb, boundary layer, drive chain (10 ms dead time, 20 ms lag, filter)",
        8000, // behind a lag the chain's own law runs (docs/benchmarks.md)
    ),
    (
        "controller_coulomb_bang_bang_adaptive_drive_chain",
        "controller, Coulomb, bang-bang, adaptive, drive chain (10 ms dead time, 20 ms lag, filter)",
        8000,
    ),
    (
        "controller_coulomb_bang_bang_load",
        "controller, Coulomb, bang-bang, minimax over a load known to +-10 %",
        1000,
    ),
    (
        "controller_coulomb_bang_bang_adaptive_load",
        "controller, Coulomb, bang-bang, adaptive over a load known to +-10 %",
        8000,
    ),
    (
        "controller_servo_adaptive",
        "controller, servo axis (10 ms dead time, 20 ms lag), adaptive, exact readings",
        8000,
    ),
    (
        "controller_servo_minimax",
        "controller, servo axis (10 ms dead time, 20 ms lag), minimax, exact readings",
        8000,
    ),
    (
        "controller_servo_adaptive_encoder",
        "controller, servo axis (10 ms dead time, 20 ms lag), adaptive, encoder only",
        8000,
    ),
    (
        "controller_servo_adaptive_encoder_speed",
        "controller, servo axis (10 ms dead time, 20 ms lag), adaptive, encoder + speed sensor",
        8000,
    ),
    (
        "plant_coulomb_constant",
        "plant, Coulomb, constant level, 1 ms",
        1500,
    ),
    (
        "plant_stribeck_ou",
        "plant, Stribeck, ou level, 1 ms",
        20000,
    ),
];
/// The two step counts whose difference is measured.
const STEPS: (usize, usize) = (2_000, 22_000);

/// The campaigns' speed (`cargo xtask bench campaign [--quick]`): the native
/// loop against the fmpy loop, the Dask engine's overhead and scaling, a
/// 10^5-run campaign killed and resumed, the restore cost of FMU states
/// (`rtoc_campaign.bench`; target/bench/campaign.md).
pub fn run_campaign(args: &[String]) -> Result<()> {
    crate::fmu::build()?;
    crate::campaign::build_native()?;
    let python = crate::tests::venv()?;
    run(Command::new(python)
        .args(["-m", "rtoc_campaign.bench"])
        .args(args)
        .current_dir(root())
        .env("PYTHONPATH", root().join("tools").join("python"))
        .env("RTOC_FMU_DIR", target_dir().join("fmu"))
        .env("RTOC_CAMPAIGN_NATIVE", crate::campaign::native_module()))
}

/// Only the instructions per co-simulation step (`cargo xtask bench steps`).
pub fn run_steps() -> Result<()> {
    crate::fmu::build()?;
    run(cargo().args(["build", "--release", "-p", "bench", "--bin", "step_cost"]))?;
    step_costs()
}

/// Builds the FMUs, runs the quality benchmark, then the instruction counts.
pub fn run_all() -> Result<()> {
    crate::fmu::build()?;
    run(cargo().args(["run", "--release", "-p", "bench", "--bin", "quality"]))?;
    run(cargo().args(["build", "--release", "-p", "bench", "--bin", "step_cost"]))?;
    step_costs()?;
    fmpy_share()?;
    println!("xtask bench: wrote target/bench/quality.md, quality.json, step_cost.md");
    Ok(())
}

/// Instructions callgrind counts for `case` over `steps` steps.
fn instructions(case: &str, steps: usize, dry: bool) -> Result<u64> {
    let exe = target_dir().join("release/step_cost");
    let mut cmd = Command::new("valgrind");
    cmd.args(["--tool=callgrind", "--callgrind-out-file=/dev/null"])
        .arg(&exe)
        .args([case, &steps.to_string()])
        .current_dir(root())
        .env("RTOC_FMU_LIB_DIR", target_dir().join("release"));
    if dry {
        cmd.arg("dry");
    }
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
    let err = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() {
        return Err(format!("step_cost {case} failed under callgrind:\n{err}"));
    }
    err.lines()
        .find_map(|l| l.split("Collected :").nth(1))
        .and_then(|n| n.trim().parse().ok())
        .ok_or_else(|| format!("no instruction count in callgrind's output:\n{err}"))
}

/// The most instructions a single step of a servo-axis case takes (a 1 ms
/// cycle on a small target must fit it).
const WORST_STEP: u64 = 200_000;
/// Steps of the worst-step run: ten moves of the servo axis.
const WORST_STEPS: usize = 2_000;

/// The instructions of the costliest single co-simulation step of `case`:
/// callgrind writes its counts before every `fmi2SetReal` (one per step),
/// and the largest difference is the worst step (its driver loop
/// included, some hundred instructions).
fn worst_step(case: &str) -> Result<u64> {
    let exe = target_dir().join("release/step_cost");
    let dir = target_dir().join("bench/worst");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let out_file = dir.join("callgrind.out");
    let out = Command::new("valgrind")
        .args(["--tool=callgrind", "--dump-before=fmi2SetReal"])
        .arg(format!("--callgrind-out-file={}", out_file.display()))
        .arg(&exe)
        .args([case, &WORST_STEPS.to_string()])
        .current_dir(root())
        .env("RTOC_FMU_LIB_DIR", target_dir().join("release"))
        .output()
        .map_err(|e| format!("cannot run valgrind: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "step_cost {case} failed under callgrind:\n{}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let mut counts: Vec<(usize, u64)> = Vec::new();
    for entry in
        std::fs::read_dir(&dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?
    {
        let path = entry.map_err(|e| e.to_string())?.path();
        let part = path
            .extension()
            .and_then(|e| e.to_str())
            .and_then(|e| e.parse::<usize>().ok());
        let Some(part) = part else { continue };
        let text = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
        if let Some(total) = text
            .lines()
            .find_map(|l| l.strip_prefix("totals: "))
            .and_then(|n| n.trim().parse().ok())
        {
            counts.push((part, total));
        }
    }
    counts.sort();
    // the first dumps hold the set-up (the driver sets at most ten
    // parameters with fmi2SetReal, and initialises), the last the end of
    // the run
    counts
        .iter()
        .skip(12)
        .take(counts.len().saturating_sub(13))
        .map(|&(_, n)| n)
        .max()
        .ok_or_else(|| format!("no per-step counts from callgrind for {case}"))
}

/// Native time per step of `case` (ns), from the driver's own clock.
fn native_ns(case: &str) -> Result<f64> {
    let out = output(
        Command::new(target_dir().join("release/step_cost"))
            .args([case, "200000"])
            .current_dir(root())
            .env("RTOC_FMU_LIB_DIR", target_dir().join("release"))
            .env("STEP_COST_TIME", "1"),
    )?;
    out.split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| format!("no time in {out:?}"))
}

/// The share of an fmpy closed loop spent inside the two FMUs.
fn fmpy_share() -> Result<()> {
    let python = crate::tests::venv()?;
    let out = output(
        Command::new(python)
            .arg(root().join("tools/python/fmpy_share.py"))
            .arg(target_dir().join("fmu"))
            .arg("20000")
            .current_dir(root()),
    )?;
    let fmpy: f64 = out
        .split_whitespace()
        .next()
        .and_then(|n| n.parse().ok())
        .ok_or_else(|| format!("no time in {out:?}"))?;
    let inside = native_ns("controller_coulomb_bang_bang")? + native_ns("plant_coulomb_constant")?;
    let md = format!(
        "\n| fmpy closed loop, Coulomb, bang-bang, 1 ms | ns per step |\n| --- | --: |\n| whole step through fmpy (6 calls) | {fmpy:.0} |\n| inside the two FMUs (native driver) | {inside:.0} |\n| share inside the FMUs | {:.1} % |\n",
        100.0 * inside / fmpy
    );
    println!("{md}");
    let path = target_dir().join("bench/step_cost.md");
    let mut text = std::fs::read_to_string(&path).unwrap_or_default();
    text.push_str(&md);
    std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn step_costs() -> Result<()> {
    crate::valgrind::ensure_valgrind()?;
    let per_step = |case: &str, dry: bool| -> Result<f64> {
        let a = instructions(case, STEPS.0, dry)?;
        let b = instructions(case, STEPS.1, dry)?;
        Ok((b as f64 - a as f64) / (STEPS.1 - STEPS.0) as f64)
    };
    let mut md = String::from(
        "| case | instructions per step (set inputs + get outputs + fmi2DoStep) | of which the driver's own loop | target |\n| --- | --: | --: | --: |\n",
    );
    for (case, label, target) in CASES {
        let total = per_step(case, false)?;
        let driver = per_step(case, true)?;
        println!(
            "{label}: {total:.0} instructions per step (driver loop {driver:.0}; target {target})"
        );
        writeln!(
            md,
            "| {label} | {:.0} | {:.0} | <= {target} |",
            total, driver
        )
        .expect("string");
    }
    md.push_str(
        "\n| servo axis case | the worst single step, driver loop included | target |\n| --- | --: | --: |\n",
    );
    for (case, label, _) in CASES.iter().filter(|(c, ..)| c.contains("servo")) {
        let worst = worst_step(case)?;
        println!("{label}: worst step {worst} instructions (target {WORST_STEP})");
        writeln!(md, "| {label} | {worst} | <= {WORST_STEP} |").expect("string");
    }
    let dir = target_dir().join("bench");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    std::fs::write(dir.join("step_cost.md"), &md)
        .map_err(|e| format!("cannot write step_cost.md: {e}"))?;
    println!("{md}");
    Ok(())
}
