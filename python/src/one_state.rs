//! The one-state fast path of the joint-space dynamics functions (`rnea`, `nonlinear_effects`,
//! `gravity_torque`, `crba`, `aba`, `minverse`): the `rbd-core` function called on the
//! `Data`'s first worker buffers, the result copied into a new numpy array (or `out=`).
//!
//! Why: a one-state call on a 7-DOF arm is about a microsecond, of which the engine is half;
//! the general path ([`crate::batch::batched`]) spends ≈ 500 instructions on the batch
//! driver (length checks, chunk plan, the lane dispatch) and ≈ 400 on reading its inputs
//! through rust-numpy and creating the result through `PyArray_Zeros`. Here the inputs are
//! recognised by three field reads each and the result is made by one `PyArray_NewFromDescr`.
//!
//! The path is taken only for the plain case: a model without mimic joints, no `threads=`, no
//! batch running with the GIL released (see `RELEASED_BATCHES` in [`crate::batch`]), every
//! input an `ndarray` (not a subclass) of numpy's float64 descriptor, 1-D of the expected
//! length, C-contiguous and aligned, and `out=` (if any) the same and writeable and sharing no
//! memory with an input. Anything else — lists, other dtypes, wrong shapes, batches, a `Data`
//! in use or made for another model — goes the general way, which converts or raises the
//! errors naming the argument. The result has the same bits as the general path's: the batch
//! of one state runs the same `rbd-core` function on the same buffers.

use std::os::raw::c_int;
use std::ptr;

use faer::Mat;
use numpy::npyffi::{
    self, NPY_ARRAY_ALIGNED, NPY_ARRAY_C_CONTIGUOUS, NPY_ARRAY_WRITEABLE, NpyTypes, PY_ARRAY_API,
    PyArrayObject, npy_intp,
};
use numpy::{PyArrayDescr, PyArrayDescrMethods};
use pyo3::ffi;
use pyo3::prelude::*;

use crate::batch::{Arg, batch_running, native_f64};
use crate::errors::DynamicsError;
use crate::model::{Data, Model};

/// What a one-state function leaves in the engine's buffers: a vector (nv,) or a symmetric
/// matrix (nv, nv), whose columns are its rows (so the column-major `Mat` is copied column
/// by column into the row-major result, as the batch kernels do).
pub(crate) enum Values<'d> {
    /// A joint-space vector, e.g. `data.tau`.
    Vector(&'d [f64]),
    /// A symmetric joint-space matrix, e.g. `data.mass_matrix`.
    Symmetric(&'d Mat<f64>),
}

impl Values<'_> {
    /// Entries written by [`Values::copy_to`].
    fn len(&self) -> usize {
        match self {
            Values::Vector(v) => v.len(),
            Values::Symmetric(m) => m.nrows() * m.ncols(),
        }
    }

    /// Writes the values row-major at `target`.
    ///
    /// # Safety
    /// `target` is valid for [`Values::len`] writes of `f64` and overlaps no engine buffer.
    unsafe fn copy_to(&self, target: *mut f64) {
        match self {
            // SAFETY: the caller's contract
            Values::Vector(v) => unsafe { ptr::copy_nonoverlapping(v.as_ptr(), target, v.len()) },
            Values::Symmetric(m) => {
                let n = m.nrows();
                for c in 0..m.ncols() {
                    // SAFETY: the caller's contract; column c is n entries, row c of the result
                    unsafe {
                        ptr::copy_nonoverlapping(m.col_as_slice(c).as_ptr(), target.add(c * n), n)
                    };
                }
            }
        }
    }
}

/// The input flags the path reads in place: C-contiguous and aligned (f64 reads).
const READABLE: c_int = NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED;

/// The `out=` flags the path writes in place: readable and writeable.
const WRITABLE: c_int = READABLE | NPY_ARRAY_WRITEABLE;

/// The data of `value` when it is a plain float64 array of shape `dims` with `flags`: an
/// `ndarray` itself (a subclass may override anything), numpy's own float64 descriptor
/// (compared by address: one object per process), its shape and flags read from its fields.
/// `None` for anything else, which the general path then converts or refuses.
fn plain_array(value: &Bound<'_, PyAny>, dims: &[usize], flags: c_int) -> Option<*mut f64> {
    let py = value.py();
    let object = value.as_ptr();
    // SAFETY: the GIL is held; the type is read from a live object, and the fields only of an
    // object whose type is exactly numpy's ndarray.
    unsafe {
        let array_type = npyffi::get_type_object(py, NpyTypes::PyArray_Type);
        if ffi::Py_TYPE(object) != array_type {
            return None;
        }
        let fields = &(*object.cast::<PyArrayObject>()).fields;
        let plain = fields.descr.cast() == native_f64(py).as_ptr()
            && fields.flags & flags == flags
            && usize::try_from(fields.nd).ok() == Some(dims.len())
            && dims
                .iter()
                .enumerate()
                .all(|(k, &d)| usize::try_from(*fields.dimensions.add(k)).ok() == Some(d));
        plain.then_some(fields.data.cast())
    }
}

