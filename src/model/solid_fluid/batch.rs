//! The batched conversions of [`SolidFluid`] (`Model::local_at` and its siblings): the
//! cells of a batch in blocks of columns ([`crate::blocks`]), each converted by the
//! arithmetic of the scalar conversions of the parent module, operation for operation,
//! without their branches: every check is evaluated and combined into one flag per
//! cell, where the scalar code returns at the first failure. Each cell gets the bits of
//! the scalar conversion (the test below compares them; `docs/performance.md`, change
//! 24).
//!
//! The one branch of the scalar arithmetic is in the inverse cube root of the shear
//! energy, for a `det G` that is not a positive normal number (zero, subnormal, infinite
//! or NaN): such a cell is flagged as inexact, and converted again by the scalar code,
//! as is every cell that fails the test.

use super::{SolidFluid, SolidFluidLocal, prim_of_state, state_of_prim};
use crate::Real;
use crate::blocks::in_blocks;
use crate::eos::HydroEos;
use crate::model::{Model, write_ok};
use crate::shear::ShearEnergy;
use nalgebra::SVector;
use std::convert::Infallible;

/// Runs `convert` on the items of `inputs` named by `at` ([`in_blocks`]): `gather`
/// gives an item's inputs, `convert` a cell's results and flag, and `scatter` writes a
/// cell's results into its entry of `out` where its flag is set (field by field: a
/// whole local state built first and then copied costs a copy of 256 bytes). Every other cell goes through `redo`, the scalar conversion, which
/// writes only a success and returns whether it succeeded: a rejection is then the
/// scalar code's by construction, and rejected cells are rare.
#[inline(always)]
fn convert_in_blocks<T: Real, I, O, const CI: usize, const CO: usize>(
    inputs: &[I],
    at: &[usize],
    (out, ok): (&mut [O], &mut [bool]),
    gather: impl Fn(&I) -> [T; CI],
    convert: impl Fn([T; CI]) -> ([T; CO], bool),
    scatter: impl Fn(&I, [T; CO], &mut O),
    redo: impl Fn(&I, &mut O) -> bool,
) {
    let outcome: Result<(), Infallible> = in_blocks(
        at,
        &mut (out, ok),
        #[inline(always)]
        |_, i| gather(&inputs[i]),
        convert,
        #[inline(always)]
        |(out, ok), i, result| {
            ok[i] = match result {
                Some(r) => {
                    scatter(&inputs[i], r, &mut out[i]);
                    true
                }
                None => redo(&inputs[i], &mut out[i]),
            };
            Ok(())
        },
    );
    let Ok(()) = outcome;
}

/// The scalars of a local state: the specific total energy, the sound speed, `e_s, e_g`
/// and `S_11, S_12, S_33` (the last seven result columns of both local-state kernels).
#[inline(always)]
fn scalars_of<T: Real>(l: &SolidFluidLocal<T>) -> [T; 7] {
    let [es, eg] = l.phase_energy;
    [l.energy, l.sound_speed, es, eg, l.s11, l.s12, l.s33]
}

