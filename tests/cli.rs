//! Layer 4: every case loads, malformed cases fail with the field and value named, and the CLI
//! writes the outputs scripts read.

mod common;

use std::process::Command;

use sph3::parse_scene;

fn case_json(name: &str) -> serde_json::Value {
    let path = format!("{}/cases/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The error message for the dam break case after `edit`.
fn error_after(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    error_in("dam_break", edit)
}

/// The error message for `cases/<name>.json` after `edit`.
fn error_in(name: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v = case_json(name);
    edit(&mut v);
    match parse_scene(&v.to_string(), "case.json") {
        Ok(_) => panic!("accepted a malformed case"),
        Err(e) => e.to_string(),
    }
}

fn assert_mentions(msg: &str, parts: &[&str]) {
    for p in parts {
        assert!(msg.contains(p), "`{msg}` does not mention `{p}`");
    }
}

#[test]
fn every_case_file_loads() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/cases");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "json") {
            let scene = sph3::load_scene(&path).unwrap_or_else(|e| panic!("{e}"));
            assert!(scene.moving_count() > 0, "{}", path.display());
            assert_eq!(scene.warnings(), Vec::<String>::new(), "{}", path.display());
            n += 1;
        }
    }
    assert!(n >= 2);
}

#[test]
fn dam_break_case_is_the_martin_moyce_column() {
    let s = sph3::load_scene(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/dam_break.json")).unwrap();
    assert!(s.observers.iter().any(|o| o.name() == "front"));
    let water: Vec<_> = s.particles[s.wall_count..].to_vec();
    let width = water.iter().map(|p| p.pos[0]).fold(0.0, f32::max) + 0.5 * s.dx as f32;
    let height = water.iter().map(|p| p.pos[1]).fold(0.0, f32::max) + 0.5 * s.dx as f32;
    assert!(
        (height / width - 2.0).abs() < 1e-3,
        "n^2 = {}",
        height / width
    );
}

#[test]
fn missing_field_is_named() {
    let msg = error_after(|v| {
        v.as_object_mut().unwrap().remove("particle_spacing");
    });
    assert_mentions(&msg, &["case.json", "particle_spacing", "missing"]);
    let msg = error_after(|v| {
        v["bodies"][0]["rectangle"]
            .as_object_mut()
            .unwrap()
            .remove("max");
    });
    assert_mentions(&msg, &["bodies[0].rectangle", "max"]);
}

#[test]
fn negative_spacing_is_rejected_with_its_value() {
    let msg = error_after(|v| v["particle_spacing"] = serde_json::json!(-0.01));
    assert_mentions(&msg, &["particle_spacing", "-0.01"]);
}

#[test]
fn geometry_outside_the_domain_is_rejected() {
    let msg = error_after(|v| v["bodies"][0]["rectangle"]["max"] = serde_json::json!([5.0, 0.1]));
    assert_mentions(&msg, &["bodies[0]", "outside the domain", "5.0"]);
    let msg = error_after(|v| v["walls"][0]["tank"]["max"] = serde_json::json!([0.4, 0.17]));
    assert_mentions(&msg, &["walls[0]", "outside the domain"]);
}

#[test]
fn a_malformed_thin_wall_names_its_field() {
    let segment = |v: &mut serde_json::Value, s: serde_json::Value| v["walls"][1]["segment"] = s;
    let msg = error_in("thin_gate", |v| {
        segment(
            v,
            serde_json::json!({ "from": [0.2, 0.0], "to": [0.2, 0.3], "thickness": -0.001 }),
        )
    });
    assert_mentions(&msg, &["walls[1].segment.thickness", "-0.001"]);
    let msg = error_in("thin_gate", |v| {
        segment(
            v,
            serde_json::json!({ "from": [0.2, 0.1], "to": [0.2, 0.1] }),
        )
    });
    assert_mentions(&msg, &["walls[1].segment.to", "must differ"]);
    let msg = error_in("thin_gate", |v| {
        segment(
            v,
            serde_json::json!({ "from": [0.2, 0.1], "to": [0.2, 0.9] }),
        )
    });
    assert_mentions(&msg, &["walls[1].segment", "outside the domain"]);
    let msg = error_in("thin_gate", |v| {
        v["walls"][1]["rectangle"] = serde_json::json!({ "min": [0.1, 0.1], "max": [0.2, 0.2] })
    });
    assert_mentions(&msg, &["walls[1]", "exactly one shape", "segment"]);
    let msg = error_in("thin_gate", |v| {
        let wall = v["walls"][1].clone();
        for _ in 0..4 {
            v["walls"].as_array_mut().unwrap().push(wall.clone());
        }
    });
    assert_mentions(&msg, &["walls[5].segment", "at most 4 thin walls"]);
}

#[test]
fn unknown_material_is_named() {
    let msg = error_after(|v| v["bodies"][0]["material"] = serde_json::json!("mud"));
    assert_mentions(&msg, &["bodies[0].material", "mud", "water"]);
    let msg = error_after(|v| v["observers"][0]["material"] = serde_json::json!("mud"));
    assert_mentions(&msg, &["observers[0].material", "mud"]);
}

/// The multiphase fields name themselves when wrong: surface tension pairs, coefficients, the
/// background pressure, the interface repulsion, circles.
#[test]
fn bad_interfaces_are_named() {
    let bubble = |edit: fn(&mut serde_json::Value)| error_in("rising_bubble", edit);
    let msg = bubble(|v| v["surface_tension"][0]["between"][1] = serde_json::json!("foam"));
    assert_mentions(&msg, &["surface_tension[0].between[1]", "foam"]);
    let msg = bubble(|v| v["surface_tension"][0]["between"][1] = serde_json::json!("liquid"));
    assert_mentions(&msg, &["surface_tension[0].between", "water and air"]);
    let msg = bubble(|v| v["surface_tension"][0]["coefficient"] = serde_json::json!(-1.0));
    assert_mentions(&msg, &["surface_tension[0].coefficient", "-1"]);
    let msg = bubble(|v| {
        let again = v["surface_tension"][0].clone();
        v["surface_tension"].as_array_mut().unwrap().push(again)
    });
    assert_mentions(&msg, &["surface_tension[1].between", "already"]);
    let msg = bubble(|v| v["background_pressure"] = serde_json::json!(-5.0));
    assert_mentions(&msg, &["background_pressure", "-5"]);
    let msg = bubble(|v| v["interface_repulsion"] = serde_json::json!(1.5));
    assert_mentions(&msg, &["interface_repulsion", "1.5"]);
    let msg = bubble(|v| v["materials"]["liquid"]["shifting"] = serde_json::json!(-1.0));
    assert_mentions(&msg, &["materials.liquid.shifting", "-1"]);
    let msg = error_in("granular_collapse", |v| {
        let soil = v["materials"]
            .as_object_mut()
            .unwrap()
            .values_mut()
            .next()
            .unwrap();
        soil["shifting"] = serde_json::json!(2.0);
    });
    assert_mentions(&msg, &["shifting", "fluid particles only"]);
    let msg = bubble(|v| v["bodies"][0]["circle"]["radius"] = serde_json::json!(0.0));
    assert_mentions(&msg, &["bodies[0].circle.radius", "0"]);
    let msg = bubble(|v| {
        v["bodies"][0]["rectangle"] = serde_json::json!({ "min": [0, 0], "max": [1, 1] })
    });
    assert_mentions(&msg, &["bodies[0]", "exactly one shape", "circle"]);
}

#[test]
fn typos_and_bad_kinds_are_named() {
    let msg = error_after(|v| v["run"]["end_tme"] = serde_json::json!(1.0));
    assert_mentions(&msg, &["run", "end_tme"]);
    let msg = error_after(|v| v["materials"]["water"]["kind"] = serde_json::json!("lava"));
    assert_mentions(&msg, &["materials.water.kind", "lava"]);
    // Head zones: a level or a pressure, the fluid each holds.
    let msg = error_in("darcy_column", |v| {
        v["heads"][0]["pressure"] = serde_json::json!(100.0)
    });
    assert_mentions(&msg, &["heads[0]", "not both"]);
    let msg = error_in("darcy_column", |v| {
        let zone = v["heads"][0].as_object_mut().unwrap();
        zone.remove("level");
        zone.insert("pressure".into(), serde_json::json!(100.0));
    });
    assert_mentions(&msg, &["heads[0].pressure", "holds air", "no air material"]);
    let msg = error_in("air_through_sand", |v| {
        v["observers"][7].as_object_mut().unwrap().remove("region");
    });
    assert_mentions(&msg, &["observers[7].region", "missing"]);
    let msg = error_in("air_through_sand", |v| {
        v["observers"][0]["fluid"] = serde_json::json!("sand")
    });
    assert_mentions(&msg, &["observers[0].fluid", "is a soil"]);
    let msg = error_after(|v| v["run"]["cfl"] = serde_json::json!(4.5));
    assert_mentions(&msg, &["run.cfl", "4.5"]);
    let msg = error_after(|v| v["bodies"][0]["velocity"] = serde_json::json!([1.0]));
    assert_mentions(&msg, &["bodies[0].velocity"]);
    let msg = error_after(|v| v["observers"][1]["quantity"] = serde_json::json!("temperature"));
    assert_mentions(&msg, &["observers[1].quantity", "temperature"]);
    let msg = error_after(|v| v["smoothing_ratio"] = serde_json::json!(3.0));
    assert_mentions(&msg, &["smoothing_ratio", "3"]);
    let msg = error_after(|v| v["bodies"][0]["polygon"] = serde_json::json!([[0.0, 0.0]]));
    assert_mentions(&msg, &["bodies[0]", "exactly one shape"]);
}

/// Several materials of one kind load, with ids in the order soils, waters, airs (each kind by
/// name) and each particle tagged with its own; more than the table holds, or fluids of one
/// kind that are not one fluid, are named.
#[test]
fn several_materials_of_a_kind_load_and_their_limits_are_named() {
    let scene = sph3::load_scene(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/layered_ground.json"
    ))
    .unwrap();
    let names: Vec<(&str, u32)> = (scene.materials.iter())
        .map(|m| (m.name.as_str(), m.phase))
        .collect();
    use sph3::state::{SOIL, WATER};
    assert_eq!(names, [("dense", SOIL), ("loose", SOIL), ("water", WATER)]);
    for m in &scene.materials {
        let n = (scene.particles.iter())
            .filter(|p| p.tag == m.tag())
            .count();
        assert!(n > 1000, "{}: {n} particles", m.name);
        assert_eq!(scene.material_counts()[&m.name], n);
    }
    // Stored material by material, in the order of their ids.
    let ids: Vec<u32> = (scene.particles[scene.wall_count..].iter())
        .map(|p| p.material())
        .collect();
    assert!(ids.windows(2).all(|w| w[0] <= w[1]));

    let msg = error_after(|v| {
        for k in 0..16 {
            v["materials"][format!("water{k:02}")] = v["materials"]["water"].clone();
        }
    });
    assert_mentions(&msg, &["materials", "at most 16 materials", "got 17"]);
    let msg = error_after(|v| {
        v["materials"]["brine"] = serde_json::json!({ "kind": "water", "density": 1025.0 });
    });
    assert_mentions(
        &msg,
        &[
            "materials.water.density",
            "one fluid",
            "`brine`",
            "1000",
            "1025",
        ],
    );
    let msg = error_after(|v| {
        let mut dyed = v["materials"]["water"].clone();
        dyed["sound_speed"] = serde_json::json!(20.0);
        v["materials"]["dyed"] = dyed;
    });
    assert_mentions(&msg, &["materials.water.sound_speed", "`dyed`", "20"]);
}

