//! The tests where the cross-built binaries run (part of `cargo xtask
//! test`; alone, `cargo xtask cross`): the Windows DLLs under Wine, the ARM
//! shared objects under QEMU's user-mode emulation, each through its runner
//! script in `tools/cross/`.
//!
//! * **Closed loops.** The C harness `tools/cross/closed_loop.c`, compiled
//!   for each platform by its C compiler, loads the binaries shipped in the
//!   `.fmu` archives (extracted, as an importer would) and runs each
//!   [`SCENARIOS`] loop through the C API of each standard: the two FMUs and
//!   the rotational twins in FMI 2.0, the two FMUs in FMI 3.0. Every
//!   exchanged value (measured position and velocity, force, `reached`) of
//!   each communication point is compared with the Linux x86-64 run: bit for
//!   bit where both platforms' maths library is the same (glibc) or the
//!   scenario calls none; where the platform's own maths library (Windows:
//!   `exp` from msvcrt.dll) may round the last bit differently, within
//!   [`RELATIVE`] of each value and with the same settle step. The table
//!   goes to `target/cross/closed_loops.md`.
//! * **The reliability battery** (`crates/reliability`: bad input, misuse,
//!   fuzzing, soak, memory and threads, FMI 2.0 and 3.0), cross-built for
//!   each platform (`cargo test --release -Zbuild-std --target …`) and run
//!   by cargo through the runner of `.cargo/config.toml` against that
//!   platform's libraries, at the scale of [`battery_scale`]; with it the
//!   FMI layer's own tests ([`CROSS_TESTED`]), whose test model panics.

use std::io::Read;
use std::path::{Path, PathBuf};
use std::time::Instant;

use fmi_schema::{ModelInfo, VarType};

use crate::platform::{self, Fmi, LINUX_X86_64, Os, Platform};
use crate::util::{Result, rel, root, run, write_if_changed};

/// How far a value may differ from the Linux x86-64 one (relative to the
/// larger magnitude) where the maths libraries differ.
pub const RELATIVE: f64 = 1e-12;

/// A closed-loop scenario.
struct Scenario {
    name: &'static str,
    /// Whether it calls the maths library's transcendental functions (so
    /// another maths library may round differently in the last bit).
    uses_maths_library: bool,
    /// The settings `(controller?, translational name, value)`.
    settings: &'static [(Side, &'static str, Value)],
}

#[derive(Clone, Copy, PartialEq)]
enum Side {
    Controller,
    Plant,
}

enum Value {
    Real(f64),
    Int(i32),
    Item(&'static str),
}

use Side::{Controller as C, Plant as P};

/// The loops: a rest-to-rest move of 1 (m or rad) with the boundary layer
/// and the minimax estimate on the support [0.2, 0.4] (the SSP's default),
/// 3000 steps of 1 ms. `coulomb`: the plant at the constant level 0.3;
/// `stribeck`: Stribeck friction in both FMUs and a friction level that
/// varies in time (the `ou` process, seed 7), so the loop calls `exp`,
/// `ln` and `powf` every step, and draws random numbers.
const SCENARIOS: [Scenario; 2] = [
    Scenario {
        name: "coulomb",
        uses_maths_library: false,
        settings: &[
            (C, "target_position", Value::Real(1.0)),
            (C, "structure", Value::Item("closed_loop_boundary_layer")),
            (C, "rule", Value::Item("minimax")),
            (C, "nu_min", Value::Real(0.2)),
            (C, "nu_max", Value::Real(0.4)),
            (P, "nu_min", Value::Real(0.3)),
            (P, "nu_max", Value::Real(0.3)),
        ],
    },
    Scenario {
        name: "stribeck",
        uses_maths_library: true,
        settings: &[
            (C, "target_position", Value::Real(1.0)),
            (C, "structure", Value::Item("closed_loop_boundary_layer")),
            (C, "rule", Value::Item("minimax")),
            (C, "friction_model", Value::Item("stribeck")),
            (C, "nu_min", Value::Real(0.2)),
            (C, "nu_max", Value::Real(0.4)),
            (P, "friction_model", Value::Item("stribeck")),
            (P, "nu_min", Value::Real(0.2)),
            (P, "nu_max", Value::Real(0.4)),
            (P, "process", Value::Item("ou")),
            (P, "tau", Value::Real(0.2)),
            (P, "seed", Value::Int(7)),
        ],
    },
];

/// Communication steps of each loop, and their size (s).
const STEPS: u32 = 3000;
const STEP: f64 = 1e-3;

/// A pair of FMUs in one standard.
struct Pair {
    fmi: Fmi,
    controller: &'static ModelInfo,
    plant: &'static ModelInfo,
    /// The translational name → the name in these tables.
    rename: fn(&str) -> &str,
}

fn pairs() -> [Pair; 3] {
    let [controller, plant] = rtoc_fmus::all();
    let [rot_controller, rot_plant] = rtoc_fmus::rotational::all();
    [
        Pair {
            fmi: Fmi::Fmi2,
            controller,
            plant,
            rename: |n| n,
        },
        Pair {
            fmi: Fmi::Fmi2,
            controller: rot_controller,
            plant: rot_plant,
            rename: rtoc_fmus::rotational::name,
        },
        Pair {
            fmi: Fmi::Fmi3,
            controller,
            plant,
            rename: |n| n,
        },
    ]
}

impl Pair {
    fn version(&self) -> &'static str {
        self.fmi.version()
    }

