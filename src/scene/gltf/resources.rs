//! A glTF file's buffers and images, read by lightshow rather than by the gltf crate: URIs are
//! percent-decoded here (the crate panics on escapes that are not UTF-8), external files are
//! confined to the model's folder ([`ReadScope`]), read only when regular and never past their
//! declared length, and every allocation is charged to the load's [`MemoryBudget`] first. Each
//! distinct image source is decoded once, however many images name it.

use std::collections::HashMap;
use std::path::PathBuf;

use base64::Engine as _;

use super::GltfError;
use crate::files::{FileError, LoadOptions, MemoryBudget, ReadScope, read_regular, read_regular_exact};
use crate::scene::TexturePixels;
use crate::scene::decode::{GLTF_FORMATS, decode_texels};

/// The largest image file read from a URI; the decoded texels are bounded by the budget.
const MAX_IMAGE_FILE: u64 = 1 << 30;

/// Where a load reads from and what it may take.
pub(super) struct LoadContext<'a> {
    /// The file, as errors name it.
    pub(super) file: &'a str,
    /// Where its external references may resolve; `None`: it may name no external file.
    pub(super) scope: Option<ReadScope>,
    pub(super) budget: &'a MemoryBudget,
    pub(super) options: &'a LoadOptions,
}

/// The decoded images: each glTF image's texels (shared between images with one source) and
/// the index of its distinct source.
pub(super) struct Images {
    pub(super) pixels: Vec<TexturePixels>,
    pub(super) source_of: Vec<usize>,
}

/// An embedded `data:` URI's media type and bytes.
struct DataUri<'u> {
    mime: Option<&'u str>,
    bytes: Vec<u8>,
}

/// One distinct image source's encoded bytes, and what messages call it.
struct Encoded<'b> {
    label: String,
    format: Option<image::ImageFormat>,
    bytes: std::borrow::Cow<'b, [u8]>,
}

/// The bytes of a `data:` URI, if `uri` is one, with its media type.
fn data_uri<'u>(uri: &'u str, what: &str, ctx: &LoadContext<'_>) -> Option<Result<DataUri<'u>, GltfError>> {
    let rest = uri
        .get(..5)
        .filter(|scheme| scheme.eq_ignore_ascii_case("data:"))
        .map(|_| &uri[5..])?;
    let fail = |message: String| GltfError::Resource {
        file: ctx.file.to_string(),
        what: what.to_string(),
        message,
    };
    let Some((meta, payload)) = rest.split_once(',') else {
        return Some(Err(fail("its data: URI has no `,` before the data".into())));
    };
    let base64 = meta.len() >= 7 && meta[meta.len() - 7..].eq_ignore_ascii_case(";base64");
    let mime = if base64 { &meta[..meta.len() - 7] } else { meta };
    let mime = (!mime.is_empty()).then_some(mime);
    let decoded_len = if base64 {
        payload.len() / 4 * 3 + 3
    } else {
        payload.len()
    };
    if let Err(e) = ctx
        .budget
        .charge(decoded_len as u64, || format!("{what}'s data: URI"))
    {
        return Some(Err(fail(e.to_string())));
    }
    let bytes = if base64 {
        let engine = base64::engine::GeneralPurpose::new(
            &base64::alphabet::STANDARD,
            base64::engine::GeneralPurposeConfig::new()
                .with_decode_padding_mode(base64::engine::DecodePaddingMode::Indifferent),
        );
        engine
            .decode(payload.trim_end())
            .map_err(|e| fail(format!("its data: URI is not valid base64: {e}")))
    } else {
        crate::files::percent_decode_bytes(payload).map_err(|e| fail(format!("its data: URI: {e}")))
    };
    Some(bytes.map(|bytes| DataUri { mime, bytes }))
}

/// The file an external URI names, confined to the scope.
fn external(uri: &str, what: &str, ctx: &LoadContext<'_>) -> Result<PathBuf, GltfError> {
    let file_error = |e: FileError| GltfError::Resource {
        file: ctx.file.to_string(),
        what: what.to_string(),
        message: match &e {
            FileError::Io { source, .. } if source.kind() == std::io::ErrorKind::NotFound => {
                format!("{e} (is the file next to the model, spelled as its URI says?)")
            }
            _ => e.to_string(),
        },
    };
    let scope = ctx.scope.as_ref().ok_or_else(|| GltfError::Resource {
        file: ctx.file.to_string(),
        what: what.to_string(),
        message: format!(
            "`{uri}` names an external file, and this model was loaded from memory with no folder"
        ),
    })?;
    scope.resolve_uri(uri).map_err(file_error)
}

