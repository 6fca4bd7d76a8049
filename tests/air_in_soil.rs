//! Air as a pore fluid: air through dry sand against Darcy's law with the air's own viscosity,
//! and unsaturated ground (dry sand over a water table) at rest against its effective stress.

mod common;

use sph3::Simulation;
use sph3::case::Quantity;
use sph3::observe::{Select, observed, probe};
use sph3::state::{AIR, Particle, SOIL};

const G: f64 = 9.81;

/// Mean of `value(x)` over ten stations across a column `width` wide.
fn across(width: f64, value: impl Fn(f64) -> f64) -> f64 {
    let xs: Vec<f64> = (0..10).map(|k| (k as f64 + 0.5) * width / 10.0).collect();
    xs.iter().map(|&x| value(x)).sum::<f64>() / xs.len() as f64
}

/// Least-squares slope of `ys` against `xs`.
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let n = xs.len() as f64;
    let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
    let sxy: f64 = xs.iter().zip(ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    sxy / xs.iter().map(|x| (x - mx) * (x - mx)).sum::<f64>()
}

/// Heights from `lo` to `hi` in steps of `step`.
fn heights(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round() as usize;
    (0..=n).map(|k| lo + k as f64 * step).collect()
}

/// The largest speed among the particles of `phase`, m/s.
fn top_speed(ps: &[Particle], phase: u32) -> f64 {
    (ps.iter().filter(|p| p.phase() == phase))
        .map(|p| (p.vel[0] as f64).hypot(p.vel[1] as f64))
        .fold(0.0, f64::max)
}

/// Air driven up through dry Toyoura sand (`cases/air_through_sand.json`) at t = 0.5 s (the
/// pressure diffuses through the column in about 0.1 s): the air's flux within 2 % of Darcy's
/// law with the air's viscosity and the sand's intrinsic permeability, q_a = K (-dp/dy -
/// rho_a g) / mu_a, the pressure gradient fitted across the sand clear of the held air and the
/// surface by 2h (read with water's conductivity, Eq. (7) would give 56 times less). The sand
/// carries about 0.96 of the 100 Pa held (the rest is lost where the held air meets the free,
/// as the water's inlet loses its 5 %), printed beside the nominal K dp / (mu_a L). The pores
/// stay full of air (gas saturation 1) and the sand at rest.
#[test]
fn air_flows_through_dry_sand_by_darcys_law() {
    let scene = common::case_with("air_through_sand", |_| {});
    let (width, inlet, surface) = (0.1, 0.02, 0.15);
    let air = scene.first_of(AIR).unwrap();
    let (rho_a, mu_a) = (air.rho0, air.viscosity);
    let reference = scene
        .drag_reference()
        .expect("the sand exchanges drag with its air");
    let sand = scene.first_of(SOIL).unwrap();
    let k = sand.soil.and_then(|s| s.seepage).unwrap().conductivity;
    let permeability = reference.permeability(k);
    let held = scene.heads[0].schedule[0][1];
    let nominal = permeability * (held - rho_a * G * surface) / (mu_a * (surface - inlet));
    // The speed scale of the pressure wave the held air sets going: dp / (rho_a c_a).
    let wave = held / (rho_a * air.c0);
    common::assert_gpu_window(&scene, 0.01, "air through sand", held, wave);
    let clear = 2.0 * scene.h;
    for backend in common::validation_backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.5)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let state = sim.snapshot().unwrap();
        let (ps, t) = (&state.particles, sim.time());
        let ys = heights(inlet + clear, surface - clear, 0.5 * scene.dx);
        let pressures: Vec<f64> = (ys.iter())
            .map(|&y| {
                across(width, |x| {
                    probe(&scene, ps, Select::Phase(AIR), Quantity::Pressure, [x, y])
                })
            })
            .collect();
        let dpdy = slope(&ys, &pressures);
        let darcy = permeability * (-dpdy - rho_a * G) / mu_a;
        let q = observed(&scene, &state, t, "flux").unwrap();
        let saturation = observed(&scene, &state, t, "gas_saturation").unwrap();
        let sand_speed = top_speed(ps, SOIL);
        eprintln!(
            "{backend:?}: dp/dy = {dpdy:.1} Pa/m ({:.3} of the held {held} Pa over the sand); q_a \
             = {q:.4e} m/s against K (-dp/dy - rho_a g) / mu_a = {darcy:.4e} ({:+.2} %) and the \
             nominal K dp / (mu_a L) = {nominal:.4e} ({:+.2} %); gas saturation {saturation:.4}; \
             sand at most {sand_speed:.2e} m/s",
            -dpdy * (surface - inlet) / (held - rho_a * G * surface),
            100.0 * (q / darcy - 1.0),
            100.0 * (q / nominal - 1.0),
        );
        assert!(
            (q / darcy - 1.0).abs() <= 0.02,
            "{backend:?}: air flux {q:e} against Darcy's {darcy:e}"
        );
        assert!(
            (saturation - 1.0).abs() <= 0.01,
            "{backend:?}: gas saturation {saturation}"
        );
        assert!(
            sand_speed < 0.1 * q,
            "{backend:?}: the sand moves at {sand_speed:e} m/s"
        );
    }
}
