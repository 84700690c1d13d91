//! One state or a batch, from numpy to `rbd-batch` and back: checking the inputs against the
//! model, allocating (or checking) the outputs, and calling one `rbd_batch` function on the
//! flat row-major slices ([`batched`]).
//!
//! Inputs: a float64 numpy array is used in place when it is C-contiguous and aligned and
//! refused otherwise (no silent copy); a Python list (or a list of lists) is converted, which
//! copies. One state (1-D inputs) is a batch of one row evaluated with the GIL held (the
//! joint-space dynamics functions first try [`crate::one_state`], which skips the batch
//! driver for plain float64 arrays); a batch (2-D inputs, B rows) runs with the GIL released,
//! split by `rbd-batch` into `threads` contiguous chunks, one worker's buffers each. A state's
//! result depends on its inputs alone, so every thread count gives the same bits.

use numpy::{
    Element, IxDyn, PyArray1, PyArray2, PyArray3, PyArrayDescr, PyArrayDyn, PyArrayMethods,
    PyReadonlyArrayDyn, PyReadwriteArrayDyn, PyUntypedArray, PyUntypedArrayMethods, npyffi,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::PyFloat;
use rbd_batch::{BatchData, BatchError};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::errors::DynamicsError;
use crate::model::{Data, Model};

/// One joint-space input: its name for messages, the Python object and the entries per state
/// (a vector of `width`, or a matrix of `rows` × `width`: external forces, one row per joint).
pub(crate) struct Arg<'a, 'py> {
    pub(crate) name: &'static str,
    pub(crate) value: &'a Bound<'py, PyAny>,
    pub(crate) width: usize,
    pub(crate) rows: Option<usize>,
}

impl<'a, 'py> Arg<'a, 'py> {
    /// Input `name` (for messages), `width` entries per state.
    pub(crate) fn new(name: &'static str, value: &'a Bound<'py, PyAny>, width: usize) -> Self {
        Self {
            name,
            value,
            width,
            rows: None,
        }
    }

    /// Input `name`, a `rows` × `width` matrix per state: (rows, width) for one state,
    /// (B, rows, width) for a batch.
    pub(crate) fn matrix(
        name: &'static str,
        value: &'a Bound<'py, PyAny>,
        rows: usize,
        width: usize,
    ) -> Self {
        Self {
            name,
            value,
            width,
            rows: Some(rows),
        }
    }

    /// The shape a caller should pass, for messages: `(7,)` or `(B, 7)`, `(7, 6)` or
    /// `(B, 7, 6)`.
    fn expected_shape(&self) -> String {
        match self.rows {
            None => expected_shape(self.width),
            Some(rows) => format!(
                "({rows}, {w}) for one state or (B, {rows}, {w}) for a batch",
                w = self.width
            ),
        }
    }
}

/// A controller's inputs: time `t` (s, finite) and one state (q (nq,), v (nv,), 1-D; a batch
/// is refused, since a controller keeps state between calls).
pub(crate) fn controller_state<'py>(
    model: &rbd_core::Model,
    t: f64,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Inputs<'py, 2>> {
    let args = [Arg::new("q", q, model.nq()), Arg::new("v", v, model.nv())];
    let inputs = Inputs::read(args)?;
    if inputs.batch.is_some() {
        return Err(PyValueError::new_err(
            "torque: takes one state (q and v 1-D); a controller keeps state between calls",
        ));
    }
    if !t.is_finite() {
        return Err(PyValueError::new_err(format!(
            "t: must be finite, found {t}"
        )));
    }
    Ok(inputs)
}

