//! Stiff pressure relaxation with the mixture-EOS reinitialisation (paper §5.4; model
//! spec §6).

use super::{Relaxation, relax_each, relax_in_blocks};
use crate::eos::{HydroEos, StiffenedGas};
use crate::mixture::{
    Equilibrium, Phase, equilibrate, equilibrate_two_stiffened_gases,
    equilibrate_two_stiffened_gases_test, mixture_pressure,
};
use crate::model::{Model, SolidFluid, TwoFluid, check_fraction, check_positive};
use crate::real::all_finite;
use crate::shear::ShearEnergy;
use crate::{Error, Real, StateError};
use nalgebra::SVector;

/// How the equilibrium pressure (56) is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum EquilibriumMethod {
    /// The closed-form root of the quadratic (two stiffened gases): exact and about 3.5
    /// times cheaper than Newton.
    #[default]
    ClosedForm,
    /// Safeguarded Newton (any number of phases).
    Newton,
}

/// The stiff pressure relaxation of a two-phase cell, steps 5–7 of spec §7.1:
///
/// 1. solve (56) for the common pressure `p_f` and the relaxed volume fractions
///    (phase masses, momentum, total energy and cobasis frozen);
/// 2. compute the mixture pressure `p` from the *total* energy with the mixture EOS (57),
///    `rho e^h = rho E - rho |v|^2/2 - alpha_s rho_s e^e_s`;
/// 3. reset the phase energies to that pressure: `alpha_k rho_k e_k = alpha_k rho_k
///    e_k(rho_k, p)` (plus `alpha_s rho_s e^e_s` for the solid), so that
///    `sum_k alpha_k rho_k e_k + rho |v|^2/2 = rho E` exactly.
///
/// Afterwards both phase pressures equal `p`. Step 2 makes the total energy the
/// controlling quantity: the phase energies only serve to predict the volume fractions.
/// Three safeguards keep a cell going where the predicted phase energies are poor (they
/// only predict): where a predicted phase pressure is below its floor (a strongly
/// expanded residual phase), step 1 is skipped; where the relaxed volume fractions admit
/// no pressure from (57), the unrelaxed ones are kept; where those admit none either
/// (a solid in tension holding a residual gas, which cannot be in tension, with less
/// total energy than its phases predict), the pressure `p_f` of (56) is kept (or, where
/// (56) was skipped, a predicted phase pressure that both phases admit) and the volume
/// fractions are those at which (57) gives it: the gas expands and a cavity opens, as
/// the paper's cracks do where strong rarefactions occur. Steps 2–3 still
/// apply, so the total energy stays exact. Only if none gives an admissible pressure is
/// it an error.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PressureRelaxation {
    /// The method for step 1.
    pub method: EquilibriumMethod,
}

impl PressureRelaxation {
    fn equilibrium<T: Real>(
        &self,
        phases: &[Phase<T, StiffenedGas<T>>; 2],
        pressures: &[T; 2],
    ) -> Result<Equilibrium<T, 2>, StateError> {
        let result = match self.method {
            EquilibriumMethod::ClosedForm => equilibrate_two_stiffened_gases(phases, pressures),
            EquilibriumMethod::Newton => equilibrate(phases, pressures),
        };
        result.map_err(|e| match e {
            Error::NonPhysicalState(s) => s,
            other => StateError::new("pressure equilibrium", f64::NAN, failure_reason(&other)),
        })
    }
}

fn failure_reason(e: &Error) -> &'static str {
    match e {
        Error::NoConvergence { .. } => "the equilibrium pressure iteration did not converge",
        _ => "the equilibrium pressure could not be computed",
    }
}

