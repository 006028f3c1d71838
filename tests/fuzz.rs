//! Fuzz harness (stable toolchain, runs in `cargo test --release`): mutated
//! preset files and random `--set` combinations through the parse and
//! validation path the CLI uses (`Preset::from_toml_str`,
//! `Preset::apply_assignment`, `Model::from_preset`, `diagnose::explain`),
//! then full simulations with small budgets.
//!
//! Checked on every case: no panic; a refusal is one line without control
//! characters and of bounded length; an accepted preset re-validates and
//! round-trips through its TOML text; an accepted model has finite
//! parameters inside their ranges; a finished simulation has no NaN or
//! infinity anywhere in its output. A failing case is written to
//! `target/fuzz-failures/` so it can be added to `tests/fuzz-corpus/`, whose
//! files (past failures and the cases of issue 10) run first.
//!
//! Figures (cases, failures, time) are printed and written to
//! `target/fuzz-report.txt`. `GEARSCOPE_FUZZ_SCALE` multiplies the case counts.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use gearscope::diagnose::explain;
use gearscope::physical::{Model, ModelError};
use gearscope::preset::{KeyKind, Origin, Preset, builtin_names, keys};
use gearscope::simulate::{Control, SimulationSettings, simulate};

/// Generated preset files.
const FILES: usize = 60_000;
/// Generated `--set` combinations.
const SETS: usize = 50_000;
/// Full simulations.
const RUNS: usize = 1_400;
/// One case of every this many accepted presets also builds its model.
const MODEL_EVERY: usize = 8;
/// The budget of the full runs, estimated solver steps.
const RUN_BUDGET: i64 = 300_000;

/// xorshift64*: deterministic, no dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn pick<'a, T>(&mut self, xs: &'a [T]) -> &'a T {
        &xs[self.below(xs.len())]
    }
}

/// Values that have broken parsers and checks before.
const NASTY: &[&str] = &[
    "0",
    "-0",
    "-1",
    "1",
    "5e-324",
    "1e-300",
    "1e308",
    "1.7976931348623157e308",
    "nan",
    "inf",
    "-inf",
    "0x10",
    "1_000",
    "5 # comment",
    "1\nw = 2",
    "\"text\"",
    "true",
    "[1, 2]",
    "{a = 1}",
    "\u{1b}[2J",
    "",
    " ",
    "1e",
    "--1",
    "1.",
    ".5",
    "2000",
    "2001",
    "8192",
    "6.28318",
    "6.2832",
    "-6.28318",
    "36",
    "45",
    "90",
    "0.99",
    "1e13",
    "1e-7",
    "10000",
    "100000",
    "9223372036854775807",
    "-9223372036854775808",
    "99999999999999999999",
    "yang-sun",
    "point",
    "rack",
    "full-face",
    "spur",
    "helical",
    "worm-helical",
    "steel",
    "\"\\u001b\"",
];

/// A random value for a key of `kind`: in range, at a bound, outside, or nasty.
fn value_for(rng: &mut Rng, kind: KeyKind) -> String {
    let r = match kind {
        KeyKind::Float(r) | KeyKind::Int(r) => Some(r),
        KeyKind::Choice(words) if rng.below(2) == 0 => return rng.pick(words).to_string(),
        _ => None,
    };
    match (r, rng.below(5)) {
        (Some(r), 0) => format!("{:?}", r.min + (r.max - r.min) * rng.unit()),
        (Some(r), 1) => format!("{}", (r.min + (r.max - r.min) * rng.unit()).round() as i64),
        (Some(r), 2) => format!("{:?}", *rng.pick(&[r.min, r.max])),
        (Some(r), 3) => format!("{:?}", r.max * (1.0 + rng.unit()) + 1.0),
        _ => rng.pick(NASTY).to_string(),
    }
}

