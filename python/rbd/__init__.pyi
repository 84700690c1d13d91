"""Type stubs of the rbd package. Units SI; joint-space vectors in ``model.joint_names`` order;
6D rows ``[linear; angular]``. ``q`` has ``model.nq`` entries, ``v``, ``a``, ``tau`` ``model.nv``.
Every function takes one state (1-D) or a batch (2-D, one state per row; C-contiguous float64)."""

import os
from typing import Any, Literal, Mapping, Sequence, final

import numpy as np
import numpy.typing as npt

__version__: str
__all__ = [
    "ControlError",
    "Controller",
    "Data",
    "DynamicsError",
    "JointController",
    "Model",
    "Report",
    "ScenarioError",
    "SimResult",
    "Simulation",
    "UrdfError",
    "aba",
    "center_of_mass",
    "center_of_mass_jacobian",
    "center_of_mass_motion",
    "centroidal_momentum",
    "centroidal_momentum_matrix",
    "centroidal_momentum_matrix_dot",
    "compare",
    "coriolis_matrix",
    "crba",
    "dynamic_parameters",
    "frame_jacobian",
    "frame_jdot_qdot",
    "frame_placement",
    "gravity_torque",
    "joint_torque_regressor",
    "kinetic_energy",
    "minverse",
    "rnea_derivatives",
    "aba_derivatives",
    "rollout",
    "nonlinear_effects",
    "potential_energy",
    "rnea",
    "simulate",
    "sweep",
]

_Array = npt.NDArray[np.float64]
_ArrayLike = _Array | Sequence[float] | Sequence[Sequence[float]]
_Frame = str | int
_Reference = Literal["local_world_aligned", "world", "local"]
_JointOrder = Literal["file", "pinocchio"]
_ScenarioLike = str | os.PathLike[str] | Mapping[str, Any]

class UrdfError(ValueError):
    """A URDF that could not be loaded; the message names the file and the element at fault."""

class DynamicsError(RuntimeError):
    """Forward dynamics undefined at the state (a joint whose bodies have no inertia along its motion)."""

class ScenarioError(ValueError):
    """A scenario that cannot be loaded or set up; the message names the file and the key."""

class ControlError(RuntimeError):
    """The controller could not evaluate the instant."""

@final
class Model:
    """Immutable robot model loaded from URDF. Picklable (the URDF text, gravity and armature travel)."""

    @staticmethod
    def from_urdf(path: str | os.PathLike[str], joint_order: _JointOrder = "file",
                  floating_base: bool = False, mimic: bool = False) -> Model:
        """Loads a URDF file; raises UrdfError naming the file and element at fault.
        joint_order: "file" (siblings in file order) or "pinocchio" (siblings by name).
        floating_base: add a free-flyer root joint (q = [p, quat x y z w, joints], nq = nv + 1).
        mimic: make <mimic> tags constraints: nq, nv, joint_names and every vector in the
        independent joints' coordinates; functions with no reduced form raise ValueError."""
    @staticmethod
    def from_urdf_string(text: str, joint_order: _JointOrder = "file",
                         floating_base: bool = False, mimic: bool = False) -> Model:
        """Loads a URDF from its text; raises UrdfError."""
    def with_gravity(self, g: Sequence[float]) -> Model:
        """A copy with gravity g (world coordinates, m/s²)."""
    def with_armature(self, armature: float | Sequence[float]) -> Model:
        """A copy with rotor inertia (kg·m² or kg) on every velocity coordinate, or one per
        coordinate (nv,): added to M's diagonal, as Pinocchio's model.armature."""
    def create_data(self) -> Data:
        """Work buffers sized for this model."""
    def neutral(self) -> _Array:
        """The zero configuration (nq,): a free flyer at the origin with quaternion (0, 0, 0, 1), a
        planar joint at (x, y, cos θ, sin θ) = (0, 0, 1, 0)."""
    def integrate(self, q: _ArrayLike, v: _ArrayLike, dt: float = 1.0) -> _Array:
        """q ⊕ v dt (nq,), on the manifold for free flyers (SE(3)) and planar joints (SE(2))
        (pin.integrate)."""
    def difference(self, q0: _ArrayLike, q1: _ArrayLike) -> _Array:
        """q1 ⊖ q0 (nv,): the velocity that takes q0 to q1 in one second (pin.difference)."""
    def integrate_jacobians(
        self, q: _ArrayLike, v: _ArrayLike, dt: float = 1.0
    ) -> tuple[_Array, _Array]:
        """The Jacobians (nv, nv) of q ⊕ v dt with respect to q and v on the tangent spaces
        (pin.dIntegrate(model, q, v * dt, ARG0) and dt * pin.dIntegrate(..., ARG1))."""
    def difference_jacobians(
        self, q0: _ArrayLike, q1: _ArrayLike
    ) -> tuple[_Array, _Array]:
        """The Jacobians (nv, nv) of q1 ⊖ q0 with respect to q0 and q1 on the tangent spaces
        (pin.dDifference(model, q0, q1, ARG0 / ARG1))."""
    @property
    def name(self) -> str: ...
    @property
    def joint_order(self) -> _JointOrder:
        """The sibling joint order the model was loaded with."""
    @property
    def nq(self) -> int:
        """Length of q (position coordinates)."""
    @property
    def nv(self) -> int:
        """Length of v, a and tau (velocity coordinates)."""
    @property
    def joint_names(self) -> list[str]: ...
    @property
    def frame_names(self) -> list[str]:
        """One frame per URDF link (fixed links included); a frame index indexes this list."""
    @property
    def gravity(self) -> _Array:
        """Gravity, world coordinates, m/s², shape (3,)."""
    @property
    def mimic(self) -> bool:
        """Whether the model was loaded with mimic=True (reduced coordinates)."""
    @property
    def floating_base(self) -> bool:
        """Whether the root joint is a free flyer carrying every other body (a floating base); a
        `floating` joint below a link or beside others on the root is not one."""
    @property
    def armature(self) -> _Array:
        """Rotor inertia per velocity coordinate, kg·m² or kg, shape (nv,)."""
    @property
    def total_mass(self) -> float:
        """Mass of the moving bodies, kg."""
    @property
    def position_limits(self) -> tuple[_Array, _Array]:
        """(lower, upper), each (nq,), rad or m; ±inf where unlimited."""
    @property
    def warnings(self) -> list[str]: ...

