//! Walls of virtual boundary particles: their JSON form (`walls` of a case) and its checks.

use serde::Deserialize;

use super::checks::{Check, check_inside, check_rect, fail, shape_region};
use super::geometry::{Region, ThinWall};
use super::schema::{CaseFile, Circle, Rect};
use crate::state;

/// Wall slip condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Slip {
    #[default]
    Free,
    NoSlip,
}

/// A wall of virtual boundary particles: a tank around a rectangle, a solid rectangle, polygon
/// or circle filled on the lattice, or a thin wall along a segment.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub tank: Option<Rect>,
    pub segment: Option<SegmentSpec>,
    pub rectangle: Option<Rect>,
    pub polygon: Option<Vec<[f64; 2]>>,
    pub circle: Option<Circle>,
    /// Tank without a lid (default true).
    #[serde(default = "default_true")]
    pub open_top: bool,
    /// Layers of wall particles of a tank (default ceil(2h/dx)).
    pub layers: Option<u32>,
    #[serde(default)]
    pub slip: Slip,
}

fn default_true() -> bool {
    true
}

/// A thin wall along a straight segment (`geometry::ThinWall`).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentSpec {
    pub from: [f64; 2],
    pub to: [f64; 2],
    /// m (default 0.005: a steel sheet pile's few millimetres).
    #[serde(default = "default_thin_thickness")]
    pub thickness: f64,
}

fn default_thin_thickness() -> f64 {
    0.005
}

/// Checks a thin wall: finite ends apart, a positive thickness, inside the domain.
fn thin_wall(field: &str, s: &SegmentSpec, domain: &Rect) -> Check<ThinWall> {
    for (name, p) in [("from", s.from), ("to", s.to)] {
        if p.iter().any(|v| !v.is_finite()) {
            return fail(
                format!("{field}.segment.{name}"),
                format!("must be finite, got {p:?}"),
            );
        }
    }
    let len = (s.to[0] - s.from[0]).hypot(s.to[1] - s.from[1]);
    if len == 0.0 {
        return fail(
            format!("{field}.segment.to"),
            format!("must differ from `from`, got {:?} for both", s.to),
        );
    }
    if !(s.thickness.is_finite() && s.thickness > 0.0) {
        return fail(
            format!("{field}.segment.thickness"),
            format!("must be a positive length in m, got {}", s.thickness),
        );
    }
    // Its thickness (its faces' particles past the domain's edge are left out: nothing
    // stands there for them to replace).
    let half = 0.5 * s.thickness;
    let normal = [(s.from[1] - s.to[1]) / len, (s.to[0] - s.from[0]) / len];
    let corners = [s.from, s.to]
        .into_iter()
        .flat_map(|p| [-1.0, 1.0].map(|sign| [0, 1].map(|k| p[k] + sign * half * normal[k])));
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for c in corners {
        for k in 0..2 {
            (lo[k], hi[k]) = (lo[k].min(c[k]), hi[k].max(c[k]));
        }
    }
    check_inside(&format!("{field}.segment"), lo, hi, domain)?;
    Ok(ThinWall {
        from: s.from,
        to: s.to,
        thickness: s.thickness,
    })
}

/// The wall shapes with their phases (free-slip or no-slip walls), checked: a tank's layers
/// default to ceil(2h / dx); at most `MAX_THIN_WALLS` thin walls.
pub(super) fn wall_regions(case: &CaseFile, dx: f64, h: f64) -> Check<Vec<(Region, u32)>> {
    let default_layers = (2.0 * h / dx).ceil() as u32;
    let mut out = Vec::new();
    let mut thin = 0;
    for (w, wall) in case.walls.iter().enumerate() {
        let field = format!("walls[{w}]");
        let phase = match wall.slip {
            Slip::Free => state::WALL_FREE_SLIP,
            Slip::NoSlip => state::WALL_NO_SLIP,
        };
        if let Some(segment) = &wall.segment {
            let others = (&wall.tank, &wall.rectangle, &wall.polygon, &wall.circle);
            if !matches!(others, (None, None, None, None)) {
                return fail(
                    &field,
                    "give exactly one shape: `tank`, `segment`, `rectangle`, `polygon` or `circle`",
                );
            }
            thin += 1;
            if thin > state::MAX_THIN_WALLS {
                return fail(
                    format!("{field}.segment"),
                    format!("at most {} thin walls, got more", state::MAX_THIN_WALLS),
                );
            }
            out.push((
                Region::Thin(thin_wall(&field, segment, &case.domain)?),
                phase,
            ));
            continue;
        }
        let layers = wall.layers.unwrap_or(default_layers);
        if layers == 0 || layers > 16 {
            return fail(
                format!("{field}.layers"),
                format!("must lie in 1..=16, got {layers}"),
            );
        }
        let shapes = (&wall.rectangle, &wall.polygon, &wall.circle);
        let region = match (&wall.tank, shapes) {
            (Some(t), (None, None, None)) => {
                check_rect(&format!("{field}.tank"), t)?;
                Region::Tank {
                    inner: *t,
                    thickness: layers as f64 * dx,
                    open_top: wall.open_top,
                }
            }
            (None, (r, p, c)) if r.is_some() || p.is_some() || c.is_some() => {
                shape_region(&field, r, p, c)?
            }
            _ => {
                return fail(
                    &field,
                    "give exactly one shape: `tank`, `segment`, `rectangle`, `polygon` or `circle`",
                );
            }
        };
        let (lo, hi) = region.bounds();
        check_inside(&field, lo, hi, &case.domain)?;
        out.push((region, phase));
    }
    Ok(out)
}
