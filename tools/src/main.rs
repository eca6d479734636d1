//! `cargo xtask`: build and package the FMUs, run the demo, run every test.
//!
//! ```text
//! cargo xtask gen     regenerate modelDescription/*.xml and docs/parameters.md from the variable tables
//! cargo xtask build   gen, build the shared libraries in release for every platform, check them, write target/fmu/*.fmu and the closed loops target/fmu/*.ssp
//! cargo xtask test    build, cargo test --workspace, the fmpy suite (pytest) in target/venv, the tests under Wine and QEMU
//! cargo xtask demo    build, then the paper's closed loops through the native master: table, CSVs, figures in target/demo
//! cargo xtask bench   the control-quality benchmark and the instructions per co-simulation step
//! cargo xtask valgrind the C-API reliability tests, small, under valgrind memcheck (part of test)
//! cargo xtask campaign CONFIG  a Monte Carlo campaign of the closed loop on dask.distributed (docs/campaigns.md)
//! cargo xtask build-native     the campaigns' native loop, target/native/_native.abi3.so
//! cargo xtask cross   the tests where the cross-built binaries run (part of test)
//! ```
//!
//! `--host-only` (or `RTOC_HOST_ONLY=1`) with any command builds and tests
//! the Linux x86-64 binaries alone, for quick local work (see `platform`).

mod bench;
mod binary;
mod campaign;
mod cross;
mod demo;
mod fmu;
mod platform;
mod ssp;
mod tests;
mod util;
mod valgrind;

use std::process::ExitCode;

const USAGE: &str = "usage: cargo xtask <gen | build | test | demo | bench | valgrind | cross | campaign | build-native> [--host-only]

  gen    regenerate modelDescription/*.xml and docs/parameters.md from the variable tables
  build  gen, cargo build --release of the FMUs for Linux x86-64, Windows x86-64 and
         Linux AArch64 (installing Debian's cross toolchains when missing), the checks of
         every binary, write target/fmu/*.fmu and the closed loops as SSP,
         target/fmu/ClosedLoop.ssp and ClosedLoopRotational.ssp
  test   every test: build, cargo test --workspace, the fmpy suite in target/venv, the
         reliability tests and closed loops under Wine (Windows) and QEMU (AArch64)
  demo   build, then the paper's closed loops through the native co-simulation master:
         a table against the time-optimal oracle, CSVs and phase-plane figures in target/demo
  bench  build, the control-quality benchmark (target/bench/quality.md) and the
         instructions per co-simulation step of the FMUs (callgrind);
         `bench steps` the instructions per step only; `bench campaign [--quick]` the
         campaigns' speed (native and fmpy loops, the Dask engine, 10^5 runs, restores)
  valgrind  the C-API reliability tests (crates/reliability), small, under valgrind
         memcheck against debug builds of the FMUs (part of test)
  cross  build, then the reliability tests and the closed loops of every FMU pair on each
         cross platform, under Wine and QEMU (part of test)
  campaign CONFIG [--out DIR] [--scheduler tcp://host:8786] [--workers N] [--fresh] [--check]
         build, then a Monte Carlo campaign of the closed loop on dask.distributed
         (a LocalCluster on all cores by default): rows in OUT/runs.parquet, report
         in OUT/report.md; `campaign --bench` = `bench campaign` (docs/campaigns.md)
  build-native  the campaigns' native loop (the extension module rtoc_campaign._native),
         target/native/_native.abi3.so (part of campaign and test)

  --host-only (or RTOC_HOST_ONLY=1): the Linux x86-64 binaries alone, no cross build or test";

fn main() -> ExitCode {
    let (flags, args): (Vec<String>, Vec<String>) =
        std::env::args().skip(1).partition(|a| a == "--host-only");
    if !flags.is_empty() {
        platform::set_host_only();
    }
    let result = match args.first().map(String::as_str) {
        Some("gen") => fmu::generate().map(|_| ()),
        Some("build") => fmu::build().map(|_| ()),
        Some("test") => tests::all(),
        Some("demo") => demo::run(),
        Some("bench") if args.get(1).is_some_and(|a| a == "steps") => bench::run_steps(),
        Some("bench") if args.get(1).is_some_and(|a| a == "campaign") => {
            bench::run_campaign(&args[2..])
        }
        Some("bench") => bench::run_all(),
        Some("valgrind") => valgrind::run_all(),
        Some("cross") => fmu::build().and_then(|_| cross::run_all()),
        Some("campaign") if args.get(1).is_some_and(|a| a == "--bench") => {
            bench::run_campaign(&args[2..])
        }
        Some("campaign") => campaign::run_cli(&args[1..]),
        Some("build-native") => campaign::build_native(),
        Some("help" | "--help" | "-h") => {
            println!("{USAGE}");
            Ok(())
        }
        _ => Err(format!("unknown or missing command\n\n{USAGE}")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: error: {e}");
            ExitCode::FAILURE
        }
    }
}
