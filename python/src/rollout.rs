//! `rbd.rollout`: B copies of a robot integrated T steps forward by RK4 on the configuration
//! manifold (ABA as the dynamics, in SIMD lanes where the model allows), under given torques or
//! a linear feedback law, with the GIL released ([`rbd_batch::rollout`]).

use numpy::{PyArrayDyn, PyArrayMethods, PyUntypedArray, PyUntypedArrayMethods};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyTuple;
use rbd_batch::{BatchData, BatchError, Feedback, SimdLevel};

use crate::batch::thread_count;
use crate::errors::DynamicsError;
use crate::model::Model;

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(rollout, m)?)?;
    Ok(())
}

/// A C-contiguous float64 array argument of the expected shape (`None` in `shape` for any
/// size), copied into a `Vec` (the rollout then runs with the GIL released on its own copy).
fn read(name: &str, value: &Bound<'_, PyAny>, shape: &[Option<usize>]) -> PyResult<Vec<f64>> {
    let described = || {
        let dims: Vec<String> = shape
            .iter()
            .zip(["B", "T", "n"])
            .map(|(d, letter)| d.map_or(letter.to_owned(), |d| d.to_string()))
            .collect();
        format!("({})", dims.join(", "))
    };
    let array = match value.cast::<PyArrayDyn<f64>>() {
        Ok(a) => a.clone(),
        Err(_) => {
            if let Ok(a) = value.cast::<PyUntypedArray>() {
                return Err(PyValueError::new_err(format!(
                    "{name}: expected a float64 array of shape {}, found dtype {}",
                    described(),
                    a.dtype()
                )));
            }
            return Err(PyValueError::new_err(format!(
                "{name}: expected a float64 numpy array of shape {}, found {}",
                described(),
                value.get_type().name()?
            )));
        }
    };
    let found = array.shape().to_vec();
    let fits = found.len() == shape.len()
        && found
            .iter()
            .zip(shape)
            .all(|(f, s)| s.is_none_or(|s| s == *f));
    if !fits {
        return Err(PyValueError::new_err(format!(
            "{name}: expected shape {}, found {:?}",
            described(),
            found
        )));
    }
    let view = array.readonly();
    Ok(view.as_array().iter().copied().collect())
}

/// A gain: (nv,) for a diagonal K or (nv, nv) for a full one, as a full row-major (nv, nv).
fn gain(name: &str, value: Option<&Bound<'_, PyAny>>, nv: usize) -> PyResult<Vec<f64>> {
    let Some(value) = value else {
        return Ok(vec![0.0; nv * nv]);
    };
    let ndim = value
        .cast::<PyUntypedArray>()
        .map(|a| a.ndim())
        .unwrap_or(0);
    if ndim == 1 {
        let diagonal = read(name, value, &[Some(nv)])?;
        let mut full = vec![0.0; nv * nv];
        for (k, d) in diagonal.into_iter().enumerate() {
            full[k * nv + k] = d;
        }
        return Ok(full);
    }
    read(name, value, &[Some(nv), Some(nv)])
}

