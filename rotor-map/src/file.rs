//! The `.rmap` file: versioned, checksummed, tied to its config.
//!
//! Layout (little-endian):
//!
//! | bytes | what |
//! |---|---|
//! | 8 | signature `RLRMAP\r\n` |
//! | 4 | format version (u32) |
//! | 8 | header length H (u64) |
//! | H | header, JSON ([`Header`]) |
//! | 8 | value count V (u64) |
//! | 4 V | values (f32), node after node, each node's in file order |
//! | 32 | SHA-256 of everything before it |
//!
//! Reading refuses, with the file's name and the reason: another
//! signature, another version, a short or long file, a checksum that does
//! not match, a header that does not parse or does not match the values,
//! and values that are not finite. Nothing here panics on file contents.

use crate::error::MapError;
use crate::layout::{K, MEMORY_ORDER};
use crate::map::{Header, RotorMap};
use sha2::{Digest, Sha256};
use std::path::Path;

pub const SIGNATURE: [u8; 8] = *b"RLRMAP\r\n";
/// Bumped whenever the layout or the meaning of a value changes.
/// 2: in-plane hub-acceleration sensitivities and the trim-line shear.
/// 3: every value from a periodic solution shot over a blade passage.
/// 4: the blade-element rotor's flap dynamics along the level trims.
/// 5: and at loadings off each trim (a grid in μ and μz), in
///    tip-path-plane coordinates, settling at the map's own tip-path plane.
/// 6: values stored as f32, the precision the table has in memory (they
///    were f32 widened to f64: half of every file was zeros' worth of
///    mantissa). The same map, bit for bit, in half the file.
/// 7: the hover trim put on the trim line in the forward-flight wind frame
///    ([`crate::map::FORWARD`]): the shear's cyclic no longer flips sign
///    across the first μ cell, so the table's nodes there moved.
/// 8: the in-plane rates' mixed second derivative d²/dp_w dq_w at every
///    node ([`crate::layout::PQ`]).
pub const FORMAT_VERSION: u32 = 8;

/// Lowercase hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The file's bytes for `map`.
pub fn encode(map: &RotorMap) -> Vec<u8> {
    let header = serde_json::to_vec(&map.header).unwrap_or_default();
    let values: Vec<f32> = map.file_values().collect();
    let mut b = Vec::with_capacity(64 + header.len() + 4 * values.len());
    b.extend_from_slice(&SIGNATURE);
    b.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    b.extend_from_slice(&(header.len() as u64).to_le_bytes());
    b.extend_from_slice(&header);
    b.extend_from_slice(&(values.len() as u64).to_le_bytes());
    for v in &values {
        b.extend_from_slice(&v.to_le_bytes());
    }
    let sum = Sha256::digest(&b);
    b.extend_from_slice(&sum);
    b
}

/// Write `map` to `path` (through a temporary file, so a failed write
/// never leaves half a map under the real name).
pub fn write(map: &RotorMap, path: &Path) -> Result<usize, MapError> {
    let bytes = encode(map);
    let tmp = path.with_extension("rmap.partial");
    let io = |what, source| MapError::Io {
        path: path.to_path_buf(),
        what,
        source,
    };
    std::fs::write(&tmp, &bytes).map_err(|e| io("write", e))?;
    std::fs::rename(&tmp, path).map_err(|e| io("rename into place", e))?;
    Ok(bytes.len())
}

/// Read and check a map file.
pub fn read(path: &Path) -> Result<RotorMap, MapError> {
    let bytes = std::fs::read(path).map_err(|source| MapError::Io {
        path: path.to_path_buf(),
        what: "read",
        source,
    })?;
    let mut map = decode(&bytes, path)?;
    map.source = Some(path.display().to_string());
    Ok(map)
}

