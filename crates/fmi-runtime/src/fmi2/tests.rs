//! Tests of the layer through its C ABI, on a small test model.

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr;
use std::sync::Mutex;

use serde::{Deserialize, Serialize};

use fmi_schema::{DefaultExperiment, ModelInfo, Unit};

use super::ffi::*;
use super::types::*;
use super::{Call, Fmi2};
use crate::*;

// ---------------------------------------------------------------- the expected messages

/// The message `key` of `messages.json`, the texts every suite asserts,
/// filled with `fields` up to the first placeholder left out (as
/// `reliability::expected::message` fills them; without `call`, the
/// message after the function's name).
pub(crate) fn expected(key: &str, fields: &[(&str, &dyn std::fmt::Display)]) -> String {
    let all: serde_json::Value =
        serde_json::from_str(include_str!("../../messages.json")).expect("messages.json");
    let template = all[key].as_str().expect("a message of messages.json");
    let known = |name: &str| fields.iter().find(|(n, _)| *n == name).map(|(_, v)| v);
    let mut rest = template;
    if known("call").is_none() {
        rest = rest.strip_prefix("{call}: ").unwrap_or(rest);
    }
    let mut out = String::new();
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let close = open + rest[open..].find('}').expect("a closed placeholder");
        match known(&rest[open + 1..close]) {
            Some(v) => out.push_str(&v.to_string()),
            None => return out,
        }
        rest = &rest[close + 1..];
    }
    out + rest
}

// ---------------------------------------------------------------- the test model

pub(crate) use fmi_schema::example::{INFO, MODE, Mode, VARIABLES};

/// The test model's variables, as the model reads and writes them.
mod var {
    use super::{Mode, VARIABLES as T};
    use crate::{BooleanVar, EnumVar, IntegerVar, RealVar};

    pub const GAIN: RealVar = RealVar::named(T, "gain");
    pub const OFFSET: RealVar = RealVar::named(T, "offset");
    pub const MODE: EnumVar<Mode> = EnumVar::named(T, "mode");
    pub const EXPLODE: BooleanVar = BooleanVar::named(T, "explode");
    pub const X: RealVar = RealVar::named(T, "x");
    pub const Y: RealVar = RealVar::named(T, "y");
    pub const AREA: RealVar = RealVar::named(T, "area");
    pub const STEPS: IntegerVar = IntegerVar::named(T, "steps");
    pub const POSITIVE: BooleanVar = BooleanVar::named(T, "positive");
}

/// `gain` is derived from the parameters, `area` and `steps` are memory.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct TestModel {
    gain: f64,
    area: f64,
    steps: i32,
}

/// The memory of a [`TestModel`].
#[derive(Serialize, Deserialize)]
pub(crate) struct TestMemory {
    area: f64,
    steps: i32,
}

impl Model for TestModel {
    type Memory = TestMemory;

    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn memory(&self) -> TestMemory {
        TestMemory {
            area: self.area,
            steps: self.steps,
        }
    }

    fn restore(
        v: &Values,
        e: &Experiment,
        memory: TestMemory,
        log: &Logger,
    ) -> Result<Self, ModelError> {
        Ok(Self {
            area: memory.area,
            steps: memory.steps,
            ..Self::initialize(v, e, log)?
        })
    }

    fn initialize(v: &Values, _e: &Experiment, log: &Logger) -> Result<Self, ModelError> {
        let gain = v.real(var::GAIN);
        if !(gain.is_finite() && gain > 0.0) {
            return Err(ModelError::new(format!(
                "invalid value {gain} for `gain`: allowed 0 < gain < inf"
            )));
        }
        log.event("initialised");
        Ok(Self {
            gain,
            area: 0.0,
            steps: 0,
        })
    }

    fn calculate_outputs(
        &mut self,
        v: &mut Values,
        _t: f64,
        _log: &Logger,
    ) -> Result<(), ModelError> {
        let (x, offset) = (v.real(var::X), v.real(var::OFFSET));
        let y = match v.enumeration(var::MODE)? {
            Mode::Add => self.gain * x + offset,
            Mode::Multiply => self.gain * x * offset,
        };
        v.set_real(var::Y, y);
        v.set_real(var::AREA, self.area);
        v.set_integer(var::STEPS, self.steps);
        v.set_boolean(var::POSITIVE, y > 0.0);
        Ok(())
    }

    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64, log: &Logger) -> Result<(), ModelError> {
        if v.boolean(var::EXPLODE) {
            panic!("boom");
        }
        // Something that is not associative, so replays must really be identical.
        self.area += (v.real(var::Y) * h).sin() + 1e-3 * (self.area * 7.1).cos();
        self.steps += 1;
        log.event(&format!("step {}", self.steps));
        Ok(())
    }
}

pub(crate) mod exported {
    crate::export_fmi2!(super::TestModel);
}

// The functions the table implements as `shared` or `refused`, for any
// model, as the exported functions call them.

unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::free_instance::<M, Fmi2>(Call::FreeInstance, c) }
}

unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::exit_initialization_mode::<M, Fmi2>(Call::ExitInitializationMode, c) }
}

