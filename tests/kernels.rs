//! Layer 2: every pass on the GPU against its CPU twin from identical random input state.
//! Integers must agree exactly, floats to a relative 1e-4 of each field's scale.

mod common;

use common::hash_then;
use sph3::buffers::Buf;
use sph3::cpu::CpuBackend;
use sph3::gpu::GpuBackend;
use sph3::kernel::eos_pressure;
use sph3::schedule::{PassDef, pass};
use sph3::state::{Carry, Health, Particle, REMOVED, Rate, SOIL, Soil, is_wall};

/// A jittered dam-break state with random velocities and densities, hashed, walls updated,
/// with the given smoothing kernel (`cubic_spline` or `wendland_c2`).
fn random_state(domain_max: Option<[f64; 2]>, kernel: &str) -> (sph3::Scene, CpuBackend) {
    let scene = common::case_with("dam_break", |v| {
        v["particle_spacing"] = serde_json::json!(0.0025);
        v["kernel"] = serde_json::json!(kernel);
        if let Some(m) = domain_max {
            v["domain"]["max"] = serde_json::json!(m);
        }
    });
    let mut cpu = CpuBackend::new(&scene);
    let mats = cpu.state.buf.params.materials;
    let (particles, dx) = (&mut cpu.state.buf.particles, scene.dx as f32);
    jitter(particles, dx, &mut common::Lcg(7), |_, p, _| {
        p.p = eos_pressure(p.rho, &mats[p.material() as usize], 0.0);
    });
    hash_then(&mut cpu, 1e-5, &["wall_state", "momentum", "continuity"]);
    (scene, cpu)
}

/// Moves the moving particles by up to 0.3 dx and gives them random velocities and densities
/// (within 1 %), then hands each (index, particle, generator) to `more`.
fn jitter(
    particles: &mut [Particle],
    dx: f32,
    rng: &mut common::Lcg,
    mut more: impl FnMut(usize, &mut Particle, &mut common::Lcg),
) {
    for (i, p) in particles.iter_mut().enumerate() {
        if is_wall(p.phase()) {
            continue;
        }
        p.pos[0] += 0.3 * dx * rng.next();
        p.pos[1] += 0.3 * dx * rng.next();
        p.vel = [0.5 * rng.next(), 0.5 * rng.next()];
        p.rho *= 1.0 + 0.01 * rng.next();
        more(i, p, rng);
    }
}

/// The GPU's copy of an integer buffer equals the CPU's, word for word.
fn assert_same_u32(gpu: &GpuBackend, cpu: &CpuBackend, buf: Buf) {
    let c: Vec<u32> = bytemuck::pod_collect_to_vec(cpu.state.buf.bytes(buf));
    assert_eq!(gpu.read::<u32>(buf).unwrap(), c, "{}", buf.name());
}

fn assert_close(what: &str, gpu: &[f32], cpu: &[f32], rtol: f32) {
    assert_eq!(gpu.len(), cpu.len(), "{what}: lengths");
    let scale = cpu.iter().fold(0.0f32, |m, v| m.max(v.abs())).max(1e-30);
    for (k, (g, c)) in gpu.iter().zip(cpu).enumerate() {
        let tol = rtol * (c.abs() + 1e-2 * scale);
        assert!(
            (g - c).abs() <= tol,
            "{what}[{k}]: gpu {g} cpu {c} (tolerance {tol})"
        );
    }
}

fn particle_floats(p: &[Particle]) -> Vec<f32> {
    p.iter()
        .flat_map(|p| [p.pos[0], p.pos[1], p.vel[0], p.vel[1], p.rho, p.p, p.mass])
        .collect()
}

/// Runs `pass` on both backends from the same state and returns them for comparison.
fn both(pass: &PassDef, setup: impl Fn(&mut CpuBackend)) -> Option<(CpuBackend, GpuBackend)> {
    both_with("cubic_spline", pass, setup)
}

fn both_with(
    kernel: &str,
    pass: &PassDef,
    setup: impl Fn(&mut CpuBackend),
) -> Option<(CpuBackend, GpuBackend)> {
    let ctx = common::gpu()?;
    let (scene, mut cpu) = random_state(None, kernel);
    setup(&mut cpu);
    let gpu = GpuBackend::new(&scene, ctx).unwrap();
    common::load_from(&gpu, &cpu);
    gpu.run_pass(pass).unwrap();
    cpu.run_pass(pass);
    Some((cpu, gpu))
}

#[test]
fn count_cells_matches_exactly() {
    let Some((cpu, gpu)) = both(pass("count_cells"), |c| c.run_pass(pass("clear_cells"))) else {
        return;
    };
    assert_same_u32(&gpu, &cpu, Buf::ParticleCell);
    assert_same_u32(&gpu, &cpu, Buf::CellCount);
}

