//! Plastic relaxation of the cobasis toward the von Mises yield surface
//! (`src/relax/plastic.rs`, model spec §5), on Wilkins' aluminium (`mu = 24.8` GPa,
//! `rho_0 = 2700`, `sigma_Y = 297.6` MPa) and air.
//!
//! Every deviator below is recomputed from the relaxed stored state by the test itself:
//! `S = -mu (rho_s/rho_0) [dev(Gbar^2) - dev(Gbar)]` on the full 3×3 cobasis, independent
//! of the operator's principal-space arithmetic. The exact relaxation path (20) is
//! integrated here by an independent RK4 in `ln b` to judge the operator's variants.
//!
//! Measured (release build), with `eps` the trial strain of `b = exp(2 eps sqrt(3/2) n)`
//! (yield at `eps ≈ 0.4%`), worst case over the Lode angle (1° steps) and `j = 0.97, 1,
//! 1.03`:
//! - direction of the instantaneous (radial-return) end point vs the end point of the exact
//!   path (ODE variant, `tau0 = 1e-15 s`, `dt = 1e-8 s`), relative difference of the two
//!   final deviators (both on the yield surface, so this is the chord of the angle between
//!   them): 0.40% (0.23°) at `eps = 0.5%`, 1.93% (1.11°) at `eps = 1%`, 8.06% (4.62°) at
//!   `eps = 3%`; zero (1e-13) for axisymmetric trial states, where the path is straight.
//!   Spec §5.6 quotes about 1.5% at 1% and 6–8% at 3%.
//! - the ODE variant's end point in that limit vs the RK4 path: 2.8e-5, 3.2e-4 and 1.8e-3
//!   at 0.5%, 1% and 3%: the ODE variant does follow the exact path.
//! - closed form (25) vs the exact path over one step (`n = 1`, trial strain 1.002–1.3×
//!   the yield strain, `tau0/dt` in `1e-5..1`): `|S_25 - S_exact|` at most 0.57 of the
//!   bound `(3|c|_inf + 2|c|_inf^2) |Delta S|` derived in
//!   `closed_form_matches_the_ode_where_the_strain_is_small`, i.e. at most 1.6% of the
//!   change `Delta S` over the step (0.3% of `|S_0|`).
//! - the ODE variant's own integration error over one step: up to 6.2% of `|Delta S|`
//!   when the step relaxes the excess only partly (few sub-steps), 2e-5 when it relaxes
//!   it fully; in the first regime it dominates the (25)-vs-ODE difference (up to 7.0% of
//!   `|Delta S|`).

use nalgebra::{Matrix2, Matrix3, SVector};
use proptest::prelude::*;
use solidfluid::eos::HydroEos;
use solidfluid::model::{Model, SolidFluid};
use solidfluid::relax::{
    PlasticRelaxation, PlasticVariant, Relaxation, Svd2, principal_deviator, stretches_for_deviator,
};
use solidfluid::shear::ShearEnergy;
use solidfluid::tensor::{double_dot, finger_tensor};
use solidfluid::{Error, Solid, presets};
use std::f64::consts::PI;

type State = SVector<f64, 13>;
type Prim = SVector<f64, 12>;

const MU: f64 = 24.8e9;
const RHO0: f64 = 2700.0;
const YIELD: f64 = 297.6e6;
/// `2/3 sigma_Y^2`, the yield value of `S:S`.
const LIMIT2: f64 = 2.0 / 3.0 * YIELD * YIELD;

fn model() -> SolidFluid {
    let al: Solid = presets::aluminium_wilkins();
    SolidFluid::new(al, presets::air())
}

fn elastic_model() -> SolidFluid {
    let al: Solid = presets::aluminium_wilkins();
    SolidFluid::new(al.elastic(), presets::air())
}

fn rot(a: f64) -> Matrix2<f64> {
    let (s, c) = a.sin_cos();
    Matrix2::new(c, -s, s, c)
}

/// A cell: the 2×2 block `R(phi) diag(j(1+e0), j(1+e1)) R(theta)`, `C3 = j(1+e2)`.
#[derive(Debug, Clone, Copy)]
struct Cell {
    alpha: f64,
    j: f64,
    e: [f64; 3],
    phi: f64,
    theta: f64,
    /// `None`: `rho_s = rho_0 det E` (pure-solid consistent); `Some(f)`: `rho_s = f rho_0`.
    density: Option<f64>,
    rho_g: f64,
    u: f64,
    v: f64,
    p_s: f64,
    p_g: f64,
}

impl Cell {
    fn block(&self) -> Matrix2<f64> {
        let (l1, l2) = (self.j * (1.0 + self.e[0]), self.j * (1.0 + self.e[1]));
        rot(self.phi) * Matrix2::new(l1, 0.0, 0.0, l2) * rot(self.theta)
    }

    fn prim(&self) -> Prim {
        let b = self.block();
        let c3 = self.j * (1.0 + self.e[2]);
        let rho_s = match self.density {
            None => RHO0 * c3 * b.determinant(),
            Some(f) => f * RHO0,
        };
        SVector::from([
            self.alpha,
            rho_s,
            self.rho_g,
            self.u,
            self.v,
            self.p_s,
            self.p_g,
            b[(0, 0)],
            b[(0, 1)],
            b[(1, 0)],
            b[(1, 1)],
            c3,
        ])
    }

    fn state(&self, model: &SolidFluid) -> State {
        model.state(&model.local(&self.prim()).expect("admissible cell"))
    }
}

fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (lo.log10()..hi.log10()).prop_map(|l| 10f64.powf(l))
}

