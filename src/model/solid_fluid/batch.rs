//! The batched conversions of [`SolidFluid`] (`Model::local_of_state_at` and its siblings): the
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

use super::{
    SolidFluid, SolidFluidLocal, mixture_sigma11, prim_of_state, state_of_prim,
    transmits_shear_between,
};
use crate::Real;
use crate::blocks::in_blocks;
use crate::eos::HydroEos;
use crate::model::phase::hugoniot_star_energy;
use crate::model::{FluxState, Model, signal_speeds, write_ok};
use crate::riemann::{FaceFlux, Hllc, RiemannSolver, davis_speeds};
use crate::shear::ShearEnergy;
use nalgebra::SVector;
use std::convert::Infallible;

/// Runs `convert` on the items of `inputs` named by `at` ([`in_blocks`]): `gather`
/// gives an item's inputs, `convert` a cell's results and flag, and `scatter` writes a
/// cell's results into its entry of `out` where its flag is set (field by field: a
/// whole local state built first and then copied costs a copy of 256 bytes). Every
/// other cell goes through `redo`, the scalar conversion, which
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
/// and `S_11, S_12, S_33` (the last seven result columns of the local-state kernel).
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

/// The inputs of one side of a face to the batched HLLC: the primitive variables (12),
/// the phase masses `alpha_s rho_s`, `alpha_g rho_g`, the solid deviator's `S_11`,
/// `S_12`, the phase energies `e_s`, `e_g`, the specific total energy and the sound
/// speed: what [`Model::mechanics`] and [`Model::star_state`] read of a local state.
const SIDE: usize = 20;

/// The HLLC inputs of one side ([`SIDE`]).
#[inline(always)]
fn side_of<T: Real>(l: &SolidFluidLocal<T>) -> [T; SIDE] {
    let mut x = [T::zero(); SIDE];
    x[..12].copy_from_slice(l.prim.as_slice());
    let [es, eg] = l.phase_energy;
    let rest = [
        l.state[0],
        l.state[1],
        l.s11,
        l.s12,
        es,
        eg,
        l.energy,
        l.sound_speed,
    ];
    x[12..].copy_from_slice(&rest);
    x
}

/// A local state with the HLLC inputs `x[o..o + SIDE]` ([`side_of`]); what HLLC does not
/// read is zero.
#[inline(always)]
fn local_of_side<T: Real>(x: &[T], o: usize) -> SolidFluidLocal<T> {
    let mut state = SVector::zeros();
    state[0] = x[o + 12];
    state[1] = x[o + 13];
    SolidFluidLocal {
        prim: SVector::from_fn(|k, _| x[o + k]),
        state,
        energy: x[o + 18],
        sound_speed: x[o + 19],
        phase_energy: [x[o + 16], x[o + 17]],
        s11: x[o + 14],
        s12: x[o + 15],
        s33: T::zero(),
    }
}

