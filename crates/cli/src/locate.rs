//! Finding the line and column of a key path (`robot.mass`, `reference.knots[2]`) in TOML text.

/// 1-based (line, column) of byte offset `offset` in `src`.
pub fn line_col(src: &str, offset: usize) -> (usize, usize) {
    let before = src.get(..offset.min(src.len())).unwrap_or("");
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// The byte offset of the key (or array element) at `path`, or of its nearest enclosing table
/// that the file spells out.
pub fn locate(src: &str, path: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(src.to_string()).ok()?;
    let mut item: &toml_edit::Item = doc.as_item();
    let mut found: Option<usize> = None;
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (part, None),
        };
        let Some((k, next)) = item.as_table_like().and_then(|t| t.get_key_value(key)) else {
            break;
        };
        found = k.span().map(|s| s.start).or(found);
        item = next;
        if let Some(i) = index {
            match item.as_array().and_then(|a| a.get(i)) {
                Some(v) => {
                    found = v.span().map(|s| s.start).or(found);
                }
                None => break,
            }
        }
    }
    found
}

/// The key path (`robot.mass`, `reference.kind`) whose key or value holds byte `offset`.
pub fn path_at(src: &str, offset: usize) -> Option<String> {
    let doc = toml_edit::Document::parse(src.to_string()).ok()?;
    let mut path = Vec::new();
    walk(doc.as_item(), offset, &mut path).then(|| path.join("."))
}

fn walk(item: &toml_edit::Item, offset: usize, path: &mut Vec<String>) -> bool {
    let Some(table) = item.as_table_like() else {
        return false;
    };
    for (key, _) in table.iter() {
        let Some((k, v)) = table.get_key_value(key) else { continue };
        let in_key = k.span().is_some_and(|s| s.contains(&offset));
        let in_value = v.span().is_some_and(|s| s.start <= offset && offset <= s.end);
        if in_key || in_value {
            path.push(key.to_string());
            walk(v, offset, path);
            return true;
        }
        // A table header's span does not cover its body: descend into it.
        if v.is_table() {
            path.push(key.to_string());
            if walk(v, offset, path) {
                return true;
            }
            path.pop();
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_nested_keys_and_array_elements() {
        let src = "name = \"x\"\n[robot]\nmass = -1.0\n[reference]\nkind = \"profile\"\nknots = [[0, 1, 0], [2, 1, 0]]\n";
        assert_eq!(locate(src, "robot.mass").map(|o| line_col(src, o)), Some((3, 1)));
        let o = locate(src, "reference.knots[1]").unwrap();
        assert_eq!(line_col(src, o), (6, 21));
        assert_eq!(path_at(src, locate(src, "robot.mass").unwrap()).as_deref(), Some("robot.mass"));
        assert_eq!(path_at(src, o).as_deref(), Some("reference.knots"));
        // A missing key points at its table.
        assert_eq!(locate(src, "robot.inertia").map(|o| line_col(src, o)), Some((2, 2)));
    }
}
