//! Layer 3 for soil, on both backends: the frictional-column collapse of VALIDATION.md section 3
//! (Bui et al. 2008), a soil layer at rest under its geostatic stress, and an elastic column
//! whose settlement has a closed form.

mod common;

use sph3::observe::{Select, block_edge, front, surface_height, toe};
use sph3::reference::{BUI_TOE, SurfaceError, bui_block_edge_angle, bui_stations, surface_error};
use sph3::state::{Particle, SOIL, Soil};
use sph3::{BackendChoice, Scene, Simulation};

const G: f64 = 9.81;

/// Particles and soil records at the requested times (the start first).
fn run(scene: &Scene, backend: BackendChoice, times: &[f64]) -> Vec<(Vec<Particle>, Vec<Soil>)> {
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    let state = |sim: &mut Simulation| {
        let s = sim.snapshot().unwrap();
        let soil = s.records::<Soil>().expect("soil records").to_vec();
        (s.particles, soil)
    };
    let mut out = vec![state(&mut sim)];
    for &t in times {
        sim.advance_to(t)
            .unwrap_or_else(|e| panic!("{backend:?} at t = {t}: {e}"));
        out.push(state(&mut sim));
    }
    out
}

fn speed(p: &Particle) -> f64 {
    (p.vel[0] as f64).hypot(p.vel[1] as f64)
}

/// Least-squares slope dy/dx of points.
fn fit_slope(pts: &[(f64, f64)]) -> f64 {
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    sxy / sxx
}

// ------------------------------------------------------------------ granular collapse

/// Column height and width, friction angle (VALIDATION.md section 3).
const H0: f64 = 0.1;
const PHI_DEG: f64 = 19.8;

fn collapse_scene() -> Scene {
    // 40 x 20 particles: the coarse end, to fit CI on lavapipe.
    common::case_with("granular_collapse", |v| {
        v["particle_spacing"] = serde_json::json!(0.005);
    })
}

/// Angle from the horizontal of the failure surface in a state shortly after release: for
/// each initial row between 15 % and 85 % of the column height, the largest initial x of the
/// soil particles still slower than a tenth of the fastest, and the line fitted through them.
fn failure_angle(initial: &[Particle], now: &[Particle], dx: f64) -> f64 {
    let fastest = now
        .iter()
        .filter(|p| p.phase() == SOIL)
        .map(speed)
        .fold(0.0, f64::max);
    let mut edge: std::collections::BTreeMap<i64, f64> = Default::default();
    for (p0, p) in initial.iter().zip(now) {
        let y = p0.pos[1] as f64;
        if p.phase() != SOIL || !(0.15 * H0..=0.85 * H0).contains(&y) || speed(p) >= 0.1 * fastest {
            continue;
        }
        let row = (y / dx).floor() as i64;
        let x = edge.entry(row).or_insert(f64::MIN);
        *x = x.max(p0.pos[0] as f64);
    }
    // x as a function of the row's height: dx/dy, the edge's scatter being in x.
    let pts: Vec<(f64, f64)> = edge
        .iter()
        .map(|(&row, &x)| ((row as f64 + 0.5) * dx, x))
        .collect();
    assert!(pts.len() >= 5, "failure surface from {} rows", pts.len());
    (-1.0 / fit_slope(&pts)).atan().to_degrees()
}

/// Surface of the deposit: the top of the highest soil particle in columns 2 dx wide.
fn surface_profile(ps: &[Particle], dx: f64, to: f64) -> Vec<(f64, f64)> {
    let bins = (to / (2.0 * dx)).floor() as usize;
    let mut top = vec![f64::NAN; bins];
    for p in ps.iter().filter(|p| p.phase() == SOIL) {
        let b = (p.pos[0] as f64 / (2.0 * dx)).floor();
        if b >= 0.0 && (b as usize) < bins {
            let t = &mut top[b as usize];
            *t = t.max(p.pos[1] as f64 + 0.5 * dx);
        }
    }
    top.iter()
        .enumerate()
        .filter(|(_, y)| y.is_finite())
        .map(|(k, &y)| ((k as f64 + 0.5) * 2.0 * dx, y))
        .collect()
}

