//! The shipped shared libraries, loaded with `dlopen`, and their 34 FMI 2.0
//! functions as typed C function pointers (those the runtime's table of
//! FMI 2.0 functions generates, so that no signature is written twice).
//!
//! The tests call exactly what an importer calls: the release `cdylib`s
//! `libfmu_controller.so` and `libfmu_plant.so` (the binaries inside the
//! `.fmu` archives, before `objcopy --strip-debug`). Statuses are received
//! as plain `c_int`s so that an out-of-range value is a test failure, not
//! undefined behaviour.
//!
//! Where the libraries come from:
//! * `RTOC_FMU_LIB_DIR`, when set: that directory, as it is (used by the
//!   valgrind step of `cargo xtask test`, which must not spawn cargo);
//! * otherwise `<target>/release`, after `cargo build --release -p
//!   fmu-controller -p fmu-plant` (and their `-fmi3` twins) run once per test process, so that
//!   `cargo test --workspace` never tests stale binaries (cargo's own
//!   up-to-date check makes the call cheap when nothing changed).

use std::ffi::c_void;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi_runtime::fmi2::import::Functions;
use fmi_schema::ModelInfo;

/// The two FMUs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    /// `TimeOptimalController`.
    Controller,
    /// `RandomFrictionPlant`.
    Plant,
}

impl Kind {
    /// Both.
    pub const ALL: [Kind; 2] = [Kind::Controller, Kind::Plant];

    /// The variable table the library was built from.
    pub fn info(self) -> &'static ModelInfo {
        match self {
            Kind::Controller => &rtoc_fmus::controller::variables::INFO,
            Kind::Plant => &rtoc_fmus::plant::variables::INFO,
        }
    }

    /// `modelIdentifier`.
    pub fn name(self) -> &'static str {
        self.info().model_identifier
    }

    fn library(self) -> String {
        library_file(match self {
            Kind::Controller => "fmu_controller",
            Kind::Plant => "fmu_plant",
        })
    }

    /// The loaded library of this FMU (loaded once per process).
    pub fn api(self) -> &'static Api {
        static CONTROLLER: OnceLock<Api> = OnceLock::new();
        static PLANT: OnceLock<Api> = OnceLock::new();
        let cell = match self {
            Kind::Controller => &CONTROLLER,
            Kind::Plant => &PLANT,
        };
        cell.get_or_init(|| Api::load(&library_dir().join(self.library())))
    }
}

/// The file cargo writes for the cdylib crate `stem` on the platform these
/// tests are built for: `libfmu_plant.so` on Linux, `fmu_plant.dll` on
/// Windows (the tests also run cross-built, under Wine and QEMU).
pub fn library_file(stem: &str) -> String {
    use std::env::consts::{DLL_PREFIX, DLL_SUFFIX};
    format!("{DLL_PREFIX}{stem}{DLL_SUFFIX}")
}

/// The FMI 2.0 Co-Simulation functions of one loaded library: the typed
/// pointers the runtime's table of FMI 2.0 functions generates
/// ([`Functions`], statuses as `c_int`s), reached through the `Api`
/// (`(api.do_step)(...)`).
pub struct Api {
    /// The library's path.
    pub path: PathBuf,
    functions: Functions,
    /// Kept loaded for the life of the process.
    _library: libloading::Library,
}

impl std::ops::Deref for Api {
    type Target = Functions;

    fn deref(&self) -> &Functions {
        &self.functions
    }
}

impl Api {
    /// Loads `path` and resolves every function of the FMI 2.0 table;
    /// panics with the reason.
    pub fn load(path: &Path) -> Self {
        let (functions, library) = load(path, |lookup| {
            // SAFETY: the library is an FMI 2.0 FMU of this project: each
            // symbol of the table is that C function, with the signature of
            // the FMI 2.0 header that the table spells out.
            unsafe { Functions::resolve(lookup) }
        });
        Self {
            path: path.to_path_buf(),
            functions,
            _library: library,
        }
    }
}

/// Loads the shared library at `path` (kept loaded by the caller) and
/// resolves its functions with `resolve`; panics with the reason.
pub fn load<T>(
    path: &Path,
    resolve: impl FnOnce(&mut dyn FnMut(&str) -> *const c_void) -> Result<T, &'static str>,
) -> (T, libloading::Library) {
    assert!(
        path.exists(),
        "{} not found: build the FMUs with `cargo xtask build` (or set RTOC_FMU_LIB_DIR)",
        path.display()
    );
    // SAFETY: loading our own cdylib, whose initialisers are Rust's (none).
    let library = unsafe { libloading::Library::new(path) }
        .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
    let mut lookup = |name: &str| {
        // SAFETY: the address is only read as a pointer here; the caller's
        // `resolve` says what it points to.
        unsafe { library.get::<*const c_void>(name.as_bytes()) }
            .map(|s| *s)
            .unwrap_or(std::ptr::null())
    };
    let resolved = resolve(&mut lookup)
        .unwrap_or_else(|name| panic!("{} does not export {name}", path.display()));
    (resolved, library)
}

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .expect("the workspace root exists")
}

/// Where the shared libraries are (see the module docs).
pub fn library_dir() -> PathBuf {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        if let Some(dir) = std::env::var_os("RTOC_FMU_LIB_DIR") {
            return PathBuf::from(dir);
        }
        build_libraries();
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(|d| root().join(d))
            .unwrap_or_else(|| root().join("target"));
        target.join("release")
    })
    .clone()
}

/// `cargo build --release` of the four FMU libraries, FMI 2.0 and 3.0 (a no-op when current).
fn build_libraries() {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args([
            "build",
            "--release",
            "--quiet",
            "-p",
            "fmu-controller",
            "-p",
            "fmu-plant",
            "-p",
            "fmu-controller-fmi3",
            "-p",
            "fmu-plant-fmi3",
        ])
        .current_dir(root())
        .status()
        .unwrap_or_else(|e| panic!("cannot run cargo to build the FMU libraries: {e}"));
    assert!(
        status.success(),
        "building the FMU libraries failed ({status})"
    );
}
