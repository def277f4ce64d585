//! Occupancy grids in the ROS `map_server` convention, read as rectangle obstacles.
//!
//! A map is a YAML file naming an image:
//! ```yaml
//! image: lab.pgm            # PGM (P5 or P2) or PNG, relative to the YAML file (or absolute)
//! resolution: 0.05          # metres per pixel, > 0
//! origin: [-1.0, -1.0, 0.0] # the pose (x, y, yaw) of the lower-left pixel's outer corner
//! occupied_thresh: 0.65     # in [0, 1]
//! free_thresh: 0.196        # in [0, occupied_thresh]
//! negate: 0                 # 0 / 1 (or false / true)
//! # mode: trinary           # optional; only trinary is read
//! ```
//! Each pixel's value `x` (the mean of its channels, alpha included, as `map_server` computes
//! it; 16-bit images are scaled to 8 bits first) gives an occupancy probability
//! `p = (255 − x) / 255` (`p = x / 255` with `negate`); the cell is occupied when
//! `p > occupied_thresh`, free when `p < free_thresh`, unknown otherwise. Row 0 of the image is
//! the top of the map (largest y); column 0 its left. The map frame is turned by `yaw`
//! (counter-clockwise) about the origin point.

use crate::{MAX_COORDINATE, SceneError};
use cspace_collision::{Obstacle, Polygon};
use nalgebra::{Point2, Vector2};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// The largest map YAML file read, in bytes.
pub const MAX_MAP_YAML_BYTES: u64 = 1024 * 1024;

/// The largest map image file read, in bytes (64 MiB).
pub const MAX_MAP_IMAGE_BYTES: u64 = 64 * 1024 * 1024;

/// The most pixels a map image may have (4096 × 4096).
pub const MAX_MAP_PIXELS: u64 = 4096 * 4096;

/// The most pixels all the maps of one scene may have together (four maps of
/// [`MAX_MAP_PIXELS`]): a scene naming one map many times (`occupancy = "big.yaml"` 250 times)
/// is refused when the total would pass it, before the next image is decoded.
pub const MAX_SCENE_MAP_PIXELS: u64 = 4 * MAX_MAP_PIXELS;

/// The most rectangles one map may give (after merging runs of occupied cells), and the most
/// obstacles a scene with maps may have, each rectangle counted as one. A map whose occupied
/// cells do not merge into this many rectangles (a fine checkerboard of noise) is refused
/// rather than turned into an obstacle list every check would pay for.
pub const MAX_MAP_RECTANGLES: usize = 100_000;

/// The deepest nesting a map's YAML may have (flow collections `[[…]]`, `{…}` and compact
/// block sequences `- - …`). A map is a flat document of depth 2 (`origin: [x, y, yaw]`); the
/// YAML parser takes time quadratic in the depth, so a deeply nested file is refused before
/// it is parsed.
pub const MAX_MAP_YAML_DEPTH: usize = 32;

/// The deepest nesting of `text` as [`MAX_MAP_YAML_DEPTH`] counts it: an upper bound of the
/// YAML's nesting outside quoted scalars and comments (a bracket inside a plain scalar counts
/// too, so a realistic file stays far below the limit either way).
fn yaml_depth(text: &str) -> usize {
    let mut deepest = 0;
    for line in text.lines() {
        let mut depth = 0usize;
        // Compact block sequences: `- - - x` opens one level per `- `.
        let mut rest = line.trim_start();
        while let Some(r) = rest.strip_prefix("- ").or_else(|| rest.strip_prefix("-\t")) {
            depth += 1;
            rest = r.trim_start();
        }
        let mut flow = 0usize;
        let mut quote = None;
        let mut prev = ' ';
        for c in rest.chars() {
            match (quote, c) {
                (Some(q), c) if c == q => quote = None,
                (Some(_), _) => {}
                (None, '\'' | '"') => quote = Some(c),
                (None, '#') if prev.is_whitespace() => break,
                (None, '[' | '{') => {
                    flow += 1;
                    deepest = deepest.max(depth + flow);
                }
                (None, ']' | '}') => flow = flow.saturating_sub(1),
                _ => {}
            }
            prev = c;
        }
        deepest = deepest.max(depth);
    }
    deepest
}

/// What a cell of an occupancy map is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Cell {
    /// `p < free_thresh`.
    Free,
    /// `p > occupied_thresh`.
    Occupied,
    /// In between.
    Unknown,
}

