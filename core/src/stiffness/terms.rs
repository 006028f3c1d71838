//! The stiffness components of one tooth pair, indexed: the Hertz contact and,
//! per member, the terms of [`Term::ALL`] (bending, shear, axial compression,
//! fillet foundation). Every report (JSON, CSV, table, figure) and every sum
//! (series chain, compliance shares, tooth/body split) walks these arrays, so a
//! new term is its [`Term`] variant, its name and its formula in
//! [`super::member`]; nothing else names the terms one by one.
//!
//! Conventions: members are indexed 0 (driver, reported `_1`) and 1 (driven,
//! `_2`). The values are whatever the holder says: dimensionless E·L/k
//! compliances ([`super::member`]), stiffnesses in N/m ([`Components`] of a
//! pair), or compliance shares ([`super::Breakdown`]). Names and output order:
//! `hertz`, then `<term>_<member>` with the terms in [`Term::ALL`] order, member
//! 1 first (`bending_1`, `shear_1`, `axial_1`, `foundation_1`, `bending_2`, …).

use serde::ser::{Serialize, SerializeMap, Serializer};
use std::ops::{Index, IndexMut};

/// One term of a member's compliance (a spring in the pair's series chain).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Term {
    /// Tooth bending.
    Bending,
    /// Tooth shear.
    Shear,
    /// Axial compression of the tooth.
    Axial,
    /// The gear body under the tooth (fillet foundation).
    Foundation,
}

/// Which loaded width a term acts over: the tooth's or the body's
/// ([`super::LoadWidth::Effective`] gives them apart; the other models one width).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Span {
    /// Over the tooth's loaded width (`loaded_width_mm`).
    Tooth,
    /// Over the foundation's width (`foundation_width_mm`).
    Body,
}

impl Term {
    /// Every term, in report order.
    pub const ALL: [Term; 4] = [Term::Bending, Term::Shear, Term::Axial, Term::Foundation];
    /// How many terms a member has.
    pub const COUNT: usize = Term::ALL.len();

    /// The term's name in reports (`bending`, …).
    pub const fn name(self) -> &'static str {
        match self {
            Term::Bending => "bending",
            Term::Shear => "shear",
            Term::Axial => "axial",
            Term::Foundation => "foundation",
        }
    }

    /// The width the term acts over.
    pub const fn span(self) -> Span {
        match self {
            Term::Foundation => Span::Body,
            Term::Bending | Term::Shear | Term::Axial => Span::Tooth,
        }
    }

    /// Position in [`Term::ALL`].
    const fn index(self) -> usize {
        self as usize
    }
}

/// One value per [`Term`] of one member.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Terms(pub [f64; Term::COUNT]);

impl Terms {
    /// The values `f(term)`.
    pub fn from_fn(f: impl Fn(Term) -> f64) -> Terms {
        Terms(Term::ALL.map(f))
    }

    /// `f` of every value.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> Terms {
        Terms(self.0.map(f))
    }

    /// (term, value) in [`Term::ALL`] order.
    pub fn iter(&self) -> impl Iterator<Item = (Term, f64)> + '_ {
        Term::ALL.into_iter().zip(self.0.iter().copied())
    }

    /// Sum of every value.
    pub fn total(&self) -> f64 {
        self.0.iter().sum()
    }

    /// Sum of the values of the terms acting over `span`.
    pub fn total_over(&self, span: Span) -> f64 {
        self.iter()
            .filter(|(t, _)| t.span() == span)
            .map(|(_, v)| v)
            .sum()
    }

    /// Series compliance of the terms over `span` read as stiffnesses in N/m,
    /// in µm/N: 10⁶ Σ 1/k (10⁶/k for a single term, the reports' rounding).
    pub fn compliance_um_per_n(&self, span: Span) -> f64 {
        let ks: Vec<f64> = self
            .iter()
            .filter(|(t, _)| t.span() == span)
            .map(|(_, k)| k)
            .collect();
        match ks.as_slice() {
            [k] => 1e6 / k,
            ks => 1e6 * ks.iter().map(|k| 1.0 / k).sum::<f64>(),
        }
    }
}

