//! `campaign`: Monte Carlo campaigns of the two FMUs on dask.distributed.
//!
//! The work is the Python package `tools/python/rtoc_campaign` (importable
//! next to fmpy, see docs/campaigns.md) and its native loop, the extension
//! module `rtoc_campaign._native` (`crates/campaign`); this builds the FMUs
//! and the module, makes the pinned venv and runs the package's command
//! line in it with the given arguments, or its throughput benchmark with
//! `--bench`.

use std::path::PathBuf;
use std::process::Command;

use crate::util::{Result, cargo, root, run, target_dir};

/// Where the package looks for the extension module (its `native.path`).
pub fn native_module() -> PathBuf {
    target_dir().join("native").join("_native.abi3.so")
}

/// Builds the extension module in release and writes it, without its
/// debug information (it travels to every worker), to [`native_module`].
pub fn build_native() -> Result<()> {
    run(cargo().args(["build", "--release", "-p", "campaign-native"]))?;
    let built = target_dir()
        .join("release")
        .join("librtoc_campaign_native.so");
    let out = native_module();
    let dir = out.parent().expect("a directory");
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let stripped = Command::new("objcopy")
        .arg("--strip-debug")
        .arg(&built)
        .arg(&out)
        .status()
        .is_ok_and(|s| s.success());
    if !stripped {
        std::fs::copy(&built, &out)
            .map_err(|e| format!("cannot copy {} to {}: {e}", built.display(), out.display()))?;
    }
    println!("wrote {}", out.display());
    Ok(())
}

/// `cargo xtask campaign CONFIG [--out DIR] [--scheduler tcp://host:8786] [--workers N] [--fresh] [--check]`
/// (`cargo xtask campaign --bench [--quick]`, the same as `cargo xtask
/// bench campaign`, is dispatched to the bench by `main`).
pub fn run_cli(args: &[String]) -> Result<()> {
    if args.is_empty() {
        return Err(
            "campaign needs a campaign file (e.g. tools/campaigns/example.toml) or --bench".into(),
        );
    }
    crate::fmu::build()?;
    build_native()?;
    let python = crate::tests::venv()?;
    let (module, rest) = ("rtoc_campaign", args); // the package's command line
    // the working directory stays the caller's: relative paths in the arguments hold
    run(Command::new(python)
        .args(["-m", module])
        .args(rest)
        .env("PYTHONPATH", root().join("tools").join("python"))
        .env("RTOC_FMU_DIR", target_dir().join("fmu"))
        .env("RTOC_CAMPAIGN_NATIVE", native_module()))
}
