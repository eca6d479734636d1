//! Misuse of the FMI API through the C functions of the shipped libraries:
//! calls out of state order, unknown value references, null arrays, bad
//! step sizes, bad instantiation arguments, foreign pointers and bytes.
//! Each must give an error status (or be a documented no-op), log a message
//! that says what was wrong, and never crash.

use std::ffi::{CString, c_int};
use std::ptr;

use fmi_runtime::fmi2::types::{
    fmi2DoStepStatus, fmi2FMUstate, fmi2LastSuccessfulTime, fmi2PendingStatus, fmi2String,
    fmi2Terminated,
};
use fmi_schema::VarType;
use reliability::oracle::{Func, State};
use reliability::{Fmu, Instantiation, Kind, Status, Val, expected, status};

/// A raw call on an instance.
type RawCall = fn(&Fmu) -> c_int;
/// A call with a value reference.
type VrCall = fn(&Fmu, u32) -> Status;

/// A fresh instance in state `s`.
fn in_state(kind: Kind, s: State) -> Fmu {
    match s {
        State::Instantiated => Fmu::new(kind),
        State::InitializationMode => Fmu::in_init(kind),
        State::StepComplete => {
            let f = Fmu::running(kind);
            f.ok(f.step(0.0, 1e-3), "fmi2DoStep");
            f
        }
        State::Terminated => {
            let f = Fmu::running(kind);
            f.ok(f.terminate(), "fmi2Terminate");
            f
        }
        State::Error => {
            let f = Fmu::running(kind);
            assert_eq!(f.step(0.0, -1.0), Status::Error);
            f
        }
    }
}

/// The FMU's own machine state as the oracle's.
fn probed(f: &Fmu) -> State {
    match f.probe_state() {
        Some(0) => State::Instantiated,
        Some(1) => State::InitializationMode,
        Some(2) => State::StepComplete,
        Some(3) => State::Terminated,
        Some(4) => State::Error,
        other => panic!("{}: unexpected machine state {other:?}", f.kind.name()),
    }
}

/// The first variable of `kind` matching `pred`, as (vr, name).
fn first(kind: Kind, pred: impl Fn(&fmi_schema::Variable) -> bool) -> (u32, &'static str) {
    let info = kind.info();
    let i = info
        .variables
        .iter()
        .position(pred)
        .expect("such a variable");
    (i as u32, info.variables[i].name)
}

/// What a valid call of `func` touches: the variable it sets (if any).
fn target(kind: Kind, func: Func) -> Option<&'static fmi_schema::Variable> {
    use fmi_schema::Causality::*;
    let info = kind.info();
    let pick = |pred: &dyn Fn(&fmi_schema::Variable) -> bool| {
        info.variables.iter().find(|v| pred(v)).expect("a variable")
    };
    match func {
        Func::SetReal => Some(pick(&|v| {
            v.causality == Input && matches!(v.ty, VarType::Real { .. })
        })),
        Func::SetInteger => Some(pick(&|v| v.name == "seed")),
        Func::SetString => Some(pick(&|v| v.name == "density_samples")),
        _ => None,
    }
}

