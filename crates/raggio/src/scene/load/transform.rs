//! `transform = [ … ]`: affine transforms of objects, groups and named shapes (RTFGU
//! ch. 20–21). The operations apply in the order written.

use super::{allow_all, Result};
use crate::math::{Conditioning, Transform, Vec3};
use crate::scene::error::SceneError;
use crate::scene::node::{Node, Value};
use crate::scene::reader::{join, Fields};
use crate::scene::Source;

const OVERFLOW: &str = "its matrix or determinant is beyond the largest 64-bit float \
    (about 1.8e308); use smaller scale factors or translations";

const OPS: &[&str] = &[
    "translate",
    "scale",
    "rotate_x",
    "rotate_y",
    "rotate_z",
    "rotate",
    "shear",
];

/// The `transform` key of the table `f`, if present.
pub(super) fn transform(file: &Source, f: &Fields) -> Result<Option<Transform>> {
    let Some(node) = f.get("transform") else {
        return Ok(None);
    };
    let path = join(&f.path, "transform");
    let Value::Array(items) = &node.value else {
        return Err(f.error(
            "transform",
            node,
            format!(
                "expected an array of operations such as [{{ rotate_y = 30 }}, {{ translate = [1, 0, 0] }}], found {}",
                node.value.type_name()
            ),
        ));
    };
    let mut total = Transform::IDENTITY;
    for (i, item) in items.iter().enumerate() {
        let op_path = format!("{path}[{i}]");
        let op = operation(file, &op_path, item)?;
        total = total.then(&op);
        // Past infinity nothing comes back: the operation where it happens is named.
        if !total
            .m
            .iter()
            .chain(&total.inv)
            .flatten()
            .all(|x| x.is_finite())
        {
            return Err(SceneError::new(
                file,
                Some(item.pos),
                Some(&op_path),
                format!("the transform overflows here: {OVERFLOW}"),
            ));
        }
    }
    let msg = match total.conditioning() {
        Conditioning::Good => return Ok(Some(total)),
        Conditioning::Overflow => format!("the transform overflows: {OVERFLOW}"),
        Conditioning::Underflow => "the transform underflows: its determinant is below the \
            smallest 64-bit float (about 1e-308); use larger scale factors"
            .to_owned(),
        Conditioning::Singular => {
            "singular transform: the operations together flatten space (determinant ≈ 0)".to_owned()
        }
    };
    Err(f.error("transform", node, msg))
}

fn operation(file: &Source, path: &str, node: &Node) -> Result<Transform> {
    let f = Fields::new(file, path, node, OPS)?;
    let keys = allow_all(node);
    let [key] = keys[..] else {
        let msg = if keys.is_empty() {
            format!("empty operation; expected one of: {}", OPS.join(", "))
        } else {
            format!(
                "one operation per table, found {}; write them as separate array elements",
                keys.join(", ")
            )
        };
        return Err(SceneError::new(file, Some(node.pos), Some(path), msg));
    };
    let value = f.get(key).unwrap_or(node);
    let singular = |what: &str| f.error(key, value, format!("singular transform: {what}"));
    match key {
        "translate" => Ok(Transform::translate(f.required(key, f.vec3(key)?)?)),
        "scale" => {
            let s = match value.value {
                Value::Array(_) => f.required(key, f.vec3(key)?)?,
                _ => Vec3::splat(f.required(key, f.f64(key)?)?),
            };
            if let Some(tiny) = s
                .to_array()
                .into_iter()
                .find(|&x| x != 0.0 && !(1.0 / x).is_finite())
            {
                return Err(f.error(
                    key,
                    value,
                    format!("the scale factor {tiny} is too small: its reciprocal, which the inverse transform needs, overflows"),
                ));
            }
            Transform::scale(s).ok_or_else(|| singular("scale factors must be non-zero"))
        }
        "rotate_x" | "rotate_y" | "rotate_z" => {
            let axis = match key {
                "rotate_x" => Vec3::X,
                "rotate_y" => Vec3::Y,
                _ => Vec3::Z,
            };
            let degrees = f.required(key, f.f64(key)?)?;
            Transform::rotate(axis, degrees).ok_or_else(|| singular("bad rotation"))
        }
        "rotate" => {
            let r = Fields::new(file, &join(path, key), value, &["axis", "angle"])?;
            let axis = r.required("axis", r.direction("axis")?)?;
            let degrees = r.required("angle", r.f64("angle")?)?;
            Transform::rotate(axis, degrees).ok_or_else(|| singular("bad rotation axis"))
        }
        _ => {
            let names = ["xy", "xz", "yx", "yz", "zx", "zy"];
            let s = Fields::new(file, &join(path, key), value, &names)?;
            let mut h = [[0.0; 3]; 3];
            for name in names {
                let b = name.as_bytes();
                let (i, j) = (usize::from(b[0] - b'x'), usize::from(b[1] - b'x'));
                h[i][j] = s.f64(name)?.unwrap_or(0.0);
            }
            Transform::shear(h).ok_or_else(|| singular("this shear flattens space"))
        }
    }
}
