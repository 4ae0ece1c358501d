//! Memory: the budget a batch may use, the estimate of what one input needs, and the
//! measurement of what it took.
//!
//! Contract:
//! - sizes are parsed by [`parse_size`]: a number of bytes with an optional binary unit
//!   (`K`, `M`, `G`, `T`, optionally followed by `B` or `iB`, any case; `1.5G`), or a
//!   percentage of the system memory (`60%`);
//! - the system memory is the smaller of `MemTotal` in `/proc/meminfo` and the cgroup
//!   memory limit of this process (v2 `memory.max` or v1 `memory.limit_in_bytes`), so a
//!   Slurm job or container limit is respected; the default budget is 60% of it;
//! - an input's estimate is [`BASE_BYTES`] + [`BYTES_PER_POINT`] × its estimated point count
//!   (measured with starts running two at a time, as they do: reconstruction peaks at about
//!   1.8–2.9 KiB per point over a ~15 MiB process on 2k–100k point scans, 1.9 KiB at 1M, plus
//!   about 20 MiB of flip-search memos per input, within `BASE_BYTES`; with four starts 1k
//!   points peak at 37 MiB, the 2,172-point dumb-bell at 40 MiB, 100k points at 276 MiB;
//!   since stop 22 two draws side by side on 36k–83k-point scans peak at 3.1–4.5 KiB per
//!   point, the 1M sphere, one draw, at 0.9 KiB); the point count comes from the header
//!   where the format has one (PLY `element vertex`, OFF counts, binary STL triangle
//!   count), otherwise from the file size and the share of point lines in its first 64 KiB,
//!   summed over a stack's slices.
//!   Estimates never fail: an unreadable input (which will fail anyway) costs `BASE_BYTES`;
//! - peak measurement uses the process high-water mark (`VmHWM`, reset through
//!   `/proc/self/clear_refs`), so it is exact only for an input that ran alone.

use std::io::Read;
use std::path::Path;

use super::discover::{Input, InputKind};
use crate::io::Format;

/// Fixed memory reserved for any input (bytes).
pub const BASE_BYTES: u64 = 48 << 20;
/// Memory reserved per estimated input point (bytes).
pub const BYTES_PER_POINT: u64 = 4608;
/// Share of the system memory used when no budget is given.
pub const DEFAULT_SHARE: f64 = 0.6;
/// Bytes sampled from a text file to estimate its point count.
const SAMPLE: usize = 64 << 10;

/// A size that could not be parsed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum MemoryError {
    /// Not a number with a known unit.
    #[error(
        "memory size {0:?} is not a size: use bytes with an optional unit K, M, G or T \
         (powers of 1024), e.g. 16G or 512M, or a share of the system memory like 50%"
    )]
    Syntax(String),
    /// A percentage, but the system memory is unknown.
    #[error("memory size {0:?} is a percentage, but the system memory is unknown here")]
    UnknownTotal(String),
}

/// Parses `16G`, `512MiB`, `1.5t`, `1000000` or `60%` (of `total`) into bytes.
pub fn parse_size(s: &str, total: Option<u64>) -> Result<u64, MemoryError> {
    let syntax = || MemoryError::Syntax(s.to_owned());
    let t = s.trim();
    if let Some(p) = t.strip_suffix('%') {
        let share: f64 = p.trim().parse().map_err(|_| syntax())?;
        if !(share > 0.0 && share <= 100.0) {
            return Err(syntax());
        }
        let total = total.ok_or_else(|| MemoryError::UnknownTotal(s.to_owned()))?;
        return Ok((total as f64 * share / 100.0) as u64);
    }
    let split = t
        .find(|c: char| !(c.is_ascii_digit() || c == '.'))
        .unwrap_or(t.len());
    let (number, unit) = t.split_at(split);
    let value: f64 = number.parse().map_err(|_| syntax())?;
    let unit = unit.trim().to_ascii_lowercase();
    let unit = unit
        .strip_suffix("ib")
        .or_else(|| unit.strip_suffix('b'))
        .unwrap_or(&unit);
    let scale: u64 = match unit {
        "" => 1,
        "k" => 1 << 10,
        "m" => 1 << 20,
        "g" => 1 << 30,
        "t" => 1 << 40,
        _ => return Err(syntax()),
    };
    let bytes = value * scale as f64;
    if !bytes.is_finite() || bytes < 1.0 {
        return Err(syntax());
    }
    Ok(bytes as u64)
}

/// Memory available to this process: `MemTotal` capped by its cgroup limit.
pub fn system_memory() -> Option<u64> {
    let total = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|m| meminfo_total(&m));
    match (total, cgroup_limit()) {
        (Some(t), Some(c)) => Some(t.min(c)),
        (t, c) => t.or(c),
    }
}