/// Calls `func` on `f` with valid arguments; returns the status.
fn call(f: &Fmu, func: Func) -> Status {
    let api = f.api;
    let c = f.c;
    let kind = f.kind;
    let real_out = first(kind, |v| {
        v.causality == fmi_schema::Causality::Output && matches!(v.ty, VarType::Real { .. })
    })
    .0;
    let int_var = first(kind, |v| matches!(v.ty, VarType::Integer { .. })).0;
    let bool_var = first(kind, |v| matches!(v.ty, VarType::Boolean { .. })).0;
    let string_var = first(kind, |v| matches!(v.ty, VarType::String { .. })).0;
    // SAFETY: valid arguments for every call below.
    unsafe {
        match func {
            Func::SetDebugLogging => {
                let cat = c"logEvents".as_ptr();
                status((api.set_debug_logging)(c, 1, 1, &cat))
            }
            Func::SetupExperiment => status((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0)),
            Func::EnterInitializationMode => status((api.enter_initialization_mode)(c)),
            Func::ExitInitializationMode => status((api.exit_initialization_mode)(c)),
            Func::Terminate => status((api.terminate)(c)),
            Func::Reset => status((api.reset)(c)),
            Func::GetReal => f.get_real_vr(real_out).0,
            Func::GetInteger => f.get_integer_vr(int_var).0,
            Func::GetBoolean => f.get_boolean_vr(bool_var).0,
            Func::GetString => f.get_string_vr(string_var).0,
            Func::SetReal => f.set_real_vr(
                kind.info().vr(target(kind, func).unwrap().name).unwrap(),
                0.25,
            ),
            Func::SetInteger => f.set(target(kind, func).unwrap().name, &Val::Int(7)),
            // No Boolean of either FMU is settable: an empty call.
            Func::SetBoolean => status((api.set_boolean)(c, ptr::null(), 0, ptr::null())),
            Func::SetString => f.set(
                target(kind, func).unwrap().name,
                &Val::Str("0.25, 0.3".into()),
            ),
            Func::GetFMUstate => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                let st = status((api.get_fmu_state)(c, &mut s));
                if !s.is_null() {
                    f.free_state(s);
                }
                st
            }
            Func::SetFMUstate => {
                let s = f.get_state();
                let st = f.set_state(s);
                f.free_state(s);
                st
            }
            Func::FreeFMUstate => {
                let mut s = f.get_state();
                status((api.free_fmu_state)(c, &mut s))
            }
            Func::SerializedFMUstateSize => {
                let s = f.get_state();
                let mut n = 0usize;
                let st = status((api.serialized_fmu_state_size)(c, s, &mut n));
                f.free_state(s);
                st
            }
            Func::SerializeFMUstate => {
                let s = f.get_state();
                let mut buf = vec![0u8; 1 << 20];
                let st = status((api.serialize_fmu_state)(
                    c,
                    s,
                    buf.as_mut_ptr().cast(),
                    buf.len(),
                ));
                f.free_state(s);
                st
            }
            Func::DeSerializeFMUstate => {
                let s = f.get_state();
                let bytes = f.serialize(s);
                f.free_state(s);
                let (st, s) = f.deserialize(&bytes);
                if !s.is_null() {
                    f.free_state(s);
                }
                st
            }
            Func::GetDirectionalDerivative => {
                let (u, k, dk) = (real_out, 0u32, 1.0);
                let mut du = 0.0;
                status((api.get_directional_derivative)(
                    c, &u, 1, &k, 1, &dk, &mut du,
                ))
            }
            Func::SetRealInputDerivatives => {
                let (vr, order, x) = (0u32, 1, 1.0);
                status((api.set_real_input_derivatives)(c, &vr, 1, &order, &x))
            }
            Func::GetRealOutputDerivatives => {
                let (vr, order) = (real_out, 1);
                let mut x = 0.0;
                status((api.get_real_output_derivatives)(c, &vr, 1, &order, &mut x))
            }
            Func::DoStep => f.step(1e-3, 1e-3),
            Func::CancelStep => status((api.cancel_step)(c)),
            Func::GetStatus => {
                let mut x: c_int = -1;
                status((api.get_status)(c, fmi2DoStepStatus, &mut x))
            }
            Func::GetRealStatus => {
                let mut x = f64::NAN;
                status((api.get_real_status)(c, fmi2LastSuccessfulTime, &mut x))
            }
            Func::GetIntegerStatus => {
                let mut x = 0;
                status((api.get_integer_status)(c, fmi2PendingStatus, &mut x))
            }
            Func::GetBooleanStatus => {
                let mut x = -1;
                status((api.get_boolean_status)(c, fmi2Terminated, &mut x))
            }
            Func::GetStringStatus => {
                let mut x: fmi2String = ptr::null();
                status((api.get_string_status)(c, fmi2PendingStatus, &mut x))
            }
        }
    }
}

/// What the standard and the capability flags say a valid call of `func` in
/// `s` returns.
fn expected(kind: Kind, func: Func, s: State) -> Status {
    if !func.allowed_in(s) || !func.provided() {
        return Status::Error;
    }
    if let Some(v) = target(kind, func)
        && !reliability::oracle::settable(v, s)
    {
        return Status::Error;
    }
    match func {
        // No asynchronous steps: these kinds have no value.
        Func::GetStatus | Func::GetIntegerStatus | Func::GetStringStatus => Status::Discard,
        _ => Status::OK,
    }
}

#[test]
fn every_function_in_every_state_answers_as_the_standard_says() {
    let mut tried = 0;
    for kind in Kind::ALL {
        for s in State::ALL {
            for func in Func::ALL {
                let f = in_state(kind, s);
                assert_eq!(probed(&f), s, "{}: the setup of {s:?}", kind.name());
                f.clear();
                let got = call(&f, func);
                let want = expected(kind, func, s);
                let what = format!("{}: {} in {s:?}", kind.name(), func.c_name());
                assert_eq!(got, want, "{what}: log {:#?}", f.messages());
                let after = probed(&f);
                if got == Status::Error {
                    assert_eq!(
                        after,
                        State::Error,
                        "{what}: an error must leave the instance in Error"
                    );
                    let errors = f.errors();
                    assert!(
                        errors.contains(&func.c_name()),
                        "{what}: the error message must name the function: {errors:?}"
                    );
                    if !func.allowed_in(s) {
                        assert!(
                            errors.contains(&expected::message(
                                "not_allowed",
                                &[("call", &func.c_name()), ("state", &format!("{s:?}"))]
                            )) || (!func.provided() && errors.contains("not supported")),
                            "{what}: the error message must name the state: {errors:?}"
                        );
                    }
                } else {
                    assert_eq!(after, func.next(s), "{what}: state after the call");
                }
                tried += 1;
            }
        }
    }
    println!("state machine: {tried} (FMU, state, function) combinations checked");
    assert_eq!(tried, 2 * 5 * 30);
}