#[test]
fn bad_soil_parameters_are_named_with_their_values() {
    let soil = |field: &str, value: serde_json::Value| {
        let field = field.to_string();
        error_in("granular_collapse", move |v| {
            v["materials"]["rods"][field.as_str()] = value
        })
    };
    let msg = soil("friction_angle", serde_json::json!(65.0));
    assert_mentions(&msg, &["materials.rods.friction_angle", "0..=60", "65"]);
    let msg = soil("friction_angle", serde_json::json!(-1.0));
    assert_mentions(&msg, &["materials.rods.friction_angle", "-1"]);
    let msg = soil("poisson_ratio", serde_json::json!(0.5));
    assert_mentions(&msg, &["materials.rods.poisson_ratio", "0.5"]);
    let msg = soil("bulk_modulus", serde_json::json!(-7e5));
    assert_mentions(&msg, &["materials.rods.bulk_modulus", "-700000"]);
    let msg = soil("youngs_modulus", serde_json::json!(1e6));
    assert_mentions(&msg, &["materials.rods", "exactly two of"]);
    let msg = soil("cohesion", serde_json::json!(-5.0));
    assert_mentions(&msg, &["materials.rods.cohesion", "-5"]);
    let msg = soil("dilatancy_angle", serde_json::json!(30.0));
    assert_mentions(&msg, &["materials.rods.dilatancy_angle", "30"]);
    let msg = soil("sound_speed", serde_json::json!(50.0));
    assert_mentions(&msg, &["materials.rods.sound_speed", "moduli"]);
    let msg = soil("initial_stress", serde_json::json!("prestressed"));
    assert_mentions(&msg, &["materials.rods.initial_stress", "prestressed"]);
    let msg = error_in("granular_collapse", |v| {
        v["materials"]["rods"]
            .as_object_mut()
            .unwrap()
            .remove("friction_angle");
    });
    assert_mentions(&msg, &["materials.rods.friction_angle", "missing"]);
    let msg = error_after(|v| v["materials"]["water"]["friction_angle"] = serde_json::json!(30));
    assert_mentions(&msg, &["materials.water.friction_angle", "soil only"]);
    let msg = error_in("granular_collapse", |v| {
        v["bodies"][0]["hydrostatic"] = serde_json::json!(true)
    });
    assert_mentions(&msg, &["bodies[0].hydrostatic", "initial_stress"]);
    let msg = error_in("granular_collapse", |v| {
        v["observers"][1].as_object_mut().unwrap().remove("x");
    });
    assert_mentions(&msg, &["observers[1].x", "missing"]);
}

