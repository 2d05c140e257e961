//! A hand-made glTF file that exercises what the sample files do not: normalized integer
//! rotation outputs (I8 with its -128 clamp, U8, I16), sparse accessors (with and without a base
//! buffer view), a node given by `matrix`, no `scenes`, two skins, a base64 data URI and an
//! external buffer file with a percent-encoded name, and damaged variants of it.
mod common;

use marey::f64::anim::Transform;
use marey::f64::{Mat4, Quat, Vec3};
use serde_json::json;

struct Bin(Vec<u8>);
impl Bin {
    fn f32s(&mut self, v: &[f32]) -> (usize, usize) {
        let o = self.0.len();
        v.iter()
            .for_each(|x| self.0.extend_from_slice(&x.to_le_bytes()));
        (o, self.0.len() - o)
    }
    fn bytes(&mut self, v: &[u8]) -> (usize, usize) {
        let o = self.0.len();
        self.0.extend_from_slice(v);
        while self.0.len() & 3 != 0 {
            self.0.push(0);
        }
        (o, v.len())
    }
}

/// The document, and the bytes of its external buffer.
fn document() -> (serde_json::Value, Vec<u8>) {
    let mut b = Bin(Vec::new());
    let times = b.f32s(&[0.0, 1.0]);
    let i16s: Vec<u8> = [0i16, 0, 0, 32767, 0, 0, 23170, 23170]
        .iter()
        .flat_map(|x| x.to_le_bytes())
        .collect();
    let rot_i16 = b.bytes(&i16s);
    let rot_i8 = b.bytes(&[0, 0, 0x80, 0, 0, 0, 0, 127]); // (0, 0, -128, 0) then (0, 0, 0, 127)
    let rot_u8 = b.bytes(&[0, 0, 0, 255, 0, 255, 0, 0]);
    let base = b.f32s(&[0.0; 6]);
    let ibm = b.f32s(
        &Mat4::IDENTITY
            .to_cols_array()
            .repeat(2)
            .iter()
            .map(|&x| x as f32)
            .collect::<Vec<_>>(),
    );
    // The external buffer: sparse indices (u16) and values (VEC3 f32).
    let mut ext = Bin(Vec::new());
    let idx = ext.bytes(&1u16.to_le_bytes());
    let vals = ext.f32s(&[5.0, 6.0, 7.0]);
    let bv = |buffer: usize, (o, l): (usize, usize)| json!({"buffer": buffer, "byteOffset": o, "byteLength": l});
    let doc = json!({
        "asset": {"version": "2.0"},
        "nodes": [
            {"name": "m", "children": [1],
             "matrix": [0.0, 2.0, 0.0, 0.0,  -2.0, 0.0, 0.0, 0.0,  0.0, 0.0, 2.0, 0.0,  1.0, 2.0, 3.0, 1.0]},
            {"name": "child", "translation": [1.0, 0.0, 0.0]},
            {"name": "loose"},
            {"name": "zero-base"}
        ],
        "skins": [{"joints": [0, 1], "inverseBindMatrices": 8}, {"joints": [1]}],
        "buffers": [
            {"byteLength": b.0.len(), "uri": format!("data:application/octet-stream;base64,{}", common::b64(&b.0))},
            {"byteLength": ext.0.len(), "uri": "ext%20data.bin"}
        ],
        "bufferViews": [bv(0, times), bv(0, rot_i16), bv(0, rot_i8), bv(0, rot_u8), bv(0, base), bv(1, idx), bv(1, vals), bv(0, ibm)],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0]},
            {"bufferView": 1, "componentType": 5122, "normalized": true, "count": 2, "type": "VEC4"},
            {"bufferView": 2, "componentType": 5120, "normalized": true, "count": 2, "type": "VEC4"},
            {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 2, "type": "VEC4"},
            {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3",
             "sparse": {"count": 1, "indices": {"bufferView": 5, "componentType": 5123}, "values": {"bufferView": 6}}},
            {"componentType": 5126, "count": 2, "type": "VEC3",
             "sparse": {"count": 1, "indices": {"bufferView": 5, "componentType": 5123}, "values": {"bufferView": 6}}},
            {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0]},
            {"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0.0], "max": [1.0]},
            {"bufferView": 7, "componentType": 5126, "count": 2, "type": "MAT4"}
        ],
        "animations": [
            {"name": "ints", "samplers": [
                {"input": 0, "output": 1},
                {"input": 0, "output": 2, "interpolation": "STEP"},
                {"input": 0, "output": 3}
             ], "channels": [
                {"sampler": 0, "target": {"node": 1, "path": "rotation"}},
                {"sampler": 1, "target": {"node": 2, "path": "rotation"}},
                {"sampler": 2, "target": {"node": 3, "path": "rotation"}}
             ]},
            {"name": "sparse", "samplers": [{"input": 0, "output": 4}, {"input": 0, "output": 5}],
             "channels": [{"sampler": 0, "target": {"node": 2, "path": "translation"}},
                          {"sampler": 1, "target": {"node": 3, "path": "translation"}}]}
        ]
    });
    (doc, ext.0)
}

