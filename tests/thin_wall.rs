//! Thin walls (`cases/thin_gate.json`): no pair of particles interacts across one, and each
//! face's particles complete the kernel of the particles in front of it.

mod common;

use sph3::Simulation;
use sph3::kernel::{kernel_norm, kernel_w, lattice_sum, sees, thin_walls};
use sph3::observe::observed;
use sph3::params::params_for;
use sph3::state::{WATER, is_moving};

/// The gate case with the gate's centre line from `from` to `to`, `thickness` thick, and both
/// sides filled to 0.20 m where `level` (else as the case has them: 0.20 m left of x = 0.2,
/// 0.10 m right of it).
fn gate(from: [f64; 2], to: [f64; 2], thickness: f64, level: bool) -> sph3::Scene {
    common::case_with("thin_gate", |v| {
        v["walls"][1]["segment"] =
            serde_json::json!({ "from": from, "to": to, "thickness": thickness });
        if level {
            v["bodies"][1]["rectangle"]["max"] = serde_json::json!([0.4, 0.2]);
        }
    })
}

/// The case's gate, upright at x = 0.2, 5 mm thick.
fn upright() -> sph3::Scene {
    gate([0.2, -0.04], [0.2, 0.3], 0.005, false)
}

/// On the gate's initial lattice (dx = 10 mm) in four positions: as the case has it (5 mm
/// thick about a line between lattice columns); slanted by 0.09 m over its height; 10 mm thick
/// about a lattice column (which it takes out); 5 mm thick with a lattice column on its face:
/// `sees` is symmetric; no water particle sees a water particle or a face particle on the
/// gate's other side; and every water particle 2h below the surface sees a whole lattice:
/// dx^2 sum_j W_ij over what it sees is the filled lattice's sum to 1e-5 (the face particles
/// stand in for what the gate hides, once each: a gap or a doubled site would be a whole
/// kernel weight off).
#[test]
fn what_a_thin_wall_hides_its_faces_replace_once() {
    let gates = [
        ("upright", upright()),
        ("slanted", gate([0.16, -0.02], [0.25, 0.3], 0.005, true)),
        (
            "on a column",
            gate([0.205, -0.04], [0.205, 0.3], 0.01, false),
        ),
        (
            "face on a column",
            gate([0.1975, -0.04], [0.1975, 0.3], 0.005, false),
        ),
    ];
    for (slant, scene) in gates {
        let params = params_for(&scene);
        let walls = thin_walls(&params);
        assert_eq!(walls.len(), 1);
        let (h, dx, kind) = (scene.h as f32, scene.dx as f32, scene.kernel.id());
        let norm = kernel_norm(h, kind);
        let full = lattice_sum(dx, h, kind);
        let w = walls[0];
        // The side of the gate's centre line a point is on (positive left of it).
        let side = |p: [f32; 2]| (w[2] - w[0]) * (p[1] - w[1]) - (w[3] - w[1]) * (p[0] - w[0]);
        let ps = &scene.particles;
        let mut checked = 0;
        for pi in ps.iter().filter(|p| p.phase() == WATER) {
            let mut sum = 0.0f32;
            for pj in ps {
                let r = ((pi.pos[0] - pj.pos[0]).powi(2) + (pi.pos[1] - pj.pos[1]).powi(2)).sqrt();
                if r >= 2.0 * h {
                    continue;
                }
                let seen = sees(walls, pi.pos, pi.tag, pj.pos, pj.tag);
                assert_eq!(
                    seen,
                    sees(walls, pj.pos, pj.tag, pi.pos, pi.tag),
                    "symmetry"
                );
                let across = side(pi.pos) * side(pj.pos) < 0.0;
                let face = (pj.tag >> sph3::state::FACE_SHIFT) & sph3::state::FACE_MASK;
                // A face particle of the far face (side 0 is the left face).
                let far_face = face != 0 && (face - 1).is_multiple_of(2) != (side(pi.pos) > 0.0);
                if seen && is_moving(pj.phase()) {
                    assert!(
                        !across,
                        "{slant}: {:?} sees {:?} across the gate",
                        pi.pos, pj.pos
                    );
                }
                assert!(
                    !(seen && far_face),
                    "{slant}: {:?} sees the far face",
                    pi.pos
                );
                if seen {
                    sum += dx * dx * kernel_w(r, h, norm, kind);
                }
            }
            if pi.pos[1] < 0.2 - 2.0 * h {
                let level = if side(pi.pos) > 0.0 || slant == "slanted" {
                    0.2
                } else {
                    0.1
                };
                if pi.pos[1] < level - 2.0 * h {
                    assert!(
                        (sum - full).abs() < 1e-5,
                        "{slant}: at {:?} the seen lattice sums to {sum}, the full one to \
                         {full}",
                        pi.pos
                    );
                    checked += 1;
                }
            }
        }
        assert!(checked > 200, "{checked} particles checked");
    }
}

/// The gate holds 0.20 m of water against 0.10 m for 1 s on the CPU path: no particle crosses
/// it, each side keeps its particles, and the pressure dx / 2 from each face (0.05 m above the
/// floor, and 0.12 m upstream) stays within 1 % of rho g (H - y) under its own level H; the fluid settles
/// (below 0.01 m/s). The GPU runs the first 0.05 s against the CPU path.
#[test]
fn a_thin_gate_holds_two_levels_apart() {
    let scene = upright();
    let left = |p: &sph3::state::Particle| p.pos[0] < 0.2;
    let moving = |ps: &[sph3::state::Particle]| -> (usize, usize) {
        let water: Vec<_> = ps.iter().filter(|p| p.phase() == WATER).collect();
        let l = water.iter().filter(|p| left(p)).count();
        (l, water.len() - l)
    };
    let start = moving(&scene.particles);
    let mut sim = Simulation::new(scene.clone(), sph3::BackendChoice::Cpu).unwrap();
    sim.advance_to(1.0).unwrap();
    let state = sim.snapshot().unwrap();
    assert_eq!(
        moving(&state.particles),
        start,
        "particles crossed the gate"
    );
    let gamma = 1000.0 * 9.81;
    for (x, level, y) in [(0.195, 0.2, 0.05), (0.195, 0.2, 0.12), (0.205, 0.1, 0.05)] {
        {
            let p = sph3::observe::probe(
                &scene,
                &state.particles,
                sph3::observe::Select::Phase(WATER),
                sph3::case::Quantity::Pressure,
                [x, y],
            );
            let want = gamma * (level - y);
            eprintln!("p at ({x}, {y:.2}): {p:.1} Pa, hydrostatic {want:.1} Pa");
            assert!(
                (p - want).abs() < 0.01 * gamma * 0.2,
                "p at ({x}, {y}) = {p}, hydrostatic {want}"
            );
        }
    }
    let speed = observed(&scene, &state, sim.time(), "max_speed").unwrap();
    assert!(speed < 0.01, "max speed {speed} m/s");
    common::assert_gpu_window(&scene, 0.05, "thin gate", gamma * 0.2, 0.1);
}
