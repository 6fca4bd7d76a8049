//! Seepage failure around a sheet pile (`cases/sheet_pile.json`, the paper's Figs. 16-18) against
//! the Laplace solution on the same box and Terzaghi's prism criterion from it
//! (`sph3::laplace`, VALIDATION.md section 4). The pile is the cases' thin wall, 5 mm of steel
//! with its downstream face at x = 0.40 m, at every spacing.
//!
//! `ramp` (default): the case's schedule, its steps scaled to the prism criterion h_T of the
//! 5 mm pile: 0.5 h_T held 1 s, then 0.7, 0.8, 0.9 (held 1 s), 0.95, 1.0, 1.05 and 1.1 h_T
//! (0.5 s each), each step reached in 0.1 s. Prints, at the end of each hold, the heave, the
//! exit gradient, the soil and water speed and the pore pressure at the tensiometer point, and
//! the onset of failure as the experiment saw it: the first hold at whose end the soil at the
//! tensiometer point moves faster than 10x its seepage creep at the end of the 0.5 h_T hold,
//! with the heave still growing over the hold's second half; at the end of the first hold the
//! pore pressures against the Laplace solution at every lattice point of the sand 2h from the
//! walls and the pile. `--svg DIR` writes the ramp's time series (`sheet_pile_ramp.svg`), the
//! heave, exit gradient and soil speed against the head loss (`sheet_pile_heave.svg`) and
//! pictures of the end state (`sheet_pile_{speed,pressure,shear_strain_rate}.png`) there.
//!
//! `holds`: h / h_T = 0.8, 0.9, 1.0 and 1.1 (or those `--heads 1.1,1.4` gives) each from rest
//! (reached in 0.3 s, held to 1.5 s or the `--until` time), printing heave and speed at 1.5 s
//! and every 0.5 s after.
//!
//! The sand's model can be varied: `--law kozeny_carman` (its `conductivity_law`),
//! `--dilatancy DEG` (its dilatancy angle).
//!
//! `cargo bench --bench sheet_pile -- [ramp|holds] [--dx 0.01] [--backend cpu|gpu] [--svg DIR]
//! [--heads F,F] [--until T] [--law LAW] [--dilatancy DEG]` (dx = 10 mm: the ramp about 25
//! minutes on 2 CPU cores; dx = 5 mm about 8x that).

mod common;

use std::time::Instant;

use common::case;
use sph3::case::{Quantity, Scene};
use sph3::laplace::{Seepage, SheetPileBox, largest_exit_gradient, pressure_error};
use sph3::observe::{Select, observed, probe};
use sph3::output::plot::{Scale, Series, svg};
use sph3::output::render::{render, write_png};
use sph3::snapshot::Snapshot;
use sph3::state::{Particle, SOIL, WATER};
use sph3::{BackendChoice, Simulation};

const I_CR: f64 = 1.65 / 1.7;
const WIDTH: f64 = 0.8;
const SAND_TOP: f64 = 0.3;
const TIP: f64 = 0.2;
const PILE_FACE: f64 = 0.4;
const PILE_THICKNESS: f64 = 0.005;
const DOWNSTREAM_LEVEL: f64 = 0.48;
const TENSIOMETER: [f64; 2] = [0.45, 0.2];
/// The closed reservoirs' pressurisation, Pa (their levels stand 0.10 m above the heads).
const RESERVOIR_OFFSET: f64 = 981.0;

/// The pile as the cases give it: 5 mm thick, its downstream face at `PILE_FACE` (at every
/// spacing; `dx` only for the callers' symmetry).
fn geometry(_dx: f64) -> SheetPileBox {
    SheetPileBox {
        width: WIDTH,
        depth: SAND_TOP,
        pile: [PILE_FACE - PILE_THICKNESS, PILE_FACE],
        tip: TIP,
    }
}

/// The sand's model where it differs from the case's.
#[derive(Clone, Default)]
struct Variant {
    law: Option<String>,
    dilatancy: Option<f64>,
}

