//! `gearscope map`: a two-parameter regime map (rows of continuations along
//! x, one row per y value), sharded (`--shard K/N` or a Slurm job array),
//! checkpointed and resumable; JSON, CSV, a text grid and an SVG heat map.

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::time::Instant;

use clap::Args;
use gearscope::regime_map::part::{
    MapDocument, MapHeader, Shard, checkpoint_header_line, checkpoint_row_line, read_checkpoint,
    same_map,
};
use gearscope::regime_map::{Axis, Branch, MapControl, MapSpec, Row, compute_rows, shard_rows};

use super::bifurcate::DirectionArg;
use super::map_progress::Progress;
use super::output::Format;
use super::{CliError, Common};
use gearscope::numfmt::msg_num;

#[derive(Debug, Args)]
pub struct MapArgs {
    /// The key along each row (the continuation axis), e.g. `operating.speed_rpm`.
    #[arg(long, value_name = "KEY")]
    pub x: String,
    /// x values as FROM:TO:N (N in [2, 10000]), e.g. `500:4500:100`.
    #[arg(long, value_name = "FROM:TO:N", allow_hyphen_values = true)]
    pub x_range: String,
    /// The key across rows, e.g. `operating.error_amplitude`.
    #[arg(long, value_name = "KEY")]
    pub y: String,
    /// y values as FROM:TO:M (M in [1, 10000]; one value needs FROM = TO).
    #[arg(long, value_name = "FROM:TO:M", allow_hyphen_values = true)]
    pub y_range: String,
    /// Direction of the row continuations.
    #[arg(long, value_enum, default_value_t = DirectionArg::Up)]
    pub direction: DirectionArg,
    /// Compute only shard K of N (0-based; rows K, K+N, …) and write it as a
    /// part (needs `--format json --output FILE`). Default: the Slurm array
    /// task (SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN of SLURM_ARRAY_TASK_COUNT).
    #[arg(long, value_name = "K/N")]
    pub shard: Option<String>,
    /// Keep the rows a killed run already wrote (`--output FILE` with its
    /// checkpoint FILE.partial) and compute only the missing ones.
    #[arg(long)]
    pub resume: bool,
    /// Also compute the curves of bifurcations of the periodic orbits over
    /// the map's rectangle (as `gearscope curves --kinds KINDS`; without
    /// KINDS lp,pd,grazing) and draw them over the cells (`--svg`; the JSON
    /// gets `bifurcation_curves`, the table lists them).
    #[arg(long, value_name = "KINDS", num_args = 0..=1, default_missing_value = "lp,pd,grazing")]
    pub curves: Option<String>,
    /// Longest period of the orbits whose curves `--curves` follows.
    #[arg(long, value_name = "N", default_value_t = 8)]
    pub curves_max_period: usize,
    #[command(flatten)]
    pub common: Common,
}

/// Parse `FROM:TO:N` for `flag`.
fn parse_range(flag: &str, s: &str) -> Result<(f64, f64, i64), CliError> {
    let bad = || {
        CliError::Input(format!(
            "{flag} {s}: expected FROM:TO:N with numbers FROM, TO and an integer N, e.g. 500:1500:50"
        ))
    };
    let parts: Vec<&str> = s.split(':').map(str::trim).collect();
    let [a, b, n] = parts[..] else {
        return Err(bad());
    };
    let a: f64 = a.parse().map_err(|_| bad())?;
    let b: f64 = b.parse().map_err(|_| bad())?;
    let n: i64 = n.parse().map_err(|_| bad())?;
    Ok((a, b, n))
}

/// Parse `K/N` (0 ≤ K < N).
fn parse_shard(s: &str, origin: &str) -> Result<Shard, CliError> {
    let bad = |why: &str| {
        CliError::Input(format!(
            "{origin} {s}: {why}: expected K/N with integers 0 ≤ K < N"
        ))
    };
    let (k, n) = s
        .split_once('/')
        .ok_or_else(|| bad("not of the form K/N"))?;
    let k: i64 = k.trim().parse().map_err(|_| bad("K is not an integer"))?;
    let n: i64 = n.trim().parse().map_err(|_| bad("N is not an integer"))?;
    if n < 1 || k < 0 || k >= n {
        return Err(bad("out of range"));
    }
    Ok(Shard {
        index: k as usize,
        count: n as usize,
    })
}

