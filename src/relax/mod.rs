//! Relaxation operators, applied cell by cell after each hyperbolic step (model spec
//! §7.1): first the plastic relaxation ([`PlasticRelaxation`]), then the stiff pressure
//! relaxation ([`PressureRelaxation`]).
//!
//! Operators compose as tuples, applied left to right: `()` does nothing and costs
//! nothing, `(a, b)` applies `a` then `b`.

mod plastic;
mod pressure;
mod reset;

pub use plastic::{
    PlasticRelaxation, PlasticVariant, Svd2, principal_deviator, stretches_for_deviator,
};
pub use pressure::{EquilibriumMethod, PressureRelaxation};
pub use reset::ResidualSolidReset;

use crate::blocks::in_blocks;
use crate::model::Model;
use crate::{Real, StateError};
use nalgebra::SVector;

/// The relaxations of the paper's impact scenes, in the order they act after each step
/// (model spec §7.1): the residual-solid reset, the plastic relaxation, then the stiff
/// pressure equilibrium.
pub type ImpactRelaxations<T> = (
    ResidualSolidReset<T>,
    (PlasticRelaxation<T>, PressureRelaxation),
);

/// [`ImpactRelaxations`] with the reset below `alpha_s = 0.01`, instantaneous
/// plasticity and the closed-form pressure equilibrium: what the crate's impact examples
/// (Wilkins, the plate impact, the Taylor bar, the disc perforation) use.
///
/// The plastic relaxation skips the cells below the same `alpha_s = 0.01`: the reset has
/// just given them the isotropic cobasis `j I`, whose deviator is zero, so the projection
/// would compute the SVD and return them unchanged. Skipping them gives the same bits.
pub fn impact_relaxations<T: Real>() -> ImpactRelaxations<T> {
    let residual = T::lit(0.01);
    (
        ResidualSolidReset {
            alpha_max: residual,
        },
        (
            PlasticRelaxation::instantaneous_from(residual),
            PressureRelaxation::default(),
        ),
    )
}

/// A relaxation operator acting on one cell's stored state over a time step `dt`.
pub trait Relaxation<T: Real, M: Model<T>>: Clone + std::fmt::Debug + Send + Sync {
    /// Relaxes `state` in place; on error the state may be partly modified (the driver
    /// keeps its own copy of the last good state).
    fn relax(&self, model: &M, state: &mut M::State, dt: T) -> Result<(), StateError>;

    /// Relaxes the states of `states` named by `at` (distinct indices), as
    /// [`Relaxation::relax`] on each in the order of `at`; the error names the index of
    /// the first state that fails, and the states after it in `at` may be left
    /// unrelaxed. The default calls `relax` cell by cell. An operator overrides it with a
    /// batched kernel where one pays ([`PressureRelaxation`], [`ResidualSolidReset`] on
    /// [`crate::model::SolidFluid`]): the drivers call it for each line of cells, compiled
    /// for the widest instruction set (`scheme::isa`), so it must be inlined into its
    /// caller to be vectorized.
    #[inline(always)]
    fn relax_at(
        &self,
        model: &M,
        states: &mut [M::State],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        relax_each(self, model, states, at, dt)
    }

    /// Whether [`Relaxation::relax`] is a function of the state alone, not of `dt`
    /// (default: false). The drivers then remember each cell's last input and result and
    /// give a cell whose input is bit for bit the last one the last result, which is what
    /// relaxing it again would compute: undisturbed regions are not relaxed again. True
    /// for the instantaneous operators (pressure equilibrium, residual reset,
    /// instantaneous plasticity), false for the finite-rate plastic variants.
    fn independent_of_dt(&self) -> bool {
        false
    }
}

/// [`Relaxation::relax_at`] cell by cell: `relax` on each state of `at` in turn.
#[inline(always)]
pub(crate) fn relax_each<T: Real, M: Model<T>, X: Relaxation<T, M>>(
    relaxation: &X,
    model: &M,
    states: &mut [M::State],
    at: &[usize],
    dt: T,
) -> Result<(), (usize, StateError)> {
    for &i in at {
        relaxation
            .relax(model, &mut states[i], dt)
            .map_err(|e| (i, e))?;
    }
    Ok(())
}

