//! Stability stress, the long parts (the quick ones are `tests/stability.rs`): the hydrostatic
//! tank to t sqrt(g/H) = 200, and a sweep of the CFL factor up to failure for the dam break
//! (a/dx = 25, to T = 3), the tank (to t sqrt(g/H) = 5) and the granular collapse (H0/dx = 20,
//! to t = 0.5 s), on both backends. Every run goes through `run_case`, so a failure is the
//! solver's own health check stopping it.
//!
//! `cargo bench --bench stability` (add `-- --cpu-only` to skip the GPU, `-- --sweep-only` to
//! skip the long tank, `-- --only dam_break|tank|granular` for one sweep and no long tank).

mod common;

use std::time::Instant;

use common::{A, G, H, case, tank_bulk_error};
use sph3::run::{RunOptions, run_case};
use sph3::{BackendChoice, Error, Scene, Simulation};

/// The tank to t* = 200: max speed, bulk pressure error and energy at decades of t*.
fn long_tank(backend: BackendChoice) {
    let scene = case("hydrostatic", |_| {});
    let Ok(mut sim) = Simulation::new(scene.clone(), backend) else {
        eprintln!("skipping {backend:?}: no adapter");
        return;
    };
    let t_ref = (H / G).sqrt();
    let v_ref = (G * H).sqrt();
    let e0 = sim.health().unwrap().energy;
    let clock = Instant::now();
    println!("tank to t* = 200 on {}:", sim.adapter());
    println!(
        "  {:>6} {:>14} {:>12} {:>12} {:>8}",
        "t*", "max v/sqrt(gH)", "bulk p err", "E/E0 - 1", "wall s"
    );
    for t_star in [20.0, 50.0, 100.0, 150.0, 200.0] {
        sim.advance_to(t_star * t_ref).unwrap();
        let h = sim.health().unwrap();
        if let Some((i, what)) = h.problem() {
            println!("  t* = {t_star}: particle {i} has a {what}");
            return;
        }
        let ps = sim.particles().unwrap();
        let bulk = tank_bulk_error(&scene, &ps);
        println!(
            "  {t_star:>6} {:>14.2e} {:>11.2}% {:>12.2e} {:>8.1}",
            h.max_speed as f64 / v_ref,
            100.0 * bulk,
            (h.energy / e0 - 1.0) as f64,
            clock.elapsed().as_secs_f64()
        );
    }
}

/// The `max_speed` observer in the last row of a run's observables.csv (NaN without it).
fn last_max_speed(dir: &std::path::Path) -> f64 {
    let Ok(csv) = std::fs::read_to_string(dir.join("observables.csv")) else {
        return f64::NAN;
    };
    let mut lines = csv.lines();
    let header = lines.next().unwrap_or_default();
    // Probe names hold quoted commas; max_speed is the last column of both cases.
    if !header.ends_with("max_speed") {
        return f64::NAN;
    }
    lines
        .last()
        .and_then(|l| l.rsplit(',').next())
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::NAN)
}

/// Runs `scene` at each CFL factor until the solver stops it; prints where the limit lies.
fn cfl_sweep(label: &str, backend: BackendChoice, make: &dyn Fn(f64) -> Scene) {
    let cfls = [0.2, 0.4, 0.6, 0.8, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0];
    let mut stable = None;
    for cfl in cfls {
        let dir = std::env::temp_dir().join(format!("sph3-cfl-{label}-{backend:?}-{cfl}"));
        let opts = RunOptions {
            frames: false,
            ..RunOptions::new(backend, &dir)
        };
        let clock = Instant::now();
        let result = run_case(make(cfl), &opts);
        let wall = clock.elapsed().as_secs_f64();
        let end_speed = last_max_speed(&dir);
        let _ = std::fs::remove_dir_all(&dir);
        match result {
            Ok(s) => {
                println!(
                    "  {label:<10} {backend:?} cfl {cfl:<4}: ok, {} steps, {wall:.1} s, \
                     max speed at the end {end_speed:.3e} m/s",
                    s.steps
                );
                stable = Some(cfl);
            }
            Err(Error::Unstable(msg)) => {
                println!("  {label:<10} {backend:?} cfl {cfl:<4}: stopped: {msg}");
                break;
            }
            Err(Error::NoAdapter(e)) => {
                println!("  skipping {backend:?}: {e}");
                return;
            }
            Err(e) => panic!("{e}"),
        }
    }
    println!(
        "  => {label} on {backend:?}: largest stable CFL factor {}",
        stable.map_or("none".into(), |c| format!("{c}"))
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut backends = vec![BackendChoice::Cpu];
    if !args.iter().any(|a| a == "--cpu-only") {
        backends.push(BackendChoice::Gpu);
    }
    let t_dam = 3.0 * (A / (2.0 * G)).sqrt();
    let dam = move |cfl: f64| {
        case("dam_break", |v| {
            v["particle_spacing"] = serde_json::json!(A / 25.0);
            v["run"]["cfl"] = serde_json::json!(cfl);
            v["run"]["end_time"] = serde_json::json!(t_dam);
        })
    };
    let tank = |cfl: f64| {
        case("hydrostatic", |v| {
            v["run"]["cfl"] = serde_json::json!(cfl);
            v["run"]["end_time"] = serde_json::json!(5.0 * (H / G).sqrt());
        })
    };
    let granular = |cfl: f64| {
        case("granular_collapse", |v| {
            v["particle_spacing"] = serde_json::json!(0.005);
            v["run"]["cfl"] = serde_json::json!(cfl);
            v["run"]["end_time"] = serde_json::json!(0.5);
        })
    };
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|k| args.get(k + 1))
        .map(String::as_str);
    let sweeps: [(&str, &dyn Fn(f64) -> Scene); 3] = [
        ("dam_break", &dam),
        ("tank", &tank),
        ("granular", &granular),
    ];
    if let Some(o) = only {
        assert!(
            sweeps.iter().any(|s| s.0 == o),
            "--only {o}: dam_break, tank or granular"
        );
    }
    println!("CFL sweep (a run is stable when it ends without the solver stopping it):");
    for &b in &backends {
        for (label, make) in sweeps.iter().filter(|s| only.is_none_or(|o| o == s.0)) {
            cfl_sweep(label, b, *make);
        }
    }
    if only.is_none() && !args.iter().any(|a| a == "--sweep-only") {
        for &b in &backends {
            long_tank(b);
        }
    }
}
