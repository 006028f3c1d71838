//! The ODE interface of the solver: a fixed-size system with optional
//! switching functions, modes and a per-step anchor (see the parent module).

/// Maximum number of switching functions a system can expose.
pub const MAX_EVENTS: usize = 4;

/// An ODE `y′ = f(t, y)` with a fixed-size state of `N` components.
pub trait OdeSystem<const N: usize> {
    /// Evaluate the right-hand side `dydt = f(t, y)`.
    fn rhs(&self, t: f64, y: &[f64; N], dydt: &mut [f64; N]);

    /// Number of switching functions (≤ [`MAX_EVENTS`]); 0 disables events.
    fn event_count(&self) -> usize {
        0
    }

    /// Evaluate the switching functions `g[0..event_count()]` at `(t, y)`.
    fn events(&self, _t: f64, _y: &[f64; N], _g: &mut [f64; MAX_EVENTS]) {}

    /// `true` when [`Self::rhs_in_mode`] freezes a part of the field that is
    /// discontinuous across a switching surface (the solver then recomputes
    /// the step-start derivative in the new mode after each crossing).
    const MODE_LOCKED: bool = false;

    /// The right-hand side with the discrete mode frozen for the current step:
    /// `mode[k]` is the sign of `g_k` on the side the step starts on (the side
    /// being entered right after a crossing), 0 when unknown (then decide from
    /// `y`). The solver evaluates every stage of a step with the mode of its
    /// start, so a field that *jumps* across `g_k = 0` (not just kinks) is
    /// smooth inside each step. Default: [`Self::rhs`].
    #[inline]
    fn rhs_in_mode(&self, t: f64, y: &[f64; N], _mode: &[f64; MAX_EVENTS], dydt: &mut [f64; N]) {
        self.rhs(t, y, dydt);
    }

    /// Work shared by the stages of one step from `t0` (for the gear
    /// equation: `sin ωt0, cos ωt0`), passed to [`Self::rhs_stage`]. Default: none.
    #[inline]
    fn step_anchor(&self, _t0: f64) -> [f64; 2] {
        [0.0; 2]
    }

    /// The right-hand side at the stage time `t = t0 + dt` of a step from
    /// `t0` with that step's [`Self::step_anchor`], in `mode` (`t` as the
    /// solver computes it, `dt` the stage's offset). Default:
    /// [`Self::rhs_in_mode`] at `t`.
    #[inline]
    fn rhs_stage(&self, _anchor: &[f64; 2], _dt: f64, t: f64, st: Stage<N>) {
        self.rhs_in_mode(t, st.y, st.mode, st.dydt);
    }
}

/// State, mode and output of one stage evaluation ([`OdeSystem::rhs_stage`]).
pub struct Stage<'a, const N: usize> {
    /// The stage state.
    pub y: &'a [f64; N],
    /// The mode of the step (see [`OdeSystem::rhs_in_mode`]).
    pub mode: &'a [f64; MAX_EVENTS],
    /// The derivative, written.
    pub dydt: &'a mut [f64; N],
}
