//! The serialized FMU state, as pure functions of bytes.
//!
//! Layout: an 8-byte frame (CRC-32 of the rest of the frame, little endian, then the
//! payload length, u32 little endian) followed by the postcard payload `(header, model)`,
//! where the header is the magic `MCCoMFMU`, the format version [`VERSION`] and the GUID of
//! the FMU. The checksum makes a state damaged in storage a clear error instead of a
//! parseable state with a wrong value; magic, version and GUID refuse a state of another
//! FMU or build.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

const MAGIC: [u8; 8] = *b"MCCoMFMU";
/// Bumped whenever the serialized state changes layout: 2 = CRC-32 frame ([`FRAME`]) and
/// per-node contact parts in the generator window; 3 = no wall-clock time in the state (two
/// identical runs serialize identical bytes), the plan's lowest pendulum, the outputs'
/// notices and measured normal forces, the force distribution's warm start; 4 = contact yaw,
/// the footstep generator (commanded path, generated phases' storage, phase base), limb
/// orientations and idle paths, the command inputs and footstep parameters.
pub const VERSION: u32 = 4;
/// Bytes before the postcard payload.
pub const FRAME: usize = 8;

#[derive(Serialize)]
struct HeaderRef<'a> {
    magic: [u8; 8],
    version: u32,
    guid: &'a str,
}

#[derive(Deserialize)]
struct Header {
    magic: [u8; 8],
    version: u32,
    guid: String,
}

#[derive(Serialize)]
struct Framed<'a, T> {
    header: HeaderRef<'a>,
    model: &'a T,
}

#[derive(Deserialize)]
struct Unframed<T> {
    header: Header,
    model: T,
}

fn framed<'a, T>(guid: &'a str, model: &'a T) -> Framed<'a, T> {
    Framed {
        header: HeaderRef {
            magic: MAGIC,
            version: VERSION,
            guid,
        },
        model,
    }
}

/// Size in bytes of `model` serialized for the FMU `guid`.
pub fn encoded_len<T: Serialize>(guid: &str, model: &T) -> Result<usize, String> {
    postcard::serialize_with_flavor(&framed(guid, model), postcard::ser_flavors::Size::default())
        .map(|n| FRAME + n)
        .map_err(|e| format!("cannot serialize the FMU state: {e}"))
}

/// Serialize `model` for the FMU `guid` into the start of `out` (at least
/// [`encoded_len`] bytes).
pub fn encode<T: Serialize>(guid: &str, model: &T, out: &mut [u8]) -> Result<(), String> {
    let len = out.len();
    let Some((frame, payload)) = out.split_at_mut_checked(FRAME) else {
        return Err(format!("cannot serialize the FMU state into {len} bytes"));
    };
    let used = postcard::to_slice(&framed(guid, model), payload)
        .map_err(|e| format!("cannot serialize the FMU state into {len} bytes: {e}"))?;
    let n = used.len() as u32;
    let mut crc = crc32fast::Hasher::new();
    crc.update(&n.to_le_bytes());
    crc.update(used);
    frame[..4].copy_from_slice(&crc.finalize().to_le_bytes());
    frame[4..].copy_from_slice(&n.to_le_bytes());
    Ok(())
}

/// The model of a state serialized by [`encode`] for the FMU `guid`; refuses damaged,
/// truncated and foreign states.
pub fn decode<T: DeserializeOwned>(guid: &str, bytes: &[u8]) -> Result<T, String> {
    let de: Unframed<T> = postcard::from_bytes(unframe(bytes)?).map_err(|e| {
        format!(
            "serialized FMU state of {} bytes is not readable: {e}",
            bytes.len()
        )
    })?;
    if de.header.magic != MAGIC || de.header.version != VERSION {
        return Err("serialized FMU state is not from this FMU (bad magic or format version)".to_string());
    }
    if de.header.guid != guid {
        return Err(format!(
            "serialized FMU state is from FMU GUID `{}`, this is `{guid}`",
            crate::generator::echo(&de.header.guid)
        ));
    }
    Ok(de.model)
}

