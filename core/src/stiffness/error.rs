//! Why a pair's geometry or settings are refused ([`GeometryError`]): each
//! variant names the offending input and the allowed range.

/// Invalid geometry or settings. `field` names the offending input
/// (`driver.teeth`, `driven.helix_angle_deg`, `settings.slices`, …).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A non-finite number.
    #[error("{field} = {value} is not a finite number")]
    NonFinite {
        /// Field.
        field: String,
        /// Value.
        value: f64,
    },
    /// A value outside its allowed range.
    #[error("{field} = {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Allowed range.
        allowed: String,
    },
    /// Too few teeth for the profile shift: the generating rack undercuts the root.
    #[error(
        "{field} = {teeth} is undercut at profile shift {profile_shift}: at least {min_teeth:.3} teeth are needed (or a larger shift)"
    )]
    Undercut {
        /// Field.
        field: String,
        /// Teeth given.
        teeth: i64,
        /// Profile shift.
        profile_shift: f64,
        /// Minimum teeth without undercut.
        min_teeth: f64,
    },
    /// Bore not inside the root circle.
    #[error("{field} = {bore_mm} mm must be smaller than the root radius {root_radius_mm:.4} mm")]
    BoreTooLarge {
        /// Field.
        field: String,
        /// Bore radius.
        bore_mm: f64,
        /// Root radius.
        root_radius_mm: f64,
    },
    /// Contact ratio below one.
    #[error("{field} = {value:.4} is out of range (allowed: {allowed})")]
    ContactRatio {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Allowed range.
        allowed: String,
    },
    /// Crossed pair whose helix angles don't sum to 90°.
    #[error(
        "{field}: worm-helical pairs need |β1| + |β2| = 90° (got {driver_deg}° + {driven_deg}° = {sum_deg}°); other shaft angles are not supported"
    )]
    ShaftAngle {
        /// Field.
        field: String,
        /// Driver helix angle.
        driver_deg: f64,
        /// Driven helix angle.
        driven_deg: f64,
        /// Sum.
        sum_deg: f64,
    },
    /// Mating members disagree.
    #[error("{field} = {value} must equal the mating member's {expected}")]
    Mismatch {
        /// Field.
        field: String,
        /// Value.
        value: f64,
        /// Expected.
        expected: f64,
    },
    /// A crossed-pair computation asked of another kind of pair.
    #[error(
        "{field} = {kind}: only a crossed pair has a loaded width to fit (allowed: worm-helical)"
    )]
    NotCrossed {
        /// Field.
        field: String,
        /// The pair kind given.
        kind: String,
    },
    /// The path of contact reaches below a base or root circle.
    #[error("{field}: interference, roll length {value:.4} mm ({allowed})")]
    Interference {
        /// Field.
        field: String,
        /// Roll length at the start/end of contact, mm.
        value: f64,
        /// Condition.
        allowed: String,
    },
}
