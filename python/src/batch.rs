//! One state or a batch: checking numpy inputs against the model, allocating (or checking) the
//! output, and running a per-state kernel, serially for one state and on rayon for a batch.
//!
//! Inputs: a float64 numpy array is used in place when it is C-contiguous and refused
//! otherwise (no silent copy); a Python list (or a list of lists) is converted, which copies.
//! A batch (2-D inputs, B rows) is split into `threads` contiguous chunks, each evaluated by
//! one worker's buffers with the GIL released. A state's result depends on its inputs alone,
//! so every thread count gives the same bits.

use numpy::{
    IxDyn, PyArray1, PyArray2, PyArrayDyn, PyArrayMethods, PyReadonlyArrayDyn, PyReadwriteArrayDyn,
    PyUntypedArray, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;

use crate::model::{Data, Model, Worker};

/// One joint-space input: its name for messages, the Python object and the entries per state.
pub(crate) struct Arg<'a, 'py> {
    pub(crate) name: &'static str,
    pub(crate) value: &'a Bound<'py, PyAny>,
    pub(crate) width: usize,
}

impl<'a, 'py> Arg<'a, 'py> {
    /// Input `name` (for messages), `width` entries per state.
    pub(crate) fn new(name: &'static str, value: &'a Bound<'py, PyAny>, width: usize) -> Self {
        Self { name, value, width }
    }
}

/// A controller's inputs: time `t` (s, finite) and one state (q (nq,), v (nv,), 1-D; a batch
/// is refused, since a controller keeps state between calls).
pub(crate) fn controller_state<'py>(
    model: &rbd_core::Model,
    t: f64,
    q: &Bound<'py, PyAny>,
    v: &Bound<'py, PyAny>,
) -> PyResult<Inputs<'py>> {
    let args = [Arg::new("q", q, model.nq()), Arg::new("v", v, model.nv())];
    let inputs = Inputs::read(&args)?;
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

/// Most inputs a kernel takes (q, v and a or tau).
pub(crate) const MAX_INPUTS: usize = 3;

/// A kernel: reads one state's inputs, writes its output (a row-major block), or says why not.
pub(crate) type Kernel<'k> = dyn Fn(&rbd_core::Model, &mut Worker, &[&[f64]; MAX_INPUTS], &mut [f64]) -> Result<(), String>
    + Sync
    + 'k;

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