/// A controller's known external forces `fext=` (one state: (nj, 6), one row `[f; n]` per
/// joint in its joint frame), as the engine's forces; `None` stays `None`.
pub(crate) fn controller_forces(
    model: &rbd_core::Model,
    fext: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<Vec<rbd_core::Force>>> {
    let Some(fext) = fext else {
        return Ok(None);
    };
    let nj = model.joints().len();
    let read = Inputs::read([Arg::matrix("fext", fext, nj, 6)])?;
    if read.batch.is_some() {
        return Err(PyValueError::new_err(format!(
            "fext: expected shape ({nj}, 6): a controller takes one state"
        )));
    }
    let forces = read.slices()[0]
        .chunks_exact(6)
        .map(|r| rbd_core::Force::new([r[0], r[1], r[2]].into(), [r[3], r[4], r[5]].into()))
        .collect();
    Ok(Some(forces))
}

/// The shape a caller should pass, for messages: `(7,)` or `(B, 7)`.
fn expected_shape(width: usize) -> String {
    format!("({width},) for one state or (B, {width}) for a batch")
}

fn shape_text(shape: &[usize]) -> String {
    match shape {
        [n] => format!("({n},)"),
        _ => format!(
            "({})",
            shape
                .iter()
                .map(usize::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}

/// numpy's float64 descriptor for the native byte order: one object for the whole process
/// (the dtype of `np.zeros(3)`), fetched once.
static NATIVE_F64: PyOnceLock<Py<PyArrayDescr>> = PyOnceLock::new();

/// [`NATIVE_F64`], fetched on first use.
pub(crate) fn native_f64(py: Python<'_>) -> &Py<PyArrayDescr> {
    NATIVE_F64.get_or_init(py, || f64::get_dtype(py).unbind())
}

/// The numpy array behind an input: the array itself, or a list converted.
///
/// An array of numpy's own float64 descriptor is recognised by comparing the descriptor's
/// address: rust-numpy's `cast` fetches the float64 descriptor from numpy and compares the
/// two as dtypes on every call (≈ 130 instructions an input, a tenth of a one-state call's
/// fixed cost); any other float64 array (a descriptor of its own) takes that route.
fn as_array<'py>(arg: &Arg<'_, 'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let value = arg.value;
    let py = value.py();
    let native = native_f64(py);
    let ptr = value.as_ptr();
    // SAFETY: the GIL is held; the fields of an object that passed `PyArray_Check` are
    // those of a numpy array.
    let fast = unsafe {
        npyffi::PyArray_Check(py, ptr) != 0
            && (*npyffi::_PyArray_GET_ITEM_DATA(ptr.cast())).descr.cast() == native.as_ptr()
    };
    if fast {
        // SAFETY: a numpy array whose dtype is the native float64 one (checked above).
        return Ok(unsafe { value.cast_unchecked::<PyArrayDyn<f64>>() }.clone());
    }
    if let Ok(array) = value.cast::<PyArrayDyn<f64>>() {
        return Ok(array.clone());
    }
    not_an_array(py, arg)
}

/// [`as_array`] for what is not a float64 array: a list converted, or the error.
#[cold]
#[inline(never)]
fn not_an_array<'py>(py: Python<'py>, arg: &Arg<'_, 'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    if let Ok(array) = arg.value.cast::<PyUntypedArray>() {
        return Err(PyValueError::new_err(format!(
            "{}: expected a float64 array of shape {}, found dtype {} (convert with np.ascontiguousarray({}, dtype=np.float64))",
            arg.name,
            arg.expected_shape(),
            array.dtype(),
            arg.name
        )));
    }
    if let Ok(v) = arg.value.extract::<Vec<f64>>() {
        return Ok(PyArray1::from_vec(py, v).to_dyn().clone());
    }
    if let Ok(rows) = arg.value.extract::<Vec<Vec<f64>>>() {
        return PyArray2::from_vec2(py, &rows)
            .map(|a| a.to_dyn().clone())
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", arg.name)));
    }
    if let Ok(blocks) = arg.value.extract::<Vec<Vec<Vec<f64>>>>() {
        return PyArray3::from_vec3(py, &blocks)
            .map(|a| a.to_dyn().clone())
            .map_err(|e| PyValueError::new_err(format!("{}: {e}", arg.name)));
    }
    Err(PyValueError::new_err(format!(
        "{}: expected a float64 array of shape {}, found {}",
        arg.name,
        arg.expected_shape(),
        arg.value.get_type().name()?
    )))
}

/// The error of an array whose data is not aligned for float64 (a view at an odd byte
/// offset of a byte buffer): it cannot be read in place as `f64`s.
#[cold]
fn not_aligned(name: &str) -> PyErr {
    PyValueError::new_err(format!(
        "{name}: the array's data is not aligned for float64 (a view at an odd byte offset); pass np.require({name}, requirements='CA') (rbd never copies an array silently)"
    ))
}

/// `[f(0), …, f(K − 1)]`, or the first error: a fixed-size array filled without a `Vec` (a
/// one-state call allocates nothing on the Rust side but its output array).
fn try_array<T, const K: usize>(mut f: impl FnMut(usize) -> PyResult<T>) -> PyResult<[T; K]> {
    let mut items: [Option<T>; K] = std::array::from_fn(|_| None);
    for (k, item) in items.iter_mut().enumerate() {
        *item = Some(f(k)?);
    }
    Ok(items.map(|item| item.expect("every item was set above")))
}

/// The inputs of one call, read in place.
pub(crate) struct Inputs<'py, const K: usize> {
    arrays: [Bound<'py, PyArrayDyn<f64>>; K],
    /// numpy's borrow-checked views, taken for a batch only: it runs with the GIL released,
    /// when another Python thread could write into an input.
    borrowed: Vec<PyReadonlyArrayDyn<'py, f64>>,
    /// `None` for one state, `Some(B)` for a batch of B states.
    pub(crate) batch: Option<usize>,
}

impl<'py, const K: usize> Inputs<'py, K> {
    /// Checks every input's dtype, layout and shape against its width; all must agree on one
    /// state or on the same batch size.
    pub(crate) fn read(args: [Arg<'_, 'py>; K]) -> PyResult<Self> {
        let arrays: [Bound<'py, PyArrayDyn<f64>>; K] = try_array(|k| as_array(&args[k]))?;
        let mut batch: Option<Option<usize>> = None;
        for (arg, array) in args.iter().zip(&arrays) {
            let rows = match (arg.rows, array.shape()) {
                (None, [w]) if *w == arg.width => None,
                (None, [b, w]) if *w == arg.width => Some(*b),
                (Some(r), [n, w]) if *n == r && *w == arg.width => None,
                (Some(r), [b, n, w]) if *n == r && *w == arg.width => Some(*b),
                (_, shape) => {
                    return Err(PyValueError::new_err(format!(
                        "{}: expected shape {}, found {}",
                        arg.name,
                        arg.expected_shape(),
                        shape_text(shape)
                    )));
                }
            };
            if !array.is_c_contiguous() {
                return Err(PyValueError::new_err(format!(
                    "{}: the array is not C-contiguous (a slice with steps or a transpose); pass np.ascontiguousarray({}) (rbd never copies an array silently)",
                    arg.name, arg.name
                )));
            }
            if !array.is_aligned() {
                return Err(not_aligned(arg.name));
            }
            match batch {
                None => batch = Some(rows),
                Some(first) if first == rows => {}
                Some(first) => {
                    // a matrix per state (fext) has one dimension more than a vector
                    let describe = |a: &Arg<'_, '_>, r: Option<usize>| {
                        let d = 1 + usize::from(a.rows.is_some());
                        match r {
                            None => format!("one state ({d}-D)"),
                            Some(b) => format!("a batch of {b} ({}-D)", d + 1),
                        }
                    };
                    return Err(PyValueError::new_err(format!(
                        "{}: is {}, but {} is {}; give every input as one state or all as batches of the same size",
                        arg.name,
                        describe(arg, rows),
                        args[0].name,
                        describe(&args[0], first)
                    )));
                }
            }
        }
        let batch = batch.flatten();
        let mut borrowed = Vec::new();
        if borrows_needed(batch) {
            for (array, arg) in arrays.iter().zip(args) {
                borrowed.push(array.try_readonly().map_err(|e| {
                    PyValueError::new_err(format!("{}: cannot read the array: {e}", arg.name))
                })?);
            }
        }
        Ok(Inputs {
            arrays,
            borrowed,
            batch,
        })
    }

    /// The inputs as flat slices (row-major for a batch).
    pub(crate) fn slices(&self) -> [&[f64]; K] {
        if self.borrowed() {
            return std::array::from_fn(|k| {
                self.borrowed
                    .get(k)
                    .and_then(|a| a.as_slice().ok())
                    .unwrap_or(&[])
            });
        }
        // SAFETY: one state is evaluated with the GIL held and, without borrows, while no
        // batch holds an array with the GIL released (`borrows_needed`), so no Python code
        // runs and nothing writes into the array while the slice lives; `Output::new`
        // refuses an `out=` that overlaps an input. Contiguity was checked in `read`.
        std::array::from_fn(|k| unsafe { self.arrays[k].as_slice() }.unwrap_or(&[]))
    }

    /// Whether numpy's borrows of the inputs were taken (see [`RELEASED_BATCHES`]).
    fn borrowed(&self) -> bool {
        !self.borrowed.is_empty()
    }
}

/// Whether two slices share memory.
fn overlap(a: &[f64], b: &[f64]) -> bool {
    let (a, b) = (a.as_ptr_range(), b.as_ptr_range());
    a.start < b.end && b.start < a.end
}

/// Batches running right now with the GIL released, holding numpy's borrows of their arrays.
/// While there is none, no Rust code can be reading or writing a numpy array without the GIL
/// (this module is the only one that releases the GIL around arrays), so a one-state call,
/// which holds the GIL from start to end, reads its inputs and writes its `out=` without
/// numpy's borrow tracking (a hash-map entry per array, allocated and freed: ~0.1 µs per
/// array). While a batch runs, one-state calls take the borrows too, and so refuse an array
/// the batch writes or an `out=` it reads.
static RELEASED_BATCHES: AtomicUsize = AtomicUsize::new(0);

/// Counts one batch in [`RELEASED_BATCHES`] while it lives (made with the GIL held, dropped
/// with the GIL held after the batch took it back). Any call that releases the GIL while it
/// holds numpy arrays (a rollout, say) must hold one for as long, so that one-state calls
/// take numpy's borrows meanwhile.
pub(crate) struct ReleasedBatch;

impl ReleasedBatch {
    /// Counts a call that is about to release the GIL around numpy arrays.
    pub(crate) fn new() -> Self {
        RELEASED_BATCHES.fetch_add(1, Ordering::SeqCst);
        ReleasedBatch
    }
}

impl Drop for ReleasedBatch {
    fn drop(&mut self) {
        RELEASED_BATCHES.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Whether a call must take numpy's borrows of its arrays: always for a batch (it releases
/// the GIL), and for one state while a batch is running elsewhere.
fn borrows_needed(batch: Option<usize>) -> bool {
    batch.is_some() || batch_running()
}

/// Whether a batch is running with the GIL released ([`RELEASED_BATCHES`]): then a one-state
/// call must take numpy's borrows of its arrays.
pub(crate) fn batch_running() -> bool {
    RELEASED_BATCHES.load(Ordering::SeqCst) > 0
}

/// Where a call writes its result.
pub(crate) enum Output<'py> {
    /// An array this call created, not yet visible to Python.
    Fresh(Bound<'py, PyArrayDyn<f64>>),
    /// The caller's `out=`, borrow-checked by numpy.
    Given(Bound<'py, PyArrayDyn<f64>>, PyReadwriteArrayDyn<'py, f64>),
    /// The caller's `out=` in a one-state call while no batch runs: written with the GIL
    /// held from the check to the last write, writeable and sharing no memory with an input
    /// (checked).
    Held(Bound<'py, PyArrayDyn<f64>>),
}

impl<'py> Output<'py> {
    /// A new zeroed array of shape `dims`, or `out` after checking it against `dims` and
    /// against `inputs` (it must not share memory with them); `borrow`: take numpy's borrow
    /// of `out` (see [`RELEASED_BATCHES`]).
    pub(crate) fn new(
        py: Python<'py>,
        out: Option<&Bound<'py, PyAny>>,
        dims: &[usize],
        inputs: &[&[f64]],
        borrow: bool,
    ) -> PyResult<Self> {
        let Some(out) = out else {
            return Ok(Output::Fresh(PyArrayDyn::<f64>::zeros(
                py,
                IxDyn(dims),
                false,
            )));
        };
        let wanted = || shape_text(dims);
        let array = out.cast::<PyArrayDyn<f64>>().map_err(|_| {
            let found = match out.cast::<PyUntypedArray>() {
                Ok(a) => format!("dtype {}", a.dtype()),
                Err(_) => out
                    .get_type()
                    .name()
                    .map_or_else(|_| "another type".to_owned(), |n| n.to_string()),
            };
            PyValueError::new_err(format!(
                "out: expected a float64 array of shape {}, found {found}",
                wanted()
            ))
        })?;
        if array.shape() != dims {
            return Err(PyValueError::new_err(format!(
                "out: expected shape {}, found {}",
                wanted(),
                shape_text(array.shape())
            )));
        }
        if !array.is_c_contiguous() {
            return Err(PyValueError::new_err(
                "out: the array must be C-contiguous (a slice with steps or a transpose cannot be written in place)",
            ));
        }
        if !array.is_aligned() {
            return Err(not_aligned("out"));
        }
        let refused = |why: &str| {
            PyValueError::new_err(format!(
                "out: cannot write into the array ({why}); it must be writeable and share no memory with an input"
            ))
        };
        let overlaps = |target: &[f64]| inputs.iter().any(|x| overlap(x, target));
        if !borrow {
            // SAFETY: reads the flags of a live array (the GIL is held).
            let flags =
                unsafe { (*numpy::npyffi::_PyArray_GET_ITEM_DATA(array.as_array_ptr())).flags };
            if flags & numpy::npyffi::NPY_ARRAY_WRITEABLE == 0 {
                return Err(refused("it is read-only"));
            }
            // SAFETY: only the address range is read (no element).
            let target = unsafe { array.as_slice() }.unwrap_or(&[]);
            if overlaps(target) {
                return Err(refused("it overlaps an input"));
            }
            return Ok(Output::Held(array.clone()));
        }
        let writable = array.try_readwrite().map_err(|e| refused(&e.to_string()))?;
        if let Ok(target) = writable.as_slice()
            && overlaps(target)
        {
            return Err(refused("it overlaps an input"));
        }
        Ok(Output::Given(array.clone(), writable))
    }

    /// The values to write, row-major.
    pub(crate) fn values(&mut self) -> PyResult<&mut [f64]> {
        match self {
            // SAFETY: the array was created by this call and no one else holds it yet.
            Output::Fresh(array) => unsafe { array.as_slice_mut() },
            Output::Given(_, writable) => writable.as_slice_mut(),
            // SAFETY: a one-state call holds the GIL until it returns, no batch holds a
            // borrow of any array (RELEASED_BATCHES was zero with the GIL held), the array is
            // writeable, contiguous and overlaps no input (`Output::new`).
            Output::Held(array) => unsafe { array.as_slice_mut() },
        }
        .map_err(|e| PyValueError::new_err(format!("out: {e}")))
    }

    /// The array, for Python.
    pub(crate) fn into_array(self) -> Bound<'py, PyArrayDyn<f64>> {
        match self {
            Output::Fresh(array) | Output::Given(array, _) | Output::Held(array) => array,
        }
    }
}

/// Worker threads for a batch of `batch` states: `threads`, or rayon's pool size, at most one
/// per state.
pub(crate) fn thread_count(threads: Option<usize>, batch: usize) -> PyResult<usize> {
    let wanted = match threads {
        Some(0) => return Err(PyValueError::new_err("threads: must be at least 1")),
        Some(t) => t,
        // one state runs on the caller's thread: no need to ask rayon for its pool
        None if batch <= 1 => 1,
        None => rayon::current_num_threads(),
    };
    Ok(wanted.min(batch).max(1))
}

/// One result of a call: its shape per state (empty: one number, a float for one state) and
/// the caller's `out=`, if any.
pub(crate) type Returns<'a, 'py> = (&'a [usize], Option<&'a Bound<'py, PyAny>>);

/// The shape of a result: `B` (for a batch) then the per-state `dims` (at most 3 here), in a
/// fixed buffer.
fn result_shape(states: Option<usize>, dims: &[usize], buffer: &mut [usize]) -> PyResult<usize> {
    let lead = usize::from(states.is_some());
    let len = lead + dims.len();
    if len > buffer.len() {
        return Err(PyValueError::new_err(
            "internal error: a result of more than 4 dimensions",
        ));
    }
    if let Some(b) = states {
        buffer[0] = b;
    }
    buffer[lead..len].copy_from_slice(dims);
    Ok(len)
}

/// Calls the `rbd_batch` function `f` on `args` (one state or a batch) and returns its `M`
/// results as numpy arrays (or `out=`): checks `data` against `model` and every input, makes
/// (or checks) the outputs, and runs `f` with the GIL held for one state and released for a
/// batch, with `threads` workers. A failing state raises `rbd.DynamicsError` (ABA) or
/// ValueError, prefixed `state k of the batch:` in a batch.
///
/// One state allocates nothing on the Rust side but its result arrays: the arguments and
/// results are fixed-size arrays, and numpy's borrow tracking is skipped while no batch runs
/// (see [`RELEASED_BATCHES`]). The GIL stays held for one state: releasing and taking it back
/// costs about 0.1 µs, a fifth of an RNEA, and a microsecond call gains nothing from it.
pub(crate) fn batched<'py, const K: usize, const M: usize>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    threads: Option<usize>,
    args: [Arg<'_, 'py>; K],
    returns: [Returns<'_, 'py>; M],
    f: impl BatchCall<K, M>,
) -> PyResult<[Bound<'py, PyAny>; M]> {
    let py = model.py();
    let model = model.get();
    let mut data = data.try_borrow_mut().map_err(|_| {
        PyValueError::new_err("data: in use by another call (give each thread its own Data)")
    })?;
    data.check(model)?;
    let inputs = Inputs::read(args)?;
    let states = inputs.batch;
    let batch = &mut data.batch;
    batch
        .set_threads(thread_count(threads, states.unwrap_or(1))?)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    let engine = &model.inner;
    let x: [&[f64]; K] = inputs.slices();
    if states.is_none() && returns.iter().all(|(d, out)| d.is_empty() && out.is_none()) {
        // one state of a scalar function: Python floats
        let mut values = [[0.0]; M];
        f(engine, batch, x, values.each_mut().map(|v| &mut v[..])).map_err(|e| raise(e, false))?;
        return Ok(values.map(|[v]| PyFloat::new(py, v).into_any()));
    }
    if let Some(b) = states
        && M > 1
        && returns
            .iter()
            .all(|(dims, out)| out.is_none() && *dims == returns[0].0)
    {
        let all = results_in_one_array::<M>(py, b, returns[0].0)?;
        // SAFETY: the array was created by this call and no one else holds it yet.
        let values = unsafe { all.as_slice_mut() }
            .map_err(|e| PyValueError::new_err(format!("internal error: {e}")))?;
        run_call(py, states, || f(engine, batch, x, equal_parts(values)))?;
        return try_array(|k| all.as_any().get_item(k));
    }
    let borrow = inputs.borrowed() || borrows_needed(states);
    let mut outputs: [Output<'py>; M] = try_array(|k| {
        let (dims, out) = returns[k];
        let mut shape = [0; 4];
        let len = result_shape(states, dims, &mut shape)?;
        Output::new(py, out, &shape[..len], &x, borrow)
    })?;
    let mut failed = None;
    let y: [&mut [f64]; M] = outputs.each_mut().map(|o| match o.values() {
        Ok(values) => values,
        Err(e) => {
            failed.get_or_insert(e);
            &mut []
        }
    });
    if let Some(error) = failed {
        return Err(error);
    }
    run_call(py, states, || f(engine, batch, x, y))?;
    Ok(outputs.map(|o| o.into_array().into_any()))
}

/// One zeroed array of shape (M, B, dims…) for the `M` results of a batch of B states that
/// all have per-state shape `dims`: [`batched`] returns its M views.
///
/// Why one allocation: the results of a derivative batch are megabytes each (4096 states of
/// a 7-DOF arm: 1.6 MB per 7 × 7 result). glibc serves an allocation that large from the heap
/// once a free has raised its mmap threshold to that size, but returns the top of the heap
/// to the system when more than twice the threshold is free there — which three freed
/// results of that size are — so every call page-faulted its results in afresh (≈ 480 minor
/// faults per `aba_derivatives` call, 4 % of its time in the kernel). One array of all three
/// raises the threshold to their total: the freed memory stays in the heap and the next
/// call reuses it (0 faults per call after the first).
fn results_in_one_array<'py, const M: usize>(
    py: Python<'py>,
    states: usize,
    dims: &[usize],
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let mut shape = [0; 5];
    shape[0] = M;
    let len = 1 + result_shape(Some(states), dims, &mut shape[1..])?;
    Ok(PyArrayDyn::<f64>::zeros(py, IxDyn(&shape[..len]), false))
}

/// `values` cut into `M` consecutive parts of equal length.
fn equal_parts<const M: usize>(values: &mut [f64]) -> [&mut [f64]; M] {
    let part = values.len() / M;
    let mut rest = values;
    std::array::from_fn(|_| {
        let (head, tail) = std::mem::take(&mut rest).split_at_mut(part);
        rest = tail;
        head
    })
}

/// Runs `call`: with the GIL held for one state (`states` is `None`), released for a batch
/// (counted in [`RELEASED_BATCHES`]); a failure becomes the Python exception.
fn run_call(
    py: Python<'_>,
    states: Option<usize>,
    call: impl FnOnce() -> Result<(), BatchError> + Send,
) -> PyResult<()> {
    match states {
        None => call(),
        Some(_) => {
            let _released = ReleasedBatch::new();
            py.detach(call)
        }
    }
    .map_err(|e| raise(e, states.is_some()))
}

/// An `rbd_batch` function on flat row-major slices, as [`batched`] calls it: the model, the
/// batch buffers, the K inputs and the M outputs.
pub(crate) trait BatchCall<const K: usize, const M: usize>:
    FnOnce(&rbd_core::Model, &mut BatchData, [&[f64]; K], [&mut [f64]; M]) -> Result<(), BatchError>
    + Send
{
}

impl<const K: usize, const M: usize, F> BatchCall<K, M> for F where
    F: FnOnce(
            &rbd_core::Model,
            &mut BatchData,
            [&[f64]; K],
            [&mut [f64]; M],
        ) -> Result<(), BatchError>
        + Send
{
}

/// [`batched`] of `full` on a model without mimic joints, of `reduced` (given the reduction)
/// on a model loaded with `mimic=True`: the one wrapper every function with a reduced form
/// goes through.
#[allow(clippy::too_many_arguments)]
pub(crate) fn full_or_reduced<'py, const K: usize, const M: usize>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    threads: Option<usize>,
    args: [Arg<'_, 'py>; K],
    returns: [Returns<'_, 'py>; M],
    full: impl BatchCall<K, M>,
    reduced: impl FnOnce(
        &rbd_core::Model,
        &rbd_core::MimicReduction,
        &mut BatchData,
        [&[f64]; K],
        [&mut [f64]; M],
    ) -> Result<(), BatchError>
    + Send,
) -> PyResult<[Bound<'py, PyAny>; M]> {
    match &model.get().mimic {
        Some(r) => batched(model, data, threads, args, returns, |m, d, x, y| {
            reduced(m, r, d, x, y)
        }),
        None => batched(model, data, threads, args, returns, full),
    }
}

/// The Python exception for a failed call; `batch` adds the state's row to the message.
fn raise(error: BatchError, batch: bool) -> PyErr {
    let prefix = |state: usize| {
        if batch {
            format!("state {state} of the batch: ")
        } else {
            String::new()
        }
    };
    match error {
        BatchError::Dynamics { state, source } => {
            DynamicsError::new_err(format!("{}{source}", prefix(state)))
        }
        BatchError::Jacobian { state, source } => {
            PyValueError::new_err(format!("{}{source}", prefix(state)))
        }
        other => PyValueError::new_err(other.to_string()),
    }
}