#[test]
fn clear_cells_zeroes_counts() {
    let Some((cpu, gpu)) = both(pass("clear_cells"), |_| {}) else {
        return;
    };
    assert!(cpu.state.buf.cell_count.iter().all(|&c| c == 0));
    assert_same_u32(&gpu, &cpu, Buf::CellCount);
}

#[test]
fn scan_matches_exactly_over_three_levels() {
    let Some(ctx) = common::gpu() else {
        return;
    };
    // A domain of > 65536 cells needs three scan levels.
    let (scene, mut cpu) = random_state(Some([2.0, 2.0]), "cubic_spline");
    assert!(
        cpu.state.buf.params.n_cells > 65536,
        "{} cells",
        cpu.state.buf.params.n_cells
    );
    let gpu = GpuBackend::new(&scene, ctx).unwrap();
    cpu.state.buf.cell_start.fill(0);
    cpu.state.buf.cell_cursor.fill(0);
    common::load_from(&gpu, &cpu);
    gpu.run_pass(pass("scan_cells")).unwrap();
    cpu.run_pass(pass("scan_cells"));
    assert_same_u32(&gpu, &cpu, Buf::CellStart);
    assert_same_u32(&gpu, &cpu, Buf::CellCursor);
}

#[test]
fn scatter_then_sort_gives_the_canonical_order() {
    let Some(ctx) = common::gpu() else {
        return;
    };
    let (scene, mut cpu) = random_state(None, "cubic_spline");
    cpu.run_pass(pass("scan_cells")); // cursor back to the cell starts
    cpu.state.buf.sorted.fill(u32::MAX);
    let gpu = GpuBackend::new(&scene, ctx).unwrap();
    common::load_from(&gpu, &cpu);
    gpu.run_pass(pass("scatter_cells")).unwrap();
    gpu.run_pass(pass("sort_cells")).unwrap();
    cpu.run_pass(pass("scatter_cells"));
    cpu.run_pass(pass("sort_cells"));
    assert_same_u32(&gpu, &cpu, Buf::Sorted);
    assert_same_u32(&gpu, &cpu, Buf::CellCursor);
}

#[test]
fn sort_cells_orders_each_cell_by_id() {
    let Some((cpu, gpu)) = both(pass("sort_cells"), |c| {
        // Reverse every cell so the sort has work to do.
        for (k, &s) in c.state.buf.cell_start.iter().enumerate() {
            let s = s as usize;
            c.state.buf.sorted[s..s + c.state.buf.cell_count[k] as usize].reverse();
        }
    }) else {
        return;
    };
    assert_same_u32(&gpu, &cpu, Buf::Sorted);
}

#[test]
fn wall_state_matches() {
    let Some((cpu, gpu)) = both(pass("wall_state"), |_| {}) else {
        return;
    };
    let g = gpu.read::<Particle>(Buf::Particles).unwrap();
    assert_close(
        "particles",
        &particle_floats(&g),
        &particle_floats(&cpu.state.buf.particles),
        1e-4,
    );
}

#[test]
fn normalize_and_commit_density_match() {
    let Some((cpu, gpu)) = both(pass("normalize_density"), |c| c.state.buf.control.step = 40)
    else {
        return;
    };
    let g = gpu.read::<f32>(Buf::RhoScratch).unwrap();
    assert!(cpu.state.buf.rho_scratch.iter().any(|&r| r > 0.0));
    assert_close("rho_scratch", &g, &cpu.state.buf.rho_scratch, 1e-5);
    let Some((cpu, gpu)) = both(pass("commit_density"), |c| {
        c.state.buf.control.step = 40;
        c.run_pass(pass("normalize_density"));
    }) else {
        return;
    };
    let g = gpu.read::<Particle>(Buf::Particles).unwrap();
    assert_close(
        "particles",
        &particle_floats(&g),
        &particle_floats(&cpu.state.buf.particles),
        1e-5,
    );
}

fn rate_floats(r: &[Rate]) -> Vec<f32> {
    r.iter()
        .flat_map(|r| [r.acc[0], r.acc[1], r.drho])
        .collect()
}

#[test]
fn momentum_matches() {
    let Some((cpu, gpu)) = both(pass("momentum"), |_| {}) else {
        return;
    };
    let g = gpu.read::<Rate>(Buf::Rates).unwrap();
    assert_close(
        "rates",
        &rate_floats(&g),
        &rate_floats(&cpu.state.buf.rates),
        1e-4,
    );
}

