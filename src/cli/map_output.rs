//! Output of a regime map (shared by `map` and `merge`): the JSON document,
//! CSV with one line per cell, a text table (regime counts and a character
//! grid) and the SVG heat map.

use std::collections::BTreeMap;
use std::io::Write;

use gearscope::analysis::RegimeKind;
use gearscope::orbit::curves::CurveSet;
use gearscope::regime_map::part::MapDocument;
use gearscope::regime_map::{Branch, Cell};

use super::output::{Csv, OutputArgs, Render, field, opt_field};
use super::{CliError, opt};

/// Widest map drawn as a character grid in the table output.
const GRID_MAX: usize = 160;

/// Write `doc` as `out` asks: the output in its format, the heat map as `--svg`.
pub fn write(doc: &MapDocument, out: &OutputArgs) -> Result<(), CliError> {
    write_with_curves(doc, None, out)
}

/// [`write`] with the bifurcation curves of `map --curves` drawn over the
/// cells (SVG), listed after the map (table) and in the JSON as
/// `bifurcation_curves` (the CSV keeps one line per cell).
pub fn write_with_curves(
    doc: &MapDocument,
    curves: Option<&CurveSet>,
    out: &OutputArgs,
) -> Result<(), CliError> {
    out.emit(&MapResult(doc, curves), || {
        super::map_svg::heat_map(doc, curves)
    })
}

/// A map as the commands print it, with its curves when asked for.
struct MapResult<'a>(&'a MapDocument, Option<&'a CurveSet>);

impl Render for MapResult<'_> {
    fn table(&self, out: &mut dyn Write) -> std::io::Result<()> {
        write_table(out, self.0)?;
        match self.1 {
            Some(c) => super::curves::write_curve_lines(out, c),
            None => Ok(()),
        }
    }

    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError> {
        write_csv(out, self.0)
    }

    fn json(&self, out: &mut dyn Write) -> Result<(), CliError> {
        let json = self.0.to_json();
        match self.1 {
            // The curves go first, on the header's line, so that the cells
            // keep their lines (row checksums name them) and `--resume`
            // and `merge` read the file as a map.
            Some(c) => {
                let curves = serde_json::to_string(c)
                    .map_err(|e| CliError::Failure(format!("curves as JSON: {e}")))?;
                write!(out, "{{\"bifurcation_curves\":{curves},{}", &json[1..])?;
            }
            None => out.write_all(json.as_bytes())?,
        }
        Ok(())
    }
}

fn write_csv(out: &mut Csv<'_>, doc: &MapDocument) -> Result<(), CliError> {
    let m = &doc.header.map;
    out.row([
        "ix",
        "iy",
        &m.x.key,
        &m.y.key,
        "direction",
        "regime",
        "period",
        "lambda1",
        "zero_one_k",
        "impact",
        "dead_zone_fraction",
        "poincare_x_mean",
    ])?;
    for c in &doc.cells {
        out.row([
            c.ix.to_string(),
            c.iy.to_string(),
            field(c.x),
            field(c.y),
            c.direction.as_str().to_string(),
            c.regime.as_str().to_string(),
            opt_field(c.period),
            opt_field(c.lyapunov),
            opt_field(c.zero_one_k),
            c.impact.as_str().to_string(),
            field(c.dead_zone_fraction),
            opt_field(c.poincare_x_mean),
        ])?;
    }
    Ok(())
}

/// One character per cell: the period (1–9, `+` above), `Q`, `C`, `?`.
pub fn cell_char(c: &Cell) -> char {
    match (c.regime, c.period) {
        (RegimeKind::Periodic, Some(p)) if p <= 9 => char::from(b'0' + p as u8),
        (RegimeKind::Periodic, _) => '+',
        (RegimeKind::QuasiPeriodic, _) => 'Q',
        (RegimeKind::Chaotic, _) => 'C',
        (RegimeKind::Unresolved, _) => '?',
    }
}

/// A short class name: `period-3`, `chaotic`, ….
pub fn class_name(c: &Cell) -> String {
    match (c.regime, c.period) {
        (RegimeKind::Periodic, Some(p)) => format!("period-{p}"),
        (k, _) => k.as_str().to_string(),
    }
}

