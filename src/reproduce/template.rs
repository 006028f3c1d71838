//! A tiny text template: named blocks in one file, `{{name}}` placeholders.
//!
//! Conventions:
//! - A template file holds blocks, each introduced by a line
//!   `<!-- block: NAME -->`; the block is every line after it up to the next
//!   such line or the end of the file, each line ending in `\n`. Text before
//!   the first block (a comment for the editor) is ignored.
//! - [`fill`] replaces every `{{name}}` by its value in one pass: a value is
//!   never expanded again, and a placeholder without a value is left as it is
//!   (the tests render every block and check that none is left).
//! - Pure functions over `&'static str` files included with `include_str!`.

/// The marker that opens a block.
const MARKER: &str = "<!-- block: ";

/// The block `name` of `file`, each line ending in `\n`; `""` if there is no
/// such block.
pub(super) fn block(file: &'static str, name: &str) -> &'static str {
    let mut start = None;
    let mut offset = 0;
    for line in file.split_inclusive('\n') {
        let here = offset;
        offset += line.len();
        let Some(rest) = line.strip_prefix(MARKER) else {
            continue;
        };
        if let Some(s) = start {
            return &file[s..here];
        }
        if rest.trim_end().trim_end_matches("-->").trim() == name {
            start = Some(offset);
        }
    }
    start.map_or("", |s| &file[s..])
}

/// [`block`] without its final newline, for text that goes inside a line.
pub(super) fn inline(file: &'static str, name: &str) -> &'static str {
    let b = block(file, name);
    b.strip_suffix('\n').unwrap_or(b)
}

/// Replace each `{{name}}` of `template` by the value of `name` in `vars`.
pub(super) fn fill(template: &str, vars: &[(&str, &str)]) -> String {
    let mut out = String::with_capacity(template.len() + 256);
    let mut rest = template;
    while let Some(open) = rest.find("{{") {
        out.push_str(&rest[..open]);
        let after = &rest[open + 2..];
        let value = after
            .find("}}")
            .and_then(|close| Some((close, vars.iter().find(|(k, _)| *k == &after[..close])?)));
        match value {
            Some((close, (_, v))) => {
                out.push_str(v);
                rest = &after[close + 2..];
            }
            None => {
                out.push_str("{{");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const FILE: &str =
        "note for the editor\n<!-- block: a -->\nline {{x}}\n\n<!-- block: b -->\n (tail)\n";

    #[test]
    fn blocks_are_the_lines_between_markers() {
        assert_eq!(block(FILE, "a"), "line {{x}}\n\n");
        assert_eq!(block(FILE, "b"), " (tail)\n");
        assert_eq!(inline(FILE, "b"), " (tail)");
        assert_eq!(block(FILE, "missing"), "");
    }

    #[test]
    fn fill_replaces_known_placeholders_once() {
        assert_eq!(
            fill("a {{x}} b {{y}}", &[("x", "1"), ("y", "{{x}}")]),
            "a 1 b {{x}}"
        );
        assert_eq!(fill("{{unknown}} {{x}}", &[("x", "2")]), "{{unknown}} 2");
        assert_eq!(fill("open {{ and }} close", &[]), "open {{ and }} close");
        assert_eq!(fill("{{x", &[("x", "1")]), "{{x");
        assert_eq!(fill("", &[]), "");
    }
}
