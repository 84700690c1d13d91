//! `rbd.Model` and `rbd.Data`.

use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use rbd_core::{JointOrder, LoadOptions};

use crate::errors::UrdfError;

/// `"file"` or `"pinocchio"`.
fn joint_order(name: &str) -> PyResult<JointOrder> {
    match name {
        "file" => Ok(JointOrder::File),
        "pinocchio" => Ok(JointOrder::Pinocchio),
        other => Err(PyValueError::new_err(format!(
            "joint_order: expected 'file' or 'pinocchio', found '{other}'"
        ))),
    }
}

fn joint_order_name(order: JointOrder) -> &'static str {
    match order {
        JointOrder::File => "file",
        JointOrder::Pinocchio => "pinocchio",
    }
}

/// Immutable kinematic and inertial description of a fixed-base robot, loaded from URDF.
///
/// Joint-space vectors are in `joint_names` order (depth-first over the URDF tree, children in
/// file order). Positions q have `nq` entries, velocities, accelerations and torques `nv`.
/// Picklable: the pickle holds the URDF text, the gravity and the armature.
#[pyclass(module = "rbd", name = "Model", frozen)]
pub struct Model {
    pub(crate) inner: rbd_core::Model,
    /// The URDF text, kept for pickling.
    urdf: String,
    /// Where it came from: the file path or `<string>`.
    source: String,
    /// The sibling joint order and floating base it was loaded with, kept for pickling.
    options: LoadOptions,
    /// With `mimic=True`: the reduction to the independent joints' coordinates, which every
    /// joint-space vector of this model is then in.
    pub(crate) mimic: Option<rbd_core::MimicReduction>,
}

impl Model {
    fn new(inner: rbd_core::Model, urdf: String, source: String, options: LoadOptions) -> Self {
        Model {
            inner,
            urdf,
            source,
            options,
            mimic: None,
        }
    }

    /// The same model with its `<mimic>` tags made constraints when `on` (reduced
    /// coordinates); a cycle or a type mismatch raises ValueError naming the joints.
    fn with_mimic(mut self, on: bool) -> PyResult<Self> {
        if on {
            let reduction = rbd_core::MimicReduction::new(&self.inner)
                .map_err(|e| PyValueError::new_err(format!("{}: mimic=True: {e}", self.source)))?;
            self.mimic = Some(reduction);
        }
        Ok(self)
    }

    /// Raises ValueError naming `function` when this model has reduced (mimic) coordinates:
    /// for the functions that have no reduced form yet.
    pub(crate) fn full_only(&self, function: &str) -> PyResult<()> {
        match self.mimic {
            None => Ok(()),
            Some(_) => Err(PyValueError::new_err(format!(
                "{function}: not available on a model loaded with mimic=True (no reduced form yet); load it without mimic"
            ))),
        }
    }

    /// The joints that are degrees of freedom: all of them, or with `mimic=True` the ones
    /// without a `<mimic>` tag.
    fn dof_joints(&self) -> impl Iterator<Item = &rbd_core::Joint> {
        let reduced = self.mimic.is_some();
        self.inner
            .joints()
            .iter()
            .filter(move |j| !reduced || j.mimic.is_none())
    }

    /// Loads a URDF file with the sibling joint order `order`, keeping its text for pickling.
    pub(crate) fn load(path: &std::path::Path, order: JointOrder) -> PyResult<Self> {
        Model::load_with(path, LoadOptions::default().with_joint_order(order))
    }

    /// Loads a URDF file with `options`, keeping its text for pickling.
    pub(crate) fn load_with(path: &std::path::Path, options: LoadOptions) -> PyResult<Self> {
        let inner = rbd_core::Model::from_urdf_file_with(path, options).map_err(urdf_error)?;
        // the loader read the file; a second read keeps the text for pickling
        let urdf = std::fs::read_to_string(path)
            .map_err(|e| UrdfError::new_err(format!("{}: {e}", path.display())))?;
        Ok(Model::new(inner, urdf, path.display().to_string(), options))
    }

