//! Layered ground: several materials of one kind in a scene (two soils in series and side by
//! side, two waters), against the closed forms of each layer and the Laplace solution with a
//! conductivity per layer.

mod common;

use sph3::case::Quantity;
use sph3::laplace::{Seepage, SheetPileBox, pressure_error};
use sph3::observe::{Select, front, observed, probe, stress_at, surface_height, toe};
use sph3::state::{Particle, SOIL, Soil, WATER};
use sph3::{Scene, Simulation};

const RHO_W: f64 = 1000.0;
const G: f64 = 9.81;

/// The id and tag of the material named `name`.
fn material(scene: &Scene, name: &str) -> (u32, u32) {
    let m = (scene.materials.iter())
        .find(|m| m.name == name)
        .unwrap_or_else(|| panic!("no material `{name}`"));
    (m.id, m.tag())
}

/// A saturated soil's buoyant unit weight (1 - n) (rho_s - rho_w) g, N/m^3.
fn buoyant_weight(scene: &Scene, name: &str) -> f64 {
    let m = &scene.materials[material(scene, name).0 as usize];
    let s = m.soil.and_then(|s| s.seepage).expect("a saturated soil");
    (1.0 - s.porosity) * (s.grain_density - RHO_W) * G
}

/// A saturated soil's hydraulic conductivity, m/s.
fn conductivity(scene: &Scene, name: &str) -> f64 {
    let m = &scene.materials[material(scene, name).0 as usize];
    m.soil
        .and_then(|s| s.seepage)
        .expect("saturated")
        .conductivity
}

/// Mean piezometric head p / (rho_w g) + y of the water across the column's width at `y`.
fn mean_head(scene: &Scene, ps: &[Particle], width: f64, y: f64) -> f64 {
    let xs: Vec<f64> = (0..10).map(|k| (k as f64 + 0.5) * width / 10.0).collect();
    let heads = xs.iter().map(|&x| {
        probe(scene, ps, Select::Phase(WATER), Quantity::Pressure, [x, y]) / (RHO_W * G) + y
    });
    heads.sum::<f64>() / xs.len() as f64
}

/// Least-squares line h = a + b y through the heads at `ys`: (a, b).
fn line(ys: &[f64], hs: &[f64]) -> (f64, f64) {
    let n = ys.len() as f64;
    let (my, mh) = (ys.iter().sum::<f64>() / n, hs.iter().sum::<f64>() / n);
    let b = (ys.iter().zip(hs))
        .map(|(y, h)| (y - my) * (h - mh))
        .sum::<f64>()
        / ys.iter().map(|y| (y - my) * (y - my)).sum::<f64>();
    (mh - b * my, b)
}

/// Heights from `lo` to `hi` in steps of `step`.
fn heights(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let n = ((hi - lo) / step).round() as usize;
    (0..=n).map(|k| lo + k as f64 * step).collect()
}

