//! An independent glTF reader for the tests: the document's JSON and buffers, accessors decoded
//! straight from their bytes (strided or packed; sparse accessors are not decoded), the node
//! hierarchy's world matrices at rest from the JSON, and weights animation sampled by hand.
#![allow(dead_code)]

use std::path::Path;

use serde_json::Value;

/// A glTF document and its buffers.
pub struct Raw {
    /// The JSON.
    pub doc: Value,
    /// Every buffer's bytes.
    pub buffers: Vec<Vec<u8>>,
}

pub fn b64_decode(s: &str) -> Vec<u8> {
    let val = |c: u8| match c {
        b'A'..=b'Z' => c - b'A',
        b'a'..=b'z' => c - b'a' + 26,
        b'0'..=b'9' => c - b'0' + 52,
        b'+' => 62,
        _ => 63,
    };
    let bytes: Vec<u8> = s.bytes().filter(|&c| c != b'=').map(val).collect();
    let mut out = Vec::new();
    for c in bytes.chunks(4) {
        let n = c
            .iter()
            .enumerate()
            .fold(0u32, |n, (i, &v)| n | (u32::from(v) << (18 - 6 * i)));
        out.extend_from_slice(&n.to_be_bytes()[1..c.len()]);
    }
    out
}

pub fn raw(path: &Path) -> Raw {
    let b = std::fs::read(path).unwrap();
    let (doc, bin): (Value, Option<Vec<u8>>) = if b.starts_with(b"glTF") {
        let len = u32::from_le_bytes(b[12..16].try_into().unwrap()) as usize;
        let doc = serde_json::from_slice(&b[20..20 + len]).unwrap();
        let at = 20 + len;
        let blen = u32::from_le_bytes(b[at..at + 4].try_into().unwrap()) as usize;
        (doc, Some(b[at + 8..at + 8 + blen].to_vec()))
    } else {
        (serde_json::from_slice(&b).unwrap(), None)
    };
    let mut buffers = Vec::new();
    for buf in doc["buffers"].as_array().unwrap() {
        buffers.push(match buf["uri"].as_str() {
            None => bin.clone().unwrap(),
            Some(u) if u.starts_with("data:") => b64_decode(&u[u.find(',').unwrap() + 1..]),
            Some(u) => std::fs::read(path.parent().unwrap().join(u)).unwrap(),
        });
    }
    Raw { doc, buffers }
}

impl Raw {
    /// Accessor `i` as rows of its components (`None` for sparse accessors: not decoded here).
    pub fn accessor(&self, i: usize) -> Option<Vec<Vec<f64>>> {
        let a = &self.doc["accessors"][i];
        if a.get("sparse").is_some() {
            return None;
        }
        let n = match a["type"].as_str().unwrap() {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            "VEC4" => 4,
            "MAT4" => 16,
            t => panic!("type {t}"),
        };
        let ct = a["componentType"].as_u64().unwrap();
        let size = match ct {
            5120 | 5121 => 1,
            5122 | 5123 => 2,
            _ => 4,
        };
        let count = a["count"].as_u64().unwrap() as usize;
        let Some(view) = a["bufferView"].as_u64() else {
            return Some(vec![vec![0.0; n]; count]);
        };
        let v = &self.doc["bufferViews"][view as usize];
        let buf = &self.buffers[v["buffer"].as_u64().unwrap() as usize];
        let start = v["byteOffset"].as_u64().unwrap_or(0) as usize
            + a["byteOffset"].as_u64().unwrap_or(0) as usize;
        let stride = v["byteStride"].as_u64().map_or(n * size, |s| s as usize);
        let norm = a["normalized"].as_bool().unwrap_or(false);
        let one = |b: &[u8]| -> f64 {
            let x = match ct {
                5120 => f64::from(b[0] as i8),
                5121 => f64::from(b[0]),
                5122 => f64::from(i16::from_le_bytes([b[0], b[1]])),
                5123 => f64::from(u16::from_le_bytes([b[0], b[1]])),
                5125 => f64::from(u32::from_le_bytes(b[..4].try_into().unwrap())),
                _ => f64::from(f32::from_le_bytes(b[..4].try_into().unwrap())),
            };
            match (ct, norm) {
                (5120, true) => (x / 127.0).max(-1.0),
                (5121, true) => x / 255.0,
                (5122, true) => (x / 32767.0).max(-1.0),
                (5123, true) => x / 65535.0,
                _ => x,
            }
        };
        Some(
            (0..count)
                .map(|e| {
                    (0..n)
                        .map(|c| one(&buf[start + e * stride + c * size..]))
                        .collect()
                })
                .collect(),
        )
    }
}