fn write(
    dir: &std::path::Path,
    name: &str,
    doc: &serde_json::Value,
    ext: &[u8],
) -> std::path::PathBuf {
    std::fs::write(dir.join("ext data.bin"), ext).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, serde_json::to_vec(doc).unwrap()).unwrap();
    p
}

fn pose(s: &marey_io::Scene, clip: &str, t: f64) -> Vec<Transform> {
    let c = s.clip(clip).unwrap();
    let mut out = vec![Transform::IDENTITY; s.skeleton.num_joints()];
    c.sample(t, s.skeleton.rest_pose(), &mut out).unwrap();
    out
}

#[test]
fn decodes_every_accessor_kind() {
    let dir = common::scratch("accessors");
    let (doc, ext) = document();
    let s = marey_io::load(write(&dir, "a.gltf", &doc, &ext)).unwrap_or_else(|e| panic!("{e}"));
    let sk = &s.skeleton;
    let j = |name: &str| sk.find(name).unwrap();
    // No scenes: one scene of every root, in node order.
    assert_eq!(s.scenes.len(), 1);
    assert_eq!(s.scenes[0].nodes, [0, 2, 3]);
    // The matrix node: translation (1, 2, 3), 90 degrees about z, scale 2.
    let m = sk.rest_pose()[j("m")];
    assert!((m.translation - Vec3::new(1.0, 2.0, 3.0)).length() < 1e-12);
    assert!((m.scale - Vec3::splat(2.0)).length() < 1e-12);
    assert!(
        m.rotation
            .dot(Quat::from_rotation_z(std::f64::consts::FRAC_PI_2))
            .abs()
            > 1.0 - 1e-12
    );
    // Normalized integers: I16 c / 32767, I8 max(c / 127, -1), U8 c / 255.
    let p0 = pose(&s, "ints", 0.0);
    assert_eq!(p0[j("child")].rotation, Quat::IDENTITY);
    assert_eq!(
        p0[j("loose")].rotation,
        Quat::from_xyzw(0.0, 0.0, -1.0, 0.0)
    );
    assert_eq!(p0[j("zero-base")].rotation, Quat::IDENTITY);
    let p1 = pose(&s, "ints", 1.0);
    let k = 23170.0 / 32767.0;
    let want = Quat::from_xyzw(0.0, 0.0, k, k).normalize();
    assert!((p1[j("child")].rotation - want).length() < 1e-15);
    assert!((p1[j("zero-base")].rotation - Quat::from_xyzw(0.0, 1.0, 0.0, 0.0)).length() < 1e-15);
    // Sparse: element 1 replaced by (5, 6, 7), over a zero buffer view and over no buffer view.
    for t in [0.0, 1.0] {
        let p = pose(&s, "sparse", t);
        let want = if t == 0.0 {
            Vec3::ZERO
        } else {
            Vec3::new(5.0, 6.0, 7.0)
        };
        assert_eq!(p[j("loose")].translation, want);
        assert_eq!(p[j("zero-base")].translation, want);
    }
    // Two skins; the second without inverse bind matrices (identities).
    assert_eq!(s.skins.len(), 2);
    assert_eq!(s.skins[0].joints(), [j("m"), j("child")]);
    assert_eq!(s.skins[1].inverse_bind_matrices(), [Mat4::IDENTITY]);
}