/// Upward seepage through two sands in series, k and k / 10, each 0.06 m between the inlet and
/// the free water (`cases/layered_column.json`), at t = 0.6 s: the flux through each layer
/// within 2 % of the series law q = dh / (L1 / k1 + L2 / k2), dh the head lost between the
/// inlet's top and the sand's surface (the lines fitted to each layer's heads, 2h clear of its
/// ends, taken there); the head piecewise linear, the two lines crossing within dx of the
/// interface, the Toyoura sand's gradient within 2 % of q / k2; no heave. The coarse sand's own
/// gradient (0.047, a head drop of 2.8 mm across it) is printed, not checked: the 2 cm of its
/// line clear of its ends read it 8 % high, as the same sand alone reads its gradient at that
/// size (7.5 % high at i = 0.043, right at i = 0.44: a bias of 0.003 in i). The case runs
/// without the Eq. (5) filter (its description says why: with it the two layers' fluxes are 20 %
/// apart).
#[test]
fn seepage_through_two_layers_follows_the_series_law() {
    let scene = common::case_with("layered_column", |_| {});
    let (width, inlet, interface, surface) = (0.1, 0.02, 0.08, 0.14);
    let (k1, k2) = (
        conductivity(&scene, "coarse"),
        conductivity(&scene, "toyoura"),
    );
    let level = scene.heads[0].schedule[0][1];
    let v_scale = G * level / scene.first_of(WATER).unwrap().c0;
    common::assert_gpu_window(&scene, 0.02, "layered column", RHO_W * G * level, v_scale);
    let clear = 2.0 * scene.h;
    for backend in common::validation_backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(COLUMN_END)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let state = sim.snapshot().unwrap();
        let ps = &state.particles;
        let t = sim.time();
        let fit = |lo: f64, hi: f64| {
            let ys = heights(lo, hi, 0.5 * scene.dx);
            let hs: Vec<f64> = ys
                .iter()
                .map(|&y| mean_head(&scene, ps, width, y))
                .collect();
            line(&ys, &hs)
        };
        // Each layer's line clear of the inlet's held water, the interface and the surface by
        // the probes' support 2h.
        let (a1, b1) = fit(inlet + clear, interface - clear);
        let (a2, b2) = fit(interface + clear, surface - clear);
        let dh = (a1 + b1 * inlet) - (a2 + b2 * surface);
        let series = dh / ((interface - inlet) / k1 + (surface - interface) / k2);
        let q1 = observed(&scene, &state, t, "flux_coarse").unwrap();
        let q2 = observed(&scene, &state, t, "flux_toyoura").unwrap();
        let crossing = (a2 - a1) / (b1 - b2);
        let heave = observed(&scene, &state, t, "heave").unwrap();
        let off = |a: f64, b: f64| a / b - 1.0;
        eprintln!(
            "{backend:?}: dh = {dh:.4} m, series flux {series:.4e} m/s; coarse: q = {q1:.4e} \
             ({:+.2} %), gradient {:.4} (q / k1 {:+.2} %); \
             toyoura: q = {q2:.4e} ({:+.2} %), gradient {:.4} ({:.3} i_cr, q / k2 {:+.2} %); the \
             lines cross at y = {crossing:.4} m (the interface at {interface}); heave {:.3} dx",
            100.0 * off(q1, series),
            -b1,
            100.0 * off(-b1, q1 / k1),
            100.0 * off(q2, series),
            -b2,
            -b2 / 0.971,
            100.0 * off(-b2, q2 / k2),
            heave / scene.dx
        );
        for q in [q1, q2] {
            assert!(
                off(q, series).abs() <= 0.02,
                "{backend:?}: flux {q:e} against the series law's {series:e}"
            );
        }
        assert!(
            off(-b2, q2 / k2).abs() <= 0.02,
            "{backend:?}: the Toyoura sand's gradient {} against q / k2 = {}",
            -b2,
            q2 / k2
        );
        assert!(
            (0.45..0.55).contains(&(-b2 / 0.971)),
            "{backend:?}: i2 = {}",
            -b2
        );
        assert!(
            (crossing - interface).abs() <= scene.dx,
            "{backend:?}: the head's lines cross at y = {crossing}"
        );
        assert!(heave.abs() < 0.05 * scene.dx, "{backend:?}: heave {heave}");
    }
}

/// How long the layered column runs, s: steady from about 0.2 s.
const COLUMN_END: f64 = 0.6;

