//! Checks of a parsed case: every number is validated and a bad one is named with its field
//! and value (`materials.sand.friction_angle: must lie in 0..=60 degrees, got 75`).

use std::collections::HashSet;

use super::geometry::Region;
use super::scene::{HeadZone, Material, Observer, Quantity, RunControls, Seepage, SoilModel};
use super::schema::{
    CaseFile, Circle, InitialStress, Leaving, LevelSpec, MaterialKind, MaterialSpec, ObserverKind,
    Rect, RunSpec, Slip,
};
use crate::state::{self, MATERIAL_SLOTS};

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

fn check_rect(field: &str, r: &Rect) -> Check<()> {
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

fn check_inside(field: &str, lo: [f64; 2], hi: [f64; 2], domain: &Rect) -> Check<()> {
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

fn check_polygon(field: &str, poly: &[[f64; 2]]) -> Check<()> {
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

fn shape_region(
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
    }
}

fn kind_name(kind: MaterialKind) -> &'static str {
    match kind {
        MaterialKind::Water => "water",
        MaterialKind::Soil => "soil",
        MaterialKind::Air => "air",
    }
}

/// The soil-only fields a water or air material must not carry.
fn no_soil_fields(field: &str, spec: &MaterialSpec) -> Check<()> {
    let given = [
        ("youngs_modulus", spec.youngs_modulus.is_some()),
        ("poisson_ratio", spec.poisson_ratio.is_some()),
        ("bulk_modulus", spec.bulk_modulus.is_some()),
        ("shear_modulus", spec.shear_modulus.is_some()),
        ("friction_angle", spec.friction_angle.is_some()),
        ("cohesion", spec.cohesion.is_some()),
        ("dilatancy_angle", spec.dilatancy_angle.is_some()),
        ("initial_stress", spec.initial_stress.is_some()),
        ("k0", spec.k0.is_some()),
        ("artificial_stress", spec.artificial_stress.is_some()),
        ("porosity", spec.porosity.is_some()),
        (
            "hydraulic_conductivity",
            spec.hydraulic_conductivity.is_some(),
        ),
        ("grain_density", spec.grain_density.is_some()),
        ("conductivity_law", spec.conductivity_law.is_some()),
    ];
    match given.iter().find(|g| g.1) {
        Some((name, _)) => fail(
            format!("{field}.{name}"),
            format!("applies to soil only, not to {}", kind_name(spec.kind)),
        ),
        None => Ok(()),
    }
}

/// The pore-water coupling of a saturated soil: porosity, hydraulic conductivity and grain
/// density together, or none of them (a dry soil).
fn seepage(field: &str, spec: &MaterialSpec) -> Check<Option<Seepage>> {
    let given = [
        ("porosity", spec.porosity),
        ("hydraulic_conductivity", spec.hydraulic_conductivity),
        ("grain_density", spec.grain_density),
    ];
    if given.iter().all(|g| g.1.is_none()) {
        if spec.conductivity_law.is_some() {
            return fail(
                format!("{field}.conductivity_law"),
                "applies to a saturated soil only: give porosity, hydraulic_conductivity and \
                 grain_density",
            );
        }
        return Ok(None);
    }
    if let Some((name, _)) = given.iter().find(|g| g.1.is_none()) {
        return fail(
            format!("{field}.{name}"),
            "missing: a saturated soil needs porosity, hydraulic_conductivity and grain_density",
        );
    }
    let [n, k, rho_s] = given.map(|g| g.1.unwrap_or_default());
    if !(n.is_finite() && n > 0.0 && n < 1.0) {
        return fail(
            format!("{field}.porosity"),
            format!("must lie in (0, 1), got {n}"),
        );
    }
    if !(k.is_finite() && k > 0.0) {
        return fail(
            format!("{field}.hydraulic_conductivity"),
            format!("must be a positive conductivity in m/s, got {k}"),
        );
    }
    Ok(Some(Seepage {
        porosity: n,
        conductivity: k,
        grain_density: positive(&format!("{field}.grain_density"), rho_s)?,
        law: spec.conductivity_law.unwrap_or_default(),
    }))
}

/// A material's density: as given, or a saturated soil's dry density (1 - n) rho_s, which it
/// may leave out (if given, it must agree within 0.1 %).
fn density(field: &str, spec: &MaterialSpec, soil: Option<&SoilModel>) -> Check<f64> {
    let dry = soil
        .and_then(|m| m.seepage)
        .map(|s| (1.0 - s.porosity) * s.grain_density);
    match (spec.density, dry) {
        (Some(rho), Some(dry)) if (rho - dry).abs() > 1e-3 * dry => fail(
            format!("{field}.density"),
            format!(
                "a saturated soil's density is its dry density (1 - porosity) grain_density = \
                 {dry:.1} kg/m^3, got {rho}: leave it out"
            ),
        ),
        (_, Some(dry)) => Ok(dry),
        (Some(rho), None) => positive(&format!("{field}.density"), rho),
        (None, None) => fail(
            format!("{field}.density"),
            "missing: give the material's density in kg/m^3",
        ),
    }
}

/// The elastic moduli (any two of E, nu, K, G), the Drucker-Prager parameters and the initial
/// stress of a soil, checked.
fn soil_model(field: &str, spec: &MaterialSpec) -> Check<SoilModel> {
    if spec.viscosity.is_some() {
        return fail(
            format!("{field}.viscosity"),
            "applies to water and air; a soil's strength is its friction and cohesion",
        );
    }
    let modulus = |name: &str, v: Option<f64>| -> Check<Option<f64>> {
        match v {
            Some(v) if !(v.is_finite() && v > 0.0) => fail(
                format!("{field}.{name}"),
                format!("must be a positive modulus in Pa, got {v}"),
            ),
            v => Ok(v),
        }
    };
    let e = modulus("youngs_modulus", spec.youngs_modulus)?;
    let k = modulus("bulk_modulus", spec.bulk_modulus)?;
    let g = modulus("shear_modulus", spec.shear_modulus)?;
    let nu = spec.poisson_ratio;
    if let Some(nu) = nu
        && !(nu.is_finite() && nu > -1.0 && nu < 0.5)
    {
        return fail(
            format!("{field}.poisson_ratio"),
            format!("must lie in (-1, 0.5), got {nu}"),
        );
    }
    let (bulk, shear) = match (e, nu, k, g) {
        (Some(e), Some(nu), None, None) => (e / (3.0 * (1.0 - 2.0 * nu)), e / (2.0 * (1.0 + nu))),
        (None, None, Some(k), Some(g)) => (k, g),
        (None, Some(nu), Some(k), None) => (k, 3.0 * k * (1.0 - 2.0 * nu) / (2.0 * (1.0 + nu))),
        (None, Some(nu), None, Some(g)) => (2.0 * g * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu)), g),
        (Some(e), None, Some(k), None) if e < 9.0 * k => (k, 3.0 * k * e / (9.0 * k - e)),
        (Some(e), None, None, Some(g)) if e < 3.0 * g => (e * g / (3.0 * (3.0 * g - e)), g),
        (Some(_), None, Some(_), None) | (Some(_), None, None, Some(_)) => {
            return fail(
                format!("{field}.youngs_modulus"),
                "with this bulk or shear modulus Poisson's ratio falls outside (-1, 0.5)",
            );
        }
        _ => {
            return fail(
                field,
                "give exactly two of youngs_modulus, poisson_ratio, bulk_modulus, shear_modulus",
            );
        }
    };
    let phi = spec.friction_angle.ok_or_else(|| {
        (
            format!("{field}.friction_angle"),
            "missing: a soil needs its friction angle in degrees".to_string(),
        )
    })?;
    if !(phi.is_finite() && (0.0..=60.0).contains(&phi)) {
        return fail(
            format!("{field}.friction_angle"),
            format!("must lie in 0..=60 degrees, got {phi}"),
        );
    }
    let cohesion = spec.cohesion.unwrap_or(0.0);
    if !(cohesion.is_finite() && cohesion >= 0.0) {
        return fail(
            format!("{field}.cohesion"),
            format!("must be a non-negative stress in Pa, got {cohesion}"),
        );
    }
    if phi == 0.0 && cohesion == 0.0 {
        return fail(
            format!("{field}.cohesion"),
            "a soil without friction needs a positive cohesion, or it has no strength",
        );
    }
    let psi = spec.dilatancy_angle.unwrap_or(0.0);
    if !(psi.is_finite() && psi >= 0.0 && psi <= phi) {
        return fail(
            format!("{field}.dilatancy_angle"),
            format!("must lie in 0..=friction_angle ({phi}) degrees, got {psi}"),
        );
    }
    let k0 = spec.k0.unwrap_or(1.0 - phi.to_radians().sin());
    if !(k0.is_finite() && k0 > 0.0 && k0 <= 3.0) {
        return fail(
            format!("{field}.k0"),
            format!("must lie in (0, 3], got {k0}"),
        );
    }
    let artificial_stress = spec.artificial_stress.unwrap_or(0.5);
    if !(artificial_stress.is_finite() && (0.0..=1.0).contains(&artificial_stress)) {
        return fail(
            format!("{field}.artificial_stress"),
            format!("must lie in 0..=1, got {artificial_stress}"),
        );
    }
    Ok(SoilModel {
        seepage: seepage(field, spec)?,
        bulk,
        shear,
        friction_deg: phi,
        cohesion,
        dilatancy_deg: psi,
        initial_stress: spec.initial_stress.unwrap_or(InitialStress::Geostatic),
        k0,
        artificial_stress,
    })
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

