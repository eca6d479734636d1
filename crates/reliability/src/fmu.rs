//! One FMU instance behind the C API, with the messages it logged.
//!
//! The FMU-state methods take raw `fmi2FMUstate` pointers and hand them to
//! the FMU as they are: checking them (null, foreign, freed-and-nulled) is
//! the FMU's job and what the tests exercise.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr;
use std::sync::Mutex;

use fmi_runtime::Status;
use fmi_runtime::fmi2::types::{
    fmi2CallbackFunctions, fmi2CoSimulation, fmi2Component, fmi2ComponentEnvironment, fmi2FMUstate,
    fmi2False, fmi2String, fmi2True, fmi2Type,
};
use fmi_schema::{VarType, Variable};

use crate::api::{Api, Kind};

/// A message received by the logger callback.
#[derive(Clone, Debug, PartialEq)]
pub struct Message {
    /// `instanceName` as passed back.
    pub instance: String,
    /// The status argument (raw).
    pub status: c_int,
    /// The category.
    pub category: String,
    /// The message, after the `"%s"` format.
    pub text: String,
}

impl Message {
    /// Whether it reports `fmi2Error` or `fmi2Fatal`.
    pub fn is_error(&self) -> bool {
        self.status >= Status::Error as c_int
    }
}

/// What the logger appends to.
pub type Log = Mutex<Vec<Message>>;

/// The logger callback. Stable Rust cannot define a C-variadic function; on
/// the System V x86-64, the Windows x64 and the Linux AArch64 ABIs (the
/// platforms the tests run on) a variadic call whose arguments are all
/// pointers or integers is laid out like a non-variadic one, so this
/// function receives the layer's single `"%s"` argument as `arg`. The format
/// must be exactly `"%s"`: a message passed as a format string would be a
/// format-string hole in the importer.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: c_int,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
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
    let format = text(format);
    let message = Message {
        instance: text(instance),
        status,
        category: text(category),
        text: if format == "%s" {
            text(arg)
        } else {
            format!("<format {format:?} instead of \"%s\">")
        },
    };
    if let Ok(mut l) = log.lock() {
        l.push(message);
    }
}