unsafe fn terminate<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::terminate::<M, Fmi2>(Call::Terminate, c) }
}

unsafe fn reset<M: Model>(c: fmi2Component) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::reset::<M, Fmi2>(Call::Reset, c) }
}

unsafe fn get_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::get_fmu_state::<M, Fmi2>(Call::GetFmuState, c, s) }
}

unsafe fn set_fmu_state<M: Model>(c: fmi2Component, s: fmi2FMUstate) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::set_fmu_state::<M, Fmi2>(Call::SetFmuState, c, s) }
}

unsafe fn free_fmu_state<M: Model>(c: fmi2Component, s: *mut fmi2FMUstate) -> Status {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::free_fmu_state::<M, Fmi2>(Call::FreeFmuState, c, s) }
}

unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    s: fmi2FMUstate,
    size: *mut usize,
) -> Status {
    let call = Call::SerializedFmuStateSize;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::serialized_fmu_state_size::<M, Fmi2>(call, c, s, size) }
}

unsafe fn machine_state<M: Model>(c: fmi2Component) -> Option<MachineState> {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { crate::front::machine_state::<M, Fmi2>(c) }
}

/// A second model of the layer (the test model under another name), to check
/// that the handles of one are refused by the other.
#[derive(Clone, Debug, PartialEq)]
struct OtherModel(TestModel);

static OTHER_INFO: ModelInfo = ModelInfo::new(
    "OtherModel",
    "Another model of the FMI layer",
    VARIABLES,
    &[MODE],
    &[Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
    }],
    DefaultExperiment {
        start_time: 0.0,
        stop_time: 10.0,
        step_size: 0.1,
    },
);

impl Model for OtherModel {
    type Memory = TestMemory;

    fn info() -> &'static ModelInfo {
        &OTHER_INFO
    }

    fn initialize(v: &Values, e: &Experiment, log: &Logger) -> Result<Self, ModelError> {
        TestModel::initialize(v, e, log).map(Self)
    }

    fn memory(&self) -> TestMemory {
        self.0.memory()
    }

    fn restore(
        v: &Values,
        e: &Experiment,
        memory: TestMemory,
        log: &Logger,
    ) -> Result<Self, ModelError> {
        TestModel::restore(v, e, memory, log).map(Self)
    }

    fn calculate_outputs(
        &mut self,
        v: &mut Values,
        t: f64,
        log: &Logger,
    ) -> Result<(), ModelError> {
        self.0.calculate_outputs(v, t, log)
    }

    fn do_step(&mut self, v: &mut Values, t: f64, h: f64, log: &Logger) -> Result<(), ModelError> {
        self.0.do_step(v, t, h, log)
    }
}

// ---------------------------------------------------------------- the harness

pub(crate) const GAIN: u32 = 0;
pub(crate) const OFFSET: u32 = 1;
pub(crate) const MODE_VR: u32 = 2;
pub(crate) const LABEL: u32 = 3;
pub(crate) const EXPLODE: u32 = 4;
pub(crate) const X: u32 = 5;
pub(crate) const Y: u32 = 6;
pub(crate) const AREA: u32 = 7;
pub(crate) const STEPS: u32 = 8;
pub(crate) const POSITIVE: u32 = 9;

type M = TestModel;

#[derive(Debug, Clone, PartialEq)]
struct Message {
    instance: String,
    status: Status,
    category: String,
    text: String,
}

type Log = Mutex<Vec<Message>>;

/// The logger of the tests. Stable Rust cannot define a C-variadic function;
/// on the System V x86-64 and the Linux AArch64 ABIs a variadic call whose
/// arguments are all pointers is laid out like a non-variadic one, so this
/// function receives the layer's single `"%s"` argument as `arg`.
unsafe extern "C" fn record(
    env: fmi2ComponentEnvironment,
    instance: fmi2String,
    status: Status,
    category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    assert_eq!(s(format), "%s", "the message must be passed as data");
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let log = unsafe { &*(env as *const Log) };
    log.lock().unwrap().push(Message {
        instance: s(instance),
        status,
        category: s(category),
        text: s(arg),
    });
}

fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        Status,
        fmi2String,
        fmi2String,
        *const c_char,
    );
    // SAFETY: see `record`.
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

/// One instance with its log.
struct Fmu {
    c: fmi2Component,
    log: Box<Log>,
    _callbacks: Box<fmi2CallbackFunctions>,
}

impl Fmu {
    fn new(logging_on: bool) -> Self {
        Self::try_new(INFO.guid(), logging_on).expect("instantiated")
    }

    fn try_new(guid: &str, logging_on: bool) -> Result<Self, Vec<Message>> {
        let log: Box<Log> = Box::default();
        let cb = Box::new(callbacks(&log));
        let name = c"test instance";
        let guid = CString::new(guid).unwrap();
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        let c = unsafe {
            instantiate::<M>(
                name.as_ptr(),
                fmi2CoSimulation,
                guid.as_ptr(),
                ptr::null(),
                &*cb,
                fmi2False,
                logging_on as i32,
            )
        };
        if c.is_null() {
            return Err(log.lock().unwrap().clone());
        }
        Ok(Self {
            c,
            log,
            _callbacks: cb,
        })
    }

