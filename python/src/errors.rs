//! The exceptions of the package. Each carries the Rust error's message, which names the file,
//! link, joint, frame or key at fault.

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};

create_exception!(
    rbd,
    UrdfError,
    PyValueError,
    "A URDF that could not be turned into a Model; the message names the file and the element at fault."
);
create_exception!(
    rbd,
    DynamicsError,
    PyRuntimeError,
    "Forward dynamics is undefined at the state asked for (a joint whose bodies have no inertia along its motion)."
);
create_exception!(
    rbd,
    ScenarioError,
    PyValueError,
    "A scenario that cannot be loaded or set up; the message names the file and the key at fault."
);
create_exception!(
    rbd,
    ControlError,
    PyRuntimeError,
    "The controller could not evaluate the instant (task or redundancy resolution failed)."
);