#[test]
fn after_an_error_reset_or_a_saved_state_brings_the_instance_back() {
    for kind in Kind::ALL {
        let f = Fmu::running(kind);
        f.ok(f.step(0.0, 1e-3), "step");
        let saved = f.get_state();
        let expected = {
            f.ok(f.step(1e-3, 1e-3), "step");
            f.snapshot()
        };
        assert_eq!(f.step(2e-3, f64::NAN), Status::Error);
        assert_eq!(probed(&f), State::Error);
        // Only inspection and recovery remain.
        assert_eq!(f.step(2e-3, 1e-3), Status::Error);
        let (st, _) = f.get_real_vr(kind.info().vr("position").unwrap());
        assert_eq!(st, Status::OK, "reading is allowed in the error state");
        f.ok(f.set_state(saved), "fmi2SetFMUstate after an error");
        assert_eq!(probed(&f), State::StepComplete);
        f.ok(f.step(1e-3, 1e-3), "step after restoring");
        assert_eq!(f.snapshot(), expected, "{}: the restored run", kind.name());
        f.free_state(saved);
        assert_eq!(f.step(2e-3, 0.0), Status::Error);
        f.ok(f.reset(), "fmi2Reset after an error");
        assert_eq!(probed(&f), State::Instantiated);
    }
}

#[test]
fn unknown_value_references_and_wrong_types_are_named_and_touch_nothing() {
    for kind in Kind::ALL {
        let n = kind.info().variables.len() as u32;
        for vr in [n, n + 1, 1000, u32::MAX] {
            for func in [
                Func::GetReal,
                Func::GetInteger,
                Func::GetBoolean,
                Func::GetString,
                Func::SetReal,
                Func::SetInteger,
                Func::SetBoolean,
                Func::SetString,
            ] {
                let f = Fmu::running(kind);
                let vrs = [0u32, vr];
                // SAFETY: arrays of two elements.
                let got = unsafe {
                    let mut reals = [7.5f64; 2];
                    let mut ints = [7i32; 2];
                    let mut strs: [fmi2String; 2] = [ptr::null(); 2];
                    let text = CString::new("x").unwrap();
                    let texts = [text.as_ptr(); 2];
                    let st = match func {
                        Func::GetReal => (f.api.get_real)(f.c, vrs.as_ptr(), 2, reals.as_mut_ptr()),
                        Func::GetInteger => {
                            (f.api.get_integer)(f.c, vrs.as_ptr(), 2, ints.as_mut_ptr())
                        }
                        Func::GetBoolean => {
                            (f.api.get_boolean)(f.c, vrs.as_ptr(), 2, ints.as_mut_ptr())
                        }
                        Func::GetString => {
                            (f.api.get_string)(f.c, vrs.as_ptr(), 2, strs.as_mut_ptr())
                        }
                        Func::SetReal => (f.api.set_real)(f.c, vrs.as_ptr(), 2, reals.as_ptr()),
                        Func::SetInteger => {
                            (f.api.set_integer)(f.c, vrs.as_ptr(), 2, ints.as_ptr())
                        }
                        Func::SetBoolean => {
                            (f.api.set_boolean)(f.c, vrs.as_ptr(), 2, ints.as_ptr())
                        }
                        Func::SetString => (f.api.set_string)(f.c, vrs.as_ptr(), 2, texts.as_ptr()),
                        _ => unreachable!(),
                    };
                    // The caller's arrays are written only on success.
                    assert_eq!(reals, [7.5; 2]);
                    assert_eq!(ints, [7; 2]);
                    assert_eq!(strs, [ptr::null(); 2]);
                    status(st)
                };
                let what = format!("{}: {} of vr {vr}", kind.name(), func.c_name());
                assert_eq!(got, Status::Error, "{what}");
                let errors = f.errors();
                assert!(
                    errors.contains(&expected::message(
                        "unknown_value_reference",
                        &[("vr", &vr)]
                    )) || errors.contains("is Real, not")
                        || errors.contains("cannot be set"),
                    "{what}: {errors:?}"
                );
            }
        }
        // A value reference of another type is named with its type.
        let f = Fmu::running(kind);
        let (vr, name) = first(kind, |v| matches!(v.ty, VarType::Real { .. }));
        let (st, _) = f.get_integer_vr(vr);
        assert_eq!(st, Status::Error);
        assert!(
            f.errors().contains(&format!(
                "`{name}` (value reference {vr}) is Real, not Integer"
            )),
            "{}",
            f.errors()
        );
    }
}

