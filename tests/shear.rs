//! Properties of the paper's shear energy (12) and its stress (13).

use approx::abs_diff_eq;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use solidfluid::shear::{QuadraticShear, ShearEnergy};
use solidfluid::tensor::{det3, deviator, double_dot, finger_tensor};

fn law() -> impl Strategy<Value = QuadraticShear> {
    (1.0e6f64..2.0e11, 500.0f64..2.0e4)
        .prop_map(|(mu, rho0)| QuadraticShear::new(mu, rho0).unwrap())
}

/// A cobasis matrix I + d with entries of d in (-amp, amp) and det > 0.1.
fn cobasis(amp: f64) -> impl Strategy<Value = Matrix3<f64>> {
    proptest::array::uniform9(-amp..amp)
        .prop_map(|d| Matrix3::identity() + Matrix3::from_row_slice(&d))
        .prop_filter("det E > 0.1", |e| det3(e) > 0.1)
}

/// A random proper or improper orthogonal matrix.
fn orthogonal() -> impl Strategy<Value = Matrix3<f64>> {
    (
        proptest::array::uniform3(-1.0f64..1.0),
        0.0f64..std::f64::consts::PI,
        any::<bool>(),
    )
        .prop_filter("axis not degenerate", |(a, _, _)| {
            Vector3::from(*a).norm() > 1e-3
        })
        .prop_map(|(a, angle, reflect)| {
            let axis = nalgebra::Unit::new_normalize(Vector3::from(a));
            let q = *UnitQuaternion::from_axis_angle(&axis, angle)
                .to_rotation_matrix()
                .matrix();
            if reflect { -q } else { q }
        })
}

fn max_abs(m: &Matrix3<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, x| a.max(x.abs()))
}

