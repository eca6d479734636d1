//! The FMI 2.0 `modelDescription.xml` (FMI 2.0 section 2.2), generated from a
//! [`ModelInfo`] with quick-xml.

use std::io;

use quick_xml::events::{BytesText, Event};

use super::{
    GENERATION_TOOL, W, document, kinds, list, write_default_experiment, write_log_categories,
    write_units,
};
use crate::standard::Standard;
use crate::table::{ModelInfo, VarType, Variable};

/// The FMI 2.0 model description of `info`, with its GUID.
pub fn model_description(info: &ModelInfo) -> String {
    write(info, info.guid())
}

/// The description with `guid` (empty while the GUID is derived).
pub(crate) fn write(info: &ModelInfo, guid: &str) -> String {
    document(|w| write_document(w, info, guid))
}

fn write_document(w: &mut W, info: &ModelInfo, guid: &str) -> io::Result<()> {
    let id = info.model_identifier;
    w.create_element("fmiModelDescription")
        .with_attribute(("fmiVersion", Standard::Fmi2.version()))
        .with_attribute(("modelName", id))
        .with_attribute(("guid", guid))
        .with_attribute(("description", info.description))
        .with_attribute(("version", env!("CARGO_PKG_VERSION")))
        .with_attribute(("generationTool", GENERATION_TOOL))
        .with_attribute(("variableNamingConvention", "flat"))
        .with_attribute(("numberOfEventIndicators", "0"))
        .write_inner_content(|w| {
            write_co_simulation(w, id)?;
            write_units(w, info)?;
            write_type_definitions(w, info)?;
            write_log_categories(w, Standard::Fmi2)?;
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

/// The enumerations as `SimpleType`s, items numbered 1, 2, ...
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

fn write_variables(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("ModelVariables")
        .write_inner_content(|w| {
            for (vr, v) in info.variables.iter().enumerate() {
                let index = format!(" index {} ", vr + 1);
                w.write_event(Event::Comment(BytesText::new(&index)))?;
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
        let mut t = w.create_element(Standard::Fmi2.type_name(&v.ty));
        if let VarType::Enumeration { type_name, .. } = v.ty {
            t = t.with_attribute(("declaredType", type_name));
        }
        if let Some(u) = v.unit {
            t = t.with_attribute(("unit", u));
        }
        for (name, text) in [
            ("min", v.min_text()),
            ("max", v.max_text()),
            ("start", v.start_text(info)),
        ] {
            if let Some(text) = text {
                t = t.with_attribute((name, text.as_str()));
            }
        }
        t.write_empty()?;
        Ok(())
    })?;
    Ok(())
}

/// `ModelStructure` (FMI 2.0 section 2.2.8): [`ModelInfo::outputs`] and
/// [`ModelInfo::initial_unknowns`], by index (value reference + 1).
fn write_model_structure(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let index = |vr: u32| vr + 1;
    w.create_element("ModelStructure")
        .write_inner_content(|w| {
            w.create_element("Outputs").write_inner_content(|w| {
                for o in info.outputs() {
                    w.create_element("Unknown")
                        .with_attribute(("index", index(o.vr).to_string().as_str()))
                        .with_attribute((
                            "dependencies",
                            list(o.dependencies.iter().map(|&d| index(d))).as_str(),
                        ))
                        .with_attribute(("dependenciesKind", kinds(o.dependencies.len()).as_str()))
                        .write_empty()?;
                }
                Ok(())
            })?;
            let initial = info.initial_unknowns();
            if !initial.is_empty() {
                w.create_element("InitialUnknowns")
                    .write_inner_content(|w| {
                        for &vr in &initial {
                            w.create_element("Unknown")
                                .with_attribute(("index", index(vr).to_string().as_str()))
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
            }
            Ok(())
        })?;
    Ok(())
}
