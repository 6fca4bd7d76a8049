//! Terzaghi's one-dimensional consolidation (`cases/consolidation.json`) at each spacing of
//! `--dx` (default 0.01,0.005,0.0025): the layer's excess pore pressure at relative depths
//! 0.25, 0.5 and 0.9 and its average degree of consolidation U at T_v = 0.05, 0.2, 0.5 and 1,
//! and the settlement at T_v = 2, against the closed form for the model's own storage
//! (`sph3::consolidation`), with the run time. `--slip no_slip` runs it between no-slip walls,
//! `--filter N` with the Eq. (5) filter every N steps (the case's default otherwise), `--c0 C`
//! with the water's sound speed C (its storage n / (rho_w c0^2) follows), and
//! `--svg DIR` writes the isochrones beside Terzaghi's (`consolidation_isochrones.svg`).
//!
//! `cargo bench --bench consolidation [-- --dx D[,D...]] [--slip free|no_slip] [--filter N]
//! [--c0 C] [--backend cpu|gpu] [--svg DIR]` (dx = 5 mm about a minute on 2 CPU cores, 2.5 mm about 8x).

mod common;

use std::time::Instant;

use common::case;
use sph3::consolidation::{Layer, excess, excess_profile, mean_excess};
use sph3::observe::{Select, heave};
use sph3::output::plot::{Scale, Series, svg};
use sph3::state::SOIL;
use sph3::{BackendChoice, Simulation};

/// The case's layer: its depth and width, and the free water's level, m.
const DEPTH: f64 = 0.1;
const WIDTH: f64 = 0.2;
const LEVEL: f64 = 0.2;
/// The relative depths the table reads and the time factors it reads them at.
const ZETAS: [f64; 3] = [0.25, 0.5, 0.9];
const TIME_FACTORS: [f64; 4] = [0.05, 0.2, 0.5, 1.0];
/// The time factor the final settlement is read at (Terzaghi's U = 0.994 there).
const FINAL: f64 = 2.0;

struct Options {
    dxs: Vec<f64>,
    slip: String,
    filter: Option<u32>,
    c0: Option<f64>,
    backend: BackendChoice,
    svg: Option<String>,
}

fn options() -> Options {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value =
        |flag: &str| (args.iter().position(|a| a == flag)).and_then(|k| args.get(k + 1).cloned());
    let dxs = value("--dx").map_or(vec![0.01, 0.005, 0.0025], |s| {
        s.split(',')
            .map(|d| d.parse().expect("--dx takes spacings in m"))
            .collect()
    });
    let backend = match value("--backend").as_deref() {
        Some("gpu") => BackendChoice::Gpu,
        _ => BackendChoice::Cpu,
    };
    Options {
        dxs,
        slip: value("--slip").unwrap_or_else(|| "free".into()),
        filter: value("--filter").map(|s| s.parse().expect("--filter takes a step interval")),
        c0: value("--c0").map(|s| {
            s.parse()
                .expect("--c0 takes the water's sound speed in m/s")
        }),
        backend,
        svg: value("--svg"),
    }
}

/// Every dx / 2 of the layer's depth (dx / 4 to H - dx / 4) and the columns 2h clear of the
/// side walls, every dx.
fn lattice(dx: f64, h: f64) -> (Vec<f64>, Vec<f64>) {
    let depths = (0..(2.0 * DEPTH / dx).round() as usize)
        .map(|k| (k as f64 + 0.5) * dx / 2.0)
        .collect();
    let n = ((WIDTH - 4.0 * h) / dx).round() as usize;
    let columns = (0..=n).map(|k| 2.0 * h + k as f64 * dx).collect();
    (depths, columns)
}