#[test]
fn null_arrays_with_a_count_are_errors_and_empty_calls_are_no_ops() {
    for kind in Kind::ALL {
        let api = kind.api();
        let mut x = [0.0f64; 1];
        let mut i = [0i32; 1];
        let mut s: [fmi2String; 1] = [ptr::null()];
        // (function, null vr, null value) for each get/set.
        type Probe =
            fn(&Fmu, bool, bool, &mut [f64; 1], &mut [i32; 1], &mut [fmi2String; 1]) -> c_int;
        let probes: [(&str, Probe); 8] = [
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2GetReal", |f, nv, nx, x, _, _| unsafe {
                let vr = 0u32;
                (f.api.get_real)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null_mut() } else { x.as_mut_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2GetInteger", |f, nv, nx, _, i, _| unsafe {
                let vr = 0u32;
                (f.api.get_integer)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null_mut() } else { i.as_mut_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2GetBoolean", |f, nv, nx, _, i, _| unsafe {
                let vr = 0u32;
                (f.api.get_boolean)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null_mut() } else { i.as_mut_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2GetString", |f, nv, nx, _, _, s| unsafe {
                let vr = 0u32;
                (f.api.get_string)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null_mut() } else { s.as_mut_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetReal", |f, nv, nx, x, _, _| unsafe {
                let vr = 0u32;
                (f.api.set_real)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null() } else { x.as_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetInteger", |f, nv, nx, _, i, _| unsafe {
                let vr = 0u32;
                (f.api.set_integer)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null() } else { i.as_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetBoolean", |f, nv, nx, _, i, _| unsafe {
                let vr = 0u32;
                (f.api.set_boolean)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null() } else { i.as_ptr() },
                )
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetString", |f, nv, nx, _, _, s| unsafe {
                let vr = 0u32;
                (f.api.set_string)(
                    f.c,
                    if nv { ptr::null() } else { &vr },
                    1,
                    if nx { ptr::null() } else { s.as_ptr() },
                )
            }),
        ];
        for (name, probe) in probes {
            for (nv, nx, what) in [(true, false, "vr"), (false, true, "value")] {
                let f = Fmu::running(kind);
                let st = status(probe(&f, nv, nx, &mut x, &mut i, &mut s));
                assert_eq!(
                    st,
                    Status::Error,
                    "{}: {name} with {what} NULL",
                    kind.name()
                );
                assert!(
                    f.errors().contains(&expected::message(
                        "null_array",
                        &[("call", &name), ("array", &what), ("n", &1)]
                    )),
                    "{}: {name}: {}",
                    kind.name(),
                    f.errors()
                );
            }
        }
        // Zero-length calls with NULL arrays are no-ops (FMI 2.0 allows nvr = 0).
        let f = Fmu::running(kind);
        // SAFETY: nvr = 0: no element is read or written.
        unsafe {
            for st in [
                (api.get_real)(f.c, ptr::null(), 0, ptr::null_mut()),
                (api.get_integer)(f.c, ptr::null(), 0, ptr::null_mut()),
                (api.get_boolean)(f.c, ptr::null(), 0, ptr::null_mut()),
                (api.get_string)(f.c, ptr::null(), 0, ptr::null_mut()),
                (api.set_real)(f.c, ptr::null(), 0, ptr::null()),
                (api.set_integer)(f.c, ptr::null(), 0, ptr::null()),
                (api.set_boolean)(f.c, ptr::null(), 0, ptr::null()),
                (api.set_string)(f.c, ptr::null(), 0, ptr::null()),
                (api.set_debug_logging)(f.c, 1, 0, ptr::null()),
            ] {
                assert_eq!(
                    status(st),
                    Status::OK,
                    "{}: {:#?}",
                    kind.name(),
                    f.messages()
                );
            }
        }
        // The other pointer arguments: each case names the argument the
        // message must say is NULL (the `value[0]` of a string set is
        // named with its value reference).
        let cases: [(&str, &str, RawCall); 12] = [
            (
                "fmi2SetDebugLogging categories NULL",
                "categories",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe { (f.api.set_debug_logging)(f.c, 1, 2, ptr::null()) },
            ),
            (
                "fmi2SetDebugLogging categories[0] NULL",
                "categories[0]",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let cats: [fmi2String; 1] = [ptr::null()];
                    (f.api.set_debug_logging)(f.c, 1, 1, cats.as_ptr())
                },
            ),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetString value[0] NULL", "value[0]", |f| unsafe {
                let vr = f.kind.info().vr("density_samples").unwrap();
                let v: [fmi2String; 1] = [ptr::null()];
                (f.api.set_string)(f.c, &vr, 1, v.as_ptr())
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2GetFMUstate NULL", "FMUstate", |f| unsafe {
                (f.api.get_fmu_state)(f.c, ptr::null_mut())
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2SetFMUstate NULL", "FMUstate", |f| unsafe {
                (f.api.set_fmu_state)(f.c, ptr::null_mut())
            }),
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            ("fmi2FreeFMUstate NULL", "FMUstate", |f| unsafe {
                (f.api.free_fmu_state)(f.c, ptr::null_mut())
            }),
            (
                "fmi2SerializedFMUstateSize NULL size",
                "size",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let s = f.get_state();
                    let st = (f.api.serialized_fmu_state_size)(f.c, s, ptr::null_mut());
                    f.free_state(s);
                    st
                },
            ),
            (
                "fmi2SerializedFMUstateSize NULL state",
                "FMUstate",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let mut n = 0;
                    (f.api.serialized_fmu_state_size)(f.c, ptr::null_mut(), &mut n)
                },
            ),
            (
                "fmi2SerializeFMUstate NULL buffer",
                "serializedState",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let s = f.get_state();
                    let st = (f.api.serialize_fmu_state)(f.c, s, ptr::null_mut(), 1 << 20);
                    f.free_state(s);
                    st
                },
            ),
            (
                "fmi2DeSerializeFMUstate NULL bytes",
                "serializedState",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let mut s: fmi2FMUstate = ptr::null_mut();
                    (f.api.deserialize_fmu_state)(f.c, ptr::null(), 100, &mut s)
                },
            ),
            (
                "fmi2DeSerializeFMUstate NULL state",
                "FMUstate",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    let b = [0u8; 4];
                    (f.api.deserialize_fmu_state)(f.c, b.as_ptr().cast(), 4, ptr::null_mut())
                },
            ),
            (
                "fmi2GetRealStatus NULL value",
                "value",
                // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
                |f| unsafe {
                    (f.api.get_real_status)(f.c, fmi2LastSuccessfulTime, ptr::null_mut())
                },
            ),
        ];
        for (what, argument, case) in cases {
            let f = Fmu::running(kind);
            f.ok(f.step(0.0, 1e-3), "step");
            assert_eq!(status(case(&f)), Status::Error, "{}: {what}", kind.name());
            let fragment = match argument {
                "value[0]" => argument.to_string(),
                _ => expected::message("null_argument", &[("argument", &argument)]),
            };
            assert!(
                f.errors().contains(&fragment),
                "{}: {what}: {}",
                kind.name(),
                f.errors()
            );
        }
        // A NULL *FMUstate is a no-op for fmi2FreeFMUstate (FMI 2.0 section 2.1.8).
        let f = Fmu::running(kind);
        let mut null_state: fmi2FMUstate = ptr::null_mut();
        // SAFETY: a valid pointer to a NULL state.
        assert_eq!(
            // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
            status(unsafe { (api.free_fmu_state)(f.c, &mut null_state) }),
            Status::OK
        );
    }
}

