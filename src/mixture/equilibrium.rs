//! Stiff pressure relaxation (paper §5.4, eqs. (54)–(56)).
//!
//! With the cobasis, the partial densities `m_k = alpha_k rho_k`, the momentum and the
//! total energy frozen, and an infinite relaxation rate, each phase follows
//! `de_k + p_I dv_k = 0`. Taking the interfacial pressure equal to the final pressure,
//! `p_I = p_f` (so that the mixture energy is conserved, `sum m_k (e_k^f - e_k^i) =
//! -p_f sum (alpha_k^f - alpha_k^i) = 0`), each phase's final specific volume is a known
//! function `v_k^f(p_f)` ([`HydroEos::relaxed_expansion`], eq. (55)), and saturation closes
//! the problem:
//!
//! ```text
//! sum_k m_k v_k^f(p_f) = 1,  i.e. for stiffened gases
//! sum_k (alpha_k^i/gamma_k) (p_k^i - p_f)/(p_f + p_inf,k) = 0           (56)
//! ```
//!
//! **Existence, uniqueness and bracket.** For admissible phases (`p_k^i > -p_inf,k`) each
//! `v_k^f` is strictly decreasing in `p_f` and tends to `+inf` at the phase's pressure
//! floor. At `p_f = min_k p_k^i` every phase expands (or stays), at `p_f = max_k p_k^i`
//! every phase is compressed (or stays), so the root is unique and lies in
//! `(max(min_k p_k^i, max_k floor_k), max_k p_k^i]`. Note that `min_k p_k^i` alone is not
//! a safe left end: a solid in tension (`p_s < 0`) next to an ideal gas puts the gas's
//! pole `p = 0` inside `[min p, max p]`.

use super::Phase;
use crate::eos::{HydroEos, StiffenedGas};
use crate::roots::{Bracket, Evaluation, Tolerance, safeguarded_newton};
use crate::{Real, Result, StateError};

/// The relaxed state of a mixture cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Equilibrium<T, const N: usize> {
    /// The common pressure `p_f` (Pa).
    pub pressure: T,
    /// Relaxed volume fractions `alpha_k^f`, summing to 1 (renormalised to round-off).
    pub alpha: [T; N],
    /// Relaxed phase densities `rho_k^f = alpha_k^i rho_k^i / alpha_k^f` (kg m⁻³), so each
    /// phase's mass is unchanged.
    pub density: [T; N],
    /// Newton iterations used (0 for the closed form).
    pub iterations: usize,
}

/// Stiff pressure equilibrium of `N` phases by Newton's method safeguarded by bisection
/// on the bracket of the module doc. `pressures` are the phases' pressures before
/// relaxation (for a solid, computed from its hydrodynamic energy `e_s - e^e_s`).
///
/// Stops when the saturation defect `sum_k m_k v_k^f - 1` is below its own rounding
/// error, `8 eps (|sum_k alpha_k - 1| + sum_k |alpha_k (v_k^f/v_k^i - 1)|)`, or the Newton
/// step can no longer change `p`.
///
/// # Errors
/// [`StateError`] for a volume fraction outside `(0, 1]`, volume fractions not summing to
/// 1 (to `4 N eps`), a non-positive density or an inadmissible pressure;
/// [`Error::NoConvergence`](crate::Error::NoConvergence) after 100 iterations (residual:
/// the saturation defect); [`StateError`] if the root is closer to a phase's pressure
/// floor than one ulp of the pressure (not representable).
pub fn equilibrate<T: Real, E: HydroEos<T>, const N: usize>(
    phases: &[Phase<T, E>; N],
    pressures: &[T; N],
) -> Result<Equilibrium<T, N>> {
    validate(phases, pressures)?;
    let mut p_min = T::infinity();
    let mut p_max = -T::infinity();
    let mut floor = -T::infinity();
    for (ph, &p) in phases.iter().zip(pressures) {
        p_min = p_min.min(p);
        p_max = p_max.max(p);
        floor = floor.max(ph.eos.pressure_floor(ph.density));
    }
    if p_max == p_min {
        return finish(phases, pressures, p_max, 0);
    }
    // Saturation defect g(p) = sum_k alpha_k v_k^f(p)/v_k^i - 1, its derivative, and a
    // bound on its rounding. Each term is computed to a few eps relative, even next to
    // its pole: there p - floor_k is a difference of nearly equal numbers, which is exact.
    let eps = T::epsilon();
    let eight = T::lit(8.0);
    // Written as sum_k alpha_k x_k + (sum_k alpha_k - 1) with the expansions
    // x_k = v_k^f/v_k^i - 1, so that no term is a difference of numbers near 1.
    let excess = phases.iter().fold(-T::one(), |acc, ph| acc + ph.alpha);
    let saturation = |p: T| {
        let (mut g, mut dg, mut magnitude) = (excess, T::zero(), excess.abs());
        for (ph, &pi) in phases.iter().zip(pressures) {
            let (x, dx) = ph.eos.relaxed_expansion(ph.density, pi, p);
            g += ph.alpha * x;
            dg += ph.alpha * dx;
            magnitude += (ph.alpha * x).abs();
        }
        let noise = eight * eps * magnitude;
        Evaluation {
            value: g,
            slope: dg,
            noise,
        }
    };
    // g is convex and decreasing for stiffened gases (each term is a + b/(p + p_inf)), so
    // Newton from the left end converges monotonically; from the right it would overshoot.
    // At a pole (lo = floor) the iteration bisects until g is finite.
    let lo = p_min.max(floor);
    let (p, iterations) = safeguarded_newton(
        "pressure equilibrium (Newton)",
        saturation,
        Bracket {
            lo,
            hi: p_max,
            increasing: false,
        },
        lo,
        // Stop once a step cannot change p (half an ulp), or the bracket is two adjacent
        // floats. A coarser step test would stop too early next to a pole, where Newton
        // doubles its distance to the pole each step in steps of a few ulps.
        Tolerance {
            step_rel: T::lit(0.5) * eps,
            bracket_rel: T::lit(2.0) * eps,
            max_iterations: 100,
        },
    )?;
    finish(phases, pressures, p, iterations)
}

