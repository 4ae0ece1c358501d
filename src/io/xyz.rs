//! Plain-text point lists: one point per line, values separated by whitespace, commas or
//! semicolons, `#` comments. The first three values are x y z; further columns (normals,
//! colours, intensity) are ignored with one warning.

use std::fmt::Write as _;
use std::io::Write;
use std::path::Path;

use super::atomic::{at, put};
use super::error::{IoError, Location};
use super::text::{self, Num};
use super::PointSet;
use crate::geometry::Point;

/// Reads the points of an XYZ/CSV/PTS text file whose bytes are `data`.
pub(crate) fn read(path: &Path, data: &[u8]) -> Result<PointSet, IoError> {
    let text = text::decode(path, data)?;
    let mut points = Vec::with_capacity(data.len() / 24);
    let mut warnings = Vec::new();
    // Column count and line number of the first data line.
    let mut columns: Option<(usize, usize)> = None;
    let mut count_lines = 0usize;

    for (line, content) in text::data_lines(text) {
        let mut values = tokens(content);
        let (Some(x), Some(y), Some(z)) = (values.next(), values.next(), values.next()) else {
            let found: Vec<&str> = tokens(content).collect();
            if let [single] = found[..] {
                if single.parse::<u64>().is_ok() {
                    count_lines += 1;
                    continue;
                }
            }
            if columns.is_none() && is_header(content) {
                warnings.push(header_warning(path, line, content));
                continue;
            }
            return Err(IoError::parse(
                path,
                Location::Line(line),
                format!(
                    "expected at least 3 numbers (x y z), found {} value(s): {}",
                    found.len(),
                    text::preview(content)
                ),
            ));
        };
        let n = 3 + values.count();
        match columns {
            None => {
                if is_header(content) {
                    warnings.push(header_warning(path, line, content));
                    continue;
                }
                columns = Some((n, line));
            }
            Some(seen) if seen.0 != n => {
                return Err(text::column_mismatch(path, line, content, n, seen));
            }
            Some(_) => {}
        }
        points.push(Point::new(
            text::coordinate(path, line, x)?,
            text::coordinate(path, line, y)?,
            text::coordinate(path, line, z)?,
        ));
    }

    if points.is_empty() {
        return Err(IoError::empty(path));
    }
    let file = path.display();
    if let Some((n, _)) = columns.filter(|&(n, _)| n > 3) {
        warnings.push(format!(
            "{file}: {} extra column(s) per line (columns 4 to {n}) were ignored; only the \
             first 3 (x y z) are used",
            n - 3
        ));
    }
    if count_lines > 0 {
        warnings.push(format!(
            "{file}: {count_lines} line(s) holding a single integer (a point count, as in .pts \
             files) were skipped"
        ));
    }
    Ok(PointSet { points, warnings })
}

/// Writes one `x y z` line per point with round-trip precision.
pub(crate) fn write(out: &mut impl Write, path: &Path, points: &[Point]) -> Result<(), IoError> {
    let mut line = String::with_capacity(80);
    for p in points {
        line.clear();
        // Writing into a String cannot fail.
        let _ = writeln!(line, "{} {} {}", Num(p.x), Num(p.y), Num(p.z));
        put(out, path, line.as_bytes())?;
    }
    out.flush().map_err(at(path))
}

/// The values of an XYZ line: runs of characters between whitespace, commas and semicolons.
pub(crate) fn tokens(line: &str) -> impl Iterator<Item = &str> {
    line.split(|c: char| c.is_ascii_whitespace() || c == ',' || c == ';')
        .filter(|t| !t.is_empty())
}

/// A column-name line such as `x,y,z,nx,ny,nz`: no value on it is a number.
fn is_header(line: &str) -> bool {
    tokens(line).all(|t| t.parse::<f64>().is_err())
}

