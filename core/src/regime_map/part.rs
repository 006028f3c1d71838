//! Map documents and parts: what a (partial) map records about itself, so
//! that parts computed on different machines can be checked and merged, and
//! a killed run resumed.
//!
//! # Conventions
//!
//! * A [`MapDocument`] is a header ([`MapHeader`]: the map's axes and
//!   direction, the gearscope version, the preset's canonical text and its
//!   [`hash`](super::hash)), the rows it holds and their cells. A complete map
//!   is a document holding every row and no `shard`; a shard's part is the
//!   same with `shard = {index, count}` and only its rows.
//! * Two documents belong to the same map when their headers are equal
//!   ([`same_map`]); [`merge`] refuses anything else, a row present twice
//!   with different cells, and an incomplete union.
//! * Cells are in ascending row order, each row's cells in sweep order; the
//!   merged map of the parts is therefore the very document the single
//!   process writes ([`MapDocument::to_json`] is deterministic, floats are
//!   written in shortest round-trip form and read back exactly).
//! * The JSON text has the header fields first and then `cells`, one cell
//!   per line. A checkpoint ([`checkpoint_header_line`], [`checkpoint_row_line`])
//!   is JSON lines: the header, then one row per line, appended as rows
//!   finish; a torn last line is ignored on reading ([`read_checkpoint`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::hash::{preset_hash, text_hash};
use super::{Cell, MapSpec, Row, RowStats};
use crate::preset::{Preset, key_spec};

/// The `format` field of every map document.
pub const FORMAT: &str = "gearscope-map";
/// The document format version.
pub const VERSION: u32 = 1;

/// Which shard a part is (0-based index).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based shard index, `< count`.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

/// What identifies a map.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapHeader {
    /// Always [`FORMAT`].
    pub format: String,
    /// Always [`VERSION`].
    pub version: u32,
    /// Version of the gearscope library that computed it.
    pub gearscope: String,
    /// Axes and direction.
    pub map: MapSpec,
    /// Units of the x and y keys ("" for none).
    pub units: [String; 2],
    /// The preset's name.
    pub preset_name: String,
    /// FNV-1a 64 of `preset_toml`, 16 hex digits.
    pub preset_hash: String,
    /// The preset's values of the x and y keys (its point on the map).
    pub preset_point: [Option<f64>; 2],
    /// The preset's canonical TOML text.
    pub preset_toml: String,
}

impl MapHeader {
    /// The header of the map `spec` of `preset`.
    pub fn new(preset: &Preset, spec: &MapSpec) -> Self {
        let unit = |k: &str| key_spec(k).map_or("", |s| s.unit).to_string();
        MapHeader {
            format: FORMAT.into(),
            version: VERSION,
            gearscope: env!("CARGO_PKG_VERSION").into(),
            map: spec.clone(),
            units: [unit(&spec.x.key), unit(&spec.y.key)],
            preset_name: preset.name.clone(),
            preset_hash: preset_hash(preset),
            preset_point: [preset.get_f64(&spec.x.key), preset.get_f64(&spec.y.key)],
            preset_toml: preset.to_toml_string(),
        }
    }
}

/// A map or a part of one.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapDocument {
    /// What map this is.
    pub header: MapHeader,
    /// The shard, for a part.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<Shard>,
    /// Rows of the full map.
    pub rows_total: usize,
    /// The rows held, ascending.
    pub rows: Vec<RowStats>,
    /// Their cells, row by row.
    pub cells: Vec<Cell>,
}

/// Why a document or a set of parts was refused.
#[derive(Debug, thiserror::Error)]
pub enum PartError {
    /// Not a map document at all.
    #[error("{part}: not a gearscope map part: {detail}")]
    Format {
        /// Which part.
        part: String,
        /// What is wrong.
        detail: String,
    },
    /// A part of another map.
    #[error(
        "{part}: a part of a different map than {first}: the {what} differ ({this} vs {other})"
    )]
    DifferentMap {
        /// Which part.
        part: String,
        /// The part it was compared with.
        first: String,
        /// What differs.
        what: &'static str,
        /// Its value in `part`.
        this: String,
        /// Its value in `first`.
        other: String,
    },
    /// A document whose content contradicts its header.
    #[error("{part}: inconsistent map part: {detail}")]
    Corrupt {
        /// Which part.
        part: String,
        /// What is wrong.
        detail: String,
    },
    /// One row present with different cells in two parts.
    #[error("row {iy} is in {part} and {other} with different cells")]
    Conflict {
        /// Row.
        iy: usize,
        /// One part.
        part: String,
        /// The other.
        other: String,
    },
    /// The parts do not cover the map.
    #[error("the parts hold {have} of {total} rows; missing rows: {missing}")]
    Missing {
        /// Rows held.
        have: usize,
        /// Rows of the map.
        total: usize,
        /// The first missing rows, listed.
        missing: String,
    },
    /// Nothing to merge.
    #[error("no parts to merge")]
    NoParts,
}

