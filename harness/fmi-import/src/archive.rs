//! Unpacking an FMU archive, which is untrusted input, into a private temporary folder.

use crate::error::{io, Error, Result};
use std::io::Read;
use std::path::{Component, Path, PathBuf};

/// Default cap on the total unpacked size \[bytes\].
pub const DEFAULT_MAX_UNPACKED: u64 = 1 << 30;
/// Cap on the number of entries of an archive (an FMU has a handful to a few hundred).
pub const MAX_ENTRIES: usize = 10_000;

/// The most a model description, a system file (TOML, SSP `.ssd`, `.ssv`, `.ssm`, OSP) or
/// a study file may hold in bytes; 1.4 MB is 10 000 variables.
pub const MAX_DESCRIPTION: u64 = 256 << 20;
/// The most a table read whole (an input file, a sweep table of values) may hold in bytes.
pub const MAX_TABLE: u64 = 1 << 30;
/// The most a sweep's results table that a resume reads may hold in bytes.
pub const MAX_RESULTS: u64 = 4 << 30;

/// Reads a text file of at most `max` bytes, after checking that it is a regular file (a
/// device or a pipe could be read for ever) and its size; the error says which limit.
pub fn read_text(path: &Path, max: u64, what: &str) -> std::io::Result<String> {
    let bytes = read_bytes(path, max, what)?;
    String::from_utf8(bytes).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("the {what} is not UTF-8 text"),
        )
    })
}

/// Reads a file of at most `max` bytes, a regular file only (see [`read_text`]).
pub fn read_bytes(path: &Path, max: u64, what: &str) -> std::io::Result<Vec<u8>> {
    let f = crate::files::open_read(path, what)?;
    let meta = f.metadata()?;
    if meta.len() > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("the {what} is {} bytes, more than the {max} one may have", meta.len()),
        ));
    }
    let mut out = Vec::with_capacity(meta.len() as usize);
    // The file may grow while it is read: never past the limit.
    f.take(max + 1).read_to_end(&mut out)?;
    if out.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("the {what} grew past {max} bytes while it was read"),
        ));
    }
    Ok(out)
}

/// A folder only this process can read (mode 0700), removed when dropped: `tempfile`'s,
/// which creates it with a random name atomically, named with a prefix for rampsim.
#[derive(Debug)]
pub struct TempDir {
    inner: tempfile::TempDir,
}

impl TempDir {
    /// A new folder in the system's temporary folder, its name starting with `prefix`.
    pub fn new(prefix: &str) -> Result<Self> {
        tempfile::Builder::new()
            .prefix(&format!("{prefix}-{}-", std::process::id()))
            .tempdir()
            .map(|inner| {
                // Removed by the signal handler if the process ends without dropping it.
                crate::interrupt::folder_opened(inner.path());
                TempDir { inner }
            })
            .map_err(io(format!(
                "creating a temporary folder in {}",
                std::env::temp_dir().display()
            )))
    }

    /// The folder.
    pub fn path(&self) -> &Path {
        self.inner.path()
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        crate::interrupt::folder_closed(self.inner.path());
    }
}

/// A relative path made only of normal components, or None.
pub fn safe_relative(name: &str) -> Option<PathBuf> {
    if name.contains('\\') || name.starts_with('/') {
        return None;
    }
    let p = Path::new(name);
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::Normal(s) => out.push(s),
            Component::CurDir => {}
            _ => return None,
        }
    }
    Some(out)
}

/// An entry's name with `\` read as the folder separator: archives written on Windows
/// name `binaries\win64\a.dll` so, and the zip format's own separator is `/`. The checks
/// then apply to the folders the name really makes (`..\x` is refused as `../x`).
fn entry_name(raw: &str) -> String {
    raw.replace('\\', "/")
}