/// A mutation of a preset text.
fn mutate(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    for _ in 0..1 + rng.below(3) {
        let n = lines.len().max(1);
        let i = rng.below(n);
        match rng.below(9) {
            0..=3 => {
                // Replace a value.
                if let Some((k, _)) = lines.get(i).and_then(|l| l.split_once(" = ")) {
                    let k = k.to_string();
                    let v = match rng.below(3) {
                        0 => rng.pick(NASTY).to_string(),
                        _ => {
                            let spec = keys().find(|s| s.path.ends_with(&format!(".{k}")));
                            spec.map_or_else(|| "1".into(), |s| value_for(rng, s.kind))
                        }
                    };
                    lines[i] = format!("{k} = {v}");
                }
            }
            4 => {
                if i < lines.len() {
                    lines.remove(i);
                }
            }
            5 => {
                let l = lines.get(i).cloned().unwrap_or_default();
                lines.insert(rng.below(n), l);
            }
            6 => lines.insert(i, format!("bogus_{} = 1", rng.below(9))),
            7 => {
                let j = rng.below(n);
                if i < lines.len() && j < lines.len() {
                    lines.swap(i, j);
                }
            }
            _ => {
                // Byte-level damage: truncate, or insert a control character.
                if rng.below(2) == 0 {
                    lines.truncate(i);
                } else if let Some(l) = lines.get_mut(i) {
                    let at = (0..=l.len())
                        .filter(|p| l.is_char_boundary(*p))
                        .nth(rng.below(4));
                    l.insert(
                        at.unwrap_or(0),
                        *rng.pick(&['\u{1b}', '\0', '\u{7f}', 'é', '"']),
                    );
                }
            }
        }
    }
    lines.join("\n")
}

/// One-line, clean, bounded refusal.
fn check_message(msg: &str) -> Result<(), String> {
    if msg.contains('\n') || msg.chars().any(char::is_control) {
        return Err(format!("control character in message: {msg:?}"));
    }
    if msg.chars().count() > 2_500 {
        return Err(format!("message of {} characters", msg.chars().count()));
    }
    Ok(())
}

/// Checks of an accepted preset: re-validates, round-trips, and (sometimes)
/// builds a model with finite parameters in range on a coarse mesh.
fn check_accepted(p: &Preset, with_model: bool, set: &[String]) -> Result<(), String> {
    p.validate()
        .map_err(|e| format!("accepted then invalid: {e}"))?;
    let text = p.to_toml_string();
    let q =
        Preset::from_toml_str(&text, &Origin::Memory).map_err(|e| format!("round trip: {e}"))?;
    if &q != p {
        return Err("round trip changed the preset".into());
    }
    if !with_model {
        return Ok(());
    }
    match coarse_model(p)? {
        Ok(m) => {
            let d = &m.derived;
            for (name, v) in [("km", d.km_n_per_m), ("me", d.equivalent_mass_kg)] {
                if !v.is_finite() && m.params.omega.is_finite() && m.stiffness.is_some() {
                    return Err(format!("derived {name} = {v}"));
                }
            }
            Ok(())
        }
        Err((coarse, e)) => check_message(&explain(&coarse, &e, set)),
    }
}

/// The model of a coarse copy of `p` (at most 16 positions and 4 slices, so
/// that a case builds it in milliseconds): `Ok(model)` with its parameters in
/// range, or the coarse preset and why it has no model; an `Err` when the
/// parameters of the model are out of range.
fn coarse_model(p: &Preset) -> Result<Result<Model, (Preset, ModelError)>, String> {
    let mut coarse = p.clone();
    coarse.mesh.positions = coarse.mesh.positions.min(16);
    coarse.mesh.slices = coarse.mesh.slices.min(4);
    match Model::from_preset(&coarse) {
        Ok(m) => {
            m.params
                .validate()
                .map_err(|e| format!("model out of range: {e}"))?;
            Ok(Ok(m))
        }
        Err(e) => Ok(Err((coarse, e))),
    }
}