fn alphas() -> impl Strategy<Value = f64> {
    prop_oneof![
        1e-6f64..1.0 - 1e-6,
        log_uniform(1e-6, 1e-2),
        log_uniform(1e-6, 1e-2).prop_map(|x| 1.0 - x),
    ]
}

/// Random admissible cells whose stretches lie within `±amp` of a common `j`, with the
/// unstrained case among them.
fn cells(amp: f64) -> BoxedStrategy<Cell> {
    cells_with(amp, 0.0, true)
}

/// Cells inside the yield surface (with a margin for the round-off of `S:S`), strains
/// within `±0.4%`, the unstrained state among them.
fn elastic_cells() -> BoxedStrategy<Cell> {
    let m = model();
    cells(0.004)
        .prop_filter("elastic", move |c| {
            s_dot_s(&m, &c.state(&m)) <= LIMIT2 * (1.0 - 1e-9)
        })
        .boxed()
}

/// Cells beyond yield (`S:S > 2/3 sigma_Y^2`), strains within `±3%`.
fn plastic_cells() -> BoxedStrategy<Cell> {
    let m = model();
    cells_with(0.03, 0.0, false)
        .prop_filter("beyond yield", move |c| {
            s_dot_s(&m, &c.state(&m)) > LIMIT2 * (1.0 + 1e-9)
        })
        .boxed()
}

fn cells_with(amp: f64, min: f64, unstrained: bool) -> BoxedStrategy<Cell> {
    let strained = (min..1.0, proptest::array::uniform3(-1.0f64..1.0))
        .prop_map(move |(s, u)| u.map(|x| amp * s * x));
    let strain = if unstrained {
        prop_oneof![1 => Just([0.0; 3]), 9 => strained].boxed()
    } else {
        strained.boxed()
    };
    (
        alphas(),
        0.9f64..1.1,
        strain,
        -PI..PI,
        -PI..PI,
        prop_oneof![Just(None), (0.85f64..1.15).prop_map(Some)],
        0.5f64..50.0,
        (-500.0f64..500.0, -500.0f64..500.0),
        (-5e8f64..5e9, 1e4f64..1e7),
    )
        .prop_map(
            |(alpha, j, e, phi, theta, density, rho_g, (u, v), (p_s, p_g))| Cell {
                alpha,
                j,
                e,
                phi,
                theta,
                density,
                rho_g,
                u,
                v,
                p_s,
                p_g,
            },
        )
        .boxed()
}

fn variants() -> impl Strategy<Value = PlasticVariant<f64>> {
    prop_oneof![
        Just(PlasticVariant::Instantaneous),
        log_uniform(1e-16, 1e-4).prop_map(|tau0| PlasticVariant::SmallStrain { tau0 }),
        (log_uniform(1e-16, 1e-4), 0.3f64..3.0)
            .prop_map(|(tau0, exponent)| PlasticVariant::Ode { tau0, exponent }),
    ]
}

fn op(v: PlasticVariant<f64>) -> PlasticRelaxation<f64> {
    PlasticRelaxation::new(v).expect("valid variant")
}

/// `s` relaxed over `dt` in `calls` equal calls; the state after each call.
fn relax_path(
    model: &SolidFluid,
    v: PlasticVariant<f64>,
    s: &State,
    dt: f64,
    calls: usize,
) -> Vec<State> {
    let op = op(v);
    let mut s = *s;
    (0..calls)
        .map(|_| {
            op.relax(model, &mut s, dt / calls as f64)
                .expect("relaxation succeeds");
            s
        })
        .collect()
}

fn relaxed(model: &SolidFluid, v: PlasticVariant<f64>, s: &State, dt: f64) -> State {
    relax_path(model, v, s, dt, 1)[0]
}

fn cobasis(s: &State) -> Matrix3<f64> {
    Matrix3::new(s[6], s[8], 0.0, s[7], s[9], 0.0, 0.0, 0.0, s[10])
}

fn det_e(s: &State) -> f64 {
    s[10] * (s[6] * s[9] - s[8] * s[7])
}

/// The solid deviator of a stored state, from the full cobasis.
fn deviator(model: &SolidFluid, s: &State) -> Matrix3<f64> {
    model
        .solid()
        .shear()
        .deviatoric_stress(s[0] / s[5], &finger_tensor(&cobasis(s)))
}

fn s_dot_s(model: &SolidFluid, s: &State) -> f64 {
    let d = deviator(model, s);
    double_dot(&d, &d)
}

fn norm(m: &Matrix3<f64>) -> f64 {
    double_dot(m, m).sqrt()
}

fn shear_energy(model: &SolidFluid, s: &State) -> f64 {
    model
        .solid()
        .shear()
        .specific_energy(&finger_tensor(&cobasis(s)))
}

fn same_bits(a: &State, b: &State, range: impl IntoIterator<Item = usize>) -> bool {
    range.into_iter().all(|k| a[k].to_bits() == b[k].to_bits())
}

/// Unimodular stretches `b` (the eigenvalues of `Gbar`) and `mu r` of a stored state, by
/// the operator's own SVD (tested on its own below).
fn stretches(s: &State) -> ([f64; 3], f64) {
    let svd = Svd2::new(s[6], s[8], s[7], s[9]);
    let k = [svd.values.0, svd.values.1, s[10]].map(|l| l * l);
    let x = (k[0] * k[1] * k[2]).cbrt();
    (k.map(|v| v / x), MU * s[0] / s[5] / RHO0)
}

// --- An independent integration of the relaxation path (20) in principal space. ---

/// `S_a(b)` of spec §5.3, written out again here.
fn dev_b(b: [f64; 3], mu_r: f64) -> [f64; 3] {
    let w = b.map(|x| x * x - x);
    let mean = (w[0] + w[1] + w[2]) / 3.0;
    w.map(|x| -mu_r * (x - mean))
}

