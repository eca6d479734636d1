//! Tests of the FMI 3.0 front through its C ABI, on the test model of the
//! 2.0 tests ([`crate::tests`]): the standard's rules, and the 2.0 front as
//! the reference for everything the two standards share.

use std::ffi::{CStr, CString, c_char, c_void};
use std::ptr;
use std::sync::Mutex;

use super::ffi::*;
use super::types::*;
use super::{FUNCTIONS, Fmi3};
use crate::fmi2::ffi as fmi2;
use crate::fmi2::tests::exported as fmi2x;
use crate::fmi2::tests::{
    AREA, EXPLODE, GAIN, INFO, LABEL, MODE_VR, POSITIVE, STEPS, TestModel, X, Y, expected,
};
use crate::fmi2::types::{fmi2CoSimulation, fmi2False, fmi2True};
use crate::{MachineState, Status};

type M = TestModel;

mod exported {
    crate::export_fmi3!(crate::fmi2::tests::TestModel);
}

#[derive(Debug, Clone, PartialEq)]
struct Message {
    status: Status,
    category: String,
    text: String,
}

type Log = Mutex<Vec<Message>>;

/// The `fmi3LogMessageCallback` of the tests.
unsafe extern "C" fn record(
    env: fmi3InstanceEnvironment,
    status: Status,
    category: fmi3String,
    message: fmi3String,
) {
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let log = unsafe { &*(env as *const Log) };
    log.lock().unwrap().push(Message {
        status,
        category: s(category),
        text: s(message),
    });
}

/// One FMI 3.0 instance with its log.
struct Fmu3 {
    c: fmi3Instance,
    log: Box<Log>,
}

fn instantiate(token: &str, logging_on: bool, event_mode: bool, log: &Log) -> fmi3Instance {
    let token = CString::new(token).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe {
        instantiate_co_simulation::<M>(
            c"test instance".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            fmi3False,
            u8::from(logging_on),
            u8::from(event_mode),
            fmi3False,
            ptr::null(),
            0,
            log as *const Log as *mut c_void,
            Some(record),
            None,
        )
    }
}

impl Fmu3 {
    fn new(logging_on: bool) -> Self {
        let log: Box<Log> = Box::default();
        let c = instantiate(INFO.guid(), logging_on, false, &log);
        assert!(!c.is_null(), "{:#?}", log.lock().unwrap());
        Self { c, log }
    }

    /// Initialised with the start values, from `start`.
    fn running(start: f64) -> Self {
        let f = Self::new(true);
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, start, fmi3False, 0.0) });
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { exported::fmi3ExitInitializationMode(f.c) });
        f
    }

    fn ok(&self, s: Status) {
        assert_eq!(s, Status::OK, "log: {:#?}", self.messages());
    }

    fn messages(&self) -> Vec<Message> {
        self.log.lock().unwrap().clone()
    }

    fn last_error(&self) -> String {
        self.messages()
            .iter()
            .rev()
            .find(|m| m.status >= Status::Error)
            .map(|m| m.text.clone())
            .unwrap_or_default()
    }

    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut out = vec![f64::NAN; vrs.len()];
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        self.ok(unsafe {
            get_float64::<M>(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr(), out.len())
        });
        out
    }

    fn set(&self, vr: u32, x: f64) -> Status {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { set_float64::<M>(self.c, &vr, 1, &x, 1) }
    }

    /// `fmi3DoStep`, returning the status and the four output arguments.
    fn step(&self, t: f64, h: f64) -> (Status, [u8; 3], f64) {
        let mut flags = [7u8; 3];
        let mut last = f64::NAN;
        let [a, b, c] = &mut flags;
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        let s = unsafe { do_step::<M>(self.c, t, h, fmi3True, a, b, c, &mut last) };
        (s, flags, last)
    }

    fn state(&self) -> MachineState {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { crate::front::machine_state::<M, Fmi3>(self.c) }.expect("a live instance")
    }
}

impl Drop for Fmu3 {
    fn drop(&mut self) {
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi3FreeInstance(self.c) };
    }
}