    fn label(&self) -> String {
        format!(
            "{} + {}",
            self.controller.model_identifier, self.plant.model_identifier
        )
    }

    /// The `.fmu` archive of `info` in this standard (as `cargo xtask build` writes it).
    fn archive(&self, info: &ModelInfo) -> PathBuf {
        let dir = crate::util::target_dir().join("fmu");
        let dir = match self.fmi {
            Fmi::Fmi2 => dir,
            Fmi::Fmi3 => dir.join("fmi3"),
        };
        dir.join(format!("{}.fmu", info.model_identifier))
    }

    /// The value reference of the translational `name` in `side`'s table.
    fn vr(&self, side: Side, name: &str) -> Result<(u32, &'static fmi_schema::Variable)> {
        let info = match side {
            C => self.controller,
            P => self.plant,
        };
        let name = (self.rename)(name);
        let vr = info
            .vr(name)
            .ok_or_else(|| format!("{} has no variable `{name}`", info.model_identifier))?;
        Ok((
            vr,
            info.variable(vr).expect("a value reference of the table"),
        ))
    }

    /// The harness's arguments after the library directory.
    fn arguments(&self, scenario: &Scenario) -> Result<Vec<String>> {
        let vr = |side, name| self.vr(side, name).map(|(vr, _)| vr.to_string());
        let vrs = [
            vr(C, "position")?,
            vr(C, "velocity")?,
            vr(C, "force")?,
            vr(C, "reached")?,
            vr(P, "measured_position")?,
            vr(P, "measured_velocity")?,
            vr(P, "force")?,
        ]
        .join(",");
        let mut args = vec![
            STEPS.to_string(),
            STEP.to_string(),
            self.controller.model_identifier.to_string(),
            self.controller.guid().to_string(),
            self.plant.model_identifier.to_string(),
            self.plant.guid().to_string(),
            vrs,
        ];
        for (side, name, value) in scenario.settings {
            let (vr, variable) = self.vr(*side, name)?;
            let tag = if *side == C { 'c' } else { 'p' };
            let typed = match (value, variable.ty) {
                (Value::Real(x), VarType::Real { .. }) => format!("r:{x:?}"),
                (Value::Int(x), VarType::Integer { .. }) => format!("i:{x}"),
                (Value::Item(item), VarType::Enumeration { type_name, .. }) => {
                    let info = if *side == C {
                        self.controller
                    } else {
                        self.plant
                    };
                    let number = info
                        .enumeration(type_name)
                        .and_then(|e| e.value_of(item))
                        .ok_or_else(|| format!("`{name}` has no item `{item}`"))?;
                    format!("e:{number}")
                }
                _ => {
                    return Err(format!(
                        "scenario {}: `{name}` has another type",
                        scenario.name
                    ));
                }
            };
            args.push(format!("{tag}:{vr}={typed}"));
        }
        Ok(args)
    }
}

