//! Reading glTF accessors ourselves rather than through the gltf crate's typed readers: every
//! component type (with or without normalization, which KHR_mesh_quantization allows for
//! positions, normals and texture coordinates), interleaved byte strides, matrix column
//! padding, accessors without a buffer view (zeros) and sparse substitution, with every
//! range checked against its buffer before anything is allocated.

use gltf::accessor::{DataType, Dimensions};

use super::GltfError;

/// The most elements one accessor may have: beyond it a file is refused before allocating.
pub const MAX_ELEMENTS: usize = 1 << 26;

/// The model's buffers, and where errors say they come from.
pub(super) struct Buffers<'a> {
    pub(super) data: &'a [gltf::buffer::Data],
    pub(super) file: &'a str,
    /// The load's memory, charged before each accessor's values are allocated.
    pub(super) budget: &'a crate::files::MemoryBudget,
}

fn component_size(t: DataType) -> usize {
    match t {
        DataType::I8 | DataType::U8 => 1,
        DataType::I16 | DataType::U16 => 2,
        DataType::U32 | DataType::F32 => 4,
    }
}

fn components(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 | Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

/// Bytes of one element, with the column padding glTF requires for matrices of 1- and
/// 2-byte components (each column starts on a 4-byte boundary).
fn element_layout(t: DataType, d: Dimensions) -> (usize, Vec<usize>) {
    let size = component_size(t);
    let (columns, rows) = match d {
        Dimensions::Mat2 => (2, 2),
        Dimensions::Mat3 => (3, 3),
        Dimensions::Mat4 => (4, 4),
        other => (1, components(other)),
    };
    let column_bytes = if columns > 1 {
        (rows * size).next_multiple_of(4)
    } else {
        rows * size
    };
    let offsets = (0..columns)
        .flat_map(|c| (0..rows).map(move |r| c * column_bytes + r * size))
        .collect();
    (columns * column_bytes, offsets)
}

/// One component at `bytes`, as f32 (normalized integers to [0, 1] or [−1, 1]).
fn component(bytes: &[u8], t: DataType, normalized: bool) -> f32 {
    match t {
        DataType::I8 => {
            let v = f32::from(bytes[0] as i8);
            if normalized { (v / 127.0).max(-1.0) } else { v }
        }
        DataType::U8 => {
            let v = f32::from(bytes[0]);
            if normalized { v / 255.0 } else { v }
        }
        DataType::I16 => {
            let v = f32::from(i16::from_le_bytes([bytes[0], bytes[1]]));
            if normalized { (v / 32767.0).max(-1.0) } else { v }
        }
        DataType::U16 => {
            let v = f32::from(u16::from_le_bytes([bytes[0], bytes[1]]));
            if normalized { v / 65535.0 } else { v }
        }
        DataType::U32 => u32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]) as f32,
        DataType::F32 => f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]]),
    }
}

/// The bytes of a buffer view, checked against its buffer.
fn view_bytes<'b>(
    view: &gltf::buffer::View<'_>,
    buffers: &'b Buffers<'_>,
    what: &str,
) -> Result<&'b [u8], GltfError> {
    let buffer = buffers
        .data
        .get(view.buffer().index())
        .ok_or_else(|| GltfError::Accessor {
            file: buffers.file.to_string(),
            accessor: what.to_string(),
            problem: format!(
                "its buffer view names buffer {}, which is missing",
                view.buffer().index()
            ),
        })?;
    let (start, len) = (view.offset(), view.length());
    let end = start
        .checked_add(len)
        .filter(|&e| e <= buffer.len())
        .ok_or_else(|| GltfError::Accessor {
            file: buffers.file.to_string(),
            accessor: what.to_string(),
            problem: format!(
                "buffer view {} spans bytes {start}..{} of a {}-byte buffer",
                view.index(),
                start.saturating_add(len),
                buffer.len()
            ),
        })?;
    Ok(&buffer[start..end])
}

