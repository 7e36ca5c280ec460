//! Remembering each cell's last result of a deterministic per-cell function (the
//! instantaneous relaxations), so that undisturbed regions are not computed again.
//!
//! A cell whose input is bit for bit its last input takes its last result: exactly the
//! bits the function would compute, at the cost of a comparison. A memo never goes stale,
//! since it maps inputs to results of a fixed function; the drivers keep one per function
//! (and per frame in 2D), and results are identical bit for bit with or without it.

use crate::Real;
use crate::model::Vector;

/// The last input and result of every cell of a grid (or of one frame of it). Empty
/// until first sized.
#[derive(Debug, Clone)]
pub(crate) struct Memo<S, O> {
    inputs: Vec<S>,
    results: Vec<O>,
}

impl<S, O> Default for Memo<S, O> {
    fn default() -> Self {
        Memo {
            inputs: Vec::new(),
            results: Vec::new(),
        }
    }
}

/// The inputs and results of a memo, for the cells of a grid or of one line.
pub(crate) type MemoSlices<'a, S, O> = (&'a mut [S], &'a mut [O]);

impl<S: Copy, O: Copy> Memo<S, O> {
    /// The inputs and results of a grid of `n` cells (in the layout of its states). A
    /// fresh memo holds `unknown` inputs (see [`unknown_state`]) with `filler` results,
    /// which no input recalls.
    pub(crate) fn slices_mut(&mut self, n: usize, unknown: S, filler: O) -> MemoSlices<'_, S, O> {
        if self.inputs.len() != n {
            self.inputs = vec![unknown; n];
            self.results = vec![filler; n];
        }
        (&mut self.inputs, &mut self.results)
    }
}

/// Gives every cell of `states` whose state is bit for bit its last input its last
/// result, and names the others in `changed` (cleared first), whose states become their
/// last inputs. Once the caller has computed them, [`remember`] stores their results, or
/// [`forget`] their inputs where the computation failed.
#[inline]
pub(crate) fn recall_unchanged<T: Real, S: Vector<T>>(
    states: &mut [S],
    (inputs, results): MemoSlices<'_, S, S>,
    changed: &mut Vec<usize>,
) {
    changed.clear();
    for (i, s) in states.iter_mut().enumerate() {
        // A NaN first component marks a fresh entry: such an input is never recalled.
        if same_bits(s, &inputs[i]) && !s[0].is_nan() {
            *s = results[i];
        } else {
            inputs[i] = *s;
            changed.push(i);
        }
    }
}

/// Stores the states of the cells `changed` by [`recall_unchanged`] as their results.
#[inline]
pub(crate) fn remember<S: Copy>(states: &[S], results: &mut [S], changed: &[usize]) {
    for &i in changed {
        results[i] = states[i];
    }
}

/// Forgets the inputs of the cells `changed` by [`recall_unchanged`], whose results were
/// not all computed: no input recalls them.
pub(crate) fn forget<T: Real, S: Vector<T>>(inputs: &mut [S], changed: &[usize]) {
    for &i in changed {
        inputs[i] = unknown_state();
    }
}

/// Whether two states are equal bit for bit (`==` would take `-0.0` for `0.0`, and the
/// sign of a zero can change a result, e.g. through `signum`).
#[inline]
fn same_bits<T: Real, S: Vector<T>>(a: &S, b: &S) -> bool {
    (0..S::LEN).all(|k| a[k].to_f64_lossy().to_bits() == b[k].to_f64_lossy().to_bits())
}

/// A fresh memo's input: all components NaN; [`recall_unchanged`] never recalls an
/// input whose first component is NaN.
pub(crate) fn unknown_state<T: Real, S: Vector<T>>() -> S {
    let mut s = S::zeros();
    for k in 0..S::LEN {
        s[k] = T::nan();
    }
    s
}
