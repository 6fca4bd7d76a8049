//! JSON case schema (serde) and its validation into a [`Scene`] ready to simulate.
//!
//! Parsing reports the JSON path of a malformed value (`bodies[1].rectangle: missing field
//! max`); validation then checks every number and names the field and the value it rejects.

use std::collections::{BTreeMap, HashSet};
use std::path::Path;

use serde::Deserialize;

use crate::cpu::soil::artificial_stress;
use crate::error::{Error, Result};
use crate::geometry::{Lattice, Region};
use crate::state::{self, MATERIAL_SLOTS, Particle, Soil};

/// A case file as written: see `docs/case-format.md`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CaseFile {
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub domain: Rect,
    pub particle_spacing: f64,
    #[serde(default = "default_smoothing_ratio")]
    pub smoothing_ratio: f64,
    #[serde(default)]
    pub kernel: KernelKind,
    #[serde(default = "default_gravity")]
    pub gravity: [f64; 2],
    pub materials: BTreeMap<String, MaterialSpec>,
    pub bodies: Vec<BodySpec>,
    #[serde(default)]
    pub walls: Vec<WallSpec>,
    pub run: RunSpec,
    #[serde(default)]
    pub observers: Vec<ObserverSpec>,
}

fn default_smoothing_ratio() -> f64 {
    1.3
}
fn default_gravity() -> [f64; 2] {
    [0.0, -9.81]
}

/// Axis-aligned rectangle.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rect {
    pub min: [f64; 2],
    pub max: [f64; 2],
}

/// Smoothing kernel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// The paper's cubic B-spline (Eq. 3).
    #[default]
    CubicSpline,
    /// Wendland C2: free of the pairing instability, suited to h / dx of 1.5..2.
    WendlandC2,
}

impl KernelKind {
    /// Id in the GPU parameter block.
    pub fn id(self) -> u32 {
        match self {
            KernelKind::CubicSpline => state::KERNEL_CUBIC_SPLINE,
            KernelKind::WendlandC2 => state::KERNEL_WENDLAND_C2,
        }
    }
}

/// Kind of a material: which physics its particles follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MaterialKind {
    Water,
    Soil,
    Air,
}

/// A material as written in the case.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub kind: MaterialKind,
    /// Reference density, kg/m^3.
    pub density: f64,
    /// Numerical sound speed, m/s (default 10 sqrt(2 g H) of the tallest body).
    pub sound_speed: Option<f64>,
    /// Monaghan's artificial viscosity alpha (default 0.02).
    pub viscosity_alpha: Option<f64>,
    /// delta-SPH density diffusion (default 0.1 for water, 0 for soil; 0 turns it off).
    pub delta: Option<f64>,
    /// Mass-proportional damping rate, 1/s: acceleration -damping v (default 0).
    pub damping: Option<f64>,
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
}

/// Initial stress of a soil body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialStress {
    /// sigma_yy = -rho g depth below the body's top, sigma_xx = sigma_zz = k0 sigma_yy.
    Geostatic,
    /// Stress-free.
    Zero,
}

/// A body of moving particles: a rectangle or a polygon filled on the lattice.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub material: String,
    pub rectangle: Option<Rect>,
    pub polygon: Option<Vec<[f64; 2]>>,
    /// Initialise density and pressure hydrostatically below the body's top (default false).
    #[serde(default)]
    pub hydrostatic: bool,
    /// Initial velocity of every particle of the body, m/s (default at rest).
    #[serde(default)]
    pub velocity: [f64; 2],
}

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

/// Run controls.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    pub end_time: f64,
    #[serde(default = "default_cfl")]
    pub cfl: f64,
    /// Seconds between rows of observables.csv (default end_time / 100).
    pub output_interval: Option<f64>,
    /// Seconds between VTU frames (default end_time / 20).
    pub frame_interval: Option<f64>,
    /// Steps between per-material density normalisations, Eq. (5) (default 20; 0 = never).
    #[serde(default = "default_filter_interval")]
    pub density_filter_interval: u32,
}

