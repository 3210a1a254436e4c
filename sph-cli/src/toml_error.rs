//! TOML errors as a reader wants them: the file, line and column, the
//! field's full path where serde's buffering of tagged tables (`[boundary.
//! model]` with `type = ...`) lost it, and an excerpt of the line cut to a
//! readable width (a 2.6 MB line is not echoed whole).

use crate::locate::{line_col, locate};

/// Widest excerpt of a line shown under a message, in characters.
pub const EXCERPT: usize = 100;

/// `origin: [path (]line L, column C[)]: message`, with an excerpt of the
/// line and a caret under the column.
pub fn describe(origin: &str, text: &str, e: &toml::de::Error) -> String {
    let message = e.message().trim_end();
    let start = e.span().map(|s| s.start.min(text.len()));
    // A span on a table (a header, or an inline table) is where serde's
    // tagged enums report a field's error: find the field by its value.
    let on_table = start.is_some_and(|s| {
        let rest = text[s..].trim_start();
        rest.starts_with('[') || rest.starts_with('{')
    });
    let field = match (on_table, start) {
        (true, Some(s)) => toml::from_str::<toml::Table>(text).ok().and_then(|doc| {
            // The first field holding the value after the table's start.
            fields_with_value(&toml::Value::Table(doc), message)
                .into_iter()
                .filter_map(|p| {
                    let (line, col) = locate(text, &p)?;
                    let at = offset_of(text, line, col);
                    (at >= s).then_some((at, p))
                })
                .min()
                .map(|(_, p)| p)
        }),
        _ => None,
    };
    let (head, at) = match &field {
        Some(path) => match locate(text, path) {
            Some((line, col)) => (
                format!("{path} (line {line}, column {col})"),
                Some(offset_of(text, line, col)),
            ),
            None => (path.clone(), start),
        },
        None => match start {
            Some(s) => {
                let (line, col) = line_col(text, s);
                (format!("line {line}, column {col}"), Some(s))
            }
            None => (String::new(), None),
        },
    };
    let mut out = if head.is_empty() {
        format!("{origin}: {message}")
    } else {
        format!("{origin}: {head}: {message}")
    };
    if let Some(s) = at {
        out.push('\n');
        out.push_str(&excerpt(text, s));
    }
    out
}

/// Byte offset of 1-based `line` and `col` (in characters).
fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let line_start: usize = text
        .split_inclusive('\n')
        .take(line.saturating_sub(1))
        .map(str::len)
        .sum();
    let rest = &text[line_start.min(text.len())..];
    line_start
        + rest
            .char_indices()
            .nth(col.saturating_sub(1))
            .map_or(rest.len(), |(i, _)| i)
}

/// The line holding byte `at`, at most [`EXCERPT`] characters of it around
/// `at` (`...` where cut), and a caret under `at`.
pub fn excerpt(text: &str, at: usize) -> String {
    let at = at.min(text.len());
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let line: Vec<char> = text[start..end].trim_end_matches('\r').chars().collect();
    let col = text[start..at].chars().count();
    let from = col
        .saturating_sub(EXCERPT / 2)
        .min(line.len().saturating_sub(EXCERPT));
    let to = (from + EXCERPT).min(line.len());
    let mut shown: String = line[from..to].iter().collect();
    let mut caret = col - from;
    if from > 0 {
        shown.insert_str(0, "...");
        caret += 3;
    }
    if to < line.len() {
        shown.push_str("...");
    }
    format!("  | {shown}\n  | {}^", " ".repeat(caret))
}

/// The one leaf of `doc` whose value is the one `message` quotes
/// (`invalid type: string "x", expected f64`), as a field path.
pub fn field_with_value(doc: &toml::Value, message: &str) -> Option<String> {
    let mut found = fields_with_value(doc, message);
    (found.len() == 1).then(|| found.remove(0))
}

/// Every leaf of `doc` whose value is the one `message` quotes.
fn fields_with_value(doc: &toml::Value, message: &str) -> Vec<String> {
    let Some(quoted) = message
        .strip_prefix("invalid type: ")
        .or_else(|| message.strip_prefix("invalid value: "))
    else {
        return Vec::new();
    };
    let quoted = quoted.split(", expected").next().unwrap_or(quoted).trim();
    let mut found = Vec::new();
    leaves(doc, String::new(), &mut |path, v| {
        if describes(quoted, v) {
            found.push(path.to_owned());
        }
    });
    found
}

/// Whether serde's description of a value (`string "x"`, `integer `5``,
/// `floating point `1.5``, `boolean `true``) is `v`.
fn describes(quoted: &str, v: &toml::Value) -> bool {
    match v {
        toml::Value::String(s) => quoted == format!("string {s:?}"),
        toml::Value::Integer(i) => quoted == format!("integer `{i}`"),
        toml::Value::Float(f) => quoted == format!("floating point `{f}`"),
        toml::Value::Boolean(b) => quoted == format!("boolean `{b}`"),
        _ => false,
    }
}

/// Calls `f` with every leaf's path (`a.b[2].c`) and value.
fn leaves(v: &toml::Value, path: String, f: &mut dyn FnMut(&str, &toml::Value)) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                let p = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                leaves(x, p, f);
            }
        }
        toml::Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                leaves(x, format!("{path}[{i}]"), f);
            }
        }
        leaf => f(&path, leaf),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> String {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Doc {
            boundary: Boundary,
        }
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Boundary {
            model: Model,
        }
        #[derive(Debug, serde::Deserialize)]
        #[serde(tag = "type")]
        #[allow(dead_code)]
        enum Model {
            #[serde(rename = "penalty")]
            Penalty { stiffness: f64 },
        }
        let e = toml::from_str::<Doc>(text).unwrap_err();
        describe("s.toml", text, &e)
    }

    #[test]
    fn a_tagged_tables_field_is_named_with_its_line() {
        let m = error("[boundary.model]\ntype = \"penalty\"\nstiffness = \"x\"\n");
        assert!(
            m.starts_with(
                "s.toml: boundary.model.stiffness (line 3, column 13): invalid type: string \"x\""
            ),
            "{m}"
        );
        // The same value elsewhere, before the table, is not taken.
        let m = error("name = \"x\"\n[boundary.model]\ntype = \"penalty\"\nstiffness = \"x\"\n");
        assert!(
            m.contains("boundary.model.stiffness (line 4, column 13)"),
            "{m}"
        );
        let m = error("[boundary]\nmodel = { type = \"penalty\", stiffness = true }\n");
        assert!(m.contains("boundary.model.stiffness (line 2"), "{m}");
    }

    #[test]
    fn long_lines_are_cut_around_the_column() {
        let long = format!("a = [{}", "1, ".repeat(1_000_000));
        let e = toml::from_str::<toml::Table>(&long).unwrap_err();
        let m = describe("s.toml", &long, &e);
        assert!(m.len() < 400, "{} characters", m.len());
        assert!(m.contains("..."), "{m}");
        let short = excerpt("x = 1\nyy = oops\n", 11);
        assert_eq!(short, "  | yy = oops\n  |      ^");
    }
}
