//! The one error type of this crate.

use std::fmt;

/// What went wrong, broadly: lets a caller tell a missing file from a bad scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ErrorKind {
    /// The file could not be read (missing, unreadable, too large, not UTF-8).
    Io,
    /// The text is not TOML / JSON, or does not fit the schema (unknown field, wrong type,
    /// missing required field). Comes with a line and column when the parser knows them.
    Syntax,
    /// The text fits the schema but a value breaks a rule (a negative radius, a bow-tie polygon,
    /// a start of the wrong dimension, …).
    Invalid,
}

/// A line and column in the scene text, both counted from 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Location {
    /// Line, from 1.
    pub line: usize,
    /// Column (in characters), from 1.
    pub column: usize,
}

/// Why a scene was refused: the file, the field path inside it (`obstacles[2].circle.radius`),
/// and a message giving the value and what is allowed.
///
/// Displays as `{file}: {field}: {message}`, followed by ` (line L, column C)` when the parser
/// knows where the problem is.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneError {
    /// The file (or other origin) the scene came from.
    pub file: String,
    /// The field path, e.g. `arm.links[1]`, `obstacles[0].polygon`, `query.goal`; `(document)`
    /// for the whole text and `(file)` for reading errors.
    pub field: String,
    /// What is wrong: the value and the rule it breaks.
    pub message: String,
    /// Where in the text, for syntax and schema errors.
    pub location: Option<Location>,
    /// What kind of error it is.
    pub kind: ErrorKind,
}

impl SceneError {
    /// A validation error (kind [`ErrorKind::Invalid`]) without a location.
    pub fn invalid(file: &str, field: impl Into<String>, message: impl Into<String>) -> Self {
        Self {
            file: file.to_owned(),
            field: field.into(),
            message: message.into(),
            location: None,
            kind: ErrorKind::Invalid,
        }
    }
}

impl fmt::Display for SceneError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}: {}", self.file, self.field, self.message)?;
        if let Some(loc) = self.location {
            write!(f, " (line {}, column {})", loc.line, loc.column)?;
        }
        Ok(())
    }
}

impl std::error::Error for SceneError {}

/// Converts a byte offset in `text` into a 1-based line and column (columns in characters).
pub(crate) fn location_of(text: &str, offset: usize) -> Location {
    let offset = offset.min(text.len());
    let before = text.get(..offset).unwrap_or(text);
    let line = before.matches('\n').count() + 1;
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let column = before.get(line_start..).map_or(0, |s| s.chars().count()) + 1;
    Location { line, column }
}