fn default_cfl() -> f64 {
    0.2
}
fn default_filter_interval() -> u32 {
    20
}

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
    /// within h of `x`.
    SurfaceHeight,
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
}

/// A validated material in its slot.
#[derive(Debug, Clone)]
pub struct Material {
    pub name: String,
    pub kind: MaterialKind,
    pub slot: u32,
    pub rho0: f64,
    /// Sound speed; for soil the P-wave speed sqrt((K + 4G/3) / rho0).
    pub c0: f64,
    pub alpha: f64,
    pub delta: f64,
    pub damping: f64,
    /// The elasto-plastic model of a soil.
    pub soil: Option<SoilModel>,
}

/// Drucker-Prager soil (plane strain, fitted to Mohr-Coulomb as Bui et al. 2008 do).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SoilModel {
    /// Bulk modulus K, Pa.
    pub bulk: f64,
    /// Shear modulus G, Pa.
    pub shear: f64,
    /// Friction angle, degrees.
    pub friction_deg: f64,
    /// Cohesion, Pa.
    pub cohesion: f64,
    /// Dilatancy angle, degrees.
    pub dilatancy_deg: f64,
    pub initial_stress: InitialStress,
    pub k0: f64,
    pub artificial_stress: f64,
}

impl SoilModel {
    /// Poisson's ratio (3K - 2G) / (2 (3K + G)).
    pub fn poisson(&self) -> f64 {
        (3.0 * self.bulk - 2.0 * self.shear) / (2.0 * (3.0 * self.bulk + self.shear))
    }

    /// Constrained (oedometric) modulus K + 4G/3.
    pub fn constrained_modulus(&self) -> f64 {
        self.bulk + 4.0 / 3.0 * self.shear
    }

    /// Drucker-Prager coefficient tan(a) / sqrt(9 + 12 tan^2 a) of an angle in degrees.
    pub fn dp_alpha(angle_deg: f64) -> f64 {
        let t = angle_deg.to_radians().tan();
        t / (9.0 + 12.0 * t * t).sqrt()
    }

    /// alpha_phi of the friction angle.
    pub fn alpha_phi(&self) -> f64 {
        Self::dp_alpha(self.friction_deg)
    }

    /// alpha_psi of the dilatancy angle.
    pub fn alpha_psi(&self) -> f64 {
        Self::dp_alpha(self.dilatancy_deg)
    }

    /// k_c = 3 c / sqrt(9 + 12 tan^2 phi).
    pub fn k_c(&self) -> f64 {
        let t = self.friction_deg.to_radians().tan();
        3.0 * self.cohesion / (9.0 + 12.0 * t * t).sqrt()
    }
}

/// Probe quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quantity {
    Pressure,
    Density,
    Vx,
    Vy,
    Speed,
}

impl Quantity {
    fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "p" => Quantity::Pressure,
            "rho" => Quantity::Density,
            "vx" => Quantity::Vx,
            "vy" => Quantity::Vy,
            "speed" => Quantity::Speed,
            _ => return None,
        })
    }
}

/// A validated observer.
#[derive(Debug, Clone)]
pub enum Observer {
    Front {
        name: String,
        slot: u32,
        origin: f64,
    },
    Probe {
        name: String,
        quantity: Quantity,
        point: [f64; 2],
    },
    KineticEnergy {
        name: String,
        slot: Option<u32>,
    },
    PotentialEnergy {
        name: String,
        slot: Option<u32>,
    },
    MaxSpeed {
        name: String,
        slot: Option<u32>,
    },
    SurfaceHeight {
        name: String,
        slot: u32,
        x: f64,
    },
}

impl Observer {
    /// Column name in observables.csv.
    pub fn name(&self) -> &str {
        match self {
            Observer::Front { name, .. }
            | Observer::Probe { name, .. }
            | Observer::KineticEnergy { name, .. }
            | Observer::PotentialEnergy { name, .. }
            | Observer::MaxSpeed { name, .. }
            | Observer::SurfaceHeight { name, .. } => name,
        }
    }
}

