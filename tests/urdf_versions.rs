//! URDF 1.1's `<origin quat_xyzw>`: the model is the one the matching roll-pitch-yaw angles
//! give; both at once, or a bad quaternion, is refused. (Which versions load:
//! `tests/urdf_errors.rs`.)

use rbd_core::{Data, Model, UrdfErrorKind, crba, forward_kinematics, frame_placement};

/// A two-joint arm whose joint and inertial origins are turned by `orientation` (an attribute
/// text such as `rpy="0.1 0.2 0.3"`), in a document of the given version attribute.
fn arm(version: &str, joint_orientation: &str, inertial_orientation: &str) -> String {
    format!(
        r#"<robot name="arm" {version}>
  <link name="base"/>
  <link name="l1"><inertial><origin xyz="0.3 0 0.1" {inertial_orientation}/><mass value="2"/>
    <inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.05" iyz="0" izz="0.04"/></inertial></link>
  <link name="l2"><inertial><origin xyz="0.2 0.05 0"/><mass value="1"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.02"/></inertial></link>
  <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.4" {joint_orientation}/><axis xyz="0 0 1"/></joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.6 0 0"/><axis xyz="0 1 0"/></joint>
</robot>"#
    )
}

fn kind(text: &str) -> UrdfErrorKind {
    let e = Model::from_urdf_str(text).unwrap_err();
    let kinds: Vec<&UrdfErrorKind> = e.kinds().collect();
    assert_eq!(kinds.len(), 1, "{e}");
    *Model::from_urdf_str(text).unwrap_err().kind
}

/// The tip placement and M at one posture, to compare two models.
fn signature(model: &Model) -> (Vec<f64>, Vec<f64>) {
    let q = [0.7, -0.4];
    let mut data = Data::new(model);
    forward_kinematics(model, &mut data, &q);
    let tip = frame_placement(model, &data, model.frame_index("l2").unwrap());
    let pose: Vec<f64> = tip
        .translation
        .iter()
        .chain(tip.rotation.iter())
        .copied()
        .collect();
    let m = crba(model, &mut data, &q);
    (
        pose,
        (0..2)
            .flat_map(|i| (0..2).map(move |j| (i, j)))
            .map(|(i, j)| m[(i, j)])
            .collect(),
    )
}

fn assert_same(a: &Model, b: &Model) {
    let (pa, ma) = signature(a);
    let (pb, mb) = signature(b);
    for (x, y) in pa.iter().zip(&pb).chain(ma.iter().zip(&mb)) {
        assert!((x - y).abs() < 1e-12, "{pa:?} {ma:?} vs {pb:?} {mb:?}");
    }
}

#[test]
fn urdf_1_1_quaternions_give_the_model_of_the_same_rotation_in_rpy() {
    let (roll, pitch, yaw) = (0.3f64, -0.5f64, 1.2f64);
    let q = nalgebra::UnitQuaternion::from_euler_angles(roll, pitch, yaw);
    let quat = format!(r#"quat_xyzw="{} {} {} {}""#, q.i, q.j, q.k, q.w);
    let rpy = format!(r#"rpy="{roll} {pitch} {yaw}""#);
    let with_rpy = Model::from_urdf_str(&arm(r#"version="1.0""#, &rpy, &rpy)).unwrap();
    let with_quat = Model::from_urdf_str(&arm(r#"version="1.1""#, &quat, &quat)).unwrap();
    assert_same(&with_rpy, &with_quat);
    // a quaternion that is not of unit length is normalised, as urdfdom does
    let scaled = format!(
        r#"quat_xyzw="{} {} {} {}""#,
        2.0 * q.i,
        2.0 * q.j,
        2.0 * q.k,
        2.0 * q.w
    );
    let with_scaled = Model::from_urdf_str(&arm(r#"version="1.1""#, &scaled, "")).unwrap();
    let with_rpy_joint = Model::from_urdf_str(&arm("", &rpy, "")).unwrap();
    assert_same(&with_rpy_joint, &with_scaled);
    // in a URDF 1.0 file quat_xyzw is not an attribute of <origin>: skipped like any unknown one
    let ignored = Model::from_urdf_str(&arm("", &quat, "")).unwrap();
    let identity = Model::from_urdf_str(&arm("", "", "")).unwrap();
    assert_same(&identity, &ignored);
}

#[test]
fn an_origin_with_rpy_and_quat_xyzw_or_a_bad_quaternion_is_refused() {
    let both = r#"rpy="0 0 1" quat_xyzw="0 0 0 1""#;
    for (orientation, found) in [
        (both, "0 0 0 1"),
        (r#"quat_xyzw="0 0 0 0""#, "0 0 0 0"),
        (r#"quat_xyzw="0 0 1""#, "0 0 1"),
        (r#"quat_xyzw="0 0 0 1 0""#, "0 0 0 1 0"),
        (r#"quat_xyzw="nan 0 0 1""#, "nan 0 0 1"),
        (r#"quat_xyzw="0 0 x 1""#, "0 0 x 1"),
    ] {
        let text = arm(r#"version="1.1""#, orientation, "");
        match kind(&text) {
            UrdfErrorKind::InvalidValue {
                element, found: f, ..
            } => {
                assert_eq!(element, "joint 'j1' <origin quat_xyzw>", "{orientation}");
                assert_eq!(f, found);
            }
            other => panic!("{orientation}: {other:?}"),
        }
    }
}