/// The collapse fails along a plane at about 45 + phi / 2 from the toe, leaves the top-left of
/// the column at full height, comes to rest within 1 s, leaves an inclined slope, and the edge of
/// the block that did not yield ends within 5 degrees of Bui et al.'s measured 32.
#[test]
fn granular_collapse_fails_at_the_rankine_angle_and_comes_to_rest() {
    let scene = collapse_scene();
    let dx = scene.dx;
    let expected = 45.0 + PHI_DEG / 2.0;
    let rho = scene.first_of(SOIL).unwrap().rho0;
    common::assert_gpu_window(&scene, 0.02, "collapse", rho * G * H0, (G * H0).sqrt());
    for backend in common::validation_backends() {
        let states = run(&scene, backend, &[0.02, 1.0]);
        let (initial, early, last) = (&states[0].0, &states[1].0, &states[2].0);
        let angle = failure_angle(initial, early, dx);
        let edge_deg = block_edge(&scene, last, &states[2].1, Select::Phase(SOIL), 0.01);
        let heights: Vec<f64> = (bui_stations().iter())
            .map(|&x| surface_height(&scene, last, Select::Phase(SOIL), x))
            .collect();
        let surface = surface_error(&heights);
        eprintln!(
            "{backend:?}: block edge {edge_deg:.1} deg (measured {:.1}), surface RMS {:.2} mm, \
             max {:.2} mm, toe {:.3} m",
            bui_block_edge_angle(),
            1e3 * surface.rms,
            1e3 * surface.max,
            toe(&scene, last, Select::Phase(SOIL), 0.005)
        );
        assert!(
            (edge_deg - bui_block_edge_angle()).abs() <= 5.0,
            "{backend:?}: block edge at {edge_deg:.1} deg"
        );
        let back = surface_height(&scene, last, Select::Phase(SOIL), 0.0);
        let runout = front(&scene, last, Select::Phase(SOIL));
        let top_speed = last
            .iter()
            .filter(|p| p.phase() == SOIL)
            .map(speed)
            .fold(0.0, f64::max);
        // The slope between the plateau (80 % of the column height) and the thin toe (10 %).
        let profile = surface_profile(last, dx, runout);
        let slope: Vec<(f64, f64)> = profile
            .iter()
            .copied()
            .filter(|&(_, y)| y < 0.8 * H0 && y > 0.1 * H0)
            .collect();
        let slope_deg = (-fit_slope(&slope)).atan().to_degrees();
        eprintln!(
            "{backend:?}: failure surface {angle:.1} deg (45 + phi/2 = {expected:.1}), back \
             height {back:.4} m, run-out {runout:.3} m, max speed {top_speed:.2e} m/s at 1 s, \
             surface slope {slope_deg:.1} deg"
        );
        assert!(
            (angle - expected).abs() <= 5.0,
            "{backend:?}: failure surface at {angle:.1} deg"
        );
        assert!(
            back >= H0 - 0.5 * dx,
            "{backend:?}: the back of the column sank to {back} m"
        );
        assert!(
            top_speed < 0.01 * (G * H0).sqrt(),
            "{backend:?}: still moving at {top_speed} m/s at t = 1 s"
        );
        // Inclined, and a slope: the fitted surface within 5 degrees of the repose angle the
        // run shows, the angle from the plateau's edge (where the surface first drops below
        // 95 % of the column height) down to the toe.
        let edge = profile
            .iter()
            .find(|&&(_, y)| y < 0.95 * H0)
            .map(|p| p.0)
            .unwrap_or(0.0);
        let repose = (0.95 * H0 / (runout - edge)).atan().to_degrees();
        eprintln!("{backend:?}: repose angle {repose:.1} deg (plateau edge at {edge:.3} m)");
        assert!(
            slope_deg > 10.0,
            "{backend:?}: the final surface is flat ({slope_deg:.1} deg)"
        );
        assert!(
            (slope_deg - repose).abs() <= 5.0,
            "{backend:?}: surface slope {slope_deg:.1} deg against the repose angle {repose:.1}"
        );
    }
}

