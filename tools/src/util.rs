//! Paths and process helpers.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Errors are messages for the user.
pub type Result<T> = std::result::Result<T, String>;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tools/ is in the workspace")
        .to_path_buf()
}

/// Cargo's target directory (`CARGO_TARGET_DIR` or `target/`).
pub fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root().join(dir),
        None => root().join("target"),
    }
}

/// The cargo that runs us.
pub fn cargo() -> Command {
    let mut c = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    c.current_dir(root());
    c
}

/// Runs `cmd`, echoing it, and fails unless it succeeds.
pub fn run(cmd: &mut Command) -> Result<()> {
    println!("$ {}", show(cmd));
    let status = cmd
        .status()
        .map_err(|e| format!("cannot run {}: {e}", show(cmd)))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{}` failed ({status})", show(cmd)))
    }
}

/// Runs `cmd` and returns its standard output.
pub fn output(cmd: &mut Command) -> Result<String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {}: {e}", show(cmd)))?;
    if !out.status.success() {
        return Err(format!(
            "`{}` failed: {}",
            show(cmd),
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

fn show(cmd: &Command) -> String {
    let mut s = cmd.get_program().to_string_lossy().into_owned();
    for a in cmd.get_args() {
        s.push(' ');
        s.push_str(&a.to_string_lossy());
    }
    s
}

/// Writes `content` to `path` if it differs; returns whether it changed.
pub fn write_if_changed(path: &Path, content: &str) -> Result<bool> {
    if std::fs::read_to_string(path).is_ok_and(|old| old == content) {
        return Ok(false);
    }
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(path, content).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    Ok(true)
}

/// Writes a zip archive of `entries` (name inside the archive, bytes),
/// deflated, readable by everyone: the `.fmu` and `.ssp` archives.
pub fn write_zip(archive: &Path, entries: &[(String, Vec<u8>)]) -> Result<()> {
    use std::io::Write;
    let fail = |what: &str, e: &dyn std::fmt::Display| {
        format!("cannot write {what}{}: {e}", archive.display())
    };
    let file = std::fs::File::create(archive).map_err(|e| fail("", &e))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        let into = format!("{name} into ");
        zip.start_file(name.as_str(), options)
            .map_err(|e| fail(&into, &e))?;
        zip.write_all(bytes).map_err(|e| fail(&into, &e))?;
    }
    zip.finish().map_err(|e| fail("", &e))?;
    Ok(())
}

/// Whether the Debian package `name` is installed.
fn installed(name: &str) -> bool {
    output(Command::new("dpkg-query").args(["-W", "-f=${Status}", name]))
        .is_ok_and(|s| s.contains("install ok installed"))
}

/// Installs those of the Debian `packages` that are missing (`apt-get`, as
/// root), or fails naming them; `why` says what needs them.
pub fn ensure_packages(packages: &[&str], why: &str) -> Result<()> {
    let missing: Vec<&str> = packages.iter().copied().filter(|p| !installed(p)).collect();
    if missing.is_empty() {
        return Ok(());
    }
    let list = missing.join(" ");
    let by_hand = format!(
        "{why} needs Debian's {list}: install it with `apt-get install -y {list}` (as root), \
         or build and test the host platform only with `--host-only` (RTOC_HOST_ONLY=1)"
    );
    let uid = output(Command::new("id").arg("-u")).unwrap_or_default();
    if uid.trim() != "0" {
        return Err(by_hand);
    }
    println!("{why} needs Debian's {list}: installing");
    static UPDATED: std::sync::Once = std::sync::Once::new();
    let mut updated = Ok(());
    UPDATED.call_once(|| updated = run(Command::new("apt-get").args(["update", "-q"])));
    updated.map_err(|e| format!("{e}\n{by_hand}"))?;
    let mut install = Command::new("apt-get");
    install
        .args(["install", "-y", "-q", "--no-install-recommends"])
        .args(&missing)
        .env("DEBIAN_FRONTEND", "noninteractive");
    run(&mut install).map_err(|e| format!("{e}\n{by_hand}"))?;
    match missing.iter().find(|p| !installed(p)) {
        Some(p) => Err(format!("apt-get did not install {p}\n{by_hand}")),
        None => Ok(()),
    }
}

/// `path` relative to the workspace root, for messages.
pub fn rel(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}
