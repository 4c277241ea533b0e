//! A minimal writer of NumPy `.npz` files (a zip of `.npy` arrays, stored uncompressed), so
//! the training side reads the data with `numpy.load` and nothing else, and a reader of the
//! files it writes (for `datagen merge`).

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

    /// The text of a 0-d unicode array ([`Array::string`]); NumPy drops trailing NULs.
    ///
    /// # Errors
    /// Not a `<U` array, or a code point that is not a character.
    pub fn text(&self) -> Result<String, String> {
        if !self.descr.starts_with("<U") || self.data.len() % 4 != 0 {
            return Err(format!("dtype {}, expected a unicode string", self.descr));
        }
        let chars: Option<String> = self.data.chunks_exact(4).map(|c| char::from_u32(u32::from_le_bytes([c[0], c[1], c[2], c[3]]))).collect();
        Ok(chars.ok_or("not UTF-32 text")?.trim_end_matches('\0').to_string())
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

/// Reads an `.npz` as [`write`] writes it: stored (uncompressed) members, each an `.npy` of
/// format version 1.0 in C order; the CRC of every member is checked.
///
/// # Errors
/// A message saying what is wrong (truncated, compressed, a bad CRC, an unknown header).
pub fn read(bytes: &[u8]) -> Result<Vec<Array>, String> {
    let u16_at = |at: usize| bytes.get(at..at + 2).map(|b| u16::from_le_bytes([b[0], b[1]]) as usize).ok_or("truncated");
    let u32_at = |at: usize| bytes.get(at..at + 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]])).ok_or("truncated");
    let mut arrays = Vec::new();
    let mut at = 0;
    loop {
        let signature = u32_at(at)?;
        if signature == 0x0201_4b50 || signature == 0x0605_4b50 {
            break; // the central directory: every member has been read
        }
        if signature != 0x0403_4b50 {
            return Err(format!("no zip member at byte {at}"));
        }
        if u16_at(at + 8)? != 0 {
            return Err("a compressed member (nudge writes them stored)".into());
        }
        let (crc, size) = (u32_at(at + 14)?, u32_at(at + 18)? as usize);
        let (name_len, extra_len) = (u16_at(at + 26)?, u16_at(at + 28)?);
        let name_at = at + 30;
        let name = std::str::from_utf8(bytes.get(name_at..name_at + name_len).ok_or("truncated")?).map_err(|_| "a member name that is not UTF-8")?;
        let body_at = name_at + name_len + extra_len;
        let body = bytes.get(body_at..body_at + size).ok_or("truncated")?;
        if crc32(body) != crc {
            return Err(format!("{name}: CRC mismatch (a damaged file)"));
        }
        let name = name.strip_suffix(".npy").ok_or_else(|| format!("member {name} is not an .npy"))?;
        arrays.push(parse_npy(name, body).map_err(|m| format!("{name}.npy: {m}"))?);
        at = body_at + size;
    }
    Ok(arrays)
}

fn parse_npy(name: &str, body: &[u8]) -> Result<Array, String> {
    if body.len() < 10 || &body[..8] != b"\x93NUMPY\x01\x00" {
        return Err("not an .npy of version 1.0".into());
    }
    let header_len = u16::from_le_bytes([body[8], body[9]]) as usize;
    let header = std::str::from_utf8(body.get(10..10 + header_len).ok_or("truncated header")?).map_err(|_| "a header that is not text")?;
    let after = |key: &str| header.split_once(key).map(|(_, rest)| rest).ok_or_else(|| format!("no {key} in the header"));
    let descr = after("'descr': '")?.split_once('\'').ok_or("a bad descr")?.0.to_string();
    if !after("'fortran_order': ")?.starts_with("False") {
        return Err("Fortran order".into());
    }
    let shape_text = after("'shape': (")?.split_once(')').ok_or("a bad shape")?.0;
    let shape = shape_text.split(',').map(str::trim).filter(|s| !s.is_empty()).map(|s| s.parse::<usize>().map_err(|_| format!("a bad shape ({shape_text})"))).collect::<Result<Vec<_>, _>>()?;
    let item = match descr.as_str() {
        "<f8" => 8,
        "|b1" => 1,
        d if d.starts_with("<U") => 4 * d[2..].parse::<usize>().map_err(|_| format!("dtype {d}"))?,
        d => return Err(format!("dtype {d}")),
    };
    let data = body[10 + header_len..].to_vec();
    let want = shape.iter().try_fold(item, |n, s| n.checked_mul(*s)).ok_or("a shape too large")?;
    if data.len() != want {
        return Err(format!("{} data bytes, the shape {shape:?} of {descr} needs {want}", data.len()));
    }
    Ok(Array { name: name.to_string(), descr, shape, data })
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

    #[test]
    fn what_write_writes_read_reads_back() {
        let arrays = [Array::f64("x", &[2, 3], &[1.0, -2.5, 3.0, 0.0, 1e-300, 7.0]), Array::f64("e", &[0, 3], &[]), Array::bool("v", &[true, false]), Array::string("meta", "{\"a\": \"é\"}")];
        let mut bytes = Vec::new();
        write(&mut bytes, &arrays).unwrap();
        let back = read(&bytes).unwrap();
        assert_eq!(back.len(), arrays.len());
        for (a, b) in arrays.iter().zip(&back) {
            assert_eq!((&a.name, &a.descr, &a.shape, &a.data), (&b.name, &b.descr, &b.shape, &b.data));
        }
        assert_eq!(back[3].text().unwrap(), "{\"a\": \"é\"}");
        let mut again = Vec::new();
        write(&mut again, &back).unwrap();
        assert_eq!(again, bytes);
        // A flipped data byte fails the CRC; a cut file is truncated.
        let mut bad = bytes.clone();
        bad[200] ^= 1;
        assert!(read(&bad).err().unwrap_or_default().contains("CRC"));
        assert!(read(&bytes[..bytes.len() / 2]).is_err());
    }
}
