//! Line and column of a field path (`fluid[0].spacing`) in a TOML text.

use toml::de::{DeTable, DeValue};

/// One step of a field path.
enum Segment<'a> {
    Key(&'a str),
    Index(usize),
}

/// Splits `a.b[2].c` into keys and indices.
fn segments(path: &str) -> Vec<Segment<'_>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = part.split_once('[').map_or((part, ""), |(k, r)| (k, r));
        if !key.is_empty() {
            out.push(Segment::Key(key));
        }
        while let Some((idx, tail)) = rest.split_once(']') {
            if let Ok(i) = idx.parse() {
                out.push(Segment::Index(i));
            }
            rest = tail.strip_prefix('[').unwrap_or(tail);
        }
    }
    out
}

/// 1-based line and column of byte `offset` in `text`.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, col)
}

/// Where the deepest existing part of `path` is written in `text`, if the
/// text parses and the path's first key is in it.
pub fn locate(text: &str, path: &str) -> Option<(usize, usize)> {
    let doc = DeTable::parse(text).ok()?;
    let mut table: Option<&DeTable<'_>> = Some(doc.get_ref());
    let mut value: Option<&DeValue<'_>> = None;
    let mut span = None;
    for seg in segments(path) {
        let next = match (seg, table, value) {
            (Segment::Key(k), Some(t), _) => t
                .iter()
                .find(|(key, _)| key.get_ref().as_ref() == k)
                .map(|(_, v)| v),
            (Segment::Index(i), _, Some(DeValue::Array(a))) => a.get(i),
            _ => None,
        };
        let Some(next) = next else { break };
        span = Some(next.span().start);
        value = Some(next.get_ref());
        table = match next.get_ref() {
            DeValue::Table(t) => Some(t),
            _ => None,
        };
    }
    span.map(|s| line_col(text, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_and_indexed_fields() {
        let text = "name = \"x\"\n[[fluid]]\nspacing = 0.1\n[[fluid]]\nspacing = -1\n[physics]\ngravity = [0.0, 1.0]\n";
        assert_eq!(locate(text, "fluid[1].spacing"), Some((5, 11)));
        assert_eq!(locate(text, "physics.gravity[1]"), Some((7, 17)));
        assert_eq!(locate(text, "name"), Some((1, 8)));
        assert_eq!(locate(text, "time.duration"), None);
    }
}