/// A full simulation with a small budget: no NaN anywhere in its output.
fn full_run(p: &Preset) -> Result<bool, String> {
    let mut p = p.clone();
    p.mesh.positions = p.mesh.positions.min(32);
    p.mesh.slices = p.mesh.slices.min(8);
    let Ok(model) = Model::from_preset(&p) else {
        return Ok(false);
    };
    let settings = SimulationSettings {
        transient_periods: 10,
        recorded_periods: 16,
        trace_periods: 2,
        samples_per_period: 16,
        ..SimulationSettings::from_preset(&p)
    };
    if gearscope::budget::check(&model.params, &settings, RUN_BUDGET).is_err() {
        return Ok(false);
    }
    match simulate(&model.params, &settings, &Control::default()) {
        Err(e) => check_message(&e.to_string()).map(|_| false),
        Ok(sim) => {
            let mut all: Vec<f64> = sim.poincare.iter().flatten().copied().collect();
            all.extend(&sim.trace.x);
            all.extend(&sim.trace.v);
            all.extend(&sim.spectrum.amplitude);
            all.extend(sim.x_range);
            all.extend(sim.final_state);
            all.extend(sim.lyapunov_exponents.into_iter().flatten());
            match all.iter().position(|v| !v.is_finite()) {
                Some(i) => Err(format!("non-finite output value #{i}")),
                None => Ok(true),
            }
        }
    }
}

#[derive(Default)]
struct Tally {
    cases: usize,
    failures: Vec<(String, String)>,
    slowest: Duration,
}

/// `GEARSCOPE_FUZZ_SCALE` (default 1): the factor on every case count.
fn scale() -> f64 {
    std::env::var("GEARSCOPE_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0)
}

/// `cases` scaled by [`scale`], at least 1.
fn scaled(cases: usize) -> usize {
    ((cases as f64 * scale()) as usize).max(1)
}

impl Tally {
    /// Run one case, catching panics and timing it.
    fn case(&mut self, input: String, f: impl FnOnce() -> Result<(), String>) {
        let start = Instant::now();
        let r = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|p| {
            let m = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panic: {m}"))
        });
        self.slowest = self.slowest.max(start.elapsed());
        self.cases += 1;
        if let Err(e) = r {
            self.failures.push((input, e));
        }
    }

    /// Print `report` and write it to `target/FILE` (`.ci/run` prints and
    /// totals it), then fail with the first failure's reason and input; with
    /// `save_failures` (preset inputs), the first 50 failing inputs also go to
    /// `target/fuzz-failures/` (to be added to `tests/fuzz-corpus/`).
    fn finish(&self, report: &str, file: &str, save_failures: bool) {
        println!("{report}");
        let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("target");
        let _ = std::fs::write(target.join(file), format!("{report}\n"));
        let Some((input, why)) = self.failures.first() else {
            return;
        };
        if save_failures {
            let dir = target.join("fuzz-failures");
            let _ = std::fs::create_dir_all(&dir);
            for (i, (input, why)) in self.failures.iter().enumerate().take(50) {
                let _ = std::fs::write(dir.join(format!("{i}.toml")), input);
                let _ = std::fs::write(dir.join(format!("{i}.why")), why);
            }
        }
        panic!(
            "{report}\nfirst failure: {why}\ninput:\n{}",
            input.chars().take(3000).collect::<String>()
        );
    }
}

fn parse_file(text: &str, n: usize) -> Result<(), String> {
    match Preset::from_toml_str(text, &Origin::File("fuzz.toml".into())) {
        Ok(p) => check_accepted(&p, n % MODEL_EVERY == 0, &[]),
        Err(e) => check_message(&e.to_string()),
    }
}

fn apply_sets(base: &Preset, sets: &[String], n: usize) -> Result<(), String> {
    let mut p = base.clone();
    let mut applied = Vec::new();
    for a in sets {
        let before = p.clone();
        match p.apply_assignment(a) {
            Ok(()) => applied.push(a.split('=').next().unwrap_or("").trim().to_string()),
            Err(e) => {
                check_message(&e.to_string())?;
                if p != before {
                    return Err("a refused --set changed the preset".into());
                }
            }
        }
    }
    check_accepted(&p, n % MODEL_EVERY == 0, &applied)
}

