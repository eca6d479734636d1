//! The closed loop as SSP 1.0 archives: `target/fmu/ClosedLoop.ssp` (the
//! two FMUs) and `target/fmu/ClosedLoopRotational.ssp` (the rotational
//! twins).
//!
//! Each archive holds `SystemStructure.ssd` (the system `root` with the two
//! components, their Real connectors, the three connections, the units, the
//! default experiment and OMSimulator's `org.openmodelica` annotation with a
//! fixed-step master), the default scenario as a parameter set
//! (`resources/ClosedLoop.ssv`, bound to the system) and both FMUs under
//! `resources/`. Names, units, causalities and enumeration items come from
//! the variable tables; the scenario is written in the translational names
//! and put in a twin's names by the rotational mapping.

use std::io;
use std::path::{Path, PathBuf};

use fmi_schema::xml::{W, document, real, write_unit};
use fmi_schema::{Causality, ModelInfo, VarType, Variable};

use crate::util::{Result, target_dir, write_zip};

const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
const OMS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// The parameter set's file inside the archive.
const PARAMETERS: &str = "resources/ClosedLoop.ssv";

/// The communication step of OMSimulator's fixed-step master (s).
const STEP: f64 = 1e-3;

/// The connections `(from component, from variable, to component, to variable)`,
/// in the translational names.
const CONNECTIONS: [(&str, &str, &str, &str); 3] = [
    ("controller", "force", "plant", "force"),
    ("plant", "position", "controller", "position"),
    ("plant", "velocity", "controller", "velocity"),
];

/// A value of the default scenario.
enum Setting {
    Real(f64),
    Item(&'static str),
}

/// The default scenario `(component, variable, value)`: a rest-to-rest move
/// of 1 (m or rad), the boundary layer with the minimax estimate on the
/// support [0.2, 0.4], the plant at the constant level 0.3 (`nu_min = nu_max`).
const SCENARIO: [(&str, &str, Setting); 7] = [
    ("controller", "target_position", Setting::Real(1.0)),
    (
        "controller",
        "structure",
        Setting::Item("closed_loop_boundary_layer"),
    ),
    ("controller", "rule", Setting::Item("minimax")),
    ("controller", "nu_min", Setting::Real(0.2)),
    ("controller", "nu_max", Setting::Real(0.4)),
    ("plant", "nu_min", Setting::Real(0.3)),
    ("plant", "nu_max", Setting::Real(0.3)),
];

/// One closed loop: its name and its two FMUs, with the names their tables
/// give the translational names.
struct Loop {
    name: &'static str,
    controller: &'static ModelInfo,
    plant: &'static ModelInfo,
    rename: fn(&str) -> &str,
}

fn loops() -> [Loop; 2] {
    let [controller, plant] = rtoc_fmus::all();
    let [rot_controller, rot_plant] = rtoc_fmus::rotational::all();
    [
        Loop {
            name: "ClosedLoop",
            controller,
            plant,
            rename: |n| n,
        },
        Loop {
            name: "ClosedLoopRotational",
            controller: rot_controller,
            plant: rot_plant,
            rename: rtoc_fmus::rotational::name,
        },
    ]
}

impl Loop {
    fn info(&self, component: &str) -> &'static ModelInfo {
        if component == "controller" {
            self.controller
        } else {
            self.plant
        }
    }

    /// The variable of `component` that the translational `name` means.
    fn variable(&self, component: &str, name: &str) -> &'static Variable {
        let info = self.info(component);
        let name = (self.rename)(name);
        let vr = info
            .vr(name)
            .unwrap_or_else(|| panic!("{}: no `{name}`", info.model_identifier));
        info.variable(vr).expect("a value reference of the table")
    }

    /// The Real connectors of `component`: the variables it is connected by.
    fn connectors(&self, component: &str) -> Vec<&'static Variable> {
        let mut out = Vec::new();
        for (from, out_var, to, in_var) in CONNECTIONS {
            for (c, v) in [(from, out_var), (to, in_var)] {
                let var = self.variable(c, v);
                if c == component && !out.iter().any(|w: &&Variable| w.name == var.name) {
                    out.push(var);
                }
            }
        }
        out
    }
}

fn fmu_file(info: &ModelInfo) -> String {
    format!("resources/{}.fmu", info.model_identifier)
}