    /// A copy with gravity `g` (world coordinates, m/s²).
    pub(crate) fn with_gravity_of(&self, g: [f64; 3]) -> PyResult<Self> {
        if g.iter().any(|x| !x.is_finite()) {
            return Err(PyValueError::new_err("gravity: every value must be finite"));
        }
        // the copy keeps everything else, the armature included
        let mut inner = self.inner.clone();
        inner.set_gravity(g.into());
        let mut copy = Model::new(inner, self.urdf.clone(), self.source.clone(), self.options);
        copy.mimic = self.mimic.clone();
        Ok(copy)
    }

    /// A copy with rotor inertia `armature` (nv values, kg·m² or kg).
    pub(crate) fn with_armature_of(&self, armature: &[f64]) -> PyResult<Self> {
        self.full_only("with_armature")?;
        let mut inner = self.inner.clone();
        inner
            .set_armature(armature)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(Model::new(
            inner,
            self.urdf.clone(),
            self.source.clone(),
            self.options,
        ))
    }

    /// Number of position coordinates (the length of q).
    pub(crate) fn nq(&self) -> usize {
        self.mimic.as_ref().map_or(self.inner.nq(), |r| r.nq())
    }

    /// Number of velocity coordinates (the length of v, a and tau).
    pub(crate) fn nv(&self) -> usize {
        self.mimic.as_ref().map_or(self.inner.nv(), |r| r.nv())
    }

    /// The index of `frame`, given by name or by index into `frame_names`.
    pub(crate) fn frame_index(&self, frame: &Bound<'_, PyAny>) -> PyResult<usize> {
        if let Ok(name) = frame.extract::<&str>() {
            return rbd_jacobian::frame_id(&self.inner, name)
                .map_err(|e| PyValueError::new_err(e.to_string()));
        }
        let count = self.inner.frames().len();
        match frame.extract::<usize>() {
            Ok(index) if index < count => Ok(index),
            Ok(index) => Err(PyValueError::new_err(format!(
                "frame index {index} out of range: model '{}' has {count} frames",
                self.inner.name()
            ))),
            Err(_) => Err(PyValueError::new_err(
                "frame: expected a frame name (str) or an index into model.frame_names (int)",
            )),
        }
    }
}

