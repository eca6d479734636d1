//! What the bad-input battery ([`crate::cases`]) needs of an instance, so
//! that the same cases run against the FMI 2.0 builds ([`Fmu`]) and the
//! FMI 3.0 builds ([`crate::fmi3::Fmu3`]).

use fmi_runtime::Status;
use fmi_schema::Variable;

use crate::api::Kind;
use crate::fmu::{Fmu, Message, Val};

/// One instance of either standard, driven through its C API.
pub trait Importer: Sized {
    /// A fresh instance of `kind`, logging on.
    fn fresh(kind: Kind) -> Self;
    /// The FMU.
    fn kind(&self) -> Kind;
    /// Sets the experiment and enters initialisation mode
    /// (`fmi2SetupExperiment` + `fmi2EnterInitializationMode`, or
    /// `fmi3EnterInitializationMode`).
    fn start(&self, start: f64) -> Status;
    /// Leaves initialisation mode.
    fn exit_init(&self) -> Status;
    /// One step.
    fn step(&self, t: f64, h: f64) -> Status;
    /// Back to the start values.
    fn reset(&self) -> Status;
    /// Sets `name` by the function of its type.
    fn set(&self, name: &str, value: &Val) -> Status;
    /// The value of `vr` (the table's value references) as bits, with the
    /// status of the read: Reals' bits, Integers and enumeration items as
    /// `u32`, Booleans 0/1, a hash of a String.
    fn bits(&self, vr: u32) -> (Status, u64);
    /// The messages logged so far.
    fn messages(&self) -> Vec<Message>;
    /// Forgets the messages.
    fn clear(&self);

    /// The error messages, one per line.
    fn errors(&self) -> String {
        let m: Vec<String> = self
            .messages()
            .into_iter()
            .filter(Message::is_error)
            .map(|m| m.text)
            .collect();
        m.join("\n")
    }

    /// The value reference and row of `name`.
    fn var(&self, name: &str) -> (u32, &'static Variable) {
        let info = self.kind().info();
        let vr = info
            .vr(name)
            .unwrap_or_else(|| panic!("{}: no variable `{name}`", self.kind().name()));
        (vr, info.variable(vr).expect("vr from the table"))
    }

    /// Every variable of the table as [`bits`](Importer::bits), in value-reference order.
    fn snapshot(&self) -> Vec<u64> {
        (0..self.kind().info().variables.len() as u32)
            .map(|vr| {
                let (s, x) = self.bits(vr);
                assert_eq!(s, Status::OK, "reading vr {vr}: {:#?}", self.messages());
                x
            })
            .collect()
    }
}

/// The hash of a String in a snapshot (FNV-1a).
pub fn string_bits(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x100_0000_01b3)
    })
}

impl Importer for Fmu {
    fn fresh(kind: Kind) -> Self {
        Fmu::new(kind)
    }

    fn kind(&self) -> Kind {
        self.kind
    }

    fn start(&self, start: f64) -> Status {
        match self.setup(start, None) {
            Status::OK => self.enter_init(),
            other => other,
        }
    }

    fn exit_init(&self) -> Status {
        Fmu::exit_init(self)
    }

    fn step(&self, t: f64, h: f64) -> Status {
        Fmu::step(self, t, h)
    }

    fn reset(&self) -> Status {
        Fmu::reset(self)
    }

    fn set(&self, name: &str, value: &Val) -> Status {
        Fmu::set(self, name, value)
    }

    fn bits(&self, vr: u32) -> (Status, u64) {
        use fmi_schema::VarType;
        match self.kind.info().variable(vr).expect("in table").ty {
            VarType::Real { .. } => {
                let (s, x) = self.get_real_vr(vr);
                (s, x.to_bits())
            }
            VarType::Integer { .. } | VarType::Enumeration { .. } => {
                let (s, x) = self.get_integer_vr(vr);
                (s, x as u32 as u64)
            }
            VarType::Boolean { .. } => {
                let (s, x) = self.get_boolean_vr(vr);
                (s, x as u64)
            }
            VarType::String { .. } => {
                let (s, x) = self.get_string_vr(vr);
                (s, string_bits(&x))
            }
        }
    }

    fn messages(&self) -> Vec<Message> {
        Fmu::messages(self)
    }

    fn clear(&self) {
        Fmu::clear(self)
    }
}