#[test]
fn the_header_is_exported_once_each() {
    // fmi3Functions.h declares 75 functions.
    assert_eq!(FUNCTIONS.len(), 75);
    let mut names = FUNCTIONS.to_vec();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), FUNCTIONS.len());
    assert!(names.iter().all(|n| n.starts_with("fmi3")));
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { CStr::from_ptr(exported::fmi3GetVersion()) },
        c"3.0"
    );
}

#[test]
fn instantiation_checks_the_token_event_mode_and_name() {
    let log = Log::default();
    assert!(instantiate("{wrong}", true, false, &log).is_null());
    let text = log.lock().unwrap().pop().unwrap().text;
    assert!(
        text.contains(&expected(
            "token_mismatch",
            &[
                ("call", &"fmi3InstantiateCoSimulation"),
                ("token", &"instantiationToken"),
                ("given", &"{wrong}"),
                ("expected", &INFO.guid()),
            ]
        )),
        "{text}"
    );
    assert!(instantiate(INFO.guid(), true, true, &log).is_null());
    let text = log.lock().unwrap().pop().unwrap().text;
    assert!(
        text.contains("eventModeUsed = true") && text.contains("hasEventMode"),
        "{text}"
    );
    let token = CString::new(INFO.guid()).unwrap();
    let env = &log as *const Log as *mut c_void;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let c = unsafe {
        instantiate_co_simulation::<M>(
            ptr::null(),
            token.as_ptr(),
            ptr::null(),
            0,
            1,
            0,
            0,
            ptr::null(),
            0,
            env,
            Some(record),
            None,
        )
    };
    assert!(c.is_null());
    assert!(
        log.lock()
            .unwrap()
            .pop()
            .unwrap()
            .text
            .contains("instanceName is NULL")
    );
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let me = unsafe {
        exported::fmi3InstantiateModelExchange(
            c"me".as_ptr(),
            token.as_ptr(),
            ptr::null(),
            0,
            1,
            env,
            Some(record),
        )
    };
    assert!(me.is_null());
    let text = log.lock().unwrap().pop().unwrap().text;
    assert!(
        text.contains("fmi3InstantiateModelExchange: TestModel is a Co-Simulation FMU only"),
        "{text}"
    );
}

#[test]
fn the_standard_sequence_runs_in_step_mode_with_the_experiment_of_enter_initialization_mode() {
    let f = Fmu3::new(true);
    let (s, ..) = f.step(0.0, 0.1);
    assert_eq!(s, Status::Error);
    assert!(
        f.last_error().contains(&expected(
            "not_allowed",
            &[("call", &"fmi3DoStep"), ("state", &"Instantiated")]
        )),
        "{}",
        f.last_error()
    );
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { exported::fmi3Reset(f.c) };
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3True, 1e-6, 2.0, fmi3True, 2.5) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3ExitInitializationMode(f.c) });
    assert_eq!(f.state(), MachineState::StepComplete);
    let time = INFO.time_vr();
    assert_eq!(f.get(&[time]), [2.0]);
    let (s, flags, last) = f.step(2.0, 0.25);
    assert_eq!((s, flags, last), (Status::OK, [0, 0, 0], 2.25));
    assert_eq!(f.get(&[time, Y, time]), [2.25, 2.5, 2.25]);
    // FMI 2.0 and 3.0 alike: no step past a defined stopTime.
    let (s, _, last) = f.step(2.25, 0.5);
    assert_eq!((s, last), (Status::Error, 2.25));
    assert!(
        f.last_error()
            .contains("fmi3DoStep: a step from 2.25 by 0.5 goes past stopTime = 2.5")
    );
}

#[test]
fn a_bad_experiment_is_an_error_of_enter_initialization_mode() {
    let f = Fmu3::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = unsafe { enter_initialization_mode::<M>(f.c, fmi3True, 0.0, 0.0, fmi3False, 0.0) };
    assert_eq!(s, Status::Error);
    assert!(f.last_error().contains(&expected(
        "tolerance",
        &[("call", &"fmi3EnterInitializationMode"), ("tolerance", &0)]
    )));
    assert_eq!(f.state(), MachineState::Error);
}

