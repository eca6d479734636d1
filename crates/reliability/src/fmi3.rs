//! The FMI 3.0 builds of the two FMUs (`libfmu_controller_fmi3.so`,
//! `libfmu_plant_fmi3.so`, next to the 2.0 ones, see [`crate::api`]) behind
//! the [`Importer`] of the bad-input battery: the same cases, through the
//! FMI 3.0 C API (Reals by `fmi3Set/GetFloat64`, Integers by `Int32`,
//! enumerations by `Int64`, the experiment at `fmi3EnterInitializationMode`).

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr;
use std::sync::{Mutex, OnceLock};

use fmi_runtime::Status;
use fmi_runtime::fmi3::import::Functions;
use fmi_runtime::fmi3::types::{
    fmi3Instance, fmi3InstanceEnvironment, fmi3String, fmi3ValueReference,
};
use fmi_schema::VarType;

use crate::api::{Kind, library_dir, library_file, load};
use crate::fmu::{Log, Message, Val, status};
use crate::importer::{Importer, string_bits};

type Get<T> =
    unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *mut T, usize) -> c_int;
type Set<T> =
    unsafe extern "C" fn(fmi3Instance, *const fmi3ValueReference, usize, *const T, usize) -> c_int;

/// The FMI 3.0 functions of one library: the typed pointers the runtime's
/// table of FMI 3.0 functions generates ([`Functions`]).
pub struct Api3 {
    functions: Functions,
    _library: libloading::Library,
}

impl std::ops::Deref for Api3 {
    type Target = Functions;

    fn deref(&self) -> &Functions {
        &self.functions
    }
}

impl Api3 {
    fn load(kind: Kind) -> Self {
        let file = library_file(match kind {
            Kind::Controller => "fmu_controller_fmi3",
            Kind::Plant => "fmu_plant_fmi3",
        });
        let (functions, library) = load(&library_dir().join(file), |lookup| {
            // SAFETY: the library is an FMI 3.0 FMU of this project: each
            // symbol of the table is that C function, with the signature of
            // the FMI 3.0 header that the table spells out.
            unsafe { Functions::resolve(lookup) }
        });
        Self {
            functions,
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
                None,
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