/// Run controls after defaults.
#[derive(Debug, Clone)]
pub struct RunControls {
    pub end_time: f64,
    pub cfl: f64,
    pub output_interval: f64,
    pub frame_interval: f64,
    pub filter_interval: u32,
}

/// A validated scene with its initial particles (walls first, then bodies).
#[derive(Debug, Clone)]
pub struct Scene {
    pub name: String,
    pub description: String,
    pub domain: Rect,
    pub dx: f64,
    pub h: f64,
    pub kernel: KernelKind,
    pub gravity: [f64; 2],
    /// Materials by slot (`state::WATER`, `SOIL`, `AIR`).
    pub materials: [Option<Material>; MATERIAL_SLOTS],
    pub particles: Vec<Particle>,
    /// Soil records, one per particle, when the scene has soil (else empty).
    pub soil: Vec<Soil>,
    pub wall_count: usize,
    pub run: RunControls,
    pub observers: Vec<Observer>,
}

impl Scene {
    /// Number of moving (non-wall) particles.
    pub fn moving_count(&self) -> usize {
        self.particles.len() - self.wall_count
    }

    /// Moving particles of each material, by name.
    pub fn material_counts(&self) -> BTreeMap<String, usize> {
        let mut out = BTreeMap::new();
        for m in self.materials.iter().flatten() {
            let n = self.particles.iter().filter(|p| p.phase == m.slot).count();
            out.insert(m.name.clone(), n);
        }
        out
    }

    /// Longest possible step: the CFL limit at rest, cfl h / max c0 (no step exceeds it).
    pub fn rest_dt_bound(&self) -> f64 {
        let c0 = self
            .materials
            .iter()
            .flatten()
            .map(|m| m.c0)
            .fold(0.0, f64::max);
        self.run.cfl * self.h / c0.max(1e-30)
    }

    /// True when the scene has moving particles of the material in `slot`.
    pub fn has(&self, slot: u32) -> bool {
        self.particles[self.wall_count..]
            .iter()
            .any(|p| p.phase == slot)
    }

    /// The material in a slot, if the scene has it.
    pub fn material(&self, slot: u32) -> Option<&Material> {
        self.materials.get(slot as usize).and_then(|m| m.as_ref())
    }
}

/// Reads and validates a case file.
pub fn load_scene(path: impl AsRef<Path>) -> Result<Scene> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    parse_scene(&text, &path.display().to_string())
}

/// Parses and validates case JSON; `origin` names the source in error messages.
pub fn parse_scene(text: &str, origin: &str) -> Result<Scene> {
    let de = &mut serde_json::Deserializer::from_str(text);
    let case: CaseFile = serde_path_to_error::deserialize(de).map_err(|e| {
        let field = e.path().to_string();
        let inner = e.into_inner();
        Error::Case {
            path: origin.to_string(),
            field: if field == "." { "(case)".into() } else { field },
            message: inner.to_string(),
        }
    })?;
    validate(case).map_err(|(field, message)| Error::Case {
        path: origin.to_string(),
        field,
        message,
    })
}

type Check<T> = std::result::Result<T, (String, String)>;

fn fail<T>(field: impl Into<String>, message: impl Into<String>) -> Check<T> {
    Err((field.into(), message.into()))
}

fn positive(field: &str, v: f64) -> Check<f64> {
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
) -> Check<Region> {
    match (rectangle, polygon) {
        (Some(r), None) => {
            check_rect(&format!("{field}.rectangle"), r)?;
            Ok(Region::Rect(*r))
        }
        (None, Some(p)) => {
            check_polygon(&format!("{field}.polygon"), p)?;
            Ok(Region::Polygon(p.clone()))
        }
        _ => fail(field, "give exactly one shape: `rectangle` or `polygon`"),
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
    ];
    match given.iter().find(|g| g.1) {
        Some((name, _)) => fail(
            format!("{field}.{name}"),
            format!("applies to soil only, not to {}", kind_name(spec.kind)),
        ),
        None => Ok(()),
    }
}