/// `SystemStructure.ssd` (SSP 1.0 section 5).
fn ssd(l: &Loop) -> String {
    document(|w| {
        w.create_element("ssd:SystemStructureDescription")
            .with_attribute(("xmlns:ssc", SSC))
            .with_attribute(("xmlns:ssd", SSD))
            .with_attribute(("xmlns:oms", OMS))
            .with_attribute(("version", "1.0"))
            .with_attribute(("name", l.name))
            .with_attribute(("generationTool", fmi_schema::xml::GENERATION_TOOL))
            .write_inner_content(|w| {
                write_system(w, l)?;
                write_units(w, l)?;
                let d = l.controller.default_experiment;
                w.create_element("ssd:DefaultExperiment")
                    .with_attribute(("startTime", real(d.start_time).as_str()))
                    .with_attribute(("stopTime", real(d.stop_time).as_str()))
                    .write_empty()?;
                Ok(())
            })?;
        Ok(())
    })
}

fn write_system(w: &mut W, l: &Loop) -> io::Result<()> {
    w.create_element("ssd:System")
        .with_attribute(("name", "root"))
        .with_attribute((
            "description",
            "The closed loop: the controller's demand drives the plant, the plant's state feeds the controller back.",
        ))
        .write_inner_content(|w| {
            w.create_element("ssd:ParameterBindings")
                .write_inner_content(|w| {
                    w.create_element("ssd:ParameterBinding")
                        .with_attribute(("source", PARAMETERS))
                        .write_empty()?;
                    Ok(())
                })?;
            w.create_element("ssd:Elements").write_inner_content(|w| {
                for component in ["controller", "plant"] {
                    write_component(w, l, component)?;
                }
                Ok(())
            })?;
            w.create_element("ssd:Connections")
                .write_inner_content(|w| {
                    for (from, out_var, to, in_var) in CONNECTIONS {
                        w.create_element("ssd:Connection")
                            .with_attribute(("startElement", from))
                            .with_attribute(("startConnector", l.variable(from, out_var).name))
                            .with_attribute(("endElement", to))
                            .with_attribute(("endConnector", l.variable(to, in_var).name))
                            .write_empty()?;
                    }
                    Ok(())
                })?;
            write_annotation(w)
        })?;
    Ok(())
}

