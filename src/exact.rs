//! Exact solutions used as independent truth by the tests and the validation study.
//!
//! # The exact Riemann solver for two stiffened gases
//!
//! [`StiffenedGasRiemann`] solves the Riemann problem of the one-dimensional Euler
//! equations
//!
//! ```text
//! d/dt (rho, rho u, E) + d/dx (rho u, rho u^2 + p, (E + p) u) = 0,   E = rho e + rho u^2/2,
//! ```
//!
//! with a piecewise-constant initial state: `(rho_L, u_L, p_L)` for `x < x0` and
//! `(rho_R, u_R, p_R)` for `x > x0`. Each side has its **own** stiffened-gas EOS
//! (the fluids never mix: the contact discontinuity separates them),
//!
//! ```text
//! p = (gamma_K - 1) rho e - gamma_K p_inf,K,      c^2 = gamma_K (p + p_inf,K)/rho,   K = L, R.
//! ```
//!
//! It follows E. F. Toro, *Riemann Solvers and Numerical Methods for Fluid Dynamics*
//! (3rd ed., Springer 2009), chapter 4, with the substitution `p -> p + p_inf,K` derived
//! below. It is meant as test truth for the finite-volume solver: it is written for
//! clarity and checked accuracy, not speed, and no part of the scheme calls it.
//!
//! ## Why the ideal-gas formulas carry over with `p -> p + p_inf`
//!
//! Write `pi = p + p_inf` (the "shifted pressure", positive on every admissible state),
//! `v = 1/rho`, and `eps = e - p_inf v`. The EOS becomes the ideal-gas law
//! `eps = pi v/(gamma - 1)`, and `c^2 = gamma pi v`.
//!
//! * **Shocks.** The Rankine–Hugoniot relations across a shock from the state `K` to the
//!   state `*` are `m^2 = (p* - p_K)/(v_K - v*)` (mass flux `m`) and the Hugoniot
//!   `e* - e_K = (p* + p_K)(v_K - v*)/2`. Since `p* - p_K = pi* - pi_K` and
//!   `e* - e_K = eps* - eps_K - p_inf (v_K - v*)`, they read
//!   `m^2 = (pi* - pi_K)/(v_K - v*)` and `eps* - eps_K = (pi* + pi_K)(v_K - v*)/2`:
//!   exactly the ideal-gas relations in `(pi, v, eps)`. Hence (Toro (4.20)–(4.22))
//!
//!   ```text
//!   m_K = sqrt((pi* + B_K)/A_K),   A_K = 2/((gamma_K + 1) rho_K),   B_K = (gamma_K - 1)/(gamma_K + 1) pi_K,
//!   rho*_K = rho_K (pi*/pi_K + (gamma_K-1)/(gamma_K+1)) / ((gamma_K-1)/(gamma_K+1) pi*/pi_K + 1),
//!   f_K(p) = (p - p_K) sqrt(A_K/(p + p_inf,K + B_K)),        (p > p_K)
//!   ```
//!
//!   and the shock speeds `S_L = u_L - m_L/rho_L`, `S_R = u_R + m_R/rho_R`.
//!
//! * **Rarefactions.** Smooth flow is isentropic; the isentropes of the stiffened gas are
//!   `pi rho^-gamma = const` (from `de = -p dv` with the EOS, or the entropy form of paper
//!   eq. (11)), so `c = sqrt(gamma pi/rho)` is proportional to `rho^((gamma-1)/2)` as for
//!   an ideal gas and the generalised Riemann invariants `u +- 2c/(gamma - 1)` are the
//!   ideal-gas ones. Hence (Toro (4.23)–(4.26), (4.56), (4.63))
//!
//!   ```text
//!   rho*_K = rho_K (pi*/pi_K)^(1/gamma_K),
//!   f_K(p) = 2 c_K/(gamma_K - 1) [((p + p_inf,K)/(p_K + p_inf,K))^((gamma_K-1)/(2 gamma_K)) - 1],   (p <= p_K)
//!   ```
//!
//!   with head speed `u_K -+ c_K`, tail speed `u* -+ c*_K`, `c*_K = c_K (pi*/pi_K)^((gamma_K-1)/(2 gamma_K))`,
//!   and inside the left fan (`xi = x/t`)
//!
//!   ```text
//!   w = 2/(gamma+1) + (gamma-1)/((gamma+1) c_L) (u_L - xi),
//!   rho = rho_L w^(2/(gamma-1)),  u = 2/(gamma+1) (c_L + (gamma-1)/2 u_L + xi),  pi = pi_L w^(2 gamma/(gamma-1)),
//!   ```
//!
//!   and the mirror image (`c -> -c`, `u_L - xi -> xi - u_R`) inside the right fan.
//!
//! ## The pressure equation
//!
//! Pressure and velocity are continuous across the contact, so the star pressure `p*` is
//! the root of (Toro (4.5))
//!
//! ```text
//! f(p) = f_L(p) + f_R(p) + (u_R - u_L) = 0,     u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2.
//! ```
//!
//! Each `f_K` is increasing and concave in `p`, so `f` has at most one root. The root must
//! keep **both** sides admissible, `p* + p_inf,K > 0`, i.e. `p* > p_min = -min(p_inf,L,
//! p_inf,R)` (the larger of the two bounds `-p_inf,K`): with `p_inf > 0` the star
//! pressure may be negative (a liquid in tension). At `p = p_min` the side `V` with the
//! smaller `p_inf` has `pi = 0`, that is zero density (vacuum), and its rarefaction has
//! changed the velocity by its whole escape speed, `f_V(p_min) = -2 c_V/(gamma_V - 1)`.
//! The other side `O` still has `pi = p_inf,O - p_inf,V >= 0` there. So a solution
//! without vacuum exists if and only if `f(p_min) < 0`, the *pressure-positivity
//! condition*,
//!
//! ```text
//! u_R - u_L < 2 c_V/(gamma_V - 1) - f_O(p_min),
//! f_O(p_min) = 2 c_O/(gamma_O - 1) [((p_inf,O - p_inf,V)/pi_O)^((gamma_O-1)/(2 gamma_O)) - 1]   (p_O >= p_min),
//! ```
//!
//! (the shock branch of `f_O` if `p_O < p_min`, a side in deep tension). Only for equal
//! `p_inf` (two ideal gases: Toro's (4.40)) is `-f_O(p_min)` the other escape speed
//! `2 c_O/(gamma_O - 1)`; for `p_inf,O > p_inf,V` it is smaller. When the condition
//! fails, [`StiffenedGasRiemann::new`] returns an error instead of a vacuum solution.
//!
//! The unknown of the iteration is `q = p - p_min >= 0`, the shifted pressure of the
//! side with the smaller `p_inf`, so that near-vacuum star states keep their relative
//! accuracy. Just inside the condition the root may be extremely small: for
//! `gamma_V = 1.05`, `f_V` grows like `q^0.024`, and a velocity jump 0.5 m/s below the
//! limit (out of 2000) puts the root at `q = 1e-125` Pa. Newton's method starts from
//! Toro's PVRS guess (4.47) and is safeguarded, `rtsafe`-style, by a bisection that is
//! geometric across the decades, inside a bracket `[q_tiny, q_hi]` with
//! `f(q_tiny) < 0 <= f(q_hi)`, `q_tiny` the smallest positive double; so it converges in
//! a few dozen steps for every admissible input. A root below `q_tiny` (a star state
//! closer to vacuum than `f64` resolves) is accepted as `q_tiny` where `f(q_tiny)` is
//! within rounding of zero, and is otherwise an error, as is a star density that
//! underflows to zero.

