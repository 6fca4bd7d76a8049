//! Runs a case end to end: chunks of simulated time between observer rows and frames,
//! progress on stderr, outputs in the run directory.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

use serde::{Deserialize, Serialize};

use crate::case::{MAX_STEPS, Scene};
use crate::checkpoint::{self, Checkpoint};
use crate::error::{Error, Result};
use crate::output::render;
use crate::output::{ObservablesCsv, Summary, vtu, write_summary};
use crate::snapshot::Snapshot;
use crate::state::{BAD_OUTSIDE, is_wall};
use crate::{BackendChoice, Simulation, observe, profile};

/// Options of a run.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub backend: BackendChoice,
    pub out_dir: PathBuf,
    /// Overrides the case's end time.
    pub end_time: Option<f64>,
    /// Write VTU frames (observables and summary are always written).
    pub frames: bool,
    /// Print progress to stderr.
    pub progress: bool,
    /// Time every pass and print the table at the end (also in summary.json).
    pub profile: bool,
    /// Draw a PNG coloured by each of these fields (`render::fields` lists a scene's) at every
    /// frame time, and the last as `<case>_<field>.png`.
    pub render: Vec<String>,
    /// Seconds of wall time between checkpoints (written at the next output row after them);
    /// none without it.
    pub checkpoint_every: Option<f64>,
    /// Go on from the checkpoint in `out_dir` instead of starting.
    pub resume: bool,
    /// Set (by a signal handler) to stop at the next output row with a checkpoint.
    pub interrupt: Option<Arc<AtomicBool>>,
}

impl RunOptions {
    /// Frames on, no progress, no profile, no pictures, the case's end time.
    pub fn new(backend: BackendChoice, out_dir: impl Into<PathBuf>) -> Self {
        RunOptions {
            backend,
            out_dir: out_dir.into(),
            end_time: None,
            frames: true,
            progress: false,
            profile: false,
            render: Vec::new(),
            checkpoint_every: None,
            resume: false,
            interrupt: None,
        }
    }
}

