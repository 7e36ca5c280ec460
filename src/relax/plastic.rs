//! Plastic relaxation of the elastic cobasis toward the von Mises yield surface (paper
//! §3.4, §5.3; model spec §5).

use super::Relaxation;
use crate::blocks::in_blocks;
use crate::eos::HydroEos;
use crate::error::check_param;
use crate::model::{Model, SolidFluid};
use crate::real::{inverse_cube_root_of_normal, is_positive_normal};
use crate::shear::{PlaneFinger, QuadraticShear, ShearEnergy};
use crate::{Real, Result, StateError};
use nalgebra::SVector;

/// How fast the deviator relaxes to the yield surface (spec §5.2, §5.6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PlasticVariant<T> {
    /// The limit `tau_0 -> 0`: the deviator is scaled radially onto the yield surface
    /// (paper eq. (26)), then the stretches that produce it are found by Newton on
    /// (52)–(53). The state lands exactly on the yield surface.
    Instantaneous,
    /// The closed-form small-strain solution (25) over the step, exponent `n = 1`,
    /// `2 a mu r = 1`, relaxation time constant `tau_0` (s); then (52)–(53).
    ///
    /// What `tau_0` means in practice: the excess of `S:S` over the yield value decays
    /// with the time constant `tau_0/(2 xi^2)`, `xi^2 = 2/3 sigma_Y^2/mu^2`, which is
    /// about `5200 tau_0` for Wilkins' aluminium. The instantaneous limit therefore needs
    /// `tau_0` well below `dt/5000`, e.g. 1e-15 s for `dt` of a few ns (measured in
    /// `docs/validation.md`, Wilkins section).
    SmallStrain {
        /// Relaxation time constant `tau_0` (s).
        tau0: T,
    },
    /// Direct integration of (20) with the relaxation time (22),
    /// `1/tau = ((S:S - 2/3 sigma_Y^2)/mu^2)^n / tau_0`, `2 a mu r = 1`, for any `n > 0`.
    Ode {
        /// Relaxation time constant `tau_0` (s).
        tau0: T,
        /// Exponent `n` of (22).
        exponent: T,
    },
}

/// Plastic relaxation of the solid's cobasis, with the singular vectors held fixed and
/// only the singular values relaxed (the path (20) of the paper, after Godunov and
/// Romenskii). A state inside the yield surface is left untouched, bit for bit.
///
/// For the 1D cobasis `E = [[A1, A2, 0], [B1, B2, 0], [0, 0, C3]]` the singular value
/// decomposition is the closed-form SVD of the 2×2 block plus `lambda_3 = |C3|`. With the
/// eigenvalues `kappa_a = lambda_a^2` of `G = E E^T`, `x = det G` and the unimodular
/// `b_a = kappa_a / x^(1/3)`, the principal deviator of the paper's energy is
///
/// ```text
/// S_a = -mu r [ (b_a^2 - b_a) - 1/3 sum_c (b_c^2 - b_c) ],    r = rho_s/rho_s0,
/// ```
///
/// and the relaxation moves the `b_a` on `b_1 b_2 b_3 = 1` (so `det E`, the solid density,
/// is unchanged). The cobasis is rebuilt as `E_f = V diag(lambda_f) U^T` with
/// `lambda_af = (lambda_1 lambda_2 lambda_3)^(1/3) sqrt(b_af)`. The solid's phase energy
/// is frozen, so the shear energy released becomes hydrodynamic energy (plastic heating)
/// and the total energy is unchanged.
///
/// Applies wherever the solid has a yield strength and `alpha_s >= alpha_min` (residual
/// solid included by default, as the paper does). Put it before the pressure relaxation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlasticRelaxation<T> {
    variant: PlasticVariant<T>,
    alpha_min: T,
}

impl<T: Real> PlasticRelaxation<T> {
    /// The instantaneous projection onto the yield surface (which needs no parameter),
    /// acting in every cell with solid.
    pub fn instantaneous() -> Self {
        PlasticRelaxation {
            variant: PlasticVariant::Instantaneous,
            alpha_min: T::zero(),
        }
    }

