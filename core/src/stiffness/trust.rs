//! How far to trust the crossed pair's gear compliance (issue 22, item 3):
//! the 3-D FE grid of `tests/data/fe3d/` ([`GRID`]), the band of PEM/FE − 1
//! of the hold-out gears nearest this gear ([`trust`]), the quantities where
//! this gear lies outside the grid ([`outside_grid`]), and the thinnest rim
//! the model covers ([`MIN_RIM_MODULES`]).
//!
//! Conventions: a gear is a [`GridPoint`] — teeth z, reference helix β (deg),
//! face b/m_n, rim thickness s_R/m_n = (r_f − r_bore)/m_n (r_f the transverse
//! root radius; a solid shaft's rim is r_f) and Poisson's ratio ν. Errors are
//! fractions PEM/FE − 1 of the gear's compliance (tooth + body, no Hertz),
//! lowest and highest over the cached contact heights, under the default
//! body model ([`BodyModel::Fitted`]; the band is that model's, and
//! [`trust`] gives none under another). Nearness is
//! the Euclidean distance over ln z / ln 4, β / 30°, ln(b/m_n) / ln(20/3),
//! ln(s_R/m_n) / ln(20/1.5) and (ν − ν')/0.26 (steel and PEEK half a unit
//! apart). The table is the output of `gearscope fe3d --trust-table --input
//! tests/data/fe3d` (docs/model.md §11).

use super::BodyModel;
use super::geometry::MemberGeometry;
use serde::Serialize;

/// A gear of the grid, or the gear asked about (module docs for the axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridPoint {
    /// Teeth z.
    pub teeth: f64,
    /// Reference helix angle, degrees.
    pub helix_deg: f64,
    /// Face width over the normal module.
    pub face_modules: f64,
    /// Rim thickness (r_f − r_bore) over the normal module.
    pub rim_modules: f64,
    /// Poisson's ratio of the gear's material.
    pub poisson: f64,
}

/// One gear of the 3-D FE grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridGear {
    /// The cached table's name (`NAME.csv` in `tests/data/fe3d/`).
    pub name: &'static str,
    /// Whether the table is held out of every fit (its errors make the band).
    pub held_out: bool,
    /// Where it sits.
    pub at: GridPoint,
    /// (lowest, highest) PEM/FE − 1 of the gear compliance under
    /// [`BodyModel::Fitted`].
    pub error: (f64, f64),
}

/// The thinnest rim the model covers, in normal modules: below it
/// `mesh_stiffness` refuses the crossed pair's gear (the thin-rim layer of
/// docs/model.md §11 is checked down to 1.5 m_n on a rigid bore). A rim
/// within 0.1 % of it (a preset's rounding) passes.
pub const MIN_RIM_MODULES: f64 = 1.5;

/// How many hold-out gears make the band.
pub const NEIGHBOURS: usize = 3;

/// The band of this gear, for JSON and the table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trust {
    /// Where the gear sits.
    pub at: GridPoint,
    /// Lowest and highest PEM/FE − 1 of the gear compliance over the
    /// neighbours' heights, fractions.
    pub gear_compliance_error: [f64; 2],
    /// What that band makes of k_m: −s·e/(1 + e) for the gear's compliance
    /// share s, fractions (lowest, highest).
    pub km_error: [f64; 2],
    /// The neighbours' table names, nearest first.
    pub neighbours: Vec<&'static str>,
    /// The quantities outside the grid ([`outside_grid`]), empty inside.
    pub outside_grid: Vec<String>,
}

impl GridPoint {
    /// The driven member of a crossed pair with Poisson's ratio `poisson`.
    pub fn of(m: &MemberGeometry, poisson: f64) -> GridPoint {
        let mn = m.normal_module_mm;
        GridPoint {
            teeth: m.teeth as f64,
            helix_deg: m.helix_angle_deg.abs(),
            face_modules: m.face_width_mm / mn,
            rim_modules: (m.root_radius_mm - m.bore_radius_mm) / mn,
            poisson,
        }
    }

    /// The coordinates nearness is measured in (module docs).
    fn coordinates(&self) -> [f64; 5] {
        [
            self.teeth.max(1.0).ln() / 4f64.ln(),
            self.helix_deg / 30.0,
            self.face_modules.max(1e-9).ln() / (20.0f64 / 3.0).ln(),
            self.rim_modules.max(1e-9).ln() / (20.0f64 / 1.5).ln(),
            self.poisson / 0.26,
        ]
    }