/// What a pickled `Model` holds: URDF text, source label, gravity, joint order, armature,
/// floating base, mimic.
type PickleState = (String, String, [f64; 3], &'static str, Vec<f64>, bool, bool);

fn urdf_error(e: rbd_core::UrdfError) -> PyErr {
    UrdfError::new_err(e.to_string())
}

#[pymethods]
impl Model {
    /// Loads a URDF file. Raises `rbd.UrdfError` naming the file and the element at fault.
    ///
    /// `joint_order`: `"file"` (default: siblings in the order of the file) or `"pinocchio"`
    /// (siblings by joint name, as Pinocchio orders them, so that q, v and tau are
    /// interchangeable with Pinocchio's). Either way depth-first.
    ///
    /// `floating_base=True` adds a 6-DOF free-flyer root joint `root_joint` (Pinocchio's
    /// `buildModelFromUrdf(path, pin.JointModelFreeFlyer())`): q then has nq = nv + 1 entries,
    /// the base position (m) and quaternion x, y, z, w first; v the base's linear and angular
    /// velocity in the base frame first.
    ///
    /// `mimic=True` makes the `<mimic>` tags constraints (`q = multiplier · q_source + offset`):
    /// `nq`, `nv` and `joint_names` are then the independent joints', and every function takes
    /// and returns vectors in those reduced coordinates (those without a reduced form raise
    /// ValueError naming themselves). A mimic cycle or type mismatch raises ValueError naming
    /// the joints.
    #[staticmethod]
    #[pyo3(signature = (path, joint_order="file", floating_base=false, mimic=false))]
    fn from_urdf(
        path: PathBuf,
        joint_order: &str,
        floating_base: bool,
        mimic: bool,
    ) -> PyResult<Self> {
        let options = LoadOptions::default()
            .with_joint_order(self::joint_order(joint_order)?)
            .with_floating_base(floating_base);
        Model::load_with(&path, options)?.with_mimic(mimic)
    }

    /// Loads a URDF from its text. Raises `rbd.UrdfError`. `joint_order`, `floating_base` and
    /// `mimic` as in `from_urdf`.
    #[staticmethod]
    #[pyo3(signature = (text, joint_order="file", floating_base=false, mimic=false))]
    fn from_urdf_string(
        text: &str,
        joint_order: &str,
        floating_base: bool,
        mimic: bool,
    ) -> PyResult<Self> {
        let options = LoadOptions::default()
            .with_joint_order(self::joint_order(joint_order)?)
            .with_floating_base(floating_base);
        let inner = rbd_core::Model::from_urdf_str_with(text, options).map_err(urdf_error)?;
        Model::new(inner, text.to_owned(), "<string>".to_owned(), options).with_mimic(mimic)
    }

    /// Rebuilds a pickled model.
    #[staticmethod]
    #[pyo3(signature = (urdf, source, gravity, joint_order, armature, floating_base, mimic=false))]
    fn _from_pickle(
        urdf: &str,
        source: String,
        gravity: [f64; 3],
        joint_order: &str,
        armature: Vec<f64>,
        floating_base: bool,
        mimic: bool,
    ) -> PyResult<Self> {
        let options = LoadOptions::default()
            .with_joint_order(self::joint_order(joint_order)?)
            .with_floating_base(floating_base);
        let mut inner = rbd_core::Model::from_urdf_str_with(urdf, options).map_err(urdf_error)?;
        inner.set_gravity(gravity.into());
        inner
            .set_armature(&armature)
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Model::new(inner, urdf.to_owned(), source, options).with_mimic(mimic)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<(Bound<'py, PyAny>, PickleState)> {
        let this = slf.get();
        let rebuild = slf.get_type().getattr("_from_pickle")?;
        let g = this.inner.gravity();
        Ok((
            rebuild,
            (
                this.urdf.clone(),
                this.source.clone(),
                [g.x, g.y, g.z],
                joint_order_name(this.options.joint_order),
                this.inner.armature().to_vec(),
                this.options.floating_base,
                this.mimic.is_some(),
            ),
        ))
    }

    /// A copy of this model with gravity `g` (world coordinates, m/s²).
    fn with_gravity(&self, g: [f64; 3]) -> PyResult<Self> {
        self.with_gravity_of(g)
    }

    /// A copy of this model with rotor inertia `armature` (kg·m² or kg): one number for every
    /// velocity coordinate, or one per velocity coordinate (nv,). It adds to M's diagonal
    /// (Pinocchio's `model.armature`); raises ValueError naming the joint at fault.
    fn with_armature(&self, armature: &Bound<'_, PyAny>) -> PyResult<Self> {
        let values: Vec<f64> = match armature.extract::<f64>() {
            Ok(a) => vec![a; self.nv()],
            Err(_) => armature.extract().map_err(|_| {
                PyValueError::new_err("armature: expected a number or a sequence of nv numbers")
            })?,
        };
        self.with_armature_of(&values)
    }

    /// Rotor inertia (armature) of each velocity coordinate, kg·m² or kg (nv,); with
    /// `mimic=True`, of every joint of the full model (the reduced M holds Gᵀ diag(armature) G).
    #[getter]
    fn armature<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.armature())
    }

    /// A `Data` (work buffers) sized for this model.
    fn create_data(&self) -> Data {
        Data::new(&self.inner)
    }

    /// Robot name from `<robot name>`.
    #[getter]
    pub(crate) fn name(&self) -> &str {
        self.inner.name()
    }

    /// Number of position coordinates: the length of q (nv, or nv + 1 with a floating base).
    #[getter(nq)]
    fn get_nq(&self) -> usize {
        self.nq()
    }

    /// Number of velocity coordinates: the length of v, a and tau.
    #[getter(nv)]
    fn get_nv(&self) -> usize {
        self.nv()
    }

    /// Joint names in the order of every joint-space vector.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.dof_joints().map(|j| j.name.clone()).collect()
    }

    /// Whether the model was loaded with `mimic=True` (reduced coordinates).
    #[getter]
    fn mimic(&self) -> bool {
        self.mimic.is_some()
    }

    /// Frame names (one per URDF link, fixed links included), in `frame` index order.
    #[getter]
    fn frame_names(&self) -> Vec<String> {
        self.inner.frames().iter().map(|f| f.name.clone()).collect()
    }

    /// Gravity in world coordinates, m/s² (3,).
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.gravity().as_slice())
    }

    /// Total mass of the moving bodies, kg.
    #[getter]
    fn total_mass(&self) -> f64 {
        self.inner.total_mass()
    }

    /// Lower and upper position limits per position coordinate (rad or m), each (nq,); ±inf
    /// where unlimited (the floating base's seven coordinates among them).
    #[getter]
    fn position_limits<'py>(
        &self,
        py: Python<'py>,
    ) -> (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>) {
        let (mut lower, mut upper) = (Vec::new(), Vec::new());
        for j in self.dof_joints() {
            lower.extend(std::iter::repeat_n(j.limits.lower, j.kind.nq()));
            upper.extend(std::iter::repeat_n(j.limits.upper, j.kind.nq()));
        }
        (PyArray1::from_vec(py, lower), PyArray1::from_vec(py, upper))
    }

    /// Whether the root joint is a 6-DOF free flyer carrying every other body (a floating base);
    /// a `floating` joint below a link or beside others on the root is not one.
    #[getter]
    fn floating_base(&self) -> bool {
        self.inner.has_floating_base()
    }

    /// The zero configuration (nq,): every joint at 0, a free flyer at the origin with the
    /// identity quaternion (0, 0, 0, 1), a planar joint at (0, 0, cos 0, sin 0) (Pinocchio's
    /// `pin.neutral`).
    fn neutral<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let full = self.inner.neutral();
        let q = if self.mimic.is_some() {
            // the independent joints' coordinates of the full neutral configuration
            let mut q = Vec::with_capacity(self.nq());
            for (j, joint) in self.inner.joints().iter().enumerate() {
                if joint.mimic.is_none() {
                    let start = self.inner.idx_q(j + 1);
                    q.extend_from_slice(&full[start..start + joint.kind.nq()]);
                }
            }
            q
        } else {
            full
        };
        PyArray1::from_vec(py, q)
    }

    /// q ⊕ v dt: the configuration (nq,) reached from q (nq,) at the constant velocity v (nv,)
    /// for dt seconds, on the manifold for free flyers (SE(3)) and planar joints (SE(2))
    /// (Pinocchio's `pin.integrate(model, q, v * dt)`).
    #[pyo3(signature = (q, v, dt=1.0))]
    fn integrate<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        v: Vec<f64>,
        dt: f64,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.full_only("integrate")?;
        self.inner
            .check_configuration("q", &q)
            .and_then(|()| self.inner.check_vector("v", &v))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let mut out = vec![0.0; self.nq()];
        rbd_core::integrate(&self.inner, &q, &v, dt, &mut out);
        Ok(PyArray1::from_vec(py, out))
    }

    /// q1 ⊖ q0: the constant velocity (nv,) that takes q0 to q1 (both (nq,)) in one second
    /// (Pinocchio's `pin.difference(model, q0, q1)`).
    fn difference<'py>(
        &self,
        py: Python<'py>,
        q0: Vec<f64>,
        q1: Vec<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.full_only("difference")?;
        self.inner
            .check_configuration("q0", &q0)
            .and_then(|()| self.inner.check_configuration("q1", &q1))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let mut out = vec![0.0; self.nv()];
        rbd_core::difference(&self.inner, &q0, &q1, &mut out);
        Ok(PyArray1::from_vec(py, out))
    }

    /// The Jacobians of q ⊕ v dt with respect to q and to v on the tangent spaces, each
    /// (nv, nv) (Pinocchio's `pin.dIntegrate(model, q, v * dt, ARG0)` and
    /// `dt * pin.dIntegrate(model, q, v * dt, ARG1)`): block diagonal, identity and dt on the
    /// one-coordinate joints.
    #[pyo3(signature = (q, v, dt=1.0))]
    fn integrate_jacobians<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        v: Vec<f64>,
        dt: f64,
    ) -> PyResult<MatrixPair<'py>> {
        self.full_only("integrate_jacobians")?;
        self.inner
            .check_configuration("q", &q)
            .and_then(|()| self.inner.check_vector("v", &v))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let n = self.nv();
        let (mut d_q, mut d_v) = (faer::Mat::zeros(n, n), faer::Mat::zeros(n, n));
        rbd_core::integrate_jacobians(&self.inner, &q, &v, dt, d_q.as_mut(), d_v.as_mut());
        Ok((matrix_array(py, &d_q)?, matrix_array(py, &d_v)?))
    }

    /// The Jacobians of q1 ⊖ q0 with respect to q0 and to q1 on the tangent spaces, each
    /// (nv, nv) (Pinocchio's `pin.dDifference(model, q0, q1, ARG0 / ARG1)`): −I and I on the
    /// one-coordinate joints.
    fn difference_jacobians<'py>(
        &self,
        py: Python<'py>,
        q0: Vec<f64>,
        q1: Vec<f64>,
    ) -> PyResult<MatrixPair<'py>> {
        self.full_only("difference_jacobians")?;
        self.inner
            .check_configuration("q0", &q0)
            .and_then(|()| self.inner.check_configuration("q1", &q1))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let n = self.nv();
        let (mut d_0, mut d_1) = (faer::Mat::zeros(n, n), faer::Mat::zeros(n, n));
        rbd_core::difference_jacobians(&self.inner, &q0, &q1, d_0.as_mut(), d_1.as_mut());
        Ok((matrix_array(py, &d_0)?, matrix_array(py, &d_1)?))
    }

    /// Problems found while loading that did not stop the load, one message each.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner
            .warnings()
            .iter()
            .map(|w| w.to_string())
            .collect()
    }

    /// The sibling joint order the model was loaded with: `"file"` or `"pinocchio"`.
    #[getter(joint_order)]
    fn get_joint_order(&self) -> &'static str {
        joint_order_name(self.options.joint_order)
    }

    fn __repr__(&self) -> String {
        format!(
            "rbd.Model('{}', nq={}, nv={}, source='{}')",
            self.inner.name(),
            self.nq(),
            self.nv(),
            self.source
        )
    }
}

