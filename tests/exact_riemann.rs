//! The exact Riemann solver for two stiffened gases (`solidfluid::exact`) against
//! independent truth:
//!
//! - Toro's five ideal-gas tests (Toro, *Riemann Solvers and Numerical Methods for Fluid
//!   Dynamics*, 3rd ed., Tables 4.1–4.3), to the printed digits;
//! - the Rankine–Hugoniot relations (mass, momentum, energy, each side with its own EOS)
//!   across every shock, the isentrope and Riemann invariant across every rarefaction,
//!   and the continuity of `p` and `u` across the contact, for random stiffened-gas pairs;
//! - the water–air shock tube, with `p*` cross-checked by a plain bisection written here;
//! - mirror symmetry; rejection of bad input and of vacuum-generating data.
//!
//! Tolerances are multiples of `EPS = f64::EPSILON` times the size of the terms that are
//! rounded (stated at each check), not of the result, so that cancellation is allowed for.

use proptest::prelude::*;
use solidfluid::Error;
use solidfluid::exact::{GasState, StiffenedGasRiemann, Wave};

const EPS: f64 = f64::EPSILON;

fn st(rho: f64, u: f64, p: f64) -> GasState {
    GasState { rho, u, p }
}

/// A side of a problem, as the tests see it: state and EOS.
#[derive(Debug, Clone, Copy)]
struct Side {
    s: GasState,
    gamma: f64,
    p_inf: f64,
}

impl Side {
    fn pi(&self) -> f64 {
        self.s.p + self.p_inf
    }
    fn c(&self) -> f64 {
        (self.gamma * self.pi() / self.s.rho).sqrt()
    }
}

fn solve(l: Side, r: Side) -> solidfluid::Result<StiffenedGasRiemann> {
    StiffenedGasRiemann::new(l.s, l.gamma, l.p_inf, r.s, r.gamma, r.p_inf)
}

// ---------------------------------------------------------------------------------------
// Independent pieces of truth, written here from the textbook formulas.
// ---------------------------------------------------------------------------------------

/// Toro's (4.6)–(4.7) velocity change across the wave of side `k` at star pressure `p`,
/// with `p -> p + p_inf` (written independently of the library).
fn toro_f(k: &Side, p: f64) -> f64 {
    let (g, rho) = (k.gamma, k.s.rho);
    let pk = k.pi();
    let pp = p + k.p_inf;
    if pp > pk {
        let a = 2.0 / ((g + 1.0) * rho);
        let b = (g - 1.0) / (g + 1.0) * pk;
        (pp - pk) * (a / (pp + b)).sqrt()
    } else {
        // (pp/pk)^e as a quotient of powers, which keeps its accuracy where pp is
        // subnormal (next to a vacuum) and pp/pk would underflow.
        let e = (g - 1.0) / (2.0 * g);
        2.0 * k.c() / (g - 1.0) * (pp.powf(e) / pk.powf(e) - 1.0)
    }
}

/// `f(p) = f_L(p) + f_R(p) + u_R - u_L`.
fn toro_pressure_function(l: &Side, r: &Side, p: f64) -> f64 {
    toro_f(l, p) + toro_f(r, p) + (r.s.u - l.s.u)
}

/// Plain bisection of the increasing `f` on `[lo, hi]`, down to adjacent doubles.
fn bisection(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    assert!(f(lo) < 0.0 && f(hi) > 0.0, "no sign change on [{lo}, {hi}]");
    loop {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            return mid;
        }
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
}

/// Specific internal energy of the stiffened gas, `e = (p + gamma p_inf)/((gamma - 1) rho)`.
fn energy(k: &Side, s: GasState) -> f64 {
    (s.p + k.gamma * k.p_inf) / ((k.gamma - 1.0) * s.rho)
}

/// Conserved variables and fluxes `(rho, rho u, E)`, `(rho u, rho u^2 + p, (E + p) u)`.
fn conserved_and_flux(k: &Side, s: GasState) -> ([f64; 3], [f64; 3]) {
    let e_tot = s.rho * (energy(k, s) + 0.5 * s.u * s.u);
    (
        [s.rho, s.rho * s.u, e_tot],
        [s.rho * s.u, s.rho * s.u * s.u + s.p, (e_tot + s.p) * s.u],
    )
}

/// Velocity scale of a problem: every velocity the solver forms is a sum of terms of
/// about this size.
fn velocity_scale(l: &Side, r: &Side) -> f64 {
    l.s.u.abs() + r.s.u.abs() + l.c() + r.c()
}

/// Rankine–Hugoniot: `F(W*) - F(W_K) = S (U* - U_K)` for mass, momentum and energy.
///
/// Tolerance: each component is a sum of a few products of quantities known to a few
/// ulps (`p*` and the star state to the Newton residual, `8 EPS` of the velocity scale
/// `vs`; `S` likewise), so its rounding error is a small multiple of `EPS` times the sum
/// of the magnitudes of its terms, with every velocity bounded by `vs + |S|`. `2^6 EPS`
/// is asserted (the largest seen over the random cases is below `5 EPS`).
fn check_shock(k: &Side, star: GasState, speed: f64, vs: f64) -> Result<(), TestCaseError> {
    let (uk, fk) = conserved_and_flux(k, k.s);
    let (us, fs) = conserved_and_flux(k, star);
    let w = vs + speed.abs();
    let rho = k.s.rho + star.rho;
    let internal = (k.s.p.abs() + star.p.abs() + 2.0 * k.gamma * k.p_inf) / (k.gamma - 1.0);
    let pressures = k.s.p.abs() + star.p.abs() + 2.0 * k.p_inf;
    let scales = [
        rho * w,
        rho * w * w + pressures,
        (internal + 0.5 * rho * w * w + pressures) * w,
    ];
    for i in 0..3 {
        let residual = fs[i] - fk[i] - speed * (us[i] - uk[i]);
        prop_assert!(
            residual.abs() <= 64.0 * EPS * scales[i],
            "RH component {i}: residual {residual:e}, scale {:e}; side {k:?}, star {star:?}, S {speed}",
            scales[i]
        );
    }
    Ok(())
}

