//! Trapped gas and heave: `cases/trapped_gas.json` (the quick condition's column with gas
//! spread through the sand as bubbles of one site) at gas shares giving S_g = 0, 0.1 and 0.18
//! of the pores, the head raised steadily from 0.85 to 1.15 of each one's critical gradient over
//! 1.2 s and, for the ramp's lag, over 2.4 s. Prints for each the total gradient over the sand when its surface
//! has first risen 0.02 dx against i_cr(S_g) = (1 - n)(G_s - 1) - n S_g, the time, and how far
//! the gas rose meanwhile, on the CPU path.
//!
//! `cargo bench --bench trapped_gas [-- --ramp R[,R...]]` (about 7 minutes on 2 cores for the
//! ramps of 1.2 and 2.4 s).

mod common;

use std::time::Instant;

use common::case;
use sph3::observe::observed;
use sph3::state::AIR;
use sph3::{BackendChoice, Simulation};

const N: f64 = 0.7 / 1.7;

fn critical_gradient(s_g: f64) -> f64 {
    (1.0 - N) * (2.65 - 1.0) - N * s_g
}

/// Onset of heave at a gas `share` of the pore sites (S_g about `s_g`), the head ramped over
/// `ramp` s from 0.85 to 1.15 i_cr(s_g) (levels for the body of the sand carrying 0.95 of the
/// head loss, as the case's own).
fn run(share: f64, s_g: f64, ramp: f64) {
    let level = |f: f64| 0.2 + f * critical_gradient(s_g) * 0.13 / 0.95;
    let scene = case("trapped_gas", |v| {
        if share == 0.0 {
            v["bodies"].as_array_mut().unwrap().remove(1);
            v["materials"].as_object_mut().unwrap().remove("gas");
            let observers = v["observers"].as_array_mut().unwrap();
            observers.retain(|o| o["material"] != "gas" && o["kind"] != "gas_saturation");
            observers.retain(|o| o["kind"] != "gas_volume");
        } else {
            v["bodies"][1]["share"] = serde_json::json!(share);
        }
        v["heads"][0]["level"] =
            serde_json::json!([[0.0, 0.2], [0.1, level(0.85)], [0.1 + ramp, level(1.15)]]);
        v["run"]["end_time"] = serde_json::json!(0.1 + ramp);
    });
    let gas = |ps: &[sph3::state::Particle]| {
        let ys: Vec<f64> = (ps.iter().filter(|p| p.phase() == AIR))
            .map(|p| p.pos[1] as f64)
            .collect();
        if ys.is_empty() {
            0.0
        } else {
            ys.iter().sum::<f64>() / ys.len() as f64
        }
    };
    let start = gas(&scene.particles);
    let dx = scene.dx;
    let wall = Instant::now();
    let mut sim = Simulation::new(scene.clone(), BackendChoice::Cpu).unwrap();
    let (mut s_start, mut onset) = (0.0, None);
    let end = 0.1 + ramp;
    let mut k = 0;
    while onset.is_none() && 0.01 * (k as f64) < end {
        k += 1;
        sim.advance_to(0.01 * k as f64).unwrap();
        let state = sim.snapshot().unwrap();
        let t = sim.time();
        if k == 1 && share > 0.0 {
            s_start = observed(&scene, &state, t, "gas_saturation").unwrap();
        }
        if observed(&scene, &state, t, "heave").unwrap() >= 0.02 * dx {
            let i = observed(&scene, &state, t, "gradient").unwrap();
            onset = Some((t, i, (gas(&state.particles) - start) / dx));
        }
    }
    let i_cr = critical_gradient(s_start);
    match onset {
        Some((t, i, rise)) => println!(
            "S_g {s_start:.4}, ramp {ramp} s: onset at t = {t:.2} s, i = {i:.4} = {:.4} i_cr(S_g) \
             ({i_cr:.4}), {:.4} i_cr(0); the gas rose {rise:.3} dx; {} steps in {:.0} s",
            i / i_cr,
            i / critical_gradient(0.0),
            sim.steps().unwrap(),
            wall.elapsed().as_secs_f64()
        ),
        None => println!("S_g {s_start:.4}, ramp {ramp} s: no heave by {end} s"),
    }
}

fn main() {
    // `-- --ramp R[,R...]`: other ramp durations, s.
    let args: Vec<String> = std::env::args().collect();
    let ramps: Vec<f64> = match args.iter().position(|a| a == "--ramp") {
        Some(k) => (args
            .get(k + 1)
            .expect("--ramp needs durations in s")
            .split(','))
        .map(|r| {
            r.parse()
                .expect("--ramp takes durations in s, comma-separated")
        })
        .collect(),
        None => vec![1.2, 2.4],
    };
    for ramp in ramps {
        for (share, s_g) in [(0.0, 0.0), (0.131, 0.099), (0.262, 0.183)] {
            run(share, s_g, ramp);
        }
    }
}
