//! Particle state and control blocks shared bit-for-bit with the WGSL shaders.
//!
//! Every struct here is `#[repr(C)]` and `Pod`; `tests/shaders.rs` checks with naga that the WGSL
//! declarations in `shaders/common.wgsl` have the same size and member offsets.

use bytemuck::{Pod, Zeroable};

/// Workgroup size of every particle and cell kernel (`WG` in `common.wgsl`).
pub const WORKGROUP: u32 = 64;

/// Most materials a scene holds: the size of the material table (`Params::materials`).
pub const MAX_MATERIALS: usize = 16;
/// Phases of moving particles: a phase below this moves.
pub const PHASES: u32 = 3;
/// Phase of water: weakly compressible.
pub const WATER: u32 = 0;
/// Phase of soil: elasto-plastic, with a full stress tensor in its [`Soil`] record.
pub const SOIL: u32 = 1;
/// Phase of air: a light fluid, immiscible with water.
pub const AIR: u32 = 2;
/// The order of the phases in which a scene stores its moving particles, after the walls; a
/// scene's material ids follow it (soils, then waters, then airs), and its particles are
/// stored material by material, so that each material, each phase and the fluids (water and
/// air) together are one range.
pub const GROUP_ORDER: [u32; PHASES as usize] = [SOIL, WATER, AIR];
/// Phase of a virtual boundary particle on a free-slip wall.
pub const WALL_FREE_SLIP: u32 = 3;
/// Phase of a virtual boundary particle on a no-slip wall.
pub const WALL_NO_SLIP: u32 = 4;

/// Bits of `Params::open_sides`.
pub const OPEN_LEFT: u32 = 1;
pub const OPEN_RIGHT: u32 = 2;
pub const OPEN_BOTTOM: u32 = 4;
pub const OPEN_TOP: u32 = 8;

/// Kernel id of the paper's cubic B-spline (Eq. 3).
pub const KERNEL_CUBIC_SPLINE: u32 = 0;
/// Kernel id of Wendland's C2 kernel.
pub const KERNEL_WENDLAND_C2: u32 = 1;

/// Phase of a particle that left the domain through an open side: it stays in its slot but
/// takes part in nothing.
pub const REMOVED: u32 = 5;

/// A particle's tag holds its phase in the low `PHASE_BITS` bits and its material id (an index
/// into the material table) in the next 8; walls and removed particles keep the phase only,
/// except a thin wall's face particles, which hold their face above `FACE_SHIFT` ([`face_tag`]).
pub const PHASE_BITS: u32 = 8;
/// The phase bits of a tag.
pub const PHASE_MASK: u32 = (1 << PHASE_BITS) - 1;
/// The material bits of a tag, shifted down.
pub const MATERIAL_MASK: u32 = 255;
/// A thin wall's face particle holds 1 + 2 w + side in the 4 bits from this one: w the wall
/// (`Params::thin_walls`), side 0 for its left face (the side where (b - a) x (p - a) > 0),
/// 1 for its right one; and `IN_WALL` where it stands in the wall's own half (seen from its
/// side always), not past the centre line (seen only where the wall hides its site).
pub const FACE_SHIFT: u32 = 16;
/// The face bits of a tag, shifted down.
pub const FACE_MASK: u32 = 15;
/// A face particle in the wall's own half (see [`FACE_SHIFT`]).
pub const IN_WALL: u32 = 1 << 20;
/// Most thin walls a scene holds (`Params::thin_walls`).
pub const MAX_THIN_WALLS: usize = 4;

/// The phase of a tag.
#[inline(always)]
pub fn phase_of(tag: u32) -> u32 {
    tag & PHASE_MASK
}

/// The material id of a tag (0 for walls).
#[inline(always)]
pub fn material_of(tag: u32) -> u32 {
    (tag >> PHASE_BITS) & MATERIAL_MASK
}

