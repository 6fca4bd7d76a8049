//! The initial particles of a validated case: walls first, then the bodies' particles on the
//! free lattice sites of their layer (soil and fluids on two, so a saturated soil's pore water
//! shares its sites), stored material by material in the order of their ids (which follows
//! `state::GROUP_ORDER`) so that every material, every phase and the fluids together are one
//! contiguous range, and the soil's initial records.

use super::checks::{Check, fail, number};
use super::geometry::{FaceSite, Lattice, Region, Taken};
use super::materials::id_of;
use super::scene::Material;
use super::schema::{CaseFile, InitialStress, MaterialKind, Rect};
use crate::physics::soil::artificial_stress;
use crate::records::RecordSet;
use crate::state::{Particle, Soil, face_tag};

/// The particles of a scene and its per-phase record sets.
pub(super) struct Built {
    pub particles: Vec<Particle>,
    pub wall_count: usize,
    pub records: Vec<RecordSet>,
}

/// The layers a shape fills: soil on the solid layer, water and air on the fluid layer, so the
/// pore water of a saturated soil occupies the soil's sites (the paper's overlapping layers).
/// Walls and dry soil take both layers.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Layers {
    Solid,
    Fluid,
    Both,
}

/// Visits the free lattice sites of shape after shape: on each layer, a site belongs to the
/// first shape that claims it. Reports the sites tested to `progress`.
struct Filler<'a> {
    lattice: Lattice,
    solid: Taken,
    fluid: Taken,
    progress: &'a mut dyn FnMut(u64),
}

/// Whether the lattice site `(i, j)` is among the `share` of sites a body with that share
/// fills: the 2D Kronecker sequence frac(1/2 + i a1 + j a2) (Roberts' R2 constants) below the
/// share, which spreads them evenly (no two sites side by side below a share of 0.24, none
/// above and below each other below 0.43).
fn in_share((i, j): (i64, i64), share: f64) -> bool {
    const A1: f64 = 0.754_877_666_246_692_7;
    const A2: f64 = 0.569_840_290_998_053_2;
    share >= 1.0 || (0.5 + i as f64 * A1 + j as f64 * A2).rem_euclid(1.0) < share
}

impl Filler<'_> {
    /// Calls `site` for each free site of `region` on `layers`, claiming it; with a `share`
    /// below 1 only that evenly spread share of them (`in_share`), the rest left free.
    fn visit(
        &mut self,
        region: &Region,
        layers: Layers,
        share: f64,
        mut site: impl FnMut([f64; 2]),
    ) {
        let (solid, fluid) = (&mut self.solid, &mut self.fluid);
        let claim = |s, pos| {
            if !in_share(s, share) {
                return;
            }
            let free = match layers {
                Layers::Solid => solid.insert(s),
                Layers::Fluid => fluid.insert(s),
                // Both claimed, or neither: a site free on one layer only stays empty.
                Layers::Both => {
                    solid.is_free(s) && fluid.is_free(s) && solid.insert(s) && fluid.insert(s)
                }
            };
            if free {
                site(pos)
            }
        };
        self.lattice.visit(region, claim, self.progress);
    }
}