fn sq(s: [f64; 3]) -> f64 {
    s[0] * s[0] + s[1] * s[1] + s[2] * s[2]
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    sq([a[0] - b[0], a[1] - b[1], a[2] - b[2]]).sqrt()
}

/// One RK4 step of `d ln b_a/dt = rate(b) S_a(b)/(mu r)` (that is (20) with `2 a mu r = 1`).
fn rk4(lb: [f64; 3], h: f64, mu_r: f64, rate: &dyn Fn([f64; 3]) -> f64) -> [f64; 3] {
    let f = |lb: [f64; 3]| {
        let b = lb.map(f64::exp);
        let r = rate(b);
        dev_b(b, mu_r).map(|x| r * x / mu_r)
    };
    let add = |a: [f64; 3], k: [f64; 3], c: f64| std::array::from_fn(|i| a[i] + c * k[i]);
    let k1 = f(lb);
    let k2 = f(add(lb, k1, h / 2.0));
    let k3 = f(add(lb, k2, h / 2.0));
    let k4 = f(add(lb, k3, h));
    std::array::from_fn(|a| lb[a] + h / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]))
}

/// The end point of the exact path from `b0` (the instantaneous limit of (20)): the path in
/// pseudo-time, `d ln b/ds = S(b)/(mu r)`, stopped where `S:S = 2/3 sigma_Y^2`.
fn path_end(b0: [f64; 3], mu_r: f64) -> [f64; 3] {
    let one = |_: [f64; 3]| 1.0;
    let below = |lb: [f64; 3]| sq(dev_b(lb.map(f64::exp), mu_r)) < LIMIT2;
    let mut lb = b0.map(f64::ln);
    let h = 1e-3;
    for _ in 0..100_000 {
        if below(rk4(lb, h, mu_r, &one)) {
            let (mut lo, mut hi) = (0.0, h);
            for _ in 0..80 {
                let mid = 0.5 * (lo + hi);
                if below(rk4(lb, mid, mu_r, &one)) {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            return rk4(lb, lo, mu_r, &one).map(f64::exp);
        }
        lb = rk4(lb, h, mu_r, &one);
    }
    panic!("the path did not reach the yield surface")
}

/// (20) with `n = 1`, `1/tau = (S:S/mu^2 - xi^2)/tau0`, over `dt` by RK4 in `steps` steps.
fn exact_n1(b0: [f64; 3], mu_r: f64, tau0: f64, dt: f64, steps: usize) -> [f64; 3] {
    let rate = |b: [f64; 3]| ((sq(dev_b(b, mu_r)) - LIMIT2) / (MU * MU)).max(0.0) / tau0;
    let mut lb = b0.map(f64::ln);
    for _ in 0..steps {
        lb = rk4(lb, dt / steps as f64, mu_r, &rate);
    }
    lb.map(f64::exp)
}

/// A pure-solid trial state with the unimodular stretches
/// `b = exp(2 eps sqrt(3/2) n(psi))` (spec §5.6), `n(psi)` the unit deviatoric direction of
/// Lode-type angle `psi`, volume stretch `j`, and the 2×2 block rotated by `phi`, `theta`.
fn trial(model: &SolidFluid, eps: f64, psi: f64, j: f64, phi: f64, theta: f64) -> State {
    let e1 = [2.0, -1.0, -1.0].map(|x: f64| x / 6f64.sqrt());
    let e2 = [0.0, 1.0, -1.0].map(|x: f64| x / 2f64.sqrt());
    let b: [f64; 3] = std::array::from_fn(|a| {
        (2.0 * eps * 1.5f64.sqrt() * (psi.cos() * e1[a] + psi.sin() * e2[a])).exp()
    });
    let l = b.map(|x| j * x.sqrt());
    let block = rot(phi) * Matrix2::new(l[0], 0.0, 0.0, l[1]) * rot(theta);
    let w = SVector::from([
        1.0 - 1e-6,
        RHO0 * l[0] * l[1] * l[2],
        1.2,
        0.0,
        0.0,
        1e8,
        1e5,
        block[(0, 0)],
        block[(0, 1)],
        block[(1, 0)],
        block[(1, 1)],
        l[2],
    ]);
    model.state(&model.local(&w).expect("admissible trial state"))
}

/// Relative difference of the final principal deviators of the ODE variant in the limit
/// `tau0 -> 0` and of the instantaneous (radial-return) variant, and the ODE variant's
/// distance to the independently integrated exact path, for one trial state.
fn direction_difference(model: &SolidFluid, s0: &State) -> (f64, f64) {
    let ode = relaxed(
        model,
        PlasticVariant::Ode {
            tau0: 1e-15,
            exponent: 1.0,
        },
        s0,
        1e-8,
    );
    let rr = relaxed(model, PlasticVariant::Instantaneous, s0, 1e-8);
    let (a, b) = (deviator(model, &rr), deviator(model, &ode));
    let (b0, mu_r) = stretches(s0);
    let exact = dev_b(path_end(b0, mu_r), mu_r);
    let ode_p = dev_b(stretches(&ode).0, mu_r);
    (
        norm(&(a - b)) / norm(&a),
        dist(ode_p, exact) / sq(exact).sqrt(),
    )
}

// --- 1. The closed-form 2×2 SVD. ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// `compose(values)` gives the matrix back; `s1 >= |s2|`, `s2 >= 0` iff `det >= 0`,
    /// `s1 s2 = det`.
    #[test]
    fn svd2_reproduces_the_matrix(m in proptest::array::uniform4(-2.0f64..2.0), scale in log_uniform(1e-3, 1e3)) {
        let [a, b, c, d] = m.map(|x| x * scale);
        let n = (a * a + b * b + c * c + d * d).sqrt();
        prop_assume!(n > 1e-6 * scale);
        let svd = Svd2::new(a, b, c, d);
        let (s1, s2) = svd.values;
        let (ra, rb, rc, rd) = svd.compose(s1, s2);
        let err = ((ra - a).powi(2) + (rb - b).powi(2) + (rc - c).powi(2) + (rd - d).powi(2)).sqrt();
        prop_assert!(err <= 1e-14 * n, "error {err:e} of norm {n:e}: {svd:?}");
        // The angles, which `compose` does not use: R(phi) diag(s1, s2) R(theta) is the matrix.
        let m = rot(svd.phi()) * Matrix2::new(s1, 0.0, 0.0, s2) * rot(svd.theta());
        let err = (m - Matrix2::new(a, b, c, d)).norm();
        prop_assert!(err <= 1e-14 * n, "angles: error {err:e} of norm {n:e}: {svd:?}");
        prop_assert!(s1 >= s2.abs(), "{svd:?}");
        let det = a * d - b * c;
        prop_assert!((s1 * s2 - det).abs() <= 1e-14 * n * n, "s1 s2 = {} vs det {det}", s1 * s2);
        if det > 1e-12 * n * n {
            prop_assert!(s2 >= 0.0, "det {det} > 0 but {svd:?}");
        }
        if det < -1e-12 * n * n {
            prop_assert!(s2 < 0.0, "det {det} < 0 but {svd:?}");
        }
    }

    /// On the cobasis blocks of this file, `R(phi) diag(l1, l2) R(theta)`, the values are
    /// `(max, min)` of `l1, l2`.
    #[test]
    fn svd2_recovers_the_stretches(cell in cells(0.03)) {
        let b = cell.block();
        let svd = Svd2::new(b[(0, 0)], b[(0, 1)], b[(1, 0)], b[(1, 1)]);
        let (l1, l2) = (cell.j * (1.0 + cell.e[0]), cell.j * (1.0 + cell.e[1]));
        prop_assert!((svd.values.0 - l1.max(l2)).abs() <= 1e-14 * l1.max(l2), "{svd:?} vs {l1}, {l2}");
        prop_assert!((svd.values.1 - l1.min(l2)).abs() <= 1e-14 * l1.max(l2), "{svd:?} vs {l1}, {l2}");
    }
}

#[test]
fn svd2_of_degenerate_matrices() {
    let cases: [(f64, f64, f64, f64); 8] = [
        (1.0, 0.0, 0.0, 1.0),
        (2.0, 0.0, 0.0, 2.0),
        (0.6, -0.8, 0.8, 0.6),
        (1.0, 2.0, 2.0, 4.0),
        (0.0, 0.0, 0.0, 3.0),
        (1.0, 0.0, 0.0, -1.0),
        (0.0, 1.0, 1.0, 0.0),
        (1e-300, 0.0, 0.0, 1e-300),
    ];
    for (a, b, c, d) in cases {
        let svd = Svd2::new(a, b, c, d);
        let (s1, s2) = svd.values;
        let (ra, rb, rc, rd) = svd.compose(s1, s2);
        let n = (a * a + b * b + c * c + d * d).sqrt();
        let err =
            ((ra - a).powi(2) + (rb - b).powi(2) + (rc - c).powi(2) + (rd - d).powi(2)).sqrt();
        assert!(
            err <= 1e-14 * n,
            "[[{a}, {b}], [{c}, {d}]]: {svd:?}, error {err:e}"
        );
        assert!(s1 >= s2.abs());
        if a * d - b * c >= 0.0 {
            assert!(s2 >= 0.0, "[[{a}, {b}], [{c}, {d}]]: {svd:?}");
        }
    }
}

// --- 2. Elastic states. ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// A state inside the yield surface is left untouched, bit for bit, by every variant
    /// (the unstrained state included).
    #[test]
    fn elastic_states_are_untouched(cell in elastic_cells(), v in variants(), dt in log_uniform(1e-10, 1e-6)) {
        let m = model();
        let s0 = cell.state(&m);
        prop_assume!(s_dot_s(&m, &s0) <= LIMIT2 * (1.0 - 1e-9));
        for op in [op(v), op(v).skipping_below(0.5).unwrap()] {
            let mut s = s0;
            op.relax(&m, &mut s, dt).unwrap();
            prop_assert!(same_bits(&s, &s0, 0..13), "{v:?} changed\n{s0}\ninto\n{s}");
        }
    }
}