@final
class Data:
    """Work buffers of one model (and of each batch worker). One thread at a time."""

    def __new__(cls, model: Model) -> Data: ...

def rnea(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, a: _ArrayLike, *,
         fext: _ArrayLike | None = None,
         threads: int | None = None, out: _Array | None = None) -> _Array:
    """Inverse dynamics τ = M(q) a + C(q, v) v + g(q) − Σ Jⱼᵀ fextⱼ, N·m: (nv,) or (B, nv).
    fext: (nj, 6) or (B, nj, 6), [f; n] per joint in its joint frame (Pinocchio's fext)."""
def nonlinear_effects(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, *,
                      fext: _ArrayLike | None = None,
                      threads: int | None = None, out: _Array | None = None) -> _Array:
    """N = C(q, v) v + g(q) (− Σ Jⱼᵀ fextⱼ with fext), N·m: (nv,) or (B, nv)."""
def gravity_torque(model: Model, data: Data, q: _ArrayLike, *,
                   threads: int | None = None, out: _Array | None = None) -> _Array:
    """g(q), N·m: (nv,) or (B, nv)."""
def crba(model: Model, data: Data, q: _ArrayLike, *,
         threads: int | None = None, out: _Array | None = None) -> _Array:
    """Joint-space inertia M(q), full and symmetric, kg·m²: (nv, nv) or (B, nv, nv)."""
def aba(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, tau: _ArrayLike, *,
        fext: _ArrayLike | None = None,
        threads: int | None = None, out: _Array | None = None) -> _Array:
    """Forward dynamics a = M⁻¹(τ − N + Σ Jⱼᵀ fextⱼ), rad/s²: (nv,) or (B, nv); fext as in
    rnea. Raises DynamicsError."""
def minverse(model: Model, data: Data, q: _ArrayLike, *,
             threads: int | None = None, out: _Array | None = None) -> _Array:
    """M(q)⁻¹ by the O(n²) recursion, full and symmetric: (nv, nv) or (B, nv, nv). Raises DynamicsError."""
def rnea_derivatives(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, a: _ArrayLike, *,
                     fext: _ArrayLike | None = None,
                     threads: int | None = None) -> tuple[_Array, _Array]:
    """(∂τ/∂q, ∂τ/∂v), each (nv, nv) or (B, nv, nv), row i = τ_i; q in the tangent space
    (columns: integrate(q, ε e_j)). ∂τ/∂a is crba. fext as in rnea (held in its joint frames)."""
def aba_derivatives(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, tau: _ArrayLike, *,
                    fext: _ArrayLike | None = None,
                    threads: int | None = None) -> tuple[_Array, _Array, _Array]:
    """(∂q̈/∂q, ∂q̈/∂v, ∂q̈/∂τ = M⁻¹), each (nv, nv) or (B, nv, nv), row i = q̈_i, at q̈ = aba(q, v, τ).
    Raises DynamicsError."""
