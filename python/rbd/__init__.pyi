"""Type stubs of the rbd package. Units SI; joint-space vectors in ``model.joint_names`` order;
6D rows ``[linear; angular]``. ``q`` has ``model.nq`` entries, ``v``, ``a``, ``tau`` ``model.nv``.
Every function takes one state (1-D) or a batch (2-D, one state per row; C-contiguous float64)."""

import os
from typing import Any, Literal, Mapping, Sequence

import numpy as np
import numpy.typing as npt

__version__: str

Array = npt.NDArray[np.float64]
ArrayLike = Array | Sequence[float] | Sequence[Sequence[float]]
Frame = str | int
Reference = Literal["local_world_aligned", "world", "local"]
JointOrder = Literal["file", "pinocchio"]
ScenarioLike = str | os.PathLike[str] | Mapping[str, Any]

class UrdfError(ValueError):
    """A URDF that could not be loaded; the message names the file and the element at fault."""

class DynamicsError(RuntimeError):
    """Forward dynamics undefined at the state (a joint whose bodies have no inertia along its motion)."""

class ScenarioError(ValueError):
    """A scenario that cannot be loaded or set up; the message names the file and the key."""

class ControlError(RuntimeError):
    """The controller could not evaluate the instant."""

class Model:
    """Immutable robot model loaded from URDF. Picklable (the URDF text and gravity travel)."""

    @staticmethod
    def from_urdf(path: str | os.PathLike[str], joint_order: JointOrder = "file") -> Model:
        """Loads a URDF file; raises UrdfError naming the file and element at fault.
        joint_order: "file" (siblings in file order) or "pinocchio" (siblings by name)."""
    @staticmethod
    def from_urdf_string(text: str, joint_order: JointOrder = "file") -> Model:
        """Loads a URDF from its text; raises UrdfError."""
    def with_gravity(self, g: Sequence[float]) -> Model:
        """A copy with gravity g (world coordinates, m/s²)."""
    def create_data(self) -> Data:
        """Work buffers sized for this model."""
    @property
    def name(self) -> str: ...
    @property
    def joint_order(self) -> JointOrder:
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
    def gravity(self) -> Array:
        """Gravity, world coordinates, m/s², shape (3,)."""
    @property
    def total_mass(self) -> float:
        """Mass of the moving bodies, kg."""
    @property
    def position_limits(self) -> tuple[Array, Array]:
        """(lower, upper), each (nq,), rad or m; ±inf where unlimited."""
    @property
    def warnings(self) -> list[str]: ...

class Data:
    """Work buffers of one model (and of each batch worker). One thread at a time."""

    def __init__(self, model: Model) -> None: ...

def rnea(model: Model, data: Data, q: ArrayLike, v: ArrayLike, a: ArrayLike, *,
         threads: int | None = None, out: Array | None = None) -> Array:
    """Inverse dynamics τ = M(q) a + C(q, v) v + g(q), N·m: (nv,) or (B, nv)."""
def nonlinear_effects(model: Model, data: Data, q: ArrayLike, v: ArrayLike, *,
                      threads: int | None = None, out: Array | None = None) -> Array:
    """N = C(q, v) v + g(q), N·m: (nv,) or (B, nv)."""
def gravity_torque(model: Model, data: Data, q: ArrayLike, *,
                   threads: int | None = None, out: Array | None = None) -> Array:
    """g(q), N·m: (nv,) or (B, nv)."""
def crba(model: Model, data: Data, q: ArrayLike, *,
         threads: int | None = None, out: Array | None = None) -> Array:
    """Joint-space inertia M(q), full and symmetric, kg·m²: (nv, nv) or (B, nv, nv)."""
def aba(model: Model, data: Data, q: ArrayLike, v: ArrayLike, tau: ArrayLike, *,
        threads: int | None = None, out: Array | None = None) -> Array:
    """Forward dynamics a = M⁻¹(τ − N), rad/s²: (nv,) or (B, nv). Raises DynamicsError."""