/// The closed loops, then the batteries on each cross platform.
pub fn run_all() -> Result<()> {
    let cross = platform::cross();
    if cross.is_empty() {
        println!("host only (--host-only / RTOC_HOST_ONLY): no tests under Wine or QEMU");
        return Ok(());
    }
    for p in &cross {
        p.ensure_runner()?;
    }
    closed_loops(&cross)?;
    batteries(&cross)
}

/// The working directory of the loops on `platform`.
fn loop_dir(platform: &Platform) -> PathBuf {
    platform::cross_dir().join("loops").join(platform.fmi3)
}

/// Compiles the harness for `platform`.
fn harness(platform: &Platform) -> Result<PathBuf> {
    let dir = loop_dir(platform);
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let exe = dir.join(match platform.os {
        Os::Linux => "closed_loop",
        Os::Windows => "closed_loop.exe",
    });
    let mut cc = std::process::Command::new(platform.cc);
    cc.args(["-std=c99", "-O2", "-Wall", "-o"])
        .arg(&exe)
        .arg(root().join("tools/cross/closed_loop.c"));
    if platform.os == Os::Linux {
        cc.arg("-ldl");
    }
    run(&mut cc)?;
    Ok(exe)
}

/// Extracts `binaries/<folder>/<id>.<ext>` of `pair`'s two FMUs into `dir`.
fn extract(pair: &Pair, platform: &Platform, dir: &Path) -> Result<()> {
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    for info in [pair.controller, pair.plant] {
        let archive = pair.archive(info);
        let file = format!("{}.{}", info.model_identifier, platform.extension());
        let entry = format!("binaries/{}/{file}", platform.folder(pair.fmi));
        let open = std::fs::File::open(&archive)
            .map_err(|e| format!("cannot open {}: {e}", archive.display()))?;
        let mut zip = zip::ZipArchive::new(open)
            .map_err(|e| format!("cannot read {}: {e}", archive.display()))?;
        let mut bytes = Vec::new();
        zip.by_name(&entry)
            .map_err(|e| format!("{} has no {entry}: {e}", rel(&archive)))?
            .read_to_end(&mut bytes)
            .map_err(|e| format!("cannot read {entry} of {}: {e}", archive.display()))?;
        let out = dir.join(&file);
        std::fs::write(&out, bytes).map_err(|e| format!("cannot write {}: {e}", out.display()))?;
    }
    Ok(())
}

/// One communication point: the bits of the measured position, velocity
/// and the force, and `reached`.
type Point = ([u64; 3], bool);

/// Runs one loop on `platform`; its communication points.
fn run_loop(platform: &Platform, exe: &Path, pair: &Pair, s: &Scenario) -> Result<Vec<Point>> {
    let dir = loop_dir(platform).join(match pair.fmi {
        Fmi::Fmi2 => "fmi2",
        Fmi::Fmi3 => "fmi3",
    });
    extract(pair, platform, &dir)?;
    let mut cmd = platform.command(exe);
    cmd.arg(match pair.fmi {
        Fmi::Fmi2 => "2",
        Fmi::Fmi3 => "3",
    })
    .arg(&dir)
    .args(pair.arguments(s)?)
    .env("WINEPREFIX", platform::cross_dir().join("wine-prefix"));
    let what = format!(
        "the {} loop of {} (FMI {}) on {}",
        s.name,
        pair.label(),
        pair.version(),
        platform.name
    );
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {what}: {e}"))?;
    if !out.status.success() {
        let stderr = String::from_utf8_lossy(&out.stderr);
        let hint = match platform.os {
            Os::Windows if !stderr.contains("closed_loop:") => {
                "; Wine did not start the program: it needs Debian's wine64 (`apt-get install -y \
                 wine64`), and a damaged prefix is removed with `rm -rf target/cross/wine-prefix`"
            }
            Os::Linux if !platform.is_host() && !stderr.contains("closed_loop:") => {
                "; QEMU did not start the program: it needs Debian's qemu-user-static and \
                 libc6-arm64-cross"
            }
            _ => "",
        };
        return Err(format!("{what} failed ({}):\n{stderr}{hint}", out.status));
    }
    let text = String::from_utf8_lossy(&out.stdout);
    let mut points = Vec::with_capacity(STEPS as usize);
    for line in text.lines() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let parse = |i: usize| {
            f.get(i)
                .and_then(|h| u64::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("{what}: unreadable line {line:?}"))
        };
        points.push(([parse(0)?, parse(1)?, parse(2)?], f.get(3) == Some(&"1")));
    }
    if points.len() != STEPS as usize {
        return Err(format!(
            "{what}: {} points instead of {STEPS}",
            points.len()
        ));
    }
    Ok(points)
}

