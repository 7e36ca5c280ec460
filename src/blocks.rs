//! Blocks of cells as columns, for per-cell kernels that the compiler vectorizes: the
//! batched conversions of [`SolidFluid`](crate::model::SolidFluid) and the batched
//! relaxations ([`crate::relax`]).
//!
//! A kernel runs on [`BLOCK`] cells at a time, transposed into columns (one array per
//! component). Its body is the arithmetic of a scalar per-cell function without that
//! function's branches: every check is evaluated and combined into one flag per cell, and
//! every `if` between computed values is a select. Without branches, and reading and
//! writing whole columns, the loop over the block's cells compiles into vector
//! instructions, four cells per instruction under AVX2 (`scheme::isa`). IEEE arithmetic
//! gives the same bits in a vector lane as in a scalar register, and Rust contracts no
//! multiply–add and reorders no sum, so a cell whose flag is set gets the bits of the
//! scalar function; every other cell goes through the scalar function itself
//! (`docs/performance.md`, changes 24 and 27).

use crate::Real;
use std::mem::MaybeUninit;

/// Cells per block: 32 cells' columns of inputs and results take about 7 kB (`f64`) for
/// a conversion and 14 kB for a batch of faces, inside the first-level cache.
const BLOCK: usize = 32;

/// `C` columns of a block: component `k` of cell `j` at `[k][j]`. They start
/// uninitialised: zeroing the columns of every batch (up to 14 kB for the faces) cost a
/// call to `memset` each, 3 % of the Taylor bar's time (`docs/performance.md`, change 34).
type Columns<T, const C: usize> = [[MaybeUninit<T>; BLOCK]; C];

/// Fresh columns.
#[inline(always)]
fn columns<T: Real, const C: usize>() -> Columns<T, C> {
    [[MaybeUninit::uninit(); BLOCK]; C]
}

/// Cell `j` of `columns`.
///
/// # Safety
/// Cell `j` must have been set ([`set_cell`]).
#[inline(always)]
unsafe fn cell_of<T: Real, const C: usize>(columns: &Columns<T, C>, j: usize) -> [T; C] {
    let mut x = [T::zero(); C];
    for (xk, column) in x.iter_mut().zip(columns) {
        // SAFETY: the caller set cell `j`.
        *xk = unsafe { column[j].assume_init() };
    }
    x
}

/// Sets cell `j` of `columns` to `x`.
#[inline(always)]
fn set_cell<T: Real, const C: usize>(columns: &mut Columns<T, C>, j: usize, x: &[T; C]) {
    for (column, &xk) in columns.iter_mut().zip(x) {
        column[j] = MaybeUninit::new(xk);
    }
}

/// Runs `kernel` on the cells named by `at`, a block at a time. `gather(context, i)`
/// gives the inputs of cell `i`; `kernel(inputs)` gives a cell's results and its flag,
/// and runs in one loop over the block's columns (it must be inlined and branch-free to
/// be vectorized); then `finish(context, i, outcome)` takes each cell of the block in
/// the order of `at`, with `outcome` the cell's results where its flag is set and `None`
/// where the scalar function must redo it. The first error of `finish` stops the run
/// and is returned: the cells after it are left as they were.
#[inline(always)]
pub(crate) fn in_blocks<T: Real, C: ?Sized, E, const CI: usize, const CO: usize>(
    at: &[usize],
    context: &mut C,
    gather: impl Fn(&C, usize) -> [T; CI],
    kernel: impl Fn([T; CI]) -> ([T; CO], bool),
    mut finish: impl FnMut(&mut C, usize, Option<[T; CO]>) -> Result<(), E>,
) -> Result<(), E> {
    // Each block reads only the cells it set: `j < block.len()`.
    let (mut input, mut result) = (columns::<T, CI>(), columns::<T, CO>());
    let mut passed = [false; BLOCK];
    for block in at.chunks(BLOCK) {
        for (j, &i) in block.iter().enumerate() {
            set_cell(&mut input, j, &gather(context, i));
        }
        for (j, flag) in passed.iter_mut().enumerate().take(block.len()) {
            // SAFETY: the loop above set the cells `j < block.len()`.
            let (y, ok) = kernel(unsafe { cell_of(&input, j) });
            set_cell(&mut result, j, &y);
            *flag = ok;
        }
        for (j, &i) in block.iter().enumerate() {
            // SAFETY: the loop above set the results of the cells `j < block.len()`.
            let outcome = passed[j].then(|| unsafe { cell_of(&result, j) });
            finish(context, i, outcome)?;
        }
    }
    Ok(())
}