/// Sets the scalars of [`scalars_of`] in a local state.
#[inline(always)]
fn set_scalars<T: Real>(o: &mut SolidFluidLocal<T>, [e, c, es, eg, s11, s12, s33]: [T; 7]) {
    o.energy = e;
    o.sound_speed = c;
    o.phase_energy = [es, eg];
    o.s11 = s11;
    o.s12 = s12;
    o.s33 = s33;
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> SolidFluid<T, E, S> {
    /// `Model::local_at`.
    #[inline(always)]
    pub(super) fn local_batch(
        &self,
        prims: &[SVector<T, 12>],
        at: &[usize],
        out: &mut [SolidFluidLocal<T>],
        ok: &mut [bool],
    ) {
        convert_in_blocks(
            prims,
            at,
            (out, ok),
            #[inline(always)]
            |w| w.data.0[0],
            #[inline(always)]
            |w| {
                let (l, good, exact) = self.local_test_and_state(&SVector::from(w));
                let st = &l.state;
                let [e, c, es, eg, s11, s12, s33] = scalars_of(&l);
                let computed = [
                    st[0], st[1], st[2], st[3], st[4], st[11], st[12], e, c, es, eg, s11, s12, s33,
                ];
                (computed, good & exact)
            },
            #[inline(always)]
            |w, r, o| {
                let c = |k: usize| r[k];
                o.prim = *w;
                o.state = state_of_prim(w, [c(0), c(1), c(2), c(3), c(4), c(5), c(6)]);
                set_scalars(o, [c(7), c(8), c(9), c(10), c(11), c(12), c(13)]);
            },
            #[inline(always)]
            |w, o| write_ok(self.local(w), o),
        );
    }

    /// `Model::local_of_state_at`.
    #[inline(always)]
    pub(super) fn local_of_state_batch(
        &self,
        states: &[SVector<T, 13>],
        at: &[usize],
        out: &mut [SolidFluidLocal<T>],
        ok: &mut [bool],
    ) {
        convert_in_blocks(
            states,
            at,
            (out, ok),
            #[inline(always)]
            |s| s.data.0[0],
            #[inline(always)]
            |s| {
                let s = SVector::from(s);
                let (p, good, exact) = self.prim_with_shear_test(&s);
                let l = self.local_of_prim_with_shear(&s, &p);
                let w = &l.prim;
                let [e, c, es, eg, s11, s12, s33] = scalars_of(&l);
                let computed = [
                    w[1], w[2], w[3], w[4], w[5], w[6], l.state[4], e, c, es, eg, s11, s12, s33,
                ];
                (computed, good & exact)
            },
            #[inline(always)]
            |s, r, o| {
                let c = |k: usize| r[k];
                o.state = *s;
                o.state[4] = c(6);
                o.prim = prim_of_state(s, [c(0), c(1), c(2), c(3), c(4), c(5)]);
                set_scalars(o, [c(7), c(8), c(9), c(10), c(11), c(12), c(13)]);
            },
            #[inline(always)]
            |s, o| write_ok(self.local_of_state(s), o),
        );
    }

    /// `Model::nonconservative_of_state_at`.
    #[inline(always)]
    pub(super) fn nonconservative_of_state_batch(
        &self,
        states: &[SVector<T, 13>],
        at: &[usize],
        out: &mut [(SVector<T, 13>, SVector<T, 13>)],
        ok: &mut [bool],
    ) {
        convert_in_blocks(
            states,
            at,
            (out, ok),
            #[inline(always)]
            |s| s.data.0[0],
            #[inline(always)]
            |s| {
                let ((w, dev, _), good, exact) = self.prim_with_shear_test(&SVector::from(s));
                let computed = [w[1], w[2], w[3], w[4], w[5], w[6], dev.s11, dev.s12];
                (computed, good & exact)
            },
            #[inline(always)]
            |s, r, o| {
                let c = |k: usize| r[k];
                let w = prim_of_state(s, [c(0), c(1), c(2), c(3), c(4), c(5)]);
                *o = Self::coefficients(&w, c(6), c(7));
            },
            #[inline(always)]
            |s, o| write_ok(self.nonconservative_of_state(s), o),
        );
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::{Solid, presets};

    /// States of every kind the batches meet: copper, air, mixtures, strained and
    /// compressed, and inadmissible ones (each rule of spec §2.6 broken somewhere), in
    /// more cells than a block.
    pub(crate) fn states(model: &SolidFluid) -> Vec<SVector<f64, 13>> {
        let rho0 = model.solid().reference_density();
        let mut out = Vec::new();
        for i in 0..150 {
            let x = i as f64 / 150.0;
            let wave = (29.0 * x).sin();
            let alpha = [1.0 - 1e-4, 1e-4, 0.5 + 0.4 * wave][i % 3];
            let rho_s = rho0 * (1.0 + 0.05 * wave);
            let j = (rho_s / rho0).cbrt();
            let shear = 0.02 * (13.0 * x).cos();
            let w = SVector::from([
                alpha,
                rho_s,
                1.2 * (1.0 + 0.5 * wave.abs()),
                300.0 * wave,
                40.0 * (7.0 * x).cos(),
                1e5 + 3e9 * wave.abs(),
                1e5 + 3e4 * wave.abs(),
                j * (1.0 + shear),
                shear,
                0.5 * shear,
                j,
                j,
            ]);
            let mut s = model.state(&model.local(&w).expect("admissible test state"));
            // Break one rule in some cells.
            match i % 11 {
                3 => s[5] = 1.5,
                5 => s[0] = -s[0],
                7 => s[11] = -1e20 * s[0],
                8 => s[2] = f64::NAN,
                9 => s[10] = -s[10],
                // A tiny cobasis: `det G` subnormal, the inexact path (the state is
                // admissible all the same).
                10 => {
                    for k in 6..11 {
                        s[k] *= 1e-53;
                    }
                }
                _ => {}
            }
            // A tiny cobasis in an inadmissible state: redone, and rejected.
            if i % 13 == 12 {
                for k in 6..11 {
                    s[k] *= 1e-53;
                }
                s[5] = 1.5;
            }
            out.push(s);
        }
        out
    }

    /// Each batched conversion gives, cell by cell, the bits and the success of the
    /// scalar one, on AVX2 (the kernel the schemes run) and on baseline code.
    #[test]
    fn batched_conversions_give_the_scalar_bits() {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
        let model = SolidFluid::new(cu, presets::air());
        let states = states(&model);
        let n = states.len();
        let prims: Vec<_> = states
            .iter()
            .map(|s| {
                model.prim(s).unwrap_or_else(|_| {
                    // An inadmissible primitive vector for `local`.
                    let mut w = model.prim(&states[0]).unwrap();
                    w[2] = -1.0;
                    w
                })
            })
            .collect();
        // Every other cell, out of order: `at` need not be sorted or complete.
        let at: Vec<usize> = (0..n).rev().filter(|i| i % 2 == 0).collect();
        let placeholder = model.local_of_state(&states[0]).unwrap();
        let run = |avx2: bool| {
            let mut locals = vec![placeholder; n];
            let mut from_prims = vec![placeholder; n];
            let mut coeffs = vec![model.nonconservative(&placeholder); n];
            let mut oks = [vec![false; n], vec![false; n], vec![false; n]];
            let mut go = || {
                let [a, b, c] = &mut oks;
                model.local_of_state_at(&states, &at, &mut locals, a);
                model.local_at(&prims, &at, &mut from_prims, b);
                model.nonconservative_of_state_at(&states, &at, &mut coeffs, c);
            };
            if avx2 {
                crate::scheme::isa::widest(&mut go);
            } else {
                go();
            }
            (locals, from_prims, coeffs, oks)
        };
        let bits = |l: &SolidFluidLocal<f64>| format!("{:?}", l.state.map(f64::to_bits));
        for avx2 in [true, false] {
            let (locals, from_prims, coeffs, oks) = run(avx2);
            let (mut good, mut bad) = (0, 0);
            for &i in &at {
                let scalar = model.local_of_state(&states[i]);
                assert_eq!(oks[0][i], scalar.is_ok(), "cell {i}");
                if let Ok(l) = scalar {
                    assert_eq!(format!("{l:?}"), format!("{:?}", locals[i]), "cell {i}");
                    assert_eq!(bits(&l), bits(&locals[i]));
                    good += 1;
                } else {
                    bad += 1;
                }
                let scalar = model.local(&prims[i]);
                assert_eq!(oks[1][i], scalar.is_ok(), "cell {i}");
                if let Ok(l) = scalar {
                    assert_eq!(format!("{l:?}"), format!("{:?}", from_prims[i]), "cell {i}");
                }
                let scalar = model.nonconservative_of_state(&states[i]);
                assert_eq!(oks[2][i], scalar.is_ok(), "cell {i}");
                if let Ok(hk) = scalar {
                    assert_eq!(format!("{hk:?}"), format!("{:?}", coeffs[i]), "cell {i}");
                }
            }
            // Both outcomes were exercised, the inexact path too, and the cells outside
            // `at` were not touched.
            assert!(good > 30 && bad > 10, "{good} good, {bad} bad");
            let subnormal = |i: &usize| {
                let g = SolidFluid::<f64>::finger_of_state(&states[*i]).det();
                g > 0.0 && !g.is_normal()
            };
            assert!(at.iter().any(|&i| subnormal(&i) && oks[0][i] && oks[2][i]));
            assert!(
                at.iter()
                    .any(|&i| subnormal(&i) && !oks[0][i] && !oks[2][i])
            );
            let untouched = |i: usize| {
                locals[i] == placeholder
                    && from_prims[i] == placeholder
                    && coeffs[i] == model.nonconservative(&placeholder)
            };
            let outside = (0..n).filter(|i| i % 2 == 1);
            assert!(
                outside
                    .clone()
                    .all(|i| oks.iter().all(|ok| !ok[i]) && untouched(i))
            );
            // A rejected cell keeps its entry too.
            assert!(
                at.iter()
                    .filter(|&&i| !oks[0][i])
                    .all(|&i| locals[i] == placeholder)
            );
        }
    }
}