/// The first communication point from which `reached` holds to the end.
fn settle_step(points: &[Point]) -> Option<usize> {
    let k = points.len() - points.iter().rev().take_while(|p| p.1).count();
    (k < points.len()).then_some(k)
}

/// How a run compares with the reference, as a table cell; an error when
/// it is not what the platform promises.
fn compare(reference: &[Point], run: &[Point], exact: bool) -> std::result::Result<String, String> {
    const SIGNALS: [&str; 3] = ["position", "velocity", "force"];
    let (settle_ref, settle) = (settle_step(reference), settle_step(run));
    let mut differ = 0;
    let mut first: Option<(usize, &str)> = None;
    let mut worst = 0.0f64;
    for (k, (a, b)) in reference.iter().zip(run).enumerate() {
        for ((&x, &y), signal) in a.0.iter().zip(&b.0).zip(SIGNALS) {
            if x != y {
                let (x, y) = (f64::from_bits(x), f64::from_bits(y));
                differ += 1;
                first.get_or_insert((k, signal));
                worst = worst.max((x - y).abs() / x.abs().max(y.abs()));
            }
        }
    }
    let reached_differ = reference
        .iter()
        .zip(run)
        .filter(|(a, b)| a.1 != b.1)
        .count();
    let settles = match settle_ref {
        Some(k) => format!("settles at step {k}"),
        None => "never settles".to_string(),
    };
    if differ == 0 && reached_differ == 0 {
        return Ok(format!("bit for bit ({settles})"));
    }
    let (k, signal) = first.unwrap_or((0, "reached"));
    let cell = format!(
        "{differ} of {} values differ in the last bits, at most {worst:.1e} relative, \
         the first at step {k} ({signal}); {settles} as on Linux x86-64",
        3 * reference.len()
    );
    if exact {
        return Err(format!("not bit for bit: {cell}"));
    }
    if settle != settle_ref {
        return Err(format!(
            "settles at {settle:?} instead of {settle_ref:?} (Linux x86-64): {cell}"
        ));
    }
    if worst.is_nan() || worst > RELATIVE {
        return Err(format!("beyond {RELATIVE:e} relative: {cell}"));
    }
    Ok(cell)
}

