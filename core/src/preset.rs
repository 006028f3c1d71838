//! Presets: the TOML files that hold a gear pair, its operating point and the
//! solver settings — parsing, the key schema, validation and `--set KEY=VALUE`.
//!
//! Conventions:
//! - Units are in the key names (`_mm`, `_deg`, `_rpm`, `_nm`, `_kg_m2`, `_mpa`,
//!   `_g_cm3`); `operating.error_amplitude` is the dimensionless f_e = e_a/b_c.
//! - Every settable key is listed in [`KEYS`] with its type and allowed range;
//!   [`Preset::validate`] checks every numeric key against it, so the schema,
//!   the CLI's `--set`, the terminal sliders and the error messages share one
//!   source of truth.
//! - Errors name the file, the line (when the key is in the file), the key, the
//!   value and the allowed range. Parsing never panics.
//! - Writing a preset goes through a temporary file in the same directory and a
//!   rename, so a preset on disk is never half-written.

use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::dimensionless::DimensionlessParams;
use crate::gear::{GearPair, Material, Member, MemberSpec, PairKind, ToothForm};
use crate::numfmt::{clean, echo, escape, msg_num};
use crate::preset_access::{self as access, Literal};
use crate::simulate::SimulationSettings;
use crate::stiffness::{HertzModel, LoadWidth, MeshSettings, ToothModel, WormModel};

/// The preset format version this build reads and writes.
pub const VERSION: i64 = 1;

/// A complete preset (the TOML file's top level).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Preset {
    /// Format version; must equal [`VERSION`].
    pub version: i64,
    /// Short name (shown in the explorer).
    #[serde(default)]
    pub name: String,
    /// One-line description.
    #[serde(default)]
    pub description: String,
    /// What kind of pair.
    pub pair: PairSection,
    /// The driving member (the worm in the source).
    pub driver: MemberSpec,
    /// The driven member (the helical gear in the source).
    pub driven: MemberSpec,
    /// Named materials referenced by the members.
    pub materials: BTreeMap<String, Material>,
    /// Basic-rack tooth form of both members.
    #[serde(default)]
    pub tooth_form: ToothForm,
    /// Attached (motor / load) inertias.
    pub inertia: Inertia,
    /// The operating point.
    pub operating: Operating,
    /// Mesh-stiffness computation settings.
    #[serde(default)]
    pub mesh: MeshSection,
    /// Optional explicit stiffness (overrides the computed k_m, k1, φ).
    #[serde(default, skip_serializing_if = "StiffnessOverride::is_empty")]
    pub stiffness: StiffnessOverride,
    /// Solver and recording settings.
    #[serde(default)]
    pub solver: SolverSection,
    /// Optional overrides of the dimensionless parameters.
    #[serde(default, skip_serializing_if = "DimensionlessOverride::is_empty")]
    pub dimensionless: DimensionlessOverride,
}

/// `[pair]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairSection {
    /// `worm-helical`, `spur` or `helical`.
    pub kind: PairKind,
}

/// `[inertia]`: inertias attached to the shafts, on top of the gear blanks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Inertia {
    /// Attached inertia on the driver (worm) shaft, kg·m².
    pub driver_kg_m2: f64,
    /// Attached inertia on the driven (gear) shaft, kg·m².
    pub driven_kg_m2: f64,
    /// Add the inertia of the gear blanks computed from geometry and density.
    #[serde(default = "yes")]
    pub include_blanks: bool,
}

fn yes() -> bool {
    true
}

/// `[operating]`: the operating point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Half flank clearance b, mm (β_b = b / b_c).
    pub backlash_mm: f64,
    /// Dimensionless error amplitude f_e = e_a / b_c.
    pub error_amplitude: f64,
    /// Driver (worm) speed, rpm.
    pub speed_rpm: f64,
    /// Damping ratio ζ.
    pub damping_ratio: f64,
    /// Load torque on the driven (gear) shaft, N·m.
    pub torque_nm: f64,
    /// Characteristic length b_c of the scaling x = X / b_c, mm.
    pub characteristic_length_mm: f64,
}

/// `[mesh]`: how the mesh stiffness is computed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MeshSection {
    /// Slices along the face width.
    pub slices: i64,
    /// Positions per mesh cycle.
    pub positions: i64,
    /// Hertz contact model: `yang-sun`, `source` or `point`.
    pub hertz: HertzModel,
    /// How the worm tooth is modelled: `rack` or `virtual-spur`.
    pub worm_model: WormModel,
    /// Loaded width of the crossed pair: `effective` (the default, fitted to
    /// the built-in 3-D FE; docs/model.md §11), `dispersed`, `ellipse` or
    /// `full-face`.
    pub load_width: LoadWidth,
    /// Tooth of the potential energy method: `fillet` (the real tooth, fitted
    /// to the built-in FE; the default; docs/model.md §11) or `block`.
    pub tooth_model: ToothModel,
}

impl Default for MeshSection {
    /// The stiffness engine's own defaults ([`MeshSettings::default`]).
    fn default() -> Self {
        let d = MeshSettings::default();
        MeshSection {
            slices: d.slices as i64,
            positions: d.positions as i64,
            hertz: d.hertz,
            worm_model: d.worm_model,
            load_width: d.load_width,
            tooth_model: d.tooth_model,
        }
    }
}

/// `[stiffness]`: explicit mesh stiffness, each field optional.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StiffnessOverride {
    /// Mean mesh stiffness k_m, N/m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub km_n_per_m: Option<f64>,
    /// Relative first-harmonic amplitude k1 / k_m.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k1: Option<f64>,
    /// Phase φ of the first harmonic, rad.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi_rad: Option<f64>,
}

