//! The schema's listed ranges are the checks: every numeric key at its listed
//! minimum and maximum (accepted, or refused by the model with the key, the
//! derived quantity and a passing range named), just outside them (refused
//! with the key named), and property tests of set → get for every key.

use gearscope::diagnose::explain;
use gearscope::physical::Model;
use gearscope::preset::{KeyKind, KeySpec, Preset, Range, keys};
use proptest::prelude::*;

/// The concrete key of a spec (`materials.*` → the default's `steel`).
fn concrete(spec: &KeySpec) -> String {
    spec.path.replace('*', "steel")
}

fn numeric() -> Vec<(String, Range, bool)> {
    keys()
        .filter_map(|k| match k.kind {
            KeyKind::Float(r) => Some((concrete(k), r, false)),
            KeyKind::Int(r) => Some((concrete(k), r, true)),
            _ => None,
        })
        .collect()
}

/// The bounds as listed in messages, read back as numbers.
fn listed(r: &Range) -> (f64, f64) {
    let text = r.to_string();
    let inner = &text[1..text.len() - 1];
    let (a, b) = inner.split_once(", ").unwrap();
    (a.parse().unwrap(), b.parse().unwrap())
}

/// A value just outside a bound: the bound itself when open, else one step out.
fn outside(bound: f64, open: bool, dir: f64, int: bool) -> f64 {
    if open {
        bound
    } else if int {
        bound + dir
    } else {
        bound + dir * (bound.abs() * 1e-6).max(1e-300)
    }
}

#[test]
fn listed_bounds_are_accepted_and_just_outside_refused_with_the_key() {
    let base = Preset::default();
    for (key, r, int) in numeric() {
        let (lo, hi) = listed(&r);
        for (v, open) in [(lo, r.min_open), (hi, r.max_open)] {
            let mut p = base.clone();
            let inside = if open {
                // An open bound is listed as the bound; a value next to it is allowed.
                if v == lo {
                    v + (v.abs() * 1e-6).max(1e-9)
                } else {
                    v - (v.abs() * 1e-6).max(1e-9)
                }
            } else {
                v
            };
            let inside = if int { inside.round() } else { inside };
            p.set_f64(&key, inside)
                .unwrap_or_else(|e| panic!("{key} = {inside} listed as allowed: {e}"));
            assert_eq!(p.get_f64(&key), Some(inside), "{key}");
            if let Err(e) = Model::from_preset(&p) {
                // A derived-quantity or cross-check refusal names this key and
                // what of it would pass.
                let msg = explain(&p, &e, std::slice::from_ref(&key));
                assert!(msg.starts_with(&key), "{key}: {msg}");
                assert!(
                    msg.contains("would pass") || msg.contains("no value of"),
                    "{key}: {msg}"
                );
            }
        }
        for (v, open, dir) in [(r.min, r.min_open, -1.0), (r.max, r.max_open, 1.0)] {
            let out = outside(v, open, dir, int);
            let mut p = base.clone();
            let e = p.set_f64(&key, out).expect_err(&format!("{key} = {out}"));
            assert!(e.to_string().contains(&key), "{key}: {e}");
            assert_eq!(p, base, "a refused value leaves the preset unchanged");
        }
        for bad in ["nan", "inf", "-inf"] {
            let e = base.clone().set(&key, bad).unwrap_err().to_string();
            assert!(e.starts_with(&format!("{key} = {bad}")), "{e}");
        }
    }
}

#[test]
fn every_choice_and_text_key_round_trips() {
    for spec in keys() {
        let key = concrete(spec);
        let mut p = Preset::default();
        match spec.kind {
            KeyKind::Choice(words) => {
                for w in words {
                    p.set(&key, w)
                        .unwrap_or_else(|e| panic!("{key} = {w}: {e}"));
                    assert_eq!(p.get(&key).unwrap().as_str(), Some(*w), "{key}");
                }
                let e = p.set(&key, "bogus").unwrap_err().to_string();
                assert!(e.contains(&key) && e.contains(words[0]), "{e}");
            }
            KeyKind::Bool => {
                for b in [true, false] {
                    p.set(&key, &b.to_string()).unwrap();
                    assert_eq!(p.get(&key).unwrap().as_bool(), Some(b));
                }
                assert!(p.set(&key, "yes").is_err());
            }
            KeyKind::Text if key.ends_with("material") => {
                p.set(&key, "steel").unwrap();
                let e = p.set(&key, "unobtainium").unwrap_err().to_string();
                assert!(e.contains(&key) && e.contains("steel"), "{e}");
            }
            KeyKind::Text => {
                p.set(&key, "\"a name\"").unwrap();
                assert_eq!(p.get(&key).unwrap().as_str(), Some("a name"));
                let e = p.set(&key, "\"\\u001b[2J\"").unwrap_err().to_string();
                assert!(e.contains(&key) && !e.contains('\u{1b}'), "{e:?}");
            }
            _ => {}
        }
    }
}

