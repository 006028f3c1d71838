//! The preset's schema as Rust types: the top level ([`Preset`]) and one type
//! per table, with the defaults of the optional tables (the engines' own), and
//! the conversions of a preset into the engines' inputs ([`Preset::gear_pair`],
//! [`SimulationSettings::from_preset`]).
//!
//! Units are in the key names (`_mm`, `_deg`, `_rpm`, `_nm`, `_kg_m2`,
//! `_mpa`, `_g_cm3`); `operating.error_amplitude` is the dimensionless
//! f_e = e_a/b_c. Ranges, units and help of every key are in the registry
//! ([`super::registry`]).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::dimensionless::params;
use crate::gear::{GearPair, Material, Member, MemberSpec, PairKind, ToothForm};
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

/// `[dimensionless]` ([`DimensionlessOverride`]): an optional override of
/// each parameter of the equation, from its list ([`params!`]).
macro_rules! override_table {
    ($($(#[$doc:meta])* $field:ident $name:literal $range:expr, $unit:literal, $help:literal;)*) => {
        /// `[dimensionless]`: overrides of the derived dimensionless parameters.
        #[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct DimensionlessOverride {
            $(
                #[doc = concat!("Override of `", $name, "` (", $help, ").")]
                #[serde(default, rename = $name, skip_serializing_if = "Option::is_none")]
                pub $field: Option<f64>,
            )*
        }

        impl DimensionlessOverride {
            /// The override of the field `name` (one of
            /// [`DimensionlessParams::FIELDS`](crate::dimensionless::DimensionlessParams::FIELDS)).
            pub fn get_mut(&mut self, name: &str) -> Option<&mut Option<f64>> {
                Some(match name {
                    $($name => &mut self.$field,)*
                    _ => return None,
                })
            }

            /// The overrides as `(name, value)` pairs in
            /// [`DimensionlessParams::FIELDS`](crate::dimensionless::DimensionlessParams::FIELDS) order.
            pub fn as_array(&self) -> [(&'static str, Option<f64>); 8] {
                [$(($name, self.$field)),*]
            }
        }
    };
}
params!(override_table);

impl DimensionlessOverride {
    fn is_empty(&self) -> bool {
        self.as_array().iter().all(|(_, v)| v.is_none())
    }
}

impl Preset {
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

impl SimulationSettings {
    /// The settings of a preset's `[solver]` table.
    pub fn from_preset(preset: &Preset) -> Self {
        let s = &preset.solver;
        SimulationSettings {
            rtol: s.rtol,
            atol: s.atol,
            transient_periods: s.transient_periods.max(0) as usize,
            recorded_periods: s.recorded_periods.max(1) as usize,
            trace_periods: s.trace_periods.max(1) as usize,
            samples_per_period: s.samples_per_period.max(8) as usize,
            ..SimulationSettings::default()
        }
    }
}