/// The case at spacing `dx` with the upstream level on `schedule` ([t, h] with h the head loss).
fn scene(dx: f64, schedule: &[[f64; 2]], variant: &Variant) -> Scene {
    let g = geometry(dx);
    case("sheet_pile", |v| {
        v["particle_spacing"] = serde_json::json!(dx);
        if let Some(law) = &variant.law {
            v["materials"]["sand"]["conductivity_law"] = serde_json::json!(law);
        }
        if let Some(psi) = variant.dilatancy {
            v["materials"]["sand"]["dilatancy_angle"] = serde_json::json!(psi);
        }
        let levels: Vec<[f64; 2]> = (schedule.iter())
            .map(|&[t, h]| [t, DOWNSTREAM_LEVEL + h])
            .collect();
        v["heads"][0]["level"] = serde_json::json!(levels);
        v["run"]["end_time"] = serde_json::json!(schedule.last().unwrap()[0]);
        for o in v["observers"].as_array_mut().unwrap() {
            match o["name"].as_str() {
                Some("heave") => o["span"] = serde_json::json!([g.pile[1], g.pile[1] + 0.1]),
                Some("exit_gradient") => {
                    o["between"] = serde_json::json!([SAND_TOP - 2.0 * dx, SAND_TOP]);
                    o["span"] = serde_json::json!([g.pile[1], g.pile[1] + 2.0 * dx]);
                }
                _ => {}
            }
        }
    })
}

/// Steps to `fractions` of `h_t`, each reached in `rise` and held for its hold.
fn schedule(h_t: f64, steps: &[(f64, f64)], rise: f64) -> (Vec<[f64; 2]>, Vec<(f64, f64)>) {
    let (mut points, mut ends, mut t) = (vec![[0.0, 0.0]], Vec::new(), 0.0);
    for (k, &(f, hold)) in steps.iter().enumerate() {
        t += if k == 0 { 2.0 * rise } else { rise };
        points.push([t, f * h_t]);
        t += hold;
        points.push([t, f * h_t]);
        ends.push((t, f));
    }
    (points, ends)
}

/// The readings of one snapshot.
#[derive(Clone, Copy)]
struct Reading {
    t: f64,
    h: f64,
    heave: f64,
    exit: f64,
    soil_speed: f64,
    water_speed: f64,
    p: f64,
    /// The largest porosity 1 - rho / rho_s of the sand beside the pile downstream (x within D
    /// of its face, y above the tip's level less D / 2).
    loosest: f64,
}

fn read(scene: &Scene, state: &Snapshot, t: f64) -> Reading {
    let ps = &state.particles;
    Reading {
        t,
        h: observed(scene, state, t, "head_loss").unwrap(),
        heave: observed(scene, state, t, "heave").unwrap(),
        exit: observed(scene, state, t, "exit_gradient").unwrap(),
        soil_speed: probe(scene, ps, Select::Phase(SOIL), Quantity::Speed, TENSIOMETER),
        water_speed: probe(
            scene,
            ps,
            Select::Phase(WATER),
            Quantity::Speed,
            TENSIOMETER,
        ),
        p: probe(
            scene,
            ps,
            Select::Phase(WATER),
            Quantity::Pressure,
            TENSIOMETER,
        ),
        loosest: loosest(scene, ps),
    }
}

fn loosest(scene: &Scene, ps: &[Particle]) -> f64 {
    let seepage = scene.first_of(SOIL).and_then(|m| m.soil?.seepage);
    let rho_s = seepage.expect("a saturated sand").grain_density;
    let face = geometry(scene.dx).pile[1];
    let beside = |p: &&Particle| {
        let [x, y] = [p.pos[0] as f64, p.pos[1] as f64];
        p.phase() == SOIL && (face..face + 0.1).contains(&x) && y > TIP - 0.05
    };
    (ps.iter().filter(beside)).fold(0.0, |n, p| n.max(1.0 - p.rho as f64 / rho_s))
}