impl Raw {
    /// A node's local matrix from its `matrix` or TRS, as the JSON gives it.
    pub fn local(&self, node: usize) -> marey::f64::Mat4 {
        use marey::f64::{Mat4, Quat, Vec3};
        let n = &self.doc["nodes"][node];
        // Node properties are float32 in glTF (and in the `gltf` crate's model).
        let nums = |k: &str| -> Option<Vec<f64>> {
            n[k].as_array().map(|a| {
                a.iter()
                    .map(|x| f64::from(x.as_f64().unwrap() as f32))
                    .collect()
            })
        };
        if let Some(m) = nums("matrix") {
            return Mat4::from_cols_slice(&m);
        }
        let t = nums("translation").map_or(Vec3::ZERO, |v| Vec3::from_slice(&v));
        let r = nums("rotation").map_or(Quat::IDENTITY, |v| Quat::from_slice(&v).normalize());
        let s = nums("scale").map_or(Vec3::ONE, |v| Vec3::from_slice(&v));
        Mat4::from_scale_rotation_translation(s, r, t)
    }

    /// A node's world matrix at rest: the product of its ancestors' local matrices.
    pub fn world_at_rest(&self, node: usize) -> marey::f64::Mat4 {
        let nodes = self.doc["nodes"].as_array().unwrap();
        let parent = |i: usize| {
            nodes.iter().position(|n| {
                n["children"]
                    .as_array()
                    .is_some_and(|c| c.iter().any(|c| c.as_u64() == Some(i as u64)))
            })
        };
        let mut m = self.local(node);
        let mut at = node;
        while let Some(p) = parent(at) {
            m = self.local(p) * m;
            at = p;
        }
        m
    }

    /// The morph weights of `node` at `t` in animation `anim`, sampled by hand from the
    /// sampler's accessors (STEP, LINEAR or CUBICSPLINE, clamped outside the keys); `None`
    /// when the animation does not animate them.
    pub fn weights_at(&self, anim: usize, node: usize, t: f64) -> Option<Vec<f64>> {
        let a = &self.doc["animations"][anim];
        let ch = a["channels"].as_array()?.iter().find(|c| {
            c["target"]["path"] == "weights" && c["target"]["node"].as_u64() == Some(node as u64)
        })?;
        let s = &a["samplers"][ch["sampler"].as_u64()? as usize];
        let times: Vec<f64> = self
            .accessor(s["input"].as_u64()? as usize)?
            .into_iter()
            .map(|r| r[0])
            .collect();
        let out: Vec<f64> = self
            .accessor(s["output"].as_u64()? as usize)?
            .into_iter()
            .map(|r| r[0])
            .collect();
        let interp = s["interpolation"].as_str().unwrap_or("LINEAR");
        let per = if interp == "CUBICSPLINE" { 3 } else { 1 };
        let k = out.len() / (times.len() * per);
        let value = |key: usize, part: usize, i: usize| out[(key * per + part) * k + i];
        let mid = if per == 3 { 1 } else { 0 };
        let last = times.len() - 1;
        if t <= times[0] {
            return Some((0..k).map(|i| value(0, mid, i)).collect());
        }
        if t >= times[last] {
            return Some((0..k).map(|i| value(last, mid, i)).collect());
        }
        let j = times.iter().rposition(|&x| x <= t).unwrap();
        let (t0, t1) = (times[j], times[j + 1]);
        let u = (t - t0) / (t1 - t0);
        Some(
            (0..k)
                .map(|i| match interp {
                    "STEP" => value(j, 0, i),
                    "CUBICSPLINE" => {
                        let dt = t1 - t0;
                        let (p0, m0) = (value(j, 1, i), value(j, 2, i) * dt);
                        let (p1, m1) = (value(j + 1, 1, i), value(j + 1, 0, i) * dt);
                        let (u2, u3) = (u * u, u * u * u);
                        (2.0 * u3 - 3.0 * u2 + 1.0) * p0
                            + (u3 - 2.0 * u2 + u) * m0
                            + (-2.0 * u3 + 3.0 * u2) * p1
                            + (u3 - u2) * m1
                    }
                    _ => value(j, 0, i) * (1.0 - u) + value(j + 1, 0, i) * u,
                })
                .collect(),
        )
    }
}