/// An occupancy map as read: its metadata and its cells.
#[derive(Clone, Debug, PartialEq)]
pub struct OccupancyMap {
    /// The YAML file, as found (resolved against the scene file's folder).
    pub yaml: PathBuf,
    /// The image file, as found (resolved against the YAML file's folder).
    pub image: PathBuf,
    /// Metres per pixel.
    pub resolution: f64,
    /// The world position of the lower-left pixel's outer corner.
    pub origin: Point2<f64>,
    /// The map frame's rotation about `origin`, radians counter-clockwise.
    pub yaw: f64,
    /// `occupied_thresh`.
    pub occupied_thresh: f64,
    /// `free_thresh`.
    pub free_thresh: f64,
    /// `negate`.
    pub negate: bool,
    /// Width in cells.
    pub width: usize,
    /// Height in cells.
    pub height: usize,
    /// The cells, row by row from the BOTTOM row of the map (the image's last row) up, each row
    /// left to right: cell `(col, row)` is `cells[row * width + col]`.
    pub cells: Vec<Cell>,
}

/// A rectangle of whole cells: columns `col..col + w`, map rows `row..row + h` (rows counted
/// from the bottom).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct CellRect {
    /// First column.
    pub col: usize,
    /// First row from the bottom.
    pub row: usize,
    /// Width in cells, ≥ 1.
    pub w: usize,
    /// Height in cells, ≥ 1.
    pub h: usize,
}

impl OccupancyMap {
    /// The cell at column `col`, map row `row` (from the bottom).
    pub fn cell(&self, col: usize, row: usize) -> Cell {
        self.cells[row * self.width + col]
    }

    /// Disjoint rectangles whose union is exactly the cells that block: the occupied ones, and
    /// the unknown ones unless `unknown_free`. Runs of blocking cells along each row are merged,
    /// and a run continues the rectangle of the row below when it spans the same columns.
    ///
    /// # Example
    /// ```
    /// use cspace_scene::{Cell, CellRect, OccupancyMap};
    /// use nalgebra::Point2;
    /// let (o, f, u) = (Cell::Occupied, Cell::Free, Cell::Unknown);
    /// let map = OccupancyMap {
    ///     yaml: "m.yaml".into(), image: "m.pgm".into(), resolution: 1.0,
    ///     origin: Point2::new(0.0, 0.0), yaw: 0.0, occupied_thresh: 0.65,
    ///     free_thresh: 0.196, negate: false, width: 3, height: 2,
    ///     cells: vec![o, o, f, o, o, u],
    /// };
    /// assert_eq!(map.rectangles(true), vec![CellRect { col: 0, row: 0, w: 2, h: 2 }]);
    /// assert_eq!(map.rectangles(false).len(), 2);
    /// ```
    pub fn rectangles(&self, unknown_free: bool) -> Vec<CellRect> {
        let blocks = |c: Cell| match c {
            Cell::Occupied => true,
            Cell::Unknown => !unknown_free,
            Cell::Free => false,
        };
        let mut done = Vec::new();
        // Rectangles still growing upwards, by their column span, sorted by first column.
        let mut open: Vec<CellRect> = Vec::new();
        let mut runs: Vec<(usize, usize)> = Vec::new();
        for row in 0..self.height {
            runs.clear();
            let line = &self.cells[row * self.width..(row + 1) * self.width];
            let mut col = 0;
            while col < self.width {
                if blocks(line[col]) {
                    let start = col;
                    while col < self.width && blocks(line[col]) {
                        col += 1;
                    }
                    runs.push((start, col - start));
                } else {
                    col += 1;
                }
            }
            // Both lists are sorted by first column: walk them together.
            let mut next = Vec::with_capacity(runs.len());
            let mut k = 0;
            for &(start, w) in &runs {
                while k < open.len() && open[k].col < start {
                    done.push(open[k]);
                    k += 1;
                }
                if k < open.len() && open[k].col == start && open[k].w == w {
                    let mut r = open[k];
                    r.h += 1;
                    next.push(r);
                    k += 1;
                } else {
                    next.push(CellRect {
                        col: start,
                        row,
                        w,
                        h: 1,
                    });
                }
            }
            done.extend_from_slice(&open[k..]);
            open = next;
        }
        done.extend(open);
        done.sort_by_key(|r| (r.row, r.col));
        done
    }