    /// The instantaneous projection acting where `alpha_s >= alpha_min`, for a threshold
    /// the crate knows to lie in `[0, 1)` ([`PlasticRelaxation::skipping_below`] checks
    /// one given by a caller).
    pub(crate) fn instantaneous_from(alpha_min: T) -> Self {
        debug_assert!(alpha_min >= T::zero() && alpha_min < T::one());
        PlasticRelaxation {
            alpha_min,
            ..Self::instantaneous()
        }
    }

    /// The operator for `variant`, acting in every cell with solid.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `tau0` or `exponent` unless positive and
    /// finite.
    pub fn new(variant: PlasticVariant<T>) -> Result<Self> {
        match variant {
            PlasticVariant::Instantaneous => {}
            PlasticVariant::SmallStrain { tau0 } => {
                check_param("tau0", tau0, tau0 > T::zero(), "must be positive")?;
            }
            PlasticVariant::Ode { tau0, exponent } => {
                check_param("tau0", tau0, tau0 > T::zero(), "must be positive")?;
                check_param(
                    "exponent",
                    exponent,
                    exponent > T::zero(),
                    "must be positive",
                )?;
            }
        }
        Ok(PlasticRelaxation {
            variant,
            alpha_min: T::zero(),
        })
    }

    /// The same operator, skipping cells with `alpha_s < alpha_min`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming `alpha_min` unless in `[0, 1)`.
    pub fn skipping_below(self, alpha_min: T) -> Result<Self> {
        check_param(
            "alpha_min",
            alpha_min,
            alpha_min >= T::zero() && alpha_min < T::one(),
            "must lie in [0, 1)",
        )?;
        Ok(PlasticRelaxation { alpha_min, ..self })
    }

    /// The variant.
    pub fn variant(&self) -> PlasticVariant<T> {
        self.variant
    }
}

/// The closed-form SVD of a 2×2 matrix `[[a, b], [c, d]] = R(phi) diag(s1, s2) R(theta)`,
/// with `R(x) = [[cos x, -sin x], [sin x, cos x]]` and `s1 >= |s2|` (`s2 < 0` iff the
/// determinant is negative), held without angles.
///
/// Every 2×2 matrix is the sum of a scaled rotation and a scaled reflection,
///
/// ```text
/// [[a, b], [c, d]] = [[e, -h], [h, e]] + [[f, g], [g, -f]],
/// e = (a + d)/2,  f = (a - d)/2,  g = (c + b)/2,  h = (c - b)/2,
/// ```
///
/// with `[[e, -h], [h, e]] = q R(phi + theta)`, `q = hypot(e, h) = (s1 + s2)/2`, and
/// `[[f, g], [g, -f]] = r R(phi) diag(1, -1) R(theta)`, `r = hypot(f, g) = (s1 - s2)/2`.
/// So `R(phi) diag(s1', s2') R(theta)` for new values is the same sum with the rotation
/// scaled by `(s1' + s2')/(2q)` and the reflection by `(s1' - s2')/(2r)`
/// ([`Svd2::compose`]): no angle, sine or cosine is needed. Where `q` (or `r`) is zero
/// its angle is taken as zero, as `atan2(0, 0) = 0` would.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Svd2<T> {
    /// Singular values `(s1, s2)`.
    pub values: (T, T),
    /// The rotation part `(e, h)` and its norm `q`.
    rotation: (T, T, T),
    /// The reflection part `(f, g)` and its norm `r`.
    reflection: (T, T, T),
}

impl<T: Real> Svd2<T> {
    /// The decomposition of `[[a, b], [c, d]]`.
    pub fn new(a: T, b: T, c: T, d: T) -> Self {
        let half = T::lit(0.5);
        let (e, f, g, h) = (
            half * (a + d),
            half * (a - d),
            half * (c + b),
            half * (c - b),
        );
        let q = e.hypot(h);
        let r = f.hypot(g);
        Svd2 {
            values: (q + r, q - r),
            rotation: (e, h, q),
            reflection: (f, g, r),
        }
    }

