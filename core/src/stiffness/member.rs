//! One member's tooth at one contact: where on its flank the contact sits and
//! the dimensionless compliance E·L/k of each [`Term`] there, under the
//! block tooth (the base-circle cantilever with Sainsot's foundation, §3) or
//! the real tooth (involute + trochoidal fillet with the FE-fitted
//! foundation, §11). Then each term's stiffness over the width it acts over.
//!
//! Conventions: `rho` is the contact's roll length on an involute section
//! (mm), `y_rack` its height above the pitch line on a rack (mm); contacts
//! are kept on the active flank (clamped to the tip, and to the form radius
//! for the real tooth). Stiffnesses in N/m for E in MPa and widths in mm.

use super::components::{self as c, member_terms};
use super::geometry::{SectionGeometry, SectionKind};
use super::quadrature::WorkBudget;
use super::terms::{Span, Terms};
use super::{BodyModel, ToothModel};

/// Compliance data of one member at one contact.
pub(super) struct MemberContact {
    /// E·L/k of each term.
    pub compliance: Terms,
    /// Contact radius in the evaluation section (a rack: pitch radius + height), mm.
    pub radius: f64,
    /// Height of the contact above the root, mm.
    pub height_above_root: f64,
    /// The part of the foundation's E·L/k that is the annulus's torsion
    /// ([`c::annulus_torsion`]; 0 for the block tooth and the rack).
    pub torsion: f64,
}

impl MemberContact {
    /// The member at a contact under `model`.
    pub fn at(
        (model, body): (ToothModel, BodyModel),
        work: &WorkBudget<'_>,
        sec: &SectionGeometry,
        (rho, y_rack): (f64, f64),
        nu: f64,
    ) -> MemberContact {
        match model {
            ToothModel::Block => block(work, sec, rho, y_rack, nu),
            ToothModel::Fillet => {
                let mut m = fillet(work, sec, rho, y_rack, nu);
                if body == BodyModel::Torsion {
                    // A rim thinner than the fit's box: its local part as a
                    // layer on the rigid bore (c::rim_factor), its torsion at
                    // the real rim (c::rim_torsion_factor).
                    let layer = c::rim_factor(sec.h_f_raw, sec.theta_f_fillet_rad, nu);
                    let torsion = m.torsion * c::rim_torsion_factor(sec.h_f_raw);
                    let f = &mut m.compliance[super::terms::Term::Foundation];
                    *f = (*f - m.torsion).max(0.0) * layer + torsion;
                    m.torsion = torsion;
                }
                m
            }
        }
    }

    /// Each term's stiffness, N/m, for modulus `e` (MPa) over the widths
    /// (tooth, body) in mm (see [`Term::span`]).
    pub fn stiffness(&self, e: f64, (tooth, body): (f64, f64)) -> Terms {
        Terms::from_fn(|t| {
            let w = match t.span() {
                Span::Tooth => tooth,
                Span::Body => body,
            };
            c::to_stiffness(self.compliance[t], e, w)
        })
    }