impl StiffnessOverride {
    fn is_empty(&self) -> bool {
        self.km_n_per_m.is_none() && self.k1.is_none() && self.phi_rad.is_none()
    }
}

/// `[solver]`: integration tolerances and what is recorded.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SolverSection {
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// Mesh periods discarded as transient before recording.
    pub transient_periods: i64,
    /// Mesh periods recorded (Poincaré points, spectrum, Lyapunov).
    pub recorded_periods: i64,
    /// Mesh periods kept in the time trace (the last ones recorded).
    pub trace_periods: i64,
    /// Samples per mesh period of the trace and the spectrum.
    pub samples_per_period: i64,
    /// Work budget: the most solver steps a simulation may be estimated to
    /// take before it is refused (see [`crate::budget`]).
    pub max_steps: i64,
}

impl Default for SolverSection {
    /// The simulation's own defaults ([`SimulationSettings::default`]).
    fn default() -> Self {
        let d = SimulationSettings::default();
        SolverSection {
            rtol: d.rtol,
            atol: d.atol,
            transient_periods: d.transient_periods as i64,
            recorded_periods: d.recorded_periods as i64,
            trace_periods: d.trace_periods as i64,
            samples_per_period: d.samples_per_period as i64,
            max_steps: crate::budget::DEFAULT_MAX_STEPS,
        }
    }
}

/// `[dimensionless]`: overrides of the derived dimensionless parameters.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DimensionlessOverride {
    /// ζ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zeta: Option<f64>,
    /// c.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c: Option<f64>,
    /// k1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k1: Option<f64>,
    /// φ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub phi: Option<f64>,
    /// f_n.
    #[serde(default, rename = "fn", skip_serializing_if = "Option::is_none")]
    pub fn_: Option<f64>,
    /// f_e.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fe: Option<f64>,
    /// ω.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub omega: Option<f64>,
    /// β_b.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub backlash: Option<f64>,
}

impl DimensionlessOverride {
    fn is_empty(&self) -> bool {
        self.as_array().iter().all(|(_, v)| v.is_none())
    }

    /// The override of the field `name` (one of [`DimensionlessParams::FIELDS`]).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut Option<f64>> {
        Some(match name {
            "zeta" => &mut self.zeta,
            "c" => &mut self.c,
            "k1" => &mut self.k1,
            "phi" => &mut self.phi,
            "fn" => &mut self.fn_,
            "fe" => &mut self.fe,
            "omega" => &mut self.omega,
            "backlash" => &mut self.backlash,
            _ => return None,
        })
    }

    /// The overrides as `(name, value)` pairs in [`crate::dimensionless::DimensionlessParams::FIELDS`] order.
    pub fn as_array(&self) -> [(&'static str, Option<f64>); 8] {
        [
            ("zeta", self.zeta),
            ("c", self.c),
            ("k1", self.k1),
            ("phi", self.phi),
            ("fn", self.fn_),
            ("fe", self.fe),
            ("omega", self.omega),
            ("backlash", self.backlash),
        ]
    }
}

/// The type of a preset key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeyKind {
    /// A float in a range.
    Float(Range),
    /// An integer in a range.
    Int(Range),
    /// One of a fixed set of words.
    Choice(&'static [&'static str]),
    /// true / false.
    Bool,
    /// Free text.
    Text,
}

/// A numeric range; the bounds are inclusive unless marked open.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    /// Lower bound.
    pub min: f64,
    /// Upper bound.
    pub max: f64,
    /// The lower bound itself is not allowed.
    pub min_open: bool,
    /// The upper bound itself is not allowed.
    pub max_open: bool,
}

impl Range {
    /// `[min, max]`.
    pub const fn closed(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: false,
            max_open: false,
        }
    }
    /// `(min, max]`.
    pub const fn left_open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: true,
            max_open: false,
        }
    }
    /// `(min, max)`.
    pub const fn open(min: f64, max: f64) -> Self {
        Range {
            min,
            max,
            min_open: true,
            max_open: true,
        }
    }

    /// Whether `v` is finite and inside the range.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.min_open {
                v > self.min
            } else {
                v >= self.min
            })
            && (if self.max_open {
                v < self.max
            } else {
                v <= self.max
            })
    }
}

impl fmt::Display for Range {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}{}, {}{}",
            if self.min_open { '(' } else { '[' },
            bound(self.min, !self.min_open, 1.0),
            bound(self.max, !self.max_open, -1.0),
            if self.max_open { ')' } else { ']' }
        )
    }
}

/// A range bound for messages with at most 6 significant digits. A closed
/// bound is rounded inward (`toward` = +1 for a minimum, −1 for a maximum),
/// so that the printed bound is itself allowed (2π prints as 6.28318).
fn bound(v: f64, closed: bool, toward: f64) -> String {
    let text = msg_num(v);
    let back: f64 = text.parse().unwrap_or(v);
    if !closed || back == v || (back - v) * toward > 0.0 || !v.is_finite() {
        return text;
    }
    let unit = 10f64.powi(v.abs().log10().floor() as i32 - 5);
    let mut inner = if toward > 0.0 {
        (v / unit).ceil() * unit
    } else {
        (v / unit).floor() * unit
    };
    for _ in 0..4 {
        let t = msg_num(inner);
        let b: f64 = t.parse().unwrap_or(inner);
        if (b - v) * toward >= 0.0 {
            return t;
        }
        inner += toward * unit;
    }
    text
}

