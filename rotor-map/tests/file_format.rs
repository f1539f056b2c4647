//! Issue 6: a map file is versioned, checksummed and tied to its config;
//! anything else is refused with a typed error, never a panic.

mod common;

use rotor_map::{file, MapError};
use sim_core::flap_dynamics::FlapDynamics;
use std::path::Path;

use common::config;

/// A 2-node-per-axis map of PSH (16 nodes, well under a second).
fn tiny() -> (rotor_map::RotorMap, Vec<u8>) {
    let (_, map) = common::psh_and_map("2");
    let bytes = file::encode(&map);
    (map, bytes)
}

fn decode(b: &[u8]) -> Result<rotor_map::RotorMap, MapError> {
    file::decode(b, Path::new("test.rmap"))
}

#[test]
fn issue6_round_trip_is_exact() {
    let (map, bytes) = tiny();
    let back = decode(&bytes).unwrap();
    assert_eq!(back.header, map.header);
    assert!(back.tabulated().eq(map.tabulated()));
    // Bit-identical on a rebuild: slices are independent of threads.
    let (again, bytes2) = tiny();
    assert_eq!(bytes, bytes2);
    assert_eq!(again.header, map.header);
}

#[test]
fn issue6_truncated_files_are_refused_at_every_length() {
    let (_, bytes) = tiny();
    let mut lengths: Vec<usize> = (0..64).collect();
    lengths.extend((64..bytes.len()).step_by(997));
    lengths.push(bytes.len() - 1);
    for n in lengths {
        match decode(&bytes[..n]) {
            Err(MapError::Truncated { .. }) | Err(MapError::NotAMap { .. }) => {}
            Err(MapError::Corrupt { why, .. }) if n >= bytes.len() - 32 => {
                assert!(
                    why.contains("checksum") || why.contains("follow"),
                    "{n}: {why}"
                )
            }
            other => panic!("{n} of {} bytes: {other:?}", bytes.len()),
        }
    }
}

#[test]
fn issue6_damaged_files_are_refused() {
    let (_, bytes) = tiny();
    // One flipped bit anywhere past the signature and version fails the
    // checksum.
    for at in [20, bytes.len() / 2, bytes.len() - 40, bytes.len() - 1] {
        let mut b = bytes.clone();
        b[at] ^= 0x10;
        let e = decode(&b).unwrap_err();
        assert!(matches!(e, MapError::Corrupt { .. }), "byte {at}: {e}");
        assert!(e.to_string().contains("test.rmap"), "{e}");
    }
    let mut long = bytes.clone();
    long.extend_from_slice(b"extra");
    assert!(matches!(decode(&long), Err(MapError::Corrupt { .. })));
    let mut sig = bytes.clone();
    sig[0] = b'X';
    assert!(matches!(decode(&sig), Err(MapError::NotAMap { .. })));
}

#[test]
fn issue6_other_format_versions_are_refused() {
    let (_, bytes) = tiny();
    for v in [
        0u32,
        file::FORMAT_VERSION - 1,
        file::FORMAT_VERSION + 1,
        u32::MAX,
    ] {
        let mut b = bytes.clone();
        b[8..12].copy_from_slice(&v.to_le_bytes());
        match decode(&b) {
            Err(MapError::Version {
                found, expected, ..
            }) => {
                assert_eq!((found, expected), (v, file::FORMAT_VERSION));
            }
            other => panic!("version {v}: {other:?}"),
        }
    }
}

#[test]
fn issue6_a_map_from_another_config_is_refused() {
    let (map, bytes) = tiny();
    let dir = std::env::temp_dir().join(format!("rotorlab-map-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("psh.rmap");
    std::fs::write(&path, &bytes).unwrap();
    let other = dir.join("other.toml");
    let mut text = std::fs::read_to_string(config()).unwrap();
    text.push_str("\n# one more comment\n");
    std::fs::write(&other, &text).unwrap();
    let mut p = sim_core::config::load(&other).unwrap();
    let e = rotor_map::install(&mut p, &path, &other).unwrap_err();
    assert!(matches!(e, MapError::OtherConfig { .. }), "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("other.toml") && msg.contains(&map.header.config_sha256),
        "{msg}"
    );
    assert!(
        p.rotor_model.is_blade_element(),
        "a refused map must not be installed"
    );
    // The config it was built from is accepted.
    let mut p = sim_core::config::load(&config()).unwrap();
    rotor_map::install(&mut p, &path, &config()).unwrap();
    assert!(!p.rotor_model.is_blade_element());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn issue6_a_damaged_flap_table_is_refused() {
    let (map, _) = tiny();
    // The 2-node map trims at its hover node and at the fastest level
    // trim short of its μ 0.4 node: two columns, each a trim and its
    // loadings, the last column's at the top of the table.
    let points = map.header.flap.points();
    let n = points.len();
    assert_eq!(points.iter().filter(|p| p.loading == 0.0).count(), 2);
    assert!(
        n > 2 && points[0].mu == 0.0 && points[n - 1].mu > 0.3,
        "{n}"
    );
    let mut twice = map.clone();
    let mut doubled = points.to_vec();
    doubled.push(points[n - 1].clone());
    twice.header.flap = FlapDynamics::new(doubled);
    match decode(&file::encode(&twice)) {
        Err(MapError::Corrupt { why, .. }) => {
            assert!(
                why.contains("flap dynamics") && why.contains(&format!("point {n}")),
                "{why}"
            )
        }
        other => panic!("{other:?}"),
    }
    let mut nan = map.clone();
    let mut damaged = points.to_vec();
    damaged[0].a_ff[2][3] = f64::NAN;
    nan.header.flap = FlapDynamics::new(damaged);
    assert!(matches!(
        decode(&file::encode(&nan)),
        Err(MapError::Corrupt { .. })
    ));
}

/// Where value `i` of node `n` sits in the file's bytes, and the file's
/// length as the layout gives it: signature, version, header length,
/// header, value count, 4 bytes (f32) a value, checksum.
fn value_at(bytes: &[u8], node: usize, i: usize) -> (usize, usize) {
    let h = u64::from_le_bytes(bytes[12..20].try_into().unwrap()) as usize;
    let count_at = 20 + h;
    let count = u64::from_le_bytes(bytes[count_at..count_at + 8].try_into().unwrap()) as usize;
    let values = count_at + 8;
    (
        values + 4 * (node * rotor_map::layout::K + i),
        values + 4 * count + 32,
    )
}

#[test]
fn issue6_values_are_stored_as_the_f32_the_table_holds_and_a_non_finite_one_is_named() {
    let (map, bytes) = tiny();
    let (at, len) = value_at(&bytes, 1, 3);
    assert_eq!(bytes.len(), len, "4 bytes a value");
    let stored = f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    let k = rotor_map::layout::K;
    assert_eq!(Some(f64::from(stored)), map.tabulated().nth(k + 3));
    let mut b = bytes.clone();
    b[at..at + 4].copy_from_slice(&f32::NAN.to_le_bytes());
    let body = b.len() - 32;
    use sha2::Digest;
    let sum = sha2::Sha256::digest(&b[..body]);
    b[body..].copy_from_slice(&sum);
    match decode(&b) {
        Err(MapError::Corrupt { why, .. }) => {
            let name = &map.header.values[3];
            assert!(
                why.contains(&format!("value {name} of node 1 is not finite")),
                "{why}"
            );
        }
        other => panic!("{other:?}"),
    }
}
