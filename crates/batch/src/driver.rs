//! The one driver every batch function runs on: check the arguments' lengths against the
//! model, split the B states into contiguous chunks (one worker's buffers each), and run a
//! per-state kernel over each chunk, on rayon with the `parallel` feature.
//!
//! The chunks are split in halves recursively (`join`), so a call allocates nothing: no list
//! of chunks, no per-state buffer. The first failing state of the batch is reported: a chunk
//! stops at its first failure and the left half's failure (lower rows) wins.

use rbd_core::Model;

use crate::error::{BatchError, StateFailure};
use crate::{BatchData, Workspace};

/// A row-major (B, `width`) argument: its name for errors and its values.
pub(crate) struct Rows<'a> {
    pub(crate) name: &'static str,
    pub(crate) values: &'a [f64],
    pub(crate) width: usize,
}

/// A row-major (B, `width`) result, written by the call.
pub(crate) struct RowsMut<'a> {
    pub(crate) name: &'static str,
    pub(crate) values: &'a mut [f64],
    pub(crate) width: usize,
}

/// Shorthand for an input argument.
pub(crate) fn rows<'a>(name: &'static str, values: &'a [f64], width: usize) -> Rows<'a> {
    Rows {
        name,
        values,
        width,
    }
}

/// Shorthand for an output argument.
pub(crate) fn rows_mut<'a>(name: &'static str, values: &'a mut [f64], width: usize) -> RowsMut<'a> {
    RowsMut {
        name,
        values,
        width,
    }
}

