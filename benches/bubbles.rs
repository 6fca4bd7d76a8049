//! Rising bubbles (VALIDATION.md section 5).
//!
//! `tc1` (default): Hysing et al.'s test case 1 (`cases/rising_bubble.json`) at each spacing of
//! `--dx` (default 0.00625, 80 particles per diameter; several as `--dx 0.0125,0.00625`) to
//! t = 3: prints the centroid at t = 3, the largest rise velocity and the smallest circularity
//! with when, against the benchmark's, and the particle-steps per second. `--svg DIR` writes
//! the three against time beside the benchmark's (`rising_bubble_{centroid,rise_velocity,
//! circularity}.svg`) and the end state's picture (`rising_bubble_material.png`).
//!
//! `fig15`: the paper's Fig. 15 (`cases/bubbles_in_water.json`, real air in water) to its end
//! time, checking its health, each fluid's mass and the particles caught in the other fluid
//! every millisecond, and printing the bubbles' centroid and rise velocity; `--dx D` runs it at
//! spacing D instead of the case's 0.2 mm (20 particles per bubble diameter).
//!
//! `cargo bench --bench bubbles -- [tc1|fig15] [--dx D[,D...]] [--backend cpu|gpu] [--svg DIR]`
//! (tc1 at 40 particles per diameter about 3.5 minutes on 2 CPU cores, at 80 about 8x that;
//! fig15 about 4 minutes, at `--dx 0.0001` about 8x that).

mod common;

use std::time::Instant;

use common::case;
use sph3::observe::{caught_particles, observed};
use sph3::output::plot::{Scale, Series, svg};
use sph3::output::render::{render, write_png};
use sph3::reference::{
    HYSING_TC1_CENTROID, HYSING_TC1_MIN_CIRCULARITY, HYSING_TC1_RISE_VELOCITY, hysing_tc1,
};
use sph3::state::{AIR, HEALTHY, Particle, WATER};
use sph3::{BackendChoice, Scene, Simulation};

/// Hysing's bubble diameter.
const DIAMETER: f64 = 0.5;

/// Each fluid's particle count and mass.
fn masses(ps: &[Particle]) -> [(usize, f64); 2] {
    [WATER, AIR].map(|phase| {
        let of: Vec<_> = ps.iter().filter(|p| p.phase() == phase).collect();
        (of.len(), of.iter().map(|p| p.mass as f64).sum())
    })
}

/// Runs test case 1 at spacing `dx`; returns rows of (t, centroid, rise velocity,
/// circularity) every 0.01 and the simulation at t = 3.
fn tc1_run(dx: f64, backend: BackendChoice) -> (Vec<[f64; 4]>, Simulation) {
    let scene = case("rising_bubble", |v| {
        v["particle_spacing"] = serde_json::json!(dx);
        // Walls at least 2h thick: the case's 0.05 are 2h at its own spacing.
        let w = (4.0 * dx).max(0.05);
        v["domain"] = serde_json::json!({
            "min": [-w - 0.01, -w - 0.01], "max": [1.01 + w, 2.01 + w]
        });
        v["walls"] = serde_json::json!([
            { "rectangle": { "min": [-w, -w], "max": [1.0 + w, 0.0] }, "slip": "no_slip" },
            { "rectangle": { "min": [-w, 2.0], "max": [1.0 + w, 2.0 + w] }, "slip": "no_slip" },
            { "rectangle": { "min": [-w, 0.0], "max": [0.0, 2.0] }, "slip": "free" },
            { "rectangle": { "min": [1.0, 0.0], "max": [1.0 + w, 2.0] }, "slip": "free" }
        ]);
    });
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    let start = masses(&scene.particles);
    let wall = Instant::now();
    let mut rows = Vec::new();
    for k in 0..=300 {
        let t = 0.01 * k as f64;
        sim.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert_eq!(sim.health().unwrap().bad, HEALTHY, "t = {t}");
        let state = sim.snapshot().unwrap();
        let o = ["centroid_y", "rise_velocity", "circularity"]
            .map(|name| observed(&scene, &state, t, name).unwrap());
        rows.push([t, o[0], o[1], o[2]]);
        if k % 50 == 0 {
            eprintln!(
                "  t = {t:.2}: centroid {:.4}, rise velocity {:.4}, circularity {:.4}",
                o[0], o[1], o[2]
            );
        }
    }
    let state = sim.snapshot().unwrap();
    assert_eq!(masses(&state.particles), start, "a fluid's mass changed");
    let caught = caught_particles(&scene, &state.particles);
    let secs = wall.elapsed().as_secs_f64();
    let steps = sim.steps().unwrap();
    println!(
        "dx = {dx} ({:.0} particles per diameter), {}: {} particles, {steps} steps in {secs:.0} s \
         ({:.2} M particle-steps/s); {caught} particles caught in the other fluid at t = 3",
        DIAMETER / dx,
        sim.adapter(),
        scene.moving_count(),
        scene.moving_count() as f64 * steps as f64 / secs / 1e6
    );
    (rows, sim)
}