/// Fills the walls, then the bodies, on one lattice of spacing `dx` over `domain`, reporting
/// the lattice sites tested to `progress`.
#[allow(clippy::too_many_arguments)]
pub(super) fn particles(
    case: &CaseFile,
    dx: f64,
    h: f64,
    wall_regions: &[(Region, u32)],
    body_regions: &[Region],
    materials: &[Material],
    background: f64,
    progress: &mut dyn FnMut(u64),
) -> Check<Built> {
    let lattice = Lattice::new(dx);
    let mut fill = Filler {
        lattice,
        solid: Taken::new(&lattice, &case.domain),
        fluid: Taken::new(&lattice, &case.domain),
        progress,
    };
    let mut particles = walls(wall_regions, dx, h, &case.domain, materials, &mut fill)?;
    let wall_count = particles.len();
    let soil = materials.iter().any(|m| m.soil.is_some());
    let mut stresses = bodies(
        case,
        dx,
        body_regions,
        materials,
        background,
        soil,
        &mut fill,
        &mut particles,
    )?;

    // Material by material, each in its order of filling: a stable sort, needed only where
    // bodies of several materials interleave.
    let moving = &mut particles[wall_count..];
    if !moving
        .windows(2)
        .all(|w| w[0].material() <= w[1].material())
    {
        let mut order: Vec<u32> = (0..moving.len() as u32).collect();
        order.sort_by_key(|&k| moving[k as usize].material());
        let permuted: Vec<Particle> = order.iter().map(|&k| moving[k as usize]).collect();
        moving.copy_from_slice(&permuted);
        if !stresses.is_empty() {
            stresses = order.iter().map(|&k| stresses[k as usize]).collect();
        }
    }

    // Soil records: the initial stress of soil particles, zero elsewhere (walls fill theirs
    // from the soil as the run starts); none at all in a scene without soil.
    let mut records = Vec::new();
    if soil {
        let mut soil = vec![Soil::default(); particles.len()];
        let moving = particles[wall_count..].iter().zip(&stresses);
        for (record, (p, &stress)) in soil[wall_count..].iter_mut().zip(moving) {
            if let Some(model) = materials[p.material() as usize].soil {
                record.stress = stress;
                record.art = artificial_stress(stress, p.rho, model.artificial_stress as f32);
            }
        }
        records.push(RecordSet::of(&soil));
    }
    Ok(Built {
        particles,
        wall_count,
        records,
    })
}

/// The wall particles of the wall shapes (with their phases), and the face particles of the
/// thin walls, 2h deep. Walls take the fluid's density for their mass (their fluid pressure and
/// density follow water's equation of state), else the first material's; soil treats them by
/// volume.
fn walls(
    walls: &[(Region, u32)],
    dx: f64,
    h: f64,
    domain: &Rect,
    materials: &[Material],
    fill: &mut Filler,
) -> Check<Vec<Particle>> {
    // The first water, else the first fluid (`Scene::wall_material`), else the first material.
    let wall_rho = (materials.iter())
        .find(|m| m.kind != MaterialKind::Soil)
        .or(materials.first())
        .map(|m| m.rho0)
        .unwrap_or(1000.0);
    let wall = |pos: [f64; 2], tag: u32| Particle {
        pos: [pos[0] as f32, pos[1] as f32],
        vel: [0.0; 2],
        rho: wall_rho as f32,
        p: 0.0,
        mass: (wall_rho * dx * dx) as f32,
        tag,
    };
    let mut particles = Vec::new();
    let mut thin = 0;
    for (w, (region, phase)) in walls.iter().enumerate() {
        if let Region::Thin(t) = region {
            // Its faces' particles share sites with what stands behind them (no pair sees
            // both), but in the wall's own half only where no wall stands before it; its
            // thickness then holds no body.
            let faces = t.faces(&fill.lattice, 2.0 * h, domain);
            let free = |f: &FaceSite| fill.solid.is_free(f.site) && fill.fluid.is_free(f.site);
            let kept: Vec<_> = faces.into_iter().filter(|f| f.far || free(f)).collect();
            fill.visit(region, Layers::Both, 1.0, |_| {});
            let tag = |f: &FaceSite| face_tag(*phase, thin, f.side, !f.far);
            particles.extend(kept.iter().map(|f| wall(f.pos, tag(f))));
            thin += 1;
            continue;
        }
        let before = particles.len();
        fill.visit(region, Layers::Both, 1.0, |pos| {
            particles.push(wall(pos, *phase))
        });
        if particles.len() == before {
            return fail(
                format!("walls[{w}]"),
                format!("holds no new lattice site at spacing {dx}"),
            );
        }
    }
    Ok(particles)
}