#[test]
fn bad_saturated_soil_parameters_are_named_with_their_values() {
    let sand = |field: &str, value: serde_json::Value| {
        let field = field.to_string();
        error_in("submerged_layer", move |v| {
            v["materials"]["sand"][field.as_str()] = value
        })
    };
    let msg = sand("porosity", serde_json::json!(1.2));
    assert_mentions(&msg, &["materials.sand.porosity", "(0, 1)", "1.2"]);
    let msg = sand("hydraulic_conductivity", serde_json::json!(0.0));
    assert_mentions(
        &msg,
        &[
            "materials.sand.hydraulic_conductivity",
            "between 1e-15 and 100",
            "0",
        ],
    );
    let msg = sand("grain_density", serde_json::json!(-2650.0));
    assert_mentions(&msg, &["materials.sand.grain_density", "-2650"]);
    let msg = sand("density", serde_json::json!(1800.0));
    assert_mentions(&msg, &["materials.sand.density", "1558", "1800"]);
    let msg = error_in("submerged_layer", |v| {
        v["materials"]["sand"]
            .as_object_mut()
            .unwrap()
            .remove("grain_density");
    });
    assert_mentions(
        &msg,
        &["materials.sand.grain_density", "missing", "porosity"],
    );
    let msg = error_in("submerged_layer", |v| {
        v["materials"]["water"]["porosity"] = serde_json::json!(0.4)
    });
    assert_mentions(&msg, &["materials.water.porosity", "soil only"]);
    let msg = sand("conductivity_law", serde_json::json!("ergun"));
    assert_mentions(
        &msg,
        &[
            "materials.sand",
            "conductivity_law",
            "ergun",
            "kozeny_carman",
        ],
    );
    let msg = error_in("soil_at_rest", |v| {
        v["materials"]["sand"]["conductivity_law"] = serde_json::json!("kozeny_carman")
    });
    assert_mentions(
        &msg,
        &[
            "materials.sand.conductivity_law",
            "saturated soil",
            "porosity",
        ],
    );
    let msg = error_in("soil_at_rest", |v| {
        v["materials"]["sand"]
            .as_object_mut()
            .unwrap()
            .remove("density");
    });
    assert_mentions(&msg, &["materials.sand.density", "missing"]);
    let msg = error_in("soil_at_rest", |v| {
        v["observers"][0] = serde_json::json!({
            "name": "q", "kind": "darcy_flux", "material": "sand", "y": 0.1
        })
    });
    assert_mentions(&msg, &["observers[0].material", "dry soil", "porosity"]);
    let msg = error_in("submerged_layer", |v| {
        v["observers"][0] = serde_json::json!({
            "name": "rise", "kind": "heave", "material": "sand", "span": [0.3, 0.1]
        })
    });
    assert_mentions(&msg, &["observers[0].span", "x0 < x1"]);
    let msg = error_in("submerged_layer", |v| {
        v["observers"][0] = serde_json::json!({
            "name": "rise", "kind": "heave", "material": "sand", "y": 0.1
        })
    });
    assert_mentions(&msg, &["observers[0].y", "heave"]);
    let msg = error_in("submerged_layer", |v| {
        v["observers"][0]["quantity"] = serde_json::json!("sxx")
    });
    assert_mentions(&msg, &["observers[0].quantity", "sxx", "soil material"]);
}