/// Drives the test model through the 2.0 ABI (no logger) and returns y,
/// area and steps at every communication point.
fn run_fmi2(inputs: &[f64], h: f64) -> Vec<(f64, f64, i32)> {
    let guid = CString::new(INFO.guid()).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let c = unsafe {
        fmi2::instantiate::<M>(
            c"two".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            fmi2False,
            fmi2False,
        )
    };
    let mut out = Vec::new();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe {
        assert_eq!(
            fmi2::setup_experiment::<M>(c, fmi2False, 0.0, 0.0, fmi2False, 0.0),
            Status::OK
        );
        assert_eq!(fmi2::enter_initialization_mode::<M>(c), Status::OK);
        assert_eq!(fmi2::set_integer::<M>(c, &MODE_VR, 1, &2), Status::OK);
        assert_eq!(fmi2x::fmi2ExitInitializationMode(c), Status::OK);
        for (k, x) in inputs.iter().enumerate() {
            assert_eq!(fmi2::set_real::<M>(c, &X, 1, x), Status::OK);
            let (mut ya, mut n) = ([0.0; 2], 0);
            assert_eq!(
                fmi2::get_real::<M>(c, [Y, AREA].as_ptr(), 2, ya.as_mut_ptr()),
                Status::OK
            );
            assert_eq!(fmi2::get_integer::<M>(c, &STEPS, 1, &mut n), Status::OK);
            out.push((ya[0], ya[1], n));
            assert_eq!(fmi2::do_step::<M>(c, k as f64 * h, h, fmi2True), Status::OK);
        }
        fmi2x::fmi2FreeInstance(c);
    }
    out
}

#[test]
fn the_3_0_front_gives_the_2_0_trajectory_bit_for_bit() {
    let h = 0.01;
    let inputs: Vec<f64> = (0..300).map(|k| (k as f64 * 0.37).sin() * 3.0).collect();
    let f = Fmu3::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, 0.0, fmi3False, 0.0) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_int64::<M>(f.c, &MODE_VR, 1, &2, 1) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3ExitInitializationMode(f.c) });
    let mut three = Vec::new();
    for (k, &x) in inputs.iter().enumerate() {
        f.ok(f.set(X, x));
        let ya = f.get(&[Y, AREA]);
        let mut n = 0;
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { get_int32::<M>(f.c, &STEPS, 1, &mut n, 1) });
        three.push((ya[0], ya[1], n));
        assert_eq!(f.step(k as f64 * h, h).0, Status::OK);
    }
    let two = run_fmi2(&inputs, h);
    assert_eq!(three.len(), two.len());
    for (a, b) in three.iter().zip(&two) {
        assert_eq!(
            (a.0.to_bits(), a.1.to_bits(), a.2),
            (b.0.to_bits(), b.1.to_bits(), b.2)
        );
    }
}

#[test]
fn enumerations_are_int64_and_int32_reaches_integers_only() {
    let f = Fmu3::new(false);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, 0.0, fmi3False, 0.0) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = unsafe { set_int32::<M>(f.c, &MODE_VR, 1, &2, 1) };
    assert_eq!(s, Status::Error);
    assert!(
        f.last_error().contains("fmi3SetInt32: variable `mode` (value reference 2) is Enumeration: fmi3SetInt32 cannot reach it, use fmi3GetInt64/fmi3SetInt64"),
        "{}",
        f.last_error()
    );
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe { exported::fmi3Reset(f.c) };
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, 0.0, fmi3False, 0.0) });
    for bad in [0i64, 3, i64::from(i32::MAX) + 1, i64::MIN] {
        assert_eq!(
            // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
            unsafe { set_int64::<M>(f.c, &MODE_VR, 1, &bad, 1) },
            Status::Error
        );
        assert!(
            f.last_error().contains(&expected(
                "not_an_item",
                &[
                    ("call", &"fmi3SetInt64"),
                    ("name", &"mode"),
                    ("value", &bad),
                    ("type", &"mode"),
                    ("items", &"1 = add, 2 = multiply")
                ]
            )),
            "{}",
            f.last_error()
        );
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi3Reset(f.c) };
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, 0.0, fmi3False, 0.0) });
    }
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_int64::<M>(f.c, &MODE_VR, 1, &2, 1) });
    let mut mode = 0i64;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_int64::<M>(f.c, &MODE_VR, 1, &mut mode, 1) });
    assert_eq!(mode, 2);
    let mut n = 0i64;
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_int64::<M>(f.c, &STEPS, 1, &mut n, 1) },
        Status::Error
    );
    assert!(
        f.last_error()
            .contains("`steps` (value reference 8) is Int32: fmi3GetInt64 cannot reach it")
    );
}

