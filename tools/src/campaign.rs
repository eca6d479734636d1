//! `campaign`: Monte Carlo campaigns of the two FMUs on dask.distributed.
//!
//! The work is the Python package `tools/python/rtoc_campaign` (importable
//! next to fmpy, see docs/campaigns.md); this builds the FMUs, makes the
//! pinned venv and runs the package's command line in it with the given
//! arguments, or its throughput benchmark with `--bench`.

use std::process::Command;

use crate::util::{Result, root, run, target_dir};

/// `cargo xtask campaign CONFIG [--out DIR] [--scheduler tcp://host:8786] [--workers N] [--fresh] [--check]`
/// or `cargo xtask campaign --bench [RUNS [REPEAT]]`.
pub fn run_cli(args: &[String]) -> Result<()> {
    if args.is_empty() {
        return Err(
            "campaign needs a campaign file (e.g. tools/campaigns/example.toml) or --bench".into(),
        );
    }
    crate::fmu::build()?;
    let python = crate::tests::venv()?;
    let (module, rest) = match args[0].as_str() {
        "--bench" => ("rtoc_campaign.bench", &args[1..]),
        _ => ("rtoc_campaign", args),
    };
    // the working directory stays the caller's: relative paths in the arguments hold
    run(Command::new(python)
        .args(["-m", module])
        .args(rest)
        .env("PYTHONPATH", root().join("tools").join("python"))
        .env("RTOC_FMU_DIR", target_dir().join("fmu")))
}
