//! Observers evaluated on a snapshot: front position, surface height and profile, point probes,
//! energies, speed, the edge of a soil block that has not yielded, the seepage flux through a
//! line, the hydraulic gradient between two lines, the heave of a soil's surface, the head loss
//! between two head zones, a material's centroid height, mean vertical velocity and
//! circularity (Hysing et al.'s measures of a rising bubble), the gas in a soil's pores; and the
//! fluid particles caught in the other fluid.
//!
//! They run on the host at observer intervals, on the state the backend read back.

use std::collections::HashMap;

use crate::case::{Observer, Quantity, Scene};
use crate::contour;
use crate::kernel::{kernel_norm, kernel_w, layer_volume, sees};
use crate::params::{params_for, thin_wall_lines};
use crate::physics::energy::soil_energy;
use crate::records::RecordSet;
use crate::snapshot::Snapshot;
use crate::state::{AIR, Particle, Pore, SOIL, Soil, WATER, is_fluid, is_moving};

/// The moving particles an observer reads: all of them, those of a phase (every material of
/// it), or those of one material.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Select {
    All,
    /// `state::SOIL`, `WATER` or `AIR`.
    Phase(u32),
    /// A material id.
    Material(u32),
}

impl Select {
    /// Every moving particle, or those of the material `id`.
    pub fn material_or_all(id: Option<u32>) -> Self {
        id.map_or(Select::All, Select::Material)
    }

    /// Whether `p` is one of them.
    #[inline]
    pub fn holds(self, p: &Particle) -> bool {
        is_moving(p.phase())
            && match self {
                Select::All => true,
                Select::Phase(phase) => p.phase() == phase,
                Select::Material(id) => p.material() == id,
            }
    }
}

/// Values of one observer on a snapshot of all particles (walls included), one per column
/// (see [`Observer::columns`]) at time `t`; appended to `out`.
pub fn evaluate(obs: &Observer, scene: &Scene, state: &Snapshot, t: f64, out: &mut Vec<f64>) {
    let particles = &state.particles;
    match obs {
        Observer::HeadLoss {
            upstream,
            downstream,
            ..
        } => {
            out.push(scene.heads[*upstream].level_at(t).0 - scene.heads[*downstream].level_at(t).0)
        }
        Observer::SurfaceProfile {
            material, stations, ..
        } => out.extend(
            (stations.iter())
                .map(|&x| surface_height(scene, particles, Select::Material(*material), x)),
        ),
        Observer::BlockEdge {
            material,
            threshold,
            ..
        } => out.push(match state.records::<Soil>() {
            Some(soil) => block_edge(
                scene,
                particles,
                soil,
                Select::Material(*material),
                *threshold,
            ),
            None => f64::NAN,
        }),
        Observer::Probe {
            quantity: Quantity::Stress(k),
            point,
            material,
            ..
        } => out.push(match state.records::<Soil>() {
            Some(soil) => {
                let of = Select::material_or_all(*material);
                stress_at(scene, particles, soil, of, *k, *point)
            }
            None => f64::NAN,
        }),
        _ => out.push(value(obs, scene, particles, state.records::<Pore>())),
    }
}

/// The first column of the scene's observer named `name` on a snapshot taken at time `t`, or
/// None where the scene has no such observer.
pub fn observed(scene: &Scene, state: &Snapshot, t: f64, name: &str) -> Option<f64> {
    let obs = scene.observers.iter().find(|o| o.name() == name)?;
    let mut out = Vec::new();
    evaluate(obs, scene, state, t, &mut out);
    out.first().copied()
}

