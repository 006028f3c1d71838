//! The key registry: every settable preset key, declared once, in the order
//! of `gearscope presets keys`.
//!
//! An entry names the field (its dotted key is the field's path in
//! [`Preset`]), its type and range, unit and help and, where the explorer has
//! one, its slider (place on screen, label, explore range, fine and coarse
//! steps, primary or secondary). From it come the key list and the schema
//! ([`keys`], [`key_spec`]), each key's access slot ([`slot`]) and the slider
//! table ([`sliders`]). The member keys (`driver.*`, `driven.*`) are declared
//! once for both members ([`member!`]); the `[dimensionless]` keys come from
//! the equation's own list of parameters ([`crate::dimensionless::params!`]).
//!
//! A new slider for an existing key is one `slider N { … }` clause on its
//! entry; the table is checked when the crate compiles (numeric key, one
//! slider per place, no gap) and by the tests below (every end of every
//! explore range passes validation).

use crate::dimensionless::params;
use crate::range::Range;
use crate::simulate::RTOL_RANGE;

use super::key::KeyKind::{self, Bool, Choice, Float, Int, Text};
use super::key::Step::{self, Add, Mul};
use super::key::{KeySpec, Slider};
use super::schema::Preset;
use super::slot::Slot;

/// Preset spellings of [`crate::gear::PairKind`] (serde's kebab-case; a test checks them).
pub const PAIR_NAMES: &[&str] = &["worm-helical", "spur", "helical"];
/// Preset spellings of [`crate::stiffness::HertzModel`].
pub const HERTZ_NAMES: &[&str] = &["yang-sun", "source", "point"];
/// Preset spellings of [`crate::stiffness::WormModel`].
pub const WORM_NAMES: &[&str] = &["rack", "virtual-spur"];
/// Preset spellings of [`crate::stiffness::LoadWidth`].
pub const LOAD_WIDTH_NAMES: &[&str] = &["dispersed", "ellipse", "full-face", "effective"];
/// Preset spellings of [`crate::stiffness::ToothModel`].
pub const TOOTH_NAMES: &[&str] = &["block", "fillet"];

/// The field behind a concrete key (`key` names the material of a
/// `materials.*` key); `None` when its table entry does not exist.
type SlotFn = for<'a> fn(&'a mut Preset, &str) -> Option<Slot<'a>>;

/// A slider as an entry declares it (the key and its spec are the entry's).
struct Look {
    label: &'static str,
    explore: (f64, f64),
    fine: Step,
    coarse: Step,
    primary: bool,
}

/// One key of the registry.
struct Entry {
    spec: KeySpec,
    slot: SlotFn,
    /// The explorer's slider on this key and its place on screen.
    slider: Option<(usize, Look)>,
}

/// The entries of one table, as a slice: `root` (top-level keys), `table`
/// (`section.field`) or `map` (`section.*.field`, a named entry of a map).
/// Each entry is `field: kind, unit, help` and optionally
/// `, slider PLACE { label, explore, fine, coarse, primary }`.
macro_rules! group {
    (@entry $path:expr, $kind:expr, $unit:literal, $help:literal,
        |$p:ident, $key:ident| $field:expr, $($slider:tt)*) => {
        Entry {
            spec: KeySpec {
                path: $path,
                kind: $kind,
                unit: $unit,
                help: $help,
            },
            slot: {
                fn slot<'a>($p: &'a mut Preset, $key: &str) -> Option<Slot<'a>> {
                    Some(Slot::from($field))
                }
                slot
            },
            slider: group!(@slider $($slider)*),
        }
    };
    (@slider) => { None };
    (@slider $at:literal { $($look:tt)* }) => { Some(($at, Look { $($look)* })) };
    (root { $($field:ident: $kind:expr, $unit:literal, $help:literal
        $(, slider $at:literal $look:tt)?;)* }) => {
        &[$(group!(@entry stringify!($field), $kind, $unit, $help,
            |p, _key| &mut p.$field, $($at $look)?)),*]
    };
    (table $section:ident { $($field:ident: $kind:expr, $unit:literal, $help:literal
        $(, slider $at:literal $look:tt)?;)* }) => {
        &[$(group!(@entry concat!(stringify!($section), ".", stringify!($field)), $kind,
            $unit, $help, |p, _key| &mut p.$section.$field, $($at $look)?)),*]
    };
    (map $section:ident { $($field:ident: $kind:expr, $unit:literal, $help:literal;)* }) => {
        &[$(group!(@entry concat!(stringify!($section), ".*.", stringify!($field)), $kind,
            $unit, $help,
            |p, key| &mut p.$section.get_mut(key.split('.').nth(1)?)?.$field,)),*]
    };
}