fn header_warning(path: &Path, line: usize, content: &str) -> String {
    format!(
        "{}: line {line}: column header {} was skipped",
        path.display(),
        text::preview(content)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p() -> &'static Path {
        Path::new("cloud.xyz")
    }

    #[test]
    fn spaces_tabs_commas_semicolons() {
        let data = b"1 2 3\n4\t5\t6\n7,8,9\n10, 11 ,12\n13;14;15\n";
        let set = read(p(), data).unwrap();
        assert_eq!(set.points.len(), 5);
        assert_eq!(set.points[3], Point::new(10.0, 11.0, 12.0));
        assert!(set.warnings.is_empty(), "{:?}", set.warnings);
    }

    #[test]
    fn comments_blank_lines_crlf() {
        let data = b"# exported\r\n\r\n1 2 3 # first\r\n  # indented comment\r\n4 5 6\r\n";
        let set = read(p(), data).unwrap();
        assert_eq!(
            set.points,
            vec![Point::new(1.0, 2.0, 3.0), Point::new(4.0, 5.0, 6.0)]
        );
    }

    #[test]
    fn extra_columns_give_one_warning() {
        let data = b"1 2 3 0 0 1 255 0 0\n4 5 6 0 1 0 0 255 0\n7 8 9 1 0 0 0 0 255\n";
        let set = read(p(), data).unwrap();
        assert_eq!(set.points[2], Point::new(7.0, 8.0, 9.0));
        assert_eq!(set.warnings.len(), 1, "{:?}", set.warnings);
        assert!(
            set.warnings[0].contains("6 extra column(s)"),
            "{:?}",
            set.warnings
        );
    }

    #[test]
    fn csv_header_and_pts_count_are_skipped_with_warnings() {
        let set = read(p(), b"x,y,z\n1,2,3\n").unwrap();
        assert_eq!(set.points, vec![Point::new(1.0, 2.0, 3.0)]);
        assert!(
            set.warnings[0].contains("line 1: column header"),
            "{:?}",
            set.warnings
        );

        let set = read(p(), b"2\n1 2 3 10 255 0 0\n4 5 6 10 0 255 0\n").unwrap();
        assert_eq!(set.points.len(), 2);
        assert_eq!(set.warnings.len(), 2, "{:?}", set.warnings);
    }

    #[test]
    fn empty_and_comment_only_files() {
        for data in [&b""[..], b"\n\n", b"# nothing\n"] {
            assert!(matches!(read(p(), data), Err(IoError::Empty { .. })));
        }
    }

    #[test]
    fn non_numeric_token_names_line_and_token() {
        let err = read(p(), b"1 2 3\n# c\n4 5 6\n1.0x 2 3\n").unwrap_err();
        assert_eq!(
            err.to_string(),
            "cloud.xyz: line 4: non-numeric token \"1.0x\""
        );
    }

    #[test]
    fn wrong_column_counts() {
        let err = read(p(), b"1 2 3\n4 5\n").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("cloud.xyz: line 2: expected at least 3 numbers"),
            "{err}"
        );
        let err = read(p(), b"1 2 3\n4 5 6 7\n").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("cloud.xyz: line 2: found 4 values but line 1 has 3"),
            "{err}"
        );
        // A non-numeric line after data is not mistaken for a header.
        let err = read(p(), b"1 2 3\na b c\n").unwrap_err();
        assert!(
            err.to_string().contains("line 2: non-numeric token \"a\""),
            "{err}"
        );
    }

    #[test]
    fn nan_and_inf_are_rejected_with_line() {
        for bad in ["nan", "inf", "-inf", "NaN"] {
            let data = format!("1 2 3\n4 {bad} 6\n");
            let err = read(p(), data.as_bytes()).unwrap_err();
            assert!(
                matches!(
                    &err,
                    IoError::NonFinite {
                        location: Location::Line(2),
                        ..
                    }
                ),
                "{err}"
            );
            assert!(
                err.to_string().starts_with("cloud.xyz: line 2: coordinate"),
                "{err}"
            );
        }
    }

    #[test]
    fn write_read_round_trip_is_bit_exact() {
        let points = vec![
            Point::new(0.1, -1.0 / 3.0, 1e-300),
            Point::new(-0.0, 12345.678901234567, f64::MAX),
        ];
        let mut buf = Vec::new();
        write(&mut buf, p(), &points).unwrap();
        let back = read(p(), &buf).unwrap();
        assert!(back.warnings.is_empty());
        for (a, b) in points.iter().zip(&back.points) {
            for i in 0..3 {
                assert_eq!(a[i].to_bits(), b[i].to_bits());
            }
        }
    }
}
