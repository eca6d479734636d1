//! The bad-input battery: the cases and how one is run.
//!
//! Cases come from two places (see `bad_input.json`, "about"):
//! * the variable tables: for every settable Real `NaN`, `±inf` and values
//!   just past its declared `min`/`max`; for every Integer values past its
//!   bounds; for every Enumeration values that are not items. A new variable
//!   is covered without any edit;
//! * `bad_input.json`: the constraints the tables cannot express (`mass > 0`,
//!   `nu_min <= nu_max`, malformed `density_samples`, ...), each with the
//!   settings that make the variable matter. Every parameter and input must
//!   have an entry there (a list of cases or the reason it needs none).
//!
//! A case passes when the bad value is answered with `fmi2Error` at the
//! expected call, the logged error names the variable, the value and the
//! allowed range, a rejected `fmi2Set` leaves the old value in place, and
//! after `fmi2Reset` the same instance runs a good simulation bit-identical
//! to a fresh instance's. The cases run against either build through an
//! [`Importer`]: the FMI 2.0 [`Fmu`](crate::Fmu) or the FMI 3.0
//! [`Fmu3`](crate::fmi3::Fmu3) (the same errors, under FMI 3.0's function names).

use std::collections::BTreeMap;

use fmi_schema::{Causality, VarType, Variable};
use serde_json::Value as Json;

use crate::Status;
use crate::api::{Kind, root};
use crate::fmu::Val;
use crate::importer::Importer;

/// Where the error must show up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// At the `fmi2Set*` call itself.
    Set,
    /// At `fmi2ExitInitializationMode` (the model validates).
    Init,
    /// At the first `fmi2DoStep` (an input that is checked against parameters).
    Step,
}

/// One bad input.
#[derive(Clone, Debug)]
pub struct Case {
    /// The FMU.
    pub kind: Kind,
    /// The variable set to the bad value.
    pub variable: String,
    /// The bad value.
    pub value: Val,
    /// Good settings applied first, in order.
    pub context: Vec<(String, Val)>,
    /// Where the error must show.
    pub stage: Stage,
    /// The variable the message must name (in backquotes).
    pub names: String,
    /// The value as the message must print it.
    pub shown: String,
    /// A fragment of the allowed range the message must contain.
    pub allowed: String,
    /// `"table"` or `"bad_input.json"`.
    pub source: &'static str,
}

impl Case {
    /// A one-line description.
    pub fn label(&self) -> String {
        let ctx: Vec<String> = self
            .context
            .iter()
            .map(|(n, v)| format!("{n} = {v:?}"))
            .collect();
        format!(
            "{}: {} = {:?}{} ({}, {:?})",
            self.kind.name(),
            self.variable,
            self.value,
            if ctx.is_empty() {
                String::new()
            } else {
                format!(" with {}", ctx.join(", "))
            },
            self.source,
            self.stage
        )
    }
}

/// Whether the battery covers `v`: parameters and inputs (what a user sets).
pub fn settable(v: &Variable) -> bool {
    matches!(v.causality, Causality::Parameter | Causality::Input)
}

/// How the layer prints a declared bound (`"-inf"`/`"inf"` when absent).
fn bound(b: Option<f64>, none: &str) -> String {
    b.map_or(none.to_string(), |x| x.to_string())
}

/// The cases the table of `kind` implies.
pub fn table_cases(kind: Kind) -> Vec<Case> {
    let info = kind.info();
    let mut out = Vec::new();
    for v in info.variables.iter().filter(|v| settable(v)) {
        let range = format!("[{}, {}]", bound(v.min, "-inf"), bound(v.max, "inf"));
        let mut push = |value: Val, allowed: String| {
            out.push(Case {
                kind,
                variable: v.name.to_string(),
                shown: value.shown(),
                value,
                context: Vec::new(),
                stage: Stage::Set,
                names: v.name.to_string(),
                allowed,
                source: "table",
            });
        };
        match v.ty {
            VarType::Real { .. } => {
                // A non-finite value: the message says it must be finite and,
                // when the table declares one, gives the range.
                let finite = if v.min.is_some() || v.max.is_some() {
                    format!("finite number in the allowed range {range}")
                } else {
                    "finite number".to_string()
                };
                for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                    push(Val::Real(x), finite.clone());
                }
                if let Some(lo) = v.min {
                    push(Val::Real(lo - 1.0), format!("allowed range {range}"));
                    push(Val::Real(-f64::MAX), format!("allowed range {range}"));
                }
                if let Some(hi) = v.max {
                    push(Val::Real(hi + 1.0), format!("allowed range {range}"));
                    push(Val::Real(f64::MAX), format!("allowed range {range}"));
                }
            }
            VarType::Integer { .. } => {
                if let Some(lo) = v.min.filter(|lo| *lo > f64::from(i32::MIN)) {
                    push(Val::Int(lo as i32 - 1), format!("allowed range {range}"));
                    push(Val::Int(i32::MIN), format!("allowed range {range}"));
                }
                if let Some(hi) = v.max.filter(|hi| *hi < f64::from(i32::MAX)) {
                    push(Val::Int(hi as i32 + 1), format!("allowed range {range}"));
                    push(Val::Int(i32::MAX), format!("allowed range {range}"));
                }
            }
            VarType::Enumeration { type_name, .. } => {
                let e = info.enumeration(type_name).expect("declared");
                let n = e.items.len() as i32;
                for x in [0, n + 1, -1, i32::MIN, i32::MAX] {
                    push(Val::Int(x), format!("allowed {}", e.allowed()));
                }
            }
            VarType::Boolean { .. } | VarType::String { .. } => {}
        }
    }
    out
}

