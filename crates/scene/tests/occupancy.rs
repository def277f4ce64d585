//! Occupancy maps in scenes: the ROS map_server reading (thresholds, negate, row 0 at the top,
//! origin and yaw), rectangles whose union is exactly the blocking cells (checked cell by
//! cell), the errors users meet, and writing the scene back with the reference kept.

use cspace_collision::Obstacle;
use cspace_scene::{Cell, ErrorKind, OccupancyMap, Scene, load_map};
use nalgebra::Point2;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::path::{Path, PathBuf};

const SCENES: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes");

/// Writes a binary PGM (P5) of `w × h` pixels, rows from the top.
fn write_pgm(path: &Path, w: usize, h: usize, pixels: &[u8]) {
    let mut bytes = format!("P5\n{w} {h}\n255\n").into_bytes();
    bytes.extend_from_slice(pixels);
    std::fs::write(path, bytes).expect("write pgm");
}

fn write_yaml(dir: &Path, name: &str, image: &str, extra: &str) -> PathBuf {
    let text = format!(
        "image: {image}\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 0\n{extra}"
    );
    let p = dir.join(name);
    std::fs::write(&p, text).expect("write yaml");
    p
}

fn scene_text(reference: &str, extra: &str) -> String {
    format!(
        "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0, 1.0]\n\n[[obstacles]]\noccupancy = \"{reference}\"\n{extra}"
    )
}

/// How many of `map`'s rectangles cover each cell: exactly 1 on blocking cells, 0 elsewhere.
fn assert_exact_cover(map: &OccupancyMap, unknown_free: bool) -> usize {
    let rects = map.rectangles(unknown_free);
    let mut cover = vec![0u32; map.width * map.height];
    for r in &rects {
        assert!(r.w >= 1 && r.h >= 1);
        assert!(
            r.col + r.w <= map.width && r.row + r.h <= map.height,
            "{r:?}"
        );
        for row in r.row..r.row + r.h {
            for col in r.col..r.col + r.w {
                cover[row * map.width + col] += 1;
            }
        }
    }
    for row in 0..map.height {
        for col in 0..map.width {
            let blocks = match map.cell(col, row) {
                Cell::Occupied => true,
                Cell::Unknown => !unknown_free,
                Cell::Free => false,
            };
            assert_eq!(
                cover[row * map.width + col],
                u32::from(blocks),
                "cell ({col}, {row}) is {:?}",
                map.cell(col, row)
            );
        }
    }
    rects.len()
}

/// Whether the world point lies in one of the scene's polygons.
fn in_some_polygon(obstacles: &[Obstacle], p: Point2<f64>) -> bool {
    obstacles.iter().any(|o| match o {
        Obstacle::Polygon(poly) => poly.contains(p),
        Obstacle::Circle(c) => (p - c.center).norm() <= c.radius,
        Obstacle::Points(_) => false,
    })
}

#[test]
fn example_map_reads_as_map_server_does_and_merges_exactly() {
    let scene = Scene::load(&Path::new(SCENES).join("occupancy.toml")).expect("scene");
    assert_eq!(scene.occupancy.len(), 1);
    let grid = &scene.occupancy[0];
    let map = &grid.map;
    assert_eq!((map.width, map.height), (40, 40));
    assert_eq!(map.resolution, 0.025);
    assert_eq!(grid.reference, "lab.yaml");
    assert!(!grid.unknown_free);
    assert_eq!(grid.obstacles, 0..scene.obstacles.len());
    let occupied = map.cells.iter().filter(|&&c| c == Cell::Occupied).count();
    let unknown = map.cells.iter().filter(|&&c| c == Cell::Unknown).count();
    assert!(
        occupied > 100 && unknown > 20,
        "{occupied} occupied, {unknown} unknown"
    );
    let rects = assert_exact_cover(map, false);
    assert_eq!(rects, scene.obstacles.len());
    assert!(
        rects * 10 < occupied + unknown,
        "{rects} rectangles: merged"
    );
    assert_exact_cover(map, true);
    // Cell centres: in a rectangle exactly when the cell blocks (unknown counts as occupied).
    for row in 0..map.height {
        for col in 0..map.width {
            let c = Point2::new((col as f64 + 0.5) * 0.025, (row as f64 + 0.5) * 0.025);
            let blocks = map.cell(col, row) != Cell::Free;
            assert_eq!(
                in_some_polygon(&scene.obstacles, c),
                blocks,
                "cell ({col}, {row})"
            );
        }
    }
    // The image's top row is the map's top: the bottom wall is the image's last rows.
    assert_eq!(map.cell(20, 0), Cell::Occupied);
    assert_eq!(map.cell(20, 39), Cell::Free);
}

