//! Layer 3: validation against VALIDATION.md on both backends, plus conservation.
//! §1 dam break (Martin & Moyce 1952, on their own clock) and §2 hydrostatic tank.

mod common;

use sph3::observe::{Select, front, total_energy};
use sph3::reference::aligned_front;
use sph3::state::{Particle, WATER, is_wall};
use sph3::{BackendChoice, Scene, Simulation};

/// Total energy (kinetic + potential + Tait elastic) never grows between samples by more than
/// 0.1 % of m g `length`, m the moving mass.
fn assert_energy_never_grows(scene: &Scene, samples: &[(f64, Vec<Particle>)], length: f64) {
    let mass: f64 = samples[0]
        .1
        .iter()
        .filter(|p| !is_wall(p.phase()))
        .map(|p| p.mass as f64)
        .sum();
    let tol = 1e-3 * mass * 9.81 * length;
    let energies: Vec<f64> = samples
        .iter()
        .map(|(_, p)| total_energy(scene, p, &[]))
        .collect();
    for k in 1..energies.len() {
        assert!(
            energies[k] <= energies[k - 1] + tol,
            "energy grew at sample {k} (t = {}): {} -> {}",
            samples[k].0,
            energies[k - 1],
            energies[k]
        );
    }
}

/// Runs `scene` on a backend, sampling every `every` seconds up to `end`.
fn run(scene: &Scene, backend: BackendChoice, end: f64, every: f64) -> Vec<(f64, Vec<Particle>)> {
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    let mut out = vec![(0.0, sim.particles().unwrap())];
    let n = (end / every).round() as usize;
    for k in 1..=n {
        let t = k as f64 * every;
        sim.advance_to(t).unwrap();
        out.push((t, sim.particles().unwrap()));
    }
    out
}

// ---------------------------------------------------------------- dam break

const A: f64 = 0.05715;

/// The dam break at `across` particles across the column (a / dx).
fn dam_scene(across: f64) -> Scene {
    common::case_with("dam_break", |v| {
        v["particle_spacing"] = serde_json::json!(A / across);
    })
}

struct DamRun {
    /// (T, Z): the front on the simulated clock.
    fronts: Vec<(f64, f64)>,
    samples: Vec<(f64, Vec<Particle>)>,
}

/// Runs the dam break at a / dx = `across` to T = 3.4, the front every 2.5 ms.
fn dam_break(backend: BackendChoice, across: f64) -> (Scene, DamRun) {
    let scene = dam_scene(across);
    let t_scale = (A / (2.0 * 9.81)).sqrt();
    let samples = run(&scene, backend, 3.4 * t_scale, 0.0025);
    let fronts = samples
        .iter()
        .map(|(t, p)| (t / t_scale, front(&scene, p, Select::Phase(WATER)) / A))
        .collect();
    (scene, DamRun { fronts, samples })
}

fn check_dam_break(scene: &Scene, run: &DamRun) {
    // Mass: every particle kept, masses unchanged, none outside the domain.
    let m0: f64 = run.samples[0].1.iter().map(|p| p.mass as f64).sum();
    let d = &scene.domain;
    for (t, ps) in &run.samples {
        assert_eq!(ps.len(), scene.particles.len());
        let m: f64 = ps.iter().map(|p| p.mass as f64).sum();
        assert_eq!(m, m0, "mass changed at t = {t}");
        for p in ps.iter().filter(|p| !is_wall(p.phase())) {
            let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
            assert!(
                x > d.min[0] && x < d.max[0] && y > d.min[1] && y < d.max[1],
                "particle left the domain at t = {t}: {p:?}"
            );
        }
    }
    // Energy: kinetic + potential + elastic never grows (tolerance 0.1 % of m g a).
    assert_energy_never_grows(scene, &run.samples, A);
}