/// Appends the bodies' particles in case order to `out`: density and pressure hydrostatic
/// below a `hydrostatic` fluid body's level (an air body's under water, from the water's
/// weight), a soil's (effective) stress as its material's `initial_stress` asks; fluids at
/// the `background` pressure on top. Returns the initial stress of each (zero for fluids),
/// where `soil` asks for them. A geostatic soil's stress takes the weight of the soil bodies
/// above its own too (layered ground, [`overburden`]).
#[allow(clippy::too_many_arguments)]
fn bodies(
    case: &CaseFile,
    dx: f64,
    body_regions: &[Region],
    materials: &[Material],
    background: f64,
    soil: bool,
    fill: &mut Filler,
    out: &mut Vec<Particle>,
) -> Check<Vec<[f32; 4]>> {
    let mut stresses = Vec::new();
    // Each soil particle's weight per unit area of its site (kg/m^2: its weight density times
    // dx) and, for a geostatic one, its body's top and its K0.
    let mut weights = Vec::new();
    for (b, (body, region)) in case.bodies.iter().zip(body_regions).enumerate() {
        let field = format!("bodies[{b}]");
        let id = id_of(materials, &body.material).expect("checked by body_regions");
        let mat = &materials[id as usize];
        if body.hydrostatic && mat.soil.is_some() {
            return fail(
                format!("{field}.hydrostatic"),
                "applies to water; a soil body's initial stress is its material's \
                 `initial_stress`",
            );
        }
        // The weight the skeleton carries: a saturated soil in a scene with water is taken as
        // submerged, its effective stress from the buoyant density (1 - n) (rho_s - rho_w);
        // where no water shares its site (above a water table) `dry_above` adds the rest.
        let water = materials.iter().find(|m| m.kind == MaterialKind::Water);
        let weight_density = match (mat.soil.and_then(|m| m.seepage), water) {
            (Some(s), Some(w)) => mat.rho0 * (1.0 - s.buoyancy(w.rho0)),
            _ => mat.rho0,
        };
        // The column above a hydrostatic fluid body: its own, or for air the water's.
        let column_density = match (mat.kind, water) {
            (MaterialKind::Air, Some(w)) => w.rho0,
            _ => mat.rho0,
        };
        let top = region.bounds().1[1];
        let level = match body.level {
            Some(_) if !body.hydrostatic => {
                return fail(
                    format!("{field}.level"),
                    "a level applies to a hydrostatic body: add `hydrostatic: true`",
                );
            }
            Some(l) if !l.is_finite() => {
                return fail(
                    format!("{field}.level"),
                    format!("must be a height, got {l}"),
                );
            }
            Some(l) => l,
            None => top,
        };
        // Past rho0 c0^2 at its base the weakly compressible fluid would be a third denser
        // than rho0 (Tait): no longer the fluid the case describes.
        let base = column_density * case.gravity[1].abs() * (level - region.bounds().0[1]);
        let stiffness = mat.rho0 * mat.c0 * mat.c0;
        if body.hydrostatic && mat.soil.is_none() && base > stiffness {
            return fail(
                format!("{field}.level"),
                format!(
                    "puts {} Pa on its base, past the {} Pa (rho0 c0^2) its weakly \
                     compressible fluid carries: lower the level or raise the sound speed",
                    number(base),
                    number(stiffness)
                ),
            );
        }
        let share = match body.share {
            None => 1.0,
            Some(_) if mat.soil.is_some() => {
                return fail(
                    format!("{field}.share"),
                    "applies to a fluid body; a soil body fills every site of its shape",
                );
            }
            Some(s) if s > 0.0 && s <= 1.0 => s,
            Some(s) => {
                return fail(
                    format!("{field}.share"),
                    format!("must lie in (0, 1] (the share of its sites it fills), got {s}"),
                );
            }
        };
        let undrained_b = match &mat.soil {
            Some(m) if m.initial_stress == InitialStress::Undrained => match (m.seepage, water) {
                (Some(s), Some(w)) => {
                    let m_v = 1.0 / m.constrained_modulus();
                    Some(m_v / (m_v + s.porosity / (w.rho0 * w.c0 * w.c0)))
                }
                _ => {
                    return fail(
                        format!("materials.{}.initial_stress", mat.name),
                        "`undrained` needs a saturated soil (its porosity, hydraulic \
                             conductivity and grain density) and water in the scene",
                    );
                }
            },
            _ => None,
        };
        let before = out.len();
        let layers = match &mat.soil {
            Some(m) if m.seepage.is_some() => Layers::Solid,
            Some(_) => Layers::Both,
            None => Layers::Fluid,
        };
        fill.visit(region, layers, share, |pos| {
            let mut rho = mat.rho0;
            let mut p = if mat.soil.is_some() { 0.0 } else { background };
            let mut stress = [0.0; 4];
            let mut own_syy = 0.0;
            if let Some(soil) = &mat.soil {
                let depth = top - pos[1];
                let syy = match soil.initial_stress {
                    InitialStress::Geostatic | InitialStress::Undrained => {
                        -weight_density * (-case.gravity[1]) * depth
                    }
                    InitialStress::Zero => 0.0,
                };
                own_syy = syy;
                let sxx = soil.k0 * syy;
                p = -(sxx + syy + sxx) / 3.0;
                stress = [sxx as f32, syy as f32, 0.0, sxx as f32];
            } else if body.hydrostatic {
                let p_static = (column_density * (-case.gravity[1]) * (level - pos[1])).max(0.0);
                p += p_static;
                rho = tait_density(mat, p_static);
            }
            let particle = Particle {
                pos: [pos[0] as f32, pos[1] as f32],
                vel: [body.velocity[0] as f32, body.velocity[1] as f32],
                rho: rho as f32,
                p: p as f32,
                mass: (mat.rho0 * dx * dx) as f32,
                tag: mat.tag(),
            };
            if let Some(model) = &mat.soil {
                let geostatic = model.initial_stress != InitialStress::Zero;
                weights.push(Weight {
                    particle: out.len(),
                    stress: stresses.len(),
                    syy: own_syy,
                    pos,
                    per_area: weight_density * dx,
                    lost_to_buoyancy: (mat.rho0 - weight_density) * dx,
                    below: geostatic.then_some((top, model.k0)),
                    undrained: undrained_b,
                });
            }
            out.push(particle);
            if soil {
                stresses.push(stress);
            }
        });
        if out.len() == before {
            return fail(
                &field,
                format!("fills no lattice site at spacing {dx} (too small, or inside a wall)"),
            );
        }
    }
    overburden(&weights, dx, -case.gravity[1], out, &mut stresses);
    dry_above(&weights, dx, -case.gravity[1], out, &mut stresses);
    if let Some(water) = materials.iter().find(|m| m.kind == MaterialKind::Water) {
        undrained(&weights, dx, water, background, out, &mut stresses);
    }
    Ok(stresses)
}