/// Stiff pressure equilibrium of two stiffened gases in closed form.
///
/// Multiplying (56) by `(p + p_inf,1)(p + p_inf,2)` gives, with `a_k = alpha_k/gamma_k`,
///
/// ```text
/// A p^2 + B p + C = 0,   A = a_1 + a_2,
/// B = -[a_1 (p_1 - p_inf,2) + a_2 (p_2 - p_inf,1)],   C = -(a_1 p_1 p_inf,2 + a_2 p_2 p_inf,1).
/// ```
///
/// **The physical root is the larger one.** Let `f` be the left side of (56) and
/// `q(p) = A p^2 + B p + C`; then `q(p) = -(p + p_inf,1)(p + p_inf,2) f(p)`. Label the
/// phases so that `p_inf,2 <= p_inf,1`. At the highest pole, `p = -p_inf,2`,
/// `q(-p_inf,2) = -a_2 (p_2 + p_inf,2)(p_inf,1 - p_inf,2) <= 0` because phase 2 is
/// admissible. Since `A > 0`, `q` is negative between its roots, so the smaller root is
/// `<= -p_inf,2`: there the state of phase 2 is not admissible. The larger root is
/// therefore the only admissible one, and it is the unique root of (56) of the module
/// doc. (If `p_inf,1 = p_inf,2` the smaller root is exactly the common pole.)
///
/// **Evaluation.** The equation is solved for `x = p + min_k p_inf,k`, the distance to the
/// binding pole: (56) keeps its form with `p_k -> p_k + min p_inf` and
/// `p_inf,k -> p_inf,k - min p_inf` (a translation, so the proof holds unchanged), and a
/// root next to the pole, a phase near its tension limit, keeps its relative accuracy.
/// The roots are `t/A` and `C/t` with `t = -(B + sign(B) sqrt(B^2 - 4AC))/2`, which avoids
/// the cancellation of the textbook formula. The root is then polished by one Newton step
/// on (56) itself: the quadratic is ill-conditioned where its spurious root comes close,
/// (56) is not (the property tests found roots 90 ulps off without the step).
///
/// # Errors
/// As [`equilibrate`], except that there is no iteration to fail.
pub fn equilibrate_two_stiffened_gases<T: Real>(
    phases: &[Phase<T, StiffenedGas<T>>; 2],
    pressures: &[T; 2],
) -> Result<Equilibrium<T, 2>> {
    validate(phases, pressures)?;
    let (p, disc, real) = closed_form_root(phases, pressures);
    if !real {
        return Err(StateError::new(
            "pressure-equilibrium discriminant",
            disc.to_f64_lossy(),
            "negative: the phase pressures are not admissible",
        )
        .into());
    }
    finish(phases, pressures, p, 0)
}