    /// Left rotation angle `phi` (rad).
    pub fn phi(&self) -> T {
        let (a1, a2) = self.angles();
        T::lit(0.5) * (a2 + a1)
    }

    /// Right rotation angle `theta` (rad).
    pub fn theta(&self) -> T {
        let (a1, a2) = self.angles();
        T::lit(0.5) * (a2 - a1)
    }

    /// `(phi - theta, phi + theta)`.
    fn angles(&self) -> (T, T) {
        let ((e, h, _), (f, g, _)) = (self.rotation, self.reflection);
        (g.atan2(f), h.atan2(e))
    }

    /// `R(phi) diag(s1, s2) R(theta)` as `(a, b, c, d)`.
    pub fn compose(&self, s1: T, s2: T) -> (T, T, T, T) {
        let half = T::lit(0.5);
        // A part `(x, y)` of norm `n` rescaled to norm `|s|`; `(s, 0)` where it is zero.
        let scaled = |(x, y, n): (T, T, T), s: T| {
            if n > T::zero() {
                let k = s / n;
                (x * k, y * k)
            } else {
                (s, T::zero())
            }
        };
        let (e, h) = scaled(self.rotation, half * (s1 + s2));
        let (f, g) = scaled(self.reflection, half * (s1 - s2));
        (e + f, g - h, g + h, e - f)
    }
}

/// Principal deviator `S_a(b)` of the paper's energy for unimodular stretches `b`, with
/// `mu_r = mu rho_s/rho_s0`.
#[inline]
pub fn principal_deviator<T: Real>(b: [T; 3], mu_r: T) -> [T; 3] {
    let w = b.map(|x| x * x - x);
    let mean = (w[0] + w[1] + w[2]) / T::lit(3.0);
    w.map(|x| -mu_r * (x - mean))
}

/// Solves (52)–(53): the unimodular stretches `b` (with `b_1 b_2 b_3 = 1`) whose
/// principal deviator is `target`, by Newton on `(b_1, b_2)` with `b_3 = 1/(b_1 b_2)`,
/// from `start`, and if that fails from the unstrained `b = (1, 1, 1)`. Iterates with a
/// stretch `<= 1/2` are rejected by halving the step: `S_a` depends on `b_a` through
/// `b_a^2 - b_a`, which turns at `b_a = 1/2`, so the branch of the unstrained state is
/// `b_a > 1/2`. A strongly distorted start close to that turning point (where the
/// Jacobian nearly vanishes) can stall Newton although the target, on the yield surface,
/// lies close to `b = 1`; hence the second start.
pub fn stretches_for_deviator<T: Real>(
    target: [T; 3],
    mu_r: T,
    start: [T; 3],
) -> std::result::Result<[T; 3], StateError> {
    newton_stretches(target, mu_r, start).or_else(|_| newton_stretches(target, mu_r, [T::one(); 3]))
}