/// Evaluates `kernel` on every state: its K input rows and M output rows, with one worker's
/// buffers. Checks `data` and every length first.
pub(crate) fn run<const K: usize, const M: usize, F>(
    model: &Model,
    data: &mut BatchData,
    inputs: [Rows<'_>; K],
    outputs: [RowsMut<'_>; M],
    kernel: F,
) -> Result<(), BatchError>
where
    F: Fn(&mut Workspace, [&[f64]; K], [&mut [f64]; M]) -> Result<(), StateFailure> + Sync,
{
    let in_widths: [usize; K] = std::array::from_fn(|k| inputs[k].width);
    let out_widths: [usize; M] = std::array::from_fn(|k| outputs[k].width);
    run_chunks(
        model,
        data,
        inputs,
        outputs,
        1,
        |worker, first, count, x, mut y| {
            for s in 0..count {
                let xs = std::array::from_fn(|k| &x[k][s * in_widths[k]..(s + 1) * in_widths[k]]);
                let ys = std::array::from_fn(|k| {
                    let (row, rest) = std::mem::take(&mut y[k]).split_at_mut(out_widths[k]);
                    y[k] = rest;
                    row
                });
                kernel(worker, xs, ys).map_err(|e| (first + s, e))?;
            }
            Ok(())
        },
    )
}

/// [`run`] for an algorithm with a lane form ([`crate::lanes::Kernel`]): each worker's chunk
/// (a multiple of the lane count but for the last) runs in groups of lanes at the SIMD level
/// of `data` ([`BatchData::simd`]) when the lanes cover `model`, otherwise state by state.
pub(crate) fn run_lanes<const K: usize, const M: usize, R>(
    model: &Model,
    data: &mut BatchData,
    inputs: [Rows<'_>; K],
    outputs: [RowsMut<'_>; M],
    kernel: &R,
) -> Result<(), BatchError>
where
    R: crate::lanes::Kernel<K, M>,
{
    let level = if crate::lanes::covers(model) {
        data.simd
    } else {
        crate::lanes::SimdLevel::Scalar
    };
    run_chunks(
        model,
        data,
        inputs,
        outputs,
        level.lanes(),
        |worker, first, count, x, y| {
            crate::lanes::rows(level, model, kernel, worker, first, count, x, y)
        },
    )
}

/// What runs on one worker's chunk: `chunk(worker, first, count, x, y)` evaluates states
/// `first..first + count` of the batch, `x` and `y` their rows of every input and output; a
/// failure names the state (its index in the batch).
trait ChunkKernel<const K: usize, const M: usize>:
    Fn(
        &mut Workspace,
        usize,
        usize,
        [&[f64]; K],
        [&mut [f64]; M],
    ) -> Result<(), (usize, StateFailure)>
    + Sync
{
}

impl<const K: usize, const M: usize, F> ChunkKernel<K, M> for F where
    F: Fn(
            &mut Workspace,
            usize,
            usize,
            [&[f64]; K],
            [&mut [f64]; M],
        ) -> Result<(), (usize, StateFailure)>
        + Sync
{
}

/// Checks `data` and every length, splits the states into contiguous chunks of a multiple of
/// `align` states (one worker each) and runs `chunk(worker, first, count, x, y)` on each: the
/// rows of states `first..first + count` of every input and output.
fn run_chunks<const K: usize, const M: usize, F>(
    model: &Model,
    data: &mut BatchData,
    inputs: [Rows<'_>; K],
    outputs: [RowsMut<'_>; M],
    align: usize,
    chunk: F,
) -> Result<(), BatchError>
where
    F: ChunkKernel<K, M>,
{
    if !data.fits(model) {
        return Err(BatchError::DataMismatch {
            model: model.name().to_owned(),
            expected: model.nv(),
            found: data.nv(),
        });
    }
    let lengths = inputs
        .iter()
        .map(|r| (r.name, r.values.len(), r.width))
        .chain(outputs.iter().map(|r| (r.name, r.values.len(), r.width)));
    let states = batch_size(lengths)?;
    if states == 0 {
        return Ok(());
    }
    // chunks of whole lane groups, so that the split never changes which states share a group
    let chunk_size = states.div_ceil(data.threads).div_ceil(align) * align;
    let workers = data.workers(model, states.div_ceil(chunk_size));
    let plan = Plan {
        in_widths: std::array::from_fn(|k| inputs[k].width),
        out_widths: std::array::from_fn(|k| outputs[k].width),
        inputs: inputs.map(|r| r.values),
        chunk: chunk_size,
        kernel: chunk,
    };
    plan.chunks(workers, outputs.map(|r| r.values), 0, states)
        .map_err(|(state, failure)| failure.at(state))
}

/// B from the arguments' lengths: the first argument with a non-zero width gives it (its
/// length must be a multiple of the width), every other must have B rows. With no non-zero
/// width there is nothing to compute: B = 0.
fn batch_size(
    lengths: impl Iterator<Item = (&'static str, usize, usize)>,
) -> Result<usize, BatchError> {
    let mut states = None;
    for (argument, found, width) in lengths {
        if width == 0 && found == 0 {
            continue;
        }
        let Some(states) = states else {
            if width == 0 || found % width != 0 {
                return Err(BatchError::Rows {
                    argument,
                    width,
                    found,
                });
            }
            states = Some(found / width);
            continue;
        };
        if found != states * width {
            return Err(BatchError::Length {
                argument,
                states,
                width,
                expected: states * width,
                found,
            });
        }
    }
    Ok(states.unwrap_or(0))
}

/// What every chunk needs: the inputs, the widths and the kernel.
struct Plan<'a, const K: usize, const M: usize, F> {
    inputs: [&'a [f64]; K],
    in_widths: [usize; K],
    out_widths: [usize; M],
    /// States per worker (the last may have fewer).
    chunk: usize,
    kernel: F,
}

impl<const K: usize, const M: usize, F> Plan<'_, K, M, F>
where
    F: ChunkKernel<K, M>,
{
    /// States `first..first + count` with `workers` (each but the last takes `chunk` states),
    /// writing `outs` (those states' rows); halves the range until one worker is left.
    fn chunks(
        &self,
        workers: &mut [Workspace],
        outs: [&mut [f64]; M],
        first: usize,
        count: usize,
    ) -> Result<(), (usize, StateFailure)> {
        if let [worker] = workers {
            return self.chunk_of(worker, outs, first, count);
        }
        let (left_workers, right_workers) = workers.split_at_mut(workers.len() / 2);
        let left = left_workers.len() * self.chunk;
        let (left_outs, right_outs) = split_rows(outs, &self.out_widths, left);
        let (a, b) = join(
            || self.chunks(left_workers, left_outs, first, left),
            || self.chunks(right_workers, right_outs, first + left, count - left),
        );
        a.and(b)
    }

    /// States `first..first + count` with one worker's buffers: the kernel gets their rows.
    fn chunk_of(
        &self,
        worker: &mut Workspace,
        outs: [&mut [f64]; M],
        first: usize,
        count: usize,
    ) -> Result<(), (usize, StateFailure)> {
        let x = std::array::from_fn(|k| {
            let w = self.in_widths[k];
            &self.inputs[k][first * w..(first + count) * w]
        });
        (self.kernel)(worker, first, count, x, outs)
    }
}

/// The first `states` rows of each output, and the rest.
fn split_rows<'o, const M: usize>(
    outs: [&'o mut [f64]; M],
    widths: &[usize; M],
    states: usize,
) -> ([&'o mut [f64]; M], [&'o mut [f64]; M]) {
    let mut left: [&mut [f64]; M] = std::array::from_fn(|_| Default::default());
    let mut right: [&mut [f64]; M] = std::array::from_fn(|_| Default::default());
    for (k, out) in outs.into_iter().enumerate() {
        (left[k], right[k]) = out.split_at_mut(states * widths[k]);
    }
    (left, right)
}

/// Both halves, on rayon's current pool.
#[cfg(feature = "parallel")]
fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB + Send,
    RA: Send,
    RB: Send,
{
    rayon::join(a, b)
}

/// Both halves, one after the other (no `parallel` feature).
#[cfg(not(feature = "parallel"))]
fn join<A, B, RA, RB>(a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA,
    B: FnOnce() -> RB,
{
    (a(), b())
}
