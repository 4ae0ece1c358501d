//! Atomic file replacement: output goes to a temporary file beside the destination, which is
//! renamed over the destination only once everything has been written and synced.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use super::error::IoError;

/// Buffer size of the writer handed to format writers.
const BUFFER: usize = 1 << 20;

/// Runs `write` against a buffered temporary file in the directory of `path`, then moves the
/// result to `path`. On any error the destination is left as it was and the temporary file is
/// removed. The one way carcase replaces a file; `io_error` turns the OS errors into the
/// caller's error type.
pub fn write_atomically<T, E>(
    path: &Path,
    write: impl FnOnce(&mut BufWriter<&File>) -> Result<T, E>,
    io_error: impl Fn(io::Error) -> E,
) -> Result<T, E> {
    let dir = match path.parent() {
        Some(dir) if !dir.as_os_str().is_empty() => dir,
        _ => Path::new("."),
    };
    let temp = temp_builder().tempfile_in(dir).map_err(|e| {
        let message = match e.kind() {
            io::ErrorKind::NotFound => format!("the directory {} does not exist", dir.display()),
            kind => format!("cannot create a file in {}: {kind}", dir.display()),
        };
        io_error(io::Error::new(e.kind(), message))
    })?;
    let value = {
        let mut out = BufWriter::with_capacity(BUFFER, temp.as_file());
        let value = write(&mut out)?;
        out.flush().map_err(&io_error)?;
        value
    };
    temp.as_file().sync_all().map_err(&io_error)?;
    temp.persist(path).map_err(|e| io_error(e.error))?;
    Ok(value)
}

/// Replaces `path` by `bytes`, atomically.
pub fn write_bytes_atomically(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomically(path, |out| out.write_all(bytes), |e| e)
}

/// [`write_atomically`] for the format writers, whose errors name the file.
pub(crate) fn write_atomic<F>(path: &Path, write: F) -> Result<(), IoError>
where
    F: FnOnce(&mut BufWriter<&File>) -> Result<(), IoError>,
{
    write_atomically(path, write, |e| IoError::io(path, e))
}

/// Temporary files are hidden, recognisable, and created with the permissions an ordinary new
/// file would get (the process umask still applies), not the private mode of `tempfile`.
fn temp_builder() -> tempfile::Builder<'static, 'static> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(".carcase-").suffix(".tmp");
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    builder
}

/// Writes `bytes`, naming `path` in the error.
pub(crate) fn put(out: &mut impl Write, path: &Path, bytes: &[u8]) -> Result<(), IoError> {
    out.write_all(bytes).map_err(|e| IoError::io(path, e))
}

/// Maps a formatting write error to an error naming `path`.
pub(crate) fn at(path: &Path) -> impl Fn(io::Error) -> IoError + '_ {
    move |e| IoError::io(path, e)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::error::Location;

    fn entries(dir: &Path) -> Vec<String> {
        let mut names: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn success_leaves_only_the_destination() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_atomic(&path, |w| put(w, &path, b"hello")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"hello");
        assert_eq!(entries(dir.path()), vec!["out.txt"]);
    }

    #[cfg(unix)]
    #[test]
    fn result_has_the_permissions_of_an_ordinary_new_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_atomic(&path, |w| put(w, &path, b"x")).unwrap();
        let plain = dir.path().join("plain.txt");
        File::create(&plain).unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&plain));
    }

    #[test]
    fn failing_writer_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        let err = write_atomic(&path, |w| {
            put(w, &path, &[7u8; 3 * BUFFER])?;
            Err(IoError::parse(&path, Location::Line(1), "boom"))
        })
        .unwrap_err();
        assert!(matches!(err, IoError::Parse { .. }));
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn failing_writer_keeps_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        std::fs::write(&path, b"old").unwrap();
        let result = write_atomic(&path, |_| Err(IoError::empty(&path)));
        assert!(result.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        assert_eq!(entries(dir.path()), vec!["out.txt"]);
    }

    #[test]
    fn missing_directory_is_an_io_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("missing").join("out.txt");
        let err = write_atomic(&path, |w| put(w, &path, b"x")).unwrap_err();
        assert!(matches!(err, IoError::Io { .. }));
        assert!(err.to_string().contains("out.txt"), "{err}");
        assert!(err.to_string().ends_with("missing does not exist"), "{err}");
        assert!(entries(dir.path()).is_empty());
    }
}