impl Index<Term> for Terms {
    type Output = f64;
    fn index(&self, t: Term) -> &f64 {
        &self.0[t.index()]
    }
}

impl IndexMut<Term> for Terms {
    fn index_mut(&mut self, t: Term) -> &mut f64 {
        &mut self.0[t.index()]
    }
}

/// The components of one tooth pair: Hertz and each member's terms.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Components {
    /// Hertz contact.
    pub hertz: f64,
    /// The terms of member 1 (driver) and member 2 (driven).
    pub members: [Terms; 2],
}

impl Components {
    /// Every value in report order, Hertz first.
    pub fn values(&self) -> impl Iterator<Item = f64> + '_ {
        std::iter::once(self.hertz).chain(self.members.iter().flat_map(|m| m.0.iter().copied()))
    }

    /// The report names (`hertz`, `bending_1`, …), in the order of [`Components::values`].
    pub fn names() -> impl Iterator<Item = String> {
        std::iter::once("hertz".to_string()).chain((1..=2).flat_map(|i| {
            Term::ALL
                .into_iter()
                .map(move |t| format!("{}_{i}", t.name()))
        }))
    }

    /// (name, value) in report order.
    pub fn named(&self) -> impl Iterator<Item = (String, f64)> + '_ {
        Components::names().zip(self.values())
    }

    /// `f` of every value.
    pub fn map(&self, f: impl Fn(f64) -> f64) -> Components {
        Components {
            hertz: f(self.hertz),
            members: self.members.map(|m| m.map(&f)),
        }
    }

    /// Series stiffness of stiffnesses: 1/Σ(1/k).
    pub fn series(&self) -> f64 {
        1.0 / self.values().map(|k| 1.0 / k).sum::<f64>()
    }

    /// Add `o` value by value.
    pub fn add(&mut self, o: &Components) {
        self.hertz += o.hertz;
        for (m, om) in self.members.iter_mut().zip(&o.members) {
            for (v, ov) in m.0.iter_mut().zip(om.0) {
                *v += ov;
            }
        }
    }
}

/// A flat map in report order (`hertz`, `bending_1`, …), so a holder can
/// `#[serde(flatten)]` it between its own fields.
impl Serialize for Components {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(1 + 2 * Term::COUNT))?;
        for (name, v) in self.named() {
            map.serialize_entry(&name, &v)?;
        }
        map.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_values_in_report_order() {
        let c = Components {
            hertz: 1.0,
            members: [Terms([2.0, 3.0, 4.0, 5.0]), Terms([6.0, 7.0, 8.0, 9.0])],
        };
        let names: Vec<String> = Components::names().collect();
        assert_eq!(
            names,
            [
                "hertz",
                "bending_1",
                "shear_1",
                "axial_1",
                "foundation_1",
                "bending_2",
                "shear_2",
                "axial_2",
                "foundation_2"
            ]
        );
        assert_eq!(
            c.values().collect::<Vec<_>>(),
            (1..=9).map(f64::from).collect::<Vec<_>>()
        );
        assert_eq!(
            serde_json::to_string(&c).unwrap(),
            r#"{"hertz":1.0,"bending_1":2.0,"shear_1":3.0,"axial_1":4.0,"foundation_1":5.0,"bending_2":6.0,"shear_2":7.0,"axial_2":8.0,"foundation_2":9.0}"#
        );
        assert_eq!(c.members[1][Term::Axial], 8.0);
        // Series: 1/Σ(1/k); the tooth/body split of member 2 as compliances.
        let inv: f64 = (1..=9).map(|k| 1.0 / k as f64).sum();
        assert!((c.series() - 1.0 / inv).abs() < 1e-15);
        let tooth = 1e6 * (1.0 / 6.0 + 1.0 / 7.0 + 1.0 / 8.0);
        assert!((c.members[1].compliance_um_per_n(Span::Tooth) - tooth).abs() < 1e-6);
        assert!((c.members[1].compliance_um_per_n(Span::Body) - 1e6 / 9.0).abs() < 1e-6);
    }
}
