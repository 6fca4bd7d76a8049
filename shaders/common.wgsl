// Shared declarations and functions, prepended to every kernel file by the host.
// Rust twins: src/state.rs (structs) and src/kernel.rs (functions).

const WG: u32 = 64u;
const WATER: u32 = 0u;
const SOIL: u32 = 1u;
const AIR: u32 = 2u;
const WALL_FREE_SLIP: u32 = 3u;
const WALL_NO_SLIP: u32 = 4u;
// A particle that left the domain through an open side: it takes part in nothing.
const REMOVED: u32 = 5u;
// Phases of moving particles: a phase below this moves.
const PHASES: u32 = 3u;
const MAX_MATERIALS: u32 = 16u;
// A tag holds the phase in its low PHASE_BITS bits, the material id in the next 8 and a thin
// wall's face particle its face in the 4 from FACE_SHIFT (1 + 2 w + side) and IN_WALL where it
// stands in the wall's own half (state::face_tag).
const PHASE_BITS: u32 = 8u;
const PHASE_MASK: u32 = 255u;
const MATERIAL_MASK: u32 = 255u;
const FACE_SHIFT: u32 = 16u;
const FACE_MASK: u32 = 15u;
const IN_WALL: u32 = 1048576u;
const MAX_THIN_WALLS: u32 = 4u;
// Bits of Params::open_sides.
const OPEN_LEFT: u32 = 1u;
const OPEN_RIGHT: u32 = 2u;
const OPEN_BOTTOM: u32 = 4u;
const OPEN_TOP: u32 = 8u;
const KERNEL_WENDLAND_C2: u32 = 1u;
// Health::bad: 8 * particle + one of the BAD_ codes, or HEALTHY.
const HEALTHY: u32 = 0xffffffffu;
const BAD_POSITION: u32 = 1u;
const BAD_VELOCITY: u32 = 2u;
const BAD_DENSITY: u32 = 3u;
const BAD_PRESSURE: u32 = 4u;
const BAD_OUTSIDE: u32 = 5u;
const BAD_STRESS: u32 = 6u;

struct Particle {
    pos: vec2<f32>,
    vel: vec2<f32>,
    rho: f32,
    p: f32,
    mass: f32,
    tag: u32,
}

struct Rate {
    acc: vec2<f32>,
    drho: f32,
    _pad: f32,
}

// A head zone: its water held at rho_w |g| (level + rate elapsed - y). Twin: state::Head.
struct Head {
    min: vec2<f32>,
    max: vec2<f32>,
    level: f32,
    rate: f32,
    lattice_sum: f32,
    phase: u32,
}

// What f32 could not take of a step's position and density update (`drift`).
struct Carry {
    pos: vec2<f32>,
    rho: f32,
    _pad: f32,
}

struct MaterialParams {
    rho0: f32,
    c0: f32,
    stiffness: f32,
    alpha: f32,
    delta: f32,
    bulk: f32,
    shear: f32,
    alpha_phi: f32,
    k_c: f32,
    alpha_psi: f32,
    art_stress: f32,
    inv_w_dx: f32,
    damping: f32,
    viscosity: f32,
    resistivity: f32,
    buoyancy: f32,
    kozeny_solid: f32,
    shifting: f32,
    other_rho0: f32,
    other_viscosity: f32,
    rigid: f32,
    solid: f32,
    _pad1: f32,
    _pad2: f32,
}

// A fluid particle's porosity n (1 outside the soil) and the skeleton's velocity v_s around it:
// its volume is m / (n rho), the Darcy flux at it n (v - v_s); and each soil and fluid
// particle's own-layer sum of V W. Twin: state::Pore.
struct Pore {
    skeleton_vel: vec2<f32>,
    porosity: f32,
    own_volume: f32,
}

// Soil stress state (tension positive, Pa); on walls the stress and no-slip velocity
// extrapolated from the soil. Twin: state::Soil.
struct Soil {
    stress: vec4<f32>, // xx, yy, xy, zz
    art: vec3<f32>,    // artificial stress R / rho^2: xx, yy, xy
    plastic_strain: f32,
    wall_vel: vec2<f32>, // walls: mirrored soil velocity
    shear_rate: f32,
    _pad: f32,
}

struct Params {
    grid_origin: vec2<f32>,
    cell_size: f32,
    inv_cell_size: f32,
    grid_dim: vec2<u32>,
    n_particles: u32,
    n_cells: u32,
    gravity: vec2<f32>,
    h: f32,
    kernel_norm: f32,
    cfl: f32,
    filter_interval: u32,
    n_partials: u32,
    kernel: u32,
    materials: array<MaterialParams, 16>,
    domain_max: vec2<f32>,
    opaque_zero: u32,
    dt_limit: f32,
    open_sides: u32,
    n_heads: u32,
    background_pressure: f32,
    surface_tension: f32,
    interface_repulsion: f32,
    drag: f32,
    wall_material: u32,
    n_thin_walls: u32,
    thin_reach: f32,
    thin_walls: array<vec4<f32>, MAX_THIN_WALLS>,
}

struct Health {
    energy: f32,
    max_speed: f32,
    bad: u32,
    removed: u32,
}