// --- 3. Instantaneous variant: radial return. ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// A state beyond yield ends on the yield surface, with its deviator scaled radially;
    /// applying the operator again changes nothing beyond round-off.
    #[test]
    fn instantaneous_return_is_radial_onto_the_yield_surface(cell in plastic_cells(), dt in log_uniform(1e-10, 1e-6)) {
        let m = model();
        let s0 = cell.state(&m);
        let d0 = deviator(&m, &s0);
        prop_assume!(double_dot(&d0, &d0) > LIMIT2 * (1.0 + 1e-9));
        let s1 = relaxed(&m, PlasticVariant::Instantaneous, &s0, dt);
        let d1 = deviator(&m, &s1);
        let f = double_dot(&d1, &d1) / LIMIT2 - 1.0;
        prop_assert!(f.abs() <= 1e-10, "S:S/(2/3 Y^2) - 1 = {f:e}");
        let k = double_dot(&d1, &d0) / double_dot(&d0, &d0);
        let off = norm(&(d1 - d0 * k)) / norm(&d1);
        prop_assert!(off <= 1e-9, "not radial: {off:e}\nS0 = {d0}\nSf = {d1}");
        prop_assert!((k - (LIMIT2 / double_dot(&d0, &d0)).sqrt()).abs() <= 1e-10);

        // The deviator the model reports, and the one of the principal values.
        let local = m.local(&m.prim(&s1).unwrap()).unwrap();
        let (s11, s12) = local.solid_deviator();
        prop_assert!((s11 - d1[(0, 0)]).abs() <= 1e-9 * norm(&d1) && (s12 - d1[(0, 1)]).abs() <= 1e-9 * norm(&d1));
        let (b, mu_r) = stretches(&s1);
        let p = principal_deviator(b, mu_r);
        prop_assert!((sq(p) / LIMIT2 - 1.0).abs() <= 1e-10, "principal S:S off by {:e}", sq(p) / LIMIT2 - 1.0);

        // Idempotent up to round-off.
        let s2 = relaxed(&m, PlasticVariant::Instantaneous, &s1, dt);
        for k in 6..11 {
            prop_assert!((s2[k] - s1[k]).abs() <= 1e-13 * cell.j, "component {k}: {} -> {}", s1[k], s2[k]);
        }
    }
}

