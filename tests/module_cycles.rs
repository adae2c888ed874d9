//! The library's modules form no import cycle, and no file of the simulation
//! core (`src/sim`) is over 400 lines.
//!
//! The imports are read from the source: every `crate::`, `super::` and
//! `self::` path (a `{...}` group read as its paths) outside comments and test
//! modules, resolved to the longest module it names.
//!
//! A node of the graph is a top-level module with all its submodules
//! (`sonar::fls` is `sonar`): a folder module is one domain whose files use each
//! other freely, and a cycle is between domains. Items of the crate root are
//! the node `crate`. The binary (`main.rs`, `src/cli`) is another crate that
//! reaches the library only as `shoal::`, so it cannot close a cycle and is
//! left out. The strongly connected components are found with Tarjan's
//! algorithm; every one of more than one node fails the test, with a cycle
//! through it and the imports that make its edges.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::path::Path;

/// Every library module (as `a::b`; the root is "") with its source, test
/// modules and comments cut off.
fn modules() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p == root.join("cli") || p == root.join("main.rs") {
                continue;
            }
            if p.is_dir() {
                stack.push(p);
                continue;
            }
            if p.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = p.strip_prefix(&root).unwrap().with_extension("");
            let mut parts: Vec<String> = rel
                .iter()
                .map(|s| s.to_string_lossy().into_owned())
                .collect();
            if matches!(parts.last().map(String::as_str), Some("mod" | "lib")) {
                parts.pop();
            }
            let text = std::fs::read_to_string(&p).unwrap();
            let code = text.split("#[cfg(test)]").next().unwrap_or("");
            // Comments out (doc links name modules without importing them).
            let code: String = code
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            out.insert(parts.join("::"), code);
        }
    }
    out
}

/// The module a path used in `from` names.
fn resolve(mods: &BTreeMap<String, String>, from: &str, path: &str) -> Option<String> {
    let segs: Vec<&str> = path.split("::").collect();
    let mut base: Vec<&str> = if from.is_empty() {
        vec![]
    } else {
        from.split("::").collect()
    };
    let mut rest = &segs[..];
    match segs[0] {
        "crate" => {
            base.clear();
            rest = &segs[1..];
        }
        "self" => rest = &segs[1..],
        "super" => {
            while rest.first() == Some(&"super") {
                base.pop();
                rest = &rest[1..];
            }
        }
        _ => return None,
    }
    let full: Vec<&str> = base.iter().chain(rest).copied().collect();
    (0..=full.len())
        .rev()
        .map(|k| full[..k].join("::"))
        .find(|m| mods.contains_key(m))
}

/// The paths written at the start of `code`: `a::b::C`, or for `a::{b::C, d}`
/// each of `a::b::C` and `a::d` (groups nested to any depth).
fn paths_at(code: &str) -> Vec<String> {
    let head: String = code
        .chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_' || *c == ':')
        .collect();
    let after = code[head.len()..].trim_start();
    if !head.ends_with("::") || !after.starts_with('{') {
        return vec![head.trim_end_matches(':').to_string()];
    }
    // The group's items, split at its top-level commas.
    let (mut depth, mut items, mut start) = (0, Vec::new(), 1);
    for (i, c) in after.char_indices() {
        match c {
            '{' => depth += 1,
            '}' | ',' if depth == 1 => {
                items.push(after[start..i].trim());
                start = i + 1;
                if c == '}' {
                    break;
                }
            }
            '}' => depth -= 1,
            _ => {}
        }
    }
    let base = head.trim_end_matches(':');
    items
        .into_iter()
        .filter(|s| !s.is_empty())
        .flat_map(|item| {
            paths_at(item)
                .into_iter()
                .map(|p| match p.as_str() {
                    "self" | "" => base.to_string(),
                    _ => format!("{base}::{p}"),
                })
                .collect::<Vec<_>>()
        })
        .collect()
}

/// A module's node: its top-level module (`crate` for the root).
fn node(m: &str) -> String {
    match m.split("::").next() {
        Some("") | None => "crate".to_string(),
        Some(top) => top.to_string(),
    }
}

/// The node graph: for each node, the nodes it uses, each with one import
/// that makes the edge (`module: path`).
type Graph = BTreeMap<String, BTreeMap<String, String>>;

fn graph() -> Graph {
    let mods = modules();
    let mut g = Graph::new();
    for (m, code) in &mods {
        let from = node(m);
        g.entry(from.clone()).or_default();
        let bytes = code.as_bytes();
        for start in ["crate::", "super::", "self::"] {
            for (i, _) in code.match_indices(start) {
                if i > 0 && (bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'_') {
                    continue;
                }
                for path in paths_at(&code[i..]) {
                    let Some(d) = resolve(&mods, m, &path) else {
                        continue;
                    };
                    let to = node(&d);
                    if to != from {
                        g.entry(from.clone())
                            .or_default()
                            .entry(to)
                            .or_insert_with(|| {
                                format!("{}: {path}", if m.is_empty() { "crate" } else { m })
                            });
                    }
                }
            }
        }
    }
    g
}

