//! Why one step of a continuation or a curve tracer failed: the corrector's
//! Newton iteration (try a shorter step), the family refusing the parameter,
//! or a cancel. Shared by `orbit::continuation` and `orbit::curves`.

use crate::orbit::family::FamilyError;
use crate::orbit::shooting::ShootingError;

/// Why one step failed.
#[derive(Debug)]
pub(crate) enum StepFailure {
    /// Newton did not converge (try a shorter step).
    Newton(String),
    /// The family refused λ.
    Family(FamilyError),
    /// Cancelled.
    Cancelled,
}

impl From<ShootingError> for StepFailure {
    fn from(e: ShootingError) -> Self {
        match e {
            ShootingError::Solver(crate::solver::SolverError::Cancelled { .. }) => {
                StepFailure::Cancelled
            }
            e => StepFailure::Newton(e.to_string()),
        }
    }
}