    /// The world corners of a cell rectangle, counter-clockwise.
    pub fn corners(&self, r: &CellRect) -> [Point2<f64>; 4] {
        let s = self.resolution;
        let (x0, y0) = (r.col as f64 * s, r.row as f64 * s);
        let (x1, y1) = ((r.col + r.w) as f64 * s, (r.row + r.h) as f64 * s);
        let (sin, cos) = self.yaw.sin_cos();
        let place =
            |x: f64, y: f64| self.origin + Vector2::new(cos * x - sin * y, sin * x + cos * y);
        [place(x0, y0), place(x1, y0), place(x1, y1), place(x0, y1)]
    }
}

/// The YAML fields, as `map_server` names them.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMap {
    image: Option<String>,
    resolution: Option<f64>,
    origin: Option<Vec<f64>>,
    occupied_thresh: Option<f64>,
    free_thresh: Option<f64>,
    negate: Option<Negate>,
    mode: Option<String>,
}

/// `negate: 0` / `1` as map_saver writes it, or `true` / `false`.
#[derive(Deserialize)]
#[serde(untagged)]
enum Negate {
    Bool(bool),
    Int(i64),
    /// Anything else (`"0"`, `0.5`, a list): refused with a message saying what it is, not
    /// the parser's "did not match any variant of untagged enum".
    Other(serde_yaml_ng::Value),
}

/// Reads a regular file of at most `limit` bytes ([`crate::read_input_file`]: the size from
/// the metadata before any byte is read; a FIFO or a device is refused unopened).
fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, String> {
    crate::read_input_file(path, limit).map_err(|e| e.to_string())
}

/// `base`'s folder joined with `reference` (kept as is when absolute).
pub(crate) fn resolve(base: &Path, reference: &str) -> PathBuf {
    let r = Path::new(reference);
    if r.is_absolute() {
        r.to_path_buf()
    } else {
        base.parent().unwrap_or(Path::new("")).join(r)
    }
}

/// Reads the map named by a scene: `yaml` is the resolved YAML path. Errors name the YAML file
/// (and field) or the image file.
pub fn load_map(yaml: &Path) -> Result<OccupancyMap, SceneError> {
    load_map_within(yaml, MAX_MAP_PIXELS)
}