use crate::error::check_param;
use crate::{Error, Result, StateError};

/// A primitive state of one fluid: density `rho` (kg m⁻³), velocity `u` (m s⁻¹) and
/// pressure `p` (Pa).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GasState {
    /// Density (kg m⁻³).
    pub rho: f64,
    /// Velocity (m s⁻¹).
    pub u: f64,
    /// Pressure (Pa).
    pub p: f64,
}

/// One of the two nonlinear waves of the solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wave {
    /// A shock moving at `speed` (m s⁻¹).
    Shock {
        /// Shock speed (m s⁻¹).
        speed: f64,
    },
    /// A rarefaction fan whose edges move at `head` (next to the initial state) and
    /// `tail` (next to the star state), both in m s⁻¹. For the left wave
    /// `head <= tail`, for the right wave `tail <= head`.
    Rarefaction {
        /// Speed of the edge next to the initial state (m s⁻¹).
        head: f64,
        /// Speed of the edge next to the star state (m s⁻¹).
        tail: f64,
    },
}

/// One side of the problem: its initial state and EOS, and derived constants.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Side {
    state: GasState,
    gamma: f64,
    p_inf: f64,
    /// `pi_K = p_K + p_inf,K > 0`.
    pi: f64,
    /// Sound speed `c_K = sqrt(gamma pi_K/rho_K)`.
    c: f64,
}