fn newton_stretches<T: Real>(
    target: [T; 3],
    mu_r: T,
    start: [T; 3],
) -> std::result::Result<[T; 3], StateError> {
    let half = T::lit(0.5);
    let third = T::lit(1.0 / 3.0);
    let two = T::lit(2.0);
    let (mut b1, mut b2) = (start[0], start[1]);
    for _ in 0..60 {
        let b3 = (b1 * b2).recip();
        let s = principal_deviator([b1, b2, b3], mu_r);
        let (f1, f2) = (s[0] - target[0], s[1] - target[1]);
        // S_a is a difference of terms of size mu r b^2: that is its rounding scale.
        let bmax = b1.max(b2).max(b3);
        if f1.abs().max(f2.abs()) <= T::lit(16.0) * T::epsilon() * mu_r * bmax * bmax {
            return Ok([b1, b2, b3]);
        }
        // dS_a/db_c = -mu r (2 b_c - 1)(delta_ac - 1/3), with db3/db1 = -b3/b1, db3/db2 = -b3/b2.
        let d = |bc: T| two * bc - T::one();
        let g3 = d(b3) * third * mu_r; // -mu r (2b3-1)(0 - 1/3)
        let j11 = -mu_r * d(b1) * (T::one() - third) + g3 * (-b3 / b1);
        let j12 = -mu_r * d(b2) * (-third) + g3 * (-b3 / b2);
        let j21 = -mu_r * d(b1) * (-third) + g3 * (-b3 / b1);
        let j22 = -mu_r * d(b2) * (T::one() - third) + g3 * (-b3 / b2);
        let det = j11 * j22 - j12 * j21;
        let (mut db1, mut db2) = ((j22 * f1 - j12 * f2) / det, (j11 * f2 - j21 * f1) / det);
        let mut accepted = false;
        for _ in 0..40 {
            let (n1, n2) = (b1 - db1, b2 - db2);
            if n1 > half
                && n2 > half
                && (n1 * n2).recip() > half
                && n1.is_finite()
                && n2.is_finite()
            {
                let converged =
                    (n1 - b1).abs().max((n2 - b2).abs()) <= T::lit(4.0) * T::epsilon() * bmax;
                b1 = n1;
                b2 = n2;
                if converged {
                    return Ok([b1, b2, (b1 * b2).recip()]);
                }
                accepted = true;
                break;
            }
            db1 *= half;
            db2 *= half;
        }
        if !accepted {
            break;
        }
    }
    Err(StateError::new(
        "plastic stretches",
        b1.to_f64_lossy(),
        "Newton on (52)-(53) did not converge",
    ))
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> Relaxation<T, SolidFluid<T, E, S>>
    for PlasticRelaxation<T>
{
    fn relax(
        &self,
        model: &SolidFluid<T, E, S>,
        s: &mut <SolidFluid<T, E, S> as Model<T>>::State,
        dt: T,
    ) -> std::result::Result<(), StateError> {
        let Some(sigma_y) = model.solid().yield_strength() else {
            return Ok(());
        };
        if !(s[5] >= self.alpha_min) || s[5] <= T::zero() {
            return Ok(());
        }
        let mu = model.solid().shear().shear_modulus();
        let svd = Svd2::new(s[6], s[8], s[7], s[9]);
        // Signed singular values (a reflected block has s2 < 0; C3 may be negative):
        // the relaxed ones keep the signs, spec §5.5.
        let lambda = [svd.values.0, svd.values.1, s[10]];
        let kappa = lambda.map(|l| l * l);
        let x = kappa[0] * kappa[1] * kappa[2];
        if !(x > T::zero()) {
            return Err(StateError::new(
                "det E",
                x.to_f64_lossy(),
                "must be positive",
            ));
        }
        let scale_b = x.inverse_cube_root();
        let b = kappa.map(|k| k * scale_b);
        let mu_r = mu * (s[0] / s[5]) / model.solid().reference_density();
        let dev = principal_deviator(b, mu_r);
        let norm2 = dev[0] * dev[0] + dev[1] * dev[1] + dev[2] * dev[2];
        let limit2 = T::lit(2.0 / 3.0) * sigma_y * sigma_y;
        if norm2 <= limit2 {
            return Ok(());
        }
        let b_final = match self.variant {
            PlasticVariant::Instantaneous => {
                let k = (limit2 / norm2).sqrt();
                stretches_for_deviator(dev.map(|v| v * k), mu_r, b)?
            }
            PlasticVariant::SmallStrain { tau0 } => {
                // (25): S_a(t) = S_a(0) sqrt((C0 - 1)/(C0 - exp(-2 xi^2 t/tau0))).
                let (q, xi2) = (norm2 / (mu * mu), limit2 / (mu * mu));
                let c0 = q / (q - xi2);
                let k = ((c0 - T::one()) / (c0 - (-T::lit(2.0) * xi2 * dt / tau0).exp())).sqrt();
                stretches_for_deviator(dev.map(|v| v * k), mu_r, b)?
            }
            PlasticVariant::Ode { tau0, exponent } => {
                integrate_relaxation(b, mu, mu_r, limit2, tau0, exponent, dt)
            }
        };
        let scale = (lambda[0] * lambda[1] * lambda[2]).abs().cube_root();
        let lf = [0, 1, 2].map(|a| lambda[a].signum() * scale * b_final[a].sqrt());
        let (a1, a2, b1, b2) = svd.compose(lf[0], lf[1]);
        s[6] = a1;
        s[8] = a2;
        s[7] = b1;
        s[9] = b2;
        s[10] = lf[2];
        Ok(())
    }

    /// The cells with solid in the operator's range first (a scalar test: the residual
    /// cells, most of an impact scene, are left at once as by `relax`), then among them
    /// the ones surely inside the yield surface by a vectorized test without the SVD, in
    /// blocks of cells; `relax` takes the rest. A cell inside the yield surface is left
    /// untouched by `relax`, so the bits are those of `relax` (`docs/performance.md`,
    /// change 42).
    #[inline(always)]
    fn relax_at(
        &self,
        model: &SolidFluid<T, E, S>,
        states: &mut [SVector<T, 13>],
        at: &[usize],
        dt: T,
    ) -> std::result::Result<(), (usize, StateError)> {
        let Some(sigma_y) = model.solid().yield_strength() else {
            return Ok(());
        };
        let solid: Vec<usize> = at
            .iter()
            .copied()
            .filter(|&i| states[i][5] >= self.alpha_min && states[i][5] > T::zero())
            .collect();
        let shear = model.solid().shear();
        let (mu, rho0) = (shear.shear_modulus(), shear.reference_density());
        let quadratic = QuadraticShear::of(mu, rho0);
        let yield_norm = (T::lit(2.0 / 3.0) * sigma_y * sigma_y).sqrt();
        in_blocks(
            &solid,
            states,
            #[inline(always)]
            |states, i| {
                let s = &states[i];
                [s[0], s[5], s[6], s[7], s[8], s[9], s[10]]
            },
            #[inline(always)]
            |inputs| ([], surely_elastic(inputs, &quadratic, yield_norm)),
            #[inline(always)]
            |states, i, outcome| match outcome {
                Some([]) => Ok(()),
                None => self.relax(model, &mut states[i], dt).map_err(|e| (i, e)),
            },
        )
    }

    /// Only the instantaneous projection onto the yield surface is independent of `dt`.
    fn independent_of_dt(&self) -> bool {
        matches!(self.variant, PlasticVariant::Instantaneous)
    }
}

/// Whether a cell with solid is surely inside the yield surface, without branches (for
/// [`in_blocks`]): `inputs` are `alpha_s rho_s, alpha_s, A1, B1, A2, B2, C3`; `quadratic`
/// is the paper's energy (13) with the solid's constants `mu`, `rho_s0`, whose deviator is
/// the principal deviator that `relax` tests; `yield_norm = sqrt(2/3) sigma_Y`.
///
/// `S:S` here comes without the SVD, from the closed form of the energy's plane
/// deviator: `G = E E^T` has the eigenvalues `lambda_a^2` of [`PlasticRelaxation`], so
/// `S = -mu r dev(Gbar^2 - Gbar)` has the principal values of `relax`. Near the yield
/// surface `Gbar` is within a few per cent of a rotation of `I`, and both this and the
/// SVD path compute `|S|/|mu r|` (a strain) to an absolute error of a few hundred
/// `eps M^2` at most, `M = 1 + |Gbar|` (entrywise sum); the test asks for a margin of
/// `1e-10 M^2 |mu r|` (about 4.5e5 `eps M^2` in strain) below `sqrt(2/3) sigma_Y`, so a
/// cell it passes is one `relax` leaves. `relax` compares `(mu r)^2 S:S`, so the sign
/// of `mu r` (negative for a negative mass) does not matter in either. A non-finite
/// value or a `det G` that is not a positive normal number fails the test.
#[inline(always)]
fn surely_elastic<T: Real>(
    [mass, alpha, a1, b1, a2, b2, c3]: [T; 7],
    quadratic: &QuadraticShear<T>,
    yield_norm: T,
) -> bool {
    let g = PlaneFinger::of_cobasis(a1, a2, b1, b2, c3);
    let k = inverse_cube_root_of_normal(g.det());
    let rho = mass / alpha;
    let (_, s) = quadratic.plane_closed_form(rho, &g, k);
    let stress =
        (s.s11 * s.s11 + s.s22 * s.s22 + s.s33 * s.s33 + T::lit(2.0) * s.s12 * s.s12).sqrt();
    let (g11, g12, g22, g33) = g.entries();
    let size = T::one() + (g11.abs() + g12.abs() + g22.abs() + g33.abs()) * k;
    let mu_r = (quadratic.mu_over_rho0() * rho).abs();
    let margin = T::lit(1e-10) * size * size * mu_r;
    is_positive_normal(g.det()) & (stress + margin <= yield_norm)
}

/// Integrates `db_a/dt = (2a/tau) b_a S_a(b)`, `2 a mu r = 1`,
/// `1/tau = ((S:S - limit2)/mu^2)^n / tau0`, over `dt` with the exponential update
/// `b_a <- b_a exp(h S_a/(mu r tau))` (exact for frozen `S`, keeps `b_1 b_2 b_3 = 1`
/// since `sum_a S_a = 0`), with `S` and `tau` taken at the half step (an exponential
/// midpoint rule, second order, positive for any step). Sub-steps are limited so that
/// the excess of `S:S` over the yield value changes by about 10% per sub-step; a sub-step
/// that would still cross the yield surface is shortened to land on it (a safeguard: the
/// 10% rule normally prevents it). The number of sub-steps grows like the log of the
/// excess's decay over `dt`, so stiff cases (`tau_0 << dt`) cost more: the instantaneous
/// variant is the cheap limit.
fn integrate_relaxation<T: Real>(
    mut b: [T; 3],
    mu: T,
    mu_r: T,
    limit2: T,
    tau0: T,
    n: T,
    dt: T,
) -> [T; 3] {
    let mut t = T::zero();
    let rate_of = |b: [T; 3]| {
        let s = principal_deviator(b, mu_r);
        let excess = s[0] * s[0] + s[1] * s[1] + s[2] * s[2] - limit2;
        let rate = if excess > T::zero() {
            (excess / (mu * mu)).powf(n) / tau0
        } else {
            T::zero()
        };
        (s, rate)
    };
    // Exponential midpoint rule: the rate and deviator of the half step drive the full
    // step (second order; each stage keeps b_1 b_2 b_3 = 1 exactly).
    let step = |b: [T; 3], h: T| {
        let (s0, r0) = rate_of(b);
        let half = [0, 1, 2].map(|a| b[a] * (T::lit(0.5) * h * r0 * s0[a] / mu_r).exp());
        let (sh, rh) = rate_of(half);
        [0, 1, 2].map(|a| b[a] * (h * rh * sh[a] / mu_r).exp())
    };
    let norm2 = |b: [T; 3]| {
        let s = principal_deviator(b, mu_r);
        s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
    };
    for _ in 0..100_000 {
        let s2 = norm2(b);
        let excess = s2 - limit2;
        // On the yield surface to round-off: the rate vanishes there.
        if !(excess > T::lit(1e-12) * limit2) || t >= dt {
            break;
        }
        let rate = (excess / (mu * mu)).powf(n) / tau0;
        // At small strain d(S:S)/dt = -2 rate S:S: limit the step so that the excess
        // changes by about 10% at most.
        let h_max = T::lit(0.1) * excess / (T::lit(2.0) * s2 * rate);
        let mut h = h_max.min(dt - t);
        let mut next = step(b, h);
        if norm2(next) < limit2 {
            // Land on the yield surface by bisection on the sub-step.
            let (mut lo, mut hi) = (T::zero(), h);
            for _ in 0..60 {
                let mid = T::lit(0.5) * (lo + hi);
                if norm2(step(b, mid)) < limit2 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            h = lo;
            next = step(b, h);
        }
        b = next;
        t += h;
    }
    b
}
