//! Run time against the experiments' error: the dam break (aligned RMS of Z = x_front / a
//! against Martin & Moyce on their own clock, relative, and against this solver's finest run),
//! the hydrostatic tank (bulk pressure RMS error at t sqrt(g/H) = 10, as a fraction of
//! rho0 g H) and the granular collapse (RMS of the final surface at t = 1 s against Bui et al.'s
//! measured one at its 23 stations, m, and against the finest run), over a resolution sweep at
//! the case's CFL factor (a factor 4 from end to end, 8 for the granular collapse on the CPU)
//! and a CFL sweep at the middle resolution, on both backends. Writes `docs/accuracy.csv` and
//! one log-log plot of error against wall time per case, `docs/accuracy_<case>.svg`.
//!
//! `cargo bench --bench accuracy` (add `-- --cpu-only` to rerun the CPU rows only, `--
//! --plot-only` to redraw the plots from the CSV, `-- --only CASE` to rerun one case; rows not
//! rerun stay as the CSV has them). On a software GPU the granular collapse stops at
//! H0/dx = 40 (the finer run alone would take over half an hour there).

mod common;

use std::fmt::Write as _;
use std::time::Instant;

use common::{A, G, H, H0, case, tank_bulk_error};
use sph3::observe::{Select, front, surface_height};
use sph3::output::plot::{Series, loglog_slope, loglog_svg};
use sph3::reference::{MARTIN_MOYCE, aligned_front, bui_stations, surface_error};
use sph3::state::{SOIL, WATER};
use sph3::{BackendChoice, Scene, Simulation};

/// A case's sweep: resolutions at the case's own CFL factor, and other factors at the middle
/// resolution.
struct Plan {
    resolutions: &'static [f64],
    cfl: f64,
    cfls: &'static [f64],
}

/// Resolutions a factor sqrt(2) apart, 4x from end to end (8x for the granular collapse: dx = 5,
/// 2.5 and 1.25 mm among them); the CFL factor each case file sets.
fn plan(case: &str) -> Plan {
    match case {
        "dam_break" => Plan {
            resolutions: &[12.5, 17.7, 25.0, 35.4, 50.0],
            cfl: 0.75,
            cfls: &[0.2, 0.4, 1.0, 1.25],
        },
        "hydrostatic" => Plan {
            resolutions: &[10.0, 14.1, 20.0, 28.3, 40.0],
            cfl: 0.2,
            cfls: &[0.1, 0.4],
        },
        _ => Plan {
            resolutions: &[14.1, 20.0, 28.3, 40.0, 56.6, 80.0],
            cfl: 0.2,
            cfls: &[0.1, 0.4],
        },
    }
}

struct Row {
    case: &'static str,
    backend: &'static str,
    adapter: String,
    /// a / dx (dam break), H / dx (tank) or H0 / dx (granular collapse).
    resolution: f64,
    dx: f64,
    cfl: f64,
    particles: usize,
    steps: u64,
    wall_s: f64,
    /// Particle-steps per second as measured (rows read back from the CSV keep theirs).
    rate: f64,
    error: f64,
    /// Dam break: Z(T) at the reference times; granular collapse: run-out / 0.32 m; for the
    /// error against the finest run.
    fronts: Vec<f64>,
    error_vs_finest: Option<f64>,
}

fn start(scene: &Scene, backend: BackendChoice) -> Option<Simulation> {
    match Simulation::new(scene.clone(), backend) {
        Ok(sim) => Some(sim),
        Err(e) => {
            eprintln!("skipping {backend:?}: {e}");
            None
        }
    }
}

impl Row {
    /// The row of a finished run of `scene` that took `wall_s`.
    #[allow(clippy::too_many_arguments)]
    fn measured(
        case: &'static str,
        sim: &mut Simulation,
        scene: &Scene,
        resolution: f64,
        cfl: f64,
        wall_s: f64,
        error: f64,
        fronts: Vec<f64>,
    ) -> Row {
        let steps = sim.steps().unwrap();
        Row {
            case,
            backend: sim.backend_kind(),
            adapter: sim.adapter(),
            resolution,
            dx: scene.dx,
            cfl,
            particles: scene.moving_count(),
            steps,
            wall_s,
            rate: scene.moving_count() as f64 * steps as f64 / wall_s,
            error,
            fronts,
            error_vs_finest: None,
        }
    }
}

