//! Walls of virtual boundary particles: their JSON form (`walls` of a case) and its checks.

use serde::Deserialize;

use super::checks::{Check, check_inside, check_rect, fail, shape_region};
use super::geometry::Region;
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

/// A wall of virtual boundary particles: a tank around a rectangle, or a solid rectangle or
/// polygon filled on the lattice.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallSpec {
    pub tank: Option<Rect>,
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

/// The wall shapes with their phases (free-slip or no-slip walls), checked: a tank's layers
/// default to ceil(2h / dx).
pub(super) fn wall_regions(case: &CaseFile, dx: f64, h: f64) -> Check<Vec<(Region, u32)>> {
    let default_layers = (2.0 * h / dx).ceil() as u32;
    let mut out = Vec::new();
    for (w, wall) in case.walls.iter().enumerate() {
        let field = format!("walls[{w}]");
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
                    "give exactly one shape: `tank`, `rectangle`, `polygon` or `circle`",
                );
            }
        };
        let (lo, hi) = region.bounds();
        check_inside(&field, lo, hi, &case.domain)?;
        let phase = match wall.slip {
            Slip::Free => state::WALL_FREE_SLIP,
            Slip::NoSlip => state::WALL_NO_SLIP,
        };
        out.push((region, phase));
    }
    Ok(out)
}
