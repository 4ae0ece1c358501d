//! Shared pieces of the text formats: decoding, numbered data lines, number parsing and
//! round-trip number formatting.

use std::fmt;
use std::path::Path;

use super::error::{IoError, Location};

/// The file's bytes as text (a leading UTF-8 byte-order mark removed), or a parse error at the
/// first line that is not UTF-8.
pub(crate) fn decode<'a>(path: &Path, data: &'a [u8]) -> Result<&'a str, IoError> {
    decode_after(path, data.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(data), 0)
}

/// `data`, which follows `lines_before` lines of the file, as text, or a parse error at the
/// first line that is not UTF-8.
pub(crate) fn decode_after<'a>(
    path: &Path,
    data: &'a [u8],
    lines_before: usize,
) -> Result<&'a str, IoError> {
    std::str::from_utf8(data).map_err(|e| {
        let newlines = data[..e.valid_up_to()].iter().filter(|&&b| b == b'\n');
        IoError::parse(
            path,
            Location::Line(lines_before + 1 + newlines.count()),
            "not valid UTF-8 text (is this a binary file with the wrong extension?)",
        )
    })
}

/// The non-blank lines of `text` with their 1-based numbers, `#` comments and surrounding
/// whitespace removed.
pub(crate) fn data_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().filter_map(|(i, line)| {
        let line = match line.find('#') {
            Some(hash) => &line[..hash],
            None => line,
        }
        .trim();
        (!line.is_empty()).then_some((i + 1, line))
    })
}

/// `tok` as a finite coordinate; a parse error naming the token or a non-finite error otherwise.
pub(crate) fn coordinate(path: &Path, line: usize, tok: &str) -> Result<f64, IoError> {
    match tok.parse::<f64>() {
        Ok(value) if value.is_finite() => Ok(value),
        Ok(value) => Err(IoError::NonFinite {
            path: path.to_owned(),
            location: Location::Line(line),
            value,
        }),
        Err(_) => Err(IoError::parse(
            path,
            Location::Line(line),
            format!("non-numeric token {tok:?}"),
        )),
    }
}

/// `tok` as a signed integer (a face vertex index), or a parse error naming the token.
pub(crate) fn integer(path: &Path, line: usize, tok: &str) -> Result<i64, IoError> {
    tok.parse::<i64>().map_err(|_| {
        IoError::parse(
            path,
            Location::Line(line),
            format!("expected an integer vertex index, found {tok:?}"),
        )
    })
}

/// `tok` as a non-negative count of `what`, or a parse error naming the token.
pub(crate) fn count(path: &Path, line: usize, tok: &str, what: &str) -> Result<usize, IoError> {
    tok.parse::<usize>().map_err(|_| {
        IoError::parse(
            path,
            Location::Line(line),
            format!("expected a non-negative integer {what}, found {tok:?}"),
        )
    })
}

/// The error for a line with `n` values when line `first` had `expected`: point files keep
/// one column count throughout.
pub(crate) fn column_mismatch(
    path: &Path,
    line: usize,
    content: &str,
    n: usize,
    (expected, first): (usize, usize),
) -> IoError {
    IoError::parse(
        path,
        Location::Line(line),
        format!(
            "found {n} values but line {first} has {expected}; every line must have \
             the same number of columns: {}",
            preview(content)
        ),
    )
}

/// `line` shortened to a length that fits in an error message.
pub(crate) fn preview(line: &str) -> String {
    const MAX: usize = 60;
    match line.char_indices().nth(MAX) {
        Some((cut, _)) => format!("{:?}...", &line[..cut]),
        None => format!("{line:?}"),
    }
}

/// Formats an `f64` with the fewest digits that parse back to the identical value, switching to
/// exponent notation for very large and very small magnitudes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let magnitude = self.0.abs();
        if magnitude != 0.0 && !(1e-5..1e16).contains(&magnitude) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_round_trips_bit_exactly() {
        let values = [
            0.0,
            -0.0,
            1.0,
            0.1,
            -1.0 / 3.0,
            1e-5,
            9.999e-6,
            1e16,
            123_456_789.123_456_79,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
            std::f64::consts::PI,
        ];
        for v in values {
            let s = Num(v).to_string();
            let back: f64 = s.parse().unwrap();
            assert_eq!(back.to_bits(), v.to_bits(), "{v:e} printed as {s}");
            assert!(s.len() < 30, "{s}");
        }
    }

    #[test]
    fn data_lines_skip_comments_and_blanks() {
        let text = "# header\n\n 1 2 3 # trailing\n\t\n4 5 6\r\n";
        let lines: Vec<_> = data_lines(text).collect();
        assert_eq!(lines, vec![(3, "1 2 3"), (5, "4 5 6")]);
    }

    #[test]
    fn decode_reports_line_of_invalid_utf8() {
        let err = decode(Path::new("a.xyz"), b"1 2 3\n4 5 \xff\n").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("a.xyz: line 2: not valid UTF-8"),
            "{err}"
        );
        assert_eq!(
            decode(Path::new("a"), b"\xEF\xBB\xBF1 2 3").unwrap(),
            "1 2 3"
        );
    }

    #[test]
    fn coordinate_errors() {
        let p = Path::new("a.xyz");
        assert_eq!(coordinate(p, 1, "-2.5e3").unwrap(), -2500.0);
        let err = coordinate(p, 12, "1.0x").unwrap_err();
        assert_eq!(
            err.to_string(),
            "a.xyz: line 12: non-numeric token \"1.0x\""
        );
        for tok in ["nan", "NaN", "inf", "-infinity"] {
            assert!(matches!(
                coordinate(p, 3, tok),
                Err(IoError::NonFinite {
                    location: Location::Line(3),
                    ..
                })
            ));
        }
    }

    #[test]
    fn preview_shortens() {
        assert_eq!(preview("a b"), "\"a b\"");
        assert!(preview(&"x".repeat(200)).len() < 70);
    }
}