/// Across a rarefaction from `K` to `W` (a point of the fan or the star state): the
/// isentrope `(p + p_inf) rho^-gamma` and the Riemann invariant `u + sign 2c/(gamma - 1)`
/// (`sign = +1` for the left wave, `-1` for the right one) are those of `K`.
///
/// `pi` is `p + p_inf` of `W` and `dpi` a bound on its error: `2 EPS (|p| + p_inf)` when
/// it is recomputed from the rounded `p` (near a vacuum with `p_inf > 0` that bound may
/// exceed `pi` itself: `p` then no longer resolves `pi`, and the checks below widen
/// accordingly). Tolerances: the isentrope `pi = pi_K (rho/rho_K)^gamma` is a product and
/// a power of values with a few ulps of error, so `2^6 gamma EPS` relative, plus `dpi` and
/// the same bound for `pi_K`. The invariant is a sum of velocities of size `vs` and of
/// `2c/(gamma - 1)`; `c = sqrt(gamma pi/rho)` is uncertain by `sqrt(gamma dpi/rho)` from
/// `dpi` (`sqrt` is 1/2-Hölder) plus a few ulps.
fn check_isentropic(
    k: &Side,
    w: GasState,
    pi: f64,
    dpi: f64,
    sign: f64,
    vs: f64,
) -> Result<(), TestCaseError> {
    let g = k.gamma;
    let pi_k = k.pi();
    let dpi_k = 2.0 * EPS * (k.s.p.abs() + k.p_inf);
    prop_assert!(
        pi > -dpi && w.rho > 0.0,
        "inadmissible state {w:?} in the wave of {k:?}"
    );
    let ratio = (w.rho / k.s.rho).powf(g);
    let from_isentrope = pi_k * ratio;
    let tol = dpi + dpi_k * ratio + 64.0 * g * EPS * pi.max(from_isentrope);
    prop_assert!(
        (pi - from_isentrope).abs() <= tol,
        "isentrope: pi = {pi:e} vs {from_isentrope:e} (tol {tol:e}); side {k:?}, state {w:?}"
    );
    let c = (g * pi.max(0.0) / w.rho).sqrt();
    let c_k = k.c();
    let dc = (g * dpi / w.rho).sqrt() + 8.0 * EPS * c;
    let dc_k = (g * dpi_k / k.s.rho).sqrt() + 8.0 * EPS * c_k;
    let inv_k = k.s.u + sign * 2.0 * c_k / (g - 1.0);
    let inv = w.u + sign * 2.0 * c / (g - 1.0);
    let tol = 64.0 * EPS * (vs + 2.0 / (g - 1.0) * (c_k + c)) + 2.0 / (g - 1.0) * (dc + dc_k);
    prop_assert!(
        (inv - inv_k).abs() <= tol,
        "Riemann invariant: {inv} vs {inv_k} (tol {tol:e}); side {k:?}, state {w:?}"
    );
    Ok(())
}

/// A fan state's `p + p_inf` and its error bound, from the rounded `p`.
fn shifted(k: &Side, w: GasState) -> (f64, f64) {
    (w.p + k.p_inf, 2.0 * EPS * (w.p.abs() + k.p_inf))
}