fn run(dx: f64, o: &Options) -> Vec<Series> {
    let scene = case("consolidation", |v| {
        v["particle_spacing"] = serde_json::json!(dx);
        v["walls"][0]["slip"] = serde_json::json!(o.slip);
        if let Some(n) = o.filter {
            v["run"]["density_filter_interval"] = serde_json::json!(n);
        }
        if let Some(c0) = o.c0 {
            v["materials"]["water"]["sound_speed"] = serde_json::json!(c0);
        }
    });
    let layer = Layer::of(&scene, DEPTH).unwrap();
    let p0 = layer.initial_floor_excess();
    println!(
        "\ndx = {} mm, {} walls, {:?}: {} particles; m_v = {:.3e}, S = {:.3e} 1/Pa, B = {:.3}, \
         c_v = {:.3e} m^2/s, initial excess at the floor B gamma' H = {p0:.1} Pa, final \
         settlement {:.3e} m",
        1000.0 * dx,
        o.slip,
        o.backend,
        scene.particles.len(),
        layer.compliance,
        layer.storage,
        layer.skempton_b(),
        layer.c_v(),
        layer.final_settlement()
    );
    let (depths, columns) = lattice(dx, scene.h);
    let probes: Vec<f64> = ZETAS.iter().map(|z| z * DEPTH).collect();
    println!(
        "  {:>5} {:>6} | {:^29} | {:^29} | {:>7} {:>7} | {:>9} {:>9}",
        "T_v",
        "t s",
        "excess / B gamma' H at 0.25, 0.5, 0.9",
        "Terzaghi",
        "U",
        "U ref",
        "settle m",
        "ref m"
    );
    let mut sim = Simulation::new(scene.clone(), o.backend).unwrap();
    let started = Instant::now();
    let mut isochrones = Vec::new();
    let mut worst = (0.0f64, 0.0f64);
    for &tv in TIME_FACTORS.iter().chain([FINAL].iter()) {
        let t = layer.time_at(tv);
        sim.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        let ps = sim.particles().unwrap();
        let at = excess_profile(&scene, &ps, DEPTH, LEVEL, &probes, &columns);
        let profile = excess_profile(&scene, &ps, DEPTH, LEVEL, &depths, &columns);
        let u = layer.degree_of_consolidation(&profile);
        let u_ref = 1.0 - mean_excess(tv);
        let settled = -heave(
            &scene,
            &ps,
            Select::Phase(SOIL),
            [2.0 * scene.h, WIDTH - 2.0 * scene.h],
        );
        let reference: Vec<f64> = ZETAS.iter().map(|&z| excess(z, tv)).collect();
        let fmt = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:>9.4}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        let measured: Vec<f64> = at.iter().map(|a| a / p0).collect();
        println!(
            "  {tv:>5.2} {t:>6.3} | {} | {} | {u:>7.4} {u_ref:>7.4} | {settled:>9.3e} {:>9.3e}",
            fmt(&measured),
            fmt(&reference),
            layer.settlement_since_start(t)
        );
        if tv < FINAL {
            let off = (measured.iter().zip(&reference))
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            worst = (worst.0.max(off), worst.1.max((u - u_ref).abs()));
            isochrones.push(Series {
                label: format!("T_v = {tv}"),
                points: (depths.iter().zip(&profile))
                    .map(|(z, e)| (e / p0, 1.0 - z / DEPTH))
                    .collect(),
            });
            isochrones.push(Series {
                label: format!("Terzaghi {tv}"),
                points: (0..=50)
                    .map(|k| k as f64 / 50.0)
                    .map(|zeta| (excess(zeta, tv), 1.0 - zeta))
                    .collect(),
            });
        } else {
            let b_sf = layer.skempton_b() * layer.final_settlement();
            println!(
                "  settlement since the undrained start {:.4} of B gamma' H^2 / 2M (Terzaghi at \
                 T_v = {FINAL}: {:.4})",
                settled / b_sf,
                layer.settlement_since_start(t) / b_sf
            );
        }
    }
    println!(
        "  largest excess error {:.2} % of B gamma' H, of U {:.2} points; {} steps in {:.0} s",
        100.0 * worst.0,
        100.0 * worst.1,
        sim.steps().unwrap(),
        started.elapsed().as_secs_f64()
    );
    isochrones
}

fn main() {
    let o = options();
    let mut last = Vec::new();
    for &dx in &o.dxs {
        last = run(dx, &o);
    }
    if let Some(dir) = &o.svg {
        let dx = o.dxs.last().unwrap();
        let doc = svg(
            &format!(
                "Consolidation at dx = {} mm: the run's isochrones and Terzaghi's",
                1000.0 * dx
            ),
            "excess / B gamma' H",
            "height / H (1: the drained top)",
            &last,
            [Scale::Linear, Scale::Linear],
        );
        std::fs::create_dir_all(dir).unwrap();
        let path = format!("{dir}/consolidation_isochrones.svg");
        std::fs::write(&path, doc).unwrap();
        println!("wrote {path}");
    }
}
