"""rbd: rigid-body dynamics for robot arms and acceleration-level redundancy resolution.

Pinocchio's names in snake case, rbd's conventions: SI units, joint-space vectors in
``model.joint_names`` order (depth-first over the URDF tree, children in file order), 6D
vectors and Jacobian rows ``[linear; angular]``. Positions q have ``model.nq`` entries;
velocities, accelerations and torques ``model.nv`` (they differ on a floating base, whose
q holds the base position and unit quaternion, 7 entries for its 6 velocities).

Every dynamics function takes one state (1-D arrays) or a batch (2-D C-contiguous float64
arrays, one state per row). A batch runs with the GIL released on ``threads`` worker threads
(default: one per core; ``threads=1`` runs on the calling thread) and can write into a
preallocated ``out=`` array. A float64 C-contiguous array is read in place; any other numpy
array is refused with a ``ValueError`` (never copied silently); a Python list is converted.

    >>> import numpy as np, rbd
    >>> model = rbd.Model.from_urdf("robots/panda_arm.urdf")
    >>> data = model.create_data()
    >>> tau = rbd.rnea(model, data, np.zeros(model.nq), np.zeros(model.nv), np.zeros(model.nv))

See docs/python.md for the API table against Pinocchio, batching, threading and the MuJoCo loop.
"""

from ._rbd import (
    __version__,
    ControlError,
    Controller,
    Data,
    DynamicsError,
    JointController,
    Model,
    ScenarioError,
    Report,
    SimResult,
    Simulation,
    UrdfError,
    aba,
    center_of_mass,
    center_of_mass_jacobian,
    center_of_mass_motion,
    centroidal_momentum,
    centroidal_momentum_matrix,
    centroidal_momentum_matrix_dot,
    compare,
    coriolis_matrix,
    crba,
    dynamic_parameters,
    frame_jacobian,
    frame_jdot_qdot,
    frame_placement,
    gravity_torque,
    joint_torque_regressor,
    kinetic_energy,
    minverse,
    rnea_derivatives,
    aba_derivatives,
    rollout,
    nonlinear_effects,
    potential_energy,
    rnea,
    simulate,
)
from ._sweep import sweep

__all__ = [
    "ControlError",
    "Controller",
    "Data",
    "DynamicsError",
    "JointController",
    "Model",
    "ScenarioError",
    "Report",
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
