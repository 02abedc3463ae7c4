//! What each property of a PLY header means to raggio, worked out once from the header
//! so that the body decoders ([`super::ascii`], [`super::binary`]) do no name lookups.
//!
//! The meanings are those of the sequential reader's `PropertyAccess` types in
//! [`super`]: a vertex's scalar `x y z nx ny nz` and uv pairs fill slots, its lists are
//! ignored; a face's `vertex_indices` (or `vertex_index`) list gives the polygon, its
//! other properties are ignored; every other element is parsed past. A header these
//! decoders would read differently from that reader gives `None`, and the file is then
//! read by the sequential reader, which also words every error.

use super::{slot, UV_NAMES};
use ply_rs_bw::ply::{Header, PropertyType, ScalarType};

/// What a property feeds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    /// Slot `i` of a vertex's values (see `super::Vertex`).
    Slot(usize),
    /// The face's polygon.
    Polygon,
    /// Nothing: parsed (and so checked) and dropped.
    Ignored,
}

/// A scalar type of the PLY format (Bourke's table), as the Rust type it reads into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Scalar {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Scalar {
    fn of(t: &ScalarType) -> Scalar {
        match t {
            ScalarType::Char => Scalar::I8,
            ScalarType::UChar => Scalar::U8,
            ScalarType::Short => Scalar::I16,
            ScalarType::UShort => Scalar::U16,
            ScalarType::Int => Scalar::I32,
            ScalarType::UInt => Scalar::U32,
            ScalarType::Float => Scalar::F32,
            ScalarType::Double => Scalar::F64,
        }
    }

    /// Bytes in a binary file.
    pub(super) fn size(self) -> usize {
        match self {
            Scalar::I8 | Scalar::U8 => 1,
            Scalar::I16 | Scalar::U16 => 2,
            Scalar::I32 | Scalar::U32 | Scalar::F32 => 4,
            Scalar::F64 => 8,
        }
    }

    pub(super) fn is_float(self) -> bool {
        matches!(self, Scalar::F32 | Scalar::F64)
    }
}

/// A property's type: a scalar, or a list of `(count, item)` types.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Ty {
    Scalar(Scalar),
    List(Scalar, Scalar),
}

/// One property: its type and role.
#[derive(Clone, Copy, Debug)]
pub(super) struct Prop {
    pub(super) ty: Ty,
    pub(super) role: Role,
}

/// What an element is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ElementKind {
    Vertex,
    Face,
    Other,
}

/// One element of the header, in file order.
#[derive(Clone, Debug)]
pub(super) struct Element {
    pub(super) kind: ElementKind,
    pub(super) count: usize,
    pub(super) props: Vec<Prop>,
}

/// The file's elements and which optional vertex attributes the mesh takes.
#[derive(Clone, Debug)]
pub(super) struct Layout {
    pub(super) elements: Vec<Element>,
    /// Whether the vertices have `nx ny nz` (all three).
    pub(super) normals: bool,
    /// The uv pair taken, as an index into [`UV_NAMES`].
    pub(super) uv: Option<usize>,
}

fn is_index_list(name: &str) -> bool {
    name == "vertex_indices" || name == "vertex_index"
}

/// The layout of `header`, or `None` where the sequential reader must decide: no
/// vertex element or no `x y z` (an error), a face element with other than one
/// polygon list, or polygon indices of a floating-point type (an error).
pub(super) fn layout(header: &Header) -> Option<Layout> {
    let vertex = header.elements.get("vertex")?;
    let has = |k: &str| vertex.properties.contains_key(k);
    if !(has("x") && has("y") && has("z")) {
        return None;
    }
    let mut elements = Vec::with_capacity(header.elements.len());
    for (name, def) in &header.elements {
        let kind = match name.as_str() {
            "vertex" => ElementKind::Vertex,
            "face" => ElementKind::Face,
            _ => ElementKind::Other,
        };
        let mut polygons = 0;
        let props = def
            .properties
            .iter()
            .map(|(pname, p)| {
                let ty = match &p.data_type {
                    PropertyType::Scalar(t) => Ty::Scalar(Scalar::of(t)),
                    PropertyType::List(c, t) => Ty::List(Scalar::of(c), Scalar::of(t)),
                };
                let role = match (kind, ty) {
                    (ElementKind::Vertex, Ty::Scalar(_)) => {
                        slot(pname).map_or(Role::Ignored, Role::Slot)
                    }
                    (ElementKind::Face, Ty::List(_, item)) if is_index_list(pname) => {
                        polygons += 1;
                        if item.is_float() {
                            // Never a polygon; counted so that the layout is refused.
                            polygons += 1;
                        }
                        Role::Polygon
                    }
                    _ => Role::Ignored,
                };
                Prop { ty, role }
            })
            .collect();
        if kind == ElementKind::Face && polygons != 1 {
            return None;
        }
        elements.push(Element {
            kind,
            count: def.count,
            props,
        });
    }
    Some(Layout {
        elements,
        normals: has("nx") && has("ny") && has("nz"),
        uv: UV_NAMES.iter().position(|(a, b)| has(a) && has(b)),
    })
}
