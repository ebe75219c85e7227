//! The documentation's own consistency, read from the source tree (no FMU involved):
//!
//! - every relative markdown link `[text](path)` or `[text](path#anchor)` (images too) of the
//!   top-level `README.md` and of every `README.md` under `src/`, `packaging/`, `tests/` and
//!   `modelDescription/` resolves to an existing file or directory, relative to the README that
//!   holds it (links to `http://`, `https://`, `mailto:` and same-page anchors `#...` are not
//!   checked; links inside code are no links);
//! - no file under `src/`, `packaging/`, `tests/`, `modelDescription/`, nor `README.md` or
//!   `build.rs`, refers to a tracker item by number: a comment states what the code is, not
//!   which ticket asked for it. The generated and recorded data are not read:
//!   `packaging/study/results-full`, `tests/fuzz/corpus`, `target` directories, hidden
//!   directories (virtual environments) and `__pycache__`.

use std::fs;
use std::path::{Path, PathBuf};

/// The workspace root (the root crate's manifest directory).
fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Directory names never walked: build output, virtual environments and other hidden
/// directories, Python's byte code.
fn skipped_dir_name(name: &str) -> bool {
    name == "target" || name == "__pycache__" || name.starts_with('.')
}

/// Every file under `dir` (sorted, recursively), except in skipped directories and in the
/// directories `excluded` (paths relative to the root). Symbolic links are not followed.
fn files_under(dir: &Path, excluded: &[&str], out: &mut Vec<PathBuf>) {
    let root = root();
    if excluded.iter().any(|e| dir == root.join(e)) {
        return;
    }
    let mut entries: Vec<_> = match fs::read_dir(dir) {
        Ok(read) => read.filter_map(Result::ok).collect(),
        Err(e) => panic!("cannot read directory {}: {e}", dir.display()),
    };
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let path = entry.path();
        let Ok(kind) = entry.file_type() else {
            continue;
        };
        if kind.is_dir() {
            let name = entry.file_name();
            if !skipped_dir_name(&name.to_string_lossy()) {
                files_under(&path, excluded, out);
            }
        } else if kind.is_file() {
            out.push(path);
        }
    }
}