/// Work buffers for one `Model`, created by `model.create_data()` or `rbd.Data(model)`.
///
/// A single-state call writes into it; a batch keeps one set of buffers per worker thread in
/// it, created on first use and reused. Not shareable between threads that call at once.
#[pyclass(module = "rbd", name = "Data")]
pub struct Data {
    /// `rbd-batch`'s buffers: one `rbd_core::Data` per worker (the first for one state too).
    pub(crate) batch: rbd_batch::BatchData,
}

impl Data {
    fn new(model: &rbd_core::Model) -> Self {
        Data {
            batch: rbd_batch::BatchData::new(model),
        }
    }

    /// Checks that this `Data` was created for `model`.
    pub(crate) fn check(&self, model: &Model) -> PyResult<()> {
        if self.batch.fits(&model.inner) {
            Ok(())
        } else {
            Err(PyValueError::new_err(format!(
                "data was not created for model '{}' ({} DOF): use model.create_data()",
                model.inner.name(),
                model.nv()
            )))
        }
    }
}

#[pymethods]
impl Data {
    /// Buffers sized for `model` (same as `model.create_data()`).
    #[new]
    fn py_new(model: &Model) -> Self {
        Data::new(&model.inner)
    }

    fn __repr__(&self) -> String {
        format!("rbd.Data(nv={})", self.batch.nv())
    }
}

/// Two joint-space matrices (a map's Jacobians with respect to its two arguments).
type MatrixPair<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray2<f64>>);

/// A joint-space matrix as a (rows, cols) numpy array.
fn matrix_array<'py>(py: Python<'py>, m: &faer::Mat<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|r| (0..m.ncols()).map(|c| m[(r, c)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).map_err(|e| PyValueError::new_err(e.to_string()))
}
