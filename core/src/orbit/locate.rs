//! The Illinois variant of regula falsi (Dowell & Jarratt 1971) on a step
//! length, where every trial is a converged point (of a branch or a curve)
//! and the test function is evaluated there: the location of special points
//! along one-parameter branches and of codimension-two points along curves.

/// A bracket `[a, b]` of step lengths with the test function `fa`, `fb`
/// (opposite signs) and the points `sa`, `sb` there.
pub(crate) struct Bracket<T> {
    pub(crate) a: f64,
    pub(crate) fa: f64,
    pub(crate) sa: T,
    pub(crate) b: f64,
    pub(crate) fb: f64,
    pub(crate) sb: T,
}

impl<T> Bracket<T> {
    /// The end with the smaller |test|.
    pub(crate) fn best(self) -> T {
        if self.fa.abs() < self.fb.abs() {
            self.sa
        } else {
            self.sb
        }
    }
}

/// Shrink `br` by Illinois steps until `done` (at most 60): `eval(c)` is the
/// point at step length `c` and its test value.
pub(crate) fn illinois<T, E>(
    mut br: Bracket<T>,
    mut eval: impl FnMut(f64) -> Result<(T, f64), E>,
    done: impl Fn(&Bracket<T>) -> bool,
) -> Result<Bracket<T>, E> {
    let mut side = 0i8;
    for _ in 0..60 {
        if done(&br) {
            break;
        }
        let (a, b, fa, fb) = (br.a, br.b, br.fa, br.fb);
        let mut c = (a * fb - b * fa) / (fb - fa);
        if !(c > a && c < b) {
            c = 0.5 * (a + b);
        }
        let (sc, fc) = eval(c)?;
        if fc.signum() == br.fb.signum() {
            (br.b, br.fb, br.sb) = (c, fc, sc);
            if side == 1 {
                br.fa *= 0.5;
            }
            side = 1;
        } else {
            (br.a, br.fa, br.sa) = (c, fc, sc);
            if side == -1 {
                br.fb *= 0.5;
            }
            side = -1;
        }
    }
    Ok(br)
}
