//! One FMU loaded through the `fmi` crate, and its co-simulation instances.
//!
//! [`Fmu`] unpacks the archive once and reads its variables; [`Slave`] is
//! an instance with calls by value reference (for the per-step exchange)
//! and by name (for setting parameters once). `fmi2Warning` counts as
//! success; `fmi2Discard`, `fmi2Error` and `fmi2Fatal` become an
//! [`Error::Call`] naming the instance and the function.

use std::ffi::CString;
use std::path::{Path, PathBuf};

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, FmuState, InstanceCS};
use fmi::fmi2::{Fmi2Error, Fmi2Res};
use fmi::traits::{FmiImport, FmiStatus};

use crate::description::{Kind, Variable, Variables};
use crate::error::{Error, Result};
use crate::value::Value;

/// An unpacked FMU and its variables.
#[derive(Debug)]
pub struct Fmu {
    name: String,
    path: PathBuf,
    import: Fmi2Import,
    variables: Variables,
}

impl Fmu {
    /// Unpacks and reads the FMU at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref().to_path_buf();
        if !path.is_file() {
            return Err(Error::Missing(path));
        }
        let import: Fmi2Import = fmi::import::from_path(&path).map_err(|e| Error::Load {
            path: path.clone(),
            message: e.to_string(),
        })?;
        let name = import.model_description().model_name.clone();
        let xml_path = import.archive_path().join("modelDescription.xml");
        let description = |message: String| Error::Description {
            fmu: name.clone(),
            message,
        };
        let xml = std::fs::read_to_string(&xml_path)
            .map_err(|e| description(format!("{}: {e}", xml_path.display())))?;
        let variables = Variables::parse(&xml).map_err(description)?;
        Ok(Self {
            name,
            path,
            import,
            variables,
        })
    }

    /// The model name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The `.fmu` file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The GUID of the model description.
    pub fn guid(&self) -> &str {
        &self.import.model_description().guid
    }

    /// Every declared variable.
    pub fn variables(&self) -> &Variables {
        &self.variables
    }

    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Result<&Variable> {
        self.variables
            .get(name)
            .ok_or_else(|| Error::UnknownVariable {
                fmu: self.name.clone(),
                name: name.to_owned(),
            })
    }

    /// The value reference of `name`.
    pub fn vr(&self, name: &str) -> Result<u32> {
        self.variable(name).map(|v| v.vr)
    }

    /// A new co-simulation instance (`fmi2Instantiate`), logging off.
    pub fn instantiate(&self, instance_name: &str) -> Result<Slave<'_>> {
        let instance = self
            .import
            .instantiate_cs(instance_name, false, false)
            .map_err(|e| Error::Call {
                instance: instance_name.to_owned(),
                function: "fmi2Instantiate",
                status: e.to_string(),
            })?;
        Ok(Slave {
            fmu: self,
            instance,
            name: instance_name.to_owned(),
        })
    }
}

/// An FMU state saved by one [`Slave`] (`fmi2GetFMUstate`), valid for
/// that instance only; freed with it.
pub struct State(FmuState);

impl std::fmt::Debug for State {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("State")
    }
}

/// A co-simulation instance of an [`Fmu`].
#[derive(Debug)]
pub struct Slave<'a> {
    fmu: &'a Fmu,
    instance: InstanceCS,
    name: String,
}

