//! The FMI 3.0 builds of the two FMUs (`libfmu_controller_fmi3.so`,
//! `libfmu_plant_fmi3.so`, next to the 2.0 ones, see [`crate::api`]) behind
//! the [`Importer`] of the bad-input battery: the same cases, through the
//! FMI 3.0 C API (Reals by `fmi3Set/GetFloat64`, Integers by `Int32`,
//! enumerations by `Int64`, the experiment at `fmi3EnterInitializationMode`).

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr;
use std::sync::{Mutex, OnceLock};

use fmi_layer::fmi3::types::{
    fmi3Boolean, fmi3Float64, fmi3Instance, fmi3InstanceEnvironment, fmi3Int32, fmi3Int64,
    fmi3String, fmi3ValueReference,
};
use fmi_layer::{Status, VarType};

use crate::api::{Kind, library_dir, library_file};
use crate::fmu::{Log, Message, Val, status};
use crate::importer::{Importer, string_bits};

type Get<T> =
    unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *mut T, usize) -> c_int;
type Set<T> =
    unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *const T, usize) -> c_int;
type LogMessage = unsafe extern "C" fn(fmi3InstanceEnvironment, c_int, fmi3String, fmi3String);

/// The FMI 3.0 functions the battery calls, of one library.
#[allow(missing_docs, clippy::type_complexity)]
pub struct Api3 {
    pub instantiate_co_simulation: unsafe extern "C" fn(
        fmi3String,
        fmi3String,
        fmi3String,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        fmi3Boolean,
        *const fmi3ValueReference,
        usize,
        fmi3InstanceEnvironment,
        Option<LogMessage>,
        *const c_void,
    ) -> fmi3Instance,
    pub free_instance: unsafe extern "C" fn(fmi3Instance),
    pub enter_initialization_mode: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Boolean,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        fmi3Float64,
    ) -> c_int,
    pub exit_initialization_mode: unsafe extern "C" fn(fmi3Instance) -> c_int,
    pub reset: unsafe extern "C" fn(fmi3Instance) -> c_int,
    pub do_step: unsafe extern "C" fn(
        fmi3Instance,
        fmi3Float64,
        fmi3Float64,
        fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Boolean,
        *mut fmi3Float64,
    ) -> c_int,
    pub get_float64: Get<fmi3Float64>,
    pub get_int32: Get<fmi3Int32>,
    pub get_int64: Get<fmi3Int64>,
    pub get_boolean: Get<fmi3Boolean>,
    pub get_string: Get<fmi3String>,
    pub set_float64: Set<fmi3Float64>,
    pub set_int32: Set<fmi3Int32>,
    pub set_int64: Set<fmi3Int64>,
    pub set_boolean: Set<fmi3Boolean>,
    pub set_string: Set<fmi3String>,
    _library: libloading::Library,
}

// SAFETY: as for `Api`: plain function pointers into a library never unloaded.
unsafe impl Sync for Api3 {}
unsafe impl Send for Api3 {}

impl Api3 {
    fn load(kind: Kind) -> Self {
        let path = library_dir().join(library_file(match kind {
            Kind::Controller => "fmu_controller_fmi3",
            Kind::Plant => "fmu_plant_fmi3",
        }));
        assert!(
            path.exists(),
            "{} not found: build the FMUs with `cargo xtask build` (or set RTOC_FMU_LIB_DIR)",
            path.display()
        );
        // SAFETY: loading our own cdylib; its initialisers are Rust's (none).
        let library = unsafe { libloading::Library::new(&path) }
            .unwrap_or_else(|e| panic!("cannot load {}: {e}", path.display()));
        macro_rules! sym {
            ($name:literal) => {{
                // SAFETY: the symbol has the C signature of the FMI 3.0 header,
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
            instantiate_co_simulation: sym!("fmi3InstantiateCoSimulation"),
            free_instance: sym!("fmi3FreeInstance"),
            enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
            reset: sym!("fmi3Reset"),
            do_step: sym!("fmi3DoStep"),
            get_float64: sym!("fmi3GetFloat64"),
            get_int32: sym!("fmi3GetInt32"),
            get_int64: sym!("fmi3GetInt64"),
            get_boolean: sym!("fmi3GetBoolean"),
            get_string: sym!("fmi3GetString"),
            set_float64: sym!("fmi3SetFloat64"),
            set_int32: sym!("fmi3SetInt32"),
            set_int64: sym!("fmi3SetInt64"),
            set_boolean: sym!("fmi3SetBoolean"),
            set_string: sym!("fmi3SetString"),
            _library: library,
        }
    }

    /// The loaded FMI 3.0 library of `kind` (once per process).
    pub fn of(kind: Kind) -> &'static Api3 {
        static CONTROLLER: OnceLock<Api3> = OnceLock::new();
        static PLANT: OnceLock<Api3> = OnceLock::new();
        let cell = match kind {
            Kind::Controller => &CONTROLLER,
            Kind::Plant => &PLANT,
        };
        cell.get_or_init(|| Api3::load(kind))
    }
}

/// The `fmi3LogMessageCallback` of the battery: into the instance's [`Log`].
unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: c_int,
    category: fmi3String,
    message: fmi3String,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            "<NULL>".to_string()
        } else {
            // SAFETY: the FMU passes NUL-terminated strings.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    // SAFETY: `env` is the `Log` given at instantiation, alive while the instance is.
    let log = unsafe { &*(env as *const Log) };
    if let Ok(mut l) = log.lock() {
        l.push(Message {
            instance: String::new(),
            status,
            category: text(category),
            text: text(message),
        });
    }
}