    /// Instantiated, set up and initialised with the start values.
    fn running() -> Self {
        let f = Self::new(true);
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { setup_experiment::<M>(f.c, fmi2False, 0.0, 0.0, fmi2False, 0.0) });
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
        f
    }

    fn ok(&self, s: Status) {
        assert_eq!(s, Status::OK, "log: {:#?}", self.messages());
    }

    fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    fn clear(&self) {
        self.log.lock().unwrap().clear();
    }

    /// The last error message.
    fn last_error(&self) -> String {
        self.messages()
            .iter()
            .rev()
            .find(|m| m.status >= Status::Error)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    fn get_real(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        self.ok(unsafe { get_real::<M>(self.c, &vr, 1, &mut x) });
        x
    }

    fn get_integer(&self, vr: u32) -> i32 {
        let mut x = 0;
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        self.ok(unsafe { get_integer::<M>(self.c, &vr, 1, &mut x) });
        x
    }

    fn set_real(&self, vr: u32, x: f64) -> Status {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_real::<M>(self.c, &vr, 1, &x) }
    }

    fn set_integer(&self, vr: u32, x: i32) -> Status {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_integer::<M>(self.c, &vr, 1, &x) }
    }

    fn step(&self, t: f64, h: f64) -> Status {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { do_step::<M>(self.c, t, h, fmi2True) }
    }

    fn state(&self) -> MachineState {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { machine_state::<M>(self.c) }.expect("a live instance")
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { free_instance::<M>(self.c) };
    }
}

// ---------------------------------------------------------------- the tests

#[test]
fn the_table_has_the_34_functions_of_fmi2_co_simulation_once_each() {
    // FMI 2.0 sections 2.1 and 4.2: 2 of the platform, 25 common, 7 of Co-Simulation.
    let mut names = super::FUNCTIONS.to_vec();
    assert_eq!(names.len(), 34);
    assert_eq!(super::Call::ALL.len(), 34);
    assert!(names.iter().all(|n| n.starts_with("fmi2")));
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), 34);
    for (call, name) in super::Call::ALL.iter().zip(super::FUNCTIONS) {
        assert_eq!(crate::instance::Call::name(*call), *name);
    }
    // The operations each call serves are the calls the instance names.
    assert_eq!(Fmi2::call(Op::DoStep), Call::DoStep);
    assert_eq!(Fmi2::call(Op::GetEnumeration), Call::GetInteger);
}

#[test]
fn platform_and_version() {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string();
    assert_eq!(s(get_types_platform::<M>()), "default");
    assert_eq!(s(get_version::<M>()), "2.0");
    // The same through the exported C names.
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(s(unsafe { exported::fmi2GetTypesPlatform() }), "default");
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(s(unsafe { exported::fmi2GetVersion() }), "2.0");
}

#[test]
fn exported_functions_work_end_to_end() {
    let log: Box<Log> = Box::default();
    let cb = callbacks(&log);
    let guid = CString::new(INFO.guid()).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe {
        let c = exported::fmi2Instantiate(
            c"e".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            c"file:///nowhere".as_ptr(),
            &cb,
            0,
            1,
        );
        assert!(!c.is_null());
        assert_eq!(
            exported::fmi2SetupExperiment(c, 0, 0.0, 0.0, 1, 1.0),
            Status::OK
        );
        assert_eq!(exported::fmi2EnterInitializationMode(c), Status::OK);
        assert_eq!(exported::fmi2ExitInitializationMode(c), Status::OK);
        assert_eq!(exported::fmi2DoStep(c, 0.0, 0.5, 1), Status::OK);
        let mut y = 0.0;
        assert_eq!(exported::fmi2GetReal(c, &Y, 1, &mut y), Status::OK);
        assert_eq!(y, 2.5);
        assert_eq!(exported::fmi2Terminate(c), Status::OK);
        exported::fmi2FreeInstance(c);
        exported::fmi2FreeInstance(ptr::null_mut());
    }
}

