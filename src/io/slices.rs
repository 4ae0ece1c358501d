//! Slice stacks: a folder holding one text file per scanner slice, read as one point set.
//!
//! Contract: the slice files are the folder's regular, non-hidden files with an XYZ extension
//! (`.xyz .txt .pts .csv`), in natural order of their names (`slice2` before `slice10`, see
//! [`natural_cmp`]); other files and subfolders are ignored with a warning. Every slice file
//! has the same number of columns: 3 or more (x y z, further columns ignored) or exactly 2
//! (x y), in which case the slice at 0-based position `i` of that order lies at
//! `z = i × spacing` and a positive spacing is required. Values are separated by whitespace,
//! commas or semicolons, `#` starts a comment, a column-name line before the data and lines
//! holding a single integer (point counts) are skipped with a warning, as in XYZ files. An
//! empty, comment-only or malformed slice file is an [`IoError`] whose path is that slice
//! file (with the line for a malformed one), so the message names it; the points of a good
//! stack come back slice after slice, each in file order.

use super::xyz::tokens;
use std::cmp::Ordering;
use std::path::{Path, PathBuf};

use super::error::{IoError, Location};
use super::format::Format;
use super::text;
use crate::geometry::Point;

/// The points of a slice stack with what was read from each slice file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SliceStack {
    /// All points, slice after slice.
    pub points: Vec<Point>,
    /// One entry per slice file, in stack order.
    pub slices: Vec<SliceInfo>,
    /// Columns per line in every slice file: 2 (z from the spacing) or 3 and more.
    pub columns: usize,
    /// Human-readable notes (each naming a file) about data that was ignored or skipped.
    pub warnings: Vec<String>,
}

/// One slice file of a stack.
#[derive(Clone, Debug, PartialEq)]
pub struct SliceInfo {
    /// The slice file.
    pub path: PathBuf,
    /// Points read from it.
    pub points: usize,
}

/// Points per slice of a stack: smallest, largest and mean count.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SliceStats {
    /// Slice files read.
    pub slices: usize,
    /// Fewest points in one slice.
    pub min: usize,
    /// Most points in one slice.
    pub max: usize,
    /// Mean points per slice.
    pub mean: f64,
}

impl SliceStack {
    /// Slice count and points per slice (min / max / mean).
    pub fn stats(&self) -> SliceStats {
        let counts = self.slices.iter().map(|s| s.points);
        let n = self.slices.len();
        SliceStats {
            slices: n,
            min: counts.clone().min().unwrap_or(0),
            max: counts.max().unwrap_or(0),
            mean: if n == 0 {
                0.0
            } else {
                self.points.len() as f64 / n as f64
            },
        }
    }
}

/// Compares two file names the way people count: runs of ASCII digits compare as numbers
/// (`slice2` < `slice10`, `a01` == `a1` numerically, then the shorter run first), other
/// characters case-insensitively; names equal under those rules fall back to plain byte
/// order, so the result is a total order consistent with `==`.
pub fn natural_cmp(a: &str, b: &str) -> Ordering {
    natural_key_cmp(a.as_bytes(), b.as_bytes()).then_with(|| a.cmp(b))
}

fn natural_key_cmp(a: &[u8], b: &[u8]) -> Ordering {
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        if a[i].is_ascii_digit() && b[j].is_ascii_digit() {
            let (ra, next_i) = digit_run(a, i);
            let (rb, next_j) = digit_run(b, j);
            let (za, zb) = (strip_zeros(ra), strip_zeros(rb));
            let by_value = za.len().cmp(&zb.len()).then_with(|| za.cmp(zb));
            let order = by_value.then_with(|| ra.len().cmp(&rb.len()));
            if order != Ordering::Equal {
                return order;
            }
            (i, j) = (next_i, next_j);
        } else {
            let order = a[i].to_ascii_lowercase().cmp(&b[j].to_ascii_lowercase());
            if order != Ordering::Equal {
                return order;
            }
            i += 1;
            j += 1;
        }
    }
    (a.len() - i).cmp(&(b.len() - j))
}