// The range a pass runs over (particles, or cells for the cell passes). Twin: state::Dispatch.
struct Dispatch {
    start: u32,
    end: u32,
    _pad0: u32,
    _pad1: u32,
}

struct Control {
    elapsed: f32,
    dt: f32,
    target_time: f32,
    step: u32,
}

// True once the host chunk's target time is reached: passes then return at once. Every kernel
// file that includes this one declares `control`. Twin: `Control::done`.
fn chunk_done() -> bool {
    return control.elapsed >= control.target_time;
}

// The phase and the material id of a particle's tag. Twins: state::phase_of, material_of.
fn phase_of(tag: u32) -> u32 {
    return tag & PHASE_MASK;
}

fn material_of(tag: u32) -> u32 {
    return (tag >> PHASE_BITS) & MATERIAL_MASK;
}

// The constants of a particle's material.
fn material(tag: u32) -> MaterialParams {
    return params.materials[material_of(tag)];
}

fn is_wall(phase: u32) -> bool {
    return phase - WALL_FREE_SLIP < 2u;
}

fn is_fluid(phase: u32) -> bool {
    return phase == WATER || phase == AIR;
}

fn is_moving(phase: u32) -> bool {
    return phase < PHASES;
}

// Linear invocation index of a (possibly 2D) dispatch of WG-wide workgroups.
fn flat_index(gid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return gid.x + gid.y * nwg.x * WG;
}

// The element of the pass's range this invocation handles: at or past `dispatch.end` in the
// tail of the last workgroup. Every kernel file that includes this one binds `dispatch`.
fn dispatch_index(gid: vec3<u32>, nwg: vec3<u32>) -> u32 {
    return dispatch.start + flat_index(gid, nwg);
}

// Smoothing kernel, support 2h: cubic B-spline of the paper's Eq. (3) or Wendland C2.
fn kernel_w(r: f32, h: f32, norm: f32, kind: u32) -> f32 {
    let s = r / h;
    if (s >= 2.0) {
        return 0.0;
    }
    if (kind == KERNEL_WENDLAND_C2) {
        let t = 1.0 - 0.5 * s;
        return norm * t * t * t * t * (2.0 * s + 1.0);
    }
    if (s < 1.0) {
        return norm * (1.0 - 1.5 * s * s + 0.75 * s * s * s);
    }
    let t = 2.0 - s;
    return norm * 0.25 * t * t * t;
}

// (dW/dr) / r of kernel_w from r and 1 / r, with inv_h = 1 / h and norm_h = norm / h hoisted
// out of the neighbour loop: grad W = r_vec * kernel_grad. Branch-free (select; the clamped
// outer piece is zero past the support).
fn kernel_grad(r: f32, inv_r: f32, inv_h: f32, norm_h: f32, kind: u32) -> f32 {
    let s = r * inv_h;
    var dw: f32;
    if (kind == KERNEL_WENDLAND_C2) {
        let t = max(1.0 - 0.5 * s, 0.0);
        dw = norm_h * (-5.0 * s) * t * t * t;
    } else {
        let t = max(2.0 - s, 0.0);
        let inner = norm_h * (-3.0 * s + 2.25 * s * s);
        let outer = norm_h * (-0.75 * t * t);
        dw = select(outer, inner, s < 1.0);
    }
    return dw * inv_r;
}

// Tait equation of state, gamma = 7 (powers by multiplication, identical on CPU), plus the
// scene's background pressure.
fn eos_pressure(rho: f32, m: MaterialParams) -> f32 {
    let x = rho / m.rho0;
    let x2 = x * x;
    let x4 = x2 * x2;
    return m.stiffness * (x4 * x2 * x - 1.0) + params.background_pressure;
}

// d rho / d(g . r) at rest between densities rho_a and rho_b: rho / c^2 at their mean density,
// c^2 = c0^2 x^6 (Tait), i.e. (rho0 / c0^2) x^-5, written as hydrostatic_coef / (rho_a + rho_b)^5
// (one division).
fn hydrostatic_slope(rho_a: f32, rho_b: f32, m: MaterialParams) -> f32 {
    return hydrostatic_coef(m) / pow5(rho_a + rho_b);
}

// The numerator of hydrostatic_slope: (rho0 / c0^2) (2 rho0)^5.
fn hydrostatic_coef(m: MaterialParams) -> f32 {
    return m.rho0 / (m.c0 * m.c0) * pow5(2.0 * m.rho0);
}

fn pow5(x: f32) -> f32 {
    let x2 = x * x;
    return x2 * x2 * x;
}

// Inverse of the Tait equation: density giving pressure p.
fn eos_density(p: f32, m: MaterialParams) -> f32 {
    return m.rho0 * pow(max((p - params.background_pressure) / m.stiffness + 1.0, 1e-6), 1.0 / 7.0);
}

// Cell coordinates of a position, clamped to the grid.
fn cell_coords(pos: vec2<f32>) -> vec2<i32> {
    let f = (pos - params.grid_origin) * params.inv_cell_size;
    let hi = vec2<f32>(params.grid_dim) - vec2<f32>(1.0);
    let c = clamp(floor(f), vec2<f32>(0.0), hi);
    return vec2<i32>(c);
}

fn cell_id(c: vec2<i32>) -> u32 {
    return u32(c.y) * params.grid_dim.x + u32(c.x);
}