/// A new uninitialised float64 array of shape `dims` (at most two dimensions), C order:
/// numpy's `PyArray_NewFromDescr` with the cached float64 descriptor, without the zeroing
/// and the descriptor look-up of `PyArray::zeros`. The caller writes every entry before
/// Python sees it.
fn new_array<'py>(py: Python<'py>, dims: &[usize]) -> PyResult<(Bound<'py, PyAny>, *mut f64)> {
    let mut shape: [npy_intp; 2] = [0; 2];
    for (s, &d) in shape.iter_mut().zip(dims) {
        *s = npy_intp::try_from(d)
            .map_err(|_| pyo3::exceptions::PyValueError::new_err("result too large"))?;
    }
    let descr: Bound<'py, PyArrayDescr> = native_f64(py).bind(py).clone();
    // SAFETY: the GIL is held; `NewFromDescr` steals the descriptor reference given to it
    // (`into_dtype_ptr`), copies the shape, and allocates the data (numpy owns it).
    unsafe {
        let array = PY_ARRAY_API.PyArray_NewFromDescr(
            py,
            npyffi::get_type_object(py, NpyTypes::PyArray_Type),
            descr.into_dtype_ptr(),
            dims.len() as c_int,
            shape.as_mut_ptr(),
            ptr::null_mut(),
            ptr::null_mut(),
            0,
            ptr::null_mut(),
        );
        let array = Bound::from_owned_ptr_or_err(py, array)?;
        let data = (*array.as_ptr().cast::<PyArrayObject>()).fields.data.cast();
        Ok((array, data))
    }
}

/// Evaluates one state with `f` (the `rbd-core` function on the first worker's buffers) and
/// returns its result as a new array of shape `dims`, or in `out`; `None` when the call is
/// not the plain case described in the module doc (the caller then takes the general path,
/// which gives the same bits or the error). `Some(Err)` is `f`'s failure as
/// `rbd.DynamicsError`, with the general path's message.
#[allow(clippy::too_many_arguments)]
pub(crate) fn one_state<'py, const K: usize>(
    model: &Bound<'py, Model>,
    data: &Bound<'py, Data>,
    threads: Option<usize>,
    args: [&Arg<'_, 'py>; K],
    dims: &[usize],
    out: Option<&Bound<'py, PyAny>>,
    f: impl for<'d> FnOnce(
        &rbd_core::Model,
        &'d mut rbd_core::Data,
        [&[f64]; K],
    ) -> Result<Values<'d>, rbd_core::DynamicsError>,
) -> Option<PyResult<Bound<'py, PyAny>>> {
    let py = model.py();
    let model = model.get();
    if model.mimic.is_some() || threads.is_some() || dims.len() > 2 || batch_running() {
        return None;
    }
    let mut x: [&[f64]; K] = [&[]; K];
    for (slot, arg) in x.iter_mut().zip(args) {
        if arg.rows.is_some() {
            return None;
        }
        let values = plain_array(arg.value, &[arg.width], READABLE)?;
        // SAFETY: a C-contiguous aligned float64 array of `width` entries (checked); the GIL
        // is held until this call returns and no batch holds an array with it released
        // (`batch_running`), so nothing writes into it meanwhile; `out=` overlaps no input
        // (checked below).
        *slot = unsafe { std::slice::from_raw_parts(values, arg.width) };
    }
    let mut data = data.try_borrow_mut().ok()?;
    if !data.batch.fits(&model.inner) {
        return None;
    }
    let entries = dims.iter().product::<usize>();
    let (result, target) = match out {
        Some(out) => {
            let target = plain_array(out, dims, WRITABLE)?;
            let range = target.cast_const()..target.wrapping_add(entries).cast_const();
            let overlaps = x.iter().any(|x| {
                let r = x.as_ptr_range();
                r.start < range.end && range.start < r.end
            });
            if overlaps {
                return None;
            }
            (out.clone(), target)
        }
        None => match new_array(py, dims) {
            Ok(made) => made,
            Err(e) => return Some(Err(e)),
        },
    };
    let values = match f(&model.inner, data.batch.first_data_mut(), x) {
        Ok(values) => values,
        Err(e) => return Some(Err(DynamicsError::new_err(e.to_string()))),
    };
    if values.len() != entries {
        return Some(Err(pyo3::exceptions::PyValueError::new_err(
            "internal error: a one-state result of another size than its array",
        )));
    }
    // SAFETY: `target` holds `entries` f64 (a new array, or an `out=` of shape `dims`
    // checked above) and is numpy's memory, not the engine's.
    unsafe { values.copy_to(target) };
    Some(Ok(result))
}