/// VALIDATION.md §1: on Martin & Moyce's clock (shifted to read T = 1.19 at Z = 1.44), Z within
/// RMS 3 % and max 5 % of their Table 2 from T = 1.43 to 3.33; the unshifted front behind
/// Ritter's line Z = 1 + 2T.
fn check_aligned(run: &DamRun, what: &str) {
    let a = aligned_front(&run.fronts).expect("the front reaches Z = 1.44 and the run T = 3.33");
    let errors: Vec<String> = (a.errors.iter())
        .map(|(t, e)| format!("{t}: {:+.1} %", 100.0 * e))
        .collect();
    eprintln!(
        "{what}: clock shifted by {:+.3}; aligned RMS {:.2} %, max {:.2} %; Z - (1 + 2T) <= {:.3}; {}",
        a.shift,
        100.0 * a.rms,
        100.0 * a.max,
        a.ritter_margin,
        errors.join(", ")
    );
    assert!(a.rms <= 0.03, "{what}: aligned RMS {:.2} %", 100.0 * a.rms);
    assert!(a.max <= 0.05, "{what}: aligned max {:.2} %", 100.0 * a.max);
    assert!(
        a.ritter_margin < 0.0,
        "{what}: the front passed Ritter's line"
    );
}

#[test]
fn dam_break_cpu_conserves_and_meets_martin_moyce_on_their_clock() {
    for across in [25.0, 40.0] {
        let (scene, run) = dam_break(BackendChoice::Cpu, across);
        check_dam_break(&scene, &run);
        check_aligned(&run, &format!("CPU, a/dx = {across}"));
    }
}

/// The GPU: the first 0.05 s at a/dx = 40 against the CPU path's particles, within 1e-3 of
/// rho g a, dx and sqrt(g a); with SPH_GPU_FULL=1 the whole validation too, its fronts within
/// 2 % of the CPU path's.
#[test]
fn dam_break_gpu_conserves_meets_martin_moyce_and_agrees_with_cpu() {
    let scene = dam_scene(40.0);
    common::assert_gpu_window(
        &scene,
        0.05,
        "dam break",
        1000.0 * 9.81 * A,
        (9.81 * A).sqrt(),
    );
    if !common::gpu_full() {
        return;
    }
    for across in [25.0, 40.0] {
        let (scene, gpu) = dam_break(BackendChoice::Gpu, across);
        check_dam_break(&scene, &gpu);
        check_aligned(&gpu, &format!("GPU, a/dx = {across}"));
        let (_, cpu) = dam_break(BackendChoice::Cpu, across);
        for (g, c) in gpu.fronts.iter().zip(&cpu.fronts) {
            assert!(
                ((g.1 - c.1) / c.1).abs() <= 0.02,
                "a/dx = {across}: GPU front {} vs CPU front {} at T = {}",
                g.1,
                c.1,
                g.0
            );
        }
    }
}

// ---------------------------------------------------------------- hydrostatic tank

const H: f64 = 0.1;

struct TankRun {
    samples: Vec<(f64, Vec<Particle>)>,
}

fn tank(backend: BackendChoice) -> (Scene, TankRun) {
    let scene = common::case_with("hydrostatic", |_| {});
    let end = 20.0 / (9.81 / H).sqrt();
    let samples = run(&scene, backend, end, end / 20.0);
    (scene, TankRun { samples })
}

/// Largest particle pressure error against rho0 g (H - y), as a fraction of rho0 g H.
fn max_pressure_error(ps: &[Particle]) -> f64 {
    ps.iter()
        .filter(|p| !is_wall(p.phase()))
        .map(|p| ((p.p as f64 - 1000.0 * 9.81 * (H - p.pos[1] as f64)) / (1000.0 * 9.81 * H)).abs())
        .fold(0.0, f64::max)
}