/// One settable key of the schema.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeySpec {
    /// Dotted path; `*` stands for any material name.
    pub path: &'static str,
    /// Type and range.
    pub kind: KeyKind,
    /// Unit shown next to the value ("" for none).
    pub unit: &'static str,
    /// One-line help.
    pub help: &'static str,
}

impl KeySpec {
    /// Whether this spec describes the concrete dotted key `key`.
    pub fn matches(&self, key: &str) -> bool {
        let a: Vec<&str> = self.path.split('.').collect();
        let b: Vec<&str> = key.split('.').collect();
        a.len() == b.len()
            && a.iter()
                .zip(&b)
                .all(|(p, k)| (*p == "*" && !k.is_empty()) || p == k)
    }

    /// The allowed values, for messages.
    pub fn allowed(&self) -> String {
        match self.kind {
            KeyKind::Float(r) => format!("a number in {r}{}", unit_suffix(self.unit)),
            KeyKind::Int(r) => format!("an integer in {r}"),
            KeyKind::Choice(c) => format!("one of {}", c.join(", ")),
            KeyKind::Bool => "true or false".into(),
            KeyKind::Text => "a string without control or bidirectional-format characters".into(),
        }
    }
}

fn unit_suffix(unit: &str) -> String {
    if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    }
}

const MEMBER_KEYS: [(&str, KeyKind, &str, &str); 8] = [
    (
        "module_mm",
        KeyKind::Float(Range::open(0.0, 100.0)),
        "mm",
        "normal module",
    ),
    (
        "pressure_angle_deg",
        KeyKind::Float(Range {
            min: 5.0,
            max: 45.0,
            min_open: false,
            max_open: true,
        }),
        "deg",
        "normal pressure angle",
    ),
    (
        "teeth",
        KeyKind::Int(Range::closed(1.0, 10_000.0)),
        "",
        "number of teeth (starts)",
    ),
    (
        "face_width_mm",
        KeyKind::Float(Range::left_open(0.0, 10_000.0)),
        "mm",
        "face width",
    ),
    (
        "helix_angle_deg",
        KeyKind::Float(Range {
            min: 0.0,
            max: 90.0,
            min_open: false,
            max_open: true,
        }),
        "deg",
        "reference helix angle",
    ),
    (
        "profile_shift",
        KeyKind::Float(Range::closed(-1.0, 2.0)),
        "",
        "profile shift coefficient",
    ),
    (
        "bore_radius_mm",
        KeyKind::Float(Range::left_open(0.0, 10_000.0)),
        "mm",
        "bore (shaft) radius",
    ),
    ("material", KeyKind::Text, "", "name of a [materials] entry"),
];

macro_rules! member_keys {
    ($m:literal) => {
        [
            KeySpec {
                path: concat!($m, ".module_mm"),
                kind: MEMBER_KEYS[0].1,
                unit: MEMBER_KEYS[0].2,
                help: MEMBER_KEYS[0].3,
            },
            KeySpec {
                path: concat!($m, ".pressure_angle_deg"),
                kind: MEMBER_KEYS[1].1,
                unit: MEMBER_KEYS[1].2,
                help: MEMBER_KEYS[1].3,
            },
            KeySpec {
                path: concat!($m, ".teeth"),
                kind: MEMBER_KEYS[2].1,
                unit: MEMBER_KEYS[2].2,
                help: MEMBER_KEYS[2].3,
            },
            KeySpec {
                path: concat!($m, ".face_width_mm"),
                kind: MEMBER_KEYS[3].1,
                unit: MEMBER_KEYS[3].2,
                help: MEMBER_KEYS[3].3,
            },
            KeySpec {
                path: concat!($m, ".helix_angle_deg"),
                kind: MEMBER_KEYS[4].1,
                unit: MEMBER_KEYS[4].2,
                help: MEMBER_KEYS[4].3,
            },
            KeySpec {
                path: concat!($m, ".profile_shift"),
                kind: MEMBER_KEYS[5].1,
                unit: MEMBER_KEYS[5].2,
                help: MEMBER_KEYS[5].3,
            },
            KeySpec {
                path: concat!($m, ".bore_radius_mm"),
                kind: MEMBER_KEYS[6].1,
                unit: MEMBER_KEYS[6].2,
                help: MEMBER_KEYS[6].3,
            },
            KeySpec {
                path: concat!($m, ".material"),
                kind: MEMBER_KEYS[7].1,
                unit: MEMBER_KEYS[7].2,
                help: MEMBER_KEYS[7].3,
            },
        ]
    };
}

const fn key(path: &'static str, kind: KeyKind, unit: &'static str, help: &'static str) -> KeySpec {
    KeySpec {
        path,
        kind,
        unit,
        help,
    }
}

