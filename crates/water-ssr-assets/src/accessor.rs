//! Reading glTF accessors with every offset, stride and type checked first. The gltf
//! crate's own reader asserts (panics) on a stride smaller than the element or an
//! unexpected component type, so user files are read here instead.

use gltf::accessor::{DataType, Dimensions};

use crate::error::ModelErrorKind;

/// What an accessor may hold to be read as an attribute.
pub struct Expect {
    /// Allowed dimensions.
    pub dims: &'static [Dimensions],
    /// Allowed component types; integer types must be `normalized` unless `integers` is set.
    pub types: &'static [DataType],
    /// Read integers as plain values (indices) rather than normalized fractions.
    pub integers: bool,
}

/// Flat components of an accessor, converted to f32, and the components per element.
pub struct Components {
    /// `count * dims` values.
    pub values: Vec<f32>,
    /// Components per element.
    pub dims: usize,
}

fn invalid(what: &str, problem: String) -> ModelErrorKind {
    ModelErrorKind::Invalid { what: what.to_owned(), problem }
}

/// Reads `accessor` (checked against `expect`) from `buffers` as f32 components.
pub fn read(accessor: &gltf::Accessor, buffers: &[Vec<u8>], what: &str, expect: &Expect) -> Result<Components, ModelErrorKind> {
    let dims = accessor.dimensions().multiplicity();
    let values = read_as(accessor, buffers, what, expect, |layout, b| layout.component(b))?;
    Ok(Components { values, dims })
}

/// Reads an index accessor: scalars of u8, u16 or u32.
pub fn read_indices(accessor: &gltf::Accessor, buffers: &[Vec<u8>], what: &str) -> Result<Vec<u32>, ModelErrorKind> {
    let expect = Expect { dims: &[Dimensions::Scalar], types: &[DataType::U8, DataType::U16, DataType::U32], integers: true };
    read_as(accessor, buffers, what, &expect, |layout, b| layout.index(b))
}

fn read_as<T: Copy + Default>(
    accessor: &gltf::Accessor,
    buffers: &[Vec<u8>],
    what: &str,
    expect: &Expect,
    conv: impl Fn(&Layout, &[u8]) -> T + Copy,
) -> Result<Vec<T>, ModelErrorKind> {
    let (dims, ty) = (accessor.dimensions(), accessor.data_type());
    if !expect.dims.contains(&dims) || !expect.types.contains(&ty) {
        return Err(invalid(what, format!("has type {dims:?} of {ty:?}, expected one of {:?} of {:?}", expect.dims, expect.types)));
    }
    if !expect.integers && ty != DataType::F32 && !accessor.normalized() {
        return Err(invalid(what, format!("holds {ty:?} components that are not normalized")));
    }
    let layout = Layout { dims: dims.multiplicity(), ty };
    let count = accessor.count();
    let mut values = match accessor.view() {
        Some(view) => {
            let bytes = view_bytes(&view, buffers, what)?;
            let stride = view.stride().unwrap_or(layout.elem_size());
            layout.read(bytes, accessor.offset(), stride, count, what, conv)?
        }
        None => vec![T::default(); count * layout.dims],
    };
    if let Some(sparse) = accessor.sparse() {
        apply_sparse(&sparse, &layout, &mut values, count, buffers, what, conv)?;
    }
    Ok(values)
}

fn view_bytes<'b>(view: &gltf::buffer::View, buffers: &'b [Vec<u8>], what: &str) -> Result<&'b [u8], ModelErrorKind> {
    let buffer = buffers.get(view.buffer().index()).ok_or_else(|| invalid(what, "refers to a missing buffer".into()))?;
    let end = view.offset().checked_add(view.length());
    end.and_then(|end| buffer.get(view.offset()..end)).ok_or_else(|| {
        invalid(
            what,
            format!(
                "buffer view {} (bytes {}..{}) reaches past the end of buffer {} ({} bytes)",
                view.index(),
                view.offset(),
                view.offset().saturating_add(view.length()),
                view.buffer().index(),
                buffer.len()
            ),
        )
    })
}

struct Layout {
    dims: usize,
    ty: DataType,
}