fn digit_run(s: &[u8], start: usize) -> (&[u8], usize) {
    let end = s[start..]
        .iter()
        .position(|c| !c.is_ascii_digit())
        .map_or(s.len(), |n| start + n);
    (&s[start..end], end)
}

fn strip_zeros(run: &[u8]) -> &[u8] {
    let first = run.iter().position(|&c| c != b'0').unwrap_or(run.len());
    &run[first..]
}

/// The slice files of `dir` in stack order, and warnings about the entries that were ignored.
pub fn slice_files(dir: &Path) -> Result<(Vec<PathBuf>, Vec<String>), IoError> {
    let mut files = Vec::new();
    let mut ignored = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(|e| IoError::io(dir, e))? {
        let entry = entry.map_err(|e| IoError::io(dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            continue;
        }
        let path = entry.path();
        let is_file = std::fs::metadata(&path)
            .map_err(|e| IoError::io(&path, e))?
            .is_file();
        if is_file && Format::from_path(&path).ok() == Some(Format::Xyz) {
            files.push((name, path));
        } else {
            ignored.push(name);
        }
    }
    files.sort_by(|a, b| natural_cmp(&a.0, &b.0));
    ignored.sort_by(|a, b| natural_cmp(a, b));
    let mut warnings = Vec::new();
    if !ignored.is_empty() {
        warnings.push(format!(
            "{}: {} entr{} that are not slice files (.xyz .txt .pts .csv) were ignored: {}",
            dir.display(),
            ignored.len(),
            if ignored.len() == 1 { "y" } else { "ies" },
            ignored.join(", ")
        ));
    }
    Ok((files.into_iter().map(|(_, p)| p).collect(), warnings))
}

/// Reads the slice stack in folder `dir`; `spacing` places 2-column slices at
/// `z = index × spacing` and is ignored (with a warning) for 3-column slices.
pub fn read_slice_stack(dir: &Path, spacing: Option<f64>) -> Result<SliceStack, IoError> {
    if let Some(s) = spacing {
        if !(s.is_finite() && s > 0.0) {
            return Err(IoError::unsupported(
                dir,
                format!("the slice spacing must be a positive number, not {s}"),
            ));
        }
    }
    let (files, mut warnings) = slice_files(dir)?;
    if files.is_empty() {
        return Err(IoError::unsupported(
            dir,
            "no slice files (.xyz .txt .pts .csv) in this folder, so it is not a slice stack",
        ));
    }
    let mut stack = SliceStack::default();
    // Column count of the first slice, and that slice.
    let mut first: Option<(usize, &Path)> = None;
    for (index, path) in files.iter().enumerate() {
        let data = std::fs::read(path).map_err(|e| IoError::io(path, e))?;
        let slice = parse_slice(path, &data)?;
        match first {
            None => first = Some((slice.columns, path)),
            Some((columns, first_path)) if (columns == 2) != (slice.columns == 2) => {
                return Err(IoError::parse(
                    path,
                    Location::Line(slice.first_line),
                    format!(
                        "{} columns, but {} has {columns}; every slice of a stack needs the \
                         same layout (x y, or x y z)",
                        slice.columns,
                        first_path.display()
                    ),
                ));
            }
            Some(_) => {}
        }
        let z = if slice.columns == 2 {
            let Some(s) = spacing else {
                return Err(IoError::parse(
                    path,
                    Location::Line(slice.first_line),
                    "2 columns (x y): a slice spacing is needed to place the slices \
                     (z = slice index × spacing; --slice-spacing on the command line)",
                ));
            };
            Some(index as f64 * s)
        } else {
            None
        };
        stack.slices.push(SliceInfo {
            path: path.clone(),
            points: slice.values.len(),
        });
        stack.points.extend(
            slice
                .values
                .iter()
                .map(|v| Point::new(v[0], v[1], z.unwrap_or(v[2]))),
        );
        warnings.extend(slice.warnings);
    }
    let (columns, _) = first.expect("at least one slice file");
    if columns > 3 {
        warnings.push(format!(
            "{}: slice files have {columns} columns; only the first 3 (x y z) are used",
            dir.display()
        ));
    }
    if columns > 2 && spacing.is_some() {
        warnings.push(format!(
            "{}: the slices hold z themselves (3 columns); the slice spacing was ignored",
            dir.display()
        ));
    }
    stack.columns = columns;
    stack.warnings = warnings;
    Ok(stack)
}

/// One parsed slice file: up to three values per point (the third is 0 for 2 columns).
struct Slice {
    values: Vec<[f64; 3]>,
    columns: usize,
    first_line: usize,
    warnings: Vec<String>,
}

/// Parses one slice file: 2 or more columns, the same on every data line.
fn parse_slice(path: &Path, data: &[u8]) -> Result<Slice, IoError> {
    let text = text::decode(path, data)?;
    let mut values = Vec::with_capacity(data.len() / 16);
    let mut warnings = Vec::new();
    let mut layout: Option<(usize, usize)> = None;
    for (line, content) in text::data_lines(text) {
        let found: Vec<&str> = tokens(content).collect();
        let numeric = found.iter().any(|t| t.parse::<f64>().is_ok());
        if let [single] = found[..] {
            if single.parse::<u64>().is_ok() {
                warnings.push(format!(
                    "{}: line {line}: single integer {single} (a point count) was skipped",
                    path.display()
                ));
                continue;
            }
        }
        if layout.is_none() && !numeric {
            warnings.push(format!(
                "{}: line {line}: column header {} was skipped",
                path.display(),
                text::preview(content)
            ));
            continue;
        }
        let n = found.len();
        match layout {
            _ if n < 2 => {
                return Err(IoError::parse(
                    path,
                    Location::Line(line),
                    format!(
                        "expected 2 (x y) or 3 (x y z) numbers, found {n} value(s): {}",
                        text::preview(content)
                    ),
                ));
            }
            None => layout = Some((n, line)),
            Some(seen) if seen.0 != n => {
                return Err(text::column_mismatch(path, line, content, n, seen));
            }
            Some(_) => {}
        }
        let mut v = [0.0; 3];
        for (slot, tok) in v.iter_mut().zip(&found) {
            *slot = text::coordinate(path, line, tok)?;
        }
        values.push(v);
    }
    let Some((columns, first_line)) = layout else {
        return Err(IoError::empty(path));
    };
    Ok(Slice {
        values,
        columns,
        first_line,
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, name: &str, text: &str) {
        std::fs::write(dir.join(name), text).unwrap();
    }

    #[test]
    fn natural_order_counts_digit_runs_as_numbers() {
        let mut names = vec![
            "slice10.xyz",
            "slice2.xyz",
            "Slice1.xyz",
            "slice02.xyz",
            "slice1b.xyz",
            "slice.xyz",
            "slice100.xyz",
        ];
        names.sort_by(|a, b| natural_cmp(a, b));
        assert_eq!(
            names,
            vec![
                "slice.xyz",
                "Slice1.xyz",
                "slice1b.xyz",
                "slice2.xyz",
                "slice02.xyz",
                "slice10.xyz",
                "slice100.xyz",
            ]
        );
        assert_eq!(natural_cmp("a", "a"), Ordering::Equal);
        assert_ne!(natural_cmp("A1", "a1"), Ordering::Equal);
        // Longer than any integer type.
        assert_eq!(
            natural_cmp("x123456789012345678901234567890", "x99"),
            Ordering::Greater
        );
    }

    #[test]
    fn natural_order_is_a_total_order() {
        let names = [
            "a2", "a02", "a10", "A2", "a", "b", "a2x", "a2.5", "", "1", "01",
        ];
        for x in names {
            for y in names {
                assert_eq!(natural_cmp(x, y), natural_cmp(y, x).reverse(), "{x} {y}");
                assert_eq!(natural_cmp(x, y) == Ordering::Equal, x == y, "{x} {y}");
                for z in names {
                    if natural_cmp(x, y).is_le() && natural_cmp(y, z).is_le() {
                        assert!(natural_cmp(x, z).is_le(), "{x} {y} {z}");
                    }
                }
            }
        }
    }

    #[test]
    fn two_column_slices_get_z_from_position_and_spacing() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "s10.xyz", "5 5\n6 6\n");
        write(dir.path(), "s2.xyz", "# slice two\n2 2\n3,3\n4;4\n");
        write(dir.path(), "s1.xyz", "x y\n1 1\n");
        write(dir.path(), "notes.md", "not a slice");
        let stack = read_slice_stack(dir.path(), Some(0.5)).unwrap();
        let z: Vec<f64> = stack.points.iter().map(|p| p.z).collect();
        assert_eq!(z, vec![0.0, 0.5, 0.5, 0.5, 1.0, 1.0]);
        assert_eq!(stack.points[4], Point::new(5.0, 5.0, 1.0));
        let counts: Vec<usize> = stack.slices.iter().map(|s| s.points).collect();
        assert_eq!(counts, vec![1, 3, 2]);
        assert_eq!(
            stack.stats(),
            SliceStats {
                slices: 3,
                min: 1,
                max: 3,
                mean: 2.0
            }
        );
        assert_eq!(stack.columns, 2);
        let all = stack.warnings.join("\n");
        assert!(all.contains("notes.md"), "{all}");
        assert!(all.contains("column header"), "{all}");
    }

    #[test]
    fn three_column_slices_keep_their_z() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "a1.txt", "0 0 7\n1 0 7\n");
        write(dir.path(), "a2.txt", "0 0 9 1\n");
        // A mix of 3 and 4 columns is fine: both hold z.
        let stack = read_slice_stack(dir.path(), Some(2.0)).unwrap();
        assert_eq!(stack.points.last().unwrap(), &Point::new(0.0, 0.0, 9.0));
        assert!(stack.warnings.iter().any(|w| w.contains("ignored")));
    }

    #[test]
    fn empty_slice_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "slice_1.xyz", "0 0 0\n1 0 0\n");
        write(dir.path(), "slice_2.xyz", "# nothing here\n");
        let err = read_slice_stack(dir.path(), None).unwrap_err();
        assert!(matches!(err, IoError::Empty { .. }), "{err}");
        assert_eq!(err.path(), dir.path().join("slice_2.xyz"));
        assert!(err.to_string().contains("slice_2.xyz"), "{err}");
    }

    #[test]
    fn malformed_slice_names_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "slice_1.xyz", "0 0 0\n1 0 0\n");
        write(dir.path(), "slice_2.xyz", "0 0 1\n1 zero 1\n");
        let err = read_slice_stack(dir.path(), None).unwrap_err();
        let text = err.to_string();
        assert!(text.contains("slice_2.xyz: line 2"), "{text}");
        assert!(text.contains("\"zero\""), "{text}");

        write(dir.path(), "slice_2.xyz", "0 0 1\n1\n2 2\n");
        let text = read_slice_stack(dir.path(), None).unwrap_err().to_string();
        assert!(text.contains("slice_2.xyz: line 3"), "{text}");
    }

    #[test]
    fn two_columns_need_a_spacing_and_layouts_may_not_mix() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "s1.xyz", "0 0\n1 0\n");
        let err = read_slice_stack(dir.path(), None).unwrap_err();
        assert!(err.to_string().contains("s1.xyz: line 1"), "{err}");
        assert!(err.to_string().contains("spacing"), "{err}");

        write(dir.path(), "s2.xyz", "0 0 1\n");
        let err = read_slice_stack(dir.path(), Some(1.0)).unwrap_err();
        assert_eq!(err.path(), dir.path().join("s2.xyz"));
        assert!(err.to_string().contains("same layout"), "{err}");

        for bad in [0.0, -1.0, f64::NAN] {
            assert!(read_slice_stack(dir.path(), Some(bad)).is_err());
        }
    }

    #[test]
    fn folder_without_slices_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        write(dir.path(), "readme.md", "hello");
        let err = read_slice_stack(dir.path(), None).unwrap_err();
        assert!(err.to_string().contains("no slice files"), "{err}");
        let missing = dir.path().join("missing");
        assert!(matches!(
            read_slice_stack(&missing, None),
            Err(IoError::Io { .. })
        ));
    }
}