def rollout(model: Model, q0: _Array, v0: _Array, tau: _Array, dt: float, *,
            q_ref: _Array | None = None, v_ref: _Array | None = None,
            kp: _Array | None = None, kd: _Array | None = None,
            threads: int | None = None, simd: str | None = None) -> tuple[_Array, ...]:
    """B copies integrated T steps of dt s (RK4 on the manifold, ABA, τ held over each step):
    q0 (B, nq), v0 (B, nv), tau (B, T, nv) → q (B, T+1, nq), v (B, T+1, nv); with kp= and
    q_ref= (B, T, nq) the law τ = tau + kp (q_ref ⊖ q) + kd (v_ref − v) (kp, kd (nv,) or
    (nv, nv)) and the applied τ (B, T, nv) third. simd: 'scalar', 'portable', 'avx2', 'avx512'.
    Raises DynamicsError naming the state."""
def coriolis_matrix(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, *,
                    threads: int | None = None, out: _Array | None = None) -> _Array:
    """C(q, v) with C v + g = N, Ṁ − 2C skew: (nv, nv) or (B, nv, nv)."""
def kinetic_energy(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, *,
                   threads: int | None = None, out: _Array | None = None) -> float | _Array:
    """½ vᵀ M v, J: a float for one state, (B,) for a batch (or `out`)."""
def potential_energy(model: Model, data: Data, q: _ArrayLike, *,
                     threads: int | None = None, out: _Array | None = None) -> float | _Array:
    """−Σ mᵢ g·cᵢ, J (world origin as reference): a float, or (B,)."""
def frame_placement(model: Model, data: Data, q: _ArrayLike, frame: _Frame, *,
                    threads: int | None = None) -> tuple[_Array, _Array]:
    """(translation (3,) m, rotation (3, 3) frame→world); batch (B, 3), (B, 3, 3)."""
def frame_jacobian(model: Model, data: Data, q: _ArrayLike, frame: _Frame,
                   reference: _Reference = "local_world_aligned", *,
                   threads: int | None = None, out: _Array | None = None) -> _Array:
    """6 × nv frame Jacobian, rows [linear; angular]: (6, nv) or (B, 6, nv)."""
def frame_jdot_qdot(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, frame: _Frame,
                    reference: _Reference = "local_world_aligned", *,
                    threads: int | None = None, out: _Array | None = None) -> _Array:
    """J̇ v of a frame, [linear m/s²; angular rad/s²], gravity excluded: (6,) or (B, 6)."""
def center_of_mass(model: Model, data: Data, q: _ArrayLike, *,
                   threads: int | None = None, out: _Array | None = None) -> _Array:
    """Centre of mass of the moving bodies, world frame, m: (3,) or (B, 3)."""
def center_of_mass_motion(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike,
                          a: _ArrayLike, *,
                          threads: int | None = None) -> tuple[_Array, _Array, _Array]:
    """(com m, com_velocity m/s, com_acceleration m/s² without gravity), world: (3,) or (B, 3)."""
def center_of_mass_jacobian(model: Model, data: Data, q: _ArrayLike, *,
                            threads: int | None = None, out: _Array | None = None) -> _Array:
    """CoM Jacobian, world axes, ċ = J_c v: (3, nv) or (B, 3, nv)."""
def centroidal_momentum(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, *,
                        threads: int | None = None, out: _Array | None = None) -> _Array:
    """h_g [linear; angular about the CoM], world axes: (6,) or (B, 6)."""
def centroidal_momentum_matrix(model: Model, data: Data, q: _ArrayLike, *,
                               threads: int | None = None, out: _Array | None = None) -> _Array:
    """A_g (h_g = A_g v), linear rows first: (6, nv) or (B, 6, nv)."""
def centroidal_momentum_matrix_dot(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike, *,
                                   threads: int | None = None,
                                   out: _Array | None = None) -> _Array:
    """Ȧ_g (ḣ_g = A_g a + Ȧ_g v): (6, nv) or (B, 6, nv)."""
def joint_torque_regressor(model: Model, data: Data, q: _ArrayLike, v: _ArrayLike,
                           a: _ArrayLike, *,
                           threads: int | None = None, out: _Array | None = None) -> _Array:
    """Y with Y @ dynamic_parameters(model) = rnea − armature·a: (nv, 10 n) or (B, nv, 10 n)."""
def dynamic_parameters(model: Model) -> _Array:
    """Inertial parameters, 10 per moving body in rbd's body frames: (10 n,)."""

