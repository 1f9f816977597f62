//! `EXT_meshopt_compression`: buffer views whose bytes are meshoptimizer streams (what
//! gltfpack writes), decoded with the meshopt crate's decoders into the view's place in its
//! buffer before any accessor reads it. A buffer marked `fallback` has no bytes of its own
//! (its byteLength is charged to the memory budget and zero-filled), and each compressed view
//! in it is decoded into its range; the accessors then read it as any other buffer.
//!
//! The decoders check their input: a stream that does not decode to the declared count and
//! stride is an error naming the view, never a read past either buffer. Filters (octahedral
//! normals, quaternions, exponential floats) are applied after the decode, as the extension
//! says; they rewrite the decoded bytes in place.

use serde_json::Value;

use super::GltfError;
use super::resources::LoadContext;

const EXTENSION: &str = "EXT_meshopt_compression";

/// Whether `buffer` is a fallback buffer: declared by the extension to hold no data, only
/// the room its compressed views decode into.
pub(super) fn is_fallback(buffer: &gltf::Buffer<'_>) -> bool {
    buffer
        .extensions()
        .and_then(|e| e.get(EXTENSION))
        .and_then(|e| e.get("fallback"))
        .and_then(Value::as_bool)
        .unwrap_or(false)
}

/// A fallback buffer's bytes: `declared` zeros, charged to the memory budget first.
pub(super) fn fallback_bytes(declared: u64, what: &str, ctx: &LoadContext<'_>) -> Result<Vec<u8>, GltfError> {
    ctx.budget
        .charge(declared, || format!("{what} (a meshopt fallback buffer)"))
        .map_err(|e| GltfError::Resource {
            file: ctx.file.to_string(),
            what: what.to_string(),
            message: e.to_string(),
        })?;
    Ok(vec![0; declared as usize])
}

/// How a stream is laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Mode {
    Attributes,
    Triangles,
    Indices,
}

/// What rewrites the decoded bytes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Filter {
    None,
    Octahedral,
    Quaternion,
    Exponential,
}

/// One compressed view, as its extension object declares it.
#[derive(Debug)]
struct Compressed {
    buffer: usize,
    offset: usize,
    length: usize,
    stride: usize,
    count: usize,
    mode: Mode,
    filter: Filter,
}

fn parse(ext: &serde_json::Map<String, Value>) -> Result<Compressed, String> {
    let number = |key: &str, default: Option<u64>| -> Result<usize, String> {
        match ext.get(key) {
            Some(v) => v
                .as_u64()
                .map(|n| n as usize)
                .ok_or_else(|| format!("its `{key}` is not a non-negative integer")),
            None => default
                .map(|n| n as usize)
                .ok_or_else(|| format!("it has no `{key}`")),
        }
    };
    let mode = match ext.get("mode").and_then(Value::as_str) {
        Some("ATTRIBUTES") => Mode::Attributes,
        Some("TRIANGLES") => Mode::Triangles,
        Some("INDICES") => Mode::Indices,
        other => {
            return Err(format!(
                "its mode {other:?} is not ATTRIBUTES, TRIANGLES or INDICES"
            ));
        }
    };
    let filter = match ext.get("filter").and_then(Value::as_str) {
        None | Some("NONE") => Filter::None,
        Some("OCTAHEDRAL") => Filter::Octahedral,
        Some("QUATERNION") => Filter::Quaternion,
        Some("EXPONENTIAL") => Filter::Exponential,
        Some(other) => return Err(format!("its filter {other:?} is not one the extension defines")),
    };
    Ok(Compressed {
        buffer: number("buffer", None)?,
        offset: number("byteOffset", Some(0))?,
        length: number("byteLength", None)?,
        stride: number("byteStride", None)?,
        count: number("count", None)?,
        mode,
        filter,
    })
}

impl Compressed {
    /// The layout rules of the extension, before anything is decoded.
    fn check(&self) -> Result<(), String> {
        match self.mode {
            Mode::Attributes if self.stride == 0 || self.stride % 4 != 0 || self.stride > 256 => {
                Err(format!(
                    "ATTRIBUTES with byteStride {}, which must be a multiple of 4 up to 256",
                    self.stride
                ))
            }
            Mode::Triangles | Mode::Indices if self.stride != 2 && self.stride != 4 => Err(format!(
                "indices of byteStride {}, which must be 2 or 4",
                self.stride
            )),
            Mode::Triangles if self.count % 3 != 0 => Err(format!(
                "TRIANGLES with a count of {}, not a multiple of 3",
                self.count
            )),
            _ => match (self.filter, self.mode, self.stride) {
                (Filter::None, ..) => Ok(()),
                (_, Mode::Triangles | Mode::Indices, _) => Err("a filter on indices".into()),
                (Filter::Octahedral, _, 4 | 8) | (Filter::Quaternion, _, 8) => Ok(()),
                (Filter::Exponential, ..) => Ok(()),
                (filter, _, stride) => Err(format!("the {filter:?} filter with byteStride {stride}")),
            },
        }
    }