#[test]
fn continuity_matches() {
    let Some((cpu, gpu)) = both(pass("continuity"), |_| {}) else {
        return;
    };
    let g = gpu.read::<Rate>(Buf::Rates).unwrap();
    assert_close(
        "rates",
        &rate_floats(&g),
        &rate_floats(&cpu.state.buf.rates),
        1e-4,
    );
}

/// The kernel-dependent passes agree with their twins under Wendland C2 too.
#[test]
fn wendland_passes_match() {
    let filter = |c: &mut CpuBackend| c.state.buf.control.step = 40;
    for pass in [pass("wall_state"), pass("normalize_density")] {
        let Some((cpu, gpu)) = both_with("wendland_c2", pass, filter) else {
            return;
        };
        let g = gpu.read::<Particle>(Buf::Particles).unwrap();
        let what = format!("{pass:?} particles");
        let (g, c) = (
            particle_floats(&g),
            particle_floats(&cpu.state.buf.particles),
        );
        assert_close(&what, &g, &c, 1e-4);
        let g = gpu.read::<f32>(Buf::RhoScratch).unwrap();
        assert_close(
            &format!("{pass:?} rho_scratch"),
            &g,
            &cpu.state.buf.rho_scratch,
            1e-5,
        );
    }
    for pass in [pass("momentum"), pass("continuity")] {
        let Some((cpu, gpu)) = both_with("wendland_c2", pass, |_| {}) else {
            return;
        };
        let g = gpu.read::<Rate>(Buf::Rates).unwrap();
        let what = format!("{pass:?} rates");
        assert_close(
            &what,
            &rate_floats(&g),
            &rate_floats(&cpu.state.buf.rates),
            1e-4,
        );
    }
}

fn health_floats(h: &[Health]) -> Vec<f32> {
    h.iter().flat_map(|h| [h.energy, h.max_speed]).collect()
}

/// Health reduction: sums to rounding, the first bad particle exactly, sound or not.
#[test]
fn health_reduction_matches() {
    let spoil = |c: &mut CpuBackend| {
        // Bodies come after the walls: the last particles are moving ones.
        let n = c.state.buf.particles.len();
        c.state.buf.particles[n - 3].vel[1] = f32::NAN;
        c.state.buf.particles[n - 10].pos[0] = c.state.buf.params.domain_max[0] + 0.01;
        c.state.buf.particles[n - 1].rho = f32::INFINITY;
    };
    for (label, setup) in [("sound", None), ("spoilt", Some(spoil))] {
        let prepare = |c: &mut CpuBackend| {
            if let Some(f) = setup {
                f(c);
            }
        };
        let Some((cpu, gpu)) = both(pass("health_partial"), prepare) else {
            return;
        };
        let g = gpu.read::<Health>(Buf::HealthPartials).unwrap();
        assert_close(
            &format!("{label} partials"),
            &health_floats(&g),
            &health_floats(&cpu.state.buf.health_partials),
            1e-5,
        );
        let bad: Vec<u32> = g.iter().map(|h| h.bad).collect();
        let cpu_bad: Vec<u32> = cpu
            .state
            .buf
            .health_partials
            .iter()
            .map(|h| h.bad)
            .collect();
        assert_eq!(bad, cpu_bad, "{label}: bad particles of the partials");
        let Some((cpu, gpu)) = both(pass("health_final"), |c| {
            prepare(c);
            c.run_pass(pass("health_partial"));
        }) else {
            return;
        };
        let g = gpu.read::<Health>(Buf::Health).unwrap()[0];
        assert_close(
            &format!("{label} health"),
            &health_floats(&[g]),
            &health_floats(&[cpu.state.buf.health]),
            1e-5,
        );
        assert_eq!(
            g.bad, cpu.state.buf.health.bad,
            "{label}: first bad particle"
        );
        match setup {
            None => assert_eq!(g.problem(), None),
            Some(_) => {
                // Lowest index first: the particle pushed outside the domain.
                let n = cpu.state.buf.particles.len();
                assert_eq!(g.problem(), Some((n - 10, "position outside the domain")));
            }
        }
        assert!(g.energy > 0.0 && g.max_speed > 0.0);
    }
}

#[test]
fn time_step_reduction_matches() {
    let Some((cpu, gpu)) = both(pass("dt_partial"), |_| {}) else {
        return;
    };
    assert_close(
        "dt_partials",
        &gpu.read::<f32>(Buf::DtPartials).unwrap(),
        &cpu.state.buf.dt_partials,
        1e-5,
    );
    let Some((cpu, gpu)) = both(pass("dt_final"), |c| {
        c.run_pass(pass("dt_partial"));
        c.state.buf.control.elapsed = 0.25;
    }) else {
        return;
    };
    let g = gpu.control().unwrap();
    assert_eq!(g.step, cpu.state.buf.control.step);
    assert_close(
        "control",
        &[g.elapsed, g.dt, g.target],
        &[
            cpu.state.buf.control.elapsed,
            cpu.state.buf.control.dt,
            cpu.state.buf.control.target,
        ],
        1e-5,
    );
    assert!(cpu.state.buf.control.dt > 0.0 && cpu.state.buf.control.dt < 1e-3);
}