fn tc1(dxs: &[f64], backend: BackendChoice, svg_dir: Option<&str>) {
    let mut runs = Vec::new();
    for &dx in dxs {
        let (rows, sim) = tc1_run(dx, backend);
        let c = hysing_tc1(&rows).unwrap();
        println!(
            "  centroid at t = 3: {:.4} against 1.0813 ({:+.2} %); rise velocity at most {:.4} at \
             t = {:.2} against 0.2417 at 0.921 ({:+.2} %); circularity at least {:.4} at t = {:.2} \
             against 0.9013 at 1.904 ({:+.2} %)",
            c.centroid_end.1,
            100.0 * c.centroid_error,
            c.max_rise.1,
            c.max_rise.0,
            100.0 * c.max_rise_error,
            c.min_circularity.1,
            c.min_circularity.0,
            100.0 * c.min_circularity_error
        );
        runs.push((dx, rows, sim));
    }
    let Some(dir) = svg_dir else { return };
    std::fs::create_dir_all(dir).unwrap();
    let plots = [
        (
            "centroid",
            "centroid height",
            1,
            HYSING_TC1_CENTROID.to_vec(),
        ),
        (
            "rise_velocity",
            "rise velocity",
            2,
            HYSING_TC1_RISE_VELOCITY.to_vec(),
        ),
        (
            "circularity",
            "circularity",
            3,
            // The benchmark's minimum, drawn as a short level through it.
            vec![
                (
                    HYSING_TC1_MIN_CIRCULARITY.0 - 0.15,
                    HYSING_TC1_MIN_CIRCULARITY.1,
                ),
                (
                    HYSING_TC1_MIN_CIRCULARITY.0 + 0.15,
                    HYSING_TC1_MIN_CIRCULARITY.1,
                ),
            ],
        ),
    ];
    for (file, label, col, reference) in plots {
        let mut series: Vec<Series> = (runs.iter())
            .map(|(dx, rows, _)| Series {
                label: format!("SPH, {:.0} per diameter", DIAMETER / dx),
                points: rows.iter().map(|r| (r[0], r[col])).collect(),
            })
            .collect();
        series.push(Series {
            label: "Hysing et al. (2009)".into(),
            points: reference,
        });
        let title = format!("Rising bubble (Hysing test case 1): {label}");
        let text = svg(&title, "t", label, &series, [Scale::Linear; 2]);
        let path = format!("{dir}/rising_bubble_{file}.svg");
        std::fs::write(&path, text).unwrap();
        println!("wrote {path}");
    }
    let (_, _, sim) = runs.last_mut().unwrap();
    let scene = sim.scene().clone();
    let state = sim.snapshot().unwrap();
    let picture = render(&scene, &state, "material", sim.time(), 800);
    let path = format!("{dir}/rising_bubble_material.png");
    write_png(std::path::Path::new(&path), &picture).unwrap();
    println!("wrote {path}");
}

/// The Fig. 15 case to its end time (at spacing `dx` when given), checked every millisecond.
fn fig15(backend: BackendChoice, dx: Option<f64>) {
    let scene: Scene = case("bubbles_in_water", |v| {
        if let Some(dx) = dx {
            v["particle_spacing"] = serde_json::json!(dx);
        }
    });
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    let start = masses(&scene.particles);
    let wall = Instant::now();
    let end = scene.run.end_time;
    let mut k = 0;
    while (k as f64) * 1e-3 < end {
        k += 1;
        let t = (k as f64 * 1e-3).min(end);
        sim.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        assert_eq!(sim.health().unwrap().bad, HEALTHY, "t = {t}");
        let state = sim.snapshot().unwrap();
        assert_eq!(
            masses(&state.particles),
            start,
            "t = {t}: a fluid's mass changed"
        );
        let caught = caught_particles(&scene, &state.particles);
        let o =
            ["centroid_y", "rise_velocity"].map(|name| observed(&scene, &state, t, name).unwrap());
        println!(
            "t = {:.1} ms: air centroid {:.3} mm, rising at {:.1} mm/s; {caught} particles caught",
            1e3 * t,
            1e3 * o[0],
            1e3 * o[1]
        );
    }
    let secs = wall.elapsed().as_secs_f64();
    let steps = sim.steps().unwrap();
    println!(
        "{}: {steps} steps in {secs:.0} s ({:.2} M particle-steps/s)",
        sim.adapter(),
        scene.moving_count() as f64 * steps as f64 / secs / 1e6
    );
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value =
        |flag: &str| (args.iter().position(|a| a == flag)).and_then(|k| args.get(k + 1).cloned());
    let backend = match value("--backend").as_deref() {
        Some("gpu") => BackendChoice::Gpu,
        _ => BackendChoice::Cpu,
    };
    if args.iter().any(|a| a == "fig15") {
        fig15(backend, value("--dx").map(|v| v.parse().expect("--dx")));
        return;
    }
    let dxs: Vec<f64> = value("--dx").map_or(vec![0.00625], |v| {
        v.split(',').map(|d| d.parse().expect("--dx")).collect()
    });
    tc1(&dxs, backend, value("--svg").as_deref());
}