/// Integrates B states T steps of `dt` seconds forward (RK4 on the configuration manifold,
/// ABA as the dynamics, τ held over each step), from q0 (B, nq) and v0 (B, nv) under the
/// torques `tau` (B, T, nv). Returns `(q, v)`: (B, T + 1, nq) and (B, T + 1, nv), entry 0 the
/// start.
///
/// With `kp=` (and `q_ref=`) the torques follow the feedback law
/// `τ_t = tau_t + kp (q_ref_t ⊖ q_t) + kd (v_ref_t − v_t)`, evaluated at the state that starts
/// step t: q_ref (B, T, nq), v_ref (B, T, nv) (zero if omitted), kp and kd (nv,) diagonal or
/// (nv, nv) full (kd zero if omitted); the call then returns `(q, v, tau_applied)` with the
/// applied torques (B, T, nv).
///
/// `threads` splits the batch over rayon's pool (results do not depend on it); `simd` forces a
/// SIMD level (`"scalar"`, `"portable"`, `"avx2"`, `"avx512"`; default the best available).
/// Raises `rbd.DynamicsError` naming the state whose dynamics fail.
#[pyfunction]
#[pyo3(signature = (model, q0, v0, tau, dt, *, q_ref=None, v_ref=None, kp=None, kd=None, threads=None, simd=None))]
#[allow(clippy::too_many_arguments)]
fn rollout<'py>(
    model: &Bound<'py, Model>,
    q0: &Bound<'py, PyAny>,
    v0: &Bound<'py, PyAny>,
    tau: &Bound<'py, PyAny>,
    dt: f64,
    q_ref: Option<&Bound<'py, PyAny>>,
    v_ref: Option<&Bound<'py, PyAny>>,
    kp: Option<&Bound<'py, PyAny>>,
    kd: Option<&Bound<'py, PyAny>>,
    threads: Option<usize>,
    simd: Option<&str>,
) -> PyResult<Bound<'py, PyTuple>> {
    let py = model.py();
    let engine = &model.get().inner;
    if model.get().mimic.is_some() {
        return Err(PyValueError::new_err(
            "rollout: models with mimic joints are not supported yet",
        ));
    }
    let (nq, nv) = (engine.nq(), engine.nv());
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PyValueError::new_err(format!(
            "dt: must be a positive number of seconds, found {dt}"
        )));
    }
    let q0 = read("q0", q0, &[None, Some(nq)])?;
    let b = q0.len() / nq.max(1);
    let v0 = read("v0", v0, &[Some(b), Some(nv)])?;
    let tau_shape = tau
        .cast::<PyUntypedArray>()
        .map(|a| a.shape().to_vec())
        .unwrap_or_default();
    let steps = tau_shape.get(1).copied().unwrap_or(0);
    let tau = read("tau", tau, &[Some(b), None, Some(nv)])?;
    let feedback = kp.is_some() || kd.is_some() || q_ref.is_some() || v_ref.is_some();
    let law = if feedback {
        let Some(q_ref) = q_ref else {
            return Err(PyValueError::new_err(
                "q_ref: required with the feedback law (kp=, kd=, v_ref=)",
            ));
        };
        let q_ref = read("q_ref", q_ref, &[Some(b), Some(steps), Some(nq)])?;
        let v_ref = match v_ref {
            Some(v) => read("v_ref", v, &[Some(b), Some(steps), Some(nv)])?,
            None => vec![0.0; b * steps * nv],
        };
        Some((q_ref, v_ref, gain("kp", kp, nv)?, gain("kd", kd, nv)?))
    } else {
        None
    };
    let mut data = BatchData::new(engine);
    data.set_threads(thread_count(threads, b)?)
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(name) = simd {
        let level = SimdLevel::from_name(name).ok_or_else(|| {
            PyValueError::new_err(format!(
                "simd: expected one of 'scalar', 'portable', 'avx2', 'avx512', found '{name}'"
            ))
        })?;
        data.set_simd(level)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
    }
    let mut q = vec![0.0; b * (steps + 1) * nq];
    let mut v = vec![0.0; b * (steps + 1) * nv];
    let mut applied = vec![0.0; if law.is_some() { b * steps * nv } else { 0 }];
    py.detach(|| match &law {
        None => rbd_batch::rollout(engine, &mut data, &q0, &v0, &tau, dt, &mut q, &mut v),
        Some((q_ref, v_ref, kp, kd)) => {
            let law = Feedback {
                q_ref,
                v_ref,
                kp,
                kd,
            };
            rbd_batch::rollout_feedback(
                engine,
                &mut data,
                &q0,
                &v0,
                &tau,
                &law,
                dt,
                &mut q,
                &mut v,
                &mut applied,
            )
        }
    })
    .map_err(|e| match e {
        BatchError::Dynamics { state, source } => {
            DynamicsError::new_err(format!("state {state} of the batch: {source}"))
        }
        other => PyValueError::new_err(other.to_string()),
    })?;
    let shaped = |x: Vec<f64>, n: usize, t: usize| -> PyResult<Bound<'py, PyAny>> {
        numpy::PyArray1::from_vec(py, x)
            .reshape([b, t, n])
            .map(|a| a.into_any())
    };
    let mut items = vec![shaped(q, nq, steps + 1)?, shaped(v, nv, steps + 1)?];
    if law.is_some() {
        items.push(shaped(applied, nv, steps)?);
    }
    PyTuple::new(py, items)
}