#[test]
fn time_step_lands_on_the_chunk_target() {
    let Some((cpu, gpu)) = both(pass("dt_final"), |c| {
        c.run_pass(pass("dt_partial"));
        c.state.buf.control.elapsed = c.state.buf.control.target - 1e-7;
    }) else {
        return;
    };
    let g = gpu.control().unwrap();
    assert_eq!(g.elapsed, g.target);
    assert_eq!(cpu.state.buf.control.elapsed, cpu.state.buf.control.target);
    assert_close("dt", &[g.dt], &[cpu.state.buf.control.dt], 1e-5);
}

#[test]
fn kick_and_drift_match() {
    for pass in [pass("kick"), pass("drift")] {
        let Some((cpu, gpu)) = both(pass, |c| {
            // A carried remainder from earlier steps, as a run leaves it.
            let mut rng = common::Lcg(3);
            for carry in c.state.buf.carry.iter_mut() {
                carry.pos = [1e-9 * rng.next(), 1e-9 * rng.next()];
                carry.rho = 1e-5 * rng.next();
            }
        }) else {
            return;
        };
        let flat = |c: &[Carry]| -> Vec<f32> {
            c.iter().flat_map(|c| [c.pos[0], c.pos[1], c.rho]).collect()
        };
        let g = flat(&gpu.read::<Carry>(Buf::Carry).unwrap());
        let c = flat(&cpu.state.buf.carry);
        // Rounding residues, compared loosely; a compiler that folded the compensation
        // d - ((x + d) - x) to zero would leave none on the GPU (lavapipe did, before
        // `Params::opaque_zero`).
        assert_close(&format!("{} carry", pass.name), &g, &c, 1e-3);
        assert!(g.iter().filter(|v| **v != 0.0).count() > g.len() / 2);
        let g = gpu.read::<Particle>(Buf::Particles).unwrap();
        assert_close(
            pass.name,
            &particle_floats(&g),
            &particle_floats(&cpu.state.buf.particles),
            1e-5,
        );
    }
}

/// A mixed scene for the soil kernels: the granular-collapse column (with some cohesion, so
/// elastic, cone and apex returns all occur; saturated at its lower left corner, with a
/// Kozeny-Carman conductivity, which the density's jitter varies by about 5 %) beside a water
/// pool, jittered, with random
/// velocities and random stresses (some tensile) and artificial stresses, hashed, walls updated.
fn soil_state() -> (sph3::Scene, CpuBackend) {
    mixed_state(false)
}

/// The soil state as layered ground: the column's upper half a second saturated soil (stiffer,
/// lighter, more permeable, a constant conductivity, another friction angle), and the pore
/// water a second water material reaching into both soils, so that every pass meets pairs
/// across two soils, across two waters and of each soil with each water.
fn layered_state() -> (sph3::Scene, CpuBackend) {
    mixed_state(true)
}

