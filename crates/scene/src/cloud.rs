//! Laser scans and point files, read as point-set obstacles.
//!
//! - **Scans**: a ROS `sensor_msgs/LaserScan` as `ros2 topic echo --once --full-length /scan`
//!   or ROS 1's `rostopic echo -n1 /scan` prints it (YAML; a trailing `---` is fine):
//!   `angle_min`, `angle_max`, `angle_increment`, `range_min`, `range_max` and `ranges`, block
//!   (`- 1.25`) or flow (`[1.25, inf]`) style, with `.inf` / `inf` / `-inf` / `nan` (any case)
//!   for no return; `header`, `time_increment`, `scan_time` and `intensities` are read and
//!   ignored. Return `i` is at angle `angle_min + i · angle_increment` in the sensor frame;
//!   it becomes a point when it is finite and `range_min ≤ r ≤ range_max` (REP 117's `-inf`,
//!   "too close to measure", gives no point either). The sensor's pose in the scene,
//!   `pose = [x, y, yaw]`, places the points.
//! - **Point files**: NumPy `.npy` (format 1.0 to 3.0, `float32` or `float64` of either byte
//!   order, shape `(N, 2)`, C or Fortran order), or text `.csv` with `x,y` per line (an optional
//!   `x,y` header line, blank lines and `#` comment lines skipped).
//!
//! Every file's size is checked from its metadata before it is read; coordinates must be
//! finite and within ±[`MAX_COORDINATE`]; a non-finite value is refused with the file and the
//! row named.

use crate::{ErrorKind, MAX_COORDINATE, SceneError};
use nalgebra::{Point2, Vector2};
use serde::Deserialize;
use std::path::Path;

/// The largest scan YAML file read, in bytes (32 MiB; a 100 000-return scan as
/// `ros2 topic echo` prints it, intensities included, takes about 2.5 MB).
pub const MAX_SCAN_YAML_BYTES: u64 = 32 * 1024 * 1024;

/// The largest point file (`.npy` or `.csv`) read, in bytes (64 MiB: a million points as
/// `float64` take 16 MB, as CSV about 40 MB).
pub const MAX_POINTS_FILE_BYTES: u64 = 64 * 1024 * 1024;

/// The most points a scene may hold in all its scans and point files together.
pub const MAX_POINTS: usize = 1_000_000;

/// A laser scan as read (the fields the points need).
#[derive(Clone, Debug, PartialEq)]
pub struct LaserScan {
    /// Angle of the first return, radians, in the sensor frame.
    pub angle_min: f64,
    /// Angle of the last return (read for validation only).
    pub angle_max: f64,
    /// Angle between returns (negative for a clockwise scan).
    pub angle_increment: f64,
    /// Shortest valid range, metres.
    pub range_min: f64,
    /// Longest valid range, metres.
    pub range_max: f64,
    /// The ranges; `±∞` and NaN for no return.
    pub ranges: Vec<f64>,
}

impl LaserScan {
    /// The world points of the valid returns, for a sensor at `pose = [x, y, yaw]`, in
    /// return order.
    ///
    /// # Example
    /// ```
    /// use cspace_scene::LaserScan;
    /// let scan = LaserScan {
    ///     angle_min: 0.0, angle_max: std::f64::consts::FRAC_PI_2,
    ///     angle_increment: std::f64::consts::FRAC_PI_2, range_min: 0.1, range_max: 5.0,
    ///     ranges: vec![1.0, f64::INFINITY],
    /// };
    /// let p = scan.points([2.0, 0.0, std::f64::consts::FRAC_PI_2]);
    /// assert_eq!(p.len(), 1);
    /// assert!((p[0].x - 2.0).abs() < 1e-12 && (p[0].y - 1.0).abs() < 1e-12);
    /// ```
    pub fn points(&self, pose: [f64; 3]) -> Vec<Point2<f64>> {
        let origin = Point2::new(pose[0], pose[1]);
        self.ranges
            .iter()
            .enumerate()
            .filter(|(_, r)| r.is_finite() && (self.range_min..=self.range_max).contains(*r))
            .map(|(i, &r)| {
                let a = pose[2] + self.angle_min + i as f64 * self.angle_increment;
                let (s, c) = a.sin_cos();
                origin + Vector2::new(c, s) * r
            })
            .collect()
    }
}