/// [`Relaxation::relax_at`] for a model whose states are `N`-vectors, in blocks of
/// columns ([`crate::blocks`]): `kernel(state)` gives the new values of the components
/// `written` and whether the cell is on the operator's common path (computed without
/// branches, vectorized); `relax` redoes every cell off that path.
#[inline(always)]
pub(crate) fn relax_in_blocks<T, M, X, const N: usize, const K: usize>(
    relaxation: &X,
    (model, states, at, dt): (&M, &mut [SVector<T, N>], &[usize], T),
    written: [usize; K],
    kernel: impl Fn(SVector<T, N>) -> ([T; K], bool),
) -> Result<(), (usize, StateError)>
where
    T: Real,
    M: Model<T, State = SVector<T, N>>,
    X: Relaxation<T, M>,
{
    in_blocks(
        at,
        states,
        #[inline(always)]
        |states, i| states[i].data.0[0],
        #[inline(always)]
        |x| kernel(SVector::from(x)),
        #[inline(always)]
        |states, i, outcome| match outcome {
            Some(values) => {
                for (&k, v) in written.iter().zip(values) {
                    states[i][k] = v;
                }
                Ok(())
            }
            None => relaxation
                .relax(model, &mut states[i], dt)
                .map_err(|e| (i, e)),
        },
    )
}

impl<T: Real, M: Model<T>> Relaxation<T, M> for () {
    #[inline]
    fn relax(&self, _model: &M, _state: &mut M::State, _dt: T) -> Result<(), StateError> {
        Ok(())
    }

    fn independent_of_dt(&self) -> bool {
        true
    }
}

impl<T: Real, M: Model<T>, A: Relaxation<T, M>, B: Relaxation<T, M>> Relaxation<T, M> for (A, B) {
    #[inline]
    fn relax(&self, model: &M, state: &mut M::State, dt: T) -> Result<(), StateError> {
        self.0.relax(model, state, dt)?;
        self.1.relax(model, state, dt)
    }

    /// `a` on all the cells, then `b`: the same per cell as `a` then `b` on each cell in
    /// turn. Where `a` fails at a cell, `b` still relaxes the cells before it, so that
    /// the error is that of the first cell where either fails, as cell by cell.
    #[inline(always)]
    fn relax_at(
        &self,
        model: &M,
        states: &mut [M::State],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        if let Err((i, e)) = self.0.relax_at(model, states, at, dt) {
            let before = at.iter().position(|&k| k == i).unwrap_or(at.len());
            self.1.relax_at(model, states, &at[..before], dt)?;
            return Err((i, e));
        }
        self.1.relax_at(model, states, at, dt)
    }