/// Number of (x, y) whose up and down cells differ: another class, or a
/// Poincaré x mean more than 1 % of the map's spread of means apart.
pub fn differing(doc: &MapDocument) -> usize {
    let means = doc.cells.iter().filter_map(|c| c.poincare_x_mean);
    let (lo, hi) = means.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    let tol = 0.01 * (hi - lo).max(0.0);
    let mut up: BTreeMap<(usize, usize), &Cell> = BTreeMap::new();
    for c in doc.cells.iter().filter(|c| c.direction == Branch::Up) {
        up.insert((c.ix, c.iy), c);
    }
    let differ = |u: &Cell, d: &Cell| {
        class_name(u) != class_name(d)
            || match (u.poincare_x_mean, d.poincare_x_mean) {
                (Some(a), Some(b)) => (a - b).abs() > tol,
                (a, b) => a.is_some() != b.is_some(),
            }
    };
    doc.cells
        .iter()
        .filter(|c| c.direction == Branch::Down)
        .filter(|d| up.get(&(d.ix, d.iy)).is_some_and(|u| differ(u, d)))
        .count()
}

fn write_table(out: &mut dyn Write, doc: &MapDocument) -> std::io::Result<()> {
    let h = &doc.header;
    let m = &h.map;
    writeln!(
        out,
        "map of {}: x = {} {}:{} ({} values), y = {} {}:{} ({} values), {}",
        h.preset_name,
        m.x.key,
        m.x.from,
        m.x.to,
        m.x.n,
        m.y.key,
        m.y.from,
        m.y.to,
        m.y.n,
        m.direction.as_str()
    )?;
    // By class: periods in numeric order (period-2 before period-10), then
    // the other labels.
    let mut counts: BTreeMap<(usize, String), usize> = BTreeMap::new();
    for c in &doc.cells {
        let order = match (c.regime, c.period) {
            (RegimeKind::Periodic, Some(p)) => p,
            _ => usize::MAX,
        };
        *counts.entry((order, class_name(c))).or_default() += 1;
    }
    for ((_, k), n) in &counts {
        let noun = if *n == 1 { "cell" } else { "cells" };
        writeln!(out, "  {k:<15} {n:>7} {noun}")?;
    }
    if m.direction == Branch::Both {
        let n = differing(doc);
        writeln!(
            out,
            "  up ≠ down       {n:>7} {} (coexisting attractors: another class, or the Poincaré x mean off by > 1 % of its spread)",
            if n == 1 { "cell" } else { "cells" }
        )?;
    }
    let lam = doc
        .cells
        .iter()
        .filter_map(|c| c.lyapunov)
        .fold(f64::NEG_INFINITY, f64::max);
    writeln!(
        out,
        "  largest λ1      {}",
        opt(lam.is_finite().then_some(lam), 3)
    )?;
    if m.x.n > GRID_MAX {
        return Ok(());
    }
    for b in [Branch::Up, Branch::Down] {
        let cells: Vec<&Cell> = doc.cells.iter().filter(|c| c.direction == b).collect();
        if cells.is_empty() {
            continue;
        }
        writeln!(
            out,
            "{} (rows: {} descending; columns: {} ascending; 1-9 period, + longer, Q quasi-periodic, C chaotic, ? unresolved)",
            b.as_str(),
            m.y.key,
            m.x.key
        )?;
        let mut grid = vec![vec![' '; m.x.n]; m.y.n];
        for c in cells {
            grid[c.iy][c.ix] = cell_char(c);
        }
        for (iy, row) in grid.iter().enumerate().rev() {
            if doc.rows.iter().any(|r| r.iy == iy) {
                writeln!(out, "  {}", row.iter().collect::<String>())?;
            }
        }
    }
    let steps: u64 = doc.rows.iter().map(|r| r.steps).sum();
    let counted = super::map_progress::counted;
    writeln!(
        out,
        "{}, {}, {steps} solver steps",
        counted(doc.cells.len() as u64, "cell", "cells"),
        counted(doc.rows.len() as u64, "row", "rows")
    )
}
