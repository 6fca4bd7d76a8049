//! What every check of a case shares: the error it returns (the field and what is wrong with
//! it) and the checks of numbers and shapes.

use super::geometry::Region;
use super::schema::{Circle, Rect};

pub(super) type Check<T> = std::result::Result<T, (String, String)>;

pub(super) fn fail<T>(field: impl Into<String>, message: impl Into<String>) -> Check<T> {
    Err((field.into(), message.into()))
}

pub(super) fn positive(field: &str, v: f64) -> Check<f64> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        fail(field, format!("must be a positive number, got {v}"))
    }
}

pub(super) fn check_rect(field: &str, r: &Rect) -> Check<()> {
    for k in 0..2 {
        if !(r.min[k].is_finite() && r.max[k].is_finite()) {
            return fail(field, "coordinates must be finite");
        }
        if r.min[k] >= r.max[k] {
            return fail(
                field,
                format!("min {:?} must be below max {:?} on both axes", r.min, r.max),
            );
        }
    }
    Ok(())
}

pub(super) fn check_inside(field: &str, lo: [f64; 2], hi: [f64; 2], domain: &Rect) -> Check<()> {
    let tol = 1e-9 * (domain.max[0] - domain.min[0]).max(domain.max[1] - domain.min[1]);
    for k in 0..2 {
        if lo[k] < domain.min[k] - tol || hi[k] > domain.max[k] + tol {
            return fail(
                field,
                format!(
                    "extends over [{:?}, {:?}], outside the domain [{:?}, {:?}]",
                    lo, hi, domain.min, domain.max
                ),
            );
        }
    }
    Ok(())
}

pub(super) fn check_polygon(field: &str, poly: &[[f64; 2]]) -> Check<()> {
    if poly.len() < 3 {
        return fail(
            field,
            format!("needs at least 3 vertices, got {}", poly.len()),
        );
    }
    if poly.iter().flatten().any(|v| !v.is_finite()) {
        return fail(field, "coordinates must be finite");
    }
    Ok(())
}

pub(super) fn shape_region(
    field: &str,
    rectangle: &Option<Rect>,
    polygon: &Option<Vec<[f64; 2]>>,
    circle: &Option<Circle>,
) -> Check<Region> {
    match (rectangle, polygon, circle) {
        (Some(r), None, None) => {
            check_rect(&format!("{field}.rectangle"), r)?;
            Ok(Region::Rect(*r))
        }
        (None, Some(p), None) => {
            check_polygon(&format!("{field}.polygon"), p)?;
            Ok(Region::Polygon(p.clone()))
        }
        (None, None, Some(c)) => {
            if c.center.iter().any(|v| !v.is_finite()) {
                return fail(
                    format!("{field}.circle.center"),
                    format!("must be finite, got {:?}", c.center),
                );
            }
            if !(c.radius.is_finite() && c.radius > 0.0) {
                return fail(
                    format!("{field}.circle.radius"),
                    format!("must be a positive length in m, got {}", c.radius),
                );
            }
            Ok(Region::Circle(*c))
        }
        _ => fail(
            field,
            "give exactly one shape: `rectangle`, `polygon` or `circle`",
        ),
    }
}
