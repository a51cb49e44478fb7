//! The layering of docs/architecture.md, checked on the source: no top-level module of `src/`
//! reaches, through its `crate::…` paths, a module that reaches it back, and none uses a module
//! on a floor above its own.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// The floors of docs/architecture.md, lowest first.
const FLOORS: &[&[&str]] = &[
    &[
        "error", "limits", "observe", "spectrum", "special", "units", "macros",
    ],
    &[
        "wheel",
        "track",
        "contact",
        "system",
        "roughness",
        "excitation",
        "defect",
        "integrate",
    ],
    &["linear", "fit", "radiation", "presets"],
    &["solver", "lateral"],
    &[
        "study",
        "hybrid",
        "diagnostics",
        "csv",
        "presets",
        "testing",
    ],
    &["scenario", "config", "plot"],
];

/// Every top-level module and the top-level modules its code (not its tests or comments) names
/// as `crate::…`.
fn uses() -> BTreeMap<String, BTreeSet<String>> {
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut stack = vec![src.clone()];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|e| e != "rs") {
                continue;
            }
            let rel = path.strip_prefix(&src).unwrap();
            let top = rel
                .components()
                .next()
                .unwrap()
                .as_os_str()
                .to_string_lossy();
            let top = top.trim_end_matches(".rs").to_string();
            if top == "lib" || top == "bin" || top == "guide" {
                continue;
            }
            let text = std::fs::read_to_string(&path).unwrap();
            // the unit tests may use anything
            let code = text.split("#[cfg(test)]\nmod tests").next().unwrap();
            let set = g.entry(top.clone()).or_default();
            for line in code.lines().filter(|l| !l.trim_start().starts_with("//")) {
                for (i, _) in line.match_indices("crate::") {
                    let name: String = line[i + 7..]
                        .chars()
                        .take_while(|c| c.is_ascii_lowercase() || *c == '_')
                        .collect();
                    if !name.is_empty() && name != top {
                        set.insert(name);
                    }
                }
            }
        }
    }
    g
}

fn floor(module: &str) -> Option<usize> {
    FLOORS.iter().position(|f| f.contains(&module))
}

#[test]
fn modules_use_only_their_floor_and_below() {
    let g = uses();
    for (m, used) in &g {
        let Some(fm) = floor(m) else {
            panic!("module `{m}` is on no floor of docs/architecture.md")
        };
        for u in used {
            // re-exported crates (`crate::nalgebra`) are not modules of the crate
            if !g.contains_key(u) {
                continue;
            }
            let fu = floor(u).unwrap_or(usize::MAX);
            assert!(
                fu <= fm,
                "`{m}` (floor {fm}) uses `{u}` (floor {fu}), a floor above"
            );
        }
    }
}

#[test]
fn no_module_reaches_itself() {
    let g = uses();
    for start in g.keys() {
        // every module reachable from `start`
        let mut seen = BTreeSet::new();
        let mut todo: Vec<&String> = g[start].iter().collect();
        while let Some(m) = todo.pop() {
            if !seen.insert(m.clone()) {
                continue;
            }
            if let Some(next) = g.get(m) {
                todo.extend(next.iter());
            }
        }
        assert!(
            !seen.contains(start),
            "`{start}` reaches itself through {seen:?}"
        );
    }
}

/// Every `.rs` file under `src/` (the command line's included), with its path.
fn sources() -> Vec<(std::path::PathBuf, String)> {
    let mut out = Vec::new();
    let mut stack = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("src")];
    while let Some(dir) = stack.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                stack.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).unwrap();
                out.push((path, text));
            }
        }
    }
    out
}

/// No message of the crate carries a run of spaces from a string continued onto the next line
/// without its `\` (two errors read "exceeds                      the limit").
#[test]
fn no_message_holds_a_broken_line_continuation() {
    let mut found = Vec::new();
    for (path, text) in sources() {
        for (n, line) in text.lines().enumerate() {
            let code = line.trim_start();
            if code.starts_with("//") {
                continue;
            }
            // inside a string literal: an odd number of quotes before the run
            if let Some(i) = code.find("          ") {
                let quotes = code[..i].matches('"').count() - code[..i].matches("\\\"").count();
                let rest = code[i..].trim_start();
                if quotes % 2 == 1 && !rest.starts_with('"') && !rest.is_empty() {
                    found.push(format!("{}:{}: {code}", path.display(), n + 1));
                }
            }
        }
    }
    assert!(found.is_empty(), "{}", found.join("\n"));
}

/// The name of the function a line declares (`fn`, after `pub`, `pub(crate)`, `const`,
/// `unsafe`), if it does.
fn declared_fn(line: &str) -> Option<&str> {
    let mut rest = line.trim_start();
    for prefix in ["pub(crate) ", "pub(super) ", "pub ", "const ", "unsafe "] {
        rest = rest.strip_prefix(prefix).unwrap_or(rest);
    }
    let name = rest.strip_prefix("fn ")?;
    let end = name
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(name.len());
    (end > 0).then(|| &name[..end])
}

/// No function in `src/` is longer than 80 lines, its signature and closing brace included
/// (issue 24: a function a reader can hold at once). Braces are counted per character, so a
/// brace inside a string counts too; nothing in `src/` relies on that.
#[test]
fn no_function_is_over_80_lines() {
    let (mut long, mut seen, mut longest) = (Vec::new(), 0, 0);
    for (path, text) in sources() {
        let lines: Vec<&str> = text.lines().collect();
        let mut i = 0;
        while i < lines.len() {
            let Some(name) = declared_fn(lines[i]).filter(|_| !lines[i].trim().starts_with("//"))
            else {
                i += 1;
                continue;
            };
            let (mut depth, mut started, mut j) = (0i64, false, i);
            while j < lines.len() {
                for c in lines[j].chars() {
                    match c {
                        '{' => {
                            depth += 1;
                            started = true;
                        }
                        '}' => depth -= 1,
                        _ => {}
                    }
                }
                if (started && depth == 0) || (!started && lines[j].trim_end().ends_with(';')) {
                    break;
                }
                j += 1;
            }
            if started {
                seen += 1;
                longest = longest.max(j + 1 - i);
            }
            if started && j + 1 - i > 80 {
                long.push(format!(
                    "{}:{} {name}: {} lines",
                    path.display(),
                    i + 1,
                    j + 1 - i
                ));
            }
            i = if started { j + 1 } else { i + 1 };
        }
    }
    // the scanner sees the crate's functions, some of them long
    assert!(
        seen > 1000 && longest > 60,
        "{seen} functions, longest {longest}"
    );
    assert!(long.is_empty(), "{}", long.join("\n"));
}