fn ramp(dx: f64, backend: BackendChoice, svg_dir: Option<&str>, variant: &Variant) {
    let laplace = Seepage::solve(geometry(dx), 0.0025);
    let h_t = laplace.critical_head_loss(I_CR);
    let steps = [
        (0.5, 1.0),
        (0.7, 0.5),
        (0.8, 0.5),
        (0.9, 1.0),
        (0.95, 0.5),
        (1.0, 0.5),
        (1.05, 0.5),
        (1.1, 0.5),
    ];
    let (points, ends) = schedule(h_t, &steps, 0.1);
    let scene = scene(dx, &points, variant);
    println!(
        "sheet pile, dx = {dx} m ({} moving particles), {backend:?}: Terzaghi's prism on this box \
         (pile {:.0} mm thick) h_T = {h_t:.4} m = {:.3} i_cr D; Laplace exit gradient at the \
         pile {:.3} h / m",
        scene.moving_count(),
        1000.0 * PILE_THICKNESS,
        h_t / (I_CR * 0.1),
        laplace.exit_gradient(geometry(dx).pile[1] + dx, 2.0 * dx)
    );
    let mut sim = Simulation::new(scene.clone(), backend).unwrap();
    let (start, mut series, mut onset) = (Instant::now(), Vec::new(), None::<Reading>);
    // The soil's creep at the end of the first hold, and each hold's heave at its middle.
    let mut creep = f64::NAN;
    let mut mid_heave = f64::NAN;
    let end = points.last().unwrap()[0];
    let mut next_end = 0;
    println!(
        "h/h_T  t (s)  heave (dx)  exit i/i_cr  v_soil (m/s)  v_water (m/s)  p (Pa)  largest n"
    );
    let mut k = 1;
    loop {
        let t = (0.01 * k as f64).min(end);
        k += 1;
        if let Err(e) = sim.advance_to(t) {
            println!("stopped at t = {:.3} s: {e}", sim.time());
            break;
        }
        let state = sim.snapshot().unwrap();
        let r = read(&scene, &state, t);
        series.push(r);
        if next_end < ends.len() {
            let (end_t, hold) = (ends[next_end].0, steps[next_end].1);
            if (t - (end_t - 0.5 * hold)).abs() < 5e-3 {
                mid_heave = r.heave;
            }
        }
        if next_end < ends.len() && t >= ends[next_end].0 - 1e-9 {
            if next_end == 0 {
                creep = r.soil_speed;
            } else if onset.is_none() && r.soil_speed > 10.0 * creep && r.heave > mid_heave {
                onset = Some(r);
                println!(
                    "onset at the end of the {:.2} h_T hold (h = {:.4} m): the soil at the \
                     tensiometer point at {:.2e} m/s, {:.0}x its creep at 0.5 h_T; heave {:.3} \
                     dx, {:+.3} dx over the hold's second half; pore pressure there {:.0} Pa \
                     ({:.0} Pa against a free surface 0.08 m above the sand)",
                    ends[next_end].1,
                    r.h,
                    r.soil_speed,
                    r.soil_speed / creep,
                    r.heave / dx,
                    (r.heave - mid_heave) / dx,
                    r.p,
                    r.p - RESERVOIR_OFFSET
                );
            }
            println!(
                "{:5.2}  {t:5.2}  {:10.3}  {:11.3}  {:12.2e}  {:13.2e}  {:6.0}  {:9.4}",
                ends[next_end].1,
                r.heave / dx,
                r.exit / I_CR,
                r.soil_speed,
                r.water_speed,
                r.p,
                r.loosest
            );
            if next_end == 0 {
                // The flow before failure.
                let ps = &state.particles;
                let (max, rms, n) =
                    pressure_error(&laplace, &scene, ps, [r.h, DOWNSTREAM_LEVEL], 2.0 * scene.h);
                let (x_max, i_max, i_pile) = largest_exit_gradient(&laplace, &scene, ps);
                println!(
                    "       pore pressure against Laplace at {n} points 2h clear: max {:.2} %, \
                     RMS {:.2} % of rho_w g h; downstream exit gradient largest at x = {x_max:.3} \
                     ({:.3} i_cr; at the pile {:.3} i_cr)",
                    100.0 * max,
                    100.0 * rms,
                    i_max / I_CR,
                    i_pile / I_CR
                );
            }
            next_end += 1;
        }
        if t >= end {
            break;
        }
    }
    if onset.is_none() {
        println!("no onset: the ground stood through the schedule");
    }
    println!(
        "wall time {:.0} s for {:.2} s simulated",
        start.elapsed().as_secs_f64(),
        sim.time()
    );
    if let Some(dir) = svg_dir {
        // The paper's Figs. 9, 17 and 18 at the end of the ramp: speed, pore pressure and the
        // soil's shear strain rate.
        let state = sim.snapshot().unwrap();
        for field in ["speed", "pressure", "shear_strain_rate"] {
            let img = render(&scene, &state, field, sim.time(), 800);
            let path = format!("{dir}/sheet_pile_{field}.png");
            write_png(std::path::Path::new(&path), &img).unwrap();
            println!("wrote {path}");
        }
        let line = |label: &str, f: &dyn Fn(&Reading) -> f64, x: &dyn Fn(&Reading) -> f64| Series {
            label: label.into(),
            points: series.iter().map(|r| (x(r), f(r))).collect(),
        };
        let time = |r: &Reading| r.t;
        let ramp = svg(
            &format!(
                "Sheet pile, dx = {} mm: head ramp and response",
                1000.0 * dx
            ),
            "t (s)",
            "value",
            &[
                line("h / h_T", &|r| r.h / h_t, &time),
                line("heave (mm)", &|r| 1000.0 * r.heave, &time),
                line("exit gradient / i_cr", &|r| r.exit / I_CR, &time),
                line("soil speed (mm/s)", &|r| 1000.0 * r.soil_speed, &time),
            ],
            [Scale::Linear, Scale::Linear],
        );
        let head = |r: &Reading| r.h / h_t;
        let against = svg(
            &format!("Sheet pile, dx = {} mm: against the head loss", 1000.0 * dx),
            "h / h_T",
            "value",
            &[
                line("heave (mm)", &|r| 1000.0 * r.heave, &head),
                line("exit gradient / i_cr", &|r| r.exit / I_CR, &head),
                line("soil speed (mm/s)", &|r| 1000.0 * r.soil_speed, &head),
            ],
            [Scale::Linear, Scale::Linear],
        );
        for (name, doc) in [
            ("sheet_pile_ramp.svg", ramp),
            ("sheet_pile_heave.svg", against),
        ] {
            let path = format!("{dir}/{name}");
            std::fs::write(&path, doc).unwrap();
            println!("wrote {path}");
        }
    }
}