// --- 4. What the relaxation keeps, and plastic heating. ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// `det E` (the solid density) is unchanged to round-off; masses, momenta, total and
    /// phase energies and `alpha_s` bit for bit; the shear energy released goes into the
    /// hydrodynamic energy, so `p_s` does not decrease.
    #[test]
    fn relaxation_keeps_density_mass_momentum_energy_and_heats(cell in cells(0.03), v in variants(), dt in log_uniform(1e-10, 1e-6)) {
        let m = model();
        let s0 = cell.state(&m);
        let s1 = relaxed(&m, v, &s0, dt);
        let (det0, det1) = (det_e(&s0), det_e(&s1));
        prop_assert!((det1 - det0).abs() <= 1e-13 * det0, "det E {det0} -> {det1}");
        prop_assert!(same_bits(&s1, &s0, (0..6).chain(11..13)), "{s0}\n->\n{s1}");

        let (w0, w1) = (m.prim(&s0).unwrap(), m.prim(&s1).unwrap());
        let (ee0, ee1) = (shear_energy(&m, &s0), shear_energy(&m, &s1));
        let e_s = s0[11] / s0[0];
        // e^h = e_s - e^e: the hydrodynamic energy gains what the shear energy loses.
        let eos = m.solid().eos();
        let gained = eos.internal_energy(w1[1], w1[5]) - eos.internal_energy(w0[1], w0[5]);
        prop_assert!((gained - (ee0 - ee1)).abs() <= 1e-13 * e_s, "e^h gained {gained:e}, e^e lost {:e}", ee0 - ee1);
        prop_assert!(ee1 <= ee0 + 1e-13 * e_s, "shear energy grew: {ee0:e} -> {ee1:e}");
        let p_scale = w0[5] + eos.gamma() * eos.p_inf();
        prop_assert!(w1[5] >= w0[5] - 1e-13 * p_scale, "p_s fell: {} -> {}", w0[5], w1[5]);
        if s_dot_s(&m, &s1) < s_dot_s(&m, &s0) * (1.0 - 1e-6) {
            prop_assert!(w1[5] > w0[5], "relaxed without heating: p_s {} -> {}", w0[5], w1[5]);
        }
        // The fluid is not touched.
        prop_assert!(w1[6].to_bits() == w0[6].to_bits() && w1[2].to_bits() == w0[2].to_bits());
    }
}

// --- 5. ODE variant: the Lyapunov function (21) and the stiff limit. ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// `S:S` never increases along the relaxation and never falls below the yield value,
    /// whether the step is taken in 1, 2, 4 or 8 calls.
    #[test]
    fn ode_variant_decreases_s_dot_s_along_the_path(
        cell in plastic_cells(),
        tau_over_dt in log_uniform(1e-9, 1.0),
        exponent in 0.3f64..3.0,
        dt in log_uniform(1e-10, 1e-6),
    ) {
        let m = model();
        let s0 = cell.state(&m);
        let q0 = s_dot_s(&m, &s0);
        prop_assume!(q0 > LIMIT2 * (1.0 + 1e-9));
        let v = PlasticVariant::Ode { tau0: tau_over_dt * dt, exponent };
        let mut ends = Vec::new();
        for calls in [1, 2, 4, 8] {
            let mut prev = q0;
            for (k, s) in relax_path(&m, v, &s0, dt, calls).iter().enumerate() {
                let q = s_dot_s(&m, s);
                prop_assert!(q <= prev * (1.0 + 1e-11), "{calls} calls, call {k}: S:S rose {prev:e} -> {q:e}");
                prop_assert!(q >= LIMIT2 * (1.0 - 1e-11), "{calls} calls, call {k}: below yield, S:S/limit = {}", q / LIMIT2);
                prev = q;
            }
            ends.push(prev);
        }
        // The splits integrate the same ODE: their end points agree to the integrator's
        // accuracy. A sub-step changes the excess of S:S by about 10% at the rate frozen at
        // its start (`∝ excess^n`), so its change is off by about `0.05 n` of itself, plus
        // `0.025` for the update being explicit in S; the first-order error does not shrink
        // with more sub-steps. Measured: 1 call vs 64 calls differ by at most 0.96 of
        // `(0.05 n + 0.025) (S:S_0 - S:S_1)`, e.g. 10.6% of the change for n = 2.6.
        let tol = 2.0 * (0.05 * exponent + 0.025) * (q0 - ends[0]) + 1e-11 * q0;
        for q in &ends[1..] {
            prop_assert!((q - ends[0]).abs() <= tol, "ends {ends:?} from {q0:e}");
        }
    }

    /// With `tau0/dt -> 0` and `n <= 1` the ODE variant ends on the yield surface.
    #[test]
    fn ode_variant_with_fast_relaxation_lands_on_the_yield_surface(
        cell in plastic_cells(),
        tau_over_dt in log_uniform(1e-12, 1e-7),
        exponent in prop_oneof![Just(1.0f64), 0.3f64..1.0],
        dt in log_uniform(1e-10, 1e-6),
    ) {
        let m = model();
        let s0 = cell.state(&m);
        prop_assume!(s_dot_s(&m, &s0) > LIMIT2 * (1.0 + 1e-9));
        for (tau0, dt) in [(1e-15, 1e-8), (tau_over_dt * dt, dt)] {
            let s1 = relaxed(&m, PlasticVariant::Ode { tau0, exponent }, &s0, dt);
            let f = s_dot_s(&m, &s1) / LIMIT2 - 1.0;
            prop_assert!(f.abs() <= 1e-8, "tau0 {tau0:e}, dt {dt:e}, n {exponent}: S:S/limit - 1 = {f:e}");
        }
    }
}

