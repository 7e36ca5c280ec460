//! The admissibility contract of the solid–fluid conversions (model spec §2.6): a state
//! converts if and only if every rule holds, and a state that breaks rules is rejected
//! with the name of the first broken rule, in the documented order.
//!
//! The rules, for primitive variables (`Model::local`): `alpha_s` in `(0, 1)`, `rho_s`
//! and `rho_g` positive and finite, `u` and `v` finite, `det E` positive and finite,
//! then `p_s` and `p_g` finite and above `-p_inf` of their phase. For stored states
//! (`Model::prim`, `Model::local_of_state`, `Model::nonconservative_of_state`):
//! `alpha_s`, the partial densities `alpha_s_rho_s` and `alpha_g_rho_g`, `u`, `v`,
//! `det E`, then the phase pressures from the phase energies.
//!
//! Each case breaks up to two components of a valid state with values whose verdict the
//! rules decide alone (NaN, infinities, zero, negative values, fractions outside
//! `(0, 1)`, pressures below `-p_inf`; in the cobasis only non-finite values and a
//! negated `C3`, which negates `det E` and leaves `G` alone), so the expected name
//! follows from the list above without evaluating the model.

mod common;

use common::{copper_air, sf_prim};
use nalgebra::SVector;
use proptest::prelude::*;
use solidfluid::eos::HydroEos;
use solidfluid::model::Model;

/// The breaking values: the first three are the non-finite ones.
const BAD: [f64; 6] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -1.0, -1e12];

/// A valid primitive state of copper and air with a sheared cobasis.
fn valid_prim() -> impl Strategy<Value = SVector<f64, 12>> {
    (
        1e-4f64..0.9999,
        7000.0f64..11000.0,
        0.5f64..50.0,
        -500.0f64..500.0,
        -500.0f64..500.0,
        1e5f64..1e10,
        -0.05f64..0.05,
        -0.05f64..0.05,
    )
        .prop_map(|(a, rs, rg, u, v, p, a2, b1)| {
            let mut w = sf_prim(&copper_air(), a, rs, rg, u, v, p);
            w[8] = a2;
            w[9] = b1;
            w
        })
}

/// The name the rules give to a primitive variable broken by `value`, or `None` where
/// the value is admissible there.
fn prim_verdict(k: usize, value: f64) -> Option<&'static str> {
    let model = copper_air();
    let finite = value.is_finite();
    // A pressure is admissible above the pressure floor -p_inf of its phase (copper:
    // -34.2 GPa, so 0 and -1 Pa pass; air: 0).
    let above = |floor: f64| finite && value > floor;
    match k {
        0 => Some("alpha_s"),
        1 => Some("rho_s"),
        2 => Some("rho_g"),
        3 => (!finite).then_some("u"),
        4 => (!finite).then_some("v"),
        5 => (!above(model.solid().eos().pressure_floor(1.0))).then_some("p_s"),
        6 => (!above(model.fluid().eos().pressure_floor(1.0))).then_some("p_g"),
        // A non-finite cobasis entry makes det E non-finite (checked before the
        // entries), and so does a negated C3 negative.
        7..=11 => Some("det E"),
        _ => unreachable!(),
    }
}

/// The rank of a rule in the documented order of `Model::local`.
fn prim_rank(name: &str) -> usize {
    ["alpha_s", "rho_s", "rho_g", "u", "v", "det E", "p_s", "p_g"]
        .iter()
        .position(|&n| n == name)
        .expect("a rule of the list")
}

/// The same for a stored-state component: `alpha_s` may also be broken by 1 and 1.5.
fn state_verdict(k: usize, value: f64) -> Option<&'static str> {
    let finite = value.is_finite();
    match k {
        0 => Some("alpha_s_rho_s"),
        1 => Some("alpha_g_rho_g"),
        2 => (!finite).then_some("u"),
        3 => (!finite).then_some("v"),
        // The total energy is not read: the conversions take the phase energies.
        4 => None,
        5 => Some("alpha_s"),
        6..=10 => Some("det E"),
        // A phase energy that is not finite, zero or negative leaves the pressure below
        // -p_inf (the hydrodynamic energy of a stiffened gas is above p_inf / rho).
        11 => Some("p_s"),
        12 => Some("p_g"),
        _ => unreachable!(),
    }
}

fn state_rank(name: &str) -> usize {
    [
        "alpha_s",
        "alpha_s_rho_s",
        "alpha_g_rho_g",
        "u",
        "v",
        "det E",
        "p_s",
        "p_g",
    ]
    .iter()
    .position(|&n| n == name)
    .expect("a rule of the list")
}

/// The first broken rule among the broken components, by `rank`.
fn first<'a>(
    verdicts: impl Iterator<Item = Option<&'a str>>,
    rank: fn(&str) -> usize,
) -> Option<&'a str> {
    verdicts.flatten().min_by_key(|n| rank(n))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(3000))]

    #[test]
    fn local_accepts_exactly_the_admissible_primitive_states(
        w in valid_prim(),
        broken in proptest::collection::vec((0usize..12, 0usize..BAD.len()), 0..3),
    ) {
        let model = copper_air();
        prop_assert!(model.local(&w).is_ok());
        let mut bad = w;
        for &(k, b) in &broken {
            // A finite cobasis entry can leave det E positive or not: only the non-finite
            // values have a verdict without the determinant, and the negated C3, which
            // negates det E and leaves G, and so the shear energy, alone.
            bad[k] = match k {
                11 if b >= 3 => -w[11],
                7..=11 => BAD[b % 3],
                _ => BAD[b],
            };
        }
        // A later break of the same component replaces an earlier one.
        let verdicts = (0..12).filter(|k| bad[*k].to_bits() != w[*k].to_bits())
            .map(|k| prim_verdict(k, bad[k]));
        let expected = first(verdicts, prim_rank);
        match (model.local(&bad), expected) {
            (Ok(_), None) => {}
            (Err(e), Some(name)) => prop_assert_eq!(e.variable.as_ref(), name),
            (got, want) => prop_assert!(false, "{:?}: got {:?}, expected {:?}", bad, got.err(), want),
        }
    }

    #[test]
    fn stored_state_conversions_accept_exactly_the_admissible_states(
        w in valid_prim(),
        broken in proptest::collection::vec((0usize..13, 0usize..BAD.len() + 2), 0..3),
    ) {
        let model = copper_air();
        let s = model.state(&model.local(&w).unwrap());
        let mut bad = s;
        for &(k, b) in &broken {
            // The two extra values break the volume fraction only (1 and 1.5).
            bad[k] = match (k, b) {
                (5, b) if b >= BAD.len() => [1.0, 1.5][b - BAD.len()],
                // Non-finite only in the cobasis, as above (a finite change of it would
                // also move the solid pressure through the shear energy).
                (10, b) if b >= 3 => -s[10],
                (6..=10, b) => BAD[b % 3],
                (_, b) => BAD[b % BAD.len()],
            };
        }
        let verdicts = (0..13).filter(|k| bad[*k].to_bits() != s[*k].to_bits())
            .map(|k| state_verdict(k, bad[k]));
        let expected = first(verdicts, state_rank);
        let results = [
            model.prim(&bad).map(|_| ()),
            model.local_of_state(&bad).map(|_| ()),
            model.nonconservative_of_state(&bad).map(|_| ()),
        ];
        for got in results {
            match (got, expected) {
                (Ok(()), None) => {}
                (Err(e), Some(name)) => prop_assert_eq!(e.variable.as_ref(), name),
                (got, want) => prop_assert!(false, "{:?}: got {:?}, expected {:?}", bad, got.err(), want),
            }
        }
    }
}
