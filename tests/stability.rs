//! Stability stress, the quick parts (the long ones: `cargo bench --bench stability`).
//! Instabilities provoked on purpose end in a clear message naming the step, time, particle and
//! quantity, with the last good state on disk and no frame holding a non-finite value; a
//! perturbed start and a fast impact with a sound speed that suits it run clean. Both backends.

mod common;

use std::path::PathBuf;

use serde_json::json;
use sph3::output::Summary;
use sph3::run::{RunOptions, run_case};
use sph3::state::is_wall;
use sph3::{BackendChoice, Error, Scene, Simulation};

const A: f64 = 0.05715;

fn run(scene: Scene, backend: BackendChoice, tag: &str) -> (sph3::Result<Summary>, PathBuf) {
    let dir = common::temp_out(&format!("stability-{tag}"), backend);
    (run_case(scene, &RunOptions::new(backend, &dir)), dir)
}

/// Every frame on disk and the last good state are complete and finite.
fn assert_frames_finite(dir: &std::path::Path, moving: usize) {
    let frames = dir.join("frames");
    let mut n = 0;
    for entry in std::fs::read_dir(&frames).unwrap() {
        common::check_vtu(&std::fs::read(entry.unwrap().path()).unwrap(), moving);
        n += 1;
    }
    assert!(n > 0, "no frame in {}", frames.display());
}

/// The run stopped with an `Unstable` error that names step, time and one of `what`, and left
/// the last good state and only finite frames on disk.
fn assert_caught(
    result: sph3::Result<Summary>,
    dir: &std::path::Path,
    moving: usize,
    what: &[&str],
) {
    let msg = match result {
        Err(Error::Unstable(msg)) => msg,
        Err(e) => panic!("expected an instability, got another error: {e}"),
        Ok(s) => panic!("expected an instability, the run finished: {s:?}"),
    };
    for part in ["step ", "t = ", "last_good.vtu"] {
        assert!(msg.contains(part), "message lacks `{part}`: {msg}");
    }
    assert!(
        what.iter().any(|w| msg.contains(w)),
        "message names none of {what:?}: {msg}"
    );
    common::check_vtu(&std::fs::read(dir.join("last_good.vtu")).unwrap(), moving);
    assert_frames_finite(dir, moving);
}

/// What any of the health checks may report.
const ANY_INSTABILITY: [&str; 3] = ["energy ran away", "outside the domain", "non-finite"];

/// Runs `scene` and checks that the solver stopped it, naming one of `what`.
fn expect_caught(scene: Scene, backend: BackendChoice, tag: &str, what: &[&str]) {
    let moving = scene.moving_count();
    let (result, dir) = run(scene, backend, tag);
    assert_caught(result, &dir, moving, what);
}

fn dam_break(edit: impl FnOnce(&mut serde_json::Value)) -> Scene {
    common::case_with("dam_break", |v| {
        v["particle_spacing"] = json!(A / 25.0);
        edit(v)
    })
}

#[test]
fn cfl_past_the_stable_limit_is_caught() {
    for backend in common::backends() {
        let scene = dam_break(|v| {
            v["run"]["cfl"] = json!(3.0);
            v["run"]["end_time"] = json!(0.1);
        });
        expect_caught(scene, backend, "cfl", &ANY_INSTABILITY);
    }
}

/// A block falling out of a domain without walls.
fn falling_block(leaving: &str) -> Scene {
    common::case_with("dam_break", |v| {
        v["particle_spacing"] = json!(A / 10.0);
        v["walls"] = json!([]);
        v["bodies"][0]["rectangle"] = json!({"min": [0.1, 0.1], "max": [0.15, 0.15]});
        v["run"]["end_time"] = json!(0.5);
        v["run"]["output_interval"] = json!(0.01);
        v["run"]["leaving_particles"] = json!(leaving);
    })
}

/// A case that asks to stop on a leaving particle stops there, naming it, with the last good
/// state on disk; it is not reported as an instability.
#[test]
fn a_case_can_stop_on_a_particle_leaving_the_domain() {
    for backend in common::backends() {
        let scene = falling_block("stop");
        let moving = scene.moving_count();
        let (result, dir) = run(scene, backend, "leave-stop");
        let msg = match result {
            Err(Error::Stopped(msg)) => msg,
            Err(e) => panic!("{backend:?}: expected a stop, got another error: {e}"),
            Ok(s) => panic!("{backend:?}: expected a stop, the run finished: {s:?}"),
        };
        for part in [
            "(water) has a position outside the domain",
            "step ",
            "t = ",
            "last_good.vtu",
            "leaving_particles",
        ] {
            assert!(msg.contains(part), "message lacks `{part}`: {msg}");
        }
        common::check_vtu(&std::fs::read(dir.join("last_good.vtu")).unwrap(), moving);
        assert_frames_finite(&dir, moving);
    }
}

