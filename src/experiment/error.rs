//! Why an experiment file was refused ([`ExperimentError`]), and one clean line for a YAML
//! experiment file the deserializer refused: `FILE:LINE:COLUMN: what is wrong; what the key
//! accepts`.
//!
//! serde-saphyr's own messages carry a source snippet and, for the untagged "a value or a list"
//! keys, only "data did not match any variant of untagged enum ...", which names a type from
//! inside the code and not what the user may write. So the key is found from the error's position
//! in the text, and what it accepts comes from one table.

use std::path::{Path, PathBuf};

/// Why an experiment file was refused; every message names the file, and line and column where
/// the value sits.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExperimentError {
    /// The file could not be read.
    #[error("{file}: cannot read: {reason}")]
    Read {
        /// The file.
        file: PathBuf,
        /// What the operating system said.
        reason: String,
    },
    /// Syntax, unknown keys, wrong types, or a value that parses but cannot be used.
    #[error("{file}:{line}:{column}: {reason}")]
    Value {
        /// The file.
        file: PathBuf,
        /// 1-based line.
        line: u64,
        /// 1-based column.
        column: u64,
        /// What is wrong.
        reason: String,
    },
}

/// What each key of the experiment file accepts, in the user's words.
fn accepts(path: &[String]) -> Option<&'static str> {
    let key = path.first()?.as_str();
    let parent = path.get(1).map(String::as_str);
    if parent == Some("joints") {
        return Some("an angle (radians or '30deg'), a list of angles, or {from, to, steps}");
    }
    Some(match (key, parent) {
        ("from" | "to", _) => "an angle (radians or '30deg')",
        ("steps", _) => "a whole number of at least 1",
        ("count", Some("seeds")) => "a whole number of at least 1",
        ("start", Some("seeds")) => "a whole number",
        ("json" | "svg", Some("save")) => "true or false",
        ("name", _) => "a string",
        ("output", _) => "a folder, relative to the experiment file",
        ("models", _) => "a list of {path, joints} entries",
        ("path", _) => "a model file, relative to the experiment file",
        ("joints", _) => {
            "a map from joint names to an angle, a list of angles or {from, to, steps}"
        }
        ("mu", _) => "a number or a list of numbers",
        ("seeds", _) => "a seed, a list of seeds, or {count, start}",
        ("contacts", _) => "auto, a number, or 'body=k,body=k' (or a list of these)",
        ("rule", _) => "primitive or paper (or a list of these)",
        ("min_quality_ratio", _) => "a number in (0, 1] or a list of numbers",
        ("search", _) => "paper or random (or a list of these)",
        ("torque_scale", _) => "auto or a positive number (or a list of these)",
        ("max_iterations", _) => "a whole number of at least 1",
        ("max_runs", _) => "a whole number of at least 1",
        ("spacing", _) => "a positive number",
        ("verify", _) => "a whole number (0: off)",
        ("improve", _) => "a whole number or a list of whole numbers",
        ("crosscheck", _) => "true or false",
        ("objective", _) => "first, quality or regions (or a list of these)",
        ("min_quality", _) => "a positive number or a list of numbers",
        ("candidates", _) => "a whole number of at least 1",
        ("save", _) => "{json: true|false, svg: true|false}",
        _ => return None,
    })
}

/// The keys enclosing a position, innermost first, read off the text by indentation: the key
/// written before the position on its own line, then each less indented `key:` above it. The
/// experiment format is block YAML with at most flow values, which this reads exactly.
fn key_path(text: &str, line: usize, column: usize) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let Some(cur) = line.checked_sub(1).and_then(|i| lines.get(i)) else {
        return vec![];
    };
    let mut path = Vec::new();
    let before: String = cur.chars().take(column.saturating_sub(1)).collect();
    if let Some(k) = last_key(&before) {
        path.push(k);
    }
    let mut indent = content_indent(cur);
    for l in lines[..line - 1].iter().rev() {
        let t = l.trim_start();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        let ind = content_indent(l);
        if ind < indent {
            if let Some(k) = first_key(l) {
                path.push(k);
            }
            indent = ind;
            if ind == 0 {
                break;
            }
        }
    }
    path
}

/// The column where a line's content starts, counting list dashes as indentation.
fn content_indent(line: &str) -> usize {
    let mut n = 0;
    let mut chars = line.chars().peekable();
    while let Some(&c) = chars.peek() {
        match c {
            ' ' => n += 1,
            '-' if matches!(line.chars().nth(n + 1), Some(' ') | None) => n += 1,
            _ => break,
        }
        chars.next();
    }
    n
}

fn is_key_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_' || c == '-' || c == '.'
}

/// The key of a `key: value` line.
fn first_key(line: &str) -> Option<String> {
    let t = line.trim_start().trim_start_matches("- ").trim_start();
    let (k, _) = t.split_once(':')?;
    (!k.is_empty() && k.chars().all(is_key_char)).then(|| k.to_string())
}