#[test]
fn a_null_instance_is_an_error_everywhere_and_free_of_null_is_a_no_op() {
    for kind in Kind::ALL {
        let api = kind.api();
        let c = ptr::null_mut();
        // SAFETY: a NULL instance is checked before anything is read.
        unsafe {
            (api.free_instance)(c);
            let mut x = 0.0;
            let mut s: fmi2FMUstate = ptr::null_mut();
            let vr = 0u32;
            for st in [
                (api.set_debug_logging)(c, 1, 0, ptr::null()),
                (api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0),
                (api.enter_initialization_mode)(c),
                (api.exit_initialization_mode)(c),
                (api.terminate)(c),
                (api.reset)(c),
                (api.get_real)(c, &vr, 1, &mut x),
                (api.set_real)(c, &vr, 1, &x),
                (api.get_fmu_state)(c, &mut s),
                (api.set_fmu_state)(c, s),
                (api.do_step)(c, 0.0, 1e-3, 1),
                (api.cancel_step)(c),
                (api.get_real_status)(c, fmi2LastSuccessfulTime, &mut x),
            ] {
                assert_eq!(status(st), Status::Error, "{}", kind.name());
            }
        }
    }
}

#[test]
fn bad_step_sizes_and_communication_points_are_errors_that_name_them() {
    for kind in Kind::ALL {
        for h in [
            0.0,
            -0.0,
            -1e-3,
            -f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            let f = Fmu::running(kind);
            assert_eq!(f.step(0.0, h), Status::Error, "{}: h = {h}", kind.name());
            assert!(
                f.errors().contains(&expected::message(
                    "step_size",
                    &[("call", &"fmi2DoStep"), ("h", &h)]
                )),
                "{}: {}",
                kind.name(),
                f.errors()
            );
            f.ok(f.reset(), "reset");
        }
        for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let f = Fmu::running(kind);
            assert_eq!(f.step(t, 1e-3), Status::Error, "{}: t = {t}", kind.name());
            assert!(
                f.errors()
                    .contains(&format!("currentCommunicationPoint = {t}")),
                "{}",
                f.errors()
            );
        }
        // Past a defined stopTime.
        let f = Fmu::new(kind);
        f.ok(f.setup(0.0, Some(1e-3)), "setup");
        f.ok(f.enter_init(), "enter");
        f.ok(f.exit_init(), "exit");
        f.ok(f.step(0.0, 1e-3), "the step to stopTime");
        assert_eq!(f.step(1e-3, 1e-3), Status::Error);
        assert!(
            f.errors().contains("goes past stopTime = 0.001"),
            "{}",
            f.errors()
        );
        // A communication point that is not the FMU's time: a warning, and
        // the master's time is used (FMI 2.0 section 4.2.2).
        let f = Fmu::running(kind);
        assert_eq!(f.step(0.5, 1e-3), Status::Warning);
        let mut t = 0.0;
        // SAFETY: valid out pointer.
        f.ok(
            status(unsafe { (f.api.get_real_status)(f.c, fmi2LastSuccessfulTime, &mut t) }),
            "status",
        );
        assert_eq!(t, 0.5 + 1e-3);
        // A step too small to advance the clock in f64 is answered, not a crash.
        let f = Fmu::running(kind);
        f.ok(f.step(0.0, 1.0), "a 1 s step");
        let st = f.step(1.0, 1e-300);
        assert!(
            matches!(st, Status::OK | Status::Error),
            "{}: {st:?}",
            kind.name()
        );
        if st == Status::Error {
            assert!(f.errors().contains("1"), "{}", f.errors());
        }
        // Bad experiments.
        for (tol, start, stop, fragment) in [
            (Some(-1.0), 0.0, None, "tolerance = -1"),
            (Some(f64::NAN), 0.0, None, "tolerance = NaN"),
            (None, f64::NAN, None, "startTime = NaN"),
            (None, 1.0, Some(0.5), "stopTime = 0.5"),
            (None, 0.0, Some(f64::INFINITY), "stopTime = inf"),
        ] {
            let f = Fmu::new(kind);
            // SAFETY: live instance.
            let st = status(unsafe {
                (f.api.setup_experiment)(
                    f.c,
                    tol.is_some() as i32,
                    tol.unwrap_or(0.0),
                    start,
                    stop.is_some() as i32,
                    stop.unwrap_or(0.0),
                )
            });
            assert_eq!(st, Status::Error, "{}: {fragment}", kind.name());
            assert!(f.errors().contains(fragment), "{}", f.errors());
        }
    }
}