fn dam_break(resolution: f64, cfl: f64, backend: BackendChoice) -> Option<Row> {
    let scene = case("dam_break", |v| {
        let dx = A / resolution;
        v["particle_spacing"] = serde_json::json!(dx);
        v["run"]["cfl"] = serde_json::json!(cfl);
        // Room for the wall layers (ceil(2h / dx) of them) at coarse spacings, around the
        // case's tank (5a by 6a).
        v["domain"] = serde_json::json!({"min": [-4.0 * dx, -4.0 * dx], "max": [5.0 * A + 4.0 * dx, 6.0 * A + 4.0 * dx]});
    });
    let mut sim = start(&scene, backend)?;
    // Fronts every 0.05 in T up to T = 3.4: past the table's end (3.33) on the aligned clock,
    // whose shift is positive here.
    let t_scale = (A / (2.0 * G)).sqrt();
    let mut samples = vec![(
        0.0,
        front(&scene, &sim.particles().unwrap(), Select::Phase(WATER)) / A,
    )];
    let clock = Instant::now();
    for k in 1..=68 {
        let t = k as f64 * 0.05;
        sim.advance_to(t * t_scale).unwrap();
        samples.push((
            t,
            front(&scene, &sim.particles().unwrap(), Select::Phase(WATER)) / A,
        ));
    }
    let wall_s = clock.elapsed().as_secs_f64();
    let aligned = aligned_front(&samples)?;
    // Z on the aligned clock at the table's times, for the error against the finest run.
    let fronts: Vec<f64> = (aligned.errors.iter())
        .map(|&(t, e)| {
            let z = MARTIN_MOYCE.iter().find(|r| r.0 == t).unwrap().1;
            z * (1.0 + e)
        })
        .collect();
    Some(Row::measured(
        "dam_break",
        &mut sim,
        &scene,
        resolution,
        cfl,
        wall_s,
        aligned.rms,
        fronts,
    ))
}

fn tank(resolution: f64, cfl: f64, backend: BackendChoice) -> Option<Row> {
    let scene = case("hydrostatic", |v| {
        let dx = H / resolution;
        v["particle_spacing"] = serde_json::json!(dx);
        v["run"]["cfl"] = serde_json::json!(cfl);
        v["domain"] = serde_json::json!({"min": [-5.0 * dx, -5.0 * dx], "max": [2.0 * H + 5.0 * dx, 1.5 * H]});
    });
    let mut sim = start(&scene, backend)?;
    let clock = Instant::now();
    sim.advance_to(10.0 / (G / H).sqrt()).unwrap();
    let ps = sim.particles().unwrap();
    let wall_s = clock.elapsed().as_secs_f64();
    Some(Row::measured(
        "hydrostatic",
        &mut sim,
        &scene,
        resolution,
        cfl,
        wall_s,
        tank_bulk_error(&scene, &ps),
        Vec::new(),
    ))
}

fn granular(resolution: f64, cfl: f64, backend: BackendChoice) -> Option<Row> {
    let scene = case("granular_collapse", |v| {
        let dx = H0 / resolution;
        v["particle_spacing"] = serde_json::json!(dx);
        v["run"]["cfl"] = serde_json::json!(cfl);
        v["domain"]["min"] = serde_json::json!([-4.0 * dx, -4.0 * dx]);
        v["domain"]["max"][0] = serde_json::json!(0.7 + 4.0 * dx);
    });
    let mut sim = start(&scene, backend)?;
    if sim.software_gpu() && resolution > 40.0 {
        eprintln!("skipping granular_collapse at H0/dx = {resolution} on a software GPU");
        return None;
    }
    let clock = Instant::now();
    sim.advance_to(1.0).unwrap();
    let ps = sim.particles().unwrap();
    let wall_s = clock.elapsed().as_secs_f64();
    let heights: Vec<f64> = (bui_stations().iter())
        .map(|&x| surface_height(&scene, &ps, Select::Phase(SOIL), x))
        .collect();
    Some(Row::measured(
        "granular_collapse",
        &mut sim,
        &scene,
        resolution,
        cfl,
        wall_s,
        surface_error(&heights).rms,
        heights,
    ))
}