// --- 6. The variants agree as tau0 -> 0 (up to the direction of the ODE end point). ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// `SmallStrain { tau0 }` with `tau0/dt -> 0` gives the instantaneous result.
    #[test]
    fn small_strain_variant_tends_to_the_instantaneous_one(
        cell in plastic_cells(),
        tau_over_dt in log_uniform(1e-12, 1e-8),
        dt in log_uniform(1e-10, 1e-6),
    ) {
        let m = model();
        let s0 = cell.state(&m);
        prop_assume!(s_dot_s(&m, &s0) > LIMIT2 * (1.0 + 1e-9));
        let inst = deviator(&m, &relaxed(&m, PlasticVariant::Instantaneous, &s0, dt));
        let small = deviator(&m, &relaxed(&m, PlasticVariant::SmallStrain { tau0: tau_over_dt * dt }, &s0, dt));
        let d = norm(&(small - inst)) / norm(&inst);
        prop_assert!(d <= 1e-6, "relative difference {d:e}");
    }
}

/// The approach is monotone in `tau0/dt` and has reached the instantaneous result once
/// `exp(-2 xi^2 dt/tau0)` is negligible.
#[test]
fn small_strain_variant_converges_as_tau0_over_dt_falls() {
    let m = model();
    let dt = 1e-8;
    for (eps, psi) in [(0.005, 0.3), (0.01, 1.2), (0.03, 2.5)] {
        let s0 = trial(&m, eps, psi, 1.01, 0.4, -0.9);
        let inst = deviator(&m, &relaxed(&m, PlasticVariant::Instantaneous, &s0, dt));
        let mut prev = f64::INFINITY;
        for k in 0..8 {
            let tau0 = dt * 10f64.powi(-k);
            let small = deviator(
                &m,
                &relaxed(&m, PlasticVariant::SmallStrain { tau0 }, &s0, dt),
            );
            let d = norm(&(small - inst)) / norm(&inst);
            assert!(
                d <= prev.max(1e-13),
                "eps {eps}, tau0/dt 1e-{k}: {d:e} after {prev:e}"
            );
            prev = d;
        }
        assert!(prev <= 1e-12, "eps {eps}: {prev:e} at tau0/dt = 1e-7");
    }
}

/// Spec §5.6: the radial return approximates the direction of the exact path's end point.
/// Worst case over the Lode angle and `j = 0.97, 1, 1.03` (measured): relative difference
/// of the final deviators (ODE variant with `tau0 = 1e-15 s`, `dt = 1e-8 s`, against the
/// instantaneous variant) 0.40% at `eps = 0.5%`, 1.93% (1.11°) at `eps = 1%`, 8.06%
/// (4.62°) at `eps = 3%`; the ODE variant itself stays within 3.2e-4 (1%) and 1.8e-3 (3%)
/// of the independently integrated exact path.
#[test]
fn radial_return_direction_differs_little_from_the_exact_path() {
    let m = model();
    let mut worst = Vec::new();
    for eps in [0.005, 0.01, 0.03] {
        let (mut rr, mut ode) = (0.0f64, 0.0f64);
        for j in [0.97, 1.0, 1.03] {
            for k in 0..72 {
                let s0 = trial(&m, eps, k as f64 * PI / 36.0, j, 0.3, -0.7);
                let (d, e) = direction_difference(&m, &s0);
                rr = rr.max(d);
                ode = ode.max(e);
            }
        }
        assert!(
            ode <= 0.05 * rr,
            "eps {eps}: ODE end point {ode:e} off the exact path, radial return {rr:e}"
        );
        worst.push(rr);
    }
    assert!(worst[1] < 0.02, "eps 1%: {:e}", worst[1]);
    assert!(
        worst[0] < worst[1] && worst[1] < worst[2],
        "not growing with the strain: {worst:?}"
    );
    assert!(worst[2] > 0.05 && worst[2] < 0.1, "eps 3%: {:e}", worst[2]);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// For trial strains up to 1% the radial return's direction is within 2% of the exact
    /// path's end point (the ODE variant in the limit `tau0 -> 0`), and that ODE end point
    /// is on the yield surface.
    #[test]
    fn radial_return_direction_is_within_two_percent_up_to_one_percent_strain(
        eps in 0.0035f64..0.01,
        psi in -PI..PI,
        j in 0.97f64..1.03,
        phi in -PI..PI,
        theta in -PI..PI,
    ) {
        let m = model();
        let s0 = trial(&m, eps, psi, j, phi, theta);
        prop_assume!(s_dot_s(&m, &s0) > LIMIT2 * (1.0 + 1e-9));
        let (d, e) = direction_difference(&m, &s0);
        prop_assert!(d < 0.02, "eps {eps}: radial return differs by {d:e}");
        prop_assert!(e < 1e-3, "eps {eps}: ODE end point {e:e} off the exact path");
    }
}