/// Parse file bytes; `path` names the file in errors.
pub fn decode(bytes: &[u8], path: &Path) -> Result<RotorMap, MapError> {
    let p = || path.to_path_buf();
    let truncated = |why: String| MapError::Truncated { path: p(), why };
    let corrupt = |why: String| MapError::Corrupt { path: p(), why };
    if bytes.len() < SIGNATURE.len() || bytes[..SIGNATURE.len()] != SIGNATURE {
        return Err(MapError::NotAMap { path: p() });
    }
    let mut cur = Cursor {
        bytes,
        at: SIGNATURE.len(),
    };
    let mut take = |n: usize, what: &str| cur.take(n, what).map_err(truncated);
    let word = |s: &[u8]| -> u64 {
        let mut a = [0u8; 8];
        a[..s.len()].copy_from_slice(s);
        u64::from_le_bytes(a)
    };
    let version = word(take(4, "format version")?) as u32;
    if version != FORMAT_VERSION {
        return Err(MapError::Version {
            path: p(),
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let header_len = usize::try_from(word(take(8, "header length")?))
        .map_err(|_| corrupt("header length does not fit in memory".into()))?;
    let header_bytes = take(header_len, "header")?;
    let count = usize::try_from(word(take(8, "value count")?))
        .map_err(|_| corrupt("value count does not fit in memory".into()))?;
    let values = take(
        count
            .checked_mul(4)
            .ok_or_else(|| corrupt(format!("value count {count} is impossible")))?,
        "values",
    )?;
    let body_end = bytes.len().saturating_sub(32);
    let sum = take(32, "checksum")?;
    if body_end + 32 != bytes.len() || sum.as_ptr() != bytes[body_end..].as_ptr() {
        return Err(corrupt("bytes follow the checksum".into()));
    }
    if Sha256::digest(&bytes[..body_end])[..] != sum[..] {
        return Err(corrupt(
            "the checksum does not match the contents (the file was changed or damaged)".into(),
        ));
    }
    let header: Header =
        serde_json::from_slice(header_bytes).map_err(|e| corrupt(format!("header: {e}")))?;
    header
        .axes
        .check()
        .map_err(|e| corrupt(format!("header: {e}")))?;
    let nodes = header.axes.resolution().nodes();
    if header.values.len() != K || count != nodes * K {
        return Err(corrupt(format!(
            "{count} values for {nodes} nodes of {} (this rotorlab stores {K} per node)",
            header.values.len()
        )));
    }
    header
        .flap
        .validate()
        .map_err(|e| corrupt(format!("header: flap dynamics: {e}")))?;
    if !(header.tip_speed_ft_s > 0.0 && header.load_lag_s > 0.0) {
        return Err(corrupt("tip speed and load lag must be positive".into()));
    }
    // Straight from the bytes into memory order: no copy of the table
    // beyond the file's bytes and the table itself.
    let table: Vec<f32> = values
        .chunks_exact(4 * K)
        .flat_map(|node| {
            MEMORY_ORDER.iter().map(move |&i| {
                let b = &node[4 * i..4 * i + 4];
                f32::from_le_bytes([b[0], b[1], b[2], b[3]])
            })
        })
        .collect();
    if let Some(at) = table.iter().position(|v| !v.is_finite()) {
        return Err(corrupt(format!(
            "value {} of node {} is not finite",
            header.values[MEMORY_ORDER[at % K]],
            at / K
        )));
    }
    Ok(RotorMap::from_table(header, table))
}

/// Reads fields in order; a short file is a typed error, never a panic.
struct Cursor<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Cursor<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let end = self
            .at
            .checked_add(n)
            .filter(|&e| e <= self.bytes.len())
            .ok_or_else(|| {
                format!(
                    "the {what} needs {n} bytes at offset {}, the file has {}",
                    self.at,
                    self.bytes.len()
                )
            })?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }
}

impl RotorMap {
    /// Refuse a map that was not built from the config whose bytes hash
    /// to `sha256`.
    pub fn check_config(&self, config: &Path, sha256: &str) -> Result<(), MapError> {
        if self.header.config_sha256 == sha256 {
            return Ok(());
        }
        Err(MapError::OtherConfig {
            path: self.source.clone().unwrap_or_default().into(),
            built_from: self.header.config_file.clone(),
            map_hash: self.header.config_sha256.clone(),
            config: config.display().to_string(),
            config_hash: sha256.to_string(),
        })
    }
}