#[test]
fn types_lengths_and_the_independent_variable_are_checked_by_name() {
    let f = Fmu3::running(0.0);
    let mut out = [0.0; 3];
    let vrs = [Y, AREA];
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_float64::<M>(f.c, vrs.as_ptr(), 2, out.as_mut_ptr(), 3) },
        Status::Error
    );
    assert!(
        f.last_error().contains(
            "nValues = 3 but nValueReferences = 2: every variable of TestModel is a scalar"
        )
    );
    let f = Fmu3::running(0.0);
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { get_float64::<M>(f.c, ptr::null(), 2, out.as_mut_ptr(), 2) },
        Status::Error
    );
    assert!(f.last_error().contains(&expected(
        "null_array",
        &[
            ("call", &"fmi3GetFloat64"),
            ("array", &"valueReferences"),
            ("n", &2)
        ]
    )));
    let f = Fmu3::running(0.0);
    let time = INFO.time_vr();
    assert_eq!(f.set(time, 1.0), Status::Error);
    assert!(f.last_error().contains(&expected(
        "independent_variable",
        &[("call", &"fmi3SetFloat64"), ("vr", &time)]
    )));
    let f = Fmu3::running(0.0);
    assert_eq!(f.set(STEPS, 1.0), Status::Error);
    assert!(f.last_error().contains("fmi3SetFloat64: variable `steps` (value reference 8) is Int32: fmi3SetFloat64 cannot reach it, use fmi3GetInt32/fmi3SetInt32"));
    let f = Fmu3::running(0.0);
    assert_eq!(f.set(GAIN, 3.0), Status::Error);
    let fields: [(&str, &dyn std::fmt::Display); 4] = [
        ("name", &"gain"),
        ("causality", &"parameter"),
        ("variability", &"fixed"),
        ("state", &"StepMode"),
    ];
    assert!(f.last_error().contains(&expected("cannot_be_set", &fields)));
    let f = Fmu3::running(0.0);
    assert_eq!(f.set(X, f64::NAN), Status::Error);
    assert!(
        f.last_error()
            .contains("fmi3SetFloat64: `x` = NaN: must be a finite number")
    );
}

#[test]
fn booleans_are_bytes_and_strings_are_copied() {
    let f = Fmu3::running(0.0);
    f.ok(f.set(X, 1.0));
    let mut positive = 9u8;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_boolean::<M>(f.c, &POSITIVE, 1, &mut positive, 1) });
    assert_eq!(positive, fmi3True);
    let f = Fmu3::new(false);
    let label = CString::new("changed").unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_string::<M>(f.c, &LABEL, 1, &label.as_ptr(), 1) });
    drop(label);
    let mut out: fmi3String = ptr::null();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { enter_initialization_mode::<M>(f.c, fmi3False, 0.0, 0.0, fmi3False, 0.0) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { get_string::<M>(f.c, &LABEL, 1, &mut out, 1) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { CStr::from_ptr(out) }, c"changed");
    // Any non-zero byte is true (a C bool from a careless importer).
    let two = 2u8;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_boolean::<M>(f.c, &EXPLODE, 1, &two, 1) });
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3ExitInitializationMode(f.c) });
    assert_eq!(f.step(0.0, 0.1).0, Status::Fatal);
    assert!(
        f.last_error().contains("fmi3DoStep: panic in the FMU") && f.last_error().contains("boom")
    );
    assert_eq!(f.state(), MachineState::Fatal);
}