/// The slot of the material named `name`.
pub(super) fn slot_of(materials: &[Option<Material>], name: &str) -> Option<u32> {
    materials
        .iter()
        .flatten()
        .find(|m| m.name == name)
        .map(|m| m.slot)
}

/// The materials in their slots, with defaults: a fluid's sound speed 10 sqrt(2 g H) of the
/// tallest body (or 10x the fastest initial speed), a soil's the P-wave speed of its moduli.
pub(super) fn materials(
    case: &CaseFile,
    body_regions: &[Region],
) -> Check<[Option<Material>; MATERIAL_SLOTS]> {
    let g = (case.gravity[0].powi(2) + case.gravity[1].powi(2)).sqrt();
    let tallest = body_regions
        .iter()
        .map(|r| {
            let (lo, hi) = r.bounds();
            hi[1] - lo[1]
        })
        .fold(0.0, f64::max);

    let fastest = case
        .bodies
        .iter()
        .map(|b| b.velocity[0].hypot(b.velocity[1]))
        .fold(0.0, f64::max);

    let mut materials: [Option<Material>; MATERIAL_SLOTS] = Default::default();
    for (name, spec) in &case.materials {
        let field = format!("materials.{name}");
        let slot = match spec.kind {
            MaterialKind::Water => state::WATER,
            MaterialKind::Soil => state::SOIL,
            MaterialKind::Air => state::AIR,
        };
        if let Some(other) = &materials[slot as usize] {
            return fail(
                format!("{field}.kind"),
                format!(
                    "a scene has one material of each kind; `{}` is already {}",
                    other.name,
                    kind_name(spec.kind)
                ),
            );
        }
        let soil = match spec.kind {
            MaterialKind::Soil => Some(soil_model(&field, spec)?),
            _ => {
                no_soil_fields(&field, spec)?;
                None
            }
        };
        let rho0 = density(&field, spec, soil.as_ref())?;
        let c0 = match (soil, spec.sound_speed) {
            (Some(_), Some(_)) => {
                return fail(
                    format!("{field}.sound_speed"),
                    "a soil's wave speed follows from its moduli, sqrt((K + 4G/3) / density): \
                     remove it",
                );
            }
            (Some(m), None) => (m.constrained_modulus() / rho0).sqrt(),
            (None, Some(c)) => positive(&format!("{field}.sound_speed"), c)?,
            (None, None) => {
                let c = 10.0 * (2.0 * g * tallest).sqrt().max(fastest);
                // Air takes its default from the water's (below), where the case has water.
                let from_water = spec.kind == MaterialKind::Air
                    && case
                        .materials
                        .values()
                        .any(|m| m.kind == MaterialKind::Water);
                if c <= 0.0 && !from_water {
                    return fail(
                        format!("{field}.sound_speed"),
                        "cannot default without gravity: give a sound speed",
                    );
                }
                c
            }
        };
        let alpha = spec
            .viscosity_alpha
            .unwrap_or(if soil.is_some() { 0.1 } else { 0.02 });
        if !(alpha.is_finite() && (0.0..=10.0).contains(&alpha)) {
            return fail(
                format!("{field}.viscosity_alpha"),
                format!("must lie in 0..=10, got {alpha}"),
            );
        }
        let viscosity = spec.viscosity.unwrap_or(match spec.kind {
            MaterialKind::Soil => 0.0,
            MaterialKind::Water => 1.0e-3,
            MaterialKind::Air => 1.8e-5,
        });
        if !(viscosity.is_finite() && viscosity >= 0.0) {
            return fail(
                format!("{field}.viscosity"),
                format!("must be a non-negative dynamic viscosity in Pa s, got {viscosity}"),
            );
        }
        let delta = spec.delta.unwrap_or(if soil.is_some() { 0.0 } else { 0.1 });
        if !(delta.is_finite() && (0.0..=1.0).contains(&delta)) {
            return fail(
                format!("{field}.delta"),
                format!("must lie in 0..=1, got {delta}"),
            );
        }
        let damping = spec.damping.unwrap_or(0.0);
        if !(damping.is_finite() && damping >= 0.0) {
            return fail(
                format!("{field}.damping"),
                format!("must be a non-negative rate in 1/s, got {damping}"),
            );
        }
        let shifting = spec.shifting.unwrap_or(0.0);
        if !(shifting.is_finite() && (0.0..=10.0).contains(&shifting)) {
            return fail(
                format!("{field}.shifting"),
                format!("must lie in 0..=10, got {shifting}"),
            );
        }
        if soil.is_some() && shifting > 0.0 {
            return fail(
                format!("{field}.shifting"),
                "particle shifting moves fluid particles only: remove it from a soil",
            );
        }
        materials[slot as usize] = Some(Material {
            name: name.clone(),
            kind: spec.kind,
            slot,
            rho0,
            c0,
            alpha,
            viscosity,
            delta,
            damping,
            shifting,
            soil,
        });
    }
    // Air's default sound speed gives it water's stiffness rho0 c0^2, so the two phases
    // compress alike under the pressure they share.
    if let [Some(water), _, Some(air)] = &mut materials {
        let spec = &case.materials[&air.name];
        if spec.sound_speed.is_none() {
            air.c0 = water.c0 * (water.rho0 / air.rho0).sqrt();
        }
    }
    if let [_, Some(soil), Some(air)] = &materials {
        return fail(
            format!("materials.{}.kind", air.name),
            format!(
                "air with soil (`{}`) is not available yet: its drag with the skeleton is not \
                 modelled",
                soil.name
            ),
        );
    }
    Ok(materials)
}