const TAU: f64 = std::f64::consts::TAU;
/// The allowed relative tolerance of the solver (the one range; the
/// simulation checks its settings against it).
pub const RTOL_RANGE: Range = Range::closed(1e-13, 1e-2);
/// Preset spellings of [`PairKind`] (serde's kebab-case; a test checks them).
pub const PAIR_NAMES: &[&str] = &["worm-helical", "spur", "helical"];
/// Preset spellings of [`HertzModel`].
pub const HERTZ_NAMES: &[&str] = &["yang-sun", "source", "point"];
/// Preset spellings of [`WormModel`].
pub const WORM_NAMES: &[&str] = &["rack", "virtual-spur"];
/// Preset spellings of [`LoadWidth`].
pub const LOAD_WIDTH_NAMES: &[&str] = &["dispersed", "ellipse", "full-face", "effective"];
/// Preset spellings of [`ToothModel`].
pub const TOOTH_NAMES: &[&str] = &["block", "fillet"];
const DRIVER_KEYS: [KeySpec; 8] = member_keys!("driver");
const DRIVEN_KEYS: [KeySpec; 8] = member_keys!("driven");
const OTHER_KEYS: [KeySpec; 43] = [
    key(
        "version",
        KeyKind::Int(Range::closed(1.0, 1.0)),
        "",
        "preset format version",
    ),
    key("name", KeyKind::Text, "", "short name"),
    key("description", KeyKind::Text, "", "one-line description"),
    key(
        "pair.kind",
        KeyKind::Choice(PAIR_NAMES),
        "",
        "kind of gear pair",
    ),
    key(
        "materials.*.youngs_modulus_mpa",
        KeyKind::Float(Range::left_open(0.0, 1e7)),
        "MPa",
        "Young's modulus",
    ),
    key(
        "materials.*.poisson_ratio",
        KeyKind::Float(Range::open(0.0, 0.5)),
        "",
        "Poisson's ratio",
    ),
    key(
        "materials.*.density_g_cm3",
        KeyKind::Float(Range::left_open(0.0, 30.0)),
        "g/cm³",
        "density",
    ),
    key(
        "tooth_form.addendum_coefficient",
        KeyKind::Float(Range::closed(0.5, 2.0)),
        "",
        "addendum h_a* (× m_n)",
    ),
    key(
        "tooth_form.dedendum_coefficient",
        KeyKind::Float(Range::closed(0.6, 2.5)),
        "",
        "dedendum h_f* (× m_n)",
    ),
    key(
        "tooth_form.tip_radius_coefficient",
        KeyKind::Float(Range::closed(0.0, 0.6)),
        "",
        "rack tip radius ρ* (× m_n)",
    ),
    key(
        "inertia.driver_kg_m2",
        KeyKind::Float(Range::closed(0.0, 1e3)),
        "kg·m²",
        "attached inertia on the driver shaft",
    ),
    key(
        "inertia.driven_kg_m2",
        KeyKind::Float(Range::closed(0.0, 1e3)),
        "kg·m²",
        "attached inertia on the driven shaft",
    ),
    key(
        "inertia.include_blanks",
        KeyKind::Bool,
        "",
        "add the gear blanks' own inertia",
    ),
    key(
        "operating.backlash_mm",
        KeyKind::Float(Range::closed(0.0, 10.0)),
        "mm",
        "half flank clearance b",
    ),
    key(
        "operating.error_amplitude",
        KeyKind::Float(Range::closed(0.0, 10.0)),
        "",
        "error amplitude f_e = e_a/b_c",
    ),
    key(
        "operating.speed_rpm",
        KeyKind::Float(Range::left_open(0.0, 100_000.0)),
        "rpm",
        "driver speed",
    ),
    key(
        "operating.damping_ratio",
        KeyKind::Float(Range::closed(0.0, 2.0)),
        "",
        "damping ratio ζ",
    ),
    key(
        "operating.torque_nm",
        KeyKind::Float(Range::left_open(0.0, 10_000.0)),
        "N·m",
        "load torque on the driven shaft",
    ),
    key(
        "operating.characteristic_length_mm",
        KeyKind::Float(Range::left_open(0.0, 100.0)),
        "mm",
        "scaling length b_c",
    ),
    key(
        "mesh.slices",
        KeyKind::Int(Range::closed(1.0, 2000.0)),
        "",
        "slices along the face width",
    ),
    key(
        "mesh.positions",
        KeyKind::Int(Range::closed(8.0, 8192.0)),
        "",
        "positions per mesh cycle",
    ),
    key(
        "mesh.hertz",
        KeyKind::Choice(HERTZ_NAMES),
        "",
        "Hertz contact model",
    ),
    key(
        "mesh.worm_model",
        KeyKind::Choice(WORM_NAMES),
        "",
        "how the worm tooth is modelled",
    ),
    key(
        "mesh.load_width",
        KeyKind::Choice(LOAD_WIDTH_NAMES),
        "",
        "loaded width of the crossed pair",
    ),
    key(
        "mesh.tooth_model",
        KeyKind::Choice(TOOTH_NAMES),
        "",
        "tooth of the potential energy method",
    ),
    key(
        "stiffness.km_n_per_m",
        KeyKind::Float(Range::left_open(0.0, 1e13)),
        "N/m",
        "explicit mean mesh stiffness",
    ),
    key(
        "stiffness.k1",
        KeyKind::Float(Range::closed(0.0, 0.99)),
        "",
        "explicit relative amplitude k1/k_m",
    ),
    key(
        "stiffness.phi_rad",
        KeyKind::Float(Range::closed(-TAU, TAU)),
        "rad",
        "explicit stiffness phase",
    ),
    key(
        "solver.rtol",
        KeyKind::Float(RTOL_RANGE),
        "",
        "relative tolerance",
    ),
    key(
        "solver.atol",
        KeyKind::Float(Range::closed(1e-16, 1e-2)),
        "",
        "absolute tolerance",
    ),
    key(
        "solver.transient_periods",
        KeyKind::Int(Range::closed(0.0, 1e6)),
        "",
        "discarded mesh periods",
    ),
    key(
        "solver.recorded_periods",
        KeyKind::Int(Range::closed(16.0, 1e6)),
        "",
        "recorded mesh periods",
    ),
    key(
        "solver.trace_periods",
        KeyKind::Int(Range::closed(1.0, 1e4)),
        "",
        "mesh periods in the time trace",
    ),
    key(
        "solver.samples_per_period",
        KeyKind::Int(Range::closed(8.0, 4096.0)),
        "",
        "samples per mesh period",
    ),
    key(
        "solver.max_steps",
        KeyKind::Int(Range::closed(1e3, 1e12)),
        "",
        "work budget: most estimated solver steps of one simulation",
    ),
    key(
        "dimensionless.zeta",
        KeyKind::Float(DimensionlessParams::RANGES[0]),
        "",
        "ζ",
    ),
    key(
        "dimensionless.c",
        KeyKind::Float(DimensionlessParams::RANGES[1]),
        "",
        "c = cos β_w + cos β_g",
    ),
    key(
        "dimensionless.k1",
        KeyKind::Float(DimensionlessParams::RANGES[2]),
        "",
        "relative stiffness fluctuation",
    ),
    key(
        "dimensionless.phi",
        KeyKind::Float(DimensionlessParams::RANGES[3]),
        "rad",
        "stiffness phase",
    ),
    key(
        "dimensionless.fn",
        KeyKind::Float(DimensionlessParams::RANGES[4]),
        "",
        "mean load f_n",
    ),
    key(
        "dimensionless.fe",
        KeyKind::Float(DimensionlessParams::RANGES[5]),
        "",
        "error amplitude f_e",
    ),
    key(
        "dimensionless.omega",
        KeyKind::Float(DimensionlessParams::RANGES[6]),
        "",
        "mesh frequency ratio ω",
    ),
    key(
        "dimensionless.backlash",
        KeyKind::Float(DimensionlessParams::RANGES[7]),
        "",
        "half clearance β_b",
    ),
];