#[test]
fn instantiate_checks_guid_type_and_name() {
    let err = Fmu::try_new("{00000000-0000-0000-0000-000000000000}", true)
        .err()
        .unwrap();
    assert!(
        err[0]
            .text
            .contains("GUID {00000000-0000-0000-0000-000000000000} does not match"),
        "{err:?}"
    );
    assert_eq!(err[0].status, Status::Error);
    assert_eq!(err[0].category, "logStatusError");
    assert_eq!(err[0].instance, "test instance");

    let log: Box<Log> = Box::default();
    let cb = callbacks(&log);
    let guid = CString::new(INFO.guid()).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let me = unsafe {
        instantiate::<M>(
            c"me".as_ptr(),
            fmi2ModelExchange,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            1,
        )
    };
    assert!(me.is_null());
    assert!(log.lock().unwrap()[0].text.contains("Co-Simulation"));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let nameless = unsafe {
        instantiate::<M>(
            ptr::null(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &cb,
            0,
            1,
        )
    };
    assert!(nameless.is_null());
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let no_guid = unsafe {
        instantiate::<M>(
            c"n".as_ptr(),
            fmi2CoSimulation,
            ptr::null(),
            ptr::null(),
            &cb,
            0,
            1,
        )
    };
    assert!(no_guid.is_null());

    // No callbacks at all, or a null logger: works, logs nothing.
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let c = unsafe {
        instantiate::<M>(
            c"quiet".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            1,
        )
    };
    assert!(!c.is_null());
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { do_step::<M>(c, 0.0, 1.0, 0) }, Status::Error);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { free_instance::<M>(c) };
    let silent = fmi2CallbackFunctions { logger: None, ..cb };
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let c = unsafe {
        instantiate::<M>(
            c"quiet".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            &silent,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { free_instance::<M>(c) };
    // Null instance pointers.
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { free_instance::<M>(ptr::null_mut()) };
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { do_step::<M>(ptr::null_mut(), 0.0, 1.0, 0) },
        Status::Error
    );
}

#[test]
fn calls_out_of_order_are_errors_that_name_function_and_state() {
    let f = Fmu::new(true);
    assert_eq!(f.step(0.0, 0.1), Status::Error);
    assert!(
        f.last_error().contains(&expected(
            "not_allowed",
            &[("call", &"fmi2DoStep"), ("state", &"Instantiated")]
        )),
        "{}",
        f.last_error()
    );
    assert_eq!(f.state(), MachineState::Error);
    // In the Error state: values can be read, nothing can be stepped, reset recovers.
    let mut g = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { get_real::<M>(f.c, &GAIN, 1, &mut g) }, Status::OK);
    assert_eq!(g, 2.0);
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { enter_initialization_mode::<M>(f.c) },
        Status::Error
    );
    assert!(f.last_error().contains(&expected(
        "not_allowed",
        &[
            ("call", &"fmi2EnterInitializationMode"),
            ("state", &"Error")
        ]
    )));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { reset::<M>(f.c) });
    assert_eq!(f.state(), MachineState::Instantiated);

    let f = Fmu::new(true);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { exit_initialization_mode::<M>(f.c) }, Status::Error);
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { setup_experiment::<M>(f.c, 0, 0.0, 0.0, 0, 0.0) },
        Status::Error
    );
    assert!(f.last_error().contains(&expected(
        "not_allowed",
        &[("call", &"fmi2SetupExperiment"), ("state", &"StepComplete")]
    )));
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { terminate::<M>(f.c) });
    assert_eq!(f.state(), MachineState::Terminated);
    assert_eq!(f.step(0.0, 0.1), Status::Error);
    assert!(f.last_error().contains("state Terminated"));
}

#[test]
fn the_standard_sequence_runs_and_time_comes_from_the_master() {
    let f = Fmu::new(true);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { setup_experiment::<M>(f.c, fmi2True, 1e-6, 1.0, fmi2True, 2.0) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    assert_eq!(f.state(), MachineState::InitializationMode);
    f.ok(f.set_real(X, 3.0));
    // Outputs in initialisation mode are computed on demand.
    assert_eq!(f.get_real(Y), 6.5);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert_eq!(f.state(), MachineState::StepComplete);
    // Variable step sizes; time = currentCommunicationPoint + h, never a sum.
    let mut t = 1.0;
    for h in [0.1, 0.25, 0.05, 0.6] {
        f.ok(f.step(t, h));
        t += h;
    }
    assert_eq!(f.get_integer(STEPS), 4);
    let mut last = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_real_status::<M>(f.c, fmi2LastSuccessfulTime, &mut last) });
    assert_eq!(last, 1.0 + 0.1 + 0.25 + 0.05 + 0.6);
    // A step past stopTime is an error.
    assert_eq!(f.step(2.0, 0.5), Status::Error);
    assert!(f.last_error().contains("stopTime"), "{}", f.last_error());
}

#[test]
fn a_mismatched_communication_point_warns_and_is_used() {
    let f = Fmu::running();
    assert_eq!(f.step(0.5, 0.25), Status::Warning);
    let warning = f
        .messages()
        .into_iter()
        .find(|m| m.status == Status::Warning)
        .unwrap();
    assert!(
        warning.text.contains("currentCommunicationPoint = 0.5"),
        "{}",
        warning.text
    );
    let mut t = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_real_status::<M>(f.c, fmi2LastSuccessfulTime, &mut t) });
    assert_eq!(t, 0.75);
}

#[test]
fn bad_step_sizes_name_the_argument() {
    for (t, h) in [
        (0.0, 0.0),
        (0.0, -1.0),
        (0.0, f64::NAN),
        (0.0, f64::INFINITY),
        (f64::NAN, 0.1),
    ] {
        let f = Fmu::running();
        assert_eq!(f.step(t, h), Status::Error);
        let e = f.last_error();
        assert!(
            e.contains("communicationStepSize") || e.contains("currentCommunicationPoint"),
            "{e}"
        );
        assert_eq!(f.state(), MachineState::Error);
    }
}