/// Checks the whole solution of an admissible problem against the relations above.
fn check_solution(l: &Side, r: &Side, rp: &StiffenedGasRiemann) -> Result<(), TestCaseError> {
    let vs = velocity_scale(l, r);
    let (p, u) = (rp.star_pressure(), rp.star_velocity());
    let (rho_l, rho_r) = rp.star_densities();
    // Admissible on both sides; the accurate shifted pressures agree with p* + p_inf to
    // the rounding of that sum.
    let (pi_l, pi_r) = rp.star_shifted_pressures();
    prop_assert!(pi_l > 0.0 && pi_r > 0.0, "p* + p_inf = {pi_l:e}, {pi_r:e}");
    prop_assert!(((p + l.p_inf) - pi_l).abs() <= 2.0 * EPS * (p.abs() + l.p_inf));
    prop_assert!(((p + r.p_inf) - pi_r).abs() <= 2.0 * EPS * (p.abs() + r.p_inf));
    prop_assert!(rho_l > 0.0 && rho_r > 0.0);
    let star_l = st(rho_l, u, p);
    let star_r = st(rho_r, u, p);

    // Left wave, and the edge of the star region next to the contact.
    let inner_l = match rp.left_wave() {
        Wave::Shock { speed } => {
            prop_assert!(p > l.s.p, "left shock with p* = {p} <= p_L = {}", l.s.p);
            check_shock(l, star_l, speed, vs)?;
            // Lax: the characteristics run into the shock (to round-off of the speeds).
            let c_star = (l.gamma * (p + l.p_inf) / rho_l).sqrt();
            prop_assert!(l.s.u - l.c() >= speed - 64.0 * EPS * vs);
            prop_assert!(speed >= u - c_star - 64.0 * EPS * vs);
            speed
        }
        Wave::Rarefaction { head, tail } => {
            prop_assert!(
                p <= l.s.p,
                "left rarefaction with p* = {p} > p_L = {}",
                l.s.p
            );
            prop_assert!(head <= tail && tail <= u + 64.0 * EPS * vs);
            check_isentropic(l, star_l, pi_l, 4.0 * EPS * pi_l, 1.0, vs)?;
            for frac in [0.0, 0.25, 0.5, 0.75, 1.0] {
                // Next to a vacuum the tail u* - c* may round to u*, the contact, and the
                // interpolation to just past it, into the right material: the left fan
                // ends at the contact, which `sample` gives to the left.
                let xi = (head + frac * (tail - head)).min(u);
                let (w, is_left) = rp.sample(xi);
                prop_assert!(is_left);
                let (pi, dpi) = shifted(l, w);
                check_isentropic(l, w, pi, dpi, 1.0, vs)?;
                // The fan is made of C- characteristics: u - c = xi.
                let c = (l.gamma * pi.max(0.0) / w.rho).sqrt();
                let dc = (l.gamma * dpi / w.rho).sqrt();
                prop_assert!((w.u - c - xi).abs() <= 64.0 * EPS * (vs + c + xi.abs()) + dc);
            }
            tail
        }
    };
    // Right wave.
    let inner_r = match rp.right_wave() {
        Wave::Shock { speed } => {
            prop_assert!(p > r.s.p, "right shock with p* = {p} <= p_R = {}", r.s.p);
            check_shock(r, star_r, speed, vs)?;
            let c_star = (r.gamma * (p + r.p_inf) / rho_r).sqrt();
            prop_assert!(r.s.u + r.c() <= speed + 64.0 * EPS * vs);
            prop_assert!(speed <= u + c_star + 64.0 * EPS * vs);
            speed
        }
        Wave::Rarefaction { head, tail } => {
            prop_assert!(
                p <= r.s.p,
                "right rarefaction with p* = {p} > p_R = {}",
                r.s.p
            );
            prop_assert!(tail <= head && u - 64.0 * EPS * vs <= tail);
            check_isentropic(r, star_r, pi_r, 4.0 * EPS * pi_r, -1.0, vs)?;
            for frac in [0.0, 0.25, 0.5, 0.75, 1.0] {
                // Next to a vacuum the tail u* + c* may round to u*, the contact (and the
                // interpolation to just before it), which `sample` gives to the left: the
                // right fan starts just after it.
                let xi = (tail + frac * (head - tail)).max(u.next_up());
                let (w, is_left) = rp.sample(xi);
                prop_assert!(!is_left);
                let (pi, dpi) = shifted(r, w);
                check_isentropic(r, w, pi, dpi, -1.0, vs)?;
                let c = (r.gamma * pi.max(0.0) / w.rho).sqrt();
                let dc = (r.gamma * dpi / w.rho).sqrt();
                prop_assert!((w.u + c - xi).abs() <= 64.0 * EPS * (vs + c + xi.abs()) + dc);
            }
            tail
        }
    };

    // The contact: the materials on their own sides (`sample` gives the contact itself
    // to the left), and the star states, with their common p and u, between the contact
    // and the inner waves. Next to a vacuum an inner wave may round onto the contact (or
    // to an adjacent double): then no double lies strictly between them, there is no
    // star region to sample on that side, and the fans' checks above reach the contact.
    prop_assert!(rp.sample(u).1 && !rp.sample(u.next_up()).1);
    let strictly_between = |a: f64, b: f64| {
        let m = 0.5 * (a + b);
        (a < m && m < b).then_some(m)
    };
    let wl = strictly_between(inner_l, u).map(|xi| rp.sample(xi));
    let wr = strictly_between(u, inner_r).map(|xi| rp.sample(xi));
    if let Some(wl) = wl {
        prop_assert_eq!(wl, (star_l, true));
    }
    if let Some(wr) = wr {
        prop_assert_eq!(wr, (star_r, false));
    }
    if let (Some((wl, _)), Some((wr, _))) = (wl, wr) {
        prop_assert_eq!(wl.p, wr.p);
        prop_assert_eq!(wl.u, wr.u);
    }
    // Far away, the initial states.
    prop_assert_eq!(rp.sample(f64::NEG_INFINITY), (l.s, true));
    prop_assert_eq!(rp.sample(f64::INFINITY), (r.s, false));
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Toro's tests.
// ---------------------------------------------------------------------------------------

/// Asserts `value` rounds to `printed` at the printed number of decimals.
fn assert_printed(what: &str, value: f64, printed: f64, decimals: i32) {
    let half_unit = 0.5 * 10f64.powi(-decimals);
    assert!(
        (value - printed).abs() <= half_unit,
        "{what} = {value}, Toro prints {printed} (+- {half_unit:e})"
    );
}

/// Toro's Table 4.1 (data) and Table 4.3 (star values), gamma = 1.4, p_inf = 0.
/// Columns: left, right, (p*, decimals), (u*, decimals), (rho*_L, rho*_R, decimals).
///
/// Test 5's data are, as Toro builds them, the right star state of test 3 and the left
/// star state of test 4; the table prints them rounded to six digits, see
/// [`toro_test_5_from_tests_3_and_4`].
#[allow(clippy::type_complexity)]
const TORO: [(
    (f64, f64, f64),
    (f64, f64, f64),
    (f64, i32),
    (f64, i32),
    (f64, f64, i32),
); 5] = [
    (
        (1.0, 0.0, 1.0),
        (0.125, 0.0, 0.1),
        (0.30313, 5),
        (0.92745, 5),
        (0.42632, 0.26557, 5),
    ),
    (
        (1.0, -2.0, 0.4),
        (1.0, 2.0, 0.4),
        (0.00189, 5),
        (0.00000, 5),
        (0.02185, 0.02185, 5),
    ),
    (
        (1.0, 0.0, 1000.0),
        (1.0, 0.0, 0.01),
        (460.894, 3),
        (19.5975, 4),
        (0.57506, 5.99924, 5),
    ),
    (
        (1.0, 0.0, 0.01),
        (1.0, 0.0, 100.0),
        (46.0950, 4),
        (-6.19633, 5),
        (5.99242, 0.57511, 5),
    ),
    (
        (5.99924, 19.5975, 460.894),
        (5.99242, -6.19633, 46.0950),
        (1691.64, 2),
        (8.68975, 5),
        (14.2823, 31.0426, 4),
    ),
];

fn ideal(s: GasState) -> Side {
    Side {
        s,
        gamma: 1.4,
        p_inf: 0.0,
    }
}

/// Asserts the star values of Toro's test `n` (1-based) for the data `left | right`.
fn assert_toro(n: usize, left: Side, right: Side) -> StiffenedGasRiemann {
    let (_, _, (p, dp), (u, du), (rl, rr, dr)) = TORO[n - 1];
    let rp = solve(left, right).unwrap();
    println!(
        "Toro test {n}: p* = {:.7e}, u* = {:.7e}, rho* = {:?}, {} iterations",
        rp.star_pressure(),
        rp.star_velocity(),
        rp.star_densities(),
        rp.iterations()
    );
    assert_printed(&format!("test {n} p*"), rp.star_pressure(), p, dp);
    assert_printed(&format!("test {n} u*"), rp.star_velocity(), u, du);
    let (rho_l, rho_r) = rp.star_densities();
    assert_printed(&format!("test {n} rho*_L"), rho_l, rl, dr);
    assert_printed(&format!("test {n} rho*_R"), rho_r, rr, dr);
    check_solution(&left, &right, &rp).unwrap();
    rp
}

/// Tests 1-4 from the data of Toro's Table 4.1, to the digits of Table 4.3.
#[test]
fn toro_ideal_gas_tests_1_to_4() {
    for (n, (l, r, ..)) in TORO.into_iter().enumerate().take(4) {
        assert_toro(n + 1, ideal(st(l.0, l.1, l.2)), ideal(st(r.0, r.1, r.2)));
    }
}

/// Test 5 is the collision of the shocks of tests 3 and 4. Toro's star values (Table
/// 4.3: p* = 1691.64, u* = 8.68975, rho* = 14.2823 | 31.0426) are those of the unrounded
/// data: from the six-digit data of Table 4.1 one gets p* = 1691.647 and u* = 8.689774,
/// which round differently. Both are asserted: the chained data to Toro's digits, the
/// printed data to the sensitivity of the solution to the rounding of the data (relative
/// data errors up to 5e-6 give star values that differ by 3e-6; 1e-5 is asserted).
#[test]
fn toro_test_5_from_tests_3_and_4() {
    let data = |n: usize| {
        let (l, r, ..) = TORO[n - 1];
        (ideal(st(l.0, l.1, l.2)), ideal(st(r.0, r.1, r.2)))
    };
    let (l3, r3) = data(3);
    let (l4, r4) = data(4);
    let t3 = assert_toro(3, l3, r3);
    let t4 = assert_toro(4, l4, r4);
    let left = ideal(st(
        t3.star_densities().1,
        t3.star_velocity(),
        t3.star_pressure(),
    ));
    let right = ideal(st(
        t4.star_densities().0,
        t4.star_velocity(),
        t4.star_pressure(),
    ));
    // The data of Table 4.1 are these, rounded.
    let (l5, r5) = data(5);
    for (a, b) in [
        (left.s.rho, l5.s.rho),
        (left.s.u, l5.s.u),
        (left.s.p, l5.s.p),
        (right.s.rho, r5.s.rho),
        (right.s.u, r5.s.u),
        (right.s.p, r5.s.p),
    ] {
        assert!((a - b).abs() <= 5e-6 * b.abs(), "{a} rounds to {b}");
    }
    let chained = assert_toro(5, left, right);
    let printed = solve(l5, r5).unwrap();
    check_solution(&l5, &r5, &printed).unwrap();
    println!(
        "Toro test 5 from the printed data: p* = {:.7e}, u* = {:.7e}, rho* = {:?}",
        printed.star_pressure(),
        printed.star_velocity(),
        printed.star_densities()
    );
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    assert!(rel(printed.star_pressure(), chained.star_pressure()) < 1e-5);
    assert!(rel(printed.star_velocity(), chained.star_velocity()) < 1e-5);
    assert!(rel(printed.star_densities().0, chained.star_densities().0) < 1e-5);
    assert!(rel(printed.star_densities().1, chained.star_densities().1) < 1e-5);
}

/// Toro's wave pattern of each test (Fig. 4.7 and §4.3.3).
#[test]
fn toro_wave_patterns() {
    let is_shock = |w: Wave| matches!(w, Wave::Shock { .. });
    let expected = [
        (false, true),
        (false, false),
        (false, true),
        (true, false),
        (true, true),
    ];
    for ((l, r, ..), (shock_l, shock_r)) in TORO.into_iter().zip(expected) {
        let rp = StiffenedGasRiemann::new(st(l.0, l.1, l.2), 1.4, 0.0, st(r.0, r.1, r.2), 1.4, 0.0)
            .unwrap();
        assert_eq!(
            (is_shock(rp.left_wave()), is_shock(rp.right_wave())),
            (shock_l, shock_r)
        );
    }
}

/// `profile` is `sample` at `(x - x0)/t`, and the initial data at `t = 0`.
#[test]
fn profile_samples_the_similarity_solution() {
    let rp = StiffenedGasRiemann::new(st(1.0, 0.0, 1.0), 1.4, 0.0, st(0.125, 0.0, 0.1), 1.4, 0.0)
        .unwrap();
    let xs: Vec<f64> = (0..100).map(|i| (i as f64 + 0.5) / 100.0).collect();
    let (x0, t) = (0.5, 0.25);
    let prof = rp.profile(x0, t, &xs);
    assert_eq!(prof.len(), xs.len());
    for (x, w) in xs.iter().zip(&prof) {
        assert_eq!(*w, rp.sample((x - x0) / t).0);
    }
    // Sod at t = 0.25 (Toro Fig. 4.7): rarefaction head (speed -c_L = -1.1832) at
    // x = 0.204, shock (speed 1.7522) at x = 0.938.
    assert_eq!(prof[19], rp.left());
    assert!(prof[21].rho < 1.0 && prof[21].rho > rp.star_densities().0);
    assert_eq!(prof[93].rho, rp.star_densities().1);
    assert_eq!(prof[94], rp.right());
    let initial = rp.profile(x0, 0.0, &xs);
    for (x, w) in xs.iter().zip(&initial) {
        assert_eq!(*w, if *x <= x0 { rp.left() } else { rp.right() });
    }
}

// ---------------------------------------------------------------------------------------
// Water–air shock tube.
// ---------------------------------------------------------------------------------------

/// Water (gamma 4.4, p_inf 6e8 Pa) at 1 GPa against air (gamma 1.4) at 1 bar.
#[test]
fn water_air_shock_tube() {
    let water = Side {
        s: st(1000.0, 0.0, 1e9),
        gamma: 4.4,
        p_inf: 6e8,
    };
    let air = Side {
        s: st(50.0, 0.0, 1e5),
        gamma: 1.4,
        p_inf: 0.0,
    };
    let rp = solve(water, air).unwrap();
    let p = rp.star_pressure();
    let u = rp.star_velocity();
    let (rho_l, rho_r) = rp.star_densities();
    println!(
        "water-air: p* = {p:.15e} Pa, u* = {u:.15e} m/s, rho*_L = {rho_l:.15e}, \
         rho*_R = {rho_r:.15e} kg/m^3 ({} iterations)",
        rp.iterations()
    );
    println!(
        "  left wave {:?}, right wave {:?}",
        rp.left_wave(),
        rp.right_wave()
    );
    // The expected pattern: a rarefaction into the water, a shock into the air.
    assert!(matches!(rp.left_wave(), Wave::Rarefaction { .. }));
    assert!(matches!(rp.right_wave(), Wave::Shock { .. }));
    check_solution(&water, &air, &rp).unwrap();

    // Cross-check p* with a bisection of the independently written pressure function,
    // on [p_min, p_L] (f(p_min) < 0 since no vacuum; f(p_L) > 0 since the air is shocked).
    let f = |p: f64| toro_pressure_function(&water, &air, p);
    let p_bis = bisection(f, 0.0, 1e9);
    println!("  bisection p* = {p_bis:.15e} Pa");
    // Both are roots to within a few ulps of p*: the bisection stops at adjacent doubles,
    // the Newton iteration at the rounding level of f (8 EPS of the velocity scale, which
    // divided by f' ~ 1/(rho c) is a few ulps of p*).
    assert!(
        (p - p_bis).abs() <= 64.0 * EPS * p,
        "Newton {p} vs bisection {p_bis}"
    );
    // u* from either wave at the bisection's p*: the difference in p* (a few ulps) moves
    // f_K by f_K' dp ~ dp/(rho c), far below the rounding of f (a few EPS of the velocity
    // scale), so 2^6 EPS of the velocity scale is asserted.
    let vs = velocity_scale(&water, &air);
    let u_from_left = water.s.u - toro_f(&water, p_bis);
    let u_from_right = air.s.u + toro_f(&air, p_bis);
    assert!(
        (u - u_from_left).abs() <= 64.0 * EPS * vs,
        "{u} vs {u_from_left}"
    );
    assert!(
        (u - u_from_right).abs() <= 64.0 * EPS * vs,
        "{u} vs {u_from_right}"
    );
    // Regression values (the ones reported with the solver), 8 significant digits.
    let close = |a: f64, b: f64| (a - b).abs() <= 5e-9 * b.abs();
    assert!(close(p, WATER_AIR.0), "p* = {p:e}");
    assert!(close(u, WATER_AIR.1), "u* = {u:e}");
    assert!(close(rho_l, WATER_AIR.2), "rho*_L = {rho_l:e}");
    assert!(close(rho_r, WATER_AIR.3), "rho*_R = {rho_r:e}");
}

/// `(p*, u*, rho*_L, rho*_R)` of the water–air shock tube, from this solver and the
/// bisection above.
const WATER_AIR: (f64, f64, f64, f64) = (
    1.41904772133302e7,
    4.826104121274743e2,
    8.044446322848424e2,
    2.881680626340929e2,
);

// ---------------------------------------------------------------------------------------
// Stiffened gases: deterministic cases for each wave pattern, tension, vacuum.
// ---------------------------------------------------------------------------------------

fn water(rho: f64, u: f64, p: f64) -> Side {
    Side {
        s: st(rho, u, p),
        gamma: 4.4,
        p_inf: 6e8,
    }
}

fn air(rho: f64, u: f64, p: f64) -> Side {
    Side {
        s: st(rho, u, p),
        gamma: 1.4,
        p_inf: 0.0,
    }
}

/// The four wave patterns between water and air, each checked against RH, isentropes
/// and the contact conditions.
#[test]
fn water_air_wave_patterns() {
    let is_shock = |w: Wave| matches!(w, Wave::Shock { .. });
    let cases = [
        // (left, right, left wave is a shock, right wave is a shock)
        (water(1000.0, 100.0, 1e5), air(1.2, -100.0, 1e5), true, true),
        (water(1000.0, -1.0, 1e6), air(1.2, 300.0, 1e6), false, false),
        (air(1.2, 0.0, 1e7), water(1000.0, 0.0, 1e5), false, true),
        (water(1000.0, 0.0, 1e5), air(10.0, 0.0, 1e7), true, false),
    ];
    for (l, r, shock_l, shock_r) in cases {
        let rp = solve(l, r).unwrap();
        assert_eq!(is_shock(rp.left_wave()), shock_l, "{rp:?}");
        assert_eq!(is_shock(rp.right_wave()), shock_r, "{rp:?}");
        check_solution(&l, &r, &rp).unwrap();
    }
}

/// Water pulled apart goes into tension: p* < 0 is admissible while p* + p_inf > 0.
#[test]
fn water_in_tension_has_a_negative_star_pressure() {
    let (l, r) = (water(1000.0, -10.0, 1e5), water(1000.0, 10.0, 1e5));
    let rp = solve(l, r).unwrap();
    let p = rp.star_pressure();
    // Acoustic estimate: p* = p - rho c du/2 with c = sqrt(4.4 (6e8 + 1e5)/1000) = 1625 m/s.
    let acoustic = 1e5 - 1000.0 * (4.4f64 * (6e8 + 1e5) / 1000.0).sqrt() * 10.0;
    assert!(p < 0.0 && p + 6e8 > 0.0, "p* = {p}");
    assert!(
        (p - acoustic).abs() < 0.01 * acoustic.abs(),
        "p* = {p}, acoustic {acoustic}"
    );
    assert_eq!(rp.star_velocity(), 0.0);
    check_solution(&l, &r, &rp).unwrap();
    // Pulled much harder, the water itself would cavitate (p + p_inf -> 0): no solution.
    let rp = solve(water(1000.0, -2000.0, 1e5), water(1000.0, 2000.0, 1e5));
    assert_vacuum(rp);
}

fn assert_vacuum(result: solidfluid::Result<StiffenedGasRiemann>) {
    match result {
        Err(Error::NonPhysicalState(e)) => {
            assert_eq!(e.variable, "u_R - u_L");
            assert!(e.to_string().contains("vacuum"), "{e}");
        }
        other => panic!("expected a vacuum error, got {other:?}"),
    }
}

/// The pressure-positivity condition of two ideal gases (Toro (4.40)):
/// `u_R - u_L < 2 c_L/(gamma - 1) + 2 c_R/(gamma - 1)`; on either side of it.
#[test]
fn vacuum_generation_is_an_error() {
    // Toro's test 2 data, c = sqrt(1.4 * 0.4) on both sides: the critical jump is 10 c.
    let c = (1.4f64 * 0.4).sqrt();
    let critical = 2.0 * 2.0 * c / 0.4;
    for du in [1.0001 * critical, 2.0 * critical, 20.0] {
        assert_vacuum(solve(
            ideal(st(1.0, -du / 2.0, 0.4)),
            ideal(st(1.0, du / 2.0, 0.4)),
        ));
    }
    // Just below the limit the star pressure is tiny and positive, and still exact.
    let (l, r) = (
        ideal(st(1.0, -0.4995 * critical, 0.4)),
        ideal(st(1.0, 0.4995 * critical, 0.4)),
    );
    let rp = solve(l, r).unwrap();
    assert!(
        rp.star_pressure() > 0.0 && rp.star_pressure() < 1e-12,
        "{rp:?}"
    );
    check_solution(&l, &r, &rp).unwrap();
    // Water and air pulled apart: the air (smaller p_inf) reaches p = 0 first, at
    // u_R - u_L = 2 c_air/0.4 - f_water(0) = 1707.8 + 0.06 m/s.
    let c_air = (1.4f64 * 1e5 / 1.2).sqrt();
    let limit = 2.0 * c_air / 0.4 - toro_f(&water(1000.0, 0.0, 1e5), 0.0);
    assert_vacuum(solve(water(1000.0, 0.0, 1e5), air(1.2, 1.001 * limit, 1e5)));
    let (l, r) = (water(1000.0, 0.0, 1e5), air(1.2, 0.999 * limit, 1e5));
    let rp = solve(l, r).unwrap();
    assert!(rp.star_pressure() > 0.0 && rp.star_pressure() < 1e5);
    check_solution(&l, &r, &rp).unwrap();
}

/// Every parameter is checked and named in the error.
#[test]
fn bad_input_is_rejected_naming_the_parameter() {
    let ok = (st(1.0, 0.0, 1e5), 1.4, 0.0, st(1000.0, 0.0, 1e5), 4.4, 6e8);
    let named = |args: (GasState, f64, f64, GasState, f64, f64)| match StiffenedGasRiemann::new(
        args.0, args.1, args.2, args.3, args.4, args.5,
    ) {
        Err(Error::InvalidParameter { parameter, .. }) => parameter,
        other => panic!("expected InvalidParameter for {args:?}, got {other:?}"),
    };
    assert!(StiffenedGasRiemann::new(ok.0, ok.1, ok.2, ok.3, ok.4, ok.5).is_ok());
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    for bad in [-1.0, 0.0, nan, inf] {
        assert_eq!(
            named((st(bad, 0.0, 1e5), ok.1, ok.2, ok.3, ok.4, ok.5)),
            "left.rho"
        );
        assert_eq!(
            named((ok.0, ok.1, ok.2, st(bad, 0.0, 1e5), ok.4, ok.5)),
            "right.rho"
        );
    }
    for bad in [nan, inf, -inf] {
        assert_eq!(
            named((st(1.0, bad, 1e5), ok.1, ok.2, ok.3, ok.4, ok.5)),
            "left.u"
        );
        assert_eq!(
            named((ok.0, ok.1, ok.2, st(1.0, bad, 1e5), ok.4, ok.5)),
            "right.u"
        );
        assert_eq!(
            named((st(1.0, 0.0, bad), ok.1, ok.2, ok.3, ok.4, ok.5)),
            "left.p"
        );
        assert_eq!(
            named((ok.0, ok.1, ok.2, st(1.0, 0.0, bad), ok.4, ok.5)),
            "right.p"
        );
    }
    // p + p_inf <= 0.
    assert_eq!(
        named((st(1.0, 0.0, 0.0), ok.1, ok.2, ok.3, ok.4, ok.5)),
        "left.p"
    );
    assert_eq!(
        named((st(1.0, 0.0, -1.0), ok.1, ok.2, ok.3, ok.4, ok.5)),
        "left.p"
    );
    assert_eq!(
        named((ok.0, ok.1, ok.2, st(1000.0, 0.0, -6e8), ok.4, ok.5)),
        "right.p"
    );
    assert_eq!(
        named((ok.0, ok.1, ok.2, st(1000.0, 0.0, -7e8), ok.4, ok.5)),
        "right.p"
    );
    for bad in [1.0, 0.5, -1.4, nan, inf] {
        assert_eq!(named((ok.0, bad, ok.2, ok.3, ok.4, ok.5)), "gamma_l");
        assert_eq!(named((ok.0, ok.1, ok.2, ok.3, bad, ok.5)), "gamma_r");
    }
    for bad in [-1.0, nan, inf] {
        assert_eq!(named((ok.0, ok.1, bad, ok.3, ok.4, ok.5)), "p_inf_l");
        assert_eq!(named((ok.0, ok.1, ok.2, ok.3, ok.4, bad)), "p_inf_r");
    }
    // Finite velocities whose difference overflows.
    assert_eq!(
        named((
            st(1.0, -f64::MAX, 1e5),
            ok.1,
            ok.2,
            st(1000.0, f64::MAX, 1e5),
            ok.4,
            ok.5
        )),
        "right.u - left.u"
    );
}

// ---------------------------------------------------------------------------------------
// Random stiffened-gas pairs.
// ---------------------------------------------------------------------------------------

/// One side: gamma in [1.05, 5], p_inf = 0 (ideal gas) or 1e3 .. 1e10 Pa (log-uniform),
/// rho 1e-2 .. 1e4 kg/m^3, p + p_inf 1e2 .. 1e11 Pa (so p < 0 in tension when p_inf is
/// large), u = M c with M in [-3, 3].
fn side() -> impl Strategy<Value = Side> {
    (
        1.05f64..5.0,
        prop_oneof![Just(0.0), (3.0f64..10.0).prop_map(|x| 10f64.powf(x))],
        -2.0f64..4.0,
        2.0f64..11.0,
        -3.0f64..3.0,
    )
        .prop_map(|(gamma, p_inf, log_rho, log_pi, mach)| {
            let rho = 10f64.powf(log_rho);
            let p = 10f64.powf(log_pi) - p_inf;
            let c = (gamma * (p + p_inf) / rho).sqrt();
            Side {
                s: st(rho, mach * c, p),
                gamma,
                p_inf,
            }
        })
}

/// The number of random cases: `PROPTEST_CASES` if set (`ProptestConfig::with_cases`
/// alone would override it), else `default`.
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|n| n.parse().ok())
        .unwrap_or(default)
}

