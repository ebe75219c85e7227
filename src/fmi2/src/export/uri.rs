//! Parsing of the fmuResourceLocation URI passed to fmi2Instantiate, on Linux and on Windows.
//!
//! The URI is parsed the same way on both platforms (scheme, authority, percent-encoding); only
//! the last step, bytes to a path, differs: a Linux path is the decoded bytes as they are, a
//! Windows path is the decoded text with the drive letter's leading slash dropped and `\` for
//! `/` (`file:///C:/Users/a%20b/res` is `C:\Users\a b\res`), and a host other than `localhost`
//! names a UNC share (`file://server/share/res` is `\\server\share\res`).

use std::path::PathBuf;

/// The parts of a `file:` URI: its host (empty for a local file) and its percent-decoded path.
#[derive(Debug, Clone, PartialEq, Eq)]
struct FileUri {
    /// The authority, empty when none was given or it was `localhost`.
    host: String,
    /// The path after the authority, percent-decoded, starting with `/`.
    path: Vec<u8>,
}

/// Splits a `file:` URI: accepts `file:///abs`, `file:/abs`, `file://host/abs`, percent-encoding
/// and a trailing slash. Anything else is an error whose message says what was expected.
fn parse(uri: &str) -> Result<FileUri, String> {
    let rest = uri
        .strip_prefix("file:")
        .ok_or_else(|| format!("resource location '{uri}' is not a file: URI"))?;
    let (host, path) = if let Some(after) = rest.strip_prefix("//") {
        // authority form: file://host/path
        let slash = after
            .find('/')
            .ok_or_else(|| format!("resource location '{uri}' has no path after the host"))?;
        let host = &after[..slash];
        let host = if host.eq_ignore_ascii_case("localhost") {
            ""
        } else {
            host
        };
        (host, &after[slash..])
    } else if rest.starts_with('/') {
        ("", rest)
    } else {
        return Err(format!(
            "resource location '{uri}' is not an absolute file URI"
        ));
    };
    let path = percent_decode(path).map_err(|e| format!("resource location '{uri}': {e}"))?;
    Ok(FileUri {
        host: host.to_string(),
        path,
    })
}

/// The local path of a `file:` URI on this platform (see the module documentation). The folder
/// need not exist.
pub fn resource_path(uri: &str) -> Result<PathBuf, String> {
    let parsed = parse(uri)?;
    #[cfg(windows)]
    {
        windows_path(&parsed)
            .map(PathBuf::from)
            .map_err(|e| format!("resource location '{uri}': {e}"))
    }
    #[cfg(not(windows))]
    {
        use std::os::unix::ffi::OsStringExt;
        if !parsed.host.is_empty() {
            return Err(format!(
                "resource location '{uri}' names host '{}'; only local files (no host or localhost) are supported",
                parsed.host
            ));
        }
        Ok(PathBuf::from(std::ffi::OsString::from_vec(parsed.path)))
    }
}

/// The Windows path of a parsed URI: `C:\dir` from `/C:/dir` (or `/C|/dir`), `\\host\share\dir`
/// from a host or from a path that starts with `//`, else the path with `\` separators (a path
/// from the root of the current drive, as Wine's `Z:` maps a Unix path). The path must be UTF-8
/// (Windows paths are Unicode; URIs encode them as UTF-8).
#[cfg_attr(not(windows), allow(dead_code))]
fn windows_path(uri: &FileUri) -> Result<String, String> {
    let text = std::str::from_utf8(&uri.path)
        .map_err(|_| "the decoded path is not UTF-8, which a Windows path must be".to_string())?;
    let backslashed = |s: &str| s.replace('/', "\\");
    if !uri.host.is_empty() {
        return Ok(format!("\\\\{}{}", uri.host, backslashed(text)));
    }
    if let Some(unc) = text.strip_prefix("//") {
        return Ok(format!("\\\\{}", backslashed(unc)));
    }
    let b = text.as_bytes();
    if b.len() >= 3 && b[0] == b'/' && b[1].is_ascii_alphabetic() && matches!(b[2], b':' | b'|') {
        let rest = &text[3..];
        if !(rest.is_empty() || rest.starts_with('/')) {
            return Err(format!(
                "'{text}': a drive letter must be followed by '/' or end the path"
            ));
        }
        let rest = if rest.is_empty() { "/" } else { rest };
        return Ok(format!("{}:{}", &text[1..2], backslashed(rest)));
    }
    Ok(backslashed(text))
}

/// Percent-decodes to raw bytes (Linux paths are bytes, not necessarily UTF-8).
fn percent_decode(s: &str) -> Result<Vec<u8>, String> {
    let bytes = s.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("bad percent escape at byte {i}"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepted_forms() {
        for uri in [
            "file:///tmp/my%20fmu/resources",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources/",
        ] {
            let p = resource_path(uri).unwrap();
            let want = if cfg!(windows) {
                "\\tmp\\my fmu\\resources"
            } else {
                "/tmp/my fmu/resources"
            };
            assert!(p.to_string_lossy().starts_with(want), "{uri} -> {p:?}");
        }
    }

    #[test]
    fn rejected_forms() {
        let mut cases = vec![
            ("http://x/y", "not a file: URI"),
            ("file:relative/path", "not an absolute"),
            ("file:///bad%zzescape", "bad percent escape"),
            ("file://", "no path after the host"),
        ];
        if !cfg!(windows) {
            cases.push(("file://otherhost/x", "names host 'otherhost'"));
        }
        for (uri, why) in cases {
            let e = resource_path(uri).unwrap_err();
            assert!(e.contains(why), "{uri}: {e}");
        }
    }

    fn win(uri: &str) -> Result<String, String> {
        windows_path(&parse(uri)?)
    }

    #[test]
    fn windows_paths_from_file_uris() {
        for (uri, want) in [
            ("file:///C:/Users/a%20b/res", "C:\\Users\\a b\\res"),
            ("file:///C:/Users/a%20b/res/", "C:\\Users\\a b\\res\\"),
            ("file:/d:/x", "d:\\x"),
            ("file:///C|/x", "C:\\x"),
            ("file:///C:", "C:\\"),
            ("file://localhost/C:/x", "C:\\x"),
            ("file://server/share/res", "\\\\server\\share\\res"),
            ("file:////server/share/res", "\\\\server\\share\\res"),
            ("file:///tmp/fmu/resources", "\\tmp\\fmu\\resources"),
            ("file:///C:/%E6%97%A5%E6%9C%AC/res", "C:\\日本\\res"),
        ] {
            assert_eq!(win(uri).as_deref(), Ok(want), "{uri}");
        }
        let e = win("file:///C:/%FF").unwrap_err();
        assert!(e.contains("not UTF-8"), "{e}");
        let e = win("file:///C:x").unwrap_err();
        assert!(e.contains("drive letter"), "{e}");
    }
}
