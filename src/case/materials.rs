//! Materials: their JSON form (`materials` of a case) and its checks, with the defaults each
//! kind takes; the fluids' scene-wide constants (background pressure, interface repulsion,
//! surface tension) with them.

use serde::Deserialize;

use super::checks::{
    CONDUCTIVITY, Check, DENSITY, MODULUS, SOUND_SPEED_MAX, TENSION_MAX, VISCOSITY_MAX, fail,
    number, positive, within,
};
use super::geometry::Region;
use super::scene::{Material, Seepage, SoilModel};
use super::schema::CaseFile;
use crate::state::{self, GROUP_ORDER, MAX_MATERIALS};

/// Kind of a material: which physics its particles follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialKind {
    Water,
    Soil,
    Air,
}

impl MaterialKind {
    /// The phase of its particles.
    pub fn phase(self) -> u32 {
        match self {
            MaterialKind::Water => state::WATER,
            MaterialKind::Soil => state::SOIL,
            MaterialKind::Air => state::AIR,
        }
    }
}

/// A material as written in the case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub kind: MaterialKind,
    /// Reference density, kg/m^3 (a saturated soil: its dry density (1 - n) grain_density,
    /// which it may leave out).
    pub density: Option<f64>,
    /// Numerical sound speed, m/s (default 10 sqrt(2 g H) of the tallest body).
    pub sound_speed: Option<f64>,
    /// Monaghan's artificial viscosity alpha (default 0.02).
    pub viscosity_alpha: Option<f64>,
    /// Fluids: dynamic (laminar) viscosity, Pa s (default 1.0e-3 for water).
    pub viscosity: Option<f64>,
    /// delta-SPH density diffusion (default 0.1 for water, 0 for soil; 0 turns it off).
    pub delta: Option<f64>,
    /// Mass-proportional damping rate, 1/s: acceleration -damping v (default 0).
    pub damping: Option<f64>,
    /// Fluids: particle shifting coefficient A (default 0, off): each step a particle moves by
    /// -A c0 h dt grad C against the gradient of its particle concentration, c0 the slowest
    /// sound speed of the scene's fluids.
    pub shifting: Option<f64>,
    /// Soil: Young's modulus E, Pa (give two of E, nu, K, G).
    pub youngs_modulus: Option<f64>,
    /// Soil: Poisson's ratio nu, below 0.5.
    pub poisson_ratio: Option<f64>,
    /// Soil: bulk modulus K, Pa.
    pub bulk_modulus: Option<f64>,
    /// Soil: shear modulus G, Pa.
    pub shear_modulus: Option<f64>,
    /// Soil: friction angle phi, degrees, 0..=60.
    pub friction_angle: Option<f64>,
    /// Soil: cohesion c, Pa (default 0).
    pub cohesion: Option<f64>,
    /// Soil: dilatancy angle psi, degrees, 0..=phi (default 0).
    pub dilatancy_angle: Option<f64>,
    /// Soil: initial stress of its bodies (default geostatic).
    pub initial_stress: Option<InitialStress>,
    /// Soil: lateral earth pressure coefficient of the geostatic state (default Jaky's
    /// 1 - sin phi).
    pub k0: Option<f64>,
    /// Soil: artificial stress coefficient against the tensile instability (default 0.5).
    pub artificial_stress: Option<f64>,
    /// Saturated soil: porosity n, in (0, 1).
    pub porosity: Option<f64>,
    /// Saturated soil: hydraulic conductivity k (Darcy's q = k i), m/s.
    pub hydraulic_conductivity: Option<f64>,
    /// Saturated soil: density of the grains rho_s, kg/m^3.
    pub grain_density: Option<f64>,
    /// Saturated soil: how the conductivity follows the skeleton's porosity (default constant).
    pub conductivity_law: Option<ConductivityLaw>,
    /// Soil: a rigid skeleton, held where it starts (default false): a fixed porous medium
    /// through which the fluids seep, carrying its initial stress.
    pub rigid: Option<bool>,
}

/// How a saturated soil's hydraulic conductivity follows the porosity of its skeleton.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConductivityLaw {
    /// k as given, whatever the porosity.
    #[default]
    Constant,
    /// Kozeny-Carman: k = k0 n^3 / (1 - n)^2 / (n0^3 / (1 - n0)^2), n = 1 - rho / rho_s from
    /// each soil particle's current density rho, k0 the given conductivity at the given n0.
    KozenyCarman,
}

/// Initial stress of a soil body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialStress {
    /// sigma_yy = -rho g depth below the body's top, sigma_xx = sigma_zz = k0 sigma_yy.
    Geostatic,
    /// Stress-free.
    Zero,
    /// Terzaghi's start: the geostatic state with the buoyant weight taken undrained. On each
    /// site its pore water shares, the skeleton carries (1 - B) of the geostatic stress and the
    /// pore water the rest, B times the geostatic sigma'_yy, above its hydrostatic pressure;
    /// B = m_v / (m_v + n / (rho_w c0^2)) (Skempton's B of the skeleton's compliance
    /// m_v = 1 / (K + 4G/3) beside the weakly compressible water's storage).
    Undrained,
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
        ("rigid", spec.rigid.is_some()),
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
    let k = within(
        &format!("{field}.hydraulic_conductivity"),
        k,
        CONDUCTIVITY,
        "m/s",
    )?;
    Ok(Some(Seepage {
        porosity: n,
        conductivity: k,
        grain_density: within(&format!("{field}.grain_density"), rho_s, DENSITY, "kg/m^3")?,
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
        (Some(rho), None) => within(&format!("{field}.density"), rho, DENSITY, "kg/m^3"),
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
            Some(v) => within(&format!("{field}.{name}"), v, MODULUS, "Pa").map(Some),
            None => Ok(None),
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
        rigid: spec.rigid.unwrap_or(false),
    })
}

