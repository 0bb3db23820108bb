//! Reading one table of the file against its keys: every value typed, range-checked and located
//! (the span of the value itself), every key the section does not know refused, every list
//! bounded before anything is built from it.

use crate::error::{line_col, quoted, InputError};
use crate::key::{list, Key, Ty};
use std::cell::RefCell;
use toml_edit::{Item, TableLike, Value};
use waylay_core::spec::Num;
use waylay_core::Accepted;

/// The text being read and the name it is reported under.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Source<'a> {
    pub(crate) file: &'a str,
    pub(crate) text: &'a str,
}

impl Source<'_> {
    /// An error at byte `offset` (when known) for `path`.
    pub(crate) fn error(&self, offset: Option<usize>, path: &str, message: impl Into<String>) -> InputError {
        InputError::new(
            self.file.to_string(),
            offset.map(|o| line_col(self.text, o)),
            path.to_string(),
            message.into(),
        )
    }
}

/// One table of the file (`[robot]`, `tune.params[0]`, `[tune.swarm]`).
pub(crate) struct Table<'a> {
    pub(crate) src: Source<'a>,
    /// Its key path (`robot`, `tune.params[0]`); empty for the root.
    pub(crate) path: String,
    table: Option<&'a dyn TableLike>,
    /// Where the table starts, for errors about it or about keys it lacks.
    at: Option<usize>,
    seen: RefCell<Vec<&'static str>>,
}

/// A value as the message shows it: numbers as numbers, strings quoted and escaped.
pub(crate) fn shown(v: &Value) -> String {
    match v {
        Value::String(s) => quoted(s.value()),
        Value::Integer(i) => i.value().to_string(),
        Value::Float(f) => Num(*f.value()).to_string(),
        Value::Boolean(b) => b.value().to_string(),
        Value::Array(a) => {
            // Written out rather than joined: a join of `String`s beside the `&str` one of
            // `finish` was a second copy of the same code in the browser's module.
            let mut out = String::from("[");
            for (i, item) in a.iter().take(8).enumerate() {
                out.push_str(if i == 0 { "" } else { ", " });
                out.push_str(&shown(item));
            }
            out.push_str(if a.len() > 8 { ", ...]" } else { "]" });
            out
        }
        Value::InlineTable(_) => "a table".into(),
        Value::Datetime(d) => d.value().to_string(),
    }
}

/// A TOML number (a float, or an integer) as `f64`; `None` for any other value.
pub(crate) fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Float(f) => Some(*f.value()),
        Value::Integer(i) => Some(*i.value() as f64),
        _ => None,
    }
}

fn item_start(item: &Item) -> Option<usize> {
    match item {
        Item::Value(v) => v.span().map(|s| s.start),
        Item::Table(t) => t.span().map(|s| s.start),
        Item::ArrayOfTables(a) => a.span().map(|s| s.start),
        Item::None => None,
    }
}

impl<'a> Table<'a> {
    /// The root table of a parsed document.
    pub(crate) fn root(src: Source<'a>, doc: &'a toml_edit::Document<String>) -> Self {
        Self {
            src,
            path: String::new(),
            table: doc.as_item().as_table_like(),
            at: Some(0),
            seen: RefCell::default(),
        }
    }

    /// A table with nothing in it (a section the file leaves out: every key takes its default).
    pub(crate) fn empty(src: Source<'a>, path: String, at: Option<usize>) -> Self {
        Self { src, path, table: None, at, seen: RefCell::default() }
    }

    /// The key path of `key` in this table.
    pub(crate) fn key_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_string()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    fn lookup(&self, name: &'static str) -> Option<(Option<usize>, &'a Item)> {
        let (k, item) = self.table?.get_key_value(name)?;
        self.seen.borrow_mut().push(name);
        let at = item_start(item).or_else(|| k.span().map(|s| s.start));
        Some((at, item))
    }

    /// Whether the file spells out `name` here.
    pub(crate) fn has(&self, name: &str) -> bool {
        self.table.is_some_and(|t| t.contains_key(name))
    }

    /// Whether `name` holds a table (`[a.name]` or `name = { ... }`) rather than a value.
    pub(crate) fn holds_table(&self, name: &str) -> bool {
        self.table.and_then(|t| t.get(name)).is_some_and(|i| i.as_table_like().is_some())
    }

