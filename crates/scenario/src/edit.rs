//! Editing scenario text with `toml_edit`: the user's comments and layout are kept. Setting and
//! removing values (the browser's controls), switching the controller or the reference (their
//! keys reset to the new kind's defaults), writing tuned gains into `[controller]`, and finding
//! where a key path is in the text.

use crate::error::quoted;
use crate::reader::number;
use crate::sections::{control, reference};
use toml_edit::{DocumentMut, Item, Table};
use waylay_core::{ControllerKind, HeadingKind};

/// An editing error: the message names the key and the value.
#[derive(Clone, Debug, PartialEq)]
pub struct EditError(pub String);

impl std::fmt::Display for EditError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for EditError {}

fn parse(text: &str) -> Result<DocumentMut, EditError> {
    text.parse::<DocumentMut>()
        .map_err(|e| EditError(format!("the scenario is not TOML: {}", e.message().trim())))
}

fn split(path: &str) -> Result<(Vec<&str>, &str), EditError> {
    let mut keys: Vec<&str> = path.split('.').collect();
    let last = keys
        .pop()
        .filter(|k| !k.is_empty())
        .ok_or_else(|| EditError(format!("{}: an empty key", quoted(path))))?;
    Ok((keys, last))
}

fn table_at<'d>(doc: &'d mut DocumentMut, keys: &[&str], path: &str) -> Result<&'d mut Table, EditError> {
    let mut table = doc.as_table_mut();
    for k in keys {
        let entry = table.entry(k).or_insert(toml_edit::table());
        if let Some(inline) = entry.as_inline_table() {
            *entry = Item::Table(inline.clone().into_table());
        }
        table = entry.as_table_mut().ok_or_else(|| EditError(format!("{k} in {path} is not a table")))?;
    }
    Ok(table)
}

/// `text` with the key at `path` (`controller.g1`) set to `value`, a TOML value (`13.2`,
/// `"intercept"`, `[1.0, 2.0, 3.0]`); missing tables are created.
pub fn set_value(text: &str, path: &str, value: &str) -> Result<String, EditError> {
    let mut doc = parse(text)?;
    let v: toml_edit::Value =
        value.parse().map_err(|_| EditError(format!("{path} = {} is not a TOML value", quoted(value))))?;
    let (keys, last) = split(path)?;
    let table = table_at(&mut doc, &keys, path)?;
    match table.get_mut(last).and_then(Item::as_value_mut) {
        // Keep the value's comment and spacing.
        Some(old) => {
            let decor = old.decor().clone();
            *old = v;
            *old.decor_mut() = decor;
        }
        None => {
            table.insert(last, toml_edit::value(v));
        }
    }
    Ok(doc.to_string())
}

/// The TOML text of the value at `path`, if the file spells it out.
pub fn get_value(text: &str, path: &str) -> Option<String> {
    let doc = text.parse::<DocumentMut>().ok()?;
    let mut item = doc.as_item();
    for k in path.split('.') {
        item = item.get(k)?;
    }
    item.as_value().map(|v| v.to_string().trim().to_string())
}

/// Whether the text spells out `path`, as a value or as a table.
pub fn has(text: &str, path: &str) -> bool {
    let Ok(doc) = text.parse::<DocumentMut>() else { return false };
    let mut item = doc.as_item();
    for k in path.split('.') {
        match item.get(k) {
            Some(next) => item = next,
            None => return false,
        }
    }
    true
}

/// `text` without the key at `path` (its default applies again).
pub fn remove_value(text: &str, path: &str) -> Result<String, EditError> {
    let mut doc = parse(text)?;
    let (keys, last) = split(path)?;
    let mut table = Some(doc.as_table_mut() as &mut dyn toml_edit::TableLike);
    for k in keys {
        table = table.and_then(|t| t.get_mut(k)).and_then(Item::as_table_like_mut);
    }
    if let Some(t) = table {
        t.remove(last);
    }
    Ok(doc.to_string())
}

/// `text` with `[controller]` switched to `kind`, its parameters reset to that kind's defaults
/// (and `tune.params`, which named the old kind's parameters, removed).
pub fn set_controller(text: &str, kind: &str) -> Result<String, EditError> {
    if ControllerKind::from_name(kind).is_none() {
        return Err(EditError(format!(
            "controller.kind = {} is not accepted: expected one of {}",
            quoted(kind),
            crate::key::list(&ControllerKind::NAMES)
        )));
    }
    let mut doc = parse(text)?;
    replace_section(&mut doc, "controller", kind);
    if let Some(tune) = doc.get_mut("tune").and_then(Item::as_table_like_mut) {
        tune.remove("params");
    }
    Ok(doc.to_string())
}

