//! The continuation's view model: chart-ready copies of continued branches
//! (the bifurcation view's overlay).
//!
//! Conventions: a branch of period `p` gives `p` strands in the (λ, x)
//! plane — the x of each of its `p` stroboscopic points, in continuation
//! order — cut into runs of one stability; two neighbouring runs share their
//! boundary point, so a strand is drawn unbroken.

use gearscope::orbit::{Continuation, SpecialKind};

/// One run of a strand: consecutive (λ, x) points of one stability.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Stable (solid) or unstable (dotted).
    pub stable: bool,
    /// Period of the branch.
    pub period: usize,
    /// (λ, x) in continuation order.
    pub points: Vec<(f64, f64)>,
}

/// A special point of a branch, where the overlay marks it.
#[derive(Debug, Clone, PartialEq)]
pub struct Special {
    /// LP, PD, NS or GR.
    pub kind: SpecialKind,
    /// Parameter value λ.
    pub value: f64,
    /// x of the orbit at phase 0.
    pub x: f64,
    /// Period of the branch.
    pub period: usize,
}

/// Continued branches, ready to draw over the brute-force diagram.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct BranchesView {
    /// The runs of every branch.
    pub runs: Vec<Run>,
    /// Special points, by increasing λ.
    pub special: Vec<Special>,
    /// Number of branches.
    pub branches: usize,
    /// Number of computed orbits.
    pub points: usize,
    /// Why each branch ended, in branch order.
    pub ends: Vec<String>,
}

impl BranchesView {
    /// Chart-ready copy of a continuation (finished or cancelled part-way).
    pub fn from_continuation(c: &Continuation) -> Self {
        let mut out = BranchesView::default();
        for b in &c.branches {
            out.branches += 1;
            out.points += b.points.len();
            out.ends.push(format!("period {}: {}", b.period, b.end));
            let strands = b
                .points
                .iter()
                .map(|p| p.poincare_x.len())
                .min()
                .unwrap_or(0);
            for i in 0..strands {
                let mut run: Option<Run> = None;
                for p in &b.points {
                    let xy = (p.value, p.poincare_x[i]);
                    if !(xy.0.is_finite() && xy.1.is_finite()) {
                        continue;
                    }
                    match &mut run {
                        Some(r) if r.stable == p.stable => r.points.push(xy),
                        Some(r) => {
                            // The boundary point joins both runs: no gap.
                            let mut next = vec![*r.points.last().unwrap_or(&xy), xy];
                            next.dedup();
                            let done = std::mem::replace(
                                r,
                                Run {
                                    stable: p.stable,
                                    period: b.period,
                                    points: next,
                                },
                            );
                            out.runs.push(done);
                        }
                        None => {
                            run = Some(Run {
                                stable: p.stable,
                                period: b.period,
                                points: vec![xy],
                            })
                        }
                    }
                }
                out.runs.extend(run);
            }
        }
        out.special = c
            .special
            .iter()
            .filter(|s| s.value.is_finite() && s.y[0].is_finite())
            .map(|s| Special {
                kind: s.kind,
                value: s.value,
                x: s.y[0],
                period: s.period,
            })
            .collect();
        out.sort_special();
        out
    }

    /// Add the branches of `other` (the continuation on the other side).
    pub fn extend(&mut self, other: &BranchesView) {
        self.runs.extend(other.runs.iter().cloned());
        self.special.extend(other.special.iter().cloned());
        self.branches += other.branches;
        self.points += other.points;
        self.ends.extend(other.ends.iter().cloned());
        self.sort_special();
    }

    fn sort_special(&mut self) {
        self.special.sort_by(|a, b| a.value.total_cmp(&b.value));
    }

    /// Every (λ, x) point of every run.
    pub fn xy(&self) -> impl Iterator<Item = &(f64, f64)> {
        self.runs.iter().flat_map(|r| r.points.iter())
    }
}