/// The density of `water` at `p_static` above its background pressure (Tait's equation, the
/// exponent 7, inverted).
fn tait_density(water: &Material, p_static: f64) -> f64 {
    let stiffness = water.rho0 * water.c0 * water.c0 / 7.0;
    water.rho0 * (p_static / stiffness + 1.0).max(1e-6).powf(1.0 / 7.0)
}

/// Terzaghi's undrained start: each undrained soil particle on a site its pore water shares
/// keeps (1 - B) of its geostatic stress (and pressure), and the water there takes the rest,
/// -B sigma_yy, on top of its pressure, its density following. Dry sites keep theirs.
fn undrained(
    weights: &[Weight],
    dx: f64,
    water: &Material,
    background: f64,
    particles: &mut [Particle],
    stresses: &mut [[f32; 4]],
) {
    if weights.iter().all(|w| w.undrained.is_none()) {
        return;
    }
    let mut pore_water: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, p) in particles.iter().enumerate() {
        if p.phase() == crate::state::WATER {
            pore_water
                .entry(site(p.pos.map(f64::from), dx))
                .or_default()
                .push(i);
        }
    }
    for w in weights {
        let (Some(b), Some(sharing)) = (w.undrained, pore_water.get(&site(w.pos, dx))) else {
            continue;
        };
        let stress = &mut stresses[w.stress];
        let excess = -b * stress[1] as f64;
        *stress = stress.map(|s| ((1.0 - b) * s as f64) as f32);
        particles[w.particle].p = ((1.0 - b) * particles[w.particle].p as f64) as f32;
        for &i in sharing {
            let p = particles[i].p as f64 + excess;
            particles[i].p = p as f32;
            particles[i].rho = tait_density(water, p - background) as f32;
        }
    }
}

/// The lattice site (i, j) of a position: sites lie at (i + 1/2) dx, so the floor is i whatever
/// the rounding.
fn site(pos: [f64; 2], dx: f64) -> (i64, i64) {
    ((pos[0] / dx).floor() as i64, (pos[1] / dx).floor() as i64)
}