/// Every settable key of the schema.
pub fn keys() -> impl Iterator<Item = &'static KeySpec> {
    DRIVER_KEYS
        .iter()
        .chain(DRIVEN_KEYS.iter())
        .chain(OTHER_KEYS.iter())
}

/// The spec of the concrete dotted key `key`.
pub fn key_spec(key: &str) -> Option<&'static KeySpec> {
    keys().find(|k| k.matches(key))
}

/// Where a preset came from, for messages.
#[derive(Debug, Clone, PartialEq)]
pub enum Origin {
    /// A built-in preset of this name.
    Builtin(String),
    /// A file on disk.
    File(PathBuf),
    /// Built in memory (tests, the explorer).
    Memory,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::Builtin(n) => write!(f, "built-in preset '{n}'"),
            Origin::File(p) => write!(f, "{}", clean(&p.display().to_string())),
            Origin::Memory => write!(f, "preset"),
        }
    }
}

/// What went wrong with a preset or a key.
#[derive(Debug, thiserror::Error)]
pub enum PresetError {
    /// The file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// File.
        path: PathBuf,
        /// Cause.
        #[source]
        source: std::io::Error,
    },
    /// TOML syntax, an unknown key or a wrong type.
    #[error("{}{message}", prefix(origin, *line))]
    Parse {
        /// Where.
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// The parser's message.
        message: String,
    },
    /// A value outside its range, or of the wrong kind.
    #[error("{}{key} = {value} is not allowed: expected {allowed}", prefix(origin, *line))]
    Value {
        /// Where.
        origin: String,
        /// 1-based line, when known.
        line: Option<usize>,
        /// Dotted key.
        key: String,
        /// The offending value as written.
        value: String,
        /// What is allowed.
        allowed: String,
    },
    /// A key that the schema does not have.
    #[error("unknown key '{key}'; allowed keys: {allowed}")]
    UnknownKey {
        /// Dotted key.
        key: String,
        /// Comma-separated list of allowed keys.
        allowed: String,
    },
    /// `--set` without `=`.
    #[error("'{0}' is not KEY=VALUE")]
    NotAssignment(String),
    /// No built-in preset and no file of that name.
    #[error("no preset '{name}': not a file, and the built-in presets are {available}")]
    UnknownPreset {
        /// Name asked for.
        name: String,
        /// Built-in names.
        available: String,
    },
}

/// `origin:line: ` (or `origin: `, or nothing for an assignment).
fn prefix(origin: &str, line: Option<usize>) -> String {
    match (origin.is_empty(), line) {
        (true, _) => String::new(),
        (false, Some(l)) => format!("{origin}:{l}: "),
        (false, None) => format!("{origin}: "),
    }
}

/// Built-in presets: (name, TOML text).
pub const BUILTIN: &[(&str, &str)] = &[
    ("default", include_str!("../presets/default.toml")),
    (
        "linear-textbook",
        include_str!("../presets/linear-textbook.toml"),
    ),
    (
        "jump-hysteresis",
        include_str!("../presets/jump-hysteresis.toml"),
    ),
    // Check cases for the stiffness engine on gears people know.
    (
        "spur-steel-20-20",
        include_str!("../presets/spur-steel-20-20.toml"),
    ),
    (
        "helical-steel-19-41",
        include_str!("../presets/helical-steel-19-41.toml"),
    ),
    // The source's parameter studies and named points (docs/model.md §14, `gearscope reproduce`).
    (
        "study-clearance",
        include_str!("../presets/study-clearance.toml"),
    ),
    (
        "study-error-amplitude",
        include_str!("../presets/study-error-amplitude.toml"),
    ),
    ("study-speed", include_str!("../presets/study-speed.toml")),
    (
        "study-damping",
        include_str!("../presets/study-damping.toml"),
    ),
    (
        "point-clearance-0.4mm",
        include_str!("../presets/point-clearance-0.4mm.toml"),
    ),
    (
        "point-fe-0.04",
        include_str!("../presets/point-fe-0.04.toml"),
    ),
    ("point-fe-0.1", include_str!("../presets/point-fe-0.1.toml")),
    ("point-fe-0.2", include_str!("../presets/point-fe-0.2.toml")),
    (
        "point-speed-3400",
        include_str!("../presets/point-speed-3400.toml"),
    ),
    (
        "point-speed-3500",
        include_str!("../presets/point-speed-3500.toml"),
    ),
    (
        "point-speed-4400",
        include_str!("../presets/point-speed-4400.toml"),
    ),
    (
        "point-damping-0.15",
        include_str!("../presets/point-damping-0.15.toml"),
    ),
];