fn mixed_state(layered: bool) -> (sph3::Scene, CpuBackend) {
    let scene = common::case_with("granular_collapse", |v| {
        v["particle_spacing"] = serde_json::json!(0.005);
        v["materials"]["rods"]["cohesion"] = serde_json::json!(300.0);
        v["materials"]["rods"]["dilatancy_angle"] = serde_json::json!(5.0);
        v["materials"]["rods"]["damping"] = serde_json::json!(2.0);
        // Saturated: pore water on the sites of the column's lower left corner.
        let rods = v["materials"]["rods"].as_object_mut().unwrap();
        rods.remove("density");
        rods.insert("porosity".into(), serde_json::json!(0.4));
        rods.insert("hydraulic_conductivity".into(), serde_json::json!(2e-4));
        rods.insert("grain_density".into(), serde_json::json!(2650.0 / 0.6));
        rods.insert(
            "conductivity_law".into(),
            serde_json::json!("kozeny_carman"),
        );
        v["materials"]["water"] = serde_json::json!({ "kind": "water", "density": 1000.0 });
        for rectangle in [[[0.3, 0.0], [0.4, 0.05]], [[0.0, 0.0], [0.08, 0.04]]] {
            v["bodies"].as_array_mut().unwrap().push(serde_json::json!({
                "material": "water",
                "rectangle": { "min": rectangle[0], "max": rectangle[1] },
                "hydrostatic": true
            }));
        }
        if layered {
            v["materials"]["gravel"] = serde_json::json!({
                "kind": "soil", "porosity": 0.3, "hydraulic_conductivity": 2e-3,
                "grain_density": 2700.0, "youngs_modulus": 3e6, "poisson_ratio": 0.25,
                "friction_angle": 35.0, "cohesion": 150.0, "artificial_stress": 0.3,
                "viscosity_alpha": 0.2, "rigid": true
            });
            v["materials"]["dyed"] = serde_json::json!({
                "kind": "water", "density": 1000.0, "delta": 0.05
            });
            v["materials"]["gas"] = serde_json::json!({ "kind": "air", "density": 1.2 });
            let bodies = v["bodies"].as_array_mut().unwrap();
            bodies.insert(
                0,
                serde_json::json!({
                    "material": "gravel", "rectangle": { "min": [0.0, 0.05], "max": [0.2, 0.1] }
                }),
            );
            bodies.last_mut().unwrap()["material"] = serde_json::json!("dyed");
            bodies.last_mut().unwrap()["rectangle"]["max"] = serde_json::json!([0.08, 0.07]);
            // Air in the pores of the column's lower left corner, under the dyed water.
            bodies.insert(
                1,
                serde_json::json!({
                    "material": "gas", "circle": { "center": [0.03, 0.02], "radius": 0.015 },
                    "hydrostatic": true, "level": 0.07
                }),
            );
        }
        v["walls"][0]["slip"] = serde_json::json!("free");
        v["walls"].as_array_mut().unwrap().push(serde_json::json!({
            "rectangle": { "min": [0.45, 0.0], "max": [0.47, 0.04] }, "slip": "no_slip"
        }));
        if layered {
            // A thin wall across the soil, its waters and the air, at a slant.
            v["walls"].as_array_mut().unwrap().push(serde_json::json!({
                "segment": { "from": [0.04, 0.005], "to": [0.12, 0.09], "thickness": 0.003 }
            }));
        }
        // A head zone over part of the right-hand water, its level rising.
        v["heads"] = serde_json::json!([{
            "name": "reservoir",
            "region": { "min": [0.32, 0.0], "max": [0.4, 0.03] },
            "level": [[0.0, 0.06], [1.0, 0.07]]
        }]);
        if layered {
            // And the air in the pores below 0.02 m held at a pressure rising with time.
            v["heads"].as_array_mut().unwrap().push(serde_json::json!({
                "name": "gas_inlet",
                "region": { "min": [0.0, 0.0], "max": [0.08, 0.02] },
                "pressure": [[0.0, 650.0], [1.0, 700.0]]
            }));
        }
    });
    let mut cpu = CpuBackend::new(&scene);
    cpu.state.buf.heads = sph3::params::head_levels(&scene, 0.0);
    let mats = cpu.state.buf.params.materials;
    let b = &mut cpu.state.buf;
    let (particles, soil, dx) = (&mut b.particles, &mut b.soil, scene.dx as f32);
    jitter(particles, dx, &mut common::Lcg(11), |i, p, rng| {
        if p.phase() == SOIL {
            let s = &mut soil[i];
            for k in 0..4 {
                s.stress[k] += 800.0 * rng.next();
            }
            s.stress[2] = 600.0 * rng.next();
            if i % 7 == 0 {
                // Far past the apex (I1 = k_c / alpha_phi = 2.5 kPa): cut off.
                s.stress = [3000.0, 2500.0, 100.0, 2800.0];
            }
            if rng.next() > 0.5 {
                s.art = [1e-4 * rng.next(), 1e-4 * rng.next(), 1e-4 * rng.next()];
            }
            p.p = s.mean_pressure();
        } else {
            p.p = eos_pressure(p.rho, &mats[p.material() as usize], 0.0);
        }
    });
    // Some particles left the domain: removed, outside it, at rest, in their slots.
    for (k, p) in cpu.state.buf.particles[scene.wall_count..]
        .iter_mut()
        .enumerate()
    {
        if k % 97 == 5 {
            (p.tag, p.pos, p.vel) = (REMOVED, [-0.5, 0.3 + 0.01 * (k % 3) as f32], [0.0; 2]);
        }
    }
    let then = ["wall_state", "wall_stress", "momentum", "soil_momentum"];
    hash_then(&mut cpu, 2e-5, &then);
    (scene, cpu)
}

fn soil_floats(s: &[Soil]) -> Vec<f32> {
    s.iter()
        .flat_map(|s| {
            [
                s.stress[0],
                s.stress[1],
                s.stress[2],
                s.stress[3],
                s.art[0] * 1e7,
                s.art[1] * 1e7,
                s.art[2] * 1e7,
                s.plastic_strain,
                s.wall_vel[0],
                s.wall_vel[1],
                s.shear_rate,
            ]
        })
        .collect()
}