/// Every buffer's bytes: the GLB's binary chunk, a `data:` URI or a confined external file,
/// each at least its declared `byteLength` (padded to four bytes as the gltf crate does).
pub(super) fn buffers(
    document: &gltf::Document,
    mut blob: Option<Vec<u8>>,
    ctx: &LoadContext<'_>,
) -> Result<Vec<gltf::buffer::Data>, GltfError> {
    let mut out = Vec::with_capacity(document.buffers().len());
    for buffer in document.buffers() {
        let what = format!("buffer {}", buffer.index());
        let declared = buffer.length() as u64;
        let fail = |message: String| GltfError::Resource {
            file: ctx.file.to_string(),
            what: what.clone(),
            message,
        };
        let mut data = match buffer.source() {
            // No URI, and marked as room for decoded meshopt views (the GLB's chunk, if
            // any, is another buffer's).
            gltf::buffer::Source::Bin if super::meshopt::is_fallback(&buffer) => {
                super::meshopt::fallback_bytes(declared, &what, ctx)?
            }
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| fail("it names the GLB binary chunk, which the file does not have".into()))?,
            gltf::buffer::Source::Uri(uri) => match data_uri(uri, &what, ctx) {
                Some(result) => result?.bytes,
                None => {
                    let path = external(uri, &what, ctx)?;
                    ctx.budget
                        .charge(declared, || format!("{what} (`{uri}`)"))
                        .map_err(|e| fail(e.to_string()))?;
                    read_regular_exact(&path, declared).map_err(|e| fail(e.to_string()))?
                }
            },
        };
        if (data.len() as u64) < declared {
            return Err(fail(format!(
                "it holds {} bytes where its byteLength says {declared}",
                data.len()
            )));
        }
        while data.len() % 4 != 0 {
            data.push(0);
        }
        out.push(gltf::buffer::Data(data));
    }
    Ok(out)
}

/// Where one image's encoded bytes come from, as the key that finds images of one source.
#[derive(Hash, PartialEq, Eq)]
enum SourceKey {
    File(PathBuf),
    View(usize),
    Data(usize),
}

/// The format a MIME type names (glTF allows PNG and JPEG).
fn format_of(mime: Option<&str>) -> Option<image::ImageFormat> {
    match mime {
        Some("image/png") => Some(image::ImageFormat::Png),
        Some("image/jpeg") => Some(image::ImageFormat::Jpeg),
        _ => None,
    }
}

