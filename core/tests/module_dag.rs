//! The core's modules form a directed acyclic graph at file granularity: no
//! file depends, through any chain of references, on itself.
//!
//! What counts (the graph this test builds from `core/src`):
//! - A **node** is one `.rs` file; its module path follows from its place
//!   (`lib.rs` is the root, `a/mod.rs` and `a.rs` are `a`, `a/b.rs` is `a::b`).
//! - A **reference** is a path in the file's tokens (comments and doc comments
//!   are not tokens) that starts with `crate::`, `super::`, `self::`,
//!   `$crate::` or with the name of one of the file's child modules
//!   (`child::…`), in a `use` declaration, an expression, a type or a macro
//!   body. `use` trees (`use crate::a::{b, c::D}`) count each leaf. It is
//!   resolved to an absolute module path, and its **target** is the file of
//!   the longest prefix of that path that is a file.
//! - A name that the target file re-exports (`pub use` / `pub(crate) use`)
//!   resolves through the re-export to the file that defines it, so a parent
//!   `mod.rs` that re-exports its children does not stand between a user and
//!   the child it really uses.
//! - An **edge** A → B is a reference in A whose target is B ≠ A, except that a
//!   re-export (`pub use …`) is an edge only when A uses the re-exported name
//!   elsewhere in its own code: a parent that only declares (`mod b;`) and
//!   re-exports its children depends on none of them.
//! - Code under `#[cfg(test)]` (the unit tests) is left out: tests may use
//!   anything.
//!
//! Not seen: macros called by their textual scope (`#[macro_use]`), and
//! references through a glob re-export (`pub use a::*`, which the core does
//! not use; the test refuses one so that it cannot hide an edge).
//!
//! The graph builder is tested on small synthetic trees below, including one
//! with a deliberate cycle that must be reported.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::str::FromStr;

use proc_macro2::{Delimiter, TokenStream, TokenTree};

/// A module path, root = empty.
type ModPath = Vec<String>;

/// One reference found in a file.
#[derive(Debug, Clone)]
struct Reference {
    /// The absolute path named.
    path: ModPath,
    /// `Some(alias)` when the path is re-exported by a `pub use`.
    reexport_as: Option<String>,
    /// 1-based line, for messages.
    line: usize,
}

/// What a file contributes to the graph.
#[derive(Debug, Default)]
struct FileInfo {
    references: Vec<Reference>,
    /// Identifiers used outside `use` declarations.
    idents: BTreeSet<String>,
    /// `pub use` aliases: name → absolute path.
    reexports: BTreeMap<String, ModPath>,
    /// Whether the file has a glob re-export.
    glob_reexport: bool,
}

/// The module graph of a crate's source tree.
struct Graph {
    /// File name (relative to `src`) of each module path.
    files: BTreeMap<ModPath, String>,
    /// Edges: file → (target file → first line of a reference).
    edges: BTreeMap<String, BTreeMap<String, usize>>,
    /// Files that have a glob re-export.
    globs: Vec<String>,
}

fn module_path(file: &str) -> ModPath {
    let mut parts: Vec<String> = file
        .trim_end_matches(".rs")
        .split('/')
        .map(str::to_string)
        .collect();
    if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
        parts.pop();
    }
    parts
}

fn is_punct(t: Option<&TokenTree>, c: char) -> bool {
    matches!(t, Some(TokenTree::Punct(p)) if p.as_char() == c)
}

fn is_ident(t: Option<&TokenTree>, s: &str) -> bool {
    matches!(t, Some(TokenTree::Ident(i)) if i == s)
}

/// Whether `tokens[i..]` starts with `::`.
fn path_sep(tokens: &[TokenTree], i: usize) -> bool {
    is_punct(tokens.get(i), ':') && is_punct(tokens.get(i + 1), ':')
}

/// Whether the bracket group of an attribute is exactly `cfg(test)`.
fn is_cfg_test(g: &proc_macro2::Group) -> bool {
    let inner: Vec<TokenTree> = g.stream().into_iter().collect();
    match inner.as_slice() {
        [TokenTree::Ident(c), TokenTree::Group(args)] if c == "cfg" => {
            args.stream().to_string().trim() == "test"
        }
        _ => false,
    }
}

