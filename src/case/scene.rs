//! A validated scene: its material table, the initial particles (walls first, then the moving
//! particles grouped by material), run controls and observers.

use std::collections::BTreeMap;

use super::geometry::{Region, ThinWall};
use super::schema::{ConductivityLaw, InitialStress, KernelKind, MaterialKind, Rect};
use crate::records::RecordSet;
use crate::state::{
    AIR, OPEN_BOTTOM, OPEN_LEFT, OPEN_RIGHT, OPEN_TOP, Particle, WATER, is_moving, tag_of,
};

/// A material of the scene: its kind gives its phase, its id is its row in the material table
/// (`Params::materials`) and, with the phase, each of its particles' tag.
#[derive(Debug, Clone)]
pub struct Material {
    pub name: String,
    pub kind: MaterialKind,
    /// Its index in the scene's materials: soils first, then waters, then airs, each kind by
    /// name.
    pub id: u32,
    /// Its kind's phase (`state::SOIL`, `WATER` or `AIR`).
    pub phase: u32,
    pub rho0: f64,
    /// Sound speed; for soil the P-wave speed sqrt((K + 4G/3) / rho0).
    pub c0: f64,
    pub alpha: f64,
    /// Dynamic viscosity, Pa s (0 for soil).
    pub viscosity: f64,
    pub delta: f64,
    pub damping: f64,
    /// Fluids: the particle shifting coefficient A (0: off).
    pub shifting: f64,
    /// The elasto-plastic model of a soil.
    pub soil: Option<SoilModel>,
}

impl Material {
    /// The tag of its particles.
    pub fn tag(&self) -> u32 {
        tag_of(self.phase, self.id)
    }

    /// The viscosity its drag through a soil takes, Pa s: its own, or where it has none (an
    /// inviscid free flow) its kind's (water 1.0e-3, air 1.8e-5).
    pub fn pore_viscosity(&self) -> f64 {
        match (self.viscosity, self.kind) {
            (mu, _) if mu > 0.0 => mu,
            (_, MaterialKind::Air) => 1.8e-5,
            _ => 1.0e-3,
        }
    }
}

/// The density and viscosity of the water a hydraulic conductivity is measured with (20 C), kg/m^3
/// and Pa s: the drag's reference where a soil's pores hold only air.
pub const CONDUCTIVITY_WATER: (f64, f64) = (1000.0, 1.0e-3);

/// The drag of Eq. (7) in a scene where soils and fluids exchange it: one coefficient, of the
/// first water through the first saturated soil, and each material's factor to it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragReference {
    /// C = rho_w |g| / k_ref, kg/(m^3 s).
    pub coefficient: f64,
    /// The first water's density, kg/m^3.
    pub rho_w: f64,
    /// Its viscosity in the pores, Pa s.
    pub mu_w: f64,
    /// The first saturated soil's hydraulic conductivity, m/s.
    pub k_ref: f64,
    /// |g|, m/s^2.
    pub g: f64,
}

impl DragReference {
    /// A material's factor to the coefficient: a saturated soil's k_ref / k (0 for a dry one),
    /// a fluid's mu / mu_w, so that a soil a and a fluid b exchange mu_b / K_a, K_a the soil's
    /// intrinsic permeability.
    pub fn resistivity(&self, m: &Material) -> f64 {
        match &m.soil {
            Some(soil) => soil.seepage.map_or(0.0, |s| self.k_ref / s.conductivity),
            None => m.pore_viscosity() / self.mu_w,
        }
    }

    /// The intrinsic permeability K = k mu_w / (rho_w |g|) of a soil of conductivity k, m^2.
    pub fn permeability(&self, k: f64) -> f64 {
        k * self.mu_w / (self.rho_w * self.g)
    }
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
    /// The pore-water coupling of a saturated soil.
    pub seepage: Option<Seepage>,
    /// A rigid skeleton: held where it starts.
    pub rigid: bool,
}

/// What a saturated soil's skeleton exchanges with its pore water (Eq. 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Seepage {
    /// Porosity n.
    pub porosity: f64,
    /// Hydraulic conductivity k, m/s.
    pub conductivity: f64,
    /// Grain density rho_s, kg/m^3; the skeleton's density is (1 - n) rho_s.
    pub grain_density: f64,
    /// How k follows the skeleton's porosity.
    pub law: ConductivityLaw,
}

impl Seepage {
    /// C = rho_w |g| / k: the drag per unit volume of the mixture, F = C q on the soil, q =
    /// n (v_w - v_s) Darcy's flux (v_w the pore water's velocity), so that F is the seepage
    /// force gamma_w q / k (the paper's Eq. 7); the water takes -n C q.
    pub fn drag(&self, rho_w: f64, g: f64) -> f64 {
        rho_w * g / self.conductivity
    }

