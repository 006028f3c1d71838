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
//! * Every row carries a checksum ([`row_checksum`]: FNV-1a 64 of the row's
//!   canonical JSON, its work and its cells); a document or checkpoint row
//!   that fails it is refused, naming the file and the line. Like the preset
//!   hash it catches edits and corruption, not forgeries.
//! * Cells are in ascending row order, each row's cells in sweep order; the
//!   merged map of the parts is therefore the very document the single
//!   process writes ([`MapDocument::to_json`] is deterministic, floats are
//!   written in shortest round-trip form and read back exactly).
//! * The JSON text has the header fields first and then `cells`, one cell
//!   per line. A checkpoint ([`checkpoint_header_line`], [`checkpoint_row_line`])
//!   is JSON lines: the header, then one row per line, appended as rows
//!   finish; a torn last line (no final newline) is ignored on reading
//!   ([`read_checkpoint`]), a row repeated with the same content is read
//!   once, and any other bad line is refused.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::hash::{preset_hash, text_hash};
use super::{Cell, MapSpec, Row, RowStats};
use crate::preset::{Preset, key_spec};

/// The `format` field of every map document.
pub const FORMAT: &str = "gearscope-map";
/// The document format version (2: rows carry checksums).
pub const VERSION: u32 = 2;

/// One row of a document: its work and the checksum of its content.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RowRecord {
    /// Row index.
    pub iy: usize,
    /// Accepted solver steps.
    pub steps: u64,
    /// Right-hand-side evaluations.
    pub rhs_evaluations: u64,
    /// [`row_checksum`] of the row.
    pub checksum: String,
}

impl RowRecord {
    fn stats(&self) -> RowStats {
        RowStats {
            iy: self.iy,
            steps: self.steps,
            rhs_evaluations: self.rhs_evaluations,
        }
    }
}

/// The checksum of a row: FNV-1a 64 of its canonical JSON (stats, then the
/// cells in order; floats in shortest round-trip form), 16 hex digits.
pub fn row_checksum(row: &Row) -> String {
    text_hash(&serde_json::to_string(row).expect("a row always serialises"))
}

/// A checkpoint line: a row and its checksum.
#[derive(Serialize, Deserialize)]
struct RowLine {
    stats: RowStats,
    cells: Vec<Cell>,
    checksum: String,
}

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
    pub rows: Vec<RowRecord>,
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
    /// A row whose content fails its checksum.
    #[error(
        "{at}: row {iy} fails its checksum: the file was edited or corrupted (recompute it, or remove the file to start afresh)"
    )]
    Checksum {
        /// The file and line (`FILE:LINE`, or the file).
        at: String,
        /// The row.
        iy: usize,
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
            rows: rows
                .iter()
                .map(|r| RowRecord {
                    iy: r.stats.iy,
                    steps: r.stats.steps,
                    rhs_evaluations: r.stats.rhs_evaluations,
                    checksum: row_checksum(r),
                })
                .collect(),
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
            .map(|r| Row {
                stats: r.stats(),
                cells: by_row.remove(&r.iy).unwrap_or_default(),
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
        doc.check_rows(text, part)?;
        Ok(doc)
    }

    /// Refuse a row whose cells fail its checksum, naming the line of its
    /// first cell in `text` (the layout of [`MapDocument::to_json`]).
    fn check_rows(&self, text: &str, part: &str) -> Result<(), PartError> {
        let per_row = self.header.map.x.n * self.header.map.direction.multiplicity();
        let cell_lines: Vec<usize> = text
            .lines()
            .enumerate()
            .filter(|(_, l)| l.starts_with("{\"ix\":"))
            .map(|(i, _)| i + 1)
            .collect();
        for (k, (record, cells)) in self
            .rows
            .iter()
            .zip(self.cells.chunks(per_row.max(1)))
            .enumerate()
        {
            let row = Row {
                stats: record.stats(),
                cells: cells.to_vec(),
            };
            if row_checksum(&row) != record.checksum {
                let at = match cell_lines.get(k * per_row) {
                    Some(l) if cell_lines.len() == self.cells.len() => format!("{part}:{l}"),
                    _ => part.to_string(),
                };
                return Err(PartError::Checksum { at, iy: record.iy });
            }
        }
        Ok(())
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

/// One row of a checkpoint file, with its checksum.
pub fn checkpoint_row_line(row: &Row) -> String {
    let line = RowLine {
        stats: row.stats,
        cells: row.cells.clone(),
        checksum: row_checksum(row),
    };
    format!(
        "{}\n",
        serde_json::to_string(&line).expect("a row always serialises")
    )
}

/// The header and rows of a checkpoint file, ascending and each once. A torn
/// last line (one without a final newline: the write a kill interrupted) is
/// dropped; a repeated row with the same content is read once. Any other
/// bad line (not a row, a row of another size or out of range, a failed
/// checksum, a repeated row with other content) is refused naming `part`
/// and the line. Whether the header is the map's is the caller's check.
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
    let map = &head.header.map;
    let per_row = map.x.n * map.direction.multiplicity();
    let count = text.lines().count();
    let mut rows: BTreeMap<usize, (usize, Row)> = BTreeMap::new();
    for (i, l) in lines.enumerate() {
        let n = i + 2;
        let bad = |detail: String| PartError::Corrupt {
            part: format!("{part}:{n}"),
            detail,
        };
        let Ok(line) = serde_json::from_str::<RowLine>(l) else {
            if n == count && !text.ends_with('\n') {
                break; // torn by a kill
            }
            return Err(bad("not a row of this map".into()));
        };
        let row = Row {
            stats: line.stats,
            cells: line.cells,
        };
        let iy = row.stats.iy;
        let shape_ok = row.cells.len() == per_row
            && iy < map.rows()
            && row.cells.iter().all(|c| c.iy == iy && c.ix < map.x.n);
        if !shape_ok {
            return Err(bad(format!(
                "row {iy}: {} cells or indices outside the {}×{} map",
                row.cells.len(),
                map.x.n,
                map.rows()
            )));
        }
        if row_checksum(&row) != line.checksum {
            return Err(PartError::Checksum {
                at: format!("{part}:{n}"),
                iy,
            });
        }
        match rows.get(&iy) {
            Some((_, r)) if *r == row => {}
            Some((first, _)) => {
                return Err(bad(format!(
                    "row {iy} is also on line {first} with different cells"
                )));
            }
            None => {
                rows.insert(iy, (n, row));
            }
        }
    }
    Ok((head.header, rows.into_values().map(|(_, r)| r).collect()))
}