#[test]
fn thresholds_negate_rows_origin_and_yaw() {
    let dir = tempfile::tempdir().expect("tmp");
    // 3 × 2 pixels, row 0 at the top: 0 (black), 205 (map_saver's unknown), 254 (free) /
    // 100, 160, 255. p = (255 − x)/255: 1.0, 0.196.., 0.0039 / 0.61, 0.37, 0.
    write_pgm(
        &dir.path().join("m.pgm"),
        3,
        2,
        &[0, 205, 254, 100, 160, 255],
    );
    let yaml = write_yaml(dir.path(), "m.yaml", "m.pgm", "");
    let map = load_map(&yaml).expect("map");
    use Cell::*;
    // Map rows from the bottom: the image's last row first.
    assert_eq!(
        map.cells,
        vec![Unknown, Unknown, Free, Occupied, Unknown, Free]
    );
    // negate: p = x / 255.
    let yaml = dir.path().join("n.yaml");
    std::fs::write(
        &yaml,
        "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 0.0]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: 1\nmode: trinary\n",
    )
    .expect("yaml");
    let map = load_map(&yaml).expect("negated map");
    assert_eq!(
        map.cells,
        vec![Unknown, Unknown, Occupied, Free, Occupied, Occupied]
    );
    // Origin: the lower-left pixel's outer corner is at (1, −2); cell (col, row) spans
    // [1 + 0.5 col, 1 + 0.5 (col + 1)] × [−2 + 0.5 row, ...].
    let r = cspace_scene::CellRect {
        col: 1,
        row: 1,
        w: 2,
        h: 1,
    };
    let c = map.corners(&r);
    assert_eq!(c[0], Point2::new(1.5, -1.5));
    assert_eq!(c[2], Point2::new(2.5, -1.0));
    // Yaw turns the map about the origin point, counter-clockwise.
    let yaml = dir.path().join("y.yaml");
    std::fs::write(
        &yaml,
        "image: m.pgm\nresolution: 0.5\norigin: [1.0, -2.0, 1.5707963267948966]\noccupied_thresh: 0.65\nfree_thresh: 0.196\nnegate: false\n",
    )
    .expect("yaml");
    let map = load_map(&yaml).expect("turned map");
    let c = map.corners(&r);
    assert!(
        (c[0] - Point2::new(1.0 - 0.5, -2.0 + 0.5)).norm() < 1e-12,
        "{:?}",
        c[0]
    );
    assert!(
        (c[2] - Point2::new(1.0 - 1.0, -2.0 + 1.5)).norm() < 1e-12,
        "{:?}",
        c[2]
    );

    // In a scene: the occupied cell of the turned map, centre (0.75, −1.25) turned...
    let scene_path = dir.path().join("s.toml");
    std::fs::write(&scene_path, scene_text("y.yaml", "unknown = \"free\"\n")).expect("scene");
    let scene = Scene::load(&scene_path).expect("scene");
    assert_eq!(
        scene.obstacles.len(),
        1,
        "one occupied cell, unknown ones free"
    );
    // Cell (0, 1) (image row 0, col 0, black) has local centre (0.25, 0.75): world
    // (1 − 0.75, −2 + 0.25).
    assert!(in_some_polygon(&scene.obstacles, Point2::new(0.25, -1.75)));
    assert!(!in_some_polygon(&scene.obstacles, Point2::new(1.25, -1.75)));
}