fn corpus(tally: &mut Tally) {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-corpus");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .map(|d| d.flatten().map(|e| e.path()).collect())
        .unwrap_or_default();
    files.sort();
    assert!(files.len() >= 5, "the corpus is in {}", dir.display());
    for f in files {
        let text = std::fs::read_to_string(&f).unwrap();
        let name = f.display().to_string();
        if f.extension().is_some_and(|e| e == "set") {
            // One `KEY=VALUE` per line (`\n` inside a value written as `\\n`).
            let sets: Vec<String> = text.lines().map(|l| l.replace("\\n", "\n")).collect();
            tally.case(name, || apply_sets(&Preset::default(), &sets, 0));
        } else {
            tally.case(name, || parse_file(&text, 0));
        }
    }
}

#[test]
fn fuzz_presets_sets_and_runs() {
    let n = scaled;
    let start = Instant::now();
    let mut tally = Tally::default();
    corpus(&mut tally);
    let corpus_cases = tally.cases;
    let texts: Vec<&str> = builtin_names()
        .into_iter()
        .map(|b| Preset::builtin_text(b).unwrap())
        .collect();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for i in 0..n(FILES) {
        let original = *rng.pick(&texts);
        let text = mutate(&mut rng, original);
        tally.case(text.clone(), || parse_file(&text, i));
    }
    let all_keys: Vec<_> = keys().collect();
    let base = Preset::default();
    for i in 0..n(SETS) {
        let sets: Vec<String> = (0..1 + rng.below(4))
            .map(|_| {
                let spec = rng.pick(&all_keys);
                let key = match rng.below(20) {
                    0 => "operating.sped_rpm".to_string(),
                    _ => spec.path.replace('*', "steel"),
                };
                format!("{key}={}", value_for(&mut rng, spec.kind))
            })
            .collect();
        tally.case(sets.join(" | "), || apply_sets(&base, &sets, i));
    }
    let parse_cases = tally.cases;
    let mut finished = 0;
    for _ in 0..n(RUNS) {
        let names = builtin_names();
        let name: &str = names[rng.below(names.len())];
        let mut p = Preset::builtin(name).unwrap();
        for _ in 0..1 + rng.below(3) {
            let spec = rng.pick(&all_keys);
            let _ = p.set(
                &spec.path.replace('*', "steel"),
                &value_for(&mut rng, spec.kind),
            );
        }
        let label = p.to_toml_string();
        tally.case(label, || {
            finished += usize::from(full_run(&p)?);
            Ok(())
        });
    }
    let seconds = start.elapsed().as_secs_f64();
    let report = format!(
        "fuzz: {} cases ({} corpus, {} generated preset files and --set combinations, {} full runs of which {} simulated to the end), {} failures, {:.1} s, slowest case {:.3} s",
        tally.cases,
        corpus_cases,
        parse_cases - corpus_cases,
        tally.cases - parse_cases,
        finished,
        tally.failures.len(),
        seconds,
        tally.slowest.as_secs_f64()
    );
    if scale() >= 1.0 {
        assert!(parse_cases - corpus_cases >= 100_000, "{report}");
        assert!(finished >= 1_000, "{report}");
    }
    tally.finish(&report, "fuzz-report.txt", true);
}

/// Mutated map documents and checkpoints (issue 19).
const MAP_CASES: usize = 30_000;
/// Extreme magnitudes, one `--set` each.
const MAGNITUDE_CASES: usize = 30_000;
/// Atomic writes with random names and modes.
const WRITE_CASES: usize = 300;
/// Reads of special and malformed input files.
const INPUT_CASES: usize = 600;