impl Slave<'_> {
    fn check(
        &self,
        function: &'static str,
        r: std::result::Result<Fmi2Res, Fmi2Error>,
    ) -> Result<()> {
        match r {
            Ok(_) => Ok(()),
            Err(e) => Err(self.call_error(function, &e)),
        }
    }

    /// The FMU it is an instance of.
    pub fn fmu(&self) -> &Fmu {
        self.fmu
    }

    /// `fmi2SetupExperiment` then `fmi2EnterInitializationMode`.
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<()> {
        let r = self.instance.setup_experiment(tolerance, start, stop);
        self.check("fmi2SetupExperiment", r)?;
        let r = Common::enter_initialization_mode(&mut self.instance);
        self.check("fmi2EnterInitializationMode", r)
    }

    /// `fmi2ExitInitializationMode` (where the FMUs validate their parameters).
    pub fn exit_initialization(&mut self) -> Result<()> {
        let r = Common::exit_initialization_mode(&mut self.instance);
        self.check("fmi2ExitInitializationMode", r)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<()> {
        let r = Common::terminate(&mut self.instance);
        self.check("fmi2Terminate", r)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<()> {
        let r = Common::reset(&mut self.instance);
        self.check("fmi2Reset", r)
    }

    /// `fmi2GetFMUstate`: the whole instance now, into `slot` (a state
    /// this instance saved before, reused, or a new one).
    pub fn save_state(&mut self, slot: &mut Option<State>) -> Result<()> {
        match slot {
            Some(State(state)) => {
                let r = self.instance.update_fmu_state(state).ok();
                self.check("fmi2GetFMUstate", r)
            }
            None => {
                let r = self.instance.get_fmu_state();
                let state = r.map_err(|e| self.call_error("fmi2GetFMUstate", &e))?;
                *slot = Some(State(state));
                Ok(())
            }
        }
    }

    /// `fmi2SetFMUstate` of a state this instance saved.
    pub fn restore_state(&mut self, state: &State) -> Result<()> {
        let r = self.instance.set_fmu_state(&state.0).ok();
        self.check("fmi2SetFMUstate", r)
    }

    /// `fmi2SerializeFMUstate` of a state this instance saved.
    pub fn serialize_state(&mut self, state: &State) -> Result<Vec<u8>> {
        let r = self.instance.serialize_fmu_state(&state.0);
        r.map_err(|e| self.call_error("fmi2SerializeFMUstate", &e))
    }

    /// `fmi2DeSerializeFMUstate`: a new state of this instance from bytes.
    pub fn deserialize_state(&mut self, bytes: &[u8]) -> Result<State> {
        let r = self.instance.deserialize_fmu_state(bytes);
        r.map(State)
            .map_err(|e| self.call_error("fmi2DeSerializeFMUstate", &e))
    }

    fn call_error(&self, function: &'static str, e: &Fmi2Error) -> Error {
        Error::Call {
            instance: self.name.clone(),
            function,
            status: format!("fmi2{e:?}"),
        }
    }

    /// `fmi2DoStep` from `t` by `h`.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<()> {
        let r = self.instance.do_step(t, h, true);
        self.check("fmi2DoStep", r)
    }

    /// `fmi2SetReal`.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<()> {
        let r = self.instance.set_real(vrs, values);
        self.check("fmi2SetReal", r)
    }

    /// `fmi2GetReal`.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<()> {
        let r = self.instance.get_real(vrs, values);
        self.check("fmi2GetReal", r)
    }

    /// `fmi2SetInteger`.
    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<()> {
        let r = self.instance.set_integer(vrs, values);
        self.check("fmi2SetInteger", r)
    }

    /// `fmi2GetInteger`.
    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = self.instance.get_integer(vrs, values);
        self.check("fmi2GetInteger", r)
    }

    /// `fmi2GetBoolean` (FMI's `fmi2Boolean` is an `int`: 0 = false).
    #[inline]
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<()> {
        let r = self.instance.get_boolean(vrs, values);
        self.check("fmi2GetBoolean", r)
    }

    /// Sets the variable `name` to `value`, converted to its declared type
    /// (an enumeration item by name or by value, checked against the items).
    pub fn set(&mut self, name: &str, value: &Value) -> Result<()> {
        let fmu = self.fmu;
        let var = fmu.variable(name)?;
        let wrong = || Error::WrongType {
            fmu: fmu.name.clone(),
            name: name.to_owned(),
            expected: var.kind.type_name().to_owned(),
            got: value.describe(),
        };
        let vr = [var.vr];
        match (&var.kind, value) {
            (Kind::Real, Value::Real(x)) => self.set_real(&vr, &[*x]),
            #[allow(clippy::cast_precision_loss)] // integers typed into a Real field
            (Kind::Real, Value::Integer(i)) => self.set_real(&vr, &[*i as f64]),
            (Kind::Integer, Value::Integer(i)) => {
                let i = i32::try_from(*i).map_err(|_| wrong())?;
                self.set_integer(&vr, &[i])
            }
            (Kind::Boolean, Value::Boolean(b)) => {
                let r = self.instance.set_boolean(&vr, &[i32::from(*b)]);
                self.check("fmi2SetBoolean", r)
            }
            (Kind::String, Value::Text(s)) => {
                let s = CString::new(s.as_str()).map_err(|_| wrong())?;
                let r = self.instance.set_string(&vr, &[s]);
                self.check("fmi2SetString", r.map(|()| Fmi2Res::OK))
            }
            (Kind::Enumeration(items), Value::Text(_) | Value::Integer(_)) => {
                let item = item_value(fmu, var, items, value)?;
                self.set_integer(&vr, &[item])
            }
            _ => Err(wrong()),
        }
    }

    /// The value of a `Real` variable by name (not for the per-step path).
    pub fn real(&mut self, name: &str) -> Result<f64> {
        let mut x = [0.0];
        self.get_real(&[self.fmu.vr(name)?], &mut x)?;
        Ok(x[0])
    }
}

/// The integer value of an enumeration item given by name or value.
fn item_value(fmu: &Fmu, var: &Variable, items: &[(String, i32)], value: &Value) -> Result<i32> {
    let found = match value {
        Value::Text(s) => items.iter().find(|(n, _)| n == s),
        Value::Integer(i) => items.iter().find(|(_, v)| i64::from(*v) == *i),
        _ => None,
    };
    found.map(|(_, v)| *v).ok_or_else(|| Error::UnknownItem {
        fmu: fmu.name.clone(),
        name: var.name.clone(),
        item: match value {
            Value::Text(s) => s.clone(),
            other => other.describe(),
        },
        items: items.iter().map(|(n, v)| format!("{n} = {v}")).collect(),
    })
}
