//! Command-line interface: `sph3 run CASE.json [--backend gpu|cpu] [--out DIR] [--end-time T]
//! [--no-frames] [--profile] [--render FIELD[,FIELD...]] [-q]` and `sph3 check CASE.json`.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use clap::{Parser, Subcommand, ValueEnum};
use sph3::BackendChoice;
use sph3::case::SetUp;
use sph3::memory::human;
use sph3::run::{RunOptions, run_case};

#[derive(Parser)]
#[command(
    name = "sph3",
    version,
    about = "Three-phase (soil-water-air) SPH on wgpu"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Run a case and write summary.json, observables.csv and VTU frames.
    Run {
        /// Case file (JSON).
        case: PathBuf,
        /// Backend; default: a GPU, else a software adapter, else the CPU path.
        #[arg(long, value_enum)]
        backend: Option<BackendArg>,
        /// Output directory (default out/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        /// End time in seconds, overriding the case.
        #[arg(long)]
        end_time: Option<f64>,
        /// Skip VTU frames.
        #[arg(long)]
        no_frames: bool,
        /// No progress on stderr.
        #[arg(long, short)]
        quiet: bool,
        /// Time every pass (GPU timestamp queries where the adapter has them, wall time on the
        /// CPU path) and print count and time per pass at the end; also in summary.json.
        #[arg(long)]
        profile: bool,
        /// Draw a PNG at every frame time coloured by `material`, `speed`, `pressure`,
        /// `density`, or a field of the scene's phases such as soil's `plastic_strain` or
        /// `shear_strain_rate` (frames/<case>_<field>_NNNN.png; the last also as
        /// <case>_<field>.png); several fields separated by commas draw one picture each.
        #[arg(long, value_name = "FIELD[,FIELD...]", value_delimiter = ',')]
        render: Vec<String>,
        /// Minutes of wall time between checkpoints (out/<case>/checkpoint.sph3, written at the
        /// next output row); 0: none. SIGINT or SIGTERM also writes one and stops.
        #[arg(long, value_name = "MINUTES", default_value_t = 10.0)]
        checkpoint_every: f64,
        /// Go on from the checkpoint in this run directory (the run's --out).
        #[arg(long, value_name = "DIR", conflicts_with = "out")]
        resume: Option<PathBuf>,
    },
    /// Validate a case file and print what it holds.
    Check {
        /// Case file (JSON).
        case: PathBuf,
    },
}

#[derive(Clone, Copy, ValueEnum)]
enum BackendArg {
    Gpu,
    Cpu,
}