    /// Where `name`'s value starts, or the table.
    pub(crate) fn offset_of(&self, name: &str) -> Option<usize> {
        self.table
            .and_then(|t| t.get_key_value(name))
            .and_then(|(k, i)| item_start(i).or_else(|| k.span().map(|s| s.start)))
            .or(self.at)
    }

    /// Where the value at `name[index]` (and its `component`-th number, when given) starts: an
    /// error about one entry of a list points at that entry, not at the list.
    #[cfg(feature = "hints")]
    pub(crate) fn entry_offset(&self, name: &str, index: usize, component: Option<usize>) -> Option<usize> {
        let array =
            self.table.and_then(|t| t.get(name)).and_then(|i| i.as_value()).and_then(|v| v.as_array())?;
        let entry = array.get(index)?;
        let inner = component.and_then(|j| entry.as_array().and_then(|a| a.get(j)));
        inner.unwrap_or(entry).span().map(|s| s.start)
    }

    /// An error about the key `name` (at its value when the file has it, else at the table).
    pub(crate) fn fail(&self, name: &str, message: impl Into<String>) -> InputError {
        self.src.error(self.offset_of(name), &self.key_path(name), message)
    }

    /// An error about the value of `key`: it, and what `key` accepts.
    pub(crate) fn reject(&self, key: &Key, value: &str) -> InputError {
        self.fail(key.name, format!("{value} is not accepted: expected {}", key.accepted()))
    }

    /// An error about this table itself.
    pub(crate) fn fail_here(&self, message: impl Into<String>) -> InputError {
        self.src.error(self.at, &self.path, message)
    }

    fn value(&self, key: &Key) -> Result<Option<(Option<usize>, &'a Value)>, InputError> {
        match self.lookup(key.name) {
            None => Ok(None),
            Some((at, Item::Value(v))) => Ok(Some((at, v))),
            Some((at, _)) => Err(self.src.error(
                at,
                &self.key_path(key.name),
                format!("a table is not accepted: expected {}", key.accepted()),
            )),
        }
    }

