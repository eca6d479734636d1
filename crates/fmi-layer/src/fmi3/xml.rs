//! The FMI 3.0 `modelDescription.xml` (FMI 3.0 section 2.4), from the same
//! [`ModelInfo`] as the 2.0 one ([`crate::xml`]): the same variables, value
//! references, units, enumerations, start values and ranges, in the 3.0
//! elements, plus the independent variable `time` ([`super::time_vr`]).

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::{for_fmi3, time_vr, type_name};
use crate::model::LOG_CATEGORIES;
use crate::table::{Causality, Dependencies, Initial, ModelInfo, VarType, Variable};
use crate::xml::{GENERATION_TOOL, W, real, write_default_experiment, write_units};

/// The FMI 3.0 model description of `info`. Its `instantiationToken` is the
/// 2.0 GUID ([`ModelInfo::guid`]): one derivation, so that a change of the
/// table changes both and an FMU state moves between the two builds.
pub fn model_description(info: &ModelInfo) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_document(&mut w, info).expect("writing to a Vec cannot fail");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

fn write_document(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let id = info.model_identifier;
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", "3.0"))
        .with_attribute(("modelName", id))
        .with_attribute(("instantiationToken", info.guid()))
        .with_attribute(("description", for_fmi3(info.description).as_str()))
        .with_attribute(("version", env!("CARGO_PKG_VERSION")))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "flat"))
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

/// Capability flags (FMI 3.0, `<CoSimulation>`): those of the 2.0 build, and
/// neither intermediate update nor event mode.
fn write_co_simulation(w: &mut W, id: &str) -> io::Result<()> {
    w.create_element("CoSimulation")
        .with_attribute(("modelIdentifier", id))
        .with_attribute(("needsExecutionTool", "false"))
        .with_attribute(("canBeInstantiatedOnlyOncePerProcess", "false"))
        .with_attribute(("canGetAndSetFMUState", "true"))
        .with_attribute(("canSerializeFMUState", "true"))
        .with_attribute(("providesDirectionalDerivatives", "false"))
        .with_attribute(("providesAdjointDerivatives", "false"))
        .with_attribute(("providesPerElementDependencies", "false"))
        .with_attribute(("canHandleVariableCommunicationStepSize", "true"))
        .with_attribute(("maxOutputDerivativeOrder", "0"))
        .with_attribute(("providesIntermediateUpdate", "false"))
        .with_attribute(("mightReturnEarlyFromDoStep", "false"))
        .with_attribute(("canReturnEarlyAfterIntermediateUpdate", "false"))
        .with_attribute(("hasEventMode", "false"))
        .with_attribute(("providesEvaluateDiscreteStates", "false"))
        .write_empty()?;
    Ok(())
}