/// The path of `path` relative to the root, for messages.
fn shown(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// The READMEs whose links are checked.
fn readmes() -> Vec<PathBuf> {
    let root = root();
    let mut files = Vec::new();
    for dir in ["src", "packaging", "tests", "modelDescription"] {
        files_under(&root.join(dir), &[], &mut files);
    }
    let mut readmes = vec![root.join("README.md")];
    readmes.extend(
        files
            .into_iter()
            .filter(|p| p.file_name().is_some_and(|n| n == "README.md")),
    );
    readmes
}

/// `line` without its inline code spans (`` `...` ``, also with longer backtick runs), so that
/// a link quoted as code is not taken for a link; the text around a span is kept.
fn without_code_spans(line: &str) -> String {
    let mut out = String::new();
    let mut rest = line;
    while let Some(start) = rest.find('`') {
        out.push_str(&rest[..start]);
        let run = rest[start..].bytes().take_while(|&b| b == b'`').count();
        let fence = &rest[start..start + run];
        let after = &rest[start + run..];
        match after.find(fence) {
            Some(end) => rest = &after[end + run..],
            None => {
                // An unclosed run is literal text.
                out.push_str(fence);
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The targets of the inline links `[text](target)` of one line of markdown (code spans
/// removed first). A target is taken up to its closing parenthesis, without an optional title
/// (`[t](path "title")`) and without angle brackets (`[t](<path>)`).
fn link_targets(line: &str) -> Vec<String> {
    let text = without_code_spans(line);
    let mut targets = Vec::new();
    let mut rest = text.as_str();
    while let Some(pos) = rest.find("](") {
        let after = &rest[pos + 2..];
        let Some(end) = after.find(')') else {
            break;
        };
        let raw = after[..end].trim();
        let raw = raw.split_whitespace().next().unwrap_or("");
        let raw = raw.trim_start_matches('<').trim_end_matches('>');
        targets.push(raw.to_string());
        rest = &after[end + 1..];
    }
    targets
}

/// Whether a link target is checked against the file system: relative paths only.
fn is_relative_link(target: &str) -> bool {
    !(target.is_empty()
        || target.starts_with('#')
        || target.starts_with("http://")
        || target.starts_with("https://")
        || target.starts_with("mailto:"))
}

/// Every relative link of the READMEs resolves from the README that holds it.
#[test]
fn readme_links_resolve() {
    let readmes = readmes();
    assert!(
        readmes.len() > 1,
        "found no README below the top-level one: {readmes:?}"
    );
    let mut broken = Vec::new();
    let mut checked = 0;
    for readme in &readmes {
        let text = fs::read_to_string(readme)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", readme.display()));
        let dir = readme.parent().expect("a README has a directory");
        let mut in_fence = false;
        for (index, line) in text.lines().enumerate() {
            if line.trim_start().starts_with("```") {
                in_fence = !in_fence;
                continue;
            }
            if in_fence {
                continue;
            }
            for target in link_targets(line) {
                if !is_relative_link(&target) {
                    continue;
                }
                checked += 1;
                let path = target.split('#').next().unwrap_or("");
                if !dir.join(path).exists() {
                    broken.push(format!(
                        "{}:{}: link ({target}) does not resolve: {} does not exist",
                        shown(readme),
                        index + 1,
                        shown(&dir.join(path)),
                    ));
                }
            }
        }
    }
    assert!(checked > 0, "no relative link found in {readmes:?}");
    assert!(
        broken.is_empty(),
        "{} broken link(s):\n{}",
        broken.len(),
        broken.join("\n")
    );
}

/// The word a tracker reference starts with, built from two halves so that this file does
/// not match its own scan.
fn reference_word() -> Vec<u8> {
    [&b"iss"[..], &b"ue"[..]].concat()
}

/// The byte offsets in `text` where the word of [`reference_word`] (any case) is followed by
/// an ASCII digit, directly or after a space, a `#` or both (` #`).
fn reference_offsets(text: &[u8]) -> Vec<usize> {
    let word = reference_word();
    let mut found = Vec::new();
    for start in 0..text.len() {
        let Some(candidate) = text.get(start..start + word.len()) else {
            break;
        };
        if !candidate.eq_ignore_ascii_case(&word) {
            continue;
        }
        let mut next = start + word.len();
        if text.get(next) == Some(&b' ') {
            next += 1;
        }
        if text.get(next) == Some(&b'#') {
            next += 1;
        }
        if text.get(next).is_some_and(u8::is_ascii_digit) {
            found.push(start);
        }
    }
    found
}

/// The matcher itself: what it finds and what it leaves alone.
#[test]
fn reference_matcher_finds_numbered_references_only() {
    let word = String::from_utf8(reference_word()).unwrap();
    let upper = word.to_ascii_uppercase();
    let capital = format!("{}{}", &upper[..1], &word[1..]);
    for hit in [
        format!("see {word} 13, item 2"),
        format!("({capital} 4)"),
        format!("{upper}#7"),
        format!("{word} #7"),
        format!("{word}12"),
    ] {
        assert_eq!(reference_offsets(hit.as_bytes()).len(), 1, "{hit:?}");
    }
    for miss in [
        format!("an {word} with the road"),
        format!("{word}s/12"),
        format!("{word}: 3"),
        "tissue".to_string(),
    ] {
        assert!(reference_offsets(miss.as_bytes()).is_empty(), "{miss:?}");
    }
}

/// No source, script or document names a tracker item by number.
#[test]
fn no_file_refers_to_a_numbered_tracker_item() {
    let root = root();
    let mut files = vec![root.join("README.md"), root.join("build.rs")];
    let excluded = ["packaging/study/results-full", "tests/fuzz/corpus"];
    for dir in ["src", "packaging", "tests", "modelDescription"] {
        files_under(&root.join(dir), &excluded, &mut files);
    }
    assert!(files.len() > 10, "found too few files: {files:?}");
    let mut found = Vec::new();
    for file in &files {
        let bytes =
            fs::read(file).unwrap_or_else(|e| panic!("cannot read {}: {e}", file.display()));
        for offset in reference_offsets(&bytes) {
            let line_start = bytes[..offset]
                .iter()
                .rposition(|&b| b == b'\n')
                .map_or(0, |p| p + 1);
            let line_end = bytes[offset..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |p| offset + p);
            let line = bytes[..offset].iter().filter(|&&b| b == b'\n').count() + 1;
            found.push(format!(
                "{}:{line}: {}",
                shown(file),
                String::from_utf8_lossy(&bytes[line_start..line_end]).trim()
            ));
        }
    }
    assert!(
        found.is_empty(),
        "{} line(s) name a tracker item by number; say what the code is instead:\n{}",
        found.len(),
        found.join("\n")
    );
}