impl Side {
    fn new(state: GasState, gamma: f64, p_inf: f64) -> Self {
        let pi = state.p + p_inf;
        Side {
            state,
            gamma,
            p_inf,
            pi,
            c: (gamma * pi / state.rho).sqrt(),
        }
    }

    /// `f_K` and `df_K/dp` at the shifted pressure `pi = p + p_inf,K` (see the module doc).
    fn pressure_function(&self, pi: f64) -> (f64, f64) {
        let g = self.gamma;
        if pi > self.pi {
            // Shock: f = (pi - pi_K) sqrt(A/(pi + B)).
            let a = 2.0 / ((g + 1.0) * self.state.rho);
            let b = (g - 1.0) / (g + 1.0) * self.pi;
            let root = (a / (pi + b)).sqrt();
            let f = (pi - self.pi) * root;
            let df = root * (1.0 - 0.5 * (pi - self.pi) / (pi + b));
            (f, df)
        } else {
            // Rarefaction: f = 2c/(gamma-1) [(pi/pi_K)^((gamma-1)/(2 gamma)) - 1].
            let exponent = (g - 1.0) / (2.0 * g);
            let f = 2.0 * self.c / (g - 1.0) * (ratio_pow(pi, self.pi, exponent) - 1.0);
            let df = ratio_pow(pi, self.pi, -(g + 1.0) / (2.0 * g)) / (self.state.rho * self.c);
            (f, df)
        }
    }

    /// Density next to the contact for the star shifted pressure `pi_star`.
    fn star_density(&self, pi_star: f64) -> f64 {
        let g = self.gamma;
        let ratio = pi_star / self.pi;
        if pi_star > self.pi {
            let k = (g - 1.0) / (g + 1.0);
            self.state.rho * (ratio + k) / (k * ratio + 1.0)
        } else {
            self.state.rho * ratio_pow_frac(pi_star, self.pi, 1.0, g)
        }
    }
}

/// The exact solution of a Riemann problem between two fluids, each with its own
/// stiffened-gas EOS (see the [module documentation](self) for the formulas).
///
/// The solution is self-similar: it depends on `xi = (x - x0)/t` only, and consists of a
/// left wave (shock or rarefaction), the contact at `xi = u*` (the material interface:
/// the left fluid is at `xi <= u*`), and a right wave.
///
/// ```
/// use solidfluid::exact::{GasState, StiffenedGasRiemann};
/// // Toro's test 1 (Sod's problem), ideal gas gamma = 1.4 on both sides.
/// let left = GasState { rho: 1.0, u: 0.0, p: 1.0 };
/// let right = GasState { rho: 0.125, u: 0.0, p: 0.1 };
/// let rp = StiffenedGasRiemann::new(left, 1.4, 0.0, right, 1.4, 0.0)?;
/// assert!((rp.star_pressure() - 0.30313).abs() < 5e-6);
/// // At x/t = 1 (between the contact, u* = 0.927, and the shock, 1.752): the right
/// // material, compressed to the star state.
/// let (state, is_left) = rp.sample(1.0);
/// assert!(!is_left && state.p == rp.star_pressure());
/// assert_eq!(state.rho, rp.star_densities().1);
/// # Ok::<(), solidfluid::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StiffenedGasRiemann {
    left: Side,
    right: Side,
    /// Star pressure (Pa).
    p_star: f64,
    /// Star velocity (m s⁻¹).
    u_star: f64,
    /// Densities left and right of the contact (kg m⁻³).
    rho_star_l: f64,
    rho_star_r: f64,
    /// `p* + p_inf` on each side, from the iteration's unknown (Pa).
    pi_star_l: f64,
    pi_star_r: f64,
    /// Newton (or bisection) iterations used.
    iterations: usize,
}

/// Newton iterations allowed (each step either is Newton's or halves the bracket).
const MAX_ITERATIONS: usize = 400;
/// Solver name in [`Error::NoConvergence`].
const SOLVER: &str = "exact Riemann solver, star pressure (Newton)";