    fn independent_of_dt(&self) -> bool {
        self.0.independent_of_dt() && self.1.independent_of_dt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::HydroEos;
    use crate::model::{Euler, SolidFluid, TwoFluid, varied_states};
    use crate::scheme::isa::widest;
    use crate::shear::ShearEnergy;
    use crate::{Solid, presets};
    use nalgebra::SVector;

    /// The outcome of `relax` on each cell of `at` of `states`, in turn: the relaxed
    /// states, and the first failure (its cell and message).
    fn cell_by_cell<M: Model<f64>, X: Relaxation<f64, M>>(
        x: &X,
        model: &M,
        states: &[M::State],
        at: &[usize],
    ) -> (Vec<M::State>, Option<(usize, String)>) {
        let mut out = states.to_vec();
        for &i in at {
            if let Err(e) = x.relax(model, &mut out[i], 1e-9) {
                return (out, Some((i, e.to_string())));
            }
        }
        (out, None)
    }

    /// `relax_at` on `at`, on AVX2 (as the drivers call it) or on baseline code.
    fn batched<M: Model<f64>, X: Relaxation<f64, M>>(
        x: &X,
        model: &M,
        states: &[M::State],
        at: &[usize],
        avx2: bool,
    ) -> (Vec<M::State>, Option<(usize, String)>) {
        let mut out = states.to_vec();
        let mut go = || x.relax_at(model, &mut out, at, 1e-9);
        let outcome = if avx2 { widest(&mut go) } else { go() };
        (out, outcome.err().map(|(i, e)| (i, e.to_string())))
    }

    fn bits<const N: usize>(s: &SVector<f64, N>) -> [u64; N] {
        s.data.0[0].map(f64::to_bits)
    }

    /// Checks that `relax_at` of `x` gives, cell by cell, the bits and the failures of
    /// `relax` (`fails`: whether `x` rejects some of `states`): on the cells `relax`
    /// relaxes, all together, then on all of them (the first failure in the order of
    /// `at`, and the cells before it relaxed alike), on AVX2 and on baseline code.
    fn check_batched<const N: usize, M, X>(
        x: &X,
        model: &M,
        states: &[SVector<f64, N>],
        at: &[usize],
        fails: bool,
    ) where
        M: Model<f64, State = SVector<f64, N>>,
        X: Relaxation<f64, M>,
    {
        let good: Vec<usize> = at
            .iter()
            .copied()
            .filter(|&i| x.relax(model, &mut states[i].clone(), 1e-9).is_ok())
            .collect();
        let rejected = at.len() - good.len();
        assert!(
            good.len() > 30 && (rejected > 10) == fails,
            "{x:?}: {rejected}"
        );
        let (reference, none) = cell_by_cell(x, model, states, &good);
        assert!(none.is_none());
        let (with_failure, failure) = cell_by_cell(x, model, states, at);
        let failed = failure.as_ref().map_or(usize::MAX, |f| f.0);
        let before = &at[..at.iter().position(|&i| i == failed).unwrap_or(at.len())];
        for avx2 in [true, false] {
            let (relaxed, none) = batched(x, model, states, &good, avx2);
            assert_eq!(none, None);
            for i in 0..states.len() {
                assert_eq!(bits(&relaxed[i]), bits(&reference[i]), "{x:?}, cell {i}");
            }
            let (relaxed, first) = batched(x, model, states, at, avx2);
            assert_eq!(first, failure, "{x:?}");
            for &i in before {
                assert_eq!(bits(&relaxed[i]), bits(&with_failure[i]), "{x:?}, cell {i}");
            }
        }
    }

    /// Each batched relaxation of the solid–fluid model gives, cell by cell, the bits
    /// and the failures of `relax`: on states of every kind (pure and residual phases,
    /// strained, out of pressure equilibrium, inadmissible, with a subnormal `det G`),
    /// in an order that is not the cells' and on more cells than a block.
    #[test]
    fn batched_relaxations_give_the_scalar_bits() {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_IMPACT).unwrap();
        let model = SolidFluid::new(cu, presets::air());
        let states = varied_states(&model);
        let at: Vec<usize> = (0..states.len()).rev().filter(|i| i % 2 == 0).collect();
        // The impact scenes' reset, and one that also resets the mixed cells.
        for alpha_max in [0.01, 0.6] {
            let reset = ResidualSolidReset { alpha_max };
            check_batched(&reset, &model, &states, &at, false);
        }
        check_batched(&PressureRelaxation::default(), &model, &states, &at, true);
        check_batched(&impact_relaxations(), &model, &states, &at, true);
        // Newton's method has no batched path: the same through `relax_each`.
        let newton = PressureRelaxation {
            method: EquilibriumMethod::Newton,
        };
        check_batched(&newton, &model, &states, &at, true);
        // The relaxations acted: cobases reset, volume fractions moved.
        let x = impact_relaxations();
        let good: Vec<usize> = (0..states.len())
            .filter(|&i| x.relax(&model, &mut states[i].clone(), 1e-9).is_ok())
            .collect();
        let (relaxed, _) = batched(&x, &model, &states, &good, true);
        let reset = good
            .iter()
            .filter(|&&i| relaxed[i][7] == 0.0 && states[i][7] != 0.0);
        let moved = good.iter().filter(|&&i| relaxed[i][5] != states[i][5]);
        assert!(reset.count() > 20 && moved.count() > 60);
    }