/// Two soils of different density and stiffness under still water (`cases/layered_ground.json`)
/// at t = 0.1 s: sigma'_yy as the soil's probes read it (Shepard-interpolated, as the case's
/// observers do) at stations through both layers against the buoyant weight of the layers
/// above, -sum gamma'_i t_i, within 2 % of its value at the floor; each particle's within 2 %
/// away from the interface, the floor and the walls by 4h (nearer, the collocated stress
/// carries a row-to-row oscillation, a zero-energy mode that the floor excites in a single soil
/// too: both are printed); the pore water hydrostatic within 1 % of rho_w g H_w; and nothing
/// slips or flows at the interface: the two layers' particles within 2h of it move alike (their
/// mean horizontal displacements within 0.01 dx), and soil and water there are at rest as a tank
/// at rest is (below 1e-3 sqrt(g H_w), VALIDATION.md section 2). The GPU runs the first 5 ms
/// against the CPU path.
#[test]
fn layered_ground_carries_the_weight_of_each_layer() {
    let scene = common::case_with("layered_ground", |_| {});
    let (width, interface, top, water_top) = (0.4, 0.1, 0.2, 0.3);
    let (g_dense, g_loose) = (
        buoyant_weight(&scene, "dense"),
        buoyant_weight(&scene, "loose"),
    );
    let expected = |y: f64| {
        if y >= interface {
            -g_loose * (top - y)
        } else {
            -g_loose * (top - interface) - g_dense * (interface - y)
        }
    };
    let scale = -expected(0.0);
    let (dense_id, dense) = material(&scene, "dense");
    let (loose_id, loose) = material(&scene, "loose");
    let reach = 2.0 * scene.h;
    let within = |p: &Particle, clear: f64| {
        let (x, y) = (p.pos[0] as f64, p.pos[1] as f64);
        x >= clear && x <= width - clear && y >= clear && y <= top - clear
    };
    let near_interface = |p: &Particle, by: f64| ((p.pos[1] as f64) - interface).abs() < by;
    let p_scale = RHO_W * G * water_top;
    // The GPU window is short: lavapipe runs this scene at a tenth of the CPU path's rate.
    common::assert_gpu_window(&scene, 0.005, "layered ground", p_scale, (G * top).sqrt());
    for backend in common::validation_backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.1)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let state = sim.snapshot().unwrap();
        let (ps, soil) = (&state.particles, state.records::<Soil>().unwrap());
        // The probes: stations across the middle of the box, every dx of height 2h clear of the
        // floor and the surface, each read from its own layer's soil.
        let mut probe_worst = (0.0f64, 0.0);
        for x in [0.1, 0.2, 0.3] {
            for y in heights(reach, top - reach, scene.dx) {
                let id = if y < interface { dense_id } else { loose_id };
                let syy = stress_at(&scene, ps, soil, Select::Material(id), 1, [x, y]);
                let e = (syy - expected(y)) / scale;
                if e.abs() > probe_worst.0.abs() {
                    probe_worst = (e, y);
                }
            }
        }
        let errors = |keep: &dyn Fn(&Particle) -> bool| {
            (ps.iter().zip(soil))
                .filter(|(p, _)| p.phase() == SOIL && keep(p))
                .map(|(p, s)| (s.stress[1] as f64 - expected(p.pos[1] as f64)) / scale)
                .fold(0.0f64, |m, e| m.max(e.abs()))
        };
        let away = errors(&|p| within(p, 2.0 * reach) && !near_interface(p, 2.0 * reach));
        let at_interface = errors(&|p| within(p, reach) && near_interface(p, 2.0 * reach));
        let at_walls = errors(&|p| within(p, reach) && !within(p, 2.0 * reach));
        let pore = (ps.iter())
            .filter(|p| p.phase() == WATER && within(p, reach))
            .map(|p| (p.p as f64 - RHO_W * G * (water_top - p.pos[1] as f64)).abs() / p_scale)
            .fold(0.0f64, f64::max);
        let slide = |tag: u32| {
            let near = (ps.iter().zip(&scene.particles))
                .filter(|(p, _)| p.tag == tag && within(p, reach) && near_interface(p, reach));
            let (sum, n) = near.fold((0.0, 0), |(s, n), (p, p0)| {
                (s + (p.pos[0] - p0.pos[0]) as f64, n + 1)
            });
            sum / n as f64
        };
        let slip = slide(loose) - slide(dense);
        let fastest = |phase: u32, near: bool| {
            (ps.iter())
                .filter(|p| p.phase() == phase && within(p, 2.0 * reach))
                .filter(|p| near_interface(p, reach) == near)
                .map(|p| (p.vel[0] as f64).hypot(p.vel[1] as f64))
                .fold(0.0, f64::max)
        };
        let speeds = [SOIL, WATER].map(|phase| (fastest(phase, true), fastest(phase, false)));
        eprintln!(
            "{backend:?}: sigma'_yy against the layers' weight: the probes within {:.2} % of \
             gamma' D (worst at y = {:.4} m); each particle within {:.2} % away from the \
             interface and walls, {:.2} % within 4h of the interface, {:.2} % within 4h of a \
             wall or the floor; pore pressure within {:.2} % of rho_w g H_w; the layers' mean \
             horizontal displacements at the interface differ by {:.4} dx; fastest soil / water \
             at the interface {:.2e} / {:.2e} m/s, inside the layers {:.2e} / {:.2e} m/s",
            100.0 * probe_worst.0.abs(),
            probe_worst.1,
            100.0 * away,
            100.0 * at_interface,
            100.0 * at_walls,
            100.0 * pore,
            slip / scene.dx,
            speeds[0].0,
            speeds[1].0,
            speeds[0].1,
            speeds[1].1
        );
        assert!(
            probe_worst.0.abs() <= 0.02,
            "{backend:?}: the probes' sigma'_yy off by {:.4} at y = {}",
            probe_worst.0,
            probe_worst.1
        );
        assert!(away <= 0.02, "{backend:?}: sigma'_yy off by {away:.4}");
        assert!(pore <= 0.01, "{backend:?}: pore pressure off by {pore:.4}");
        assert!(
            slip.abs() <= 0.01 * scene.dx,
            "{backend:?}: the layers slid by {slip} m"
        );
        let at_rest = 1e-3 * (G * water_top).sqrt();
        for (phase, (near, _)) in [SOIL, WATER].iter().zip(speeds) {
            assert!(
                near <= at_rest,
                "{backend:?}: phase {phase} moves at {near} m/s at the interface"
            );
        }
    }
}