#[test]
fn outputs_follow_inputs_before_the_step() {
    let f = Fmu::running();
    assert_eq!(f.get_real(Y), 2.5);
    f.ok(f.set_real(X, -1.0));
    assert_eq!(f.get_real(Y), -1.5, "direct feedthrough: no step needed");
    let mut positive = 1;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_boolean::<M>(f.c, &POSITIVE, 1, &mut positive) });
    assert_eq!(positive, fmi2False);
    // Tunable parameters may change between steps.
    f.ok(f.set_real(OFFSET, 10.0));
    assert_eq!(f.get_real(Y), 8.0);
}

#[test]
fn null_pointers_with_a_count_are_errors() {
    let f = Fmu::running();
    let mut x = 0.0;
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_real::<M>(f.c, ptr::null(), 1, &mut x) },
        Status::Error
    );
    assert!(
        f.last_error().contains(&expected(
            "null_array",
            &[("call", &"fmi2GetReal"), ("array", &"vr"), ("n", &1)]
        )),
        "{}",
        f.last_error()
    );
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_real::<M>(f.c, &Y, 1, ptr::null_mut()) },
        Status::Error
    );
    assert!(f.last_error().contains("value is NULL"));
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_string::<M>(f.c, &LABEL, 1, [ptr::null()].as_ptr()) },
        Status::Error
    );
    assert!(f.last_error().contains("NULL"));
    // A zero count needs no arrays.
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_real::<M>(f.c, ptr::null(), 0, ptr::null_mut()) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_integer::<M>(f.c, ptr::null(), 0, ptr::null()) });
    let mut s = ptr::null_mut();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_fmu_state::<M>(f.c, ptr::null_mut()) },
        Status::Error
    );
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { set_fmu_state::<M>(f.c, s) }, Status::Error);
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { free_fmu_state::<M>(f.c, &mut s) });
}

#[test]
fn unknown_references_and_wrong_types_are_named() {
    let f = Fmu::running();
    let mut x = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { get_real::<M>(f.c, &99, 1, &mut x) }, Status::Error);
    assert!(
        f.last_error().contains(&expected(
            "unknown_value_reference",
            &[("call", &"fmi2GetReal"), ("vr", &99)]
        )),
        "{}",
        f.last_error()
    );
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_real::<M>(f.c, &STEPS, 1, &mut x) },
        Status::Error
    );
    assert!(
        f.last_error()
            .contains("`steps` (value reference 8) is Integer, not Real"),
        "{}",
        f.last_error()
    );
    let f = Fmu::running();
    assert_eq!(f.set_integer(GAIN, 1), Status::Error);
    assert!(f.last_error().contains("`gain`"));
}

#[test]
fn what_may_be_set_depends_on_causality_variability_and_state() {
    // Outputs: never.
    let f = Fmu::new(true);
    assert_eq!(f.set_real(Y, 1.0), Status::Error);
    let fields: [(&str, &dyn std::fmt::Display); 4] = [
        ("name", &"y"),
        ("causality", &"output"),
        ("variability", &"continuous"),
        ("state", &"Instantiated"),
    ];
    assert!(f.last_error().contains(&expected("cannot_be_set", &fields)));
    // Fixed parameters: before the end of initialisation only.
    let f = Fmu::new(true);
    f.ok(f.set_real(GAIN, 3.0));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    f.ok(f.set_real(GAIN, 4.0));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert_eq!(f.get_real(Y), 4.5);
    assert_eq!(f.set_real(GAIN, 5.0), Status::Error);
    let fields: [(&str, &dyn std::fmt::Display); 4] = [
        ("name", &"gain"),
        ("causality", &"parameter"),
        ("variability", &"fixed"),
        ("state", &"StepComplete"),
    ];
    assert!(f.last_error().contains(&expected("cannot_be_set", &fields)));
    // Inputs and tunable parameters: any time after instantiation.
    let f = Fmu::running();
    f.ok(f.set_real(X, 2.0));
    f.ok(f.set_real(OFFSET, 1.0));
    f.ok(f.step(0.0, 0.1));
    f.ok(f.set_real(X, 3.0));
    assert_eq!(f.get_real(Y), 7.0);
}

#[test]
fn a_parameter_set_after_an_early_read_rebuilds_the_model() {
    let f = Fmu::new(true);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    assert_eq!(f.get_real(Y), 2.5);
    f.ok(f.set_real(GAIN, 10.0));
    assert_eq!(f.get_real(Y), 10.5);
}

#[test]
fn non_finite_and_out_of_range_reals_are_rejected_by_name() {
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let f = Fmu::running();
        assert_eq!(f.set_real(X, bad), Status::Error);
        assert!(f.last_error().contains("`x` = "), "{}", f.last_error());
        assert!(f.last_error().contains("must be a finite number"));
    }
    // Regression: a non-finite value of a variable with a declared range
    // names that range too, not only what is wrong.
    let f = Fmu::new(true);
    assert_eq!(f.set_real(GAIN, f64::NAN), Status::Error);
    assert!(
        f.last_error()
            .contains("`gain` = NaN: must be a finite number in the allowed range [0, inf]"),
        "{}",
        f.last_error()
    );
    let f = Fmu::new(true);
    assert_eq!(f.set_real(GAIN, -1.0), Status::Error);
    assert!(
        f.last_error()
            .contains("`gain` = -1: outside the allowed range [0, inf]"),
        "{}",
        f.last_error()
    );
    // Atomic: nothing was set.
    let vrs = [X, OFFSET];
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_real::<M>(f.c, vrs.as_ptr(), 2, [5.0, f64::NAN].as_ptr()) },
        Status::Error
    );
    let mut x = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_real::<M>(f.c, &X, 1, &mut x) });
    assert_eq!(x, 1.0);
}

