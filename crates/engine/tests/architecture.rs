//! The shape of the code, checked (issue #14): no source file of the engine or the app over
//! 700 lines; no import cycle between sibling modules of a crate; the mesh's fields are
//! private; the app and the CLI never index the mesh's arrays or use its sentinel.
//!
//! Module dependencies are read from the source text: every `crate::a::b` and `super::b`
//! path (in `use` declarations, groups `crate::{a, b::c}` included, and inline paths). An
//! edge `a -> b` joins two children of one parent module when a file inside `a` names a path
//! inside `b`; items of the parent itself are not a sibling.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).expect("source folder") {
        let p = entry.expect("folder entry").path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a source file: `src/refine/assess.rs` -> `["refine", "assess"]`,
/// `src/refine/mod.rs` -> `["refine"]`, `src/lib.rs` -> `[]`.
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).expect("under src");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    let last = parts.pop().expect("a file name");
    let stem = last.trim_end_matches(".rs");
    if !matches!(stem, "mod" | "lib" | "main") {
        parts.push(stem.to_string());
    }
    parts
}

/// Drops comments and string literals (so prose that mentions `crate::x` is no dependency).
fn code_only(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let line = match line.find("//") {
            Some(i) => &line[..i],
            None => line,
        };
        let mut in_str = false;
        let mut prev = ' ';
        for c in line.chars() {
            if c == '"' && prev != '\\' {
                in_str = !in_str;
            } else if !in_str {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

fn ident_at(s: &str) -> (&str, &str) {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    (&s[..end], &s[end..])
}

/// The paths named after `prefix::` in `code`, each as its segments (groups expanded to their
/// first segment, which is all the module graph needs).
fn paths_after(code: &str, prefix: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let pat = format!("{prefix}::");
    let mut rest = code;
    while let Some(i) = rest.find(&pat) {
        let before = rest[..i].chars().last();
        rest = &rest[i + pat.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_' || c == ':') {
            continue;
        }
        let mut segs = Vec::new();
        let mut s = rest;
        loop {
            if let Some(g) = s.strip_prefix('{') {
                // A group: each member's first segment.
                let close = g.find('}').unwrap_or(g.len());
                for member in g[..close].split(',') {
                    let (id, _) = ident_at(member.trim());
                    if !id.is_empty() {
                        let mut p = segs.clone();
                        p.push(id.to_string());
                        out.push(p);
                    }
                }
                segs.clear();
                break;
            }
            let (id, after) = ident_at(s);
            if id.is_empty() {
                break;
            }
            segs.push(id.to_string());
            match after.strip_prefix("::") {
                Some(a) => s = a,
                None => break,
            }
        }
        if !segs.is_empty() {
            out.push(segs);
        }
    }
    out
}

struct Crate {
    name: &'static str,
    /// Module path -> its source text (code only).
    files: BTreeMap<Vec<String>, String>,
    lines: Vec<(PathBuf, usize)>,
}

fn load(name: &'static str) -> Crate {
    let src = root().join(name).join("src");
    let mut paths = Vec::new();
    rust_files(&src, &mut paths);
    let mut files = BTreeMap::new();
    let mut lines = Vec::new();
    for p in paths {
        let text = fs::read_to_string(&p).expect("source file");
        lines.push((p.clone(), text.lines().count()));
        files.insert(module_of(&src, &p), code_only(&text));
    }
    Crate { name, files, lines }
}

/// Every module the crate has (a file's module and its ancestors).
fn modules(c: &Crate) -> BTreeSet<Vec<String>> {
    let mut all = BTreeSet::new();
    for m in c.files.keys() {
        for k in 0..=m.len() {
            all.insert(m[..k].to_vec());
        }
    }
    all
}

/// Sibling edges: (parent, from child, to child).
fn sibling_edges(c: &Crate) -> BTreeSet<(Vec<String>, String, String)> {
    let mods = modules(c);
    let mut edges = BTreeSet::new();
    for (m, code) in &c.files {
        let mut targets: Vec<Vec<String>> = paths_after(code, "crate");
        for p in paths_after(code, "super") {
            if m.is_empty() {
                continue;
            }
            // `super` is the parent module (a file's module path already says where it is).
            let base = m[..m.len() - 1].to_vec();
            let mut t = base;
            t.extend(p);
            targets.push(t);
        }
        for t in targets {
            // The longest prefix of the path that is a module.
            let mut k = t.len();
            while k > 0 && !mods.contains(&t[..k]) {
                k -= 1;
            }
            let t = &t[..k];
            // The common ancestor and the two children of it on each side.
            let common = m.iter().zip(t).take_while(|(a, b)| a == b).count();
            if common < m.len() && common < t.len() {
                edges.insert((m[..common].to_vec(), m[common].clone(), t[common].clone()));
            }
        }
    }
    edges
}

fn find_cycle(edges: &BTreeSet<(Vec<String>, String, String)>) -> Option<String> {
    let mut by_parent: BTreeMap<&Vec<String>, BTreeMap<&String, Vec<&String>>> = BTreeMap::new();
    for (p, a, b) in edges {
        by_parent
            .entry(p)
            .or_default()
            .entry(a)
            .or_default()
            .push(b);
    }
    for (parent, graph) in by_parent {
        // Depth-first search with colours.
        let mut state: BTreeMap<&String, u8> = BTreeMap::new();
        fn dfs<'a>(
            n: &'a String,
            g: &BTreeMap<&'a String, Vec<&'a String>>,
            state: &mut BTreeMap<&'a String, u8>,
            stack: &mut Vec<&'a String>,
        ) -> Option<Vec<String>> {
            state.insert(n, 1);
            stack.push(n);
            for &m in g.get(n).map(|v| v.as_slice()).unwrap_or(&[]) {
                match state.get(m).copied().unwrap_or(0) {
                    1 => {
                        let i = stack.iter().position(|s| *s == m).expect("on the stack");
                        let mut c: Vec<String> = stack[i..].iter().map(|s| s.to_string()).collect();
                        c.push(m.clone());
                        return Some(c);
                    }
                    0 => {
                        if let Some(c) = dfs(m, g, state, stack) {
                            return Some(c);
                        }
                    }
                    _ => {}
                }
            }
            stack.pop();
            state.insert(n, 2);
            None
        }
        for &n in graph.keys() {
            if state.get(n).copied().unwrap_or(0) == 0 {
                if let Some(c) = dfs(n, &graph, &mut state, &mut Vec::new()) {
                    return Some(format!(
                        "in crate::{}: {}",
                        parent.join("::"),
                        c.join(" -> ")
                    ));
                }
            }
        }
    }
    None
}

#[test]
fn no_source_file_over_700_lines() {
    let mut long = Vec::new();
    for name in ["engine", "engine-wasm", "app"] {
        for (p, n) in load(name).lines {
            if n > 700 {
                long.push(format!("{} ({n} lines)", p.display()));
            }
        }
    }
    assert!(long.is_empty(), "files over 700 lines: {long:?}");
}

/// The files of a crate's `src` that use `unsafe` in code (comments and strings aside).
fn files_with_unsafe(name: &str) -> Vec<String> {
    let src = root().join(name).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut out = Vec::new();
    for f in files {
        let code = code_only(&fs::read_to_string(&f).expect("source"));
        let words = code.split(|c: char| !(c.is_alphanumeric() || c == '_'));
        if words.into_iter().any(|w| w == "unsafe") {
            let rel = f.strip_prefix(&src).expect("under src");
            out.push(rel.to_string_lossy().replace('\\', "/"));
        }
    }
    out
}

#[test]
fn unsafe_code_only_in_the_gl_paint_callbacks() {
    // The workspace denies unsafe code; glow's GL calls are unsafe, so the app's two paint
    // callbacks allow it in their files: the GPU mesh, the panels' held picture and their GL
    // helpers. Nothing else may (the engine forbids it outright).
    for name in ["engine", "engine-wasm", "cli", "spade-bench"] {
        assert_eq!(files_with_unsafe(name), Vec::<String>::new(), "{name}");
    }
    assert_eq!(
        files_with_unsafe("app"),
        vec![
            "canvas/gl.rs".to_string(),
            "canvas/gpu.rs".to_string(),
            "canvas/still.rs".to_string()
        ]
    );
}

#[test]
fn no_import_cycle_between_modules() {
    for name in ["engine", "app", "cli"] {
        let c = load(name);
        let edges = sibling_edges(&c);
        assert!(
            !edges.is_empty() || c.files.len() < 3,
            "{}: no module edges found; the scan is broken",
            c.name
        );
        if let Some(cycle) = find_cycle(&edges) {
            panic!("{}: import cycle {cycle}", c.name);
        }
    }
}

#[test]
fn the_scan_finds_a_planted_cycle() {
    // The checker itself: two siblings naming each other form a cycle; a parent's own items do not.
    let mut c = Crate {
        name: "planted",
        files: BTreeMap::new(),
        lines: Vec::new(),
    };
    c.files.insert(vec![], String::new());
    c.files
        .insert(vec!["a".into()], "use crate::{b::X, Y};".into());
    c.files
        .insert(vec!["b".into()], "fn f() { crate::a::g(); }".into());
    assert!(find_cycle(&sibling_edges(&c)).is_some());
    c.files
        .insert(vec!["b".into()], "use super::Y; fn f() {}".into());
    assert!(find_cycle(&sibling_edges(&c)).is_none());
    c.files
        .insert(vec!["p".into(), "x".into()], "use super::y::Z;".into());
    c.files
        .insert(vec!["p".into(), "y".into()], "use crate::p::x::W;".into());
    assert_eq!(
        find_cycle(&sibling_edges(&c)).as_deref(),
        Some("in crate::p: x -> y -> x")
    );
}

#[test]
fn the_mesh_is_sealed() {
    let mesh = fs::read_to_string(root().join("engine/src/mesh.rs")).expect("mesh.rs");
    let body = mesh
        .split("pub struct Mesh {")
        .nth(1)
        .expect("struct Mesh")
        .split('}')
        .next()
        .expect("the struct body");
    let public: Vec<&str> = body
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("pub ") || l.starts_with("pub("))
        .filter(|l| !l.starts_with("pub(crate)") && !l.starts_with("pub(super)"))
        .collect();
    assert!(public.is_empty(), "public fields of Mesh: {public:?}");
    // Outside the engine, no raw arrays and no sentinel.
    for name in ["app", "cli"] {
        for (m, code) in load(name).files {
            for raw in [
                ".tri[",
                ".twin[",
                ".vert_edge",
                ".seg[",
                "mesh::NONE",
                "u32::MAX",
                "VertexId::NONE",
                "EdgeId::NONE",
                "TriId::NONE",
            ] {
                assert!(!code.contains(raw), "{name}::{} uses {raw}", m.join("::"));
            }
        }
    }
}
