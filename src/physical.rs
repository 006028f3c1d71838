//! From a preset's physical data to the dimensionless parameters of the
//! equation (MODEL.md §3, Kahraman & Singh scaling), with the mesh stiffness
//! computed once per geometry and cached.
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

use std::sync::{Arc, Mutex};

use serde::Serialize;

use crate::model::{DimensionlessParams, ParamError};
use crate::preset::Preset;
use crate::stiffness::{
    GeometryError, HertzModel, LoadWidth, MeshSettings, MeshStiffness, WormModel, mesh_stiffness,
    normal_force_from_gear_torque,
};

/// Quantities derived on the way to the dimensionless parameters.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Derived {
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
    pub derived: Derived,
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
    #[error(transparent)]
    Geometry(#[from] GeometryError),
    /// A derived or overridden dimensionless parameter is out of range.
    #[error(
        "{0} (derived from the physical data; check the preset or set it under [dimensionless])"
    )]
    Param(#[from] ParamError),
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

/// Mesh settings of a preset (the stiffness engine's input besides geometry).
pub fn mesh_settings(preset: &Preset, load_n: f64) -> MeshSettings {
    let hertz = match preset.mesh.hertz.as_str() {
        "source" => HertzModel::Source,
        "point" => HertzModel::Point,
        _ => HertzModel::YangSun,
    };
    let worm_model = match preset.mesh.worm_model.as_str() {
        "virtual-spur" => WormModel::VirtualSpur,
        _ => WormModel::Rack,
    };
    let load_width = match preset.mesh.load_width.as_str() {
        "ellipse" => LoadWidth::Ellipse,
        "full-face" => LoadWidth::FullFace,
        _ => LoadWidth::Dispersed,
    };
    MeshSettings {
        slices: preset.mesh.slices.max(1) as usize,
        positions: preset.mesh.positions.max(8) as usize,
        hertz,
        load_n,
        worm_model,
        load_width,
        ..MeshSettings::default()
    }
}

type CacheEntry = (String, Arc<MeshStiffness>);
static CACHE: Mutex<Vec<CacheEntry>> = Mutex::new(Vec::new());
const CACHE_SIZE: usize = 8;

/// The mesh stiffness of a preset's pair, computed once per geometry and
/// settings (a small process-wide cache).
pub fn stiffness_of(preset: &Preset) -> Result<Arc<MeshStiffness>, GeometryError> {
    let pair = preset.gear_pair();
    // The load sets the contact ellipse (and the point-contact Hertz stiffness),
    // so it is part of the key: only the torque among the operating values.
    let settings = mesh_settings(
        preset,
        normal_force_from_gear_torque(&pair, preset.operating.torque_nm),
    );
    let key = format!("{pair:?}|{settings:?}");
    if let Ok(cache) = CACHE.lock()
        && let Some((_, hit)) = cache.iter().find(|(k, _)| *k == key)
    {
        return Ok(hit.clone());
    }
    let result = Arc::new(mesh_stiffness(&pair, &settings)?);
    if let Ok(mut cache) = CACHE.lock() {
        if cache.len() >= CACHE_SIZE {
            cache.remove(0);
        }
        cache.push((key, result.clone()));
    }
    Ok(result)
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
            Some(stiffness_of(preset)?)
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

        let d1 = &preset.driver;
        let d2 = &preset.driven;
        let m1 = preset.materials[&d1.material];
        let m2 = preset.materials[&d2.material];
        let pitch_radius = |m: &crate::gear::MemberSpec| {
            0.5 * m.module_mm * m.teeth as f64 / m.helix_angle_deg.to_radians().cos()
        };
        let rb2_mm = stiffness.as_ref().map_or_else(
            || pitch_radius(d2) * d2.pressure_angle_deg.to_radians().cos(),
            |s| s.geometry.driven.base_radius_mm,
        );
        let re1_mm = rb2_mm * d1.teeth as f64 / d2.teeth as f64;
        let blanks = preset.inertia.include_blanks;
        let i1 = preset.inertia.driver_kg_m2
            + if blanks {
                disc_inertia(
                    m1.density_g_cm3,
                    d1.face_width_mm,
                    pitch_radius(d1),
                    d1.bore_radius_mm,
                )
            } else {
                0.0
            };
        let i2 = preset.inertia.driven_kg_m2
            + if blanks {
                disc_inertia(
                    m2.density_g_cm3,
                    d2.face_width_mm,
                    pitch_radius(d2),
                    d2.bore_radius_mm,
                )
            } else {
                0.0
            };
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
        let mut overridden = Vec::new();
        for (name, v) in preset.dimensionless.as_array() {
            if let (Some(v), Some(slot)) = (v, params.get_mut(name)) {
                *slot = v;
                overridden.push(name);
            }
        }
        params.validate()?;
        let warnings = stiffness
            .as_ref()
            .map(|s| s.warnings.clone())
            .unwrap_or_default();
        Ok(Model {
            params,
            derived: Derived {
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

/// The preset spelling of a Hertz model.
pub fn hertz_name(h: HertzModel) -> &'static str {
    match h {
        HertzModel::YangSun => "yang-sun",
        HertzModel::Source => "source",
        HertzModel::Point => "point",
    }
}
