//! A minimal writer of NumPy `.npz` files (a zip of `.npy` arrays, stored uncompressed), so
//! the training side reads the data with `numpy.load` and nothing else.

use std::io::Write;

/// One array: a name, a NumPy dtype string, a shape and its little-endian bytes.
pub struct Array {
    pub name: String,
    pub descr: String,
    pub shape: Vec<usize>,
    pub data: Vec<u8>,
}

impl Array {
    pub fn f64(name: &str, shape: &[usize], values: &[f64]) -> Array {
        assert_eq!(shape.iter().product::<usize>(), values.len());
        Array { name: name.into(), descr: "<f8".into(), shape: shape.to_vec(), data: values.iter().flat_map(|v| v.to_le_bytes()).collect() }
    }
    pub fn bool(name: &str, values: &[bool]) -> Array {
        Array { name: name.into(), descr: "|b1".into(), shape: vec![values.len()], data: values.iter().map(|&b| b as u8).collect() }
    }
    /// A 0-d unicode string array (NumPy stores it as UTF-32).
    pub fn string(name: &str, text: &str) -> Array {
        let chars: Vec<char> = text.chars().collect();
        Array { name: name.into(), descr: format!("<U{}", chars.len().max(1)), shape: vec![], data: if chars.is_empty() { vec![0; 4] } else { chars.iter().flat_map(|c| (*c as u32).to_le_bytes()).collect() } }
    }

    fn npy(&self) -> Vec<u8> {
        let shape = match self.shape.len() {
            0 => "()".to_string(),
            1 => format!("({},)", self.shape[0]),
            _ => format!("({})", self.shape.iter().map(|s| s.to_string()).collect::<Vec<_>>().join(", ")),
        };
        let mut header = format!("{{'descr': '{}', 'fortran_order': False, 'shape': {}, }}", self.descr, shape);
        // Pad so that magic (6) + version (2) + length (2) + header ends on a 64-byte boundary.
        let total = 10 + header.len() + 1;
        header.push_str(&" ".repeat((64 - total % 64) % 64));
        header.push('\n');
        let mut out = Vec::with_capacity(10 + header.len() + self.data.len());
        out.extend_from_slice(b"\x93NUMPY\x01\x00");
        out.extend_from_slice(&(header.len() as u16).to_le_bytes());
        out.extend_from_slice(header.as_bytes());
        out.extend_from_slice(&self.data);
        out
    }
}

fn crc32(data: &[u8]) -> u32 {
    let mut table = [0u32; 256];
    for (i, t) in table.iter_mut().enumerate() {
        let mut c = i as u32;
        for _ in 0..8 {
            c = if c & 1 != 0 { 0xEDB8_8320 ^ (c >> 1) } else { c >> 1 };
        }
        *t = c;
    }
    let mut crc = 0xFFFF_FFFFu32;
    for &b in data {
        crc = table[((crc ^ b as u32) & 0xFF) as usize] ^ (crc >> 8);
    }
    crc ^ 0xFFFF_FFFF
}

/// Writes the arrays as an uncompressed zip (each `<name>.npy`). Files over 4 GiB are refused.
pub fn write(mut w: impl Write, arrays: &[Array]) -> std::io::Result<()> {
    let too_big = || std::io::Error::new(std::io::ErrorKind::InvalidInput, "npz member over 4 GiB");
    let mut central = Vec::new();
    let mut offset: u64 = 0;
    for a in arrays {
        let body = a.npy();
        let name = format!("{}.npy", a.name);
        let size = u32::try_from(body.len()).map_err(|_| too_big())?;
        let crc = crc32(&body);
        let mut local = Vec::new();
        local.extend_from_slice(&0x0403_4b50u32.to_le_bytes());
        local.extend_from_slice(&20u16.to_le_bytes()); // version needed
        local.extend_from_slice(&0u16.to_le_bytes()); // flags
        local.extend_from_slice(&0u16.to_le_bytes()); // stored
        local.extend_from_slice(&0u16.to_le_bytes()); // time
        local.extend_from_slice(&0x21u16.to_le_bytes()); // date 1980-01-01
        local.extend_from_slice(&crc.to_le_bytes());
        local.extend_from_slice(&size.to_le_bytes());
        local.extend_from_slice(&size.to_le_bytes());
        local.extend_from_slice(&(name.len() as u16).to_le_bytes());
        local.extend_from_slice(&0u16.to_le_bytes());
        local.extend_from_slice(name.as_bytes());
        w.write_all(&local)?;
        w.write_all(&body)?;
        let mut c = Vec::new();
        c.extend_from_slice(&0x0201_4b50u32.to_le_bytes());
        c.extend_from_slice(&20u16.to_le_bytes());
        c.extend_from_slice(&20u16.to_le_bytes());
        c.extend_from_slice(&0u16.to_le_bytes());
        c.extend_from_slice(&0u16.to_le_bytes());
        c.extend_from_slice(&0u16.to_le_bytes());
        c.extend_from_slice(&0x21u16.to_le_bytes());
        c.extend_from_slice(&crc.to_le_bytes());
        c.extend_from_slice(&size.to_le_bytes());
        c.extend_from_slice(&size.to_le_bytes());
        c.extend_from_slice(&(name.len() as u16).to_le_bytes());
        c.extend_from_slice(&[0u8; 8]); // extra, comment, disk
        c.extend_from_slice(&0u32.to_le_bytes()); // attributes
        c.extend_from_slice(&u32::try_from(offset).map_err(|_| too_big())?.to_le_bytes());
        c.extend_from_slice(name.as_bytes());
        central.extend_from_slice(&c);
        offset += (local.len() + body.len()) as u64;
    }
    w.write_all(&central)?;
    let mut end = Vec::new();
    end.extend_from_slice(&0x0605_4b50u32.to_le_bytes());
    end.extend_from_slice(&[0u8; 4]);
    end.extend_from_slice(&(arrays.len() as u16).to_le_bytes());
    end.extend_from_slice(&(arrays.len() as u16).to_le_bytes());
    end.extend_from_slice(&(central.len() as u32).to_le_bytes());
    end.extend_from_slice(&u32::try_from(offset).map_err(|_| too_big())?.to_le_bytes());
    end.extend_from_slice(&0u16.to_le_bytes());
    w.write_all(&end)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc32_of_known_string() {
        assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
    }

    #[test]
    fn npy_header_is_64_byte_aligned() {
        let a = Array::f64("x", &[2, 3], &[0.0; 6]);
        let b = a.npy();
        assert_eq!((b.len() - 48) % 64, 0);
        assert_eq!(&b[..6], b"\x93NUMPY");
    }
}