#[test]
fn unstrained_and_spherical_states_carry_no_shear() {
    let law = QuadraticShear::new(24.8e9, 2700.0).unwrap();
    for lambda in [0.5f64, 1.0, 1.7] {
        let g = Matrix3::identity() * (lambda * lambda);
        let s = law.deviatoric_stress(2700.0 * lambda.powi(-3), &g);
        assert!(max_abs(&s) <= 1e-15 * 24.8e9, "S = {s}");
        assert!(law.specific_energy(&g).abs() <= 1e-15 * 24.8e9 / 2700.0);
        let plane = solidfluid::PlaneFinger::of_cobasis(lambda, 0.0, 0.0, lambda, lambda);
        let (e, s) = law.plane_energy_and_stress(2700.0 * lambda.powi(-3), &plane);
        let worst = [s.s11, s.s12, s.s22, s.s33]
            .iter()
            .fold(0.0f64, |a, x| a.max(x.abs()));
        assert!(worst <= 1e-15 * 24.8e9 && e.abs() <= 1e-15 * 24.8e9 / 2700.0);
    }
    // The unstrained cobasis gives exactly zero (a state at rest stays at rest).
    let (e, s) = law.plane_energy_and_stress(
        2700.0,
        &solidfluid::PlaneFinger::of_cobasis(1.0, 0.0, 0.0, 1.0, 1.0),
    );
    assert_eq!((e, s.s11, s.s12, s.s22, s.s33), (0.0, 0.0, 0.0, 0.0, 0.0));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// S is symmetric and trace-free for any admissible G.
    #[test]
    fn stress_is_symmetric_and_trace_free(law in law(), e in cobasis(0.5), rho in 100.0f64..3e4) {
        let g = finger_tensor(&e);
        let s = law.deviatoric_stress(rho, &g);
        let scale = law.shear_modulus() * rho / law.reference_density() * (1.0 + max_abs(&g)).powi(2);
        prop_assert!(max_abs(&(s - s.transpose())) <= 16.0 * f64::EPSILON * scale);
        prop_assert!(s.trace().abs() <= 32.0 * f64::EPSILON * scale);
    }

    /// Frame indifference: S(Q G Q^T) = Q S(G) Q^T and e(Q G Q^T) = e(G), for rotations
    /// and reflections.
    #[test]
    fn stress_is_frame_indifferent(law in law(), e in cobasis(0.5), q in orthogonal()) {
        let rho = law.reference_density();
        let g = finger_tensor(&e);
        let g_rot = q * g * q.transpose();
        let s = law.deviatoric_stress(rho, &g);
        let s_rot = law.deviatoric_stress(rho, &g_rot);
        // S is a quadratic polynomial in the unimodular Gbar = G / det(G)^(1/3), so its
        // rounding scales with mu |Gbar|^2, not mu |G|^2: a cobasis with a small
        // determinant (0.1 in a case found by proptest) has |Gbar| several times |G|.
        let gbar = g / det3(&g).cbrt();
        let scale = law.shear_modulus() * (1.0 + max_abs(&gbar)).powi(2);
        prop_assert!(abs_diff_eq!(s_rot, q * s * q.transpose(), epsilon = 1e-13 * scale));
        let (w, w_rot) = (law.specific_energy(&g), law.specific_energy(&g_rot));
        prop_assert!((w - w_rot).abs() <= 1e-13 * scale / rho);
    }

    /// The stress is the derivative of the energy: S = -2 rho (de/dG) G, with de/dG by
    /// central differences of e over each of the nine entries of G.
    #[test]
    fn stress_is_the_energy_derivative(law in law(), e in cobasis(0.4), rho in 100.0f64..3e4) {
        let g = finger_tensor(&e);
        // e depends on G through det(G)^(-1/3): its k-th derivatives grow like
        // |G^-1|^k, and its evaluation loses digits to the cancellation in det(G) when
        // G is ill-conditioned. So the step is taken relative to G's smallest eigenvalue,
        // and large enough for that rounding (a fixed h = 1e-6 failed for a cobasis with
        // det E = 0.1, and h = 1e-6 lambda_min worse: rounding, not truncation, dominated).
        let lambda_min = g.symmetric_eigenvalues().min();
        let h = 1e-4 * lambda_min;
        let mut de_dg = Matrix3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                let mut gp = g;
                let mut gm = g;
                gp[(i, j)] += h;
                gm[(i, j)] -= h;
                de_dg[(i, j)] = (law.specific_energy(&gp) - law.specific_energy(&gm)) / (2.0 * h);
            }
        }
        let sigma = de_dg * g * (-2.0 * rho);
        let s = law.deviatoric_stress(rho, &g);
        // S is quadratic in Gbar = G det(G)^(-1/3): its size is mu r |Gbar|^2, times |G|
        // from S = -2 rho (de/dG) G.
        let gbar = g / det3(&g).cbrt();
        let scale = law.shear_modulus() * rho / law.reference_density()
            * (1.0 + max_abs(&gbar)).powi(2) * (1.0 + max_abs(&g));
        // Central differences: truncation O((h/lambda_min)^2) = 1e-8 relative; rounding
        // O(eps cond(G) / (h/lambda_min)) = 2e-12 cond(G); below 1e-7 of scale.
        prop_assert!(abs_diff_eq!(sigma, s, epsilon = 1e-7 * scale), "sigma {sigma} vs S {s}");
    }

    /// The energy is positive unless Gbar = I.
    #[test]
    fn energy_is_positive_away_from_gbar_identity(law in law(), e in cobasis(0.5)) {
        let g = finger_tensor(&e);
        let gbar = g / det3(&g).cbrt();
        let distance = max_abs(&(gbar - Matrix3::identity()));
        let w = law.specific_energy(&g);
        prop_assume!(distance > 1e-6);
        // e = mu/(4 rho0) |Gbar - I|_F^2 >= mu/(4 rho0) distance^2 for symmetric Gbar.
        let bound = law.shear_modulus() / (4.0 * law.reference_density()) * distance * distance;
        prop_assert!(w >= bound * (1.0 - 1e-9), "e = {w}, bound {bound}");
    }

    /// Small strain: G = I + h gives S = -mu (rho/rho0) dev h + O(|h|^2) (Hooke's law).
    #[test]
    fn small_strain_is_hookes_law(law in law(), h in proptest::array::uniform6(-1.0f64..1.0), size in 1e-7f64..1e-4) {
        let hm = Matrix3::new(h[0], h[3], h[4], h[3], h[1], h[5], h[4], h[5], h[2]) * size;
        let rho = law.reference_density();
        let s = law.deviatoric_stress(rho, &(Matrix3::identity() + hm));
        let hooke = deviator(&hm) * (-law.shear_modulus());
        let hn = max_abs(&hm);
        prop_assert!(max_abs(&(s - hooke)) <= 10.0 * law.shear_modulus() * hn * hn + 1e-15 * law.shear_modulus(),
            "S {s} vs Hooke {hooke}");
    }

    /// The 1D cobasis block: the component formulas of model spec §2.4, written out by hand,
    /// agree with the tensor implementation.
    #[test]
    fn one_dimensional_components_match_spec(law in law(), a in proptest::array::uniform5(-0.3f64..0.3), rho in 100.0f64..3e4) {
        let (a1, a2, b1, b2, c3) = (1.0 + a[0], a[1], a[2], 1.0 + a[3], 1.0 + a[4]);
        let e = Matrix3::new(a1, a2, 0.0, b1, b2, 0.0, 0.0, 0.0, c3);
        let g = finger_tensor(&e);
        let det = c3 * c3 * (a1 * b2 - a2 * b1).powi(2);
        prop_assert!((det3(&g) - det).abs() <= 1e-14 * det);
        let k = det.cbrt();
        let (g11, g12, g22, g33) = ((a1 * a1 + a2 * a2) / k, (a1 * b1 + a2 * b2) / k, (b1 * b1 + b2 * b2) / k, c3 * c3 / k);
        let r = rho / law.reference_density();
        let mu = law.shear_modulus();
        let t = g11 * g11 + 2.0 * g12 * g12 + g22 * g22 + g33 * g33 - g11 - g22 - g33;
        let s11 = -mu * r * (g11 * g11 + g12 * g12 - g11 - t / 3.0);
        let s22 = -mu * r * (g12 * g12 + g22 * g22 - g22 - t / 3.0);
        let s33 = -mu * r * (g33 * g33 - g33 - t / 3.0);
        let s12 = -mu * r * g12 * (g11 + g22 - 1.0);
        let ee = mu / (4.0 * law.reference_density())
            * ((g11 - 1.0).powi(2) + 2.0 * g12 * g12 + (g22 - 1.0).powi(2) + (g33 - 1.0).powi(2));
        let (w, s) = law.energy_and_stress(rho, &g);
        let tol = 1e-13 * mu * r;
        for (got, want) in [(s[(0, 0)], s11), (s[(1, 1)], s22), (s[(2, 2)], s33), (s[(0, 1)], s12), (s[(1, 0)], s12)] {
            prop_assert!((got - want).abs() <= tol, "{got} vs {want}");
        }
        for zero in [s[(0, 2)], s[(1, 2)], s[(2, 0)], s[(2, 1)]] {
            prop_assert!(zero.abs() <= tol);
        }
        prop_assert!((w - ee).abs() <= 1e-13 * mu / law.reference_density());
        prop_assert_eq!(w, law.specific_energy(&g));
        prop_assert_eq!(s, law.deviatoric_stress(rho, &g));
    }
}