#[test]
fn set_value_must_be_exactly_one_literal() {
    let mut p = Preset::default();
    for junk in [
        "0x10",
        "1_000",
        "5 # comment",
        "1\nw = 2",
        "1 2",
        "[1]",
        "\"1\"",
    ] {
        let e = p
            .set("operating.backlash_mm", junk)
            .expect_err(junk)
            .to_string();
        assert!(e.starts_with("operating.backlash_mm = "), "{e}");
        assert!(!e.contains('\n'), "{e:?}");
    }
    let e = p.set("mesh.slices", "4.0").unwrap_err().to_string();
    assert!(e.contains("an integer"), "{e}");
    let e = p
        .set("mesh.hertz", "\"point\" # c")
        .unwrap_err()
        .to_string();
    assert!(e.contains("mesh.hertz"), "{e}");
}

#[test]
fn derived_refusal_names_quantity_key_and_a_passing_range() {
    // Issue 10 item 4: the listed maximum torque gives f_n out of range.
    let mut p = Preset::default();
    p.set("operating.torque_nm", "10000").unwrap();
    let e = Model::from_preset(&p).unwrap_err();
    let msg = explain(&p, &e, &["operating.torque_nm".into()]);
    assert!(msg.starts_with("operating.torque_nm = 10000"), "{msg}");
    assert!(msg.contains("dimensionless.fn"), "{msg}");
    // The range it offers passes at its upper end and fails above it.
    let tail = msg.split("operating.torque_nm in about [").nth(1).unwrap();
    let hi: f64 = tail
        .split(']')
        .next()
        .unwrap()
        .split(", ")
        .nth(1)
        .unwrap()
        .parse()
        .unwrap();
    let mut ok = Preset::default();
    ok.set_f64("operating.torque_nm", hi).unwrap();
    assert!(Model::from_preset(&ok).is_ok(), "{hi}");
    // c set directly is never called derived.
    let mut q = Preset::default();
    q.set("dimensionless.c", "1e-4").unwrap();
    Model::from_preset(&q).unwrap();
}

#[test]
fn mismatch_names_both_members_keys() {
    let mut p = Preset::default();
    p.set("driver.module_mm", "50").unwrap();
    let e = Model::from_preset(&p).unwrap_err();
    let msg = explain(&p, &e, &["driver.module_mm".into()]);
    assert!(msg.starts_with("driver.module_mm = 50"), "{msg}");
    assert!(msg.contains("driven.module_mm"), "{msg}");
    assert!(
        msg.contains("driver.module_mm = 0.3 would pass") || msg.contains("would pass"),
        "{msg}"
    );
}

#[test]
fn integer_sweeps_are_rounded_with_a_note() {
    let vals = gearscope::bifurcation::values(1.0, 2000.0, 5);
    let (v, note) = gearscope::preset::sweep_values("mesh.slices", vals.clone());
    assert!(v.iter().all(|x| x.fract() == 0.0), "{v:?}");
    assert!(note.unwrap().contains("rounded"));
    for x in &v {
        Preset::default().set_f64("mesh.slices", *x).unwrap();
    }
    let (v, note) = gearscope::preset::sweep_values("mesh.slices", vec![1.0, 1.2, 1.4, 2.0]);
    assert_eq!(v, vec![1.0, 2.0]);
    assert!(note.unwrap().contains("2 distinct"));
    let (w, none) = gearscope::preset::sweep_values("operating.speed_rpm", vals.clone());
    assert_eq!((w, none), (vals, None));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn set_get_round_trip_for_every_numeric_key(i in 0usize..200, t in 0.0..=1.0f64) {
        let all = numeric();
        let (key, r, int) = &all[i % all.len()];
        let v = {
            let x = r.min + (r.max - r.min) * t;
            if *int { x.round() } else { x }
        };
        let mut p = Preset::default();
        if r.contains(v) {
            p.set_f64(key, v).unwrap();
            prop_assert_eq!(p.get_f64(key), Some(v));
        }
    }

    #[test]
    fn out_of_range_and_non_finite_are_refused_naming_the_key(i in 0usize..200, far in 1.0f64..1e6, pick in 0u8..3) {
        let all = numeric();
        let (key, r, _) = &all[i % all.len()];
        let v = match pick {
            0 => r.max + far * r.max.abs().max(1.0),
            1 => r.min - far * r.min.abs().max(1.0),
            _ => f64::NAN,
        };
        let mut p = Preset::default();
        let e = p.set_f64(key, v).unwrap_err().to_string();
        prop_assert!(e.starts_with(key.as_str()), "{}", e);
        prop_assert!(e.len() < 300, "{}", e);
    }
}

#[test]
fn shaft_angle_cross_check_names_both_helix_keys() {
    let mut p = Preset::default();
    p.set("driver.helix_angle_deg", "10").unwrap();
    let e = Model::from_preset(&p).unwrap_err();
    let msg = explain(&p, &e, &["driver.helix_angle_deg".into()]);
    assert!(
        msg.contains("driver.helix_angle_deg = 10") && msg.contains("driven.helix_angle_deg"),
        "{msg}"
    );
}