/// Every pass that reads or writes the soil records agrees with its twin on a mixed
/// soil-water scene, and the soil state there exercises what it should.
#[test]
fn soil_passes_match() {
    let Some(ctx) = common::gpu() else {
        return;
    };
    let (scene, base) = soil_state();
    let gpu = GpuBackend::new(&scene, ctx).unwrap();
    for name in [
        "wall_stress",
        "momentum",
        "soil_momentum",
        "soil_stress",
        "drift",
        "health_partial",
    ] {
        let pass = pass(name);
        let mut cpu = base.clone();
        common::load_from(&gpu, &cpu);
        gpu.run_pass(pass).unwrap();
        cpu.run_pass(pass);
        let what = pass.name;
        let g = gpu.read::<Soil>(Buf::Soil).unwrap();
        assert_close(
            &format!("{what} soil"),
            &soil_floats(&g),
            &soil_floats(&cpu.state.buf.soil),
            2e-4,
        );
        let g = gpu.read::<Rate>(Buf::Rates).unwrap();
        let (g, c) = (rate_floats(&g), rate_floats(&cpu.state.buf.rates));
        assert_close(&format!("{what} rates"), &g, &c, 1e-4);
        let g = gpu.read::<Particle>(Buf::Particles).unwrap();
        let (g, c) = (
            particle_floats(&g),
            particle_floats(&cpu.state.buf.particles),
        );
        assert_close(&format!("{what} particles"), &g, &c, 1e-5);
        let g = gpu.read::<Health>(Buf::HealthPartials).unwrap();
        let (g, c) = (
            health_floats(&g),
            health_floats(&cpu.state.buf.health_partials),
        );
        assert_close(&format!("{what} health"), &g, &c, 1e-5);
        if name == "soil_stress" {
            // Elastic states and returns both occurred, and every state set past the apex was
            // cut off to it or below.
            let rods = scene.first_of(SOIL).expect("the rods");
            let m = cpu.state.buf.params.materials[rods.id as usize];
            let apex = m.k_c / m.alpha_phi;
            let soil: Vec<_> = (0..cpu.state.buf.particles.len())
                .filter(|&i| cpu.state.buf.particles[i].tag == rods.tag())
                .map(|i| {
                    (
                        i,
                        base.state.buf.soil[i].plastic_strain,
                        cpu.state.buf.soil[i],
                    )
                })
                .collect();
            let yielded = soil
                .iter()
                .filter(|(_, p0, s)| s.plastic_strain > *p0)
                .count();
            assert!(
                yielded > 0 && yielded < soil.len(),
                "{yielded} of {} yielded",
                soil.len()
            );
            for (i, _, s) in soil.iter().filter(|(i, _, _)| i % 7 == 0) {
                let i1 = s.stress[0] + s.stress[1] + s.stress[3];
                assert!(
                    i1 <= apex * (1.0 + 1e-5),
                    "particle {i}: I1 {i1} past the apex {apex}"
                );
            }
            assert!(
                soil.iter().any(|(_, _, s)| s.art != [0.0; 3]),
                "no artificial stress"
            );
        }
    }
}

/// The lane loops of the CPU fluid twins visit exactly the candidates of the WGSL loop order
/// (`for_neighbours`), slot by slot, so only the summation order differs.
#[test]
fn lane_chunks_cover_the_neighbour_loop() {
    use sph3::cpu::lanes::{LANES, for_cell_chunks};
    use sph3::kernel::{cell_coords, for_neighbours};
    let (_, cpu) = random_state(None, "cubic_spline");
    let (p, cs, cc, sorted) = (
        &cpu.state.buf.params,
        &cpu.state.buf.cell_start,
        &cpu.state.buf.cell_count,
        &cpu.state.buf.sorted,
    );
    let mut visited = 0usize;
    for pi in &cpu.state.buf.particles {
        let mut scalar = Vec::new();
        for_neighbours(pi.pos, p, cs, cc, sorted, |j| scalar.push(j as u32));
        let mut lanes = Vec::new();
        for_cell_chunks(cell_coords(pi.pos, p), p, cs, cc, |k0, end| {
            assert!(k0 < end);
            lanes.extend((k0..(k0 + LANES).min(end)).map(|k| sorted[k]));
        });
        assert_eq!(lanes, scalar, "particle at {:?}", pi.pos);
        visited += lanes.len();
    }
    assert!(
        visited > 20 * cpu.state.buf.particles.len(),
        "{visited} candidates"
    );
}

