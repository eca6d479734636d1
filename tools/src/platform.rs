//! The platforms every FMU carries a binary for, and how each is built.
//!
//! | platform | Rust target | FMI 2.0 folder | FMI 3.0 folder | built by |
//! | --- | --- | --- | --- | --- |
//! | Linux x86-64 | `x86_64-unknown-linux-gnu` | `linux64` | `x86_64-linux` | the toolchain running the xtask (the host's) |
//! | Windows x86-64 | `x86_64-pc-windows-gnu` | `win64` | `x86_64-windows` | Debian's cargo and rustc with `-Zbuild-std`, linked by MinGW-w64 |
//! | Linux AArch64 | `aarch64-unknown-linux-gnu` | `aarch64-linux` | `aarch64-linux` | Debian's cargo and rustc with `-Zbuild-std`, linked by `aarch64-linux-gnu-gcc` |
//!
//! The folder names are FMI 2.0 section 2.3 and FMI 3.0 section 2.5.1.4.1.
//! FMI 2.0 names x86 platforms only (`linux64` is x86-64 Linux) and, since
//! 2.0.4, tells other platforms to use the FMI 3.0 platform tuple: the FMI
//! 2.0 FMUs carry their ARM build in `binaries/aarch64-linux`.
//!
//! The cross builds need a std for their target. The host toolchain has only
//! its own, so they use Debian's Rust 1.96 (`rustc-web`, `cargo-web`) with
//! the std sources (`rust-web-src`), compiled for the target by cargo's
//! `-Zbuild-std` (`RUSTC_BOOTSTRAP=1`), with std's default features: panics
//! unwind, which the FMI layer's containment (`catch_unwind`) needs. Debian's
//! cargo is called by its path (`/usr/bin/cargo`, with `RUSTC=/usr/bin/rustc`)
//! so that the host toolchain stays first on `PATH`. The cross target
//! directory (`target/cross`, or `RTOC_CROSS_TARGET_DIR`) holds the compiled
//! std and is reused by every later build. Missing Debian packages are
//! installed (as root) or named in the error.
//!
//! `--host-only` (or `RTOC_HOST_ONLY=1`) builds the host platform alone, for
//! quick local work; without it a platform that cannot be built is an error,
//! never an FMU without that platform.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use crate::util::{Result, ensure_packages, root, run, target_dir};

/// An operating system the FMUs ship for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Os {
    /// ELF shared objects (`.so`), glibc.
    Linux,
    /// PE dynamic-link libraries (`.dll`), the MSVCRT C runtime.
    Windows,
}

/// An FMI standard: the schema crate's.
pub use fmi_schema::Standard as Fmi;

/// A platform: where its binaries go in an FMU, how they are built, read and run.
#[derive(Clone, Copy, Debug)]
pub struct Platform {
    /// For messages and tables.
    pub name: &'static str,
    /// Rust's target triple.
    pub triple: &'static str,
    /// Its binaries' format.
    pub os: Os,
    /// The folder under `binaries/` of an FMI 2.0 FMU.
    pub fmi2: &'static str,
    /// The folder under `binaries/` of an FMI 3.0 FMU (the platform tuple).
    pub fmi3: &'static str,
    /// The prefix of its binutils (`nm`, `objcopy`, `objdump`): `""` for the host's.
    pub binutils: &'static str,
    /// Its C compiler (the linker of the Rust build, and the closed-loop harness's compiler).
    pub cc: &'static str,
    /// The Debian packages of its linker, C library and binutils.
    pub packages: &'static [&'static str],
    /// What runs its programs here: `None` natively, else a script in
    /// `tools/cross/` (also cargo's runner for the target, `.cargo/config.toml`).
    pub runner: Option<&'static str>,
    /// The Debian packages the runner needs.
    pub runner_packages: &'static [&'static str],
    /// Where its `exp`, `ln`, `powf` come from (Rust's `f64` methods call
    /// the platform's C maths library).
    pub maths: &'static str,
}

/// The host: x86-64 Linux.
pub const LINUX_X86_64: Platform = Platform {
    name: "Linux x86-64",
    triple: "x86_64-unknown-linux-gnu",
    os: Os::Linux,
    fmi2: "linux64",
    fmi3: "x86_64-linux",
    binutils: "",
    cc: "cc",
    packages: &[],
    runner: None,
    runner_packages: &[],
    maths: "glibc",
};