/// The shard from `--shard` or the Slurm array environment.
fn shard(args: &MapArgs) -> Result<Option<Shard>, CliError> {
    if let Some(s) = &args.shard {
        return parse_shard(s, "--shard").map(Some);
    }
    let var = |k: &str| std::env::var(k).ok().filter(|v| !v.trim().is_empty());
    match (var("SLURM_ARRAY_TASK_ID"), var("SLURM_ARRAY_TASK_COUNT")) {
        (Some(id), Some(count)) => {
            let num = |name: &str, v: &str| {
                v.trim().parse::<i64>().map_err(|_| {
                    CliError::Input(format!("{name}={v}: not an integer (Slurm array task)"))
                })
            };
            let id = num("SLURM_ARRAY_TASK_ID", &id)?;
            let min = match var("SLURM_ARRAY_TASK_MIN") {
                Some(m) => num("SLURM_ARRAY_TASK_MIN", &m)?,
                None => 0,
            };
            let count = num("SLURM_ARRAY_TASK_COUNT", &count)?;
            let s = format!("{}/{count}", id - min);
            parse_shard(
                &s,
                "SLURM_ARRAY_TASK_ID − SLURM_ARRAY_TASK_MIN / SLURM_ARRAY_TASK_COUNT =",
            )
            .map(Some)
        }
        _ => Ok(None),
    }
}

/// The map spec from the arguments, checked against the preset.
fn spec(args: &MapArgs, preset: &gearscope::preset::Preset) -> Result<MapSpec, CliError> {
    let (xa, xb, nx) = parse_range("--x-range", &args.x_range)?;
    let (ya, yb, ny) = parse_range("--y-range", &args.y_range)?;
    let axis = |key: &str, from, to, n: i64| Axis {
        key: key.to_string(),
        from,
        to,
        n: n.clamp(0, i64::MAX) as usize,
    };
    let spec = MapSpec {
        x: axis(&args.x, xa, xb, nx),
        y: axis(&args.y, ya, yb, ny),
        direction: match args.direction {
            DirectionArg::Up => Branch::Up,
            DirectionArg::Down => Branch::Down,
            DirectionArg::Both => Branch::Both,
        },
    };
    gearscope::regime_map::validate(preset, &spec, nx, ny).map_err(CliError::input)?;
    Ok(spec)
}

/// A map's total work budget, in units of `solver.max_steps` (the budget of
/// one simulation): 100 × 10⁸ steps by default, about 1.4 h of one core.
pub const MAP_BUDGET_SIMULATIONS: f64 = 100.0;

/// Refuse a map before it starts when one of its corner cells is over the
/// simulation budget, or when its `cells` cells to compute (at the corners'
/// mean estimate) are over [`MAP_BUDGET_SIMULATIONS`] × `solver.max_steps`.
fn check_budget(
    common: &Common,
    preset: &gearscope::preset::Preset,
    spec: &MapSpec,
    cells: usize,
) -> Result<(), CliError> {
    let mut steps = Vec::new();
    for y in [spec.y.from, spec.y.to] {
        let mut p = preset.clone();
        if p.set_f64(&spec.y.key, y).is_ok() {
            let ends = [spec.x.from, spec.x.to];
            steps.extend(
                super::progress::check_sweep_budget(common, &p, &spec.x.key, ends).map_err(
                    |e| CliError::Input(format!("{} = {}, {e}", spec.y.key, msg_num(y))),
                )?,
            );
        }
    }
    let mean = steps.iter().sum::<f64>() / steps.len().max(1) as f64;
    let total = mean * cells as f64;
    let budget = MAP_BUDGET_SIMULATIONS * preset.solver.max_steps as f64;
    if total <= budget {
        return Ok(());
    }
    Err(CliError::Input(format!(
        "this map of {} would take about {} solver steps (≈ {} of one core), above the map's work budget of {} × solver.max_steps = {} steps: fewer values in --x-range / --y-range, shards (--shard K/N), or raise solver.max_steps",
        super::map_progress::counted(cells as u64, "cell", "cells"),
        gearscope::numfmt::sig(total, 3),
        gearscope::budget::duration(total / gearscope::budget::STEPS_PER_SECOND),
        MAP_BUDGET_SIMULATIONS,
        gearscope::numfmt::sig(budget, 3)
    )))
}

