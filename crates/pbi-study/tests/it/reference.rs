//! The generated reference of the input files is current, and names every key the shipped
//! examples use.

use pbi_study::reference::{file_kinds, markdown, request_kinds, requests_markdown};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// `docs/reference.md` and `docs/reference/*.schema.json` are what the types give; with
/// `PBI_WRITE_REFERENCE=1` this writes them instead.
#[test]
fn reference_is_current() {
    let kinds = file_kinds();
    let dir = root().join("docs/reference");
    let mut files: Vec<(PathBuf, String)> = kinds
        .iter()
        .map(|k| {
            (
                dir.join(format!("{}.schema.json", k.name)),
                serde_json::to_string_pretty(&k.schema).unwrap() + "\n",
            )
        })
        .collect();
    files.push((root().join("docs/reference.md"), markdown(&kinds)));
    let requests = request_kinds();
    let folder = dir.join("requests");
    files.extend(requests.iter().map(|k| {
        (
            folder.join(format!("{}.schema.json", k.name)),
            serde_json::to_string_pretty(&k.schema).unwrap() + "\n",
        )
    }));
    files.push((
        root().join("docs/requests.md"),
        requests_markdown(&requests),
    ));
    let write = std::env::var_os("PBI_WRITE_REFERENCE").is_some();
    for (path, text) in files {
        if write {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, text).unwrap();
        } else {
            let have = std::fs::read_to_string(&path).unwrap_or_default();
            assert!(
                have == text,
                "{} is not what the types give: PBI_WRITE_REFERENCE=1 cargo test -p pbi-study \
                 --test it reference",
                path.display()
            );
        }
    }
}

/// Every key of a TOML value as the reference writes it: `a.b`, `a[].b` inside arrays.
fn keys(prefix: &str, value: &toml::Value, out: &mut Vec<String>) {
    match value {
        toml::Value::Table(t) => {
            for (k, v) in t {
                let key = format!("{prefix}{k}");
                out.push(key.clone());
                keys(&format!("{key}."), v, out);
            }
        }
        toml::Value::Array(a) => {
            let inner = format!("{}[].", prefix.trim_end_matches('.'));
            for v in a.iter().filter(|v| v.is_table()) {
                keys(&inner, v, out);
            }
        }
        _ => {}
    }
}

/// The reference is complete for what the repository ships: every key of every example
/// scenario, bridge and sweep file has its row.
#[test]
fn the_reference_names_every_key_of_the_examples() {
    let reference = markdown(&file_kinds());
    let mut files = Vec::new();
    for dir in [
        "docs/examples/two-span",
        "docs/examples/crowd",
        "fixtures/bridges",
        "docs",
    ] {
        for entry in std::fs::read_dir(root().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_some_and(|e| e == "toml") {
                files.push(path);
            }
        }
    }
    assert!(files.len() >= 6, "{files:?}");
    for path in files {
        let value: toml::Value = toml::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
        let mut found = Vec::new();
        keys("", &value, &mut found);
        for key in found {
            assert!(
                reference.contains(&format!("| `{key}` |")),
                "`{key}` of {} has no row in the reference",
                path.display()
            );
        }
    }
}