/// A tiny real map (2 × 2 cells, short recordings) and its JSON text.
fn small_map() -> gearscope::regime_map::part::MapDocument {
    use gearscope::regime_map::part::{MapDocument, MapHeader};
    use gearscope::regime_map::{Axis, Branch, MapControl, MapSpec, compute_rows};
    let mut p = Preset::builtin("jump-hysteresis").unwrap();
    for (k, v) in [
        ("solver.transient_periods", "20"),
        ("solver.recorded_periods", "32"),
        ("solver.rtol", "1e-7"),
    ] {
        p.set(k, v).unwrap();
    }
    let axis = |key: &str, from, to| Axis {
        key: key.into(),
        from,
        to,
        n: 2,
    };
    let spec = MapSpec {
        x: axis("operating.speed_rpm", 800.0, 1200.0),
        y: axis("operating.error_amplitude", 0.02, 0.06),
        direction: Branch::Up,
    };
    let rows = compute_rows(&p, &spec, &[0, 1], &MapControl::default()).unwrap();
    MapDocument::from_rows(MapHeader::new(&p, &spec), None, rows)
}

/// One random edit of `text`'s lines: a digit changed, a line repeated,
/// deleted, cut, swapped, a word replaced or junk inserted.
fn mutate_lines(rng: &mut Rng, text: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let i = rng.below(lines.len());
    match rng.below(8) {
        0 | 1 => {
            let digits: Vec<usize> = lines[i]
                .char_indices()
                .filter(|(_, c)| c.is_ascii_digit())
                .map(|(j, _)| j)
                .collect();
            if let Some(&j) = digits.get(rng.below(digits.len().max(1))) {
                let d = (b'0' + rng.below(10) as u8) as char;
                lines[i].replace_range(j..j + 1, &d.to_string());
            }
        }
        2 => {
            let l = lines[i].clone();
            lines.insert(i, l);
        }
        3 => {
            lines.remove(i);
        }
        4 => {
            let cut = rng.below(lines[i].len() + 1);
            let cut = (0..=cut)
                .rev()
                .find(|&c| lines[i].is_char_boundary(c))
                .unwrap_or(0);
            lines[i].truncate(cut);
        }
        5 => {
            let j = rng.below(lines.len());
            lines.swap(i, j);
        }
        6 => {
            for (a, b) in [
                ("periodic", "chaotic"),
                ("chaotic", "periodic"),
                ("none", "flank"),
            ] {
                if lines[i].contains(a) {
                    lines[i] = lines[i].replacen(a, b, 1);
                    break;
                }
            }
        }
        _ => lines.insert(i, (*rng.pick(NASTY)).to_string()),
    }
    let mut out = lines.join("\n");
    if rng.below(4) != 0 {
        out.push('\n');
    }
    out
}

/// A corrupted map or checkpoint is refused or read as exactly the rows it
/// holds: never a row with other content, never a row twice.
fn map_case(
    orig: &gearscope::regime_map::part::MapDocument,
    rows: &[gearscope::regime_map::Row],
    text: &str,
    checkpoint: bool,
) -> Result<(), String> {
    use gearscope::regime_map::part::{MapDocument, merge, read_checkpoint};
    let (header, got) = if checkpoint {
        match read_checkpoint(text, "ck") {
            Ok(r) => r,
            Err(e) => return check_message(&e.to_string()),
        }
    } else {
        match MapDocument::parse(text, "part") {
            Ok(doc) => {
                let h = doc.header.clone();
                if let Err(e) = merge(vec![("part".into(), doc.clone())]) {
                    check_message(&e.to_string())?;
                }
                (h, doc.into_rows())
            }
            Err(e) => return check_message(&e.to_string()),
        }
    };
    if got.windows(2).any(|w| w[0].stats.iy >= w[1].stats.iy) {
        return Err("rows repeated or out of order".into());
    }
    if header != orig.header {
        return Ok(()); // the caller's same_map refuses another map
    }
    for r in &got {
        if rows.get(r.stats.iy) != Some(r) {
            return Err(format!("row {} accepted with other content", r.stats.iy));
        }
    }
    Ok(())
}