/// Names of the built-in presets.
pub fn builtin_names() -> Vec<&'static str> {
    BUILTIN.iter().map(|(n, _)| *n).collect()
}

impl Default for Preset {
    /// The built-in default preset (the source's Table 1 pair at its nominal
    /// operating point).
    fn default() -> Self {
        Preset::builtin("default").expect("the built-in default preset is valid")
    }
}

impl Preset {
    /// A built-in preset by name.
    pub fn builtin(name: &str) -> Result<Preset, PresetError> {
        let (_, text) =
            BUILTIN
                .iter()
                .find(|(n, _)| *n == name)
                .ok_or_else(|| PresetError::UnknownPreset {
                    name: name.into(),
                    available: builtin_names().join(", "),
                })?;
        Preset::from_toml_str(text, &Origin::Builtin(name.into()))
    }

    /// The TOML text of a built-in preset.
    pub fn builtin_text(name: &str) -> Option<&'static str> {
        BUILTIN.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
    }

    /// Load `spec`: an existing file path, or else a built-in name.
    pub fn load(spec: &str) -> Result<Preset, PresetError> {
        let path = Path::new(spec);
        if path.is_file() {
            Preset::from_file(path)
        } else if Preset::builtin_text(spec).is_some() {
            Preset::builtin(spec)
        } else {
            Err(PresetError::UnknownPreset {
                name: spec.into(),
                available: builtin_names().join(", "),
            })
        }
    }

    /// Read and validate a preset file.
    pub fn from_file(path: &Path) -> Result<Preset, PresetError> {
        let text = std::fs::read_to_string(path).map_err(|source| PresetError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Preset::from_toml_str(&text, &Origin::File(path.to_path_buf()))
    }

    /// Parse and validate preset text; errors name `origin` and the line.
    pub fn from_toml_str(text: &str, origin: &Origin) -> Result<Preset, PresetError> {
        let preset: Preset = toml::from_str(text).map_err(|e| {
            let offset = e.span().map(|s| s.start);
            let message = clean(e.message().trim());
            PresetError::Parse {
                origin: origin.to_string(),
                line: offset.map(|o| line_of_offset(text, o)),
                message: match offset.and_then(|o| key_at_offset(text, o)) {
                    Some(key) if !message.contains(&key) => format!("{key}: {message}"),
                    _ => message,
                },
            }
        })?;
        preset.validate_with(origin, Some(text))?;
        Ok(preset)
    }

    /// Check every value against the schema (ranges, choices, references).
    pub fn validate(&self) -> Result<(), PresetError> {
        self.validate_with(&Origin::Memory, None)
    }

    fn validate_with(&self, origin: &Origin, text: Option<&str>) -> Result<(), PresetError> {
        let tree = self.to_value();
        let err = |key: &str, value: String, allowed: String| PresetError::Value {
            origin: origin.to_string(),
            line: text.and_then(|t| line_of_key(t, key)),
            key: key.to_string(),
            value,
            allowed,
        };
        for (key, value) in flatten(&tree) {
            let Some(spec) = key_spec(&key) else {
                continue;
            };
            match (spec.kind, &value) {
                (KeyKind::Float(r), toml::Value::Float(v)) if !r.contains(*v) => {
                    return Err(err(&key, fmt_float(*v), spec.allowed()));
                }
                (KeyKind::Int(r), toml::Value::Integer(v)) if !r.contains(*v as f64) => {
                    return Err(err(&key, v.to_string(), spec.allowed()));
                }
                (KeyKind::Choice(c), toml::Value::String(s)) if !c.contains(&s.as_str()) => {
                    return Err(err(&key, format!("\"{}\"", escape(s)), spec.allowed()));
                }
                (KeyKind::Text, toml::Value::String(s))
                    if s.chars().any(crate::numfmt::is_unsafe) =>
                {
                    return Err(err(&key, format!("\"{}\"", escape(s)), spec.allowed()));
                }
                _ => {}
            }
        }
        self.check_references(origin, text)
    }

    /// Checks that span keys: each member's material is defined.
    fn check_references(&self, origin: &Origin, text: Option<&str>) -> Result<(), PresetError> {
        for (member, spec) in [("driver", &self.driver), ("driven", &self.driven)] {
            if !self.materials.contains_key(&spec.material) {
                let key = format!("{member}.material");
                let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
                return Err(PresetError::Value {
                    origin: origin.to_string(),
                    line: text.and_then(|t| line_of_key(t, &key)),
                    key,
                    value: format!("\"{}\"", escape(&spec.material)),
                    allowed: format!("a name defined in [materials] ({})", names.join(", ")),
                });
            }
        }
        Ok(())
    }

    /// The preset as a TOML value tree.
    pub fn to_value(&self) -> toml::Value {
        toml::Value::try_from(self).expect("a preset always serialises")
    }

    /// The preset as TOML text.
    pub fn to_toml_string(&self) -> String {
        toml::to_string_pretty(self).expect("a preset always serialises")
    }

    /// The current value of a dotted key, as TOML (None if unset or unknown).
    pub fn get(&self, key: &str) -> Option<toml::Value> {
        let mut copy = self.clone();
        access::read(access::slot(&mut copy, key)?)
    }

    /// The current value of a numeric key.
    pub fn get_f64(&self, key: &str) -> Option<f64> {
        match self.get(key)? {
            toml::Value::Float(f) => Some(f),
            toml::Value::Integer(i) => Some(i as f64),
            _ => None,
        }
    }

    /// Apply `KEY=VALUE` (the CLI's `--set`).
    pub fn apply_assignment(&mut self, assignment: &str) -> Result<(), PresetError> {
        let (k, v) = assignment
            .split_once('=')
            .ok_or_else(|| PresetError::NotAssignment(escape(assignment)))?;
        self.set(k.trim(), v.trim())
    }

    /// Set the dotted `key` to `raw`, exactly one literal of the key's type
    /// (see [`crate::preset_access`]), checked against the key's range and
    /// the preset's cross-references. On error the preset is unchanged.
    pub fn set(&mut self, key: &str, raw: &str) -> Result<(), PresetError> {
        let spec = key_spec(key).ok_or_else(|| PresetError::UnknownKey {
            key: escape(key),
            allowed: keys().map(|k| k.path).collect::<Vec<_>>().join(", "),
        })?;
        let bad = || PresetError::Value {
            origin: String::new(),
            line: None,
            key: key.into(),
            value: echo(raw),
            allowed: spec.allowed(),
        };
        let lit = access::literal(spec.kind, raw).ok_or_else(bad)?;
        let fits = match (spec.kind, &lit) {
            (KeyKind::Float(r), Literal::Num(v)) => r.contains(*v),
            (KeyKind::Int(r), Literal::Int(v)) => r.contains(*v as f64),
            (KeyKind::Choice(c), Literal::Word(w)) => c.contains(&w.as_str()),
            (KeyKind::Text, Literal::Word(w)) => !w.chars().any(crate::numfmt::is_unsafe),
            (KeyKind::Bool, Literal::Bool(_)) => true,
            _ => false,
        };
        if !fits {
            return Err(bad());
        }
        let mut next = self.clone();
        let slot = access::slot(&mut next, key).ok_or_else(|| self.missing_table(key, raw))?;
        if !access::write(slot, &lit) {
            return Err(bad());
        }
        next.check_references(&Origin::Memory, None)
            .map_err(|e| match e {
                PresetError::Value {
                    key,
                    value,
                    allowed,
                    ..
                } => PresetError::Value {
                    origin: String::new(),
                    line: None,
                    key,
                    value,
                    allowed,
                },
                other => other,
            })?;
        *self = next;
        Ok(())
    }

    /// The error for a key whose table entry does not exist (a material
    /// that is not defined).
    fn missing_table(&self, key: &str, raw: &str) -> PresetError {
        let names: Vec<&str> = self.materials.keys().map(String::as_str).collect();
        PresetError::Value {
            origin: String::new(),
            line: None,
            key: escape(key),
            value: echo(raw),
            allowed: format!(
                "a field of a material defined in [materials] ({})",
                names.join(", ")
            ),
        }
    }

    /// Set the numeric `key` to `v` (see [`Preset::set`]); integral values are
    /// written as integers so that integer keys accept them.
    pub fn set_f64(&mut self, key: &str, v: f64) -> Result<(), PresetError> {
        self.set(key, &number_literal(v))
    }

    /// The material-resolved gear pair for the stiffness engine.
    pub fn gear_pair(&self) -> GearPair {
        let member = |m: &MemberSpec| Member {
            module_mm: m.module_mm,
            pressure_angle_deg: m.pressure_angle_deg,
            teeth: m.teeth,
            face_width_mm: m.face_width_mm,
            helix_angle_deg: m.helix_angle_deg,
            profile_shift: m.profile_shift,
            bore_radius_mm: m.bore_radius_mm,
            material: self.materials[&m.material],
        };
        GearPair {
            kind: self.pair.kind,
            driver: member(&self.driver),
            driven: member(&self.driven),
            tooth_form: self.tooth_form,
        }
    }
}