    /// A number of `key` (`None` when absent).
    pub(crate) fn opt_num(&self, key: &Key) -> Result<Option<f64>, InputError> {
        let Ty::Num(accepted) = key.ty else {
            return Err(self.fail_here(format!("{} is not a number key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        let Some(x) = number(v) else { return Err(self.reject(key, &shown(v))) };
        if accepted.contains(x) {
            Ok(Some(x))
        } else {
            Err(self.reject(key, &Num(x).to_string()))
        }
    }

    /// A number of `key`, its default when absent.
    pub(crate) fn num(&self, key: &Key) -> Result<f64, InputError> {
        match (self.opt_num(key)?, key.default) {
            (Some(x), _) => Ok(x),
            (None, crate::key::Dv::Num(d)) => Ok(d),
            (None, _) => Err(self.fail(key.name, format!("missing: expected {}", key.accepted()))),
        }
    }

    /// An integer of `key` (`None` when absent).
    pub(crate) fn opt_int(&self, key: &Key) -> Result<Option<i64>, InputError> {
        let Ty::Int { min, max } = key.ty else {
            return Err(self.fail_here(format!("{} is not an integer key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        match v {
            Value::Integer(i) if (min..=max).contains(i.value()) => Ok(Some(*i.value())),
            // As written: a float's "4.0" is not an integer even where its value is.
            Value::Float(_) => {
                let written =
                    v.span().and_then(|r| self.src.text.get(r)).map_or_else(|| shown(v), str::to_string);
                Err(self.reject(key, &(written + " (a decimal number)")))
            }
            other => Err(self.reject(key, &shown(other))),
        }
    }

    /// An integer of `key`, its default when absent.
    pub(crate) fn int(&self, key: &Key) -> Result<i64, InputError> {
        match (self.opt_int(key)?, key.default) {
            (Some(x), _) => Ok(x),
            (None, crate::key::Dv::Int(d)) => Ok(d),
            (None, _) => Err(self.fail(key.name, format!("missing: expected {}", key.accepted()))),
        }
    }

    /// A non-negative integer of `key` as a `u64`, its default when absent.
    pub(crate) fn uint(&self, key: &Key) -> Result<u64, InputError> {
        let v = self.int(key)?;
        u64::try_from(v).map_err(|_| self.reject(key, &v.to_string()))
    }

    /// A size of `key` (an integer the key's range keeps small), its default when absent.
    pub(crate) fn size(&self, key: &Key) -> Result<usize, InputError> {
        let v = self.int(key)?;
        usize::try_from(v).map_err(|_| self.reject(key, &v.to_string()))
    }

    /// A boolean of `key`, its default when absent.
    pub(crate) fn boolean(&self, key: &Key) -> Result<bool, InputError> {
        match self.value(key)? {
            Some((_, Value::Boolean(b))) => Ok(*b.value()),
            Some((_, other)) => Err(self.reject(key, &shown(other))),
            None => match key.default {
                crate::key::Dv::Bool(b) => Ok(b),
                _ => Ok(false),
            },
        }
    }

    /// The choice of `key` (`None` when absent).
    pub(crate) fn opt_choice(&self, key: &Key) -> Result<Option<&'static str>, InputError> {
        let Ty::Choice(of) = key.ty else {
            return Err(self.fail_here(format!("{} is not a choice key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        match v {
            Value::String(s) => match of.iter().find(|c| **c == s.value().as_str()) {
                Some(c) => Ok(Some(c)),
                None => Err(self.reject(key, &quoted(s.value()))),
            },
            other => Err(self.reject(key, &shown(other))),
        }
    }

    /// The choice of `key`, its default when absent.
    pub(crate) fn choice(&self, key: &Key) -> Result<&'static str, InputError> {
        match (self.opt_choice(key)?, key.default) {
            (Some(c), _) => Ok(c),
            (None, crate::key::Dv::Str(d)) => Ok(d),
            (None, _) => Err(self.fail(key.name, format!("missing: expected {}", key.accepted()))),
        }
    }

    /// The text of `key`, its default (or empty) when absent.
    pub(crate) fn text(&self, key: &Key) -> Result<String, InputError> {
        let Ty::Text { max_len } = key.ty else {
            return Err(self.fail_here(format!("{} is not a text key", key.name)));
        };
        match self.value(key)? {
            Some((_, Value::String(s))) => {
                let t = s.value();
                if t.chars().count() > max_len || t.chars().any(char::is_control) {
                    Err(self.reject(key, &quoted(t)))
                } else {
                    Ok(t.clone())
                }
            }
            Some((_, other)) => Err(self.reject(key, &shown(other))),
            None => Ok(match key.default {
                crate::key::Dv::Str(d) => d.to_string(),
                _ => String::new(),
            }),
        }
    }

    fn numbers(
        &self,
        key: &Key,
        v: &Value,
        len: usize,
        ok: impl Fn(f64) -> bool,
    ) -> Result<Vec<f64>, InputError> {
        let Value::Array(a) = v else { return Err(self.reject(key, &shown(v))) };
        if a.len() != len {
            return Err(self.reject(key, &shown(v)));
        }
        let mut out = Vec::with_capacity(len);
        for x in a.iter() {
            match number(x) {
                Some(x) if ok(x) => out.push(x),
                _ => return Err(self.reject(key, &shown(v))),
            }
        }
        Ok(out)
    }

    /// The numbers of point key `key`, checked (`None` when absent): one body for every `N`.
    fn point_values(&self, key: &Key) -> Result<Option<Vec<f64>>, InputError> {
        let Ty::Point(len, accepted) = key.ty else {
            return Err(self.fail_here(format!("{} is not a point key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        self.numbers(key, v, len, |x| accepted.contains(x)).map(Some)
    }

    /// The `N` numbers of `key`, its default when absent.
    pub(crate) fn point<const N: usize>(&self, key: &Key) -> Result<[f64; N], InputError> {
        let values = match (self.point_values(key)?, key.default) {
            (Some(xs), _) => xs,
            (None, crate::key::Dv::Nums(d)) => d.to_vec(),
            (None, _) => return Err(self.fail(key.name, format!("missing: expected {}", key.accepted()))),
        };
        values.try_into().map_err(|_| self.fail_here(format!("{} has the wrong length", key.name)))
    }

    /// The `[min, max]` of `key` (`None` when absent).
    pub(crate) fn opt_interval(&self, key: &Key) -> Result<Option<[f64; 2]>, InputError> {
        let Ty::Interval(accepted) = key.ty else {
            return Err(self.fail_here(format!("{} is not an interval key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        let xs = self.numbers(key, v, 2, |x| accepted.contains(x))?;
        match xs.as_slice() {
            [lo, hi] if lo <= hi => Ok(Some([*lo, *hi])),
            _ => Err(self.reject(key, &shown(v))),
        }
    }

    /// The list of `N`-number entries of `key` (empty when absent).
    pub(crate) fn points<const N: usize>(&self, key: &Key) -> Result<Vec<[f64; N]>, InputError> {
        let Ty::Points { len, max } = key.ty else {
            return Err(self.fail_here(format!("{} is not a list key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(Vec::new()) };
        let Value::Array(a) = v else { return Err(self.reject(key, &shown(v))) };
        if a.len() > max {
            return Err(
                self.fail(key.name, format!("{} entries are not accepted: expected at most {max}", a.len()))
            );
        }
        let mut out = Vec::with_capacity(a.len());
        for (i, entry) in a.iter().enumerate() {
            let at = entry.span().map(|s| s.start);
            let signed = Accepted::SignedMagnitude;
            let xs = self.numbers(key, entry, len, |x| signed.contains(x)).map_err(|_| {
                self.src.error(
                    at,
                    &format!("{}[{i}]", self.key_path(key.name)),
                    format!(
                        "{} is not accepted: expected {len} numbers, each {signed}{}",
                        shown(entry),
                        unit(key)
                    ),
                )
            })?;
            out.push(xs.try_into().map_err(|_| self.reject(key, &shown(entry)))?);
        }
        Ok(out)
    }

    /// The distinct choices listed in `key` (`None` when absent).
    pub(crate) fn opt_choices(&self, key: &Key) -> Result<Option<Vec<&'static str>>, InputError> {
        let Ty::Choices { of, max } = key.ty else {
            return Err(self.fail_here(format!("{} is not a list key", key.name)));
        };
        let Some((_, v)) = self.value(key)? else { return Ok(None) };
        let Value::Array(a) = v else { return Err(self.reject(key, &shown(v))) };
        if a.is_empty() || a.len() > max {
            return Err(self.reject(key, &shown(v)));
        }
        let mut out: Vec<&'static str> = Vec::with_capacity(a.len());
        for (i, entry) in a.iter().enumerate() {
            let path = format!("{}[{i}]", self.key_path(key.name));
            let at = entry.span().map(|s| s.start);
            let name = match entry {
                Value::String(s) => of.iter().find(|c| **c == s.value().as_str()).copied(),
                _ => None,
            };
            match name {
                Some(n) if !out.contains(&n) => out.push(n),
                Some(n) => return Err(self.src.error(at, &path, format!("\"{n}\" is listed twice"))),
                None => {
                    return Err(self.src.error(
                        at,
                        &path,
                        format!("{} is not accepted: expected one of {}", shown(entry), list(of)),
                    ))
                }
            }
        }
        Ok(Some(out))
    }

    /// The tables listed in `key` (`[{ ... }, ...]` or `[[key]]`), each to be read on its own.
    pub(crate) fn tables(&self, key: &Key) -> Result<Vec<Table<'a>>, InputError> {
        let Ty::Tables { max } = key.ty else {
            return Err(self.fail_here(format!("{} is not a table-list key", key.name)));
        };
        let Some((at, item)) = self.lookup(key.name) else { return Ok(Vec::new()) };
        let path = self.key_path(key.name);
        let mut out = Vec::new();
        let too_many = |n: usize| {
            self.src.error(at, &path, format!("{n} entries are not accepted: expected at most {max}"))
        };
        match item {
            Item::Value(Value::Array(a)) => {
                if a.len() > max {
                    return Err(too_many(a.len()));
                }
                for (i, v) in a.iter().enumerate() {
                    let p = format!("{path}[{i}]");
                    let vat = v.span().map(|s| s.start);
                    match v {
                        Value::InlineTable(t) => out.push(Table {
                            src: self.src,
                            path: p,
                            table: Some(t),
                            at: vat,
                            seen: RefCell::default(),
                        }),
                        other => {
                            return Err(self.src.error(
                                vat,
                                &p,
                                format!("{} is not accepted: expected a table {{ ... }}", shown(other)),
                            ))
                        }
                    }
                }
            }
            Item::ArrayOfTables(a) => {
                if a.len() > max {
                    return Err(too_many(a.len()));
                }
                for (i, t) in a.iter().enumerate() {
                    let tat = t.span().map(|s| s.start);
                    out.push(Table {
                        src: self.src,
                        path: format!("{path}[{i}]"),
                        table: Some(t),
                        at: tat,
                        seen: RefCell::default(),
                    });
                }
            }
            Item::Value(v) => return Err(self.reject(key, &shown(v))),
            _ => return Err(self.reject(key, "a table")),
        }
        Ok(out)
    }

    /// The sub-table `name` (`[robot]`, `[tune.swarm]`, `robot = { ... }`); an empty one when absent.
    pub(crate) fn section(&self, name: &'static str) -> Result<Table<'a>, InputError> {
        let path = self.key_path(name);
        match self.lookup(name) {
            None => Ok(Table::empty(self.src, path, self.at)),
            Some((at, Item::Table(t))) => {
                Ok(Table { src: self.src, path, table: Some(t), at, seen: RefCell::default() })
            }
            Some((at, Item::Value(Value::InlineTable(t)))) => {
                Ok(Table { src: self.src, path, table: Some(t), at, seen: RefCell::default() })
            }
            Some((at, Item::Value(v))) => Err(self.src.error(
                at,
                &path,
                format!("{} is not accepted: expected a table [{path}]", shown(v)),
            )),
            Some((at, _)) => Err(self.src.error(
                at,
                &path,
                format!("a list of tables is not accepted: expected one table [{path}]"),
            )),
        }
    }

    /// Refuses `key` when the file gives it: it would have no effect (`why`).
    pub(crate) fn forbid(&self, key: &Key, why: &str) -> Result<(), InputError> {
        if self.has(key.name) {
            self.seen.borrow_mut().push(key.name);
            Err(self.fail(key.name, format!("has no effect {why}; remove it")))
        } else {
            Ok(())
        }
    }

    /// Refuses every key this table has that is not in `keys` (nor read already).
    pub(crate) fn finish(&self, keys: &[Key]) -> Result<(), InputError> {
        let Some(t) = self.table else { return Ok(()) };
        let seen = self.seen.borrow();
        for (name, _) in t.iter() {
            if seen.contains(&name) {
                continue;
            }
            if keys.iter().any(|k| k.name == name) {
                return Err(self.fail(name, "has no effect with the rest of this section; remove it"));
            }
            let names: Vec<&str> = keys.iter().map(|k| k.name).collect();
            let here = if self.path.is_empty() { "the file".to_string() } else { format!("[{}]", self.path) };
            let accepted = if names.is_empty() { "none".to_string() } else { names.join(", ") };
            let at = t.get_key_value(name).and_then(|(k, _)| k.span()).map(|s| s.start).or(self.at);
            let short = shortened(name);
            return Err(self.src.error(
                at,
                &self.key_path(&short),
                format!("unknown key {} in {here}; accepted: {accepted}", quoted(&short)),
            ));
        }
        Ok(())
    }
}

fn unit(key: &Key) -> String {
    if key.unit.is_empty() {
        String::new()
    } else {
        format!(" ({})", key.unit)
    }
}

/// A key as long as the file is named by its first 80 characters, not echoed whole.
#[cfg(feature = "hints")]
fn shortened(name: &str) -> std::borrow::Cow<'_, str> {
    let short: String = name.chars().take(80).collect();
    if short.len() < name.len() {
        format!("{short}...").into()
    } else {
        name.into()
    }
}

/// Without hints a key is named as it is.
#[cfg(not(feature = "hints"))]
fn shortened(name: &str) -> std::borrow::Cow<'_, str> {
    name.into()
}