/// 64-bit Windows (10 and later, as Rust's std requires).
pub const WINDOWS_X86_64: Platform = Platform {
    name: "Windows x86-64",
    triple: "x86_64-pc-windows-gnu",
    os: Os::Windows,
    fmi2: "win64",
    fmi3: "x86_64-windows",
    binutils: "x86_64-w64-mingw32-",
    cc: "x86_64-w64-mingw32-gcc",
    packages: &["gcc-mingw-w64-x86-64"],
    runner: Some("tools/cross/run-wine"),
    runner_packages: &["wine64"],
    maths: "msvcrt.dll",
};

/// 64-bit ARM Linux (glibc), the boards next to the drive.
pub const LINUX_AARCH64: Platform = Platform {
    name: "Linux AArch64",
    triple: "aarch64-unknown-linux-gnu",
    os: Os::Linux,
    fmi2: "aarch64-linux",
    fmi3: "aarch64-linux",
    binutils: "aarch64-linux-gnu-",
    cc: "aarch64-linux-gnu-gcc",
    packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
    runner: Some("tools/cross/run-qemu"),
    runner_packages: &["qemu-user-static"],
    maths: "glibc",
};

/// Every platform, the host first.
pub const ALL: [Platform; 3] = [LINUX_X86_64, WINDOWS_X86_64, LINUX_AARCH64];

/// Debian's Rust toolchain for the cross builds, and the std sources.
const RUST_PACKAGES: [&str; 3] = ["rustc-web", "cargo-web", "rust-web-src"];
/// Debian's cargo and rustc (1.96), by path: the host's stay first on `PATH`.
const CROSS_CARGO: &str = "/usr/bin/cargo";
const CROSS_RUSTC: &str = "/usr/bin/rustc";
/// Where `rust-web-src` puts std's sources (rustc's sysroot `/usr`).
const STD_SOURCES: &str = "/usr/lib/rustlib/src/rust/library/Cargo.lock";

static HOST_ONLY: AtomicBool = AtomicBool::new(false);

/// `--host-only` was given.
pub fn set_host_only() {
    HOST_ONLY.store(true, Ordering::Relaxed);
}

/// Whether to build the host platform only (`--host-only` or `RTOC_HOST_ONLY=1`).
pub fn host_only() -> bool {
    HOST_ONLY.load(Ordering::Relaxed)
        || std::env::var("RTOC_HOST_ONLY").is_ok_and(|v| !v.is_empty() && v != "0")
}

/// The platforms to build: all of them, or the host only.
pub fn selected() -> Vec<Platform> {
    if host_only() {
        vec![LINUX_X86_64]
    } else {
        ALL.to_vec()
    }
}

/// The cross platforms to build (none with `--host-only`).
pub fn cross() -> Vec<Platform> {
    selected().into_iter().filter(|p| !p.is_host()).collect()
}

/// The target directory of the cross builds (`RTOC_CROSS_TARGET_DIR`, else
/// `<target>/cross`): its own, since it is another toolchain's.
pub fn cross_dir() -> PathBuf {
    match std::env::var_os("RTOC_CROSS_TARGET_DIR") {
        Some(dir) => root().join(dir),
        None => target_dir().join("cross"),
    }
}

impl Platform {
    /// Whether it is the platform the xtask runs on.
    pub fn is_host(&self) -> bool {
        self.triple == LINUX_X86_64.triple
    }