/// A single `--set` of an extreme magnitude: refused naming the key, or
/// accepted with (when `model`) a model in range or a model refusal naming
/// the key, and (when `full`) a clean full run.
fn magnitude_case(
    base: &Preset,
    key: &str,
    value: &str,
    model: bool,
    full: bool,
) -> Result<(), String> {
    let mut p = base.clone();
    if let Err(e) = p.set(key, value) {
        let msg = e.to_string();
        check_message(&msg)?;
        return if msg.contains(key) {
            Ok(())
        } else {
            Err(format!("refusal does not name {key}: {msg}"))
        };
    }
    if !model {
        return Ok(());
    }
    match coarse_model(&p)? {
        Ok(_) => {
            if full {
                full_run(&p)?;
            }
            Ok(())
        }
        Err((coarse, e)) => {
            let msg = explain(&coarse, &e, &[key.to_string()]);
            check_message(&msg)?;
            if msg.contains(key) {
                Ok(())
            } else {
                Err(format!("model refusal does not name {key}: {msg}"))
            }
        }
    }
}

/// A random legal file name of at most `max` bytes.
fn random_name(rng: &mut Rng, max: usize) -> String {
    const PIECES: [&str; 8] = ["a", "Z", "é", "歯", "𝒜", "-", "_", "9"];
    let target = 1 + rng.below(max);
    let mut s = String::new();
    loop {
        let p = *rng.pick(&PIECES);
        if s.len() + p.len() > target {
            break;
        }
        s.push_str(p);
    }
    if s.is_empty() { "n".into() } else { s }
}

/// New files follow the umask, replaced files keep their mode, any name up
/// to 255 bytes is written, no temporary file stays.
fn write_case(dir: &Path, name: &str, mode: u32, umask: u32) -> Result<(), String> {
    use gearscope::atomic_write::write_atomic;
    use std::os::unix::fs::PermissionsExt;
    let p = dir.join(name);
    let mode_of = |p: &Path| std::fs::metadata(p).map(|m| m.permissions().mode() & 0o7777);
    write_atomic(&p, b"one").map_err(|e| format!("{} bytes: {e}", name.len()))?;
    if mode_of(&p).ok() != Some(0o666 & !umask) {
        return Err(format!("new file mode {:o}", mode_of(&p).unwrap_or(0)));
    }
    std::fs::set_permissions(&p, std::fs::Permissions::from_mode(mode))
        .map_err(|e| e.to_string())?;
    write_atomic(&p, b"two").map_err(|e| e.to_string())?;
    if mode_of(&p).ok() != Some(mode) || std::fs::read(&p).ok().as_deref() != Some(b"two") {
        return Err(format!(
            "replaced file: mode {:o}, want {mode:o}",
            mode_of(&p).unwrap_or(0)
        ));
    }
    std::fs::remove_file(&p).map_err(|e| e.to_string())?;
    let left = std::fs::read_dir(dir).map_or(1, |d| d.count());
    if left != 0 {
        return Err(format!("{left} files left"));
    }
    Ok(())
}

/// Special files are refused at once; a file with one invalid byte is
/// refused naming its line.
fn input_case(rng: &mut Rng, dir: &Path, i: usize) -> Result<(), String> {
    use gearscope::input_file::read_text;
    let start = Instant::now();
    let specials = [
        "/dev/zero",
        "/dev/urandom",
        "/dev/null",
        "/dev/tty",
        "/proc/self/fd/0",
    ];
    let r = match i % 4 {
        0 => read_text(Path::new(specials[rng.below(specials.len())]))
            .err()
            .map(|e| e.to_string()),
        1 => read_text(&dir.join("fifo")).err().map(|e| e.to_string()),
        2 => read_text(dir).err().map(|e| e.to_string()),
        _ => {
            let lines = 1 + rng.below(50);
            let bad = rng.below(lines);
            let mut bytes = Vec::new();
            for l in 0..lines {
                bytes.extend_from_slice(if l == bad { b"x = \xff\xfe" } else { b"a = 1" });
                bytes.push(b'\n');
            }
            let f = dir.join("bad.toml");
            std::fs::write(&f, &bytes).map_err(|e| e.to_string())?;
            let want = format!("line {}", bad + 1);
            match read_text(&f) {
                Err(e) if e.to_string().contains(&want) => None,
                other => return Err(format!("want {want}: {other:?}")),
            }
        }
    };
    if let Some(msg) = &r {
        check_message(msg)?;
    } else if i % 4 != 3 {
        return Err("a special file was read".into());
    }
    if start.elapsed() > Duration::from_secs(2) {
        return Err(format!("took {:?}", start.elapsed()));
    }
    Ok(())
}