    /// The conductivity at porosity `n` (the given k at the given porosity).
    pub fn conductivity_at(&self, n: f64) -> f64 {
        match self.law {
            ConductivityLaw::Constant => self.conductivity,
            ConductivityLaw::KozenyCarman => {
                let carman = |n: f64| n.powi(3) / (1.0 - n).powi(2);
                self.conductivity * carman(n) / carman(self.porosity)
            }
        }
    }

    /// rho_w / rho_s: the share of its weight a submerged skeleton loses to buoyancy.
    pub fn buoyancy(&self, rho_w: f64) -> f64 {
        rho_w / self.grain_density
    }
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
    /// A soil's (effective) stress component, Pa, tension positive: xx, yy or xy (0, 1, 2).
    Stress(usize),
}

impl Quantity {
    pub(crate) fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "p" => Quantity::Pressure,
            "rho" => Quantity::Density,
            "vx" => Quantity::Vx,
            "vy" => Quantity::Vy,
            "speed" => Quantity::Speed,
            "sxx" => Quantity::Stress(0),
            "syy" => Quantity::Stress(1),
            "sxy" => Quantity::Stress(2),
            _ => return None,
        })
    }
}

/// A validated observer.
#[derive(Debug, Clone)]
pub enum Observer {
    Front {
        name: String,
        material: u32,
        origin: f64,
    },
    Probe {
        name: String,
        quantity: Quantity,
        point: [f64; 2],
        /// Only this material's particles (all moving particles without one).
        material: Option<u32>,
    },
    KineticEnergy {
        name: String,
        material: Option<u32>,
    },
    PotentialEnergy {
        name: String,
        material: Option<u32>,
    },
    MaxSpeed {
        name: String,
        material: Option<u32>,
    },
    SurfaceHeight {
        name: String,
        material: u32,
        x: f64,
    },
    SurfaceProfile {
        name: String,
        material: u32,
        stations: Vec<f64>,
    },
    BlockEdge {
        name: String,
        material: u32,
        threshold: f64,
    },
    DarcyFlux {
        name: String,
        /// The saturated soil (its material id).
        material: u32,
        /// The pore fluid whose flux it reads.
        fluid: crate::observe::Select,
        y: f64,
        span: Option<[f64; 2]>,
    },
    Heave {
        name: String,
        material: u32,
        span: Option<[f64; 2]>,
    },
    Gradient {
        name: String,
        /// The saturated soil (its material id).
        material: u32,
        between: [f64; 2],
        span: Option<[f64; 2]>,
    },
    HeadLoss {
        name: String,
        /// Indices into the scene's head zones.
        upstream: usize,
        downstream: usize,
    },
    CentroidY {
        name: String,
        material: u32,
    },
    RiseVelocity {
        name: String,
        material: u32,
    },
    Circularity {
        name: String,
        material: u32,
    },
    GasVolume {
        name: String,
        /// The saturated soil (its material id).
        material: u32,
        /// [min, max] corners, m.
        region: [[f64; 2]; 2],
    },
    GasSaturation {
        name: String,
        material: u32,
        region: [[f64; 2]; 2],
    },
}

impl Observer {
    /// The observer's name (its column, or the stem of its columns, in observables.csv).
    pub fn name(&self) -> &str {
        match self {
            Observer::Front { name, .. }
            | Observer::Probe { name, .. }
            | Observer::KineticEnergy { name, .. }
            | Observer::PotentialEnergy { name, .. }
            | Observer::MaxSpeed { name, .. }
            | Observer::SurfaceHeight { name, .. }
            | Observer::SurfaceProfile { name, .. }
            | Observer::BlockEdge { name, .. }
            | Observer::DarcyFlux { name, .. }
            | Observer::Heave { name, .. }
            | Observer::Gradient { name, .. }
            | Observer::HeadLoss { name, .. }
            | Observer::CentroidY { name, .. }
            | Observer::RiseVelocity { name, .. }
            | Observer::Circularity { name, .. }
            | Observer::GasVolume { name, .. }
            | Observer::GasSaturation { name, .. } => name,
        }
    }

    /// Its columns in observables.csv: the name, or `<name>@<x>` per station of a profile.
    pub fn columns(&self) -> Vec<String> {
        match self {
            Observer::SurfaceProfile { name, stations, .. } => {
                stations.iter().map(|x| format!("{name}@{x}")).collect()
            }
            _ => vec![self.name().to_string()],
        }
    }

