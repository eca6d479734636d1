//! The messages the tests assert, from `crates/fmi-runtime/messages.json`:
//! the one list of them that the runtime's unit tests, these tests and the
//! fmpy suite share (see the file's "about").

use std::sync::OnceLock;

use serde_json::Value;

use crate::api::root;

fn messages() -> &'static serde_json::Map<String, Value> {
    static MESSAGES: OnceLock<serde_json::Map<String, Value>> = OnceLock::new();
    MESSAGES.get_or_init(|| {
        let path = root().join("crates/fmi-runtime/messages.json");
        let text = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        match serde_json::from_str(&text) {
            Ok(Value::Object(map)) => map,
            other => panic!("{}: not an object: {other:?}", path.display()),
        }
    })
}

/// The message `key` filled with `fields`. It stops before the first
/// placeholder left out, so that a test can look for the part it knows;
/// without `call`, it is the message after the function's name.
pub fn message(key: &str, fields: &[(&str, &dyn std::fmt::Display)]) -> String {
    let template = messages()
        .get(key)
        .and_then(Value::as_str)
        .unwrap_or_else(|| panic!("messages.json has no message `{key}`"));
    fill(template, fields)
}

/// `template` with `{name}`s replaced by `fields` (see [`message`]).
pub fn fill(template: &str, fields: &[(&str, &dyn std::fmt::Display)]) -> String {
    let known = |name: &str| fields.iter().find(|(n, _)| *n == name).map(|(_, v)| v);
    let mut rest = template;
    if known("call").is_none() {
        rest = rest.strip_prefix("{call}: ").unwrap_or(rest);
    }
    let mut out = String::new();
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let close = open + rest[open..].find('}').expect("a closed placeholder");
        match known(&rest[open + 1..close]) {
            Some(v) => out.push_str(&v.to_string()),
            None => return out,
        }
        rest = &rest[close + 1..];
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_template_is_filled_up_to_the_first_field_left_out() {
        let t = "{call}: {token} {given} does not match the {token} {expected}";
        let full = fill(
            t,
            &[
                ("call", &"f"),
                ("token", &"GUID"),
                ("given", &1),
                ("expected", &2),
            ],
        );
        assert_eq!(full, "f: GUID 1 does not match the GUID 2");
        assert_eq!(
            fill(t, &[("call", &"f"), ("token", &"GUID"), ("given", &1)]),
            "f: GUID 1 does not match the GUID "
        );
        assert_eq!(fill(t, &[("token", &"GUID")]), "GUID ");
        assert!(message("not_allowed", &[("state", &"Error")]).ends_with("state Error"));
    }
}