/// `text` with `[reference]` switched to `kind` with that kind's defaults.
pub fn set_reference(text: &str, kind: &str) -> Result<String, EditError> {
    if !reference::KINDS.contains(&kind) {
        return Err(EditError(format!(
            "reference.kind = {} is not accepted: expected one of {}",
            quoted(kind),
            crate::key::list(reference::KINDS)
        )));
    }
    let mut doc = parse(text)?;
    replace_section(&mut doc, "reference", kind);
    Ok(doc.to_string())
}

/// `text` with the reference's whole path moved by `(dx, dy)` (m): its anchor point (centre,
/// start, pose, or every waypoint; [`reference::anchor`]) shifted, the new coordinates rounded
/// to the millimetre. The page's target drag.
pub fn translate_reference(text: &str, dx: f64, dy: f64) -> Result<String, EditError> {
    if !(dx.is_finite() && dy.is_finite()) {
        return Err(EditError(format!("reference: a move by ({dx}, {dy}) m is not finite")));
    }
    let mut doc = parse(text)?;
    let table = table_at(&mut doc, &["reference"], "reference")?;
    let kind = table.get("kind").and_then(Item::as_str).unwrap_or("circle").to_string();
    let key = reference::anchor(&kind);
    let shift = |p: &[f64]| -> toml_edit::Value {
        let mm = |v: f64| (v * 1000.0).round() / 1000.0;
        let moved = p.iter().enumerate().map(|(i, v)| match i {
            0 => mm(v + dx),
            1 => mm(v + dy),
            _ => *v,
        });
        toml_edit::Value::Array(moved.collect())
    };
    let bad = || EditError(format!("reference.{} is not a list of numbers", key.name));
    let value = match table.get(key.name).and_then(Item::as_array) {
        Some(a) if a.iter().all(|v| v.as_array().is_some()) && !a.is_empty() => {
            let row = |v: &toml_edit::Value| v.as_array()?.iter().map(number).collect::<Option<Vec<f64>>>();
            let rows: Option<Vec<Vec<f64>>> = a.iter().map(row).collect();
            toml_edit::Value::Array(rows.ok_or_else(bad)?.iter().map(|r| shift(r)).collect())
        }
        Some(a) => shift(&a.iter().map(number).collect::<Option<Vec<f64>>>().ok_or_else(bad)?),
        None => match key.default {
            crate::key::Dv::Nums(d) => shift(d),
            _ => return Err(EditError(format!("reference.{} is required to move the path", key.name))),
        },
    };
    table.insert(key.name, toml_edit::value(value));
    Ok(doc.to_string())
}

/// `text` with `heading.strategy` set to `kind`.
pub fn set_strategy(text: &str, kind: HeadingKind) -> Result<String, EditError> {
    set_value(text, "heading.strategy", &format!("\"{}\"", kind.name()))
}

fn replace_section(doc: &mut DocumentMut, name: &str, kind: &str) {
    let mut t = Table::new();
    t.insert("kind", toml_edit::value(kind));
    let decor = doc.get(name).and_then(Item::as_table).map(|old| old.decor().clone());
    if let Some(d) = decor {
        *t.decor_mut() = d;
    }
    doc.insert(name, Item::Table(t));
}

/// `text` with each `(name, value)` written into `[controller]` (a tuned `bd` as `b`, with `d`
/// removed so that it follows `b`), keeping the rest of the file as it is.
pub fn set_params(text: &str, params: &[(String, f64)]) -> Result<String, EditError> {
    let mut out = text.to_string();
    for (name, value) in params {
        let repr = toml_edit::Value::from(*value).to_string();
        if name == "bd" {
            out = set_value(&out, "controller.b", &repr)?;
            out = remove_value(&out, "controller.d")?;
        } else {
            out = set_value(&out, &format!("controller.{name}"), &repr)?;
        }
    }
    Ok(out)
}

/// The byte offset of the value at key path `path` (`robot.mass`, `tune.params[1].name`), or of
/// the nearest enclosing key or table the text spells out.
pub fn locate(text: &str, path: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    let mut item: &Item = doc.as_item();
    let mut found = Some(0);
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let Some((k, next)) = item.as_table_like().and_then(|t| t.get_key_value(key)) else { break };
        found = next.span().or_else(|| k.span()).map(|s| s.start).or(found);
        item = next;
        if let Some(i) = index {
            match item.as_array().and_then(|a| a.get(i)) {
                Some(v) => found = v.span().map(|s| s.start).or(found),
                None => break,
            }
        }
    }
    found
}