/// The elastic moduli (any two of E, nu, K, G), the Drucker-Prager parameters and the initial
/// stress of a soil, checked.
fn soil_model(field: &str, spec: &MaterialSpec) -> Check<SoilModel> {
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

fn validate(case: CaseFile) -> Check<Scene> {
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

    // Bodies first pass: shapes and their heights (for the default sound speed).
    let mut body_regions = Vec::new();
    for (b, body) in case.bodies.iter().enumerate() {
        let field = format!("bodies[{b}]");
        let region = shape_region(&field, &body.rectangle, &body.polygon)?;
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

    // Materials.
    let mut materials: [Option<Material>; MATERIAL_SLOTS] = Default::default();
    for (name, spec) in &case.materials {
        let field = format!("materials.{name}");
        let slot = match spec.kind {
            MaterialKind::Water => state::WATER,
            MaterialKind::Soil => state::SOIL,
            MaterialKind::Air => {
                return fail(
                    format!("{field}.kind"),
                    "`air` is not available in this version: `water` and `soil` run so far",
                );
            }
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
        let rho0 = positive(&format!("{field}.density"), spec.density)?;
        let soil = match spec.kind {
            MaterialKind::Soil => Some(soil_model(&field, spec)?),
            _ => {
                no_soil_fields(&field, spec)?;
                None
            }
        };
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
                if c <= 0.0 {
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
        materials[slot as usize] = Some(Material {
            name: name.clone(),
            kind: spec.kind,
            slot,
            rho0,
            c0,
            alpha,
            delta,
            damping,
            soil,
        });
    }
    let slot_of = |name: &str| {
        materials
            .iter()
            .flatten()
            .find(|m| m.name == name)
            .map(|m| m.slot)
    };
    // Walls take the fluid's density for their mass (their fluid pressure and density follow
    // water's equation of state), else the first material's; soil treats them by volume.
    let wall_rho = materials
        .iter()
        .flatten()
        .find(|m| m.kind != MaterialKind::Soil)
        .or(materials.iter().flatten().next())
        .map(|m| m.rho0)
        .unwrap_or(1000.0);

    // Particles: walls first, then bodies on free lattice sites.
    let lattice = Lattice::new(dx);
    let mut taken: HashSet<(i64, i64)> = HashSet::new();
    let mut particles = Vec::new();
    let default_layers = (2.0 * h / dx).ceil() as u32;
    for (w, wall) in case.walls.iter().enumerate() {
        let field = format!("walls[{w}]");
        let layers = wall.layers.unwrap_or(default_layers);
        if layers == 0 || layers > 16 {
            return fail(
                format!("{field}.layers"),
                format!("must lie in 1..=16, got {layers}"),
            );
        }
        let region = match (&wall.tank, &wall.rectangle, &wall.polygon) {
            (Some(t), None, None) => {
                check_rect(&format!("{field}.tank"), t)?;
                Region::Tank {
                    inner: *t,
                    thickness: layers as f64 * dx,
                    open_top: wall.open_top,
                }
            }
            (None, r, p) if r.is_some() || p.is_some() => shape_region(&field, r, p)?,
            _ => {
                return fail(
                    &field,
                    "give exactly one shape: `tank`, `rectangle` or `polygon`",
                );
            }
        };
        let (lo, hi) = region.bounds();
        check_inside(&field, lo, hi, &case.domain)?;
        let phase = match wall.slip {
            Slip::Free => state::WALL_FREE_SLIP,
            Slip::NoSlip => state::WALL_NO_SLIP,
        };
        let before = particles.len();
        for (site, pos) in lattice.fill(&region) {
            if taken.insert(site) {
                particles.push(Particle {
                    pos: [pos[0] as f32, pos[1] as f32],
                    vel: [0.0; 2],
                    rho: wall_rho as f32,
                    p: 0.0,
                    mass: (wall_rho * dx * dx) as f32,
                    phase,
                });
            }
        }
        if particles.len() == before {
            return fail(&field, format!("holds no new lattice site at spacing {dx}"));
        }
    }
    let wall_count = particles.len();
    let mut soil_stress: Vec<(usize, [f32; 4])> = Vec::new();
    for (b, (body, region)) in case.bodies.iter().zip(&body_regions).enumerate() {
        let field = format!("bodies[{b}]");
        let slot = slot_of(&body.material).expect("checked above");
        let mat = materials[slot as usize].as_ref().expect("slot filled");
        if body.hydrostatic && mat.soil.is_some() {
            return fail(
                format!("{field}.hydrostatic"),
                "applies to water; a soil body's initial stress is its material's \
                 `initial_stress`",
            );
        }
        let stiffness = mat.rho0 * mat.c0 * mat.c0 / 7.0;
        let top = region.bounds().1[1];
        let before = particles.len();
        for (site, pos) in lattice.fill(region) {
            if !taken.insert(site) {
                continue;
            }
            let mut rho = mat.rho0;
            let mut p = 0.0;
            if let Some(soil) = &mat.soil {
                let depth = top - pos[1];
                let syy = match soil.initial_stress {
                    InitialStress::Geostatic => -mat.rho0 * (-case.gravity[1]) * depth,
                    InitialStress::Zero => 0.0,
                };
                let sxx = soil.k0 * syy;
                p = -(sxx + syy + sxx) / 3.0;
                soil_stress.push((particles.len(), [sxx as f32, syy as f32, 0.0, sxx as f32]));
            } else if body.hydrostatic {
                p = mat.rho0 * (-case.gravity[1]) * (top - pos[1]);
                rho = mat.rho0 * (p / stiffness + 1.0).max(1e-6).powf(1.0 / 7.0);
            }
            particles.push(Particle {
                pos: [pos[0] as f32, pos[1] as f32],
                vel: [body.velocity[0] as f32, body.velocity[1] as f32],
                rho: rho as f32,
                p: p as f32,
                mass: (mat.rho0 * dx * dx) as f32,
                phase: slot,
            });
        }
        if particles.len() == before {
            return fail(
                &field,
                format!("fills no lattice site at spacing {dx} (too small, or inside a wall)"),
            );
        }
    }

    // Soil records: the initial stress of soil particles, zero elsewhere (walls fill theirs from
    // the soil as the run starts); none at all in a scene without soil.
    let mut soil = Vec::new();
    if let Some(model) = materials[state::SOIL as usize]
        .as_ref()
        .and_then(|m| m.soil)
    {
        soil = vec![Soil::default(); particles.len()];
        for (i, stress) in soil_stress {
            soil[i].stress = stress;
            soil[i].art =
                artificial_stress(stress, particles[i].rho, model.artificial_stress as f32);
        }
    }

    // Run controls.
    let r = &case.run;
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

    // Observers.
    let mut observers = Vec::new();
    let mut names = HashSet::new();
    for (o, spec) in case.observers.iter().enumerate() {
        let field = format!("observers[{o}]");
        let material_slot = |required: bool| -> Check<Option<u32>> {
            match &spec.material {
                Some(m) => slot_of(m).map(Some).ok_or_else(|| {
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
                        format!("unknown quantity `{q}` (one of p, rho, vx, vy, speed)"),
                    )
                })?;
                if spec.name.is_some() {
                    return fail(
                        format!("{field}.name"),
                        "a probe's column is always named <quantity>@<x>,<y>: remove the name",
                    );
                }
                Observer::Probe {
                    name: format!("{q}@{},{}", point[0], point[1]),
                    quantity,
                    point,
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
        };
        if obs.name() == "t" || !names.insert(obs.name().to_string()) {
            return fail(
                format!("{field}.name"),
                format!("`{}` is already a column of observables.csv", obs.name()),
            );
        }
        observers.push(obs);
    }

    Ok(Scene {
        name: case.name,
        description: case.description,
        domain: case.domain,
        dx,
        h,
        kernel: case.kernel,
        gravity: case.gravity,
        materials,
        particles,
        soil,
        wall_count,
        run: RunControls {
            end_time,
            cfl: r.cfl,
            output_interval,
            frame_interval,
            filter_interval: r.density_filter_interval,
        },
        observers,
    })
}
