//! GLB files read and written by the specification (§4.4), for tests that edit a sample
//! model's JSON: a header, a JSON chunk and a binary chunk, each padded to 4 bytes.
#![allow(dead_code)] // each test uses a subset

use serde_json::Value;

/// The JSON and binary chunks of a GLB.
pub fn glb_chunks(bytes: &[u8]) -> (Value, Vec<u8>) {
    assert_eq!(&bytes[0..4], b"glTF");
    let word = |at: usize| u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap()) as usize;
    let json_length = word(12);
    let json = serde_json::from_slice(&bytes[20..20 + json_length]).unwrap();
    let bin_at = 20 + json_length;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    (json, bytes[bin_at + 8..bin_at + 8 + word(bin_at)].to_vec())
}

/// A GLB of `json` and `bin` (JSON padded with spaces, binary with zeros).
pub fn glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    let mut text = serde_json::to_vec(json).unwrap();
    text.resize(text.len().next_multiple_of(4), b' ');
    let mut data = bin.to_vec();
    data.resize(data.len().next_multiple_of(4), 0);
    let total = 12 + 8 + text.len() + 8 + data.len();
    let mut out = Vec::with_capacity(total);
    for word in [0x4654_6c67, 2, total as u32, text.len() as u32, 0x4e4f_534a] {
        out.extend(u32::to_le_bytes(word));
    }
    out.extend(&text);
    out.extend(u32::to_le_bytes(data.len() as u32));
    out.extend(b"BIN\0");
    out.extend(&data);
    out
}