/// The values of a sweep of `key`: for an integer key rounded, with
/// duplicates dropped, and a note saying so; otherwise unchanged.
pub fn sweep_values(key: &str, values: Vec<f64>) -> (Vec<f64>, Option<String>) {
    if !matches!(key_spec(key).map(|k| k.kind), Some(KeyKind::Int(_))) {
        return (values, None);
    }
    let n = values.len();
    let mut out: Vec<f64> = values.iter().map(|v| v.round()).collect();
    out.dedup();
    let changed = out.len() != n || values.iter().any(|v| v.fract() != 0.0);
    let note = changed.then(|| {
        format!(
            "{key} is an integer: the {n} sweep values were rounded to {} distinct integers",
            out.len()
        )
    });
    (out, note)
}

/// `v` as TOML text that reads back exactly: integral values as integers,
/// others in the shortest round-tripping form.
pub fn number_literal(v: f64) -> String {
    crate::numfmt::literal(v)
}

/// Format a float for messages (6 significant digits, NaN spelled out).
fn fmt_float(v: f64) -> String {
    msg_num(v)
}

/// Every leaf of a value tree as (dotted key, value).
fn flatten(v: &toml::Value) -> Vec<(String, toml::Value)> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<(String, toml::Value)>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            other => out.push((prefix.to_string(), other.clone())),
        }
    }
    let mut out = Vec::new();
    walk("", v, &mut out);
    out
}