/// The tag of a wall particle of `phase` on the `side` face (0 left, 1 right) of thin wall `w`,
/// in the wall's own half (`in_wall`) or past its centre line.
#[inline(always)]
pub fn face_tag(phase: u32, w: usize, side: u32, in_wall: bool) -> u32 {
    let own = if in_wall { IN_WALL } else { 0 };
    phase | ((1 + 2 * w as u32 + side) << FACE_SHIFT) | own
}

/// The tag of a particle of `phase` and material `material`.
#[inline(always)]
pub fn tag_of(phase: u32, material: u32) -> u32 {
    phase | (material << PHASE_BITS)
}

/// True for virtual boundary (wall) particles.
#[inline(always)]
pub fn is_wall(phase: u32) -> bool {
    phase.wrapping_sub(WALL_FREE_SLIP) < 2
}

/// True for the fluid particles: water and air.
#[inline(always)]
pub fn is_fluid(phase: u32) -> bool {
    phase == WATER || phase == AIR
}

/// True for the particles of a material (not walls, not removed ones).
#[inline(always)]
pub fn is_moving(phase: u32) -> bool {
    phase < PHASES
}

/// One SPH particle: 32 bytes. Walls use the same record; their `vel`, `rho` and `p` hold the
/// values extrapolated from the fluid by the `wall_state` pass.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Particle {
    pub pos: [f32; 2],
    pub vel: [f32; 2],
    pub rho: f32,
    pub p: f32,
    pub mass: f32,
    /// Phase (`WATER`, `SOIL`, `AIR`, a wall's `WALL_FREE_SLIP` or `WALL_NO_SLIP`, or `REMOVED`)
    /// and material id: [`tag_of`].
    pub tag: u32,
}

impl Particle {
    /// Its phase.
    #[inline(always)]
    pub fn phase(&self) -> u32 {
        phase_of(self.tag)
    }

    /// Its material id (meaningful for moving particles; a removed one keeps its own).
    #[inline(always)]
    pub fn material(&self) -> u32 {
        material_of(self.tag)
    }
}

/// Time derivatives from the momentum pass: acceleration and density rate. 16 bytes. Walls
/// never integrate: their `acc` holds the unit normal from the wall into the fluid
/// (`wall_state`), which the artificial viscosity of a wall pair takes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Rate {
    pub acc: [f32; 2],
    pub drho: f32,
    pub _pad: f32,
}

/// What f32 could not take of a step's update in `drift` (Fast2Sum), added to the next: so a
/// slow quasi-static motion or compression below the resolution per step still accumulates
/// (pore water drains at d rho / dt ~ 0.1 kg/m^3/s, a thousandth of rho's ULP per step). 16
/// bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Carry {
    pub pos: [f32; 2],
    pub rho: f32,
    pub _pad: f32,
}

/// A particle's place in a mixture of soil and pore fluid: a fluid particle's porosity n (1
/// outside the soil), the share of its volume the fluid fills, and the skeleton's velocity v_s
/// around it (`pore_state`; soil and walls keep n = 1 and v_s = 0); and each soil and fluid
/// particle's own-layer sum M = sum_j V_j W_ij (`own_volume_sum`). A fluid particle's own volume
/// is m / (n rho) (rho the fluid's own density, m / rho the volume of its fluid alone) and it
/// moves at the pore velocity v; the Darcy flux at it is n (v - v_s). 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq, Pod, Zeroable)]
pub struct Pore {
    pub skeleton_vel: [f32; 2],
    pub porosity: f32,
    pub own_volume: f32,
}

impl Default for Pore {
    /// Outside the soil: all fluid, no skeleton.
    fn default() -> Self {
        Pore {
            skeleton_vel: [0.0; 2],
            porosity: 1.0,
            own_volume: 0.0,
        }
    }
}

/// Most head zones a scene holds.
pub const MAX_HEADS: u32 = 8;

