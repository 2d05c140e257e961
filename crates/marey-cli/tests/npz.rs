//! `marey fk` outputs carry their joints (issue 10, item 7): `.npz` with `positions`, `names`,
//! `parents` and `times`, read back here by a small ZIP reader written for the test; `.npy` with
//! a `FILE.npy.json` beside it. Both agree with the `.json` output, joints in node order.

mod common;

use common::{data, ok, read_npy, tmpdir};
use serde_json::Value;

const FOX: &str = "khronos-sample-models/via-bevy/Fox.glb";

/// CRC-32 as ZIP defines it, bit by bit (independent of the table-driven one in the crate).
fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c ^= u32::from(b);
        for _ in 0..8 {
            c = if c & 1 == 1 {
                (c >> 1) ^ 0xEDB8_8320
            } else {
                c >> 1
            };
        }
    }
    !c
}

fn u16_at(b: &[u8], o: usize) -> usize {
    u16::from_le_bytes([b[o], b[o + 1]]) as usize
}

fn u32_at(b: &[u8], o: usize) -> usize {
    u32::from_le_bytes(b[o..o + 4].try_into().unwrap()) as usize
}

/// The entries of a ZIP archive of stored (uncompressed) files, from its central directory,
/// each checked against its local header and CRC.
fn unzip(b: &[u8]) -> Vec<(String, Vec<u8>)> {
    let end = b.len() - 22;
    assert_eq!(u32_at(b, end), 0x0605_4b50, "end of central directory");
    let (count, mut at) = (u16_at(b, end + 10), u32_at(b, end + 16));
    let mut out = Vec::new();
    for _ in 0..count {
        assert_eq!(u32_at(b, at), 0x0201_4b50, "central directory entry");
        assert_eq!(u16_at(b, at + 10), 0, "stored");
        let (crc, size) = (u32_at(b, at + 16), u32_at(b, at + 24));
        let (n, extra, comment) = (u16_at(b, at + 28), u16_at(b, at + 30), u16_at(b, at + 32));
        let local = u32_at(b, at + 42);
        let name = String::from_utf8(b[at + 46..at + 46 + n].to_vec()).unwrap();
        assert_eq!(u32_at(b, local), 0x0403_4b50, "local header");
        assert_eq!(&b[local + 30..local + 30 + n], name.as_bytes());
        let start = local + 30 + n + u16_at(b, local + 28);
        let data = b[start..start + size].to_vec();
        assert_eq!(crc32(&data) as usize, crc, "{name}: CRC");
        out.push((name, data));
        at += 46 + n + extra + comment;
    }
    out
}

/// An NPY header's dtype and shape, and its data.
fn npy_parts(b: &[u8]) -> (String, String, &[u8]) {
    assert_eq!(&b[..8], b"\x93NUMPY\x01\x00");
    let h = u16_at(b, 8);
    let header = std::str::from_utf8(&b[10..10 + h]).unwrap();
    let field = |key: &str, close: char| {
        let i = header.find(key).unwrap() + key.len();
        header[i..i + header[i..].find(close).unwrap() + 1].to_string()
    };
    (
        field("'descr': '", '\''),
        field("'shape': (", ')'),
        &b[10 + h..],
    )
}

#[test]
fn npz_and_npy_carry_joint_names_parents_and_times() {
    let Some(fox) = data(FOX) else { return };
    let f = fox.to_str().unwrap();
    let dir = tmpdir("fk-npz");
    let out = |name: &str| dir.join(name).to_str().unwrap().to_string();
    for name in ["walk.npz", "walk.npy", "walk.json"] {
        ok(&["fk", f, "--clip", "Walk", "--out", &out(name)]);
    }
    let j: Value = serde_json::from_slice(&std::fs::read(out("walk.json")).unwrap()).unwrap();
    let joints = j["joints"].as_array().unwrap();
    let names: Vec<&str> = joints.iter().map(|x| x["name"].as_str().unwrap()).collect();
    let parents: Vec<i64> = joints
        .iter()
        .map(|x| x["parent"].as_i64().unwrap())
        .collect();
    let times: Vec<f64> = j["times"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_f64().unwrap())
        .collect();
    // Node order: Fox's node 20 is the left foot, node 0 the root.
    assert_eq!(names.len(), 26);
    assert_eq!(names[20], "b_LeftFoot01_017");
    assert_eq!(parents[0], -1);
    let npy = std::fs::read(out("walk.npy")).unwrap();

    let entries = unzip(&std::fs::read(out("walk.npz")).unwrap());
    let listed: Vec<&str> = entries.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        listed,
        ["positions.npy", "names.npy", "parents.npy", "times.npy"]
    );
    let entry = |n: &str| &entries.iter().find(|(e, _)| e == n).unwrap().1;
    assert_eq!(entry("positions.npy"), &npy);

    let (descr, shape, body) = npy_parts(entry("names.npy"));
    let width: usize = descr
        .trim_start_matches("<U")
        .trim_end_matches('\'')
        .parse()
        .unwrap();
    assert_eq!(shape, "26,)");
    let read: Vec<String> = body
        .chunks_exact(4 * width)
        .map(|c| {
            c.chunks_exact(4)
                .map(|u| u32::from_le_bytes(u.try_into().unwrap()))
                .take_while(|&u| u != 0)
                .map(|u| char::from_u32(u).unwrap())
                .collect()
        })
        .collect();
    assert_eq!(read, names);

    let (descr, shape, body) = npy_parts(entry("parents.npy"));
    assert_eq!((descr.as_str(), shape.as_str()), ("<i8'", "26,)"));
    let read: Vec<i64> = body
        .chunks_exact(8)
        .map(|c| i64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(read, parents);

    let (descr, shape, body) = npy_parts(entry("times.npy"));
    assert_eq!(descr, "<f8'");
    assert_eq!(shape, format!("{},)", times.len()));
    let read: Vec<f64> = body
        .chunks_exact(8)
        .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
        .collect();
    // serde_json's float parser is within an ulp, not exact: the frames are i / 24 exactly.
    assert_eq!(read.len(), times.len());
    for (i, (r, t)) in read.iter().zip(&times).enumerate() {
        assert!((r - t).abs() <= 1e-15, "{r} vs {t}");
        if i + 1 < read.len() {
            assert_eq!(*r, i as f64 / 24.0);
        }
    }
    let positions = read_npy(&npy);
    assert_eq!(positions.shape, [times.len(), 26, 3]);

    // The .npy's sidecar names the same joints.
    let side: Value =
        serde_json::from_slice(&std::fs::read(out("walk.npy.json")).unwrap()).unwrap();
    assert_eq!(side["positions"], "walk.npy");
    assert_eq!(side["shape"], serde_json::json!([times.len(), 26, 3]));
    assert_eq!(side["names"], serde_json::json!(names));
    assert_eq!(side["parents"], serde_json::json!(parents));
    assert_eq!(side["times"].as_array().unwrap().len(), times.len());
    assert_eq!(side["clip"], "Walk");
    let _ = std::fs::remove_dir_all(&dir);
}