/// The fluids' background pressure, Pa: finite and not negative (default 0).
pub(super) fn background_pressure(case: &CaseFile) -> Check<f64> {
    match case.background_pressure {
        None => Ok(0.0),
        Some(p) if p.is_finite() && p >= 0.0 => Ok(p),
        Some(p) => fail(
            "background_pressure",
            format!("must be a pressure of at least 0 Pa, got {p}"),
        ),
    }
}

/// The water-air interface repulsion epsilon: finite, in 0..=1 (default 0).
pub(super) fn interface_repulsion(case: &CaseFile) -> Check<f64> {
    match case.interface_repulsion {
        None => Ok(0.0),
        Some(e) if e.is_finite() && (0.0..=1.0).contains(&e) => Ok(e),
        Some(e) => fail("interface_repulsion", format!("must lie in 0..=1, got {e}")),
    }
}

/// The surface tension coefficient of the water-air interface, N/m (0 without an entry):
/// each entry names two fluid materials of the case, of different kinds, once.
pub(super) fn surface_tension(case: &CaseFile, materials: &[Option<Material>]) -> Check<f64> {
    let mut sigma = None;
    for (k, spec) in case.surface_tension.iter().enumerate() {
        let field = format!("surface_tension[{k}]");
        let mut kinds = [MaterialKind::Water; 2];
        for (m, name) in spec.between.iter().enumerate() {
            let found = materials.iter().flatten().find(|mat| &mat.name == name);
            let Some(mat) = found else {
                return fail(
                    format!("{field}.between[{m}]"),
                    format!("unknown material `{name}`"),
                );
            };
            kinds[m] = mat.kind;
        }
        kinds.sort_by_key(|k| kind_name(*k));
        if kinds != [MaterialKind::Air, MaterialKind::Water] {
            return fail(
                format!("{field}.between"),
                format!(
                    "surface tension acts between water and air, got {} and {}",
                    kind_name(kinds[0]),
                    kind_name(kinds[1])
                ),
            );
        }
        if sigma.is_some() {
            return fail(
                format!("{field}.between"),
                "the water-air pair already has a coefficient",
            );
        }
        let c = spec.coefficient;
        if !(c.is_finite() && c >= 0.0) {
            return fail(
                format!("{field}.coefficient"),
                format!("must be a coefficient of at least 0 N/m, got {c}"),
            );
        }
        sigma = Some(c);
    }
    Ok(sigma.unwrap_or(0.0))
}