/// Uniaxial compression x = X(1 - eps) at the reference density scale: S_11 = -4/3 mu eps.
#[test]
fn uniaxial_small_strain_matches_hooke() {
    let mu: f64 = 43.3e9;
    let law = QuadraticShear::new(mu, 8900.0).unwrap();
    for eps in [1e-6f64, 1e-5, 1e-4] {
        let a1 = 1.0 / (1.0 - eps); // A^(1) = dX/dx
        let e = Matrix3::from_diagonal(&Vector3::new(a1, 1.0, 1.0));
        let s = law.deviatoric_stress(8900.0, &finger_tensor(&e));
        let hooke = -4.0 / 3.0 * mu * eps;
        assert!(
            (s[(0, 0)] - hooke).abs() <= 5.0 * eps * hooke.abs(),
            "{} vs {hooke}",
            s[(0, 0)]
        );
        // The deviator is trace-free: S_22 = S_33 = -S_11/2 (to the rounding of the O(mu)
        // terms whose difference S is).
        assert!((s[(1, 1)] + 0.5 * s[(0, 0)]).abs() <= 16.0 * f64::EPSILON * mu);
        assert_eq!(s[(1, 1)], s[(2, 2)]);
        // Von Mises norm S:S = 3/2 S_11^2 in uniaxial strain.
        let s11 = s[(0, 0)];
        let rounding = 16.0 * f64::EPSILON * mu * s11.abs();
        assert!((double_dot(&s, &s) - 1.5 * s11 * s11).abs() <= rounding);
    }
}