@final
class JointController:
    """Computed torque along a joint path through goal configurations (minimum-jerk segments,
    at rest at each goal): τ = M θ̈ + N, θ̈ = q̈_d + K_v (q̇_d − q̇) + K_p (q_d − q)."""

    def __new__(cls, model: Model, q0: Sequence[float], goals: Sequence[Sequence[float]],
                durations: Sequence[float], kp: float | Sequence[float],
                kv: float | Sequence[float]) -> JointController: ...
    def torque(self, t: float, q: _ArrayLike, v: _ArrayLike, *,
               fext: _ArrayLike | None = None) -> _Array:
        """τ (nv,), N·m, at time t (s) and state (q, v); fext (nj, 6): known external forces
        (joint frames, as rbd.rnea's) the torque compensates."""
    def desired(self, t: float) -> tuple[_Array, _Array, _Array]:
        """Desired joint position, velocity, acceleration at t."""
    @property
    def error(self) -> _Array:
        """q_d − q of the last torque() call."""
    @property
    def duration(self) -> float:
        """Duration of the path, s."""

@final
class Controller:
    """Resolved-acceleration controller (rbd-sim's) for any simulator's step loop."""

    def __new__(cls, model: Model, frame: str, task: str | Sequence[str],
                strategy: str | Mapping[str, Any], kp: float | Sequence[float],
                kv: float | Sequence[float], trajectory: Mapping[str, Any],
                q0: _ArrayLike | None = None,
                orientation: Mapping[str, Any] | None = None) -> Controller: ...
    @staticmethod
    def from_scenario(path: str | os.PathLike[str] | Mapping[str, Any],
                      method: str | Mapping[str, Any] | None = None) -> Controller: ...
    def torque(self, t: float, q: _ArrayLike, v: _ArrayLike, *,
               fext: _ArrayLike | None = None) -> _Array:
        """τ (nv,), N·m, at time t (s) and state (q, v); fext (nj, 6): known external forces
        (joint frames, as rbd.rnea's) the torque compensates."""
    def diagnostics(self) -> dict[str, Any] | None:
        """stability_index, homogeneous_applied, acceleration_norm, rank, inner_rank, minors,
        manipulability, error, acceleration of the last torque() call."""
    def desired(self, t: float) -> tuple[_Array, _Array, _Array]:
        """Desired position (m), velocity, acceleration of the task's position rows at t."""
    @property
    def model(self) -> Model: ...
    @property
    def method(self) -> str: ...
    @property
    def minor_names(self) -> list[str]: ...
    @property
    def q0(self) -> _Array: ...
    @property
    def v0(self) -> _Array: ...
    @property
    def step(self) -> float:
        """The scenario's step, s."""
    @property
    def duration(self) -> float:
        """The scenario's simulated time, s."""

@final
class Report:
    """A self-contained HTML report of runs of one scenario (rbd-sim compare --report): summary,
    figures and a 3-D replay of every run, three.js inlined; _repr_html_ shows it in Jupyter."""

    def __new__(cls, runs: SimResult | Mapping[str, SimResult] | Sequence[SimResult], *,
                package_paths: Mapping[str, str | os.PathLike[str]] | None = None) -> Report: ...
    @property
    def html(self) -> str: ...
    @property
    def warnings(self) -> list[str]: ...
    def write(self, path: str | os.PathLike[str]) -> None: ...
    def _repr_html_(self) -> str: ...

@final
class SimResult:
    """A finished run: summary (rbd-sim run --json keys) and columns (the CSV's columns)."""

    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def columns(self) -> dict[str, npt.NDArray[Any]]: ...

@final
class Simulation:
    """A run of a scenario stepped from Python: step(), the state (t, q, v, tau), stop(),
    finish() -> SimResult (as rbd.simulate)."""

    def __new__(cls, scenario: _ScenarioLike, method: str | None = None,
                **overrides: Any) -> Simulation: ...
    def step(self, n: int = 1) -> bool: ...
    def stop(self, reason: str = "stopped from Python") -> None: ...
    def finish(self) -> SimResult: ...
    @property
    def t(self) -> float: ...
    @property
    def q(self) -> npt.NDArray[np.float64]: ...
    @property
    def v(self) -> npt.NDArray[np.float64]: ...
    @property
    def tau(self) -> npt.NDArray[np.float64]: ...
    @property
    def step_index(self) -> int: ...
    @property
    def steps(self) -> int: ...
    @property
    def finished(self) -> bool: ...

def simulate(scenario: _ScenarioLike, method: str | None = None, **overrides: Any) -> SimResult:
    """One method of a scenario, as rbd-sim run; overrides replace top-level scenario keys."""
def compare(scenario: _ScenarioLike, methods: Sequence[str] | None = None, *,
            threads: int | None = None, **overrides: Any) -> dict[str, SimResult]:
    """Every method (or `methods`), as rbd-sim compare, in parallel; keyed by method label."""
def sweep(spec: str | os.PathLike[str], out: str | os.PathLike[str], engine: str = "local",
          threads: int | None = None) -> dict[str, Any]:
    """A sweep spec run into `out` as rbd-sim sweep does, here or on Ray; returns summary.json."""
