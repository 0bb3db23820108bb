//! The specification of a key of the scenario file: its name, type, default, unit and one line
//! of documentation. Each section lists its keys once; validation, `waylay example`, the filled-in
//! file of `waylay validate` and the browser all read those lists.

use waylay_core::{Accepted, ParamSpec};

/// The type of a key's value and what it accepts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Ty {
    /// A number (an integer literal is accepted too).
    Num(Accepted),
    /// An integer in `[min, max]`.
    Int {
        /// Smallest accepted.
        min: i64,
        /// Largest accepted.
        max: i64,
    },
    /// `true` or `false`.
    Bool,
    /// One of these strings.
    Choice(&'static [&'static str]),
    /// A string of at most `max_len` characters, without control characters.
    Text {
        /// Longest accepted, in characters.
        max_len: usize,
    },
    /// Exactly `len` numbers, each accepted by the `Accepted`.
    Point(usize, Accepted),
    /// A list of at most `max` arrays of exactly `len` numbers, each in `[-1e6, 1e6]`
    /// ([`Accepted::SignedMagnitude`]: points, poses, knots).
    Points {
        /// Numbers per entry.
        len: usize,
        /// Most entries.
        max: usize,
    },
    /// `[min, max]` with `min <= max`, each end accepted by the `Accepted`.
    Interval(Accepted),
    /// A list of at most `max` distinct strings out of `of`.
    Choices {
        /// The accepted strings.
        of: &'static [&'static str],
        /// Most entries.
        max: usize,
    },
    /// A section: a table of keys of its own.
    Section,
    /// A list of at most `max` tables (`[{ ... }, ...]`), each read by its section's code.
    Tables {
        /// Most entries.
        max: usize,
    },
}

/// A key's default.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Dv {
    /// Off unless given (or, for a required key, none).
    None,
    /// A number.
    Num(f64),
    /// An integer.
    Int(i64),
    /// A boolean.
    Bool(bool),
    /// A string.
    Str(&'static str),
    /// Numbers.
    Nums(&'static [f64]),
    /// An empty list.
    Empty,
}

/// One key of a section.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Key {
    /// Its name in the section.
    pub name: &'static str,
    /// Its type.
    pub ty: Ty,
    /// Its default.
    pub default: Dv,
    /// Unit of its numbers (m, rad, s, N m, ...), empty for none.
    pub unit: &'static str,
    /// What it is, in one line.
    pub doc: &'static str,
}

impl Key {
    /// A key of a core parameter spec (a controller's or a heading's).
    pub fn of_param(p: &'static ParamSpec) -> Self {
        Self {
            name: p.name,
            ty: Ty::Num(p.accepted),
            default: p.default.map_or(Dv::None, Dv::Num),
            unit: p.unit,
            doc: p.doc,
        }
    }

    /// What the key accepts, in words, with its unit.
    pub fn accepted(&self) -> String {
        let unit = if self.unit.is_empty() { String::new() } else { format!(" ({})", self.unit) };
        match self.ty {
            Ty::Num(a) => format!("{a}{unit}"),
            Ty::Int { min, max } => format!("an integer in [{min}, {max}]"),
            Ty::Bool => "true or false".into(),
            Ty::Choice(of) => format!("one of {}", list(of)),
            Ty::Text { max_len } => {
                format!("a string of at most {max_len} characters without control characters")
            }
            Ty::Point(n, a) => format!("{n} numbers, each {a}{unit}"),
            Ty::Points { len, max } => {
                format!(
                    "a list of at most {max} arrays of {len} numbers, each {}{unit}",
                    Accepted::SignedMagnitude
                )
            }
            Ty::Interval(a) => format!("[min, max] with min <= max, each {a}{unit}"),
            Ty::Choices { of, max } => format!("a list of at most {max} distinct names out of {}", list(of)),
            Ty::Section => "a table".into(),
            Ty::Tables { max } => format!("a list of at most {max} tables"),
        }
    }
}

/// `"a", "b" or "c"`.
pub fn list(of: &[&str]) -> String {
    let q: Vec<String> = of.iter().map(|s| format!("\"{s}\"")).collect();
    match q.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
        _ => q.join(""),
    }
}

/// A key's documentation: the line itself, or nothing in a build without the `docs` feature
/// (the browser's module, whose controls read the lines from `specs.json` instead).
pub const fn doc_of(line: &'static str) -> &'static str {
    if cfg!(feature = "docs") {
        line
    } else {
        ""
    }
}

/// A number key.
pub const fn num(
    name: &'static str,
    unit: &'static str,
    default: f64,
    a: Accepted,
    doc: &'static str,
) -> Key {
    Key { name, ty: Ty::Num(a), default: Dv::Num(default), unit, doc: doc_of(doc) }
}

/// A number key that is off unless given.
pub const fn opt_num(name: &'static str, unit: &'static str, a: Accepted, doc: &'static str) -> Key {
    Key { name, ty: Ty::Num(a), default: Dv::None, unit, doc: doc_of(doc) }
}

/// An integer key.
pub const fn int(name: &'static str, default: i64, min: i64, max: i64, doc: &'static str) -> Key {
    Key { name, ty: Ty::Int { min, max }, default: Dv::Int(default), unit: "", doc: doc_of(doc) }
}

/// An integer key that is off unless given.
pub const fn opt_int(name: &'static str, min: i64, max: i64, doc: &'static str) -> Key {
    Key { name, ty: Ty::Int { min, max }, default: Dv::None, unit: "", doc: doc_of(doc) }
}

/// A choice key.
pub const fn choice(
    name: &'static str,
    of: &'static [&'static str],
    default: &'static str,
    doc: &'static str,
) -> Key {
    Key { name, ty: Ty::Choice(of), default: Dv::Str(default), unit: "", doc: doc_of(doc) }
}

/// A key of `N` numbers.
pub const fn point(
    name: &'static str,
    unit: &'static str,
    default: &'static [f64],
    a: Accepted,
    doc: &'static str,
) -> Key {
    Key { name, ty: Ty::Point(default.len(), a), default: Dv::Nums(default), unit, doc: doc_of(doc) }
}

/// A `[min, max]` key that is off unless given.
pub const fn interval(name: &'static str, unit: &'static str, a: Accepted, doc: &'static str) -> Key {
    Key { name, ty: Ty::Interval(a), default: Dv::None, unit, doc: doc_of(doc) }
}

/// A section key.
pub const fn section(name: &'static str, doc: &'static str) -> Key {
    Key { name, ty: Ty::Section, default: Dv::None, unit: "", doc: doc_of(doc) }
}
