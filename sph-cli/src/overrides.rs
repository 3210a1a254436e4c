//! `--set key=value`: dotted paths into the scene table.

use crate::error::{CliError, input};

/// Applies one `KEY=VALUE` to the scene table. VALUE is TOML (`0.5`,
/// `[0, -2]`, `"spiky"`, `{ type = "none" }`); a bare word of letters,
/// digits, `-`, `_` and `.` (`spiky`, `dam-break`) is taken as a string;
/// anything else that is not TOML is an error. Types are checked when the
/// scene is deserialised.
pub fn apply_set(table: &mut toml::Table, arg: &str) -> Result<(), CliError> {
    let Some((key, raw)) = arg.split_once('=') else {
        return Err(input(format!(
            "--set `{arg}`: expected KEY=VALUE, e.g. --set physics.gravity=[0,-2]"
        )));
    };
    let key = key.trim();
    let raw = raw.trim();
    let value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(raw.to_owned())),
        Err(_) if is_bare_word(raw) => toml::Value::String(raw.to_owned()),
        Err(e) => {
            return Err(input(format!(
                "--set {key}: `{}` is not a TOML value ({}); write numbers as 0.5 or 1e-3, \
                 arrays as [0, -2], strings in quotes as '\"text\"'",
                cut(raw, 60),
                e.message().trim_end()
            )));
        }
    };
    let parts: Vec<&str> = key.split('.').collect();
    if parts.iter().any(|p| p.is_empty()) {
        return Err(input(format!("--set {key}: empty path segment")));
    }
    let mut current = table;
    for (n, part) in parts.iter().enumerate() {
        let last = n + 1 == parts.len();
        let (name, index) = match part.split_once('[') {
            Some((name, rest)) => {
                let idx = rest.strip_suffix(']').and_then(|i| i.parse::<usize>().ok());
                let Some(idx) = idx else {
                    return Err(input(format!(
                        "--set {key}: bad index in `{part}`, expected name[N]"
                    )));
                };
                (name, Some(idx))
            }
            None => (*part, None),
        };
        match index {
            None if last => {
                current.insert(name.to_owned(), value);
                return Ok(());
            }
            None => {
                let entry = current
                    .entry(name.to_owned())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
                current = entry
                    .as_table_mut()
                    .ok_or_else(|| input(format!("--set {key}: `{name}` is not a table")))?;
            }
            Some(i) => {
                let array = current
                    .get_mut(name)
                    .and_then(toml::Value::as_array_mut)
                    .ok_or_else(|| {
                        input(format!(
                            "--set {key}: `{name}` is not an array in this scene"
                        ))
                    })?;
                let len = array.len();
                let item = array.get_mut(i).ok_or_else(|| {
                    input(format!(
                        "--set {key}: `{name}` has {len} entries, index {i} is out of range"
                    ))
                })?;
                if last {
                    *item = value;
                    return Ok(());
                }
                current = item
                    .as_table_mut()
                    .ok_or_else(|| input(format!("--set {key}: `{name}[{i}]` is not a table")))?;
            }
        }
    }
    Ok(())
}

/// Whether `raw` is a plain word, taken as a string without quotes.
fn is_bare_word(raw: &str) -> bool {
    !raw.is_empty()
        && raw
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'))
        && raw.chars().any(|c| c.is_ascii_alphabetic())
}

/// At most `n` characters of `s`, with `...` where cut.
fn cut(s: &str, n: usize) -> String {
    if s.chars().count() <= n {
        s.to_owned()
    } else {
        format!("{}...", s.chars().take(n).collect::<String>())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sets_nested_indexed_and_typed_values() {
        let mut t: toml::Table =
            toml::from_str("[[fluid]]\nspacing = 0.1\n[physics]\ngravity = [0.0, -1.0]\n").unwrap();
        apply_set(&mut t, "fluid[0].spacing=0.2").unwrap();
        apply_set(&mut t, "physics.gravity=[1, 0]").unwrap();
        apply_set(&mut t, "physics.gravity[1]=-3.5").unwrap();
        apply_set(&mut t, "name=seed").unwrap();
        assert_eq!(t["fluid"][0]["spacing"].as_float(), Some(0.2));
        assert_eq!(t["physics"]["gravity"][1].as_float(), Some(-3.5));
        assert_eq!(t["name"].as_str(), Some("seed"));
        assert!(
            apply_set(&mut t, "fluid[3].spacing=1")
                .unwrap_err()
                .to_string()
                .contains("index 3")
        );
        assert!(apply_set(&mut t, "nonsense").is_err());
        // Not TOML and not a plain word: an error, not a string.
        for bad in ["physics.rest_density=[1,", "name=a b", "x={", "x=\"open"] {
            let e = apply_set(&mut t, bad).unwrap_err().to_string();
            assert!(e.contains("is not a TOML value"), "{bad}: {e}");
        }
        apply_set(&mut t, "physics.kernels.density=cubic-spline").unwrap();
        assert_eq!(
            t["physics"]["kernels"]["density"].as_str(),
            Some("cubic-spline")
        );
    }
}