    /// Whether it reads the per-phase records (plastic strain, stresses, the pore fluid's
    /// porosity) besides the particles.
    pub fn needs_records(&self) -> bool {
        matches!(
            self,
            Observer::BlockEdge { .. }
                | Observer::DarcyFlux { .. }
                | Observer::Circularity { .. }
                | Observer::GasVolume { .. }
                | Observer::GasSaturation { .. }
                | Observer::Probe {
                    quantity: Quantity::Stress(_),
                    ..
                }
        )
    }
}

/// The viscous step limit's factor, dt <= VISCOUS_DT h^2 rho0 / mu: half the 0.125 of a
/// Laplacian viscosity, since the central pair force damps the velocity along a pair at up to
/// twice its rate (a Taylor-Green cell at nu = 1 gained energy at 0.125 and decays at 0.0625:
/// `tests/viscosity.rs`).
const VISCOUS_DT: f64 = 0.0625;

/// How close to a head schedule's breakpoint a time counts as past it, s: a sum of output
/// intervals falls short of a breakpoint by rounding.
const BREAK_TOLERANCE: f64 = 1e-9;

/// A head boundary (`hold_heads`): the water in `min..max` held at rho_w |g| (level(t) - y),
/// or the air in it at p(t) + rho_a g . (x - min).
#[derive(Debug, Clone, PartialEq)]
pub struct HeadZone {
    pub name: String,
    pub min: [f64; 2],
    pub max: [f64; 2],
    /// [t, level] (water, m) or [t, pressure] (air, Pa) points, times increasing: joined
    /// linearly, held before the first and after the last (one point for a constant value).
    pub schedule: Vec<[f64; 2]>,
    /// The phase it holds: `state::WATER` (a level) or `AIR` (a pressure).
    pub phase: u32,
}

