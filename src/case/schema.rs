//! The JSON case format as written (serde): `docs/case-format.md` describes every field.
//! Nothing here is checked beyond its JSON type; `validate` checks the values.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::state;

/// A case file as written.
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
    /// Regions whose water is held at a piezometric level.
    #[serde(default)]
    pub heads: Vec<HeadSpec>,
    /// Background pressure p_b of the fluids' equation of state, Pa (default 0): keeps the
    /// pressure positive at a water-air interface in a closed domain.
    pub background_pressure: Option<f64>,
    /// Repulsion epsilon between water and air particles (default 0): an extra pair pressure
    /// epsilon (|p_i| + |p_j|) across the interface that keeps the two fluids' particles apart.
    pub interface_repulsion: Option<f64>,
    /// Surface tension of fluid interfaces, one entry per pair of materials.
    #[serde(default)]
    pub surface_tension: Vec<SurfaceTensionSpec>,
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

/// The surface tension coefficient of the interface between two fluid materials.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceTensionSpec {
    /// The two materials (their names).
    pub between: [String; 2],
    /// Coefficient sigma, N/m.
    pub coefficient: f64,
}

/// A circle: centre and radius, m.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Circle {
    pub center: [f64; 2],
    pub radius: f64,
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
}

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
    pub circle: Option<Circle>,
    /// Tank without a lid (default true).
    #[serde(default = "default_true")]
    pub open_top: bool,
    /// Layers of wall particles of a tank (default ceil(2h/dx)).
    pub layers: Option<u32>,
    #[serde(default)]
    pub slip: Slip,
}

/// A head boundary: the water inside `region` is held at the hydrostatic pressure of a
/// piezometric `level`, rho_w |g| (level - y), constant or on a schedule.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeadSpec {
    pub name: String,
    pub region: Rect,
    pub level: LevelSpec,
}

/// A piezometric level, m: one value, or [t, level] points (s, m) joined linearly and held
/// before the first and after the last.
#[derive(Debug, Clone, Deserialize)]
#[serde(untagged)]
pub enum LevelSpec {
    Constant(f64),
    Schedule(Vec<[f64; 2]>),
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
    /// What happens to a particle that leaves the domain through an open side.
    #[serde(default)]
    pub leaving_particles: Leaving,
}

/// What happens to a particle that leaves the domain.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum Leaving {
    /// It is removed and counted; the run goes on.
    #[default]
    Remove,
    /// The run stops, naming it.
    Stop,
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
    /// within dx of `x` (0 where none is).
    SurfaceHeight,
    /// Surface heights at each of `stations`, one column `<name>@<x>` each.
    SurfaceProfile,
    /// Angle (degrees from the floor) of the edge of a soil block that has not yielded: the
    /// particles whose plastic strain stays below `threshold`, their largest x in bands of
    /// height, fitted by a line.
    BlockEdge,
    /// Specific discharge q = n (v_w - v_s) through the horizontal line at `y` across `span`
    /// in a saturated soil, m/s, positive up.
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
    /// Head zones of a `head_loss` observer (their names).
    pub upstream: Option<String>,
    pub downstream: Option<String>,
}