impl StiffenedGasRiemann {
    /// Solves the Riemann problem between `left` (EOS `gamma_l`, `p_inf_l`) and `right`
    /// (EOS `gamma_r`, `p_inf_r`). Units: kg m⁻³, m s⁻¹, Pa.
    ///
    /// # Errors
    /// * [`Error::InvalidParameter`] naming `left.rho`, `left.u`, `left.p`, `gamma_l`,
    ///   `p_inf_l` (or the `right`/`_r` counterparts) if it is not finite, or
    ///   `rho <= 0`, `gamma <= 1`, `p_inf < 0`, or `p + p_inf <= 0`;
    /// * [`Error::NonPhysicalState`] for the variable `u_R - u_L` if the data violate the
    ///   pressure-positivity condition `f(p_min) < 0`: the two waves would create a
    ///   vacuum (see the module documentation);
    ///   The same error (with another message) if `f(p_min) < 0` but the star state is
    ///   closer to that vacuum than `f64` resolves: `p* + p_inf` below the smallest
    ///   positive double with `f` there not yet within rounding of zero, or a star
    ///   density that underflows to zero;
    /// * [`Error::NoConvergence`] if the safeguarded Newton iteration does not converge
    ///   (not expected for admissible data; the residual is in m s⁻¹).
    pub fn new(
        left: GasState,
        gamma_l: f64,
        p_inf_l: f64,
        right: GasState,
        gamma_r: f64,
        p_inf_r: f64,
    ) -> Result<Self> {
        let left = validate_side("left", "_l", left, gamma_l, p_inf_l)?;
        let right = validate_side("right", "_r", right, gamma_r, p_inf_r)?;
        let du = right.state.u - left.state.u;
        if !du.is_finite() {
            return Err(Error::invalid_parameter(
                "right.u - left.u",
                du,
                "the velocity jump must be a finite number",
            ));
        }

        // The unknown q = p - p_min = p + min(p_inf): each side's pi = q + offset_K.
        let p_inf_min = left.p_inf.min(right.p_inf);
        let offset_l = left.p_inf - p_inf_min;
        let offset_r = right.p_inf - p_inf_min;
        // f(q), f'(q) and a bound on the rounding error of the computed f.
        let eval = |q: f64| {
            let (fl, dfl) = left.pressure_function(q + offset_l);
            let (fr, dfr) = right.pressure_function(q + offset_r);
            let f = fl + fr + du;
            let noise = 8.0
                * f64::EPSILON
                * (fl.abs()
                    + fr.abs()
                    + left.state.u.abs()
                    + right.state.u.abs()
                    + left.c
                    + right.c);
            (f, dfl + dfr, noise)
        };

        // Pressure positivity: a root with q > 0 exists iff f(0) < 0.
        let (f0, _, _) = eval(0.0);
        if f0 >= 0.0 || f0.is_nan() {
            return Err(StateError::new(
                "u_R - u_L",
                du,
                "the velocity jump exceeds the pressure-positivity limit -f_L(p_min) - f_R(p_min): \
                 the waves would open a vacuum (p + p_inf = 0 on the side of smaller p_inf)",
            )
            .into());
        }

        // Upper end of the bracket: double q until f >= 0 (f grows like sqrt(q)).
        let mut hi = (left.state.p.max(right.state.p) + p_inf_min).max(f64::MIN_POSITIVE);
        let mut doublings = 0;
        let f_hi = loop {
            let (f, _, _) = eval(hi);
            if f >= 0.0 {
                break f;
            }
            hi *= 2.0;
            doublings += 1;
            if !hi.is_finite() || doublings > 2200 {
                return Err(Error::NoConvergence {
                    solver: SOLVER,
                    iterations: doublings,
                    residual: f.abs(),
                });
            }
        };

        // Lower end of the bracket: the smallest positive double. A root in (0, q_tiny)
        // would be a star state closer to vacuum than f64 resolves; it is accepted as
        // q_tiny only where f(q_tiny) is within rounding of zero.
        let q_tiny = f64::from_bits(1);
        let (f_tiny, _, noise_tiny) = eval(q_tiny);
        let (q_star, iterations) = if f_tiny < 0.0 {
            // Toro's PVRS first guess (4.47), shifted to q, kept inside the bracket.
            let pvrs = 0.5 * (left.state.p + right.state.p)
                - 0.125 * du * (left.state.rho + right.state.rho) * (left.c + right.c);
            let guess = pvrs + p_inf_min;
            newton(eval, (q_tiny, f_tiny), (hi, f_hi), guess)?
        } else if f_tiny <= noise_tiny {
            (q_tiny, 1)
        } else {
            return Err(unresolved_vacuum(du));
        };

        let pi_l = q_star + offset_l;
        let pi_r = q_star + offset_r;
        let (fl, _) = left.pressure_function(pi_l);
        let (fr, _) = right.pressure_function(pi_r);
        let rho_star_l = left.star_density(pi_l);
        let rho_star_r = right.star_density(pi_r);
        if !(rho_star_l > 0.0 && rho_star_r > 0.0) {
            // (q_star >= q_tiny > 0, but (pi*/pi_K)^(1/gamma) may still underflow.)
            return Err(unresolved_vacuum(du));
        }
        Ok(StiffenedGasRiemann {
            left,
            right,
            p_star: q_star - p_inf_min,
            u_star: 0.5 * (left.state.u + right.state.u) + 0.5 * (fr - fl),
            rho_star_l,
            rho_star_r,
            pi_star_l: pi_l,
            pi_star_r: pi_r,
            iterations,
        })
    }

