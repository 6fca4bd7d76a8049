//! Particle shifting (`shift`): a Taylor-Green cell keeps its exact viscous decay with it and
//! loses energy too fast without it; a lattice at rest, walls and free surface included, does
//! not shift (but where the surface meets a wall); a disordered lattice shifts back toward
//! order. CPU path; the registry's twin test
//! compares the GPU's `shift` with it on the water-air state.

mod common;

use sph3::cpu::CpuBackend;
use sph3::schedule::pass;
use sph3::state::{HEALTHY, Particle, WATER, is_wall};
use sph3::{BackendChoice, Simulation};

fn kinetic_energy(ps: &[Particle]) -> f64 {
    (ps.iter().filter(|p| p.phase() == WATER))
        .map(|p| 0.5 * p.mass as f64 * (p.vel[0] as f64).hypot(p.vel[1] as f64).powi(2))
        .sum()
}

/// ln(E / E0) of a Taylor-Green cell (U = 0.1, nu = 0.02, Re = 5) over the exact ln(E / E0) =
/// -4 pi^2 nu t at each of `times`: 1 for the exact decay, above 1 for a decay too fast.
fn decay_ratios(dx: f64, shifting: f64, times: &[f64]) -> Vec<f64> {
    let nu = 0.02;
    let scene = common::taylor_green(dx, 1000.0 * nu, 0.1, shifting);
    let mut sim = Simulation::new(scene, BackendChoice::Cpu).unwrap();
    let start = kinetic_energy(&sim.particles().unwrap());
    times
        .iter()
        .map(|&t| {
            sim.advance_to(t).unwrap();
            assert_eq!(sim.health().unwrap().bad, HEALTHY);
            let e = kinetic_energy(&sim.particles().unwrap()) / start;
            e.ln() / (-4.0 * std::f64::consts::PI.powi(2) * nu * t)
        })
        .collect()
}

/// The Taylor-Green cell between free-slip walls decays too fast without shifting, by a factor
/// that grows in time (its stagnation points stretch the lattice, and the disorder's error does
/// not fall with the spacing at a fixed h / dx): measured 1.28 over the first second and 1.62
/// over two, at 40 and at 80 across alike. With shifting (A = 2) the decay at 1 s and 2 s is
/// within 4 % of the exact one at both spacings.
#[test]
fn shifting_keeps_a_taylor_green_cell_at_its_exact_decay() {
    let times = [1.0, 2.0];
    let plain = decay_ratios(0.025, 0.0, &times);
    eprintln!("40 across, no shifting: decay / exact {plain:.3?} at t = {times:?}");
    assert!(plain[0] > 1.2 && plain[1] > 1.5, "{plain:?}");
    for dx in [0.025, 0.0125] {
        let shifted = decay_ratios(dx, 2.0, &times);
        eprintln!(
            "{} across, shifting 2: decay / exact {shifted:.3?} at t = {times:?}",
            1.0 / dx
        );
        for r in shifted {
            assert!((r - 1.0).abs() < 0.04, "{} across: {r}", 1.0 / dx);
        }
    }
}

/// The hydrostatic tank's particles (shifting 2), hashed, its walls' state set, and the
/// `shift` pass run once with a step of 1e-4 s, from carries set to zero.
fn shifted_tank(edit: impl Fn(&mut [Particle], f32)) -> (sph3::Scene, CpuBackend) {
    let scene = common::case_with("hydrostatic", |v| {
        v["materials"]["water"]["shifting"] = serde_json::json!(2.0);
    });
    let mut cpu = CpuBackend::new(&scene);
    edit(&mut cpu.state.buf.particles, scene.dx as f32);
    common::hash_then(&mut cpu, 1e-4, &["wall_state"]);
    for c in cpu.state.buf.carry.iter_mut() {
        *c = Default::default();
    }
    cpu.run_pass(pass("shift"));
    (scene, cpu)
}

/// On the lattice of a tank at rest (one step of 1e-4 s) no particle shifts: not in the bulk,
/// whose hydrostatic compression the concentration does not see (it counts particles at the
/// rest volume dx^2), not along the floor, and not within the support of the free surface,
/// where the missing neighbours would push particles out (0.02 dx a step without the check).
/// Where the surface meets a side wall, the wall above the water fills part of the support and
/// the check lets the corner particles through (0.015 dx a step): shifting is for flows without
/// a free surface.
#[test]
fn a_lattice_at_rest_does_not_shift() {
    let (scene, cpu) = shifted_tank(|_, _| {});
    let b = &cpu.state.buf;
    let dx = scene.dx as f32;
    let (width, reach) = (0.2f32, 2.0 * scene.h as f32);
    let largest = |beside_walls: bool| {
        (b.particles.iter().zip(&b.carry))
            .filter(|(p, _)| p.phase() == WATER)
            .filter(|(p, _)| (p.pos[0].min(width - p.pos[0]) < reach) == beside_walls)
            .map(|(_, c)| c.pos[0].hypot(c.pos[1]) / dx)
            .fold(0.0f32, f32::max)
    };
    let (inner, beside) = (largest(false), largest(true));
    eprintln!(
        "largest shift on the lattice at rest: {inner:.2e} dx, {beside:.2e} dx within 2h of the \
         side walls"
    );
    assert!(inner < 1e-5, "{inner:e} dx");
    assert!(beside < 0.02, "{beside:e} dx");
}

/// A lattice disordered by a random displacement of up to 0.1 dx shifts back toward order:
/// each particle's shift is the opposite of its own displacement to first order, so summed over
/// the bulk the shifts correlate negatively with the displacements.
#[test]
fn a_disordered_lattice_shifts_toward_order() {
    let lcg = std::cell::RefCell::new(common::Lcg(7));
    let displaced = std::cell::RefCell::new(Vec::new());
    let (_, cpu) = shifted_tank(|ps, dx| {
        for p in ps.iter_mut() {
            let d = if is_wall(p.phase()) {
                [0.0; 2]
            } else {
                let mut rng = lcg.borrow_mut();
                [0.1 * dx * rng.next(), 0.1 * dx * rng.next()]
            };
            p.pos = [p.pos[0] + d[0], p.pos[1] + d[1]];
            displaced.borrow_mut().push(d);
        }
    });
    let b = &cpu.state.buf;
    let displaced = displaced.into_inner();
    let (mut dot, mut shifts, mut displacements) = (0.0f64, 0.0f64, 0.0f64);
    for ((p, c), d) in b.particles.iter().zip(&b.carry).zip(&displaced) {
        if p.phase() != WATER {
            continue;
        }
        let s = [c.pos[0] as f64, c.pos[1] as f64];
        let d = [d[0] as f64, d[1] as f64];
        dot += s[0] * d[0] + s[1] * d[1];
        shifts += s[0] * s[0] + s[1] * s[1];
        displacements += d[0] * d[0] + d[1] * d[1];
    }
    let correlation = dot / (shifts * displacements).sqrt();
    eprintln!("correlation of shifts with displacements: {correlation:.3}");
    assert!(correlation < -0.5, "{correlation}");
}
