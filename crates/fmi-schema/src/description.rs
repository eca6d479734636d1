//! The `modelDescription.xml` reader: the variables of an FMU as its model
//! description declares them (name, value reference, causality, type, unit,
//! description and, for enumerations, the items of the declared type), in
//! document order.
//!
//! The one reader of the project, beside the writers ([`crate::xml`]):
//! the co-simulation master reads the FMUs it loads with it, and the tests
//! read the generated descriptions back with it to compare them with the
//! tables. (The `fmi` crate's FMI 2.0 schema keeps neither enumeration items
//! nor `declaredType`.)

use std::collections::HashMap;

use quick_xml::events::{BytesStart, Event};
use quick_xml::{Reader, XmlVersion};

/// The type of a variable.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// `Real`.
    Real,
    /// `Integer`.
    Integer,
    /// `Boolean`.
    Boolean,
    /// `String`.
    String,
    /// `Enumeration`, with its declared type's items `(name, value)`.
    Enumeration(Vec<(String, i32)>),
}

impl Kind {
    /// The FMI type name, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Self::Real => "Real",
            Self::Integer => "Integer",
            Self::Boolean => "Boolean",
            Self::String => "String",
            Self::Enumeration(_) => "Enumeration",
        }
    }
}

/// One `ScalarVariable`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `name`.
    pub name: String,
    /// `valueReference`.
    pub vr: u32,
    /// `causality` (`parameter`, `input`, `output`, ...; `local` when absent).
    pub causality: String,
    /// `description`, when present.
    pub description: Option<String>,
    /// The type.
    pub kind: Kind,
    /// The `unit` of the type element, when present.
    pub unit: Option<String>,
}

/// All variables of one FMU, in document order, and the enumeration types.
#[derive(Debug, Clone, Default)]
pub struct Variables {
    variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
    /// The enumeration `SimpleType`s, in document order, with their items.
    enumerations: Vec<(String, Vec<(String, i32)>)>,
}

impl Variables {
    /// Parses a model description.
    pub fn parse(xml: &str) -> Result<Self, String> {
        let mut reader = Reader::from_str(xml);
        let mut types: Vec<(String, Vec<(String, i32)>)> = Vec::new();
        let mut pending: Vec<(Variable, Option<String>)> = Vec::new();
        let mut simple_type: Option<String> = None;
        let mut variable: Option<(String, u32, String, Option<String>)> = None;
        loop {
            let event = reader.read_event().map_err(|e| e.to_string())?;
            let (e, empty) = match &event {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) => {
                    match e.name().as_ref() {
                        "SimpleType" => simple_type = None,
                        "ScalarVariable" => variable = None,
                        _ => {}
                    }
                    continue;
                }
                Event::Eof => break,
                _ => continue,
            };
            match e.name().as_ref() {
                "SimpleType" if !empty => simple_type = Some(attr(e, "name")?),
                "Item" => {
                    let ty = simple_type.as_ref().ok_or("<Item> outside <SimpleType>")?;
                    let value = attr(e, "value")?;
                    let value = value
                        .parse()
                        .map_err(|_| format!("Item value {value:?} is not an integer"))?;
                    let item = (attr(e, "name")?, value);
                    match types.iter_mut().find(|(name, _)| name == ty) {
                        Some((_, items)) => items.push(item),
                        None => types.push((ty.clone(), vec![item])),
                    }
                }
                "ScalarVariable" => {
                    let vr = attr(e, "valueReference")?;
                    let vr = vr
                        .parse()
                        .map_err(|_| format!("valueReference {vr:?} is not an integer"))?;
                    let causality = opt_attr(e, "causality")?.unwrap_or_else(|| "local".into());
                    let description = opt_attr(e, "description")?;
                    variable = Some((attr(e, "name")?, vr, causality, description));
                }
                tag @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                    // the type element of a variable (not of a SimpleType)
                    let Some((name, vr, causality, description)) = variable.take() else {
                        continue;
                    };
                    let kind = match tag {
                        "Real" => Kind::Real,
                        "Integer" => Kind::Integer,
                        "Boolean" => Kind::Boolean,
                        "String" => Kind::String,
                        _ => Kind::Enumeration(Vec::new()),
                    };
                    let declared = opt_attr(e, "declaredType")?;
                    let v = Variable {
                        name,
                        vr,
                        causality,
                        description,
                        kind,
                        unit: opt_attr(e, "unit")?,
                    };
                    pending.push((v, declared));
                }
                _ => {}
            }
        }
        let mut variables = Vec::with_capacity(pending.len());
        let mut by_name = HashMap::new();
        for (mut v, declared) in pending {
            if let Kind::Enumeration(items) = &mut v.kind {
                let ty = declared
                    .ok_or_else(|| format!("Enumeration `{}` has no declaredType", v.name))?;
                *items = types
                    .iter()
                    .find(|(name, _)| *name == ty)
                    .map(|(_, items)| items.clone())
                    .ok_or_else(|| format!("`{}`: no SimpleType `{ty}`", v.name))?;
            }
            if by_name.insert(v.name.clone(), variables.len()).is_some() {
                return Err(format!("two variables are called `{}`", v.name));
            }
            variables.push(v);
        }
        Ok(Self {
            variables,
            by_name,
            enumerations: types,
        })
    }

    /// The variable called `name`.
    pub fn get(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }

    /// Every variable, in document order.
    pub fn iter(&self) -> impl Iterator<Item = &Variable> {
        self.variables.iter()
    }

    /// The enumeration types, in document order, with their items
    /// `(name, value)` in order.
    pub fn enumerations(&self) -> &[(String, Vec<(String, i32)>)] {
        &self.enumerations
    }
}

