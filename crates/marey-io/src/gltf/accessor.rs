//! Buffers (GLB chunk, data URIs, external files, loaded on first use) and accessors (every
//! component type, normalized integers, byte strides, matrix column padding, sparse), decoded to
//! `f64` with every offset checked.

use std::path::Path;

use gltf::json;
use json::accessor::{ComponentType, Type};
use json::validation::Checked;

use crate::error::{Error, Result};

/// The buffers of a document, loaded on first use (a buffer nobody reads, e.g. one that only
/// holds images, is never opened).
pub(crate) struct Buffers<'a> {
    path: &'a Path,
    root: &'a json::Root,
    glb_bin: Option<&'a [u8]>,
    loaded: Vec<Option<Vec<u8>>>,
}

impl<'a> Buffers<'a> {
    pub(crate) fn new(path: &'a Path, root: &'a json::Root, glb_bin: Option<&'a [u8]>) -> Self {
        Buffers {
            path,
            root,
            glb_bin,
            loaded: vec![None; root.buffers.len()],
        }
    }

    fn load(&mut self, i: usize) -> Result<&[u8]> {
        let ptr = format!("/buffers/{i}");
        let Some(buf) = self.root.buffers.get(i) else {
            return Err(Error::gltf(self.path, ptr, "no such buffer"));
        };
        if self.loaded[i].is_none() {
            let data = buffer_bytes(
                self.path,
                i,
                buf.uri.as_deref(),
                buf.byte_length.0,
                self.glb_bin,
            )?;
            self.loaded[i] = Some(data);
        }
        Ok(self.loaded[i].as_deref().unwrap_or(&[]))
    }

    /// The bytes of buffer view `view`, checked against its buffer.
    fn view(&mut self, view: usize, ptr: &str) -> Result<(&[u8], Option<usize>)> {
        let path = self.path;
        let Some(v) = self.root.buffer_views.get(view) else {
            return Err(Error::gltf(
                path,
                ptr,
                format!("buffer view {view} does not exist"),
            ));
        };
        let start = v.byte_offset.map_or(0, |o| o.0);
        let len = v.byte_length.0;
        let stride = v.byte_stride.map(|s| s.0);
        let data = self.load(v.buffer.value())?;
        let end = start
            .checked_add(len)
            .filter(|&e| e <= data.len() as u64)
            .ok_or_else(|| {
                Error::gltf(
                    path,
                    format!("/bufferViews/{view}"),
                    format!(
                        "byteOffset {start} + byteLength {len} exceeds its buffer's {} bytes",
                        data.len()
                    ),
                )
            })?;
        Ok((&data[start as usize..end as usize], stride))
    }
}

/// A decoded accessor: `count` elements of its type's component count each, flat.
pub(crate) struct Data {
    pub(crate) values: Vec<f64>,
}

/// The number of components of an accessor type.
pub(crate) fn components(t: Type) -> usize {
    match t {
        Type::Scalar => 1,
        Type::Vec2 => 2,
        Type::Vec3 => 3,
        Type::Vec4 | Type::Mat2 => 4,
        Type::Mat3 => 9,
        Type::Mat4 => 16,
    }
}

pub(crate) fn type_name(t: Type) -> &'static str {
    match t {
        Type::Scalar => "SCALAR",
        Type::Vec2 => "VEC2",
        Type::Vec3 => "VEC3",
        Type::Vec4 => "VEC4",
        Type::Mat2 => "MAT2",
        Type::Mat3 => "MAT3",
        Type::Mat4 => "MAT4",
    }
}

fn size(c: ComponentType) -> usize {
    match c {
        ComponentType::I8 | ComponentType::U8 => 1,
        ComponentType::I16 | ComponentType::U16 => 2,
        ComponentType::U32 | ComponentType::F32 => 4,
    }
}