impl<T: Real, E: HydroEos<T>, S: ShearEnergy<T>> SolidFluid<T, E, S> {
    /// `Model::hllc_at`: the faces in blocks ([`in_blocks`]), each solved by the
    /// arithmetic of [`Hllc`]'s `solve` without its branches: the star parameters of
    /// both sides, then the star state of the side that `solve` samples (`u* >= 0`: the
    /// left one), its inputs selected first, with the shear energy and the phases'
    /// Hugoniot energies in their forms without branches. A face off that path (a
    /// supersonic one, whose flux is the upwind state's, or one whose shear energy or
    /// Hugoniot has no exact result there) is solved again by `Hllc::solve`.
    #[inline(always)]
    pub(super) fn hllc_batch<'a>(
        &self,
        faces: impl Fn(usize) -> (&'a SolidFluidLocal<T>, &'a SolidFluidLocal<T>),
        at: &[usize],
        mut write: impl FnMut(usize, FaceFlux<T, SVector<T, 13>>),
    ) where
        T: 'a,
    {
        let transmission = self.shear_transmission();
        let outcome: Result<(), Infallible> = in_blocks(
            at,
            &mut (),
            #[inline(always)]
            |_, f| {
                let (l, r) = faces(f);
                let mut x = [T::zero(); 2 * SIDE];
                x[..SIDE].copy_from_slice(&side_of(l));
                x[SIDE..].copy_from_slice(&side_of(r));
                x
            },
            #[inline(always)]
            |x| self.hllc_kernel(x, transmission),
            #[inline(always)]
            |_, f, result| {
                let flux = match result {
                    Some(y) => FaceFlux {
                        flux: SVector::from_fn(|k, _| y[k]),
                        u: y[13],
                        v_left: y[14],
                        v_right: y[15],
                    },
                    None => {
                        let (l, r) = faces(f);
                        Hllc.solve(self, l, r)
                    }
                };
                write(f, flux);
                Ok(())
            },
        );
        let Ok(()) = outcome;
    }

    /// One face of [`SolidFluid::hllc_batch`] (`transmission`: its
    /// [`SolidFluid::shear_transmission`]): the flux, `u*`, `v*_L`, `v*_R`, and whether
    /// they are `Hllc::solve`'s.
    #[inline(always)]
    fn hllc_kernel(&self, x: [T; 2 * SIDE], transmission: (bool, T)) -> ([T; 16], bool) {
        let (left, right) = (local_of_side(&x, 0), local_of_side(&x, SIDE));
        let (l, r) = (self.mechanics(&left), self.mechanics(&right));
        let (sl, sr) = davis_speeds(&l, &r);
        let transmits = transmits_shear_between(transmission, x[0], x[SIDE]);
        let (ls, rs) = Hllc::star_parameters(transmits, (&l, &r), (sl, sr));
        let take_left = ls.u >= T::zero();
        let mut sampled = [T::zero(); SIDE];
        for (k, v) in sampled.iter_mut().enumerate() {
            *v = if take_left { x[k] } else { x[SIDE + k] };
        }
        let star = if take_left { ls } else { rs };
        let shear = self.solid.shear();
        let (state, exact) = self.star_state_with(
            &local_of_side(&sampled, 0),
            &star,
            #[inline(always)]
            |rho, g| shear.plane_energy_and_stress_branchless(rho, g),
            #[inline(always)]
            |eos, jump, _, _| hugoniot_star_energy(eos, jump),
        );
        let ff = Hllc::star_flux(self, state, &star, (ls.v, rs.v));
        let mut y = [T::zero(); 16];
        y[..13].copy_from_slice(ff.flux.as_slice());
        y[13..].copy_from_slice(&[ff.u, ff.v_left, ff.v_right]);
        // `solve` gives a supersonic face (`S_L >= 0` or `S_R <= 0`) the upwind flux.
        (y, exact & !(sl >= T::zero()) & !(sr <= T::zero()))
    }

    /// `Model::flux_states_at`: the arithmetic of `Model::local` without its branches,
    /// the sound speed and the rest of the local state; the stresses are those of
    /// `SolidFluidLocal::sigma11` and `sigma12`.
    #[inline(always)]
    pub(super) fn flux_state_batch(
        &self,
        prims: &[SVector<T, 12>],
        at: &[usize],
        out: &mut [FluxState<T, SVector<T, 13>>],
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
                let w = SVector::from(w);
                let (ee, dev, admissible, exact) = self.local_test_and_shear(&w);
                let (st, _, _) = self.assembled_state(&w, ee);
                let sigma11 = mixture_sigma11(&w, dev.s11);
                let sigma12 = w[0] * dev.s12;
                let computed = [
                    st[0], st[1], st[2], st[3], st[4], st[11], st[12], sigma11, sigma12,
                ];
                (computed, admissible & exact)
            },
            #[inline(always)]
            |w, r, o| {
                let c = |k: usize| r[k];
                *o = FluxState {
                    state: state_of_prim(w, [c(0), c(1), c(2), c(3), c(4), c(5), c(6)]),
                    u: w[3],
                    v: w[4],
                    sigma11: c(7),
                    sigma12: c(8),
                };
            },
            #[inline(always)]
            |w, o| write_ok(self.local(w).map(|l| FluxState::of(self, &l)), o),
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

    /// `Model::signal_speeds_of_state_at`: the primitive variables and the sound speed
    /// of `local_of_state_batch`, without the rest of the local state.
    #[inline(always)]
    pub(super) fn signal_speeds_of_state_batch(
        &self,
        states: &[SVector<T, 13>],
        at: &[usize],
        out: &mut [(T, T)],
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
                let ((w, _, _), good, exact) = self.prim_with_shear_test(&SVector::from(s));
                let c = self.mixture_sound_speed(w[0], [w[1], w[2]], [w[5], w[6]], s[0] + s[1]);
                ([w[3].abs() + c, w[4].abs() + c], good & exact)
            },
            #[inline(always)]
            |_, [normal, tangential], o| *o = (normal, tangential),
            #[inline(always)]
            |s, o| {
                let speeds = self
                    .local_of_state(s)
                    .map(|l| signal_speeds(&self.mechanics(&l)));
                write_ok(speeds, o)
            },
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
    /// scalar one (for the signal speeds and the flux states, those of the scalar local
    /// state), on AVX2 (the kernel the schemes run) and on baseline code.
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
            let mut coeffs = vec![model.nonconservative(&placeholder); n];
            let mut speeds = vec![(-1.0, -1.0); n];
            let mut flux_states = vec![FluxState::of(&model, &placeholder); n];
            let mut oks = [(); 4].map(|()| vec![false; n]);
            let mut go = || {
                let [a, b, c, d] = &mut oks;
                model.local_of_state_at(&states, &at, &mut locals, a);
                model.flux_states_at(&prims, &at, &mut flux_states, b);
                model.nonconservative_of_state_at(&states, &at, &mut coeffs, c);
                model.signal_speeds_of_state_at(&states, &at, &mut speeds, d);
            };
            if avx2 {
                crate::scheme::isa::widest(&mut go);
            } else {
                go();
            }
            (locals, flux_states, coeffs, speeds, oks)
        };
        let bits = |l: &SolidFluidLocal<f64>| format!("{:?}", l.state.map(f64::to_bits));
        for avx2 in [true, false] {
            let (locals, flux_states, coeffs, speeds, oks) = run(avx2);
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
                // The state and stresses of the scalar local state, to the bit.
                let scalar = model.local(&prims[i]);
                assert_eq!(oks[1][i], scalar.is_ok(), "cell {i}");
                if let Ok(l) = scalar {
                    let expected = FluxState::of(&model, &l);
                    let f = &flux_states[i];
                    let bits = |f: &FluxState<f64, SVector<f64, 13>>| {
                        let mut b: Vec<u64> = f.state.iter().map(|x| x.to_bits()).collect();
                        b.extend([f.u, f.v, f.sigma11, f.sigma12].map(f64::to_bits));
                        b
                    };
                    assert_eq!(bits(f), bits(&expected), "cell {i}");
                }
                let scalar = model.nonconservative_of_state(&states[i]);
                assert_eq!(oks[2][i], scalar.is_ok(), "cell {i}");
                if let Ok(hk) = scalar {
                    assert_eq!(format!("{hk:?}"), format!("{:?}", coeffs[i]), "cell {i}");
                }
                // The speeds of the scalar local state, to the bit.
                let scalar = model.local_of_state(&states[i]);
                assert_eq!(oks[3][i], scalar.is_ok(), "cell {i}");
                if let Ok(l) = scalar {
                    let m = model.mechanics(&l);
                    let expected = (m.u.abs() + m.sound_speed, m.v.abs() + m.sound_speed);
                    let bits = |(a, b): (f64, f64)| (a.to_bits(), b.to_bits());
                    assert_eq!(bits(speeds[i]), bits(expected), "cell {i}");
                }
            }
            // Both outcomes were exercised, the inexact path too, and the cells outside
            // `at` were not touched.
            assert!(good > 30 && bad > 10, "{good} good, {bad} bad");
            let subnormal = |i: &usize| {
                let g = SolidFluid::<f64>::finger_of_state(&states[*i]).det();
                g > 0.0 && !g.is_normal()
            };
            assert!(
                at.iter()
                    .any(|&i| subnormal(&i) && oks[0][i] && oks[2][i] && oks[3][i])
            );
            assert!(
                at.iter()
                    .any(|&i| subnormal(&i) && !oks[0][i] && !oks[2][i] && !oks[3][i])
            );
            let untouched = |i: usize| {
                locals[i] == placeholder
                    && coeffs[i] == model.nonconservative(&placeholder)
                    && speeds[i] == (-1.0, -1.0)
                    && flux_states[i] == FluxState::of(&model, &placeholder)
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
                    .all(|&i| locals[i] == placeholder && speeds[i] == (-1.0, -1.0))
            );
        }
    }

    /// The batched HLLC gives every face the bits of `Hllc::solve`, once and in the
    /// order of `at`, on AVX2 and on baseline code, with and without sliding; faces of
    /// every kind are met (subsonic ones on the kernel's path, supersonic ones both
    /// ways, shear transmitted or not, star states on either side, and faces whose
    /// Hugoniot has no admissible pressure, which `solve` redoes).
    #[test]
    fn batched_hllc_gives_the_scalar_bits() {
        use crate::model::GhostFluid;
        let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
        for sliding in [false, true] {
            let mut model = SolidFluid::new(cu, presets::air());
            if sliding {
                model = model.with_sliding(0.5, Some(GhostFluid::Swapped)).unwrap();
            }
            let mut locals: Vec<_> = states(&model)
                .iter()
                .filter_map(|s| model.local_of_state(s).ok())
                .collect();
            // Air (and copper) streaming fast both ways: supersonic faces, and air
            // colliding beyond its Hugoniot's compression limit.
            for k in [1, 2] {
                for u in [-12e3, -9e3, -2e3, 2e3, 9e3, 12e3] {
                    let mut w = *locals[k].prim();
                    w[3] = u;
                    locals.push(model.local(&w).unwrap());
                }
            }
            let n = locals.len();
            let pairs: Vec<(usize, usize)> = (0..n)
                .flat_map(|i| [(i, (i + 1) % n), ((i + 5) % n, i), (i, n - 1 - i)])
                .collect();
            // Out of order and not every face.
            let at: Vec<usize> = (0..pairs.len()).rev().filter(|f| f % 7 != 3).collect();
            let face = |f: usize| (&locals[pairs[f].0], &locals[pairs[f].1]);
            let bits = |ff: &FaceFlux<f64, SVector<f64, 13>>| {
                let mut b: Vec<u64> = ff.flux.iter().map(|x| x.to_bits()).collect();
                b.extend([ff.u, ff.v_left, ff.v_right].map(f64::to_bits));
                b
            };
            for avx2 in [true, false] {
                let mut written = Vec::new();
                let mut go = || model.hllc_at(face, &at, |f, ff| written.push((f, ff)));
                if avx2 {
                    crate::scheme::isa::widest(&mut go);
                } else {
                    go();
                }
                let order: Vec<usize> = written.iter().map(|w| w.0).collect();
                assert_eq!(order, at);
                for (f, ff) in &written {
                    let (l, r) = face(*f);
                    assert_eq!(bits(ff), bits(&Hllc.solve(&model, l, r)), "face {f}");
                }
            }
            // The kinds of faces met, by the kernel's own account.
            let (mut exact, mut supersonic, mut redone, mut sides) = (0, 0, 0, [0, 0]);
            let mut unsheared = 0;
            for &f in &at {
                let (l, r) = face(f);
                let mut x = [0.0; 2 * SIDE];
                x[..SIDE].copy_from_slice(&side_of(l));
                x[SIDE..].copy_from_slice(&side_of(r));
                let (_, ok) = model.hllc_kernel(x, model.shear_transmission());
                let (ml, mr) = (model.mechanics(l), model.mechanics(r));
                let (sl, sr) = davis_speeds(&ml, &mr);
                let fast = sl >= 0.0 || sr <= 0.0;
                match (ok, fast) {
                    (true, false) => exact += 1,
                    (false, true) => supersonic += 1,
                    (false, false) => redone += 1,
                    (true, true) => panic!("face {f}: a supersonic face on the kernel's path"),
                }
                if !fast {
                    let transmits = model.transmits_shear(l, r);
                    unsheared += usize::from(!transmits);
                    let (ls, _) = Hllc::star_parameters(transmits, (&ml, &mr), (sl, sr));
                    sides[usize::from(ls.u >= 0.0)] += 1;
                }
            }
            assert!(
                exact > 150 && supersonic > 3 && redone > 10,
                "{exact} {supersonic} {redone}"
            );
            assert!(sides[0] > 50 && sides[1] > 50, "{sides:?}");
            assert_eq!(unsheared > 50, sliding, "{unsheared}");
        }
    }
}