/// A head zone as the `hold_heads` pass reads it: the water in `min..max` is held at
/// rho_w |g| (level + rate t - y) (the air at level + rate t + rho_a g . (x - min)), t the time since the start of the current advance (which
/// the host splits at the schedule's breakpoints, so the level is linear within it), with the
/// mass rho_w V of the volume V = `lattice_sum / sum_j W_ij` its particle fills. 32 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Head {
    pub min: [f32; 2],
    pub max: [f32; 2],
    pub level: f32,
    pub rate: f32,
    /// dx^2 sum W over the particle lattice: a particle's volume is this over its kernel sum.
    pub lattice_sum: f32,
    /// The phase it holds: `WATER` at the hydrostatic pressure of `level`, `AIR` at the
    /// pressure `level` (Pa) at `min`, hydrostatic in the air's weight.
    pub phase: u32,
}

/// Constants of one material of the table. 96 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct MaterialParams {
    /// Reference density (kg/m^3).
    pub rho0: f32,
    /// Numerical sound speed (m/s); for soil the elastic P-wave speed sqrt((K + 4G/3) / rho0).
    pub c0: f32,
    /// Tait stiffness B = rho0 c0^2 / gamma (Pa).
    pub stiffness: f32,
    /// Artificial viscosity coefficient (Monaghan's alpha).
    pub alpha: f32,
    /// delta-SPH density diffusion coefficient (0 disables it).
    pub delta: f32,
    /// Soil: bulk modulus K (Pa).
    pub bulk: f32,
    /// Soil: shear modulus G (Pa).
    pub shear: f32,
    /// Soil: Drucker-Prager friction coefficient alpha_phi = tan(phi) / sqrt(9 + 12 tan^2 phi).
    pub alpha_phi: f32,
    /// Soil: Drucker-Prager cohesion term k_c = 3 c / sqrt(9 + 12 tan^2 phi) (Pa).
    pub k_c: f32,
    /// Soil: dilatancy coefficient alpha_psi, as alpha_phi with the dilatancy angle.
    pub alpha_psi: f32,
    /// Soil: artificial stress coefficient epsilon (Gray et al. 2001; 0 disables it).
    pub art_stress: f32,
    /// 1 / W(dx), the reference kernel value of a soil's artificial stress and of a fluid's
    /// shifting (its anti-clumping term).
    pub inv_w_dx: f32,
    /// Mass-proportional damping rate (1/s): acceleration -damping v (0 for none).
    pub damping: f32,
    /// Fluids: dynamic viscosity mu (Pa s) of the laminar viscous term.
    pub viscosity: f32,
    /// Its factor in the drag of Eq. (7), relative to the scene's `Params::drag`: a soil's
    /// k_ref / k (k_ref the conductivity of the scene's first saturated soil; 0 for a dry
    /// soil), a fluid's mu / mu_w (its viscosity over the first water's). A pair of a soil a
    /// and a fluid b exchanges the drag C R_a R_b = mu_b / K_a per unit volume of the mixture
    /// and unit Darcy flux, K_a = k_a mu_w / (rho_w |g|) the soil's intrinsic
    /// permeability.
    pub resistivity: f32,
    /// Saturated soil: rho_w / rho_s, its buoyancy per unit gravity where water covers it.
    pub buoyancy: f32,
    /// Saturated soil with Kozeny-Carman conductivity: its reference solid fraction 1 - n0
    /// (`rho0 / rho_s`); 0 for a constant conductivity.
    pub kozeny_solid: f32,
    /// Fluids: particle shifting's diffusivity over h, A c0 (m/s; 0: off), A the material's
    /// coefficient and c0 the slowest sound speed of the scene's fluids.
    pub shifting: f32,
    /// Fluids: the rest density of the other fluid (air's for water, water's for air), by which
    /// the surface tension force is shared; 0 without one.
    pub other_rho0: f32,
    /// Fluids: the other fluid's viscosity, which the pair's harmonic mean takes.
    pub other_viscosity: f32,
    /// Soil: 1 for a rigid skeleton, held where it starts (`kick` keeps it at rest), else 0.
    pub rigid: f32,
    /// Saturated soil: its solid fraction 1 - n0 at rho0 (a particle's is solid rho / rho0),
    /// which the pore fluid around it does not fill; 0 for a dry soil and the fluids.
    pub solid: f32,
    pub _pad: [f32; 2],
}