/// The last `key:` in a prefix of a line (block or flow).
fn last_key(prefix: &str) -> Option<String> {
    let colon = prefix.rfind(':')?;
    let head = &prefix[..colon];
    let start = head
        .char_indices()
        .rev()
        .find(|&(_, c)| !is_key_char(c))
        .map_or(0, |(i, c)| i + c.len_utf8());
    let k = &head[start..];
    (!k.is_empty()).then(|| k.to_string())
}

/// The value written at a position, cut short for the message.
fn value_at(text: &str, line: usize, column: usize) -> Option<String> {
    let cur = text.lines().nth(line.checked_sub(1)?)?;
    let v: String = cur.chars().skip(column.saturating_sub(1)).collect();
    let v = v.split(" #").next().unwrap_or("").trim();
    if v.is_empty() {
        return None;
    }
    Some(if v.chars().count() > 40 {
        format!("{}...", v.chars().take(37).collect::<String>())
    } else {
        v.to_string()
    })
}

/// The closest of the known keys, when one is close enough to be a typo.
fn did_you_mean<'a>(word: &str, known: &[&'a str]) -> Option<&'a str> {
    fn distance(a: &str, b: &str) -> usize {
        let b: Vec<char> = b.chars().collect();
        let mut row: Vec<usize> = (0..=b.len()).collect();
        for (i, ca) in a.chars().enumerate() {
            let mut prev = row[0];
            row[0] = i + 1;
            for (j, &cb) in b.iter().enumerate() {
                let cur = row[j + 1];
                row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
                prev = cur;
            }
        }
        row[b.len()]
    }
    known
        .iter()
        .map(|k| (distance(word, k), *k))
        .filter(|&(d, _)| d <= 2)
        .min()
        .map(|(_, k)| k)
}

/// The deserializer's own words without its position prefix or snippet.
fn plain_message(e: &serde_saphyr::Error) -> String {
    let text = e.without_snippet().to_string();
    let first = text.lines().next().unwrap_or("").trim();
    // "line N column M: message" or "message at line N column M".
    let first = match first.strip_prefix("line ") {
        Some(rest) => rest.split_once(": ").map_or(first, |(_, m)| m),
        None => first,
    };
    let first = first.split(" at line ").next().unwrap_or(first);
    first.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// Turns a deserializer error into one line naming the file, the position, what is wrong and
/// what the key accepts.
pub(super) fn yaml_error(text: &str, file: &Path, e: &serde_saphyr::Error) -> ExperimentError {
    let (line, column) = e
        .location()
        .map_or((0, 0), |l| (l.line() as usize, l.column() as usize));
    let path = key_path(text, line, column);
    let reason = match e.without_snippet() {
        serde_saphyr::Error::SerdeUnknownField {
            field, expected, ..
        } => match did_you_mean(field, expected) {
            Some(k) => format!("unknown key '{field}'; did you mean '{k}'?"),
            None if expected.join(", ").len() <= 120 => {
                format!(
                    "unknown key '{field}'; expected one of {}",
                    expected.join(", ")
                )
            }
            None => format!("unknown key '{field}'"),
        },
        serde_saphyr::Error::SerdeMissingField { field, .. } => {
            let want = accepts(&[field.to_string()]).unwrap_or("a value");
            format!("missing key '{field}'; {field}: {want}")
        }
        // Syntax errors are the parser's to describe; every other refusal is a value the key
        // cannot take.
        serde_saphyr::Error::ExternalMessage { .. } | serde_saphyr::Error::Eof { .. } => {
            plain_message(e)
        }
        _ => match (path.first(), accepts(&path)) {
            (Some(key), Some(want)) => {
                let shown = if path.get(1).map(String::as_str) == Some("joints") {
                    format!("joint '{key}'")
                } else {
                    key.clone()
                };
                match value_at(text, line, column) {
                    Some(v) => format!("{shown}: cannot use {v}; {shown} takes {want}"),
                    None => format!("{shown}: no value; {shown} takes {want}"),
                }
            }
            _ => plain_message(e),
        },
    };
    ExperimentError::Value {
        file: file.to_path_buf(),
        line: line as u64,
        column: column as u64,
        reason,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_found_by_indentation() {
        let text =
            "name: x\nmodels:\n  - path: a.urdf\n    joints:\n      pivot: {from: 0}\nmu: [1, x]\n";
        assert_eq!(key_path(text, 5, 14), vec!["pivot", "joints", "models"]);
        assert_eq!(key_path(text, 6, 5), vec!["mu"]);
        assert_eq!(key_path(text, 3, 11), vec!["path", "models"]);
    }

    #[test]
    fn typos_are_matched() {
        assert_eq!(did_you_mean("muu", &["mu", "models", "name"]), Some("mu"));
        assert_eq!(did_you_mean("zzzzzz", &["mu", "models"]), None);
    }
}
