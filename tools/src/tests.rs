//! `test`: every test of the project.

use std::process::Command;

use crate::util::{Result, cargo, output, root, run, target_dir};

/// The FMU build (the native co-simulation tests load the `.fmu` files),
/// `cargo test --workspace`, pytest on `tests/python` in a virtual
/// environment made from the pinned `tests/requirements.txt`, then the
/// tests of the cross-built binaries where they run ([`crate::cross`]).
pub fn all() -> Result<()> {
    ensure_libclang()?;
    crate::fmu::check_generated()?;
    crate::fmu::build()?;
    let fmu_dir = target_dir().join("fmu");
    run(cargo()
        .args(["test", "--workspace"])
        .env("RTOC_FMU_DIR", &fmu_dir))?;
    // the C-API reliability tests again, small, under valgrind memcheck
    crate::valgrind::run_all()?;
    // the native master's command line, for the fmpy comparison
    run(cargo().args(["build", "--release", "-p", "cosim", "--bin", "cosim"]))?;
    // the campaigns' native loop
    crate::campaign::build_native()?;
    let python = venv()?;
    let mut pytest = Command::new(&python);
    pytest
        .args(["-m", "pytest", "tests/python"])
        .current_dir(root())
        .env("RTOC_FMU_DIR", &fmu_dir)
        .env("RTOC_COSIM", target_dir().join("release").join("cosim"))
        .env("RTOC_CAMPAIGN_NATIVE", crate::campaign::native_module())
        .env(
            "RTOC_HOST_ONLY",
            if crate::platform::host_only() {
                "1"
            } else {
                "0"
            },
        );
    run(&mut pytest)?;
    crate::cross::run_all()?;
    println!("xtask test: all tests passed");
    Ok(())
}

/// The `fmi` crate's bindings are generated with bindgen, which loads
/// libclang at build time: install it (Debian's libclang-dev) when absent.
pub fn ensure_libclang() -> Result<()> {
    if libclang_present() {
        return Ok(());
    }
    println!(
        "libclang not found (the fmi crate's bindgen needs it): installing Debian's libclang-dev"
    );
    let uid = output(Command::new("id").arg("-u")).unwrap_or_default();
    if uid.trim() != "0" {
        return Err(
            "libclang is missing; run as root or `apt-get install -y libclang-dev` first"
                .to_string(),
        );
    }
    run(Command::new("apt-get").arg("update"))?;
    run(Command::new("apt-get").args([
        "install",
        "-y",
        "--no-install-recommends",
        "libclang-dev",
    ]))?;
    if libclang_present() {
        Ok(())
    } else {
        Err("libclang-dev installed but no libclang.so found".to_string())
    }
}

fn is_libclang(name: &str) -> bool {
    // clang-sys loads libclang.so, libclang.so.N or libclang-N.so(.M); not libclang-cpp.
    name.starts_with("libclang.so")
        || name
            .strip_prefix("libclang-")
            .is_some_and(|r| r.starts_with(|c: char| c.is_ascii_digit()))
}

fn libclang_present() -> bool {
    if let Ok(cache) = output(Command::new("ldconfig").arg("-p"))
        && cache
            .lines()
            .filter_map(|l| l.split_whitespace().next())
            .any(is_libclang)
    {
        return true;
    }
    let Ok(dirs) = std::fs::read_dir("/usr/lib") else {
        return false;
    };
    dirs.flatten()
        .filter(|d| d.file_name().to_string_lossy().starts_with("llvm-"))
        .filter_map(|d| std::fs::read_dir(d.path().join("lib")).ok())
        .flat_map(|entries| entries.flatten())
        .any(|e| is_libclang(&e.file_name().to_string_lossy()))
}

/// The venv's python, (re)creating the venv when the requirements changed.
pub fn venv() -> Result<std::path::PathBuf> {
    let dir = target_dir().join("venv");
    let python = dir.join("bin").join("python");
    let requirements = root().join("tests").join("requirements.txt");
    let wanted = std::fs::read_to_string(&requirements)
        .map_err(|e| format!("cannot read {}: {e}", requirements.display()))?;
    let stamp = dir.join("requirements.installed");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s == wanted) {
        return Ok(python);
    }
    // The first time (and after a change of the requirements) this takes
    // about a minute: say so, let pip show its progress, and count after.
    let pinned = wanted
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'))
        .count();
    println!(
        "creating the Python environment {} from {} ({pinned} pinned packages; about a minute)",
        dir.display(),
        requirements.display()
    );
    let started = std::time::Instant::now();
    run(Command::new("python3")
        .args(["-m", "venv", "--clear"])
        .arg(&dir))?;
    run(Command::new(&python)
        .args([
            "-m",
            "pip",
            "install",
            "--progress-bar",
            "off",
            "--disable-pip-version-check",
            "-r",
        ])
        .arg(&requirements))?;
    std::fs::write(&stamp, wanted).map_err(|e| format!("cannot write {}: {e}", stamp.display()))?;
    println!(
        "{}: {pinned} packages installed in {:.0} s",
        dir.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(python)
}