/// The callbacks struct pointing at [`record`] and `log`.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        c_int,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    // SAFETY: see `record`; `Status` is a `c_int`-sized enum.
    let logger = unsafe {
        std::mem::transmute::<
            Fixed,
            unsafe extern "C" fn(
                fmi2ComponentEnvironment,
                fmi2String,
                Status,
                fmi2String,
                fmi2String,
                ...
            ),
        >(record)
    };
    fmi2CallbackFunctions {
        logger: Some(logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// A raw status from C as a [`Status`]; panics on a value outside the
/// `fmi2Status` enumeration (which no importer could handle).
pub fn status(code: c_int) -> Status {
    match code {
        0 => Status::OK,
        1 => Status::Warning,
        2 => Status::Discard,
        3 => Status::Error,
        4 => Status::Fatal,
        5 => Status::Pending,
        other => panic!("illegal fmi2Status {other} returned"),
    }
}

/// How to instantiate (every argument of `fmi2Instantiate`).
#[derive(Clone, Debug)]
pub struct Instantiation {
    /// `instanceName`, `None` = NULL.
    pub name: Option<String>,
    /// `fmuType`.
    pub fmu_type: fmi2Type,
    /// `fmuGUID`, `None` = NULL; default the table's GUID.
    pub guid: Option<String>,
    /// `fmuResourceLocation`, `None` = NULL.
    pub resources: Option<String>,
    /// Pass a callbacks struct (with the recording logger); `false` = NULL.
    pub callbacks: bool,
    /// `loggingOn`.
    pub logging_on: bool,
}

impl Instantiation {
    /// The usual arguments for `kind`, logging on.
    pub fn of(kind: Kind) -> Self {
        Self {
            name: Some(format!("{} under test", kind.name())),
            fmu_type: fmi2CoSimulation,
            guid: Some(kind.info().guid().to_string()),
            resources: Some("file:///tmp/resources".to_string()),
            callbacks: true,
            logging_on: true,
        }
    }
}

/// A live instance (freed on drop) and its log.
pub struct Fmu {
    /// The FMU.
    pub kind: Kind,
    /// Its library.
    pub api: &'static Api,
    /// The instance.
    pub c: fmi2Component,
    log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

// SAFETY: an instance may be used from any one thread at a time (docs/design.md section 6).
unsafe impl Send for Fmu {}

fn c_opt(s: &Option<String>) -> Option<CString> {
    s.as_ref()
        .map(|s| CString::new(s.as_str()).expect("no NUL"))
}

impl Fmu {
    /// Instantiates with `how`; on failure returns what was logged.
    pub fn instantiate(kind: Kind, how: &Instantiation) -> Result<Fmu, Vec<Message>> {
        let api = kind.api();
        let log: Box<Log> = Box::default();
        let cb = Box::new(callbacks(&log));
        let (name, guid, res) = (c_opt(&how.name), c_opt(&how.guid), c_opt(&how.resources));
        let p = |s: &Option<CString>| s.as_ref().map_or(ptr::null(), |s| s.as_ptr());
        // SAFETY: valid (or deliberately NULL) arguments; the callbacks outlive the instance.
        let c = unsafe {
            (api.instantiate)(
                p(&name),
                how.fmu_type,
                p(&guid),
                p(&res),
                if how.callbacks { &*cb } else { ptr::null() },
                fmi2False,
                if how.logging_on { fmi2True } else { fmi2False },
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Fmu {
            kind,
            api,
            c,
            log,
            _callbacks: cb,
        })
    }

    /// Instantiated with the usual arguments, logging on.
    pub fn new(kind: Kind) -> Fmu {
        Self::instantiate(kind, &Instantiation::of(kind)).expect("instantiated")
    }

    /// Set up (start 0, no stop time) and in initialisation mode.
    pub fn in_init(kind: Kind) -> Fmu {
        let f = Self::new(kind);
        f.ok(f.setup(0.0, None), "fmi2SetupExperiment");
        f.ok(f.enter_init(), "fmi2EnterInitializationMode");
        f
    }

    /// Initialised with the start values.
    pub fn running(kind: Kind) -> Fmu {
        let f = Self::in_init(kind);
        f.ok(f.exit_init(), "fmi2ExitInitializationMode");
        f
    }

    /// Asserts `fmi2OK`, showing the log otherwise.
    pub fn ok(&self, s: Status, what: &str) {
        assert_eq!(s, Status::OK, "{what}: log {:#?}", self.messages());
    }

    /// All messages so far.
    pub fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    /// The error messages so far, joined by newlines.
    pub fn errors(&self) -> String {
        let m: Vec<String> = self
            .messages()
            .into_iter()
            .filter(Message::is_error)
            .map(|m| m.text)
            .collect();
        m.join("\n")
    }

    /// Forgets the messages.
    pub fn clear(&self) {
        self.log.lock().unwrap().clear();
    }

    /// The variable called `name`.
    pub fn var(&self, name: &str) -> (u32, &'static Variable) {
        let info = self.kind.info();
        let vr = info
            .vr(name)
            .unwrap_or_else(|| panic!("{}: no variable `{name}`", self.kind.name()));
        (vr, info.variable(vr).expect("vr from the table"))
    }

    /// `fmi2SetupExperiment(tolerance undefined, start, stop)`.
    pub fn setup(&self, start: f64, stop: Option<f64>) -> Status {
        // SAFETY: live instance.
        status(unsafe {
            (self.api.setup_experiment)(
                self.c,
                fmi2False,
                0.0,
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_init(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.enter_initialization_mode)(self.c) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_init(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.exit_initialization_mode)(self.c) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.terminate)(self.c) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.reset)(self.c) })
    }

    /// `fmi2DoStep(t, h)`.
    pub fn step(&self, t: f64, h: f64) -> Status {
        // SAFETY: live instance.
        status(unsafe { (self.api.do_step)(self.c, t, h, fmi2True) })
    }

    /// `fmi2SetReal` of one value reference.
    pub fn set_real_vr(&self, vr: u32, x: f64) -> Status {
        // SAFETY: arrays of length 1.
        status(unsafe { (self.api.set_real)(self.c, &vr, 1, &x) })
    }

    /// `fmi2SetInteger` of one value reference.
    pub fn set_integer_vr(&self, vr: u32, x: i32) -> Status {
        // SAFETY: arrays of length 1.
        status(unsafe { (self.api.set_integer)(self.c, &vr, 1, &x) })
    }

    /// `fmi2SetBoolean` of one value reference.
    pub fn set_boolean_vr(&self, vr: u32, x: bool) -> Status {
        let x = x as i32;
        // SAFETY: arrays of length 1.
        status(unsafe { (self.api.set_boolean)(self.c, &vr, 1, &x) })
    }

    /// `fmi2SetString` of one value reference.
    pub fn set_string_vr(&self, vr: u32, x: &str) -> Status {
        let s = CString::new(x).expect("no NUL");
        let p = s.as_ptr();
        // SAFETY: arrays of length 1.
        status(unsafe { (self.api.set_string)(self.c, &vr, 1, &p) })
    }

    /// Sets `name` to `value`, with the `fmi2Set*` function of its type.
    pub fn set(&self, name: &str, value: &Val) -> Status {
        let (vr, v) = self.var(name);
        match (value, v.ty) {
            (Val::Real(x), VarType::Real { .. }) => self.set_real_vr(vr, *x),
            (Val::Int(x), VarType::Integer { .. } | VarType::Enumeration { .. }) => {
                self.set_integer_vr(vr, *x)
            }
            (Val::Item(item), VarType::Enumeration { type_name, .. }) => {
                let e = self.kind.info().enumeration(type_name).expect("declared");
                let x = e
                    .value_of(item)
                    .unwrap_or_else(|| panic!("`{item}` is not an item of `{type_name}`"));
                self.set_integer_vr(vr, x)
            }
            (Val::Bool(x), VarType::Boolean { .. }) => self.set_boolean_vr(vr, *x),
            (Val::Str(x), VarType::String { .. }) => self.set_string_vr(vr, x),
            (value, ty) => panic!("`{name}`: cannot set {value:?} on a {}", ty.name()),
        }
    }

    /// `fmi2GetReal` of one value reference.
    pub fn get_real_vr(&self, vr: u32) -> (Status, f64) {
        let mut x = f64::NAN;
        // SAFETY: arrays of length 1.
        let s = status(unsafe { (self.api.get_real)(self.c, &vr, 1, &mut x) });
        (s, x)
    }

    /// `fmi2GetReal` of `name`, asserting `fmi2OK`.
    pub fn real(&self, name: &str) -> f64 {
        let (s, x) = self.get_real_vr(self.var(name).0);
        self.ok(s, name);
        x
    }

    /// `fmi2GetInteger` of one value reference.
    pub fn get_integer_vr(&self, vr: u32) -> (Status, i32) {
        let mut x = i32::MIN;
        // SAFETY: arrays of length 1.
        let s = status(unsafe { (self.api.get_integer)(self.c, &vr, 1, &mut x) });
        (s, x)
    }

    /// `fmi2GetInteger` of `name`, asserting `fmi2OK`.
    pub fn integer(&self, name: &str) -> i32 {
        let (s, x) = self.get_integer_vr(self.var(name).0);
        self.ok(s, name);
        x
    }

    /// `fmi2GetBoolean` of one value reference.
    pub fn get_boolean_vr(&self, vr: u32) -> (Status, bool) {
        let mut x = -1;
        // SAFETY: arrays of length 1.
        let s = status(unsafe { (self.api.get_boolean)(self.c, &vr, 1, &mut x) });
        (s, x != fmi2False)
    }

    /// `fmi2GetString` of one value reference (copied out).
    pub fn get_string_vr(&self, vr: u32) -> (Status, String) {
        let mut p: fmi2String = ptr::null();
        // SAFETY: arrays of length 1.
        let s = status(unsafe { (self.api.get_string)(self.c, &vr, 1, &mut p) });
        let text = if p.is_null() {
            String::new()
        } else {
            // SAFETY: valid until the next fmi2GetString on this instance.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        };
        (s, text)
    }

    /// The values of every variable as raw bits (Reals by bit pattern), in
    /// value-reference order: what "bit-identical" compares.
    pub fn snapshot(&self) -> Vec<u64> {
        let info = self.kind.info();
        (0..info.variables.len() as u32)
            .map(|vr| match info.variable(vr).expect("in table").ty {
                VarType::Real { .. } => {
                    let (s, x) = self.get_real_vr(vr);
                    self.ok(s, "fmi2GetReal");
                    x.to_bits()
                }
                VarType::Integer { .. } | VarType::Enumeration { .. } => {
                    let (s, x) = self.get_integer_vr(vr);
                    self.ok(s, "fmi2GetInteger");
                    x as u32 as u64
                }
                VarType::Boolean { .. } => {
                    let (s, x) = self.get_boolean_vr(vr);
                    self.ok(s, "fmi2GetBoolean");
                    x as u64
                }
                VarType::String { .. } => {
                    let (s, x) = self.get_string_vr(vr);
                    self.ok(s, "fmi2GetString");
                    x.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
                        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
                    })
                }
            })
            .collect()
    }

    /// `fmi2GetFMUstate` into a new state, asserting `fmi2OK`.
    pub fn get_state(&self) -> fmi2FMUstate {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: live instance, out pointer valid.
        self.ok(
            status(unsafe { (self.api.get_fmu_state)(self.c, &mut s) }),
            "fmi2GetFMUstate",
        );
        s
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, s: fmi2FMUstate) -> Status {
        // SAFETY: `s` is one of ours (or deliberately not).
        status(unsafe { (self.api.set_fmu_state)(self.c, s) })
    }

    /// `fmi2FreeFMUstate`, asserting `fmi2OK`.
    pub fn free_state(&self, mut s: fmi2FMUstate) {
        // SAFETY: as above.
        self.ok(
            status(unsafe { (self.api.free_fmu_state)(self.c, &mut s) }),
            "fmi2FreeFMUstate",
        );
        assert!(s.is_null(), "fmi2FreeFMUstate must null the pointer");
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`, asserting `fmi2OK`.
    pub fn serialize(&self, s: fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        // SAFETY: valid pointers.
        self.ok(
            status(unsafe { (self.api.serialized_fmu_state_size)(self.c, s, &mut size) }),
            "fmi2SerializedFMUstateSize",
        );
        let mut bytes = vec![0u8; size];
        // SAFETY: a buffer of `size` bytes.
        self.ok(
            status(unsafe {
                (self.api.serialize_fmu_state)(self.c, s, bytes.as_mut_ptr().cast(), size)
            }),
            "fmi2SerializeFMUstate",
        );
        bytes
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize(&self, bytes: &[u8]) -> (Status, fmi2FMUstate) {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a buffer of `bytes.len()` bytes.
        let st = status(unsafe {
            (self.api.deserialize_fmu_state)(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        });
        (st, s)
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed exactly once.
        unsafe { (self.api.free_instance)(self.c) };
    }
}

/// A value to set.
#[derive(Clone, Debug, PartialEq)]
pub enum Val {
    /// `fmi2Real`.
    Real(f64),
    /// `fmi2Integer` (also an Enumeration by number).
    Int(i32),
    /// An Enumeration by item name.
    Item(String),
    /// `fmi2Boolean`.
    Bool(bool),
    /// `fmi2String`.
    Str(String),
}

impl Val {
    /// The value as the FMU's messages print it (Rust's `Display`).
    pub fn shown(&self) -> String {
        match self {
            Val::Real(x) => x.to_string(),
            Val::Int(x) => x.to_string(),
            Val::Item(s) | Val::Str(s) => s.clone(),
            Val::Bool(b) => b.to_string(),
        }
    }
}

impl Fmu {
    /// The machine state the FMU itself holds, read without changing it:
    /// `fmi2GetFMUstate` + `fmi2SerializeFMUstate`, then the first payload
    /// byte (see `fmi_runtime::state`: a 28-byte header plus the GUID, then
    /// the postcard payload whose first field is the machine state, a
    /// variant index: 0 instantiated, 1 initialisation mode, 2 step
    /// complete, 3 terminated, 4 error, 5 fatal). `None` if the FMU refuses.
    pub fn probe_state(&self) -> Option<u8> {
        let mut s: fmi2FMUstate = ptr::null_mut();
        // SAFETY: live instance, valid out pointer.
        if status(unsafe { (self.api.get_fmu_state)(self.c, &mut s) }) != Status::OK {
            return None;
        }
        let bytes = self.serialize(s);
        self.free_state(s);
        let offset = 28 + self.kind.info().guid().len();
        bytes.get(offset).copied()
    }
}