/// Run controls with their defaults.
pub(super) fn run_controls(r: &RunSpec) -> Check<RunControls> {
    let end_time = positive("run.end_time", r.end_time)?;
    if !(r.cfl.is_finite() && r.cfl > 0.0 && r.cfl <= 4.0) {
        return fail(
            "run.cfl",
            format!(
                "must lie in (0, 4], got {} (explicit SPH is stable up to about 1)",
                r.cfl
            ),
        );
    }
    let output_interval = match r.output_interval {
        Some(v) => positive("run.output_interval", v)?,
        None => end_time / 100.0,
    };
    let frame_interval = match r.frame_interval {
        Some(v) => positive("run.frame_interval", v)?,
        None => end_time / 20.0,
    };
    Ok(RunControls {
        end_time,
        cfl: r.cfl,
        output_interval,
        frame_interval,
        filter_interval: r.density_filter_interval,
        remove_leaving: r.leaving_particles == Leaving::Remove,
    })
}

/// Most head zones a scene may hold (`state::MAX_HEADS`).
const MAX_HEADS: usize = state::MAX_HEADS as usize;

/// The head boundaries, checked: a water material to hold, regions inside the domain, finite
/// levels, schedule times increasing from 0.
pub(super) fn heads(case: &CaseFile, materials: &[Option<Material>]) -> Check<Vec<HeadZone>> {
    if case.heads.len() > MAX_HEADS {
        return fail(
            format!("heads[{MAX_HEADS}]"),
            format!("at most {MAX_HEADS} head zones, got {}", case.heads.len()),
        );
    }
    let mut zones: Vec<HeadZone> = Vec::new();
    for (k, spec) in case.heads.iter().enumerate() {
        let field = format!("heads[{k}]");
        if materials[state::WATER as usize].is_none() {
            return fail(
                field,
                "a head zone holds water: the case has no water material",
            );
        }
        if !(case.gravity[0] == 0.0 && case.gravity[1] < 0.0) {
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
        let schedule = match &spec.level {
            LevelSpec::Constant(h) => vec![[0.0, *h]],
            LevelSpec::Schedule(points) => points.clone(),
        };
        if schedule.is_empty() {
            return fail(
                format!("{field}.level"),
                "give a level or [t, level] points",
            );
        }
        for (p, &[t, h]) in schedule.iter().enumerate() {
            let at = format!("{field}.level[{p}]");
            if !(t.is_finite() && h.is_finite() && t >= 0.0) {
                return fail(at, format!("must be [t >= 0, level], got [{t}, {h}]"));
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
        });
    }
    Ok(zones)
}

/// The observers, each with a column name unique in observables.csv.
pub(super) fn observers(case: &CaseFile, materials: &[Option<Material>]) -> Check<Vec<Observer>> {
    let mut observers = Vec::new();
    let mut names = HashSet::new();
    for (o, spec) in case.observers.iter().enumerate() {
        let field = format!("observers[{o}]");
        let material_slot = |required: bool| -> Check<Option<u32>> {
            match &spec.material {
                Some(m) => slot_of(materials, m).map(Some).ok_or_else(|| {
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
        let soil_slot = |saturated: bool| -> Check<u32> {
            let slot = material_slot(true)?.expect("required");
            let model = materials[slot as usize].as_ref().and_then(|m| m.soil);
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
                Some(_) => Ok(slot),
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
                slot: material_slot(true)?.expect("required"),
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
                    .and_then(|m| slot_of(materials, m))
                    .is_some_and(|slot| slot == state::SOIL);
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
                let slot = material_slot(false)?;
                let of = match &spec.material {
                    Some(m) => format!(":{m}"),
                    None => String::new(),
                };
                Observer::Probe {
                    name: format!("{q}{of}@{},{}", point[0], point[1]),
                    quantity,
                    point,
                    slot,
                }
            }
            ObserverKind::KineticEnergy => Observer::KineticEnergy {
                name: named("kinetic_energy")?,
                slot: material_slot(false)?,
            },
            ObserverKind::PotentialEnergy => Observer::PotentialEnergy {
                name: named("potential_energy")?,
                slot: material_slot(false)?,
            },
            ObserverKind::MaxSpeed => Observer::MaxSpeed {
                name: named("max_speed")?,
                slot: material_slot(false)?,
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
                    slot: material_slot(true)?.expect("required"),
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
                    slot: material_slot(true)?.expect("required"),
                    stations,
                }
            }
            ObserverKind::BlockEdge => {
                let slot = material_slot(true)?.expect("required");
                if slot != state::SOIL {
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
                    slot,
                    threshold,
                }
            }
            ObserverKind::DarcyFlux => {
                let slot = soil_slot(true)?;
                let y = spec.y.ok_or_else(|| {
                    (
                        format!("{field}.y"),
                        "missing: a darcy_flux observer needs the height y of its line".to_string(),
                    )
                })?;
                let x = case.domain.min[0];
                check_inside(&format!("{field}.y"), [x, y], [x, y], &case.domain)?;
                Observer::DarcyFlux {
                    name: named("darcy_flux")?,
                    slot,
                    y,
                    span: span()?,
                }
            }
            ObserverKind::Heave => Observer::Heave {
                name: named("heave")?,
                slot: soil_slot(false)?,
                span: span()?,
            },
            ObserverKind::Gradient => {
                let slot = soil_slot(true)?;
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
                    slot,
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
                    (case.heads.iter().position(|h| h.name == zone)).ok_or_else(|| {
                        (
                            format!("{field}.{key}"),
                            format!("no head zone is named `{zone}`"),
                        )
                    })
                };
                Observer::HeadLoss {
                    name: named("head_loss")?,
                    upstream: zone("upstream", &spec.upstream)?,
                    downstream: zone("downstream", &spec.downstream)?,
                }
            }
            ObserverKind::CentroidY => Observer::CentroidY {
                name: named("centroid_y")?,
                slot: material_slot(true)?.expect("required"),
            },
            ObserverKind::RiseVelocity => Observer::RiseVelocity {
                name: named("rise_velocity")?,
                slot: material_slot(true)?.expect("required"),
            },
            ObserverKind::Circularity => Observer::Circularity {
                name: named("circularity")?,
                slot: material_slot(true)?.expect("required"),
            },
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