/// The key path of the line holding byte `offset` in text that may not parse: the last table
/// header above it and the key the line assigns (`robot.mass`), for messages about bad syntax.
pub fn path_of_line(text: &str, offset: usize) -> String {
    let mut end = offset.min(text.len());
    while !text.is_char_boundary(end) {
        end -= 1;
    }
    let before = &text[..end];
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = text[line_start..].lines().next().unwrap_or("");
    let header = before[..line_start]
        .lines()
        .rev()
        .map(str::trim)
        .find(|l| l.starts_with('[') && !l.starts_with("[["))
        .map(|l| l.trim_matches(|c| c == '[' || c == ']').trim().to_string());
    let key = line.split_once('=').map(|(k, _)| k.trim()).filter(|k| {
        !k.is_empty() && k.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-' || c == '.')
    });
    match (header, key) {
        (Some(h), Some(k)) if !line.trim_start().starts_with('[') => format!("{h}.{k}"),
        (None, Some(k)) => k.to_string(),
        (Some(h), _) => h,
        (None, None) => String::new(),
    }
}

/// The keys of `[controller]` for its kind in `text` (default `sliding_mode`), for the page.
pub fn controller_keys_of(text: &str) -> Vec<crate::key::Key> {
    let kind = get_value(text, "controller.kind")
        .and_then(|k| ControllerKind::from_name(k.trim_matches('"')))
        .unwrap_or(ControllerKind::SlidingMode);
    control::controller_keys(kind)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_value_keeps_comments_and_creates_tables() {
        let src = "# my scenario\n[controller]\nkind = \"sliding_mode\" # FOSMC\ng1 = 1.0 # tuned\n";
        let out = set_value(src, "controller.g1", "13.5").unwrap();
        assert!(
            out.contains("# my scenario") && out.contains("# FOSMC") && out.contains("g1 = 13.5 # tuned"),
            "{out}"
        );
        let out = set_value(&out, "heading.strategy", "\"reference\"").unwrap();
        assert_eq!(get_value(&out, "heading.strategy").as_deref(), Some("\"reference\""));
        assert!(set_value(&out, "controller.g1", "not a value").is_err());
    }

    #[test]
    fn set_controller_resets_to_defaults() {
        let src = "[controller]\nkind = \"sliding_mode\"\ng1 = 3.0\n[tune]\nparams = [{ name = \"g1\", min = 0.1, max = 1.0 }]\n";
        let out = set_controller(src, "backstepping").unwrap();
        assert!(out.contains("kind = \"backstepping\"") && !out.contains("g1"));
        assert!(set_controller(src, "pid").unwrap_err().0.contains("pid"));
    }

    #[test]
    fn translate_reference_moves_every_kind_of_path_by_the_drag() {
        use waylay_core::trajectory::Trajectory;
        let at = |text: &str, t: f64| {
            let s = crate::load_str("t.toml", text).unwrap().scenario.reference.sample(t);
            (s.pose.x, s.pose.y, s.pose.theta)
        };
        for reference in [
            "",
            "[reference]\nkind = \"line\"\nstart = [1.0, 2.0]\nheading = 0.5\n",
            "[reference]\nkind = \"lemniscate\"\n",
            "[reference]\nkind = \"stationary\"\npose = [1.0, -1.0, 0.3]\n",
            "[reference]\nkind = \"spline\"\nwaypoints = [[0, 0], [2, 1], [4, 0]]\n",
            "[reference]\nkind = \"profile\"\nknots = [[0, 1, 0], [5, 1, 0.5]]\n",
        ] {
            let moved = translate_reference(reference, 1.25, -0.5).unwrap();
            for t in [0.0, 0.7, 3.0] {
                let (a, b) = (at(reference, t), at(&moved, t));
                assert!(
                    (b.0 - a.0 - 1.25).abs() < 1e-9 && (b.1 - a.1 + 0.5).abs() < 1e-9,
                    "{reference} at {t}: {a:?} {b:?}"
                );
                assert!((b.2 - a.2).abs() < 1e-12);
            }
        }
        // To the millimetre, comments kept, and a move that is not finite refused.
        let out = translate_reference("[reference] # mine\nkind = \"circle\"\n", 0.12345, 0.0).unwrap();
        assert!(out.contains("center = [0.123, 0.0]") && out.contains("# mine"), "{out}");
        assert!(translate_reference("", f64::NAN, 0.0).is_err());
        assert!(translate_reference("[reference]\nkind = \"line\"\nstart = [\"a\", 1]\n", 1.0, 0.0).is_err());
    }

    #[test]
    fn locates_values_and_lines() {
        let src = "name = \"x\"\n[robot]\nmass = -1.0\n[reference]\nkind = \"profile\"\nknots = [[0, 1, 0], [2, 1, 0]]\n";
        let at = |p: &str| locate(src, p).map(|o| crate::line_col(src, o));
        assert_eq!(at("robot.mass"), Some((3, 8)));
        assert_eq!(at("reference.knots[1]"), Some((6, 21)));
        assert_eq!(at("robot.inertia"), Some((2, 1)));
        assert_eq!(path_of_line("[robot]\nmass = 1e999999\n", 15), "robot.mass");
        assert_eq!(path_of_line("seed = 99999999999999999999\n", 7), "seed");
    }
}