/// The one-character mark of special point `i` (0-based) on the plot and in
/// the list: 1–9, then a–z, then `*`.
pub fn mark(i: usize) -> char {
    match i {
        0..=8 => char::from(b'1' + i as u8),
        9..=34 => char::from(b'a' + (i - 9) as u8),
        _ => '*',
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use gearscope::analysis::ImpactClass;
    use gearscope::orbit::{Branch, BranchPoint, ContinuationSettings, SpecialPoint};

    fn point(value: f64, x: &[f64], stable: bool) -> BranchPoint {
        BranchPoint {
            value,
            y: [x[0], 0.0],
            multipliers: [[0.5, 0.0], [0.1, 0.0]],
            exponents: [-0.1, -0.3],
            stable,
            impact: ImpactClass::None,
            crossings: [0, 0],
            x_range: [0.9, 1.2],
            poincare_x: x.to_vec(),
            label: None,
            monodromy: [[0.5, 0.0], [0.0, 0.1]],
            turning: Vec::new(),
        }
    }

    /// A hand-made continuation in `operating.error_amplitude` over
    /// [0.02, 0.28]: a period-1 branch stable up to a PD at 0.1 and unstable
    /// beyond, and the period-2 branch born there (stable), with a grazing.
    pub(crate) fn fixed_continuation() -> Continuation {
        let p1: Vec<BranchPoint> = (0..=26)
            .map(|i| {
                let v = 0.02 + 0.01 * i as f64;
                point(v, &[1.0 + v], v <= 0.1 + 1e-12)
            })
            .collect();
        let p2: Vec<BranchPoint> = (0..=18)
            .map(|i| {
                let v = 0.1 + 0.01 * i as f64;
                let d = (v - 0.1).sqrt() * 0.6;
                point(v, &[1.1 + d, 1.1 - d], true)
            })
            .collect();
        let branch = |index, period, parent, points| Branch {
            index,
            period,
            parent,
            origin: parent.map(|_| 0.1),
            points,
            end: "reached the end of the range [0.02, 0.28]".into(),
        };
        let special = |kind, branch, period, value: f64, x| SpecialPoint {
            kind,
            branch,
            period,
            value,
            y: [x, 0.0],
            multipliers: [[-1.0, 0.0], [0.1, 0.0]],
            bracket: 1e-9,
        };
        Continuation {
            key: "operating.error_amplitude".into(),
            settings: ContinuationSettings::default(),
            branches: vec![branch(0, 1, None, p1), branch(1, 2, Some(0), p2)],
            special: vec![
                special(SpecialKind::PeriodDoubling, 0, 1, 0.1, 1.1),
                special(SpecialKind::Grazing, 1, 2, 0.2, 1.29),
            ],
            solver_steps: 1234,
            start_period: 1,
            note: None,
        }
    }

    #[test]
    fn strands_are_cut_by_stability_without_gaps() {
        let v = BranchesView::from_continuation(&fixed_continuation());
        assert_eq!((v.branches, v.points), (2, 27 + 19));
        // period 1: a stable and an unstable run; period 2: two stable strands
        let p1: Vec<&Run> = v.runs.iter().filter(|r| r.period == 1).collect();
        assert_eq!(p1.len(), 2);
        assert!(p1[0].stable && !p1[1].stable);
        assert_eq!(p1[0].points.last(), p1[1].points.first(), "shared boundary");
        assert_eq!(p1[0].points.len() + p1[1].points.len(), 27 + 1);
        let p2: Vec<&Run> = v.runs.iter().filter(|r| r.period == 2).collect();
        assert_eq!(p2.len(), 2);
        assert!(p2.iter().all(|r| r.stable && r.points.len() == 19));
        // special points sorted by λ, x at phase 0
        let kinds: Vec<&str> = v.special.iter().map(|s| s.kind.label()).collect();
        assert_eq!(kinds, ["PD", "GR"]);
        assert_eq!(v.special[1].x, 1.29);
        let mut both = v.clone();
        both.extend(&v);
        assert_eq!(both.branches, 4);
        assert_eq!(both.special.len(), 4);
        assert!(both.special.windows(2).all(|w| w[0].value <= w[1].value));
    }

    #[test]
    fn marks_number_then_letter_then_star() {
        assert_eq!(
            (mark(0), mark(8), mark(9), mark(34), mark(35)),
            ('1', '9', 'a', 'z', '*')
        );
    }
}