#[test]
fn random_maps_merge_into_an_exact_cover_in_every_format() {
    let dir = tempfile::tempdir().expect("tmp");
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for case in 0..12 {
        let (w, h) = (rng.random_range(1..70), rng.random_range(1..50));
        // Blobs and noise: runs of equal values so rectangles merge, plus single cells.
        let mut pixels = vec![254u8; w * h];
        for _ in 0..rng.random_range(0..8) {
            let (x0, y0) = (rng.random_range(0..w), rng.random_range(0..h));
            let (x1, y1) = (
                (x0 + rng.random_range(1..20)).min(w),
                (y0 + rng.random_range(1..20)).min(h),
            );
            let v = if rng.random_bool(0.7) { 0 } else { 205 };
            for y in y0..y1 {
                for x in x0..x1 {
                    pixels[y * w + x] = v;
                }
            }
        }
        for p in pixels.iter_mut() {
            if rng.random_bool(0.05) {
                *p = rng.random();
            }
        }
        let image = match case % 3 {
            0 => {
                write_pgm(&dir.path().join(format!("{case}.pgm")), w, h, &pixels);
                format!("{case}.pgm")
            }
            1 => {
                // ASCII PGM (P2).
                let mut text = format!("P2\n# case {case}\n{w} {h}\n255\n");
                for row in pixels.chunks(w) {
                    let vals: Vec<String> = row.iter().map(u8::to_string).collect();
                    text.push_str(&vals.join(" "));
                    text.push('\n');
                }
                std::fs::write(dir.path().join(format!("{case}.pgm")), text).expect("p2");
                format!("{case}.pgm")
            }
            _ => {
                // An RGB PNG with equal channels reads as the grey value.
                let img = image::RgbImage::from_fn(w as u32, h as u32, |x, y| {
                    let v = pixels[y as usize * w + x as usize];
                    image::Rgb([v, v, v])
                });
                img.save(dir.path().join(format!("{case}.png")))
                    .expect("png");
                format!("{case}.png")
            }
        };
        let yaml = write_yaml(dir.path(), &format!("{case}.yaml"), &image, "");
        let map = load_map(&yaml).unwrap_or_else(|e| panic!("case {case}: {e}"));
        assert_eq!((map.width, map.height), (w, h));
        for (i, &v) in pixels.iter().enumerate() {
            let (x, y) = (i % w, i / w);
            let p = (255.0 - f64::from(v)) / 255.0;
            let want = if p > 0.65 {
                Cell::Occupied
            } else if p < 0.196 {
                Cell::Free
            } else {
                Cell::Unknown
            };
            assert_eq!(
                map.cell(x, h - 1 - y),
                want,
                "case {case} pixel ({x}, {y}) = {v}"
            );
        }
        assert_exact_cover(&map, false);
        assert_exact_cover(&map, true);
    }
}

#[test]
fn a_large_map_becomes_few_rectangles() {
    let dir = tempfile::tempdir().expect("tmp");
    let (w, h) = (500, 500);
    let mut pixels = vec![254u8; w * h];
    // A room: 4 walls 5 cells thick and 20 boxes.
    for y in 0..h {
        for x in 0..w {
            let wall = x < 5 || y < 5 || x >= w - 5 || y >= h - 5;
            let boxed = (x / 25) % 5 == 2 && (y / 25) % 5 == 2;
            if wall || boxed {
                pixels[y * w + x] = 0;
            }
        }
    }
    write_pgm(&dir.path().join("big.pgm"), w, h, &pixels);
    write_yaml(dir.path(), "big.yaml", "big.pgm", "");
    let scene_path = dir.path().join("big.toml");
    std::fs::write(&scene_path, scene_text("big.yaml", "")).expect("scene");
    let scene = Scene::load(&scene_path).expect("scene");
    let occupied = pixels.iter().filter(|&&v| v == 0).count();
    assert!(occupied > 15_000, "{occupied}");
    assert!(
        scene.obstacles.len() < 100,
        "{} rectangles",
        scene.obstacles.len()
    );
    assert_exact_cover(&scene.occupancy[0].map, false);
}

