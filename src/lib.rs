//! # solidfluid
//!
//! Building blocks for simulating high-speed impacts between compressible elastic–plastic
//! solids and compressible fluids with the Eulerian diffuse-interface model of
//! N. Favrie and S. L. Gavrilyuk, *Diffuse interface model for compressible fluid –
//! compressible elastic–plastic solid interaction*, J. Comput. Phys. 231 (2012) 2695–2723.
//! Equation numbers in this documentation, e.g. (57), are that paper's.
//!
//! ## Conventions (stated once, used everywhere)
//! - **SI units**: m, s, kg, Pa, J kg⁻¹ for specific energies, m s⁻¹ for speeds.
//! - **Stress sign**: the Cauchy stress is `sigma = -p I + S`, tension positive. Under
//!   compression `p > 0` and `sigma_11 < 0`; the deviator `S` is trace-free; fluids have
//!   `S = 0`.
//! - **Phases**: `s` is the solid, `g` the fluid (gas or liquid); `alpha_k` are volume
//!   fractions, `rho_k` phase densities, `alpha_k rho_k` partial densities.
//! - **Kinematics**: the cobasis matrix `E = [E^1 | E^2 | E^3]` has the vectors
//!   `E^beta = grad X^beta` as columns; the Finger tensor is `G = E E^T`.
//!
//! ## Where to start
//! - [`eos`]: the hydrodynamic equation of state trait [`HydroEos`] and the
//!   [`StiffenedGas`];
//! - [`shear`]: the shear-energy trait [`ShearEnergy`] and the paper's energy
//!   [`QuadraticShear`] (eqs. (12)–(13));
//! - [`material`]: [`Fluid`] and [`Solid`], their wave speeds, the elastic Hugoniot and
//!   Hugoniot elastic limit, and the paper's [`presets`];
//! - [`mixture`]: the mixture EOS (57) and the stiff pressure equilibrium (56);
//! - [`model`]: the equation systems ([`model::Euler`], [`model::TwoFluid`],
//!   [`model::SolidFluid`]) behind the [`model::Model`] trait;
//! - [`riemann`]: [`riemann::Hllc`] and [`riemann::Hll`] behind
//!   [`riemann::RiemannSolver`];
//! - [`scheme`]: the finite-volume driver [`scheme::Simulation`]; [`relax`]: the
//!   relaxation operators it applies after each step (plastic, pressure, residual reset);
//! - [`scheme::PlaneSimulation`]: the 2D plane driver, the same 1D scheme swept along
//!   `x` and `y` by dimensional splitting;
//! - [`parallel`]: distributed 2D runs over MPI ranks (slabs of rows, halo exchange,
//!   results identical bit for bit to one rank; the MPI transport needs feature `mpi`);
//! - [`checkpoint`]: save a run's full state to a file and restore it, to restart a run
//!   bit for bit ([`scheme::Simulation::save_checkpoint`],
//!   [`scheme::Simulation::restore_checkpoint`]);
//! - [`geometry`]: 2D shapes for initial regions and the fraction of each cell they
//!   cover;
//! - `scene` (feature `scene`): TOML scene files (1D and 2D) and their runner; `plot`
//!   (feature `plot`): PNG figures of profiles and 2D field maps;
//!   [`output`]: CSV profiles and VTK files of 2D fields; [`exact`]: exact solutions used
//!   as test truth;
//! - [`Error`]: every fallible call returns [`Result`], naming the offending parameter or
//!   variable, its value and why it was rejected.
//!
//! The derivations behind the code are in the repository's `docs/model.md`; a solver
//! of your own built from these pieces, without the driver, is
//! `examples/custom_solver.rs`.

#![warn(missing_docs)]
// `!(x > 0)` is how this crate rejects NaN along with non-positive values, on purpose.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod blocks;
pub mod checkpoint;
pub mod eos;
pub mod error;
pub mod exact;
pub mod geometry;
pub mod material;
pub mod mixture;
pub mod model;
pub mod output;
pub mod parallel;
#[cfg(feature = "plot")]
pub mod plot;
pub mod real;
pub mod relax;
pub mod riemann;
mod roots;
#[cfg(feature = "scene")]
pub mod scene;
pub mod scheme;
pub mod shear;
pub mod tensor;

pub use eos::{HydroEos, StiffenedGas};
pub use error::{Error, Result, StateError};
pub use material::{Fluid, Solid, presets};
pub use real::Real;
pub use shear::{PlaneDeviator, PlaneFinger, QuadraticShear, ShearEnergy};

/// The README's code blocks, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
