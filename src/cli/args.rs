//! Parsing of values users type: angles, lists.

/// Parses one angle in radians: a number (`1.57`, `-0.3`, `1e-3`) or a multiple of π
/// (`pi`, `-pi/2`, `3pi/4`, `0.5pi`, `π/3`); the syntax is `cspace_arm::parse_angle`'s, shared
/// with the explorer's typed joint values.
pub fn parse_angle(text: &str) -> Result<f64, String> {
    cspace_arm::parse_angle(text).map_err(|e| e.to_string())
}

/// A configuration typed on the command line: one angle per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Angles(pub Vec<f64>);

/// Parses a comma-separated list of angles, e.g. `1.57,0.3` or `pi/2,pi`.
pub fn parse_angles(text: &str) -> Result<Angles, String> {
    if text.trim().is_empty() {
        return Err("expected a comma-separated list of angles, got nothing".into());
    }
    text.split(',')
        .map(parse_angle)
        .collect::<Result<_, _>>()
        .map(Angles)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    #[test]
    fn angles_parse() {
        assert_eq!(parse_angle("1.5").expect("ok"), 1.5);
        assert!((parse_angle("pi/2").expect("ok") - PI / 2.0).abs() < 1e-15);
        assert!((parse_angle("-3pi/4").expect("ok") + 0.75 * PI).abs() < 1e-15);
        assert!((parse_angle("π").expect("ok") - PI).abs() < 1e-15);
        assert!((parse_angle("0.5*pi").expect("ok") - PI / 2.0).abs() < 1e-15);
        assert!(parse_angle("abc").is_err());
        assert!(parse_angle("nan").is_err());
        assert!(parse_angle("pi/0").is_err());
        assert_eq!(parse_angles("1,2").expect("ok").0, vec![1.0, 2.0]);
        assert!(parse_angles("").is_err());
    }
}

/// Parses a byte size: `1073741824`, `512MiB`, `1GiB`, `64M`. `KiB`, `MiB`, `GiB`, `TiB` and
/// the bare `K`, `M`, `G`, `T` are powers of 1024; `kB`, `MB`, `GB`, `TB` powers of 1000 (SI),
/// as `dd` reads them.
pub fn parse_bytes(text: &str) -> Result<u128, String> {
    let t = text.trim();
    // The unit starts at the first letter that is not an exponent (`1e9`, `2.5E+3`).
    let b = t.as_bytes();
    let split = (0..b.len())
        .find(|&i| {
            b[i].is_ascii_alphabetic()
                && !(matches!(b[i], b'e' | b'E')
                    && i > 0
                    && b[i - 1].is_ascii_digit()
                    && b.get(i + 1)
                        .is_some_and(|c| c.is_ascii_digit() || *c == b'+' || *c == b'-'))
        })
        .unwrap_or(t.len());
    let (num, unit) = t.split_at(split);
    let n: f64 = num
        .trim()
        .parse()
        .map_err(|_| format!("`{text}` is not a size: write e.g. 1GiB, 512MiB or a byte count"))?;
    let scale: f64 = match unit.trim().to_ascii_lowercase().as_str() {
        "" | "b" => 1.0,
        "k" | "kib" => 1024.0,
        "m" | "mib" => 1024.0f64.powi(2),
        "g" | "gib" => 1024.0f64.powi(3),
        "t" | "tib" => 1024.0f64.powi(4),
        "kb" => 1e3,
        "mb" => 1e6,
        "gb" => 1e9,
        "tb" => 1e12,
        other => {
            return Err(format!(
                "`{text}`: unknown unit `{other}` (use B, KiB, MiB, GiB, TiB (powers of 1024) or kB, MB, GB, TB (powers of 1000))"
            ));
        }
    };
    let bytes = n * scale;
    if !bytes.is_finite() || bytes < 1.0 {
        return Err(format!("`{text}` must be a positive size"));
    }
    Ok(bytes as u128)
}

/// Parses two joint indices `i,j`.
pub fn parse_pair(text: &str) -> Result<JointPair, String> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() != 2 {
        return Err(format!("`{text}`: expected two joint indices like 0,1"));
    }
    let p = |s: &str| {
        s.trim()
            .parse::<usize>()
            .map_err(|_| format!("`{s}` is not a joint index (0, 1, 2, …)"))
    };
    Ok(JointPair([p(parts[0])?, p(parts[1])?]))
}

/// Two joint indices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct JointPair(pub [usize; 2]);

#[cfg(test)]
mod size_tests {
    use super::*;

    #[test]
    fn sizes_parse() {
        assert_eq!(parse_bytes("1GiB").expect("ok"), 1 << 30);
        assert_eq!(parse_bytes("512 MiB").expect("ok"), 512 << 20);
        assert_eq!(parse_bytes("100").expect("ok"), 100);
        assert_eq!(parse_bytes("1e9").expect("ok"), 1_000_000_000);
        assert_eq!(parse_bytes("2.5e3KiB").expect("ok"), 2_560_000);
        assert_eq!(parse_bytes("1E+3").expect("ok"), 1000);
        // SI units are powers of 1000, binary ones (and the bare letters) of 1024.
        assert_eq!(parse_bytes("1KB").expect("ok"), 1000);
        assert_eq!(parse_bytes("1kB").expect("ok"), 1000);
        assert_eq!(parse_bytes("2MB").expect("ok"), 2_000_000);
        assert_eq!(parse_bytes("1GB").expect("ok"), 1_000_000_000);
        assert_eq!(parse_bytes("1KiB").expect("ok"), 1024);
        assert_eq!(parse_bytes("64M").expect("ok"), 64 << 20);
        assert!(parse_bytes("0").is_err());
        assert!(parse_bytes("1XB").is_err());
        assert_eq!(parse_pair("0,2").expect("ok"), JointPair([0, 2]));
        assert!(parse_pair("0").is_err());
    }
}