/// Reads `accessor` as floats, `components` per element, after checking every element lies
/// in its buffer view.
pub(super) fn read_floats(
    accessor: &gltf::Accessor<'_>,
    buffers: &Buffers<'_>,
    what: &str,
) -> Result<Vec<f32>, GltfError> {
    let bad = |problem: String| GltfError::Accessor {
        file: buffers.file.to_string(),
        accessor: format!("{what} (accessor {})", accessor.index()),
        problem,
    };
    let count = accessor.count();
    if count > MAX_ELEMENTS {
        return Err(bad(format!(
            "{count} elements, more than the {MAX_ELEMENTS} lightshow reads"
        )));
    }
    let (t, d) = (accessor.data_type(), accessor.dimensions());
    let n = components(d);
    let (element, offsets) = element_layout(t, d);
    buffers
        .budget
        .charge_items(count * n, std::mem::size_of::<f32>(), || {
            format!("{what} (accessor {}, {count} elements)", accessor.index())
        })
        .map_err(|e| bad(e.to_string()))?;
    let mut out = vec![0.0f32; count * n];
    if let Some(view) = accessor.view() {
        let bytes = view_bytes(&view, buffers, what)?;
        let stride = view.stride().unwrap_or(element);
        if stride < element {
            return Err(bad(format!(
                "byte stride {stride} is smaller than its {element}-byte elements"
            )));
        }
        let start = accessor.offset();
        if count > 0 {
            let last = start
                .checked_add(
                    stride
                        .checked_mul(count - 1)
                        .ok_or_else(|| bad("its size overflows".into()))?,
                )
                .and_then(|l| l.checked_add(element))
                .filter(|&l| l <= bytes.len());
            if last.is_none() {
                return Err(bad(format!(
                    "{count} elements of {element} bytes every {stride} from byte {start} leave its {}-byte buffer view",
                    bytes.len()
                )));
            }
        }
        let size = component_size(t);
        for i in 0..count {
            let base = start + i * stride;
            for (c, &o) in offsets.iter().enumerate() {
                out[i * n + c] = component(&bytes[base + o..base + o + size], t, accessor.normalized());
            }
        }
    }
    if let Some(sparse) = accessor.sparse() {
        let k = sparse.count();
        if k > count {
            return Err(bad(format!("{k} sparse values for {count} elements")));
        }
        let indices = sparse.indices();
        let index_bytes = view_bytes(&indices.view(), buffers, what)?;
        let index_size = match indices.index_type() {
            gltf::accessor::sparse::IndexType::U8 => 1,
            gltf::accessor::sparse::IndexType::U16 => 2,
            gltf::accessor::sparse::IndexType::U32 => 4,
        };
        let values = sparse.values();
        let value_bytes = view_bytes(&values.view(), buffers, what)?;
        // Offsets come from the file: overflow is a refusal, not a wrap.
        let need = |offset: usize, size: usize| k.checked_mul(size).and_then(|n| n.checked_add(offset));
        let (need_i, need_v) = (need(indices.offset(), index_size), need(values.offset(), element));
        if need_i.is_none_or(|n| n > index_bytes.len()) || need_v.is_none_or(|n| n > value_bytes.len()) {
            return Err(bad("its sparse indices or values leave their buffer views".into()));
        }
        let size = component_size(t);
        for s in 0..k {
            let at = indices.offset() + s * index_size;
            let index = match index_size {
                1 => usize::from(index_bytes[at]),
                2 => usize::from(u16::from_le_bytes([index_bytes[at], index_bytes[at + 1]])),
                _ => u32::from_le_bytes([
                    index_bytes[at],
                    index_bytes[at + 1],
                    index_bytes[at + 2],
                    index_bytes[at + 3],
                ]) as usize,
            };
            if index >= count {
                return Err(bad(format!("sparse index {index} is past its {count} elements")));
            }
            let base = values.offset() + s * element;
            for (c, &o) in offsets.iter().enumerate() {
                out[index * n + c] =
                    component(&value_bytes[base + o..base + o + size], t, accessor.normalized());
            }
        }
    }
    // Positions, normals, morph targets, weights, key times and values alike: an infinite or
    // NaN value poisons every bound, matrix and pixel it reaches.
    if let Some(i) = out.iter().position(|v| !v.is_finite()) {
        return Err(bad(format!(
            "element {} component {} is {}: every value must be finite",
            i / n.max(1),
            i % n.max(1),
            out[i]
        )));
    }
    Ok(out)
}