/// The keys of one member, declared once for `driver` and `driven`.
macro_rules! member {
    ($member:ident) => {
        group!(table $member {
            module_mm: Float(Range::open(0.0, 100.0)), "mm", "normal module";
            pressure_angle_deg: Float(Range::right_open(5.0, 45.0)), "deg",
                "normal pressure angle";
            teeth: Int(Range::closed(1.0, 10_000.0)), "", "number of teeth (starts)";
            face_width_mm: Float(Range::left_open(0.0, 10_000.0)), "mm", "face width";
            helix_angle_deg: Float(Range::right_open(0.0, 90.0)), "deg",
                "reference helix angle";
            profile_shift: Float(Range::closed(-1.0, 2.0)), "", "profile shift coefficient";
            // Below 1 µm the FE mesh of the bore degenerates (checked down to 1e-6 mm).
            bore_radius_mm: Float(Range::closed(1e-3, 10_000.0)), "mm", "bore (shaft) radius";
            material: Text, "", "name of a [materials] entry";
        })
    };
}

/// The `[dimensionless]` keys, from the equation's list of parameters.
macro_rules! dimensionless_keys {
    ($($(#[$doc:meta])* $field:ident $name:literal $range:expr, $unit:literal, $help:literal;)*) => {
        &[$(group!(@entry concat!("dimensionless.", $name), Float($range), $unit, $help,
            |p, _key| &mut p.dimensionless.$field,)),*]
    };
}

/// The registry, in key order.
const GROUPS: &[&[Entry]] = &[
    member!(driver),
    member!(driven),
    group!(root {
        version: Int(Range::closed(1.0, 1.0)), "", "preset format version";
        name: Text, "", "short name";
        description: Text, "", "one-line description";
    }),
    group!(table pair {
        kind: Choice(PAIR_NAMES), "", "kind of gear pair";
    }),
    group!(map materials {
        youngs_modulus_mpa: Float(Range::left_open(0.0, 1e7)), "MPa", "Young's modulus";
        poisson_ratio: Float(Range::open(0.0, 0.5)), "", "Poisson's ratio";
        density_g_cm3: Float(Range::left_open(0.0, 30.0)), "g/cm³", "density";
    }),
    group!(table tooth_form {
        addendum_coefficient: Float(Range::closed(0.5, 2.0)), "", "addendum h_a* (× m_n)";
        dedendum_coefficient: Float(Range::closed(0.6, 2.5)), "", "dedendum h_f* (× m_n)";
        tip_radius_coefficient: Float(Range::closed(0.0, 0.6)), "",
            "rack tip radius ρ* (× m_n)";
    }),
    group!(table inertia {
        driver_kg_m2: Float(Range::closed(0.0, 1e3)), "kg·m²",
            "attached inertia on the driver shaft",
            slider 6 { label: "inertia worm", explore: (1e-7, 1e-3),
                fine: Mul(1.1), coarse: Mul(2.0), primary: false };
        driven_kg_m2: Float(Range::closed(0.0, 1e3)), "kg·m²",
            "attached inertia on the driven shaft",
            slider 7 { label: "inertia gear", explore: (1e-6, 1e-2),
                fine: Mul(1.1), coarse: Mul(2.0), primary: false };
        include_blanks: Bool, "", "add the gear blanks' own inertia";
    }),
    group!(table operating {
        backlash_mm: Float(Range::closed(0.0, 10.0)), "mm", "half flank clearance b",
            slider 0 { label: "backlash b", explore: (0.0, 0.8),
                fine: Add(0.01), coarse: Add(0.1), primary: true };
        error_amplitude: Float(Range::closed(0.0, 10.0)), "", "error amplitude f_e = e_a/b_c",
            slider 1 { label: "error ampl. fe", explore: (0.0, 0.3),
                fine: Add(0.005), coarse: Add(0.05), primary: true };
        speed_rpm: Float(Range::left_open(0.0, 100_000.0)), "rpm", "driver speed",
            slider 2 { label: "speed n", explore: (100.0, 9000.0),
                fine: Add(50.0), coarse: Add(500.0), primary: true };
        damping_ratio: Float(Range::closed(0.0, 2.0)), "", "damping ratio ζ",
            slider 3 { label: "damping ζ", explore: (0.05, 0.2),
                fine: Add(0.005), coarse: Add(0.05), primary: true };
        // The torque's range is open at 0: its sweeps start one fine step above.
        torque_nm: Float(Range::left_open(0.0, 10_000.0)), "N·m",
            "load torque on the driven shaft",
            slider 4 { label: "torque T", explore: (0.005, 0.2),
                fine: Add(0.005), coarse: Add(0.05), primary: false };
        characteristic_length_mm: Float(Range::left_open(0.0, 100.0)), "mm", "scaling length b_c",
            slider 5 { label: "scale b_c", explore: (0.1, 1.0),
                fine: Add(0.01), coarse: Add(0.1), primary: false };
    }),
    group!(table mesh {
        slices: Int(Range::closed(1.0, 2000.0)), "", "slices along the face width";
        positions: Int(Range::closed(8.0, 8192.0)), "", "positions per mesh cycle";
        hertz: Choice(HERTZ_NAMES), "", "Hertz contact model";
        worm_model: Choice(WORM_NAMES), "", "how the worm tooth is modelled";
        load_width: Choice(LOAD_WIDTH_NAMES), "", "loaded width of the crossed pair";
        tooth_model: Choice(TOOTH_NAMES), "", "tooth of the potential energy method";
    }),
    group!(table stiffness {
        km_n_per_m: Float(Range::left_open(0.0, 1e13)), "N/m", "explicit mean mesh stiffness";
        k1: Float(Range::closed(0.0, 0.99)), "", "explicit relative amplitude k1/k_m";
        phi_rad: Float(Range::closed(-std::f64::consts::TAU, std::f64::consts::TAU)), "rad",
            "explicit stiffness phase";
    }),
    group!(table solver {
        rtol: Float(RTOL_RANGE), "", "relative tolerance";
        atol: Float(Range::closed(1e-16, 1e-2)), "", "absolute tolerance";
        transient_periods: Int(Range::closed(0.0, 1e6)), "", "discarded mesh periods";
        recorded_periods: Int(Range::closed(16.0, 1e6)), "", "recorded mesh periods";
        trace_periods: Int(Range::closed(1.0, 1e4)), "", "mesh periods in the time trace";
        samples_per_period: Int(Range::closed(8.0, 4096.0)), "", "samples per mesh period";
        max_steps: Int(Range::closed(1e3, 1e12)), "",
            "work budget: most estimated solver steps of one simulation";
    }),
    params!(dimensionless_keys),
];

/// The registry at run time: one copy of [`GROUPS`] (each use of a `const`
/// may be a copy of its own).
static REGISTRY: &[&[Entry]] = GROUPS;

/// Every entry, in key order.
fn entries() -> impl Iterator<Item = &'static Entry> {
    REGISTRY.iter().flat_map(|g| g.iter())
}

/// Every settable key of the schema.
pub fn keys() -> impl Iterator<Item = &'static KeySpec> {
    entries().map(|e| &e.spec)
}

