//! The `modelDescription.xml` writer (FMI 2.0 section 2.2), generated from a
//! [`ModelInfo`] with quick-xml, and the GUID derived from it.

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::model::LOG_CATEGORIES;
use super::table::{Causality, Dependencies, Initial, ModelInfo, VarType, Variable};

/// The `generationTool` attribute.
pub const GENERATION_TOOL: &str = concat!("rtoc ", env!("CARGO_PKG_VERSION"));

/// The model description of `info`, with its GUID.
pub fn model_description(info: &ModelInfo) -> String {
    write_description(info, info.guid())
}

/// The GUID of `info`: a UUID (version 8, RFC 9562) from the FNV-1a 128-bit
/// hash of the model description written with an empty GUID. Any change of
/// the interface (a variable, a start value, a unit, a description) changes it.
pub(crate) fn derive_guid(info: &ModelInfo) -> String {
    let text = write_description(info, "");
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for &b in text.as_bytes() {
        h ^= u128::from(b);
        h = h.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
    }
    let mut bytes = h.to_be_bytes();
    bytes[6] = (bytes[6] & 0x0f) | 0x80; // version 8
    bytes[8] = (bytes[8] & 0x3f) | 0x80; // variant RFC 9562
    let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

fn write_description(info: &ModelInfo, guid: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(&mut w, info, guid).expect("writing to a Vec cannot fail");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// A number as the XML wants it: the shortest text that reads back to the same `f64`.
pub(crate) fn real(x: f64) -> String {
    format!("{x:?}")
}

pub(crate) type W = Writer<Vec<u8>>;

fn write_document(w: &mut W, info: &ModelInfo, guid: &str) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let id = info.model_identifier;
    let n_events = "0";
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "2.0"))
        .with_attribute(("modelName", id))
        .with_attribute(("guid", guid))
        .with_attribute(("description", info.description))
        .with_attribute(("version", env!("CARGO_PKG_VERSION")))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "flat"))
        .with_attribute(("numberOfEventIndicators", n_events))
        .write_inner_content(|w| {
            write_co_simulation(w, id)?;
            write_units(w, info)?;
            write_type_definitions(w, info)?;
            write_log_categories(w)?;
            write_default_experiment(w, info)?;
            write_variables(w, info)?;
            write_model_structure(w, info)
        })?;
    Ok(())
}

/// Capability flags (FMI 2.0 section 4.3.1).
fn write_co_simulation(w: &mut W, id: &str) -> io::Result<()> {
    w.create_element("CoSimulation")
        .with_attribute(("modelIdentifier", id))
        .with_attribute(("needsExecutionTool", "false"))
        .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
        .with_attribute(("canInterpolateInputs", "false"))
        .with_attribute(("maxOutputDerivativeOrder", "0"))
        .with_attribute(("canRunAsynchronuously", "false"))
        .with_attribute(("canBeInstantiatedOnlyOncePerProcess", "false"))
        .with_attribute(("canNotUseMemoryManagementFunctions", "true"))
        .with_attribute(("canGetAndSetFMUstate", "true"))
        .with_attribute(("canSerializeFMUstate", "true"))
        .with_attribute(("providesDirectionalDerivative", "false"))
        .write_empty()?;
    Ok(())
}