/// The payload of a serialized FMU state, after checking its length and checksum.
fn unframe(bytes: &[u8]) -> Result<&[u8], String> {
    let total = bytes.len();
    if total < FRAME {
        return Err(format!("serialized FMU state of {total} bytes is too short"));
    }
    let crc = u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]);
    let n = u32::from_le_bytes([bytes[4], bytes[5], bytes[6], bytes[7]]) as usize;
    let Some(payload) = bytes.get(FRAME..FRAME.saturating_add(n)) else {
        return Err(format!(
            "serialized FMU state of {total} bytes is truncated (its frame announces {n} bytes of data)"
        ));
    };
    if crc32fast::hash(&bytes[4..FRAME + n]) != crc {
        return Err(format!(
            "serialized FMU state of {total} bytes is damaged (checksum mismatch)"
        ));
    }
    Ok(payload)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, PartialEq, Serialize, Deserialize)]
    struct M {
        a: f64,
        b: Vec<u32>,
        c: String,
    }

    const G: &str = "{00000000-1111-2222-3333-444444444444}";

    fn model() -> M {
        M {
            a: -1.25,
            b: vec![1, 300, 70_000],
            c: "plan".into(),
        }
    }

    fn bytes(guid: &str, m: &M) -> Vec<u8> {
        let mut out = vec![0; encoded_len(guid, m).unwrap()];
        encode(guid, m, &mut out).unwrap();
        out
    }

    #[test]
    fn round_trip_and_layout() {
        let b = bytes(G, &model());
        assert_eq!(decode::<M>(G, &b), Ok(model()));
        // Frame: CRC-32 of length + payload, then the payload length.
        let n = u32::from_le_bytes(b[4..8].try_into().unwrap()) as usize;
        assert_eq!(n, b.len() - FRAME);
        assert_eq!(crc32fast::hash(&b[4..]).to_le_bytes(), b[..4]);
        // Payload: magic, version (varint), GUID, then the model.
        assert_eq!(&b[8..16], b"MCCoMFMU");
        assert_eq!(b[16], VERSION as u8);
        assert_eq!(usize::from(b[17]), G.len());
        assert_eq!(&b[18..18 + G.len()], G.as_bytes());
        assert_eq!(b[18 + G.len()..], postcard::to_allocvec(&model()).unwrap()[..]);
        // A larger buffer is fine; the frame tells the length.
        let mut big = vec![0xAA; b.len() + 10];
        encode(G, &model(), &mut big).unwrap();
        assert_eq!(decode::<M>(G, &big), Ok(model()));
    }

    #[test]
    fn damaged_truncated_and_foreign_states_are_refused() {
        let b = bytes(G, &model());
        for k in 0..b.len() {
            let mut d = b.clone();
            d[k] ^= 0x10;
            let e = decode::<M>(G, &d).unwrap_err();
            assert!(e.contains("damaged") || e.contains("truncated"), "byte {k}: {e}");
        }
        assert!(decode::<M>(G, &b[..5]).unwrap_err().contains("too short"));
        assert!(decode::<M>(G, &b[..b.len() - 1])
            .unwrap_err()
            .contains("truncated"));
        let other = "{00000000-1111-2222-3333-555555555555}";
        let e = decode::<M>(other, &b).unwrap_err();
        assert!(e.contains(G) && e.contains(other), "{e}");
        // Another format version (a valid frame around it).
        let mut v = b.clone();
        v[16] = VERSION as u8 + 1;
        let n = (v.len() - FRAME) as u32;
        let mut crc = crc32fast::Hasher::new();
        crc.update(&n.to_le_bytes());
        crc.update(&v[FRAME..]);
        v[..4].copy_from_slice(&crc.finalize().to_le_bytes());
        assert!(decode::<M>(G, &v).unwrap_err().contains("format version"));
    }

    #[test]
    fn too_small_buffers_are_refused() {
        let need = encoded_len(G, &model()).unwrap();
        for len in [0, FRAME - 1, FRAME, need - 1] {
            let mut out = vec![0; len];
            let e = encode(G, &model(), &mut out).unwrap_err();
            assert!(e.contains(&format!("into {len} bytes")), "{e}");
        }
    }
}