/// The strongly connected components of `g` (Tarjan, 1972), each sorted.
fn components(g: &Graph) -> Vec<Vec<String>> {
    struct Walk<'a> {
        g: &'a Graph,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(w: &mut Walk<'a>, v: &'a str) {
        let i = w.index.len();
        w.index.insert(v, i);
        w.low.insert(v, i);
        w.stack.push(v);
        w.on_stack.insert(v);
        for u in w.g.get(v).into_iter().flat_map(|d| d.keys()) {
            let u = u.as_str();
            if !w.index.contains_key(u) {
                visit(w, u);
                let lu = w.low[u];
                let lv = w.low.get_mut(v).unwrap();
                *lv = (*lv).min(lu);
            } else if w.on_stack.contains(u) {
                let iu = w.index[u];
                let lv = w.low.get_mut(v).unwrap();
                *lv = (*lv).min(iu);
            }
        }
        if w.low[v] == w.index[v] {
            let mut comp = Vec::new();
            loop {
                let u = w.stack.pop().unwrap();
                w.on_stack.remove(u);
                comp.push(u.to_string());
                if u == v {
                    break;
                }
            }
            comp.sort();
            w.out.push(comp);
        }
    }
    let mut w = Walk {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in g.keys() {
        if !w.index.contains_key(v.as_str()) {
            visit(&mut w, v);
        }
    }
    w.out
}

/// A shortest cycle from the component's first node back to it, inside it.
fn cycle(g: &Graph, comp: &[String]) -> Vec<String> {
    let start = &comp[0];
    let mut prev: BTreeMap<&str, &str> = BTreeMap::new();
    let mut queue = VecDeque::from([start.as_str()]);
    while let Some(v) = queue.pop_front() {
        for u in g[v].keys().filter(|u| comp.contains(u)) {
            if u == start {
                let mut path = vec![start.clone()];
                let mut at = v;
                while at != start {
                    path.push(at.to_string());
                    at = prev[at];
                }
                path.push(start.clone());
                path.reverse();
                return path;
            }
            if !prev.contains_key(u.as_str()) {
                prev.insert(u, v);
                queue.push_back(u);
            }
        }
    }
    unreachable!("a component of more than one node has a cycle through each")
}

#[test]
fn the_module_graph_has_no_cycle() {
    let g = graph();
    let mut failures = Vec::new();
    for comp in components(&g).into_iter().filter(|c| c.len() > 1) {
        let path = cycle(&g, &comp);
        let edges: Vec<String> = path
            .windows(2)
            .map(|w| format!("  {} -> {} ({})", w[0], w[1], g[&w[0]][&w[1]]))
            .collect();
        let inside: Vec<String> = comp
            .iter()
            .flat_map(|a| g[a].iter().map(move |(b, why)| (a, b, why)))
            .filter(|(_, b, _)| comp.contains(b))
            .map(|(a, b, why)| format!("  {a} -> {b} ({why})"))
            .collect();
        failures.push(format!(
            "{{{}}}: {}\n{}\n every edge inside it:\n{}",
            comp.join(", "),
            path.join(" -> "),
            edges.join("\n"),
            inside.join("\n")
        ));
    }
    assert!(
        failures.is_empty(),
        "module cycles:\n{}",
        failures.join("\n")
    );
}

#[test]
fn the_cycle_finder_finds_known_cycles() {
    let mut g = Graph::new();
    for (a, b) in [
        ("a", "b"),
        ("b", "c"),
        ("c", "a"),
        ("c", "d"),
        ("d", "e"),
        ("e", "d"),
        ("f", "a"),
    ] {
        g.entry(a.into())
            .or_default()
            .insert(b.into(), String::new());
        g.entry(b.into()).or_default();
    }
    let mut comps = components(&g);
    comps.sort();
    assert_eq!(comps, [vec!["a", "b", "c"], vec!["d", "e"], vec!["f"]]);
    assert_eq!(cycle(&g, &comps[0]), ["a", "b", "c", "a"]);
    assert_eq!(
        paths_at("crate::{a::B, c::{self, D}, e}; x"),
        ["crate::a::B", "crate::c", "crate::c::D", "crate::e"]
    );
    assert_eq!(paths_at("super::super::X;"), ["super::super::X"]);
}

#[test]
fn the_graph_reads_the_crate() {
    let g = graph();
    assert!(g["sonar"].contains_key("sensor"), "{g:?}");
    assert!(g.keys().all(|n| n != "cli"));
}

#[test]
fn no_file_of_the_simulation_core_is_over_400_lines() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/sim");
    let mut stack = vec![dir];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let n = std::fs::read_to_string(&p).unwrap().lines().count();
                assert!(n <= 400, "{}: {n} lines", p.display());
            }
        }
    }
}
