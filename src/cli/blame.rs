//! The keys of a preset file that a refusal blames: of the keys the file
//! writes with another value than its reference (the built-in it is named
//! after, else `default`; see `gearscope::preset::reference_of`), those whose
//! reverting alone lets the run pass. A refusal of a file with no `--set`
//! names them with their lines, as a refusal of a `--set` names the
//! assignment.

use std::path::Path;

use gearscope::numfmt::{clean, msg_num};
use gearscope::preset::{FileKey, Preset, differing_keys, reference_of, reverted};

/// Most keys of a file tried (each costs one check of the run).
pub const MAX_TRIED: usize = 24;

/// The keys of a preset file that a refusal blames.
#[derive(Debug)]
pub struct FileBlame {
    /// The file, as printed.
    pub file: String,
    /// The reference built-in's name.
    pub reference: String,
    /// The reference itself.
    pub reference_preset: Preset,
    /// The blamed keys, in file order.
    pub keys: Vec<FileKey>,
}

impl FileBlame {
    /// `key = value (the built-in R has v)` of the first blamed key, and
    /// `FILE:LINE` where it is written.
    pub fn lead(&self, p: &Preset) -> Option<(String, String)> {
        let k = self.keys.first()?;
        let show = |x: &Preset| match (x.get_f64(&k.key), x.get(&k.key)) {
            (Some(v), _) => msg_num(v),
            (None, Some(v)) => clean(&v.to_string()),
            (None, None) => "none".into(),
        };
        Some((
            format!(
                "{} = {} (the built-in {} has {})",
                k.key,
                show(p),
                self.reference,
                show(&self.reference_preset)
            ),
            format!("{}:{}", self.file, k.line),
        ))
    }

    /// `"; reverting KEY (line N), … alone would also pass"` for the blamed
    /// keys after the first, or nothing.
    pub fn others(&self) -> String {
        if self.keys.len() < 2 {
            return String::new();
        }
        let list: Vec<String> = self.keys[1..]
            .iter()
            .map(|k| format!("{} (line {})", k.key, k.line))
            .collect();
        format!(
            "; reverting {} to the built-in {}'s value alone would also pass",
            list.join(" or "),
            self.reference
        )
    }
}

/// For `spec` a preset file (and `None` otherwise): the keys it writes
/// differently from its reference, of those `keep` accepts, whose reverting
/// alone makes `fits` hold ([`MAX_TRIED`] tried at most).
pub fn file_keys_that_fix(
    spec: &str,
    p: &Preset,
    keep: impl Fn(&str) -> bool,
    fits: impl Fn(&Preset) -> bool,
) -> Option<FileBlame> {
    let path = Path::new(spec);
    if !path.is_file() {
        return None;
    }
    let text = gearscope::input_file::read_text(path).ok()?;
    let (reference_preset, reference) = reference_of(p);
    let keys = differing_keys(&text, p, &reference_preset)
        .into_iter()
        .filter(|k| keep(&k.key))
        .take(MAX_TRIED)
        .filter(|k| reverted(&text, &k.key, &reference_preset).is_some_and(|q| fits(&q)))
        .collect();
    Some(FileBlame {
        file: clean(&path.display().to_string()),
        reference,
        reference_preset,
        keys,
    })
}