fn write_component(w: &mut W, l: &Loop, component: &str) -> io::Result<()> {
    w.create_element("ssd:Component")
        .with_attribute(("name", component))
        .with_attribute(("type", "application/x-fmu-sharedlibrary"))
        .with_attribute(("source", fmu_file(l.info(component)).as_str()))
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors")
                .write_inner_content(|w| {
                    for v in l.connectors(component) {
                        let kind = match v.causality {
                            Causality::Input => "input",
                            _ => "output",
                        };
                        w.create_element("ssd:Connector")
                            .with_attribute(("name", v.name))
                            .with_attribute(("kind", kind))
                            .write_inner_content(|w| {
                                let mut real = w.create_element("ssc:Real");
                                if let Some(u) = v.unit {
                                    real = real.with_attribute(("unit", u));
                                }
                                real.write_empty()?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}

/// The units the connectors and parameters use (`ssd:Units`).
fn write_units(w: &mut W, l: &Loop) -> io::Result<()> {
    let mut used: Vec<&str> = Vec::new();
    let connectors = ["controller", "plant"]
        .into_iter()
        .flat_map(|c| l.connectors(c));
    let parameters = SCENARIO.iter().map(|(c, n, _)| l.variable(c, n));
    for v in connectors.chain(parameters) {
        if let Some(u) = v.unit
            && !used.contains(&u)
        {
            used.push(u);
        }
    }
    w.create_element("ssd:Units").write_inner_content(|w| {
        for u in l.controller.units.iter().filter(|u| used.contains(&u.name)) {
            write_unit(w, "ssc:Unit", "ssc:BaseUnit", u)?;
        }
        Ok(())
    })?;
    Ok(())
}

/// OMSimulator's settings: it refuses a system without a master.
fn write_annotation(w: &mut W) -> io::Result<()> {
    w.create_element("ssd:Annotations")
        .write_inner_content(|w| {
            w.create_element("ssc:Annotation")
                .with_attribute(("type", "org.openmodelica"))
                .write_inner_content(|w| {
                    w.create_element("oms:Annotations")
                        .write_inner_content(|w| {
                            w.create_element("oms:SimulationInformation")
                                .write_inner_content(|w| {
                                    w.create_element("oms:FixedStepMaster")
                                        .with_attribute(("description", "oms-ma"))
                                        .with_attribute(("stepSize", real(STEP).as_str()))
                                        // as OMSimulator writes them; its fixed-step
                                        // master does not use them
                                        .with_attribute(("absoluteTolerance", "0.0001"))
                                        .with_attribute(("relativeTolerance", "0.0001"))
                                        .write_empty()?;
                                    Ok(())
                                })?;
                            Ok(())
                        })?;
                    Ok(())
                })?;
            Ok(())
        })?;
    Ok(())
}

/// `resources/ClosedLoop.ssv` (SSP 1.0 section 7): the scenario, each name
/// prefixed by its component. Enumerations are given by item number, as
/// `fmi2SetInteger` takes them.
fn ssv(l: &Loop) -> String {
    document(|w| {
        w.create_element("ssv:ParameterSet")
            .with_attribute(("xmlns:ssc", SSC))
            .with_attribute(("xmlns:ssv", SSV))
            .with_attribute(("version", "1.0"))
            .with_attribute(("name", "scenario"))
            .write_inner_content(|w| {
                w.create_element("ssv:Parameters")
                    .write_inner_content(|w| {
                        for (component, name, value) in &SCENARIO {
                            let v = l.variable(component, name);
                            let full = format!("{component}.{}", v.name);
                            w.create_element("ssv:Parameter")
                                .with_attribute(("name", full.as_str()))
                                .write_inner_content(|w| {
                                    write_value(w, l.info(component), v, value)
                                })?;
                        }
                        Ok(())
                    })?;
                Ok(())
            })?;
        Ok(())
    })
}

fn write_value(w: &mut W, info: &ModelInfo, v: &Variable, value: &Setting) -> io::Result<()> {
    match (value, v.ty) {
        (Setting::Real(x), VarType::Real { .. }) => {
            let mut e = w
                .create_element("ssv:Real")
                .with_attribute(("value", real(*x).as_str()));
            if let Some(u) = v.unit {
                e = e.with_attribute(("unit", u));
            }
            e.write_empty()?;
        }
        (Setting::Item(item), VarType::Enumeration { type_name, .. }) => {
            let number = info
                .enumeration(type_name)
                .and_then(|t| t.value_of(item))
                .unwrap_or_else(|| panic!("`{item}` is not an item of `{type_name}`"));
            w.create_element("ssv:Integer")
                .with_attribute(("value", number.to_string().as_str()))
                .write_empty()?;
        }
        _ => panic!("`{}`: the scenario's value is of another type", v.name),
    }
    Ok(())
}

/// Writes both SSP archives from the FMUs in `fmu_dir`. Returns their paths.
pub fn build(fmu_dir: &Path) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for l in loops() {
        let archive = target_dir().join("fmu").join(format!("{}.ssp", l.name));
        let mut entries = vec![
            ("SystemStructure.ssd".to_string(), ssd(&l).into_bytes()),
            (PARAMETERS.to_string(), ssv(&l).into_bytes()),
        ];
        for info in [l.controller, l.plant] {
            let path = fmu_dir.join(format!("{}.fmu", info.model_identifier));
            let bytes =
                std::fs::read(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            entries.push((fmu_file(info), bytes));
        }
        write_zip(&archive, &entries)?;
        out.push(archive);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_connections_join_an_output_to_an_input_of_the_same_unit() {
        for l in loops() {
            for (from, out_var, to, in_var) in CONNECTIONS {
                let (a, b) = (l.variable(from, out_var), l.variable(to, in_var));
                assert_eq!(a.causality, Causality::Output, "{}: {}", l.name, a.name);
                assert_eq!(b.causality, Causality::Input, "{}: {}", l.name, b.name);
                assert!(
                    matches!(a.ty, VarType::Real { .. }) && matches!(b.ty, VarType::Real { .. })
                );
                assert_eq!(a.unit, b.unit, "{}: {} -> {}", l.name, a.name, b.name);
                assert!(l.connectors(from).contains(&a) && l.connectors(to).contains(&b));
            }
        }
    }

    #[test]
    fn the_twins_loop_speaks_of_the_rotary_axis() {
        let [translational, rotational] = loops();
        let (t, r) = (ssd(&translational), ssd(&rotational));
        assert!(t.contains(r#"startConnector="force""#) && t.contains(r#"unit="m""#));
        assert!(r.contains(r#"startConnector="torque""#) && r.contains(r#"unit="rad""#));
        assert!(!r.contains(r#"unit="m""#) && !r.contains("force"));
        assert!(ssv(&rotational).contains(r#"name="controller.target_angle""#));
        for text in [t, r] {
            assert!(text.contains(r#"<ssc:Annotation type="org.openmodelica">"#));
            assert!(text.contains(r#"<ssd:DefaultExperiment startTime="0.0" stopTime="5.0"/>"#));
        }
    }
}
