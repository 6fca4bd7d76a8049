//! Checkpoints and resumed runs: a run stopped at any moment and taken up from its checkpoint
//! ends where the uninterrupted run ends, its frames, observables and summary continued
//! without gaps or duplicates: on the CPU path to the bit, on the GPU within the twin
//! tolerance.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

use sph3::run::{RunOptions, run_case};
use sph3::{BackendChoice, Error};

/// The case and how far it runs: soil, pore water, drag and a held head, so every kind of
/// buffer a coupled run carries is in the checkpoint.
const CASE: &str = "darcy_column";
const END: f64 = 0.05;

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph3_resume_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn bytes(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The files a run writes that a resumed run must reproduce.
fn outputs(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut files = vec![
        "observables.csv".to_string(),
        format!("{CASE}.pvd"),
        "walls.vtu".into(),
    ];
    let mut frames: Vec<String> = (std::fs::read_dir(dir.join("frames")).unwrap())
        .map(|e| format!("frames/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    frames.sort();
    files.extend(frames);
    files
        .into_iter()
        .map(|f| (f.clone(), bytes(&dir.join(f))))
        .collect()
}

fn options(backend: BackendChoice, out: &Path) -> RunOptions {
    let mut opts = RunOptions::new(backend, out);
    opts.end_time = Some(END);
    opts
}

/// Stopped three times by its interrupt flag (each at the next output row, with a checkpoint
/// and a summary marked interrupted) and resumed each time, the run writes the same frames,
/// observables and walls as the uninterrupted one, to the byte, and the same step count.
#[test]
fn a_run_interrupted_and_resumed_repeats_the_uninterrupted_one_bit_for_bit() {
    let scene = common::case_with(CASE, |_| {});
    let whole = dir("whole");
    let reference = run_case(scene.clone(), &options(BackendChoice::Cpu, &whole)).unwrap();
    let parts = dir("parts");
    let flag = Arc::new(AtomicBool::new(true));
    let mut opts = options(BackendChoice::Cpu, &parts);
    opts.interrupt = Some(flag.clone());
    let mut stops = Vec::new();
    for _ in 0..3 {
        match run_case(scene.clone(), &opts) {
            Err(Error::Interrupted(_)) => {}
            other => panic!("not interrupted: {:?}", other.map(|s| s.sim_time_s)),
        }
        let summary: serde_json::Value =
            serde_json::from_slice(&bytes(&parts.join("summary.json"))).unwrap();
        assert_eq!(summary["interrupted"], true);
        stops.push(summary["sim_time_s"].as_f64().unwrap());
        opts.resume = true;
    }
    assert!(stops.windows(2).all(|w| w[0] < w[1]), "stops at {stops:?}");
    flag.store(false, Ordering::Relaxed);
    let resumed = run_case(scene, &opts).unwrap();
    assert_eq!(resumed.steps, reference.steps);
    assert!(!resumed.interrupted);
    let (a, b) = (outputs(&whole), outputs(&parts));
    assert_eq!(a.len(), b.len());
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs after resuming at {stops:?}");
    }
}

/// On the GPU (lavapipe in CI): stopped once and resumed, the final particles agree with the
/// uninterrupted GPU run's within the twin tests' tolerance.
#[test]
fn a_gpu_run_resumes_from_its_checkpoint() {
    if common::gpu().is_none() {
        return;
    }
    // Two output rows: stopped at the first.
    let end = 0.02;
    let scene = common::case_with(CASE, |_| {});
    let run = |out: &Path, interrupt: bool, resume: bool| {
        let mut opts = options(BackendChoice::Gpu, out);
        opts.end_time = Some(end);
        opts.frames = false;
        opts.interrupt = Some(Arc::new(AtomicBool::new(interrupt)));
        opts.resume = resume;
        run_case(scene.clone(), &opts)
    };
    let whole = dir("gpu_whole");
    run(&whole, false, false).unwrap();
    let parts = dir("gpu_parts");
    assert!(matches!(
        run(&parts, true, false),
        Err(Error::Interrupted(_))
    ));
    run(&parts, false, true).unwrap();
    let csv = |d: &Path| String::from_utf8(bytes(&d.join("observables.csv"))).unwrap();
    let (a, b) = (csv(&whole), csv(&parts));
    let rows = |s: &str| -> Vec<Vec<f64>> {
        (s.lines().skip(1))
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect()
    };
    let (a, b) = (rows(&a), rows(&b));
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(&b) {
        for (u, v) in x.iter().zip(y) {
            assert!(
                (u - v).abs() <= 1e-4 * u.abs().max(1.0),
                "{x:?} against {y:?}"
            );
        }
    }
}

/// The binary killed (SIGKILL) at five moments from a fixed seed and resumed each time from
/// its last checkpoint ends with the uninterrupted run's last frame, to the byte.
#[test]
fn a_run_killed_five_times_and_resumed_ends_as_the_uninterrupted_one() {
    let bin = env!("CARGO_BIN_EXE_sph3");
    let case = format!("{}/cases/{CASE}.json", env!("CARGO_MANIFEST_DIR"));
    // Long enough (about 7 s on two cores) that five kills land inside it.
    let end = "0.1";
    let base = ["run", &case, "--backend", "cpu", "--end-time", end, "-q"];
    let whole = dir("bin_whole");
    let status = (Command::new(bin).args(base).arg("--out").arg(&whole))
        .status()
        .unwrap();
    assert!(status.success());
    let parts = dir("bin_parts");
    let mut rng = common::Lcg(31);
    let mut kills = 0;
    for _ in 0..5 {
        let mut cmd = Command::new(bin);
        cmd.args(base).args(["--checkpoint-every", "0.0005"]);
        match parts.join("checkpoint.sph3").exists() {
            true => cmd.arg("--resume").arg(&parts),
            false => cmd.arg("--out").arg(&parts),
        };
        let mut child = cmd.spawn().unwrap();
        let wait = 0.3 + 0.45 * (rng.next() as f64 + 1.0);
        std::thread::sleep(std::time::Duration::from_secs_f64(wait));
        if child.try_wait().unwrap().is_none() {
            child.kill().unwrap();
            kills += 1;
        }
        child.wait().unwrap();
    }
    assert!(
        kills >= 3,
        "only {kills} of the runs were still going when killed"
    );
    let status = (Command::new(bin).args(base).arg("--resume").arg(&parts))
        .status()
        .unwrap();
    assert!(status.success());
    for file in ["observables.csv", &format!("frames/{CASE}_0001.vtu")] {
        assert!(
            bytes(&whole.join(file)) == bytes(&parts.join(file)),
            "{file} differs"
        );
    }
}

/// A checkpoint is refused for another case and for its own case edited, with a message that
/// says so; a directory without one names the file it looked for.
#[test]
fn a_checkpoint_of_another_case_is_refused() {
    let scene = common::case_with(CASE, |_| {});
    let out = dir("refused");
    let mut opts = options(BackendChoice::Cpu, &out);
    opts.interrupt = Some(Arc::new(AtomicBool::new(true)));
    assert!(matches!(run_case(scene, &opts), Err(Error::Interrupted(_))));
    opts.interrupt = None;
    opts.resume = true;
    let other = common::case_with("quick_condition", |_| {});
    let edited = common::case_with(CASE, |v| {
        v["materials"]["sand"]["friction_angle"] = 35.0.into()
    });
    for (scene, says) in [
        (other, "not of `quick_condition`"),
        (edited, "as it was then"),
    ] {
        match run_case(scene, &opts) {
            Err(Error::Checkpoint(message)) => assert!(message.contains(says), "{message}"),
            other => panic!("resumed: {:?}", other.map(|s| s.sim_time_s)),
        }
    }
    let empty = dir("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let mut opts = options(BackendChoice::Cpu, &empty);
    opts.resume = true;
    match run_case(common::case_with(CASE, |_| {}), &opts) {
        Err(Error::Io { path, .. }) => assert!(path.ends_with("checkpoint.sph3")),
        other => panic!("resumed: {:?}", other.map(|s| s.sim_time_s)),
    }
}