fn opt_attr(e: &BytesStart<'_>, key: &str) -> Result<Option<String>, String> {
    for a in e.attributes() {
        let a = a.map_err(|e| e.to_string())?;
        if a.key.as_ref() == key {
            let v = a
                .normalized_value(XmlVersion::Implicit1_0)
                .map_err(|e| e.to_string())?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

fn attr(e: &BytesStart<'_>, key: &str) -> Result<String, String> {
    opt_attr(e, key)?.ok_or_else(|| format!("<{}> without `{key}`", e.name().as_ref()))
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription>
  <TypeDefinitions>
    <SimpleType name="rule"><Enumeration>
      <Item name="bayes" value="1"/><Item name="fixed" value="5" description="a &lt; b"/>
    </Enumeration></SimpleType>
  </TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="3" causality="output"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="rule" valueReference="7" causality="parameter">
      <Enumeration declaredType="rule" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="8"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_variables_and_enumeration_items() {
        let v = Variables::parse(XML).unwrap();
        let x = v.get("x").unwrap();
        assert_eq!(
            (x.vr, x.kind.clone(), x.causality.as_str()),
            (3, Kind::Real, "output")
        );
        assert_eq!(x.unit.as_deref(), Some("m"));
        assert_eq!(x.description, None);
        let rule = v.get("rule").unwrap();
        assert_eq!(rule.vr, 7);
        assert_eq!(
            rule.kind,
            Kind::Enumeration(vec![("bayes".into(), 1), ("fixed".into(), 5)])
        );
        assert_eq!(v.get("on").unwrap().causality, "local");
        assert!(v.get("y").is_none());
        let names: Vec<&str> = v.iter().map(|x| x.name.as_str()).collect();
        assert_eq!(names, ["x", "rule", "on"], "document order");
        assert_eq!(
            v.enumerations(),
            [(
                "rule".to_string(),
                vec![("bayes".into(), 1), ("fixed".into(), 5)]
            )]
        );
    }

    #[test]
    fn an_undeclared_enumeration_type_is_an_error() {
        let xml = XML.replace(r#"declaredType="rule""#, r#"declaredType="other""#);
        assert!(Variables::parse(&xml).unwrap_err().contains("other"));
    }
}