/// The sheet-pile box of `cases/layered_sheet_pile.json` as the Laplace solution sees it: the
/// pile 4 dx thick about x = 0.4, its tip at 0.2 m.
fn sheet_pile_box(dx: f64) -> SheetPileBox {
    SheetPileBox {
        width: 0.8,
        depth: 0.3,
        pile: [0.4 - 2.0 * dx, 0.4 + 2.0 * dx],
        tip: 0.2,
    }
}

/// The layered box's Laplace solution: the case's two conductivities by height.
fn layered_laplace(scene: &Scene) -> Seepage {
    let (k_sand, k_silt) = (conductivity(scene, "sand"), conductivity(scene, "silt"));
    Seepage::solve_with(sheet_pile_box(scene.dx), 0.0025, |_, y| {
        if y < SILT_TOP { k_silt } else { k_sand }
    })
}

/// The top of the less permeable layer of `cases/layered_sheet_pile.json`, m.
const SILT_TOP: f64 = 0.1;
/// Its downstream piezometric level, m.
const DOWNSTREAM_LEVEL: f64 = 0.48;

/// The sheet pile on layered ground (`cases/layered_sheet_pile.json`): Terzaghi's criterion from
/// the layered Laplace solution, above the homogeneous box's (the less permeable layer below the
/// tip leaves more of the head to be lost beside the pile); at h = 0.5 h_T, raised in 0.2 s and
/// held to 0.5 s, the pore pressure within 3 % of rho_w g h of the layered Laplace solution at
/// every lattice point of the ground 2h from walls and pile, closer than to the homogeneous
/// solution; no heave. The steady seepage depends on the conductivities' ratio only, so both
/// are taken ten times the case's, which drains the less permeable layer within the hold (at
/// the case's own, its consolidation takes about a second: c_v = 0.013 m^2/s over 0.1 m; at
/// ten times, the RMS error is 0.60..0.62 % from 0.3 s to 1.2 s). The
/// GPU runs the first 0.01 s against the CPU path.
#[test]
fn seepage_under_a_pile_on_layered_ground_matches_its_laplace_solution() {
    let scene = common::case_with("layered_sheet_pile", |_| {});
    let laplace = layered_laplace(&scene);
    let homogeneous = Seepage::solve(sheet_pile_box(scene.dx), 0.0025);
    let i_cr = buoyant_weight(&scene, "sand") / (RHO_W * G);
    let (h_t, h_plain) = (
        laplace.critical_head_loss(i_cr),
        homogeneous.critical_head_loss(i_cr),
    );
    eprintln!("Terzaghi's h_cr: {h_t:.4} m on layered ground, {h_plain:.4} m on sand alone");
    let held = scene.heads[0].schedule[1][1] - DOWNSTREAM_LEVEL;
    assert!(
        (held - 0.5 * h_t).abs() < 1e-3,
        "the case's first hold {held} m is not 0.5 h_T"
    );
    let h = 0.5 * h_t;
    let scene = common::case_with("layered_sheet_pile", |v| {
        let top = DOWNSTREAM_LEVEL + h;
        v["heads"][0]["level"] =
            serde_json::json!([[0.0, DOWNSTREAM_LEVEL], [0.2, top], [HOLD, top]]);
        for soil in ["sand", "silt"] {
            let k = &mut v["materials"][soil]["hydraulic_conductivity"];
            *k = serde_json::json!(10.0 * k.as_f64().unwrap());
        }
    });
    let clear = 2.0 * scene.h;
    let p_scale = RHO_W * G * (DOWNSTREAM_LEVEL + h);
    common::assert_gpu_window(&scene, 0.01, "layered sheet pile", p_scale, G * h / 100.0);
    for backend in common::validation_backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(HOLD)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let state = sim.snapshot().unwrap();
        let ps = &state.particles;
        let heads = [h, DOWNSTREAM_LEVEL];
        let (max, rms, n) = pressure_error(&laplace, &scene, ps, heads, clear);
        let (plain_max, plain_rms, _) = pressure_error(&homogeneous, &scene, ps, heads, clear);
        let heave = observed(&scene, &state, sim.time(), "heave").unwrap();
        eprintln!(
            "{backend:?}: h = {h:.4} m; pore pressure against the layered Laplace solution at \
             {n} points: max {:.2} %, RMS {:.2} % of rho_w g h (against the homogeneous one: max \
             {:.2} %, RMS {:.2} %); heave {:.4} dx",
            100.0 * max,
            100.0 * rms,
            100.0 * plain_max,
            100.0 * plain_rms,
            heave / scene.dx
        );
        assert!(n > 500, "{backend:?}: {n} points");
        assert!(
            max < 0.03,
            "{backend:?}: pore pressure off by {max:.4} rho_w g h"
        );
        assert!(
            plain_rms > rms,
            "{backend:?}: the homogeneous solution fits as well ({plain_rms:.4})"
        );
        assert!(heave.abs() < 0.02 * scene.dx, "{backend:?}: heave {heave}");
    }
}

