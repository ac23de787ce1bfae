//! One frame as a VTK XML PolyData file (`.vtp`): the nodes as vertex cells with point-data
//! arrays, uncompressed inline binary (the only XML encoding of vtkio 0.6 that VTK reads back).

use std::path::Path;

use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, ElementType, IOBuffer, PolyDataPiece,
    Version, VertexNumbers, Vtk,
};

use super::atomic::write_atomic;

/// Values of a point-data array.
#[derive(Clone, Debug, PartialEq)]
pub enum Values {
    /// 64-bit floats, `components` per node.
    F64(Vec<f64>),
    /// Unsigned integers (ids, counts).
    U32(Vec<u32>),
    /// Flags (0 or 1).
    U8(Vec<u8>),
}

/// The first value of `fields` (node-major) that is not finite, said as "field `u` is NaN at
/// node 17"; `None` if all are finite.
pub fn first_non_finite_field(fields: &[Field]) -> Option<String> {
    fields.iter().find_map(|field| {
        let Values::F64(values) = &field.values else {
            return None;
        };
        let k = values.iter().position(|v| !v.is_finite())?;
        let node = k / field.components.max(1) as usize;
        Some(format!(
            "field `{}` is {} at node {node}",
            field.name, values[k]
        ))
    })
}

/// A named point-data array.
#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    /// Array name as ParaView shows it.
    pub name: String,
    /// Components per node (1 scalar, 3 vector).
    pub components: u32,
    /// Values, node-major.
    pub values: Values,
}

impl Field {
    /// A scalar float field.
    pub fn scalar(name: &str, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values: Values::F64(values),
        }
    }

    /// An unsigned integer field.
    pub fn count(name: &str, values: Vec<u32>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values: Values::U32(values),
        }
    }

    /// A vector field, padded to 3 components (`z = 0` in 2D).
    pub fn vector<const D: usize>(name: &str, values: &[nodal_core::Point<D>]) -> Self {
        Self {
            name: name.into(),
            components: 3,
            values: Values::F64(coordinates(values)),
        }
    }

    /// A 0/1 flag field.
    pub fn flag(name: &str, values: Vec<u8>) -> Self {
        Self {
            name: name.into(),
            components: 1,
            values: Values::U8(values),
        }
    }
}

/// Node coordinates padded to 3 components (`z = 0` in 2D), as VTK wants them.
pub fn coordinates<const D: usize>(points: &[nodal_core::Point<D>]) -> Vec<f64> {
    let mut xyz = Vec::with_capacity(3 * points.len());
    for p in points {
        for a in 0..3 {
            xyz.push(if a < D { p[a] } else { 0.0 });
        }
    }
    xyz
}

/// Encodes a frame of `xyz.len() / 3` nodes with `fields` as `.vtp` XML bytes.
pub fn encode_frame(
    title: &str,
    xyz: Vec<f64>,
    fields: Vec<Field>,
) -> Result<Vec<u8>, vtkio::Error> {
    let n = xyz.len() / 3;
    let point = fields
        .into_iter()
        .map(|f| {
            let data = match f.values {
                Values::F64(v) => IOBuffer::F64(v),
                Values::U32(v) => IOBuffer::U32(v),
                Values::U8(v) => IOBuffer::U8(v),
            };
            Attribute::DataArray(DataArray {
                name: f.name,
                elem: if f.components == 1 {
                    ElementType::Scalars {
                        num_comp: 1,
                        lookup_table: None,
                    }
                } else {
                    ElementType::Generic(f.components)
                },
                data,
            })
        })
        .collect();
    let vtk = Vtk {
        version: Version::new((1, 0)),
        title: title.into(),
        byte_order: ByteOrder::LittleEndian,
        file_path: None,
        data: DataSet::inline(PolyDataPiece {
            points: IOBuffer::F64(xyz),
            verts: Some(VertexNumbers::XML {
                connectivity: (0..n as u64).collect(),
                offsets: (1..=n as u64).collect(),
            }),
            data: Attributes {
                point,
                cell: Vec::new(),
            },
            ..Default::default()
        }),
    };
    let mut bytes = Vec::new();
    vtk.write_xml(&mut bytes)?;
    Ok(bytes)
}

/// Writes a frame atomically to `path`.
pub fn write_frame(
    path: &Path,
    title: &str,
    xyz: Vec<f64>,
    fields: Vec<Field>,
) -> anyhow::Result<()> {
    if let Some(k) = xyz.iter().position(|v| !v.is_finite()) {
        anyhow::bail!(
            "{}: not written: the position is {} at node {}",
            path.display(),
            xyz[k],
            k / 3
        );
    }
    if let Some(what) = first_non_finite_field(&fields) {
        anyhow::bail!("{}: not written: {what}", path.display());
    }
    let bytes = encode_frame(title, xyz, fields)
        .map_err(|e| anyhow::anyhow!("{}: cannot encode the VTK frame: {e}", path.display()))?;
    write_atomic(path, &bytes).map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}