/// Whether `a` (named `part`) and `b` (named `first`) are headers of the same
/// map; the error says what differs.
pub fn same_map(a: &MapHeader, part: &str, b: &MapHeader, first: &str) -> Result<(), PartError> {
    let differ = |what, this: String, other: String| PartError::DifferentMap {
        part: part.into(),
        first: first.into(),
        what,
        this,
        other,
    };
    let axis = |x: &super::Axis| format!("{} {}:{}:{}", x.key, x.from, x.to, x.n);
    if a.map.x != b.map.x {
        return Err(differ("x axes", axis(&a.map.x), axis(&b.map.x)));
    }
    if a.map.y != b.map.y {
        return Err(differ("y axes", axis(&a.map.y), axis(&b.map.y)));
    }
    if a.map.direction != b.map.direction {
        return Err(differ(
            "directions",
            a.map.direction.as_str().into(),
            b.map.direction.as_str().into(),
        ));
    }
    if a.preset_hash != b.preset_hash {
        return Err(differ(
            "preset hashes",
            format!("{} {}", a.preset_name, a.preset_hash),
            format!("{} {}", b.preset_name, b.preset_hash),
        ));
    }
    if a.gearscope != b.gearscope || a.version != b.version {
        return Err(differ(
            "gearscope versions",
            format!("{} format {}", a.gearscope, a.version),
            format!("{} format {}", b.gearscope, b.version),
        ));
    }
    if a.units != b.units {
        return Err(differ(
            "units",
            format!("{:?}", a.units),
            format!("{:?}", b.units),
        ));
    }
    if a.preset_point != b.preset_point {
        return Err(differ(
            "preset points",
            format!("{:?}", a.preset_point),
            format!("{:?}", b.preset_point),
        ));
    }
    if a != b {
        let other = |h: &MapHeader| {
            format!(
                "{} format {:?}, preset {}",
                h.format, h.version, h.preset_name
            )
        };
        return Err(differ("headers", other(a), other(b)));
    }
    Ok(())
}

impl MapDocument {
    /// A document of `rows` (any order) with `header`.
    pub fn from_rows(header: MapHeader, shard: Option<Shard>, mut rows: Vec<Row>) -> Self {
        rows.sort_by_key(|r| r.stats.iy);
        let rows_total = header.map.rows();
        MapDocument {
            header,
            shard,
            rows_total,
            rows: rows.iter().map(|r| r.stats).collect(),
            cells: rows.into_iter().flat_map(|r| r.cells).collect(),
        }
    }

    /// The rows, regrouped (cells of row `iy` in their order).
    pub fn into_rows(self) -> Vec<Row> {
        let mut by_row: BTreeMap<usize, Vec<Cell>> = BTreeMap::new();
        for c in self.cells {
            by_row.entry(c.iy).or_default().push(c);
        }
        self.rows
            .into_iter()
            .map(|stats| Row {
                stats,
                cells: by_row.remove(&stats.iy).unwrap_or_default(),
            })
            .collect()
    }

    /// Whether every row of the map is present.
    pub fn is_complete(&self) -> bool {
        self.rows.len() == self.rows_total
    }

    /// Parse and check a document; `part` names it in errors.
    pub fn parse(text: &str, part: &str) -> Result<Self, PartError> {
        let doc: MapDocument = serde_json::from_str(text).map_err(|e| PartError::Format {
            part: part.into(),
            detail: e.to_string(),
        })?;
        doc.check(part)?;
        Ok(doc)
    }

