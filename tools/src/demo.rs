//! `demo`: build the FMUs, then run the paper's closed loops through the
//! native co-simulation master (`crates/cosim`, binary `demo`): a table of
//! times against the time-optimal oracle, and CSVs and figures (the paper's
//! phase planes, the adaptive estimate, the drive chain, the rotary servo
//! axis through the rotational twins) in `target/demo/`.

use std::path::Path;
use std::process::Command;

use crate::util::{Result, cargo, output, run as run_command, target_dir};

/// The font the figures' text is drawn with (Debian's fonts-dejavu-core).
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/// Plotters renders text with a TrueType font read at run time: install
/// DejaVu Sans when neither it nor `$RTOC_FONT` is there and apt-get can.
fn ensure_font() -> Result<()> {
    if std::env::var_os("RTOC_FONT").is_some() || Path::new(FONT).is_file() {
        return Ok(());
    }
    let uid = output(Command::new("id").arg("-u")).unwrap_or_default();
    if uid.trim() != "0" || output(Command::new("apt-get").arg("--version")).is_err() {
        println!(
            "{FONT} not found and fonts-dejavu-core cannot be installed here: \
             the demo looks for another font (set RTOC_FONT=/path/to/font.ttf to choose one)"
        );
        return Ok(());
    }
    println!("{FONT} not found (the figures need a TrueType font): installing fonts-dejavu-core");
    run_command(Command::new("apt-get").arg("update"))?;
    run_command(Command::new("apt-get").args([
        "install",
        "-y",
        "--no-install-recommends",
        "fonts-dejavu-core",
    ]))
}

/// Entry point of `cargo xtask demo`.
pub fn run() -> Result<()> {
    crate::tests::ensure_libclang()?;
    ensure_font()?;
    let archives = crate::fmu::build()?;
    let fmu_dir = target_dir().join("fmu");
    let out = target_dir().join("demo");
    run_command(
        cargo()
            .args([
                "run",
                "--quiet",
                "--release",
                "-p",
                "cosim",
                "--bin",
                "demo",
                "--",
            ])
            .arg("--fmu-dir")
            .arg(&fmu_dir)
            .arg("--out")
            .arg(&out),
    )?;
    println!(
        "FMUs for other tools: {}",
        archives
            .iter()
            .map(|a| crate::util::rel(a))
            .collect::<Vec<_>>()
            .join(", ")
    );
    Ok(())
}