/// Every image decoded, each distinct source once (on up to as many threads as there are cores:
/// decoding is most of a textured model's import).
pub(super) fn images(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    ctx: &LoadContext<'_>,
) -> Result<Images, GltfError> {
    // Encoded bytes per distinct source (with what messages call it), in order of first use.
    let mut sources: Vec<Encoded<'_>> = Vec::new();
    let mut by_key: HashMap<SourceKey, usize> = HashMap::new();
    let mut source_of = Vec::with_capacity(document.images().len());
    for image in document.images() {
        let i = image.index();
        let what = match image.name() {
            Some(name) => format!("image {i} (`{name}`)"),
            None => format!("image {i}"),
        };
        let fail = |message: String| GltfError::Image {
            file: ctx.file.to_string(),
            image: i,
            problem: message,
        };
        let (key, entry) = match image.source() {
            gltf::image::Source::View { view, mime_type } => {
                let bytes = buffers
                    .get(view.buffer().index())
                    .and_then(|b| b.0.get(view.offset()..view.offset().checked_add(view.length())?))
                    .ok_or_else(|| fail("its bufferView runs past its buffer".into()))?;
                (
                    SourceKey::View(view.index()),
                    Encoded {
                        label: format!("bufferView {}", view.index()),
                        format: format_of(Some(mime_type)),
                        bytes: std::borrow::Cow::Borrowed(bytes),
                    },
                )
            }
            gltf::image::Source::Uri { uri, mime_type } => match data_uri(uri, &what, ctx) {
                Some(result) => {
                    let data = result?;
                    (
                        SourceKey::Data(i),
                        Encoded {
                            label: "its data: URI".into(),
                            format: format_of(data.mime.or(mime_type)),
                            bytes: std::borrow::Cow::Owned(data.bytes),
                        },
                    )
                }
                None => {
                    let path = external(uri, &what, ctx)?;
                    if let Some(&s) = by_key.get(&SourceKey::File(path.clone())) {
                        source_of.push(s);
                        continue;
                    }
                    let limit = MAX_IMAGE_FILE.min(ctx.budget.remaining());
                    let bytes = read_regular(
                        &path,
                        limit,
                        "an image file's limit, or what is left of the load's budget",
                    )
                    .map_err(|e| fail(e.to_string()))?;
                    ctx.budget
                        .charge(bytes.len() as u64, || format!("{what}'s file"))
                        .map_err(|e| fail(e.to_string()))?;
                    (
                        SourceKey::File(path),
                        Encoded {
                            label: format!("`{uri}`"),
                            format: format_of(mime_type),
                            bytes: std::borrow::Cow::Owned(bytes),
                        },
                    )
                }
            },
        };
        let s = *by_key.entry(key).or_insert_with(|| {
            sources.push(entry);
            sources.len() - 1
        });
        source_of.push(s);
    }
    let decoded = decode_all(&sources, ctx);
    // Every image's index into the decoded sources, and its texels (shared).
    let first_image_of_source: Vec<usize> = {
        let mut first = vec![usize::MAX; sources.len()];
        for (image, &s) in source_of.iter().enumerate().rev() {
            first[s] = image;
        }
        first
    };
    let mut pixels = Vec::with_capacity(source_of.len());
    for &s in &source_of {
        match &decoded[s] {
            Ok(p) => pixels.push(p.clone()),
            Err(problem) => {
                return Err(GltfError::Image {
                    file: ctx.file.to_string(),
                    image: first_image_of_source[s],
                    problem: format!("{}: {problem}", sources[s].label),
                });
            }
        }
    }
    Ok(Images { pixels, source_of })
}

type Decoded = Result<TexturePixels, String>;

/// Decodes every source, on threads; after a failure the rest are not decoded.
fn decode_all(sources: &[Encoded<'_>], ctx: &LoadContext<'_>) -> Vec<Decoded> {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let decode = |e: &Encoded<'_>| {
        let name = format!("{} of {}", e.label, ctx.file);
        decode_texels(
            &e.bytes,
            e.format,
            GLTF_FORMATS,
            &name,
            ctx.budget,
            ctx.options.lenient_images,
        )
    };
    let threads = std::thread::available_parallelism()
        .map_or(1, std::num::NonZeroUsize::get)
        .min(sources.len());
    if threads <= 1 {
        let mut out = Vec::with_capacity(sources.len());
        for s in sources {
            let d = decode(s);
            let failed = d.is_err();
            out.push(d);
            if failed {
                break;
            }
        }
        out.resize_with(sources.len(), || {
            Err("not decoded after an earlier failure".into())
        });
        return out;
    }
    let next = AtomicUsize::new(0);
    let failed = AtomicBool::new(false);
    let mut decoded: Vec<Decoded> = (0..sources.len())
        .map(|_| Err("not decoded after an earlier failure".into()))
        .collect();
    std::thread::scope(|scope| {
        let workers: Vec<_> = (0..threads)
            .map(|_| {
                scope.spawn(|| {
                    let mut done = Vec::new();
                    loop {
                        // Checked before taking an index, so that every index taken is
                        // decoded and the first failure is the one reported.
                        if failed.load(Ordering::Relaxed) {
                            return done;
                        }
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        if i >= sources.len() {
                            return done;
                        }
                        let result = decode(&sources[i]);
                        if result.is_err() {
                            failed.store(true, Ordering::Relaxed);
                        }
                        done.push((i, result));
                    }
                })
            })
            .collect();
        for worker in workers {
            // A decoder's panic is the caller's, as it would be without the threads.
            let done = worker
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            for (i, result) in done {
                decoded[i] = result;
            }
        }
    });
    // The first failure in source order is the one reported, as without threads.
    decoded
}
