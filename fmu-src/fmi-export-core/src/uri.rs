//! `fmi2Instantiate`'s resource location: a `file:` URI to a folder.

use std::path::PathBuf;

fn percent_decode(s: &str) -> Result<String, String> {
    let b = s.as_bytes();
    let mut out = Vec::with_capacity(b.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'%' {
            let hex = s
                .get(i + 1..i + 3)
                .ok_or_else(|| format!("truncated percent-escape in \"{s}\""))?;
            let v = u8::from_str_radix(hex, 16)
                .map_err(|_| format!("bad percent-escape %{hex} in \"{s}\""))?;
            out.push(v);
            i += 3;
        } else {
            out.push(b[i]);
            i += 1;
        }
    }
    String::from_utf8(out).map_err(|_| format!("\"{s}\" does not decode to UTF-8"))
}

/// Accepts `file:/p`, `file://localhost/p`, `file:///p` (and, leniently, `file://p`),
/// with percent-escapes, and returns the local path.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let rest = uri.strip_prefix("file:").ok_or_else(|| format!("\"{uri}\" is not a file: URI"))?;
    let rest = rest.strip_prefix("//localhost").unwrap_or(rest);
    let trimmed = rest.trim_start_matches('/');
    if trimmed.is_empty() && rest.is_empty() {
        return Err(format!("\"{uri}\" names no path"));
    }
    Ok(PathBuf::from(format!("/{}", percent_decode(trimmed)?)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_file_uri_forms_give_the_same_path() {
        for u in [
            "file:/tmp/a%20b/res",
            "file://tmp/a%20b/res",
            "file:///tmp/a%20b/res",
            "file://localhost/tmp/a%20b/res",
        ] {
            assert_eq!(resource_path(u).unwrap(), PathBuf::from("/tmp/a b/res"), "{u}");
        }
    }

    #[test]
    fn non_file_uris_and_bad_escapes_are_refused() {
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("file:///tmp/%zz").is_err());
        assert!(resource_path("file:///tmp/%2").is_err());
    }
}
