//! The byte format of serialized FMU states (`fmi2SerializeFMUstate`, FMI 2.0
//! section 2.1.8).
//!
//! ```text
//! offset  size  content
//! 0       8     magic "RTOCFMU2"
//! 8       2     format version, little endian (currently 3)
//! 10      2     GUID length n, little endian
//! 12      n     GUID of the model description (UTF-8)
//! 12+n    8     payload length m, little endian
//! 20+n    8     FNV-1a 64 checksum of the payload, little endian
//! 28+n    m     payload: the instance in postcard (below)
//! ```
//!
//! The payload is, in this order: the machine state; the values of all
//! variables, by value reference; the model's memory ([`crate::Model::Memory`],
//! absent before the model is built); the time; the experiment
//! (`fmi2SetupExperiment`); whether the outputs are stale. It holds no table
//! derived from the parameters, so a state's size does not grow with the
//! model's tables: deserialized into an instance of the same parameters and
//! experiment, the state takes a copy of that instance's model, its memory
//! put back ([`crate::Model::reuse`]); of other parameters, the model is
//! rebuilt from the values ([`crate::Model::restore`]).
//!
//! Bytes of another FMU, another build of the interface (GUID), another format
//! version, truncated or altered bytes are all rejected with a message.

/// The first eight bytes of every serialized state.
pub const MAGIC: &[u8; 8] = b"RTOCFMU2";
/// The format version written: raised whenever the payload's layout changes
/// (2: the controller keeps its decision without the inputs; 3: the model's
/// memory instead of the whole model).
pub const FORMAT_VERSION: u16 = 3;

use fmi_schema::guid::fnv1a64;

/// Header + payload.
pub(crate) fn encode(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(28 + guid.len() + payload.len());
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    let guid_len = u16::try_from(guid.len()).expect("a GUID is short");
    out.extend_from_slice(&guid_len.to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    out.extend_from_slice(&fnv1a64(payload).to_le_bytes());
    out.extend_from_slice(payload);
    out
}

struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        if self.bytes.len() < n {
            return Err(format!("serialized FMU state truncated in the {what}"));
        }
        let (head, tail) = self.bytes.split_at(n);
        self.bytes = tail;
        Ok(head)
    }

    fn u16(&mut self, what: &str) -> Result<u16, String> {
        Ok(u16::from_le_bytes(
            self.take(2, what)?.try_into().expect("2 bytes"),
        ))
    }

    fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(
            self.take(8, what)?.try_into().expect("8 bytes"),
        ))
    }
}

/// Checks the header against `guid` and returns the payload.
pub(crate) fn decode<'a>(guid: &str, bytes: &'a [u8]) -> Result<&'a [u8], String> {
    let mut r = Reader { bytes };
    if r.take(8, "magic")? != MAGIC {
        return Err("not a serialized FMU state of this layer (bad magic)".to_string());
    }
    let version = r.u16("version")?;
    if version != FORMAT_VERSION {
        return Err(format!(
            "serialized FMU state has format version {version}; this build reads {FORMAT_VERSION}"
        ));
    }
    let n = usize::from(r.u16("GUID length")?);
    let theirs = r.take(n, "GUID")?;
    if theirs != guid.as_bytes() {
        return Err(format!(
            "serialized FMU state belongs to GUID {}, not to this FMU's {guid}",
            String::from_utf8_lossy(theirs)
        ));
    }
    let m = r.u64("payload length")?;
    let checksum = r.u64("checksum")?;
    if r.bytes.len() as u64 != m {
        return Err(format!(
            "serialized FMU state has {} payload bytes, its header says {m}",
            r.bytes.len()
        ));
    }
    if fnv1a64(r.bytes) != checksum {
        return Err("serialized FMU state is corrupt (checksum mismatch)".to_string());
    }
    Ok(r.bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_rejections() {
        let bytes = encode("{g}", b"payload");
        assert_eq!(decode("{g}", &bytes).unwrap(), b"payload");
        assert!(decode("{other}", &bytes).unwrap_err().contains("GUID"));
        assert!(
            decode("{g}", &bytes[..bytes.len() - 1])
                .unwrap_err()
                .contains("payload bytes")
        );
        assert!(
            decode("{g}", &bytes[..5])
                .unwrap_err()
                .contains("truncated")
        );
        let mut flipped = bytes.clone();
        *flipped.last_mut().unwrap() ^= 1;
        assert!(decode("{g}", &flipped).unwrap_err().contains("checksum"));
        let mut version = bytes.clone();
        version[8] = 9;
        assert!(decode("{g}", &version).unwrap_err().contains("version"));
        assert!(
            decode("{g}", b"garbage garbage garbage")
                .unwrap_err()
                .contains("magic")
        );
    }
}