#[test]
fn instantiate_rejects_bad_arguments_with_a_message_and_ignores_resources() {
    for kind in Kind::ALL {
        let other = match kind {
            Kind::Controller => Kind::Plant,
            Kind::Plant => Kind::Controller,
        };
        let upper = kind.info().guid().to_uppercase();
        for guid in [
            "{00000000-0000-0000-0000-000000000000}",
            "",
            other.info().guid(),
            upper.as_str(),
            "not a guid at all",
        ] {
            let how = Instantiation {
                guid: Some(guid.to_string()),
                ..Instantiation::of(kind)
            };
            let log = Fmu::instantiate(kind, &how)
                .err()
                .expect("a wrong GUID is refused");
            let text: Vec<&str> = log.iter().map(|m| m.text.as_str()).collect();
            assert!(
                log.iter().any(|m| m.is_error()
                    && m.text.contains(&expected::message(
                        "token_mismatch",
                        &[
                            ("call", &"fmi2Instantiate"),
                            ("token", &"GUID"),
                            ("given", &guid)
                        ]
                    ))
                    && m.category == "logStatusError"),
                "{}: {guid:?}: {text:?}",
                kind.name()
            );
        }
        let how = Instantiation {
            guid: None,
            ..Instantiation::of(kind)
        };
        let log = Fmu::instantiate(kind, &how)
            .err()
            .expect("a NULL GUID is refused");
        assert!(
            log.iter().any(|m| m.text.contains(&expected::message(
                "null_argument",
                &[("call", &"fmi2Instantiate"), ("argument", &"fmuGUID")]
            ))),
            "{log:?}"
        );
        for fmu_type in [0, 2, -1, i32::MAX] {
            let how = Instantiation {
                fmu_type,
                ..Instantiation::of(kind)
            };
            let log = Fmu::instantiate(kind, &how)
                .err()
                .expect("a wrong fmuType is refused");
            assert!(
                log.iter()
                    .any(|m| m.text.contains(&format!("fmuType = {fmu_type}"))),
                "{}: {log:?}",
                kind.name()
            );
        }
        let how = Instantiation {
            name: None,
            ..Instantiation::of(kind)
        };
        let log = Fmu::instantiate(kind, &how)
            .err()
            .expect("a NULL name is refused");
        assert!(
            log.iter().any(|m| m.text.contains(&expected::message(
                "null_argument",
                &[("call", &"fmi2Instantiate"), ("argument", &"instanceName")]
            ))),
            "{log:?}"
        );
        // The models need no resources: any location, or none, is accepted.
        for resources in [
            None,
            Some(""),
            Some("relative/dir"),
            Some("file:///nonexistent/dir"),
            Some("http://example.invalid/x"),
            Some("\u{e9}\u{1F600}"),
        ] {
            let how = Instantiation {
                resources: resources.map(str::to_string),
                ..Instantiation::of(kind)
            };
            let f = Fmu::instantiate(kind, &how).unwrap_or_else(|l| panic!("{resources:?}: {l:?}"));
            f.ok(f.setup(0.0, None), "setup");
            f.ok(f.enter_init(), "enter");
            f.ok(f.exit_init(), "exit");
            f.ok(f.step(0.0, 1e-3), "step");
        }
        // No callbacks: works, errors are still returned (nothing to log to).
        let how = Instantiation {
            callbacks: false,
            ..Instantiation::of(kind)
        };
        let f = Fmu::instantiate(kind, &how).expect("no callbacks");
        assert_eq!(f.step(0.0, 1e-3), Status::Error);
        // Logging off: no debug logging (events), the same statuses, and an
        // error still comes with its reason.
        let how = Instantiation {
            logging_on: false,
            ..Instantiation::of(kind)
        };
        let f = Fmu::instantiate(kind, &how).expect("logging off");
        f.ok(f.setup(0.0, None), "setup");
        f.ok(f.enter_init(), "enter");
        f.ok(f.exit_init(), "exit");
        f.ok(f.step(0.0, 1e-3), "step");
        assert!(f.messages().is_empty(), "{:?}", f.messages());
        assert_eq!(f.step(1e-3, -1.0), Status::Error);
        let messages = f.messages();
        assert_eq!(messages.len(), 1, "{messages:?}");
        assert_eq!(messages[0].category, "logStatusError");
        assert!(
            messages[0].text.contains("communicationStepSize"),
            "{messages:?}"
        );
        f.ok(f.reset(), "reset");
        // fmi2SetDebugLogging: no categories switch all on; unknown ones warn.
        // SAFETY: nCategories = 0.
        let st = status(unsafe { (f.api.set_debug_logging)(f.c, 1, 0, ptr::null()) });
        assert_eq!(st, Status::OK);
        let cats = [
            CString::new("logEvents").unwrap(),
            CString::new("noSuchCategory").unwrap(),
        ];
        let ptrs: Vec<fmi2String> = cats.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: an array of two valid strings.
        let st = status(unsafe { (f.api.set_debug_logging)(f.c, 1, 2, ptrs.as_ptr()) });
        assert_eq!(st, Status::Warning);
        assert!(
            f.messages()
                .iter()
                .any(|m| m.text.contains("noSuchCategory")),
            "{:?}",
            f.messages()
        );
    }
}