    /// The star pressure `p*` (Pa), common to both sides of the contact. It may be
    /// negative when both `p_inf > 0`; `p* + p_inf,K > 0` on both sides (up to the
    /// rounding of `p*`: see [`StiffenedGasRiemann::star_shifted_pressures`]).
    pub fn star_pressure(&self) -> f64 {
        self.p_star
    }

    /// The star velocity `u*` (m s⁻¹): the speed of the contact (material interface).
    pub fn star_velocity(&self) -> f64 {
        self.u_star
    }

    /// The densities (kg m⁻³) just left and just right of the contact.
    pub fn star_densities(&self) -> (f64, f64) {
        (self.rho_star_l, self.rho_star_r)
    }

    /// The shifted star pressures `(p* + p_inf,L, p* + p_inf,R)` (Pa), both positive.
    ///
    /// They are computed from the iteration's unknown, not from the rounded `p*`: near a
    /// vacuum with `p_inf > 0`, `p* + p_inf` may be far below the rounding error of `p*`
    /// (`EPSILON |p*|`), and then only these values keep their relative accuracy.
    pub fn star_shifted_pressures(&self) -> (f64, f64) {
        (self.pi_star_l, self.pi_star_r)
    }

    /// The left initial state.
    pub fn left(&self) -> GasState {
        self.left.state
    }

    /// The right initial state.
    pub fn right(&self) -> GasState {
        self.right.state
    }

    /// The left EOS as `(gamma_l, p_inf_l)` (dimensionless, Pa).
    pub fn eos_left(&self) -> (f64, f64) {
        (self.left.gamma, self.left.p_inf)
    }

    /// The right EOS as `(gamma_r, p_inf_r)` (dimensionless, Pa).
    pub fn eos_right(&self) -> (f64, f64) {
        (self.right.gamma, self.right.p_inf)
    }

    /// Iterations the star-pressure solve took (Newton steps and bisections).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The left wave: a shock if `p* > p_L`, otherwise a rarefaction.
    pub fn left_wave(&self) -> Wave {
        let s = &self.left;
        let pi_star = self.pi_star_l;
        if pi_star > s.pi {
            Wave::Shock {
                speed: s.state.u - self.mass_flux(s, pi_star) / s.state.rho,
            }
        } else {
            Wave::Rarefaction {
                head: s.state.u - s.c,
                tail: self.u_star - self.star_sound_speed(s, pi_star),
            }
        }
    }

    /// The right wave: a shock if `p* > p_R`, otherwise a rarefaction.
    pub fn right_wave(&self) -> Wave {
        let s = &self.right;
        let pi_star = self.pi_star_r;
        if pi_star > s.pi {
            Wave::Shock {
                speed: s.state.u + self.mass_flux(s, pi_star) / s.state.rho,
            }
        } else {
            Wave::Rarefaction {
                head: s.state.u + s.c,
                tail: self.u_star + self.star_sound_speed(s, pi_star),
            }
        }
    }

