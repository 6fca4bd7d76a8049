//! Air beside water (VALIDATION.md section 5): the Laplace pressure jump of a bubble at rest,
//! Hysing et al.'s rising bubble (test case 1) at 20 particles per diameter, the same bubble at
//! a density ratio of 1000, and real air bubbles in water (`cases/bubbles_in_water.json`), on
//! both backends.

mod common;

use sph3::observe::{caught_particles, observed};
use sph3::reference::{HYSING_TC1_MAX_RISE, hysing_tc1};
use sph3::snapshot::Snapshot;
use sph3::state::{AIR, HEALTHY, WATER};
use sph3::{BackendChoice, Scene, Simulation};

/// The rising bubble's liquid and bubble at rest without gravity in a closed unit tank: the
/// bubble of radius 0.25 at its centre, pressure probes inside it and in the liquid. Without
/// particle shifting: this checks the surface force, and a lattice at rest gains nothing from
/// shifting (which would first rearrange it: with the case's 2 the jump is 91.03 Pa, -7.12 %,
/// and the spurious currents 1.24e-2).
fn resting_bubble() -> Scene {
    common::case_with("rising_bubble", |v| {
        for m in ["liquid", "bubble"] {
            v["materials"][m]["shifting"] = serde_json::json!(0.0);
        }
        v["gravity"] = serde_json::json!([0.0, 0.0]);
        v["domain"] = serde_json::json!({ "min": [-0.06, -0.06], "max": [1.06, 1.06] });
        v["bodies"] = serde_json::json!([
            { "material": "bubble", "circle": { "center": [0.5, 0.5], "radius": 0.25 } },
            { "material": "liquid", "rectangle": { "min": [0.0, 0.0], "max": [1.0, 1.0] } }
        ]);
        v["walls"] = serde_json::json!([
            { "tank": { "min": [0.0, 0.0], "max": [1.0, 1.0] }, "open_top": false }
        ]);
        v["observers"] = serde_json::json!([
            { "kind": "probe", "quantity": "p", "material": "bubble", "point": [0.5, 0.5] },
            { "kind": "probe", "quantity": "p", "material": "liquid", "point": [0.5, 0.85] },
            { "kind": "probe", "quantity": "p", "material": "liquid", "point": [0.85, 0.5] },
            { "name": "max_speed", "kind": "max_speed" }
        ]);
    })
}

/// The count and total mass of each fluid's particles.
fn phase_masses(particles: &[sph3::state::Particle]) -> [(usize, f64); 2] {
    [WATER, AIR].map(|phase| {
        let of: Vec<_> = particles.iter().filter(|p| p.phase() == phase).collect();
        (of.len(), of.iter().map(|p| p.mass as f64).sum())
    })
}

/// A bubble of radius R = 0.25 at rest (sigma 24.5, R / dx = 20, liquid and bubble of the
/// rising-bubble case, no gravity), held from 0.5 to 1.0 on the CPU path: the pressure inside
/// less the liquid's, averaged over the hold, within 5 % of Laplace's sigma / R = 98; the
/// spurious currents below 5e-3 (2e-3 of the capillary speed sigma / mu_liquid); each fluid's
/// particles and mass exactly as they started. The GPU runs the first 0.02 s (lavapipe runs
/// it 5 to 20 times slower than the CPU path) and its probes agree with the CPU path's within
/// 0.1 % of the jump.
#[test]
fn a_bubble_at_rest_holds_the_laplace_jump() {
    let scene = resting_bubble();
    let jump = |sim: &Simulation, state: &Snapshot| {
        let p = |name: &str| observed(&scene, state, sim.time(), name).unwrap();
        p("p:bubble@0.5,0.5") - 0.5 * (p("p:liquid@0.5,0.85") + p("p:liquid@0.85,0.5"))
    };
    let start = phase_masses(&scene.particles);
    let mut early = None;
    for backend in common::backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.02).unwrap();
        let state = sim.snapshot().unwrap();
        let first = jump(&sim, &state);
        let Some(cpu_first) = early else {
            early = Some(first);
            let (mut sum, mut n, mut fastest) = (0.0, 0, 0.0f64);
            for k in 50..=100 {
                sim.advance_to(0.01 * k as f64).unwrap();
                let state = sim.snapshot().unwrap();
                sum += jump(&sim, &state);
                n += 1;
                fastest = fastest.max(observed(&scene, &state, sim.time(), "max_speed").unwrap());
            }
            let state = sim.snapshot().unwrap();
            assert_eq!(sim.health().unwrap().bad, HEALTHY);
            assert_eq!(phase_masses(&state.particles), start);
            let (mean, laplace) = (sum / n as f64, 24.5 / 0.25);
            eprintln!(
                "{backend:?}: pressure jump {mean:.2} Pa against sigma / R = {laplace} Pa \
                 ({:+.2} %), spurious currents at most {fastest:.2e}",
                100.0 * (mean / laplace - 1.0)
            );
            assert!((mean / laplace - 1.0).abs() < 0.05, "jump {mean}");
            assert!(fastest < 5e-3, "spurious currents {fastest}");
            continue;
        };
        eprintln!("{backend:?}: jump at 0.02 s {first:.3} Pa, CPU path {cpu_first:.3} Pa");
        assert!(
            (first - cpu_first).abs() < 1e-3 * 98.0,
            "{first} vs {cpu_first}"
        );
    }
}