    fn distance(&self, other: &GridPoint) -> f64 {
        let (a, b) = (self.coordinates(), other.coordinates());
        a.iter()
            .zip(&b)
            .map(|(x, y)| (x - y).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// (name, value, grid low, grid high) of each quantity.
    fn quantities(&self) -> [(&'static str, f64); 5] {
        [
            ("teeth", self.teeth),
            ("helix angle (deg)", self.helix_deg),
            ("face width / m_n", self.face_modules),
            ("rim thickness / m_n", self.rim_modules),
            ("Poisson's ratio", self.poisson),
        ]
    }
}

/// Whether a rim of `rim_modules` normal modules is below what the model covers.
pub fn rim_too_thin(rim_modules: f64) -> bool {
    rim_modules < MIN_RIM_MODULES * (1.0 - 1e-3)
}

/// Each quantity of `p` outside the range of `grid`, as "rim thickness / m_n
/// = 1.1, grid 1.5–24.8".
pub fn outside_grid(p: &GridPoint, grid: &[GridGear]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, (name, v)) in p.quantities().into_iter().enumerate() {
        let (lo, hi) = grid
            .iter()
            .map(|g| g.at.quantities()[i].1)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), x| {
                (l.min(x), h.max(x))
            });
        // A value within 0.1 % of an edge is inside (preset rounding).
        let tol = 1e-3 * hi.abs().max(lo.abs()).max(1e-9);
        if v < lo - tol || v > hi + tol {
            out.push(format!(
                "{name} = {}, grid {}–{}",
                crate::numfmt::sig(v, 3),
                crate::numfmt::sig(lo, 3),
                crate::numfmt::sig(hi, 3)
            ));
        }
    }
    out
}

/// The band of `p` under `body` from the [`NEIGHBOURS`] nearest hold-out
/// gears of `grid`, the gear's compliance share `gear_share` (0–1) turning
/// it into k_m's. `None` when the grid has no hold-out gear, and under a
/// body model other than the default (the grid's errors are the default's).
pub fn trust(p: &GridPoint, body: BodyModel, gear_share: f64, grid: &[GridGear]) -> Option<Trust> {
    if body != BodyModel::Fitted {
        return None;
    }
    let mut held: Vec<(f64, &GridGear)> = grid
        .iter()
        .filter(|g| g.held_out)
        .map(|g| (p.distance(&g.at), g))
        .collect();
    if held.is_empty() {
        return None;
    }
    held.sort_by(|a, b| a.0.total_cmp(&b.0));
    held.truncate(NEIGHBOURS);
    let (lo, hi) = held
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (_, g)| {
            (l.min(g.error.0), h.max(g.error.1))
        });
    let s = gear_share.clamp(0.0, 1.0);
    let km = |e: f64| -s * e / (1.0 + e);
    Some(Trust {
        at: *p,
        gear_compliance_error: [lo, hi],
        km_error: [km(hi), km(lo)],
        neighbours: held.iter().map(|(_, g)| g.name).collect(),
        outside_grid: outside_grid(p, grid),
    })
}

/// One row of [`GRID`]: name, held out, [z, β, b/m_n, s_R/m_n, ν], [lowest,
/// highest] PEM/FE − 1 under the default (fitted) body.
const fn gear(name: &'static str, held_out: bool, at: [f64; 5], e: [f64; 2]) -> GridGear {
    GridGear {
        name,
        held_out,
        at: GridPoint {
            teeth: at[0],
            helix_deg: at[1],
            face_modules: at[2],
            rim_modules: at[3],
            poisson: at[4],
        },
        error: (e[0], e[1]),
    }
}