#[test]
fn instances_and_states_of_the_other_fmu_are_refused_not_misread() {
    let controller = Fmu::running(Kind::Controller);
    let plant = Fmu::running(Kind::Plant);
    let (ca, pa) = (Kind::Controller.api(), Kind::Plant.api());
    // SAFETY: live instances; the point is that each library refuses the
    // other's handle instead of reading it as its own.
    unsafe {
        assert_eq!(
            status((pa.do_step)(controller.c, 0.0, 1e-3, 1)),
            Status::Error
        );
        assert_eq!(status((ca.do_step)(plant.c, 0.0, 1e-3, 1)), Status::Error);
        assert_eq!(status((pa.reset)(controller.c)), Status::Error);
        (pa.free_instance)(controller.c); // must not free the controller
        (ca.free_instance)(plant.c);
    }
    controller.ok(
        controller.step(0.0, 1e-3),
        "the controller after the plant's calls",
    );
    plant.ok(
        plant.step(0.0, 1e-3),
        "the plant after the controller's calls",
    );
    // A state of the other FMU.
    let cs = controller.get_state();
    assert_eq!(plant.set_state(cs), Status::Error);
    assert!(
        plant.errors().contains("not a state of this FMU"),
        "{}",
        plant.errors()
    );
    let bytes = controller.serialize(cs);
    controller.free_state(cs);
    let p2 = Fmu::running(Kind::Plant);
    let (st, s) = p2.deserialize(&bytes);
    assert_eq!(st, Status::Error);
    assert!(s.is_null());
    assert!(p2.errors().contains("belongs to GUID"), "{}", p2.errors());
    // A pointer to zeroed memory is not an instance.
    let junk = vec![0u64; 64];
    // SAFETY: readable memory that is no instance.
    assert_eq!(
        // SAFETY: the library under test with a live instance of it; a null, freed or foreign pointer is the misuse it must refuse (its handle check reads only the 8-byte tag of a pointer that is not null).
        status(unsafe { (pa.terminate)(junk.as_ptr() as *mut _) }),
        Status::Error
    );
}