/// The curves of `--curves`: `gearscope curves`'s defaults on the map's
/// keys and rectangle, checked (keys, ranges, work budget) before the map
/// starts.
fn curve_spec(
    args: &MapArgs,
    preset: &gearscope::preset::Preset,
    spec: &MapSpec,
) -> Result<Option<gearscope::orbit::curves::CurveSpec>, CliError> {
    let Some(kinds) = &args.curves else {
        return Ok(None);
    };
    let mut c = gearscope::orbit::curves::CurveSpec::new(
        &spec.x.key,
        [spec.x.from, spec.x.to],
        &spec.y.key,
        [spec.y.from, spec.y.to],
    );
    c.kinds = super::curves::parse_kinds(kinds)
        .map_err(|e| CliError::Input(e.to_string().replace("--kinds", "--curves")))?;
    c.max_period = args.curves_max_period;
    let refused = |e: gearscope::orbit::curves::CurveError| {
        let m = e.to_string().replace("--max-period", "--curves-max-period");
        CliError::Input(format!("--curves: {m}"))
    };
    let plane = gearscope::orbit::curves::validate(preset, &c).map_err(refused)?;
    let steps = gearscope::orbit::curves::estimate(&plane, &c).map_err(refused)?;
    let budget = preset.solver.max_steps;
    if steps > budget as f64 {
        return Err(CliError::Input(format!(
            "--curves: these curves would take about {} solver steps, above the work budget of {budget} steps (solver.max_steps): lower --curves-max-period ({}), ask for fewer kinds, or raise solver.max_steps to {}",
            gearscope::numfmt::sig(steps, 2),
            c.max_period,
            gearscope::numfmt::sig(steps * 1.2, 2)
        )));
    }
    Ok(Some(c))
}