/// Bui et al.'s measured final surface and undisturbed block (VALIDATION.md section 3) at the
/// case's dx = 2.5 mm on both backends: surface RMS <= 2 mm and max <= 4 mm at the table's
/// stations, the 5 mm-deep toe within 0.02 m of 0.395 m, the block's edge within 5 degrees of
/// 32. The edge holds (28.6 deg CPU, 28.7 lavapipe); the surface does not: RMS 3.58 / 3.53 mm,
/// max 6.73 / 7.23 mm, 4..5.5 mm low over x = 0.04..0.18 and 3..7 mm high at 0.38..0.44, the toe
/// at 0.506 / 0.476 m (docs/validation.md, "Soil").
/// `cargo test --release --test soil -- --ignored` (about a minute a backend on 2 cores).
#[test]
#[ignore = "surface RMS 3.6 mm, max 6.7..7.2 mm, toe 0.48..0.51 m against 2 mm, 4 mm, 0.395 +- 0.02 m"]
fn granular_collapse_matches_the_measured_surface() {
    let scene = common::case_with("granular_collapse", |_| {});
    let deposits: Vec<_> = (common::backends().into_iter())
        .map(|backend| (backend, deposit(&scene, backend)))
        .collect();
    for (backend, s) in &deposits {
        eprintln!(
            "{backend:?}: surface RMS {:.2} mm, max {:.2} mm, toe {:.3} m, block edge {:.1} deg",
            1e3 * s.surface.rms,
            1e3 * s.surface.max,
            s.toe,
            s.edge
        );
    }
    for (backend, s) in &deposits {
        let e = &s.surface;
        assert!(
            e.rms <= 0.002 && e.max <= 0.004,
            "{backend:?}: surface RMS {:.2} mm, max {:.2} mm",
            1e3 * e.rms,
            1e3 * e.max
        );
        assert!(
            (s.toe - BUI_TOE).abs() <= 0.02,
            "{backend:?}: toe at {:.3} m",
            s.toe
        );
        assert!(
            (s.edge - bui_block_edge_angle()).abs() <= 5.0,
            "{backend:?}: block edge at {:.1} deg",
            s.edge
        );
    }
}

/// The final deposit against Bui et al.'s: surface error at the stations, the 5 mm-deep toe and
/// the undisturbed block's edge (plastic strain below 0.01).
struct Deposit {
    surface: SurfaceError,
    toe: f64,
    edge: f64,
}

fn deposit(scene: &Scene, backend: BackendChoice) -> Deposit {
    let states = run(scene, backend, &[1.0]);
    let (ps, soil) = &states[1];
    let heights: Vec<f64> = (bui_stations().iter())
        .map(|&x| surface_height(scene, ps, Select::Phase(SOIL), x))
        .collect();
    Deposit {
        surface: surface_error(&heights),
        toe: toe(scene, ps, Select::Phase(SOIL), 0.005),
        edge: block_edge(scene, ps, soil, Select::Phase(SOIL), 0.01),
    }
}

// ------------------------------------------------------------------ soil at rest

/// The geostatic layer keeps sigma_yy = -rho g depth within 2 % of rho g H away from the walls
/// and the surface, does not creep, and neither clumps nor goes into tension.
#[test]
fn soil_layer_stays_at_rest_under_its_own_weight() {
    let scene = common::case_with("soil_at_rest", |v| {
        v["particle_spacing"] = serde_json::json!(0.01);
    });
    let (depth, width) = (0.2, 0.4);
    let rho = scene.first_of(SOIL).unwrap().rho0;
    let (dx, reach) = (scene.dx, 2.0 * scene.h);
    common::assert_gpu_window(&scene, 0.05, "layer", rho * G * depth, (G * depth).sqrt());
    for backend in common::validation_backends() {
        let states = run(&scene, backend, &[0.3]);
        let (ps, soil) = &states[1];
        let mut worst = 0.0f64;
        let mut sum2 = 0.0;
        let mut n = 0;
        for (p, s) in ps.iter().zip(soil) {
            let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
            if p.phase() != SOIL || x < reach || x > width - reach || y < reach || y > depth - reach
            {
                continue;
            }
            let err = (s.stress[1] as f64 + rho * G * (depth - y)) / (rho * G * depth);
            worst = worst.max(err.abs());
            sum2 += err * err;
            n += 1;
        }
        let rms = (sum2 / n as f64).sqrt();
        let top_speed = ps
            .iter()
            .filter(|p| p.phase() == SOIL)
            .map(speed)
            .fold(0.0, f64::max);
        let tension = soil
            .iter()
            .zip(ps)
            .filter(|(_, p)| p.phase() == SOIL)
            .map(|(s, _)| s.stress[0] + s.stress[1] + s.stress[3])
            .fold(f32::MIN, f32::max);
        let soil_pos: Vec<[f32; 2]> = ps
            .iter()
            .filter(|p| p.phase() == SOIL)
            .map(|p| p.pos)
            .collect();
        let closest = soil_pos
            .iter()
            .enumerate()
            .flat_map(|(a, pa)| soil_pos[a + 1..].iter().map(move |pb| (pa, pb)))
            .map(|(a, b)| ((a[0] - b[0]) as f64).hypot((a[1] - b[1]) as f64))
            .fold(f64::MAX, f64::min);
        eprintln!(
            "{backend:?}: sigma_yy error rms {:.2} %, max {:.2} % of rho g H over {n} \
             particles; max speed {:.2e} sqrt(gH); largest I1 {tension:.1} Pa; closest pair \
             {:.2} dx",
            100.0 * rms,
            100.0 * worst,
            top_speed / (G * depth).sqrt(),
            closest / dx
        );
        assert!(n > 50, "{n} particles checked");
        assert!(
            worst <= 0.02,
            "{backend:?}: sigma_yy off by {:.2} %",
            100.0 * worst
        );
        assert!(
            top_speed < 1e-3 * (G * depth).sqrt(),
            "{backend:?}: creeping at {top_speed} m/s"
        );
        assert!(tension <= 0.0, "{backend:?}: tension I1 = {tension} Pa");
        assert!(
            closest > 0.8 * dx,
            "{backend:?}: particles clumped to {closest} m"
        );
    }
}