#[test]
fn corrupt_or_truncated_serialized_states_are_refused_with_the_reason() {
    for kind in Kind::ALL {
        let f = Fmu::running(kind);
        f.ok(f.step(0.0, 1e-3), "step");
        let s = f.get_state();
        let good = f.serialize(s);
        let mut flipped = good.clone();
        *flipped.last_mut().unwrap() ^= 0x40;
        let mut version = good.clone();
        version[8] = 0xff;
        for (bytes, fragment) in [
            (good[..good.len() - 1].to_vec(), "payload bytes"),
            (good[..10].to_vec(), "truncated"),
            (flipped, "checksum"),
            (version, "format version"),
            (b"garbage garbage garbage garbage".to_vec(), "bad magic"),
            (Vec::new(), "truncated"),
        ] {
            let g = Fmu::running(kind);
            let (st, s2) = g.deserialize(&bytes);
            assert_eq!(st, Status::Error, "{}: {fragment}", kind.name());
            assert!(s2.is_null());
            assert!(
                g.errors().contains(fragment),
                "{}: {}",
                kind.name(),
                g.errors()
            );
        }
        // A buffer too small.
        let mut small = vec![0u8; good.len() - 1];
        // SAFETY: a buffer of the given size.
        let st = status(unsafe {
            (f.api.serialize_fmu_state)(f.c, s, small.as_mut_ptr().cast(), small.len())
        });
        assert_eq!(st, Status::Error);
        assert!(f.errors().contains("too small"), "{}", f.errors());
        f.free_state(s);
    }
}

#[test]
fn after_terminate_only_reading_reset_and_free_remain() {
    for kind in Kind::ALL {
        let input = first(kind, |v| v.causality == fmi_schema::Causality::Input).0;
        let calls: [(&str, VrCall); 6] = [
            ("fmi2DoStep", |f, _| f.step(0.0, 1e-3)),
            ("fmi2SetReal", |f, vr| f.set_real_vr(vr, 0.5)),
            ("fmi2EnterInitializationMode", |f, _| f.enter_init()),
            ("fmi2ExitInitializationMode", |f, _| f.exit_init()),
            ("fmi2SetupExperiment", |f, _| f.setup(0.0, None)),
            ("fmi2Terminate", |f, _| f.terminate()),
        ];
        for (name, c) in calls {
            let f = in_state(kind, State::Terminated);
            assert_eq!(c(&f, input), Status::Error, "{}: {name}", kind.name());
            assert!(
                f.errors().contains(&expected::message(
                    "not_allowed",
                    &[("call", &name), ("state", &"Terminated")]
                )),
                "{}",
                f.errors()
            );
        }
        let f = in_state(kind, State::Terminated);
        let before = f.snapshot();
        f.ok(f.reset(), "reset");
        let fresh = Fmu::running(kind);
        f.ok(f.setup(0.0, None), "setup");
        f.ok(f.enter_init(), "enter");
        f.ok(f.exit_init(), "exit");
        assert_eq!(
            f.snapshot(),
            fresh.snapshot(),
            "{}: reset after terminate",
            kind.name()
        );
        assert_eq!(before.len(), kind.info().variables.len());
    }
}
