//! The model description writers, [`fmi2`] and [`fmi3`], and what they
//! share with each other and with other writers of the project (the SSP
//! archives): the document frame, numbers, units, the default experiment and
//! the log categories.
//!
//! Both descriptions carry the same GUID, derived from what both say
//! ([`crate::guid`]), so that neither can change without it.

pub mod fmi2;
pub mod fmi3;

use std::io;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};

use super::log::Category;
use super::standard::Standard;
pub use super::structure::real;
use super::table::{ModelInfo, Unit};

/// The `generationTool` attribute.
pub const GENERATION_TOOL: &str = concat!("rtoc ", env!("CARGO_PKG_VERSION"));

/// The writer of every document: quick-xml, indented by two spaces.
pub type W = Writer<Vec<u8>>;

/// An XML document: the declaration, what `write` writes, a final newline.
pub fn document(write: impl FnOnce(&mut W) -> io::Result<()>) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
        .and_then(|_| write(&mut w))
        .expect("writing to a Vec cannot fail");
    let mut text = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    text.push('\n');
    text
}

/// One unit as `<{unit} name=...><{base} kg=.. m=.. s=.. rad=../></{unit}>`,
/// the exponents that are not zero (FMI 2.0 and 3.0: `Unit`/`BaseUnit`;
/// SSP: `ssc:Unit`/`ssc:BaseUnit`).
pub fn write_unit(w: &mut W, unit: &str, base: &str, u: &Unit) -> io::Result<()> {
    w.create_element(unit)
        .with_attribute(("name", u.name))
        .write_inner_content(|w| {
            let mut e = w.create_element(base);
            for (name, exp) in u.base_exponents() {
                e = e.with_attribute((name, exp.to_string().as_str()));
            }
            e.write_empty()?;
            Ok(())
        })?;
    Ok(())
}

/// `<UnitDefinitions>`: the same element in FMI 2.0 and 3.0.
fn write_units(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    w.create_element("UnitDefinitions")
        .write_inner_content(|w| {
            for u in info.units {
                write_unit(w, "Unit", "BaseUnit", u)?;
            }
            Ok(())
        })?;
    Ok(())
}

/// `<DefaultExperiment>`: the same element in FMI 2.0 and 3.0.
fn write_default_experiment(w: &mut W, info: &ModelInfo) -> io::Result<()> {
    let d = &info.default_experiment;
    w.create_element("DefaultExperiment")
        .with_attribute(("startTime", real(d.start_time).as_str()))
        .with_attribute(("stopTime", real(d.stop_time).as_str()))
        .with_attribute(("stepSize", real(d.step_size).as_str()))
        .write_empty()?;
    Ok(())
}

/// `<LogCategories>`, described in the words of `standard`.
fn write_log_categories(w: &mut W, standard: Standard) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for c in Category::ALL {
            w.create_element("Category")
                .with_attribute(("name", c.name()))
                .with_attribute(("description", c.description(standard).as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// A space-separated list of numbers (`dependencies="3 4"`).
fn list(numbers: impl IntoIterator<Item = u32>) -> String {
    let items: Vec<String> = numbers.into_iter().map(|n| n.to_string()).collect();
    items.join(" ")
}

/// `dependenciesKind` for `n` dependencies: all `dependent`.
fn kinds(n: usize) -> String {
    vec!["dependent"; n].join(" ")
}

/// The model description of `info` for `standard`.
pub fn model_description(info: &ModelInfo, standard: Standard) -> String {
    match standard {
        Standard::Fmi2 => fmi2::model_description(info),
        Standard::Fmi3 => fmi3::model_description(info),
    }
}