/// The 3-D FE grid: the output of `gearscope fe3d --fit-width --trust-table
/// --input tests/data/fe3d` (`tests/fe3d.rs` checks it is this table).
#[rustfmt::skip]
pub const GRID: &[GridGear] = &[
    gear("default", false, [30.0, 15.0, 8.333, 9.279, 0.4], [-0.0209, 0.0248]),
    gear("fit-b15", false, [30.0, 15.0, 5.0, 9.279, 0.4], [-0.0242, 0.00117]),
    gear("fit-b2", false, [30.0, 15.0, 6.667, 9.279, 0.4], [-0.0181, 0.0133]),
    gear("fit-b325", false, [30.0, 15.0, 10.83, 9.279, 0.4], [-0.0202, 0.0125]),
    gear("fit-b4", false, [30.0, 15.0, 13.33, 9.279, 0.4], [-0.0226, 0.0133]),
    gear("fit-b5", false, [30.0, 15.0, 16.67, 9.279, 0.4], [-0.0272, 0.0179]),
    gear("fit-b6", false, [30.0, 15.0, 20.0, 9.279, 0.4], [-0.0284, 0.0238]),
    gear("fit-bore2-b3", false, [30.0, 15.0, 10.0, 7.612, 0.4], [-0.0572, -0.0126]),
    gear("fit-bore2.5-b2", false, [30.0, 15.0, 6.667, 5.946, 0.4], [-0.0239, 0.00478]),
    gear("fit-bore3", false, [30.0, 15.0, 8.333, 4.279, 0.4], [-0.0131, 0.0229]),
    gear("fit-h25", false, [30.0, 25.0, 8.333, 10.3, 0.4], [-0.00943, 0.0208]),
    gear("fit-load5", false, [30.0, 15.0, 8.333, 9.279, 0.4], [-0.0269, 0.0713]),
    gear("fit-m05", false, [30.0, 15.0, 5.0, 9.279, 0.4], [-0.0247, 0.0183]),
    gear("fit-shift", false, [30.0, 15.0, 8.333, 9.579, 0.4], [-0.058, 0.0167]),
    gear("fit-steel", false, [30.0, 15.0, 8.333, 9.279, 0.269], [-0.0188, 0.0321]),
    gear("fit-z40-bore3", false, [40.0, 15.0, 8.333, 9.456, 0.4], [-0.063, -0.00867]),
    gear("fit-z50-bore2.5", false, [50.0, 15.0, 8.333, 16.3, 0.4], [-0.0573, -0.00733]),
    gear("fit-z50", false, [50.0, 15.0, 8.333, 19.63, 0.4], [-0.00343, 0.0258]),
    gear("fit-z60-bore3-steel", false, [60.0, 15.0, 10.0, 19.81, 0.269], [-0.0544, 0.0213]),
    gear("fit-z60-bore4", false, [60.0, 15.0, 8.333, 16.47, 0.4], [-0.066, -0.0151]),
    gear("fit-z60-bore6", false, [60.0, 15.0, 8.333, 9.808, 0.4], [-0.00952, 0.056]),
    gear("fit-z60", false, [60.0, 15.0, 8.333, 24.81, 0.4], [-0.0121, 0.0103]),
    gear("grid-z100-bore20", true, [100.0, 15.0, 5.0, 30.51, 0.4], [-0.433, -0.218]),
    gear("grid-z100-h5-rim2", true, [100.0, 5.0, 10.0, 2.0, 0.4], [0.121, 0.927]),
    gear("grid-z25-h30-b3", true, [25.0, 30.0, 3.0, 9.85, 0.4], [-0.446, -0.334]),
    gear("grid-z25-h5-rim15", true, [25.0, 5.0, 10.0, 1.548, 0.4], [0.014, 0.142]),
    gear("grid-z40-h15-rim6-steel", true, [40.0, 15.0, 5.0, 6.0, 0.269], [-0.0291, 0.092]),
    gear("grid-z40-h20-rim2-b20-steel", true, [40.0, 20.0, 20.0, 2.0, 0.269], [-0.0197, 0.207]),
    gear("grid-z40-h25-rim3", true, [40.0, 25.0, 10.0, 3.0, 0.4], [0.0802, 0.289]),
    gear("grid-z40-h30-steel", true, [40.0, 30.0, 20.0, 11.84, 0.269], [-0.0232, 0.151]),
    gear("grid-z60-h30-rim4-b20", true, [60.0, 30.0, 20.0, 4.0, 0.4], [0.0833, 0.629]),
    gear("grid-z60-h5-rim10", true, [60.0, 5.0, 5.0, 10.0, 0.4], [-0.0379, 0.136]),
    gear("grid-z60-rim15-steel", true, [60.0, 15.0, 8.333, 1.5, 0.269], [0.0679, 0.706]),
    gear("grid-z80-h25-rim15", true, [80.0, 25.0, 6.667, 1.5, 0.4], [0.305, 1.63]),
    gear("holdout-hA", true, [40.0, 20.0, 7.5, 15.03, 0.4], [-0.0386, 0.00507]),
    gear("holdout-hB", true, [30.0, 15.0, 6.667, 9.079, 0.269], [-0.00364, 0.041]),
    gear("holdout-hC", true, [25.0, 15.0, 11.67, 6.691, 0.4], [-0.0455, 0.0135]),
    gear("holdout-hD", true, [60.0, 15.0, 6.667, 16.47, 0.4], [-0.105, -0.0348]),
    gear("holdout-m05-z40-bore5", true, [40.0, 15.0, 5.0, 9.456, 0.4], [-0.0494, -0.00462]),
    gear("holdout-z50-bore4", true, [50.0, 15.0, 8.333, 11.3, 0.4], [-0.0529, -0.00337]),
    gear("holdout-z80-bore6", true, [80.0, 15.0, 8.333, 20.16, 0.4], [-0.0739, -0.0211]),
    gear("rim-z60-s2", true, [60.0, 15.0, 8.333, 2.0, 0.4], [0.108, 0.564]),
    gear("rim-z60-s4", true, [60.0, 15.0, 8.333, 4.0, 0.4], [0.0531, 0.324]),
];