/// By default a particle leaving through an open side is removed and counted, the run goes
/// on to its end, and the frames hold only the particles still in the domain.
#[test]
fn leaving_particles_are_removed_and_counted() {
    for backend in common::backends() {
        let scene = falling_block("remove");
        let moving = scene.moving_count();
        let (result, dir) = run(scene, backend, "leave-remove");
        let summary = result.unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        assert_eq!(summary.particles_removed, moving as u64, "{backend:?}");
        assert!((summary.sim_time_s - 0.5).abs() < 1e-9);
        let last = dir.join(format!("frames/dam_break_{:04}.vtu", summary.frames - 1));
        common::check_vtu(&std::fs::read(last).unwrap(), 0);
        let first = dir.join("frames/dam_break_0000.vtu");
        common::check_vtu(&std::fs::read(first).unwrap(), moving);
    }
}

/// A block thrown at a wall at ten times the dam break's front speed (about 20 m/s).
fn impact(sound_speed: Option<f64>) -> Scene {
    common::case_with("dam_break", |v| {
        v["particle_spacing"] = json!(A / 25.0);
        v["bodies"] = json!([{ "material": "water", "velocity": [20.0, 0.0],
            "rectangle": { "min": [2.0 * A, 0.0], "max": [3.0 * A, A] } }]);
        v["walls"] = json!([{ "tank": { "min": [0.0, 0.0], "max": [5.0 * A, 3.0 * A - 0.011] },
            "open_top": false, "slip": "no_slip" }]);
        v["domain"]["max"] = json!([5.0 * A + 0.01, 3.0 * A]);
        if let Some(c) = sound_speed {
            v["materials"]["water"]["sound_speed"] = json!(c);
        }
        v["run"] = json!({ "end_time": 0.02, "output_interval": 0.0005, "frame_interval": 0.002 });
    })
}

#[test]
fn fast_impact_above_mach_one_is_caught() {
    for backend in common::backends() {
        // The dam break's sound speed (15 m/s) is slower than the impact.
        let scene = impact(Some(15.0));
        expect_caught(scene, backend, "impact-mach", &ANY_INSTABILITY);
    }
}

#[test]
fn fast_impact_with_the_default_sound_speed_runs_clean() {
    for backend in common::backends() {
        // Default c0 = 10 x the fastest initial velocity: Mach 0.1.
        let scene = impact(None);
        assert!((scene.materials[0].c0 - 200.0).abs() < 1e-9);
        let moving = scene.moving_count();
        let (result, dir) = run(scene, backend, "impact");
        result.unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        assert_frames_finite(&dir, moving);
        let csv = std::fs::read_to_string(dir.join("observables.csv")).unwrap();
        let ke: Vec<f64> = csv
            .lines()
            .skip(1)
            .map(|l| l.split(',').nth(3).unwrap().parse().unwrap())
            .collect();
        assert!(
            ke.last().unwrap() < &(0.9 * ke[0]),
            "{backend:?}: the impact did not dissipate: kinetic energy {} -> {}",
            ke[0],
            ke.last().unwrap()
        );
    }
}

#[test]
fn dam_break_from_a_perturbed_start_runs_clean() {
    for backend in common::backends() {
        let t_end = 3.0 * (A / (2.0 * 9.81)).sqrt();
        let mut scene = dam_break(|v| v["run"]["end_time"] = json!(t_end));
        let dx = scene.dx as f32;
        let mut rng = common::Lcg(11);
        for p in scene.particles.iter_mut().filter(|p| !is_wall(p.phase())) {
            p.pos[0] += 0.1 * dx * rng.next();
            p.pos[1] += 0.1 * dx * rng.next();
        }
        let moving = scene.moving_count();
        let (result, dir) = run(scene, backend, "perturbed");
        result.unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        assert_frames_finite(&dir, moving);
        // Front at T = 3 against Martin & Moyce (1.125 in: Z = 3.728 at T = 2.95).
        let csv = std::fs::read_to_string(dir.join("observables.csv")).unwrap();
        let t_ref = 2.95 * (A / (2.0 * 9.81)).sqrt();
        let z = csv
            .lines()
            .skip(1)
            .map(|l| {
                let mut f = l.split(',').map(|x| x.parse::<f64>().unwrap());
                (f.next().unwrap(), f.next().unwrap() / A)
            })
            .find(|(t, _)| *t >= t_ref)
            .unwrap()
            .1;
        assert!(
            ((z - 3.728) / 3.728).abs() < 0.05,
            "{backend:?}: front Z = {z} at T = 2.95"
        );
    }
}

/// An advance much shorter than a step (the piece of a head schedule up to a breakpoint that
/// a sum of output intervals falls just short of) lands in one clamped step and leaves the
/// next advance its usual step count: it once set the GPU's batch estimate to 1e13 steps.
#[test]
fn an_advance_shorter_than_a_step_leaves_the_next_one_its_steps() {
    let scene = dam_break(|_| {});
    for backend in common::backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.01).unwrap();
        let before = sim.steps().unwrap();
        sim.advance_to(0.01 + 1e-15).unwrap();
        let micro = sim.steps().unwrap() - before;
        let clock = std::time::Instant::now();
        sim.advance_to(0.02).unwrap();
        let next = sim.steps().unwrap() - before - micro;
        let wall = clock.elapsed().as_secs_f64();
        eprintln!("{backend:?}: {micro} step(s) for 1e-15 s, then {next} steps in {wall:.2} s");
        assert_eq!(micro, 1, "{backend:?}");
        let bound = (0.01 / scene.rest_dt_bound()).ceil() as u64;
        assert!(next <= 3 * bound, "{backend:?}: {next} steps");
    }
}