/// Value of a one-column observer, from the particles and their pore records (where the scene
/// has them and the observer reads them).
fn value(obs: &Observer, scene: &Scene, particles: &[Particle], pore: Option<&[Pore]>) -> f64 {
    let moving = |material: Option<u32>| {
        let of = Select::material_or_all(material);
        particles.iter().filter(move |p| of.holds(p))
    };
    let m = Select::Material;
    match obs {
        Observer::Front {
            material, origin, ..
        } => front(scene, particles, m(*material)) - origin,
        Observer::Probe {
            quantity,
            point,
            material,
            ..
        } => probe(
            scene,
            particles,
            Select::material_or_all(*material),
            *quantity,
            *point,
        ),
        Observer::KineticEnergy { material, .. } => moving(*material)
            .map(|p| 0.5 * p.mass as f64 * speed2(p))
            .sum(),
        Observer::PotentialEnergy { material, .. } => moving(*material)
            .map(|p| {
                -(p.mass as f64)
                    * (scene.gravity[0] * p.pos[0] as f64 + scene.gravity[1] * p.pos[1] as f64)
            })
            .sum(),
        Observer::MaxSpeed { material, .. } => moving(*material)
            .map(|p| speed2(p).sqrt())
            .fold(0.0, f64::max),
        Observer::SurfaceHeight { material, x, .. } => {
            surface_height(scene, particles, m(*material), *x)
        }
        Observer::DarcyFlux {
            material,
            fluid,
            y,
            span,
            ..
        } => darcy_flux(
            scene,
            particles,
            pore,
            m(*material),
            *fluid,
            *y,
            span_of(scene, m(*material), *span),
        ),
        Observer::Heave { material, span, .. } => heave(
            scene,
            particles,
            m(*material),
            span_of(scene, m(*material), *span),
        ),
        Observer::Gradient {
            material,
            between,
            span,
            ..
        } => gradient(
            scene,
            particles,
            *between,
            span_of(scene, m(*material), *span),
        ),
        Observer::CentroidY { material, .. } => {
            mass_mean(particles, m(*material), |p| p.pos[1] as f64)
        }
        Observer::RiseVelocity { material, .. } => {
            mass_mean(particles, m(*material), |p| p.vel[1] as f64)
        }
        Observer::Circularity { material, .. } => circularity(scene, particles, pore, m(*material)),
        Observer::GasVolume {
            material, region, ..
        } => gas_in_soil(scene, particles, pore, m(*material), *region).0,
        Observer::GasSaturation {
            material, region, ..
        } => {
            let (gas, pores) = gas_in_soil(scene, particles, pore, m(*material), *region);
            gas / pores
        }
        Observer::SurfaceProfile { .. }
        | Observer::BlockEdge { .. }
        | Observer::HeadLoss { .. } => {
            unreachable!("several columns, records or the time: evaluated by `evaluate`")
        }
    }
}

/// Mass-weighted mean of `f` over a material's moving particles (NaN without any).
fn mass_mean(particles: &[Particle], of: Select, f: impl Fn(&Particle) -> f64) -> f64 {
    let (sum, mass) = (particles.iter())
        .filter(|p| of.holds(p))
        .fold((0.0, 0.0), |(s, m), p| {
            (s + p.mass as f64 * f(p), m + p.mass as f64)
        });
    if mass > 0.0 { sum / mass } else { f64::NAN }
}

/// Perimeter of the circle of a material's area (the sum of the volumes m / (n rho) its
/// particles fill, n from the `pore` records, 1 without them) over the length of its outline
/// ([`contour::perimeter`]); NaN without particles.
pub fn circularity(
    scene: &Scene,
    particles: &[Particle],
    pore: Option<&[Pore]>,
    of: Select,
) -> f64 {
    let n = |i: usize| pore.map_or(1.0, |q| q[i].porosity);
    let points: Vec<([f64; 2], f64)> = (particles.iter().enumerate())
        .filter(|(_, p)| of.holds(p))
        .map(|(i, p)| {
            (
                [p.pos[0] as f64, p.pos[1] as f64],
                layer_volume(p, n(i)) as f64,
            )
        })
        .collect();
    let area: f64 = points.iter().map(|p| p.1).sum();
    let outline = contour::perimeter(&points, scene.dx, scene.h, scene.kernel.id());
    if outline > 0.0 {
        2.0 * (std::f64::consts::PI * area).sqrt() / outline
    } else {
        f64::NAN
    }
}

/// An observer's span, or the material's extent in x at t = 0.
fn span_of(scene: &Scene, of: Select, span: Option<[f64; 2]>) -> [f64; 2] {
    span.unwrap_or_else(|| {
        let (lo, hi) = x_extent(&scene.particles, of);
        [lo - 0.5 * scene.dx, hi + 0.5 * scene.dx]
    })
}

/// Smallest and largest x of a material's particle centres (lo > hi where it has none).
fn x_extent(particles: &[Particle], of: Select) -> (f64, f64) {
    (particles.iter().filter(|p| of.holds(p)))
        .map(|p| p.pos[0] as f64)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
}

