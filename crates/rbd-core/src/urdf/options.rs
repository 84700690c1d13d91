//! What a URDF load may be asked (the sibling joint order, a floating base) and the limits the
//! reader holds every file to. Below the reader's passes, which all read them.

/// Links accepted in one URDF.
pub const MAX_LINKS: usize = 100_000;
/// Errors listed for one file; those past it are counted ([`UrdfError::omitted`](crate::UrdfError::omitted)).
pub const MAX_ERRORS: usize = 20;
/// Largest magnitude accepted for an `<origin xyz>` coordinate, m. The spatial algebra carries
/// terms of size m·d² for an offset d, so at d = 1e9 m the rounding of those terms swamps the
/// inertia of a metre-sized arm and M comes out wrong without any error; at 1e4 m (no machine
/// comes near it) the loss is about 1e-8 of such an arm's inertia.
pub const MAX_LENGTH: f64 = 1e4;
/// Largest magnitude accepted for a mass (kg) or an inertia component (kg·m²). Beyond it, M,
/// RNEA and ABA of a long chain can overflow to ∞ or NaN.
pub const MAX_MAGNITUDE: f64 = 1e9;
/// How far the length of an `<axis xyz>` may be off 1 and be normalised without a warning:
/// exporters write axes to 6 or 7 digits.
pub const AXIS_TOLERANCE: f64 = 1e-6;
/// The smallest link extent, m, that [`inertia_tolerance`](super::inertia_tolerance) scales with: a link whose joints
/// and centre of mass all sit at its origin still gets an absolute floor.
pub const MIN_LINK_SIZE: f64 = 1e-3;

/// The order of sibling joints (joints with the same parent link) in every joint-space vector.
/// Either way the order is depth-first, a joint before the joints below it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum JointOrder {
    /// Siblings in the order of the file.
    #[default]
    File,
    /// Siblings by joint name (byte-wise), as Pinocchio orders them (urdfdom keeps a link's
    /// child joints sorted by name): q, v and τ are then interchangeable with Pinocchio's.
    Pinocchio,
}

/// How [`Model::from_urdf_file_with`](crate::Model::from_urdf_file_with) and
/// [`Model::from_urdf_str_with`](crate::Model::from_urdf_str_with) build a model.
/// Options may be added; start from `LoadOptions::default()` and set what you need:
///
/// ```
/// use rbd_core::urdf::{JointOrder, LoadOptions};
/// let options = LoadOptions::default().with_joint_order(JointOrder::Pinocchio);
/// assert_eq!(options.joint_order, JointOrder::Pinocchio);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// The order of sibling joints; [`JointOrder::File`] by default.
    pub joint_order: JointOrder,
    /// Add a 6-DOF free-flyer joint named `root_joint` between the world and the root link
    /// (Pinocchio's `buildModelFromUrdf(path, JointModelFreeFlyer())`): q gains 7 leading
    /// coordinates (position, m, then a unit quaternion x, y, z, w) and v 6 (linear and
    /// angular velocity of the base in the base frame). `false` by default: the root link is
    /// fixed to the world (unless the URDF's root joint is `floating`).
    pub floating_base: bool,
}

impl LoadOptions {
    /// These options with the sibling joint order `order`.
    pub fn with_joint_order(mut self, order: JointOrder) -> Self {
        self.joint_order = order;
        self
    }

    /// These options with a floating base (`true`) or the root link fixed (`false`).
    pub fn with_floating_base(mut self, floating_base: bool) -> Self {
        self.floating_base = floating_base;
        self
    }
}