#[test]
fn fuzz_maps_files_and_magnitudes() {
    let n = scaled;
    let start = Instant::now();
    let mut tally = Tally::default();
    let mut rng = Rng(0xD1B5_4A32_D192_ED03);
    // Resume and merge corruption.
    let doc = small_map();
    let rows = doc.clone().into_rows();
    let json = doc.to_json();
    let mut ck = gearscope::regime_map::part::checkpoint_header_line(&doc.header, None);
    for r in &rows {
        ck.push_str(&gearscope::regime_map::part::checkpoint_row_line(r));
    }
    for i in 0..n(MAP_CASES) {
        let checkpoint = i % 2 == 0;
        let mut text = if checkpoint { ck.clone() } else { json.clone() };
        for _ in 0..1 + rng.below(3) {
            text = mutate_lines(&mut rng, &text);
        }
        tally.case(text.clone(), || map_case(&doc, &rows, &text, checkpoint));
    }
    let map_cases = tally.cases;
    // Extreme magnitudes.
    const EXTREME: [&str; 14] = [
        "1e-320",
        "5e-324",
        "-5e-324",
        "1e-300",
        "2.2250738585072014e-308",
        "1e-10",
        "1e-4",
        "1e10",
        "1e300",
        "1e308",
        "-1e308",
        "1.7976931348623157e308",
        "-0",
        "0",
    ];
    let numeric: Vec<_> = keys()
        .filter(|k| matches!(k.kind, KeyKind::Float(_) | KeyKind::Int(_)))
        .collect();
    let base = Preset::default();
    for i in 0..n(MAGNITUDE_CASES) {
        let key = rng.pick(&numeric).path.replace('*', "steel");
        let value = *rng.pick(&EXTREME);
        tally.case(format!("{key}={value}"), || {
            magnitude_case(&base, &key, value, i % MODEL_EVERY == 0, i % 97 == 0)
        });
    }
    let magnitude_cases = tally.cases - map_cases;
    // Long names and modes.
    let dir = tempfile::tempdir().unwrap();
    let status = std::fs::read_to_string("/proc/self/status").unwrap();
    let umask = status
        .lines()
        .find_map(|l| l.strip_prefix("Umask:"))
        .and_then(|v| u32::from_str_radix(v.trim(), 8).ok())
        .unwrap();
    for i in 0..n(WRITE_CASES) {
        let name = random_name(&mut rng, if i % 3 == 0 { 255 } else { 60 });
        let mode = 0o400 | (rng.below(0o1000) as u32 & 0o377) | (0o200 * (i % 2) as u32);
        tally.case(name.clone(), || write_case(dir.path(), &name, mode, umask));
    }
    // Special files as inputs.
    let inputs = tempfile::tempdir().unwrap();
    let fifo_made = std::process::Command::new("mkfifo")
        .arg(inputs.path().join("fifo"))
        .status()
        .is_ok_and(|s| s.success());
    assert!(fifo_made, "mkfifo");
    for i in 0..n(INPUT_CASES) {
        tally.case(format!("input case {i}"), || {
            input_case(&mut rng, inputs.path(), i)
        });
    }
    let report = format!(
        "fuzz (issue 19): {} cases ({map_cases} corrupted maps and checkpoints, {magnitude_cases} extreme magnitudes, {} writes of random names and modes, {} special or malformed inputs), {} failures, {:.1} s, slowest case {:.3} s",
        tally.cases,
        n(WRITE_CASES),
        n(INPUT_CASES),
        tally.failures.len(),
        start.elapsed().as_secs_f64(),
        tally.slowest.as_secs_f64()
    );
    tally.finish(&report, "fuzz-report-19.txt", false);
}