/// Stations dx apart across a span, at the centres of its dx-wide pieces.
fn stations(scene: &Scene, [x0, x1]: [f64; 2]) -> impl Iterator<Item = f64> {
    let n = (((x1 - x0) / scene.dx).round() as usize).max(1);
    let step = (x1 - x0) / n as f64;
    (0..n).map(move |k| x0 + (k as f64 + 0.5) * step)
}

/// Point indices binned in square cells of side `cell`: the candidates of a neighbour query
/// within `cell` of a point lie in the 3 x 3 cells around it.
pub(crate) struct Bins {
    cell: f64,
    grid: HashMap<(i64, i64), Vec<usize>>,
}

impl Bins {
    pub(crate) fn new(points: impl Iterator<Item = [f64; 2]>, cell: f64) -> Bins {
        let mut bins = Bins {
            cell,
            grid: HashMap::new(),
        };
        for (k, p) in points.enumerate() {
            bins.grid.entry(bins.key(p)).or_default().push(k);
        }
        bins
    }

    fn key(&self, p: [f64; 2]) -> (i64, i64) {
        (
            (p[0] / self.cell).floor() as i64,
            (p[1] / self.cell).floor() as i64,
        )
    }

    /// The indices in the 3 x 3 cells around `p`: every point within `cell` of it, and some
    /// further.
    pub(crate) fn around(&self, p: [f64; 2]) -> impl Iterator<Item = usize> + '_ {
        let (cx, cy) = self.key(p);
        (-1..=1)
            .flat_map(move |dx| (-1..=1).map(move |dy| (cx + dx, cy + dy)))
            .flat_map(|c| self.grid.get(&c).into_iter().flatten().copied())
    }
}

/// A particle's position in f64.
fn position(p: &Particle) -> [f64; 2] {
    [p.pos[0] as f64, p.pos[1] as f64]
}

/// Fluid particles caught in the other fluid: water or air particles with neighbours within
/// 1.5 dx but none of their own fluid (any material of it) among them (an air particle left in
/// the water, or water inside a bubble).
pub fn caught_particles(scene: &Scene, particles: &[Particle]) -> usize {
    let reach = 1.5 * scene.dx as f32;
    let walls = thin_wall_lines(scene);
    let fluid: Vec<&Particle> = (particles.iter()).filter(|p| is_fluid(p.phase())).collect();
    let bins = Bins::new(fluid.iter().map(|p| position(p)), reach as f64);
    let caught = |k: usize| {
        let pi = fluid[k];
        let (mut own, mut any) = (0, 0);
        for m in bins.around(position(pi)) {
            let pj = fluid[m];
            let r = [pi.pos[0] - pj.pos[0], pi.pos[1] - pj.pos[1]];
            let r2 = r[0] * r[0] + r[1] * r[1];
            if m != k && r2 < reach * reach && sees(&walls, pi.pos, pi.tag, pj.pos, pj.tag) {
                any += 1;
                own += (pj.phase() == pi.phase()) as usize;
            }
        }
        any > 0 && own == 0
    };
    (0..fluid.len()).filter(|&k| caught(k)).count()
}

/// Specific discharge of a pore `fluid` through the horizontal line at `y` across `span`, m/s,
/// positive up: the mean over stations dx apart of q = n (v - v_s), the fluid's porosity n
/// (from its `pore` records; 1 without them) times its pore velocity less the soil's, as n v
/// and n interpolated over the fluid and v_s over the soil (NaN where neither is near).
pub fn darcy_flux(
    scene: &Scene,
    particles: &[Particle],
    pore: Option<&[Pore]>,
    soil: Select,
    fluid: Select,
    y: f64,
    span: [f64; 2],
) -> f64 {
    let n = |i: usize| pore.map_or(1.0, |q| q[i].porosity as f64);
    let (mut sum, mut count) = (0.0, 0);
    for x in stations(scene, span) {
        let nu = interpolate(scene, particles, fluid, [x, y], |i, p| {
            n(i) * p.vel[1] as f64
        });
        let n_at = interpolate(scene, particles, fluid, [x, y], |i, _| n(i));
        let v = probe(scene, particles, soil, Quantity::Vy, [x, y]);
        if nu.is_finite() && v.is_finite() {
            sum += nu - n_at * v;
            count += 1;
        }
    }
    if count > 0 {
        sum / count as f64
    } else {
        f64::NAN
    }
}

