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
    io::Error::new(
        io::ErrorKind::InvalidInput,
        format!(
            "the {what} {} is {}, not a regular file: give a file's path",
            path.display(),
            kind_of(meta)
        ),
    )
}

fn nonblocking(o: &mut OpenOptions) -> &mut OpenOptions {
    #[cfg(unix)]
    {
        use std::os::unix::fs::OpenOptionsExt;
        o.custom_flags(libc::O_NONBLOCK);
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

/// Whether an existing path is a stream an output may go to: a character device
/// (`/dev/null`, a terminal, `/dev/stdout` on one) or a FIFO (a pipe, `/dev/stdout` into
/// one, a shell's `>(cmd)`).
fn is_stream(meta: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        meta.file_type().is_fifo() || meta.file_type().is_char_device()
    }
    #[cfg(not(unix))]
    {
        let _ = meta;
        false
    }
}

/// Refuses an existing `path` that no output can be written to (a folder, a block device,
/// a socket): the check before an output is created, which looks at the path without
/// opening it. A regular file, a character device and a FIFO pass ([`create`] decides on a
/// FIFO when it opens it).
pub fn check_output(path: &Path, what: &str) -> io::Result<()> {
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() && !is_stream(&meta) => Err(not_regular(path, what, &meta)),
        _ => Ok(()),
    }
}

/// Clears `O_NONBLOCK` again once a stream is open, so that writes wait for a slow reader
/// rather than fail.
fn blocking(f: &File) -> io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::fd::AsRawFd;
        let fd = f.as_raw_fd();
        // SAFETY: fcntl on a descriptor this File owns, with integer arguments only.
        let flags = unsafe { libc::fcntl(fd, libc::F_GETFL) };
        if flags < 0 || unsafe { libc::fcntl(fd, libc::F_SETFL, flags & !libc::O_NONBLOCK) } < 0 {
            return Err(io::Error::last_os_error());
        }
    }
    #[cfg(not(unix))]
    let _ = f;
    Ok(())
}

/// Creates or truncates `path` for writing: a regular file, or a stream already there to
/// take the output (a character device such as `/dev/null`, or a FIFO that a process reads,
/// such as `/dev/stdout` into a pipe). Never blocks: a FIFO that no process reads is
/// refused, not waited on.
pub fn create(path: &Path, what: &str) -> io::Result<File> {
    check_output(path, what)?;
    if let Ok(meta) = std::fs::metadata(path) {
        if is_stream(&meta) {
            let f = nonblocking(OpenOptions::new().write(true)).open(path).map_err(|e| {
                #[cfg(unix)]
                if e.raw_os_error() == Some(libc::ENXIO) {
                    return io::Error::new(
                        io::ErrorKind::InvalidInput,
                        format!(
                            "the {what} {} is a FIFO (named pipe) that no process reads: start its reader first, or give a file's path",
                            path.display()
                        ),
                    );
                }
                e
            })?;
            blocking(&f)?;
            return Ok(f);
        }
    }
    let f = nonblocking(OpenOptions::new().write(true).create(true).truncate(true)).open(path)?;
    checked(f, path, what)
}

/// Opens `path` to append to it (created if missing), a regular file only (a table that
/// is read back to resume); never blocks.
pub fn append(path: &Path, what: &str) -> io::Result<File> {
    if let Ok(meta) = std::fs::metadata(path) {
        if !meta.is_file() {
            return Err(not_regular(path, what, &meta));
        }
    }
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
        let e = create(&p, "output file").expect_err("a FIFO that nobody reads");
        assert!(e.to_string().contains("is a FIFO (named pipe) that no process reads"), "{e}");
        let e = append(&p, "results table").expect_err("a table is a file");
        assert!(
            e.to_string().contains("the results table")
                && e.to_string().contains("not a regular file"),
            "{e}"
        );
        // With a reader, the FIFO takes the output, and writes wait for it as usual.
        let copy = d.path().join("copy");
        let sink = std::fs::File::create(&copy).expect("copy");
        let mut reader =
            std::process::Command::new("cat").arg(&p).stdout(sink).spawn().expect("cat");
        let mut tries = 0;
        let mut w = loop {
            match create(&p, "output file") {
                Ok(w) => break w,
                Err(e) => {
                    tries += 1;
                    assert!(tries < 6000, "cat never opened the FIFO: {e}");
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
            }
        };
        std::io::Write::write_all(&mut w, &vec![b'x'; 1 << 20]).expect("write through the pipe");
        drop(w);
        assert!(reader.wait().expect("cat").success());
        assert_eq!(std::fs::metadata(&copy).expect("copy").len(), 1 << 20);
        let mut null =
            create(Path::new("/dev/null"), "output file").expect("/dev/null takes output");
        std::io::Write::write_all(&mut null, b"gone").expect("write");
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
        let e = append(Path::new("/dev/null"), "results table").expect_err("a device is no table");
        assert!(e.to_string().contains("a character device"), "{e}");
    }

    #[test]
    fn regular_files_read_write_and_compare() {
        let d = tempfile::tempdir().expect("tempdir");
        let a = d.path().join("a.csv");
        write(&a, "x\n1\n", "output").expect("write");
        let mut s = String::new();
        std::io::Read::read_to_string(&mut open_read(&a, "table").expect("open"), &mut s)
            .expect("read");
        assert_eq!(s, "x\n1\n");
        assert!(same_file(&a, &d.path().join(".").join("a.csv")));
        assert!(!same_file(&a, &d.path().join("b.csv")));
    }
}