/// The lowest admissible star pressure, `-min(p_inf,L, p_inf,R)`.
fn p_min(l: &Side, r: &Side) -> f64 {
    -l.p_inf.min(r.p_inf)
}

fn mirror(s: &Side) -> Side {
    Side {
        s: st(s.s.rho, -s.s.u, s.s.p),
        ..*s
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(4000)))]

    /// Every solution satisfies RH across its shocks, the isentrope and Riemann invariant
    /// across its rarefactions, and p, u continuity across the contact; the solver reports
    /// vacuum exactly when the independently written pressure function has no root above
    /// p_min (f(p_min) >= 0), up to its rounding (`2^6 EPS` of the velocity scale).
    #[test]
    fn random_pairs_satisfy_the_jump_relations((l, r) in (side(), side())) {
        let vs = velocity_scale(&l, &r);
        let f_min = toro_pressure_function(&l, &r, p_min(&l, &r));
        match solve(l, r) {
            Ok(rp) => {
                prop_assert!(f_min <= 64.0 * EPS * vs, "solved although f(p_min) = {f_min:e}");
                check_solution(&l, &r, &rp)?;
            }
            Err(Error::NonPhysicalState(e)) => {
                prop_assert_eq!(e.variable.as_ref(), "u_R - u_L");
                prop_assert!(f_min >= -64.0 * EPS * vs, "vacuum reported, f(p_min) = {f_min:e}");
            }
            Err(other) => prop_assert!(false, "unexpected error {other}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(2000)))]

    /// Mirroring the problem (swap the sides, negate the velocities) mirrors the solution:
    /// p*(mirror) = p*, u*(mirror) = -u*, the star densities swap, and the state at -xi is
    /// the mirrored state at xi, with the materials swapped. The two solves round the
    /// same sums in another order, and may stop one Newton step apart, so agreement is
    /// asserted to `2^8 EPS` of each variable's scale.
    #[test]
    fn mirroring_mirrors_the_solution((l, r) in (side(), side()), fracs in prop::collection::vec(0.0f64..1.0, 8)) {
        let (ml, mr) = (mirror(&r), mirror(&l));
        match (solve(l, r), solve(ml, mr)) {
            (Ok(a), Ok(b)) => {
                let vs = velocity_scale(&l, &r);
                let p_scale = a.star_pressure().abs() + l.p_inf.max(r.p_inf);
                let tol = 256.0 * EPS;
                prop_assert!((a.star_pressure() - b.star_pressure()).abs() <= tol * p_scale);
                prop_assert!((a.star_velocity() + b.star_velocity()).abs() <= tol * vs);
                let (al, ar) = a.star_densities();
                let (bl, br) = b.star_densities();
                prop_assert!((al - br).abs() <= tol * al && (ar - bl).abs() <= tol * ar);
                // Sample across the whole wave pattern (the fastest waves are within
                // |u| + c of the initial and star states, bounded by 4 vs here).
                for f in fracs {
                    let xi = (2.0 * f - 1.0) * 4.0 * vs;
                    let (wa, left_a) = a.sample(xi);
                    let (wb, left_b) = b.sample(-xi);
                    prop_assert_eq!(left_a, !left_b);
                    let eos = if left_a { &l } else { &r };
                    let p_scale = wa.p.abs() + eos.p_inf;
                    prop_assert!((wa.rho - wb.rho).abs() <= tol * wa.rho, "rho {wa:?} {wb:?}");
                    prop_assert!((wa.u + wb.u).abs() <= tol * vs, "u {wa:?} {wb:?}");
                    prop_assert!((wa.p - wb.p).abs() <= tol * p_scale, "p {wa:?} {wb:?}");
                }
            }
            (Err(_), Err(_)) => {}
            (a, b) => prop_assert!(false, "one solved, the other not: {a:?} / {b:?}"),
        }
    }
}

/// A case found by the random test: the left gas (gamma 1.05, p_inf 1e3) rarefies almost
/// to vacuum against a right gas in deep tension (p_inf 2.6e8, p + p_inf = 100), which is
/// shocked. p* + p_inf,L is about 1e-41 Pa, far below the rounding of p* = -1000 Pa: the
/// shifted pressures keep it, and the star density follows the isentrope.
#[test]
fn near_vacuum_against_a_stiff_gas_in_tension() {
    let l = Side {
        s: st(0.045622421690739226, 0.0, 7076.764970596985),
        gamma: 1.05,
        p_inf: 1000.0,
    };
    let r = Side {
        s: st(1.0, 0.0, -255675662.0916998),
        gamma: 1.05,
        p_inf: 255675762.0916998,
    };
    let rp = solve(l, r).unwrap();
    let (pi_l, pi_r) = rp.star_shifted_pressures();
    println!(
        "near vacuum: p* = {:e}, p* + p_inf = {pi_l:e} | {pi_r:e}, rho* = {:?}",
        rp.star_pressure(),
        rp.star_densities()
    );
    assert!(pi_l > 0.0 && pi_l < 1e-30, "{pi_l:e}");
    assert_eq!(rp.star_pressure(), -1000.0);
    assert!(matches!(rp.left_wave(), Wave::Rarefaction { .. }));
    assert!(matches!(rp.right_wave(), Wave::Shock { .. }));
    // rho*_L = rho_L (pi*/pi_L)^(1/gamma).
    let rho_l = rp.star_densities().0;
    let expected = l.s.rho * (pi_l / l.pi()).powf(1.0 / l.gamma);
    assert!((rho_l - expected).abs() <= 1e-13 * expected);
    check_solution(&l, &r, &rp).unwrap();
}

/// A case found by the random test: two rarefactions pull an ideal gas with gamma 1.053
/// to within 0.5 m/s (of a velocity jump of 2028 m/s) of its vacuum, against a stiffened
/// gas (p_inf 2546 Pa) that still has p + p_inf = 2546 Pa at p = 0. Near q = p + 0 Pa the
/// pressure function grows like q^0.025, and its root is at p* = 1e-125 Pa: 440 halvings
/// below the bracket's upper end 1.45e7 Pa, where every Newton step from above overshoots
/// below zero. The iteration used to stop after 400 steps; its geometric bisection needs
/// about a dozen.
#[test]
fn double_rarefaction_to_within_half_a_metre_per_second_of_vacuum() {
    let l = Side {
        s: st(346.26607450989434, 65.81964367025282, 224336.26838950318),
        gamma: 1.0533303670283187,
        p_inf: 0.0,
    };
    let r = Side {
        s: st(24.363980223946488, 2093.4830209043066, 14543341.786536353),
        gamma: 3.7240677443544588,
        p_inf: 2545.7057169617997,
    };
    // The vacuum condition: f(p_min = 0) = f_L(0) + f_R(0) + u_R - u_L < 0, where
    // f_L(0) = -2 c_L/(gamma_L - 1) is the left escape speed but f_R(0) is not the right one.
    let f0 = toro_pressure_function(&l, &r, 0.0);
    assert!(f0 < -0.5 && f0 > -0.51, "f(0) = {f0}");
    assert!(toro_f(&r, 0.0) > -2.0 * r.c() / (r.gamma - 1.0) + 40.0);
    let rp = solve(l, r).unwrap();
    let p = rp.star_pressure();
    assert!(p > 1e-127 && p < 1e-123, "p* = {p:e}");
    assert!(rp.iterations() <= 60, "{} iterations", rp.iterations());
    assert!(matches!(rp.left_wave(), Wave::Rarefaction { .. }));
    assert!(matches!(rp.right_wave(), Wave::Rarefaction { .. }));
    check_solution(&l, &r, &rp).unwrap();
    // The independent pressure function changes sign at adjacent-ish doubles around p*.
    assert!(toro_pressure_function(&l, &r, 0.99 * p) < 0.0);
    assert!(toro_pressure_function(&l, &r, 1.01 * p) > 0.0);
}

/// Closer still to the vacuum condition the root falls below the smallest positive double
/// (5e-324 Pa): with gamma 1.05 the pressure function rises by 1.6e-8 of the escape speed
/// between p = 0 and p = 5e-324 Pa. That star state is not representable: an error, not a
/// wrong solution; a jump a little further from the limit solves exactly.
#[test]
fn a_star_state_closer_to_vacuum_than_f64_resolves_is_an_error() {
    let gas = |u: f64| Side {
        s: st(1.0, u, 1e5),
        gamma: 1.05,
        p_inf: 0.0,
    };
    let escape = 2.0 * gas(0.0).c() / 0.05;
    let tiny = f64::from_bits(1);
    // `below`: the velocity jump is (2 - below) escape speeds, and the root
    // p* = 1e5 (below/2)^42 Pa: unrepresentable, subnormal (1e-315), normal.
    for (below, representable) in [(1e-9, false), (4.8e-8, true), (1e-7, true), (1e-3, true)] {
        let (l, r) = (gas(0.0), gas((2.0 - below) * escape));
        let f0 = toro_pressure_function(&l, &r, 0.0);
        assert!(f0 < 0.0, "f(0) = {f0}");
        assert_eq!(toro_pressure_function(&l, &r, tiny) < 0.0, representable);
        match solve(l, r) {
            Ok(rp) => {
                assert!(representable, "{rp:?}");
                let p = rp.star_pressure();
                assert!(p >= tiny);
                // The independent pressure function changes sign at p*, to rounding.
                let vs = velocity_scale(&l, &r);
                let f = |p: f64| toro_pressure_function(&l, &r, p);
                assert!(
                    f(p).abs() <= 64.0 * EPS * vs
                        || (f(p.next_down()) < 0.0 && f(p.next_up()) > 0.0),
                    "f(p* = {p:e}) = {:e}",
                    f(p)
                );
                if p.is_normal() {
                    check_solution(&l, &r, &rp).unwrap();
                } else {
                    // (The relative tolerances of check_solution do not hold for a
                    // subnormal p*, whose rounding is absolute, 2^-1075 Pa.)
                    assert!(p > 1e-316 && p < 1e-314, "p* = {p:e}");
                }
            }
            Err(Error::NonPhysicalState(e)) => {
                assert!(!representable);
                assert_eq!(e.variable, "u_R - u_L");
                assert!(e.to_string().contains("f64 resolves"), "{e}");
            }
            Err(other) => panic!("unexpected error {other}"),
        }
    }
}