// --- 7. The closed form (25) against the integration of (20). ---

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100))]

    /// Where the strain is small the closed form (25) follows (20).
    ///
    /// Tolerance. Along (20) with `2 a mu r = 1` and `b = 1 + c`,
    /// `dS/dt = -(1/tau) dev((2b - 1) b o S) = -(1/tau) [S + dev((3c + 2c^2) o S)]`,
    /// while (25) solves `dS/dt = -(1/tau) S` with the same `1/tau(S:S)`. The neglected
    /// term has norm `<= (3|c|_inf + 2|c|_inf^2) |S|/tau`; integrated over the step (the flow
    /// contracts the difference) it is bounded by `(3|c|_inf + 2|c|_inf^2) |Delta S|` with
    /// `Delta S` the change over the step (`|c|` only falls along the path). Measured: at
    /// most 0.57 of that bound, 1.6% of `|Delta S|`, for trial strains up to 1.3× yield.
    ///
    /// The ODE variant adds its own integration error: sub-steps change the excess of
    /// `S:S` by about 10% at a frozen rate (`∝` the excess for `n = 1`), so a sub-step's
    /// change is off by up to about half of that, 5%, plus `h/tau/2 <= 2.5%` from the
    /// update being explicit in `S`: `0.075 |Delta S|`. Measured: up to 6.2% of `|Delta S|`
    /// when the step relaxes the excess only partly (`2 xi^2 dt/tau0 ~ 0.1..1`), 2e-5 once
    /// it relaxes it fully, and 1e-12..1e-10 for RK4 (2000 steps) against 4000.
    #[test]
    fn closed_form_matches_the_ode_where_the_strain_is_small(
        over in 1.002f64..1.3,
        psi in -PI..PI,
        j in 0.97f64..1.03,
        tau_over_dt in log_uniform(1e-5, 1.0),
    ) {
        let m = model();
        let dt = 1e-8;
        let tau0 = tau_over_dt * dt;
        // The trial strain `over` times (about) the yield strain.
        let s0 = trial(&m, 0.004 * over, psi, j, 0.2, 1.1);
        prop_assume!(s_dot_s(&m, &s0) > LIMIT2 * (1.0 + 1e-6));
        let (b0, mu_r) = stretches(&s0);
        let c_inf = b0.iter().fold(0.0f64, |a, x| a.max((x - 1.0).abs()));
        let exact = dev_b(exact_n1(b0, mu_r, tau0, dt, 2000), mu_r);
        let s_0 = dev_b(b0, mu_r);
        let change = dist(s_0, exact);
        let round = 1e-11 * sq(s_0).sqrt();
        let closed = dev_b(stretches(&relaxed(&m, PlasticVariant::SmallStrain { tau0 }, &s0, dt)).0, mu_r);
        let ode = dev_b(stretches(&relaxed(&m, PlasticVariant::Ode { tau0, exponent: 1.0 }, &s0, dt)).0, mu_r);
        let model_bound = (3.0 * c_inf + 2.0 * c_inf * c_inf) * change;
        let integrator_bound = 0.075 * change;
        prop_assert!(dist(closed, exact) <= model_bound + round,
            "(25) vs exact: {:e} of |dS| = {change:e}, bound {:e}", dist(closed, exact) / change, model_bound / change);
        prop_assert!(dist(ode, exact) <= integrator_bound + round,
            "ODE variant vs exact: {:e} of |dS|", dist(ode, exact) / change);
        prop_assert!(dist(closed, ode) <= model_bound + integrator_bound + round,
            "(25) vs ODE variant: {:e} of |dS|", dist(closed, ode) / change);
        // Both relax, neither overshoots the yield surface.
        for s in [closed, ode] {
            prop_assert!(sq(s) <= sq(s_0) && sq(s) >= LIMIT2 * (1.0 - 1e-11));
        }
    }
}

// --- 8. Parameters and the cells the operator skips. ---

#[test]
fn new_rejects_bad_parameters_by_name() {
    let rejected = |v: PlasticVariant<f64>, name: &str| match PlasticRelaxation::new(v) {
        Err(Error::InvalidParameter { parameter, .. }) => {
            assert_eq!(parameter, name, "{v:?}");
            let msg = PlasticRelaxation::new(v).unwrap_err().to_string();
            assert!(msg.contains(name), "{msg}");
        }
        other => panic!("{v:?}: expected InvalidParameter({name}), got {other:?}"),
    };
    for bad in [0.0, -0.0, -1e-9, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        rejected(PlasticVariant::SmallStrain { tau0: bad }, "tau0");
        rejected(
            PlasticVariant::Ode {
                tau0: bad,
                exponent: 1.0,
            },
            "tau0",
        );
        rejected(
            PlasticVariant::Ode {
                tau0: 1e-9,
                exponent: bad,
            },
            "exponent",
        );
    }
    for v in [
        PlasticVariant::Instantaneous,
        PlasticVariant::SmallStrain { tau0: 1e-300 },
        PlasticVariant::Ode {
            tau0: 1e-9,
            exponent: 0.5,
        },
    ] {
        assert_eq!(PlasticRelaxation::new(v).unwrap().variant(), v);
    }
}

