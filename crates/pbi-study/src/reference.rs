//! The reference of every key of pbi's input files, generated from the serde types that read
//! them, so that it cannot drift from the code: a JSON Schema per kind of file (editors that
//! read `#:schema` lines, as taplo and Even Better TOML do, complete and check TOML with it),
//! and one Markdown page with every key's type and documentation. `docs/reference/` holds them;
//! the test `reference_is_current` fails when they differ from what the types give
//! (`PBI_WRITE_REFERENCE=1 cargo test -p pbi-study --test it reference` rewrites them).

use schemars::{JsonSchema, Schema};
use serde_json::Value;

/// A kind of input file: its name (the schema's file stem), what it is, and its schema.
pub struct FileKind {
    /// `scenario`, `bridge`, `modal-bridge`, `matrix-bridge`, `sweep`, `pedestrian`.
    pub name: &'static str,
    /// What the file is, for the reference's heading.
    pub title: &'static str,
    /// Its JSON Schema (draft 2020-12).
    pub schema: Schema,
}

fn kind<T: JsonSchema>(name: &'static str, title: &'static str) -> FileKind {
    FileKind {
        name,
        title,
        schema: schemars::schema_for!(T),
    }
}

/// Every kind of input file.
pub fn file_kinds() -> Vec<FileKind> {
    vec![
        kind::<crate::ScenarioFile>("scenario", "Scenario file (`pbi run`, `pbi compare`)"),
        kind::<fe_beam::BridgeSpec>("bridge", "Bridge file: an fe-beam beam (`[beam]`)"),
        kind::<fe_beam::ModalBridgeSpec>("modal-bridge", "Bridge file: modal (`[modal]`)"),
        kind::<fe_beam::MatrixBridgeSpec>("matrix-bridge", "Bridge file: matrices (`[matrices]`)"),
        kind::<crate::sweep::SweepFile>("sweep", "Sweep file (`pbi sweep`)"),
        kind::<biodyn::Pedestrian>("pedestrian", "Pedestrian file (`[pedestrian] file`)"),
    ]
}

/// Every study's request: what the command line maps its flags to and Python its keywords
/// (the same request gives the same report), as a program gives it in JSON.
pub fn request_kinds() -> Vec<FileKind> {
    vec![
        kind::<crate::run::Request>(
            "run",
            "`run` (`pbi_study::run`): a crossing through the models",
        ),
        kind::<crate::sweep::Request>("sweep", "`sweep` (`pbi_study::sweep`): pace over F_p/F_1"),
        kind::<crate::monte_carlo::Request>(
            "monte-carlo",
            "`run --realisations`, Python's `monte_carlo` (`pbi_study::monte_carlo`): the streams drawn",
        ),
        kind::<crate::shard::Request>("merge", "`merge` (`pbi_study::shard`): shards into one run"),
        kind::<crate::check::Request>("check", "`check` (`pbi_study::check`): a guideline"),
        kind::<crate::compare::Request>(
            "compare",
            "`compare` (`pbi_study::compare`): a measured record",
        ),
        kind::<crate::identify::Request>(
            "identify",
            "`identify` (`pbi_study::identify`): a walker from its record",
        ),
        kind::<crate::modes::Request>("modes", "`modes` (`pbi_study::modes`): the bridge's modes"),
        kind::<crate::tmd::Request>("tmd", "`tmd` (`pbi_study::tmd`): a tuned mass damper"),
        kind::<crate::spectral::Request>(
            "spectrogram",
            "`spectrogram` (`pbi_study::spectral`): STFT and its track",
        ),
        kind::<crate::export::Request>(
            "export",
            "`export` (`pbi_study::export`): a bridge for other programs",
        ),
        kind::<crate::lateral::coefficients::Request>(
            "lateral-coefficients",
            "`lateral coefficients` (`pbi_study::lateral::coefficients`): a lateral walker's c_p(f), ΔM(f)",
        ),
        kind::<crate::lateral::stability::Request>(
            "lateral-stability",
            "`lateral stability` (`pbi_study::lateral::stability`): the critical crowds of the lateral modes",
        ),
    ]
}

/// The Markdown reference of these kinds: per kind, a table of every key (dotted path as the
/// file writes it, `[]` for an array of tables), its type, and its documentation.
pub fn markdown(kinds: &[FileKind]) -> String {
    page(
        "# Reference of the input files\n\nGenerated from the serde types that read the files \
         (`pbi_study::reference`; do not edit: `PBI_WRITE_REFERENCE=1 cargo test -p pbi-study \
         --test it reference` rewrites it). Every key is optional unless its type says \
         *required*. The JSON Schemas beside this page check and complete a file in an editor: \
         put `#:schema ./path/to/docs/reference/scenario.schema.json` on its first line.\n",
        "reference",
        kinds,
    )
}

