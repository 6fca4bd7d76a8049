//! Head boundaries: their JSON form (`heads` of a case) and its checks.

use serde::Deserialize;

use super::checks::{Check, check_inside, fail};
use super::scene::{HeadZone, Material};
use super::schema::{CaseFile, Rect};
use crate::state;

/// A head boundary: the water inside `region` held at the hydrostatic pressure of a
/// piezometric `level`, rho_w |g| (level - y), or the air inside it at a `pressure` (gauge, Pa,
/// at the region's lower corner, hydrostatic in the air's own weight above it); either
/// constant or on a schedule.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadSpec {
    pub name: String,
    pub region: Rect,
    #[serde(default)]
    pub level: Option<LevelSpec>,
    #[serde(default)]
    pub pressure: Option<LevelSpec>,
}

/// A piezometric level (m) or a pressure (Pa): one value, or [t, value] points joined linearly
/// and held before the first and after the last.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum LevelSpec {
    Constant(f64),
    Schedule(Vec<[f64; 2]>),
}

/// Most head zones a scene may hold (`state::MAX_HEADS`).
const MAX_HEADS: usize = state::MAX_HEADS as usize;

/// The head boundaries, checked: a level or a pressure, a water (level) or air (pressure)
/// material to hold, gravity along -y for a level, regions inside the domain, finite values,
/// schedule times increasing from 0.
pub(super) fn heads(case: &CaseFile, materials: &[Material]) -> Check<Vec<HeadZone>> {
    if case.heads.len() > MAX_HEADS {
        return fail(
            format!("heads[{MAX_HEADS}]"),
            format!("at most {MAX_HEADS} head zones, got {}", case.heads.len()),
        );
    }
    let mut zones: Vec<HeadZone> = Vec::new();
    for (k, spec) in case.heads.iter().enumerate() {
        let field = format!("heads[{k}]");
        let (value, phase, key) = match (&spec.level, &spec.pressure) {
            (Some(level), None) => (level, state::WATER, "level"),
            (None, Some(pressure)) => (pressure, state::AIR, "pressure"),
            (Some(_), Some(_)) => {
                return fail(
                    field,
                    "give a `level` (water) or a `pressure` (air), not both",
                );
            }
            (None, None) => {
                return fail(
                    field,
                    "give a `level` (m: the water held at its hydrostatic pressure) or a \
                     `pressure` (Pa: the air held at it)",
                );
            }
        };
        if !materials.iter().any(|m| m.phase == phase) {
            let fluid = if phase == state::WATER {
                "water"
            } else {
                "air"
            };
            return fail(
                format!("{field}.{key}"),
                format!("a head zone with a {key} holds {fluid}: the case has no {fluid} material"),
            );
        }
        if phase == state::WATER && !(case.gravity[0] == 0.0 && case.gravity[1] < 0.0) {
            return fail(
                field,
                format!(
                    "a head zone's level is a height: it needs gravity along -y, got {:?}",
                    case.gravity
                ),
            );
        }
        if spec.name.trim().is_empty() || zones.iter().any(|z| z.name == spec.name) {
            return fail(
                format!("{field}.name"),
                format!("`{}` must be a new, non-empty name", spec.name),
            );
        }
        let Rect { min, max } = spec.region;
        if !(0..2).all(|d| min[d].is_finite() && max[d].is_finite() && min[d] < max[d]) {
            return fail(
                format!("{field}.region"),
                format!("must have min < max, got {min:?} .. {max:?}"),
            );
        }
        check_inside(&format!("{field}.region"), min, max, &case.domain)?;
        let schedule = match value {
            LevelSpec::Constant(h) => vec![[0.0, *h]],
            LevelSpec::Schedule(points) => points.clone(),
        };
        if schedule.is_empty() {
            return fail(
                format!("{field}.{key}"),
                format!("give a {key} or [t, {key}] points"),
            );
        }
        for (p, &[t, h]) in schedule.iter().enumerate() {
            let at = format!("{field}.{key}[{p}]");
            if !(t.is_finite() && h.is_finite() && t >= 0.0) {
                return fail(at, format!("must be [t >= 0, {key}], got [{t}, {h}]"));
            }
            if p > 0 && t <= schedule[p - 1][0] {
                return fail(
                    at,
                    format!(
                        "times must increase: {t} s follows {} s",
                        schedule[p - 1][0]
                    ),
                );
            }
        }
        zones.push(HeadZone {
            name: spec.name.clone(),
            min,
            max,
            schedule,
            phase,
        });
    }
    Ok(zones)
}