/// Steps 1–3 for a cell of two stiffened gases with volume fraction `alpha` of phase 1,
/// partial densities `mass`, predicted phase pressures `predicted` and hydrodynamic
/// energy `rho_e_hydro`. Returns the relaxed `alpha` and the phases' energies per unit
/// volume `alpha_k rho_k e^h_k` at the mixture-EOS pressure.
///
/// The predicted pressures come from the phase energies of the hyperbolic step, which
/// are only predictions; a phase present only as a residual can be predicted below its
/// pressure floor (a strongly expanded residual solid in gas). Then (56) has no meaning
/// and is skipped: the volume fractions stay, and the mixture EOS alone sets the
/// pressure (which the total energy, not the prediction, controls).
fn relax_two_phases<T: Real>(
    method: &PressureRelaxation,
    eos: [StiffenedGas<T>; 2],
    alpha: T,
    mass: [T; 2],
    predicted: [T; 2],
    rho_e_hydro: T,
) -> Result<(T, [T; 2]), StateError> {
    let phases = phases_at(eos, mass, alpha);
    let admissible = (0..2).all(|k| eos[k].is_admissible(phases[k].density, predicted[k]));
    let pressure_of = |cell: &TwoPhases<T>| {
        let p = mixture_pressure(cell, rho_e_hydro);
        admissible_at(cell, p).then_some(p)
    };
    let mut relaxed = phases;
    let mut p = None;
    let mut p_f = None;
    if admissible {
        let eq = method.equilibrium(&phases, &predicted)?;
        relaxed = relaxed_phases(eos, &eq);
        p = pressure_of(&relaxed);
        p_f = Some(eq.pressure);
    }
    if p.is_none() {
        // The predicted phase energies disagree with the total energy so much that the
        // relaxed volume fractions admit no pressure: keep the volume fractions.
        relaxed = phases;
        p = pressure_of(&relaxed);
    }
    if p.is_none() {
        // Neither admits a pressure: the total energy is below what the phases need at
        // these volume fractions (a solid in tension holding a residual gas, which
        // cannot be in tension). Keep the equilibrium pressure of (56) and take the
        // volume fractions at which (57) gives it: the gas expands, a cavity opens.
        // Without (56) (a predicted pressure below its floor), a predicted phase
        // pressure that both phases admit takes its place.
        let candidates = [p_f, Some(predicted[0]), Some(predicted[1])];
        if let Some(cavity) = candidates
            .into_iter()
            .flatten()
            .find_map(|target| cavity(eos, mass, rho_e_hydro, target))
        {
            relaxed = cavity.0;
            p = Some(cavity.1);
        }
    }
    let Some(p) = p else {
        return Err(StateError::new(
            "mixture pressure",
            mixture_pressure(&relaxed, rho_e_hydro).to_f64_lossy(),
            "the mixture EOS (57) gives a pressure below a phase's floor",
        ));
    };
    Ok((relaxed[0].alpha, energies_at(&relaxed, p)))
}

/// What [`relax_two_phases`] returns on its common path with the closed-form method,
/// computed without branches: the predicted pressures admissible, (56) solved, the
/// mixture pressure (57) admissible at the relaxed volume fractions. Also whether the
/// cell is on that path; where it is not, the result is meaningless and
/// `relax_two_phases` must decide.
#[inline(always)]
fn relax_two_phases_directly<T: Real>(
    eos: [StiffenedGas<T>; 2],
    alpha: T,
    mass: [T; 2],
    predicted: [T; 2],
    rho_e_hydro: T,
) -> ((T, [T; 2]), bool) {
    let phases = phases_at(eos, mass, alpha);
    let admissible = eos[0].is_admissible(phases[0].density, predicted[0])
        & eos[1].is_admissible(phases[1].density, predicted[1]);
    let (eq, solved) = equilibrate_two_stiffened_gases_test(&phases, &predicted);
    let relaxed = relaxed_phases(eos, &eq);
    let p = mixture_pressure(&relaxed, rho_e_hydro);
    let result = (relaxed[0].alpha, energies_at(&relaxed, p));
    (result, admissible & solved & admissible_at(&relaxed, p))
}

/// The two phases of a cell.
type TwoPhases<T> = [Phase<T, StiffenedGas<T>>; 2];

/// The phases of partial densities `mass` at volume fraction `alpha` of the first.
#[inline(always)]
fn phases_at<T: Real>(eos: [StiffenedGas<T>; 2], mass: [T; 2], alpha: T) -> TwoPhases<T> {
    let alphas = [alpha, T::one() - alpha];
    [0, 1].map(|k| Phase {
        eos: eos[k],
        alpha: alphas[k],
        density: mass[k] / alphas[k],
    })
}

/// The phases of an equilibrium.
#[inline(always)]
fn relaxed_phases<T: Real>(eos: [StiffenedGas<T>; 2], eq: &Equilibrium<T, 2>) -> TwoPhases<T> {
    [0, 1].map(|k| Phase {
        eos: eos[k],
        alpha: eq.alpha[k],
        density: eq.density[k],
    })
}

/// Whether both phases admit pressure `p`.
#[inline(always)]
fn admissible_at<T: Real>(phases: &TwoPhases<T>, p: T) -> bool {
    phases[0].eos.is_admissible(phases[0].density, p)
        & phases[1].eos.is_admissible(phases[1].density, p)
}

/// The phases' energies per unit volume, `alpha_k rho_k e_k(rho_k, p)`.
#[inline(always)]
fn energies_at<T: Real>(phases: &TwoPhases<T>, p: T) -> [T; 2] {
    phases.map(|ph| ph.alpha * ph.density * ph.eos.internal_energy(ph.density, p))
}

