//! The model: from a preset's physical data to the dimensionless parameters
//! of the equation (docs/model.md §5, Kahraman & Singh scaling); the mesh stiffness is
//! computed per geometry, or taken from a caller's [`StiffnessCache`].
//!
//! Conventions (SI inside, preset units at the edges):
//! - X is the relative displacement along the line of action at the driven
//!   gear's base circle: X = r_b2 θ2 − r_e1 θ1 with the driver's effective
//!   radius r_e1 = r_b2 z1/z2 (kinematics of the ratio; for parallel pairs it is
//!   the driver's base radius, for the worm its lead / 2π projected on the
//!   gear's line of action).
//! - m_e = I1 I2 / (I1 r_b2² + I2 r_e1²); ω_n = √(k_m/m_e); the mesh frequency
//!   Ω_h = 2π n z1 / 60 (n driver rpm); ω = Ω_h/ω_n.
//! - ζ = `operating.damping_ratio`; f_n = F_m/(k_m b_c) with F_m = T/r_b2 (T on
//!   the driven shaft); f_e = `operating.error_amplitude`; β_b = b/b_c.
//! - c = cos β1 + cos β2 for the worm-helical pair (the source's factor); for
//!   parallel pairs c = 1, the classic single-degree-of-freedom form (the
//!   stiffness is already along the line of action).
//! - Each key of `[dimensionless]` overrides the derived value; `[stiffness]`
//!   overrides the computed k_m, k1, φ.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, Mutex};

use serde::Serialize;

use crate::dimensionless::{DimensionlessParams, ParamError};
use crate::gear::GearPair;
use crate::numfmt::msg_num;
use crate::preset::Preset;
use crate::stiffness::quadrature::{Guard, QuadratureError, guarded};
use crate::stiffness::{
    GeometryError, HertzModel, MeshSettings, MeshStiffness, mesh_stiffness_within,
    normal_force_from_gear_torque,
};

/// Quantities derived on the way to the dimensionless parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PhysicalQuantities {
    /// Mean mesh stiffness used, N/m.
    pub km_n_per_m: f64,
    /// Relative first-harmonic amplitude k1/k_m used.
    pub k1: f64,
    /// Phase φ used, rad.
    pub phi: f64,
    /// Where k_m, k1, φ came from.
    pub stiffness_source: String,
    /// Transverse contact ratio (from the stiffness engine; 0 if overridden).
    pub contact_ratio: f64,
    /// Total inertia on the driver shaft, kg·m².
    pub inertia_driver_kg_m2: f64,
    /// Total inertia on the driven shaft, kg·m².
    pub inertia_driven_kg_m2: f64,
    /// Equivalent mass m_e, kg.
    pub equivalent_mass_kg: f64,
    /// ω_n = √(k_m/m_e), rad/s.
    pub natural_frequency_rad_s: f64,
    /// Mesh frequency Ω_h, rad/s.
    pub mesh_frequency_rad_s: f64,
    /// Mesh frequency, Hz.
    pub mesh_frequency_hz: f64,
    /// Mean mesh force F_m, N.
    pub mean_force_n: f64,
    /// Base radius of the driven gear r_b2, mm.
    pub base_radius_driven_mm: f64,
    /// Effective radius of the driver r_e1 = r_b2 z1/z2, mm.
    pub effective_radius_driver_mm: f64,
    /// Characteristic length b_c, mm.
    pub characteristic_length_mm: f64,
    /// Dimensionless keys overridden by the preset.
    pub overridden: Vec<&'static str>,
}

/// A preset turned into an equation.
#[derive(Debug, Clone)]
pub struct Model {
    /// Parameters of the dimensionless equation.
    pub params: DimensionlessParams,
    /// The physical quantities behind them.
    pub derived: PhysicalQuantities,
    /// The mesh stiffness result (None when `[stiffness]` overrides all of it
    /// and the geometry was not needed).
    pub stiffness: Option<Arc<MeshStiffness>>,
    /// Warnings of the stiffness engine (validity ranges, …).
    pub warnings: Vec<String>,
}