/// How long the layered sheet pile holds 0.5 h_T, s.
const HOLD: f64 = 0.5;

/// A granular column of two materials side by side (`cases/two_soils_collapse.json`, here at
/// dx = 5 mm) collapsing to t = 1 s: each material's mass exact (no particle lost), the
/// interface sharp (no particle of one soil without a neighbour of its own within 1.5 dx), the
/// rougher material's deposit shorter than the rods' would be alone; the deposit's two parts
/// are reported (runout, toe, surface).
#[test]
fn two_granular_materials_collapse_side_by_side() {
    let scene = common::case_with("two_soils_collapse", |v| {
        v["particle_spacing"] = serde_json::json!(0.005);
    });
    let ids: Vec<(u32, u32)> = ["rods", "rough"]
        .iter()
        .map(|n| material(&scene, n))
        .collect();
    let mass = |ps: &[Particle], tag: u32| {
        (ps.iter().filter(|p| p.tag == tag)).fold(0.0f64, |m, p| m + p.mass as f64)
    };
    let alone = common::case_with("granular_collapse", |v| {
        v["particle_spacing"] = serde_json::json!(0.005);
    });
    let run = |scene: &Scene| {
        let mut sim = Simulation::new(scene.clone(), sph3::BackendChoice::Cpu).unwrap();
        sim.advance_to(1.0).unwrap_or_else(|e| panic!("{e}"));
        sim.particles().unwrap()
    };
    let (ps, ps_alone) = (run(&scene), run(&alone));
    let stations: Vec<f64> = (0..9).map(|k| 0.05 * k as f64).collect();
    for (name, (id, tag)) in ["rods", "rough"].iter().zip(&ids) {
        let of = Select::Material(*id);
        let surface: Vec<String> = (stations.iter())
            .map(|&x| format!("{:.1}", 1e3 * surface_height(&scene, &ps, of, x)))
            .collect();
        eprintln!(
            "{name}: runout {:.4} m, toe (5 mm deep) {:.4} m, surface at x = 0, 0.05, .. 0.4 m: \
             [{}] mm; mass {} of {}",
            front(&scene, &ps, of),
            toe(&scene, &ps, of, 0.005),
            surface.join(", "),
            mass(&ps, *tag),
            mass(&scene.particles, *tag)
        );
        assert_eq!(
            mass(&ps, *tag),
            mass(&scene.particles, *tag),
            "{name}'s mass"
        );
    }
    let soil = Select::Phase(SOIL);
    let (runout, runout_alone) = (front(&scene, &ps, soil), front(&alone, &ps_alone, soil));
    let lonely = lonely_particles(&scene, &ps);
    eprintln!(
        "the deposit's runout {runout:.4} m (the rods alone: {runout_alone:.4} m); particles of \
         one soil without a neighbour of their own: {lonely}"
    );
    assert_eq!(lonely, 0, "particles of one soil inside the other");
    assert!(
        runout < runout_alone - 2.0 * scene.dx,
        "the rough half does not hold the deposit back: {runout} against {runout_alone}"
    );
}