    /// Its folder under `binaries/` in an FMU of `fmi`.
    pub fn folder(&self, fmi: Fmi) -> &'static str {
        match fmi {
            Fmi::Fmi2 => self.fmi2,
            Fmi::Fmi3 => self.fmi3,
        }
    }

    /// The shared library's extension.
    pub fn extension(&self) -> &'static str {
        match self.os {
            Os::Linux => "so",
            Os::Windows => "dll",
        }
    }

    /// The file cargo writes for the cdylib of `package`.
    pub fn cdylib(&self, package: &str) -> PathBuf {
        let stem = package.replace('-', "_");
        let file = match self.os {
            Os::Linux => format!("lib{stem}.so"),
            Os::Windows => format!("{stem}.dll"),
        };
        self.release_dir().join(file)
    }

    /// Where cargo puts the release builds for this platform.
    pub fn release_dir(&self) -> PathBuf {
        if self.is_host() {
            target_dir().join("release")
        } else {
            cross_dir().join(self.triple).join("release")
        }
    }

    /// One of its binutils (`nm`, `objcopy`, `objdump`, `readelf`).
    pub fn tool(&self, name: &str) -> Command {
        Command::new(format!("{}{name}", self.binutils))
    }

    /// Its runner script's path.
    pub fn runner_path(&self) -> Option<PathBuf> {
        self.runner.map(|r| root().join(r))
    }

    /// A command running `program` on this platform: natively, or through its runner.
    pub fn command(&self, program: &Path) -> Command {
        match self.runner_path() {
            None => Command::new(program),
            Some(runner) => {
                let mut c = Command::new(runner);
                c.arg(program);
                c
            }
        }
    }

    /// Installs what building for it needs, or says what to install.
    pub fn ensure_build_tools(&self) -> Result<()> {
        if self.is_host() {
            return Ok(());
        }
        let mut packages = RUST_PACKAGES.to_vec();
        packages.extend_from_slice(self.packages);
        let why = format!("the {} build", self.name);
        ensure_packages(&packages, &why)?;
        let missing = |what: &str, package: &str| {
            format!(
                "{why} needs {what}, which is missing although the packages are installed: \
                 reinstall Debian's {package} (`apt-get install --reinstall -y {package}`), \
                 or build the host platform only with `--host-only` (RTOC_HOST_ONLY=1)"
            )
        };
        for (path, package) in [
            (CROSS_CARGO, "cargo-web"),
            (CROSS_RUSTC, "rustc-web"),
            (STD_SOURCES, "rust-web-src"),
        ] {
            if !Path::new(path).exists() {
                return Err(missing(path, package));
            }
        }
        if Command::new(self.cc).arg("--version").output().is_err() {
            return Err(missing(self.cc, self.packages[0]));
        }
        Ok(())
    }

    /// Installs what running its programs here needs, or says what to install.
    pub fn ensure_runner(&self) -> Result<()> {
        ensure_packages(
            self.runner_packages,
            &format!("running the {} tests", self.name),
        )
    }
}

/// Debian's cargo set up for the cross `platforms`: `cargo <subcommand>
/// --release -Zbuild-std=std,test --target <triple>...` in the cross target
/// directory. One invocation for all of them, so that cargo schedules both
/// targets' units together on every core (std's largest crates compile on
/// one core each). The `test` crate is in the set for the builds of the
/// FMUs too (they do not link it): cargo's units then hash alike, so the
/// cross-built tests reuse std and every dependency the FMUs compiled.
pub fn cross_cargo(platforms: &[Platform], subcommand: &str) -> Command {
    let mut c = Command::new(CROSS_CARGO);
    c.current_dir(root())
        .arg(subcommand)
        .args(["--release", "-Zbuild-std=std,test"]);
    for p in platforms {
        c.args(["--target", p.triple]);
    }
    c.env("RUSTC_BOOTSTRAP", "1")
        .env("RUSTC", CROSS_RUSTC)
        .env("CARGO_TARGET_DIR", cross_dir())
        // The host toolchain's settings, when the xtask runs under rustup, are not Debian's.
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("RUSTC_WRAPPER")
        .env_remove("CARGO");
    c
}

/// Builds the cdylibs `packages` in release for the cross `platforms`.
pub fn build_cross(platforms: &[Platform], packages: &[String]) -> Result<()> {
    if platforms.is_empty() {
        return Ok(());
    }
    for p in platforms {
        p.ensure_build_tools()?;
    }
    let mut cargo = cross_cargo(platforms, "build");
    for package in packages {
        cargo.args(["-p", package]);
    }
    let names: Vec<&str> = platforms.iter().map(|p| p.name).collect();
    let t0 = Instant::now();
    run(&mut cargo).map_err(|e| {
        let linkers: Vec<String> = platforms
            .iter()
            .map(|p| format!("{} (Debian's {})", p.cc, p.packages.join(", ")))
            .collect();
        format!(
            "{e}\nthe build for {} failed. If it failed in std (a crate under \
             /usr/lib/rustlib/src/rust/library), Debian's rust-web-src must match rustc-web \
             (`apt-get install -y rustc-web cargo-web rust-web-src`) and crates.io must be \
             reachable (std's own dependencies come from it); if at the link, {} must work. \
             `--host-only` (RTOC_HOST_ONLY=1) builds the host platform alone.",
            names.join(" and "),
            linkers.join(" and ")
        )
    })?;
    println!(
        "built {} for {} in {:.0} s",
        packages.join(", "),
        names.join(" and "),
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
