//! CDR, the bytes a message has on the wire and in an MCAP file: the 4-byte encapsulation
//! header of little-endian plain CDR, then the fields (OMG CDR via the `cdr-encoding` crate,
//! the one RustDDS uses).

use byteorder::LittleEndian;

/// Little-endian plain CDR's encapsulation header (`CDR_LE`).
pub const CDR_LE: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// A message's bytes with the encapsulation header, as DDS sends them and MCAP stores them.
pub fn to_bytes<M: serde::Serialize>(message: &M) -> Result<Vec<u8>, String> {
    let mut bytes = CDR_LE.to_vec();
    bytes.extend(cdr_encoding::to_vec::<M, LittleEndian>(message).map_err(|e| e.to_string())?);
    Ok(bytes)
}

/// The message in `bytes` (with their encapsulation header, little- or big-endian).
pub fn from_bytes<M: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<M, String> {
    let (header, body) = bytes.split_at_checked(4).ok_or("shorter than a CDR header")?;
    let decoded = match header[..2] {
        [0x00, 0x01] => cdr_encoding::from_bytes::<M, LittleEndian>(body),
        [0x00, 0x00] => cdr_encoding::from_bytes::<M, byteorder::BigEndian>(body),
        _ => return Err(format!("not plain CDR: encapsulation {:02x}{:02x}", header[0], header[1])),
    };
    decoded.map(|(m, _)| m).map_err(|e| e.to_string())
}
