//! The GUID of an FMU: a UUID derived from what both of its model
//! descriptions say, so that it changes whenever either does (FMI 2.0
//! section 2.2.1: the GUID identifies the interface; FMI 3.0 section 2.4.1
//! calls the same string the `instantiationToken`).

use super::table::ModelInfo;
use super::xml::{fmi2, fmi3};

impl ModelInfo {
    /// The GUID: a UUID (version 8, RFC 9562) from the FNV-1a 128-bit hash
    /// of the FMI 2.0 and the FMI 3.0 model descriptions, each written with
    /// an empty GUID. Any change of the interface (a variable, a start value,
    /// a unit, a description, in either standard's text) changes it.
    pub fn guid(&self) -> &str {
        self.guid.get_or_init(|| derive(self))
    }

    /// The 64-bit FNV-1a hash of the GUID, computed once: a short
    /// fingerprint of the interface (the runtime tags this model's handles
    /// with it, and every FMI call checks the tag). Always inlined: out of
    /// line, the call cost 5 instructions per FMI call, 15 per
    /// co-simulation step (`cargo xtask bench steps`: 997 instead of 983
    /// for the controller's Coulomb bang-bang case).
    #[inline(always)]
    pub fn guid_hash(&self) -> u64 {
        *self
            .guid_hash
            .get_or_init(|| fnv1a64(self.guid().as_bytes()))
    }
}

fn derive(info: &ModelInfo) -> String {
    let texts = [fmi2::write(info, ""), fmi3::write(info, "")];
    let mut h: u128 = 0x6c62_272e_07bb_0142_62b8_2175_6295_c58d;
    for &b in texts.iter().flat_map(|t| t.as_bytes()) {
        h ^= u128::from(b);
        h = h.wrapping_mul(0x0000_0000_0100_0000_0000_0000_0000_013b);
    }
    let mut bytes = h.to_be_bytes();
    bytes[6] = (bytes[6] & 0x0f) | 0x80; // version 8
    bytes[8] = (bytes[8] & 0x3f) | 0x80; // variant RFC 9562
    let hex: String = bytes.iter().map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// FNV-1a, 64 bit: the GUID's fingerprint and the checksum of serialized
/// FMU states.
pub fn fnv1a64(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