fn check_tank(scene: &Scene, run: &TankRun) {
    let rho_g_h = 1000.0 * 9.81 * H;
    let last = &run.samples.last().unwrap().1;
    let h2 = 2.0 * scene.h;
    // Particle pressures against rho0 g (H - y), in the bulk and within 2h of walls or surface.
    let (mut bulk, mut bulk_n) = (0.0f64, 0usize);
    for p in last.iter().filter(|p| !is_wall(p.phase())) {
        let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
        let err = ((p.p as f64 - 1000.0 * 9.81 * (H - y)) / rho_g_h).abs();
        if x > h2 && x < 2.0 * H - h2 && y > h2 && y < H - h2 {
            bulk += err * err;
            bulk_n += 1;
        }
    }
    // Bulk: RMS over particles 2h clear of walls and surface; anywhere: the largest error.
    let bulk = (bulk / bulk_n as f64).sqrt();
    eprintln!(
        "tank pressure error: bulk RMS {:.2} %, max {:.2} % of rho0 g H",
        100.0 * bulk,
        100.0 * max_pressure_error(last)
    );
    assert!(
        bulk <= 0.01,
        "bulk pressure error {:.2} % of rho0 g H",
        100.0 * bulk
    );
    // Near walls and surface (here: every particle) within 3 %; at rest at the end.
    let e = max_pressure_error(last);
    assert!(e <= 0.03, "pressure error {:.2} % of rho0 g H", 100.0 * e);
    let v = max_speed(last);
    let v_ref = (9.81 * H).sqrt();
    eprintln!("tank max speed at the end: {:.2e} sqrt(gH)", v / v_ref);
    assert!(v <= 1e-3 * v_ref, "max speed {:.2e} sqrt(gH)", v / v_ref);
    // Kinetic energy decays from its peak; total energy never grows (0.1 % of m g H).
    let ke: Vec<f64> = run.samples.iter().map(|(_, p)| kinetic(p)).collect();
    let peak = ke.iter().copied().fold(0.0, f64::max);
    assert!(*ke.last().unwrap() < peak, "kinetic energy {ke:?}");
    assert_energy_never_grows(scene, &run.samples, H);
    // No particle leaves the tank; the free surface stays within half a spacing.
    let top0 = run.samples[0]
        .1
        .iter()
        .filter(|p| !is_wall(p.phase()))
        .map(|p| p.pos[1])
        .fold(0.0, f32::max);
    for (t, ps) in &run.samples {
        for p in ps.iter().filter(|p| !is_wall(p.phase())) {
            assert!(
                p.pos[0] > 0.0 && p.pos[0] < 2.0 * H as f32 && p.pos[1] > 0.0,
                "particle left the tank at t = {t}: {p:?}"
            );
        }
        let top = ps
            .iter()
            .filter(|p| !is_wall(p.phase()))
            .map(|p| p.pos[1])
            .fold(0.0, f32::max);
        assert!(
            ((top - top0) as f64).abs() < 0.5 * scene.dx,
            "free surface moved {} m at t = {t}",
            top - top0
        );
    }
}

fn kinetic(ps: &[Particle]) -> f64 {
    ps.iter()
        .filter(|p| !is_wall(p.phase()))
        .map(|p| 0.5 * p.mass as f64 * ((p.vel[0] as f64).powi(2) + (p.vel[1] as f64).powi(2)))
        .sum()
}

fn max_speed(ps: &[Particle]) -> f64 {
    ps.iter()
        .filter(|p| !is_wall(p.phase()))
        .map(|p| (p.vel[0] as f64).hypot(p.vel[1] as f64))
        .fold(0.0, f64::max)
}

#[test]
fn hydrostatic_tank_holds_on_cpu() {
    let (scene, run) = tank(BackendChoice::Cpu);
    check_tank(&scene, &run);
}

/// The GPU: the tank's first 0.1 s against the CPU path's particles, within 1e-3 of rho g H,
/// dx and sqrt(g H); with SPH_GPU_FULL=1 the whole validation too.
#[test]
fn hydrostatic_tank_holds_on_gpu() {
    let scene = common::case_with("hydrostatic", |_| {});
    common::assert_gpu_window(&scene, 0.1, "tank", 1000.0 * 9.81 * H, (9.81 * H).sqrt());
    if common::gpu_full() {
        let (scene, run) = tank(BackendChoice::Gpu);
        check_tank(&scene, &run);
    }
}