#[test]
fn model_validation_errors_are_logged_verbatim() {
    let f = Fmu::new(true);
    f.ok(f.set_real(GAIN, 0.0));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { exit_initialization_mode::<M>(f.c) }, Status::Error);
    let texts: Vec<String> = f.messages().into_iter().map(|m| m.text).collect();
    assert!(
        texts.contains(&"invalid value 0 for `gain`: allowed 0 < gain < inf".to_string()),
        "{texts:?}"
    );
    assert_eq!(f.state(), MachineState::Error);
}

#[test]
fn enumerations_are_integers_restricted_to_their_items() {
    let f = Fmu::new(true);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    assert_eq!(f.get_integer(MODE_VR), 1);
    f.ok(f.set_integer(MODE_VR, 2));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert_eq!(f.get_integer(MODE_VR), 2);
    assert_eq!(f.get_real(Y), 1.0);
    let f = Fmu::new(true);
    assert_eq!(f.set_integer(MODE_VR, 3), Status::Error);
    assert!(
        f.last_error().contains(&expected(
            "not_an_item",
            &[
                ("name", &"mode"),
                ("value", &3),
                ("type", &"mode"),
                ("items", &"1 = add, 2 = multiply")
            ]
        )),
        "{}",
        f.last_error()
    );
}

#[test]
fn strings_are_copied_and_stay_valid_until_the_next_call() {
    let f = Fmu::new(true);
    let text = CString::new("a label, then changed").unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_string::<M>(f.c, &LABEL, 1, [text.as_ptr()].as_ptr()) });
    drop(text);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    let mut out = [ptr::null(); 2];
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_string::<M>(f.c, [LABEL, LABEL].as_ptr(), 2, out.as_mut_ptr()) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let read = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string();
    assert_eq!(read(out[0]), "a label, then changed");
    assert_eq!(read(out[1]), "a label, then changed");
    f.ok(f.set_real(X, 2.0));
    assert_eq!(
        read(out[0]),
        "a label, then changed",
        "valid until the next fmi2GetString"
    );
}

#[test]
fn fmu_states_round_trip_bit_identically() {
    let f = Fmu::running();
    f.ok(f.set_real(X, 0.7));
    for n in 0..5 {
        f.ok(f.step(f64::from(n) * 0.1, 0.1));
    }
    let mut saved = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_fmu_state::<M>(f.c, &mut saved) });
    let run = |f: &Fmu| -> Vec<u64> {
        let mut out = Vec::new();
        let mut t = 0.0;
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { get_real_status::<M>(f.c, fmi2LastSuccessfulTime, &mut t) });
        for n in 0..7 {
            f.ok(f.set_real(X, 0.3 * f64::from(n)));
            f.ok(f.step(t, 0.05));
            t += 0.05;
            out.push(f.get_real(AREA).to_bits());
        }
        out
    };
    let first = run(&f);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_fmu_state::<M>(f.c, saved) });
    assert_eq!(f.get_integer(STEPS), 5);
    assert_eq!(run(&f), first, "replay after fmi2SetFMUstate");

    // Serialize, deserialize into a fresh instance: the same again.
    let mut size = 0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { serialized_fmu_state_size::<M>(f.c, saved, &mut size) });
    let mut bytes = vec![0 as c_char; size];
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { serialize_fmu_state::<M>(f.c, saved, bytes.as_mut_ptr(), size - 1) },
        Status::Error
    );
    let f = Fmu::running();
    let other = Fmu::running();
    let mut saved = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_fmu_state::<M>(f.c, &mut saved) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { serialize_fmu_state::<M>(f.c, saved, bytes.as_mut_ptr(), size) });
    let mut restored = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    other.ok(unsafe { deserialize_fmu_state::<M>(other.c, bytes.as_ptr(), size, &mut restored) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    other.ok(unsafe { set_fmu_state::<M>(other.c, restored) });
    assert_eq!(run(&other), run(&f));
    // Deserializing into an existing state overwrites it.
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    other.ok(unsafe { deserialize_fmu_state::<M>(other.c, bytes.as_ptr(), size, &mut restored) });
    // In-place fmi2GetFMUstate into an existing state.
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    other.ok(unsafe { get_fmu_state::<M>(other.c, &mut restored) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    other.ok(unsafe { free_fmu_state::<M>(other.c, &mut restored) });
    assert!(restored.is_null());
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { free_fmu_state::<M>(f.c, &mut saved) });
}

#[test]
fn serialized_states_keep_everything() {
    // Through the safe API, which the C functions wrap.
    let mut inst = Instance::<M>::new(INFO.guid(), Logger::silent()).unwrap();
    assert_eq!(inst.enter_initialization_mode(), Status::OK);
    assert_eq!(inst.exit_initialization_mode(), Status::OK);
    assert_eq!(inst.set_real(&[X], &[0.9]), Status::OK);
    assert_eq!(inst.do_step(0.0, 0.5), Status::OK);
    let state = inst.get_fmu_state().unwrap();
    let bytes = state.to_bytes();
    let back = FmuState::<M>::from_bytes(&bytes, &Logger::silent()).unwrap();
    assert_eq!(back.to_bytes(), bytes);
    assert_eq!(back.machine_state(), MachineState::StepComplete);
    assert_eq!(back.time(), 0.5);
    let mut other = Instance::<M>::new(INFO.guid(), Logger::silent()).unwrap();
    assert_eq!(other.set_fmu_state(&back), Status::OK);
    assert_eq!(other.values(), inst.values());
    assert_eq!(other.model(), inst.model());
    assert_eq!(other.time(), 0.5);
}

#[test]
fn foreign_or_corrupt_serialized_states_are_rejected() {
    let f = Fmu::running();
    let mut s = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_fmu_state::<M>(f.c, &mut s) });
    let mut size = 0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { serialized_fmu_state_size::<M>(f.c, s, &mut size) });
    let mut bytes = vec![0 as c_char; size];
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { serialize_fmu_state::<M>(f.c, s, bytes.as_mut_ptr(), size) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { free_fmu_state::<M>(f.c, &mut s) });
    let cases: Vec<(Vec<c_char>, &str)> = vec![
        (bytes[..size - 3].to_vec(), "payload bytes"),
        (
            b"definitely not a state"
                .iter()
                .map(|&b| b as c_char)
                .collect(),
            "magic",
        ),
        (
            {
                let mut b = bytes.clone();
                let last = b.len() - 1;
                b[last] ^= 0x10;
                b
            },
            "checksum",
        ),
        (
            {
                let mut b = bytes.clone();
                b[14] ^= 0x01; // inside the GUID
                b
            },
            "GUID",
        ),
    ];
    for (bad, expected) in cases {
        let g = Fmu::running();
        let mut out = ptr::null_mut();
        assert_eq!(
            // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
            unsafe { deserialize_fmu_state::<M>(g.c, bad.as_ptr(), bad.len(), &mut out) },
            Status::Error
        );
        assert!(out.is_null());
        assert!(
            g.last_error().contains(expected),
            "{expected}: {}",
            g.last_error()
        );
    }
}

