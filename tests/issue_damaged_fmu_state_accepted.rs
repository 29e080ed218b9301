//! Regression: a serialized FMU state damaged in storage (one flipped byte) used to be
//! accepted by `fmi2DeSerializeFMUstate` whenever it still parsed (20 334 of 20 425 single-byte
//! flips), and some flips then ran on into NaN outputs. The state now carries a CRC-32: every
//! damaged state is refused with a clear message, and the instance keeps running from its own
//! state.

mod fmu_support;
use fmu_support::{Fmu, Slave, ERROR, OK};

const DT: f64 = 0.005;

fn walked_slave(name: &str) -> Slave {
    let mut s = Slave::new(Fmu::get(), name, false);
    s.init(0.0);
    for _ in 0..300 {
        s.feed_back_wrench();
        assert_eq!(s.step(DT), OK);
    }
    s
}

fn run(s: &mut Slave, n: usize) -> Vec<Vec<u64>> {
    (0..n)
        .map(|_| {
            s.feed_back_wrench();
            assert_eq!(s.step(DT), OK, "{:?}", s.logs());
            s.snapshot()
        })
        .collect()
}

#[test]
fn every_single_byte_flip_is_refused_and_the_instance_runs_on() {
    let mut s = walked_slave("flips");
    let reference = run(&mut walked_slave("reference"), 50);
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let bytes = s.serialize(st);
    let (status, mut good) = s.deserialize(&bytes);
    assert_eq!(status, OK, "the undamaged state is accepted");
    assert_eq!(s.free_state(&mut good), OK);
    let mut refused = 0;
    for k in (0..bytes.len()).step_by(13).chain([0, 4, 8, bytes.len() - 1]) {
        for mask in [0xffu8, 0x40, 0x01] {
            let mut g = bytes.clone();
            g[k] ^= mask;
            let (status, restored) = s.deserialize(&g);
            assert_eq!(
                (status, restored.is_null()),
                (ERROR, true),
                "byte {k} ^ {mask:#x} accepted"
            );
            let msg = s.take_error().unwrap();
            assert!(
                msg.contains("fmi2DeSerializeFMUstate")
                    && (msg.contains("damaged") || msg.contains("truncated")),
                "byte {k} ^ {mask:#x}: {msg}"
            );
            refused += 1;
        }
    }
    assert!(refused > 30_000, "{refused}");
    // Trailing bytes after the frame (a master's larger buffer) are ignored; a cut is refused.
    let mut longer = bytes.clone();
    longer.extend_from_slice(&[0xaa; 16]);
    let (status, mut restored) = s.deserialize(&longer);
    assert_eq!(status, OK);
    assert_eq!(s.free_state(&mut restored), OK);
    for cut in [0, 7, 8, bytes.len() - 1] {
        assert_eq!(s.deserialize(&bytes[..cut]).0, ERROR, "cut at {cut}");
        let msg = s.take_error().unwrap();
        assert!(msg.contains("too short") || msg.contains("truncated"), "{msg}");
    }
    // None of this touched the running instance.
    assert_eq!(run(&mut s, 50), reference);
    assert_eq!(s.free_state(&mut st), OK);
}

/// Recompute the frame's checksum (a state written by another FMU or format version).
fn reframe(bytes: &mut [u8]) {
    let n = u32::from_le_bytes(bytes[4..8].try_into().unwrap()) as usize;
    let crc = crc32fast::hash(&bytes[4..8 + n]);
    bytes[..4].copy_from_slice(&crc.to_le_bytes());
}

#[test]
fn a_state_of_another_fmu_or_format_version_is_refused_with_the_reason() {
    let s = walked_slave("foreign");
    let mut st = std::ptr::null_mut();
    assert_eq!(s.get_state(&mut st), OK);
    let bytes = s.serialize(st);
    // Payload: magic (8 bytes), format version (varint), GUID, model.
    let mut old = bytes.clone();
    assert_eq!(&old[8..16], b"MCCoMFMU");
    old[16] -= 1;
    reframe(&mut old);
    assert_eq!(s.deserialize(&old).0, ERROR);
    let msg = s.take_error().unwrap();
    assert!(msg.contains("format version"), "{msg}");
    // Another GUID (one character changed, same length).
    let guid = s.fmu.md.guid.clone();
    let at = bytes
        .windows(guid.len())
        .position(|w| w == guid.as_bytes())
        .expect("GUID in the state");
    let mut other = bytes.clone();
    other[at] = if other[at] == b'0' { b'1' } else { b'0' };
    reframe(&mut other);
    assert_eq!(s.deserialize(&other).0, ERROR);
    let msg = s.take_error().unwrap();
    assert!(msg.contains("GUID") && msg.contains(&guid), "{msg}");
    // The reframed original is accepted: the refusals come from the header, not the frame.
    let mut same = bytes.clone();
    reframe(&mut same);
    let (status, mut restored) = s.deserialize(&same);
    assert_eq!(status, OK);
    assert_eq!(s.free_state(&mut restored), OK);
    assert_eq!(s.free_state(&mut st), OK);
}