/// Why a preset could not be turned into an equation.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The gear geometry is invalid.
    #[error("{}", geometry_message(.0))]
    Geometry(#[from] GeometryError),
    /// The stiffness integrals could not be evaluated (or were cancelled).
    #[error(transparent)]
    Quadrature(#[from] QuadratureError),
    /// A dimensionless parameter derived from the physical data is out of range.
    #[error("{} (derived{})", .error, derived_from(.causes))]
    Param {
        /// The parameter and its range.
        error: ParamError,
        /// The preset keys it is derived from, with their values.
        causes: Vec<(&'static str, f64)>,
    },
    /// The inertias give no finite equivalent mass.
    #[error(
        "inertia: driver {driver} kg·m² and driven {driven} kg·m² give no finite equivalent mass; both must be > 0"
    )]
    Inertia {
        /// Driver inertia.
        driver: f64,
        /// Driven inertia.
        driven: f64,
    },
}

impl ModelError {
    /// Whether the computation was cancelled (not a failure).
    pub fn is_cancelled(&self) -> bool {
        matches!(self, ModelError::Quadrature(QuadratureError::Cancelled))
    }

    /// Whether the stiffness computation ran out of its total work bound
    /// (a setting of the mesh resolution, not a property of one key's value).
    pub fn is_work_bound(&self) -> bool {
        matches!(
            self,
            ModelError::Quadrature(QuadratureError::TotalBudget { .. })
        )
    }
}

