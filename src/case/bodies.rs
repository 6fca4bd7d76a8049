//! Bodies of moving particles: their JSON form (`bodies` of a case) and its checks, with the
//! lattice they fill (the particle spacing and smoothing length).

use serde::Deserialize;

use super::checks::{Check, GRAVITY_MAX, check_inside, check_rect, fail, positive, shape_region};
use super::geometry::Region;
use super::schema::{CaseFile, Circle, Rect};

/// A body of moving particles: a rectangle or a polygon filled on the lattice.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub material: String,
    pub rectangle: Option<Rect>,
    pub polygon: Option<Vec<[f64; 2]>>,
    pub circle: Option<Circle>,
    /// Initialise density and pressure hydrostatically below the body's top (default false).
    #[serde(default)]
    pub hydrostatic: bool,
    /// The piezometric level of a hydrostatic body, m (default its top): p = rho0 |g|
    /// (level - y), 0 above it. A closed reservoir takes a level above its lid. An air body
    /// takes the water's weight: p = rho_w |g| (level - y).
    pub level: Option<f64>,
    /// Initial velocity of every particle of the body, m/s (default at rest).
    #[serde(default)]
    pub velocity: [f64; 2],
    /// The share of its free lattice sites a fluid body fills, spread evenly (0 < share <= 1,
    /// default 1): an air body with a share inside a saturated soil is gas spread through the
    /// pores as bubbles of a site, the sites it leaves free to the bodies after it.
    pub share: Option<f64>,
}

/// The particle spacing dx and smoothing length h, checked against the domain.
pub(super) fn spacing(case: &CaseFile) -> Check<(f64, f64)> {
    if case.name.trim().is_empty() {
        return fail("name", "must not be empty");
    }
    check_rect("domain", &case.domain)?;
    let dx = positive("particle_spacing", case.particle_spacing)?;
    let ratio = case.smoothing_ratio;
    if !(1.0..=2.0).contains(&ratio) {
        return fail(
            "smoothing_ratio",
            format!("must lie in 1.0..=2.0 (h / dx), got {ratio}"),
        );
    }
    let h = ratio * dx;
    if case.gravity.iter().any(|g| !g.is_finite()) {
        return fail("gravity", format!("must be finite, got {:?}", case.gravity));
    }
    let g = case.gravity[0].hypot(case.gravity[1]);
    if g > GRAVITY_MAX {
        return fail(
            "gravity",
            format!(
                "{:?} is {g:e} m/s^2: at most {GRAVITY_MAX:e} m/s^2 (1000 g)",
                case.gravity
            ),
        );
    }
    let extent =
        (case.domain.max[0] - case.domain.min[0]).max(case.domain.max[1] - case.domain.min[1]);
    if dx > extent / 4.0 {
        return fail(
            "particle_spacing",
            format!("{dx} is too coarse for a domain of size {extent}"),
        );
    }
    Ok((dx, h))
}

/// The shapes of the bodies, checked to lie in the domain and to name a defined material.
pub(super) fn body_regions(case: &CaseFile) -> Check<Vec<Region>> {
    let mut body_regions = Vec::new();
    for (b, body) in case.bodies.iter().enumerate() {
        let field = format!("bodies[{b}]");
        let region = shape_region(&field, &body.rectangle, &body.polygon, &body.circle)?;
        if body.velocity.iter().any(|v| !v.is_finite()) {
            return fail(
                format!("{field}.velocity"),
                format!("must be finite, got {:?}", body.velocity),
            );
        }
        let (lo, hi) = region.bounds();
        check_inside(&field, lo, hi, &case.domain)?;
        if !case.materials.contains_key(&body.material) {
            return fail(
                format!("{field}.material"),
                format!(
                    "unknown material `{}` (the case defines: {})",
                    body.material,
                    case.materials
                        .keys()
                        .cloned()
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            );
        }
        body_regions.push(region);
    }
    if case.bodies.is_empty() {
        return fail(
            "bodies",
            "the scene needs at least one body of moving particles",
        );
    }
    Ok(body_regions)
}