#[test]
fn written_back_the_scene_keeps_the_reference() {
    let path = Path::new(SCENES).join("occupancy.toml");
    let scene = Scene::load(&path).expect("scene");
    let text = scene.to_toml();
    assert!(text.contains("occupancy = \"lab.yaml\""), "{text}");
    assert!(!text.contains("polygon"), "no rectangles inlined:\n{text}");
    let again = Scene::from_toml_str(&text, &scene.origin).expect("again");
    assert_eq!(again, scene);
    // unknown = "free" is written back too.
    let dir = tempfile::tempdir().expect("tmp");
    std::fs::copy(
        Path::new(SCENES).join("lab.yaml"),
        dir.path().join("lab.yaml"),
    )
    .expect("cp");
    std::fs::copy(
        Path::new(SCENES).join("lab.pgm"),
        dir.path().join("lab.pgm"),
    )
    .expect("cp");
    let sp = dir.path().join("s.toml");
    std::fs::write(&sp, scene_text("lab.yaml", "unknown = \"free\"\n")).expect("scene");
    let free = Scene::load(&sp).expect("scene");
    assert!(free.obstacles.len() < scene.obstacles.len());
    assert!(free.to_toml().contains("unknown = \"free\""));
    // An edited map (an obstacle moved away) is written out as its polygons, losslessly.
    let mut edited = scene.clone();
    edited.obstacles.remove(0);
    let text = edited.to_toml();
    assert!(!text.contains("occupancy ="), "{text}");
    assert!(text.contains("polygon"));
    let again = Scene::from_toml_str(&text, &scene.origin).expect("again");
    assert_eq!(again.obstacles, edited.obstacles);
}

#[test]
fn bad_maps_name_the_file_the_field_and_the_rule() {
    let dir = tempfile::tempdir().expect("tmp");
    write_pgm(&dir.path().join("m.pgm"), 2, 2, &[0, 254, 254, 0]);
    let scene_at = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).expect("scene");
        Scene::load(&p)
    };
    // The YAML file is missing: the scene's field.
    let err = scene_at("a.toml", &scene_text("nope.yaml", "")).expect_err("missing");
    assert_eq!(err.field, "obstacles[0].occupancy");
    assert!(
        err.file.ends_with("a.toml") && err.message.contains("nope.yaml"),
        "{err}"
    );
    // A field of the YAML file: its file and field.
    let cases: [(&str, &str, &str); 9] = [
        ("resolution: 0.5\n", "resolution: -1\n", "resolution"),
        ("resolution: 0.5\n", "", "resolution"),
        (
            "origin: [1.0, -2.0, 0.0]\n",
            "origin: [1.0, 2.0]\n",
            "origin",
        ),
        (
            "occupied_thresh: 0.65\n",
            "occupied_thresh: 1.5\n",
            "occupied_thresh",
        ),
        ("free_thresh: 0.196\n", "free_thresh: 0.9\n", "free_thresh"),
        ("negate: 0\n", "negate: 2\n", "negate"),
        ("negate: 0\n", "negate: 0\nmode: scale\n", "mode"),
        ("image: m.pgm\n", "", "image"),
        ("negate: 0\n", "negate: 0\nresolutoin: 3\n", "(document)"),
    ];
    for (i, (from, to, field)) in cases.iter().enumerate() {
        let good =
            std::fs::read_to_string(write_yaml(dir.path(), "g.yaml", "m.pgm", "")).expect("yaml");
        assert!(good.contains(from));
        std::fs::write(
            dir.path().join(format!("b{i}.yaml")),
            good.replace(from, to),
        )
        .expect("yaml");
        let err = scene_at(
            &format!("b{i}.toml"),
            &scene_text(&format!("b{i}.yaml"), ""),
        )
        .expect_err("bad yaml");
        assert_eq!(&err.field, field, "{err}");
        assert!(err.file.ends_with(&format!("b{i}.yaml")), "{err}");
        assert!(err.to_string().starts_with(&err.file), "{err}");
    }
    // The image: missing, or not an image.
    write_yaml(dir.path(), "i.yaml", "missing.pgm", "");
    let err = scene_at("i.toml", &scene_text("i.yaml", "")).expect_err("no image");
    assert_eq!((err.field.as_str(), err.kind), ("(image)", ErrorKind::Io));
    assert!(err.file.ends_with("missing.pgm"), "{err}");
    std::fs::write(dir.path().join("junk.pgm"), b"not an image at all").expect("junk");
    write_yaml(dir.path(), "j.yaml", "junk.pgm", "");
    let err = scene_at("j.toml", &scene_text("j.yaml", "")).expect_err("junk image");
    assert!(
        err.file.ends_with("junk.pgm") && err.message.contains("image"),
        "{err}"
    );
    // The scene entry: a bad `unknown`, `unknown` without a map, two kinds at once.
    write_yaml(dir.path(), "ok.yaml", "m.pgm", "");
    let err = scene_at("u.toml", &scene_text("ok.yaml", "unknown = \"maybe\"\n"))
        .expect_err("bad unknown");
    assert_eq!(err.field, "obstacles[0].unknown");
    assert!(err.message.contains("occupied") && err.message.contains("free"));
    let err = scene_at(
        "v.toml",
        "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0]\n[[obstacles]]\ncircle = { center = [3.0, 0.0], radius = 0.5 }\nunknown = \"free\"\n",
    )
    .expect_err("unknown without a map");
    assert_eq!(err.field, "obstacles[0].unknown");
    let err = scene_at(
        "w.toml",
        "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0]\n[[obstacles]]\ncircle = { center = [3.0, 0.0], radius = 0.5 }\noccupancy = \"ok.yaml\"\n",
    )
    .expect_err("two kinds");
    assert_eq!(err.field, "obstacles[0]");
    // A checkerboard does not merge: more rectangles than a map may give.
    let (w, h) = (460, 460);
    let board: Vec<u8> = (0..w * h)
        .map(|i| if (i % w + i / w) % 2 == 0 { 0 } else { 254 })
        .collect();
    write_pgm(&dir.path().join("board.pgm"), w, h, &board);
    write_yaml(dir.path(), "board.yaml", "board.pgm", "");
    let err = scene_at("board.toml", &scene_text("board.yaml", "")).expect_err("too many");
    assert_eq!(err.field, "obstacles[0].occupancy");
    assert!(err.message.contains("105800 rectangles"), "{err}");
    // A good one loads: 2 occupied cells on a diagonal, 2 rectangles.
    let scene = scene_at("ok.toml", &scene_text("ok.yaml", "")).expect("good");
    assert_eq!(scene.obstacles.len(), 2);
}