    /// The fraction of the foundation's compliance that is the annulus's
    /// torsion, in [0, 1].
    pub fn torsion_share(&self) -> f64 {
        let f = self.compliance[super::terms::Term::Foundation];
        if f > 0.0 {
            (self.torsion / f).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// `x` (E·δ of an absolute compliance, 1/mm) over the foundation's E·L/k:
    /// what adds to 1/w of the body's width for that compliance to add to the
    /// body's (0 without a foundation).
    pub fn per_foundation(&self, x: f64) -> f64 {
        let f = self.compliance[super::terms::Term::Foundation];
        if f > 0.0 { x / f } else { 0.0 }
    }

    /// The compliance of the terms over `span` per unit width, µm·mm/N, for
    /// modulus `e` (MPa).
    pub fn per_mm(&self, e: f64, span: Span) -> f64 {
        self.compliance
            .iter()
            .filter(|(t, _)| t.span() == span)
            .map(|(_, cpl)| 1e6 / c::to_stiffness(cpl, e, 1.0))
            .sum()
    }
}

/// The real tooth (`ToothModel::Fillet`, see [`c::member_compliance`]).
fn fillet(
    work: &WorkBudget<'_>,
    sec: &SectionGeometry,
    rho: f64,
    y_rack: f64,
    nu: f64,
) -> MemberContact {
    let p = &sec.tooth;
    let (r, radius) = if sec.kind == SectionKind::Rack {
        let y = y_rack.clamp(p.form_radius_mm, p.tip_radius_mm);
        (y, sec.pitch_radius_mm + y)
    } else {
        let rb = p.base_radius_mm;
        let rho_tip = (p.tip_radius_mm.powi(2) - rb * rb).sqrt();
        let r = (rb * rb + rho.clamp(1e-9, rho_tip).powi(2))
            .sqrt()
            .max(p.form_radius_mm);
        (r, r)
    };
    MemberContact {
        compliance: c::member_compliance(work, p, r, nu, sec.h_f, sec.theta_f_fillet_rad),
        radius,
        height_above_root: r - p.root_radius_mm,
        torsion: c::annulus_torsion(p, r, nu, sec.h_f.clamp(c::FIT_HF.0, c::FIT_HF.1)),
    }
}

/// The block tooth (`ToothModel::Block`): the base-circle cantilever (or the
/// rack) with Sainsot's foundation.
fn block(
    work: &WorkBudget<'_>,
    sec: &SectionGeometry,
    rho: f64,
    y_rack: f64,
    nu: f64,
) -> MemberContact {
    if sec.kind == SectionKind::Rack {
        let an = sec.pressure_angle_deg.to_radians();
        let t = an.tan();
        let y_tip = sec.tip_radius_mm - sec.pitch_radius_mm;
        let y = y_rack.clamp(sec.rack_root_mm + 1e-9, y_tip);
        let h0 = sec.rack_half_thickness_mm;
        let tooth = c::rack_tooth(work, y, sec.rack_root_mm, h0, an, nu);
        let hc = h0 - y * t;
        let yi = y - hc * t;
        let uf = yi - sec.rack_root_mm;
        let sf = 2.0 * (h0 - sec.rack_root_mm * t);
        MemberContact {
            compliance: member_terms(
                tooth,
                c::foundation(an, uf, sf, sec.h_f, sec.theta_f_used_rad),
            ),
            radius: sec.pitch_radius_mm + y,
            height_above_root: y - sec.rack_root_mm,
            torsion: 0.0,
        }
    } else {
        let rb = sec.base_radius_mm;
        let rho_tip = (sec.tip_radius_mm.powi(2) - rb * rb).sqrt();
        let rho = rho.clamp(1e-9, rho_tip);
        let r = (rb * rb + rho * rho).sqrt();
        let a2 = sec.alpha2_rad;
        let a1 = rho / rb - a2;
        let rf = sec.root_radius_mm;
        let tooth = c::involute_tooth(work, rb, rf, a1, a2, nu);
        let uf = rb / a1.cos() - rf;
        let sf = 2.0 * rf * sec.theta_f_rad;
        MemberContact {
            compliance: member_terms(
                tooth,
                c::foundation(a1, uf, sf, sec.h_f, sec.theta_f_used_rad),
            ),
            radius: r,
            height_above_root: r - rf,
            torsion: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stiffness::Term;

    /// Each term's stiffness is E·w/(E·L/k) over its own span's width.
    #[test]
    fn terms_act_over_their_own_width() {
        let mc = MemberContact {
            compliance: Terms([2.0, 4.0, 8.0, 16.0]),
            radius: 1.0,
            height_above_root: 0.5,
            torsion: 0.0,
        };
        let k = mc.stiffness(1000.0, (3.0, 5.0));
        for t in Term::ALL {
            let w = if t == Term::Foundation { 5.0 } else { 3.0 };
            assert_eq!(k[t], c::to_stiffness(mc.compliance[t], 1000.0, w));
        }
        let tooth = mc.per_mm(1000.0, Span::Tooth);
        // E·L/k per mm at E = 1000 MPa: 10⁶ (E·L/k)/(E·10³) µm·mm/N.
        assert!((tooth - (2.0 + 4.0 + 8.0)).abs() < 1e-12, "{tooth}");
    }
}