    /// Mass flux `m_K = sqrt((pi* + B_K)/A_K)` through a shock (kg m⁻² s⁻¹).
    fn mass_flux(&self, s: &Side, pi_star: f64) -> f64 {
        let g = s.gamma;
        let a = 2.0 / ((g + 1.0) * s.state.rho);
        let b = (g - 1.0) / (g + 1.0) * s.pi;
        ((pi_star + b) / a).sqrt()
    }

    /// Sound speed in the star region on side `s` after a rarefaction.
    fn star_sound_speed(&self, s: &Side, pi_star: f64) -> f64 {
        s.c * ratio_pow(pi_star, s.pi, (s.gamma - 1.0) / (2.0 * s.gamma))
    }

    /// The state at `xi = (x - x0)/t` (m s⁻¹), and `true` if it is the left material
    /// (`xi <= u*`), `false` for the right one.
    ///
    /// At a shock or rarefaction edge exactly, the state on the side of the initial data
    /// is returned (Toro's convention). `xi = -inf` gives the left initial state and
    /// `xi = +inf` the right one; a NaN `xi` is sampled as `+inf`.
    pub fn sample(&self, xi: f64) -> (GasState, bool) {
        if xi <= self.u_star {
            (self.sample_left(xi), true)
        } else {
            (self.sample_right(xi), false)
        }
    }

    fn sample_left(&self, xi: f64) -> GasState {
        let s = &self.left;
        let star = GasState {
            rho: self.rho_star_l,
            u: self.u_star,
            p: self.p_star,
        };
        match self.left_wave() {
            Wave::Shock { speed } => {
                if xi <= speed {
                    s.state
                } else {
                    star
                }
            }
            Wave::Rarefaction { head, tail } => {
                if xi <= head {
                    s.state
                } else if xi > tail {
                    star
                } else {
                    let g = s.gamma;
                    let w = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * s.c) * (s.state.u - xi);
                    fan_state(
                        s,
                        w,
                        2.0 / (g + 1.0) * (s.c + 0.5 * (g - 1.0) * s.state.u + xi),
                        star,
                        self.pi_star_l,
                    )
                }
            }
        }
    }

    fn sample_right(&self, xi: f64) -> GasState {
        let s = &self.right;
        let star = GasState {
            rho: self.rho_star_r,
            u: self.u_star,
            p: self.p_star,
        };
        match self.right_wave() {
            Wave::Shock { speed } => {
                if xi >= speed || xi.is_nan() {
                    s.state
                } else {
                    star
                }
            }
            Wave::Rarefaction { head, tail } => {
                if xi >= head || xi.is_nan() {
                    s.state
                } else if xi < tail {
                    star
                } else {
                    let g = s.gamma;
                    let w = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * s.c) * (s.state.u - xi);
                    fan_state(
                        s,
                        w,
                        2.0 / (g + 1.0) * (-s.c + 0.5 * (g - 1.0) * s.state.u + xi),
                        star,
                        self.pi_star_r,
                    )
                }
            }
        }
    }

    /// The profile at time `t > 0` (s) of the problem whose discontinuity was at `x0` (m)
    /// at `t = 0`, sampled at the points `xs` (m, e.g. cell centres).
    ///
    /// For `t <= 0` (or a NaN `t`) it returns the initial data: the left state at
    /// `x <= x0`, the right one elsewhere.
    pub fn profile(&self, x0: f64, t: f64, xs: &[f64]) -> Vec<GasState> {
        xs.iter()
            .map(|&x| {
                let xi = if t > 0.0 {
                    (x - x0) / t
                } else if x <= x0 {
                    f64::NEG_INFINITY
                } else {
                    f64::INFINITY
                };
                self.sample(xi).0
            })
            .collect()
    }
}