/// Stress state of a soil particle (and, on walls, the stress and velocity extrapolated from
/// the soil). 48 bytes. Stresses are tension-positive, Pa.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Soil {
    /// sigma_xx, sigma_yy, sigma_xy, sigma_zz (plane strain keeps sigma_zz).
    pub stress: [f32; 4],
    /// Artificial stress R / rho^2 (xx, yy, xy) from the tensile principal stresses.
    pub art: [f32; 3],
    /// Accumulated equivalent plastic shear strain, sum of dlambda / sqrt(3).
    pub plastic_strain: f32,
    /// Walls: the mirrored soil velocity (no-slip: -v_f; free-slip: v_f with its normal part
    /// reversed). Unused on soil particles.
    pub wall_vel: [f32; 2],
    /// Maximum (engineering) shear strain rate sqrt((exx - eyy)^2 + (2 exy)^2), 1/s.
    pub shear_rate: f32,
    pub _pad: f32,
}

impl Soil {
    /// Mean pressure -(sxx + syy + szz) / 3, compression positive.
    pub fn mean_pressure(&self) -> f32 {
        -(self.stress[0] + self.stress[1] + self.stress[3]) / 3.0
    }
}

/// Uniform parameters of a simulation, written once. 1728 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Params {
    pub grid_origin: [f32; 2],
    pub cell_size: f32,
    pub inv_cell_size: f32,
    pub grid_dim: [u32; 2],
    pub n_particles: u32,
    pub n_cells: u32,
    pub gravity: [f32; 2],
    /// Smoothing length h (support radius 2h).
    pub h: f32,
    /// Kernel normalisation: 10 / (7 pi h^2) for the cubic B-spline (the paper's Eq. 3 writes
    /// 15 / (7 pi h^2) x 2/3), 7 / (4 pi h^2) for Wendland C2.
    pub kernel_norm: f32,
    pub cfl: f32,
    /// Steps between per-material density normalisations (Eq. 5); 0 disables them.
    pub filter_interval: u32,
    /// Number of workgroup partials of the time-step reduction.
    pub n_partials: u32,
    /// Smoothing kernel: `KERNEL_CUBIC_SPLINE` or `KERNEL_WENDLAND_C2`.
    pub kernel: u32,
    /// The material table, by material id (unused entries hold harmless values).
    pub materials: [MaterialParams; MAX_MATERIALS],
    /// Upper corner of the domain (its lower corner is `grid_origin`).
    pub domain_max: [f32; 2],
    /// Always 0. XORed into the bits of a drifted position so that no shader compiler may
    /// fold the compensation d - ((x + d) - x) to zero (lavapipe does, without it).
    pub opaque_zero: u32,
    /// The scene's constant step limit, s: the viscous 0.0625 h^2 / nu of the most viscous
    /// material and the capillary 0.25 sqrt(rho h^3 / (2 pi sigma)) (a large number without
    /// either).
    pub dt_limit: f32,
    /// The sides of the domain through which a leaving particle is removed (`drift`), bits
    /// `OPEN_LEFT`, `OPEN_RIGHT`, `OPEN_BOTTOM`, `OPEN_TOP`; through the others it stays, and the
    /// health check stops the run.
    pub open_sides: u32,
    /// Head zones in the `heads` buffer.
    pub n_heads: u32,
    /// Background pressure p_b of the fluids' equation of state, Pa (0 unless a closed
    /// multiphase scene asks for it against the tensile instability).
    pub background_pressure: f32,
    /// Surface tension coefficient of the water-air interface, N/m (0: no surface tension).
    pub surface_tension: f32,
    /// Repulsion epsilon between water and air particles: their pair pressure gains
    /// epsilon (|p_i| + |p_j|) (0: none).
    pub interface_repulsion: f32,
    /// C = rho_w |g| / k_ref, the drag of Eq. (7) per unit volume of the mixture and unit
    /// Darcy flux of the first water through the first saturated soil (kg/(m^3 s));
    /// each pair takes it times its members' `resistivity`. 0 unless the drag passes run.
    pub drag: f32,
    /// The material whose equation of state gives the walls' density from their pressure (the
    /// first water, else the first fluid; a fluid of another equation of state meets a wall at
    /// its own density of the wall's pressure).
    pub wall_material: u32,
    /// Thin walls in `thin_walls`.
    pub n_thin_walls: u32,
    /// How near a thin wall's centre line a particle must be for `kernel::sees` to test its
    /// pairs: 2h plus the thickest wall's half thickness, plus h / 1000 (0 without thin
    /// walls). Farther, it sees every neighbour but the faces' particles
    /// (`kernel::near_thin_wall`).
    pub thin_reach: f32,
    /// The WGSL array below is 16-byte aligned.
    pub _pad: [u32; 3],
    /// Thin walls: the ends a, b (a.x, a.y, b.x, b.y) of each one's centre line, m, moved out
    /// along it by dx / 1000 so that a lattice pair's line through an end is decided alike on
    /// every backend. No pair interacts across a centre line (`kernel::sees`).
    pub thin_walls: [[f32; 4]; MAX_THIN_WALLS],
}