#[test]
fn bad_head_loss_observers_are_named_with_their_values() {
    let obs = |edit: fn(&mut serde_json::Value)| {
        error_in("sheet_pile", move |v| edit(&mut v["observers"][0]))
    };
    let msg = obs(|o| o["upstream"] = serde_json::json!("inlet"));
    assert_mentions(&msg, &["observers[0].upstream", "no head zone", "inlet"]);
    let msg = obs(|o| {
        o.as_object_mut().unwrap().remove("downstream");
    });
    assert_mentions(&msg, &["observers[0].downstream", "missing"]);
    let msg = error_in("darcy_column", |v| {
        v["observers"][0]["upstream"] = serde_json::json!("inlet");
    });
    assert_mentions(
        &msg,
        &["observers[0].upstream", "darcy_flux", "takes no upstream"],
    );
    let msg = error_in("sheet_pile", |v| {
        v["bodies"][1]["hydrostatic"] = serde_json::json!(false);
    });
    assert_mentions(&msg, &["bodies[1].level", "hydrostatic"]);
}

#[test]
fn bad_head_zones_and_gradient_observers_are_named_with_their_values() {
    let head = |edit: fn(&mut serde_json::Value)| {
        error_in("darcy_column", move |v| edit(&mut v["heads"][0]))
    };
    let msg = head(|h| h["level"] = serde_json::json!([[0.0, 0.3], [0.5, 0.31], [0.4, 0.32]]));
    assert_mentions(&msg, &["heads[0].level[2]", "increase", "0.4", "0.5"]);
    let msg = head(|h| h["level"] = serde_json::json!([[-1.0, 0.3]]));
    assert_mentions(&msg, &["heads[0].level[0]", "t >= 0", "-1"]);
    let msg = head(|h| h["level"] = serde_json::json!([]));
    assert_mentions(&msg, &["heads[0].level", "give a level"]);
    let msg = head(|h| h["region"]["max"] = serde_json::json!([0.5, 0.02]));
    assert_mentions(&msg, &["heads[0].region", "outside the domain"]);
    let msg = head(|h| h["region"]["max"] = serde_json::json!([0.0, 0.02]));
    assert_mentions(&msg, &["heads[0].region", "min < max"]);
    let msg = head(|h| h["level"] = serde_json::json!("high"));
    assert_mentions(&msg, &["heads[0].level"]);
    let msg = error_in("darcy_column", |v| {
        let zone = v["heads"][0].clone();
        v["heads"].as_array_mut().unwrap().push(zone);
    });
    assert_mentions(&msg, &["heads[1].name", "inlet"]);
    let msg = error_in("darcy_column", |v| {
        v["gravity"] = serde_json::json!([1.0, -9.81]);
    });
    assert_mentions(&msg, &["heads[0]", "gravity along -y", "1.0"]);
    let msg = error_in("soil_at_rest", |v| {
        v["heads"] = serde_json::json!([{
            "name": "inlet", "region": { "min": [0.0, 0.0], "max": [0.1, 0.02] }, "level": 0.3
        }]);
    });
    assert_mentions(&msg, &["heads[0]", "no water material"]);
    let obs = |edit: fn(&mut serde_json::Value)| {
        error_in("darcy_column", move |v| edit(&mut v["observers"][1]))
    };
    let msg = obs(|o| {
        o.as_object_mut().unwrap().remove("between");
    });
    assert_mentions(&msg, &["observers[1].between", "missing"]);
    let msg = obs(|o| o["between"] = serde_json::json!([0.13, 0.04]));
    assert_mentions(&msg, &["observers[1].between", "y0 < y1", "0.13"]);
    let msg = obs(|o| o["y"] = serde_json::json!(0.1));
    assert_mentions(&msg, &["observers[1].y", "gradient"]);
}