/// Loads a case, showing the filling of a large scene on stderr when `progress` is set.
fn load(case: &std::path::Path, progress: bool) -> sph3::Result<sph3::Scene> {
    let clock = Instant::now();
    let mut last = Instant::now();
    sph3::case::load_scene_with(case, &mut |s: SetUp| {
        let shown = clock.elapsed().as_secs_f64() > 2.0;
        if progress && last.elapsed().as_secs_f64() > 2.0 && (shown || s.tested < s.total / 2) {
            last = Instant::now();
            eprintln!(
                "  setting up: {:.0} % of {:.1} M lattice sites tested, {:.0} s",
                100.0 * s.tested as f64 / s.total.max(1) as f64,
                s.total as f64 / 1e6,
                clock.elapsed().as_secs_f64()
            );
        }
    })
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run {
            case,
            backend,
            out,
            end_time,
            no_frames,
            quiet,
            profile,
            render,
            checkpoint_every,
            resume,
        } => load(&case, !quiet).and_then(|scene| {
            for w in scene.warnings() {
                eprintln!("warning: {w}");
            }
            let out_dir = (resume.clone().or(out))
                .unwrap_or_else(|| PathBuf::from("out").join(&scene.name));
            if !(checkpoint_every.is_finite() && checkpoint_every >= 0.0) {
                return Err(sph3::Error::Case {
                    path: "--checkpoint-every".into(),
                    field: "checkpoint_every".into(),
                    message: format!("must be minutes of at least 0, got {checkpoint_every}"),
                });
            }
            // The first signal stops at the next output row with a checkpoint; a second ends
            // the process at once.
            let interrupt = Arc::new(AtomicBool::new(false));
            let flag = interrupt.clone();
            let _ = ctrlc::set_handler(move || {
                if flag.swap(true, Ordering::Relaxed) {
                    std::process::exit(130);
                }
                eprintln!("stopping at the next output row, with a checkpoint (again: at once)");
            });
            let opts = RunOptions {
                backend: match backend {
                    None => BackendChoice::Auto,
                    Some(BackendArg::Gpu) => BackendChoice::Gpu,
                    Some(BackendArg::Cpu) => BackendChoice::Cpu,
                },
                out_dir: out_dir.clone(),
                end_time,
                frames: !no_frames,
                progress: !quiet,
                profile,
                render,
                checkpoint_every: (checkpoint_every > 0.0).then_some(60.0 * checkpoint_every),
                resume: resume.is_some(),
                interrupt: Some(interrupt),
            };
            let s = run_case(scene, &opts)?;
            if s.particles_removed > 0 {
                eprintln!(
                    "{} particles left the domain and were removed",
                    s.particles_removed
                );
            }
            eprintln!(
                "done: {} steps, {:.3} s simulated in {:.2} s wall ({:.2} M particle-steps/s) on {}; \
                 outputs in {}",
                s.steps,
                s.sim_time_s,
                s.wall_time_s,
                s.particle_steps_per_s / 1e6,
                s.adapter,
                out_dir.display()
            );
            Ok(())
        }),
        Command::Check { case } => load(&case, true).map(|s| {
            // A closed pipe (`sph3 check case.json | head`) is not an error.
            let _ = std::io::stdout().write_all(check_report(&s).as_bytes());
        }),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// What `check` prints: the scene's particles, materials, interfaces and memory.
fn check_report(s: &sph3::Scene) -> String {
    use std::fmt::Write as _;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} moving particles {:?}, {} wall particles, dx = {} m, h = {} m",
        s.name,
        s.moving_count(),
        s.material_counts(),
        s.wall_count,
        s.dx,
        s.h
    );
    let drag = s.drag_reference();
    for m in &s.materials {
        let _ = write!(
            out,
            "  {} (material {}): {:?}, rho0 {} kg/m^3, sound speed {:.3} m/s, viscosity alpha {}",
            m.name, m.id, m.kind, m.rho0, m.c0, m.alpha
        );
        if let (Some(seepage), Some(drag)) = (m.soil.and_then(|s| s.seepage), drag) {
            let _ = write!(
                out,
                ", saturated: n {}, k {:e} m/s (intrinsic permeability {:.4e} m^2), grains {} \
                 kg/m^3, {:?} conductivity",
                seepage.porosity,
                seepage.conductivity,
                drag.permeability(seepage.conductivity),
                seepage.grain_density,
                seepage.law
            );
        }
        let _ = match &m.soil {
            Some(soil) => writeln!(
                out,
                ", K {:.4e} Pa, G {:.4e} Pa (nu {:.3}), phi {} deg (alpha_phi {:.4}), \
                 cohesion {} Pa (k_c {:.4e}), psi {} deg, {:?} initial stress, K0 {:.3}",
                soil.bulk,
                soil.shear,
                soil.poisson(),
                soil.friction_deg,
                soil.alpha_phi(),
                soil.cohesion,
                soil.k_c(),
                soil.dilatancy_deg,
                soil.initial_stress,
                soil.k0
            ),
            None => writeln!(out, ", viscosity {} Pa s, delta {}", m.viscosity, m.delta),
        };
    }
    for w in s.warnings() {
        let _ = writeln!(out, "  warning: {w}");
    }
    if s.surface_tension > 0.0 || s.background_pressure > 0.0 {
        let _ = writeln!(
            out,
            "  interfaces: surface tension {} N/m (water-air), background pressure {} Pa",
            s.surface_tension, s.background_pressure
        );
    }
    let step = s.start_step();
    let _ = writeln!(
        out,
        "  step at rest: {:.3e} s, set by {} ({}); about {:.3e} steps to t = {} s",
        step.dt,
        step.limit,
        step.field,
        s.run.end_time / step.dt,
        s.run.end_time
    );
    let needs = sph3::memory::needs(s);
    let _ = writeln!(
        out,
        "  memory: about {} on the CPU path; {} of device memory and {} of host memory on a GPU; \
         {}",
        human(needs.cpu),
        human(needs.device),
        human(needs.host),
        sph3::memory::available().map_or(
            "this machine's free memory is unknown".into(),
            |m| format!("this machine has {} available", human(m))
        )
    );
    out
}