/// `by_cell` hands every particle to exactly one group, groups hold particles of one cell (the
/// cell it names), and each result reaches its own particle.
#[test]
fn cell_groups_cover_every_particle_once() {
    use sph3::cpu::lanes::{GROUP, by_cell};
    use sph3::kernel::cell_coords;
    let (_, cpu) = random_state(None, "cubic_spline");
    let p = &cpu.state.buf.params;
    let groups = std::sync::Mutex::new(Vec::new());
    let mut written = vec![None; cpu.state.buf.particles.len()];
    let group = |cell: [i32; 2], ids: &[usize], out: &mut [Option<usize>]| {
        assert!(!ids.is_empty() && ids.len() <= GROUP && out.len() == ids.len());
        for (o, &i) in out.iter_mut().zip(ids) {
            assert_eq!(
                cell_coords(cpu.state.buf.particles[i].pos, p),
                cell,
                "particle {i}"
            );
            *o = Some(i);
        }
        groups.lock().unwrap().push(ids.len());
    };
    by_cell(
        p,
        &cpu.state.buf.particle_cell,
        &cpu.state.buf.sorted,
        group,
        |i, v| {
            assert!(
                written[i].replace(v).is_none(),
                "particle {i} written twice"
            );
        },
    );
    assert!(written.iter().enumerate().all(|(i, w)| *w == Some(i)));
    let sizes = groups.into_inner().unwrap();
    assert!(sizes.iter().any(|&n| n > 1), "no cell shared");
}

/// Integer buffers, compared exactly; every other buffer holds f32 words (a struct's integer
/// fields there, phases and counters, are compared bit for bit first like every word).
const INTEGER_BUFFERS: [Buf; 5] = [
    Buf::ParticleCell,
    Buf::CellCount,
    Buf::CellStart,
    Buf::CellCursor,
    Buf::Sorted,
];

/// A water-air state with surface tension: Hysing's bubble at 10 particles per diameter and a
/// second, smaller bubble against the free-slip side wall, in a closed tank under a background
/// pressure with the interface repulsion, jittered, with some particles removed; hashed, walls
/// updated, accelerations of a step written.
fn bubble_state() -> (sph3::Scene, CpuBackend) {
    let scene = common::case_with("rising_bubble", |v| {
        v["particle_spacing"] = serde_json::json!(0.025);
        v["interface_repulsion"] = serde_json::json!(0.03);
        for m in ["liquid", "bubble"] {
            v["materials"][m]["shifting"] = serde_json::json!(2.0);
        }
        v["bodies"].as_array_mut().unwrap().insert(
            0,
            serde_json::json!({
                "material": "bubble", "circle": { "center": [0.08, 1.2], "radius": 0.1 },
                "hydrostatic": true, "level": 2.0
            }),
        );
        // A thin no-slip wall beside the bubble, its upper end in the water.
        v["walls"].as_array_mut().unwrap().push(serde_json::json!({
            "segment": { "from": [0.2, 0.9], "to": [0.2, 1.4] }, "slip": "no_slip"
        }));
    });
    let mut cpu = CpuBackend::new(&scene);
    let params = cpu.state.buf.params;
    let (particles, dx) = (&mut cpu.state.buf.particles, scene.dx as f32);
    jitter(particles, dx, &mut common::Lcg(13), |_, p, _| {
        let mat = &params.materials[p.material() as usize];
        p.p = eos_pressure(p.rho, mat, params.background_pressure);
    });
    for (k, p) in cpu.state.buf.particles[scene.wall_count..]
        .iter_mut()
        .enumerate()
    {
        if k % 97 == 5 {
            (p.tag, p.pos, p.vel) = (REMOVED, [-0.05, 0.3 + 0.01 * (k % 3) as f32], [0.0; 2]);
        }
    }
    hash_then(&mut cpu, 1e-4, &["wall_state", "momentum"]);
    (scene, cpu)
}

/// Every pass of the registry, run on both backends through one step (and a health check) of
/// a mixed soil-water state, of the same as layered ground (two soils, two waters, air in the
/// pores and a slanted thin wall across them) and of a water-air state with surface tension
/// and a thin wall (between them they run every pass), each from the state the passes before
/// it left: each buffer its entry point
/// writes (by naga's reflection) agrees with the twin's, words bit for bit or floats within
/// 2e-4 of the buffer's scale. A pass added to the registry is compared here without a test of
/// its own.
#[test]
fn every_registry_pass_matches_its_twin() {
    let mut covered = std::collections::HashSet::new();
    for (scene, cpu) in [soil_state(), layered_state(), bubble_state()] {
        let Some(adapter) = common::gpu() else {
            return;
        };
        covered.extend(step_matches_its_twins(adapter, &scene, cpu));
    }
    let missing: Vec<_> = (sph3::schedule::all())
        .filter(|p| !covered.contains(p.name))
        .map(|p| p.name)
        .collect();
    assert!(missing.is_empty(), "passes neither state runs: {missing:?}");
}

