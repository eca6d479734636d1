//! Fuzzing: seeded random sequences of FMI calls with random arguments
//! against both shipped FMUs, each status checked against an independent
//! model of the standard's state machine (`reliability::oracle`) and a shadow
//! copy of every value the master set.
//!
//! Checked after every call: the status is one the standard allows for the
//! modelled state and arguments (exactly where the outcome is determined,
//! e.g. a valid call in a legal state with default parameters must be
//! `fmi2OK`; never `fmi2Fatal`, `fmi2Pending` or a status outside the
//! enumeration); every `fmi2Error` is logged with a message; the FMU's own
//! machine state (read through a serialized FMU state) equals the model's;
//! parameters and inputs read back as last set (nothing corrupted); every
//! Real read is finite and `u` is in [-1, 1]; `fmi2LastSuccessfulTime` is
//! the master's time exactly.
//!
//! `RTOC_FUZZ_SEQUENCES` sets the number of sequences per FMU (default
//! 6000), `RTOC_FUZZ_SEED` the first seed; a failure prints the seed and the
//! call that failed, so `RTOC_FUZZ_SEED=<seed> RTOC_FUZZ_SEQUENCES=1`
//! replays it.

use std::collections::BTreeMap;
use std::ffi::{CString, c_int};
use std::ptr;

use fmi_runtime::fmi2::types::{fmi2FMUstate, fmi2String};
use fmi_schema::{Causality, VarType, Variable};
use reliability::oracle::{Func, State, settable};
use reliability::rng::Rng;
use reliability::{Fmu, Instantiation, Kind, Status, env_count, status};

/// A value of a variable as the master set it.
#[derive(Clone, Debug, PartialEq)]
enum Shadow {
    Real(f64),
    Int(i32),
    Bool(bool),
    Str(String),
}

fn start_value(kind: Kind, v: &Variable) -> Shadow {
    match v.ty {
        VarType::Real { start } => Shadow::Real(start.unwrap_or(0.0)),
        VarType::Integer { start } => Shadow::Int(start.unwrap_or(0)),
        VarType::Boolean { start } => Shadow::Bool(start.unwrap_or(false)),
        VarType::String { start } => Shadow::Str(start.unwrap_or("").to_string()),
        VarType::Enumeration { type_name, start } => Shadow::Int(
            kind.info()
                .enumeration(type_name)
                .and_then(|e| e.value_of(start.unwrap_or("")))
                .unwrap_or(1),
        ),
    }
}

/// Everything the model knows of one instance.
#[derive(Clone, Debug)]
struct Model {
    state: State,
    values: Vec<Shadow>,
    time: f64,
    start: f64,
    stop: Option<f64>,
    /// No parameter differs from its start value, no input is extreme: a
    /// legal call must then succeed.
    tame: bool,
}

impl Model {
    fn new(kind: Kind) -> Self {
        let info = kind.info();
        Self {
            state: State::Instantiated,
            values: info
                .variables
                .iter()
                .map(|v| start_value(kind, v))
                .collect(),
            time: 0.0,
            start: 0.0,
            stop: None,
            tame: true,
        }
    }
}

struct Saved {
    ptr: fmi2FMUstate,
    model: Model,
}

/// A random Real for variable `v`: mostly plausible, sometimes extreme.
fn real_value(rng: &mut Rng, v: &Variable) -> f64 {
    let lo = v.min.unwrap_or(-2.0);
    let hi = v.max.unwrap_or(lo.max(0.0) + 2.0);
    match rng.below(20) {
        0 => f64::NAN,
        1 => *rng.pick(&[f64::INFINITY, f64::NEG_INFINITY]),
        2 => *rng.pick(&[1e300, -1e300, 5e-324, -5e-324, f64::MAX, 1e-300]),
        3 => lo - rng.range(0.0, 1.0),
        4 => hi + rng.range(0.0, 1.0),
        5 => lo,
        6 => hi,
        7 => 0.0,
        _ => rng.range(lo, hi),
    }
}

/// Whether a Real parameter could hang the model: the `ou` and `position`
/// processes are sampled on a grid of their correlation time or length, so
/// a tiny `tau`/`ell` makes one step take ~tau^-1 work (reported as a defect
/// in docs/reliability.md); the fuzzer keeps them >= 1e-3.
fn hangs(v: &Variable, x: f64) -> bool {
    matches!(v.name, "tau" | "ell") && x.is_finite() && x < 1e-3
}