/// Mean hydraulic gradient between the heights `[y0, y1]` across `span`, from the water's
/// pressures (every water): (h(y0) - h(y1)) / (y1 - y0), h = p / (rho_w |g|) + y, positive for
/// upward flow (NaN where a line has no water near).
pub fn gradient(scene: &Scene, particles: &[Particle], [y0, y1]: [f64; 2], span: [f64; 2]) -> f64 {
    let gamma = water_unit_weight(scene);
    let xs: Vec<f64> = stations(scene, span).collect();
    let head = |y: f64| water_pressure_across(scene, particles, &xs, y) / gamma + y;
    (head(y0) - head(y1)) / (y1 - y0)
}

/// rho_w |g| of the scene's first water, N/m^3 (NaN without water).
pub fn water_unit_weight(scene: &Scene) -> f64 {
    scene.first_of(WATER).map_or(f64::NAN, |w| w.rho0) * scene.gravity[0].hypot(scene.gravity[1])
}

/// The water's pressure (every water) probed at each of `xs` at height `y`, averaged, Pa.
pub fn water_pressure_across(scene: &Scene, particles: &[Particle], xs: &[f64], y: f64) -> f64 {
    let sum: f64 = (xs.iter())
        .map(|&x| {
            probe(
                scene,
                particles,
                Select::Phase(WATER),
                Quantity::Pressure,
                [x, y],
            )
        })
        .sum();
    sum / xs.len() as f64
}

/// Mean rise of a material's surface across `span` since t = 0 (the scene's initial
/// particles), m, over stations dx apart.
pub fn heave(scene: &Scene, particles: &[Particle], of: Select, span: [f64; 2]) -> f64 {
    let rises: Vec<f64> = stations(scene, span)
        .map(|x| {
            surface_height(scene, particles, of, x) - surface_height(scene, &scene.particles, of, x)
        })
        .collect();
    rises.iter().sum::<f64>() / rises.len() as f64
}

/// Top (centre + dx / 2) of the material's highest particle within dx of `x`, or 0 where none
/// is (the floor, as a profile across a deposit's end reads).
pub fn surface_height(scene: &Scene, particles: &[Particle], of: Select, x: f64) -> f64 {
    particles
        .iter()
        .filter(|p| of.holds(p) && (p.pos[0] as f64 - x).abs() <= scene.dx)
        .map(|p| p.pos[1] as f64 + 0.5 * scene.dx)
        .fold(0.0, f64::max)
}

/// Where a deposit's depth falls below `depth` for good, m: the largest x, on a dx / 2 grid
/// from the first particle of the material, whose surface height is at least `depth`.
pub fn toe(scene: &Scene, particles: &[Particle], of: Select, depth: f64) -> f64 {
    let (lo, hi) = x_extent(particles, of);
    if lo > hi {
        return f64::NAN;
    }
    let step = 0.5 * scene.dx;
    let n = ((hi - lo) / step).ceil() as usize;
    (0..=n)
        .map(|k| lo + k as f64 * step)
        .filter(|&x| surface_height(scene, particles, of, x) >= depth)
        .fold(f64::NAN, f64::max)
}

/// Angle in degrees from the floor of the edge of a soil block that has not yielded (plastic
/// strain below `threshold`), standing at low x with its run-out towards +x: the block's largest
/// x in bands dx high, fitted by a line over 10..90 % of the block's height (its top corner and
/// its foot left out). 90 for a vertical edge, NaN where fewer than three bands hold the block.
pub fn block_edge(
    scene: &Scene,
    particles: &[Particle],
    soil: &[Soil],
    of: Select,
    threshold: f64,
) -> f64 {
    let block: Vec<[f64; 2]> = particles
        .iter()
        .zip(soil)
        .filter(|(p, s)| of.holds(p) && (s.plastic_strain as f64) < threshold)
        .map(|(p, _)| [p.pos[0] as f64, p.pos[1] as f64])
        .collect();
    let bottom = block.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min);
    let top = block.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    if block.is_empty() || top <= bottom {
        return f64::NAN;
    }
    let bands = ((top - bottom) / scene.dx).floor() as usize + 1;
    let mut edge = vec![f64::NEG_INFINITY; bands];
    for p in &block {
        let k = (((p[1] - bottom) / scene.dx).round() as usize).min(bands - 1);
        edge[k] = edge[k].max(p[0]);
    }
    let rows: Vec<(f64, f64)> = (edge.iter().enumerate())
        .map(|(k, &x)| (bottom + k as f64 * scene.dx, x))
        .filter(|&(y, x)| {
            x.is_finite()
                && y >= bottom + 0.1 * (top - bottom)
                && y <= bottom + 0.9 * (top - bottom)
        })
        .collect();
    if rows.len() < 3 {
        return f64::NAN;
    }
    // x = a + b y by least squares; the edge rises at atan(1 / -b) from the floor.
    let n = rows.len() as f64;
    let my = rows.iter().map(|r| r.0).sum::<f64>() / n;
    let mx = rows.iter().map(|r| r.1).sum::<f64>() / n;
    let syy: f64 = rows.iter().map(|r| (r.0 - my).powi(2)).sum();
    let sxy: f64 = rows.iter().map(|r| (r.0 - my) * (r.1 - mx)).sum();
    f64::atan2(1.0, -sxy / syy).to_degrees()
}