pub(crate) fn write_units(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in info.units {
                w.create_element("Unit")
                    .with_attribute(("name", u.name))
                    .write_inner_content(|w| {
                        let mut base = w.create_element("BaseUnit");
                        for (name, exp) in [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)] {
                            if exp != 0 {
                                base = base.with_attribute((name, exp.to_string().as_str()));
                            }
                        }
                        base.write_empty()?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_type_definitions(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    if info.enumerations.is_empty() {
        return Ok(());
    }
    w.create_element("TypeDefinitions")
        .write_inner_content(|w| {
            for e in info.enumerations {
                w.create_element("SimpleType")
                    .with_attribute(("name", e.name))
                    .with_attribute(("description", e.description))
                    .write_inner_content(|w| {
                        w.create_element("Enumeration").write_inner_content(|w| {
                            for (i, item) in e.items.iter().enumerate() {
                                w.create_element("Item")
                                    .with_attribute(("name", item.name))
                                    .with_attribute(("value", (i + 1).to_string().as_str()))
                                    .with_attribute(("description", item.description))
                                    .write_empty()?;
                            }
                            Ok(())
                        })?;
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `<DefaultExperiment>`: the same element in FMI 2.0 and 3.0.
pub(crate) fn write_default_experiment(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let d = &info.default_experiment;
    w.create_element("DefaultExperiment")
        .with_attribute(("startTime", real(d.start_time).as_str()))
        .with_attribute(("stopTime", real(d.stop_time).as_str()))
        .with_attribute(("stepSize", real(d.step_size).as_str()))
        .write_empty()?;
    Ok(())
}

fn write_log_categories(w: &mut W) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for c in LOG_CATEGORIES {
            w.create_element("Category")
                .with_attribute(("name", c.name))
                .with_attribute(("description", c.description))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn write_variables(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            for (vr, v) in info.variables.iter().enumerate() {
                w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
                    " index {} ",
                    vr + 1
                ))))?;
                write_variable(w, info, vr, v)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_variable(w: &mut W, info: &ModelInfo, vr: usize, v: &Variable) -> io::Result<()> {
    let mut e = w
        .create_element("ScalarVariable")
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.to_string().as_str()))
        .with_attribute(("description", v.description))
        .with_attribute(("causality", v.causality.as_str()))
        .with_attribute(("variability", v.variability.as_str()));
    if let Some(i) = v.initial {
        e = e.with_attribute(("initial", i.as_str()));
    }
    e.write_inner_content(|w| {
        let (tag, start, declared) = match v.ty {
            VarType::Real { start } => ("Real", start.map(real), None),
            VarType::Integer { start } => ("Integer", start.map(|s| s.to_string()), None),
            VarType::Boolean { start } => ("Boolean", start.map(|s| s.to_string()), None),
            VarType::String { start } => ("String", start.map(str::to_string), None),
            VarType::Enumeration { type_name, start } => {
                let value = info
                    .enumeration(type_name)
                    .zip(start)
                    .and_then(|(t, s)| t.value_of(s));
                ("Enumeration", value.map(|x| x.to_string()), Some(type_name))
            }
        };
        let mut t = w.create_element(tag);
        if let Some(d) = declared {
            t = t.with_attribute(("declaredType", d));
        }
        if let Some(u) = v.unit {
            t = t.with_attribute(("unit", u));
        }
        let integer = matches!(v.ty, VarType::Integer { .. });
        let bound = |x: f64| {
            if integer {
                (x as i64).to_string()
            } else {
                real(x)
            }
        };
        if let Some(m) = v.min {
            t = t.with_attribute(("min", bound(m).as_str()));
        }
        if let Some(m) = v.max {
            t = t.with_attribute(("max", bound(m).as_str()));
        }
        if let Some(s) = &start {
            t = t.with_attribute(("start", s.as_str()));
        }
        t.write_empty()?;
        Ok(())
    })?;
    Ok(())
}

/// `ModelStructure` (FMI 2.0 section 2.2.8): every output with its direct
/// dependencies on inputs, and the initial unknowns (outputs and calculated
/// parameters with `initial` calculated/approx), whose dependencies are left
/// out: they may depend on every known.
fn write_model_structure(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let inputs: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(i, _)| i + 1)
        .collect();
    let index_of = |name: &str| {
        info.vr(name)
            .map(|vr| vr as usize + 1)
            .expect("checked table")
    };
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            w.create_element("Outputs").write_inner_content(|w| {
                for (i, v) in info.variables.iter().enumerate() {
                    if v.causality != Causality::Output {
                        continue;
                    }
                    let deps: Vec<usize> = match v.dependencies {
                        Dependencies::AllInputs => inputs.clone(),
                        Dependencies::Inputs(names) => names.iter().map(|n| index_of(n)).collect(),
                    };
                    let list: Vec<String> = deps.iter().map(usize::to_string).collect();
                    let kinds = vec!["dependent"; deps.len()];
                    w.create_element("Unknown")
                        .with_attribute(("index", (i + 1).to_string().as_str()))
                        .with_attribute(("dependencies", list.join(" ").as_str()))
                        .with_attribute(("dependenciesKind", kinds.join(" ").as_str()))
                        .write_empty()?;
                }
                Ok(())
            })?;
            let initial: Vec<usize> = info
                .variables
                .iter()
                .enumerate()
                .filter(|(_, v)| {
                    matches!(
                        v.causality,
                        Causality::Output | Causality::CalculatedParameter
                    ) && matches!(v.initial, Some(Initial::Calculated | Initial::Approx))
                })
                .map(|(i, _)| i + 1)
                .collect();
            if !initial.is_empty() {
                w.create_element("InitialUnknowns")
                    .write_inner_content(|w| {
                        for i in &initial {
                            w.create_element("Unknown")
                                .with_attribute(("index", i.to_string().as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}