/// Hysing's test case 1 at 20 particles per diameter (`dx` = 0.025), its walls 2h = 0.1 thick
/// (the case's 0.05 are 2h at its own spacing), then `edit`.
fn test_case_1_at_20_per_diameter(edit: impl FnOnce(&mut serde_json::Value)) -> Scene {
    common::case_with("rising_bubble", |v| {
        v["particle_spacing"] = serde_json::json!(0.025);
        v["domain"] = serde_json::json!({ "min": [-0.11, -0.11], "max": [1.11, 2.11] });
        v["walls"] = serde_json::json!([
            { "rectangle": { "min": [-0.1, -0.1], "max": [1.1, 0.0] }, "slip": "no_slip" },
            { "rectangle": { "min": [-0.1, 2.0], "max": [1.1, 2.1] }, "slip": "no_slip" },
            { "rectangle": { "min": [-0.1, 0.0], "max": [0.0, 2.0] }, "slip": "free" },
            { "rectangle": { "min": [1.0, 0.0], "max": [1.1, 2.0] }, "slip": "free" }
        ]);
        edit(v);
    })
}

/// Runs `scene` on the CPU path to `end`, reading (t, centroid, rise velocity, circularity)
/// every 0.01 and checking its health at each; returns the rows and the last state.
fn bubble_record(scene: &Scene, end: f64) -> (Vec<[f64; 4]>, Snapshot) {
    let mut sim = Simulation::new(scene.clone(), BackendChoice::Cpu).unwrap();
    let mut rows = Vec::new();
    let mut k = 0;
    loop {
        let t = (0.01 * k as f64).min(end);
        sim.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert_eq!(sim.health().unwrap().bad, HEALTHY, "t = {t}");
        let state = sim.snapshot().unwrap();
        let o = ["centroid_y", "rise_velocity", "circularity"]
            .map(|name| observed(scene, &state, sim.time(), name).unwrap());
        rows.push([sim.time(), o[0], o[1], o[2]]);
        if t >= end {
            return (rows, state);
        }
        k += 1;
    }
}

/// Hysing et al.'s test case 1 (`cases/rising_bubble.json` at 20 particles per diameter; the
/// case's own 40 and finer run in `benches/bubbles.rs`) to t = 3 on the CPU path, healthy throughout: the centroid at t = 3 within 2 % of 1.0813, the
/// largest rise velocity within 5 % of 0.2417 and reached within 0.05 of t = 0.921; each
/// fluid's particles and mass exact; no particle of one fluid caught in the other; the smallest
/// circularity within 3 % of 0.9013. The GPU runs 0.04 s, and its bubble's centroid,
/// rise velocity and circularity agree with the CPU path's (within 1e-5, 1 % and 1e-3).
#[test]
fn hysing_test_case_1_at_20_particles_per_diameter() {
    let scene = test_case_1_at_20_per_diameter(|_| {});
    let (rows, last) = bubble_record(&scene, 3.0);
    let c = hysing_tc1(&rows).unwrap();
    eprintln!(
        "CPU: centroid {:.4} at t = {:.2} ({:+.2} %), rise velocity at most {:.4} at t = {:.3} \
         ({:+.2} %), circularity at least {:.4} at t = {:.3} ({:+.2} %)",
        c.centroid_end.1,
        c.centroid_end.0,
        100.0 * c.centroid_error,
        c.max_rise.1,
        c.max_rise.0,
        100.0 * c.max_rise_error,
        c.min_circularity.1,
        c.min_circularity.0,
        100.0 * c.min_circularity_error
    );
    assert!((c.centroid_end.0 - 3.0).abs() < 1e-9);
    assert!(c.centroid_error.abs() < 0.02, "{c:?}");
    assert!(c.max_rise_error.abs() < 0.05, "{c:?}");
    assert!(
        (c.max_rise.0 - HYSING_TC1_MAX_RISE.0).abs() <= 0.05,
        "{c:?}"
    );
    assert!(c.min_circularity_error.abs() < 0.03, "{c:?}");
    assert_eq!(
        phase_masses(&last.particles),
        phase_masses(&scene.particles)
    );
    assert_eq!(caught_particles(&scene, &last.particles), 0);

    let mut early: Option<[f64; 3]> = None;
    for backend in common::backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.04).unwrap();
        let state = sim.snapshot().unwrap();
        assert_eq!(sim.health().unwrap().bad, HEALTHY, "{backend:?}");
        assert_eq!(
            phase_masses(&state.particles),
            phase_masses(&scene.particles)
        );
        assert_eq!(caught_particles(&scene, &state.particles), 0, "{backend:?}");
        let o = ["centroid_y", "rise_velocity", "circularity"]
            .map(|name| observed(&scene, &state, sim.time(), name).unwrap());
        eprintln!("{backend:?} at 0.04 s: centroid, rise velocity, circularity {o:?}");
        match early {
            None => early = Some(o),
            Some(cpu) => {
                assert!((o[0] - cpu[0]).abs() < 1e-5, "{o:?} vs {cpu:?}");
                assert!((o[1] / cpu[1] - 1.0).abs() < 0.01, "{o:?} vs {cpu:?}");
                assert!((o[2] - cpu[2]).abs() < 1e-3, "{o:?} vs {cpu:?}");
            }
        }
    }
}

