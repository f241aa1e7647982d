//! Opening a user's path without blocking: every file the master reads or writes is
//! checked to be a regular file before a byte moves, and the open itself cannot wait.
//!
//! A FIFO, a terminal or a device opened the ordinary way blocks in `open()` (a FIFO until
//! a writer comes) or is read for ever (`/dev/zero`), and a signal handler that only sets a
//! flag cannot end that wait. Here the path is opened with `O_NONBLOCK`, which returns at
//! once for any kind of file, and the open file's own metadata (not the path's, which may
//! have changed since) decides: anything but a regular file is refused with a message that
//! names the path and what it is. For a regular file `O_NONBLOCK` changes nothing.

use std::fs::{File, OpenOptions};
use std::io;
use std::path::Path;

#[cfg(unix)]
const O_NONBLOCK: i32 = 0o4000;

/// What a path is, in words, for an error message ("a FIFO (named pipe)", "a folder").
pub fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_dir() {
        "a folder"
    } else if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
}

fn not_regular(path: &Path, what: &str, meta: &std::fs::Metadata) -> io::Error {
    io::Error::new(io::ErrorKind::InvalidInput, format!("the {what} {} is {}, not a regular file: give a file's path", path.display(), kind_of(meta)))
}

fn nonblocking(o: &mut OpenOptions) -> &mut OpenOptions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(O_NONBLOCK);
    }
    o
}

fn checked(f: File, path: &Path, what: &str) -> io::Result<File> {
    let meta = f.metadata()?;
    if !meta.is_file() {
        return Err(not_regular(path, what, &meta));
    }
    Ok(f)
}

/// Opens `path` for reading, a regular file only; never blocks.
pub fn open_read(path: &Path, what: &str) -> io::Result<File> {
    let f = nonblocking(OpenOptions::new().read(true)).open(path)?;
    checked(f, path, what)
}

/// Refuses an existing `path` that is not a regular file (a FIFO, a device, a folder): the
/// check before an output is created, which looks at the path without opening it.
pub fn check_output(path: &Path, what: &str) -> io::Result<()> {
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => Err(not_regular(path, what, &meta)),
        _ => Ok(()),
    }
}

/// Creates or truncates `path` for writing, a regular file only; never blocks (an
/// existing FIFO is refused before it is opened, and the open cannot wait for a reader).
pub fn create(path: &Path, what: &str) -> io::Result<File> {
    check_output(path, what)?;
    let f = nonblocking(OpenOptions::new().write(true).create(true).truncate(true)).open(path)?;
    checked(f, path, what)
}

/// Opens `path` to append to it (created if missing), a regular file only; never blocks.
pub fn append(path: &Path, what: &str) -> io::Result<File> {
    check_output(path, what)?;
    let f = nonblocking(OpenOptions::new().create(true).append(true)).open(path)?;
    checked(f, path, what)
}

/// Writes `bytes` to `path` (created or truncated), a regular file only.
pub fn write(path: &Path, bytes: impl AsRef<[u8]>, what: &str) -> io::Result<()> {
    use std::io::Write;
    create(path, what)?.write_all(bytes.as_ref())
}

/// Whether two paths name one file (the same device and inode); false where either does
/// not exist. An output that is one of the run's inputs would be overwritten by it.
pub fn same_file(a: &Path, b: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        match (std::fs::metadata(a), std::fs::metadata(b)) {
            (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
            _ => false,
        }
    }
    #[cfg(not(unix))]
    {
        matches!((std::fs::canonicalize(a), std::fs::canonicalize(b)), (Ok(x), Ok(y)) if x == y)
    }
}

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    fn fifo(dir: &Path) -> std::path::PathBuf {
        let p = dir.join("p");
        let ok = std::process::Command::new("mkfifo").arg(&p).status().is_ok_and(|s| s.success());
        assert!(ok, "mkfifo");
        p
    }

    #[test]
    fn a_fifo_is_refused_at_once_for_reading_and_writing() {
        let d = tempfile::tempdir().expect("tempdir");
        let p = fifo(d.path());
        let e = open_read(&p, "table").expect_err("a FIFO is no table");
        assert!(e.to_string().contains("is a FIFO (named pipe), not a regular file"), "{e}");
        assert!(e.to_string().contains(&p.display().to_string()), "{e}");
        for e in [create(&p, "output file").expect_err("w"), append(&p, "output file").expect_err("a")] {
            assert!(e.to_string().contains("the output file") && e.to_string().contains("FIFO"), "{e}");
        }
        // Had any of these opens waited for the other end, this test would not return.
    }

    #[test]
    fn devices_and_folders_are_named_as_such() {
        let e = open_read(Path::new("/dev/zero"), "study file").expect_err("device");
        assert!(e.to_string().contains("a character device"), "{e}");
        let d = tempfile::tempdir().expect("tempdir");
        let e = open_read(d.path(), "system file").expect_err("folder");
        assert!(e.to_string().contains("a folder"), "{e}");
        let e = create(d.path(), "output file").expect_err("folder");
        assert!(e.to_string().contains("a folder"), "{e}");
    }

    #[test]
    fn regular_files_read_write_and_compare() {
        let d = tempfile::tempdir().expect("tempdir");
        let a = d.path().join("a.csv");
        write(&a, "x\n1\n", "output").expect("write");
        let mut s = String::new();
        std::io::Read::read_to_string(&mut open_read(&a, "table").expect("open"), &mut s).expect("read");
        assert_eq!(s, "x\n1\n");
        assert!(same_file(&a, &d.path().join(".").join("a.csv")));
        assert!(!same_file(&a, &d.path().join("b.csv")));
    }
}