/// A soil particle's share in the weight of the ground: see [`overburden`].
struct Weight {
    /// Its index among the particles and among the stresses.
    particle: usize,
    stress: usize,
    /// Its sigma_yy from its own body's depth, Pa.
    syy: f64,
    pos: [f64; 2],
    /// Its weight density (buoyant where submerged) times dx, kg/m^2.
    per_area: f64,
    /// What buoyancy took from that where submerged, rho_0 dx - per_area (0 for a dry soil or
    /// a scene without water), kg/m^2.
    lost_to_buoyancy: f64,
    /// A geostatic particle's body's top and K0.
    below: Option<(f64, f64)>,
    /// An undrained particle's Skempton B.
    undrained: Option<f64>,
}

/// Adds to each geostatic soil particle the weight of the soil above its body's top in its
/// lattice column, g sum_j w_j (the soil bodies filled above it: layered ground), to its
/// sigma_yy, K0 times it to sigma_xx and sigma_zz, and its mean to its pressure. A particle
/// with nothing above its body keeps its stress as its body's depth gave it, to the bit.
fn overburden(
    weights: &[Weight],
    dx: f64,
    g: f64,
    particles: &mut [Particle],
    stresses: &mut [[f32; 4]],
) {
    let column = |pos: [f64; 2]| site(pos, dx).0;
    let mut columns: std::collections::HashMap<i64, Vec<(f64, f64)>> = Default::default();
    for w in weights {
        columns
            .entry(column(w.pos))
            .or_default()
            .push((w.pos[1], w.per_area));
    }
    for w in weights {
        let Some((top, k0)) = w.below else { continue };
        let above: f64 = (columns[&column(w.pos)].iter())
            .filter(|(y, _)| *y > top)
            .map(|(_, per_area)| per_area)
            .sum();
        if above == 0.0 {
            continue;
        }
        geostatic(w, w.syy - g * above, k0, particles, stresses);
    }
}

/// Sets a geostatic soil particle's stress from its sigma_yy: sigma_xx = sigma_zz = K0
/// sigma_yy, no shear, and its pressure their mean.
fn geostatic(w: &Weight, syy: f64, k0: f64, particles: &mut [Particle], stresses: &mut [[f32; 4]]) {
    let sxx = k0 * syy;
    stresses[w.stress] = [sxx as f32, syy as f32, 0.0, sxx as f32];
    particles[w.particle].p = (-(sxx + syy + sxx) / 3.0) as f32;
}

/// Unsaturated ground: a saturated soil's site that no water shares (above a water table, or
/// pores of air) carries the weight buoyancy took off it. Adds to each geostatic soil particle
/// g times what the dry sites above it in its lattice column lost to buoyancy (its own site
/// half), to its sigma_yy, K0 times it to sigma_xx and sigma_zz, and its mean to its pressure:
/// sigma'_v = gamma_d z above the table and gamma_d z_w + gamma' (z - z_w) below. Ground under
/// water throughout keeps its stress to the bit.
fn dry_above(
    weights: &[Weight],
    dx: f64,
    g: f64,
    particles: &mut [Particle],
    stresses: &mut [[f32; 4]],
) {
    let wet: std::collections::HashSet<(i64, i64)> = (particles.iter())
        .filter(|p| p.phase() == crate::state::WATER)
        .map(|p| site(p.pos.map(f64::from), dx))
        .collect();
    // Each column's dry sites: their height and the weight buoyancy took from them.
    let mut columns: std::collections::HashMap<i64, Vec<(f64, f64)>> = Default::default();
    let mut dry = vec![false; weights.len()];
    for (k, w) in weights.iter().enumerate() {
        if w.lost_to_buoyancy > 0.0 && !wet.contains(&site(w.pos, dx)) {
            dry[k] = true;
            columns
                .entry(site(w.pos, dx).0)
                .or_default()
                .push((w.pos[1], w.lost_to_buoyancy));
        }
    }
    if columns.is_empty() {
        return;
    }
    for (k, w) in weights.iter().enumerate() {
        let Some((_, k0)) = w.below else { continue };
        let above: f64 = (columns.get(&site(w.pos, dx).0).into_iter().flatten())
            .filter(|(y, _)| *y > w.pos[1])
            .map(|(_, lost)| lost)
            .sum::<f64>()
            + if dry[k] {
                0.5 * w.lost_to_buoyancy
            } else {
                0.0
            };
        if above == 0.0 {
            continue;
        }
        let syy = stresses[w.stress][1] as f64 - g * above;
        geostatic(w, syy, k0, particles, stresses);
    }
}