/// A map file or image bigger than its limit is refused from its size in the metadata, unread:
/// sparse 4 GiB files (which would read as 64 MiB of zeros first) give an error naming the file
/// and its size. A device, whose metadata says nothing, is still cut at one byte past the limit.
#[test]
fn oversized_map_files_are_refused_before_they_are_read() {
    use cspace_scene::{MAX_MAP_IMAGE_BYTES, MAX_MAP_YAML_BYTES};
    let dir = tempfile::tempdir().expect("tmp");
    let huge: u64 = 4 << 30;
    let sparse = |name: &str| {
        let p = dir.path().join(name);
        std::fs::File::create(&p)
            .and_then(|f| f.set_len(huge))
            .expect("sparse file");
        p
    };
    // The YAML file.
    let yaml = sparse("big.yaml");
    let err = load_map(&yaml).expect_err("a 4 GiB YAML file");
    assert_eq!(err.kind, ErrorKind::Io, "{err}");
    assert!(err.file.ends_with("big.yaml"), "{err}");
    assert!(
        err.message.contains(&format!("has {huge} bytes"))
            && err.message.contains(&MAX_MAP_YAML_BYTES.to_string()),
        "{err}"
    );
    // The image it names, through a scene.
    sparse("big.pgm");
    write_yaml(dir.path(), "m.yaml", "big.pgm", "");
    let scene = dir.path().join("s.toml");
    std::fs::write(&scene, scene_text("m.yaml", "")).expect("scene");
    let err = Scene::load(&scene).expect_err("a 4 GiB image");
    assert_eq!((err.field.as_str(), err.kind), ("(image)", ErrorKind::Io));
    assert!(err.file.ends_with("big.pgm"), "{err}");
    assert!(
        err.message.contains(&format!("has {huge} bytes"))
            && err.message.contains(&MAX_MAP_IMAGE_BYTES.to_string())
            && err.message.contains("m.yaml"),
        "{err}"
    );
    // A device that never ends: refused unread (only regular files are read).
    #[cfg(unix)]
    {
        write_yaml(dir.path(), "z.yaml", "/dev/zero", "");
        let err = load_map(&dir.path().join("z.yaml")).expect_err("/dev/zero");
        assert!(err.file.ends_with("/dev/zero"), "{err}");
        assert!(err.message.contains("device, not a regular file"), "{err}");
    }
}