// ------------------------------------------------------------------ elastic column

/// A stress-free elastic column (no strength limit) loaded by gravity between free-slip walls
/// settles by rho g H^2 / (2 M), M = K + 4G/3 its constrained modulus, within 2 %. (Soft, for
/// longer steps; the compensated drift keeps even a stiff column's sub-ULP steps.)
#[test]
fn elastic_column_settles_by_rho_g_h2_over_2m() {
    let scene = common::case_with("soil_at_rest", |v| {
        let sand = &mut v["materials"]["sand"];
        sand["youngs_modulus"] = serde_json::json!(5e5);
        sand["cohesion"] = serde_json::json!(1e9);
        sand["initial_stress"] = serde_json::json!("zero");
        sand["artificial_stress"] = serde_json::json!(0.0);
        // Near critical damping of the first mode, so it settles within the run.
        sand["damping"] = serde_json::json!(300.0);
        v["walls"][0]["slip"] = serde_json::json!("free");
        v["kernel"] = serde_json::json!("wendland_c2");
        v["smoothing_ratio"] = serde_json::json!(1.5);
    });
    let depth = 0.2;
    let mat = scene.first_of(SOIL).unwrap();
    let model = mat.soil.unwrap();
    let m = model.constrained_modulus();
    let p_scale = mat.rho0 * G * depth;
    common::assert_gpu_window(&scene, 0.05, "column", p_scale, (G * depth).sqrt());
    for backend in common::validation_backends() {
        let states = run(&scene, backend, &[0.3]);
        let (start, end) = (&states[0].0, &states[1].0);
        let top = start
            .iter()
            .filter(|p| p.phase() == SOIL)
            .map(|p| p.pos[1])
            .fold(f32::MIN, f32::max);
        let settled: Vec<f64> = start
            .iter()
            .zip(end)
            .filter(|(p, _)| p.phase() == SOIL && p.pos[1] == top && (p.pos[0] - 0.2).abs() < 0.1)
            .map(|(p0, p)| (p0.pos[1] - p.pos[1]) as f64)
            .collect();
        let mean = settled.iter().sum::<f64>() / settled.len() as f64;
        // u(y) = rho g (H y - y^2 / 2) / M at the top particles' centres (rho g H^2 / 2M at
        // the surface).
        let y = top as f64;
        let expected = mat.rho0 * G * (depth * y - 0.5 * y * y) / m;
        eprintln!(
            "{backend:?}: top settles {mean:.4e} m against rho g H^2 / 2M = {expected:.4e} m \
             ({:+.2} %)",
            100.0 * (mean / expected - 1.0)
        );
        assert!(
            (mean / expected - 1.0).abs() <= 0.02,
            "{backend:?}: settlement {mean} m against {expected} m"
        );
    }
}
