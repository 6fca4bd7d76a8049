//! The shipped cases, mutated as a careless edit would (a number scaled by 1e30, negated or
//! zeroed, a field dropped, a string or an array emptied): every mutation is refused with a
//! line that names a field, or accepted and runs its first steps on the CPU path; none
//! panics, and none that is accepted crawls (its steps to the end stay under the limit).

mod common;

use std::panic::{AssertUnwindSafe, catch_unwind};

use serde_json::Value;
use sph3::case::MAX_STEPS;
use sph3::{BackendChoice, Error, Simulation};

/// Mutations tried: a few hundred, from a fixed seed.
const MUTATIONS: usize = 300;
/// Steps of the start's step each accepted case is run for.
const START_STEPS: usize = 20;

/// Paths of every number, string and array in `v`, and of every object key.
fn leaves(v: &Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        Value::Object(map) => {
            for (k, child) in map {
                path.push(k.clone());
                out.push(path.clone());
                leaves(child, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (k, child) in items.iter().enumerate() {
                path.push(k.to_string());
                leaves(child, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[String]) -> &'a mut Value {
    path.iter().fold(v, |v, k| match v {
        Value::Array(items) => &mut items[k.parse::<usize>().unwrap()],
        v => &mut v[k.as_str()],
    })
}

/// Applies mutation `kind` at `path`; its description.
fn mutate(case: &mut Value, path: &[String], kind: u32) -> String {
    let (parent, key) = path.split_at(path.len() - 1);
    let target = at(case, path);
    let was = target.to_string();
    let described = |what: &str| format!("{} ({was}) {what}", path.join("."));
    match (target.clone(), kind) {
        (Value::Number(n), _) => {
            let v = n.as_f64().unwrap();
            let (new, what) = match kind % 9 {
                0 => (v * 1e30, "x 1e30"),
                1 => (v * 1e-30, "x 1e-30"),
                2 => (v * 1e6, "x 1e6"),
                3 => (v * 1e-6, "x 1e-6"),
                4 => (-v, "negated"),
                5 => (0.0, "zeroed"),
                6 => (1e308, "set to 1e308"),
                7 => (-1e308, "set to -1e308"),
                _ => (v + 0.5, "+ 0.5"),
            };
            *target = serde_json::json!(new);
            described(what)
        }
        (Value::String(_), _) => {
            *target = Value::String("nonsense".into());
            described("set to \"nonsense\"")
        }
        (Value::Array(_), k) if k % 2 == 0 => {
            *target = Value::Array(vec![]);
            described("emptied")
        }
        _ => {
            if let Value::Object(map) = at(case, parent) {
                map.remove(&key[0]);
            }
            described("removed")
        }
    }
}

#[test]
fn mutated_cases_are_refused_or_run_and_none_panics() {
    let dir = format!("{}/cases", env!("CARGO_MANIFEST_DIR"));
    let mut names: Vec<String> = (std::fs::read_dir(&dir).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut rng = common::Lcg(20261225);
    let mut pick = |n: usize| ((rng.next() as f64 + 1.0) * 0.5 * n as f64) as usize % n;
    let (mut refused, mut ran, mut stopped) = (0, 0, 0);
    for _ in 0..MUTATIONS {
        let name = &names[pick(names.len())];
        let text = std::fs::read_to_string(format!("{dir}/{name}.json")).unwrap();
        let mut case: Value = serde_json::from_str(&text).unwrap();
        let mut paths = Vec::new();
        leaves(&case, &mut Vec::new(), &mut paths);
        let path = paths[pick(paths.len())].clone();
        let what = format!("{name}: {}", mutate(&mut case, &path, pick(18) as u32));
        let parsed = catch_unwind(|| sph3::parse_scene(&case.to_string(), name))
            .unwrap_or_else(|_| panic!("{what}: parsing panicked"));
        let scene = match parsed {
            Err(Error::Case { field, message, .. }) => {
                assert!(
                    !field.is_empty() && !message.is_empty(),
                    "{what}: {message}"
                );
                refused += 1;
                continue;
            }
            Err(e) => panic!("{what}: refused without a field: {e}"),
            Ok(scene) => scene,
        };
        let end = scene.run.end_time;
        let dt = scene.start_step().dt;
        assert!(
            end / dt <= MAX_STEPS,
            "{what}: accepted with {} steps",
            end / dt
        );
        let run = catch_unwind(AssertUnwindSafe(|| {
            let mut sim = Simulation::new(scene, BackendChoice::Cpu)?;
            for k in 1..=START_STEPS {
                sim.advance_to((k as f64 * dt).min(end))?;
            }
            Ok::<_, Error>((sim.time(), sim.steps()?))
        }))
        .unwrap_or_else(|_| panic!("{what}: the run panicked"));
        match run {
            Ok((t, steps)) => {
                let projected = steps as f64 * end / t;
                assert!(
                    projected <= MAX_STEPS,
                    "{what}: {steps} steps to t = {t:e} s, {projected:e} to the end"
                );
                ran += 1;
            }
            Err(e) => {
                assert!(!e.to_string().is_empty(), "{what}");
                stopped += 1;
            }
        }
    }
    eprintln!(
        "{MUTATIONS} mutations: {refused} refused at the check, {ran} ran their first \
         {START_STEPS} steps, {stopped} stopped with an error"
    );
}

/// An edit of a case's JSON.
type Edit = fn(&mut Value);

/// The magnitudes a new user tried that were accepted and crawled or stopped at step 0 are
/// refused at the check, each naming its field.
#[test]
fn meaningless_magnitudes_are_refused_with_their_field() {
    let edits: [(&str, &str, Edit); 6] = [
        ("gravity", "darcy_column", |c| {
            c["gravity"] = serde_json::json!([1e30, -9.81])
        }),
        ("materials.sand.grain_density", "darcy_column", |c| {
            c["materials"]["sand"]["grain_density"] = serde_json::json!(1e308)
        }),
        ("materials.water.sound_speed", "darcy_column", |c| {
            c["materials"]["water"]["sound_speed"] = serde_json::json!(1e30)
        }),
        ("run.output_interval", "darcy_column", |c| {
            c["run"]["output_interval"] = serde_json::json!(1e-30)
        }),
        ("bodies[1].level", "bubble_in_sand", |c| {
            c["bodies"][1]["level"] = serde_json::json!(3.8e5)
        }),
        ("materials.water.viscosity", "dam_break", |c| {
            c["materials"]["water"]["viscosity"] = serde_json::json!(1e7)
        }),
    ];
    for (field, name, edit) in edits {
        let path = format!("{}/cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
        let mut case: Value =
            serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        edit(&mut case);
        match sph3::parse_scene(&case.to_string(), name) {
            Err(Error::Case {
                field: got,
                message,
                ..
            }) => {
                eprintln!("{name}: {got}: {message}");
                assert_eq!(got, field, "{message}");
            }
            other => panic!("{name}: {field} accepted: {:?}", other.map(|s| s.name)),
        }
    }
}

/// An `--end-time` past the step budget, or past a million outputs at the case's intervals,
/// is refused before the run starts, naming `end_time`.
#[test]
fn an_end_time_that_cannot_finish_is_refused() {
    let scene = common::case_with("dam_break", |_| {});
    let out = std::env::temp_dir().join("sph3_end_time_refused");
    for (end, says) in [(1e30, "past the limit of 1e9"), (5000.0, "rows or frames")] {
        let mut opts = sph3::run::RunOptions::new(BackendChoice::Cpu, &out);
        opts.end_time = Some(end);
        match sph3::run::run_case(scene.clone(), &opts) {
            Err(Error::Case { field, message, .. }) => {
                assert_eq!(field, "end_time", "{message}");
                assert!(message.contains(says), "{message}");
            }
            other => panic!("--end-time {end} accepted: {:?}", other.map(|s| s.steps)),
        }
    }
}