/// Soil particles with soil neighbours within 1.5 dx but none of their own material among them.
fn lonely_particles(scene: &Scene, ps: &[Particle]) -> usize {
    let reach = 1.5 * scene.dx as f32;
    let soil: Vec<&Particle> = ps.iter().filter(|p| p.phase() == SOIL).collect();
    (soil.iter())
        .filter(|a| {
            let near =
                (soil.iter()).filter(|b| (a.pos[0] - b.pos[0]).hypot(a.pos[1] - b.pos[1]) < reach);
            let (mut own, mut any) = (0, 0);
            for b in near {
                any += 1;
                own += (b.tag == a.tag) as usize;
            }
            // Itself counts once.
            any > 1 && own == 1
        })
        .count()
}

/// Two water materials are one fluid: the tank at rest (`cases/hydrostatic.json`) with its
/// upper half a second water of its own delta-SPH coefficient holds the same pressure as the
/// tank of one water, within 0.5 % of rho g H everywhere, and is as much at rest (its fastest
/// particle within 1.2 times the one water's) at t sqrt(g / H) = 10, its interface unmixed by
/// any spurious current.
#[test]
fn two_waters_at_rest_are_one_fluid() {
    let height = 0.1;
    let end = 10.0 * (height / G).sqrt();
    let split = common::case_with("hydrostatic", |v| {
        v["materials"]["upper"] = serde_json::json!({
            "kind": "water", "density": 1000.0, "viscosity_alpha": 0.05, "delta": 0.05
        });
        let bodies = v["bodies"].as_array_mut().unwrap();
        let mut upper = bodies[0].clone();
        upper["material"] = serde_json::json!("upper");
        upper["rectangle"]["min"][1] = serde_json::json!(0.05);
        upper["level"] = serde_json::json!(height);
        bodies.insert(0, upper);
    });
    let one = common::case_with("hydrostatic", |_| {});
    assert_eq!(split.particles.len(), one.particles.len());
    let run = |scene: &Scene| {
        let mut sim = Simulation::new(scene.clone(), sph3::BackendChoice::Cpu).unwrap();
        sim.advance_to(end).unwrap_or_else(|e| panic!("{e}"));
        sim.particles().unwrap()
    };
    let (a, b) = (run(&split), run(&one));
    let fastest = |ps: &[Particle]| {
        (ps.iter().filter(|p| p.phase() == WATER))
            .map(|p| (p.vel[0] as f64).hypot(p.vel[1] as f64))
            .fold(0.0, f64::max)
    };
    let scale = RHO_W * G * height;
    let mut worst: f64 = 0.0;
    for x in [0.03, 0.1, 0.17] {
        for y in [0.02, 0.04, 0.05, 0.06, 0.08] {
            let p = |s: &Scene, ps: &[Particle]| {
                probe(s, ps, Select::Phase(WATER), Quantity::Pressure, [x, y])
            };
            worst = worst.max((p(&split, &a) - p(&one, &b)).abs() / scale);
        }
    }
    let (fast, fast_one) = (fastest(&a), fastest(&b));
    let (_, upper) = material(&split, "upper");
    let lowest_upper = (a.iter().filter(|p| p.tag == upper))
        .map(|p| p.pos[1] as f64)
        .fold(f64::INFINITY, f64::min);
    let speed = (G * height).sqrt();
    eprintln!(
        "two waters against one at t = {end:.3} s: pressure within {:.3} % of rho g H, fastest \
         {:.2e} sqrt(g H) (one water: {:.2e}), the upper water's lowest particle at \
         {lowest_upper:.4} m",
        100.0 * worst,
        fast / speed,
        fast_one / speed
    );
    assert!(worst <= 0.005, "pressure off one water's by {worst:.4}");
    assert!(
        fast <= 1.2 * fast_one,
        "moving at {fast}, one water at {fast_one}"
    );
    assert!(
        lowest_upper > 0.05 - split.dx,
        "the upper water sank to {lowest_upper}"
    );
}