/// The tokens with every `#[cfg(test)]` item removed (the attribute, any
/// further attributes, and the item up to its body or its `;`).
fn strip_tests(tokens: Vec<TokenTree>) -> Vec<TokenTree> {
    let mut out = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let cfg_test = is_punct(tokens.get(i), '#')
            && matches!(tokens.get(i + 1), Some(TokenTree::Group(g))
                if g.delimiter() == Delimiter::Bracket && is_cfg_test(g));
        if !cfg_test {
            out.push(tokens[i].clone());
            i += 1;
            continue;
        }
        i += 2;
        while i < tokens.len() {
            let end = is_punct(tokens.get(i), ';')
                || matches!(&tokens[i], TokenTree::Group(g) if g.delimiter() == Delimiter::Brace);
            i += 1;
            if end {
                break;
            }
        }
    }
    out
}

/// A path as written, before resolution.
struct Written {
    segments: Vec<String>,
    alias: String,
}

/// The leaves of a `use` tree (or a plain path) starting at `tokens[i]`,
/// each with the prefix `prefix`; returns the index after the path.
fn read_tree(
    tokens: &[TokenTree],
    mut i: usize,
    prefix: &[String],
    out: &mut Vec<Written>,
) -> usize {
    let mut segments = prefix.to_vec();
    loop {
        match tokens.get(i) {
            Some(TokenTree::Ident(id)) => {
                let name = id.to_string();
                if name == "as" {
                    if let Some(TokenTree::Ident(alias)) = tokens.get(i + 1) {
                        out.push(Written {
                            segments: segments.clone(),
                            alias: alias.to_string(),
                        });
                        return i + 2;
                    }
                }
                if name == "self" && !prefix.is_empty() && segments.len() == prefix.len() {
                    // `use a::{self}`: the prefix itself.
                    out.push(Written {
                        alias: segments.last().cloned().unwrap_or_default(),
                        segments: segments.clone(),
                    });
                    return i + 1;
                }
                segments.push(name);
                i += 1;
                if path_sep(tokens, i) {
                    i += 2;
                    continue;
                }
                break;
            }
            Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => {
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                let mut j = 0;
                while j < inner.len() {
                    j = read_tree(&inner, j, &segments, out);
                    while j < inner.len() && !is_punct(inner.get(j), ',') {
                        j += 1;
                    }
                    j += 1;
                }
                return i + 1;
            }
            Some(TokenTree::Punct(p)) if p.as_char() == '*' => {
                out.push(Written {
                    segments: segments.clone(),
                    alias: "*".into(),
                });
                return i + 1;
            }
            _ => break,
        }
    }
    if segments.len() > prefix.len() {
        out.push(Written {
            alias: segments.last().cloned().unwrap_or_default(),
            segments,
        });
    }
    i
}