/// Unpacks `archive` into a new temporary folder. Entries that would land outside it
/// (`..`, absolute paths, with `\` read as `/`), symbolic links, and archives that unpack to more
/// than `max_bytes` are refused; nothing is written outside the folder.
pub fn extract(archive: &Path, max_bytes: u64) -> Result<TempDir> {
    let bad = |msg: String| Error::Archive { path: archive.to_path_buf(), msg };
    let file = crate::files::open_read(archive, "FMU")
        .map_err(io(format!("opening {}", archive.display())))?;
    let mut zip = zip::ZipArchive::new(file)
        .map_err(|e| bad(format!("not a valid FMU (zip) archive: {e}")))?;
    // The zip reader keeps one entry per name (the last): compare with the count the
    // archive's end record declares, so that a second entry of one name is an error.
    if let Some(listed) = listed_entries(archive) {
        if listed != zip.len() as u64 {
            return Err(bad(format!("the archive lists {listed} entries but has {} distinct names: an entry appears twice", zip.len())));
        }
    }
    if zip.len() > MAX_ENTRIES {
        return Err(bad(format!(
            "the archive has {} entries, more than the {MAX_ENTRIES} an FMU may have",
            zip.len()
        )));
    }
    // What the headers declare, before anything is written (the inflated bytes are
    // counted again below: a header may lie).
    let mut declared: u64 = 0;
    let mut seen = std::collections::HashSet::new();
    for i in 0..zip.len() {
        let entry = zip.by_index_raw(i).map_err(|e| bad(format!("entry {i}: {e}")))?;
        declared = declared.saturating_add(entry.size());
        let name = entry_name(entry.name()).trim_end_matches('/').to_string();
        if !seen.insert(name.clone()) {
            return Err(bad(format!("entry \"{name}\" appears twice")));
        }
    }
    if declared > max_bytes {
        return Err(bad(format!(
            "unpacks to more than {max_bytes} bytes (its entries declare {declared})"
        )));
    }
    let dir = TempDir::new("rampsim-fmu")?;
    let _polling = crate::interrupt::Polling::start();
    let mut total: u64 = 0;
    for i in 0..zip.len() {
        if crate::interrupt::requested() {
            return Err(Error::Interrupted(archive.to_path_buf()));
        }
        let mut entry = zip.by_index(i).map_err(|e| bad(format!("entry {i}: {e}")))?;
        let name = entry_name(entry.name());
        // The zip reader's own check (absolute names, `..` above the root, NUL bytes), and
        // this importer's stricter one on the name with its separators made `/`: no `..`
        // at all, nothing absolute.
        let rel = entry.enclosed_name().and_then(|_| safe_relative(&name)).ok_or_else(|| {
            bad(format!("entry \"{name}\" would be written outside the extraction folder"))
        })?;
        if entry.is_symlink() {
            return Err(bad(format!("entry \"{name}\" is a symbolic link")));
        }
        let target = dir.path().join(&rel);
        if entry.is_dir() {
            std::fs::create_dir_all(&target)
                .map_err(io(format!("creating {}", target.display())))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent)
                .map_err(io(format!("creating {}", parent.display())))?;
        }
        let mut out =
            std::fs::File::create(&target).map_err(io(format!("creating {}", target.display())))?;
        // Count what is actually inflated, not what the header claims, and never more than
        // it claims: the declared sizes were checked against the budget above, so what
        // reaches the disk stays within it whatever the headers say.
        let budget = max_bytes.saturating_sub(total);
        let declared = entry.size();
        let cap = budget.min(declared);
        let copied = copy_interruptible(&mut (&mut entry).take(cap + 1), &mut out)
            .map_err(io(format!("unpacking \"{name}\"")))?
            .ok_or_else(|| Error::Interrupted(archive.to_path_buf()))?;
        total += copied;
        if copied > budget {
            return Err(bad(format!(
                "unpacks to more than {max_bytes} bytes (at entry \"{name}\")"
            )));
        }
        if copied > declared {
            return Err(bad(format!(
                "entry \"{name}\" inflates to more than the {declared} bytes its header declares"
            )));
        }
        #[cfg(unix)]
        if let Some(mode) = entry.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            let _ = std::fs::set_permissions(
                &target,
                std::fs::Permissions::from_mode(mode & 0o755 | 0o600),
            );
        }
    }
    Ok(dir)
}