/// The state inside a rarefaction fan of side `s` from `w = c/c_K` and the velocity `u`;
/// `star` is the state at the fan's tail and `pi_star` its accurate `p* + p_inf`.
///
/// Inside the fan `w` lies in `[c*/c_K, 1]`. At the tail of a fan that ends next to a
/// vacuum (`c* -> 0`, the tail speed `u* - c*` equal to `u*` in floating point) the
/// rounding of its affine formula can fall below `c*/c_K`, even below zero (which `powf`
/// turns into NaN). There the fan has reached its tail: the star state is returned.
///
/// (`w_tail` is computed from `pi_star`, not from the rounded `star.p + p_inf`, which near
/// a vacuum with `p_inf > 0` may be zero or negative.)
fn fan_state(s: &Side, w: f64, u: f64, star: GasState, pi_star: f64) -> GasState {
    let g = s.gamma;
    let w_tail = ratio_pow(pi_star, s.pi, (g - 1.0) / (2.0 * g));
    if w <= w_tail {
        return star;
    }
    // rho/rho_K = w^(2/(gamma-1)), and p + p_inf from it on the isentrope with the exact
    // gamma: two separately rounded exponents 2/(gamma-1) and 2 gamma/(gamma-1) would put
    // the state off the isentrope by |ln(rho/rho_K)| ulps (150 at 1e-66).
    let r = ratio_pow_frac(w, 1.0, 2.0, g - 1.0);
    GasState {
        rho: s.state.rho * r,
        u,
        p: s.pi * r.powf(g) - s.p_inf,
    }
}

/// `(pi/pi_k)^e` for `pi >= 0`, `pi_k > 0`, accurate also where the ratio is not a normal
/// number: next to a vacuum `pi` may be subnormal, and `pi/pi_k` then loses its relative
/// accuracy or underflows to zero, whereas `pi^e/pi_k^e` keeps it (neither power
/// overflows for the exponents used here: `|e| <= 1`, or `e > 0` with `pi <= pi_k = 1`).
fn ratio_pow(pi: f64, pi_k: f64, e: f64) -> f64 {
    let ratio = pi / pi_k;
    if ratio.is_normal() || pi == 0.0 {
        ratio.powf(e)
    } else {
        pi.powf(e) / pi_k.powf(e)
    }
}

/// `(pi/pi_k)^(num/den)` (`0 <= pi <= pi_k`, `num` and `den` exact) with the rounding of
/// the exponent corrected.
///
/// `powf` with the rounded exponent `e = fl(num/den)` is off by the factor
/// `(pi/pi_k)^(num/den - e)`, that is by `|ln(pi/pi_k)|` times the exponent's relative
/// rounding: up to several hundred ulps for the ratios next to a vacuum (`1e-131` in a
/// case the random test found). The rounding error is exact, `num - e den` (one FMA), and
/// the factor is `1 + (num - e den)/den ln(pi/pi_k)` to second order in `EPSILON`.
fn ratio_pow_frac(pi: f64, pi_k: f64, num: f64, den: f64) -> f64 {
    let e = num / den;
    let value = ratio_pow(pi, pi_k, e);
    let err = (-e).mul_add(den, num);
    if value == 0.0 || err == 0.0 {
        return value;
    }
    let ratio = pi / pi_k;
    let ln_ratio = if ratio.is_normal() {
        ratio.ln()
    } else {
        pi.ln() - pi_k.ln()
    };
    value * (1.0 + err / den * ln_ratio)
}

/// The error for a star state that f64 cannot hold: `p* + p_inf` or the star density on
/// the vacuum side below the smallest positive double, although `f(p_min) < 0`.
fn unresolved_vacuum(du: f64) -> Error {
    StateError::new(
        "u_R - u_L",
        du,
        "the velocity jump is so close to the pressure-positivity limit that the star \
         state is closer to a vacuum than f64 resolves (p* + p_inf or rho* below the \
         smallest positive double on the side of smaller p_inf)",
    )
    .into()
}

/// Checks one side's data, naming the offending parameter (`{name}.rho`, `gamma{suffix}`, ...).
fn validate_side(
    name: &str,
    suffix: &str,
    state: GasState,
    gamma: f64,
    p_inf: f64,
) -> Result<Side> {
    check_param(
        &format!("{name}.rho"),
        state.rho,
        state.rho > 0.0,
        "density must be positive",
    )?;
    check_param(&format!("{name}.u"), state.u, true, "")?;
    check_param(&format!("{name}.p"), state.p, true, "")?;
    check_param(
        &format!("gamma{suffix}"),
        gamma,
        gamma > 1.0,
        "must be greater than 1",
    )?;
    check_param(
        &format!("p_inf{suffix}"),
        p_inf,
        p_inf >= 0.0,
        "must be non-negative",
    )?;
    let pi = state.p + p_inf;
    if pi <= 0.0 || !pi.is_finite() {
        return Err(Error::invalid_parameter(
            format!("{name}.p"),
            state.p,
            format!("p + p_inf{suffix} = {pi:e} must be positive and finite (p > -p_inf{suffix})"),
        ));
    }
    let side = Side::new(state, gamma, p_inf);
    if !(side.c.is_finite() && side.c > 0.0) {
        return Err(Error::invalid_parameter(
            format!("{name}.rho"),
            state.rho,
            "the sound speed sqrt(gamma (p + p_inf)/rho) is not a positive finite number",
        ));
    }
    Ok(side)
}