/// Every loop of [`SCENARIOS`] on the host and on each of `cross`, compared.
fn closed_loops(cross: &[Platform]) -> Result<()> {
    let t0 = Instant::now();
    let host = harness(&LINUX_X86_64)?;
    let exes: Vec<PathBuf> = cross.iter().map(harness).collect::<Result<_>>()?;
    let mut rows = Vec::new();
    let mut failures = Vec::new();
    for pair in pairs() {
        for s in &SCENARIOS {
            let reference = run_loop(&LINUX_X86_64, &host, &pair, s)?;
            let mut cells = Vec::new();
            for (p, exe) in cross.iter().zip(&exes) {
                let points = run_loop(p, exe, &pair, s)?;
                let exact = !s.uses_maths_library || p.maths == LINUX_X86_64.maths;
                match compare(&reference, &points, exact) {
                    Ok(cell) => cells.push(cell),
                    Err(e) => {
                        failures.push(format!(
                            "{} loop of {} (FMI {}) on {}: {e}",
                            s.name,
                            pair.label(),
                            pair.version(),
                            p.name
                        ));
                        cells.push(format!("**fails**: {e}"));
                    }
                }
            }
            rows.push(format!(
                "| {} | {} | {} | {} |",
                pair.version(),
                pair.label(),
                s.name,
                cells.join(" | ")
            ));
        }
    }
    let names: Vec<&str> = cross.iter().map(|p| p.name).collect();
    let table = format!(
        "Closed loops, {STEPS} steps of {STEP} s, each against the same loop on Linux x86-64 \
         (tools/src/cross.rs):\n\n| FMI | FMUs | scenario | {} |\n| --- | --- | --- |{}\n{}\n",
        names.join(" | "),
        " --- |".repeat(names.len()),
        rows.join("\n")
    );
    let path = platform::cross_dir().join("closed_loops.md");
    write_if_changed(&path, &table)?;
    println!(
        "{table}({} loops in {:.1} s; also in {})",
        rows.len() * (cross.len() + 1),
        t0.elapsed().as_secs_f64(),
        rel(&path)
    );
    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!("closed loops:\n  {}", failures.join("\n  ")))
    }
}

/// The scale of the reliability battery on `platform`: the environment of
/// the tests (`crates/reliability`, see docs/reliability.md).
pub fn battery_scale(platform: &Platform) -> &'static [(&'static str, &'static str)] {
    match platform.os {
        // Wine runs the x86-64 code natively, but its heap and threads are
        // slower: the controller's fuzzing takes 3.5 times as long as on
        // Linux, so a third of the sequences; the rest at full scale.
        Os::Windows => &[("RTOC_FUZZ_SEQUENCES", "2000")],
        // QEMU translates every instruction, about 30 times slower than
        // native here: a twelfth of the fuzz sequences, a tenth of the soak
        // steps, a fifth of the memory cycles.
        Os::Linux => &[
            ("RTOC_FUZZ_SEQUENCES", "500"),
            ("RTOC_SOAK_STEPS", "1000000"),
            ("RTOC_SOAK_CYCLES", "2000"),
        ],
    }
}

/// The packages whose tests run cross-built: the reliability battery, and
/// the FMI layer's own tests, whose small test model panics on purpose
/// (`a_panicking_model_gives_fatal_not_an_abort`): unwinding and its
/// containment (`catch_unwind` at every C entry point) work on the platform.
const CROSS_TESTED: [&str; 2] = ["reliability", "fmi-runtime"];

/// The reliability battery and the layer's tests, cross-built for all of
/// `cross` in one build, then run on each platform at its scale.
fn batteries(cross: &[Platform]) -> Result<()> {
    let t0 = Instant::now();
    let tested = |cargo: &mut std::process::Command| {
        for package in CROSS_TESTED {
            cargo.args(["-p", package]);
        }
        cargo.arg("--tests");
    };
    let mut build = platform::cross_cargo(cross, "test");
    tested(&mut build);
    run(build.arg("--no-run"))?;
    println!(
        "built the tests for {} in {:.0} s",
        cross
            .iter()
            .map(|p| p.name)
            .collect::<Vec<_>>()
            .join(" and "),
        t0.elapsed().as_secs_f64()
    );
    for p in cross {
        let t0 = Instant::now();
        let mut cargo = platform::cross_cargo(std::slice::from_ref(p), "test");
        tested(&mut cargo);
        cargo
            .env("RTOC_FMU_LIB_DIR", p.release_dir())
            .env("WINEPREFIX", platform::cross_dir().join("wine-prefix"));
        for (k, v) in battery_scale(p) {
            cargo.env(k, v);
        }
        run(&mut cargo).map_err(|e| {
            format!(
                "{e}\nthe reliability tests on {} failed (built for {}, run by {})",
                p.name,
                p.triple,
                p.runner.unwrap_or("the host")
            )
        })?;
        println!(
            "reliability and layer tests on {}: passed in {:.0} s",
            p.name,
            t0.elapsed().as_secs_f64()
        );
    }
    Ok(())
}