    /// Decodes `source` (the stream) into `target` (count × stride bytes).
    fn decode(&self, source: &[u8], target: &mut [u8]) -> Result<(), String> {
        debug_assert_eq!(target.len(), self.count * self.stride);
        // The decoders and filters store 16- and 32-bit values: they write into words of
        // their own, aligned whatever the view's byte offset, copied into the view after.
        let mut words = vec![0u32; target.len().div_ceil(4)];
        let destination = words.as_mut_ptr().cast();
        // SAFETY: `words` holds at least count × stride bytes, 4-byte aligned, which is all
        // each decoder writes; each reads at most `source.len()` bytes of `source`, and
        // returns non-zero for a stream that does not decode to that count and size
        // (meshoptimizer's decoders check their input, which may be any bytes).
        let status = unsafe {
            match self.mode {
                Mode::Attributes => meshopt::ffi::meshopt_decodeVertexBuffer(
                    destination,
                    self.count,
                    self.stride,
                    source.as_ptr(),
                    source.len(),
                ),
                Mode::Triangles => meshopt::ffi::meshopt_decodeIndexBuffer(
                    destination,
                    self.count,
                    self.stride,
                    source.as_ptr(),
                    source.len(),
                ),
                Mode::Indices => meshopt::ffi::meshopt_decodeIndexSequence(
                    destination,
                    self.count,
                    self.stride,
                    source.as_ptr(),
                    source.len(),
                ),
            }
        };
        if status != 0 {
            return Err(format!(
                "its meshopt stream does not decode to {} elements of {} bytes (error {status})",
                self.count, self.stride
            ));
        }
        // SAFETY: the filters rewrite count elements of `stride` bytes of `words` in place, in
        // the layouts `check` allowed (octahedral 4 or 8 bytes, quaternion 8, exponential any
        // multiple of 4), all aligned to 4.
        unsafe {
            match self.filter {
                Filter::None => {}
                Filter::Octahedral => {
                    meshopt::ffi::meshopt_decodeFilterOct(destination, self.count, self.stride)
                }
                Filter::Quaternion => {
                    meshopt::ffi::meshopt_decodeFilterQuat(destination, self.count, self.stride)
                }
                Filter::Exponential => {
                    meshopt::ffi::meshopt_decodeFilterExp(destination, self.count, self.stride)
                }
            }
        }
        let bytes: Vec<u8> = words.iter().flat_map(|w| w.to_ne_bytes()).collect();
        target.copy_from_slice(&bytes[..target.len()]);
        Ok(())
    }
}

/// Decodes every compressed view of `document` into its place in `buffers`.
pub(super) fn decode_views(
    document: &gltf::Document,
    buffers: &mut [gltf::buffer::Data],
    file: &str,
) -> Result<(), GltfError> {
    for view in document.views() {
        let Some(ext) = view
            .extensions()
            .and_then(|e| e.get(EXTENSION))
            .and_then(Value::as_object)
        else {
            continue;
        };
        let fail = |problem: String| GltfError::Invalid {
            file: file.to_string(),
            object: format!("buffer view {} ({EXTENSION})", view.index()),
            problem,
        };
        let compressed = parse(ext).map_err(fail)?;
        compressed.check().map_err(fail)?;
        let size = compressed
            .count
            .checked_mul(compressed.stride)
            .filter(|&n| n == view.length())
            .ok_or_else(|| {
                fail(format!(
                    "{} elements of {} bytes do not fill the view's byteLength {}",
                    compressed.count,
                    compressed.stride,
                    view.length()
                ))
            })?;
        let source_end = compressed
            .offset
            .checked_add(compressed.length)
            .filter(|&end| buffers.get(compressed.buffer).is_some_and(|b| end <= b.len()))
            .ok_or_else(|| fail("its stream lies outside its buffer".into()))?;
        let target = view.buffer().index();
        if target == compressed.buffer {
            return Err(fail("it decodes into the buffer its stream is in".into()));
        }
        let target_start = view.offset();
        let target_end = target_start
            .checked_add(size)
            .filter(|&end| end <= buffers[target].len())
            .ok_or_else(|| fail("it decodes past the end of its buffer".into()))?;
        let (source, destination) = if compressed.buffer < target {
            let (low, high) = buffers.split_at_mut(target);
            (
                &low[compressed.buffer].0[compressed.offset..source_end],
                &mut high[0].0[target_start..target_end],
            )
        } else {
            let (low, high) = buffers.split_at_mut(compressed.buffer);
            (
                &high[0].0[compressed.offset..source_end],
                &mut low[target].0[target_start..target_end],
            )
        };
        compressed.decode(source, destination).map_err(fail)?;
    }
    Ok(())
}