#[test]
fn skipping_below_takes_a_fraction_in_zero_one() {
    let base = op(PlasticVariant::Instantaneous);
    for bad in [-1e-12, -1.0, 1.0, 1.5, f64::NAN, f64::INFINITY] {
        match base.skipping_below(bad) {
            Err(Error::InvalidParameter { parameter, .. }) => assert_eq!(parameter, "alpha_min"),
            other => panic!("alpha_min = {bad}: {other:?}"),
        }
    }
    for ok in [0.0, 1e-6, 0.5, 1.0 - 1e-12] {
        assert!(base.skipping_below(ok).is_ok(), "alpha_min = {ok}");
    }

    // A cell beyond yield is skipped below alpha_min and relaxed at or above it.
    let m = model();
    let op = base.skipping_below(0.3).unwrap();
    for (alpha, skipped) in [(1e-6, true), (0.2999, true), (0.3, false), (0.9, false)] {
        let cell = Cell {
            alpha,
            j: 1.0,
            e: [0.02, -0.01, 0.0],
            phi: 0.3,
            theta: -0.2,
            density: None,
            rho_g: 1.2,
            u: 0.0,
            v: 0.0,
            p_s: 1e5,
            p_g: 1e5,
        };
        let s0 = cell.state(&m);
        let mut s = s0;
        op.relax(&m, &mut s, 1e-8).unwrap();
        assert_eq!(same_bits(&s, &s0, 0..13), skipped, "alpha {alpha}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// A solid without yield strength is never relaxed.
    #[test]
    fn elastic_solid_is_untouched(cell in cells(0.03), v in variants(), dt in log_uniform(1e-10, 1e-6)) {
        let m = elastic_model();
        let s0 = cell.state(&m);
        let mut s = s0;
        op(v).relax(&m, &mut s, dt).unwrap();
        prop_assert!(same_bits(&s, &s0, 0..13));
    }
}

/// Spec §5.5: `lambda_af = sign(lambda_ai) (...)^(1/3) sqrt(b_af)`. A cobasis whose 2×2
/// block and `C3` are both reflected (`det E > 0`, admitted by the model) must keep its
/// orientation: the relaxed cobasis stays within the strain of the trial one.
///
/// Fails (plastic.rs lines 245 and 280–287): `Svd2` returns `s2 < 0` for the reflected
/// block and `lambda_3 = C3 < 0`, but `lf = scale * sqrt(b_f)` drops the signs, so
/// `C3 = -1` comes back as `+1.00` and the block as its reflection (the stress and
/// `det E` are right, the cobasis jumps by O(1)).
#[test]

fn reflected_cobasis_keeps_its_orientation() {
    let m = model();
    let block = rot(0.4) * Matrix2::new(-1.01, 0.0, 0.0, 0.99) * rot(-0.2);
    let c3 = -1.0;
    let w = SVector::from([
        0.5,
        RHO0 * c3 * block.determinant(),
        1.2,
        0.0,
        0.0,
        1e8,
        1e5,
        block[(0, 0)],
        block[(0, 1)],
        block[(1, 0)],
        block[(1, 1)],
        c3,
    ]);
    let s0 = m.state(&m.local(&w).unwrap());
    assert!(s_dot_s(&m, &s0) > LIMIT2);
    for v in [
        PlasticVariant::Instantaneous,
        PlasticVariant::SmallStrain { tau0: 1e-15 },
        PlasticVariant::Ode {
            tau0: 1e-15,
            exponent: 1.0,
        },
    ] {
        let s1 = relaxed(&m, v, &s0, 1e-8);
        assert!((s_dot_s(&m, &s1) / LIMIT2 - 1.0).abs() <= 1e-8);
        for k in 6..11 {
            assert!(
                (s1[k] - s0[k]).abs() <= 0.05,
                "{v:?}: component {k} jumped {} -> {}",
                s0[k],
                s1[k]
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// (52)–(53) from a strongly distorted start near the turning point `b_a = 1/2` of
    /// `b_a^2 - b_a` (where the Newton Jacobian nearly vanishes) still finds the stretches
    /// of a target on the yield surface: the principal deviator of the result is the
    /// target (to its rounding scale), on the unstrained state's branch `b_a > 1/2`.
    /// Found in the 2D plate impact, where a fragment's trial stretches reached 0.57.
    #[test]
    fn stretches_from_a_start_near_the_turning_point(
        b1 in 0.501f64..0.6,
        b2 in 0.501f64..3.0,
        dir in 0.0f64..(2.0 * PI),
    ) {
        prop_assume!(b1 * b2 < 1.99);
        let mu_r = 43.3e9;
        let sigma_y = 600e6;
        // A trace-free target of norm sqrt(2/3) sigma_Y in principal axes.
        let (c, s) = (dir.cos(), dir.sin());
        let e1 = [2.0 / 6f64.sqrt(), -1.0 / 6f64.sqrt(), -1.0 / 6f64.sqrt()];
        let e2 = [0.0, 1.0 / 2f64.sqrt(), -1.0 / 2f64.sqrt()];
        let k = (2.0f64 / 3.0).sqrt() * sigma_y;
        let target = [0, 1, 2].map(|a| k * (c * e1[a] + s * e2[a]));
        let start = [b1, b2, 1.0 / (b1 * b2)];
        let b = stretches_for_deviator(target, mu_r, start).unwrap();
        let got = principal_deviator(b, mu_r);
        let bmax = b[0].max(b[1]).max(b[2]);
        for a in 0..3 {
            prop_assert!(b[a] > 0.5);
            prop_assert!((got[a] - target[a]).abs() <= 64.0 * f64::EPSILON * mu_r * bmax * bmax);
        }
        prop_assert!((b[0] * b[1] * b[2] - 1.0).abs() < 1e-14);
    }
}