fn speed2(p: &Particle) -> f64 {
    (p.vel[0] as f64).powi(2) + (p.vel[1] as f64).powi(2)
}

/// Largest x of the material's particles that have a same-material neighbour within 2h
/// (isolated spray does not count).
pub fn front(scene: &Scene, particles: &[Particle], of: Select) -> f64 {
    let pts: Vec<[f64; 2]> = (particles.iter())
        .filter(|p| of.holds(p))
        .map(position)
        .collect();
    let support = 2.0 * scene.h;
    let bins = Bins::new(pts.iter().copied(), support);
    let mut order: Vec<usize> = (0..pts.len()).collect();
    order.sort_by(|&a, &b| pts[b][0].total_cmp(&pts[a][0]));
    for k in order {
        let p = pts[k];
        let has_neighbour = bins.around(p).any(|j| {
            let d = [pts[j][0] - p[0], pts[j][1] - p[1]];
            j != k && d[0] * d[0] + d[1] * d[1] < support * support
        });
        if has_neighbour {
            return p[0];
        }
    }
    f64::NAN
}

/// Shepard-interpolated quantity of the moving particles (those `of` selects) at a
/// point (NaN where none is near).
pub fn probe(
    scene: &Scene,
    particles: &[Particle],
    of: Select,
    q: Quantity,
    point: [f64; 2],
) -> f64 {
    interpolate(scene, particles, of, point, |_, p| match q {
        Quantity::Pressure => p.p as f64,
        Quantity::Density => p.rho as f64,
        Quantity::Vx => p.vel[0] as f64,
        Quantity::Vy => p.vel[1] as f64,
        Quantity::Speed => speed2(p).sqrt(),
        // Read from the soil records by `evaluate`.
        Quantity::Stress(_) => f64::NAN,
    })
}

/// Shepard-interpolated stress component `k` (xx, yy, xy: 0, 1, 2; Pa, tension positive) of
/// the soil particles `of` selects at a point, from their `soil` records (NaN where none is
/// near).
pub fn stress_at(
    scene: &Scene,
    particles: &[Particle],
    soil: &[Soil],
    of: Select,
    k: usize,
    point: [f64; 2],
) -> f64 {
    interpolate(scene, particles, of, point, |i, _| soil[i].stress[k] as f64)
}

/// The porosity of a saturated soil particle at its density, 1 - (1 - n0) rho / rho0 (its
/// solid fraction follows its density), or None for a dry soil or a fluid.
pub fn porosity(scene: &Scene, p: &Particle) -> Option<f64> {
    let mat = scene.material(p.material())?;
    let n0 = mat.soil?.seepage?.porosity;
    Some(1.0 - (1.0 - n0) * p.rho as f64 / mat.rho0)
}