/// The phases at the volume fractions for which the mixture EOS (57) gives `pressure`
/// (linear in `alpha_1` for stiffened gases, whose `rho e = (p + gamma p_inf)/(gamma -
/// 1)` per unit volume does not depend on the density), if they lie in `(0, 1)` and both
/// phases are admissible there.
fn cavity<T: Real>(
    eos: [StiffenedGas<T>; 2],
    mass: [T; 2],
    rho_e_hydro: T,
    pressure: T,
) -> Option<(TwoPhases<T>, T)> {
    let energy = eos.map(|e| {
        let law = e.affine_energy(T::one());
        law.slope * pressure + law.offset
    });
    let alpha = (rho_e_hydro - energy[1]) / (energy[0] - energy[1]);
    if !(alpha > T::zero() && alpha < T::one()) {
        return None;
    }
    let phases = phases_at(eos, mass, alpha);
    admissible_at(&phases, pressure).then_some((phases, pressure))
}

impl<T: Real, S: ShearEnergy<T>> Relaxation<T, SolidFluid<T, StiffenedGas<T>, S>>
    for PressureRelaxation
{
    fn relax(
        &self,
        model: &SolidFluid<T, StiffenedGas<T>, S>,
        s: &mut <SolidFluid<T, StiffenedGas<T>, S> as Model<T>>::State,
        _dt: T,
    ) -> Result<(), StateError> {
        // The checks of the model's own conversion (volume fraction, partial densities,
        // velocity, det E), which also gives the phase densities.
        let w = SolidFluid::<T, StiffenedGas<T>, S>::unpressured_prim(s)?;
        let ee = model
            .solid()
            .shear()
            .plane_specific_energy(&SolidFluid::<T, StiffenedGas<T>, S>::finger_of_state(s));
        let (eos, predicted, rho_e_hydro) = solid_fluid_inputs(model, s, &w, ee);
        let relaxed = relax_two_phases(self, eos, s[5], [s[0], s[1]], predicted, rho_e_hydro)?;
        set_solid_fluid(s, ee, relaxed);
        Ok(())
    }

    /// With the closed-form method, the cells in blocks of 32, transposed into columns:
    /// the common path of `relax` (an admissible state, the shear energy's exact path,
    /// admissible predicted pressures, (56) solved, an admissible mixture pressure) for
    /// every cell without branches, vectorized, and `relax` itself for every cell off
    /// that path. The same bits as `relax` (the test
    /// `batched_relaxations_give_the_scalar_bits`).
    #[inline(always)]
    fn relax_at(
        &self,
        model: &SolidFluid<T, StiffenedGas<T>, S>,
        states: &mut [SVector<T, 13>],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        closed_form_in_blocks(
            self,
            (model, states, at, dt),
            [5, 11, 12],
            #[inline(always)]
            |s| {
                let (w, valid) = SolidFluid::<T, StiffenedGas<T>, S>::unpressured_test(&s);
                let g = SolidFluid::<T, StiffenedGas<T>, S>::finger_of_state(&s);
                let (ee, exact) = model.solid().shear().plane_specific_energy_branchless(&g);
                let (eos, predicted, rho_e_hydro) = solid_fluid_inputs(model, &s, &w, ee);
                let (relaxed, direct) =
                    relax_two_phases_directly(eos, s[5], [s[0], s[1]], predicted, rho_e_hydro);
                let mut out = s;
                set_solid_fluid(&mut out, ee, relaxed);
                ([out[5], out[11], out[12]], valid & exact & direct)
            },
        )
    }

    /// The equilibrium does not depend on the step.
    fn independent_of_dt(&self) -> bool {
        true
    }
}

/// The `relax_at` of both models: with the closed-form method, [`relax_in_blocks`] with
/// the model's `kernel` (the common path of `relax` without branches, writing the
/// components `written`); with Newton's, which has no batched path, `relax` cell by cell.
#[inline(always)]
fn closed_form_in_blocks<T, M, const N: usize, const K: usize>(
    relaxation: &PressureRelaxation,
    (model, states, at, dt): (&M, &mut [SVector<T, N>], &[usize], T),
    written: [usize; K],
    kernel: impl Fn(SVector<T, N>) -> ([T; K], bool),
) -> Result<(), (usize, StateError)>
where
    T: Real,
    M: Model<T, State = SVector<T, N>>,
    PressureRelaxation: Relaxation<T, M>,
{
    if relaxation.method != EquilibriumMethod::ClosedForm {
        return relax_each(relaxation, model, states, at, dt);
    }
    relax_in_blocks(relaxation, (model, states, at, dt), written, kernel)
}