    /// Check the document against its header.
    pub fn check(&self, part: &str) -> Result<(), PartError> {
        let h = &self.header;
        if h.format != FORMAT || h.version != VERSION {
            return Err(PartError::Format {
                part: part.into(),
                detail: format!(
                    "format {} version {} (expected {FORMAT} version {VERSION})",
                    h.format, h.version
                ),
            });
        }
        let corrupt = |detail: String| PartError::Corrupt {
            part: part.into(),
            detail,
        };
        if text_hash(&h.preset_toml) != h.preset_hash {
            return Err(corrupt("the preset text does not match its hash".into()));
        }
        if self.rows_total != h.map.rows() {
            return Err(corrupt(format!(
                "rows_total {} but the y axis has {} values",
                self.rows_total,
                h.map.rows()
            )));
        }
        let per_row = h.map.x.n * h.map.direction.multiplicity();
        if self.cells.len() != self.rows.len() * per_row {
            return Err(corrupt(format!(
                "{} cells for {} rows of {per_row}",
                self.cells.len(),
                self.rows.len()
            )));
        }
        let rows_ok = self.rows.windows(2).all(|w| w[0].iy < w[1].iy)
            && self.rows.last().is_none_or(|r| r.iy < self.rows_total);
        let cells_ok = self
            .cells
            .chunks(per_row.max(1))
            .zip(&self.rows)
            .all(|(c, r)| c.iter().all(|c| c.iy == r.iy && c.ix < h.map.x.n));
        if !(rows_ok && cells_ok) {
            return Err(corrupt("rows out of order or out of range".into()));
        }
        Ok(())
    }

    /// The JSON text: header fields, then one cell per line.
    pub fn to_json(&self) -> String {
        let mut head = serde_json::to_value(self).expect("a map document always serialises");
        if let Some(m) = head.as_object_mut() {
            m.remove("cells");
        }
        let head = serde_json::to_string(&head).expect("a JSON value always serialises");
        let mut out = String::with_capacity(head.len() + 200 * self.cells.len());
        out.push_str(&head[..head.len() - 1]);
        out.push_str(",\"cells\":[");
        for (i, c) in self.cells.iter().enumerate() {
            out.push_str(if i == 0 { "\n" } else { ",\n" });
            out.push_str(&serde_json::to_string(c).expect("a cell always serialises"));
        }
        out.push_str("\n]}\n");
        out
    }
}

/// Merge parts (each with a name for messages) into the complete map.
pub fn merge(parts: Vec<(String, MapDocument)>) -> Result<MapDocument, PartError> {
    let mut it = parts.into_iter();
    let (first_name, first) = it.next().ok_or(PartError::NoParts)?;
    let header = first.header.clone();
    let total = first.rows_total;
    let mut rows: BTreeMap<usize, (String, Row)> = BTreeMap::new();
    let mut add = |name: &str, doc: MapDocument| -> Result<(), PartError> {
        for row in doc.into_rows() {
            match rows.get(&row.stats.iy) {
                Some((other, r)) if *r != row => {
                    return Err(PartError::Conflict {
                        iy: row.stats.iy,
                        part: name.into(),
                        other: other.clone(),
                    });
                }
                Some(_) => {}
                None => {
                    rows.insert(row.stats.iy, (name.to_string(), row));
                }
            }
        }
        Ok(())
    };
    add(&first_name, first)?;
    for (name, doc) in it {
        same_map(&doc.header, &name, &header, &first_name)?;
        add(&name, doc)?;
    }
    if rows.len() != total {
        let missing: Vec<String> = (0..total)
            .filter(|i| !rows.contains_key(i))
            .take(10)
            .map(|i| i.to_string())
            .collect();
        let more = if total - rows.len() > missing.len() {
            ", …"
        } else {
            ""
        };
        return Err(PartError::Missing {
            have: rows.len(),
            total,
            missing: format!("{}{more}", missing.join(", ")),
        });
    }
    let rows = rows.into_values().map(|(_, r)| r).collect();
    Ok(MapDocument::from_rows(header, None, rows))
}

/// The first line of a checkpoint file: the header and shard.
pub fn checkpoint_header_line(header: &MapHeader, shard: Option<Shard>) -> String {
    let v = serde_json::json!({ "header": header, "shard": shard });
    format!("{v}\n")
}

/// One row of a checkpoint file.
pub fn checkpoint_row_line(row: &Row) -> String {
    format!(
        "{}\n",
        serde_json::to_string(row).expect("a row always serialises")
    )
}

/// The header and complete rows of a checkpoint file (a torn or unreadable
/// last line is dropped; rows of a different map are the caller's check).
pub fn read_checkpoint(text: &str, part: &str) -> Result<(MapHeader, Vec<Row>), PartError> {
    #[derive(Deserialize)]
    struct Head {
        header: MapHeader,
    }
    let mut lines = text.lines();
    let head: Head = lines
        .next()
        .and_then(|l| serde_json::from_str(l).ok())
        .ok_or_else(|| PartError::Format {
            part: part.into(),
            detail: "no header line".into(),
        })?;
    let per_row = head.header.map.x.n * head.header.map.direction.multiplicity();
    let rows = lines
        .map_while(|l| serde_json::from_str::<Row>(l).ok())
        .filter(|r| r.cells.len() == per_row && r.stats.iy < head.header.map.rows())
        .collect();
    Ok((head.header, rows))
}