/// Safeguarded Newton iteration for the increasing function `eval` on `[lo, hi]` with
/// `0 < lo < hi`, `f(lo) < 0 <= f(hi)` (`f_lo`, `f_hi` given), from `guess`. Returns the
/// root and the iterations used.
///
/// The bracket may span hundreds of decades (next to a vacuum the root can be
/// `1e-125` Pa above `p_min` while `hi` is `1e7` Pa), so its bisection is geometric,
/// `sqrt(lo hi)`, while `hi > 2 lo`: that takes `log2` of the number of binades, at most
/// about 11 steps for any `f64` bracket, to come within a factor 2, where an arithmetic
/// bisection would need one step per binade (up to 2100). Near a vacuum `f` behaves like
/// `q^k` with `k = (gamma - 1)/(2 gamma)` as small as 0.024: Newton's tangent then
/// overshoots below `lo` from the right and creeps up by a factor about `1/k` per step from
/// the left. So, as in *Numerical Recipes*' `rtsafe`, a Newton step is taken only if it
/// stays inside the bracket and is at most half the step before the previous one;
/// otherwise the bracket is bisected. Each pair of steps thus at least halves the step,
/// and the iteration ends in well under [`MAX_ITERATIONS`].
///
/// It stops when `|f|` is below the rounding bound returned by `eval`, when a Newton step
/// is below `4 eps q`, or when the bracket is that narrow (or `lo`, `hi` are adjacent
/// doubles); then the end of the bracket with the smaller `|f|` is returned.
fn newton(
    eval: impl Fn(f64) -> (f64, f64, f64),
    (mut lo, mut f_lo): (f64, f64),
    (mut hi, mut f_hi): (f64, f64),
    guess: f64,
) -> Result<(f64, usize)> {
    let bisect = |lo: f64, hi: f64| {
        if hi > 2.0 * lo {
            // Both square roots are normal numbers, so the product keeps its accuracy.
            lo.sqrt() * hi.sqrt()
        } else {
            lo + 0.5 * (hi - lo)
        }
    };
    let better_end = |lo: f64, f_lo: f64, hi: f64, f_hi: f64| {
        if f_lo.abs() < f_hi.abs() { lo } else { hi }
    };
    let mut q = if guess > lo && guess < hi {
        guess
    } else {
        bisect(lo, hi)
    };
    // The last two steps, as in rtsafe (infinite: the first Newton step is free).
    let mut step_old = f64::INFINITY;
    let mut step_last = f64::INFINITY;
    let mut residual = f64::INFINITY;
    for iteration in 1..=MAX_ITERATIONS {
        let (f, df, noise) = eval(q);
        residual = f.abs();
        if residual <= noise {
            return Ok((q, iteration));
        }
        if f < 0.0 {
            (lo, f_lo) = (q, f);
        } else {
            (hi, f_hi) = (q, f);
        }
        if hi - lo <= 4.0 * f64::EPSILON * hi {
            return Ok((better_end(lo, f_lo, hi, f_hi), iteration));
        }
        let newton_step = q - f / df;
        let step = if newton_step.is_finite()
            && newton_step > lo
            && newton_step < hi
            && (newton_step - q).abs() <= 0.5 * step_old.abs()
        {
            if (newton_step - q).abs() <= 4.0 * f64::EPSILON * q {
                return Ok((newton_step, iteration));
            }
            newton_step
        } else {
            let mid = bisect(lo, hi);
            if !(mid > lo && mid < hi) {
                // Adjacent doubles.
                return Ok((better_end(lo, f_lo, hi, f_hi), iteration));
            }
            mid
        };
        step_old = step_last;
        step_last = step - q;
        q = step;
    }
    Err(Error::NoConvergence {
        solver: SOLVER,
        iterations: MAX_ITERATIONS,
        residual,
    })
}
