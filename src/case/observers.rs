//! Observers: their JSON form (`observers` of a case) and its checks, each observer with a
//! column name unique in observables.csv.

use std::collections::HashSet;

use serde::Deserialize;

use super::checks::{Check, check_inside, fail};
use super::materials::id_of;
use super::scene::{Material, Observer, Quantity};
use super::schema::{CaseFile, Rect};
use crate::observe::Select;
use crate::state;

/// Kind of an observer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ObserverKind {
    /// Front position of a material: largest x of its particles that have a neighbour, minus
    /// `origin`.
    Front,
    /// SPH-interpolated quantity at a point.
    Probe,
    /// Kinetic energy of the moving particles (J per metre of depth).
    KineticEnergy,
    /// Gravitational potential energy of the moving particles, zero at y = 0.
    PotentialEnergy,
    /// Largest particle speed.
    MaxSpeed,
    /// Height of a material's surface at `x`: the top (centre + dx / 2) of its highest particle
    /// within dx of `x` (0 where none is).
    SurfaceHeight,
    /// Surface heights at each of `stations`, one column `<name>@<x>` each.
    SurfaceProfile,
    /// Angle (degrees from the floor) of the edge of a soil block that has not yielded: the
    /// particles whose plastic strain stays below `threshold`, their largest x in bands of
    /// height, fitted by a line.
    BlockEdge,
    /// Specific discharge q = n (v_f - v_s) of a pore fluid (`fluid`: a water or air material;
    /// default every water, or every air where the case has no water) through the horizontal
    /// line at `y` across `span` in a saturated soil, m/s, positive up.
    DarcyFlux,
    /// Mean rise of a soil's surface across `span` since t = 0, m.
    Heave,
    /// Mean hydraulic gradient between the heights `between` = [y0, y1] (y0 < y1) across
    /// `span`, from the pore pressures: (h(y0) - h(y1)) / (y1 - y0), h = p / (rho_w |g|) + y;
    /// positive for upward flow.
    Gradient,
    /// Head loss between two head zones: the `upstream` zone's level less the `downstream`
    /// one's, m, from their schedules.
    HeadLoss,
    /// Mass-weighted mean height of a material's particles, m.
    CentroidY,
    /// Mass-weighted mean vertical velocity of a material's particles, m/s.
    RiseVelocity,
    /// Perimeter of the circle of a material's area over the length of its outline (the level
    /// 1/2 of its volume fraction): 1 for a disc, less for any other shape.
    Circularity,
    /// Volume of the air in the pores of a saturated soil (`material`) inside `region`, m^3
    /// per metre of depth: each air particle within the soil (its soil cover at least 1/2)
    /// counts its volume times the soil's porosity there.
    GasVolume,
    /// The gas volume over the pore volume of the soil (`material`) inside `region`.
    GasSaturation,
}

/// An observer as written in the case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObserverSpec {
    pub kind: ObserverKind,
    pub name: Option<String>,
    pub material: Option<String>,
    pub point: Option<[f64; 2]>,
    pub quantity: Option<String>,
    pub origin: Option<f64>,
    /// Abscissa of a `surface_height` observer, m.
    pub x: Option<f64>,
    /// Abscissae of a `surface_profile` observer, m.
    pub stations: Option<Vec<f64>>,
    /// Plastic strain below which a `block_edge` observer counts a particle as undisturbed.
    pub threshold: Option<f64>,
    /// Height of a `darcy_flux` observer's line, m.
    pub y: Option<f64>,
    /// Heights [y0, y1] of a `gradient` observer's lines, m.
    pub between: Option<[f64; 2]>,
    /// [x0, x1] of a `darcy_flux`, `gradient` or `heave` observer, m (default the material's
    /// extent at t = 0).
    pub span: Option<[f64; 2]>,
    /// The region of a `gas_volume` or `gas_saturation` observer, m.
    pub region: Option<Rect>,
    /// The pore fluid of a `darcy_flux` observer (a material name).
    pub fluid: Option<String>,
    /// Head zones of a `head_loss` observer (their names).
    pub upstream: Option<String>,
    pub downstream: Option<String>,
}