/// The arithmetic of [`equilibrate_two_stiffened_gases`] without branches, for the
/// batched relaxations: its equilibrium, and whether it succeeds (where it does not, the
/// equilibrium is meaningless and the function itself names the failure).
#[inline(always)]
pub(crate) fn equilibrate_two_stiffened_gases_test<T: Real>(
    phases: &[Phase<T, StiffenedGas<T>>; 2],
    pressures: &[T; 2],
) -> (Equilibrium<T, 2>, bool) {
    let valid = validity_test(phases, pressures);
    let (p, _, real) = closed_form_root(phases, pressures);
    let admissible = admissible_at(phases, p);
    let (alpha, density) = relaxed_fractions(phases, pressures, p);
    let eq = Equilibrium {
        pressure: p,
        alpha,
        density,
        iterations: 0,
    };
    (eq, valid & real & admissible)
}

/// The root of (56) for two stiffened gases by the closed form of
/// [`equilibrate_two_stiffened_gases`], the discriminant, and whether the discriminant
/// is non-negative to round-off (else the root is meaningless). Without branches.
#[inline(always)]
fn closed_form_root<T: Real>(
    phases: &[Phase<T, StiffenedGas<T>>; 2],
    pressures: &[T; 2],
) -> (T, T, bool) {
    let [s, g] = phases;
    // Shift by the smaller p_inf: x = p + shift is the distance to the binding pole, so a
    // root near it (a phase close to its tension limit) is not lost to cancellation.
    let shift = s.eos.p_inf().min(g.eos.p_inf());
    let (pis, pig) = (s.eos.p_inf() - shift, g.eos.p_inf() - shift);
    let (ps, pg) = (pressures[0] + shift, pressures[1] + shift);
    let (as_, ag) = (s.alpha / s.eos.gamma(), g.alpha / g.eos.gamma());
    let a = as_ + ag;
    let b = -(as_ * (ps - pig) + ag * (pg - pis));
    let c = -(as_ * ps * pig + ag * pg * pis);
    let disc = b * b - T::lit(4.0) * a * c;
    // The discriminant is non-negative in exact arithmetic (q <= 0 at a pole, A > 0);
    // allow only round-off below zero.
    let real = disc >= -T::lit(16.0) * T::epsilon() * b * b;
    let root = disc.max(T::zero()).sqrt();
    let t = -T::lit(0.5) * (b + b.signum() * root);
    let x = if t == T::zero() {
        T::zero()
    } else {
        (t / a).max(c / t)
    };
    // One Newton step on (56) itself, f(p) = sum a_k (p_k - p)/(p + p_inf,k), in the
    // original variables: the quadratic's root loses accuracy where its spurious root is
    // close, and the shift rounds the other phase's p_k - p to an ulp of the shift; (56)
    // in p has neither problem (p + p_inf,k is exact next to the pole).
    // The step also takes up the rounding of the inputs' sum_k alpha_k - 1 (<= 8 eps), so
    // that both methods solve the same saturation equation sum_k alpha_k v_k^f/v_k^i = 1.
    let p = x - shift;
    let excess = s.alpha + g.alpha - T::one();
    let (f, df) = [
        (as_, pressures[0], s.eos.p_inf()),
        (ag, pressures[1], g.eos.p_inf()),
    ]
    .iter()
    .fold((excess, T::zero()), |(f, df), &(ak, pk, pik)| {
        let q = p + pik;
        (f + ak * (pk - p) / q, df - ak * (pk + pik) / (q * q))
    });
    let polished = p - f / df;
    let admissible = |q: T| (q + s.eos.p_inf() > T::zero()) & (q + g.eos.p_inf() > T::zero());
    let p = if polished.is_finite() & admissible(polished) {
        polished
    } else {
        p
    };
    (p, disc, real)
}