/// Runs `scene` to `end` on the CPU path, checking its health and that no particle of one fluid
/// is caught in the other every `check` of simulated time, and returns the last state; the GPU
/// runs to `gpu_end`, and its particles' mean pressure and speed of each fluid agree with the
/// CPU path's there (within 1e-4 and 1 %).
fn stable_to(scene: &Scene, end: f64, check: f64, gpu_end: f64) -> Snapshot {
    let mut cpu = Simulation::new(scene.clone(), BackendChoice::Cpu).unwrap();
    let means = |state: &Snapshot| {
        [WATER, AIR].map(|phase| {
            let of: Vec<_> = (state.particles.iter())
                .filter(|p| p.phase() == phase)
                .collect();
            let n = of.len() as f64;
            let p = of.iter().map(|p| p.p as f64).sum::<f64>() / n;
            let v = (of.iter())
                .map(|p| (p.vel[0] as f64).hypot(p.vel[1] as f64))
                .sum::<f64>()
                / n;
            [p, v]
        })
    };
    cpu.advance_to(gpu_end).unwrap();
    let mut last = cpu.snapshot().unwrap();
    let at_gpu_end = means(&last);
    if let Some(adapter) = common::gpu().map(|_| BackendChoice::Gpu) {
        let mut gpu = Simulation::new(scene.clone(), adapter).unwrap();
        gpu.advance_to(gpu_end).unwrap();
        assert_eq!(gpu.health().unwrap().bad, HEALTHY);
        let g = means(&gpu.snapshot().unwrap());
        eprintln!(
            "{}: GPU {g:?}, CPU path {at_gpu_end:?} at t = {gpu_end}",
            scene.name
        );
        for (g, c) in g.iter().zip(&at_gpu_end) {
            assert!((g[0] / c[0] - 1.0).abs() < 1e-4, "{g:?} vs {c:?}");
            assert!((g[1] / c[1] - 1.0).abs() < 0.01, "{g:?} vs {c:?}");
        }
    }
    let mut t = gpu_end;
    while t < end {
        t = (t + check).min(end);
        cpu.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        let health = cpu.health().unwrap();
        assert_eq!(health.bad, HEALTHY, "t = {t}");
        assert!(health.energy.is_finite(), "t = {t}");
        last = cpu.snapshot().unwrap();
        assert_eq!(caught_particles(scene, &last.particles), 0, "t = {t}");
    }
    last
}

/// Hysing's bubble at a density ratio of 1000 (bubble 1 kg/m^3 with artificial viscosity 0.1
/// and the interface repulsion 0.02, as real air takes them in `cases/bubbles_in_water.json`,
/// the rest of test case 1, its shifting included; the bubble's sound speed 316, for the
/// liquid's stiffness) at 20 particles per diameter, to t = 0.75 on the CPU path, healthy at
/// every 0.05: each fluid's particles and mass exact, no particle of one fluid caught in the
/// other, the bubble risen. The GPU runs 0.02 s against the CPU path. (With shifting and no
/// repulsion 2 particles are caught at t = 0.75; with neither, none.)
#[test]
fn the_bubble_holds_at_a_density_ratio_of_1000() {
    let scene = test_case_1_at_20_per_diameter(|v| {
        v["materials"]["bubble"]["density"] = serde_json::json!(1.0);
        v["materials"]["bubble"]["viscosity_alpha"] = serde_json::json!(0.1);
        v["interface_repulsion"] = serde_json::json!(0.02);
    });
    let last = stable_to(&scene, 0.75, 0.05, 0.02);
    assert_eq!(
        phase_masses(&last.particles),
        phase_masses(&scene.particles)
    );
    let rise = observed(&scene, &last, 0.75, "centroid_y").unwrap() - 0.5;
    eprintln!("density ratio 1000: the bubble rose {rise:.4} by t = 0.75");
    assert!(rise > 0.05, "rose {rise}");
}