/// Reads `accessor` as elements of exactly `N` components.
pub(super) fn read_vectors<const N: usize>(
    accessor: &gltf::Accessor<'_>,
    buffers: &Buffers<'_>,
    what: &str,
) -> Result<Vec<[f32; N]>, GltfError> {
    let n = components(accessor.dimensions());
    if n != N {
        return Err(GltfError::Accessor {
            file: buffers.file.to_string(),
            accessor: format!("{what} (accessor {})", accessor.index()),
            problem: format!("it has {n} components per element; {N} were expected"),
        });
    }
    let flat = read_floats(accessor, buffers, what)?;
    Ok(flat
        .chunks_exact(N)
        .map(|c| std::array::from_fn(|i| c[i]))
        .collect())
}

/// Reads an accessor of 3 or 4 components as RGBA (alpha 1 for RGB): COLOR_0.
pub(super) fn read_colours(
    accessor: &gltf::Accessor<'_>,
    buffers: &Buffers<'_>,
) -> Result<Vec<[f32; 4]>, GltfError> {
    match components(accessor.dimensions()) {
        3 => Ok(read_vectors::<3>(accessor, buffers, "COLOR_0")?
            .into_iter()
            .map(|[r, g, b]| [r, g, b, 1.0])
            .collect()),
        _ => read_vectors::<4>(accessor, buffers, "COLOR_0"),
    }
}

/// Reads integer indices (u8, u16 or u32 scalars).
pub(super) fn read_indices(
    accessor: &gltf::Accessor<'_>,
    buffers: &Buffers<'_>,
) -> Result<Vec<u32>, GltfError> {
    if !matches!(accessor.data_type(), DataType::U8 | DataType::U16 | DataType::U32)
        || accessor.dimensions() != Dimensions::Scalar
        || accessor.normalized()
    {
        return Err(GltfError::Accessor {
            file: buffers.file.to_string(),
            accessor: format!("indices (accessor {})", accessor.index()),
            problem: "indices must be unnormalized u8, u16 or u32 scalars".into(),
        });
    }
    Ok(read_floats(accessor, buffers, "indices")?
        .into_iter()
        .map(|v| v as u32)
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn components_convert_as_the_spec_says() {
        assert_eq!(component(&[255], DataType::U8, true), 1.0);
        assert_eq!(component(&[0x81], DataType::I8, true), -1.0);
        assert_eq!(component(&[0x80], DataType::I8, true), -1.0, "−128 clamps to −1");
        assert_eq!(component(&[127], DataType::I8, true), 1.0);
        assert_eq!(component(&[0xff, 0xff], DataType::U16, true), 1.0);
        assert_eq!(component(&[0x01, 0x80], DataType::I16, true), -1.0);
        assert_eq!(component(&[7], DataType::U8, false), 7.0);
        assert_eq!(component(&[0, 0, 0x80, 0x3f], DataType::F32, false), 1.0);
        assert_eq!(component(&[1, 1, 0, 0], DataType::U32, false), 257.0);
    }

    #[test]
    fn matrix_columns_are_padded_to_four_bytes() {
        let (size, offsets) = element_layout(DataType::U8, Dimensions::Mat3);
        assert_eq!(size, 12);
        assert_eq!(offsets, vec![0, 1, 2, 4, 5, 6, 8, 9, 10]);
        let (size, offsets) = element_layout(DataType::I16, Dimensions::Mat2);
        assert_eq!(size, 8);
        assert_eq!(offsets, vec![0, 2, 4, 6]);
        let (size, _) = element_layout(DataType::F32, Dimensions::Mat4);
        assert_eq!(size, 64);
        assert_eq!(
            element_layout(DataType::U16, Dimensions::Vec3).0,
            6,
            "no padding outside matrices"
        );
    }
}
