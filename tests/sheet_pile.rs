//! The sheet-pile case at dx = 10 mm (`cases/sheet_pile_coarse.json`; `benches/sheet_pile.rs`
//! runs its schedule through failure), on both backends: before failure the seepage under the pile matches
//! the Laplace solution on the same box (VALIDATION.md section 4).

mod common;

use sph3::Simulation;
use sph3::laplace::{Seepage, SheetPileBox, largest_exit_gradient, pressure_error, pressure_field};
use sph3::observe::observed;

const DX: f64 = 0.01;
const DOWNSTREAM_LEVEL: f64 = 0.48;
/// How long the first head is held, s.
const HOLD: f64 = 0.6;

/// The box as the case gives it: the pile 5 mm thick, its downstream face at x = 0.4.
fn geometry() -> SheetPileBox {
    SheetPileBox {
        width: 0.8,
        depth: 0.3,
        pile: [0.395, 0.4],
        tip: 0.2,
    }
}

/// At h = 0.5 h_T (Terzaghi's prism criterion on this box), raised in 0.2 s and held to 0.6 s
/// (c_v = 0.20 m^2/s over the 0.3 m of sand: the seepage is steady by then: the RMS error
/// 0.52 % at 0.6, 0.7 and 0.8 s), on the CPU path: the pore pressure within 3 % of rho_w g h of the Laplace solution at every
/// lattice point of the sand 2h from walls and pile; the exit gradient largest at the pile; no
/// heave (below 0.02 dx); the run healthy throughout. The GPU (lavapipe runs this case at a
/// tenth of the CPU path's rate on two cores) runs the first 0.03 s, the head rising, and its pore
/// pressures at the same points lie within 0.5 % of rho_w g h of the CPU path's, h the head
/// held (at 0.03 s the head is 15 % of it, and one ulp of an f32 density at c0 = 100 m/s,
/// 0.61 Pa, is 0.28 % of rho_w g h then: rounding alone takes a few).
#[test]
fn seepage_under_the_pile_matches_the_laplace_solution() {
    let laplace = Seepage::solve(geometry(), 0.0025);
    let h = 0.5 * laplace.critical_head_loss(1.65 / 1.7);
    let scene = common::case_with("sheet_pile_coarse", |v| {
        let top = DOWNSTREAM_LEVEL + h;
        v["heads"][0]["level"] =
            serde_json::json!([[0.0, DOWNSTREAM_LEVEL], [0.2, top], [HOLD, top]]);
    });
    assert_eq!(scene.dx, DX);
    let clear = 2.0 * scene.h;
    let g = geometry();
    let mut early = None;
    for backend in common::backends() {
        let mut sim = Simulation::new(scene.clone(), backend).unwrap();
        sim.advance_to(0.03)
            .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
        let state = sim.snapshot().unwrap();
        let Some(cpu) = &early else {
            early = Some(state);
            sim.advance_to(HOLD)
                .unwrap_or_else(|e| panic!("{backend:?}: {e}"));
            let state = sim.snapshot().unwrap();
            let ps = &state.particles;
            let held = observed(&scene, &state, sim.time(), "head_loss").unwrap();
            let (max, rms, n) = pressure_error(&laplace, &scene, ps, [h, DOWNSTREAM_LEVEL], clear);
            let (x_max, i_max, i_pile) = largest_exit_gradient(&laplace, &scene, ps);
            let heave = observed(&scene, &state, sim.time(), "heave").unwrap();
            eprintln!(
                "{backend:?}: h = {held:.4} m; pore pressure against Laplace at {n} points: max \
                 {:.2} %, RMS {:.2} % of rho_w g h; exit gradient largest at x = {x_max:.3} \
                 ({i_max:.3}; at the pile {i_pile:.3}); heave {:.4} dx",
                100.0 * max,
                100.0 * rms,
                heave / DX
            );
            assert!((held - h).abs() < 1e-9, "{backend:?}: head loss {held}");
            assert!(n > 500, "{backend:?}: {n} points");
            assert!(
                max < 0.03,
                "{backend:?}: pore pressure off by {max:.4} rho_w g h"
            );
            assert!(
                (x_max - (g.pile[1] + DX)).abs() < 1e-9,
                "{backend:?}: the exit gradient peaks at x = {x_max} ({i_max}), not at the pile \
                 ({i_pile})"
            );
            assert!(heave.abs() < 0.02 * DX, "{backend:?}: heave {heave}");
            continue;
        };
        // Against the CPU path's pressures at 0.03 s: the same measure, each backend's field
        // against the Laplace solution for the level then held, differenced point by point.
        let h_then = observed(&scene, &state, 0.03, "head_loss").unwrap();
        let field = |ps| pressure_field(&laplace, &scene, ps, [h_then, DOWNSTREAM_LEVEL], clear);
        let (a, b) = (field(&cpu.particles), field(&state.particles));
        // In units of rho_w g h (the field's are of the head then).
        let off = a
            .iter()
            .zip(&b)
            .map(|(a, b)| (a - b).abs() * h_then / h)
            .fold(0.0, f64::max);
        eprintln!(
            "{backend:?} at t = 0.03 s: pore pressures within {:.3} % of the CPU path's",
            100.0 * off
        );
        assert!(
            off < 0.005,
            "{backend:?}: pore pressures off the CPU path's by {off:.4}"
        );
    }
}