fn holds(dx: f64, backend: BackendChoice, heads: &[f64], variant: &Variant, until: f64) {
    let h_t = Seepage::solve(geometry(dx), 0.0025).critical_head_loss(I_CR);
    println!("sheet pile, dx = {dx} m, {backend:?}: held heads from rest, h_T = {h_t:.4} m");
    println!("h/h_T  t (s)  heave (dx)  v_soil (m/s)  v_water (m/s)  p (Pa)  largest n  wall (s)");
    for &f in heads {
        let points = [[0.0, 0.0], [0.3, f * h_t], [until, f * h_t]];
        let scene = scene(dx, &points, variant);
        let start = Instant::now();
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        // Read at 1.5 s, then every 0.5 s to the end of a longer hold.
        let mut t = 1.5_f64.min(until);
        loop {
            if let Err(e) = sim.advance_to(t) {
                println!("{f:5.2}  stopped at t = {:.3} s: {e}", sim.time());
                break;
            }
            let state = sim.snapshot().unwrap();
            let r = read(&scene, &state, t);
            println!(
                "{f:5.2}  {t:5.2}  {:10.3}  {:12.2e}  {:13.2e}  {:6.0}  {:9.4}  {:8.0}",
                r.heave / dx,
                r.soil_speed,
                r.water_speed,
                r.p,
                r.loosest,
                start.elapsed().as_secs_f64()
            );
            if t >= until - 1e-9 {
                break;
            }
            t = (t + 0.5).min(until);
        }
    }
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let value =
        |flag: &str| (args.iter().position(|a| a == flag)).and_then(|k| args.get(k + 1).cloned());
    let dx: f64 = value("--dx").map_or(0.01, |v| v.parse().expect("--dx"));
    let backend = match value("--backend").as_deref() {
        Some("gpu") => BackendChoice::Gpu,
        _ => BackendChoice::Cpu,
    };
    let variant = Variant {
        law: value("--law"),
        dilatancy: value("--dilatancy").map(|v| v.parse().expect("--dilatancy")),
    };
    let heads: Vec<f64> = value("--heads").map_or(vec![0.8, 0.9, 1.0, 1.1], |v| {
        v.split(',').map(|f| f.parse().expect("--heads")).collect()
    });
    if args.iter().any(|a| a == "holds") {
        let until = value("--until").map_or(1.5, |v| v.parse().expect("--until"));
        holds(dx, backend, &heads, &variant, until);
    } else {
        ramp(dx, backend, value("--svg").as_deref(), &variant);
    }
}