/// A change that breaks the document.
type Damage = Box<dyn Fn(&mut serde_json::Value)>;

#[test]
fn damaged_variants_fail_with_pointers() {
    let dir = common::scratch("accessors-bad");
    let (doc, ext) = document();
    let cases: Vec<(&str, Damage, &str)> = vec![
        (
            "count",
            Box::new(|d| d["accessors"][1]["count"] = json!(3)),
            "/accessors/1",
        ),
        (
            "offset",
            Box::new(|d| d["bufferViews"][2]["byteOffset"] = json!(100000)),
            "/bufferViews/2",
        ),
        (
            "sparse index",
            Box::new(|d| d["accessors"][4]["sparse"]["indices"]["byteOffset"] = json!(1000)),
            "/accessors/4/sparse/indices",
        ),
        (
            "input type",
            Box::new(|d| d["accessors"][0]["componentType"] = json!(5125)),
            "/animations/0/samplers/0/input",
        ),
        (
            "output type",
            Box::new(|d| d["accessors"][1]["type"] = json!("VEC3")),
            "/animations/0/samplers/0/output",
        ),
        (
            "not normalized",
            Box::new(|d| d["accessors"][1]["normalized"] = json!(false)),
            "/animations/0/samplers/0/output",
        ),
        (
            "base64",
            Box::new(|d| {
                d["buffers"][0]["uri"] = json!("data:application/octet-stream;base64,@@@@")
            }),
            "/buffers/0/uri",
        ),
        (
            "byteLength",
            Box::new(|d| d["buffers"][0]["byteLength"] = json!(100000)),
            "/buffers/0/byteLength",
        ),
        (
            "missing file",
            Box::new(|d| d["buffers"][1]["uri"] = json!("nope.bin")),
            "/buffers/1/uri",
        ),
        (
            "two parents",
            Box::new(|d| d["nodes"][2]["children"] = json!([1])),
            "/nodes",
        ),
        (
            "cycle",
            Box::new(|d| d["nodes"][1]["children"] = json!([0])),
            "/nodes",
        ),
        (
            "bad node",
            Box::new(|d| d["animations"][0]["channels"][0]["target"]["node"] = json!(99)),
            "/animations/0/channels/0/target/node",
        ),
        (
            "interp",
            Box::new(|d| d["animations"][0]["samplers"][0]["interpolation"] = json!("SMOOTH")),
            "/animations/0/samplers/0/interpolation",
        ),
        (
            "version",
            Box::new(|d| d["asset"]["version"] = json!("1.0")),
            "/asset/version",
        ),
    ];
    for (what, damage, pointer) in cases {
        let mut d = doc.clone();
        damage(&mut d);
        let p = write(&dir, &format!("{}.gltf", what.replace(' ', "_")), &d, &ext);
        let e = marey_io::load(&p)
            .err()
            .unwrap_or_else(|| panic!("{what}: loaded"));
        let msg = e.to_string();
        assert!(msg.contains(pointer), "{what}: {msg}");
        assert!(
            msg.contains(&*p.file_name().unwrap().to_string_lossy()),
            "{what}: {msg}"
        );
    }
    // Truncated and damaged bytes never panic.
    let text = serde_json::to_vec(&doc).unwrap();
    for n in (0..text.len()).step_by(7) {
        let _ = marey_io::load_gltf_bytes(&text[..n], dir.join("t.gltf"));
    }
    let glb = std::fs::read(
        common::data_dir()
            .map(|d| d.join("khronos-sample-models/via-raylib/BoxAnimated.glb"))
            .unwrap_or_default(),
    )
    .unwrap_or_default();
    for n in (0..glb.len()).step_by(97) {
        assert!(marey_io::load_gltf_bytes(&glb[..n], "t.glb").is_err() || n > glb.len() - 4);
    }
    let mut x: u64 = 7;
    for _ in 0..300 {
        let mut b = glb.clone();
        if b.is_empty() {
            break;
        }
        for _ in 0..4 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let i = (x as usize) % b.len();
            b[i] = (x >> 40) as u8;
        }
        let _ = marey_io::load_gltf_bytes(&b, "t.glb");
    }
}