#[test]
fn serialized_states_move_between_the_fronts() {
    let f = Fmu3::running(0.0);
    for k in 0..10 {
        f.ok(f.set(X, k as f64));
        assert_eq!(f.step(k as f64 * 0.1, 0.1).0, Status::OK);
    }
    let mut state: fmi3FMUState = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3GetFMUState(f.c, &mut state) });
    let mut size = 0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3SerializedFMUStateSize(f.c, state, &mut size) });
    let mut bytes = vec![0u8; size];
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3SerializeFMUState(f.c, state, bytes.as_mut_ptr(), size) });
    // A 2.0 instance takes the state and continues as the 3.0 one does.
    let guid = CString::new(INFO.guid()).unwrap();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let two = unsafe {
        fmi2::instantiate::<M>(
            c"two".as_ptr(),
            fmi2CoSimulation,
            guid.as_ptr(),
            ptr::null(),
            ptr::null(),
            fmi2False,
            fmi2False,
        )
    };
    let mut restored: *mut c_void = ptr::null_mut();
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe {
        assert_eq!(
            fmi2::deserialize_fmu_state::<M>(two, bytes.as_ptr().cast(), size, &mut restored),
            Status::OK
        );
        assert_eq!(fmi2x::fmi2SetFMUstate(two, restored), Status::OK);
        assert_eq!(fmi2::do_step::<M>(two, 1.0, 0.1, fmi2True), Status::OK);
    }
    assert_eq!(f.step(1.0, 0.1).0, Status::OK);
    let mut area = 0.0;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    unsafe {
        assert_eq!(fmi2::get_real::<M>(two, &AREA, 1, &mut area), Status::OK);
        fmi2x::fmi2FreeFMUstate(two, &mut restored);
        fmi2x::fmi2FreeInstance(two);
    }
    assert_eq!(f.get(&[AREA])[0].to_bits(), area.to_bits());
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { exported::fmi3FreeFMUState(f.c, &mut state) });
    assert!(state.is_null());
}

#[test]
fn unsupported_functions_are_errors_with_the_reason() {
    let f = Fmu3::running(0.0);
    let mut x = 0f32;
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = unsafe { exported::fmi3GetFloat32(f.c, &Y, 1, &mut x, 1) };
    assert_eq!(s, Status::Error);
    assert!(
        f.last_error().contains(&expected(
            "not_supported",
            &[
                ("call", &"fmi3GetFloat32"),
                ("feature", &"Float32 variables are")
            ]
        )),
        "{}",
        f.last_error()
    );
    assert_eq!(f.state(), MachineState::Error);
    let f = Fmu3::running(0.0);
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    assert_eq!(unsafe { exported::fmi3EnterEventMode(f.c) }, Status::Error);
    assert!(f.last_error().contains(&expected(
        "not_supported",
        &[
            ("call", &"fmi3EnterEventMode"),
            ("feature", &"event mode (hasEventMode=\"false\") is")
        ]
    )));
    assert_eq!(
        // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
        unsafe { exported::fmi3SetTime(ptr::null_mut(), 0.0) },
        Status::Error
    );
}

#[test]
fn the_logger_gets_category_and_message_and_set_debug_logging_is_honoured() {
    let f = Fmu3::running(0.0);
    let events: Vec<Message> = f
        .messages()
        .into_iter()
        .filter(|m| m.category == "logEvents")
        .collect();
    assert!(
        events
            .iter()
            .any(|m| m.text == "initialised" && m.status == Status::OK),
        "{events:#?}"
    );
    let off = [c"logEvents".as_ptr(), c"logAll".as_ptr()];
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    f.ok(unsafe { set_debug_logging::<M>(f.c, fmi3False, 2, off.as_ptr()) });
    let before = f.messages().len();
    assert_eq!(f.step(0.0, 0.1).0, Status::OK);
    assert_eq!(f.messages().len(), before, "logEvents and logAll are off");
    // SAFETY: what an importer may pass: a live instance of the test (or null, or another model's, whose check reads only the 8-byte tag), arrays of the lengths given, NUL-terminated strings.
    let s = unsafe { set_debug_logging::<M>(f.c, fmi3True, 1, &c"logNothing".as_ptr()) };
    assert_eq!(s, Status::Warning);
    let last = f.messages().pop().unwrap();
    assert_eq!(
        (last.status, last.category.as_str()),
        (Status::Warning, "logStatusWarning")
    );
    assert!(
        last.text
            .starts_with("fmi3SetDebugLogging: unknown log category logNothing")
    );
}