#[test]
fn reset_restores_the_start_values() {
    let f = Fmu::running();
    f.ok(f.set_real(X, 5.0));
    f.ok(f.step(0.0, 0.1));
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { reset::<M>(f.c) });
    assert_eq!(f.state(), MachineState::Instantiated);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    assert_eq!(f.get_real(X), 1.0);
    assert_eq!(f.get_integer(STEPS), 0);
    assert_eq!(f.get_real(AREA), 0.0);
}

#[test]
fn logging_honours_the_categories() {
    // Off at instantiation: no events, but an error still comes with its
    // reason.
    let f = Fmu::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert!(f.messages().is_empty(), "{:#?}", f.messages());
    assert_eq!(f.set_real(Y, 0.0), Status::Error);
    let messages = f.messages();
    assert_eq!(messages.len(), 1, "{messages:#?}");
    assert_eq!(messages[0].category, "logStatusError");
    assert_eq!(messages[0].status, Status::Error);
    // Events on as well: the events, and the warning of a step from another
    // time.
    let f = Fmu::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_debug_logging::<M>(f.c, fmi2True, 1, [c"logEvents".as_ptr()].as_ptr()) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    f.ok(f.step(0.0, 0.1));
    assert_eq!(f.step(5.0, 0.1), Status::Warning);
    let categories: Vec<String> = f.messages().into_iter().map(|m| m.category).collect();
    assert_eq!(
        categories,
        ["logEvents", "logEvents", "logStatusWarning", "logEvents"],
        "{:#?}",
        f.messages()
    );
    assert_eq!(f.set_real(Y, 0.0), Status::Error);
    assert_eq!(f.messages().last().unwrap().category, "logStatusError");
    // All on, then all off again.
    let f = Fmu::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_debug_logging::<M>(f.c, fmi2True, 0, ptr::null()) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert_eq!(f.messages().len(), 1);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_debug_logging::<M>(f.c, fmi2False, 0, ptr::null()) });
    f.ok(f.step(0.0, 0.1));
    assert_eq!(f.messages().len(), 1);
    // Only warnings: logStatusWarning.
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_debug_logging::<M>(f.c, fmi2False, 0, ptr::null()) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe {
        set_debug_logging::<M>(f.c, fmi2True, 1, [c"logStatusWarning".as_ptr()].as_ptr())
    });
    f.clear();
    assert_eq!(f.step(1.0, 0.1), Status::Warning);
    assert_eq!(f.messages().len(), 1);
    assert_eq!(f.messages()[0].category, "logStatusWarning");
    // Unknown categories: a warning naming them.
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_debug_logging::<M>(f.c, fmi2True, 1, [c"logNonsense".as_ptr()].as_ptr()) },
        Status::Warning
    );
    assert!(f.messages().last().unwrap().text.contains("logNonsense"));
    assert_eq!(f.state(), MachineState::StepComplete);
}

