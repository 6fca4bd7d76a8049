//! Air as a pore fluid: air through dry sand against Darcy's law with the air's own viscosity,
//! and unsaturated ground (dry sand over a water table) at rest against its effective stress.

mod common;

use sph3::case::Quantity;
use sph3::kernel::layer_volume;
use sph3::observe::{Select, observed, probe};
use sph3::state::{AIR, Particle, Pore, SOIL, Soil, WATER};
use sph3::{BackendChoice, Scene, Simulation, Snapshot};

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

/// `scene` run to `t` on `backend`: its state and the time it reached.
fn run_to(scene: &Scene, backend: BackendChoice, t: f64) -> (Snapshot, f64) {
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    sim.advance_to(t)
        .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
    (sim.snapshot().unwrap(), sim.time())
}

/// The snapshot of a scene's start.
fn start(scene: &Scene) -> Snapshot {
    Snapshot {
        particles: scene.particles.clone(),
        records: scene.records.clone(),
    }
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
/// surface by 2h (Eq. (7) read with water's k and the air's density, rho_a g / k, would make
/// the drag 15 times too weak). The sand carries about 0.97 of the 100 Pa held (the rest is
/// lost where the held air meets the free, as the water's inlet loses its 5 %), printed beside
/// the nominal K dp / (mu_a L). The pores stay full of air (gas saturation 1) and the sand at
/// rest.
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
        let (state, t) = run_to(&scene, backend, 0.5);
        let ps = &state.particles;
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

/// Dry sand over saturated sand, the water table 0.08 m below the surface
/// (`cases/unsaturated_ground.json`), at t = 0.3 s: sigma'_yy against gamma_d z above the table
/// and gamma_d z_w + gamma' (z - z_w) below, every particle 4h clear of the walls and the floor
/// (2h of the surface) within 2 % of the stress at the floor and each row's mean within 2 % of
/// its own; the pore water at rest (below 1e-4 m/s) under its hydrostatic pressure, the sand
/// still. Nearer the no-slip walls the dry sand hangs on them (up to 7.5 % of the floor's
/// stress beside the walls under the surface, 2.5 % above the floor: printed), as a single
/// soil does.
#[test]
fn unsaturated_ground_rests_under_its_dry_and_buoyant_weight() {
    let scene = common::case_with("unsaturated_ground", |_| {});
    let (width, depth, table) = (0.2, 0.2, 0.12);
    let sand = scene.first_of(SOIL).unwrap();
    let s = sand.soil.and_then(|s| s.seepage).unwrap();
    let rho_w = scene.first_of(WATER).unwrap().rho0;
    let gamma_d = (1.0 - s.porosity) * s.grain_density * G;
    let gamma_b = (1.0 - s.porosity) * (s.grain_density - rho_w) * G;
    let expected = |y: f64| {
        let z = depth - y;
        let z_w = depth - table;
        if z <= z_w {
            gamma_d * z
        } else {
            gamma_d * z_w + gamma_b * (z - z_w)
        }
    };
    let base = expected(0.0);
    common::assert_gpu_window(&scene, 0.01, "unsaturated ground", base, (G * depth).sqrt());
    let reach = 2.0 * scene.h;
    for backend in common::validation_backends() {
        let (state, _) = run_to(&scene, backend, 0.3);
        let ps = &state.particles;
        let soil = state.records::<Soil>().unwrap();
        // The body 4h clear of the walls and the floor, and the band between 2h and 4h of them.
        let (mut worst, mut band) = (0.0f64, 0.0f64);
        let mut rows: std::collections::BTreeMap<i64, (f64, f64)> = Default::default();
        for (p, rec) in ps.iter().zip(soil) {
            let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
            let clear = |d: f64| x >= d && x <= width - d && y >= d && y <= depth - reach;
            if p.phase() != SOIL || !clear(reach) {
                continue;
            }
            let sigma = -rec.stress[1] as f64;
            let off = (sigma - expected(y)).abs() / base;
            if !clear(2.0 * reach) {
                band = band.max(off);
                continue;
            }
            worst = worst.max(off);
            let row = rows.entry((y / scene.dx).floor() as i64).or_default();
            (row.0, row.1) = (row.0 + sigma, row.1 + expected(y));
        }
        let row_worst = (rows.values())
            .map(|(got, want)| (got / want - 1.0).abs())
            .fold(0.0, f64::max);
        let water = top_speed(ps, WATER);
        let sand_speed = top_speed(ps, SOIL);
        let p_w = probe(
            &scene,
            ps,
            Select::Phase(WATER),
            Quantity::Pressure,
            [0.1, 0.06],
        );
        let p_static = rho_w * G * (table - 0.06);
        eprintln!(
            "{backend:?}: sigma'_yy off by at most {:.2} % of the floor's {base:.0} Pa, rows by \
             at most {:.2} % of their own (between 2h and 4h of the walls and the floor: {:.2} \
             %); pore pressure 0.06 m up {p_w:.1} Pa (hydrostatic \
             {p_static:.1}); water at most {water:.2e} m/s, sand {sand_speed:.2e} m/s",
            100.0 * worst,
            100.0 * row_worst,
            100.0 * band,
        );
        assert!(rows.len() > 20, "{} rows checked", rows.len());
        assert!(worst <= 0.02, "{backend:?}: sigma'_yy off by {worst:.4}");
        assert!(
            row_worst <= 0.02,
            "{backend:?}: a row off by {row_worst:.4}"
        );
        assert!(
            water < 1e-4,
            "{backend:?}: the pore water flows at {water} m/s"
        );
        assert!(
            sand_speed < 1e-3 * (G * depth).sqrt(),
            "{backend:?}: the sand creeps at {sand_speed} m/s"
        );
        assert!(
            (p_w - p_static).abs() <= 0.02 * p_static,
            "{backend:?}: pore pressure {p_w} Pa"
        );
    }
}

/// Gas spread through the sand (`cases/trapped_gas.json`: air on 0.131 of the pore sites of a
/// region of the sand, evenly): the gas observers read on the start, where every soil particle
/// has its reference porosity n0 and every air particle lies inside the sand. `gas_volume` is
/// n0 V summed over the air particles in the region (V = m / (n rho) the volume each fills),
/// `gas_saturation` that over n0 V of the soil particles there (0.099 for the case), both to
/// rounding; no two air particles are side by side.
#[test]
fn gas_observers_read_the_air_in_the_pores() {
    let scene = common::case_with("trapped_gas", |_| {});
    let n0 = scene
        .first_of(SOIL)
        .unwrap()
        .soil
        .unwrap()
        .seepage
        .unwrap()
        .porosity;
    let (t, dx) = (0.0, scene.dx);
    let state = start(&scene);
    let region = |p: &Particle| {
        let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
        (0.0..=0.05).contains(&x) && (0.02..=0.15).contains(&y)
    };
    // The volumes m / (n rho) each phase's particles fill in the region (the gas compressed
    // by the water's weight above it).
    let pore = state.records::<Pore>().expect("pore records");
    let volume_of = |phase| {
        (scene.particles.iter().enumerate())
            .filter(|(_, p)| p.phase() == phase && region(p))
            .map(|(k, p)| layer_volume(p, pore[k].porosity) as f64)
            .sum::<f64>()
    };
    let (gas, soil) = (volume_of(AIR), volume_of(SOIL));
    let volume = observed(&scene, &state, t, "gas_volume").unwrap();
    let saturation = observed(&scene, &state, t, "gas_saturation").unwrap();
    eprintln!(
        "air {:.1} sites among {:.1}: gas volume {volume:.4e} m^2 (n0 V: {:.4e}), saturation \
         {saturation:.4}",
        gas / (dx * dx),
        soil / (dx * dx),
        gas * n0
    );
    assert!(gas > 20.0 * dx * dx, "{gas} m^2 of air particles");
    assert!(
        (volume / (gas * n0) - 1.0).abs() < 1e-5,
        "gas volume {volume}"
    );
    assert!(
        (saturation / (gas / soil) - 1.0).abs() < 1e-5,
        "saturation {saturation}"
    );
    assert!((saturation - 0.1).abs() < 0.01, "saturation {saturation}");
    let airs: Vec<[f32; 2]> = (scene.particles.iter())
        .filter(|p| p.phase() == AIR)
        .map(|p| p.pos)
        .collect();
    for (k, a) in airs.iter().enumerate() {
        for b in &airs[k + 1..] {
            let d = ((a[0] - b[0]) as f64).hypot((a[1] - b[1]) as f64);
            assert!(d > 1.01 * dx, "air particles {a:?} and {b:?} side by side");
        }
    }
}

/// A rigid skeleton holds still while a bubble rises through its pores
/// (`cases/bubble_in_sand.json` at 10 mm, 0.02 s, both backends): every soil particle where it
/// started and at rest, to the bit, while the bubble rises, its gas volume kept within 0.1 %.
/// Its rise against Darcy's U = K (rho_w - rho_a) g / (mu_w + mu_a) is printed (the fine case's
/// figures are in docs/validation.md).
#[test]
fn a_rigid_skeleton_holds_still_under_a_rising_bubble() {
    let scene = common::case_with("bubble_in_sand", |v| {
        v["particle_spacing"] = serde_json::json!(0.01);
    });
    for backend in common::backends() {
        let (state, t) = run_to(&scene, backend, 0.02);
        let moved = (scene.particles.iter().zip(&state.particles))
            .filter(|(a, _)| a.phase() == SOIL)
            .filter(|(a, b)| a.pos != b.pos || b.vel != [0.0; 2])
            .count();
        let rise = observed(&scene, &state, t, "rise_velocity").unwrap();
        let gas = observed(&scene, &state, t, "gas").unwrap();
        let gas0 = observed(&scene, &start(&scene), 0.0, "gas").unwrap();
        eprintln!(
            "{backend:?}: {moved} soil particles moved; the bubble rises at {rise:.4e} m/s \
             (U = 0.0196 m/s); gas volume {:+.3} %",
            100.0 * (gas / gas0 - 1.0)
        );
        assert_eq!(moved, 0, "{backend:?}: the rigid skeleton moved");
        assert!(rise > 0.0, "{backend:?}: the bubble does not rise ({rise})");
        assert!(
            (gas / gas0 - 1.0).abs() < 1e-3,
            "{backend:?}: gas volume {gas} against {gas0}"
        );
    }
}
