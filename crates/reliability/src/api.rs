//! The shipped shared libraries, loaded with `dlopen`, and their 34 FMI 2.0
//! functions as a table of C function pointers.
//!
//! The tests call exactly what an importer calls: the release `cdylib`s
//! `libfmu_controller.so` and `libfmu_plant.so` (the binaries inside the
//! `.fmu` archives, before `objcopy --strip-debug`); built for Windows, the
//! tests load `fmu_controller.dll` and `fmu_plant.dll` ([`library_file`]). Statuses are received
//! as plain `c_int`s so that an out-of-range value is a test failure, not
//! undefined behaviour.
//!
//! Where the libraries come from:
//! * `RTOC_FMU_LIB_DIR`, when set: that directory, as it is (used by the
//!   valgrind step of `cargo xtask test`, which must not spawn cargo, and
//!   by the cross-built tests under Wine and QEMU, which cannot);
//! * otherwise `<target>/release`, after `cargo build --release -p
//!   fmu-controller -p fmu-plant` (and their `-fmi3` twins) run once per test process, so that
//!   `cargo test --workspace` never tests stale binaries (cargo's own
//!   up-to-date check makes the call cheap when nothing changed).

use std::ffi::{c_int, c_void};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

use fmi_layer::ModelInfo;
use fmi_layer::types::{
    fmi2Boolean, fmi2Byte, fmi2CallbackFunctions, fmi2Component, fmi2FMUstate, fmi2Integer,
    fmi2Real, fmi2StatusKind, fmi2String, fmi2Type, fmi2ValueReference,
};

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

/// `fmi2Instantiate`.
pub type InstantiateFn = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;

/// The FMI 2.0 Co-Simulation functions of one library.
#[allow(missing_docs, clippy::type_complexity)]
pub struct Api {
    pub path: PathBuf,
    pub get_types_platform: unsafe extern "C" fn() -> *const std::ffi::c_char,
    pub get_version: unsafe extern "C" fn() -> *const std::ffi::c_char,
    pub set_debug_logging:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, usize, *const fmi2String) -> c_int,
    pub instantiate: InstantiateFn,
    pub free_instance: unsafe extern "C" fn(fmi2Component),
    pub setup_experiment: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> c_int,
    pub enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> c_int,
    pub terminate: unsafe extern "C" fn(fmi2Component) -> c_int,
    pub reset: unsafe extern "C" fn(fmi2Component) -> c_int,
    pub get_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> c_int,
    pub get_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Integer,
    ) -> c_int,
    pub get_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> c_int,
    pub get_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2String,
    ) -> c_int,
    pub set_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> c_int,
    pub set_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> c_int,
    pub set_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Boolean,
    ) -> c_int,
    pub set_string: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2String,
    ) -> c_int,
    pub get_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int,
    pub set_fmu_state: unsafe extern "C" fn(fmi2Component, fmi2FMUstate) -> c_int,
    pub free_fmu_state: unsafe extern "C" fn(fmi2Component, *mut fmi2FMUstate) -> c_int,
    pub serialized_fmu_state_size:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut usize) -> c_int,
    pub serialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, fmi2FMUstate, *mut fmi2Byte, usize) -> c_int,
    pub deserialize_fmu_state:
        unsafe extern "C" fn(fmi2Component, *const fmi2Byte, usize, *mut fmi2FMUstate) -> c_int,
    pub get_directional_derivative: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
        *mut fmi2Real,
    ) -> c_int,
    pub set_real_input_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *const fmi2Real,
    ) -> c_int,
    pub get_real_output_derivatives: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
        *mut fmi2Real,
    ) -> c_int,
    pub do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> c_int,
    pub cancel_step: unsafe extern "C" fn(fmi2Component) -> c_int,
    pub get_status: unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut c_int) -> c_int,
    pub get_real_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Real) -> c_int,
    pub get_integer_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Integer) -> c_int,
    pub get_boolean_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2Boolean) -> c_int,
    pub get_string_status:
        unsafe extern "C" fn(fmi2Component, fmi2StatusKind, *mut fmi2String) -> c_int,
    /// Kept loaded for the life of the process.
    _library: libloading::Library,
}

// SAFETY: the table holds plain function pointers into a library that is never
// unloaded; the FMU's functions are reentrant for distinct instances (docs/design.md section 6).
unsafe impl Sync for Api {}
unsafe impl Send for Api {}

impl Api {
    /// Loads `path` and resolves all 34 functions; panics with the reason.
    pub fn load(path: &Path) -> Self {
        assert!(
            path.exists(),
            "{} not found: build the FMUs with `cargo xtask build` (or set RTOC_FMU_LIB_DIR)",
            path.display()
        );
        // SAFETY: loading our own cdylib; its initialisers are Rust's (none).
        let library = unsafe { libloading::Library::new(path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the symbol has the C signature of the FMI 2.0 header,
                // which the field's type spells out.
                let s = unsafe { library.get::<*const c_void>(concat!($name, "\0").as_bytes()) }
                    .unwrap_or_else(|e| {
                        panic!("{} does not export {}: {e}", path.display(), $name)
                    });
                let p: *const c_void = *s;
                // SAFETY: as above; a function pointer has the size of a data pointer here.
                unsafe { std::mem::transmute_copy(&p) }
            }};
        }
        Self {
            path: path.to_path_buf(),
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            deserialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
            set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives"),
            do_step: sym!("fmi2DoStep"),
            cancel_step: sym!("fmi2CancelStep"),
            get_status: sym!("fmi2GetStatus"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_integer_status: sym!("fmi2GetIntegerStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            get_string_status: sym!("fmi2GetStringStatus"),
            _library: library,
        }
    }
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