/// The inputs of [`relax_two_phases`] for a solid–fluid cell `s` with primitive
/// variables `w` (pressures unset) and specific shear energy `ee`: the phases' EOS, the
/// predicted phase pressures (the solid's from its hydrodynamic energy `e_s - e^e_s`) and
/// the hydrodynamic energy per unit volume `rho E - rho |v|^2/2 - alpha_s rho_s e^e_s`.
#[inline(always)]
fn solid_fluid_inputs<T: Real, S: ShearEnergy<T>>(
    model: &SolidFluid<T, StiffenedGas<T>, S>,
    s: &SVector<T, 13>,
    w: &SVector<T, 12>,
    ee: T,
) -> ([StiffenedGas<T>; 2], [T; 2], T) {
    let (rs, rg) = (w[1], w[2]);
    let eos = [*model.solid().eos(), *model.fluid().eos()];
    let predicted = [
        eos[0].pressure(rs, s[11] / s[0] - ee),
        eos[1].pressure(rg, s[12] / s[1]),
    ];
    let rho = s[0] + s[1];
    let kinetic = T::lit(0.5) * (s[2] * s[2] + s[3] * s[3]) / rho;
    (eos, predicted, s[4] - kinetic - s[0] * ee)
}

/// Writes the relaxed volume fraction and phase energies `(alpha, [e_s, e_g])` of
/// [`relax_two_phases`] into solid–fluid state `s` (the solid's with its shear energy
/// `ee` added back).
#[inline(always)]
fn set_solid_fluid<T: Real>(s: &mut SVector<T, 13>, ee: T, (alpha, [es, eg]): (T, [T; 2])) {
    s[5] = alpha;
    s[11] = es + s[0] * ee;
    s[12] = eg;
}

/// The inputs of [`relax_two_phases`] for a two-fluid cell `s`: the phases' EOS, the
/// predicted phase pressures and the internal energy per unit volume `rho E - rho
/// |v|^2/2`.
#[inline(always)]
fn two_fluid_inputs<T: Real>(
    model: &TwoFluid<StiffenedGas<T>>,
    s: &SVector<T, 8>,
) -> ([StiffenedGas<T>; 2], [T; 2], T) {
    let eos = *model.eos();
    let (r1, r2) = (s[0] / s[5], s[1] / (T::one() - s[5]));
    let predicted = [
        eos[0].pressure(r1, s[6] / s[0]),
        eos[1].pressure(r2, s[7] / s[1]),
    ];
    let rho = s[0] + s[1];
    let kinetic = T::lit(0.5) * (s[2] * s[2] + s[3] * s[3]) / rho;
    (eos, predicted, s[4] - kinetic)
}

/// Writes the relaxed volume fraction and phase energies of [`relax_two_phases`] into
/// two-fluid state `s`.
#[inline(always)]
fn set_two_fluid<T: Real>(s: &mut SVector<T, 8>, (alpha, [e1, e2]): (T, [T; 2])) {
    s[5] = alpha;
    s[6] = e1;
    s[7] = e2;
}

impl<T: Real> Relaxation<T, TwoFluid<StiffenedGas<T>>> for PressureRelaxation {
    fn relax(
        &self,
        model: &TwoFluid<StiffenedGas<T>>,
        s: &mut <TwoFluid<StiffenedGas<T>> as Model<T>>::State,
        _dt: T,
    ) -> Result<(), StateError> {
        check_fraction("alpha1", s[5])?;
        check_positive("alpha1_rho1", s[0])?;
        check_positive("alpha2_rho2", s[1])?;
        let (eos, predicted, rho_e) = two_fluid_inputs(model, s);
        let relaxed = relax_two_phases(self, eos, s[5], [s[0], s[1]], predicted, rho_e)?;
        set_two_fluid(s, relaxed);
        Ok(())
    }

    /// With the closed-form method, the cells in blocks of 32, transposed into columns,
    /// as for the solid–fluid model: the common path of `relax` (the checks passed,
    /// admissible predicted pressures, (56) solved, an admissible mixture pressure)
    /// for every cell without branches, and `relax` itself for every cell off it.
    #[inline(always)]
    fn relax_at(
        &self,
        model: &TwoFluid<StiffenedGas<T>>,
        states: &mut [SVector<T, 8>],
        at: &[usize],
        dt: T,
    ) -> Result<(), (usize, StateError)> {
        closed_form_in_blocks(
            self,
            (model, states, at, dt),
            [5, 6, 7],
            #[inline(always)]
            |s| {
                let z = T::zero();
                // The checks of `relax`, as one test.
                let valid = (s[5] > z)
                    & (s[5] < T::one())
                    & (s[0] > z)
                    & (s[1] > z)
                    & all_finite([s[0], s[1]]);
                let (eos, predicted, rho_e) = two_fluid_inputs(model, &s);
                let (relaxed, direct) =
                    relax_two_phases_directly(eos, s[5], [s[0], s[1]], predicted, rho_e);
                let mut out = s;
                set_two_fluid(&mut out, relaxed);
                ([out[5], out[6], out[7]], valid & direct)
            },
        )
    }

    /// The equilibrium does not depend on the step.
    fn independent_of_dt(&self) -> bool {
        true
    }
}
