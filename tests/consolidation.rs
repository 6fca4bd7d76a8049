//! Terzaghi's one-dimensional consolidation (`cases/consolidation.json`, `docs/validation.md`
//! *Consolidation*): the undrained start the case takes, the GPU against the CPU path over its
//! first steps, and the excess pore pressure's drainage against Terzaghi's series on the CPU
//! path (`benches/consolidation.rs` sweeps the spacing).

mod common;

use sph3::Simulation;
use sph3::consolidation::{Layer, excess, excess_profile, mean_excess};
use sph3::state::{SOIL, Soil, WATER};

/// The case's layer depth and the free water's level above the floor, m.
const DEPTH: f64 = 0.1;
const LEVEL: f64 = 0.2;
const G: f64 = 9.81;

/// `initial_stress: undrained` splits the buoyant weight by Skempton's B: each soil particle's
/// stress is (1 - B) of the geostatic state's (the same case taken geostatic) and the pore water
/// on its site carries B gamma' z above hydrostatic, to f32 rounding; the water above the sand
/// keeps its hydrostatic pressure. A scene without water cannot start undrained, and says which
/// field asks it.
#[test]
fn an_undrained_start_splits_the_buoyant_weight_by_skempton_b() {
    let undrained = common::case_with("consolidation", |_| {});
    let geostatic = common::case_with("consolidation", |v| {
        v["materials"]["sand"]["initial_stress"] = serde_json::json!("geostatic");
    });
    let layer = Layer::of(&undrained, DEPTH).unwrap();
    let b = layer.skempton_b();
    assert!((b - 0.743).abs() < 1e-3, "B = {b}");
    let soil = |s: &sph3::Scene| -> Vec<Soil> {
        let set = s.records.iter().find_map(|r| r.get::<Soil>()).unwrap();
        set.to_vec()
    };
    let (su, sg) = (soil(&undrained), soil(&geostatic));
    let (mut soils, mut pores, mut free) = (0, 0, 0);
    for (i, (pu, pg)) in undrained
        .particles
        .iter()
        .zip(&geostatic.particles)
        .enumerate()
    {
        let y = pu.pos[1] as f64;
        if pu.phase() == SOIL {
            for k in 0..4 {
                let want = (1.0 - b) * sg[i].stress[k] as f64;
                assert!(
                    (su[i].stress[k] as f64 - want).abs() <= 1e-6 * want.abs() + 1e-3,
                    "soil at y = {y}: stress {k} {} against {want}",
                    su[i].stress[k]
                );
            }
            soils += 1;
        } else if pu.phase() == WATER {
            let excess = (pu.p - pg.p) as f64;
            let want = if y < DEPTH {
                pores += 1;
                b * layer.buoyant_weight * (DEPTH - y)
            } else {
                free += 1;
                0.0
            };
            assert!(
                (excess - want).abs() < 1e-3,
                "water at y = {y}: excess {excess} Pa against {want}"
            );
            assert!(pu.rho >= pg.rho, "water at y = {y}: density fell");
        }
    }
    assert!(
        soils > 700 && pores > 700 && free > 700,
        "{soils} {pores} {free}"
    );

    let dry = sph3::parse_scene(
        &{
            let path = format!("{}/cases/consolidation.json", env!("CARGO_MANIFEST_DIR"));
            let mut v: serde_json::Value =
                serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
            let bodies = v["bodies"].as_array_mut().unwrap();
            bodies.truncate(1);
            v["materials"].as_object_mut().unwrap().remove("water");
            v.as_object_mut().unwrap().remove("observers");
            v.to_string()
        },
        "dry.json",
    )
    .unwrap_err()
    .to_string();
    assert!(
        dry.contains("materials.sand.initial_stress") && dry.contains("water"),
        "{dry}"
    );
}

/// The GPU runs the case's first 0.01 s (about 80 steps, the drainage begun) against the CPU
/// path from the same start: pressures within 1e-3 of rho_w g (H + H_w), positions within
/// 1e-3 dx, velocities within 1e-3 sqrt(g H).
#[test]
fn the_gpu_drains_the_layer_as_the_cpu_path_does() {
    let scene = common::case_with("consolidation", |_| {});
    common::assert_gpu_window(
        &scene,
        0.01,
        "consolidation",
        1000.0 * G * LEVEL,
        (G * DEPTH).sqrt(),
    );
}