/// The range a pass runs over, `start..end` of the particles (or of the cells, for the cell
/// passes): one per pass, from the pass registry's `Over`. 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Pod, Zeroable)]
pub struct Dispatch {
    pub start: u32,
    pub end: u32,
    pub _pad: [u32; 2],
}

impl Dispatch {
    /// Elements in the range.
    pub fn len(&self) -> u32 {
        self.end.saturating_sub(self.start)
    }

    /// True for an empty range.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The range as indices.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.start as usize..self.end as usize
    }
}

/// Time control, written by the GPU's time-step reduction and read by every pass. 16 bytes.
///
/// `elapsed` counts from the start of the current host chunk (kept small so f32 is precise);
/// steps stop advancing once `elapsed` reaches `target`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Control {
    pub elapsed: f32,
    pub dt: f32,
    pub target: f32,
    /// Steps taken since the start of the run (only steps with dt > 0 count).
    pub step: u32,
}

impl Control {
    /// True once the chunk's target time is reached: every pass then returns at once.
    pub fn done(&self) -> bool {
        self.elapsed >= self.target
    }
}

/// Health of the state, reduced on the device at check intervals (`health.wgsl`). 16 bytes.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, Pod, Zeroable)]
pub struct Health {
    /// Kinetic + potential (above the domain floor) + Tait elastic energy of the moving
    /// particles, J/m.
    pub energy: f32,
    /// Largest speed of a moving particle, m/s.
    pub max_speed: f32,
    /// `8 * index + code` of the lowest-indexed bad particle, or `HEALTHY`.
    pub bad: u32,
    /// Particles removed so far (they left the domain through an open side).
    pub removed: u32,
}

/// `Health::bad` when every particle is sound.
pub const HEALTHY: u32 = u32::MAX;
/// Codes of `Health::bad`: what is wrong with the particle.
pub const BAD_POSITION: u32 = 1;
pub const BAD_VELOCITY: u32 = 2;
pub const BAD_DENSITY: u32 = 3;
pub const BAD_PRESSURE: u32 = 4;
pub const BAD_OUTSIDE: u32 = 5;
pub const BAD_STRESS: u32 = 6;

impl Health {
    /// The bad particle and what is wrong with it, if any.
    pub fn problem(&self) -> Option<(usize, &'static str)> {
        if self.bad == HEALTHY {
            return None;
        }
        let what = match self.bad % 8 {
            BAD_POSITION => "non-finite position",
            BAD_VELOCITY => "non-finite velocity",
            BAD_DENSITY => "non-finite or non-positive density",
            BAD_PRESSURE => "non-finite pressure",
            BAD_STRESS => "non-finite stress",
            _ => "position outside the domain",
        };
        Some(((self.bad / 8) as usize, what))
    }
}
