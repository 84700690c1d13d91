//! The URDF's `<visual>` elements (`rbd_core::urdf::visuals_from_file`): against Pinocchio 4.1's
//! visual geometry model of `tests/fixtures/urdf/visuals.urdf` (tests/fixtures/visuals.json),
//! the placement identity on random trees with fixed joints, every shipped robot, and the
//! errors of malformed elements.

use nalgebra::Vector3;
use rbd_core::urdf::{visuals_from_file, visuals_from_str};
use rbd_core::{Data, Model, Pose, VisualGeometry, forward_kinematics, frame_placement};
use rbd_test_support::fixtures::{fixture_path, json_rows, json_vector, workspace_path};
use rbd_test_support::random_robot;

/// World placement of a shape: its body's world pose composed with its placement in the body.
fn world(data: &Data, body: usize, placement: &Pose) -> Pose {
    data.placements[body].compose(placement)
}

#[test]
fn shapes_placements_and_colours_match_pinocchio() {
    let urdf = fixture_path("urdf/visuals.urdf");
    let model = Model::from_urdf_file(&urdf).unwrap();
    let visuals = visuals_from_file(&urdf, &model).unwrap();
    let text = std::fs::read_to_string(fixture_path("visuals.json")).unwrap();
    let fixture: serde_json::Value = serde_json::from_str(&text).unwrap();
    let names: Vec<&str> = fixture["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap())
        .collect();
    assert_eq!(model.joint_names().collect::<Vec<_>>(), names);
    let geometries = fixture["geometries"].as_array().unwrap();
    // Pinocchio lists a link's shapes in file order and links in file order, as rbd does
    assert_eq!(visuals.len(), geometries.len());
    for (v, g) in visuals.iter().zip(geometries) {
        assert_eq!(v.link, g["link"].as_str().unwrap());
        let size = json_vector(&g["size"]);
        match (&v.geometry, g["kind"].as_str().unwrap()) {
            (VisualGeometry::Box { size: s }, "box") => assert_eq!(s.to_vec(), size),
            (VisualGeometry::Cylinder { radius, length }, "cylinder") => {
                assert_eq!(vec![*radius, *length], size)
            }
            (VisualGeometry::Sphere { radius }, "sphere") => assert_eq!(vec![*radius], size),
            (VisualGeometry::Mesh { filename, scale }, "mesh") => {
                let base = filename.rsplit('/').next().unwrap();
                assert_eq!(base, g["mesh_file"].as_str().unwrap());
                assert_eq!(scale.to_vec(), json_vector(&g["scale"]));
            }
            (ours, theirs) => panic!("{}: {ours:?} against Pinocchio's {theirs}", v.link),
        }
        // Pinocchio stores colours in single precision and gives a shape without one its grey
        let rgba = json_vector(&g["rgba"]);
        let ours = v.rgba.unwrap_or([0.9, 0.9, 0.9, 1.0]);
        for (a, b) in ours.iter().zip(&rgba) {
            assert!(
                (a - b).abs() < 1e-7,
                "{}: rgba {ours:?} vs {rgba:?}",
                v.link
            );
        }
    }
    let mut data = Data::new(&model);
    for sample in fixture["samples"].as_array().unwrap() {
        // every joint here has one coordinate in rbd (a continuous joint's angle)
        let q = json_vector(&sample["angles"]);
        forward_kinematics(&model, &mut data, &q);
        for (v, p) in visuals.iter().zip(sample["placements"].as_array().unwrap()) {
            let ours = world(&data, v.body, &v.placement);
            let r = json_rows(&p["rotation"]);
            let t = json_vector(&p["translation"]);
            for i in 0..3 {
                assert!(
                    (ours.translation[i] - t[i]).abs() < 1e-13,
                    "{} translation",
                    v.link
                );
                for j in 0..3 {
                    let d = (ours.rotation[(i, j)] - r[3 * i + j]).abs();
                    assert!(d < 1e-13, "{} rotation ({i}, {j}) off by {d:e}", v.link);
                }
            }
        }
    }
}

/// Random trees with fixed joints, a box on every link at a random origin: each shape's world
/// placement is its link frame's world placement composed with that origin, whichever body the
/// link was merged into.
#[test]
fn placements_are_link_frames_composed_with_origins_on_random_trees() {
    for seed in 0..20u64 {
        let links = random_robot::seeded_robot(seed, 2 + (seed as usize % 6), seed % 2 == 0);
        let mut urdf = random_robot::urdf(&links);
        let mut rng = rbd_test_support::Rng::new(1000 + seed);
        let mut origins = Vec::new();
        let mut k = 0;
        // a visual before every end of a link (and in the empty base link)
        urdf = urdf.replace("<link name=\"l0\"/>", "<link name=\"l0\"></link>");
        while let Some(at) = urdf[k..].find("</link>") {
            let (xyz, rpy) = (rng.vec3(-0.5, 0.5), rng.vec3(-3.0, 3.0));
            let visual = format!(
                "<visual><origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/><geometry><box size=\"0.1 \
                 0.2 0.3\"/></geometry></visual>",
                xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
            );
            urdf.insert_str(k + at, &visual);
            k += at + visual.len() + "</link>".len();
            origins.push(Pose::from_xyz_rpy(xyz, rpy));
        }
        let model = Model::from_urdf_str(&urdf).unwrap();
        let visuals = visuals_from_str(&urdf, &model).unwrap();
        assert_eq!(visuals.len(), links.len() + 1);
        let q = random_robot::valid_configuration(
            &model,
            (0..model.nq()).map(|_| rng.uniform(-2.0, 2.0)).collect(),
        );
        let mut data = Data::new(&model);
        forward_kinematics(&model, &mut data, &q);
        for (v, origin) in visuals.iter().zip(&origins) {
            let frame = model.frame_index(&v.link).unwrap();
            let expected = frame_placement(&model, &data, frame).compose(origin);
            let ours = world(&data, v.body, &v.placement);
            let dt = (ours.translation - expected.translation).norm();
            let dr = (ours.rotation - expected.rotation).norm();
            assert!(
                dt < 1e-12 && dr < 1e-12,
                "seed {seed} {}: {dt:e} {dr:e}",
                v.link
            );
            assert_eq!(v.body, model.frames()[frame].body);
        }
    }
}

/// Every URDF the project ships reads its visuals; the ones with `<visual>` give shapes.
#[test]
fn every_shipped_robot_reads_its_visuals() {
    for dir in ["robots", "tests/fixtures/urdf"] {
        for entry in std::fs::read_dir(workspace_path().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.extension().is_none_or(|e| e != "urdf") {
                continue;
            }
            let model = Model::from_urdf_file(&path).unwrap();
            let visuals = visuals_from_file(&path, &model)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            let text = std::fs::read_to_string(&path).unwrap();
            let written = roxmltree::Document::parse(&text)
                .unwrap()
                .descendants()
                .filter(|n| n.has_tag_name("visual"))
                .count();
            assert_eq!(visuals.len(), written, "{}", path.display());
        }
    }
}

#[test]
fn the_iiwa_has_grey_meshes_on_its_eight_links() {
    let path = workspace_path().join("robots/iiwa.urdf");
    let model = Model::from_urdf_file(&path).unwrap();
    let visuals = visuals_from_file(&path, &model).unwrap();
    assert_eq!(visuals.len(), 8);
    assert!(visuals.iter().all(|v| matches!(
        &v.geometry,
        VisualGeometry::Mesh { filename, .. } if filename.ends_with(".obj")
    )));
    // the iiwa's links sit at their joint frames (axes along z): identity placements
    assert!(
        visuals
            .iter()
            .all(|v| v.placement.translation == Vector3::zeros())
    );
}

fn error_of(visual: &str) -> String {
    let urdf = format!(
        "<robot name='r'><material name='red'><color rgba='1 0 0 1'/></material>\
         <link name='a'><inertial><mass value='1'/><inertia ixx='1' ixy='0' ixz='0' iyy='1' \
         iyz='0' izz='1'/></inertial>{visual}</link></robot>"
    );
    let model = Model::from_urdf_str(&urdf).unwrap();
    visuals_from_str(&urdf, &model).unwrap_err().to_string()
}

#[test]
fn malformed_visuals_are_refused_naming_link_and_element() {
    let cases = [
        ("<visual/>", "link 'a' <visual>", "<geometry>"),
        (
            "<visual><geometry/></visual>",
            "link 'a' <visual geometry>",
            "<box>",
        ),
        (
            "<visual><geometry><box size='1 2'/></geometry></visual>",
            "link 'a' <visual geometry box size>",
            "three numbers",
        ),
        (
            "<visual><geometry><box size='1 -2 3'/></geometry></visual>",
            "link 'a' <visual geometry box size>",
            "positive",
        ),
        (
            "<visual><geometry><cylinder radius='0.1'/></geometry></visual>",
            "link 'a' <visual geometry cylinder>",
            "'length'",
        ),
        (
            "<visual><geometry><sphere radius='nan'/></geometry></visual>",
            "link 'a' <visual geometry sphere radius>",
            "positive",
        ),
        (
            "<visual><geometry><mesh/></geometry></visual>",
            "link 'a' <visual geometry mesh>",
            "'filename'",
        ),
        (
            "<visual><geometry><sphere radius='1'/><box size='1 1 1'/></geometry></visual>",
            "link 'a' <visual geometry>",
            "one of",
        ),
        (
            "<visual><origin xyz='0 0 x'/><geometry><sphere radius='1'/></geometry></visual>",
            "link 'a' <visual origin xyz>",
            "three numbers",
        ),
        (
            "<visual><geometry><sphere radius='1'/></geometry><material name='m'><color \
             rgba='1 0 2 1'/></material></visual>",
            "link 'a' <visual material color rgba>",
            "[0, 1]",
        ),
        (
            "<visual><geometry><sphere radius='1'/></geometry></visual><visual><geometry>\
             <sphere radius='0'/></geometry></visual>",
            "link 'a' (visual 2 of 2) <visual geometry sphere radius>",
            "positive",
        ),
    ];
    for (visual, element, what) in cases {
        let message = error_of(visual);
        assert!(
            message.contains(element) && message.contains(what),
            "{visual}: {message}"
        );
    }
}

#[test]
fn materials_resolve_by_name_and_inline() {
    let urdf = "<robot name='r'><material name='red'><color rgba='1 0 0 1'/></material>\
        <link name='a'><visual><geometry><sphere radius='1'/></geometry><material name='red'/>\
        </visual><visual><geometry><sphere radius='1'/></geometry><material name='own'><color \
        rgba='0 1 0 0.5'/></material></visual><visual><geometry><sphere radius='1'/></geometry>\
        <material name='undefined'/></visual></link></robot>";
    let model = Model::from_urdf_str(urdf).unwrap();
    let visuals = visuals_from_str(urdf, &model).unwrap();
    let colours: Vec<_> = visuals.iter().map(|v| v.rgba).collect();
    assert_eq!(
        colours,
        [Some([1.0, 0.0, 0.0, 1.0]), Some([0.0, 1.0, 0.0, 0.5]), None]
    );
}