impl HeadZone {
    /// The level at time `t` and its rate of change there (the rate of the piece that starts
    /// at `t`), m and m/s.
    pub fn level_at(&self, t: f64) -> (f64, f64) {
        let s = &self.schedule;
        let last = s[s.len() - 1];
        // Breakpoints within BREAK_TOLERANCE of `t` are passed, as `next_head_break` has them.
        let t_on = t + BREAK_TOLERANCE;
        if t_on < s[0][0] {
            return (s[0][1], 0.0);
        }
        match s.windows(2).find(|w| t_on < w[1][0]) {
            Some(w) => {
                let rate = (w[1][1] - w[0][1]) / (w[1][0] - w[0][0]);
                (w[0][1] + rate * (t - w[0][0]), rate)
            }
            None => (last[1], 0.0),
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
    /// Particles leaving the domain are removed (else they stop the run).
    pub remove_leaving: bool,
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
    /// The material table, by id: soils, then waters, then airs.
    pub materials: Vec<Material>,
    pub particles: Vec<Particle>,
    /// The initial per-phase record sets (soil stress in a scene with soil), one record per
    /// particle.
    pub records: Vec<RecordSet>,
    pub wall_count: usize,
    /// The wall shapes with their phases.
    pub wall_regions: Vec<(Region, u32)>,
    pub heads: Vec<HeadZone>,
    /// Background pressure of the fluids' equation of state, Pa.
    pub background_pressure: f64,
    /// Surface tension coefficient of the water-air interface, N/m (0: none).
    pub surface_tension: f64,
    /// Repulsion epsilon of the water-air pair: the extra pair pressure epsilon (|p_i| + |p_j|).
    pub interface_repulsion: f64,
    pub run: RunControls,
    pub observers: Vec<Observer>,
}

impl Scene {
    /// The thin walls, in case order (their index is the one their face particles' tags hold).
    pub fn thin_walls(&self) -> Vec<ThinWall> {
        (self.wall_regions.iter())
            .filter_map(|(r, _)| match r {
                Region::Thin(w) => Some(*w),
                _ => None,
            })
            .collect()
    }

    /// Number of moving (non-wall) particles.
    pub fn moving_count(&self) -> usize {
        self.particles.len() - self.wall_count
    }

    /// Moving particles of each material, by name.
    pub fn material_counts(&self) -> BTreeMap<String, usize> {
        let mut out = BTreeMap::new();
        for m in &self.materials {
            let n = self.particles.iter().filter(|p| p.tag == m.tag()).count();
            out.insert(m.name.clone(), n);
        }
        out
    }

    /// Longest possible step: the CFL limit at rest, cfl h / max c0, or the scene's constant
    /// limit (no step exceeds it).
    pub fn rest_dt_bound(&self) -> f64 {
        let c0 = (self.materials.iter()).map(|m| m.c0).fold(0.0, f64::max);
        (self.run.cfl * self.h / c0.max(1e-30)).min(self.dt_limit())
    }

    /// The step limits that are constants of the scene: the viscous one and the capillary
    /// 0.25 sqrt(rho h^3 / (2 pi sigma)) of the lighter fluid (VALIDATION.md section 6).
    pub fn dt_limit(&self) -> f64 {
        self.viscous_dt_limit().min(self.capillary_dt_limit())
    }

    /// The capillary step limit 0.25 sqrt(rho h^3 / (2 pi sigma)) of the lighter fluid (1e30 s
    /// without surface tension).
    pub fn capillary_dt_limit(&self) -> f64 {
        match (self.first_of(WATER), self.first_of(AIR)) {
            (Some(w), Some(a)) if self.surface_tension > 0.0 => {
                let rho = w.rho0.min(a.rho0);
                let h3 = self.h.powi(3);
                0.25 * (rho * h3 / (2.0 * std::f64::consts::PI * self.surface_tension)).sqrt()
            }
            _ => 1e30,
        }
    }

    /// Whether any of the scene's fluids shifts its particles.
    pub fn shifting(&self) -> bool {
        (self.materials.iter()).any(|m| m.shifting > 0.0 && self.has_material(m.id))
    }

    /// Whether the scene's water-air interface carries surface tension.
    pub fn has_surface_tension(&self) -> bool {
        self.surface_tension > 0.0 && self.has_phase(WATER) && self.has_phase(AIR)
    }

    /// The viscous step limit `VISCOUS_DT` h^2 rho0 / mu of the most viscous material (1e30 s
    /// without a viscous one).
    pub fn viscous_dt_limit(&self) -> f64 {
        (self.materials.iter())
            .map(|m| self.viscous_dt(m))
            .fold(1e30, f64::min)
    }

    /// The viscous step limit `VISCOUS_DT` h^2 rho0 / mu of material `m` (1e30 s without
    /// viscosity).
    pub fn viscous_dt(&self, m: &Material) -> f64 {
        match m.viscosity > 0.0 {
            true => VISCOUS_DT * self.h * self.h * m.rho0 / m.viscosity,
            false => 1e30,
        }
    }

    /// The sides of the domain through which a leaving particle is removed (`Params::open_sides`):
    /// none when the case stops on leaving particles, else every side but those a tank's wall
    /// runs along (its outer face within 4h of the domain's edge; its top only with a lid).
    pub fn open_sides(&self) -> u32 {
        if !self.run.remove_leaving {
            return 0;
        }
        let near = |a: f64, b: f64| (a - b).abs() <= 4.0 * self.h;
        let (d, mut open) = (
            &self.domain,
            OPEN_LEFT | OPEN_RIGHT | OPEN_BOTTOM | OPEN_TOP,
        );
        for (region, _) in &self.wall_regions {
            if let Region::Tank { open_top, .. } = region {
                let (lo, hi) = region.bounds();
                let closed = [
                    (OPEN_LEFT, near(lo[0], d.min[0])),
                    (OPEN_RIGHT, near(hi[0], d.max[0])),
                    (OPEN_BOTTOM, near(lo[1], d.min[1])),
                    (OPEN_TOP, !open_top && near(hi[1], d.max[1])),
                ];
                for (side, closes) in closed {
                    if closes {
                        open &= !side;
                    }
                }
            }
        }
        open
    }

    /// True when the scene has moving particles of `phase` (`state::SOIL`, `WATER`, `AIR`).
    pub fn has_phase(&self, phase: u32) -> bool {
        self.particles[self.wall_count..]
            .iter()
            .any(|p| p.phase() == phase)
    }

    /// True when the scene has moving particles of the material `id`.
    pub fn has_material(&self, id: u32) -> bool {
        let tag = self.material(id).map(|m| m.tag());
        (self.particles[self.wall_count..].iter()).any(|p| Some(p.tag) == tag)
    }

    /// Whether its soil and pore fluids exchange the drag of Eq. (7): a saturated soil (one
    /// with porosity, conductivity and grain density) and water or air particles.
    pub fn drag(&self) -> bool {
        self.drag_reference().is_some()
    }

    /// The drag's reference where soil and fluids exchange it: the first saturated soil with
    /// particles and the first water with particles, else (a soil whose pores hold only air)
    /// the water that defines a hydraulic conductivity, 1000 kg/m^3 and 1.0e-3 Pa s.
    pub fn drag_reference(&self) -> Option<DragReference> {
        let present = |m: &&Material| self.has_material(m.id);
        let soil =
            (self.materials.iter().filter(present)).find_map(|m| m.soil.and_then(|s| s.seepage))?;
        let water = (self.materials.iter().filter(present)).find(|m| m.phase == WATER);
        let (rho_w, mu_w) = match water {
            Some(w) => (w.rho0, w.pore_viscosity()),
            None if self.has_phase(AIR) => (CONDUCTIVITY_WATER.0, CONDUCTIVITY_WATER.1),
            None => return None,
        };
        let g = self.gravity[0].hypot(self.gravity[1]);
        Some(DragReference {
            coefficient: soil.drag(rho_w, g),
            rho_w,
            mu_w,
            k_ref: soil.conductivity,
            g,
        })
    }

    /// The first time after `t` at which a head schedule changes its rate (a breakpoint), if
    /// any: a backend advance runs one linear piece of every schedule. A breakpoint within
    /// `BREAK_TOLERANCE` of `t` counts as passed.
    pub fn next_head_break(&self, t: f64) -> Option<f64> {
        (self.heads.iter())
            .flat_map(|z| z.schedule.iter().map(|p| p[0]))
            .filter(|&b| b > t + BREAK_TOLERANCE)
            .min_by(f64::total_cmp)
    }

    /// The material of id `id`, if the scene has it.
    pub fn material(&self, id: u32) -> Option<&Material> {
        self.materials.get(id as usize)
    }

    /// The first material of `phase` the case defines (fluids of one kind share their equation
    /// of state and viscosity, so any of them speaks for its kind).
    pub fn first_of(&self, phase: u32) -> Option<&Material> {
        self.materials.iter().find(|m| m.phase == phase)
    }

    /// The material of the walls' equation of state (`Params::wall_material`) and mass: the
    /// first water, else the first fluid, else the first material.
    pub fn wall_material(&self) -> u32 {
        (self.first_of(WATER).or(self.first_of(AIR))).map_or(0, |m| m.id)
    }

    /// The material of a particle, if it is a moving (or removed) one of the scene.
    pub fn material_of(&self, p: &Particle) -> Option<&Material> {
        let m = self.material(p.material())?;
        (is_moving(p.phase()) || p.phase() == crate::state::REMOVED).then_some(m)
    }

    /// What in the scene is legal but likely wrong, one line each: a tank or rectangular wall
    /// thinner than the kernel's support 2h (the particles beside it meet a partial wall and
    /// can cross it when they hit it fast).
    pub fn warnings(&self) -> Vec<String> {
        let support = 2.0 * self.h;
        let mut out = Vec::new();
        for (w, (region, _)) in self.wall_regions.iter().enumerate() {
            let thickness = match region {
                Region::Tank { thickness, .. } => *thickness,
                Region::Rect(r) => (r.max[0] - r.min[0]).min(r.max[1] - r.min[1]),
                Region::Polygon(_) | Region::Circle(_) | Region::Thin(_) => continue,
            };
            // Lattice rounding: a wall of 2h within a hundredth of dx is 2h.
            if thickness < support - 0.01 * self.dx {
                // To the nanometre, without the sums' rounding (1.05 - 1.0).
                let nm = |v: f64| (v * 1e9).round() / 1e9;
                let (thickness, support) = (nm(thickness), nm(support));
                out.push(format!(
                    "walls[{w}] is {thickness} m thick, less than the kernel's support 2h = \
                     {support} m: particles beside it meet a partial wall and can cross it"
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Levels follow the schedule's linear pieces; a time a rounding short of a breakpoint is
    /// past it, for the level and for the next breakpoint alike.
    #[test]
    fn head_levels_follow_their_schedule() {
        let zone = HeadZone {
            name: "inlet".into(),
            min: [0.0; 2],
            max: [1.0; 2],
            schedule: vec![[0.2, 1.0], [0.3, 1.5], [0.5, 1.5]],
            phase: crate::state::WATER,
        };
        assert_eq!(zone.level_at(0.0), (1.0, 0.0));
        let (level, rate) = zone.level_at(0.25);
        assert!((level - 1.25).abs() < 1e-12 && (rate - 5.0).abs() < 1e-12);
        let short = 0.1 + 0.1 + 0.1; // 0.30000000000000004: past; 0.3 - 1e-12 too
        assert_eq!(zone.level_at(short), (1.5, 0.0));
        assert_eq!(zone.level_at(0.3 - 1e-12), (1.5, 0.0));
        assert_eq!(zone.level_at(0.9), (1.5, 0.0));
    }
}
