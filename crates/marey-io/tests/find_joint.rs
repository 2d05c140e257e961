//! `Scene::find_joint` on robot.glb, whose joints `Foot.L`, `Head`, `Torso`, `Shoulder.L` (and
//! four more) share their names with the mesh nodes they move: a name picks the skin joint, `#N`
//! still picks any node, and `repeated_names` lists every shared name.

mod common;

use marey::f64::ik::Chain;
use marey_io::scene::FindJointError;

const ROBOT: &str = "other-gltf/raylib/robot.glb";

#[test]
fn robot_names_pick_the_skin_joint() {
    let Some(dir) = common::data_dir() else {
        return;
    };
    let scene = marey_io::load(dir.join(ROBOT)).unwrap();
    let sk = &scene.skeleton;
    let raw = |q: &str| sk.raw_index(scene.find_joint(q).unwrap());
    // Node indices as the file lists them: the joint first, the mesh node later.
    for (name, joint, mesh) in [
        ("Foot.L", 0, 45),
        ("Head", 1, 49),
        ("Shoulder.L", 16, 54),
        ("Torso", 31, 56),
    ] {
        assert_eq!(raw(name), joint, "{name}");
        assert_eq!(
            raw(&format!("#{mesh}")),
            mesh,
            "#{mesh} is still the mesh node"
        );
        assert!(scene.mesh_instances.iter().any(|m| m.node == mesh));
    }
    // The chain the issue could not build: Palm2.L descends from the joint Shoulder.L.
    let chain = Chain::new(
        sk,
        scene.find_joint("Shoulder.L").unwrap(),
        scene.find_joint("Palm2.L").unwrap(),
    );
    assert!(chain.is_ok(), "{chain:?}");

    let repeated = scene.repeated_names();
    assert_eq!(repeated.len(), 8, "{repeated:?}");
    assert!(repeated.contains(&("Foot.L".to_string(), vec![0, 45])));
    assert!(repeated.iter().all(|(_, nodes)| nodes.len() == 2));

    let e = scene.find_joint("#58").unwrap_err();
    assert!(
        matches!(e, FindJointError::OutOfRange { nodes: 58, .. }),
        "{e}"
    );
}

#[test]
fn a_name_no_skin_joint_has_is_ambiguous() {
    let Some(dir) = common::data_dir() else {
        return;
    };
    let mut scene = marey_io::load(dir.join(ROBOT)).unwrap();
    // Without its skin, robot.glb's shared names have no joint to prefer.
    scene.skins.clear();
    assert_eq!(
        scene.find_joint("Foot.L").unwrap_err().to_string(),
        "ambiguous name \"Foot.L\", candidates #0 and #45: give one as #N"
    );
}