/// The absolute form of `segments` written in module `here`, or None when the
/// path does not start inside the crate.
fn absolute(segments: &[String], here: &ModPath, children: &BTreeSet<String>) -> Option<ModPath> {
    let mut base = here.clone();
    let mut rest = segments;
    match rest.first().map(String::as_str) {
        Some("crate") => {
            base.clear();
            rest = &rest[1..];
        }
        Some("self") => rest = &rest[1..],
        Some("super") => {
            while rest.first().map(String::as_str) == Some("super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        Some(first) if children.contains(first) => {}
        _ => return None,
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

/// Scan one level of tokens (recursing into groups) in module `here`.
fn scan(tokens: &[TokenTree], here: &ModPath, children: &BTreeSet<String>, info: &mut FileInfo) {
    let mut i = 0;
    let mut in_use: Option<bool> = None; // Some(is_pub) inside a `use … ;`
    while i < tokens.len() {
        let t = &tokens[i];
        if is_ident(Some(t), "use") && in_use.is_none() {
            let before = &tokens[..i];
            let is_pub = match before {
                [.., TokenTree::Ident(p)] => p == "pub",
                [.., TokenTree::Ident(p), TokenTree::Group(g)] => {
                    p == "pub" && g.delimiter() == Delimiter::Parenthesis
                }
                _ => false,
            };
            in_use = Some(is_pub);
            i += 1;
            continue;
        }
        if is_punct(Some(t), ';') {
            in_use = None;
        }
        // An inline `mod name { … }`: its own module path.
        if is_ident(Some(t), "mod") {
            if let (Some(TokenTree::Ident(name)), Some(TokenTree::Group(g))) =
                (tokens.get(i + 1), tokens.get(i + 2))
            {
                if g.delimiter() == Delimiter::Brace {
                    let mut inner_here = here.clone();
                    inner_here.push(name.to_string());
                    let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                    scan(&inner, &inner_here, &BTreeSet::new(), info);
                    i += 3;
                    continue;
                }
            }
        }
        let starts_path = match t {
            TokenTree::Ident(id) => {
                let s = id.to_string();
                let inside = (i >= 2 && path_sep(tokens, i - 2))
                    || is_punct(i.checked_sub(1).and_then(|j| tokens.get(j)), '.');
                !inside
                    && path_sep(tokens, i + 1)
                    && (matches!(s.as_str(), "crate" | "super" | "self") || children.contains(&s))
            }
            _ => false,
        };
        if starts_path {
            let mut written = Vec::new();
            let line = t.span().start().line;
            let next = read_tree(tokens, i, &[], &mut written);
            for w in written {
                if w.alias == "*" && in_use == Some(true) {
                    info.glob_reexport = true;
                }
                let Some(path) = absolute(&w.segments, here, children) else {
                    continue;
                };
                let reexport_as = (in_use == Some(true) && w.alias != "*").then(|| w.alias.clone());
                if let Some(alias) = &reexport_as {
                    info.reexports.insert(alias.clone(), path.clone());
                }
                info.references.push(Reference {
                    path,
                    reexport_as,
                    line,
                });
            }
            i = next.max(i + 1);
            continue;
        }
        match t {
            TokenTree::Ident(id) if in_use.is_none() => {
                info.idents.insert(id.to_string());
            }
            TokenTree::Group(g) => {
                let inner: Vec<TokenTree> = g.stream().into_iter().collect();
                // A group inside a `use` is a use tree read above; anything
                // else is code.
                let saved = in_use.take();
                scan(&inner, here, children, info);
                in_use = saved;
            }
            _ => {}
        }
        i += 1;
    }
}

impl Graph {
    /// Build the graph of the files `(name relative to src, text)`.
    fn build(sources: &[(String, String)]) -> Result<Graph, String> {
        let files: BTreeMap<ModPath, String> = sources
            .iter()
            .map(|(name, _)| (module_path(name), name.clone()))
            .collect();
        let mut infos: BTreeMap<String, (ModPath, FileInfo)> = BTreeMap::new();
        for (name, text) in sources {
            let here = module_path(name);
            let children: BTreeSet<String> = files
                .keys()
                .filter(|p| p.len() == here.len() + 1 && p.starts_with(&here))
                .map(|p| p[here.len()].clone())
                .collect();
            let stream = TokenStream::from_str(text).map_err(|e| format!("{name}: {e}"))?;
            let tokens = strip_tests(stream.into_iter().collect());
            let mut info = FileInfo::default();
            scan(&tokens, &here, &children, &mut info);
            infos.insert(name.clone(), (here, info));
        }
        let reexports: BTreeMap<String, BTreeMap<String, ModPath>> = infos
            .iter()
            .map(|(f, (_, i))| (f.clone(), i.reexports.clone()))
            .collect();
        let resolve = |path: &ModPath| -> Option<String> {
            let mut path = path.clone();
            for _ in 0..16 {
                let (len, file) = (0..=path.len())
                    .rev()
                    .find_map(|n| files.get(&path[..n]).map(|f| (n, f.clone())))?;
                let Some(item) = path.get(len) else {
                    return Some(file);
                };
                match reexports.get(&file).and_then(|r| r.get(item)) {
                    Some(target) if *target != path[..=len] => {
                        let mut next = target.clone();
                        next.extend(path[len + 1..].iter().cloned());
                        path = next;
                    }
                    _ => return Some(file),
                }
            }
            None
        };
        let mut edges: BTreeMap<String, BTreeMap<String, usize>> = BTreeMap::new();
        let mut globs = Vec::new();
        for (name, (_, info)) in &infos {
            if info.glob_reexport {
                globs.push(name.clone());
            }
            let out = edges.entry(name.clone()).or_default();
            for r in &info.references {
                if r.reexport_as
                    .as_ref()
                    .is_some_and(|a| !info.idents.contains(a))
                {
                    continue;
                }
                if let Some(target) = resolve(&r.path).filter(|t| t != name) {
                    out.entry(target).or_insert(r.line);
                }
            }
        }
        Ok(Graph {
            files,
            edges,
            globs,
        })
    }

    /// Read every `.rs` file under `src`.
    fn of_dir(src: &Path) -> Graph {
        fn walk(dir: &Path, src: &Path, out: &mut Vec<(String, String)>) {
            let mut entries: Vec<_> = std::fs::read_dir(dir)
                .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
                .map(|e| e.unwrap().path())
                .collect();
            entries.sort();
            for path in entries {
                if path.is_dir() {
                    walk(&path, src, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let name = path
                        .strip_prefix(src)
                        .unwrap()
                        .to_string_lossy()
                        .replace('\\', "/");
                    out.push((name, std::fs::read_to_string(&path).unwrap()));
                }
            }
        }
        let mut sources = Vec::new();
        walk(src, src, &mut sources);
        Graph::build(&sources).unwrap_or_else(|e| panic!("{e}"))
    }

    /// The strongly connected components with more than one file (Tarjan).
    fn cycles(&self) -> Vec<Vec<String>> {
        struct State<'g> {
            g: &'g Graph,
            index: BTreeMap<&'g str, usize>,
            low: BTreeMap<&'g str, usize>,
            stack: Vec<&'g str>,
            on_stack: BTreeSet<&'g str>,
            out: Vec<Vec<String>>,
        }
        fn visit<'g>(s: &mut State<'g>, v: &'g str) {
            let n = s.index.len();
            s.index.insert(v, n);
            s.low.insert(v, n);
            s.stack.push(v);
            s.on_stack.insert(v);
            for w in s.g.edges.get(v).into_iter().flat_map(|e| e.keys()) {
                let w = w.as_str();
                if !s.index.contains_key(w) {
                    visit(s, w);
                    let lw = s.low[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(lw);
                } else if s.on_stack.contains(w) {
                    let iw = s.index[w];
                    let lv = s.low.get_mut(v).unwrap();
                    *lv = (*lv).min(iw);
                }
            }
            if s.low[v] == s.index[v] {
                let mut comp = Vec::new();
                while let Some(w) = s.stack.pop() {
                    s.on_stack.remove(w);
                    comp.push(w.to_string());
                    if w == v {
                        break;
                    }
                }
                if comp.len() > 1 {
                    comp.sort();
                    s.out.push(comp);
                }
            }
        }
        let mut s = State {
            g: self,
            index: BTreeMap::new(),
            low: BTreeMap::new(),
            stack: Vec::new(),
            on_stack: BTreeSet::new(),
            out: Vec::new(),
        };
        for f in self.files.values() {
            if !s.index.contains_key(f.as_str()) {
                visit(&mut s, f);
            }
        }
        s.out
    }

    /// A message listing each cycle's edges with the line that makes them.
    fn describe(&self, cycles: &[Vec<String>]) -> String {
        let mut msg = String::new();
        for comp in cycles {
            msg.push_str(&format!("cycle among {}:\n", comp.join(", ")));
            for a in comp {
                for (b, line) in self.edges.get(a).into_iter().flatten() {
                    if comp.contains(b) {
                        msg.push_str(&format!("  {a}:{line} -> {b}\n"));
                    }
                }
            }
        }
        msg
    }

    fn has_edge(&self, a: &str, b: &str) -> bool {
        self.edges.get(a).is_some_and(|e| e.contains_key(b))
    }
}

#[test]
fn the_core_modules_form_a_dag() {
    let g = Graph::of_dir(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(g.files.len() > 30, "found only {} files", g.files.len());
    assert!(
        g.globs.is_empty(),
        "glob re-exports hide edges: {:?}",
        g.globs
    );
    // The builder sees the core's real references (a check that it reads the
    // tree at all): the equation uses the solver's ODE trait, the simulation
    // the equation.
    let into = |a: &str, b: &str| g.edges[a].keys().any(|t| t.starts_with(b));
    assert!(
        into("equation.rs", "solver"),
        "{:?}",
        g.edges["equation.rs"]
    );
    assert!(
        into("simulate.rs", "equation.rs"),
        "{:?}",
        g.edges["simulate.rs"]
    );
    let (pending, cycles): (Vec<_>, Vec<_>) = g
        .cycles()
        .into_iter()
        .partition(|c| c.iter().all(|f| PENDING.iter().any(|p| f.starts_with(p))));
    assert!(cycles.is_empty(), "{}", g.describe(&cycles));
    assert!(
        !pending.is_empty() || PENDING.is_empty(),
        "no cycle left inside {PENDING:?}: remove it from PENDING"
    );
}

/// Folders whose cycles lie wholly inside them and are being reshaped on
/// another branch. A cycle that leaves such a folder still fails; once the
/// folder has no cycle the test above asks for its entry here to go. Empty:
/// `stiffness/` became a DAG when its settings, error and entry points left
/// its mod.rs and `inv` moved to the leaf involute.rs.
const PENDING: &[&str] = &[];

fn tree(files: &[(&str, &str)]) -> Graph {
    let owned: Vec<(String, String)> = files
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    Graph::build(&owned).unwrap()
}

#[test]
fn a_deliberate_cycle_is_reported() {
    let g = tree(&[
        ("lib.rs", "mod a; mod b; mod c;"),
        ("a.rs", "use crate::b::B; pub struct A;"),
        ("b.rs", "pub struct B; fn f() { crate::c::g() }"),
        ("c.rs", "use super::a::{self, A}; pub fn g() {}"),
    ]);
    let cycles = g.cycles();
    assert_eq!(cycles, vec![vec!["a.rs", "b.rs", "c.rs"]], "{:?}", g.edges);
    let msg = g.describe(&cycles);
    assert!(msg.contains("b.rs:1 -> c.rs"), "{msg}");
}

#[test]
fn a_parent_that_only_declares_and_re_exports_is_no_cycle() {
    let g = tree(&[
        ("lib.rs", "pub mod m; pub use m::{X, Y as Z};"),
        (
            "m/mod.rs",
            "mod x; mod y; pub use x::X; pub use self::y::Y;",
        ),
        ("m/x.rs", "pub struct X;"),
        ("m/y.rs", "use super::X; pub struct Y(X);"),
    ]);
    assert!(g.cycles().is_empty(), "{:?}", g.edges);
    // The child's `super::X` resolves through the re-export to m/x.rs.
    assert!(g.has_edge("m/y.rs", "m/x.rs"));
    assert!(!g.has_edge("m/y.rs", "m/mod.rs"));
    assert!(!g.has_edge("m/mod.rs", "m/x.rs") && !g.has_edge("lib.rs", "m/mod.rs"));
}

#[test]
fn a_cycle_through_a_parent_that_uses_its_child_is_reported() {
    // mod.rs defines S and uses its child's item in its own code; the child
    // uses S: a real cycle at file granularity. A re-export whose name the
    // parent also uses counts as a use.
    let g = tree(&[
        ("lib.rs", "mod m;"),
        (
            "m/mod.rs",
            "mod k; pub use k::K; pub struct S; fn f() -> K { K }",
        ),
        ("m/k.rs", "pub struct K; fn g(_: super::S) {}"),
    ]);
    assert_eq!(
        g.cycles(),
        vec![vec!["m/k.rs", "m/mod.rs"]],
        "{:?}",
        g.edges
    );
}

#[test]
fn tests_comments_and_strings_are_not_references() {
    let g = tree(&[
        ("lib.rs", "mod a; mod b;"),
        (
            "a.rs",
            "//! See [`crate::b::B`].\n/// crate::b::B\npub struct A;\nconst S: &str = \"crate::b::B\";\n#[cfg(test)]\nmod tests { use crate::b::B; }\n#[cfg(test)]\nuse crate::b::C;",
        ),
        ("b.rs", "use crate::a::A; pub struct B;"),
    ]);
    assert!(g.cycles().is_empty(), "{:?}", g.edges);
    assert!(g.has_edge("b.rs", "a.rs") && !g.has_edge("a.rs", "b.rs"));
}

#[test]
fn paths_in_expressions_inline_modules_and_macros_are_references() {
    let g = tree(&[
        ("lib.rs", "mod a; mod b; mod c; mod d;"),
        ("a.rs", "fn f() { let _ = Vec::<crate::b::B>::new(); }"),
        (
            "b.rs",
            "mod inner { fn g() { super::super::c::h(); } } pub struct B;",
        ),
        (
            "c.rs",
            "macro_rules! m { () => { $crate::d::D }; } pub fn h() {}",
        ),
        ("d.rs", "pub struct D;"),
    ]);
    assert!(g.has_edge("a.rs", "b.rs"), "{:?}", g.edges);
    assert!(g.has_edge("b.rs", "c.rs"), "{:?}", g.edges);
    assert!(g.has_edge("c.rs", "d.rs"), "{:?}", g.edges);
}
