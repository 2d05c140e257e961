//! NumPy files written by hand (no dependency): `.npy` (format 1.0) and `.npz` (a ZIP archive of
//! `.npy` entries, stored uncompressed, as `numpy.savez` writes it).
//!
//! - [`npy`]: one array, given its dtype (`'<f8'`, `'<i8'`, `'<U12'`), shape and raw bytes in C
//!   order; [`f64s`], [`i64s`] and [`strings`] give those bytes.
//! - [`npz`]: named arrays in one archive (entries `NAME.npy`), readable by `numpy.load` without
//!   `allow_pickle` (strings are fixed-width UTF-32, dtype `<U`, not objects).

/// The bytes of an NPY 1.0 file: dtype `descr` (a NumPy type string such as `<f8`), `shape`, and
/// `data`, the elements' bytes in C order.
#[must_use]
pub fn npy(descr: &str, shape: &[usize], data: &[u8]) -> Vec<u8> {
    let dims: Vec<String> = shape.iter().map(usize::to_string).collect();
    let shape_text = if dims.len() == 1 {
        format!("({},)", dims[0])
    } else {
        format!("({})", dims.join(", "))
    };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_text}, }}");
    // magic (6) + version (2) + header length (2) + header, padded with spaces and ended with
    // '\n' to a multiple of 64 bytes.
    let total = (10 + header.len() + 1).div_ceil(64) * 64;
    while 10 + header.len() + 1 < total {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = Vec::with_capacity(total + data.len());
    bytes.extend_from_slice(b"\x93NUMPY\x01\x00");
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(data);
    bytes
}

/// `values` as the data of a `'<f8'` array.
#[must_use]
pub fn f64s(values: &[f64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// `values` as the data of a `'<i8'` array.
#[must_use]
pub fn i64s(values: &[i64]) -> Vec<u8> {
    values.iter().flat_map(|v| v.to_le_bytes()).collect()
}

/// `values` as a NumPy unicode array: its dtype (`'<UN'`, `N` the longest string in characters,
/// at least 1) and data (each string as UTF-32LE, zero-padded to `N` characters).
#[must_use]
pub fn strings(values: &[&str]) -> (String, Vec<u8>) {
    let width = values
        .iter()
        .map(|s| s.chars().count())
        .max()
        .unwrap_or(0)
        .max(1);
    let mut data = Vec::with_capacity(values.len() * width * 4);
    for s in values {
        let n = s.chars().count();
        for c in s.chars() {
            data.extend_from_slice(&u32::from(c).to_le_bytes());
        }
        data.resize(data.len() + (width - n) * 4, 0);
    }
    (format!("<U{width}"), data)
}

/// CRC-32 (IEEE 802.3, as ZIP uses it) of `bytes`.
fn crc32(bytes: &[u8]) -> u32 {
    let table: [u32; 256] = std::array::from_fn(|i| {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 == 1 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
        }
        c
    });
    !bytes.iter().fold(!0u32, |c, &b| {
        table[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8)
    })
}

/// The bytes of an `.npz` archive of `entries` (`(name, NPY bytes)`, stored as `name.npy`), or
/// `None` when it would pass ZIP's 4 GiB limits (ZIP64 is not written).
#[must_use]
pub fn npz(entries: &[(&str, Vec<u8>)]) -> Option<Vec<u8>> {
    // 1980-01-01 00:00, the earliest MS-DOS date: the archive does not depend on the clock.
    let (time, date): (u16, u16) = (0, (1 << 5) | 1);
    let mut out = Vec::new();
    let mut central = Vec::new();
    for (name, data) in entries {
        let name = format!("{name}.npy");
        let offset = u32::try_from(out.len()).ok()?;
        let size = u32::try_from(data.len()).ok()?;
        let crc = crc32(data);
        let common = |v: &mut Vec<u8>| {
            v.extend_from_slice(&20u16.to_le_bytes()); // version needed: 2.0
            v.extend_from_slice(&0u16.to_le_bytes()); // flags
            v.extend_from_slice(&0u16.to_le_bytes()); // method: stored
            v.extend_from_slice(&time.to_le_bytes());
            v.extend_from_slice(&date.to_le_bytes());
            v.extend_from_slice(&crc.to_le_bytes());
            v.extend_from_slice(&size.to_le_bytes()); // compressed
            v.extend_from_slice(&size.to_le_bytes()); // uncompressed
            v.extend_from_slice(&(name.len() as u16).to_le_bytes());
            v.extend_from_slice(&0u16.to_le_bytes()); // extra field length
        };
        out.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        common(&mut out);
        out.extend_from_slice(name.as_bytes());
        out.extend_from_slice(data);
        central.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        central.extend_from_slice(&20u16.to_le_bytes()); // version made by
        common(&mut central);
        central.extend_from_slice(&0u16.to_le_bytes()); // comment length
        central.extend_from_slice(&0u16.to_le_bytes()); // disk number
        central.extend_from_slice(&0u16.to_le_bytes()); // internal attributes
        central.extend_from_slice(&0u32.to_le_bytes()); // external attributes
        central.extend_from_slice(&offset.to_le_bytes());
        central.extend_from_slice(name.as_bytes());
    }
    let count = u16::try_from(entries.len()).ok()?;
    let cd_offset = u32::try_from(out.len()).ok()?;
    let cd_size = u32::try_from(central.len()).ok()?;
    out.extend_from_slice(&central);
    out.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // this disk
    out.extend_from_slice(&0u16.to_le_bytes()); // disk of the central directory
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(&count.to_le_bytes());
    out.extend_from_slice(&cd_size.to_le_bytes());
    out.extend_from_slice(&cd_offset.to_le_bytes());
    out.extend_from_slice(&0u16.to_le_bytes()); // comment length
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The check value of CRC-32/ISO-HDLC (the ZIP CRC): "123456789" gives 0xCBF43926.
    #[test]
    fn crc32_check_value() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
        assert_eq!(crc32(b""), 0);
    }

    #[test]
    fn strings_are_fixed_width_utf32() {
        let (descr, data) = strings(&["ab", "", "é"]);
        assert_eq!(descr, "<U2");
        assert_eq!(data.len(), 3 * 2 * 4);
        assert_eq!(&data[..8], &[b'a', 0, 0, 0, b'b', 0, 0, 0]);
        assert_eq!(&data[16..20], &0xE9u32.to_le_bytes());
        assert_eq!(strings(&[]).0, "<U1");
    }
}
