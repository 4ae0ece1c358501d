//! Running one method in a child process under a time limit, so that a crash, an abort or a
//! run that never ends becomes a result instead of taking the suite down.
//!
//! Contract: [`run_limited`] always returns (it never panics on child failure); a child
//! still running at the limit is killed and reaped. Peak memory is the largest `VmHWM` seen
//! while polling `/proc/PID/status` (Linux; `None` elsewhere), so it can miss a spike in
//! the last poll interval.

use std::path::Path;
use std::process::{Command, ExitStatus, Stdio};
use std::time::{Duration, Instant};

/// How a child process ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exit {
    /// It exited with code 0.
    Success,
    /// It exited with this non-zero code.
    Code(i32),
    /// A signal ended it (abort, segfault, the OOM killer).
    Signal(i32),
    /// It ran past the limit and was killed.
    TimedOut,
    /// It could not be started.
    NotStarted,
}

/// The outcome of a limited child run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// How it ended.
    pub exit: Exit,
    /// Wall-clock seconds from spawn to exit (or kill).
    pub seconds: f64,
    /// Largest resident set size seen, bytes.
    pub peak_memory_bytes: Option<u64>,
    /// The spawn error, when the child could not be started.
    pub spawn_error: Option<String>,
}

/// Runs `cmd` with stdout discarded and stderr written to `log`, killing it after
/// `timeout` seconds.
pub fn run_limited(mut cmd: Command, log: &Path, timeout: f64) -> Outcome {
    let start = Instant::now();
    let not_started = |e: String| Outcome {
        exit: Exit::NotStarted,
        seconds: 0.0,
        peak_memory_bytes: None,
        spawn_error: Some(e),
    };
    let stderr = match std::fs::File::create(log) {
        Ok(f) => f,
        Err(e) => return not_started(format!("creating {}: {e}", log.display())),
    };
    cmd.stdin(Stdio::null())
        .stdout(Stdio::null())
        .stderr(Stdio::from(stderr));
    let mut child = match cmd.spawn() {
        Ok(c) => c,
        Err(e) => return not_started(format!("starting {:?}: {e}", cmd.get_program())),
    };
    let limit = Duration::from_secs_f64(timeout);
    let mut peak = None;
    let mut poll = Duration::from_millis(2);
    let status = loop {
        if let Some(m) = resident_peak(child.id()) {
            peak = Some(peak.map_or(m, |p: u64| p.max(m)));
        }
        let exited = child.try_wait();
        // A run not seen to end within its limit is a timeout, also when it ended between two
        // polls after the limit (a 1 ms limit on a loaded machine).
        let late = start.elapsed() >= limit;
        match exited {
            Ok(Some(status)) if !late => break Some(status),
            Ok(None) | Ok(Some(_)) => {}
            Err(_) => break None,
        }
        if late {
            let _ = child.kill();
            let _ = child.wait();
            return Outcome {
                exit: Exit::TimedOut,
                seconds: start.elapsed().as_secs_f64(),
                peak_memory_bytes: peak,
                spawn_error: None,
            };
        }
        std::thread::sleep(poll.min(limit.saturating_sub(start.elapsed())));
        poll = (poll * 2).min(Duration::from_millis(50));
    };
    Outcome {
        exit: status.map_or(Exit::Signal(0), classify),
        seconds: start.elapsed().as_secs_f64(),
        peak_memory_bytes: peak,
        spawn_error: None,
    }
}

fn classify(status: ExitStatus) -> Exit {
    if status.success() {
        return Exit::Success;
    }
    if let Some(code) = status.code() {
        return Exit::Code(code);
    }
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(sig) = status.signal() {
            return Exit::Signal(sig);
        }
    }
    Exit::Signal(0)
}

fn resident_peak(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// The most telling line of a child's stderr: the last line starting with `error:`, else
/// the last non-empty line (a panic message, an abort from C++), trimmed to 300 characters.
pub fn last_error(log: &Path) -> String {
    let text = std::fs::read_to_string(log).unwrap_or_default();
    let line = text
        .lines()
        .rev()
        .find(|l| l.starts_with("error:"))
        .or_else(|| text.lines().rev().find(|l| !l.trim().is_empty()))
        .unwrap_or("");
    let line = line.trim_start_matches("error:").trim();
    line.chars().take(300).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sleeper_is_killed_at_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let mut cmd = Command::new("sleep");
        cmd.arg("5");
        let o = run_limited(cmd, &dir.path().join("log"), 0.2);
        assert_eq!(o.exit, Exit::TimedOut);
        assert!(o.seconds < 2.0, "{o:?}");
    }

    #[test]
    fn exit_codes_and_stderr() {
        let dir = tempfile::tempdir().unwrap();
        let log = dir.path().join("log");
        let mut cmd = Command::new("sh");
        cmd.args(["-c", "echo noise >&2; echo 'error: it broke' >&2; exit 3"]);
        let o = run_limited(cmd, &log, 10.0);
        assert_eq!(o.exit, Exit::Code(3));
        assert_eq!(last_error(&log), "it broke");
        let o = run_limited(Command::new("/nonexistent/x"), &log, 1.0);
        assert_eq!(o.exit, Exit::NotStarted);
    }
}