/// The spec of the concrete dotted key `key`.
pub fn key_spec(key: &str) -> Option<&'static KeySpec> {
    keys().find(|k| k.matches(key))
}

/// The field behind `key` in `p`, if the key exists (and, for a material
/// field, the material does).
pub(crate) fn slot<'a>(p: &'a mut Preset, key: &str) -> Option<Slot<'a>> {
    let entry = entries().find(|e| e.spec.matches(key))?;
    (entry.slot)(p, key)
}

/// The explorer's sliders, in screen order: the registry's slider entries
/// placed by their `slider N`.
pub fn sliders() -> &'static [Slider] {
    &SLIDERS
}

static SLIDERS: [Slider; slider_count()] = place_sliders();

/// How many entries have a slider.
const fn slider_count() -> usize {
    let (mut n, mut g) = (0, 0);
    while g < GROUPS.len() {
        let mut i = 0;
        while i < GROUPS[g].len() {
            if GROUPS[g][i].slider.is_some() {
                n += 1;
            }
            i += 1;
        }
        g += 1;
    }
    n
}

/// The slider table, each slider at its place; refuses (when the crate
/// compiles) a slider on a non-numeric key, two sliders at one place, or a
/// place left empty.
const fn place_sliders() -> [Slider; slider_count()] {
    const NONE: KeySpec = KeySpec {
        path: "",
        kind: KeyKind::Bool,
        unit: "",
        help: "",
    };
    let mut out = [Slider {
        key: "",
        label: "",
        explore: (0.0, 0.0),
        fine: Add(0.0),
        coarse: Add(0.0),
        primary: false,
        spec: &NONE,
    }; slider_count()];
    let mut g = 0;
    while g < GROUPS.len() {
        let mut i = 0;
        while i < GROUPS[g].len() {
            let entry = &GROUPS[g][i];
            if let Some((at, look)) = &entry.slider {
                assert!(*at < out.len(), "a slider's place is beyond the table");
                assert!(out[*at].key.is_empty(), "two sliders at one place");
                assert!(
                    matches!(entry.spec.kind, Float(_) | Int(_)),
                    "a slider on a key that is not numeric"
                );
                out[*at] = Slider {
                    key: entry.spec.path,
                    label: look.label,
                    explore: look.explore,
                    fine: look.fine,
                    coarse: look.coarse,
                    primary: look.primary,
                    spec: &entry.spec,
                };
            }
            i += 1;
        }
        g += 1;
    }
    let mut k = 0;
    while k < out.len() {
        assert!(!out[k].key.is_empty(), "a slider place is left empty");
        k += 1;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dimensionless::DimensionlessParams;
    use crate::gear::PairKind;
    use crate::preset::literal::Literal;
    use crate::preset::slot::{read, write};
    use crate::preset::{MeshSection, SolverSection};
    use crate::simulate::SimulationSettings;
    use crate::stiffness::{HertzModel, LoadWidth, MeshSettings, ToothModel, WormModel};
    use serde::Serialize;

    /// A concrete key of each entry (`materials.*` for the default preset's
    /// first material).
    fn concrete(spec: &KeySpec, p: &Preset) -> String {
        let material = p.materials.keys().next().unwrap();
        spec.path.replace('*', material)
    }

    /// A value of the key's type different from `before`, as TOML.
    fn other_value(spec: &KeySpec, before: Option<&toml::Value>) -> toml::Value {
        use toml::Value as V;
        match spec.kind {
            Float(r) | Int(r) => {
                let lo = if r.min_open {
                    r.min + (r.max - r.min) / 4.0
                } else {
                    r.min
                };
                let hi = if r.max_open {
                    r.max - (r.max - r.min) / 4.0
                } else {
                    r.max
                };
                let pick =
                    match before.and_then(|v| v.as_float().or(v.as_integer().map(|i| i as f64))) {
                        Some(v) if v == lo => hi,
                        _ => lo,
                    };
                if matches!(spec.kind, Int(_)) {
                    V::Integer(pick as i64)
                } else {
                    V::Float(pick)
                }
            }
            Choice(words) => {
                let w = words
                    .iter()
                    .find(|w| before.and_then(|b| b.as_str()) != Some(w));
                V::String(w.unwrap().to_string())
            }
            Bool => V::Boolean(!before.and_then(|b| b.as_bool()).unwrap_or(false)),
            Text => V::String(format!(
                "{}-changed",
                before.and_then(|b| b.as_str()).unwrap_or("")
            )),
        }
    }

    /// Every TOML leaf of a preset as (dotted key, value).
    fn leaves(p: &Preset) -> Vec<(String, toml::Value)> {
        crate::preset::validate::flatten(&p.to_value())
    }

    #[test]
    fn every_key_has_a_slot_and_every_slot_is_its_keys_field() {
        let base = Preset::default();
        let n = keys().count();
        assert_eq!(n, 59, "the schema's keys");
        for spec in keys() {
            let key = concrete(spec, &base);
            let mut p = base.clone();
            let before = read(slot(&mut p, &key).unwrap());
            let value = other_value(spec, before.as_ref());
            let lit = match &value {
                toml::Value::Float(f) => Literal::Num(*f),
                toml::Value::Integer(i) => Literal::Int(*i),
                toml::Value::Boolean(b) => Literal::Bool(*b),
                toml::Value::String(s) => Literal::Word(s.clone()),
                other => panic!("{other:?}"),
            };
            assert!(write(slot(&mut p, &key).unwrap(), &lit), "{key}");
            // Writing through the slot changed exactly the TOML leaf named
            // by the key, to the value written: the slot is the key's field.
            let changed: Vec<(String, toml::Value)> = leaves(&p)
                .into_iter()
                .filter(|(k, v)| {
                    leaves(&base)
                        .iter()
                        .find(|(bk, _)| bk == k)
                        .map(|(_, bv)| bv)
                        != Some(v)
                })
                .collect();
            // (`version` has one allowed value: it is written unchanged.)
            let expect = if before.as_ref() == Some(&value) {
                vec![]
            } else {
                vec![(key.clone(), value.clone())]
            };
            assert_eq!(changed, expect, "{key}");
            assert_eq!(read(slot(&mut p, &key).unwrap()), Some(value), "{key}");
        }
    }

    #[test]
    fn every_leaf_of_a_full_preset_is_a_key() {
        let mut p = Preset::default();
        for name in crate::dimensionless::DimensionlessParams::FIELDS {
            p.set(&format!("dimensionless.{name}"), "0.5").unwrap();
        }
        for key in ["stiffness.km_n_per_m", "stiffness.k1", "stiffness.phi_rad"] {
            p.set(key, "0.5").unwrap();
        }
        let all = leaves(&p);
        assert_eq!(
            all.len(),
            keys().count() + 3 * (p.materials.len() - 1),
            "{all:?}"
        );
        for (key, _) in all {
            assert!(key_spec(&key).is_some(), "{key} has no entry");
        }
    }

    #[test]
    fn the_slider_table_is_the_registrys_slider_entries_in_order() {
        let mut declared: Vec<(usize, &KeySpec, &Look)> = entries()
            .filter_map(|e| e.slider.as_ref().map(|(at, look)| (*at, &e.spec, look)))
            .collect();
        declared.sort_by_key(|(at, _, _)| *at);
        let table = sliders();
        assert_eq!(table.len(), declared.len());
        for (i, (s, (at, spec, look))) in table.iter().zip(&declared).enumerate() {
            assert_eq!(*at, i, "the places are 0, 1, …");
            assert_eq!(s.key, spec.path);
            assert_eq!(s.spec(), *spec);
            assert_eq!(
                (s.label, s.explore, s.fine, s.coarse, s.primary),
                (
                    look.label,
                    look.explore,
                    look.fine,
                    look.coarse,
                    look.primary
                )
            );
            assert!(
                matches!(spec.kind, Float(_) | Int(_)),
                "{} is numeric",
                s.key
            );
            assert_eq!(Some(s.range()), spec.range());
        }
        assert_eq!(table.iter().filter(|s| s.primary).count(), 4);
    }

    #[test]
    fn both_ends_of_every_explore_range_are_valid_values() {
        for s in sliders() {
            let (lo, hi) = s.explore;
            assert!(lo < hi, "{}", s.key);
            if s.key == "operating.torque_nm" {
                assert!(lo > 0.0, "torque's explore range starts above 0: {lo}");
            }
            for v in [lo, hi] {
                let mut p = Preset::default();
                p.set_f64(s.key, v)
                    .unwrap_or_else(|e| panic!("{} = {v}: {e}", s.key));
                assert_eq!(p.get_f64(s.key), Some(v));
                // The whole preset stays valid and builds its model, as a
                // sweep or a map over the range needs (torque once began at 0).
                p.validate()
                    .unwrap_or_else(|e| panic!("{} = {v}: {e}", s.key));
                crate::model::Model::from_preset(&p)
                    .unwrap_or_else(|e| panic!("{} = {v}: the model: {e}", s.key));
            }
            assert!(matches!(s.fine, Add(d) | Mul(d) if d > 0.0));
            assert!(matches!(s.coarse, Add(d) | Mul(d) if d > 0.0));
        }
    }

    #[test]
    fn one_schema_for_enums_defaults_and_ranges() {
        // Every preset word of an enum key deserialises to the core's enum
        // and serialises back to the same word.
        fn check<T: serde::de::DeserializeOwned + Serialize>(words: &[&str]) {
            for w in words {
                let v: T = toml::Value::String(w.to_string()).try_into().unwrap();
                assert_eq!(toml::Value::try_from(v).unwrap().as_str(), Some(*w));
            }
        }
        check::<HertzModel>(HERTZ_NAMES);
        check::<WormModel>(WORM_NAMES);
        check::<LoadWidth>(LOAD_WIDTH_NAMES);
        check::<ToothModel>(TOOTH_NAMES);
        check::<PairKind>(PAIR_NAMES);
        // The defaults are the engine's and the simulation's.
        let m = MeshSettings::default();
        assert_eq!(MeshSection::default().positions, m.positions as i64);
        assert_eq!(MeshSection::default().hertz, m.hertz);
        assert_eq!(MeshSection::default().tooth_model, m.tooth_model);
        let s = SimulationSettings::default();
        assert_eq!(SolverSection::default().rtol, s.rtol);
        assert_eq!(
            SolverSection::default().recorded_periods,
            s.recorded_periods as i64
        );
        // The [dimensionless] keys carry the model's ranges.
        for (i, name) in DimensionlessParams::FIELDS.iter().enumerate() {
            let spec = key_spec(&format!("dimensionless.{name}")).unwrap();
            assert_eq!(spec.kind, KeyKind::Float(DimensionlessParams::RANGES[i]));
        }
        assert_eq!(
            key_spec("solver.rtol").unwrap().kind,
            KeyKind::Float(RTOL_RANGE)
        );
        // The simulation refuses what the schema refuses.
        let s = SimulationSettings {
            rtol: 1e-14,
            ..SimulationSettings::default()
        };
        let p = DimensionlessParams {
            zeta: 0.1,
            c: 1.0,
            k1: 0.0,
            phi: 0.0,
            fn_: 0.1,
            fe: 0.0,
            omega: 1.0,
            backlash: 0.0,
        };
        let control = crate::simulate::Control::default();
        assert!(crate::simulate::simulate(&p, &s, &control).is_err());
    }
}
