//! Angles as people type them: radians (`1.57`) or multiples of π (`pi/2`, `-3pi/4`, `π`), the
//! one syntax the command line and the explorer's typed joint values accept.

use std::f64::consts::PI;
use thiserror::Error;

/// Why a typed text is not an angle. The messages quote the text.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
pub enum AngleError {
    /// The factor before `pi` is not a number (`xpi`).
    #[error("`{text}` is not an angle: bad factor `{factor}` before pi")]
    BadFactor {
        /// The whole text.
        text: String,
        /// What stood before `pi`.
        factor: String,
    },
    /// The divisor after `pi/` is not a number (`pi/x`).
    #[error("`{text}` is not an angle: bad divisor `{divisor}`")]
    BadDivisor {
        /// The whole text.
        text: String,
        /// What stood after `pi/`.
        divisor: String,
    },
    /// Something other than `/divisor` follows `pi`.
    #[error("`{text}` is not an angle: unexpected `{rest}` after pi")]
    AfterPi {
        /// The whole text.
        text: String,
        /// What followed `pi`.
        rest: String,
    },
    /// Neither a number nor a multiple of π.
    #[error("`{text}` is not an angle: write radians (1.57) or multiples of pi (pi/2)")]
    NotANumber {
        /// The whole text.
        text: String,
    },
    /// A value that is NaN or infinite (`nan`, `1e999`, `pi/0`).
    #[error("`{text}` is not a finite angle")]
    NotFinite {
        /// The whole text.
        text: String,
    },
}

/// Parses one angle in radians: a number (`1.57`, `-0.3`, `1e-3`) or a multiple of π (`pi`,
/// `-pi/2`, `3pi/4`, `0.5pi`, `0.5*pi`, `π/3`), surrounding spaces ignored. The value is not
/// wrapped: `7` is 7 rad (the caller wraps it for its joint).
///
/// # Errors
/// [`AngleError`] when the text is neither, or its value is not finite.
///
/// # Example
/// ```
/// use cspace_arm::parse_angle;
/// use std::f64::consts::PI;
/// assert_eq!(parse_angle("1.5"), Ok(1.5));
/// assert_eq!(parse_angle("-3pi/4"), Ok(-0.75 * PI));
/// assert_eq!(parse_angle(" π "), Ok(PI));
/// assert!(parse_angle("abc").is_err());
/// assert!(parse_angle("pi/0").is_err());
/// ```
pub fn parse_angle(text: &str) -> Result<f64, AngleError> {
    let t = text.trim().to_lowercase().replace('π', "pi");
    let value = if let Some(pos) = t.find("pi") {
        let coef = t[..pos].trim().trim_end_matches('*').trim();
        let rest = t[pos + 2..].trim();
        let c = match coef {
            "" | "+" => 1.0,
            "-" => -1.0,
            c => c.parse::<f64>().map_err(|_| AngleError::BadFactor {
                text: text.to_string(),
                factor: c.to_string(),
            })?,
        };
        let d = if rest.is_empty() {
            1.0
        } else if let Some(den) = rest.strip_prefix('/') {
            den.trim()
                .parse::<f64>()
                .map_err(|_| AngleError::BadDivisor {
                    text: text.to_string(),
                    divisor: den.to_string(),
                })?
        } else {
            return Err(AngleError::AfterPi {
                text: text.to_string(),
                rest: rest.to_string(),
            });
        };
        c * PI / d
    } else {
        t.parse::<f64>().map_err(|_| AngleError::NotANumber {
            text: text.to_string(),
        })?
    };
    if !value.is_finite() {
        return Err(AngleError::NotFinite {
            text: text.to_string(),
        });
    }
    Ok(value)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_multiples_of_pi_parse() {
        assert_eq!(parse_angle("1.5"), Ok(1.5));
        assert_eq!(parse_angle("-0.3"), Ok(-0.3));
        assert_eq!(parse_angle("1e-3"), Ok(1e-3));
        assert!((parse_angle("pi/2").expect("ok") - PI / 2.0).abs() < 1e-15);
        assert!((parse_angle("-pi/2").expect("ok") + PI / 2.0).abs() < 1e-15);
        assert!((parse_angle("3pi/4").expect("ok") - 0.75 * PI).abs() < 1e-15);
        assert!((parse_angle("0.5 * pi").expect("ok") - PI / 2.0).abs() < 1e-15);
        assert!((parse_angle("PI").expect("ok") - PI).abs() < 1e-15);
        assert!((parse_angle("π/3").expect("ok") - PI / 3.0).abs() < 1e-15);
        assert_eq!(parse_angle("7"), Ok(7.0), "not wrapped");
    }

    #[test]
    fn bad_texts_say_why() {
        assert!(matches!(
            parse_angle("abc"),
            Err(AngleError::NotANumber { .. })
        ));
        assert!(matches!(
            parse_angle("xpi"),
            Err(AngleError::BadFactor { .. })
        ));
        assert!(matches!(
            parse_angle("pi/x"),
            Err(AngleError::BadDivisor { .. })
        ));
        assert!(matches!(
            parse_angle("pi2"),
            Err(AngleError::AfterPi { .. })
        ));
        assert!(matches!(
            parse_angle("nan"),
            Err(AngleError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_angle("pi/0"),
            Err(AngleError::NotFinite { .. })
        ));
        assert!(matches!(
            parse_angle(""),
            Err(AngleError::NotANumber { .. })
        ));
        let e = parse_angle("abc").expect_err("refused");
        assert!(e.to_string().contains("`abc` is not an angle"), "{e}");
    }
}
