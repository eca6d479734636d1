//! The FMI 3.0 `modelDescription.xml` (FMI 3.0 section 2.4), from the same
//! [`ModelInfo`] as the 2.0 one ([`super::fmi2`]): the same variables, value
//! references, units, enumerations, start values and ranges, in the 3.0
//! elements, plus the independent variable `time` ([`ModelInfo::time_vr`]).

use std::io;

use super::{
    GENERATION_TOOL, W, document, kinds, list, write_default_experiment, write_log_categories,
    write_units,
};
use crate::standard::Standard;
use crate::table::{ModelInfo, VarType, Variable};

/// The FMI 3.0 model description of `info`. Its `instantiationToken` is
/// [`ModelInfo::guid`], the token of the 2.0 description too: one
/// derivation over both, so that a change of either changes it and an FMU
/// state moves between the two builds.
pub fn model_description(info: &ModelInfo) -> String {
    write(info, info.guid())
}

/// The description with `token` (empty while the GUID is derived).
pub(crate) fn write(info: &ModelInfo, token: &str) -> String {
    document(|w| write_document(w, info, token))
}

fn write_document(w: &mut W, info: &ModelInfo, token: &str) -> io::Result<()> {
    let id = info.model_identifier;
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", Standard::Fmi3.version()))
        .with_attribute(("modelName", id))
        .with_attribute(("instantiationToken", token))
        .with_attribute(("description", info.description))
        .with_attribute(("version", env!("CARGO_PKG_VERSION")))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "flat"))
        .write_inner_content(|w| {
            write_co_simulation(w, id)?;
            write_units(w, info)?;
            write_type_definitions(w, info)?;
            write_log_categories(w, Standard::Fmi3)?;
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
                    .with_attribute(("description", e.description))
                    .write_inner_content(|w| {
                        for (i, item) in e.items.iter().enumerate() {
                            w.create_element("Item")
                                .with_attribute(("name", item.name))
                                .with_attribute(("value", (i + 1).to_string().as_str()))
                                .with_attribute(("description", item.description))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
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
                .with_attribute(("valueReference", info.time_vr().to_string().as_str()))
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
    let mut e = w
        .create_element(Standard::Fmi3.type_name(&v.ty))
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.to_string().as_str()))
        .with_attribute(("description", v.description))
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
    for (name, text) in [("min", v.min_text()), ("max", v.max_text())] {
        if let Some(text) = text {
            e = e.with_attribute((name, text.as_str()));
        }
    }
    match (v.ty, v.start_text(info)) {
        // FMI 3.0: a String's start is a `<Start value=.../>` child.
        (VarType::String { .. }, Some(s)) => {
            e.write_inner_content(|w| {
                w.create_element("Start")
                    .with_attribute(("value", s.as_str()))
                    .write_empty()?;
                Ok(())
            })?;
        }
        (_, start) => {
            if let Some(s) = start {
                e = e.with_attribute(("start", s.as_str()));
            }
            e.write_empty()?;
        }
    }
    Ok(())
}

/// `ModelStructure` (FMI 3.0 section 2.4.8): [`ModelInfo::outputs`] and
/// [`ModelInfo::initial_unknowns`], by value reference.
fn write_model_structure(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            for o in info.outputs() {
                w.create_element("Output")
                    .with_attribute(("valueReference", o.vr.to_string().as_str()))
                    .with_attribute(("dependencies", list(o.dependencies.clone()).as_str()))
                    .with_attribute(("dependenciesKind", kinds(o.dependencies.len()).as_str()))
                    .write_empty()?;
            }
            for vr in info.initial_unknowns() {
                w.create_element("InitialUnknown")
                    .with_attribute(("valueReference", vr.to_string().as_str()))
                    .write_empty()?;
            }
            Ok(())
        })?;
    Ok(())
}