/// A Real for `v` that the table accepts: near the start value or inside
/// the declared range.
fn tame_real(rng: &mut Rng, v: &Variable) -> f64 {
    let start = match v.ty {
        VarType::Real { start } => start.unwrap_or(0.0),
        _ => 0.0,
    };
    let x = if rng.chance(0.5) {
        start * rng.range(0.8, 1.25) + rng.range(-0.01, 0.01)
    } else {
        rng.range(v.min.unwrap_or(-2.0), v.max.unwrap_or(2.0))
    };
    let x = x.clamp(v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
    if matches!(v.name, "tau" | "ell") {
        x.max(1e-3)
    } else {
        x
    }
}

/// An Integer for `v` that the table accepts.
fn tame_int(rng: &mut Rng, kind: Kind, v: &Variable) -> i32 {
    match v.ty {
        VarType::Enumeration { type_name, .. } => {
            let n = kind.info().enumeration(type_name).unwrap().items.len();
            1 + rng.below(n) as i32
        }
        _ if v.name == "mc_samples" => 1 + rng.below(64) as i32,
        _ => rng.below(100) as i32,
    }
}

/// A random Integer for `v`.
fn int_value(rng: &mut Rng, kind: Kind, v: &Variable) -> i32 {
    if let VarType::Enumeration { type_name, .. } = v.ty {
        let n = kind.info().enumeration(type_name).unwrap().items.len() as i32;
        return match rng.below(8) {
            0 => *rng.pick(&[0, -1, n + 1, i32::MIN, i32::MAX]),
            _ => 1 + rng.below(n as usize) as i32,
        };
    }
    match (v.name, rng.below(8)) {
        // The Monte Carlo size: large values only cost time.
        ("mc_samples", 0) => *rng.pick(&[0, -1, i32::MIN]),
        ("mc_samples", _) => 1 + rng.below(64) as i32,
        (_, 0) => *rng.pick(&[i32::MIN, i32::MAX, -1, 0]),
        _ => rng.below(1000) as i32,
    }
}

fn string_value(rng: &mut Rng) -> String {
    rng.pick(&[
        "",
        "0.25, 0.31, 0.29",
        "0.3",
        "abc",
        "0.1, 0.3",
        "nan, 0.3",
        "1e999, 0.2",
        "0.2,0.4,0.3,0.35,0.21",
        "0.3, 0.3",
        ",,,",
        "\u{e9}\u{1F600}",
    ])
    .to_string()
}

/// The oracle's verdict: exactly one status, or any of several.
#[derive(Debug)]
enum Expect {
    Exactly(Status),
    OneOf(&'static [Status]),
}

impl Expect {
    fn admits(&self, s: Status) -> bool {
        match self {
            Expect::Exactly(e) => *e == s,
            Expect::OneOf(set) => set.contains(&s),
        }
    }
}

const OK_OR_ERROR: &[Status] = &[Status::OK, Status::Error];

struct Run<'a> {
    kind: Kind,
    f: &'a Fmu,
    m: Model,
    saved: Vec<Saved>,
    rng: Rng,
    calls: u64,
    trace: Vec<String>,
    /// (function, status) -> count, for the coverage figures.
    stats: BTreeMap<(String, Status), u64>,
}

impl Run<'_> {
    fn fail(&self, what: &str) -> ! {
        let tail: Vec<&String> = self.trace.iter().rev().take(12).collect();
        panic!(
            "{}: {what}\nmodel: {:?}\nlast calls (newest first): {tail:#?}\nlog tail: {:#?}",
            self.kind.name(),
            self.m.state,
            self.f.messages().iter().rev().take(6).collect::<Vec<_>>()
        );
    }

    /// Checks a status against the verdict and moves the model on.
    fn check(&mut self, func: Func, got: Status, expect: Expect) -> bool {
        self.calls += 1;
        *self.stats.entry((func.c_name(), got)).or_default() += 1;
        self.trace.push(format!(
            "{} -> {got:?} (expected {expect:?})",
            func.c_name()
        ));
        if !expect.admits(got) {
            self.fail(&format!(
                "{} returned {got:?}, expected {expect:?}",
                func.c_name()
            ));
        }
        if got == Status::Error {
            let logged = self
                .f
                .messages()
                .iter()
                .any(|m| m.is_error() && m.text.contains("fmi2"));
            if !logged {
                self.fail(&format!(
                    "{} returned fmi2Error without an error message",
                    func.c_name()
                ));
            }
            self.m.state = State::Error;
            self.f.clear();
            return false;
        }
        self.f.clear();
        true
    }

    /// The legal-state verdict before arguments: `None` = go on checking.
    fn gate(&self, func: Func) -> Option<Expect> {
        if !func.allowed_in(self.m.state) || !func.provided() {
            return Some(Expect::Exactly(Status::Error));
        }
        None
    }

    /// The function of the first variable's type `ty` for a get or set
    /// (0 Real, 1 Integer or Enumeration, 2 Boolean, 3 String); any of the
    /// four when `stray` or when the value reference is unknown.
    fn type_index(&mut self, stray: bool, ty: Option<VarType>) -> usize {
        match (stray, ty) {
            (true, _) | (_, None) => self.rng.below(4),
            (_, Some(VarType::Real { .. })) => 0,
            (_, Some(VarType::Integer { .. } | VarType::Enumeration { .. })) => 1,
            (_, Some(VarType::Boolean { .. })) => 2,
            (_, Some(VarType::String { .. })) => 3,
        }
    }

    fn vr(&mut self) -> u32 {
        let n = self.kind.info().variables.len() as u32;
        match self.rng.below(20) {
            0 => *self.rng.pick(&[n, n + 7, u32::MAX]),
            _ => self.rng.below(n as usize) as u32,
        }
    }

    fn step(&mut self, valid: bool) {
        let func = Func::DoStep;
        let t = match if valid { 99 } else { self.rng.below(12) } {
            0 => f64::NAN,
            1 => self.m.time + 0.5,
            _ => self.m.time,
        };
        let h = match if valid {
            4 + self.rng.below(10)
        } else {
            self.rng.below(14)
        } {
            0 => 0.0,
            1 => -1e-3,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => 0.1,
            5 => 1.0,
            _ => 1e-3,
        };
        let got = self.f.step(t, h);
        let expect = self.gate(func).unwrap_or_else(|| {
            let past_stop = self
                .m
                .stop
                .is_some_and(|stop| t + h > stop + 1e-9 * stop.abs().max(1.0));
            if !(h.is_finite() && h > 0.0 && t.is_finite()) || past_stop {
                Expect::Exactly(Status::Error)
            } else if (t - self.m.time).abs() > 1e-9 * self.m.time.abs().max(1.0) {
                Expect::OneOf(&[Status::Warning, Status::Error])
            } else if self.m.tame {
                Expect::Exactly(Status::OK)
            } else {
                Expect::OneOf(OK_OR_ERROR)
            }
        });
        if self.check(func, got, expect) {
            self.m.time = t + h;
            self.m.state = State::StepComplete;
        }
    }

    fn set(&mut self, valid: bool) {
        let info = self.kind.info();
        let nvr = 1 + self.rng.below(3);
        let state = self.m.state;
        let good: Vec<u32> = (0..info.variables.len() as u32)
            .filter(|&vr| settable(info.variable(vr).unwrap(), state))
            .collect();
        let vrs: Vec<u32> = if valid && !good.is_empty() {
            (0..nvr).map(|_| *self.rng.pick(&good)).collect()
        } else {
            (0..nvr).map(|_| self.vr()).collect()
        };
        let var = |vr: u32| info.variable(vr);
        // The function: mostly the one of the first variable's type.
        let ty = var(vrs[0]).map(|v| v.ty);
        let stray = !valid && self.rng.below(10) == 0;
        let which = self.type_index(stray, ty);
        let func = [
            Func::SetReal,
            Func::SetInteger,
            Func::SetBoolean,
            Func::SetString,
        ][which];
        // A valid call sets variables of one type only.
        let vrs: Vec<u32> = if valid {
            vrs.into_iter()
                .filter(|&vr| {
                    info.variable(vr).map(|v| v.ty).is_some_and(|t| {
                        std::mem::discriminant(&t) == std::mem::discriminant(&ty.unwrap())
                    })
                })
                .collect()
        } else {
            vrs
        };
        let nvr = vrs.len();
        let mut values = Vec::new();
        let mut valid = true;
        for &vr in &vrs {
            let Some(v) = var(vr) else {
                valid = false;
                values.push(Shadow::Real(0.0));
                continue;
            };
            let type_ok = matches!(
                (which, v.ty),
                (0, VarType::Real { .. })
                    | (1, VarType::Integer { .. } | VarType::Enumeration { .. })
                    | (2, VarType::Boolean { .. })
                    | (3, VarType::String { .. })
            );
            valid &= type_ok && settable(v, self.m.state);
            let x = match which {
                0 => {
                    let mut x = if valid {
                        tame_real(&mut self.rng, v)
                    } else {
                        real_value(&mut self.rng, v)
                    };
                    if hangs(v, x) {
                        x = 1.0;
                    }
                    valid &= x.is_finite()
                        && v.min.is_none_or(|m| x >= m)
                        && v.max.is_none_or(|m| x <= m);
                    Shadow::Real(x)
                }
                1 => {
                    let mut x = int_value(&mut self.rng, self.kind, v);
                    if valid {
                        x = tame_int(&mut self.rng, self.kind, v);
                    }
                    valid &= match v.ty {
                        VarType::Enumeration { type_name, .. } => {
                            info.enumeration(type_name).unwrap().item(x).is_some()
                        }
                        _ => {
                            v.min.is_none_or(|m| f64::from(x) >= m)
                                && v.max.is_none_or(|m| f64::from(x) <= m)
                        }
                    };
                    Shadow::Int(x)
                }
                2 => Shadow::Bool(self.rng.chance(0.5)),
                _ if valid => Shadow::Str("0.25, 0.31, 0.29".to_string()),
                _ => Shadow::Str(string_value(&mut self.rng)),
            };
            values.push(x);
        }
        // SAFETY: arrays of `nvr` elements.
        let got = status(unsafe {
            match which {
                0 => {
                    let xs: Vec<f64> = values
                        .iter()
                        .map(|s| if let Shadow::Real(x) = s { *x } else { 0.0 })
                        .collect();
                    (self.f.api.set_real)(self.f.c, vrs.as_ptr(), nvr, xs.as_ptr())
                }
                1 => {
                    let xs: Vec<i32> = values
                        .iter()
                        .map(|s| if let Shadow::Int(x) = s { *x } else { 0 })
                        .collect();
                    (self.f.api.set_integer)(self.f.c, vrs.as_ptr(), nvr, xs.as_ptr())
                }
                2 => {
                    let xs: Vec<i32> = values
                        .iter()
                        .map(|s| matches!(s, Shadow::Bool(true)) as i32)
                        .collect();
                    (self.f.api.set_boolean)(self.f.c, vrs.as_ptr(), nvr, xs.as_ptr())
                }
                _ => {
                    let cs: Vec<CString> = values
                        .iter()
                        .map(|s| {
                            CString::new(if let Shadow::Str(x) = s {
                                x.as_str()
                            } else {
                                ""
                            })
                            .unwrap()
                        })
                        .collect();
                    let ps: Vec<fmi2String> = cs.iter().map(|c| c.as_ptr()).collect();
                    (self.f.api.set_string)(self.f.c, vrs.as_ptr(), nvr, ps.as_ptr())
                }
            }
        });
        let expect = self.gate(func).unwrap_or(if valid {
            Expect::Exactly(Status::OK)
        } else {
            Expect::Exactly(Status::Error)
        });
        if self.check(func, got, expect) {
            for (&vr, x) in vrs.iter().zip(values) {
                let v = var(vr).unwrap();
                let extreme = matches!(x, Shadow::Real(r) if r.abs() > 1e3);
                if v.causality == Causality::Parameter && x != start_value(self.kind, v) {
                    self.m.tame = false;
                }
                if v.causality == Causality::Input && extreme {
                    self.m.tame = false;
                }
                self.m.values[vr as usize] = x;
            }
        }
    }

    fn get(&mut self) {
        let info = self.kind.info();
        let nvr = 1 + self.rng.below(4);
        let vrs: Vec<u32> = (0..nvr).map(|_| self.vr()).collect();
        let ty = info.variable(vrs[0]).map(|v| v.ty);
        let stray = self.rng.below(10) == 0;
        let which = self.type_index(stray, ty);
        let func = [
            Func::GetReal,
            Func::GetInteger,
            Func::GetBoolean,
            Func::GetString,
        ][which];
        let mut valid = true;
        let mut calculated = false;
        for &vr in &vrs {
            match info.variable(vr) {
                None => valid = false,
                Some(v) => {
                    valid &= matches!(
                        (which, v.ty),
                        (0, VarType::Real { .. })
                            | (1, VarType::Integer { .. } | VarType::Enumeration { .. })
                            | (2, VarType::Boolean { .. })
                            | (3, VarType::String { .. })
                    );
                    calculated |= v.is_calculated();
                }
            }
        }
        let mut reals = vec![f64::NAN; nvr];
        let mut ints = vec![i32::MIN; nvr];
        let mut strs: Vec<fmi2String> = vec![ptr::null(); nvr];
        // SAFETY: arrays of `nvr` elements.
        let got = status(unsafe {
            match which {
                0 => (self.f.api.get_real)(self.f.c, vrs.as_ptr(), nvr, reals.as_mut_ptr()),
                1 => (self.f.api.get_integer)(self.f.c, vrs.as_ptr(), nvr, ints.as_mut_ptr()),
                2 => (self.f.api.get_boolean)(self.f.c, vrs.as_ptr(), nvr, ints.as_mut_ptr()),
                _ => (self.f.api.get_string)(self.f.c, vrs.as_ptr(), nvr, strs.as_mut_ptr()),
            }
        });
        let refreshes = calculated
            && matches!(
                self.m.state,
                State::InitializationMode | State::StepComplete
            );
        let expect = self.gate(func).unwrap_or(if !valid {
            Expect::Exactly(Status::Error)
        } else if refreshes && !self.m.tame {
            Expect::OneOf(OK_OR_ERROR)
        } else {
            Expect::Exactly(Status::OK)
        });
        if !self.check(func, got, expect) {
            return;
        }
        // What was read: finite Reals, u in [-1, 1], set values unchanged.
        for (i, &vr) in vrs.iter().enumerate() {
            let v = info.variable(vr).unwrap();
            if which == 0 {
                let x = reals[i];
                if !x.is_finite() {
                    self.fail(&format!("`{}` read as {x}", v.name));
                }
                if v.name == "u" && !(-1.0..=1.0).contains(&x) {
                    self.fail(&format!("u = {x} outside [-1, 1]"));
                }
            }
            if v.is_calculated() {
                continue;
            }
            let read = match which {
                0 => Shadow::Real(reals[i]),
                1 => Shadow::Int(ints[i]),
                2 => Shadow::Bool(ints[i] != 0),
                _ => {
                    // SAFETY: valid until the next fmi2GetString.
                    let s = unsafe { std::ffi::CStr::from_ptr(strs[i]) };
                    Shadow::Str(s.to_string_lossy().into_owned())
                }
            };
            let want = &self.m.values[vr as usize];
            let same = match (&read, want) {
                (Shadow::Real(a), Shadow::Real(b)) => a.to_bits() == b.to_bits(),
                (a, b) => a == b,
            };
            if !same {
                self.fail(&format!("`{}` reads {read:?}, was set to {want:?}", v.name));
            }
        }
    }

    fn setup(&mut self, valid: bool) {
        let (tol, start, stop) = if valid {
            let start = *self.rng.pick(&[0.0, 1.5, -2.0]);
            (None, start, *self.rng.pick(&[None, Some(start + 10.0)]))
        } else {
            let start = *self.rng.pick(&[0.0, 0.0, 1.5, -2.0, f64::NAN]);
            (
                *self
                    .rng
                    .pick(&[None, None, Some(1e-6), Some(-1.0), Some(f64::NAN)]),
                start,
                *self.rng.pick(&[
                    None,
                    None,
                    Some(start + 10.0),
                    Some(start - 1.0),
                    Some(start + 2e-3),
                ]),
            )
        };
        // SAFETY: live instance.
        let got = status(unsafe {
            (self.f.api.setup_experiment)(
                self.f.c,
                tol.is_some() as i32,
                tol.unwrap_or(0.0),
                start,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        });
        let bad = tol.is_some_and(|t| !(t.is_finite() && t > 0.0))
            || !start.is_finite()
            || stop.is_some_and(|s| !(s.is_finite() && s >= start));
        let expect = self
            .gate(Func::SetupExperiment)
            .unwrap_or(Expect::Exactly(if bad {
                Status::Error
            } else {
                Status::OK
            }));
        if self.check(Func::SetupExperiment, got, expect) {
            self.m.start = start;
            self.m.time = start;
            self.m.stop = stop;
        }
    }

    fn simple(&mut self, func: Func) {
        let got = match func {
            Func::EnterInitializationMode => self.f.enter_init(),
            Func::ExitInitializationMode => self.f.exit_init(),
            Func::Terminate => self.f.terminate(),
            Func::Reset => self.f.reset(),
            _ => unreachable!(),
        };
        let expect = self.gate(func).unwrap_or(match func {
            Func::ExitInitializationMode if !self.m.tame => Expect::OneOf(OK_OR_ERROR),
            _ => Expect::Exactly(Status::OK),
        });
        if self.check(func, got, expect) {
            match func {
                Func::Reset => self.m = Model::new(self.kind),
                Func::EnterInitializationMode => self.m.time = self.m.start,
                _ => {}
            }
            self.m.state = func.next(self.m.state);
        }
    }

    fn states(&mut self) {
        match self.rng.below(5) {
            0 | 1 => {
                let mut s: fmi2FMUstate = ptr::null_mut();
                // SAFETY: valid out pointer.
                let got = status(unsafe { (self.f.api.get_fmu_state)(self.f.c, &mut s) });
                let expect = self
                    .gate(Func::GetFMUstate)
                    .unwrap_or(Expect::Exactly(Status::OK));
                let model = self.m.clone();
                if self.check(Func::GetFMUstate, got, expect) {
                    self.saved.push(Saved { ptr: s, model });
                }
            }
            2 if !self.saved.is_empty() => {
                let i = self.rng.below(self.saved.len());
                let got = self.f.set_state(self.saved[i].ptr);
                let expect = self
                    .gate(Func::SetFMUstate)
                    .unwrap_or(Expect::Exactly(Status::OK));
                if self.check(Func::SetFMUstate, got, expect) {
                    self.m = self.saved[i].model.clone();
                }
            }
            3 if !self.saved.is_empty() => {
                // Serialize and deserialize: a new state equal to the old.
                let i = self.rng.below(self.saved.len());
                let bytes = self.f.serialize(self.saved[i].ptr);
                self.calls += 2;
                let mut bytes = bytes;
                let corrupt = self.rng.chance(0.2);
                if corrupt {
                    let k = self.rng.below(bytes.len());
                    bytes[k] ^= 1 << self.rng.below(8);
                }
                let (got, s) = self.f.deserialize(&bytes);
                let expect = self
                    .gate(Func::DeSerializeFMUstate)
                    .unwrap_or(Expect::Exactly(if corrupt {
                        Status::Error
                    } else {
                        Status::OK
                    }));
                let model = self.saved[i].model.clone();
                if self.check(Func::DeSerializeFMUstate, got, expect) {
                    self.saved.push(Saved { ptr: s, model });
                }
            }
            _ if !self.saved.is_empty() => {
                let i = self.rng.below(self.saved.len());
                let mut s = self.saved.swap_remove(i).ptr;
                // SAFETY: a state of this instance.
                let got = status(unsafe { (self.f.api.free_fmu_state)(self.f.c, &mut s) });
                let expect = self
                    .gate(Func::FreeFMUstate)
                    .unwrap_or(Expect::Exactly(Status::OK));
                if !self.check(Func::FreeFMUstate, got, expect) {
                    // Not freed (an error): keep it to free at the end.
                    self.saved.push(Saved {
                        ptr: s,
                        model: self.m.clone(),
                    });
                }
            }
            _ => {}
        }
    }

    fn misc(&mut self) {
        let api = self.f.api;
        let c = self.f.c;
        let kind_arg = self.rng.below(6) as c_int - 1;
        // SAFETY: valid pointers; the unsupported functions are given valid ones too.
        let (func, got) = unsafe {
            match self.rng.below(9) {
                0 => {
                    let mut x = 0.0;
                    let got = status((api.get_real_status)(c, kind_arg, &mut x));
                    if got == Status::OK && x.to_bits() != self.m.time.to_bits() {
                        self.fail(&format!(
                            "fmi2LastSuccessfulTime = {x}, the master's time is {}",
                            self.m.time
                        ));
                    }
                    (Func::GetRealStatus, got)
                }
                1 => {
                    let mut x = 0;
                    (
                        Func::GetBooleanStatus,
                        status((api.get_boolean_status)(c, kind_arg, &mut x)),
                    )
                }
                2 => {
                    let mut x = 0;
                    (
                        Func::GetStatus,
                        status((api.get_status)(c, kind_arg, &mut x)),
                    )
                }
                3 => (Func::CancelStep, status((api.cancel_step)(c))),
                4 => {
                    let (vr, order, x) = (0u32, 1, 1.0);
                    (
                        Func::SetRealInputDerivatives,
                        status((api.set_real_input_derivatives)(c, &vr, 1, &order, &x)),
                    )
                }
                5 => {
                    let (u, k, dk) = (0u32, 0u32, 1.0);
                    let mut du = 0.0;
                    (
                        Func::GetDirectionalDerivative,
                        status((api.get_directional_derivative)(
                            c, &u, 1, &k, 1, &dk, &mut du,
                        )),
                    )
                }
                6 => {
                    let names = [c"logEvents".as_ptr(), c"logAll".as_ptr(), c"bogus".as_ptr()];
                    let n = self.rng.below(4);
                    let got = status((api.set_debug_logging)(c, 1, n, names.as_ptr()));
                    (Func::SetDebugLogging, got)
                }
                7 => {
                    // A NULL array with a count.
                    (
                        Func::GetReal,
                        status((api.get_real)(c, ptr::null(), 2, ptr::null_mut())),
                    )
                }
                _ => {
                    let mut x = 0;
                    (
                        Func::GetIntegerStatus,
                        status((api.get_integer_status)(c, kind_arg, &mut x)),
                    )
                }
            }
        };
        let expect = self.gate(func).unwrap_or(match func {
            Func::GetRealStatus if kind_arg == 2 => Expect::Exactly(Status::OK),
            Func::GetBooleanStatus if kind_arg == 3 => Expect::Exactly(Status::OK),
            Func::GetRealStatus
            | Func::GetBooleanStatus
            | Func::GetStatus
            | Func::GetIntegerStatus => Expect::Exactly(Status::Discard),
            Func::SetDebugLogging => Expect::OneOf(&[Status::OK, Status::Warning]),
            Func::GetReal => Expect::Exactly(Status::Error),
            _ => Expect::Exactly(Status::Error),
        });
        if func == Func::SetDebugLogging && got == Status::Warning {
            // An unknown category: warned about, no state change.
            self.calls += 1;
            self.f.clear();
            return;
        }
        self.check(func, got, expect);
    }

    fn probe(&mut self) {
        let want = match self.m.state {
            State::Instantiated => 0,
            State::InitializationMode => 1,
            State::StepComplete => 2,
            State::Terminated => 3,
            State::Error => 4,
        };
        self.calls += 4;
        match self.f.probe_state() {
            Some(s) if s == want => {}
            other => self.fail(&format!(
                "the FMU's machine state is {other:?}, the model's {:?}",
                self.m.state
            )),
        }
        self.f.clear();
    }

    /// Any call with any arguments.
    fn wild_call(&mut self) {
        match self.rng.below(100) {
            0..=5 => self.setup(false),
            6..=11 => self.simple(Func::EnterInitializationMode),
            12..=17 => self.simple(Func::ExitInitializationMode),
            18..=19 => self.simple(Func::Terminate),
            20..=22 => self.simple(Func::Reset),
            23..=44 => self.step(false),
            45..=64 => self.set(false),
            65..=82 => self.get(),
            83..=92 => self.states(),
            _ => self.misc(),
        }
    }

    /// A call an importer would make now, with plausible arguments, so that
    /// the sequences reach deep into the simulation.
    fn usual_call(&mut self) {
        let r = self.rng.below(100);
        match self.m.state {
            State::Instantiated => match r {
                0..=19 => self.setup(true),
                20..=59 => self.simple(Func::EnterInitializationMode),
                60..=89 => self.set(true),
                _ => self.states(),
            },
            State::InitializationMode => match r {
                0..=44 => self.set(true),
                45..=84 => self.simple(Func::ExitInitializationMode),
                _ => self.get(),
            },
            State::StepComplete => match r {
                0..=49 => self.step(true),
                50..=69 => self.set(true),
                70..=84 => self.get(),
                85..=94 => self.states(),
                95..=97 => self.simple(Func::Terminate),
                _ => self.simple(Func::Reset),
            },
            State::Terminated => match r {
                0..=39 => self.get(),
                40..=79 => self.simple(Func::Reset),
                _ => self.states(),
            },
            State::Error => match r {
                0..=59 => self.simple(Func::Reset),
                60..=89 => self.states(),
                _ => self.get(),
            },
        }
    }

    fn one_call(&mut self) {
        if self.rng.chance(0.15) {
            self.wild_call();
        } else {
            self.usual_call();
        }
    }
}

/// One sequence of `seed`; returns the calls made.
fn sequence(kind: Kind, seed: u64, stats: &mut BTreeMap<(String, Status), u64>) -> u64 {
    let mut rng = Rng::new(seed);
    let mut calls = 0;
    // Sometimes a bad instantiation first: NULL and a message, never a crash.
    if rng.chance(0.05) {
        let mut how = Instantiation::of(kind);
        match rng.below(3) {
            0 => how.guid = Some("{wrong}".into()),
            1 => how.fmu_type = 0,
            _ => how.name = None,
        }
        let log = Fmu::instantiate(kind, &how).err().expect("refused");
        assert!(
            log.iter().any(|m| m.is_error()),
            "seed {seed}: refused silently"
        );
        calls += 1;
    }
    let f = Fmu::new(kind);
    let mut run = Run {
        kind,
        f: &f,
        m: Model::new(kind),
        saved: Vec::new(),
        rng,
        calls: calls + 1,
        trace: vec![format!(
            "replay: RTOC_FUZZ_SEED={} RTOC_FUZZ_SEQUENCES=1",
            seed & 0xffff_ffff
        )],
        stats: std::mem::take(stats),
    };
    let n = 5 + run.rng.below(60);
    for _ in 0..n {
        run.one_call();
        if run.rng.chance(0.25) {
            run.probe();
        }
    }
    run.probe();
    for s in std::mem::take(&mut run.saved) {
        let mut p = s.ptr;
        // SAFETY: our state; freeing is allowed in every non-fatal state.
        let st = status(unsafe { (f.api.free_fmu_state)(f.c, &mut p) });
        assert_eq!(st, Status::OK, "seed {seed}: freeing a saved state");
        run.calls += 1;
    }
    *stats = std::mem::take(&mut run.stats);
    run.calls + 1
}

fn fuzz(kind: Kind) {
    let sequences = env_count("RTOC_FUZZ_SEQUENCES", 6_000);
    let first = env_count("RTOC_FUZZ_SEED", 1) + if kind == Kind::Plant { 1 << 32 } else { 0 };
    let t0 = std::time::Instant::now();
    let mut calls = 0;
    let mut stats = BTreeMap::new();
    let mut slowest = (0.0, 0);
    for seed in first..first + sequences {
        let t = std::time::Instant::now();
        calls += sequence(kind, seed, &mut stats);
        let dt = t.elapsed().as_secs_f64();
        if dt > slowest.0 {
            slowest = (dt, seed);
        }
    }
    println!(
        "fuzz {}: slowest sequence: seed {} ({:.3} s)",
        kind.name(),
        slowest.1,
        slowest.0
    );
    println!(
        "fuzz {}: {sequences} sequences from seed {first}, {calls} FMI calls, {:.1} s",
        kind.name(),
        t0.elapsed().as_secs_f64()
    );
    let mut line = String::new();
    for ((func, st), n) in &stats {
        line.push_str(&format!(
            " {func}:{}={n}",
            st.c_name().trim_start_matches("fmi2")
        ));
    }
    println!("fuzz {} statuses:{line}", kind.name());
    // The sequences must reach the interesting states, not only fail early.
    let ok = |f: &str| {
        stats
            .get(&(f.to_string(), Status::OK))
            .copied()
            .unwrap_or(0)
    };
    assert!(
        ok("fmi2DoStep") > sequences,
        "too few successful steps: {stats:?}"
    );
    assert!(
        ok("fmi2SetFMUstate") > sequences / 10,
        "too few state restores: {stats:?}"
    );
    assert!(
        ok("fmi2ExitInitializationMode") > sequences / 2,
        "{stats:?}"
    );
}

#[test]
fn random_call_sequences_to_the_controller_follow_the_state_machine() {
    fuzz(Kind::Controller);
}

#[test]
fn random_call_sequences_to_the_plant_follow_the_state_machine() {
    fuzz(Kind::Plant);
}
