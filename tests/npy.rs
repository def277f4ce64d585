//! `cspace map` writes `cspace.npy`: NumPy's `.npy` format 1.0, read back here by a small
//! reader written from the format's definition (not from the writer): the 3-D volume of a
//! 3-joint arm, its values against per-configuration checks, the 2-D map equal to the PGM, and
//! the memory guard.

use crate::common::{cspace, ok};
use cspace::collision::{CollisionChecker, Exact};
use cspace::scene::Scene;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::f64::consts::TAU;
use std::path::Path;

/// An `.npy` array of unsigned bytes: its shape and data.
struct Npy {
    shape: Vec<usize>,
    data: Vec<u8>,
}

/// Reads a version-1.0 `.npy` file, checking every rule of the format it relies on: the magic,
/// the version, the little-endian u16 header length, a header that is ASCII, ends in a newline
/// and makes the data start at a multiple of 64, `descr` `|u1`, C order, and a data length equal
/// to the product of the shape.
fn read_npy(path: &Path) -> Npy {
    let bytes = std::fs::read(path).expect("npy file");
    assert_eq!(&bytes[..6], b"\x93NUMPY", "magic");
    assert_eq!((bytes[6], bytes[7]), (1, 0), "format version 1.0");
    let len = u16::from_le_bytes([bytes[8], bytes[9]]) as usize;
    assert_eq!((10 + len) % 64, 0, "data aligned to 64 bytes");
    let header = std::str::from_utf8(&bytes[10..10 + len]).expect("ASCII header");
    assert!(header.is_ascii());
    assert!(header.ends_with('\n'));
    let dict = header.trim_end();
    assert!(dict.starts_with('{') && dict.ends_with('}'), "{dict}");
    let value = |key: &str| -> String {
        let at = dict
            .find(&format!("'{key}':"))
            .unwrap_or_else(|| panic!("{key} in {dict}"));
        let rest = dict[at + key.len() + 3..].trim_start();
        let end = if rest.starts_with('(') {
            rest.find(')').expect("tuple end") + 1
        } else {
            rest.find(',').expect("value end")
        };
        rest[..end].trim().to_string()
    };
    assert_eq!(value("descr"), "'|u1'");
    assert_eq!(value("fortran_order"), "False");
    let shape_text = value("shape");
    let shape: Vec<usize> = shape_text
        .trim_matches(|c| c == '(' || c == ')')
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| s.parse().expect("a dimension"))
        .collect();
    let data = bytes[10 + len..].to_vec();
    assert_eq!(data.len(), shape.iter().product::<usize>(), "data length");
    Npy { shape, data }
}

/// The pixels of a binary PGM.
fn pgm_pixels(path: &Path) -> (usize, usize, Vec<u8>) {
    let bytes = std::fs::read(path).expect("pgm");
    let text = String::from_utf8_lossy(&bytes[..20]).to_string();
    let fields: Vec<&str> = text.split_ascii_whitespace().take(4).collect();
    assert_eq!(fields[0], "P5");
    let (w, h): (usize, usize) = (fields[1].parse().expect("w"), fields[2].parse().expect("h"));
    (w, h, bytes[bytes.len() - w * h..].to_vec())
}

#[test]
fn three_joint_volume_matches_per_configuration_checks() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().to_string_lossy().to_string();
    let n = 72;
    let ns = n.to_string();
    ok(&cspace(&[
        "map",
        "scenes/three-link.toml",
        "--resolution",
        "48",
        "--task-resolution",
        "24",
        "--volume-resolution",
        &ns,
        "--out",
        &d,
    ]));
    let npy = read_npy(&dir.path().join("cspace.npy"));
    assert_eq!(npy.shape, vec![n, n, n]);
    assert!(npy.data.iter().all(|&v| v == 0 || v == 255));
    let free = npy.data.iter().filter(|&&v| v == 255).count();
    assert!(free > 0 && free < npy.data.len(), "a mixed volume");

    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/three-link.toml");
    let scene = Scene::load(&path).expect("scene");
    let exact = Exact::new(scene.world());
    // Every joint unlimited: index k is the angle 2πk/N; a[i, j, k] is (θ1, θ2, θ3).
    let angle = |k: usize| TAU * k as f64 / n as f64;
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut colliding, mut checked) = (0, 0);
    for _ in 0..4000 {
        let (i, j, k) = (
            rng.random_range(0..n),
            rng.random_range(0..n),
            rng.random_range(0..n),
        );
        let value = npy.data[(i * n + j) * n + k];
        let collides = exact.collides(&[angle(i), angle(j), angle(k)]);
        assert_eq!(
            value,
            if collides { 0 } else { 255 },
            "cell ({i}, {j}, {k})"
        );
        colliding += usize::from(collides);
        checked += 1;
    }
    assert!(
        colliding > 50 && colliding < checked,
        "{colliding} of {checked}"
    );

    let m: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("map.json")).expect("json"))
            .expect("json");
    assert_eq!(m["npy"]["shape"], serde_json::json!([n, n, n]));
    assert_eq!(m["volume"]["resolution"], n);
    let f = m["volume"]["free_fraction"]
        .as_f64()
        .expect("free fraction");
    assert!((f - free as f64 / npy.data.len() as f64).abs() < 1e-12);
    // The slice is drawn as before: the PGM is 2-D.
    let (w, h, _) = pgm_pixels(&dir.path().join("cspace.pgm"));
    assert_eq!((w, h), (48, 48));
}

#[test]
fn two_joint_npy_equals_the_pgm() {
    let dir = tempfile::tempdir().expect("tmp");
    for scene in ["scenes/seed.toml", "scenes/limits.toml"] {
        let out = dir.path().join(scene.replace('/', "-"));
        let d = out.to_string_lossy().to_string();
        ok(&cspace(&[
            "map",
            scene,
            "--resolution",
            "90",
            "--task-resolution",
            "24",
            "--out",
            &d,
        ]));
        let npy = read_npy(&out.join("cspace.npy"));
        assert_eq!(npy.shape, vec![90, 90], "{scene}");
        let (w, h, pixels) = pgm_pixels(&out.join("cspace.pgm"));
        assert_eq!((w, h), (90, 90));
        assert_eq!(npy.data, pixels, "{scene}");
        assert!(pixels.contains(&0) && pixels.contains(&255), "{scene}");
    }
}

#[test]
fn the_memory_guard_covers_the_volume() {
    let dir = tempfile::tempdir().expect("tmp");
    let d = dir.path().join("o").to_string_lossy().to_string();
    let out = cspace(&[
        "map",
        "scenes/three-link.toml",
        "--resolution",
        "32",
        "--volume-resolution",
        "1024",
        "--memory-budget",
        "256MiB",
        "--out",
        &d,
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--volume-resolution 1024") && err.contains("memory budget"),
        "{err}"
    );
    assert!(!dir.path().join("o/cspace.npy").exists());
    for bad in ["1", "100000"] {
        let out = cspace(&[
            "map",
            "scenes/three-link.toml",
            "--volume-resolution",
            bad,
            "--out",
            &d,
        ]);
        assert_eq!(out.status.code(), Some(2), "--volume-resolution {bad}");
    }
}