/// [`load_map`] with at most `pixels_left` pixels (what [`MAX_SCENE_MAP_PIXELS`] leaves after
/// the scene's earlier maps), checked from the image's header before it is decoded.
pub(crate) fn load_map_within(yaml: &Path, pixels_left: u64) -> Result<OccupancyMap, SceneError> {
    let yname = yaml.display().to_string();
    let err = |field: &str, message: String| SceneError::invalid(&yname, field, message);
    let io = |message: String| SceneError {
        kind: crate::ErrorKind::Io,
        ..SceneError::invalid(&yname, "(file)", message)
    };
    let bytes =
        read_limited(yaml, MAX_MAP_YAML_BYTES).map_err(|m| io(format!("the map file {m}")))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        io(format!(
            "the map file is not UTF-8 text (invalid byte at offset {})",
            e.utf8_error().valid_up_to()
        ))
    })?;
    // A byte-order mark is not part of the document (the parser reads it as the start of a
    // second one).
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let depth = yaml_depth(text);
    if depth > MAX_MAP_YAML_DEPTH {
        return Err(SceneError {
            kind: crate::ErrorKind::Syntax,
            ..err(
                "(document)",
                format!(
                    "nested {depth} levels deep, more than the {MAX_MAP_YAML_DEPTH} allowed: a map is a flat list of fields (image, resolution, origin, ...)"
                ),
            )
        });
    }
    let raw: RawMap = serde_yaml_ng::from_str(text).map_err(|e| {
        let location = e.location().map(|l| crate::Location {
            line: l.line(),
            column: l.column(),
        });
        SceneError {
            file: yname.clone(),
            field: "(document)".to_owned(),
            message: format!(
                "not a map_server map (YAML with image, resolution, origin, occupied_thresh, free_thresh, negate): {e}"
            ),
            location,
            kind: crate::ErrorKind::Syntax,
        }
    })?;
    let missing = |field: &str, what: &str| err(field, format!("missing: give {what}"));
    let image = raw.image.filter(|s| !s.trim().is_empty()).ok_or_else(|| {
        missing(
            "image",
            "the image file (PGM or PNG), relative to this file",
        )
    })?;
    let resolution = raw
        .resolution
        .ok_or_else(|| missing("resolution", "the metres per pixel, `resolution: 0.05`"))?;
    if !resolution.is_finite() || resolution <= 0.0 || resolution > MAX_COORDINATE {
        return Err(err(
            "resolution",
            format!(
                "{resolution:?} is not allowed: metres per pixel, a finite number > 0 and at most {MAX_COORDINATE:e}"
            ),
        ));
    }
    let origin = raw.origin.ok_or_else(|| {
        missing(
            "origin",
            "the lower-left corner's pose, `origin: [x, y, yaw]`",
        )
    })?;
    if origin.len() != 3 {
        return Err(err(
            "origin",
            format!(
                "expected 3 numbers [x, y, yaw] (metres, metres, radians), got {}",
                origin.len()
            ),
        ));
    }
    if origin.iter().any(|v| !v.is_finite())
        || origin[0].abs() > MAX_COORDINATE
        || origin[1].abs() > MAX_COORDINATE
    {
        return Err(err(
            "origin",
            format!(
                "{origin:?} is not allowed: x and y finite within ±{MAX_COORDINATE:e} m, yaw finite"
            ),
        ));
    }
    let occupied_thresh = raw
        .occupied_thresh
        .ok_or_else(|| missing("occupied_thresh", "`occupied_thresh: 0.65` (in [0, 1])"))?;
    let free_thresh = raw.free_thresh.ok_or_else(|| {
        missing(
            "free_thresh",
            "`free_thresh: 0.196` (in [0, occupied_thresh])",
        )
    })?;
    for (field, t) in [
        ("occupied_thresh", occupied_thresh),
        ("free_thresh", free_thresh),
    ] {
        if !(0.0..=1.0).contains(&t) {
            return Err(err(
                field,
                format!("{t:?} is not allowed: a probability in [0, 1]"),
            ));
        }
    }
    if free_thresh > occupied_thresh {
        return Err(err(
            "free_thresh",
            format!(
                "{free_thresh:?} is above occupied_thresh {occupied_thresh:?}: free_thresh must be at most occupied_thresh"
            ),
        ));
    }
    let negate = match raw.negate {
        None => {
            return Err(missing(
                "negate",
                "`negate: 0` (or 1 to swap black and white)",
            ));
        }
        Some(Negate::Bool(b)) => b,
        Some(Negate::Int(0)) => false,
        Some(Negate::Int(1)) => true,
        Some(Negate::Int(v)) => {
            return Err(err(
                "negate",
                format!("{v} is not allowed: 0 or 1 (or false / true)"),
            ));
        }
        Some(Negate::Other(v)) => {
            let what = match v {
                serde_yaml_ng::Value::String(s) if s.chars().count() <= 40 => {
                    format!("the text \"{s}\"")
                }
                serde_yaml_ng::Value::String(_) => "a text".to_owned(),
                serde_yaml_ng::Value::Number(n) => format!("{n}"),
                serde_yaml_ng::Value::Sequence(_) => "a list".to_owned(),
                serde_yaml_ng::Value::Mapping(_) => "a mapping".to_owned(),
                _ => "this value".to_owned(),
            };
            return Err(err(
                "negate",
                format!("{what} is not allowed: 0 or 1 (or false / true), without quotes"),
            ));
        }
    };
    if let Some(mode) = raw.mode
        && mode != "trinary"
    {
        return Err(err(
            "mode",
            format!(
                "`{mode}` is not supported: obstacles need occupied / free / unknown cells, the `trinary` mode (the default)"
            ),
        ));
    }
    let image_path = resolve(yaml, &image);
    let iname = image_path.display().to_string();
    let ierr = |message: String| SceneError {
        kind: crate::ErrorKind::Io,
        ..SceneError::invalid(&iname, "(image)", message)
    };
    let bytes = read_limited(&image_path, MAX_MAP_IMAGE_BYTES)
        .map_err(|m| ierr(format!("the map image (named by {yname}) {m}")))?;
    let grey = decode(&bytes, pixels_left)
        .map_err(|m| ierr(format!("the map image (named by {yname}) {m}")))?;
    let (width, height, values) = grey;
    let mut cells = vec![Cell::Free; width * height];
    for (img_row, line) in values.chunks_exact(width).enumerate() {
        let row = height - 1 - img_row;
        for (col, &x) in line.iter().enumerate() {
            let p = if negate {
                x / 255.0
            } else {
                (255.0 - x) / 255.0
            };
            cells[row * width + col] = if p > occupied_thresh {
                Cell::Occupied
            } else if p < free_thresh {
                Cell::Free
            } else {
                Cell::Unknown
            };
        }
    }
    let map = OccupancyMap {
        yaml: yaml.to_path_buf(),
        image: image_path,
        resolution,
        origin: Point2::new(origin[0], origin[1]),
        yaw: origin[2],
        occupied_thresh,
        free_thresh,
        negate,
        width,
        height,
        cells,
    };
    let far = [CellRect {
        col: 0,
        row: 0,
        w: width,
        h: height,
    }];
    if map
        .corners(&far[0])
        .iter()
        .any(|c| c.x.abs() > MAX_COORDINATE || c.y.abs() > MAX_COORDINATE)
    {
        return Err(err(
            "resolution",
            format!(
                "the map reaches beyond ±{MAX_COORDINATE:e} m ({width} × {height} cells of {resolution:?} m from the origin)"
            ),
        ));
    }
    Ok(map)
}