/// Runs every pass of `scene`'s step and health check on both backends from `cpu`'s state,
/// comparing what each writes; returns the passes' names.
fn step_matches_its_twins(
    adapter: sph3::gpu::Adapter,
    scene: &sph3::Scene,
    mut cpu: CpuBackend,
) -> Vec<&'static str> {
    cpu.state.buf.control = Default::default();
    cpu.state.buf.control.target = 1.0;
    let gpu = GpuBackend::new(scene, adapter).unwrap();
    let passes: Vec<_> = sph3::schedule::step_passes(scene)
        .into_iter()
        .chain(sph3::schedule::HEALTH)
        .collect();
    let names = passes.iter().map(|p| p.name).collect();
    for pass in passes {
        let written = match sph3::gpu::shaders::parse(pass.shader)
            .unwrap()
            .entry_bindings(pass.name)
        {
            Some((_, written)) => written,
            None => vec!["cell_start".into(), "cell_cursor".into()], // the scan's levels
        };
        common::load_from(&gpu, &cpu);
        gpu.run_pass(pass).unwrap();
        cpu.run_pass(pass);
        assert!(!written.is_empty(), "{} writes nothing", pass.name);
        for name in written {
            let buf = Buf::named(&name).unwrap();
            let g: Vec<u32> = gpu.read::<u32>(buf).unwrap();
            let c: Vec<u32> = bytemuck::pod_collect_to_vec(cpu.state.buf.bytes(buf));
            let what = format!("{}: {name}", pass.name);
            if INTEGER_BUFFERS.contains(&buf) {
                // The GPU scatters a cell's ids in any order; each cell's run is a set until
                // `sort_cells` orders it.
                let canonical = |mut ids: Vec<u32>| {
                    if buf == Buf::Sorted {
                        let b = &cpu.state.buf;
                        for (&start, &count) in b.cell_start.iter().zip(&b.cell_count) {
                            ids[start as usize..(start + count) as usize].sort_unstable();
                        }
                    }
                    ids
                };
                let (g, c) = (canonical(g), canonical(c));
                let differ = g.iter().zip(&c).filter(|(a, b)| a != b).count();
                assert!(
                    g.len() == c.len() && differ == 0,
                    "{what}: {differ} words differ"
                );
                continue;
            }
            assert_eq!(g.len(), c.len(), "{what}: lengths");
            let floats = |w: &[u32]| w.iter().map(|&x| f32::from_bits(x)).collect::<Vec<_>>();
            let (gf, cf) = (floats(&g), floats(&c));
            let scale = cf
                .iter()
                .filter(|v| v.is_finite())
                .fold(0.0f32, |m, v| m.max(v.abs()));
            for (k, (a, b)) in gf.iter().zip(&cf).enumerate() {
                let close =
                    a.to_bits() == b.to_bits() || (a - b).abs() <= 2e-4 * (b.abs() + 1e-2 * scale);
                assert!(close, "{}: {what}[word {k}]: gpu {a} cpu {b}", scene.name);
            }
        }
    }
    names
}

/// Every instruction-set path of the CPU twins (baseline x86-64, AVX2, AVX-512, as this CPU
/// has them) gives the same results bit for bit: every pass of a step, from the mixed
/// soil-water state, the water-air state and the dam break under both kernels.
#[test]
fn every_instruction_set_path_gives_the_same_bits() {
    use sph3::cpu::simd::{self, Isa};
    let paths: Vec<Isa> = Isa::ALL.into_iter().filter(|i| i.available()).collect();
    if paths.len() < 2 {
        eprintln!("this CPU has only the portable path: nothing to compare it with");
        return;
    }
    let states = [
        soil_state(),
        layered_state(),
        bubble_state(),
        random_state(None, "cubic_spline"),
        random_state(None, "wendland_c2"),
    ];
    for (scene, base) in states {
        let step = |isa| {
            simd::set(isa);
            assert_eq!(simd::isa(), isa);
            let mut cpu = base.clone();
            cpu.state.buf.control.step = 40; // a step with the density filter
            for pass in sph3::schedule::step_passes(&scene) {
                cpu.run_pass(pass);
            }
            cpu
        };
        let reference = step(Isa::Portable);
        for &isa in &paths[1..] {
            let other = step(isa);
            for &buf in Buf::ALL {
                assert!(
                    reference.state.buf.bytes(buf) == other.state.buf.bytes(buf),
                    "{}: {} differs between the portable and the {} path",
                    scene.name,
                    buf.name(),
                    isa.name()
                );
            }
        }
    }
    simd::set(Isa::Avx512);
}