/// The numpy array behind an input: the array itself, or a list converted.
fn as_array<'py>(arg: &Arg<'_, 'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let py = arg.value.py();
    if let Ok(array) = arg.value.cast::<PyArrayDyn<f64>>() {
        return Ok(array.clone());
    }
    if let Ok(array) = arg.value.cast::<PyUntypedArray>() {
        return Err(PyValueError::new_err(format!(
            "{}: expected a float64 array of shape {}, found dtype {} (convert with np.ascontiguousarray({}, dtype=np.float64))",
            arg.name,
            expected_shape(arg.width),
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
    Err(PyValueError::new_err(format!(
        "{}: expected a float64 array of shape {}, found {}",
        arg.name,
        expected_shape(arg.width),
        arg.value.get_type().name()?
    )))
}

/// The inputs of one call, read in place.
pub(crate) struct Inputs<'py> {
    arrays: Vec<Bound<'py, PyArrayDyn<f64>>>,
    /// numpy's borrow-checked views, taken for a batch only: it runs with the GIL released,
    /// when another Python thread could write into an input.
    borrowed: Vec<PyReadonlyArrayDyn<'py, f64>>,
    /// `None` for one state, `Some(B)` for a batch of B states.
    pub(crate) batch: Option<usize>,
}

impl<'py> Inputs<'py> {
    /// Checks every input's dtype, layout and shape against its width; all must agree on one
    /// state or on the same batch size.
    pub(crate) fn read(args: &[Arg<'_, 'py>]) -> PyResult<Self> {
        let mut arrays = Vec::with_capacity(args.len());
        let mut batch: Option<Option<usize>> = None;
        for arg in args {
            let array = as_array(arg)?;
            let rows = match array.shape() {
                [w] if *w == arg.width => None,
                [b, w] if *w == arg.width => Some(*b),
                shape => {
                    return Err(PyValueError::new_err(format!(
                        "{}: expected shape {}, found {}",
                        arg.name,
                        expected_shape(arg.width),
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
            match batch {
                None => batch = Some(rows),
                Some(first) if first == rows => {}
                Some(first) => {
                    let describe = |r: Option<usize>| match r {
                        None => "one state (1-D)".to_owned(),
                        Some(b) => format!("a batch of {b} (2-D)"),
                    };
                    return Err(PyValueError::new_err(format!(
                        "{}: is {}, but {} is {}; give every input as one state or all as batches of the same size",
                        arg.name,
                        describe(rows),
                        args[0].name,
                        describe(first)
                    )));
                }
            }
            arrays.push(array);
        }
        let batch = batch.flatten();
        let mut borrowed = Vec::new();
        if batch.is_some() {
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
    pub(crate) fn slices(&self) -> Vec<&[f64]> {
        if self.batch.is_some() {
            return self
                .borrowed
                .iter()
                .map(|a| a.as_slice().unwrap_or(&[]))
                .collect();
        }
        self.arrays
            .iter()
            // SAFETY: one state is evaluated with the GIL held, so no Python code runs and
            // nothing writes into the array while the slice lives; `Output::new` refuses an
            // `out=` that overlaps an input. Contiguity was checked in `read`.
            .map(|a| unsafe { a.as_slice() }.unwrap_or(&[]))
            .collect()
    }
}

/// Whether two slices share memory.
fn overlap(a: &[f64], b: &[f64]) -> bool {
    let (a, b) = (a.as_ptr_range(), b.as_ptr_range());
    a.start < b.end && b.start < a.end
}

/// Where a call writes its result.
pub(crate) enum Output<'py> {
    /// An array this call created, not yet visible to Python.
    Fresh(Bound<'py, PyArrayDyn<f64>>),
    /// The caller's `out=`, borrow-checked by numpy.
    Given(Bound<'py, PyArrayDyn<f64>>, PyReadwriteArrayDyn<'py, f64>),
}

impl<'py> Output<'py> {
    /// A new zeroed array of shape `dims`, or `out` after checking it against `dims` and
    /// against the inputs (it must not share memory with them).
    pub(crate) fn new(
        py: Python<'py>,
        out: Option<&Bound<'py, PyAny>>,
        dims: &[usize],
        inputs: Option<&Inputs<'py>>,
    ) -> PyResult<Self> {
        let Some(out) = out else {
            return Ok(Output::Fresh(PyArrayDyn::<f64>::zeros(
                py,
                IxDyn(dims),
                false,
            )));
        };
        let wanted = shape_text(dims);
        let array = out.cast::<PyArrayDyn<f64>>().map_err(|_| {
            PyValueError::new_err(format!("out: expected a float64 array of shape {wanted}"))
        })?;
        if array.shape() != dims {
            return Err(PyValueError::new_err(format!(
                "out: expected shape {wanted}, found {}",
                shape_text(array.shape())
            )));
        }
        if !array.is_c_contiguous() {
            return Err(PyValueError::new_err("out: the array must be C-contiguous"));
        }
        let refused = |why: String| {
            PyValueError::new_err(format!(
                "out: cannot write into the array ({why}); it must be writeable and share no memory with an input"
            ))
        };
        let writable = array.try_readwrite().map_err(|e| refused(e.to_string()))?;
        if let Some(inputs) = inputs
            && let Ok(target) = writable.as_slice()
            && inputs.slices().iter().any(|x| overlap(x, target))
        {
            return Err(refused("it overlaps an input".to_owned()));
        }
        Ok(Output::Given(array.clone(), writable))
    }

    /// The values to write, row-major.
    pub(crate) fn values(&mut self) -> PyResult<&mut [f64]> {
        match self {
            // SAFETY: the array was created by this call and no one else holds it yet.
            Output::Fresh(array) => unsafe { array.as_slice_mut() },
            Output::Given(_, writable) => writable.as_slice_mut(),
        }
        .map_err(|e| PyValueError::new_err(format!("out: {e}")))
    }

    /// The array, for Python.
    pub(crate) fn into_array(self) -> Bound<'py, PyArrayDyn<f64>> {
        match self {
            Output::Fresh(array) | Output::Given(array, _) => array,
        }
    }
}

/// Why a state failed: which one (in a batch) and the engine's message.
pub(crate) struct Failure {
    pub(crate) state: Option<usize>,
    pub(crate) message: String,
}

impl Failure {
    /// The message, prefixed with the state's row in a batch.
    pub(crate) fn text(&self) -> String {
        match self.state {
            None => self.message.clone(),
            Some(s) => format!("state {s} of the batch: {}", self.message),
        }
    }
}

/// Worker threads for a batch of `batch` states: `threads`, or rayon's pool size, at most one
/// per state.
pub(crate) fn thread_count(threads: Option<usize>, batch: usize) -> PyResult<usize> {
    let wanted = match threads {
        Some(0) => return Err(PyValueError::new_err("threads: must be at least 1")),
        Some(t) => t,
        None => rayon::current_num_threads(),
    };
    Ok(wanted.min(batch).max(1))
}

/// Evaluates `kernel` on one state (with `data`'s own buffers) or on every row of a batch
/// (with the GIL released, `threads` workers). `out` holds `out_width` values per state.
#[allow(clippy::too_many_arguments)]
pub(crate) fn evaluate(
    py: Python<'_>,
    model: &Model,
    data: &mut Data,
    inputs: &Inputs<'_>,
    widths: &[usize],
    out: &mut [f64],
    out_width: usize,
    threads: Option<usize>,
    kernel: &Kernel<'_>,
) -> PyResult<Result<(), Failure>> {
    let slices = inputs.slices();
    let engine = &model.inner;
    let Some(batch) = inputs.batch else {
        let x = state_inputs(&slices, widths, 0);
        return Ok(
            kernel(engine, &mut data.main, &x, out).map_err(|message| Failure {
                state: None,
                message,
            }),
        );
    };
    if batch == 0 {
        return Ok(Ok(()));
    }
    let threads = thread_count(threads, batch)?;
    let chunk = batch.div_ceil(threads);
    let workers = data.workers(engine, threads);
    let result = py.detach(|| {
        let run = |(c, (worker, out)): (usize, (&mut Worker, &mut [f64]))| {
            chunk_of(
                engine,
                worker,
                &slices,
                widths,
                c * chunk,
                out,
                out_width,
                kernel,
            )
        };
        if threads == 1 {
            run((0, (&mut workers[0], out)))
        } else {
            workers
                .par_iter_mut()
                .zip(out.par_chunks_mut(chunk * out_width))
                .enumerate()
                .map(run)
                .collect::<Vec<_>>()
                .into_iter()
                .filter_map(Result::err)
                .min_by_key(|(state, _)| *state)
                .map_or(Ok(()), Err)
        }
    });
    Ok(result.map_err(|(state, message)| Failure {
        state: Some(state),
        message,
    }))
}

/// The inputs of state `s`: row `s` of each input.
#[inline]
fn state_inputs<'a>(slices: &[&'a [f64]], widths: &[usize], s: usize) -> [&'a [f64]; MAX_INPUTS] {
    let mut x: [&[f64]; MAX_INPUTS] = [&[]; MAX_INPUTS];
    for (k, (input, &w)) in slices.iter().zip(widths).enumerate() {
        x[k] = &input[s * w..(s + 1) * w];
    }
    x
}

/// Runs the states `first..first + out.len() / out_width` with one worker; stops at the
/// first failure.
#[allow(clippy::too_many_arguments)]
fn chunk_of(
    model: &rbd_core::Model,
    worker: &mut Worker,
    slices: &[&[f64]],
    widths: &[usize],
    first: usize,
    out: &mut [f64],
    out_width: usize,
    kernel: &Kernel<'_>,
) -> Result<(), (usize, String)> {
    for (k, out) in out.chunks_exact_mut(out_width).enumerate() {
        let s = first + k;
        let x = state_inputs(slices, widths, s);
        kernel(model, worker, &x, out).map_err(|e| (s, e))?;
    }
    Ok(())
}