/// Runs a resolution sweep at the case's CFL factor and a CFL sweep at the middle resolution.
fn sweep(
    rows: &mut Vec<Row>,
    backend: BackendChoice,
    plan: Plan,
    run: fn(f64, f64, BackendChoice) -> Option<Row>,
) {
    let mid = plan.resolutions[plan.resolutions.len() / 2];
    let runs = (plan.resolutions.iter().map(|&r| (r, plan.cfl)))
        .chain(plan.cfls.iter().map(|&c| (mid, c)));
    for (res, cfl) in runs {
        let Some(row) = run(res, cfl, backend) else {
            continue;
        };
        eprintln!(
            "{:<12} {:<4} res {:>5.1} cfl {:.2}: {:>6} particles {:>6} steps {:>8.2} s  error {:.4}",
            row.case,
            row.backend,
            row.resolution,
            row.cfl,
            row.particles,
            row.steps,
            row.wall_s,
            row.error
        );
        rows.push(row);
    }
}

/// Rows of a CSV this bench wrote (for `--plot-only`).
fn read_csv(path: &str) -> Vec<Row> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    text.lines()
        .skip(1)
        .map(|line| {
            // The adapter is the only quoted field and holds no quote.
            let (head, rest) = line.split_once(",\"").unwrap();
            let (adapter, tail) = rest.split_once("\",").unwrap();
            let h: Vec<&str> = head.split(',').collect();
            let t: Vec<&str> = tail.split(',').collect();
            let case = match h[0] {
                "dam_break" => "dam_break",
                "granular_collapse" => "granular_collapse",
                _ => "hydrostatic",
            };
            Row {
                case,
                backend: if h[1] == "cpu" { "cpu" } else { "gpu" },
                adapter: adapter.to_string(),
                resolution: t[0].parse().unwrap(),
                dx: t[1].parse().unwrap(),
                cfl: t[2].parse().unwrap(),
                particles: t[3].parse().unwrap(),
                steps: t[4].parse().unwrap(),
                wall_s: t[5].parse().unwrap(),
                rate: t[6].parse().unwrap(),
                error: t[7].parse().unwrap(),
                fronts: Vec::new(),
                error_vs_finest: t.get(8).and_then(|v| v.parse().ok()),
            }
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let docs = format!("{}/docs", env!("CARGO_MANIFEST_DIR"));
    if args.iter().any(|a| a == "--plot-only") {
        plot(&read_csv(&format!("{docs}/accuracy.csv")), &docs);
        return;
    }
    let mut backends = vec![BackendChoice::Cpu];
    if !args.iter().any(|a| a == "--cpu-only") {
        backends.push(BackendChoice::Gpu);
    }
    let only = args
        .iter()
        .position(|a| a == "--only")
        .and_then(|k| args.get(k + 1))
        .map(String::as_str);
    if let Some(case) = only {
        let known = ["dam_break", "hydrostatic", "granular_collapse"];
        assert!(known.contains(&case), "--only {case}: one of {known:?}");
    }
    // Rows of the cases and backends not rerun stay as the CSV has them.
    let cpu_only = backends.len() == 1;
    let rerun = |r: &Row| only.is_none_or(|c| r.case == c) && (!cpu_only || r.backend == "cpu");
    let mut rows: Vec<Row> = match only.is_some() || cpu_only {
        true => read_csv(&format!("{docs}/accuracy.csv"))
            .into_iter()
            .filter(|r| !rerun(r))
            .collect(),
        false => Vec::new(),
    };
    for &b in &backends {
        if only.is_none_or(|c| c == "dam_break") {
            sweep(&mut rows, b, plan("dam_break"), dam_break);
        }
        if only.is_none_or(|c| c == "hydrostatic") {
            sweep(&mut rows, b, plan("hydrostatic"), tank);
        }
        if only.is_none_or(|c| c == "granular_collapse") {
            sweep(&mut rows, b, plan("granular_collapse"), granular);
        }
    }
    // Dam break and granular collapse against the finest run of the same backend at the case's
    // CFL factor (self-convergence): relative RMS of Z for the dam break, RMS of the surface
    // height (m) for the collapse.
    for (case, backend) in [
        ("dam_break", "cpu"),
        ("dam_break", "gpu"),
        ("granular_collapse", "cpu"),
        ("granular_collapse", "gpu"),
    ] {
        let finest = rows
            .iter()
            .filter(|r| r.case == case && r.backend == backend && r.cfl == plan(case).cfl)
            .max_by(|a, b| a.resolution.total_cmp(&b.resolution))
            .map(|r| r.fronts.clone());
        let relative = case == "dam_break";
        let Some(finest) = finest.filter(|f| !f.is_empty()) else {
            continue;
        };
        for r in rows
            .iter_mut()
            .filter(|r| r.case == case && r.backend == backend)
        {
            let e = r
                .fronts
                .iter()
                .zip(&finest)
                .map(|(a, b)| ((a - b) / if relative { *b } else { 1.0 }).powi(2))
                .sum::<f64>()
                / finest.len() as f64;
            r.error_vs_finest = Some(e.sqrt());
        }
    }

    // Backend by backend, cases in sweep order (rows kept from the CSV came first).
    let case_order = |c: &str| {
        ["dam_break", "hydrostatic", "granular_collapse"]
            .iter()
            .position(|k| *k == c)
    };
    rows.sort_by_key(|r| (r.backend != "cpu", case_order(r.case)));
    let mut csv = String::from(
        "case,backend,adapter,resolution,dx_m,cfl,particles,steps,wall_s,particle_steps_per_s,error,error_vs_finest\n",
    );
    for r in &rows {
        let _ = writeln!(
            csv,
            "{},{},\"{}\",{},{},{},{},{},{:.3},{:.0},{:.6},{}",
            r.case,
            r.backend,
            r.adapter,
            r.resolution,
            r.dx,
            r.cfl,
            r.particles,
            r.steps,
            r.wall_s,
            r.rate,
            r.error,
            r.error_vs_finest
                .map(|e| format!("{e:.6}"))
                .unwrap_or_default()
        );
    }
    std::fs::write(format!("{docs}/accuracy.csv"), &csv).unwrap();
    println!("wrote {docs}/accuracy.csv");
    plot(&rows, &docs);
}

/// Convergence orders on stdout and one SVG per case.
fn plot(rows: &[Row], docs: &str) {
    println!("\nconvergence (each case's CFL, least-squares slope of log error against log dx):");
    for (case, y_label) in [
        (
            "dam_break",
            "aligned RMS of (Z - Z(Martin & Moyce)) / Z, T = 1.43..3.33 (or against finest)",
        ),
        (
            "hydrostatic",
            "bulk pressure RMS error / (rho0 g H) at t* = 10",
        ),
        (
            "granular_collapse",
            "surface RMS against Bui et al. (m) at t = 1 s (or against the finest run)",
        ),
    ] {
        let mut series = Vec::new();
        for backend in ["cpu", "gpu"] {
            let of = |cfl: f64| -> Vec<&Row> {
                rows.iter()
                    .filter(|r| r.case == case && r.backend == backend && r.cfl == cfl)
                    .collect()
            };
            let res = of(plan(case).cfl);
            let mid = plan(case).resolutions[plan(case).resolutions.len() / 2];
            if res.is_empty() {
                continue;
            }
            let order = |f: &dyn Fn(&Row) -> Option<f64>| {
                let pts: Vec<(f64, f64)> = res.iter().filter_map(|r| Some((r.dx, f(r)?))).collect();
                loglog_slope(&pts).map_or("-".into(), |p| format!("{p:.2}"))
            };
            let vs_finest = order(&|r: &Row| r.error_vs_finest.filter(|e| *e > 0.0));
            let self_converging = case != "hydrostatic";
            println!(
                "  {case:<12} {backend}: order {} against the reference{}",
                order(&|r: &Row| Some(r.error)),
                if self_converging {
                    format!(", {vs_finest} against the finest run")
                } else {
                    String::new()
                }
            );
            series.push(Series {
                label: format!("{backend}, resolution sweep"),
                points: res.iter().map(|r| (r.wall_s, r.error)).collect(),
            });
            if self_converging {
                series.push(Series {
                    label: format!("{backend}, against finest"),
                    points: res
                        .iter()
                        .filter_map(|r| Some((r.wall_s, r.error_vs_finest.filter(|e| *e > 0.0)?)))
                        .collect(),
                });
            }
            let mut cfl: Vec<&Row> = rows
                .iter()
                .filter(|r| r.case == case && r.backend == backend)
                .filter(|r| r.resolution == mid)
                .collect();
            cfl.sort_by(|a, b| a.cfl.total_cmp(&b.cfl));
            series.push(Series {
                label: format!("{backend}, CFL sweep"),
                points: cfl.iter().map(|r| (r.wall_s, r.error)).collect(),
            });
        }
        let svg = loglog_svg(
            &format!("{case}: error against wall time"),
            "wall time (s)",
            y_label,
            &series,
        );
        std::fs::write(format!("{docs}/accuracy_{case}.svg"), svg).unwrap();
    }
    println!("wrote {docs}/accuracy_<case>.svg");
}