/// `" from key = value, …"` for a derived parameter's message.
fn derived_from(causes: &[(&'static str, f64)]) -> String {
    if causes.is_empty() {
        return " from the physical data".into();
    }
    let list: Vec<String> = causes
        .iter()
        .map(|(k, v)| format!("{k} = {}", msg_num(*v)))
        .collect();
    format!(" from {}", list.join(", "))
}

/// A geometry error in preset terms: a mismatch names both members' keys.
fn geometry_message(e: &GeometryError) -> String {
    match e {
        GeometryError::Mismatch {
            field,
            value,
            expected,
        } => {
            let other = field
                .strip_prefix("driven.")
                .map(|f| format!("driver.{f}"))
                .or_else(|| field.strip_prefix("driver.").map(|f| format!("driven.{f}")))
                .unwrap_or_else(|| "the mating member's value".into());
            format!(
                "{field} = {} must equal {other} = {} (the mating members must agree)",
                msg_num(*value),
                msg_num(*expected)
            )
        }
        GeometryError::ShaftAngle {
            driver_deg,
            driven_deg,
            sum_deg,
            ..
        } => format!(
            "driver.helix_angle_deg = {} and driven.helix_angle_deg = {} sum to {}°: a worm-helical pair needs |β1| + |β2| = 90° (other shaft angles are not supported)",
            msg_num(*driver_deg),
            msg_num(*driven_deg),
            msg_num(*sum_deg)
        ),
        other => other.to_string(),
    }
}

/// The preset keys each derived dimensionless parameter comes from.
fn causes_of(preset: &Preset, field: &str) -> Vec<(&'static str, f64)> {
    let op = &preset.operating;
    let st = &preset.stiffness;
    let mut out = match field {
        "fn" => vec![
            ("operating.torque_nm", op.torque_nm),
            (
                "operating.characteristic_length_mm",
                op.characteristic_length_mm,
            ),
        ],
        "omega" => vec![("operating.speed_rpm", op.speed_rpm)],
        "backlash" => vec![
            ("operating.backlash_mm", op.backlash_mm),
            (
                "operating.characteristic_length_mm",
                op.characteristic_length_mm,
            ),
        ],
        "zeta" => vec![("operating.damping_ratio", op.damping_ratio)],
        "fe" => vec![("operating.error_amplitude", op.error_amplitude)],
        "c" => vec![
            ("driver.helix_angle_deg", preset.driver.helix_angle_deg),
            ("driven.helix_angle_deg", preset.driven.helix_angle_deg),
        ],
        _ => Vec::new(),
    };
    let km = st.km_n_per_m.map(|k| ("stiffness.km_n_per_m", k));
    match field {
        "fn" | "omega" => out.extend(km),
        "k1" => out.extend(st.k1.map(|k| ("stiffness.k1", k))),
        "phi" => out.extend(st.phi_rad.map(|k| ("stiffness.phi_rad", k))),
        _ => {}
    }
    out
}

/// Mesh settings of a preset (the stiffness engine's input besides geometry).
pub fn mesh_settings(preset: &Preset, load_n: f64) -> MeshSettings {
    MeshSettings {
        slices: preset.mesh.slices.max(1) as usize,
        positions: preset.mesh.positions.max(8) as usize,
        hertz: preset.mesh.hertz,
        load_n,
        worm_model: preset.mesh.worm_model,
        load_width: preset.mesh.load_width,
        tooth_model: preset.mesh.tooth_model,
        body_model: Default::default(),
    }
}

/// The mesh stiffness of `pair`, with the work bound of `guard`: a
/// degenerate profile ends with [`ModelError::Quadrature`], not a hang, and
/// the cancel flag is honoured inside the integrals.
pub fn compute_stiffness(
    pair: &GearPair,
    settings: &MeshSettings,
    guard: Guard<'_>,
) -> Result<MeshStiffness, ModelError> {
    let result = guarded(guard, |work| mesh_stiffness_within(pair, settings, work))??;
    Ok(result)
}

/// Mesh stiffnesses already computed, keyed by the gear pair and the mesh
/// settings (the load included: it sets the contact ellipse). The caller owns
/// it — a sweep for its values, the explorer's worker for its session — and
/// shares it across threads by reference; it keeps the [`CACHE_SIZE`] most
/// recent results. There is no process-wide cache.
#[derive(Debug, Default)]
pub struct StiffnessCache {
    entries: Mutex<Vec<(String, Arc<MeshStiffness>)>>,
}

/// Results a [`StiffnessCache`] keeps.
pub const CACHE_SIZE: usize = 8;

impl StiffnessCache {
    /// An empty cache.
    pub fn new() -> Self {
        Self::default()
    }

    /// The mesh stiffness of `preset`'s pair: from the cache, else computed
    /// with the work bound of `guard` and kept.
    pub fn stiffness(
        &self,
        preset: &Preset,
        guard: Guard<'_>,
    ) -> Result<Arc<MeshStiffness>, ModelError> {
        let (pair, settings) = stiffness_inputs(preset);
        let key = format!("{pair:?}|{settings:?}");
        if let Ok(entries) = self.entries.lock()
            && let Some((_, hit)) = entries.iter().find(|(k, _)| *k == key)
        {
            return Ok(hit.clone());
        }
        let result = Arc::new(compute_stiffness(&pair, &settings, guard)?);
        if let Ok(mut entries) = self.entries.lock() {
            if entries.len() >= CACHE_SIZE {
                entries.remove(0);
            }
            entries.push((key, result.clone()));
        }
        Ok(result)
    }
}

/// The pair and mesh settings of a preset's stiffness computation. Only the
/// torque among the operating values enters (through the load).
fn stiffness_inputs(preset: &Preset) -> (GearPair, MeshSettings) {
    let pair = preset.gear_pair();
    let settings = mesh_settings(
        preset,
        normal_force_from_gear_torque(&pair, preset.operating.torque_nm),
    );
    (pair, settings)
}

/// The mesh stiffness of a preset's pair (computed; see [`StiffnessCache`]
/// to keep results).
pub fn stiffness_of(preset: &Preset) -> Result<Arc<MeshStiffness>, ModelError> {
    stiffness_with(preset, Guard::default())
}

/// [`stiffness_of`] with a work bound and a cancel flag checked inside the
/// computation.
pub fn stiffness_with(preset: &Preset, guard: Guard<'_>) -> Result<Arc<MeshStiffness>, ModelError> {
    let (pair, settings) = stiffness_inputs(preset);
    Ok(Arc::new(compute_stiffness(&pair, &settings, guard)?))
}

/// Polar moment of a solid disc with a bore: ½ ρ π L (r⁴ − r_i⁴), SI.
fn disc_inertia(density_g_cm3: f64, width_mm: f64, radius_mm: f64, bore_mm: f64) -> f64 {
    let rho = density_g_cm3 * 1e3;
    let (l, r, ri) = (
        width_mm * 1e-3,
        radius_mm * 1e-3,
        bore_mm.min(radius_mm) * 1e-3,
    );
    0.5 * rho * std::f64::consts::PI * l * (r.powi(4) - ri.powi(4))
}

impl Model {
    /// Build the equation of a preset.
    pub fn from_preset(preset: &Preset) -> Result<Model, ModelError> {
        Model::from_preset_with(preset, None)
    }

    /// [`Model::from_preset`] with a cancel flag for the stiffness stage.
    pub fn from_preset_with(
        preset: &Preset,
        cancel: Option<&AtomicBool>,
    ) -> Result<Model, ModelError> {
        let guard = Guard {
            cancel,
            ..Guard::default()
        };
        Model::from_preset_guarded(preset, guard)
    }

    /// [`Model::from_preset`] with the work bound of `guard` on the stiffness stage.
    pub fn from_preset_guarded(preset: &Preset, guard: Guard<'_>) -> Result<Model, ModelError> {
        Model::from_preset_cached(preset, guard, None)
    }

    /// [`Model::from_preset_guarded`], taking the stiffness from `cache` (and
    /// keeping it there) when one is given.
    pub fn from_preset_cached(
        preset: &Preset,
        guard: Guard<'_>,
        cache: Option<&StiffnessCache>,
    ) -> Result<Model, ModelError> {
        let (stiffness, [km, k1, phi, eps], source) = stiffness_part(preset, guard, cache)?;
        let d1 = &preset.driver;
        let d2 = &preset.driven;
        let rb2_mm = stiffness.as_ref().map_or_else(
            || pitch_radius(d2) * d2.pressure_angle_deg.to_radians().cos(),
            |s| s.geometry.driven.base_radius_mm,
        );
        let re1_mm = rb2_mm * d1.teeth as f64 / d2.teeth as f64;
        let (i1, i2) = shaft_inertias(preset);
        let (rb2, re1) = (rb2_mm * 1e-3, re1_mm * 1e-3);
        let me = i1 * i2 / (i1 * rb2 * rb2 + i2 * re1 * re1);
        let op = &preset.operating;
        let bc = op.characteristic_length_mm * 1e-3;
        let omega_h = std::f64::consts::TAU * op.speed_rpm * d1.teeth as f64 / 60.0;
        let fm = op.torque_nm / rb2;
        let c = match preset.pair.kind {
            crate::gear::PairKind::WormHelical => {
                d1.helix_angle_deg.to_radians().cos() + d2.helix_angle_deg.to_radians().cos()
            }
            _ => 1.0,
        };
        let needs_mass = preset.dimensionless.omega.is_none();
        if needs_mass && !(me.is_finite() && me > 0.0) {
            return Err(ModelError::Inertia {
                driver: i1,
                driven: i2,
            });
        }
        let omega_n = (km / me).sqrt();
        let mut params = DimensionlessParams {
            zeta: op.damping_ratio,
            c,
            k1,
            phi,
            fn_: fm / (km * bc),
            fe: op.error_amplitude,
            omega: omega_h / omega_n,
            backlash: op.backlash_mm / op.characteristic_length_mm,
        };
        let overridden = apply_overrides(preset, &mut params)?;
        let warnings = stiffness
            .as_ref()
            .map(|s| s.warnings.clone())
            .unwrap_or_default();
        Ok(Model {
            params,
            derived: PhysicalQuantities {
                km_n_per_m: km,
                k1,
                phi,
                stiffness_source: source,
                contact_ratio: eps,
                inertia_driver_kg_m2: i1,
                inertia_driven_kg_m2: i2,
                equivalent_mass_kg: me,
                natural_frequency_rad_s: omega_n,
                mesh_frequency_rad_s: omega_h,
                mesh_frequency_hz: omega_h / std::f64::consts::TAU,
                mean_force_n: fm,
                base_radius_driven_mm: rb2_mm,
                effective_radius_driver_mm: re1_mm,
                characteristic_length_mm: op.characteristic_length_mm,
                overridden,
            },
            stiffness,
            warnings,
        })
    }
}

/// The `[dimensionless]` overrides of `preset` written into `params`, which
/// are then validated; returns the overridden names.
fn apply_overrides(
    preset: &Preset,
    params: &mut DimensionlessParams,
) -> Result<Vec<&'static str>, ModelError> {
    let mut overridden = Vec::new();
    for (name, v) in preset.dimensionless.as_array() {
        if let (Some(v), Some(slot)) = (v, params.get_mut(name)) {
            *slot = v;
            overridden.push(name);
        }
    }
    params.validate().map_err(|error| ModelError::Param {
        causes: causes_of(preset, error.field),
        error,
    })?;
    Ok(overridden)
}

type StiffnessPart = (Option<Arc<MeshStiffness>>, [f64; 4], String);

/// The stiffness stage: the engine's result (unless `[stiffness]` and
/// `[dimensionless]` make it unnecessary), `[k_m, k1, φ, ε]` with the
/// overrides applied, and where they came from.
fn stiffness_part(
    preset: &Preset,
    guard: Guard<'_>,
    cache: Option<&StiffnessCache>,
) -> Result<StiffnessPart, ModelError> {
    let ov = &preset.stiffness;
    let fully_overridden = ov.km_n_per_m.is_some() && ov.k1.is_some() && ov.phi_rad.is_some();
    let dimensionless_complete = preset
        .dimensionless
        .as_array()
        .iter()
        .all(|(_, v)| v.is_some());
    // The geometry is always checked unless nothing physical is needed.
    let stiffness = if dimensionless_complete && fully_overridden {
        None
    } else {
        Some(match cache {
            Some(c) => c.stiffness(preset, guard)?,
            None => stiffness_with(preset, guard)?,
        })
    };
    let (geo_km, geo_k1, geo_phi, eps) =
        stiffness.as_ref().map_or((f64::NAN, 0.0, 0.0, 0.0), |s| {
            (s.km, s.k1, s.phi, s.contact_ratio)
        });
    let km = ov.km_n_per_m.unwrap_or(geo_km);
    let k1 = ov.k1.unwrap_or(geo_k1);
    let phi = ov.phi_rad.unwrap_or(geo_phi);
    let source = match (
        &stiffness,
        ov.km_n_per_m.is_some() || ov.k1.is_some() || ov.phi_rad.is_some(),
    ) {
        (Some(s), false) => format!("potential energy ({})", hertz_name(s.settings.hertz)),
        (Some(s), true) => format!(
            "[stiffness] over potential energy ({})",
            hertz_name(s.settings.hertz)
        ),
        (None, _) => "[stiffness]".into(),
    };

    Ok((stiffness, [km, k1, phi, eps], source))
}

/// Pitch radius of a member, mm.
fn pitch_radius(m: &crate::gear::MemberSpec) -> f64 {
    0.5 * m.module_mm * m.teeth as f64 / m.helix_angle_deg.to_radians().cos()
}

/// Total inertia on the driver and the driven shaft, kg·m²: the attached
/// inertias plus, when `inertia.include_blanks`, the gear blanks as discs.
fn shaft_inertias(preset: &Preset) -> (f64, f64) {
    let blank = |m: &crate::gear::MemberSpec| {
        if preset.inertia.include_blanks {
            let density = preset.materials[&m.material].density_g_cm3;
            disc_inertia(density, m.face_width_mm, pitch_radius(m), m.bore_radius_mm)
        } else {
            0.0
        }
    };
    (
        preset.inertia.driver_kg_m2 + blank(&preset.driver),
        preset.inertia.driven_kg_m2 + blank(&preset.driven),
    )
}

/// The preset spelling of a Hertz model.
pub fn hertz_name(h: HertzModel) -> &'static str {
    match h {
        HertzModel::YangSun => "yang-sun",
        HertzModel::Source => "source",
        HertzModel::Point => "point",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::quadrature::{DEFAULT_EVALUATIONS, guarded_counting};

    #[test]
    fn builtin_stiffness_uses_a_small_part_of_the_budget() {
        // Built-ins with the same pair and mesh settings (most share the
        // source pair) do the same computation: each is counted once.
        let mut seen = std::collections::HashSet::new();
        for name in crate::preset::builtin_names() {
            let p = Preset::builtin(name).unwrap();
            let pair = p.gear_pair();
            let mut settings = mesh_settings(
                &p,
                normal_force_from_gear_torque(&pair, p.operating.torque_nm),
            );
            // The CLI's convergence check doubles both.
            settings.slices *= 2;
            settings.positions *= 2;
            if !seen.insert(format!("{pair:?} {settings:?}")) {
                continue;
            }
            let (r, used) = guarded_counting(Guard::default(), |work| {
                mesh_stiffness_within(&pair, &settings, work)
            })
            .unwrap_or_else(|e| panic!("{name}: {e}"));
            r.unwrap();
            eprintln!("{name}: {used} evaluations");
            assert!(used * 10 < DEFAULT_EVALUATIONS, "{name}: {used}");
        }
    }

    #[test]
    fn a_pointed_tooth_ends_with_a_typed_error_not_a_hang() {
        // Issue 10 item 1: 36° on the spur check pair recursed without bound.
        let mut p = Preset::builtin("spur-steel-20-20").unwrap();
        p.set("driver.pressure_angle_deg", "36").unwrap();
        p.set("driven.pressure_angle_deg", "36").unwrap();
        // It now ends at once: the real tooth form finds the fillets of
        // neighbouring teeth overlapping (a geometry error); a profile that
        // passes that check and still defeats the integrals ends with a
        // quadrature error (the budget itself is tested in `quadrature`).
        match Model::from_preset(&p) {
            Err(ModelError::Quadrature(e)) => {
                assert!(!matches!(e, QuadratureError::Cancelled), "{e}")
            }
            Err(ModelError::Geometry(e)) => assert!(e.to_string().contains("fillets"), "{e}"),
            Err(other) => panic!("expected a geometry or quadrature error, got {other}"),
            Ok(m) => assert!(m.derived.km_n_per_m.is_finite() && m.params.validate().is_ok()),
        }
        // A set cancel flag stops the stiffness stage at once.
        let flag = AtomicBool::new(true);
        let mut q = Preset::builtin("helical-steel-19-41").unwrap();
        q.mesh.positions += 1;
        let e = Model::from_preset_with(&q, Some(&flag)).unwrap_err();
        assert!(e.is_cancelled(), "{e}");
    }

    #[test]
    fn stiffness_cache_is_keyed_by_geometry_and_load() {
        let cache = StiffnessCache::new();
        let p = Preset::builtin("default").unwrap();
        let a = cache.stiffness(&p, Guard::default()).unwrap();
        // An operating value other than the torque reuses the result.
        let mut q = p.clone();
        q.operating.error_amplitude = 0.2;
        q.operating.speed_rpm = 3000.0;
        assert!(Arc::ptr_eq(
            &a,
            &cache.stiffness(&q, Guard::default()).unwrap()
        ));
        // The torque sets the contact ellipse: a new entry.
        let mut r = p.clone();
        r.operating.torque_nm *= 2.0;
        let c = cache.stiffness(&r, Guard::default()).unwrap();
        assert!(!Arc::ptr_eq(&a, &c));
        // Without a cache the stiffness is computed afresh, and agrees.
        let d = stiffness_of(&p).unwrap();
        assert!(!Arc::ptr_eq(&a, &d));
        assert_eq!(a.km, d.km);
        let m = Model::from_preset_cached(&q, Guard::default(), Some(&cache)).unwrap();
        assert_eq!(m.derived.km_n_per_m, a.km);
    }
}