/// The YAML's messages and bounds: nesting deeper than `MAX_MAP_YAML_DEPTH` is refused before
/// the (quadratic) parse, a byte-order mark is read as none, and `negate: "0"` says what it is.
#[test]
fn map_yaml_nesting_bom_and_quoted_negate() {
    use cspace_scene::MAX_MAP_YAML_DEPTH;
    let dir = tempfile::tempdir().expect("tmp");
    write_pgm(&dir.path().join("m.pgm"), 2, 2, &[0, 254, 254, 0]);
    let good = std::fs::read_to_string(write_yaml(dir.path(), "g.yaml", "m.pgm", "")).expect("y");
    let load = |name: &str, text: String| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).expect("yaml");
        load_map(&p)
    };
    // 100 000 levels: refused at once (a parse took seconds), naming the limit.
    let deep = format!(
        "image: {}m.pgm{}\n",
        "[".repeat(100_000),
        "]".repeat(100_000)
    );
    let started = std::time::Instant::now();
    let err = load("deep.yaml", good.replace("image: m.pgm\n", &deep)).expect_err("deep");
    assert!(started.elapsed() < std::time::Duration::from_secs(5));
    assert_eq!(err.field, "(document)");
    assert!(
        err.message.contains(&MAX_MAP_YAML_DEPTH.to_string()),
        "{err}"
    );
    let dashes = good.replace("negate: 0\n", &format!("negate:\n{}0\n", "- ".repeat(50)));
    let err = load("dashes.yaml", dashes).expect_err("deep block sequence");
    assert!(err.message.contains("nested"), "{err}");
    // At the limit, the parser's own message (a list is not an image name).
    let at = format!(
        "image: {}m.pgm{}\n",
        "[".repeat(MAX_MAP_YAML_DEPTH),
        "]".repeat(MAX_MAP_YAML_DEPTH)
    );
    let err = load("at.yaml", good.replace("image: m.pgm\n", &at)).expect_err("a list");
    assert!(!err.message.contains("nested"), "{err}");
    // A byte-order mark: the map reads as without it.
    let map = load("bom.yaml", format!("\u{feff}{good}")).expect("a BOM is not a document");
    assert_eq!((map.width, map.height), (2, 2));
    // A quoted negate: what it is and what to write, no "untagged enum".
    let err = load("q.yaml", good.replace("negate: 0", "negate: \"0\"")).expect_err("quoted");
    assert_eq!(err.field, "negate");
    assert!(
        err.message.contains("the text \"0\"") && err.message.contains("without quotes"),
        "{err}"
    );
    assert!(!err.message.contains("untagged"), "{err}");
}

/// Many entries naming one map count against one total (`MAX_SCENE_MAP_PIXELS`), each time it
/// is named: the entry that would pass it is refused, naming the total, before its image is
/// decoded (250 entries naming a 4096² map took 44 s and 2.8 GB, then aborted).
#[test]
fn many_references_to_one_map_count_against_one_total() {
    use cspace_scene::MAX_SCENE_MAP_PIXELS;
    let dir = tempfile::tempdir().expect("tmp");
    let side = 2048;
    write_pgm(
        &dir.path().join("big.pgm"),
        side,
        side,
        &vec![254; side * side],
    );
    write_yaml(dir.path(), "big.yaml", "big.pgm", "");
    let fits = (MAX_SCENE_MAP_PIXELS / (side * side) as u64) as usize;
    let entries = |n: usize| {
        let mut text = "[arm]\nbase = [0.0, 0.0]\nlinks = [1.0, 1.0]\n".to_string();
        for _ in 0..n {
            text.push_str("\n[[obstacles]]\noccupancy = \"big.yaml\"\n");
        }
        text
    };
    let p = dir.path().join("many.toml");
    std::fs::write(&p, entries(fits)).expect("scene");
    let scene = Scene::load(&p).expect("as many as the total holds");
    assert_eq!(scene.occupancy.len(), fits);
    std::fs::write(&p, entries(250)).expect("scene");
    let err = Scene::load(&p).expect_err("one past the total");
    assert!(
        err.message.contains(&MAX_SCENE_MAP_PIXELS.to_string()),
        "{err}"
    );
}