/// The Markdown reference of the studies' requests ([`request_kinds`]), their schemas in
/// `reference/requests/`.
pub fn requests_markdown(kinds: &[FileKind]) -> String {
    page(
        "# Reference of the studies' requests\n\nEvery study of pbi is a request run into a \
         typed report: its module of `pbi_study` (named in each heading) has the `Request` and \
         a `run` (the sweep resolves its plan first, `sweep::plan`); the command line maps its \
         flags to the request, Python its keywords, and a program may build it, or read it from \
         JSON with these schemas. A request's errors name its keys as written here, or, for \
         settings that are a file's keys (a sweep's, a check's), as the file writes them; the \
         command line names them by its flags, Python by its keywords. Generated from the request types \
         (`pbi_study::reference`; do not edit: `PBI_WRITE_REFERENCE=1 cargo test -p pbi-study \
         --test it reference` rewrites it). Every key is optional unless its type says \
         *required*.\n",
        "reference/requests",
        kinds,
    )
}

/// A page: `intro`, then per kind its schema's link (in `folder`) and a table of its keys.
fn page(intro: &str, folder: &str, kinds: &[FileKind]) -> String {
    let mut out = String::from(intro);
    for k in kinds {
        let root = k.schema.as_value();
        out.push_str(&format!(
            "\n## {}\n\nSchema: [{}.schema.json]({folder}/{}.schema.json)\n\n| key | type | meaning |\n|---|---|---|\n",
            k.title, k.name, k.name
        ));
        let mut rows = Vec::new();
        walk(root, root, "", &mut rows);
        for (key, ty, doc) in rows {
            out.push_str(&format!("| `{key}` | {ty} | {doc} |\n"));
        }
    }
    out
}

/// The definition `value` points to, or `value` itself.
fn resolve<'a>(root: &'a Value, value: &'a Value) -> &'a Value {
    match value.get("$ref").and_then(Value::as_str) {
        Some(r) => r
            .strip_prefix("#/$defs/")
            .and_then(|name| root.get("$defs")?.get(name))
            .unwrap_or(value),
        None => value,
    }
}

/// The first paragraph of a description, on one line, safe in a table cell.
fn description(value: &Value) -> String {
    value
        .get("description")
        .and_then(Value::as_str)
        .map(|d| {
            d.split("\n\n")
                .next()
                .unwrap_or("")
                .replace('\n', " ")
                .replace('|', "\\|")
        })
        .unwrap_or_default()
}

/// The non-null alternatives of an `anyOf`/`oneOf`, or the schema itself.
fn alternatives(value: &Value) -> Vec<&Value> {
    for k in ["anyOf", "oneOf"] {
        if let Some(list) = value.get(k).and_then(Value::as_array) {
            return list
                .iter()
                .filter(|v| v.get("type").and_then(Value::as_str) != Some("null"))
                .collect();
        }
    }
    vec![value]
}

/// `value` resolved, and an `Option`'s one non-null alternative resolved in turn.
fn unwrap_option<'a>(root: &'a Value, value: &'a Value) -> &'a Value {
    let value = resolve(root, value);
    match alternatives(value).as_slice() {
        [one] if !std::ptr::eq(*one, value) => resolve(root, one),
        _ => value,
    }
}

/// The tag (`kind = "…"`) of a table that is one alternative of a tagged choice.
fn tag(table: &Value) -> Option<(String, String)> {
    table
        .get("properties")?
        .as_object()?
        .iter()
        .find_map(|(k, v)| {
            v.get("const")
                .and_then(Value::as_str)
                .map(|c| (k.clone(), c.to_string()))
        })
}

/// The allowed values of a string enum (`enum`, or alternatives that are each one `const`).
fn string_values(root: &Value, value: &Value) -> Option<Vec<String>> {
    let value = unwrap_option(root, value);
    if let Some(list) = value.get("enum").and_then(Value::as_array) {
        return Some(
            list.iter()
                .filter_map(|v| v.as_str().map(|s| format!("`\"{s}\"`")))
                .collect(),
        );
    }
    let alts = alternatives(value);
    let consts: Vec<String> = alts
        .iter()
        .filter_map(|v| {
            v.get("const")
                .and_then(Value::as_str)
                .map(|s| format!("`\"{s}\"`"))
        })
        .collect();
    (!consts.is_empty() && consts.len() == alts.len()).then_some(consts)
}