/// The id of the material named `name`.
pub(super) fn id_of(materials: &[Material], name: &str) -> Option<u32> {
    materials.iter().find(|m| m.name == name).map(|m| m.id)
}

/// The material table, with defaults: a fluid's sound speed 10 sqrt(2 g H) of the tallest body
/// (or 10x the fastest initial speed), a soil's the P-wave speed of its moduli. Ids follow
/// `state::GROUP_ORDER` (soils, waters, airs), each kind by name. Fluids of one kind are one
/// fluid: they share their density, sound speed and viscosities.
pub(super) fn materials(case: &CaseFile, body_regions: &[Region]) -> Check<Vec<Material>> {
    if case.materials.len() > MAX_MATERIALS {
        return fail(
            "materials",
            format!(
                "a scene holds at most {MAX_MATERIALS} materials, got {}",
                case.materials.len()
            ),
        );
    }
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

    let mut materials: Vec<Material> = Vec::new();
    let rank = |kind: MaterialKind| GROUP_ORDER.iter().position(|&g| g == kind.phase());
    let mut ordered: Vec<_> = case.materials.iter().collect();
    ordered.sort_by_key(|(_, spec)| rank(spec.kind));
    for (name, spec) in ordered {
        let field = format!("materials.{name}");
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
            (None, Some(c)) => {
                let c = positive(&format!("{field}.sound_speed"), c)?;
                within(
                    &format!("{field}.sound_speed"),
                    c,
                    [0.0, SOUND_SPEED_MAX],
                    "m/s",
                )?
            }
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
        if !(viscosity.is_finite() && (0.0..=VISCOSITY_MAX).contains(&viscosity)) {
            return fail(
                format!("{field}.viscosity"),
                format!(
                    "must be a dynamic viscosity between 0 and {VISCOSITY_MAX:e} Pa s, got {}",
                    number(viscosity)
                ),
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
        materials.push(Material {
            name: name.clone(),
            kind: spec.kind,
            id: materials.len() as u32,
            phase: spec.kind.phase(),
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
    let water = (materials.iter()).find(|m| m.kind == MaterialKind::Water);
    if let Some((rho_w, c_w)) = water.map(|w| (w.rho0, w.c0)) {
        for air in materials.iter_mut().filter(|m| m.kind == MaterialKind::Air) {
            if case.materials[&air.name].sound_speed.is_none() {
                air.c0 = c_w * (rho_w / air.rho0).sqrt();
            }
        }
    }
    one_fluid_per_kind(&materials)?;
    Ok(materials)
}

/// Fluids of one kind are one fluid: each shares the first's density, sound speed, viscosity
/// and artificial viscosity (their pressure is one field and their pairs one kind of pair);
/// what is their own is their delta-SPH, damping and shifting.
fn one_fluid_per_kind(materials: &[Material]) -> Check<()> {
    for m in materials.iter().filter(|m| m.soil.is_none()) {
        let first = (materials.iter())
            .find(|f| f.kind == m.kind)
            .expect("m itself");
        let shared = [
            ("density", first.rho0, m.rho0, "kg/m^3"),
            ("sound_speed", first.c0, m.c0, "m/s"),
            ("viscosity", first.viscosity, m.viscosity, "Pa s"),
            ("viscosity_alpha", first.alpha, m.alpha, ""),
        ];
        if let Some((name, a, b, unit)) = shared.iter().find(|f| f.1 != f.2) {
            let unit = if unit.is_empty() {
                String::new()
            } else {
                format!(" {unit}")
            };
            return fail(
                format!("materials.{}.{name}", m.name),
                format!(
                    "{} materials of one scene are one fluid and share `{}`'s {name} \
                     ({a}{unit}), got {b}{unit}",
                    kind_name(m.kind),
                    first.name
                ),
            );
        }
    }
    Ok(())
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
/// each entry names two fluid materials of the case, of different kinds, once; it acts between
/// the two fluids, every material of each.
pub(super) fn surface_tension(case: &CaseFile, materials: &[Material]) -> Check<f64> {
    let mut sigma = None;
    for (k, spec) in case.surface_tension.iter().enumerate() {
        let field = format!("surface_tension[{k}]");
        let mut kinds = [MaterialKind::Water; 2];
        for (m, name) in spec.between.iter().enumerate() {
            let found = materials.iter().find(|mat| &mat.name == name);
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
        let c = within(
            &format!("{field}.coefficient"),
            c,
            [0.0, TENSION_MAX],
            "N/m",
        )?;
        sigma = Some(c);
    }
    Ok(sigma.unwrap_or(0.0))
}