/// The checkpoint file of an output file: `FILE.partial`.
pub fn checkpoint_path(output: &Path) -> PathBuf {
    let mut s = output.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Rows kept from an earlier run of the same map (`--resume`): its
/// checkpoint, else its finished output, else none. Either is read only as a
/// regular file of bounded size ([`gearscope::input_file`]).
fn resumed_rows(output: &Path, header: &MapHeader) -> Result<Vec<Row>, CliError> {
    use gearscope::input_file::{InputError, read_text};
    let ck = checkpoint_path(output);
    let read = |p: &Path| match read_text(p) {
        Ok(t) => Ok(Some(t)),
        Err(InputError::Missing { .. }) => Ok(None),
        Err(e) => Err(CliError::Input(format!("--resume: {e}"))),
    };
    let name = |p: &Path| super::clean(&p.display().to_string());
    // The file actually read names the error: the checkpoint of a killed
    // run, else the finished map.
    let (found, rows, file) = if let Some(text) = read(&ck)? {
        let (h, rows) = read_checkpoint(&text, &name(&ck)).map_err(CliError::input)?;
        (h, rows, name(&ck))
    } else if let Some(text) = read(output)? {
        let doc = MapDocument::parse(&text, &name(output)).map_err(CliError::input)?;
        (doc.header.clone(), doc.into_rows(), name(output))
    } else {
        return Ok(Vec::new());
    };
    same_map(&found, &file, header, "the map asked for")
        .map_err(|e| CliError::Input(format!("--resume: {e} (remove it to start afresh)")))?;
    Ok(rows)
}

/// Appends finished rows to the checkpoint file, one line each.
struct Checkpoint {
    file: Mutex<std::fs::File>,
}

impl Checkpoint {
    /// A fresh checkpoint holding `rows` (written atomically), open for appending.
    fn create(
        path: &Path,
        header: &MapHeader,
        shard: Option<Shard>,
        rows: &[Row],
    ) -> Result<Self, CliError> {
        let mut text = checkpoint_header_line(header, shard);
        for r in rows {
            text.push_str(&checkpoint_row_line(r));
        }
        super::output::write_atomic(path, text.as_bytes())?;
        let file = OpenOptions::new()
            .append(true)
            .open(path)
            .map_err(|e| CliError::Failure(format!("{}: {e}", path.display())))?;
        Ok(Checkpoint {
            file: Mutex::new(file),
        })
    }

    /// Append one row (a failed write only costs a recomputation on resume).
    fn push(&self, row: &Row) {
        if let Ok(mut f) = self.file.lock() {
            let _ = f.write_all(checkpoint_row_line(row).as_bytes());
            let _ = f.sync_data();
        }
    }
}

/// Refuse flag combinations a shard or a resumed run cannot honour.
fn check_modes(args: &MapArgs, shard: Option<Shard>) -> Result<(), CliError> {
    let json_file = args.common.out.format == Format::Json && args.common.out.output.is_some();
    if (shard.is_some() || args.resume) && !json_file {
        let what = if shard.is_some() {
            "a sharded map writes a part"
        } else {
            "--resume continues a map file"
        };
        return Err(CliError::Input(format!(
            "{what}: use --format json --output FILE"
        )));
    }
    if shard.is_some() && args.curves.is_some() {
        return Err(CliError::input(
            "--curves spans the whole map's rectangle: compute the map without --shard, or run `gearscope curves` on it",
        ));
    }
    if shard.is_some() && args.common.out.svg.is_some() {
        return Err(CliError::input(
            "--svg draws a whole map: use it with `gearscope merge`, not with a shard",
        ));
    }
    Ok(())
}

/// The rows kept from an earlier run (`--resume`) and the rows to compute.
fn plan(
    args: &MapArgs,
    spec: &MapSpec,
    shard: Option<Shard>,
    header: &MapHeader,
) -> Result<(Vec<Row>, Vec<usize>), CliError> {
    let mine = match shard {
        Some(s) => shard_rows(spec.rows(), s.index, s.count),
        None => (0..spec.rows()).collect(),
    };
    let mut kept = match (&args.common.out.output, args.resume) {
        (Some(out), true) => resumed_rows(out, header)?,
        _ => Vec::new(),
    };
    kept.retain(|r| mine.contains(&r.stats.iy));
    let todo: Vec<usize> = mine
        .iter()
        .copied()
        .filter(|iy| !kept.iter().any(|r| r.stats.iy == *iy))
        .collect();
    if args.resume {
        eprintln!(
            "gearscope map: resuming: {} of {} present, computing {}",
            kept.len(),
            super::map_progress::counted(mine.len() as u64, "row", "rows"),
            todo.len()
        );
    }
    Ok((kept, todo))
}

pub fn run(args: &MapArgs) -> Result<(), CliError> {
    let preset = args.common.preset()?;
    let spec = spec(args, &preset)?;
    let shard = shard(args)?;
    check_modes(args, shard)?;
    let header = MapHeader::new(&preset, &spec);
    let (mut kept, todo) = plan(args, &spec, shard, &header)?;
    let per_row = spec.x.n * spec.direction.multiplicity();
    check_budget(&args.common, &preset, &spec, todo.len() * per_row)?;
    let curve_spec = curve_spec(args, &preset, &spec)?;
    // A JSON output file gets a checkpoint: FILE.partial, one row per line.
    let ck_path = args
        .common
        .out
        .output
        .as_deref()
        .filter(|_| args.common.out.format == Format::Json)
        .map(checkpoint_path);
    let checkpoint = match &ck_path {
        Some(p) => Some(Checkpoint::create(p, &header, shard, &kept)?),
        None => None,
    };
    let progress = Progress::start((todo.len() * per_row) as u64, "map");
    let on_cell = || progress.inc();
    let on_row = |r: &Row| {
        if let Some(c) = &checkpoint {
            c.push(r);
        }
    };
    let control = MapControl {
        cancel: None,
        on_cell: Some(&on_cell),
        on_row: Some(&on_row),
        stiffness: None,
    };
    let start = Instant::now();
    let result = compute_rows(&preset, &spec, &todo, &control);
    progress.finish();
    let rows = result.map_err(|e| {
        if e.is_computation() {
            CliError::failure(e)
        } else {
            CliError::input(e)
        }
    })?;
    let seconds = start.elapsed().as_secs_f64();
    let cells = rows.iter().map(|r| r.cells.len()).sum::<usize>();
    kept.extend(rows);
    let doc = MapDocument::from_rows(header, shard, kept);
    let curves = match &curve_spec {
        Some(c) => Some(
            super::curves::with_progress("map --curves", |control| {
                gearscope::orbit::curves::curves(&preset, c, control)
            })
            .map_err(CliError::failure)?,
        ),
        None => None,
    };
    super::map_output::write_with_curves(&doc, curves.as_ref(), &args.common.out)?;
    if let Some(p) = &ck_path {
        let _ = std::fs::remove_file(p);
    }
    if args.common.out.output.is_some() || args.common.out.format != Format::Table {
        eprintln!(
            "gearscope map: {} in {seconds:.1} s ({:.1} cells/s)",
            super::map_progress::counted(cells as u64, "cell", "cells"),
            cells as f64 / seconds.max(1e-9)
        );
    }
    Ok(())
}
