//! The crate's own cube root ([`Real::cube_root`]) and reciprocal cube root
//! ([`Real::inverse_cube_root`]) against the standard library's.

use proptest::prelude::*;
use solidfluid::Real;

/// Distance in units in the last place between two positive finite `f64`.
fn ulps(a: f64, b: f64) -> u64 {
    a.to_bits().abs_diff(b.to_bits())
}

#[test]
fn cube_root_is_within_one_ulp_over_the_whole_exponent_range() {
    // 2 million points spread log-uniformly from 1e-300 to 1e300, plus the neighbourhood
    // of 1 where the shear energy evaluates it (det G near 1).
    let mut worst = 0;
    let mut exact = 0usize;
    let n = 2_000_000;
    for i in 0..n {
        let t = i as f64 / n as f64;
        for x in [10f64.powf(-300.0 + 600.0 * t), 0.5 + t] {
            let d = ulps(x.cube_root(), x.cbrt());
            worst = worst.max(d);
            exact += usize::from(d == 0);
        }
    }
    println!(
        "worst {worst} ulp, {:.4} % correctly rounded",
        exact as f64 / (2 * n) as f64 * 100.0
    );
    assert!(worst <= 1, "worst error {worst} ulp");
}

#[test]
fn cube_root_is_exact_at_perfect_cubes_of_powers_of_two_and_small_integers() {
    for k in -300..=300 {
        let y = 2f64.powi(k / 3);
        assert_eq!((y * y * y).cube_root(), y, "2^{}", 3 * (k / 3));
    }
    for n in 1..=1000u32 {
        let y = f64::from(n);
        assert_eq!((y * y * y).cube_root(), y, "{n}^3");
    }
    assert_eq!(1f64.cube_root(), 1.0);
    assert_eq!(1f32.cube_root(), 1.0);
}

#[test]
fn cube_root_takes_the_standard_path_off_the_positive_normals() {
    for x in [
        0.0,
        -0.0,
        -8.0,
        -1e-310,
        1e-310,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ] {
        assert_eq!(x.cube_root().to_bits(), x.cbrt().to_bits(), "x = {x}");
    }
    assert!(f64::NAN.cube_root().is_nan());
}

proptest! {
    #[test]
    fn cube_root_of_f32_is_within_one_ulp(x in 1e-30f32..1e30f32) {
        let (a, b) = (x.cube_root(), x.cbrt());
        prop_assert!(a.to_bits().abs_diff(b.to_bits()) <= 1, "{x}: {a} vs {b}");
    }
}

#[test]
fn inverse_cube_root_is_within_three_ulp_of_the_reciprocal_of_cbrt() {
    // `1/cbrt` is itself within about 1 ulp of the exact value (cbrt's and the
    // division's roundings): together with the 1.2 ulp of the iteration, 3 ulp.
    let mut worst = 0;
    let n = 1_000_000;
    for i in 0..n {
        let t = i as f64 / n as f64;
        for x in [10f64.powf(-300.0 + 600.0 * t), 0.5 + t] {
            worst = worst.max(ulps(x.inverse_cube_root(), x.cbrt().recip()));
        }
    }
    println!("worst {worst} ulp");
    assert!(worst <= 3, "worst error {worst} ulp");
}

#[test]
fn inverse_cube_root_is_exact_at_one_and_at_cubes_of_powers_of_two() {
    assert_eq!(1f64.inverse_cube_root(), 1.0);
    assert_eq!(1f32.inverse_cube_root(), 1.0);
    for k in -100..=100 {
        let y = 2f64.powi(k);
        assert_eq!((y * y * y).inverse_cube_root(), 1.0 / y, "2^{}", 3 * k);
    }
    for x in [0.0, -8.0, 1e-310, f64::INFINITY] {
        assert_eq!(
            x.inverse_cube_root().to_bits(),
            x.cbrt().recip().to_bits(),
            "x = {x}"
        );
    }
}

proptest! {
    #[test]
    fn inverse_cube_root_of_f32_is_within_two_ulp(x in 1e-30f32..1e30f32) {
        let (a, b) = (x.inverse_cube_root(), x.cbrt().recip());
        prop_assert!(a.to_bits().abs_diff(b.to_bits()) <= 2, "{x}: {a} vs {b}");
    }
}
