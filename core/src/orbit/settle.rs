//! A transient run of the gear equation to a starting guess for Newton.

use std::sync::atomic::AtomicBool;

use crate::dimensionless::DimensionlessParams;
use crate::equation::GearOde;
use crate::orbit::shooting::ShootingError;
use crate::solver::{Dopri5, SolverOptions, StepControl};

/// The state after `periods` mesh periods (at least five decay times) from
/// the loaded static equilibrium, at phase 0.
pub fn settle(
    p: &DimensionlessParams,
    periods: usize,
    cancel: Option<&AtomicBool>,
) -> Result<[f64; 2], ShootingError> {
    p.validate()?;
    let period = p.period();
    let decay = if p.zeta > 0.0 {
        (5.0 / (p.zeta * p.c * period)).ceil().min(1e5) as usize
    } else {
        0
    };
    let n = periods.max(decay);
    let y0 = [p.backlash + p.fn_ / p.c, 0.0];
    let mut s = Dopri5::new(GearOde { p: *p }, 0.0, y0, SolverOptions::default())?;
    let mut ctl = StepControl {
        cancel,
        progress: None,
    };
    s.advance_to(n as f64 * period, None, |_, _| {}, &mut ctl)?;
    Ok(*s.y())
}