/// The message's fields; the ones the points do not need are read and ignored.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScan {
    #[serde(default)]
    header: Option<serde::de::IgnoredAny>,
    angle_min: Option<f64>,
    angle_max: Option<f64>,
    angle_increment: Option<f64>,
    #[serde(default)]
    time_increment: Option<serde::de::IgnoredAny>,
    #[serde(default)]
    scan_time: Option<serde::de::IgnoredAny>,
    range_min: Option<f64>,
    range_max: Option<f64>,
    ranges: Option<Vec<Range>>,
    #[serde(default)]
    intensities: Option<serde::de::IgnoredAny>,
}

/// One range: a number, or `inf` / `nan` as ROS 1 prints them (plain YAML strings).
struct Range(f64);

impl<'de> Deserialize<'de> for Range {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = Range;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a range in metres, or inf / .inf / -inf / nan for no return")
            }
            fn visit_f64<E>(self, v: f64) -> Result<Range, E> {
                Ok(Range(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<Range, E> {
                Ok(Range(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<Range, E> {
                Ok(Range(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Range, E> {
                let t = v.trim();
                let (neg, body) = match t.strip_prefix('-') {
                    Some(rest) => (true, rest),
                    None => (false, t.strip_prefix('+').unwrap_or(t)),
                };
                let body = body.strip_prefix('.').unwrap_or(body).to_ascii_lowercase();
                match body.as_str() {
                    "inf" | "infinity" => Ok(Range(if neg {
                        f64::NEG_INFINITY
                    } else {
                        f64::INFINITY
                    })),
                    "nan" => Ok(Range(f64::NAN)),
                    _ if t.starts_with("...") => Err(E::custom(
                        "the echo was truncated (`...`): ros2 topic echo shortens arrays unless asked, echo it with `ros2 topic echo --once --full-length /scan`",
                    )),
                    _ => Err(E::custom(format!(
                        "`{v}` is not a range: a number in metres, or inf / .inf / -inf / nan for no return"
                    ))),
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// Reads a file of at most `limit` bytes: a regular file's size from its metadata first.
fn read_limited(path: &Path, limit: u64, what: &str) -> Result<Vec<u8>, SceneError> {
    use std::io::Read;
    let name = path.display().to_string();
    let io = |message: String| SceneError {
        kind: ErrorKind::Io,
        ..SceneError::invalid(&name, "(file)", message)
    };
    let meta =
        std::fs::metadata(path).map_err(|e| io(format!("the {what} cannot be read: {e}")))?;
    if meta.is_dir() {
        return Err(io(format!("the {what} is a folder, not a file")));
    }
    if meta.is_file() && meta.len() > limit {
        return Err(io(format!(
            "the {what} has {} bytes, more than the {limit} bytes allowed",
            meta.len()
        )));
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(limit + 1).read_to_end(&mut bytes))
        .map_err(|e| io(format!("the {what} cannot be read: {e}")))?;
    if bytes.len() as u64 > limit {
        return Err(io(format!(
            "the {what} holds more than the {limit} bytes allowed"
        )));
    }
    Ok(bytes)
}

/// Reads a scan YAML file (see the module docs). Errors name the file and the field.
pub fn load_scan(path: &Path) -> Result<LaserScan, SceneError> {
    let bytes = read_limited(path, MAX_SCAN_YAML_BYTES, "scan file")?;
    let name = path.display().to_string();
    let text = String::from_utf8(bytes).map_err(|e| SceneError {
        kind: ErrorKind::Io,
        ..SceneError::invalid(
            &name,
            "(file)",
            format!(
                "the scan file is not UTF-8 text (invalid byte at offset {})",
                e.utf8_error().valid_up_to()
            ),
        )
    })?;
    parse_scan(&text, &name)
}

/// Parses a scan's YAML text; `name` is used in errors.
pub fn parse_scan(text: &str, name: &str) -> Result<LaserScan, SceneError> {
    let syntax = |e: serde_yaml_ng::Error| SceneError {
        file: name.to_owned(),
        field: "(document)".to_owned(),
        location: e.location().map(|l| crate::Location {
            line: l.line(),
            column: l.column(),
        }),
        message: format!(
            "not a sensor_msgs/LaserScan as `ros2 topic echo --once` or `rostopic echo -n1` prints it (YAML with angle_min, angle_max, angle_increment, range_min, range_max, ranges): {e}"
        ),
        kind: ErrorKind::Syntax,
    };
    // The two long arrays by hand when they are laid out as the echo prints them (a YAML
    // parser spends ~2 µs on each item); anything else goes to the YAML parser whole.
    let (text, fast_ranges) = match split_arrays(text) {
        Some((rest, ranges)) => (std::borrow::Cow::Owned(rest), ranges),
        None => (std::borrow::Cow::Borrowed(text), None),
    };
    // The echo ends the message with `---`, which YAML reads as a second (empty) document.
    let mut raw = None;
    for doc in serde_yaml_ng::Deserializer::from_str(&text) {
        let value: Option<RawScan> = Option::deserialize(doc).map_err(syntax)?;
        if let Some(v) = value {
            if raw.is_some() {
                return Err(SceneError::invalid(
                    name,
                    "(document)",
                    "holds more than one message: echo one scan (`ros2 topic echo --once`, `rostopic echo -n1`)",
                ));
            }
            raw = Some(v);
        }
    }
    let Some(raw) = raw else {
        return Err(SceneError::invalid(
            name,
            "(document)",
            "is empty: expected one sensor_msgs/LaserScan as `ros2 topic echo --once` prints it",
        ));
    };
    let _ = (
        raw.header,
        raw.time_increment,
        raw.scan_time,
        raw.intensities,
    );
    let err = |field: &str, message: String| SceneError::invalid(name, field, message);
    let need = |field: &str, v: Option<f64>| {
        let v = v.ok_or_else(|| err(field, "missing: a LaserScan has it".to_owned()))?;
        if !v.is_finite() {
            return Err(err(
                field,
                format!("{v:?} is not allowed: it must be a finite number"),
            ));
        }
        Ok(v)
    };
    let angle_min = need("angle_min", raw.angle_min)?;
    let angle_max = need("angle_max", raw.angle_max)?;
    let angle_increment = need("angle_increment", raw.angle_increment)?;
    let range_min = need("range_min", raw.range_min)?;
    let range_max = need("range_max", raw.range_max)?;
    let ranges: Vec<f64> = match (raw.ranges, fast_ranges) {
        (Some(r), _) => r.into_iter().map(|r| r.0).collect(),
        (None, Some(r)) => r,
        (None, None) => return Err(err("ranges", "missing: a LaserScan has it".to_owned())),
    };
    if angle_min.abs() > 8.0 * std::f64::consts::PI || angle_max.abs() > 8.0 * std::f64::consts::PI
    {
        return Err(err(
            "angle_min",
            format!("angles [{angle_min:?}, {angle_max:?}] are not allowed: within ±8π radians"),
        ));
    }
    if ranges.len() > 1 && angle_increment == 0.0 {
        return Err(err(
            "angle_increment",
            format!(
                "0 is not allowed with {} ranges: the returns would all lie on one ray",
                ranges.len()
            ),
        ));
    }
    if ranges.len() > MAX_POINTS {
        return Err(err(
            "ranges",
            format!(
                "{} ranges is more than the {MAX_POINTS} points a scene may hold",
                ranges.len()
            ),
        ));
    }
    if range_min < 0.0 || range_max < range_min || range_max > MAX_COORDINATE {
        return Err(err(
            "range_max",
            format!(
                "range_min {range_min:?}, range_max {range_max:?} are not allowed: 0 <= range_min <= range_max <= {MAX_COORDINATE:e} m"
            ),
        ));
    }
    Ok(LaserScan {
        angle_min,
        angle_max,
        angle_increment,
        range_min,
        range_max,
        ranges,
    })
}

/// One array item as the echo prints it: a number, `inf` / `.inf` / `-inf` / `nan` (any case);
/// `None` for anything else (quoted, a comment, a tag), left to the YAML parser.
fn fast_item(item: &str) -> Option<f64> {
    let t = item.trim();
    let (neg, body) = match t.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    if let Some(special) = body.strip_prefix('.') {
        return match special.to_ascii_lowercase().as_str() {
            "inf" => Some(if neg {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            }),
            "nan" => Some(f64::NAN),
            // `.5` is a number too.
            _ => t.parse().ok(),
        };
    }
    if !body
        .starts_with(|c: char| c.is_ascii_digit() || c == 'i' || c == 'I' || c == 'n' || c == 'N')
    {
        return None;
    }
    t.parse().ok()
}

/// The text without its top-level `ranges:` and `intensities:` arrays, and the ranges, when
/// both arrays are laid out as `ros2 topic echo` (block: `- v` lines) or `rostopic echo`
/// (flow on one line: `[a, b]`) prints them and every item is a plain number or inf / nan.
/// `None` when anything differs: the YAML parser then reads the whole text.
fn split_arrays(text: &str) -> Option<(String, Option<Vec<f64>>)> {
    let mut rest = String::with_capacity(1024);
    let mut ranges = None;
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let key = ["ranges", "intensities"]
            .into_iter()
            .find(|k| line.strip_prefix(k).is_some_and(|r| r.starts_with(':')));
        let Some(key) = key else {
            rest.push_str(line);
            rest.push('\n');
            continue;
        };
        let value = line[key.len() + 1..].trim();
        let mut items = Vec::new();
        if value.is_empty() {
            while let Some(next) = lines.peek() {
                let t = next.trim_start();
                let Some(item) = t.strip_prefix("- ").or_else(|| (t == "-").then_some("")) else {
                    break;
                };
                if key == "ranges" {
                    items.push(fast_item(item)?);
                }
                lines.next();
            }
        } else {
            let inner = value.strip_prefix('[')?.strip_suffix(']')?;
            if key == "ranges" {
                for item in inner.split(',').filter(|s| !s.trim().is_empty()) {
                    items.push(fast_item(item)?);
                }
            }
        }
        if key == "ranges" {
            if ranges.is_some() {
                return None;
            }
            ranges = Some(items);
        }
    }
    Some((rest, ranges))
}

/// Reads a point file: `.npy` or `.csv` by its extension (any case). Errors name the file and
/// the row.
pub fn load_points(path: &Path) -> Result<Vec<Point2<f64>>, SceneError> {
    let name = path.display().to_string();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("npy") => {
            let bytes = read_limited(path, MAX_POINTS_FILE_BYTES, "point file")?;
            parse_npy(&bytes, &name)
        }
        Some("csv") => {
            let bytes = read_limited(path, MAX_POINTS_FILE_BYTES, "point file")?;
            let text = String::from_utf8(bytes).map_err(|e| {
                SceneError::invalid(
                    &name,
                    "(file)",
                    format!(
                        "the point file is not UTF-8 text (invalid byte at offset {})",
                        e.utf8_error().valid_up_to()
                    ),
                )
            })?;
            parse_csv(&text, &name)
        }
        _ => Err(SceneError::invalid(
            &name,
            "(file)",
            "is neither `.npy` nor `.csv`: point files are NumPy .npy arrays of shape (N, 2) or CSV text with x,y per line",
        )),
    }
}

/// Checks one point read from row `row` of a file.
fn checked(name: &str, row: String, x: f64, y: f64) -> Result<Point2<f64>, SceneError> {
    if !x.is_finite() || !y.is_finite() || x.abs() > MAX_COORDINATE || y.abs() > MAX_COORDINATE {
        return Err(SceneError::invalid(
            name,
            row,
            format!(
                "point [{x:?}, {y:?}] is not allowed: coordinates must be finite numbers within ±{MAX_COORDINATE:e} m"
            ),
        ));
    }
    Ok(Point2::new(x, y))
}

/// Parses CSV text of `x,y` lines; `name` is used in errors.
///
/// # Example
/// ```
/// let p = cspace_scene::parse_csv("x,y\n0.5, 1.0\n# a comment\n\n2,3\n", "c.csv")?;
/// assert_eq!(p.len(), 2);
/// let bad = cspace_scene::parse_csv("0,0\n1,nan\n", "c.csv").unwrap_err();
/// assert_eq!(bad.field, "line 2");
/// # Ok::<(), cspace_scene::SceneError>(())
/// ```
pub fn parse_csv(text: &str, name: &str) -> Result<Vec<Point2<f64>>, SceneError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let row = || format!("line {}", i + 1);
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        if out.is_empty()
            && fields.len() == 2
            && fields[0].eq_ignore_ascii_case("x")
            && fields[1].eq_ignore_ascii_case("y")
        {
            continue;
        }
        if fields.len() != 2 {
            return Err(SceneError::invalid(
                name,
                row(),
                format!(
                    "`{line}` is not a point: expected two numbers x,y, got {} fields",
                    fields.len()
                ),
            ));
        }
        let num = |s: &str| {
            s.parse::<f64>().map_err(|_| {
                SceneError::invalid(
                    name,
                    row(),
                    format!("`{s}` is not a number: expected x,y in metres"),
                )
            })
        };
        let (x, y) = (num(fields[0])?, num(fields[1])?);
        out.push(checked(name, row(), x, y)?);
        if out.len() > MAX_POINTS {
            return Err(SceneError::invalid(
                name,
                row(),
                format!("more than the {MAX_POINTS} points a scene may hold"),
            ));
        }
    }
    Ok(out)
}

/// Parses a NumPy `.npy` array of shape `(N, 2)`, `float32` or `float64`, C or Fortran order;
/// `name` is used in errors.
pub fn parse_npy(bytes: &[u8], name: &str) -> Result<Vec<Point2<f64>>, SceneError> {
    let bad = |message: String| SceneError::invalid(name, "(header)", message);
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(bad(
            "is not a NumPy .npy file (no \\x93NUMPY magic string)".to_owned()
        ));
    }
    let major = bytes[6];
    let (header_len, start): (usize, usize) = match major {
        1 => (usize::from(u16::from_le_bytes([bytes[8], bytes[9]])), 10),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        _ => {
            return Err(bad(format!(
                ".npy format version {major} is not supported: versions 1, 2 and 3 are"
            )));
        }
    };
    let data_start = start
        .checked_add(header_len)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| bad("the header runs past the end of the file".to_owned()))?;
    let header = std::str::from_utf8(&bytes[start..data_start])
        .map_err(|_| bad("the header is not text".to_owned()))?;
    let descr = dict_value(header, "descr")
        .ok_or_else(|| bad(format!("no 'descr' in the header `{}`", header.trim())))?;
    let descr = descr.trim().trim_matches(|c| c == '\'' || c == '"');
    let (size, little) = match descr {
        "<f8" | "=f8" => (8, true),
        ">f8" => (8, false),
        "<f4" | "=f4" => (4, true),
        ">f4" => (4, false),
        other => {
            return Err(bad(format!(
                "dtype `{other}` is not supported: float32 ('<f4') or float64 ('<f8') points are"
            )));
        }
    };
    let fortran = match dict_value(header, "fortran_order").map(str::trim) {
        Some("False") => false,
        Some("True") => true,
        _ => return Err(bad("no fortran_order True/False in the header".to_owned())),
    };
    let shape =
        dict_value(header, "shape").ok_or_else(|| bad("no 'shape' in the header".to_owned()))?;
    let dims: Vec<usize> = shape
        .trim()
        .trim_start_matches('(')
        .trim_end_matches(')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse::<usize>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad(format!("shape {shape} is not a tuple of sizes")))?;
    let n = match dims.as_slice() {
        [n, 2] => *n,
        _ => {
            return Err(bad(format!(
                "shape {} is not allowed: points are an (N, 2) array",
                shape.trim()
            )));
        }
    };
    if n > MAX_POINTS {
        return Err(bad(format!(
            "{n} points is more than the {MAX_POINTS} a scene may hold"
        )));
    }
    let data = &bytes[data_start..];
    if data.len() != n * 2 * size {
        return Err(bad(format!(
            "the data holds {} bytes, the header's shape ({n}, 2) of {size}-byte floats needs {}",
            data.len(),
            n * 2 * size
        )));
    }
    let value = |k: usize| -> f64 {
        let b = &data[k * size..(k + 1) * size];
        if size == 8 {
            let a: [u8; 8] = [b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7]];
            if little {
                f64::from_le_bytes(a)
            } else {
                f64::from_be_bytes(a)
            }
        } else {
            let a: [u8; 4] = [b[0], b[1], b[2], b[3]];
            f64::from(if little {
                f32::from_le_bytes(a)
            } else {
                f32::from_be_bytes(a)
            })
        }
    };
    (0..n)
        .map(|i| {
            let (x, y) = if fortran {
                (value(i), value(n + i))
            } else {
                (value(2 * i), value(2 * i + 1))
            };
            checked(name, format!("row {i}"), x, y)
        })
        .collect()
}

/// The text after `'key':` in a Python dict literal, up to the next top-level comma (a tuple's
/// commas are inside its parentheses).
fn dict_value<'a>(header: &'a str, key: &str) -> Option<&'a str> {
    let at = header
        .find(&format!("'{key}'"))
        .or_else(|| header.find(&format!("\"{key}\"")))?;
    let rest = &header[at + key.len() + 2..];
    let rest = rest.trim_start().strip_prefix(':')?;
    let mut depth = 0i32;
    for (i, c) in rest.char_indices() {
        match c {
            '(' => depth += 1,
            ')' => depth -= 1,
            ',' | '}' if depth == 0 => return Some(&rest[..i]),
            _ => {}
        }
    }
    None
}

impl crate::Scene {
    /// The same scene with one more obstacle: `points`, each a closed disc of `radius` metres
    /// (`≥ 0`), as a scan or a point file would give them (the Python package's
    /// `Scene.with_points`). Written back by [`Scene::to_toml`](crate::Scene::to_toml) as
    /// inline `points = [[x, y], ...]`.
    ///
    /// # Errors
    /// A point that is not finite or beyond ±[`MAX_COORDINATE`] (the field names its row), a
    /// bad radius, or more than [`MAX_POINTS`] points in the scene.
    ///
    /// # Example
    /// ```
    /// use nalgebra::Point2;
    /// let seed = cspace_scene::Scene::seed();
    /// let wall: Vec<_> = (0..100).map(|k| Point2::new(0.9, k as f64 / 100.0)).collect();
    /// let scene = seed.with_points(wall, 0.01)?;
    /// assert_eq!(scene.obstacles.len(), 4);
    /// let bad = seed.with_points(vec![Point2::new(0.0, f64::NAN)], 0.0).unwrap_err();
    /// assert_eq!(bad.field, "points[0]");
    /// # Ok::<(), cspace_scene::SceneError>(())
    /// ```
    pub fn with_points(
        &self,
        points: Vec<Point2<f64>>,
        radius: f64,
    ) -> Result<crate::Scene, SceneError> {
        let err =
            |field: String, message: String| SceneError::invalid(&self.origin, field, message);
        if !radius.is_finite() || !(0.0..=MAX_COORDINATE).contains(&radius) {
            return Err(err(
                "radius".to_owned(),
                format!(
                    "point radius {radius:?} is not allowed: a finite number >= 0 and at most {MAX_COORDINATE:e} m"
                ),
            ));
        }
        for (i, p) in points.iter().enumerate() {
            checked(&self.origin, format!("points[{i}]"), p.x, p.y)?;
        }
        let held: usize = self.clouds.iter().map(|c| c.cloud.len()).sum();
        if held + points.len() > MAX_POINTS {
            return Err(err(
                "points".to_owned(),
                format!(
                    "{} points beside the scene's {held} is more than the {MAX_POINTS} a scene may hold",
                    points.len()
                ),
            ));
        }
        let cloud = cspace_collision::PointCloud::new(points, radius)
            .map_err(|e| err("points".to_owned(), e.to_string()))?;
        let mut scene = self.clone();
        let index = scene.obstacles.len();
        scene
            .obstacles
            .push(cspace_collision::Obstacle::Points(cloud.clone()));
        scene.clouds.push(crate::CloudObstacles {
            source: crate::CloudSource::Inline,
            obstacle: index,
            entry: index,
            point_radius: radius,
            thin: None,
            cloud,
        });
        Ok(scene)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn npy(descr: &str, fortran: bool, n: usize, data: &[u8]) -> Vec<u8> {
        let mut dict = format!(
            "{{'descr': '{descr}', 'fortran_order': {}, 'shape': ({n}, 2), }}",
            if fortran { "True" } else { "False" }
        );
        while (10 + dict.len() + 1) % 64 != 0 {
            dict.push(' ');
        }
        dict.push('\n');
        let mut out = b"\x93NUMPY\x01\x00".to_vec();
        out.extend_from_slice(&(dict.len() as u16).to_le_bytes());
        out.extend_from_slice(dict.as_bytes());
        out.extend_from_slice(data);
        out
    }

    #[test]
    fn npy_dtypes_and_orders() {
        let pts = [(0.5, -1.0), (2.0, 3.25), (1e-3, 7.0)];
        let c8: Vec<u8> = pts
            .iter()
            .flat_map(|&(x, y)| [x, y])
            .flat_map(|v: f64| v.to_le_bytes())
            .collect();
        let f8: Vec<u8> = pts
            .iter()
            .map(|p| p.0)
            .chain(pts.iter().map(|p| p.1))
            .flat_map(|v: f64| v.to_le_bytes())
            .collect();
        let c4: Vec<u8> = pts
            .iter()
            .flat_map(|&(x, y)| [x as f32, y as f32])
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let f4be: Vec<u8> = pts
            .iter()
            .map(|p| p.0 as f32)
            .chain(pts.iter().map(|p| p.1 as f32))
            .flat_map(|v| v.to_be_bytes())
            .collect();
        let want: Vec<_> = pts.iter().map(|&(x, y)| Point2::new(x, y)).collect();
        let want4: Vec<_> = pts
            .iter()
            .map(|&(x, y)| Point2::new(f64::from(x as f32), f64::from(y as f32)))
            .collect();
        assert_eq!(
            parse_npy(&npy("<f8", false, 3, &c8), "a.npy"),
            Ok(want.clone())
        );
        assert_eq!(parse_npy(&npy("<f8", true, 3, &f8), "a.npy"), Ok(want));
        assert_eq!(
            parse_npy(&npy("<f4", false, 3, &c4), "a.npy"),
            Ok(want4.clone())
        );
        assert_eq!(parse_npy(&npy(">f4", true, 3, &f4be), "a.npy"), Ok(want4));
    }

    #[test]
    fn npy_bad_files_name_the_problem() {
        let mut c8: Vec<u8> = [0.0f64, 1.0, f64::NAN, 2.0]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let e = parse_npy(&npy("<f8", false, 2, &c8), "a.npy").expect_err("refused");
        assert_eq!(e.field, "row 1");
        assert!(e.message.contains("NaN"), "{e}");
        c8.truncate(24);
        let e = parse_npy(&npy("<f8", false, 2, &c8), "a.npy").expect_err("refused");
        assert!(e.message.contains("needs 32"), "{e}");
        let e = parse_npy(&npy("<i8", false, 2, &c8), "a.npy").expect_err("refused");
        assert!(e.message.contains("float32"), "{e}");
        let mut three = npy("<f8", false, 2, &[]);
        let at = three
            .windows(6)
            .position(|w| w == b"(2, 2)")
            .expect("the shape");
        three[at + 4] = b'3';
        let e = parse_npy(&three, "a.npy").expect_err("refused");
        assert!(e.message.contains("(N, 2)"), "{e}");
        assert!(parse_npy(b"not numpy", "a.npy").is_err());
    }

    #[test]
    fn csv_rows() {
        assert_eq!(
            parse_csv("1,2\n\n3.5,-4\n", "p.csv"),
            Ok(vec![Point2::new(1.0, 2.0), Point2::new(3.5, -4.0)])
        );
        let e = parse_csv("1,2\n3\n", "p.csv").expect_err("refused");
        assert_eq!(e.field, "line 2");
        let e = parse_csv("1,inf\n", "p.csv").expect_err("refused");
        assert_eq!(e.field, "line 1");
        assert!(e.message.contains("finite"));
        let e = parse_csv("1,abc\n", "p.csv").expect_err("refused");
        assert!(e.message.contains("`abc` is not a number"));
    }

    const ROS2: &str = "header:\n  stamp:\n    sec: 1700000000\n    nanosec: 5\n  frame_id: laser\nangle_min: -1.5707963705062866\nangle_max: 1.5707963705062866\nangle_increment: 1.5707963705062866\ntime_increment: 0.0\nscan_time: 0.1\nrange_min: 0.10000000149011612\nrange_max: 10.0\nranges:\n- 1.0\n- .inf\n- 2.0\nintensities:\n- 1.0\n- 0.0\n- 1.0\n---\n";
    const ROS1: &str = "header: \n  seq: 42\n  stamp: \n    secs: 17\n    nsecs: 5\n  frame_id: \"laser\"\nangle_min: -1.5707963705062866\nangle_max: 1.5707963705062866\nangle_increment: 1.5707963705062866\ntime_increment: 0.0\nscan_time: 0.0\nrange_min: 0.10000000149011612\nrange_max: 10.0\nranges: [1.0, inf, 2.0, nan, -inf]\nintensities: []\n---\n";

    #[test]
    fn both_echo_styles() {
        for text in [ROS2, ROS1] {
            let scan = parse_scan(text, "scan.yaml").expect("a scan");
            let p = scan.points([1.0, 1.0, 0.0]);
            assert_eq!(p.len(), 2);
            assert!((p[0] - Point2::new(1.0, 0.0)).norm() < 1e-7, "{}", p[0]);
            assert!((p[1] - Point2::new(1.0, 3.0)).norm() < 1e-7, "{}", p[1]);
        }
        let scan = parse_scan(ROS1, "scan.yaml").expect("a scan");
        assert_eq!(scan.ranges.len(), 5);
        assert!(scan.ranges[3].is_nan() && scan.ranges[4] == f64::NEG_INFINITY);
    }

    #[test]
    fn bad_scans() {
        let truncated = ROS2.replace("- 2.0\nintensities", "- '...'\nintensities");
        let e = parse_scan(&truncated, "s.yaml").expect_err("refused");
        assert!(e.message.contains("--full-length"), "{e}");
        let e = parse_scan(&ROS2.replace("range_max: 10.0\n", ""), "s.yaml").expect_err("refused");
        assert_eq!(e.field, "range_max");
        let e = parse_scan(&ROS2.replace("angle_min", "angle_mni"), "s.yaml").expect_err("refused");
        assert!(e.message.contains("angle_mni"), "{e}");
        let e = parse_scan(&format!("{ROS2}{ROS2}"), "s.yaml").expect_err("refused");
        assert!(e.message.contains("more than one message"), "{e}");
        let e = parse_scan(&ROS1.replace("[1.0, inf", "[1.0, far"), "s.yaml").expect_err("refused");
        assert!(e.message.contains("`far` is not a range"), "{e}");
        let e = parse_scan("", "s.yaml").expect_err("refused");
        assert!(e.message.contains("empty"), "{e}");
    }
}