def coriolis_matrix(model: Model, data: Data, q: ArrayLike, v: ArrayLike, *,
                    threads: int | None = None, out: Array | None = None) -> Array:
    """C(q, v) with C v + g = N, Ṁ − 2C skew: (nv, nv) or (B, nv, nv)."""
def kinetic_energy(model: Model, data: Data, q: ArrayLike, v: ArrayLike, *,
                   threads: int | None = None, out: Array | None = None) -> float | Array:
    """½ vᵀ M v, J: a float for one state, (B,) for a batch (or `out`)."""
def potential_energy(model: Model, data: Data, q: ArrayLike, *,
                     threads: int | None = None, out: Array | None = None) -> float | Array:
    """−Σ mᵢ g·cᵢ, J (world origin as reference): a float, or (B,)."""
def frame_placement(model: Model, data: Data, q: ArrayLike, frame: Frame, *,
                    threads: int | None = None) -> tuple[Array, Array]:
    """(translation (3,) m, rotation (3, 3) frame→world); batch (B, 3), (B, 3, 3)."""
def frame_jacobian(model: Model, data: Data, q: ArrayLike, frame: Frame,
                   reference: Reference = "local_world_aligned", *,
                   threads: int | None = None, out: Array | None = None) -> Array:
    """6 × nv frame Jacobian, rows [linear; angular]: (6, nv) or (B, 6, nv)."""
def frame_jdot_qdot(model: Model, data: Data, q: ArrayLike, v: ArrayLike, frame: Frame,
                    reference: Reference = "local_world_aligned", *,
                    threads: int | None = None, out: Array | None = None) -> Array:
    """J̇ v of a frame, [linear m/s²; angular rad/s²], gravity excluded: (6,) or (B, 6)."""

class Controller:
    """Resolved-acceleration controller (rbd-sim's) for any simulator's step loop."""

    def __init__(self, model: Model, frame: str, task: str | Sequence[str],
                 strategy: str | Mapping[str, Any], kp: float | Sequence[float],
                 kv: float | Sequence[float], trajectory: Mapping[str, Any],
                 q0: ArrayLike | None = None) -> None: ...
    @staticmethod
    def from_scenario(path: str | os.PathLike[str] | Mapping[str, Any],
                      method: str | Mapping[str, Any] | None = None) -> Controller: ...
    def torque(self, t: float, q: ArrayLike, v: ArrayLike) -> Array:
        """τ (nv,), N·m, at time t (s) and state (q, v)."""
    def diagnostics(self) -> dict[str, Any] | None:
        """stability_index, homogeneous_applied, acceleration_norm, rank, inner_rank, minors,
        manipulability, error, acceleration of the last torque() call."""
    def desired(self, t: float) -> tuple[Array, Array, Array]:
        """Desired position (m), velocity, acceleration of the task's position rows at t."""
    @property
    def model(self) -> Model: ...
    @property
    def method(self) -> str: ...
    @property
    def minor_names(self) -> list[str]: ...
    @property
    def q0(self) -> Array: ...
    @property
    def v0(self) -> Array: ...
    @property
    def step(self) -> float:
        """The scenario's step, s."""
    @property
    def duration(self) -> float:
        """The scenario's simulated time, s."""

class SimResult:
    """A finished run: summary (rbd-sim run --json keys) and columns (the CSV's columns)."""

    @property
    def summary(self) -> dict[str, Any]: ...
    @property
    def columns(self) -> dict[str, npt.NDArray[Any]]: ...

def simulate(scenario: ScenarioLike, method: str | None = None, **overrides: Any) -> SimResult:
    """One method of a scenario, as rbd-sim run; overrides replace top-level scenario keys."""
def compare(scenario: ScenarioLike, methods: Sequence[str] | None = None, *,
            threads: int | None = None, **overrides: Any) -> dict[str, SimResult]:
    """Every method (or `methods`), as rbd-sim compare, in parallel; keyed by method label."""