#[test]
fn constructor_names_the_bad_parameter() {
    use solidfluid::Error;
    let name = |r: Result<QuadraticShear, Error>| match r {
        Err(Error::InvalidParameter { parameter, .. }) => parameter,
        other => panic!("expected InvalidParameter, got {other:?}"),
    };
    assert_eq!(name(QuadraticShear::new(-1.0, 2700.0)), "mu");
    assert_eq!(name(QuadraticShear::new(f64::NAN, 2700.0)), "mu");
    assert_eq!(name(QuadraticShear::new(1e9, 0.0)), "rho0");
    assert_eq!(name(QuadraticShear::new(1e9, f64::INFINITY)), "rho0");
    assert!(
        QuadraticShear::new(0.0, 1000.0).is_ok(),
        "mu = 0 is a shear-free solid"
    );
}

/// A plane cobasis `E^1 = (a1, b1, 0)`, `E^2 = (a2, b2, 0)`, `E^3 = (0, 0, c3)` near the
/// identity, with `det E > 0.1`.
fn plane_cobasis(amp: f64) -> impl Strategy<Value = [f64; 5]> {
    proptest::array::uniform5(-amp..amp)
        .prop_map(|d| [1.0 + d[0], d[1], d[2], 1.0 + d[3], 1.0 + d[4]])
        .prop_filter("det E > 0.1", |[a1, a2, b1, b2, c3]| {
            c3 * (a1 * b2 - a2 * b1) > 0.1
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    /// The closed form of the plane energy and deviator equals the general 3×3 code to
    /// round-off: both are polynomials of degree 2 in `Gbar` with O(1) coefficients, so
    /// the bound is a few ulps of `mu |Gbar|^2` (energy: of `mu/rho0 |Gbar|^2`).
    #[test]
    fn plane_closed_form_matches_the_general_code(
        law in law(), e in plane_cobasis(0.6), rho in 100.0f64..3e4,
    ) {
        let [a1, a2, b1, b2, c3] = e;
        let plane = solidfluid::PlaneFinger::of_cobasis(a1, a2, b1, b2, c3);
        let full = finger_tensor(&Matrix3::new(a1, a2, 0.0, b1, b2, 0.0, 0.0, 0.0, c3));
        prop_assert!((plane.matrix() - full).abs().max() <= 4.0 * f64::EPSILON * full.abs().max());
        let (e_plane, s_plane) = law.plane_energy_and_stress(rho, &plane);
        let (e_full, s_full) = law.energy_and_stress(rho, &full);
        let gbar = full / det3(&full).cbrt();
        let scale = max_abs(&gbar).powi(2);
        let mu = law.shear_modulus();
        let tol_s = 64.0 * f64::EPSILON * mu * rho / law.reference_density() * scale;
        for (got, want) in [
            (s_plane.s11, s_full[(0, 0)]),
            (s_plane.s12, s_full[(0, 1)]),
            (s_plane.s22, s_full[(1, 1)]),
            (s_plane.s33, s_full[(2, 2)]),
        ] {
            prop_assert!((got - want).abs() <= tol_s, "{got} vs {want} (tol {tol_s})");
        }
        let tol_e = 64.0 * f64::EPSILON * mu / law.reference_density() * scale;
        prop_assert!((e_plane - e_full).abs() <= tol_e, "{e_plane} vs {e_full}");
        prop_assert!((law.plane_specific_energy(&plane) - e_full).abs() <= tol_e);
        // The general code, too, gives a deviator of plane form for a plane G.
        prop_assert_eq!(s_full[(0, 2)], 0.0);
        prop_assert_eq!(s_full[(1, 2)], 0.0);
    }
}