/// One component at `b` (little-endian), normalized integers per glTF 2.0 §3.11:
/// `f = max(c / 127, -1)`, `c / 255`, `max(c / 32767, -1)`, `c / 65535`.
#[inline]
fn component(c: ComponentType, normalized: bool, b: &[u8]) -> f64 {
    match (c, normalized) {
        (ComponentType::F32, _) => f64::from(f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (ComponentType::U32, _) => f64::from(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
        (ComponentType::I8, false) => f64::from(b[0] as i8),
        (ComponentType::U8, false) => f64::from(b[0]),
        (ComponentType::I16, false) => f64::from(i16::from_le_bytes([b[0], b[1]])),
        (ComponentType::U16, false) => f64::from(u16::from_le_bytes([b[0], b[1]])),
        (ComponentType::I8, true) => (f64::from(b[0] as i8) / 127.0).max(-1.0),
        (ComponentType::U8, true) => f64::from(b[0]) / 255.0,
        (ComponentType::I16, true) => {
            (f64::from(i16::from_le_bytes([b[0], b[1]])) / 32767.0).max(-1.0)
        }
        (ComponentType::U16, true) => f64::from(u16::from_le_bytes([b[0], b[1]])) / 65535.0,
    }
}

/// Byte position of component `k` within an element, with matrix columns starting on 4-byte
/// boundaries (MAT2 of 1-byte, MAT3 of 1- and 2-byte components are padded).
fn layout(t: Type, c: ComponentType) -> (Vec<usize>, usize) {
    let s = size(c);
    let (cols, rows) = match t {
        Type::Mat2 => (2, 2),
        Type::Mat3 => (3, 3),
        Type::Mat4 => (4, 4),
        other => (1, components(other)),
    };
    let col_bytes = if cols > 1 {
        (rows * s).div_ceil(4) * 4
    } else {
        rows * s
    };
    let mut pos = Vec::with_capacity(cols * rows);
    for col in 0..cols {
        for row in 0..rows {
            pos.push(col * col_bytes + row * s);
        }
    }
    (pos, cols * col_bytes)
}

/// Decodes accessor `index`; `ptr` names the JSON field that refers to it (for messages).
pub(crate) fn read(
    buffers: &mut Buffers<'_>,
    index: usize,
    ptr: &str,
) -> Result<(Data, Type, ComponentType)> {
    let path = buffers.path;
    let root = buffers.root;
    let aptr = format!("/accessors/{index}");
    let Some(acc) = root.accessors.get(index) else {
        return Err(Error::gltf(
            path,
            ptr,
            format!("accessor {index} does not exist"),
        ));
    };
    let Checked::Valid(t) = acc.type_ else {
        return Err(Error::gltf(path, aptr + "/type", "invalid accessor type"));
    };
    let Checked::Valid(ct) = acc.component_type else {
        return Err(Error::gltf(
            path,
            aptr + "/componentType",
            "invalid component type",
        ));
    };
    let ct = ct.0;
    let n = components(t);
    let count = usize::try_from(acc.count.0).unwrap_or(usize::MAX);
    let (pos, elem) = layout(t, ct);
    let s = size(ct);
    let mut values = Vec::new();
    if let Some(view) = acc.buffer_view {
        let (bytes, stride) = buffers.view(view.value(), &format!("{aptr}/bufferView"))?;
        let stride = stride.unwrap_or(elem);
        if stride < elem && count > 1 {
            return Err(Error::gltf(
                path,
                format!("/bufferViews/{}/byteStride", view.value()),
                format!("byteStride {stride} is smaller than the element size {elem}"),
            ));
        }
        let offset = acc.byte_offset.map_or(0, |o| o.0) as usize;
        let needed = if count == 0 {
            Some(0)
        } else {
            (count - 1)
                .checked_mul(stride)
                .and_then(|x| x.checked_add(elem))
                .and_then(|x| x.checked_add(offset))
        };
        if needed.is_none_or(|x| x > bytes.len()) {
            return Err(Error::gltf(
                path,
                aptr,
                format!(
                    "{count} elements of {elem} bytes with stride {stride} from byteOffset {offset} \
                     do not fit in buffer view {} ({} bytes)",
                    view.value(),
                    bytes.len()
                ),
            ));
        }
        values.reserve(count * n);
        for e in 0..count {
            let base = offset + e * stride;
            for &p in &pos {
                values.push(component(
                    ct,
                    acc.normalized,
                    &bytes[base + p..base + p + s],
                ));
            }
        }
    } else {
        if count.checked_mul(n).is_none_or(|x| x > 1 << 28) {
            return Err(Error::gltf(
                path,
                aptr + "/count",
                format!("count {count} is too large"),
            ));
        }
        values = vec![0.0; count * n];
    }
    if let Some(sparse) = &acc.sparse {
        let sptr = format!("{aptr}/sparse");
        let sc = usize::try_from(sparse.count.0).unwrap_or(usize::MAX);
        if sc > count {
            return Err(Error::gltf(
                path,
                format!("{sptr}/count"),
                format!("{sc} sparse values for an accessor of {count} elements"),
            ));
        }
        let Checked::Valid(ict) = sparse.indices.component_type else {
            return Err(Error::gltf(
                path,
                format!("{sptr}/indices/componentType"),
                "invalid",
            ));
        };
        let is = size(ict.0);
        let ioff = sparse.indices.byte_offset.0 as usize;
        let (ib, _) = buffers.view(
            sparse.indices.buffer_view.value(),
            &format!("{sptr}/indices"),
        )?;
        if ioff.checked_add(sc * is).is_none_or(|x| x > ib.len()) {
            return Err(Error::gltf(
                path,
                format!("{sptr}/indices"),
                "sparse indices exceed their buffer view",
            ));
        }
        let idx: Vec<usize> = (0..sc)
            .map(|k| {
                let b = &ib[ioff + k * is..];
                match ict.0 {
                    ComponentType::U8 => usize::from(b[0]),
                    ComponentType::U16 => usize::from(u16::from_le_bytes([b[0], b[1]])),
                    _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as usize,
                }
            })
            .collect();
        for (k, &i) in idx.iter().enumerate() {
            if i >= count || (k > 0 && i <= idx[k - 1]) {
                return Err(Error::gltf(
                    path,
                    format!("{sptr}/indices"),
                    format!("sparse index {k} is {i}: expected strictly increasing indices below {count}"),
                ));
            }
        }
        let voff = sparse.values.byte_offset.0 as usize;
        let (vb, _) = buffers.view(sparse.values.buffer_view.value(), &format!("{sptr}/values"))?;
        if voff.checked_add(sc * elem).is_none_or(|x| x > vb.len()) {
            return Err(Error::gltf(
                path,
                format!("{sptr}/values"),
                "sparse values exceed their buffer view",
            ));
        }
        for (k, &i) in idx.iter().enumerate() {
            let base = voff + k * elem;
            for (c, &p) in pos.iter().enumerate() {
                values[i * n + c] = component(ct, acc.normalized, &vb[base + p..base + p + s]);
            }
        }
    }
    Ok((Data { values }, t, ct))
}

/// The bytes of buffer `i` (at least `byte_length` of them): the GLB's BIN chunk for a first
/// buffer without `uri`, a data URI decoded, or a file beside `path` (the document).
pub(crate) fn buffer_bytes(
    path: &Path,
    i: usize,
    uri: Option<&str>,
    byte_length: u64,
    glb_bin: Option<&[u8]>,
) -> Result<Vec<u8>> {
    let ptr = format!("/buffers/{i}");
    let data = match uri {
        None => match (i, glb_bin) {
            (0, Some(bin)) => bin.to_vec(),
            _ => {
                return Err(Error::gltf(
                    path,
                    ptr,
                    "buffer without `uri` (only the first buffer of a .glb may omit it)",
                ))
            }
        },
        Some(uri) if uri.starts_with("data:") => {
            let Some(comma) = uri.find(',') else {
                return Err(Error::gltf(path, ptr + "/uri", "data URI without a comma"));
            };
            let (head, body) = (&uri[5..comma], &uri[comma + 1..]);
            if head.ends_with(";base64") {
                crate::base64::decode(body.as_bytes()).map_err(|k| {
                    Error::gltf(
                        path,
                        format!("{ptr}/uri"),
                        format!("invalid base64 at character {} of the data", k + 1),
                    )
                })?
            } else {
                crate::base64::percent_decode(body).into_bytes()
            }
        }
        Some(uri) => {
            let rel = crate::base64::percent_decode(uri);
            let file = path.parent().unwrap_or(Path::new(".")).join(&rel);
            std::fs::read(&file).map_err(|e| {
                Error::gltf(
                    path,
                    format!("{ptr}/uri"),
                    format!("cannot read buffer file {}: {e}", file.display()),
                )
            })?
        }
    };
    let need = byte_length;
    if (data.len() as u64) < need {
        return Err(Error::gltf(
            path,
            format!("{ptr}/byteLength"),
            format!("byteLength is {need} but the data has {} bytes", data.len()),
        ));
    }

    Ok(data)
}
