//! The explorer's modules form a directed acyclic graph apart from its
//! shell: no feature module (or shared helper) of `src/tui` refers to the
//! shell (`app`: the model, its update, the screen and the mouse) or to the
//! runtime (`runtime`: the event loop, the job runners, the terminal), and
//! the references among the others have no cycle.
//!
//! The graph is read from the source (a small reader, not the compiler):
//! one node per top-level item of `src/tui` (a file or a folder), one edge
//! per `crate::tui::X` or `super::X` path that leaves the node, test code
//! (`#[cfg(test)]` modules and declarations) left out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The modules that are the shell: they may refer to anything.
const SHELL: [&str; 2] = ["app", "runtime"];
/// Test-only modules.
const TEST_ONLY: [&str; 1] = ["fixtures"];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            rust_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The file's code without its test code: a `#[cfg(test)]` before a module
/// declaration drops that line, before anything else the rest of the file
/// (test modules stand at the end).
fn without_tests(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines();
    while let Some(line) = lines.next() {
        if line.trim() != "#[cfg(test)]" {
            out.push_str(line);
            out.push('\n');
            continue;
        }
        match lines.next() {
            Some(next) if next.trim_end().ends_with(';') && next.contains("mod ") => {}
            _ => break,
        }
    }
    out
}

/// The module path of a file under `src/tui` (`sweep/panel.rs` → [sweep,
/// panel], `sweep/mod.rs` → [sweep], `mod.rs` → []).
fn module_path(rel: &Path) -> Vec<String> {
    let mut parts: Vec<String> = rel
        .iter()
        .map(|p| p.to_string_lossy().trim_end_matches(".rs").to_string())
        .collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts
}

/// The first names of the paths that follow `prefix` in `code`: `X` of
/// `prefix X::…`, `prefix X` and each name of `prefix {X, Y::…}`.
fn names_after(code: &str, prefix: &str) -> Vec<String> {
    let ident = |s: &str| -> String {
        s.chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect()
    };
    let mut out = Vec::new();
    for (i, _) in code.match_indices(prefix) {
        // Not the tail of a longer path (`super::super::` is handled by the caller).
        let before = code[..i].chars().last();
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let rest = &code[i + prefix.len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0;
            let mut item = String::new();
            for c in group.chars() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => {
                        out.push(ident(item.trim()));
                        item.clear();
                        continue;
                    }
                    _ => {}
                }
                if depth == 0 {
                    item.push(c);
                }
            }
            out.push(ident(item.trim()));
        } else {
            out.push(ident(rest));
        }
    }
    out.retain(|n| !n.is_empty() && n != "self" && n != "super");
    out
}

/// The top-level modules each top-level module of `src/tui` refers to.
fn graph() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/tui");
    let mut files = Vec::new();
    rust_files(&root, &mut files);
    let mut nodes: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for file in files {
        let rel = file.strip_prefix(&root).unwrap();
        let path = module_path(rel);
        let Some(node) = path.first().cloned() else {
            continue; // the explorer's root module (`run`)
        };
        if TEST_ONLY.contains(&node.as_str()) {
            continue;
        }
        let code = without_tests(&std::fs::read_to_string(&file).unwrap());
        let mut targets: Vec<String> = names_after(&code, "crate::tui::");
        // `super::X` from a top-level file (or a folder's mod.rs) is the
        // sibling X; deeper down, `super::…` stays inside the node unless it
        // climbs to the root with enough `super::`s.
        targets.extend(names_after(&code, &"super::".repeat(path.len())));
        let edges = nodes.entry(node.clone()).or_default();
        edges.extend(targets.into_iter().filter(|t| *t != node));
    }
    nodes
}

/// A cycle among `nodes` (without the shell), if there is one.
fn cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(n) {
            Some(2) => return None,
            Some(1) => {
                let from = stack.iter().position(|s| s == n).unwrap_or(0);
                let mut c = stack[from..].to_vec();
                c.push(n.to_string());
                return Some(c);
            }
            _ => {}
        }
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, state, stack) {
                return Some(c);
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in graph.keys() {
        if let Some(c) = visit(n, graph, &mut state, &mut Vec::new()) {
            return Some(c);
        }
    }
    None
}

#[test]
fn the_explorer_features_form_a_dag_apart_from_the_shell() {
    let all = graph();
    // The reader sees the references that are known to be there, so an
    // empty graph cannot pass for an acyclic one.
    for (from, to) in [
        ("app", "sweep"),
        ("app", "continuation"),
        ("runtime", "map"),
        ("sweep", "continuation"),
        ("continuation", "simulation"),
        ("map", "sliders"),
        ("dialogs", "sliders"),
        ("help", "keys"),
    ] {
        assert!(
            all.get(from).is_some_and(|e| e.contains(to)),
            "{from} → {to} not found: {all:#?}"
        );
    }
    for (node, edges) in &all {
        if SHELL.contains(&node.as_str()) {
            continue;
        }
        for shell in SHELL {
            assert!(
                !edges.contains(shell),
                "{node} refers to the shell module {shell}: a feature takes its own state, not the App"
            );
        }
    }
    let features: BTreeMap<String, BTreeSet<String>> = all
        .into_iter()
        .filter(|(n, _)| !SHELL.contains(&n.as_str()))
        .collect();
    assert!(features.len() >= 12, "{features:#?}");
    if let Some(c) = cycle(&features) {
        panic!("the explorer's modules have a cycle: {}", c.join(" → "));
    }
}

#[test]
fn the_reader_finds_paths_and_drops_test_code() {
    let code = "use super::{a, b::C, c::{d, e}};\nuse crate::tui::x::Y;\nfn f() { super::g::h(); }\n#[cfg(test)]\nmod fixtures;\nuse super::kept;\n#[cfg(test)]\nmod tests { use super::dropped; }\n";
    let code = without_tests(code);
    assert!(!code.contains("dropped") && code.contains("kept"));
    assert_eq!(names_after(&code, "super::"), ["a", "b", "c", "g", "kept"]);
    assert_eq!(names_after(&code, "crate::tui::"), ["x"]);
    // A cycle is found and named.
    let g: BTreeMap<String, BTreeSet<String>> = [("a", "b"), ("b", "c"), ("c", "a")]
        .into_iter()
        .map(|(x, y)| (x.to_string(), BTreeSet::from([y.to_string()])))
        .collect();
    assert_eq!(cycle(&g).unwrap(), ["a", "b", "c", "a"]);
    assert_eq!(module_path(Path::new("sweep/mod.rs")), ["sweep"]);
    assert_eq!(module_path(Path::new("sweep/panel.rs")), ["sweep", "panel"]);
}