#[test]
fn a_panicking_model_gives_fatal_not_an_abort() {
    let f = Fmu::new(true);
    let on = fmi2True;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_boolean::<M>(f.c, &EXPLODE, 1, &on) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exit_initialization_mode::<M>(f.c) });
    assert_eq!(f.step(0.0, 0.1), Status::Fatal);
    let last = f.messages().pop().unwrap();
    assert_eq!(last.status, Status::Fatal);
    assert_eq!(last.category, "logStatusFatal");
    assert!(
        last.text.contains("fmi2DoStep: panic in the FMU") && last.text.contains("boom"),
        "{}",
        last.text
    );
    assert_eq!(f.state(), MachineState::Fatal);
    assert_eq!(f.step(0.1, 0.1), Status::Error);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { reset::<M>(f.c) }, Status::Error);
    assert_eq!(f.state(), MachineState::Fatal);
}

#[test]
fn unsupported_features_are_errors_with_a_reason() {
    let f = Fmu::running();
    let mut dv = 0.0;
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi2GetDirectionalDerivative(f.c, &Y, 1, &X, 1, &1.0, &mut dv) },
        Status::Error
    );
    assert!(f.last_error().contains("providesDirectionalDerivative"));
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi2SetRealInputDerivatives(f.c, &X, 1, &1, &1.0) },
        Status::Error
    );
    assert!(f.last_error().contains("canInterpolateInputs"));
    let f = Fmu::running();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi2GetRealOutputDerivatives(f.c, &Y, 1, &1, &mut dv) },
        Status::Error
    );
    assert!(f.last_error().contains("maxOutputDerivativeOrder"));
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { exported::fmi2CancelStep(f.c) }, Status::Error);
    assert!(f.last_error().contains("canRunAsynchronuously"));
}

#[test]
fn status_queries() {
    let f = Fmu::running();
    let mut status = Status::Pending;
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_status::<M>(f.c, fmi2DoStepStatus, &mut status) },
        Status::Discard
    );
    let mut terminated = 1;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_boolean_status::<M>(f.c, fmi2Terminated, &mut terminated) });
    assert_eq!(terminated, fmi2False);
    let mut i = 0;
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_integer_status::<M>(f.c, fmi2DoStepStatus, &mut i) },
        Status::Discard
    );
    let mut s = ptr::null();
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_string_status::<M>(f.c, fmi2PendingStatus, &mut s) },
        Status::Discard
    );
    assert_eq!(f.state(), MachineState::StepComplete);
}

#[test]
fn many_instances_on_many_threads_agree_bit_for_bit() {
    fn trajectory() -> Vec<u64> {
        let f = Fmu::running();
        let mut out = Vec::new();
        for n in 0..200 {
            f.ok(f.set_real(X, (f64::from(n) * 0.37).sin()));
            f.ok(f.step(f64::from(n) * 0.01, 0.01));
            out.push(f.get_real(AREA).to_bits());
        }
        out
    }
    let alone = trajectory();
    let threads: Vec<_> = (0..8).map(|_| std::thread::spawn(trajectory)).collect();
    for t in threads {
        assert_eq!(t.join().unwrap(), alone);
    }
}

#[test]
fn a_handle_or_state_of_another_model_is_refused_not_misread() {
    // Regression: the handles had Rust's default layout (the tag at a
    // model-dependent offset) and one tag for every model, so a pointer of
    // another FMU built from this layer was read, and freed, as one's own.
    type P = OtherModel;
    let f = Fmu::running();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { do_step::<P>(f.c, 0.0, 0.1, 0) }, Status::Error);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { reset::<P>(f.c) }, Status::Error);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { free_instance::<P>(f.c) }; // refused: must not free it
    f.ok(f.step(0.0, 0.1));
    let guid = CString::new(P::info().guid()).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let p = unsafe {
        instantiate::<P>(
            c"other".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            0,
            0,
        )
    };
    assert!(!p.is_null());
    let mut s: fmi2FMUstate = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_fmu_state::<M>(f.c, &mut s) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { set_fmu_state::<P>(p, s) }, Status::Error);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { free_fmu_state::<P>(p, &mut s) }, Status::Error);
    assert!(!s.is_null(), "the foreign state was not freed");
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { free_fmu_state::<M>(f.c, &mut s) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { free_instance::<P>(p) };
}

#[test]
fn enumeration_values_at_the_ends_of_i32_are_refused_not_overflowed() {
    // Regression: `item(i32::MIN)` computed `i32::MIN - 1`.
    assert!(MODE.item(i32::MIN).is_none());
    assert!(MODE.item(i32::MAX).is_none());
    assert!(MODE.item(0).is_none());
    assert_eq!(MODE.item(1).unwrap().name, "add");
    let f = Fmu::running();
    assert_eq!(f.set_integer(MODE_VR, i32::MIN), Status::Error);
    assert_eq!(f.state(), MachineState::Error);
}