/// `bad_input.json`, parsed.
pub fn json() -> Json {
    let path = root().join("crates/reliability/bad_input.json");
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A JSON value as a value of variable `name` of `kind`.
fn val(kind: Kind, name: &str, x: &Json) -> Val {
    let info = kind.info();
    let v = info
        .variable(
            info.vr(name)
                .unwrap_or_else(|| panic!("bad_input.json: {} has no `{name}`", kind.name())),
        )
        .expect("in table");
    match (v.ty, x) {
        (VarType::Real { .. }, Json::Number(n)) => Val::Real(n.as_f64().expect("a number")),
        (VarType::Integer { .. }, Json::Number(n)) => {
            Val::Int(n.as_i64().expect("an integer") as i32)
        }
        (VarType::Enumeration { .. }, Json::String(s)) => Val::Item(s.clone()),
        (VarType::Enumeration { .. }, Json::Number(n)) => {
            Val::Int(n.as_i64().expect("an integer") as i32)
        }
        (VarType::String { .. }, Json::String(s)) => Val::Str(s.clone()),
        (VarType::Boolean { .. }, Json::Bool(b)) => Val::Bool(*b),
        (ty, x) => panic!("bad_input.json: `{name}` is {}, cannot take {x}", ty.name()),
    }
}

/// A number as the FMU's messages print it (Rust `Display`), other text as it is.
fn shown(text: &str) -> String {
    text.parse::<f64>()
        .map_or_else(|_| text.to_string(), |x| x.to_string())
}

/// The entries of `bad_input.json` for `kind`: variable → list of cases, or
/// the reason it needs none.
pub fn json_entries(kind: Kind) -> BTreeMap<String, Json> {
    let all = json();
    let section = all
        .get(kind.name())
        .and_then(Json::as_object)
        .unwrap_or_else(|| panic!("bad_input.json: no section {}", kind.name()));
    section
        .iter()
        .map(|(k, v)| (k.clone(), v.clone()))
        .collect()
}

/// The cases of `bad_input.json` for `kind`.
pub fn json_cases(kind: Kind) -> Vec<Case> {
    let mut out = Vec::new();
    for (name, entry) in json_entries(kind) {
        let Some(list) = entry.as_array() else {
            continue;
        };
        for c in list {
            let get = |k: &str| c.get(k);
            let value = val(kind, &name, get("value").expect("a value"));
            let context = get("context")
                .and_then(Json::as_object)
                .map(|m| {
                    m.iter()
                        .map(|(n, x)| (n.clone(), val(kind, n, x)))
                        .collect()
                })
                .unwrap_or_default();
            let stage = match get("stage").and_then(Json::as_str).unwrap_or("init") {
                "init" => Stage::Init,
                "set" => Stage::Set,
                "step" => Stage::Step,
                other => panic!("bad_input.json: `{name}`: unknown stage {other}"),
            };
            let text = |k: &str| get(k).and_then(Json::as_str).map(str::to_string);
            out.push(Case {
                kind,
                variable: name.clone(),
                shown: text("shown").map_or_else(|| value.shown(), |s| shown(&s)),
                value,
                context,
                stage,
                names: text("names").unwrap_or_else(|| name.clone()),
                allowed: text("allowed").expect("an allowed fragment"),
                source: "bad_input.json",
            });
        }
    }
    out
}

/// Every case of `kind`.
pub fn all_cases(kind: Kind) -> Vec<Case> {
    let mut cases = table_cases(kind);
    cases.extend(json_cases(kind));
    cases
}

/// The steps of the good run after the reset.
pub const GOOD_STEPS: u32 = 40;

/// A good simulation: start values plus `context`, [`GOOD_STEPS`] steps of
/// 1 ms with a moving input; returns every variable's bits after each step.
pub fn good_run<F: Importer>(f: &F, context: &[(String, Val)]) -> Result<Vec<Vec<u64>>, String> {
    let check = |s: Status, what: &str| {
        if s == Status::OK {
            Ok(())
        } else {
            Err(format!("{what} returned {s:?}; log {:#?}", f.messages()))
        }
    };
    check(f.start(0.0), "entering initialisation mode")?;
    for (name, v) in context {
        check(f.set(name, v), &format!("setting {name}"))?;
    }
    check(f.exit_init(), "fmi2ExitInitializationMode")?;
    let mut out = Vec::new();
    for n in 0..GOOD_STEPS {
        let t = f64::from(n) * 1e-3;
        let input = match f.kind() {
            Kind::Plant => ("force", 0.9 * (f64::from(n) / 5.0).sin() + 0.5),
            Kind::Controller => ("position", 0.01 * f64::from(n)),
        };
        check(f.set(input.0, &Val::Real(input.1)), input.0)?;
        check(f.step(t, 1e-3), "fmi2DoStep")?;
        out.push(f.snapshot());
    }
    Ok(out)
}

/// The value of `name` as the FMU reports it (bits, for comparisons).
fn current<F: Importer>(f: &F, name: &str) -> (Status, u64) {
    f.bits(f.var(name).0)
}

/// The ways a value can appear in a message: as given, and for a number
/// its plain (`Display`) and scientific (`{:e}`) forms.
pub fn number_forms(shown: &str) -> Vec<String> {
    let mut forms = vec![shown.to_string()];
    if let Ok(x) = shown.parse::<f64>() {
        forms.push(x.to_string());
        forms.push(format!("{x:e}"));
    }
    forms
}

/// What one case did.
#[derive(Debug)]
pub struct Outcome {
    /// The error messages logged for the bad value.
    pub messages: String,
    /// FMI calls made.
    pub calls: u64,
}

/// Runs one case on a fresh instance of `F`; `reference` is the good run of a
/// fresh instance with the case's context. Returns what went wrong, if anything.
pub fn run<F: Importer>(case: &Case, reference: &[Vec<u64>]) -> Result<Outcome, String> {
    let f = F::fresh(case.kind);
    let fail = |what: String| {
        Err(format!(
            "{}: {what}\nlog: {:#?}",
            case.label(),
            f.messages()
        ))
    };
    let mut calls = 3u64;
    if f.start(0.0) != Status::OK {
        return fail("could not enter initialisation mode".into());
    }
    for (name, v) in &case.context {
        calls += 1;
        if f.set(name, v) != Status::OK {
            return fail(format!("the context {name} = {v:?} was rejected"));
        }
    }
    let input = f.var(&case.variable).1.causality == Causality::Input;
    if input {
        // Inputs go bad in the middle of a simulation.
        calls += 3;
        if f.exit_init() != Status::OK || f.step(0.0, 1e-3) != Status::OK {
            return fail("could not start the simulation".into());
        }
    }
    let before = current(&f, &case.variable);
    f.clear();
    let set = f.set(&case.variable, &case.value);
    calls += 2;
    let status = match case.stage {
        Stage::Set => set,
        Stage::Init | Stage::Step if set != Status::OK => {
            return fail(format!(
                "the set was answered {set:?}, not at {:?}",
                case.stage
            ));
        }
        Stage::Init => {
            calls += 1;
            f.exit_init()
        }
        Stage::Step if input => {
            calls += 1;
            f.step(1e-3, 1e-3)
        }
        Stage::Step => {
            calls += 2;
            match f.exit_init() {
                Status::OK => f.step(0.0, 1e-3),
                other => return fail(format!("fmi2ExitInitializationMode returned {other:?}")),
            }
        }
    };
    if status != Status::Error {
        return fail(format!("answered {status:?}, not fmi2Error"));
    }
    let messages = f.errors();
    // A number may be shown plainly or, when very large or small, in
    // scientific notation (`rtoc::error::show`): either names the value.
    let value_shown = number_forms(&case.shown)
        .into_iter()
        .find(|s| messages.contains(s))
        .unwrap_or_else(|| case.shown.clone());
    for (what, fragment) in [
        ("the variable", format!("`{}`", case.names)),
        ("the value", value_shown),
        ("the allowed range", case.allowed.clone()),
    ] {
        if !messages.contains(&fragment) {
            return fail(format!(
                "the error message does not give {what} ({fragment:?}): {messages:?}"
            ));
        }
    }
    if case.stage == Stage::Set {
        // A rejected set changes nothing (readable in the Error state).
        let after = current(&f, &case.variable);
        calls += 2;
        if before.0 == Status::OK && after != before {
            return fail(format!(
                "the rejected value changed `{}`: {before:?} -> {after:?}",
                case.variable
            ));
        }
    }
    calls += 1;
    if f.reset() != Status::OK {
        return fail("fmi2Reset failed".into());
    }
    let again = good_run(&f, &case.context)?;
    calls += 3
        + case.context.len() as u64
        + u64::from(GOOD_STEPS) * (2 + f.kind().info().variables.len() as u64);
    if again != reference {
        let n = again.iter().zip(reference).position(|(a, b)| a != b);
        return fail(format!(
            "after fmi2Reset the good run differs from a fresh instance's (first at step {n:?})"
        ));
    }
    Ok(Outcome { messages, calls })
}
