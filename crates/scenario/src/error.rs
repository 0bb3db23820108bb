//! The one error of the scenario layer: a value that is not accepted, located in its file.

use std::fmt;

/// A value in a scenario that is not accepted: the file, the 1-based line and column of the
/// offending value (or key, or table), the key path, and a message with the value and what is
/// accepted.
///
/// Boxed, so that a `Result<T, InputError>` is two words: the readers return one for each of
/// the file's keys, and a small error keeps their code (and the browser's module) small.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError(Box<Located>);

/// The parts of an [`InputError`] (reached through it by `Deref`).
#[derive(Clone, Debug, PartialEq)]
pub struct Located {
    /// The file, as given.
    pub file: String,
    /// 1-based line and column, where the text has one.
    pub position: Option<(usize, usize)>,
    /// The key path (`robot.mass`, `tune.params[1].name`); empty for the file as a whole.
    pub path: String,
    /// The value and what is accepted.
    pub message: String,
}

impl InputError {
    /// An error in `file` at `position` (1-based line and column) for the key `path`.
    pub fn new(file: String, position: Option<(usize, usize)>, path: String, message: String) -> Self {
        Self(Box::new(Located { file, position, path, message }))
    }
}

impl std::ops::Deref for InputError {
    type Target = Located;
    fn deref(&self) -> &Located {
        &self.0
    }
}

impl std::ops::DerefMut for InputError {
    fn deref_mut(&mut self) -> &mut Located {
        &mut self.0
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.position {
            Some((l, c)) => write!(f, "{}:{l}:{c}: ", self.file)?,
            None => write!(f, "{}: ", self.file)?,
        }
        if self.path.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.path, self.message)
        }
    }
}

impl std::error::Error for InputError {}

/// 1-based (line, column) of byte `offset` in `src` (columns count characters).
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let mut end = offset.min(src.len());
    while !src.is_char_boundary(end) {
        end -= 1;
    }
    let before = &src[..end];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Text safe to quote in a message: control characters escaped, cut at 80 characters.
pub fn quoted(s: &str) -> String {
    let mut out = String::from("\"");
    for (i, c) in s.chars().enumerate() {
        if i == 80 {
            out.push_str("...");
            break;
        }
        out.extend(c.escape_debug());
    }
    out.push('"');
    out
}
