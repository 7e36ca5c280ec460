//! Properties of the stiffened-gas EOS over its admissible domain.

use proptest::prelude::*;
use solidfluid::eos::{HydroEos, StiffenedGas};
use solidfluid::{Error, StateError};

/// gamma in (1, 6], p_inf = 0 (ideal gas) or up to 5e10 Pa.
fn eos() -> impl Strategy<Value = StiffenedGas> {
    (1.01f64..6.0, prop_oneof![Just(0.0), 1.0e5f64..5.0e10])
        .prop_map(|(g, pinf)| StiffenedGas::new(g, pinf).unwrap())
}

/// Density spread over seven decades, 1e-3 to 1e4 kg/m^3.
fn density() -> impl Strategy<Value = f64> {
    (-3.0f64..4.0).prop_map(|x| 10f64.powf(x))
}

/// An admissible pressure: p + p_inf spread over 1e2 .. 1e11 Pa.
fn admissible(eos: &StiffenedGas) -> impl Strategy<Value = f64> + use<> {
    let pinf = eos.p_inf();
    (2.0f64..11.0).prop_map(move |x| 10f64.powf(x) - pinf)
}

fn state() -> impl Strategy<Value = (StiffenedGas, f64, f64)> {
    (eos(), density()).prop_flat_map(|(e, rho)| (Just(e), Just(rho), admissible(&e)))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// p(rho, e(rho, p)) = p and e(rho, p(rho, e)) = e, to round-off of p + p_inf.
    #[test]
    fn pressure_energy_round_trip((eos, rho, p) in state()) {
        let e = eos.internal_energy(rho, p);
        let p2 = eos.pressure(rho, e);
        let scale = p.abs() + eos.gamma() * eos.p_inf();
        prop_assert!((p2 - p).abs() <= 8.0 * f64::EPSILON * scale, "p {p} -> {p2}");
        let e2 = eos.internal_energy(rho, p2);
        prop_assert!((e2 - e).abs() <= 8.0 * f64::EPSILON * e.abs());
    }

    /// c^2 is real, positive and equals the thermodynamic identity
    /// c^2 = (dp/drho)_e + p/rho^2 (dp/de)_rho, evaluated by central differences of p(rho, e).
    #[test]
    fn sound_speed_is_positive_and_thermodynamic((eos, rho, p) in state()) {
        let c2 = eos.sound_speed_sq(rho, p);
        prop_assert!(c2.is_finite() && c2 > 0.0);
        prop_assert!(eos.try_sound_speed(rho, p).unwrap() > 0.0);
        let e = eos.internal_energy(rho, p);
        let (hr, he) = (1e-6 * rho, 1e-6 * e.abs());
        let dp_drho = (eos.pressure(rho + hr, e) - eos.pressure(rho - hr, e)) / (2.0 * hr);
        let dp_de = (eos.pressure(rho, e + he) - eos.pressure(rho, e - he)) / (2.0 * he);
        let c2_fd = dp_drho + p / (rho * rho) * dp_de;
        // Both finite differences are exact for p linear in rho and e, up to rounding of
        // p + gamma p_inf (about 1e-16 / 1e-6 relative).
        let tol = 1e-8 * (p.abs() + eos.gamma() * eos.p_inf()) / rho;
        prop_assert!((c2_fd - c2).abs() <= tol, "c2 {c2} vs {c2_fd}");
        // The bulk modulus K = rho c^2 by the same identity (its closed form has no
        // division by rho).
        let k = eos.bulk_modulus(rho, p);
        prop_assert!((k - rho * c2_fd).abs() <= tol * rho, "K {k} vs rho c2 {}", rho * c2_fd);
    }

    /// The isentrope through (rho, p) has slope c^2 and obeys de = p/rho^2 drho.
    #[test]
    fn isentrope_has_slope_c2_and_zero_heat((eos, rho, p) in state()) {
        let h = 1e-5 * rho;
        let pp = eos.isentropic_pressure(rho, p, rho + h);
        let pm = eos.isentropic_pressure(rho, p, rho - h);
        let slope = (pp - pm) / (2.0 * h);
        let c2 = eos.sound_speed_sq(rho, p);
        // Truncation O(h^2) plus the rounding of the `- p_inf` inside each evaluation.
        let rounding = 4.0 * f64::EPSILON * (pp.abs() + eos.p_inf()) / h;
        prop_assert!((slope - c2).abs() <= 1e-7 * c2 + rounding, "slope {slope} vs c2 {c2}");
        // First law along the isentrope, trapezoidal over [rho - h, rho + h]: the error is
        // O(h^2) of the curvature of p, bounded here by 1e-8 of e's scale.
        let de = eos.internal_energy(rho + h, pp) - eos.internal_energy(rho - h, pm);
        let work = 0.5 * (pp / ((rho + h) * (rho + h)) + pm / ((rho - h) * (rho - h))) * 2.0 * h;
        let scale = (p.abs() + eos.gamma() * eos.p_inf()) / rho * 2.0 * h / rho;
        prop_assert!((de - work).abs() <= 1e-8 * scale.max(f64::MIN_POSITIVE));
    }

    /// rho e is affine in p with the advertised slope and offset.
    #[test]
    fn energy_is_affine_in_pressure((eos, rho, p) in state()) {
        let law = eos.affine_energy(rho);
        let rho_e = rho * eos.internal_energy(rho, p);
        // Both sides round the sum p + gamma p_inf: the error scales with its summands.
        let summands = (p.abs() + eos.gamma() * eos.p_inf()) / (eos.gamma() - 1.0);
        prop_assert!((law.energy_per_volume(p) - rho_e).abs() <= 8.0 * f64::EPSILON * summands);
        prop_assert!((law.pressure(rho_e) - p).abs()
            <= 8.0 * f64::EPSILON * (p.abs() + eos.gamma() * eos.p_inf()));
    }

    /// The stiff relaxation path of one phase satisfies (55) with p_I = p_f, and the
    /// derivative of the expansion matches a central difference.
    #[test]
    fn relaxed_expansion_satisfies_eq_55(((eos, rho, p), pf_exp) in (state(), 2.0f64..11.0)) {
        let pf = 10f64.powf(pf_exp) - eos.p_inf();
        let vi = 1.0 / rho;
        let (x, dx) = eos.relaxed_expansion(rho, p, pf);
        let vf = vi * (1.0 + x);
        prop_assert!(vf > 0.0);
        let ei = eos.internal_energy(rho, p);
        let ef = eos.internal_energy(1.0 / vf, pf);
        let residual = ef - ei + pf * (vf - vi);
        let scale = ei.abs() + ef.abs() + (pf * (vf - vi)).abs();
        // v_f = v_i (1 + x) is rounded to eps v_i (1 + |x|) here in the test; e_f and the
        // work term are linear in v_f with slope (pf + gamma p_inf)/(gamma - 1) + pf.
        let vf_rounding = f64::EPSILON * vi * (1.0 + x.abs())
            * ((pf.abs() + eos.gamma() * eos.p_inf()) / (eos.gamma() - 1.0) + pf.abs());
        prop_assert!(residual.abs() <= 32.0 * f64::EPSILON * scale + 4.0 * vf_rounding, "residual {residual}");
        let h = 1e-6 * (pf + eos.p_inf());
        let fd = (eos.relaxed_expansion(rho, p, pf + h).0 - eos.relaxed_expansion(rho, p, pf - h).0) / (2.0 * h);
        prop_assert!(dx < 0.0);
        // Truncation O(h^2) plus the rounding of p_f + p_inf in each evaluation.
        let rounding = 8.0 * f64::EPSILON * (1.0 + x.abs()) * (pf.abs() + eos.gamma() * eos.p_inf())
            / (pf + eos.p_inf()) / h;
        prop_assert!((fd - dx).abs() <= 1e-6 * dx.abs() + rounding, "dx {dx} vs {fd}");
    }

    /// Inadmissible states are rejected by the checked calls, naming the variable.
    #[test]
    fn inadmissible_states_are_rejected(
        (eos, rho) in (eos(), density()),
        below in 0.0f64..1e9,
    ) {
        let p = -eos.p_inf() - below;
        let err = eos.try_internal_energy(rho, p).unwrap_err();
        prop_assert_eq!(err.variable.as_ref(), "pressure");
        prop_assert!(eos.try_sound_speed(rho, p).is_err());
        prop_assert!(!eos.is_admissible(rho, p));
        // An energy so low that the pressure is below the floor.
        let e = eos.internal_energy(rho, p);
        let err = eos.try_pressure(rho, e).unwrap_err();
        prop_assert_eq!(err.variable.as_ref(), "pressure");
        // Non-positive or non-finite densities.
        for bad in [0.0, -rho, f64::NAN, f64::INFINITY] {
            let err: StateError = eos.try_sound_speed(bad, 1e5).unwrap_err();
            prop_assert_eq!(err.variable.as_ref(), "density");
        }
        prop_assert!(eos.try_pressure(rho, f64::NAN).is_err());
    }

    /// Constructors reject gamma <= 1, p_inf < 0 and non-finite numbers, naming the parameter.
    #[test]
    fn constructor_rejects_bad_parameters(g in -10.0f64..1.0, pinf in -1e10f64..-1e-3) {
        let named = |r: Result<StiffenedGas, Error>| match r {
            Err(Error::InvalidParameter { parameter, .. }) => parameter,
            other => panic!("expected InvalidParameter, got {other:?}"),
        };
        prop_assert_eq!(named(StiffenedGas::new(g, 0.0)), "gamma");
        prop_assert_eq!(named(StiffenedGas::new(1.4, pinf)), "p_inf");
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            prop_assert_eq!(named(StiffenedGas::new(bad, 0.0)), "gamma");
            prop_assert_eq!(named(StiffenedGas::new(1.4, bad)), "p_inf");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    /// The same EOS in single precision keeps the round trip to f32 round-off.
    #[test]
    fn single_precision_round_trip(g in 1.01f32..6.0, pinf in 0.0f32..5e10, rho in 1e-2f32..1e4, x in 3.0f32..10.0) {
        let eos = StiffenedGas::<f32>::new(g, pinf).unwrap();
        let p = 10f32.powf(x) - pinf;
        prop_assume!(p + pinf > 0.0);
        let p2 = eos.pressure(rho, eos.internal_energy(rho, p));
        prop_assert!((p2 - p).abs() <= 16.0 * f32::EPSILON * (p.abs() + g * pinf));
    }
}

#[test]
fn ideal_gas_values() {
    // Air at 1.2 kg/m^3 and 1 bar: c = sqrt(1.4e5/1.2) = 341.565 m/s (model spec §9.2).
    let air = StiffenedGas::ideal(1.4).unwrap();
    let c = air.try_sound_speed(1.2, 1.0e5).unwrap();
    assert!((c - (1.4e5f64 / 1.2).sqrt()).abs() < 1e-12);
    assert!((c - 341.6).abs() < 0.05);
    // e = p/((gamma - 1) rho)
    assert!((air.internal_energy(1.2, 1.0e5) - 1.0e5 / (0.4 * 1.2)).abs() < 1e-9);
}