impl Layout {
    fn elem_size(&self) -> usize {
        self.dims * self.ty.size()
    }

    /// `count` elements starting at `offset`, `stride` bytes apart, all inside `bytes`.
    fn read<T>(
        &self,
        bytes: &[u8],
        offset: usize,
        stride: usize,
        count: usize,
        what: &str,
        conv: impl Fn(&Layout, &[u8]) -> T,
    ) -> Result<Vec<T>, ModelErrorKind> {
        if count == 0 {
            return Ok(Vec::new());
        }
        if stride < self.elem_size() {
            return Err(invalid(what, format!("byte stride {stride} is smaller than its {}-byte elements", self.elem_size())));
        }
        let end = stride.checked_mul(count - 1).and_then(|s| s.checked_add(offset)).and_then(|s| s.checked_add(self.elem_size()));
        if end.is_none_or(|end| end > bytes.len()) {
            return Err(invalid(
                what,
                format!(
                    "{count} elements of {} bytes, {stride} apart from offset {offset}, do not fit its {}-byte buffer view",
                    self.elem_size(),
                    bytes.len()
                ),
            ));
        }
        let size = self.ty.size();
        let mut values = Vec::with_capacity(count * self.dims);
        for e in 0..count {
            let start = offset + e * stride;
            values.extend((0..self.dims).map(|c| conv(self, &bytes[start + c * size..start + (c + 1) * size])));
        }
        Ok(values)
    }

    /// An unsigned integer component.
    fn index(&self, b: &[u8]) -> u32 {
        match self.ty {
            DataType::U8 => b[0].into(),
            DataType::U16 => u16::from_le_bytes([b[0], b[1]]).into(),
            _ => u32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        }
    }

    /// A float or normalized-integer component.
    fn component(&self, b: &[u8]) -> f32 {
        let raw = match self.ty {
            DataType::I8 => i8::from_le_bytes([b[0]]) as f32,
            DataType::U8 => b[0] as f32,
            DataType::I16 => i16::from_le_bytes([b[0], b[1]]) as f32,
            DataType::U16 => u16::from_le_bytes([b[0], b[1]]) as f32,
            DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
            DataType::F32 => return f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
        };
        // The glTF spec's normalized-integer conversions.
        match self.ty {
            DataType::I8 => (raw / 127.0).max(-1.0),
            DataType::U8 => raw / 255.0,
            DataType::I16 => (raw / 32767.0).max(-1.0),
            _ => raw / 65535.0,
        }
    }
}

fn apply_sparse<T: Copy>(
    sparse: &gltf::accessor::sparse::Sparse,
    layout: &Layout,
    values: &mut [T],
    count: usize,
    buffers: &[Vec<u8>],
    what: &str,
    conv: impl Fn(&Layout, &[u8]) -> T,
) -> Result<(), ModelErrorKind> {
    use gltf::accessor::sparse::IndexType;
    let n = sparse.count();
    if n > count {
        return Err(invalid(what, format!("has {n} sparse values for {count} elements")));
    }
    let idx = sparse.indices();
    let ity = match idx.index_type() {
        IndexType::U8 => DataType::U8,
        IndexType::U16 => DataType::U16,
        IndexType::U32 => DataType::U32,
    };
    let index_layout = Layout { dims: 1, ty: ity };
    let idx_bytes = view_bytes(&idx.view(), buffers, what)?;
    let indices = index_layout.read(idx_bytes, idx.offset(), index_layout.elem_size(), n, what, |l, b| l.index(b))?;
    let vals = sparse.values();
    let val_bytes = view_bytes(&vals.view(), buffers, what)?;
    let replacement = layout.read(val_bytes, vals.offset(), layout.elem_size(), n, what, conv)?;
    for (k, &i) in indices.iter().enumerate() {
        let i = i as usize;
        if i >= count {
            return Err(invalid(what, format!("sparse index {i} is out of range for {count} elements")));
        }
        values[i * layout.dims..(i + 1) * layout.dims].copy_from_slice(&replacement[k * layout.dims..(k + 1) * layout.dims]);
    }
    Ok(())
}