/// A short type name for a schema.
fn type_name(root: &Value, value: &Value) -> String {
    if let Some(values) = string_values(root, value) {
        return format!("one of {}", values.join(", "));
    }
    let v = unwrap_option(root, value);
    let alts = alternatives(v);
    if alts.len() > 1 {
        let tables: Vec<&Value> = alts.iter().map(|a| resolve(root, a)).collect();
        if tables.iter().all(|t| t.get("properties").is_some()) {
            let tags: Vec<(String, String)> = tables.iter().filter_map(|t| tag(t)).collect();
            return match tags.first() {
                Some((key, _)) if tags.len() == tables.len() => format!(
                    "table, by `{key}`: {}",
                    tags.iter()
                        .map(|(_, c)| format!("`\"{c}\"`"))
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
                _ => "table, one of the forms below".into(),
            };
        }
        return alts
            .iter()
            .map(|a| type_name(root, a))
            .collect::<Vec<_>>()
            .join(" or ");
    }
    let v = resolve(root, alts[0]);
    let types: Vec<&str> = match v.get("type") {
        Some(Value::String(t)) => vec![t.as_str()],
        Some(Value::Array(ts)) => ts
            .iter()
            .filter_map(Value::as_str)
            .filter(|t| *t != "null")
            .collect(),
        _ => Vec::new(),
    };
    match types.as_slice() {
        ["array"] => match v.get("items") {
            Some(items) => format!("array of {}", type_name(root, items)),
            None => "array".into(),
        },
        ["object"] => "table".into(),
        [t] => (*t).into(),
        [] if v.get("properties").is_some() => "table".into(),
        [] => "value".into(),
        ts => ts.join(" or "),
    }
}

/// The rows of `value`'s keys under `prefix`: each key's row, then its table's keys.
fn walk(root: &Value, value: &Value, prefix: &str, rows: &mut Vec<(String, String, String)>) {
    let value = resolve(root, value);
    let required: Vec<&str> = value
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    if let Some(props) = value.get("properties").and_then(Value::as_object) {
        for (name, prop) in props {
            let key = format!("{prefix}{name}");
            let target = resolve(root, prop);
            let mut doc = description(prop);
            if doc.is_empty() {
                doc = description(target);
            }
            if let Some(d) = prop.get("default").filter(|d| !d.is_null()) {
                doc.push_str(&format!(" Default: `{d}`."));
            }
            let mut ty = type_name(root, prop);
            if required.contains(&name.as_str()) {
                ty.push_str(", *required*");
            }
            rows.push((key.clone(), ty, doc.trim().to_string()));
            descend(root, prop, &key, rows);
        }
    }
}

/// The keys inside `value` (a table, an array of tables, or a tagged choice of tables).
fn descend(root: &Value, value: &Value, key: &str, rows: &mut Vec<(String, String, String)>) {
    let target = unwrap_option(root, value);
    let alts = alternatives(target);
    let tagged = alts.len() > 1;
    let start = rows.len();
    let mut tags: Vec<(String, String)> = Vec::new();
    for alt in alts {
        let alt = resolve(root, alt);
        if alt.get("properties").is_some() {
            let before = rows.len();
            walk(root, alt, &format!("{key}."), rows);
            if let Some((tag_key, tag_value)) = tag(alt).filter(|_| tagged) {
                tags.push((tag_key.clone(), tag_value.clone()));
                // The tag itself has its row in the choice's type; each variant's keys say
                // which variant they belong to.
                let tag_row = format!("{key}.{tag_key}");
                let mut i = before;
                while i < rows.len() {
                    if rows[i].0 == tag_row {
                        rows.remove(i);
                        continue;
                    }
                    let doc = &rows[i].2;
                    rows[i].2 = format!("with `{tag_key} = \"{tag_value}\"`: {doc}");
                    i += 1;
                }
            }
        } else if let Some(items) = alt.get("items") {
            descend(root, items, &format!("{key}[]"), rows);
        }
    }
    if let Some((tag_key, _)) = tags.first() {
        let values: Vec<String> = tags.iter().map(|(_, v)| format!("`\"{v}\"`")).collect();
        rows.insert(
            start,
            (
                format!("{key}.{tag_key}"),
                format!("one of {}, *required*", values.join(", ")),
                "Which form the table takes; the keys below name the form they belong to.".into(),
            ),
        );
    }
}
