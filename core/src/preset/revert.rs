//! What a preset file sets, against a reference preset: the keys the file
//! writes with another value than the reference (in file order, with their
//! lines), and the file's preset with one of them reverted to the
//! reference's value (or removed where the reference has none). A refusal
//! of a preset file (a derived quantity out of range, a run over its work
//! budget) names the key of the file without which it would pass, as a
//! refusal of a `--set` names the assignment.
//!
//! Conventions: keys are dotted registry keys (`tooth_form.addendum_coefficient`,
//! `materials.steel.poisson_ratio`); lines are 1-based. The reference is the
//! built-in preset the file is named after (a copy keeps its `name`), else
//! the built-in `default`.

use toml_edit::{DocumentMut, Item};

use super::parse::{Origin, line_of_offset};
use super::registry::key_spec;
use super::schema::Preset;

/// A key that a preset file writes, and its line.
#[derive(Debug, Clone, PartialEq)]
pub struct FileKey {
    /// The dotted key.
    pub key: String,
    /// The 1-based line of its value.
    pub line: usize,
}

/// The reference of a preset file: the built-in named like it, else
/// `default`; and that built-in's name.
pub fn reference_of(preset: &Preset) -> (Preset, String) {
    match Preset::builtin(&preset.name) {
        Ok(p) => (p, preset.name.clone()),
        Err(_) => (Preset::default(), "default".into()),
    }
}

/// Every registry key written in `text` (leaf values), in file order.
pub fn written_keys(text: &str) -> Vec<FileKey> {
    fn walk(item: &Item, prefix: &str, text: &str, out: &mut Vec<FileKey>) {
        let Some(table) = item.as_table_like() else {
            return;
        };
        for (k, v) in table.iter() {
            let key = if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            };
            if v.is_table_like() {
                walk(v, &key, text, out);
            } else if let Some(span) = v.span()
                && key_spec(&key).is_some()
            {
                let line = line_of_offset(text, span.start);
                out.push(FileKey { key, line });
            }
        }
    }
    let Ok(doc) = toml_edit::Document::parse(text.to_string()) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    walk(doc.as_item(), "", text, &mut out);
    out.sort_by_key(|k| k.line);
    out
}

/// The keys written in `text` whose value in `preset` (the file's preset)
/// differs from `reference`'s.
pub fn differing_keys(text: &str, preset: &Preset, reference: &Preset) -> Vec<FileKey> {
    written_keys(text)
        .into_iter()
        .filter(|k| k.key != "name" && k.key != "description")
        .filter(|k| preset.get(&k.key) != reference.get(&k.key))
        .collect()
}

/// The preset of `text` with `key` set to `reference`'s value (removed when
/// the reference has none); `None` when that text is not a valid preset.
pub fn reverted(text: &str, key: &str, reference: &Preset) -> Option<Preset> {
    let mut doc: DocumentMut = text.parse().ok()?;
    let parts: Vec<&str> = key.split('.').collect();
    let (leaf, path) = parts.split_last()?;
    let mut table = doc.as_table_mut() as &mut dyn toml_edit::TableLike;
    for part in path {
        table = table.get_mut(part)?.as_table_like_mut()?;
    }
    match reference.get(key) {
        Some(v) => {
            let value: toml_edit::Value = v.to_string().parse().ok()?;
            *table.get_mut(leaf)? = Item::Value(value);
        }
        None => {
            table.remove(leaf)?;
        }
    }
    Preset::from_toml_str(&doc.to_string(), &Origin::Memory).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spur_with(addendum: &str) -> String {
        Preset::builtin_text("spur-steel-20-20").unwrap().replace(
            "addendum_coefficient = 1.0",
            &format!("addendum_coefficient = {addendum}"),
        )
    }

    #[test]
    fn a_copied_builtin_differs_in_the_edited_key_alone() {
        let text = spur_with("0.9");
        let p = Preset::from_toml_str(&text, &Origin::Memory).unwrap();
        let (reference, name) = reference_of(&p);
        assert_eq!(name, "spur-steel-20-20");
        let diff = differing_keys(&text, &p, &reference);
        let line = text
            .lines()
            .position(|l| l.starts_with("addendum_coefficient"))
            .unwrap()
            + 1;
        assert_eq!(
            diff,
            vec![FileKey {
                key: "tooth_form.addendum_coefficient".into(),
                line
            }]
        );
        let back = reverted(&text, &diff[0].key, &reference).unwrap();
        assert_eq!(back.tooth_form.addendum_coefficient, 1.0);
        assert_eq!(back.to_toml_string(), reference.to_toml_string());
    }

    #[test]
    fn a_key_the_reference_lacks_is_removed_and_material_keys_are_found() {
        let text = format!(
            "{}\n[stiffness]\nkm_n_per_m = 1e13\n",
            Preset::builtin_text("default")
                .unwrap()
                .replace("poisson_ratio = 0.269", "poisson_ratio = 0.27")
        );
        let p = Preset::from_toml_str(&text, &Origin::Memory).unwrap();
        let (reference, name) = reference_of(&p);
        assert_eq!(name, "default");
        let keys: Vec<String> = differing_keys(&text, &p, &reference)
            .into_iter()
            .map(|k| k.key)
            .collect();
        assert!(
            keys.contains(&"stiffness.km_n_per_m".to_string()),
            "{keys:?}"
        );
        assert!(
            keys.iter()
                .any(|k| k.starts_with("materials.") && k.ends_with(".poisson_ratio")),
            "{keys:?}"
        );
        let back = reverted(&text, "stiffness.km_n_per_m", &reference).unwrap();
        assert_eq!(back.stiffness.km_n_per_m, None);
        assert!(reverted("not toml [", "stiffness.km_n_per_m", &reference).is_none());
    }
}