/// Relaxed volume fractions and densities at pressure `p`, renormalised to sum to 1.
///
/// Fails if `p` is not admissible in every phase: the root can lie closer to a phase's
/// pressure floor than one ulp of `p` (a phase at its tension limit that must expand by a
/// huge factor), and then no floating-point pressure represents it.
fn finish<T: Real, E: HydroEos<T>, const N: usize>(
    phases: &[Phase<T, E>; N],
    pressures: &[T; N],
    p: T,
    iterations: usize,
) -> Result<Equilibrium<T, N>> {
    if !admissible_at(phases, p) {
        let k = phases
            .iter()
            .position(|ph| !ph.eos.is_admissible(ph.density, p))
            .unwrap_or_default();
        return Err(StateError::new(
            format!("equilibrium pressure (phase {k})"),
            p.to_f64_lossy(),
            "the root lies within an ulp of this phase's pressure floor: not representable",
        )
        .into());
    }
    let (alpha, density) = relaxed_fractions(phases, pressures, p);
    Ok(Equilibrium {
        pressure: p,
        alpha,
        density,
        iterations,
    })
}

/// Whether `p` is admissible in every phase (the test of [`finish`]).
#[inline(always)]
fn admissible_at<T: Real, E: HydroEos<T>, const N: usize>(phases: &[Phase<T, E>; N], p: T) -> bool {
    phases
        .iter()
        .fold(true, |ok, ph| ok & ph.eos.is_admissible(ph.density, p))
}

/// The arithmetic of [`finish`]: the relaxed volume fractions, renormalised, and
/// densities at pressure `p`.
#[inline(always)]
fn relaxed_fractions<T: Real, E: HydroEos<T>, const N: usize>(
    phases: &[Phase<T, E>; N],
    pressures: &[T; N],
    p: T,
) -> ([T; N], [T; N]) {
    let mut alpha = [T::zero(); N];
    let mut sum = T::zero();
    for (k, (ph, &pi)) in phases.iter().zip(pressures).enumerate() {
        let (x, _) = ph.eos.relaxed_expansion(ph.density, pi, p);
        alpha[k] = ph.alpha + ph.alpha * x;
        sum += alpha[k];
    }
    let mut density = [T::zero(); N];
    for k in 0..N {
        let mass = phases[k].alpha * phases[k].density;
        alpha[k] /= sum;
        density[k] = mass / alpha[k];
    }
    (alpha, density)
}

/// The one-pass test of [`validate`]: whether the phases pass all of its checks
/// (`is_admissible` includes the finite density and pressure).
#[inline(always)]
fn validity_test<T: Real, E: HydroEos<T>>(phases: &[Phase<T, E>], pressures: &[T]) -> bool {
    let mut sum = T::zero();
    let mut admissible = true;
    for (ph, &p) in phases.iter().zip(pressures) {
        admissible &=
            (ph.alpha > T::zero()) & (ph.alpha <= T::one()) & ph.eos.is_admissible(ph.density, p);
        sum += ph.alpha;
    }
    admissible & ((sum - T::one()).abs() <= volume_fraction_tolerance(phases.len()))
}

/// How far from 1 the volume fractions of `n` phases may sum: `4 n eps`.
#[inline(always)]
fn volume_fraction_tolerance<T: Real>(n: usize) -> T {
    T::lit(4.0 * n as f64) * T::epsilon()
}

fn validate<T: Real, E: HydroEos<T>>(phases: &[Phase<T, E>], pressures: &[T]) -> Result<()> {
    // The one-pass test first; only a cell that fails it goes through the named checks
    // below.
    if validity_test(phases, pressures) {
        return Ok(());
    }
    let tolerance = volume_fraction_tolerance(phases.len());
    let mut sum = T::zero();
    for (k, (ph, &p)) in phases.iter().zip(pressures).enumerate() {
        if !(ph.alpha.is_finite() && ph.alpha > T::zero() && ph.alpha <= T::one()) {
            return Err(StateError::new(
                format!("volume fraction of phase {k}"),
                ph.alpha.to_f64_lossy(),
                "must lie in (0, 1]",
            )
            .into());
        }
        if !(ph.density.is_finite() && ph.density > T::zero()) {
            return Err(StateError::new(
                format!("density of phase {k}"),
                ph.density.to_f64_lossy(),
                "must be positive and finite",
            )
            .into());
        }
        if !ph.eos.is_admissible(ph.density, p) {
            return Err(StateError::new(
                format!("pressure of phase {k}"),
                p.to_f64_lossy(),
                "must be finite and above the EOS pressure floor (p + p_inf > 0)",
            )
            .into());
        }
        sum += ph.alpha;
    }
    if (sum - T::one()).abs() > tolerance {
        return Err(StateError::new(
            "sum of volume fractions",
            sum.to_f64_lossy(),
            "must equal 1",
        )
        .into());
    }
    Ok(())
}