#[cfg(test)]
mod tests {
    use super::*;

    fn gear(name: &'static str, held_out: bool, teeth: f64, rim: f64, e: f64) -> GridGear {
        GridGear {
            name,
            held_out,
            at: GridPoint {
                teeth,
                helix_deg: 15.0,
                face_modules: 8.0,
                rim_modules: rim,
                poisson: 0.4,
            },
            error: (-e, e),
        }
    }

    /// The band is the union of the nearest hold-out gears' ranges (a fitted
    /// gear never counts; none under the torsion body), k_m's band is
    /// −s·e/(1 + e) of it, and a gear outside the grid is named with the
    /// quantity, its value and the range.
    #[test]
    fn the_band_is_the_nearest_hold_outs_and_outside_is_named() {
        let grid = [
            gear("near", true, 30.0, 9.0, 0.01),
            gear("fitted", false, 30.0, 9.0, 0.5),
            gear("mid", true, 40.0, 9.0, 0.02),
            gear("far", true, 100.0, 20.0, 0.3),
            gear("thin", true, 30.0, 1.5, 0.04),
        ];
        let p = GridPoint {
            teeth: 32.0,
            ..grid[0].at
        };
        let t = trust(&p, BodyModel::Fitted, 0.5, &grid).unwrap();
        assert_eq!(t.neighbours, ["near", "mid", "thin"]);
        assert_eq!(t.gear_compliance_error, [-0.04, 0.04]);
        assert!((t.km_error[0] + 0.5 * 0.04 / 1.04).abs() < 1e-15);
        assert!((t.km_error[1] - 0.5 * 0.04 / 0.96).abs() < 1e-15);
        assert!(t.outside_grid.is_empty(), "{:?}", t.outside_grid);
        assert!(trust(&p, BodyModel::Torsion, 0.5, &grid).is_none());
        let thin = GridPoint {
            rim_modules: 1.1,
            ..p
        };
        assert_eq!(
            outside_grid(&thin, &grid),
            ["rim thickness / m_n = 1.1, grid 1.5–20"]
        );
        assert!(trust(&p, BodyModel::Fitted, 0.5, &grid[1..2]).is_none());
    }

    /// The rim limit: 1.5 m_n and its rounding pass, below refuses.
    #[test]
    fn rims_below_one_and_a_half_modules_are_too_thin() {
        assert!(!rim_too_thin(1.5));
        assert!(!rim_too_thin(1.4995));
        assert!(rim_too_thin(1.49));
        assert!(rim_too_thin(0.0));
    }

    /// Every gear of the cached grid is a gear the model covers, a third or
    /// more of it is held out, and every table name is unique.
    #[test]
    fn the_grid_holds_out_a_third_and_covers_the_rims() {
        let held = GRID.iter().filter(|g| g.held_out).count();
        assert!(3 * held >= GRID.len(), "{held} of {}", GRID.len());
        for g in GRID {
            assert!(!rim_too_thin(g.at.rim_modules), "{}", g.name);
            assert!(GRID.iter().filter(|h| h.name == g.name).count() == 1);
        }
    }
}