    /// The batched plastic relaxation's test of the cells inside the yield surface
    /// (`plastic::surely_elastic`) never passes a cell that `relax` moves: on copper cells
    /// sheared to within `1e-14`..`1e-3` of the yield surface on either side (rotated,
    /// compressed and stretched cobases, and with the solid mass negated, an inadmissible
    /// state that `relax` still acts on), the bits are those of `relax` cell by cell, for
    /// each variant; the cells beyond the surface by `1e-12` or more are relaxed, the
    /// ones inside by as much are not.
    #[test]
    fn batched_plastic_relaxation_gives_the_scalar_bits_at_the_yield_surface() {
        let cu: Solid = presets::copper(presets::COPPER_YIELD_TAYLOR_BAR).unwrap();
        let model = SolidFluid::new(cu, presets::air());
        let rho0 = cu.reference_density();
        let eos = *cu.eos();
        // A cobasis `j R(phi) [[1, gamma], [0, 1]] R(theta)`, `C3 = j`.
        let cobasis = |j: f64, gamma: f64, phi: f64, theta: f64| {
            let (c, s) = (phi.cos(), phi.sin());
            let (ct, st) = (theta.cos(), theta.sin());
            let m = [[c, gamma * c - s], [s, gamma * s + c]];
            let e = [
                [m[0][0] * ct - m[0][1] * st, m[0][0] * st + m[0][1] * ct],
                [m[1][0] * ct - m[1][1] * st, m[1][0] * st + m[1][1] * ct],
            ];
            [j * e[0][0], j * e[1][0], j * e[0][1], j * e[1][1], j]
        };
        let state = |e: [f64; 5], alpha: f64| {
            let rho_s = rho0 / (e[0] * e[3] - e[2] * e[1]).abs() / e[4].abs();
            let p = 1e9;
            let g = SolidFluid::<f64>::finger_of_state(&SVector::from([
                0.0, 0.0, 0.0, 0.0, 0.0, 0.0, e[0], e[1], e[2], e[3], e[4], 0.0, 0.0,
            ]));
            let shear = cu.shear().plane_specific_energy(&g);
            let m = alpha * rho_s;
            let mg = (1.0 - alpha) * 1.2;
            let es = m * (eos.internal_energy(rho_s, p) + shear);
            let eg = mg * presets::air().eos().internal_energy(1.2, p);
            SVector::from([
                m,
                mg,
                0.0,
                0.0,
                es + eg,
                alpha,
                e[0],
                e[1],
                e[2],
                e[3],
                e[4],
                es,
                eg,
            ])
        };
        let plastic = PlasticRelaxation::instantaneous();
        let moved = |s: &SVector<f64, 13>| {
            let mut r = *s;
            plastic.relax(&model, &mut r, 1e-9).unwrap();
            r != *s
        };
        let mut states = Vec::new();
        let mut expected = Vec::new();
        for (n, j) in [0.8, 1.0, 1.1].into_iter().enumerate() {
            let (phi, theta) = (0.3 + n as f64, -0.7 * n as f64);
            let at = |gamma: f64| state(cobasis(j, gamma, phi, theta), 1.0 - 1e-4);
            // The shear at which `relax` starts to move the cell, by bisection.
            let (mut lo, mut hi) = (0.0, 0.1);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if moved(&at(mid)) { hi = mid } else { lo = mid }
            }
            for delta in [1e-3, 1e-6, 1e-9, 1e-12, 1e-14, 0.0] {
                for sign in [-1.0, 1.0] {
                    let gamma = hi * (1.0 + sign * delta);
                    states.push(at(gamma));
                    expected.push((delta >= 1e-12).then_some(sign > 0.0));
                }
            }
        }
        // An inadmissible negative solid mass: `relax` decides on `(mu r)^2 S:S` alike.
        let negated: Vec<_> = states
            .iter()
            .map(|s| {
                let mut s = *s;
                s[0] = -s[0];
                s
            })
            .collect();
        states.extend(negated);
        expected.extend(expected.clone());
        for (s, e) in states.iter().zip(&expected) {
            if let Some(beyond) = e {
                assert_eq!(moved(s), *beyond);
            }
        }
        // More cells than a block, in an order that is not theirs.
        let all: Vec<_> = (0..4).flat_map(|_| states.iter().copied()).collect();
        let at: Vec<usize> = (0..all.len()).rev().collect();
        let small_strain = PlasticRelaxation::new(PlasticVariant::SmallStrain { tau0: 1e-12 });
        let ode = PlasticRelaxation::new(PlasticVariant::Ode {
            tau0: 1e-12,
            exponent: 1.0,
        });
        check_batched(&plastic, &model, &all, &at, false);
        check_batched(&small_strain.unwrap(), &model, &all, &at, false);
        check_batched(&ode.unwrap(), &model, &all, &at, false);
    }

    /// The batched pressure relaxation of the two-fluid model gives the bits and the
    /// failures of `relax`, on water–air cells of every kind: either phase pure or
    /// residual, out of pressure equilibrium, and inadmissible ones (each check of
    /// `relax` failed somewhere, a phase energy below its floor).
    #[test]
    fn batched_two_fluid_relaxation_gives_the_scalar_bits() {
        let (water, air) = (presets::water(), presets::air());
        let eos = [*water.eos(), *air.eos()];
        let model = TwoFluid::new(eos[0], eos[1]);
        let states: Vec<SVector<f64, 8>> = (0..150)
            .map(|i| {
                let x = i as f64 / 150.0;
                let wave = (23.0 * x).sin();
                let alpha = [1.0 - 1e-6, 1e-6, 0.5 + 0.4 * wave][i % 3];
                let rho = [1000.0 * (1.0 + 0.01 * wave), 1.2 * (1.0 + 0.5 * wave)];
                let p = [1e5 + 1e8 * wave.abs(), 1e5 + 3e4 * wave.abs()];
                let (u, v) = (100.0 * wave, 20.0 * (5.0 * x).cos());
                let alphas = [alpha, 1.0 - alpha];
                let m = [0, 1].map(|k| alphas[k] * rho[k]);
                let e = [0, 1].map(|k| m[k] * eos[k].internal_energy(rho[k], p[k]));
                let total = e[0] + e[1] + 0.5 * (m[0] + m[1]) * (u * u + v * v);
                let (ru, rv) = ((m[0] + m[1]) * u, (m[0] + m[1]) * v);
                let mut s = SVector::from([m[0], m[1], ru, rv, total, alpha, e[0], e[1]]);
                match i % 11 {
                    3 => s[5] = 1.5,
                    5 => s[0] = -s[0],
                    7 => s[6] = -1e20 * s[0],
                    8 => s[2] = f64::NAN,
                    9 => s[1] = f64::INFINITY,
                    _ => {}
                }
                s
            })
            .collect();
        let at: Vec<usize> = (0..states.len()).rev().filter(|i| i % 2 == 0).collect();
        check_batched(&PressureRelaxation::default(), &model, &states, &at, true);
        let newton = PressureRelaxation {
            method: EquilibriumMethod::Newton,
        };
        check_batched(&newton, &model, &states, &at, true);
    }

    /// A relaxation of the Euler model that fails at the cells whose density is `bad`.
    #[derive(Debug, Clone)]
    struct FailsAt(f64);

    type Gas = Euler<crate::StiffenedGas<f64>>;

    impl Relaxation<f64, Gas> for FailsAt {
        fn relax(&self, _: &Gas, s: &mut SVector<f64, 4>, _: f64) -> Result<(), StateError> {
            if s[0] == self.0 {
                return Err(StateError::new("density", s[0], "marked"));
            }
            s[3] += 1.0;
            Ok(())
        }
    }

    /// A pair applies its operators one after the other on all the cells, yet fails where
    /// cell-by-cell application fails first: here the second operator, at a cell before
    /// the first operator's failure.
    #[test]
    fn a_pair_fails_at_the_first_cell_either_operator_fails() {
        let model = Euler::new(*presets::air().eos());
        let states: Vec<SVector<f64, 4>> = (0..8)
            .map(|i| SVector::from([1.0 + i as f64, 0.0, 0.0, 1.0]))
            .collect();
        let at: Vec<usize> = (0..8).collect();
        let pair = (FailsAt(6.0), FailsAt(4.0));
        let (expected, failure) = cell_by_cell(&pair, &model, &states, &at);
        assert_eq!(failure.as_ref().map(|f| f.0), Some(3));
        let (relaxed, first) = batched(&pair, &model, &states, &at, false);
        assert_eq!(first, failure);
        assert_eq!(relaxed[..3], expected[..3]);
        // Without the second operator's failure, the first one's.
        let pair = (FailsAt(6.0), FailsAt(0.5));
        let (_, failure) = cell_by_cell(&pair, &model, &states, &at);
        assert_eq!(failure.as_ref().map(|f| f.0), Some(5));
        assert_eq!(batched(&pair, &model, &states, &at, false).1, failure);
    }
}
