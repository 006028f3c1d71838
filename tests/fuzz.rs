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
use gearscope::physical::Model;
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
    let mut coarse = p.clone();
    coarse.mesh.positions = coarse.mesh.positions.min(16);
    coarse.mesh.slices = coarse.mesh.slices.min(4);
    match Model::from_preset(&coarse) {
        Ok(m) => {
            m.params
                .validate()
                .map_err(|e| format!("model out of range: {e}"))?;
            let d = &m.derived;
            for (name, v) in [("km", d.km_n_per_m), ("me", d.equivalent_mass_kg)] {
                if !v.is_finite() && m.params.omega.is_finite() && m.stiffness.is_some() {
                    return Err(format!("derived {name} = {v}"));
                }
            }
            Ok(())
        }
        Err(e) => check_message(&explain(&coarse, &e, set)),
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

struct Tally {
    cases: usize,
    failures: Vec<(String, String)>,
    slowest: Duration,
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
    let scale: f64 = std::env::var("GEARSCOPE_FUZZ_SCALE")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.0);
    let n = |c: usize| ((c as f64 * scale) as usize).max(1);
    let start = Instant::now();
    let mut tally = Tally {
        cases: 0,
        failures: Vec::new(),
        slowest: Duration::ZERO,
    };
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
    println!("{report}");
    if scale >= 1.0 {
        assert!(parse_cases - corpus_cases >= 100_000, "{report}");
        assert!(finished >= 1_000, "{report}");
    }
    let target = Path::new(env!("CARGO_MANIFEST_DIR")).join("target");
    let _ = std::fs::write(target.join("fuzz-report.txt"), format!("{report}\n"));
    if !tally.failures.is_empty() {
        let dir = target.join("fuzz-failures");
        let _ = std::fs::create_dir_all(&dir);
        for (i, (input, why)) in tally.failures.iter().enumerate().take(50) {
            let _ = std::fs::write(dir.join(format!("{i}.toml")), input);
            let _ = std::fs::write(dir.join(format!("{i}.why")), why);
        }
        let (input, why) = &tally.failures[0];
        panic!(
            "{report}\nfirst failure: {why}\ninput:\n{}",
            input.chars().take(3000).collect::<String>()
        );
    }
}
