//! The repository tells the truth about itself: every path of the repository
//! that the code and the docs cite (`docs/…`, `src/…`, `core/…`, `tests/…`,
//! `contrib/…`, `reproduction/…`, `.ci/…`, and relative Markdown links)
//! exists; nothing but the tests points at `../shared`; every ignored test
//! says why; README.md stays the front door (at most 150 lines) and shows the
//! test command `.ci/run` runs.

use std::path::{Path, PathBuf};

mod common;
use common::{read, repo};

/// The folders of the repository a citation can start with.
const ROOTS: [&str; 7] = [
    "docs/",
    "src/",
    "core/",
    "tests/",
    "contrib/",
    "reproduction/",
    ".ci/",
];

/// Folders not read: build output, and data that is not prose or code.
const SKIP: [&str; 6] = [
    "target",
    ".git",
    "tests/data",
    "tests/fuzz-corpus",
    "reproduction/figures",
    "docs/figures",
];

/// The text files of the repository that can cite a path, relative to its root.
fn files() -> Vec<PathBuf> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(root.join(dir)).unwrap() {
            let entry = entry.unwrap();
            let rel = dir.join(entry.file_name());
            let name = rel.to_string_lossy().into_owned();
            if SKIP.iter().any(|s| name == *s) {
                continue;
            }
            if entry.file_type().unwrap().is_dir() {
                walk(root, &rel, out);
            } else if cites(&rel) {
                out.push(rel);
            }
        }
    }
    let mut out = Vec::new();
    walk(&repo(""), Path::new(""), &mut out);
    out.sort();
    out
}

/// Whether a file is code, a script or prose (not a snapshot or data).
fn cites(rel: &Path) -> bool {
    let ext = rel.extension().and_then(|e| e.to_str()).unwrap_or("");
    let in_scripts = rel.starts_with(".ci") || rel.starts_with("contrib");
    matches!(ext, "rs" | "md" | "toml" | "sh" | "sbatch") || (in_scripts && ext.is_empty())
}

/// Whether `c` can be part of a cited path.
fn path_char(c: char) -> bool {
    c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/')
}

/// The repository paths cited in `text`: a root of [`ROOTS`] not preceded by
/// a path character, up to the first character that cannot be in a path
/// (so `docs/model.md §3` cites `docs/model.md` and `tests/data/{name}.csv`
/// cites `tests/data/`); trailing dots are sentence ends.
fn cited(text: &str) -> Vec<String> {
    let mut out: Vec<(usize, String)> = Vec::new();
    for root in ROOTS {
        for (at, _) in text.match_indices(root) {
            if text[..at].chars().next_back().is_some_and(path_char) {
                continue;
            }
            let path: String = text[at..].chars().take_while(|&c| path_char(c)).collect();
            out.push((at, path.trim_end_matches('.').to_string()));
        }
    }
    out.sort();
    out.into_iter().map(|(_, path)| path).collect()
}

/// The targets of relative Markdown links `[text](target)` in `text`.
fn links(text: &str) -> Vec<String> {
    text.match_indices("](")
        .filter_map(|(at, _)| {
            let rest = &text[at + 2..];
            let target = &rest[..rest.find(')')?];
            let target = target.split('#').next().unwrap_or("");
            let external = target.contains("://") || target.starts_with("mailto:");
            (!external && !target.is_empty()).then(|| target.to_string())
        })
        .collect()
}

#[test]
fn every_cited_path_exists() {
    let root = repo("");
    let mut missing = Vec::new();
    let files = files();
    assert!(files.len() > 100, "only {} files found", files.len());
    for file in &files {
        let text = read(root.join(file));
        // A path inside the core may be cited relative to the core's folder.
        let package = if file.starts_with("core") { "core" } else { "" };
        for path in cited(&text) {
            if !root.join(&path).exists() && !root.join(package).join(&path).exists() {
                missing.push(format!("{}: {path}", file.display()));
            }
        }
        if file.extension().is_some_and(|e| e == "md") {
            let dir = file.parent().unwrap_or(Path::new(""));
            for target in links(&text) {
                if !root.join(dir).join(&target).exists() {
                    missing.push(format!("{}: link ({target})", file.display()));
                }
            }
        }
    }
    assert!(
        missing.is_empty(),
        "cited but missing:\n{}",
        missing.join("\n")
    );
}

#[test]
fn the_citation_scanner_finds_what_it_must() {
    assert_eq!(
        cited("see docs/model.md §3, `core/src/fe/`. And tests/data/{name}.csv."),
        ["docs/model.md", "core/src/fe/", "tests/data/"]
    );
    assert!(cited("gearscope-core/src/lib.rs target/docs/x").is_empty());
    assert_eq!(
        links("[a](cli.md#x) [b](https://x.org/a.md) [c](../README.md)"),
        ["cli.md", "../README.md"]
    );
}

#[test]
fn only_the_tests_point_at_the_shared_folder() {
    let offending: Vec<String> = files()
        .into_iter()
        .filter(|f| !f.starts_with("tests"))
        .filter(|f| {
            let text = read(repo(f));
            text.contains("../shared") || text.contains("/work/shared")
        })
        .map(|f| f.display().to_string())
        .collect();
    assert!(offending.is_empty(), "point at ../shared: {offending:?}");
}

#[test]
fn every_ignored_test_says_why() {
    for file in files()
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "rs"))
    {
        let text = read(repo(file));
        for (n, line) in text.lines().enumerate() {
            let bare = line.trim() == "#[ignore]";
            assert!(
                !bare,
                "{}:{}: #[ignore] without a reason",
                file.display(),
                n + 1
            );
        }
    }
}

#[test]
fn readme_is_the_front_door_and_names_the_ci_test_command() {
    let readme = read(repo("README.md"));
    let lines = readme.lines().count();
    assert!(lines <= 150, "README.md has {lines} lines (at most 150)");
    for command in [
        "cargo run --release",
        "cargo test --release",
        "cargo install --path .",
    ] {
        assert!(
            readme.contains(command),
            "README.md does not show `{command}`"
        );
    }
    let ci = read(repo(".ci/run"));
    // `.ci/run`'s test commands, without their redirections and pipes.
    let commands: Vec<&str> = ci
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("cargo test"))
        .map(|l| l.split(['>', '|']).next().unwrap().trim_end())
        .map(|l| l.trim_end_matches(" 2"))
        .collect();
    assert!(!commands.is_empty(), ".ci/run runs no `cargo test`");
    for command in commands {
        assert!(
            readme.contains(command),
            ".ci/run runs `{command}`, which README.md does not show"
        );
    }
}