/// The paper's Fig. 15 (`cases/bubbles_in_water.json`: real air in water, density ratio 833,
/// 20 particles per bubble diameter) for its first 1 ms on the CPU path (2,000 steps; the
/// whole 20 ms is a bench, `cargo bench --bench bubbles -- fig15`), healthy at every 0.1 ms:
/// each fluid's particles and mass exact, no particle of one fluid caught in the other. The
/// GPU runs 0.1 ms against the CPU path.
#[test]
fn real_air_bubbles_start_to_rise_stably() {
    let scene = common::case_with("bubbles_in_water", |_| {});
    let last = stable_to(&scene, 1e-3, 1e-4, 1e-4);
    assert_eq!(
        phase_masses(&last.particles),
        phase_masses(&scene.particles)
    );
    let rise = observed(&scene, &last, 1e-3, "rise_velocity").unwrap();
    eprintln!("bubbles in water: rising at {rise:.4} m/s at 1 ms");
    assert!(rise > 0.0, "rise velocity {rise}");
}

/// The paper's Fig. 15 at 10 particles per bubble diameter to its end, 20 ms, on the CPU path
/// (about 20,000 steps), every 2 ms healthy and no particle of one fluid caught in the other;
/// each fluid's mass exact at the end, the bubbles rising. The coarser lattice takes an
/// interface repulsion of 0.02: with the case's 0.01 (enough at its 20 per diameter) one
/// particle is caught at 20 ms, without any 3, 9 and 10 at 12, 16 and 20 ms. The GPU runs
/// 0.1 ms against the CPU path.
#[test]
fn real_air_bubbles_rise_unmixed_to_the_end_at_10_per_diameter() {
    let scene = common::case_with("bubbles_in_water", |v| {
        v["particle_spacing"] = serde_json::json!(0.0004);
        // Walls 2h = 1.6 mm thick at this spacing.
        v["domain"] = serde_json::json!({ "min": [-0.0024, -0.0024], "max": [0.0144, 0.0264] });
        v["interface_repulsion"] = serde_json::json!(0.02);
    });
    let last = stable_to(&scene, 0.02, 0.002, 1e-4);
    assert_eq!(
        phase_masses(&last.particles),
        phase_masses(&scene.particles)
    );
    let rise = observed(&scene, &last, 0.02, "rise_velocity").unwrap();
    eprintln!("bubbles in water at 10 per diameter: rising at {rise:.4} m/s at 20 ms");
    assert!(rise > 0.05, "rise velocity {rise}");
}

/// `caught_particles` counts a lone air particle in the water and a water particle in the
/// bubble, and nothing in the start state of the rising bubble.
#[test]
fn caught_particles_are_counted() {
    let scene = common::case_with("rising_bubble", |v| {
        v["particle_spacing"] = serde_json::json!(0.025);
    });
    let mut ps = scene.particles.clone();
    assert_eq!(caught_particles(&scene, &ps), 0);
    let nearest = |ps: &[sph3::state::Particle], at: [f32; 2]| {
        let d = |p: &sph3::state::Particle| (p.pos[0] - at[0]).hypot(p.pos[1] - at[1]);
        (0..ps.len())
            .filter(|&k| ps[k].phase() == WATER || ps[k].phase() == AIR)
            .min_by(|&a, &b| d(&ps[a]).total_cmp(&d(&ps[b])))
            .unwrap()
    };
    let (lone, inside) = (nearest(&ps, [0.5, 1.5]), nearest(&ps, [0.5, 0.5]));
    assert_eq!((ps[lone].phase(), ps[inside].phase()), (WATER, AIR));
    let tag = |phase| scene.first_of(phase).expect("both fluids").tag();
    ps[lone].tag = tag(AIR);
    assert_eq!(caught_particles(&scene, &ps), 1);
    ps[inside].tag = tag(WATER);
    assert_eq!(caught_particles(&scene, &ps), 2);
}
