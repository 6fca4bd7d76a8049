//! Self-weight consolidation of a saturated layer against Terzaghi, with the model's own
//! storage: the sand of `cases/submerged_layer.json`, 0.1 m deep under 0.1 m of water, E = 1 MPa,
//! started with zero effective stress. Undrained at first, the skeleton's buoyant weight goes to
//! the pore water in the ratio B = m_v / (m_v + S) (m_v = 1 / M, S = n / (rho_w c0^2), the weakly
//! compressible pore water's storage per unit volume); the excess then drains through the top with
//! c_v = k / (gamma_w (m_v + S)). Prints the excess pore pressure at 0.09 m depth and the
//! settlement against the closed form at each time, for the water's delta-SPH coefficient as
//! the case has it and as given (`-- --delta 0.02 0`), on the CPU path.
//!
//! `cargo bench --bench consolidation [-- --delta D ...] [--no-filter]` (about 40 s a run).

mod common;

use std::f64::consts::PI;

use common::{G, case};
use sph3::case::Quantity;
use sph3::observe::{Select, heave, probe};
use sph3::state::{SOIL, WATER};
use sph3::{BackendChoice, Simulation};

const DEPTH: f64 = 0.1;
const WATER_TOP: f64 = 0.2;
const N: f64 = 0.412;
const RHO_S: f64 = 2650.0;
const RHO_W: f64 = 1000.0;
const K: f64 = 2e-4;
const E: f64 = 1e6;
const NU: f64 = 0.3;
/// Depth of the pore-pressure probe, as a fraction of the layer.
const PROBE: f64 = 0.9;

/// The terms of Terzaghi's series for an initial excess growing linearly with depth to 1 at the
/// floor: (M, A_m), M = (2m + 1) pi / 2, A_m = 2 int_0^1 zeta sin(M zeta) d zeta.
fn terms() -> impl Iterator<Item = (f64, f64)> {
    (0..400).map(|m| {
        let mm = (2 * m + 1) as f64 * PI / 2.0;
        (mm, 2.0 * (mm.sin() - mm * mm.cos()) / (mm * mm))
    })
}

/// Terzaghi's excess pore pressure at relative depth `zeta` (0 at the drained top, 1 at the
/// impermeable floor) at time factor `t`: sum of A_m sin(M zeta) exp(-M^2 t).
fn terzaghi(zeta: f64, t: f64) -> f64 {
    terms()
        .map(|(mm, a)| a * (mm * zeta).sin() * (-mm * mm * t).exp())
        .sum()
}

/// Terzaghi's mean excess over the layer, relative to its initial mean (1/2).
fn terzaghi_mean(t: f64) -> f64 {
    terms()
        .map(|(mm, a)| a / mm * (-mm * mm * t).exp())
        .sum::<f64>()
        / 0.5
}

fn run(delta: Option<f64>, filter: bool) {
    let scene = case("submerged_layer", |v| {
        let sand = &mut v["materials"]["sand"];
        sand["youngs_modulus"] = serde_json::json!(E);
        sand["poisson_ratio"] = serde_json::json!(NU);
        sand["initial_stress"] = serde_json::json!("zero");
        v["bodies"][0]["rectangle"]["max"][1] = serde_json::json!(DEPTH);
        v["bodies"][1]["rectangle"]["max"][1] = serde_json::json!(WATER_TOP);
        v["walls"][0]["tank"]["max"][1] = serde_json::json!(WATER_TOP + 0.03);
        v["domain"]["max"][1] = serde_json::json!(WATER_TOP + 0.06);
        if let Some(d) = delta {
            v["materials"]["water"]["delta"] = serde_json::json!(d);
        }
        if !filter {
            v["run"]["density_filter_interval"] = serde_json::json!(0);
        }
    });
    let water = scene.first_of(WATER).unwrap();
    let gamma_b = (1.0 - N) * (RHO_S - RHO_W) * G;
    let m = E * (1.0 - NU) / ((1.0 + NU) * (1.0 - 2.0 * NU));
    let (m_v, s) = (1.0 / m, N / (RHO_W * water.c0 * water.c0));
    let b = m_v / (m_v + s);
    let c_v = K / (RHO_W * G * (m_v + s));
    let settlement = m_v * gamma_b * DEPTH * DEPTH / 2.0;
    println!(
        "\ndelta = {}, Eq. (5) filter {}: m_v = {m_v:.2e}, S = {s:.2e} 1/Pa, B = {b:.3}, c_v = \
         {c_v:.2e} m^2/s, final settlement gamma' H^2 / 2M = {settlement:.3e} m",
        water.delta,
        if filter { "on" } else { "off" }
    );
    println!(
        "  {:>5} {:>6} {:>14} {:>14} {:>14} {:>14}",
        "t s", "T", "excess Pa", "Terzaghi Pa", "settlement m", "Terzaghi m"
    );
    let mut sim = Simulation::new(scene.clone(), BackendChoice::Cpu).unwrap();
    let point = [0.2, DEPTH * (1.0 - PROBE)];
    let hydrostatic = RHO_W * G * (WATER_TOP - point[1]);
    let span = [0.05, 0.35];
    for k in 1..=15 {
        let t = 0.1 * k as f64;
        sim.advance_to(t).unwrap();
        let ps = sim.particles().unwrap();
        let excess =
            probe(&scene, &ps, Select::Phase(WATER), Quantity::Pressure, point) - hydrostatic;
        let settled = -heave(&scene, &ps, Select::Phase(SOIL), span);
        let tf = c_v * t / (DEPTH * DEPTH);
        let u = b * gamma_b * DEPTH * terzaghi(PROBE, tf);
        let s_pred = settlement * (1.0 - b * terzaghi_mean(tf));
        println!("  {t:>5.1} {tf:>6.3} {excess:>14.1} {u:>14.1} {settled:>14.3e} {s_pred:>14.3e}");
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let filter = !args.iter().any(|a| a == "--no-filter");
    let deltas: Vec<f64> = (args.iter().skip_while(|a| *a != "--delta").skip(1))
        .map_while(|a| a.parse().ok())
        .collect();
    if deltas.is_empty() {
        run(None, filter);
    }
    for d in deltas {
        run(Some(d), filter);
    }
}