/// The budget used without `--max-memory`: [`DEFAULT_SHARE`] of [`system_memory`], or 4 GiB
/// when that is unknown.
pub fn default_budget() -> u64 {
    system_memory().map_or(4 << 30, |m| (m as f64 * DEFAULT_SHARE) as u64)
}

/// `MemTotal` of a `/proc/meminfo` text, in bytes.
fn meminfo_total(meminfo: &str) -> Option<u64> {
    let line = meminfo.lines().find(|l| l.starts_with("MemTotal:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The memory limit of this process's cgroup, when it has one.
fn cgroup_limit() -> Option<u64> {
    let cgroups = std::fs::read_to_string("/proc/self/cgroup").ok()?;
    let mut best: Option<u64> = None;
    for line in cgroups.lines() {
        let mut parts = line.splitn(3, ':');
        let (_, controllers, path) = (parts.next()?, parts.next()?, parts.next()?);
        let path = path.trim_start_matches('/');
        let file = if controllers.is_empty() {
            format!("/sys/fs/cgroup/{path}/memory.max")
        } else if controllers.split(',').any(|c| c == "memory") {
            format!("/sys/fs/cgroup/memory/{path}/memory.limit_in_bytes")
        } else {
            continue;
        };
        let limit = std::fs::read_to_string(file)
            .ok()
            .and_then(|s| s.trim().parse::<u64>().ok())
            // v1 reports "no limit" as a huge page-rounded number.
            .filter(|&l| l < (1 << 60));
        if let Some(l) = limit {
            best = Some(best.map_or(l, |b| b.min(l)));
        }
    }
    best
}

/// The memory to reserve for an input of `points` points.
pub fn estimate_bytes(points: u64) -> u64 {
    BASE_BYTES.saturating_add(points.saturating_mul(BYTES_PER_POINT))
}

/// The estimated point count of `input` (0 when it cannot be read).
pub fn estimate_points(input: &Input) -> u64 {
    match input.kind {
        InputKind::File => file_points(&input.path).unwrap_or(0),
        InputKind::SliceStack => crate::io::slice_files(&input.path)
            .map(|(files, _)| files.iter().filter_map(|f| text_points(f, None)).sum())
            .unwrap_or(0),
    }
}

/// The estimated point count of one scan file.
fn file_points(path: &Path) -> Option<u64> {
    let format = Format::from_path(path).ok()?;
    let head = head(path)?;
    match format {
        Format::Ply => ply_vertices(&head),
        Format::Off => off_vertices(&head),
        Format::Stl => {
            let size = std::fs::metadata(path).ok()?.len();
            let binary = head.len() >= 84 && {
                let n = u32::from_le_bytes(head[80..84].try_into().ok()?);
                84 + 50 * u64::from(n) == size
            };
            if binary {
                // Three corners per triangle before welding.
                Some((size - 84) / 50 * 3)
            } else {
                text_points(path, Some(b"vertex"))
            }
        }
        Format::Obj => text_points(path, Some(b"v ")),
        Format::Xyz => text_points(path, None),
    }
}

/// The first [`SAMPLE`] bytes of `path`.
fn head(path: &Path) -> Option<Vec<u8>> {
    let mut buf = Vec::with_capacity(SAMPLE);
    std::fs::File::open(path)
        .ok()?
        .take(SAMPLE as u64)
        .read_to_end(&mut buf)
        .ok()?;
    Some(buf)
}

/// Points of a text file: the file size times the share of point lines in its first bytes
/// (lines starting with `prefix` after blanks, or every line that is not a comment).
fn text_points(path: &Path, prefix: Option<&[u8]>) -> Option<u64> {
    let size = std::fs::metadata(path).ok()?.len();
    let head = head(path)?;
    if head.is_empty() {
        return Some(0);
    }
    // Only whole lines count, unless the sample is the whole file.
    let whole = head.len() as u64 == size;
    let sample = if whole {
        &head[..]
    } else {
        &head[..head
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(head.len(), |i| i + 1)]
    };
    let points = sample
        .split(|&b| b == b'\n')
        .map(|l| l.trim_ascii_start())
        .filter(|l| match prefix {
            Some(p) => l.starts_with(p),
            None => !l.is_empty() && !l.starts_with(b"#"),
        })
        .count() as u64;
    if whole {
        return Some(points);
    }
    Some(((points as f64) * size as f64 / sample.len().max(1) as f64).ceil() as u64)
}

/// `element vertex N` of a PLY header.
fn ply_vertices(head: &[u8]) -> Option<u64> {
    let text = String::from_utf8_lossy(head);
    text.lines()
        .take_while(|l| l.trim() != "end_header")
        .find_map(|l| {
            let mut w = l.split_whitespace();
            (w.next() == Some("element") && w.next() == Some("vertex"))
                .then(|| w.next()?.parse().ok())
                .flatten()
        })
}

/// The vertex count of an OFF header (`OFF` then `nv nf ne`, or all on one line).
fn off_vertices(head: &[u8]) -> Option<u64> {
    let text = String::from_utf8_lossy(head);
    let mut words = text
        .lines()
        .map(|l| l.split('#').next().unwrap_or(""))
        .flat_map(str::split_whitespace);
    let first = words.next()?;
    let count = if first.ends_with("OFF") {
        words.next()?
    } else {
        first
    };
    count.parse().ok()
}

/// Measures peak memory; the scheduler resets it when a job starts alone.
pub trait PeakProbe: Sync {
    /// Restarts the peak from the current use; false if this is not possible.
    fn reset(&self) -> bool;
    /// The peak since the last reset, in bytes.
    fn peak(&self) -> Option<u64>;
}

/// The Linux process high-water mark (`VmHWM`, reset via `/proc/self/clear_refs`).
pub struct ProcPeak;

impl PeakProbe for ProcPeak {
    fn reset(&self) -> bool {
        std::fs::write("/proc/self/clear_refs", "5").is_ok()
    }

    fn peak(&self) -> Option<u64> {
        let status = std::fs::read_to_string("/proc/self/status").ok()?;
        let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
        let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kb * 1024)
    }
}

/// A probe that measures nothing.
pub struct NoPeak;

impl PeakProbe for NoPeak {
    fn reset(&self) -> bool {
        false
    }

    fn peak(&self) -> Option<u64> {
        None
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Point;

    #[test]
    fn sizes_with_binary_units_and_percentages() {
        let cases = [
            ("1000", 1000),
            ("4k", 4096),
            ("512M", 512 << 20),
            ("512MiB", 512 << 20),
            ("2 GB", 2 << 30),
            ("1.5g", 3 << 29),
            ("1T", 1 << 40),
        ];
        for (s, bytes) in cases {
            assert_eq!(parse_size(s, None).unwrap(), bytes, "{s}");
        }
        assert_eq!(parse_size("50%", Some(1000)).unwrap(), 500);
        assert!(matches!(
            parse_size("50%", None),
            Err(MemoryError::UnknownTotal(_))
        ));
        for bad in ["", "G", "12X", "-1G", "0", "150%", "0%", "1.2.3M"] {
            assert!(parse_size(bad, Some(1000)).is_err(), "{bad}");
        }
    }

    #[test]
    fn meminfo_and_system_memory() {
        let text = "MemTotal:       24576000 kB\nMemFree:        1000 kB\n";
        assert_eq!(meminfo_total(text), Some(24_576_000 * 1024));
        if cfg!(target_os = "linux") {
            let m = system_memory().unwrap();
            assert!(m > 64 << 20);
            assert!(default_budget() < m);
        }
    }

    #[test]
    fn point_counts_from_headers_and_samples() {
        let dir = tempfile::tempdir().unwrap();
        let input = |name: &str| Input {
            path: dir.path().join(name),
            kind: InputKind::File,
            rel: name.into(),
        };
        let points: Vec<Point> = (0..5000)
            .map(|i| Point::new(i as f64 * 0.001, (i % 17) as f64, 1.0 / (i + 1) as f64))
            .collect();
        for name in ["p.ply", "p.off", "p.xyz", "p.obj"] {
            crate::io::write_points(&dir.path().join(name), &points, None, false).unwrap();
            let n = estimate_points(&input(name));
            assert!((4900..=5300).contains(&n), "{name}: {n}");
        }
        std::fs::write(dir.path().join("small.xyz"), "# c\n1 2 3\n4 5 6\n").unwrap();
        assert_eq!(estimate_points(&input("small.xyz")), 2);
        assert_eq!(estimate_points(&input("missing.ply")), 0);
        assert_eq!(estimate_bytes(0), BASE_BYTES);
        assert_eq!(estimate_bytes(1000), BASE_BYTES + 1000 * BYTES_PER_POINT);

        let stack = dir.path().join("stack");
        std::fs::create_dir(&stack).unwrap();
        std::fs::write(stack.join("s1.xyz"), "1 2\n3 4\n").unwrap();
        std::fs::write(stack.join("s2.xyz"), "1 2\n").unwrap();
        let stack = Input {
            path: stack,
            kind: InputKind::SliceStack,
            rel: "stack".into(),
        };
        assert_eq!(estimate_points(&stack), 3);
    }

    #[test]
    fn proc_peak_resets_and_reads() {
        if !cfg!(target_os = "linux") {
            return;
        }
        let probe = ProcPeak;
        assert!(probe.peak().unwrap() > 0);
        probe.reset();
        let before = probe.peak().unwrap();
        let big = vec![1u8; 64 << 20];
        assert!(
            probe.peak().unwrap() >= before.max(64 << 20),
            "{}",
            big[12345]
        );
    }
}