/// Decodes a PGM/PNG into `(width, height, values)`: one value per pixel in `[0, 255]`, the
/// mean of its channels, rows from the top.
fn decode(bytes: &[u8], pixels_left: u64) -> Result<(usize, usize, Vec<f64>), String> {
    use image::{DynamicImage, ImageReader, Limits};
    let reader = ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot be read: {e}"))?;
    if reader.format().is_none() {
        return Err("is not a PGM or PNG image".to_owned());
    }
    let (w, h) = reader
        .into_dimensions()
        .map_err(|e| format!("is not a readable PGM or PNG image: {e}"))?;
    if w == 0 || h == 0 {
        return Err(format!("has no pixels ({w} × {h})"));
    }
    if u64::from(w) * u64::from(h) > MAX_MAP_PIXELS {
        return Err(format!(
            "has {w} × {h} pixels, more than the {MAX_MAP_PIXELS} a map may have"
        ));
    }
    if u64::from(w) * u64::from(h) > pixels_left {
        return Err(format!(
            "has {w} × {h} pixels, more than the {pixels_left} the scene's maps have left of the {MAX_SCENE_MAP_PIXELS} pixels all its maps may have together (a map named several times counts each time)"
        ));
    }
    let mut reader = ImageReader::new(std::io::Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| format!("cannot be read: {e}"))?;
    let mut limits = Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    reader.limits(limits);
    let img = reader
        .decode()
        .map_err(|e| format!("is not a readable PGM or PNG image: {e}"))?;
    let (w, h) = (w as usize, h as usize);
    let channels = usize::from(img.color().channel_count());
    let alpha = img.color().has_alpha();
    let raw: Vec<u8> = match (channels, alpha) {
        (1, _) => img.into_luma8().into_raw(),
        (2, _) => img.into_luma_alpha8().into_raw(),
        (3, false) => img.into_rgb8().into_raw(),
        _ => DynamicImage::into_rgba8(img).into_raw(),
    };
    let c = raw.len() / (w * h);
    let values = raw
        .chunks_exact(c)
        .map(|px| px.iter().map(|&v| f64::from(v)).sum::<f64>() / c as f64)
        .collect();
    Ok((w, h, values))
}

/// The obstacles of a map: one rectangle polygon per merged rectangle. `field` names the scene
/// entry for errors.
pub(crate) fn obstacles(
    map: &OccupancyMap,
    unknown_free: bool,
    file: &str,
    field: &str,
) -> Result<Vec<Obstacle>, SceneError> {
    let rects = map.rectangles(unknown_free);
    if rects.len() > MAX_MAP_RECTANGLES {
        return Err(SceneError::invalid(
            file,
            field,
            format!(
                "the map {} gives {} rectangles, more than the {MAX_MAP_RECTANGLES} one map may give: use a coarser or cleaner map",
                map.yaml.display(),
                rects.len()
            ),
        ));
    }
    rects
        .iter()
        .map(|r| {
            Polygon::new(map.corners(r).to_vec())
                .map(Obstacle::Polygon)
                .map_err(|e| {
                    SceneError::invalid(
                        file,
                        field,
                        format!(
                            "the map {} has a cell rectangle that is not a usable polygon ({e}): its cells are too small for their distance from the world origin",
                            map.yaml.display()
                        ),
                    )
                })
        })
        .collect()
}