#[test]
fn malformed_json_reports_line_and_column() {
    let msg = match parse_scene("{ \"name\": \"x\", ", "broken.json") {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    assert_mentions(&msg, &["broken.json", "line 1"]);
}

#[test]
fn more_particles_than_the_adapter_allows_is_a_clear_error() {
    let scene =
        sph3::load_scene(concat!(env!("CARGO_MANIFEST_DIR"), "/cases/dam_break.json")).unwrap();
    let limits = wgpu::Limits {
        max_storage_buffer_binding_size: 64 * 1024,
        ..wgpu::Limits::default()
    };
    let msg = sph3::gpu::check_limits(&scene, &limits, "tiny")
        .unwrap_err()
        .to_string();
    assert_mentions(&msg, &["bodies", "particles", "tiny", "particle_spacing"]);
    assert!(sph3::gpu::check_limits(&scene, &wgpu::Limits::default(), "big").is_ok());
}

#[test]
fn run_writes_summary_observables_and_paraview_frames() {
    let out = std::env::temp_dir().join(format!("sph3-cli-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let status = Command::new(env!("CARGO_BIN_EXE_sph3"))
        .args([
            "run",
            concat!(env!("CARGO_MANIFEST_DIR"), "/cases/hydrostatic.json"),
        ])
        .args([
            "--backend",
            "cpu",
            "--end-time",
            "0.04",
            "--render",
            "pressure,speed",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "{}",
        String::from_utf8_lossy(&status.stderr)
    );
    let stderr = String::from_utf8_lossy(&status.stderr);
    assert_mentions(&stderr, &["backend: cpu", "done:"]);

    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for key in [
        "particles",
        "wall_particles",
        "steps",
        "sim_time_s",
        "wall_time_s",
        "backend",
        "adapter",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks `{key}`");
    }
    assert_eq!(summary["backend"], "cpu");
    assert_eq!(summary["particles"], 800);
    assert!((summary["sim_time_s"].as_f64().unwrap() - 0.04).abs() < 1e-9);

    let csv = std::fs::read_to_string(out.join("observables.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,\"p@0.1,0.02\",\"p@0.1,0.05\",\"p@0.1,0.08\",kinetic_energy,max_speed"
    );
    assert_eq!(lines.count(), 3, "rows at t = 0, 0.02, 0.04");

    let pvd = std::fs::read_to_string(out.join("hydrostatic.pvd")).unwrap();
    assert!(pvd.contains("frames/hydrostatic_0000.vtu"));
    let vtu = std::fs::read(out.join("frames/hydrostatic_0000.vtu")).unwrap();
    common::check_vtu(&vtu, 800);
    common::check_vtu(
        &std::fs::read(out.join("walls.vtu")).unwrap(),
        summary["wall_particles"].as_u64().unwrap() as usize,
    );
    // The pressure picture: 800 px wide, domain aspect plus the colour bar, not blank.
    let png = png::Decoder::new(std::fs::File::open(out.join("hydrostatic_pressure.png")).unwrap());
    let mut reader = png.read_info().unwrap();
    let mut rgb = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut rgb).unwrap();
    assert_eq!(info.width, 800);
    assert_eq!(info.height, (800.0f64 * 0.17 / 0.24).ceil() as u32 + 40);
    let coloured = rgb
        .chunks(3)
        .filter(|c| c[0] != c[1] || c[1] != c[2])
        .count();
    assert!(coloured > 10_000, "{coloured} coloured pixels");
    assert!(out.join("frames/hydrostatic_pressure_0000.png").exists());
    assert!(out.join("frames/hydrostatic_speed_0000.png").exists());
    assert!(out.join("hydrostatic_speed.png").exists());
    let _ = std::fs::remove_dir_all(&out);
}

/// A wall thinner than the kernel's support 2h loads, with a warning naming it and its
/// thickness, which `check` prints: the rising bubble at twice its spacing, whose 0.05 m walls
/// are then h thick, and a tank of one layer.
#[test]
fn a_wall_thinner_than_the_support_is_warned() {
    let mut v = case_json("rising_bubble");
    v["particle_spacing"] = serde_json::json!(0.025);
    let scene = parse_scene(&v.to_string(), "case.json").unwrap();
    let warnings = scene.warnings();
    assert_eq!(warnings.len(), 4, "{warnings:?}");
    assert_mentions(&warnings[0], &["walls[0]", "0.05 m thick", "2h = 0.1 m"]);
    let path = common::temp_out("thin-wall", sph3::BackendChoice::Cpu).with_extension("json");
    std::fs::write(&path, v.to_string()).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_sph3"))
        .args(["check", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_mentions(
        &String::from_utf8_lossy(&out.stdout),
        &["warning: walls[3]", "less than the kernel's support"],
    );
    let _ = std::fs::remove_file(&path);
    let mut tank = case_json("dam_break");
    tank["walls"][0]["layers"] = serde_json::json!(1);
    let scene = parse_scene(&tank.to_string(), "case.json").unwrap();
    assert_eq!(scene.warnings().len(), 1);
    assert_mentions(&scene.warnings()[0], &["walls[0]", "thick"]);
}

#[test]
fn unknown_render_field_is_named() {
    let out = Command::new(env!("CARGO_BIN_EXE_sph3"))
        .args([
            "run",
            concat!(env!("CARGO_MANIFEST_DIR"), "/cases/hydrostatic.json"),
            "--render",
            "temperature",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert_mentions(
        &String::from_utf8_lossy(&out.stderr),
        &["temperature", "pressure"],
    );
}

/// A scene that could not even be filled in this machine's memory is refused before any
/// filling, with the particle count and the memory it would need.
#[test]
fn a_scene_too_big_for_memory_is_refused_up_front() {
    if sph3::memory::available().is_none() {
        eprintln!("this system does not say how much memory it has: nothing to check against");
        return;
    }
    let clock = std::time::Instant::now();
    let msg = error_after(|v| v["particle_spacing"] = serde_json::json!(1e-8));
    assert_mentions(
        &msg,
        &["particle_spacing", "M particles", "GiB", "available"],
    );
    assert!(clock.elapsed().as_secs_f64() < 5.0, "{:?}", clock.elapsed());
}

/// `check` reports the particles and the memory each backend would need.
#[test]
fn check_reports_the_memory_a_scene_needs() {
    let out = Command::new(env!("CARGO_BIN_EXE_sph3"))
        .args([
            "check",
            concat!(env!("CARGO_MANIFEST_DIR"), "/cases/dam_break.json"),
        ])
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert_mentions(
        &text,
        &[
            "3200 moving particles",
            "memory:",
            "CPU path",
            "device memory",
        ],
    );
}

/// An adapter short of a limit the passes need is named with the limit, the need and what it
/// allows.
#[test]
fn an_adapter_short_of_a_limit_is_a_clear_error() {
    let scene = sph3::load_scene(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/cases/granular_collapse.json"
    ))
    .unwrap();
    let limits = wgpu::Limits {
        max_storage_buffers_per_shader_stage: 4,
        ..wgpu::Limits::default()
    };
    let msg = sph3::gpu::check_limits(&scene, &limits, "small")
        .unwrap_err()
        .to_string();
    assert_mentions(
        &msg,
        &[
            "small",
            "max_storage_buffers_per_shader_stage",
            "need 8",
            "allows 4",
        ],
    );
    let granted = sph3::gpu::check_limits(&scene, &wgpu::Limits::default(), "big").unwrap();
    assert_eq!(granted.max_storage_buffers_per_shader_stage, 8);
}

/// The bubble observers on a start state: a water disc of radius 0.25 m filled at R / dx = 20
/// (Hysing's test case 1 at 40 particles per diameter) moving up at 0.1 m/s has its centroid
/// at its centre, rises at 0.1 m/s and is circular within 1 %; a square's circularity is
/// sqrt(pi) / 2 = 0.886 within 3 % (the outline rounds its corners).
#[test]
fn bubble_observers_read_a_disc_and_a_square() {
    let read = |body: serde_json::Value| {
        let mut v = case_json("hydrostatic");
        v["domain"] = serde_json::json!({ "min": [-0.5, 0.0], "max": [0.5, 1.0] });
        v["particle_spacing"] = serde_json::json!(0.0125);
        v["bodies"] = serde_json::json!([body]);
        v["walls"] = serde_json::json!([]);
        v["observers"] = serde_json::json!([
            { "name": "centroid", "kind": "centroid_y", "material": "water" },
            { "name": "rise", "kind": "rise_velocity", "material": "water" },
            { "name": "circularity", "kind": "circularity", "material": "water" }
        ]);
        let scene = parse_scene(&v.to_string(), "case.json").unwrap();
        let state = sph3::snapshot::Snapshot {
            particles: scene.particles.clone(),
            records: Vec::new(),
        };
        let mut out = Vec::new();
        for o in &scene.observers {
            sph3::observe::evaluate(o, &scene, &state, 0.0, &mut out);
        }
        out
    };
    let circle: Vec<[f64; 2]> = (0..256)
        .map(|k| {
            let a = k as f64 / 256.0 * std::f64::consts::TAU;
            [0.25 * a.cos(), 0.5 + 0.25 * a.sin()]
        })
        .collect();
    let disc =
        read(serde_json::json!({ "material": "water", "polygon": circle, "velocity": [0.0, 0.1] }));
    eprintln!(
        "disc: centroid {:.5} m, rise {:.6} m/s, circularity {:.4}",
        disc[0], disc[1], disc[2]
    );
    assert!((disc[0] - 0.5).abs() < 1e-4, "centroid {}", disc[0]);
    assert!((disc[1] - 0.1).abs() < 1e-6, "rise {}", disc[1]);
    assert!((disc[2] - 1.0).abs() < 0.01, "circularity {}", disc[2]);
    let square = read(serde_json::json!({
        "material": "water", "rectangle": { "min": [-0.25, 0.25], "max": [0.25, 0.75] }
    }));
    let exact = std::f64::consts::PI.sqrt() / 2.0;
    eprintln!("square: circularity {:.4} against {exact:.4}", square[2]);
    assert!(
        (square[2] / exact - 1.0).abs() < 0.03,
        "circularity {}",
        square[2]
    );
    assert_eq!(square[1], 0.0);
}