/// The enumerations as `EnumerationType`s, items numbered 1, 2, ... as in 2.0.
fn write_type_definitions(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    if info.enumerations.is_empty() {
        return Ok(());
    }
    w.create_element("TypeDefinitions")
        .write_inner_content(|w| {
            for e in info.enumerations {
                w.create_element("EnumerationType")
                    .with_attribute(("name", e.name))
                    .with_attribute(("description", for_fmi3(e.description).as_str()))
                    .write_inner_content(|w| {
                        for (i, item) in e.items.iter().enumerate() {
                            w.create_element("Item")
                                .with_attribute(("name", item.name))
                                .with_attribute(("value", (i + 1).to_string().as_str()))
                                .with_attribute((
                                    "description",
                                    for_fmi3(item.description).as_str(),
                                ))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_log_categories(w: &mut W) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for c in LOG_CATEGORIES {
            w.create_element("Category")
                .with_attribute(("name", c.name))
                .with_attribute(("description", for_fmi3(c.description).as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

fn write_variables(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            let mut time = w
                .create_element("Float64")
                .with_attribute(("name", "time"))
                .with_attribute(("valueReference", time_vr(info).to_string().as_str()))
                .with_attribute(("description", "Simulation time."))
                .with_attribute(("causality", "independent"))
                .with_attribute(("variability", "continuous"));
            if info.units.iter().any(|u| u.name == "s") {
                time = time.with_attribute(("unit", "s"));
            }
            time.write_empty()?;
            for (vr, v) in info.variables.iter().enumerate() {
                write_variable(w, info, vr, v)?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_variable(w: &mut W, info: &ModelInfo, vr: usize, v: &Variable) -> io::Result<()> {
    let description = for_fmi3(v.description);
    let mut e = w
        .create_element(type_name(&v.ty))
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.to_string().as_str()))
        .with_attribute(("description", description.as_str()))
        .with_attribute(("causality", v.causality.as_str()))
        .with_attribute(("variability", v.variability.as_str()));
    if let Some(i) = v.initial {
        e = e.with_attribute(("initial", i.as_str()));
    }
    if let VarType::Enumeration { type_name, .. } = v.ty {
        e = e.with_attribute(("declaredType", type_name));
    }
    if let Some(u) = v.unit {
        e = e.with_attribute(("unit", u));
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
        e = e.with_attribute(("min", bound(m).as_str()));
    }
    if let Some(m) = v.max {
        e = e.with_attribute(("max", bound(m).as_str()));
    }
    let start = match v.ty {
        VarType::Real { start } => start.map(real),
        VarType::Integer { start } => start.map(|s| s.to_string()),
        VarType::Boolean { start } => start.map(|s| s.to_string()),
        VarType::Enumeration { type_name, start } => info
            .enumeration(type_name)
            .zip(start)
            .and_then(|(t, s)| t.value_of(s))
            .map(|x| x.to_string()),
        // FMI 3.0: a String's start is a `<Start value=.../>` child.
        VarType::String { start } => {
            return match start {
                Some(s) => e
                    .write_inner_content(|w| {
                        w.create_element("Start")
                            .with_attribute(("value", s))
                            .write_empty()?;
                        Ok(())
                    })
                    .map(|_| ()),
                None => e.write_empty().map(|_| ()),
            };
        }
    };
    if let Some(s) = &start {
        e = e.with_attribute(("start", s.as_str()));
    }
    e.write_empty()?;
    Ok(())
}

/// `ModelStructure` (FMI 3.0, `<Output>`/`<InitialUnknown>`): every output with its direct
/// dependencies on inputs (by value reference), and the initial unknowns
/// (outputs and calculated parameters with `initial` calculated/approx),
/// whose dependencies are left out: they may depend on every known.
fn write_model_structure(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let inputs: Vec<usize> = info
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Input)
        .map(|(vr, _)| vr)
        .collect();
    let vr_of = |name: &str| info.vr(name).expect("checked table") as usize;
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for (vr, v) in info.variables.iter().enumerate() {
                if v.causality != Causality::Output {
                    continue;
                }
                let deps: Vec<usize> = match v.dependencies {
                    Dependencies::AllInputs => inputs.clone(),
                    Dependencies::Inputs(names) => names.iter().map(|n| vr_of(n)).collect(),
                };
                let list: Vec<String> = deps.iter().map(usize::to_string).collect();
                let kinds = vec!["dependent"; deps.len()];
                w.create_element("Output")
                    .with_attribute(("valueReference", vr.to_string().as_str()))
                    .with_attribute(("dependencies", list.join(" ").as_str()))
                    .with_attribute(("dependenciesKind", kinds.join(" ").as_str()))
                    .write_empty()?;
            }
            for (vr, v) in info.variables.iter().enumerate() {
                let unknown = matches!(
                    v.causality,
                    Causality::Output | Causality::CalculatedParameter
                ) && matches!(v.initial, Some(Initial::Calculated | Initial::Approx));
                if unknown {
                    w.create_element("InitialUnknown")
                        .with_attribute(("valueReference", vr.to_string().as_str()))
                        .write_empty()?;
                }
            }
            Ok(())
        })?;
    Ok(())
}