/// The air in the pores of the soil `soil` selects inside `region` ([min, max], m), and those
/// pores' volume, m^3 per metre: each air particle in the region whose soil cover
/// sum_j V_j W_ij is at least 1/2 counts the volume it fills, m / (n rho) (n from the `pore`
/// records, 1 without them), times the cover-weighted porosity around it; the pores are
/// sum_j n_j V_j over the soil particles in the region.
pub fn gas_in_soil(
    scene: &Scene,
    particles: &[Particle],
    pore: Option<&[Pore]>,
    soil: Select,
    [min, max]: [[f64; 2]; 2],
) -> (f64, f64) {
    let inside = |p: &Particle| (0..2).all(|k| (min[k]..=max[k]).contains(&(p.pos[k] as f64)));
    let h = scene.h as f32;
    let kind = scene.kernel.id();
    let norm = kernel_norm(h, kind);
    let walls = thin_wall_lines(scene);
    // The saturated soil particles with their porosities, binned by the support 2h.
    let grains: Vec<(&Particle, f64)> = (particles.iter())
        .filter(|p| soil.holds(p))
        .filter_map(|p| Some((p, porosity(scene, p)?)))
        .collect();
    let bins = Bins::new(grains.iter().map(|(p, _)| position(p)), 2.0 * scene.h);
    let pores: f64 = (grains.iter())
        .filter(|(p, _)| inside(p))
        .map(|(p, n)| n * (p.mass / p.rho) as f64)
        .sum();
    let mut gas = 0.0;
    let air = (particles.iter().enumerate()).filter(|(_, p)| p.phase() == AIR && inside(p));
    for (k, a) in air {
        let (mut cover, mut n_sum) = (0.0f64, 0.0f64);
        for (p, n) in bins.around(position(a)).map(|k| grains[k]) {
            let d = [p.pos[0] - a.pos[0], p.pos[1] - a.pos[1]];
            let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
            if r < 2.0 * h && sees(&walls, a.pos, a.tag, p.pos, p.tag) {
                let w = (kernel_w(r, h, norm, kind) * p.mass / p.rho) as f64;
                cover += w;
                n_sum += w * n;
            }
        }
        if cover >= 0.5 {
            let n_a = pore.map_or(1.0, |q| q[k].porosity);
            gas += layer_volume(a, n_a) as f64 * n_sum / cover;
        }
    }
    (gas, pores)
}

/// Shepard interpolation at a point of `value(index, particle)` over the moving particles (of
/// material `slot`, if given); NaN where none is near.
fn interpolate(
    scene: &Scene,
    particles: &[Particle],
    of: Select,
    point: [f64; 2],
    value: impl Fn(usize, &Particle) -> f64,
) -> f64 {
    let h = scene.h as f32;
    let kind = scene.kernel.id();
    let norm = kernel_norm(h, kind);
    let walls = thin_wall_lines(scene);
    let at = point.map(|v| v as f32);
    let mut sum = 0.0f64;
    let mut weight = 0.0f64;
    let chosen = |(_, p): &(usize, &Particle)| of.holds(p);
    for (i, p) in particles.iter().enumerate().filter(chosen) {
        let d = [p.pos[0] - at[0], p.pos[1] - at[1]];
        let r = (d[0] * d[0] + d[1] * d[1]).sqrt();
        // What the thin walls hide from the point (which stands on no face).
        if r >= 2.0 * h || !sees(&walls, at, 0, p.pos, p.tag) {
            continue;
        }
        let w = (kernel_w(r, h, norm, kind) * p.mass / p.rho) as f64;
        sum += w * value(i, p);
        weight += w;
    }
    if weight > 0.0 { sum / weight } else { f64::NAN }
}

/// Total energy of the moving particles: kinetic, gravitational, and the elastic energy, for
/// fluids the Tait equation's e(rho) = integral of p / rho^2 from rho0 (the quantity WCSPH
/// conserves without dissipation), for soil the strain energy of its stress records (among
/// `records`; without them a soil's elastic energy counts as zero).
pub fn total_energy(scene: &Scene, particles: &[Particle], records: &[RecordSet]) -> f64 {
    let soil = records.iter().find_map(|set| set.get::<Soil>());
    let params = params_for(scene);
    particles
        .iter()
        .enumerate()
        .filter(|(_, p)| is_moving(p.phase()))
        .map(|(i, p)| {
            let m = p.mass as f64;
            let kinetic = 0.5 * m * speed2(p);
            let potential =
                -m * (scene.gravity[0] * p.pos[0] as f64 + scene.gravity[1] * p.pos[1] as f64);
            let elastic = match (p.phase(), soil) {
                (SOIL, Some(soil)) => {
                    let mat = &params.materials[p.material() as usize];
                    m * soil_energy(soil[i].stress, p.rho, mat) as f64
                }
                (SOIL, None) => 0.0,
                _ => scene.material(p.material()).map_or(0.0, |mat| {
                    let b = mat.rho0 * mat.c0 * mat.c0 / 7.0;
                    let e = |rho: f64| b * (rho.powi(6) / (6.0 * mat.rho0.powi(7)) + 1.0 / rho);
                    m * (e(p.rho as f64) - e(mat.rho0))
                }),
            };
            kinetic + potential + elastic
        })
        .sum()
}
