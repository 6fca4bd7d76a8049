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

/// Physically meaningful bounds of a case's magnitudes. Past them a value is a typo or a unit
/// slip, and the run it sets up would not finish (a step of 1e-17 s, or an overflow at the
/// first step).
/// |g|: a geotechnical centrifuge's 1000 g.
pub(super) const GRAVITY_MAX: f64 = 1e4;
/// A density (a fluid's, a grain's), kg/m^3: a rarefied gas to ten times osmium.
pub(super) const DENSITY: [f64; 2] = [1e-3, 1e5];
/// A fluid's sound speed, m/s: 70 times water's.
pub(super) const SOUND_SPEED_MAX: f64 = 1e5;
/// An elastic modulus, Pa: from a slurry's to ten times diamond's.
pub(super) const MODULUS: [f64; 2] = [1.0, 1e13];
/// A hydraulic conductivity, m/s: a clay's 1e-11 with margin to an open gravel's.
pub(super) const CONDUCTIVITY: [f64; 2] = [1e-15, 1e2];
/// A dynamic viscosity, Pa s: a thick bitumen's.
pub(super) const VISCOSITY_MAX: f64 = 1e6;
/// A surface tension coefficient, N/m: two thousand times mercury's, room for benchmarks in
/// scaled units (Hysing's bubble: 24.5).
pub(super) const TENSION_MAX: f64 = 1e3;
/// Rows of observables.csv (and frames) a run may ask for.
pub(super) const OUTPUTS_MAX: f64 = 1e6;

/// `v` within `[lo, hi]` (`unit`), the bounds above.
pub(super) fn within(field: &str, v: f64, [lo, hi]: [f64; 2], unit: &str) -> Check<f64> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(v)
    } else {
        fail(
            field,
            format!(
                "must lie between {} and {} {unit}, got {}",
                number(lo),
                number(hi),
                number(v)
            ),
        )
    }
}

/// `v` as a case gives it, in exponent form where the digits would run long.
pub(super) fn number(v: f64) -> String {
    if v == 0.0 || (1e-4..1e6).contains(&v.abs()) || !v.is_finite() {
        return format!("{v}");
    }
    let text = format!("{v:.4e}");
    let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
    let mantissa = match mantissa.contains('.') {
        true => mantissa.trim_end_matches('0').trim_end_matches('.'),
        false => mantissa,
    };
    format!("{mantissa}e{exponent}")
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