/// Times at which the run stops to observe (`.0`) and/or write a frame (`.1`).
fn events(end: f64, observe_every: f64, frame_every: f64) -> Vec<(f64, bool, bool)> {
    let mut out: Vec<(f64, bool, bool)> = Vec::new();
    let tol = 1e-9 * end;
    let mut add = |t: f64, obs: bool, frame: bool| {
        if let Some(e) = out.iter_mut().find(|e| (e.0 - t).abs() <= tol) {
            e.1 |= obs;
            e.2 |= frame;
        } else {
            out.push((t, obs, frame));
        }
    };
    for (every, obs) in [(observe_every, true), (frame_every, false)] {
        let n = (end / every + 1e-9).floor() as u64;
        for k in 1..=n {
            add((k as f64 * every).min(end), obs, !obs);
        }
    }
    add(end, true, true);
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Energy may exceed its initial value by this fraction (plus `ENERGY_FLOOR` M c0^2) before a
/// run counts as running away: nothing in a scene adds energy, so growth is the solver failing.
pub const ENERGY_GROWTH: f64 = 0.05;
/// Absolute floor of the energy check, as a fraction of M c0^2, for scenes that start at rest
/// with no potential energy to speak of.
pub const ENERGY_FLOOR: f64 = 1e-6;

/// Checks the state on the device (16 bytes read) at every interval and remembers it as good,
/// or says what went wrong, where and when.
#[derive(Clone, Serialize, Deserialize)]
struct Watch {
    /// Energy at the first check, the reference of the runaway test.
    e0: Option<f64>,
    /// Absolute part of the allowed growth, `ENERGY_FLOOR` M c0^2.
    floor: f64,
    good_t: f64,
    checks: u64,
    /// Particles removed at the last check (they left through an open side).
    removed: u32,
    /// The fastest particle at the last check, m/s.
    max_speed: f64,
    /// Time and step of the last check, from which the next projects the steps to the end.
    last: (f64, u64),
}

impl Watch {
    fn new(scene: &Scene) -> Watch {
        let c0 = scene.materials.iter().map(|m| m.c0).fold(0.0, f64::max);
        let mass: f64 = scene
            .particles
            .iter()
            .filter(|p| !is_wall(p.phase()))
            .map(|p| p.mass as f64)
            .sum();
        Watch {
            e0: None,
            floor: ENERGY_FLOOR * mass * c0 * c0,
            good_t: 0.0,
            checks: 0,
            removed: 0,
            max_speed: 0.0,
            last: (0.0, 0),
        }
    }

    /// A failure when the steps since the last call, carried on to `end`, would pass
    /// `MAX_STEPS`, naming the limit that set the step: the fastest particle's speed, or an
    /// acceleration (0.25 sqrt(h / |a|) below half the speed's limit).
    fn budget(&mut self, scene: &Scene, t: f64, steps: u64, end: f64) -> Option<Failure> {
        let (t0, s0) = std::mem::replace(&mut self.last, (t, steps));
        if steps <= s0 || t <= t0 {
            return None;
        }
        let dt = (t - t0) / (steps - s0) as f64;
        let more = (end - t) / dt;
        if steps as f64 + more <= MAX_STEPS {
            return None;
        }
        let c0 = (scene.materials.iter())
            .filter(|m| scene.has_material(m.id))
            .map(|m| m.c0)
            .fold(0.0, f64::max);
        let by_speed = scene.run.cfl * scene.h / (c0 + self.max_speed);
        let cause = if dt < 0.5 * by_speed {
            let a = scene.h / (16.0 * dt * dt);
            format!("an acceleration of about {a:.2e} m/s^2 (0.25 sqrt(h / |a|))")
        } else {
            format!(
                "the fastest particle, {:.3e} m/s (cfl h / (c0 + |v|))",
                self.max_speed
            )
        };
        Some(Failure {
            what: format!(
                "the step fell to {dt:.3e} s by t = {t:.6} s (step {steps}), set by {cause}: \
                 {more:.2e} more steps to t = {end} s, past the limit of {MAX_STEPS:e}"
            ),
            advice: "a run that cannot finish is stopped; look at what drives that particle \
                     (a force or a material's stiffness)",
            unstable: true,
        })
    }

    /// `Err` naming the step, time, particle and quantity when the state went bad.
    fn check(&mut self, sim: &mut Simulation) -> Result<std::result::Result<(), Failure>> {
        let h = sim.health()?;
        self.checks += 1;
        let (t, step) = (sim.time(), sim.steps()?);
        self.removed = h.removed;
        if let Some((i, what)) = h.problem() {
            let scene = sim.scene();
            let material = (scene.particles.get(i))
                .and_then(|p| scene.material_of(p))
                .map_or("?", |m| m.name.as_str());
            if h.bad % 8 == BAD_OUTSIDE && !sim.scene().run.remove_leaving {
                return Ok(Err(Failure {
                    what: format!(
                        "particle {i} ({material}) has a {what} at t = {t:.6} s (step {step})"
                    ),
                    advice: "the case stops on a particle leaving the domain \
                             (run.leaving_particles: stop); with `remove` it is removed and \
                             counted",
                    unstable: false,
                }));
            }
            // Through a side a wall runs along, leaving is a particle crossing the wall.
            let through_wall = match h.bad % 8 == BAD_OUTSIDE {
                true => " (through a side a wall closes)",
                false => "",
            };
            return Ok(Err(Failure::unstable(format!(
                "particle {i} ({material}) has a {what}{through_wall} at t = {t:.6} s (step {step})"
            ))));
        }
        self.max_speed = h.max_speed as f64;
        let e = h.energy as f64;
        let e0 = *self.e0.get_or_insert(e);
        // A NaN energy fails too.
        if e.is_nan() || e > e0 + ENERGY_GROWTH * e0.abs() + self.floor {
            return Ok(Err(Failure::unstable(format!(
                "the energy ran away at t = {t:.6} s (step {step}): {e:.4e} J/m against \
                 {:.4e} J/m at the start (allowed {:+.0} %), fastest particle at {:.3e} m/s",
                e0,
                100.0 * ENERGY_GROWTH,
                h.max_speed
            ))));
        }
        sim.keep_good()?;
        self.good_t = t;
        Ok(Ok(()))
    }

    /// Writes the last good state beside the frames and returns the error to report.
    fn fail(&self, sim: &mut Simulation, dir: &Path, failure: Failure) -> Error {
        let file = dir.join("last_good.vtu");
        let saved = sim
            .last_good()
            .and_then(|state| vtu::write_vtu(&file, &state.moving()));
        let kept = match saved {
            Ok(()) => format!(
                "the last good state (t = {:.6} s) is in {}",
                self.good_t,
                file.display()
            ),
            Err(e) => format!("the last good state could not be written: {e}"),
        };
        let Failure {
            what,
            advice,
            unstable,
        } = failure;
        let message = format!("{what}; {kept}; {advice}");
        match unstable {
            true => Error::Unstable(message),
            false => Error::Stopped(message),
        }
    }
}

/// Why a run stops: what happened, where and when, and what to change.
struct Failure {
    what: String,
    advice: &'static str,
    /// An instability (non-finite state, energy growth, collapsed step), or a stop the case asked
    /// for.
    unstable: bool,
}

impl Failure {
    fn unstable(what: String) -> Self {
        Failure {
            what,
            advice: "lower run.cfl or refine the particle spacing",
            unstable: true,
        }
    }
}

/// What a run keeps beside the simulation's buffers, for a resumed run to go on from.
#[derive(Serialize, Deserialize)]
struct RunState {
    watch: Watch,
    /// Frames written so far (time, file) and pictures drawn.
    frames: Vec<(f64, String)>,
    pictures: usize,
    /// Rows of observables.csv written.
    rows: usize,
    /// Wall time spent so far, s.
    wall_s: f64,
}

/// A run taken up from its directory's checkpoint.
struct Resumed {
    time: f64,
    state: RunState,
}

impl Resumed {
    /// Reads the checkpoint in `dir` and restores `sim` to it.
    fn read(dir: &Path, sim: &mut Simulation) -> Result<Resumed> {
        let path = checkpoint::path_in(dir);
        let ck = checkpoint::read(&path, sim.scene())?;
        let state: RunState = serde_json::from_value(ck.run)
            .map_err(|e| Error::Checkpoint(format!("{}: its run state: {e}", path.display())))?;
        sim.restore(ck.time, &ck.buffers)?;
        Ok(Resumed {
            time: ck.time,
            state,
        })
    }
}

/// Writes the run's checkpoint into `dir`; its bytes.
fn write_checkpoint(dir: &Path, sim: &mut Simulation, state: &RunState) -> Result<u64> {
    let (time, buffers) = sim.save()?;
    let bytes = buffers.iter().map(|(_, b)| b.len() as u64).sum();
    let ck = Checkpoint {
        time,
        run: serde_json::to_value(state).expect("the run state serialises"),
        buffers,
    };
    checkpoint::write(&checkpoint::path_in(dir), sim.scene(), &ck)?;
    Ok(bytes)
}

/// The run's summary as it stands.
fn summary_of(
    sim: &mut Simulation,
    name: &str,
    wall_time: f64,
    frames: usize,
    watch: &Watch,
    profile: Option<Vec<profile::PassTiming>>,
    interrupted: bool,
) -> Result<Summary> {
    let steps = sim.steps()?;
    let scene = sim.scene();
    Ok(Summary {
        case: name.to_string(),
        particles: scene.moving_count(),
        wall_particles: scene.wall_count,
        steps,
        sim_time_s: sim.time(),
        wall_time_s: wall_time,
        backend: sim.backend_kind().into(),
        adapter: sim.adapter(),
        materials: scene.material_counts(),
        particle_steps_per_s: scene.moving_count() as f64 * steps as f64 / wall_time,
        particle_spacing: scene.dx,
        smoothing_length: scene.h,
        frames,
        readback_bytes: sim.readback_bytes(),
        health_checks: watch.checks,
        particles_removed: watch.removed as u64,
        interrupted,
        profile,
    })
}

/// Runs `scene` and writes summary.json, observables.csv and (optionally) frames.
pub fn run_case(scene: Scene, opts: &RunOptions) -> Result<Summary> {
    let dir = &opts.out_dir;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    let end = opts.end_time.unwrap_or(scene.run.end_time);
    if !(end.is_finite() && end > 0.0) {
        return Err(Error::Case {
            path: "--end-time".into(),
            field: "end_time".into(),
            message: format!("must be a positive number, got {end}"),
        });
    }
    if opts.end_time.is_some() {
        scene
            .check_end(end)
            .map_err(|(field, message)| Error::Case {
                path: "--end-time".into(),
                field: "end_time".into(),
                message: match field.as_str() {
                    "end_time" => message,
                    _ => format!("{field} {message}"),
                },
            })?;
    }
    let fields = (opts.render.iter())
        .map(|name| render::field(&scene, name))
        .collect::<Result<Vec<_>>>()?;
    let name = scene.name.clone();
    if opts.progress {
        eprintln!(
            "{name}: {} moving + {} wall particles, to t = {end} s",
            scene.moving_count(),
            scene.wall_count,
        );
    }
    let mut sim = Simulation::new(scene, opts.backend)?;
    if opts.progress {
        eprintln!("{}", sim.notice);
    }
    let profile_source = opts.profile.then(|| sim.start_profile());
    let observers = sim.scene().observers.clone();
    let columns: Vec<String> = observers.iter().flat_map(|o| o.columns()).collect();
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut resumed = match opts.resume {
        true => Some(Resumed::read(dir, &mut sim)?),
        false => None,
    };
    let mut csv = match &resumed {
        Some(r) => ObservablesCsv::resume(dir, r.state.rows)?,
        None => ObservablesCsv::create(dir, &names)?,
    };
    let observe_records = observers.iter().any(|o| o.needs_records());
    let mut frames: Vec<(f64, String)> = match &mut resumed {
        Some(r) => std::mem::take(&mut r.state.frames),
        None => Vec::new(),
    };
    let frames_dir = dir.join("frames");
    if opts.frames || !fields.is_empty() {
        std::fs::create_dir_all(&frames_dir).map_err(|e| Error::io(&frames_dir, e))?;
    }
    let pictures = std::cell::Cell::new(resumed.as_ref().map_or(0, |r| r.state.pictures));

    // Particles are read back only for observers and frames; the checks read 16 bytes.
    let record = |sim: &mut Simulation,
                  csv: &mut ObservablesCsv,
                  frames: &mut Vec<(f64, String)>,
                  obs: bool,
                  frame: bool|
     -> Result<()> {
        let picture = frame && !fields.is_empty();
        let frame = frame && opts.frames;
        let t = sim.time();
        if !(frame || picture || (obs && !observers.is_empty())) {
            return if obs { csv.row(t, &[]) } else { Ok(()) };
        }
        // Records only where a frame, a picture or an observer reads them.
        let state = if frame || picture || (obs && observe_records) {
            sim.snapshot()?
        } else {
            Snapshot {
                particles: sim.particles()?,
                records: Vec::new(),
            }
        };
        if picture {
            for &field in &fields {
                let img = render::render(sim.scene(), &state, field, t, 800);
                let file = frames_dir.join(format!("{name}_{field}_{:04}.png", pictures.get()));
                render::write_png(&file, &img)?;
                let last = dir.join(format!("{name}_{field}.png"));
                std::fs::copy(&file, &last).map_err(|e| Error::io(&last, e))?;
            }
            pictures.set(pictures.get() + 1);
        }
        if obs {
            let mut values = Vec::with_capacity(names.len());
            for o in &observers {
                observe::evaluate(o, sim.scene(), &state, t, &mut values);
            }
            csv.row(t, &values)?;
        }
        if frame {
            let file = format!("{name}_{:04}.vtu", frames.len());
            vtu::write_vtu(&frames_dir.join(&file), &state.moving())?;
            frames.push((t, format!("frames/{file}")));
            vtu::write_pvd(&dir.join(format!("{name}.pvd")), frames)?;
        }
        Ok(())
    };

    if opts.frames && resumed.is_none() {
        let scene = sim.scene();
        let walls = Snapshot {
            particles: scene.particles[..scene.wall_count].to_vec(),
            records: Vec::new(),
        };
        vtu::write_vtu(&dir.join("walls.vtu"), &walls)?;
    }
    let clock = Instant::now();
    let (mut watch, wall_before, from) = match resumed {
        Some(r) => {
            if opts.frames {
                vtu::write_pvd(&dir.join(format!("{name}.pvd")), &frames)?;
            }
            if opts.progress {
                eprintln!("  resumed at t = {} s (step {})", r.time, sim.steps()?);
            }
            (r.state.watch, r.state.wall_s, r.time)
        }
        None => {
            let mut watch = Watch::new(sim.scene());
            if let Err(what) = watch.check(&mut sim)? {
                return Err(watch.fail(&mut sim, dir, what));
            }
            record(&mut sim, &mut csv, &mut frames, true, true)?;
            (watch, 0.0, 0.0)
        }
    };
    let wall = || wall_before + clock.elapsed().as_secs_f64();
    let mut last_checkpoint = Instant::now();
    let mut last_report = Instant::now();
    let progress = |t: f64, steps: u64| {
        let run_wall = clock.elapsed().as_secs_f64();
        let eta = run_wall * (end - t) / (t - from).max(1e-30);
        let wall = wall();
        eprintln!("  t = {t:.4} / {end} s  steps {steps}  wall {wall:.1} s  eta {eta:.0} s");
    };
    // Inside a long chunk the backend reports every few seconds; between chunks, this loop.
    let mut report = |t: f64, steps: u64| {
        if opts.progress {
            progress(t, steps);
        }
    };
    let all = events(
        end,
        sim.scene().run.output_interval,
        sim.scene().run.frame_interval,
    );
    for (t, obs, frame) in all.into_iter().filter(|e| e.0 > from) {
        match sim.advance_to_with(t, &mut report) {
            Err(Error::Unstable(what)) => {
                return Err(watch.fail(&mut sim, dir, Failure::unstable(what)));
            }
            other => other?,
        }
        if let Err(what) = watch.check(&mut sim)? {
            return Err(watch.fail(&mut sim, dir, what));
        }
        let (now, steps) = (sim.time(), sim.steps()?);
        if let Some(what) = watch.budget(sim.scene(), now, steps, end) {
            return Err(watch.fail(&mut sim, dir, what));
        }
        record(&mut sim, &mut csv, &mut frames, obs, frame)?;
        let interrupted = (opts.interrupt.as_ref()).is_some_and(|f| f.load(Ordering::Relaxed));
        let due =
            (opts.checkpoint_every).is_some_and(|s| last_checkpoint.elapsed().as_secs_f64() >= s);
        if (due || interrupted) && t < end {
            let state = RunState {
                watch: watch.clone(),
                frames: frames.clone(),
                pictures: pictures.get(),
                rows: csv.rows(),
                wall_s: wall(),
            };
            let writing = Instant::now();
            let bytes = write_checkpoint(dir, &mut sim, &state)?;
            if opts.progress {
                eprintln!(
                    "  checkpoint at t = {t} s: {} in {:.2} s",
                    crate::memory::human(bytes),
                    writing.elapsed().as_secs_f64()
                );
            }
            last_checkpoint = Instant::now();
        }
        if interrupted && t < end {
            let summary = summary_of(&mut sim, &name, wall(), frames.len(), &watch, None, true)?;
            write_summary(dir, &summary)?;
            return Err(Error::Interrupted(format!(
                "at t = {t} s; `sph3 run CASE --resume {}` goes on from there",
                dir.display()
            )));
        }
        if opts.progress && (last_report.elapsed().as_secs_f64() > 2.0 || t >= end) {
            last_report = Instant::now();
            progress(t, sim.steps()?);
            if watch.removed > 0 {
                eprintln!("    {} particles removed (left the domain)", watch.removed);
            }
        }
    }
    let profile = profile_source.as_ref().map(|_| sim.profile());
    let summary = summary_of(
        &mut sim,
        &name,
        wall(),
        frames.len(),
        &watch,
        profile,
        false,
    )?;
    if let (Some(source), Some(timings)) = (&profile_source, &summary.profile) {
        eprint!("{}", profile::table(timings, source));
        eprintln!(
            "  {} health checks; {} bytes read back from the device",
            watch.checks,
            sim.readback_bytes()
        );
    }
    write_summary(dir, &summary)?;
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::{Watch, events};

    /// A run whose step falls so far that the steps to its end pass the limit is stopped,
    /// naming what sets the step; one whose step holds is not.
    #[test]
    fn a_collapsed_step_stops_the_run() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/cases/hydrostatic.json");
        let scene = crate::case::load_scene(path).unwrap();
        let mut watch = Watch::new(&scene);
        // 1000 steps of 1e-4 s: 10,000 more to 1.1 s.
        assert!(watch.budget(&scene, 0.1, 1000, 1.1).is_none());
        // Then 1000 steps of 1e-9 s: 1e10 more to 10 s.
        let failure = watch.budget(&scene, 0.1 + 1e-6, 2000, 10.0).unwrap();
        assert!(failure.unstable);
        assert!(
            failure.what.contains("1.000e-9 s") && failure.what.contains("an acceleration"),
            "{}",
            failure.what
        );
    }

    #[test]
    fn events_cover_both_intervals_and_end() {
        let e = events(1.0, 0.25, 0.5);
        let t: Vec<f64> = e.iter().map(|e| e.0).collect();
        assert_eq!(t, vec![0.25, 0.5, 0.75, 1.0]);
        assert!(e[1].1 && e[1].2);
        assert!(e[0].1 && !e[0].2);
        assert!(e[3].1 && e[3].2);
    }
}