fn observer_kind_name(kind: ObserverKind) -> &'static str {
    match kind {
        ObserverKind::Front => "front",
        ObserverKind::Probe => "probe",
        ObserverKind::KineticEnergy => "kinetic_energy",
        ObserverKind::PotentialEnergy => "potential_energy",
        ObserverKind::MaxSpeed => "max_speed",
        ObserverKind::SurfaceHeight => "surface_height",
        ObserverKind::SurfaceProfile => "surface_profile",
        ObserverKind::BlockEdge => "block_edge",
        ObserverKind::DarcyFlux => "darcy_flux",
        ObserverKind::Heave => "heave",
        ObserverKind::Gradient => "gradient",
        ObserverKind::HeadLoss => "head_loss",
        ObserverKind::CentroidY => "centroid_y",
        ObserverKind::RiseVelocity => "rise_velocity",
        ObserverKind::Circularity => "circularity",
        ObserverKind::GasVolume => "gas_volume",
        ObserverKind::GasSaturation => "gas_saturation",
    }
}

/// The observers, each with a column name unique in observables.csv.
pub(super) fn observers(case: &CaseFile, materials: &[Material]) -> Check<Vec<Observer>> {
    let mut observers = Vec::new();
    let mut names = HashSet::new();
    for (o, spec) in case.observers.iter().enumerate() {
        let field = format!("observers[{o}]");
        let material_id = |required: bool| -> Check<Option<u32>> {
            match &spec.material {
                Some(m) => id_of(materials, m).map(Some).ok_or_else(|| {
                    (
                        format!("{field}.material"),
                        format!("unknown material `{m}`"),
                    )
                }),
                None if required => fail(format!("{field}.material"), "missing: name a material"),
                None => Ok(None),
            }
        };
        let named = |kind: &str| -> Check<String> {
            spec.name.clone().ok_or_else(|| {
                (
                    format!("{field}.name"),
                    format!("missing: a {kind} observer needs a name"),
                )
            })
        };
        // The soil an observer reads (`saturated`: one with pore water).
        let soil_id = |saturated: bool| -> Check<u32> {
            let id = material_id(true)?.expect("required");
            let model = materials[id as usize].soil;
            let kind = observer_kind_name(spec.kind);
            let name = spec.material.as_deref().unwrap_or_default();
            match model {
                None => fail(
                    format!("{field}.material"),
                    format!("a {kind} observer reads a soil: `{name}` is not one"),
                ),
                Some(m) if saturated && m.seepage.is_none() => fail(
                    format!("{field}.material"),
                    format!(
                        "a {kind} observer reads seepage: `{name}` is a dry soil (give it \
                         porosity, hydraulic_conductivity and grain_density)"
                    ),
                ),
                Some(_) => Ok(id),
            }
        };
        let span = || -> Check<Option<[f64; 2]>> {
            match spec.span {
                Some([a, b]) if !(a.is_finite() && b.is_finite() && a < b) => fail(
                    format!("{field}.span"),
                    format!("must be [x0, x1] with x0 < x1, got [{a}, {b}]"),
                ),
                Some([a, b]) => {
                    let y = case.domain.min[1];
                    check_inside(&format!("{field}.span"), [a, y], [b, y], &case.domain)?;
                    Ok(Some([a, b]))
                }
                None => Ok(None),
            }
        };
        let obs = match spec.kind {
            ObserverKind::Front => Observer::Front {
                name: named("front")?,
                material: material_id(true)?.expect("required"),
                origin: spec.origin.unwrap_or(0.0),
            },
            ObserverKind::Probe => {
                let point = spec.point.ok_or_else(|| {
                    (
                        format!("{field}.point"),
                        "missing: a probe needs a point [x, y]".to_string(),
                    )
                })?;
                check_inside(&format!("{field}.point"), point, point, &case.domain)?;
                let q = spec.quantity.as_deref().unwrap_or("p");
                let quantity = Quantity::parse(q).ok_or_else(|| {
                    (
                        format!("{field}.quantity"),
                        format!(
                            "unknown quantity `{q}` (one of p, rho, vx, vy, speed; of a soil \
                             sxx, syy, sxy)"
                        ),
                    )
                })?;
                let soil_probe = (spec.material.as_ref())
                    .and_then(|m| id_of(materials, m))
                    .is_some_and(|id| materials[id as usize].phase == state::SOIL);
                if matches!(quantity, Quantity::Stress(_)) && !soil_probe {
                    return fail(
                        format!("{field}.quantity"),
                        format!(
                            "`{q}` is a soil's effective stress: give the probe a soil material"
                        ),
                    );
                }
                if spec.name.is_some() {
                    return fail(
                        format!("{field}.name"),
                        "a probe's column is always named <quantity>@<x>,<y> (with a material, \
                         <quantity>:<material>@<x>,<y>): remove the name",
                    );
                }
                let material = material_id(false)?;
                let of = match &spec.material {
                    Some(m) => format!(":{m}"),
                    None => String::new(),
                };
                Observer::Probe {
                    name: format!("{q}{of}@{},{}", point[0], point[1]),
                    quantity,
                    point,
                    material,
                }
            }
            ObserverKind::KineticEnergy => Observer::KineticEnergy {
                name: named("kinetic_energy")?,
                material: material_id(false)?,
            },
            ObserverKind::PotentialEnergy => Observer::PotentialEnergy {
                name: named("potential_energy")?,
                material: material_id(false)?,
            },
            ObserverKind::MaxSpeed => Observer::MaxSpeed {
                name: named("max_speed")?,
                material: material_id(false)?,
            },
            ObserverKind::SurfaceHeight => {
                let x = spec.x.ok_or_else(|| {
                    (
                        format!("{field}.x"),
                        "missing: a surface_height observer needs the abscissa x".to_string(),
                    )
                })?;
                check_inside(
                    &format!("{field}.x"),
                    [x, case.domain.min[1]],
                    [x, case.domain.min[1]],
                    &case.domain,
                )?;
                Observer::SurfaceHeight {
                    name: named("surface_height")?,
                    material: material_id(true)?.expect("required"),
                    x,
                }
            }
            ObserverKind::SurfaceProfile => {
                let stations = spec.stations.clone().unwrap_or_default();
                if stations.is_empty() {
                    return fail(
                        format!("{field}.stations"),
                        "missing: a surface_profile observer needs a list of abscissae",
                    );
                }
                for (k, &x) in stations.iter().enumerate() {
                    if !x.is_finite() {
                        return fail(format!("{field}.stations[{k}]"), format!("got {x}"));
                    }
                    check_inside(
                        &format!("{field}.stations[{k}]"),
                        [x, case.domain.min[1]],
                        [x, case.domain.min[1]],
                        &case.domain,
                    )?;
                }
                Observer::SurfaceProfile {
                    name: named("surface_profile")?,
                    material: material_id(true)?.expect("required"),
                    stations,
                }
            }
            ObserverKind::BlockEdge => {
                let material = material_id(true)?.expect("required");
                if materials[material as usize].phase != state::SOIL {
                    return fail(
                        format!("{field}.material"),
                        format!(
                            "a block_edge observer reads plastic strain: `{}` is not a soil",
                            spec.material.as_deref().unwrap_or_default()
                        ),
                    );
                }
                let threshold = spec.threshold.unwrap_or(0.01);
                if !(threshold.is_finite() && threshold > 0.0) {
                    return fail(
                        format!("{field}.threshold"),
                        format!("must be a positive plastic strain, got {threshold}"),
                    );
                }
                Observer::BlockEdge {
                    name: named("block_edge")?,
                    material,
                    threshold,
                }
            }
            ObserverKind::DarcyFlux => {
                let material = soil_id(true)?;
                let y = spec.y.ok_or_else(|| {
                    (
                        format!("{field}.y"),
                        "missing: a darcy_flux observer needs the height y of its line".to_string(),
                    )
                })?;
                let x = case.domain.min[0];
                check_inside(&format!("{field}.y"), [x, y], [x, y], &case.domain)?;
                let fluid = match &spec.fluid {
                    Some(f) => match id_of(materials, f) {
                        Some(id) if materials[id as usize].phase != state::SOIL => {
                            Select::Material(id)
                        }
                        Some(_) => {
                            return fail(
                                format!("{field}.fluid"),
                                format!("`{f}` is a soil: name a water or air material"),
                            );
                        }
                        None => {
                            return fail(
                                format!("{field}.fluid"),
                                format!("unknown material `{f}`"),
                            );
                        }
                    },
                    None if materials.iter().any(|m| m.phase == state::WATER) => {
                        Select::Phase(state::WATER)
                    }
                    None => Select::Phase(state::AIR),
                };
                Observer::DarcyFlux {
                    name: named("darcy_flux")?,
                    material,
                    fluid,
                    y,
                    span: span()?,
                }
            }
            ObserverKind::Heave => Observer::Heave {
                name: named("heave")?,
                material: soil_id(false)?,
                span: span()?,
            },
            ObserverKind::Gradient => {
                let material = soil_id(true)?;
                let [y0, y1] = spec.between.ok_or_else(|| {
                    (
                        format!("{field}.between"),
                        "missing: a gradient observer needs the heights [y0, y1] of its lines"
                            .to_string(),
                    )
                })?;
                if !(y0.is_finite() && y1.is_finite() && y0 < y1) {
                    return fail(
                        format!("{field}.between"),
                        format!("must be [y0, y1] with y0 < y1, got [{y0}, {y1}]"),
                    );
                }
                let x = case.domain.min[0];
                check_inside(&format!("{field}.between"), [x, y0], [x, y1], &case.domain)?;
                Observer::Gradient {
                    name: named("gradient")?,
                    material,
                    between: [y0, y1],
                    span: span()?,
                }
            }
            ObserverKind::HeadLoss => {
                let zone = |key: &str, given: &Option<String>| -> Check<usize> {
                    let zone = given.as_deref().ok_or_else(|| {
                        (
                            format!("{field}.{key}"),
                            "missing: a head_loss observer needs the names of its upstream and \
                             downstream head zones"
                                .to_string(),
                        )
                    })?;
                    let at = (case.heads.iter().position(|h| h.name == zone)).ok_or_else(|| {
                        (
                            format!("{field}.{key}"),
                            format!("no head zone is named `{zone}`"),
                        )
                    })?;
                    if case.heads[at].level.is_none() {
                        return Err((
                            format!("{field}.{key}"),
                            format!(
                                "`{zone}` holds air at a pressure: a head loss is between levels"
                            ),
                        ));
                    }
                    Ok(at)
                };
                Observer::HeadLoss {
                    name: named("head_loss")?,
                    upstream: zone("upstream", &spec.upstream)?,
                    downstream: zone("downstream", &spec.downstream)?,
                }
            }
            ObserverKind::CentroidY => Observer::CentroidY {
                name: named("centroid_y")?,
                material: material_id(true)?.expect("required"),
            },
            ObserverKind::RiseVelocity => Observer::RiseVelocity {
                name: named("rise_velocity")?,
                material: material_id(true)?.expect("required"),
            },
            ObserverKind::Circularity => Observer::Circularity {
                name: named("circularity")?,
                material: material_id(true)?.expect("required"),
            },
            ObserverKind::GasVolume | ObserverKind::GasSaturation => {
                let kind = observer_kind_name(spec.kind);
                let material = soil_id(true)?;
                let Some(Rect { min, max }) = spec.region else {
                    return fail(
                        format!("{field}.region"),
                        format!("missing: a {kind} observer needs the region it reads"),
                    );
                };
                if !(0..2).all(|d| min[d].is_finite() && max[d].is_finite() && min[d] < max[d]) {
                    return fail(
                        format!("{field}.region"),
                        format!("must have min < max, got {min:?} .. {max:?}"),
                    );
                }
                check_inside(&format!("{field}.region"), min, max, &case.domain)?;
                let name = named(kind)?;
                if spec.kind == ObserverKind::GasVolume {
                    Observer::GasVolume {
                        name,
                        material,
                        region: [min, max],
                    }
                } else {
                    Observer::GasSaturation {
                        name,
                        material,
                        region: [min, max],
                    }
                }
            }
        };
        let misplaced = [
            (
                "x",
                spec.x.is_some(),
                matches!(spec.kind, ObserverKind::SurfaceHeight),
            ),
            (
                "stations",
                spec.stations.is_some(),
                matches!(spec.kind, ObserverKind::SurfaceProfile),
            ),
            (
                "threshold",
                spec.threshold.is_some(),
                matches!(spec.kind, ObserverKind::BlockEdge),
            ),
            (
                "y",
                spec.y.is_some(),
                matches!(spec.kind, ObserverKind::DarcyFlux),
            ),
            (
                "between",
                spec.between.is_some(),
                matches!(spec.kind, ObserverKind::Gradient),
            ),
            (
                "region",
                spec.region.is_some(),
                matches!(
                    spec.kind,
                    ObserverKind::GasVolume | ObserverKind::GasSaturation
                ),
            ),
            (
                "fluid",
                spec.fluid.is_some(),
                matches!(spec.kind, ObserverKind::DarcyFlux),
            ),
            (
                "upstream",
                spec.upstream.is_some(),
                matches!(spec.kind, ObserverKind::HeadLoss),
            ),
            (
                "downstream",
                spec.downstream.is_some(),
                matches!(spec.kind, ObserverKind::HeadLoss),
            ),
            (
                "span",
                spec.span.is_some(),
                matches!(
                    spec.kind,
                    ObserverKind::DarcyFlux | ObserverKind::Heave | ObserverKind::Gradient
                ),
            ),
        ];
        if let Some((key, ..)) = misplaced.iter().find(|m| m.1 && !m.2) {
            return fail(
                format!("{field}.{key}"),
                format!(
                    "a {} observer takes no {key}",
                    observer_kind_name(spec.kind)
                ),
            );
        }
        for column in obs.columns() {
            if column == "t" || !names.insert(column.clone()) {
                return fail(
                    format!("{field}.name"),
                    format!("`{column}` is already a column of observables.csv"),
                );
            }
        }
        observers.push(obs);
    }
    Ok(observers)
}