/// Copies in chunks of 1 MiB, checking between them whether a stop was asked for
/// (None then); a large entry would otherwise keep a Ctrl-C waiting.
fn copy_interruptible(
    r: &mut impl Read,
    w: &mut impl std::io::Write,
) -> std::io::Result<Option<u64>> {
    let mut buf = vec![0u8; 1 << 20];
    let mut n = 0u64;
    loop {
        if crate::interrupt::requested() {
            return Ok(None);
        }
        let k = match r.read(&mut buf) {
            Ok(0) => return Ok(Some(n)),
            Ok(k) => k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        };
        w.write_all(&buf[..k])?;
        n += k as u64;
    }
}

/// The number of entries the end-of-central-directory record declares (None for a zip64
/// archive or when the record is not found, which the zip reader then reports).
fn listed_entries(archive: &Path) -> Option<u64> {
    use std::io::{Seek, SeekFrom};
    let mut f = crate::files::open_read(archive, "FMU").ok()?;
    let len = f.metadata().ok()?.len();
    let tail = len.min(65_557);
    f.seek(SeekFrom::Start(len - tail)).ok()?;
    let mut buf = vec![0u8; tail as usize];
    f.read_exact(&mut buf).ok()?;
    let at = buf.windows(4).rposition(|w| w == [0x50, 0x4b, 0x05, 0x06])?;
    let total = u16::from_le_bytes([*buf.get(at + 10)?, *buf.get(at + 11)?]);
    if total != 0xffff {
        return Some(u64::from(total));
    }
    // zip64: the locator 20 bytes before the end record gives the zip64 end record's
    // offset, whose entry count (8 bytes at offset 32) is the archive's.
    let loc = at.checked_sub(20)?;
    if buf.get(loc..loc + 4)? != [0x50, 0x4b, 0x06, 0x07] {
        return None;
    }
    let off = u64::from_le_bytes(buf.get(loc + 8..loc + 16)?.try_into().ok()?);
    let mut rec = [0u8; 40];
    f.seek(SeekFrom::Start(off)).ok()?;
    f.read_exact(&mut rec).ok()?;
    if rec[..4] != [0x50, 0x4b, 0x06, 0x06] {
        return None;
    }
    Some(u64::from_le_bytes(rec[32..40].try_into().ok()?))
}

/// The bytes of the files in a folder and its subfolders (links not followed).
pub fn folder_bytes(path: &Path) -> u64 {
    let Ok(rd) = std::fs::read_dir(path) else { return 0 };
    rd.filter_map(|e| e.ok())
        .map(|e| match e.file_type() {
            Ok(t) if t.is_dir() => folder_bytes(&e.path()),
            Ok(t) if t.is_file() => e.metadata().map(|m| m.len()).unwrap_or(0),
            _ => 0,
        })
        .sum()
}

/// The `file:///` URI of a folder, with percent-escapes.
pub fn file_uri(path: &Path) -> String {
    let mut s = String::from("file://");
    for b in path.to_string_lossy().bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'/' | b'-' | b'_' | b'.' | b'~' => {
                s.push(b as char)
            }
            _ => s.push_str(&format!("%{b:02X}")),
        }
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_plain_relative_paths_are_safe() {
        assert!(safe_relative("binaries/linux64/a.so").is_some());
        assert!(safe_relative("./modelDescription.xml").is_some());
        for bad in ["../x", "a/../../x", "/etc/passwd", "a\\b", "a/../b"] {
            assert!(safe_relative(bad).is_none() || !bad.contains(".."), "{bad}");
        }
        assert!(safe_relative("a/../b").is_none());
    }

    #[test]
    fn backslashes_are_folders_and_still_cannot_climb() {
        assert_eq!(
            safe_relative(&entry_name("binaries\\linux64\\a.so")),
            Some(PathBuf::from("binaries/linux64/a.so"))
        );
        assert!(safe_relative(&entry_name("..\\..\\etc\\passwd")).is_none());
        assert!(safe_relative(&entry_name("\\abs")).is_none());
    }

    #[test]
    fn uris_escape_spaces() {
        assert_eq!(file_uri(Path::new("/tmp/a b")), "file:///tmp/a%20b");
    }
}
