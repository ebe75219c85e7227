//! The `file:` URI of a local folder, as an importer passes `fmuResourceLocation`.

use std::path::Path;

/// `file://` URI of `path`, percent-encoding every byte but the unreserved characters and `/`.
/// On Unix the path must be absolute (`/tmp/a b` is `file:///tmp/a%20b`); on Windows it is made
/// absolute first and written with its drive letter and forward slashes (`C:\a b` is
/// `file:///C:/a%20b`, a UNC path `\\host\share\x` is `file://host/share/x`).
pub fn file_uri(path: &Path) -> String {
    #[cfg(windows)]
    {
        let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
        windows_uri(&absolute.to_string_lossy())
    }
    #[cfg(not(windows))]
    {
        encode("file://", path.as_os_str().as_encoded_bytes())
    }
}

/// `prefix` followed by `bytes`, percent-encoded but for unreserved characters and `/`.
fn encode(prefix: &str, bytes: &[u8]) -> String {
    let mut s = String::from(prefix);
    for b in bytes {
        match *b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                s.push(*b as char)
            }
            other => s.push_str(&format!("%{other:02X}")),
        }
    }
    s
}

/// The URI of an absolute Windows path: `\\?\` dropped, `\` turned into `/`, a drive letter
/// kept unencoded after `file:///`, a UNC host as the URI's authority.
#[cfg_attr(not(windows), allow(dead_code))]
fn windows_uri(path: &str) -> String {
    let path = path.strip_prefix(r"\\?\UNC\").map_or_else(
        || path.strip_prefix(r"\\?\").unwrap_or(path).to_string(),
        |unc| format!(r"\\{unc}"),
    );
    let slashed = path.replace('\\', "/");
    if let Some(unc) = slashed.strip_prefix("//") {
        return encode("file://", unc.as_bytes());
    }
    let b = slashed.as_bytes();
    if b.len() >= 2 && b[0].is_ascii_alphabetic() && b[1] == b':' {
        return encode(&format!("file:///{}:", &slashed[..1]), &b[2..]);
    }
    encode("file://", b)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[cfg(not(windows))]
    #[test]
    fn unix_uris_encode() {
        assert_eq!(file_uri(Path::new("/tmp/a b/res")), "file:///tmp/a%20b/res");
        assert_eq!(file_uri(Path::new("/x/%y")), "file:///x/%25y");
    }

    #[test]
    fn windows_uris_keep_the_drive_and_the_share() {
        assert_eq!(windows_uri(r"C:\a b\res"), "file:///C:/a%20b/res");
        assert_eq!(windows_uri(r"\\?\Z:\work\res"), "file:///Z:/work/res");
        assert_eq!(windows_uri(r"\\host\share\x"), "file://host/share/x");
        assert_eq!(windows_uri(r"\\?\UNC\host\share\x"), "file://host/share/x");
        assert_eq!(windows_uri("C:\\日本"), "file:///C:/%E6%97%A5%E6%9C%AC");
    }
}