fn line_of_offset(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())].matches('\n').count() + 1
}

/// The 1-based line where the dotted `key` is written in `text`, if it is.
pub fn line_of_key(text: &str, key: &str) -> Option<usize> {
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    let mut item = doc.as_item();
    for part in key.split('.') {
        item = item.as_table_like()?.get(part)?;
    }
    item.span().map(|s| line_of_offset(text, s.start))
}

/// The dotted key whose value (or table) is written at byte `offset` of `text`.
fn key_at_offset(text: &str, offset: usize) -> Option<String> {
    fn walk(item: &toml_edit::Item, prefix: &str, offset: usize) -> Option<String> {
        let table = item.as_table_like()?;
        for (k, v) in table.iter() {
            let key = if prefix.is_empty() {
                k.to_string()
            } else {
                format!("{prefix}.{k}")
            };
            if let Some(found) = walk(v, &key, offset) {
                return Some(found);
            }
            if v.span().is_some_and(|s| s.contains(&offset)) {
                return Some(key);
            }
        }
        None
    }
    let doc = toml_edit::Document::parse(text.to_string()).ok()?;
    walk(doc.as_item(), "", offset)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtins_parse_and_validate() {
        for name in builtin_names() {
            Preset::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        }
    }

    #[test]
    fn round_trip_through_toml() {
        let p = Preset::default();
        let text = p.to_toml_string();
        let q = Preset::from_toml_str(&text, &Origin::Memory).unwrap();
        assert_eq!(p, q);
    }

    #[test]
    fn out_of_range_names_file_line_key_value_and_range() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("speed_rpm = 1000.0", "speed_rpm = -5.0");
        let err = Preset::from_toml_str(&text, &Origin::File("x.toml".into())).unwrap_err();
        let msg = err.to_string();
        let line = text.lines().position(|l| l.contains("speed_rpm")).unwrap() + 1;
        assert!(
            msg.starts_with(&format!("x.toml:{line}: operating.speed_rpm = -5")),
            "{msg}"
        );
        assert!(msg.contains("(0, 1e5] rpm"), "{msg}");
    }

    #[test]
    fn unknown_key_and_bad_type_are_refused_with_line() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("speed_rpm =", "sped_rpm =");
        let msg = Preset::from_toml_str(&text, &Origin::File("x.toml".into()))
            .unwrap_err()
            .to_string();
        assert!(msg.contains("x.toml:") && msg.contains("sped_rpm"), "{msg}");
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("teeth = 30", "teeth = \"thirty\"");
        let msg = Preset::from_toml_str(&text, &Origin::Memory)
            .unwrap_err()
            .to_string();
        let line = text.lines().position(|l| l.contains("thirty")).unwrap() + 1;
        assert!(
            msg.starts_with(&format!("preset:{line}: driven.teeth: invalid type")),
            "{msg}"
        );
    }

    #[test]
    fn nan_is_refused() {
        let text = Preset::builtin_text("default")
            .unwrap()
            .replace("damping_ratio = 0.1", "damping_ratio = nan");
        let msg = Preset::from_toml_str(&text, &Origin::Memory)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("operating.damping_ratio = nan"), "{msg}");
    }

    #[test]
    fn set_any_schema_key_and_refuse_bad_ones() {
        let mut p = Preset::default();
        p.set("operating.speed_rpm", "3400").unwrap();
        assert_eq!(p.operating.speed_rpm, 3400.0);
        p.set("dimensionless.omega", "1.5").unwrap();
        assert_eq!(p.dimensionless.omega, Some(1.5));
        p.set("mesh.hertz", "point").unwrap();
        assert_eq!(p.mesh.hertz, HertzModel::Point);
        let before = p.clone();
        let e = p.set("operating.sped_rpm", "1").unwrap_err().to_string();
        assert!(
            e.contains("unknown key") && e.contains("operating.speed_rpm"),
            "{e}"
        );
        let e = p
            .set("operating.damping_ratio", "3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("[0, 2]"), "{e}");
        let e = p.set("driver.teeth", "-3").unwrap_err().to_string();
        assert!(e.contains("driver.teeth = -3"), "{e}");
        let e = p.set("driver.teeth", "2.5").unwrap_err().to_string();
        assert!(e.contains("an integer"), "{e}");
        let e = p.set("mesh.hertz", "bogus").unwrap_err().to_string();
        assert!(e.contains("yang-sun"), "{e}");
        let e = p
            .set("driver.material", "unobtainium")
            .unwrap_err()
            .to_string();
        assert!(e.contains("steel"), "{e}");
        assert_eq!(
            p, before,
            "a refused assignment leaves the preset unchanged"
        );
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

    #[test]
    fn set_does_not_touch_other_fields() {
        let mut p = Preset::default();
        let before = p.clone();
        p.set_f64("operating.speed_rpm", 1234.5).unwrap();
        assert_eq!(p.operating.speed_rpm, 1234.5);
        p.operating.speed_rpm = before.operating.speed_rpm;
        assert_eq!(p, before);
        p.set_f64("dimensionless.omega", 0.5).unwrap();
        assert_eq!(p.dimensionless.omega, Some(0.5));
        assert_eq!(p.get_f64("dimensionless.zeta"), None);
    }

    #[test]
    fn file_round_trip() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mine.toml");
        let p = Preset {
            name: "mine".into(),
            ..Preset::default()
        };
        std::fs::write(&path, p.to_toml_string()).unwrap();
        let q = Preset::from_file(&path).unwrap();
        assert_eq!(p, q);
    }
}