/// A live FMI 3.0 instance (freed on drop) and its log.
pub struct Fmu3 {
    kind: Kind,
    api: &'static Api3,
    c: fmi3Instance,
    log: Box<Log>,
}

impl Fmu3 {
    /// An instance of `kind`, logging on.
    pub fn new(kind: Kind) -> Self {
        let api = Api3::of(kind);
        let log: Box<Log> = Box::new(Mutex::new(Vec::new()));
        let name = CString::new(format!("{} under test", kind.name())).expect("no NUL");
        let token = CString::new(kind.info().guid()).expect("no NUL");
        // SAFETY: valid arguments; the log outlives the instance.
        let c = unsafe {
            (api.instantiate_co_simulation)(
                name.as_ptr(),
                token.as_ptr(),
                ptr::null(),
                0,
                1,
                0,
                0,
                ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(record),
                ptr::null(),
            )
        };
        assert!(
            !c.is_null(),
            "instantiation failed: {:#?}",
            log.lock().unwrap()
        );
        Self { kind, api, c, log }
    }

    fn get<T: Copy>(&self, f: Get<T>, vr: u32, init: T) -> (Status, T) {
        let mut x = init;
        // SAFETY: arrays of length 1.
        (status(unsafe { f(self.c, &vr, 1, &mut x, 1) }), x)
    }

    fn put<T>(&self, f: Set<T>, vr: u32, x: &T) -> Status {
        // SAFETY: arrays of length 1.
        status(unsafe { f(self.c, &vr, 1, x, 1) })
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: live instance, freed once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}

impl Importer for Fmu3 {
    fn fresh(kind: Kind) -> Self {
        Fmu3::new(kind)
    }

    fn kind(&self) -> Kind {
        self.kind
    }

    fn start(&self, start: f64) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.enter_initialization_mode)(self.c, 0, 0.0, start, 0, 0.0) })
    }

    fn exit_init(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.exit_initialization_mode)(self.c) })
    }

    fn step(&self, t: f64, h: f64) -> Status {
        let (mut event, mut terminate, mut early, mut last) = (0, 0, 0, f64::NAN);
        // SAFETY: live instance, valid out pointers.
        let s = status(unsafe {
            (self.api.do_step)(
                self.c,
                t,
                h,
                1,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        });
        assert_eq!(
            (event, terminate, early),
            (0, 0, 0),
            "fmi3DoStep: no event, termination or early return"
        );
        s
    }

    fn reset(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.reset)(self.c) })
    }

    fn set(&self, name: &str, value: &Val) -> Status {
        let (vr, v) = self.var(name);
        let api = self.api;
        match (value, v.ty) {
            (Val::Real(x), VarType::Real { .. }) => self.put(api.set_float64, vr, x),
            (Val::Int(x), VarType::Integer { .. }) => self.put(api.set_int32, vr, x),
            (Val::Int(x), VarType::Enumeration { .. }) => {
                self.put(api.set_int64, vr, &i64::from(*x))
            }
            (Val::Item(item), VarType::Enumeration { type_name, .. }) => {
                let e = self.kind.info().enumeration(type_name).expect("declared");
                let x = e
                    .value_of(item)
                    .unwrap_or_else(|| panic!("`{item}` is not an item of `{type_name}`"));
                self.put(api.set_int64, vr, &i64::from(x))
            }
            (Val::Bool(x), VarType::Boolean { .. }) => self.put(api.set_boolean, vr, &u8::from(*x)),
            (Val::Str(x), VarType::String { .. }) => {
                let s = CString::new(x.as_str()).expect("no NUL");
                self.put(api.set_string, vr, &s.as_ptr())
            }
            (value, ty) => panic!("`{name}`: cannot set {value:?} on a {}", ty.name()),
        }
    }

    fn bits(&self, vr: u32) -> (Status, u64) {
        let api = self.api;
        match self.kind.info().variable(vr).expect("in table").ty {
            VarType::Real { .. } => {
                let (s, x) = self.get(api.get_float64, vr, f64::NAN);
                (s, x.to_bits())
            }
            VarType::Integer { .. } => {
                let (s, x) = self.get(api.get_int32, vr, i32::MIN);
                (s, x as u32 as u64)
            }
            VarType::Enumeration { .. } => {
                let (s, x) = self.get(api.get_int64, vr, i64::MIN);
                (s, x as i32 as u32 as u64)
            }
            VarType::Boolean { .. } => {
                let (s, x) = self.get(api.get_boolean, vr, 7);
                (s, u64::from(x != 0))
            }
            VarType::String { .. } => {
                let (s, p) = self.get(api.get_string, vr, ptr::null());
                let text = if p.is_null() {
                    String::new()
                } else {
                    // SAFETY: valid until the next fmi3GetString on this instance.
                    unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
                };
                (s, string_bits(&text))
            }
        }
    }

    fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    fn clear(&self) {
        self.log.lock().unwrap().clear();
    }
}