/// The case at dx = 5 mm on the CPU path to T_v = 2: the excess pore pressure at relative
/// depths 0.25, 0.5 and 0.9 (each the mean over the layer's width 2h clear of the walls) within
/// 5 % of the initial excess at the floor, B gamma' H, of Terzaghi's series for the model's own
/// storage at T_v = 0.05, 0.2, 0.5 and 1. Printed beside it, not yet within their bands (the
/// Eq. (5) filter's smoothing of the pore water's pressure, `docs/validation.md`
/// *Consolidation*): the average degree of consolidation U (from the mean excess over 40
/// depths) against Terzaghi's (3 points), and the settlement since the undrained start (the
/// surface 2h clear of the walls) against Terzaghi's (2 %), at those and at T_v = 2.
#[test]
fn the_excess_drains_as_terzaghi_s_series() {
    let scene = common::case_with("consolidation", |_| {});
    let layer = Layer::of(&scene, DEPTH).unwrap();
    let p0 = layer.initial_floor_excess();
    let h = scene.h;
    let columns: Vec<f64> = (0..)
        .map(|k| 2.0 * h + k as f64 * scene.dx)
        .take_while(|&x| x <= 0.2 - 2.0 * h + 1e-9)
        .collect();
    let zetas = [0.25, 0.5, 0.9];
    let depths: Vec<f64> = zetas.iter().map(|z| z * DEPTH).collect();
    let profile: Vec<f64> = (0..40).map(|k| (k as f64 + 0.5) * DEPTH / 40.0).collect();
    let mut sim = Simulation::new(scene.clone(), sph3::BackendChoice::Cpu).unwrap();
    let (mut worst, mut worst_u, mut worst_s) = (0.0f64, 0.0f64, 0.0f64);
    for tv in [0.05, 0.2, 0.5, 1.0, 2.0] {
        let t = layer.time_at(tv);
        sim.advance_to(t).unwrap_or_else(|e| panic!("t = {t}: {e}"));
        let ps = sim.particles().unwrap();
        let settled = -sph3::observe::heave(
            &scene,
            &ps,
            sph3::observe::Select::Phase(SOIL),
            [2.0 * h, 0.2 - 2.0 * h],
        );
        let s_off = settled / layer.settlement_since_start(t) - 1.0;
        worst_s = worst_s.max(s_off.abs());
        if tv > 1.0 {
            eprintln!(
                "T_v = {tv}: settlement {:+.2} % of Terzaghi's",
                100.0 * s_off
            );
            break;
        }
        let at = excess_profile(&scene, &ps, DEPTH, LEVEL, &depths, &columns);
        let all = excess_profile(&scene, &ps, DEPTH, LEVEL, &profile, &columns);
        let u = layer.degree_of_consolidation(&all);
        let u_ref = 1.0 - mean_excess(tv);
        let reference: Vec<f64> = zetas.iter().map(|&z| excess(z, tv)).collect();
        eprintln!(
            "T_v = {tv}: excess / B gamma' H {:.4?} (Terzaghi {:.4?}); U {u:.4} ({u_ref:.4}); \
             settlement {:+.2} % of Terzaghi's",
            at.iter().map(|a| a / p0).collect::<Vec<_>>(),
            reference,
            100.0 * s_off
        );
        for (a, r) in at.iter().zip(&reference) {
            let off = (a / p0 - r).abs();
            worst = worst.max(off);
            assert!(
                off < 0.05,
                "T_v = {tv}: excess {:.4} against {r:.4} of B gamma' H",
                a / p0
            );
        }
        worst_u = worst_u.max((u - u_ref).abs());
    }
    eprintln!(
        "largest errors: excess {:.2} % of B gamma' H, U {:.2} points, settlement {:.2} %",
        100.0 * worst,
        100.0 * worst_u,
        100.0 * worst_s
    );
}
