//! Saving a preset the way an editor would: the file's comments, blank lines
//! and key order stay (toml_edit's document API); only the values that
//! changed are rewritten, keys the preset no longer has are dropped and new
//! ones appended. The text is written to a unique temporary file in the
//! target folder, fsynced, renamed over the target, and the folder fsynced
//! (the application's one atomic write, [`gearscope::atomic_write`]).

use std::path::Path;

use gearscope::preset::{Origin, Preset};
use toml_edit::{DocumentMut, Item, Table, Value};

/// The text of `preset`, laid out like `template` (a preset file's text) when
/// there is one. Falls back to the plain serialisation if the template does
/// not parse or the merged text would not read back as exactly `preset`.
pub fn preset_text(preset: &Preset, template: Option<&str>) -> String {
    let fresh = preset.to_toml_string();
    let Some(mut doc) = template.and_then(|t| t.parse::<DocumentMut>().ok()) else {
        return fresh;
    };
    let Ok(new) = fresh.parse::<DocumentMut>() else {
        return fresh;
    };
    merge_table(doc.as_table_mut(), new.as_table());
    let out = doc.to_string();
    match Preset::from_toml_str(&out, &Origin::Memory) {
        Ok(p) if p == *preset => out,
        _ => fresh,
    }
}

/// Make `old` hold the keys and values of `new`, keeping `old`'s comments,
/// formatting and order.
fn merge_table(old: &mut Table, new: &Table) {
    let gone: Vec<String> = old
        .iter()
        .filter(|(k, _)| !new.contains_key(k))
        .map(|(k, _)| k.to_string())
        .collect();
    for k in gone {
        old.remove(&k);
    }
    for (k, item) in new.iter() {
        match (old.get_mut(k), item) {
            (Some(Item::Table(o)), Item::Table(n)) => merge_table(o, n),
            (Some(Item::Value(o)), Item::Value(n)) => {
                if !same_value(o, n) {
                    let decor = o.decor().clone();
                    *o = n.clone();
                    *o.decor_mut() = decor;
                }
            }
            (Some(o), n) => *o = n.clone(),
            (None, n) => {
                old.insert(k, n.clone());
            }
        }
    }
}

/// Equal as values (so `1e3` and `1000.0` are the same and keep the spelling).
fn same_value(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Float(x), Value::Float(y)) => x.value() == y.value(),
        (Value::Integer(x), Value::Integer(y)) => x.value() == y.value(),
        (Value::String(x), Value::String(y)) => x.value() == y.value(),
        (Value::Boolean(x), Value::Boolean(y)) => x.value() == y.value(),
        _ => {
            let bare = |v: &Value| v.clone().decorated("", "").to_string();
            bare(a) == bare(b)
        }
    }
}

/// Write `data` to `path` through the application's one atomic write
/// ([`gearscope::atomic_write`]: a unique temporary file in the same folder,
/// fsync, rename, fsync of the folder). A saved preset only ever replaces a
/// regular file: an existing `path` of any other kind (a device included) is
/// refused.
pub fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    if let Ok(m) = std::fs::symlink_metadata(path)
        && !m.file_type().is_file()
    {
        return Err(std::io::Error::other(format!(
            "{} exists and is not a regular file",
            path.display()
        )));
    }
    gearscope::atomic_write::write_atomic(path, data).map_err(|e| match e {
        gearscope::atomic_write::WriteError::Io { source, .. } => source,
        other => std::io::Error::other(other.to_string()),
    })
}

/// Save `preset` to `path`, laid out like `template`.
pub fn save_preset(preset: &Preset, path: &Path, template: Option<&str>) -> std::io::Result<()> {
    write_atomic(path, preset_text(preset, template).as_bytes())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEMPLATE: &str = "# my lab pair\nversion = 1\n\n[operating]\n# measured on the rig\nspeed_rpm = 1e3 # nominal\nbacklash_mm = 0.5\n";

    fn template_preset() -> Preset {
        // The template's values on the default preset.
        let mut p = Preset::default();
        p.set("operating.speed_rpm", "1000").unwrap();
        p.set("operating.backlash_mm", "0.5").unwrap();
        p
    }

    #[test]
    fn comments_order_and_spelling_stay_and_changed_values_change() {
        let mut p = template_preset();
        p.set("operating.backlash_mm", "0.61").unwrap();
        let text = preset_text(&p, Some(TEMPLATE));
        for kept in [
            "# my lab pair\nversion = 1\n",
            "# measured on the rig\nspeed_rpm = 1e3 # nominal\n",
        ] {
            assert!(text.contains(kept), "{kept:?} lost:\n{text}");
        }
        assert!(text.contains("backlash_mm = 0.61"), "{text}");
        assert!(!text.contains("backlash_mm = 0.5\n"), "{text}");
        // speed before backlash, as in the file.
        assert!(text.find("speed_rpm").unwrap() < text.find("backlash_mm").unwrap());
        // And it reads back as the preset.
        assert_eq!(Preset::from_toml_str(&text, &Origin::Memory).unwrap(), p);
    }

    #[test]
    fn a_broken_template_falls_back_to_the_plain_text() {
        let p = template_preset();
        assert_eq!(preset_text(&p, Some("[operating")), p.to_toml_string());
        assert_eq!(preset_text(&p, None), p.to_toml_string());
    }

    #[test]
    fn writes_replace_the_file_and_leave_no_temporary_behind() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("sub").join("lab.toml");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        let names: Vec<_> = std::fs::read_dir(path.parent().unwrap())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![std::ffi::OsString::from("lab.toml")]);
        // A directory at the path is refused, not replaced.
        let err = write_atomic(dir.path().join("sub").as_path(), b"x").unwrap_err();
        assert!(err.to_string().contains("not a regular file"), "{err}");
        // Many threads at once: unique temporaries, one whole file at the end.
        std::thread::scope(|s| {
            for i in 0..8 {
                let path = &path;
                s.spawn(move || write_atomic(path, format!("writer {i}").as_bytes()).unwrap());
            }
        });
        assert!(
            std::fs::read_to_string(&path)
                .unwrap()
                .starts_with("writer ")
        );
    }
}
