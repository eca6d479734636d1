//! `valgrind`: the C-API reliability tests (`crates/reliability`) under
//! valgrind memcheck, small: no invalid access, no definite leak.
//!
//! The FMU libraries are the debug builds of `fmu-controller` and
//! `fmu-plant` (and their FMI 3.0 twins): the same source as the shipped release builds, with overflow
//! checks on, and without the speculative loads of the optimiser, which
//! memcheck reports as "conditional jump depends on uninitialised value"
//! although no result depends on them (seen in `Instance::after_set` of the
//! release build: LLVM hoists loads of the fields of a `None` model out of
//! the `Some` check). See docs/reliability.md.

use std::path::PathBuf;
use std::process::Command;

use crate::util::{Result, cargo, output, root, run, target_dir};

/// A test binary, its environment and its test filters.
type Run = (
    &'static str,
    &'static [(&'static str, &'static str)],
    &'static [&'static str],
);

/// The test binaries run under memcheck and the scale each runs at (about a
/// second of native work each; memcheck makes it 20-50 times longer).
/// The soak binary runs two of its tests: the drift test short and the
/// state round trips (the threads test is all compute, nothing new for memcheck).
const TESTS: [Run; 6] = [
    ("misuse", &[], &[]),
    ("bad_input", &[("RTOC_BAD_INPUT_STRIDE", "5")], &[]),
    ("bad_input_fmi3", &[("RTOC_BAD_INPUT_STRIDE", "5")], &[]),
    ("fuzz", &[("RTOC_FUZZ_SEQUENCES", "40")], &[]),
    (
        "memory",
        &[("RTOC_SOAK_CYCLES", "100"), ("RTOC_RSS_CHECK", "0")],
        &[],
    ),
    (
        "soak",
        &[
            ("RTOC_SOAK_STEPS", "20000"),
            ("RTOC_ROUND_TRIP_STEPS", "100"),
        ],
        &["ten_million", "round_trips"],
    ),
];

/// Installs valgrind when absent (Debian's package; CI runs as root).
pub fn ensure_valgrind() -> Result<()> {
    if output(Command::new("valgrind").arg("--version")).is_ok() {
        return Ok(());
    }
    println!("valgrind not found: installing Debian's valgrind");
    run(Command::new("apt-get").arg("update"))?;
    run(Command::new("apt-get").args(["install", "-y", "--no-install-recommends", "valgrind"]))
}

/// The executables of the reliability tests, by name (`cargo test --no-run`).
fn test_binaries() -> Result<Vec<(String, PathBuf)>> {
    let json = output(cargo().args([
        "test",
        "-p",
        "reliability",
        "--no-run",
        "--message-format=json",
    ]))?;
    let mut found = Vec::new();
    for line in json.lines().filter(|l| l.contains("\"executable\":\"")) {
        let field = |key: &str| {
            let start = line.find(key)? + key.len();
            let end = line[start..].find('"')? + start;
            Some(line[start..end].to_string())
        };
        if let (Some(name), Some(exe)) = (field("\"name\":\""), field("\"executable\":\"")) {
            found.push((name, PathBuf::from(exe)));
        }
    }
    Ok(found)
}

/// Runs each reliability test binary under memcheck; fails on any error.
pub fn run_all() -> Result<()> {
    ensure_valgrind()?;
    run(cargo().args([
        "build",
        "-p",
        "fmu-controller",
        "-p",
        "fmu-plant",
        "-p",
        "fmu-controller-fmi3",
        "-p",
        "fmu-plant-fmi3",
    ]))?;
    let binaries = test_binaries()?;
    let logs = target_dir().join("valgrind");
    std::fs::create_dir_all(&logs).map_err(|e| format!("cannot create {}: {e}", logs.display()))?;
    for (name, env, filters) in TESTS {
        let Some((_, exe)) = binaries.iter().find(|(n, _)| n == name) else {
            return Err(format!("no test binary `{name}` in crates/reliability"));
        };
        let log = logs.join(format!("{name}.log"));
        let mut cmd = Command::new("valgrind");
        cmd.arg("--error-exitcode=99")
            .arg("--leak-check=full")
            .arg("--errors-for-leak-kinds=definite")
            .arg("--show-leak-kinds=definite")
            .arg(format!("--log-file={}", log.display()))
            .arg(exe)
            .args(["--test-threads=2", "-q"])
            .args(filters)
            .current_dir(root())
            .env("RTOC_FMU_LIB_DIR", target_dir().join("debug"));
        for (k, v) in env {
            cmd.env(k, v);
        }
        let t0 = std::time::Instant::now();
        let result = run(&mut cmd);
        let text = std::fs::read_to_string(&log).unwrap_or_default();
        for line in text.lines().filter(|l| {
            l.contains("ERROR SUMMARY")
                || l.contains("definitely lost")
                || l.contains("in use at exit")
        }) {
            println!(
                "valgrind {name}: {}",
                line.split("== ").nth(1).unwrap_or(line)
            );
        }
        println!(
            "valgrind {name}: {:.1} s, log {}",
            t0.elapsed().as_secs_f64(),
            log.display()
        );
        result.map_err(|e| format!("{e}: memcheck found errors, see {}", log.display()))?;
    }
    Ok(())
}
