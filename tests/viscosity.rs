//! The fluids' laminar viscosity: the pair force's continuum limit on a lattice (the Laplacian
//! of a Taylor-Green cell; the whole shear stress mu (grad v + grad v^T) carried across a change
//! of viscosity), and its stability at the viscous step limit. CPU path; the registry's twin
//! test compares the GPU's `momentum` with it on a viscous water-air state.

mod common;

use sph3::cpu::CpuBackend;
use sph3::schedule::pass;
use sph3::state::{AIR, HEALTHY, Particle, WATER};
use sph3::{BackendChoice, Scene, Simulation};

/// The accelerations `momentum` gives `scene`'s particles at zero pressure (hashed, walls
/// updated).
fn viscous_accelerations(scene: &Scene) -> (Vec<Particle>, Vec<[f32; 2]>) {
    let mut cpu = CpuBackend::new(scene);
    common::hash_then(&mut cpu, 1e-6, &["wall_state"]);
    for p in cpu.state.buf.particles.iter_mut() {
        p.p = 0.0;
    }
    cpu.run_pass(pass("momentum"));
    let acc = cpu.state.buf.rates.iter().map(|r| r.acc).collect();
    (cpu.state.buf.particles.clone(), acc)
}

/// nu lap v = -2 pi^2 nu v of the Taylor-Green cell at a particle.
fn laplacian(p: &Particle, nu: f64) -> [f64; 2] {
    (p.vel).map(|v| -2.0 * std::f64::consts::PI.powi(2) * nu * v as f64)
}

/// The water particles' accelerations where `keep(x, y)` against nu lap v: the projection
/// sum a . lap / sum lap . lap and the RMS error relative to |lap|.
fn against_laplacian(
    particles: &[Particle],
    acc: &[[f32; 2]],
    nu: f64,
    keep: impl Fn(f32, f32) -> bool,
) -> (f64, f64) {
    let (mut along, mut norm, mut off) = (0.0, 0.0, 0.0);
    for (p, a) in particles.iter().zip(acc) {
        if p.phase() != WATER || !keep(p.pos[0], p.pos[1]) {
            continue;
        }
        let lap = laplacian(p, nu);
        let a = a.map(|a| a as f64);
        along += a[0] * lap[0] + a[1] * lap[1];
        norm += lap[0] * lap[0] + lap[1] * lap[1];
        off += (a[0] - lap[0]).powi(2) + (a[1] - lap[1]).powi(2);
    }
    (along / norm, (off / norm).sqrt())
}

/// On the lattice, away from the walls (0.2 of the cell), the viscous acceleration of the
/// Taylor-Green cell is nu lap v = -2 pi^2 nu v within 1 % at 40 and 80 particles across it
/// (measured: +0.30 % and +0.47 %; Morris et al.'s form, which takes the pair's whole relative
/// velocity, gives -1.85 % and -1.59 %).
#[test]
fn laminar_viscosity_gives_the_laplacian_of_a_taylor_green_cell() {
    let nu = 1.0;
    for dx in [0.025, 0.0125] {
        let (particles, acc) =
            viscous_accelerations(&common::taylor_green(dx, 1000.0 * nu, 1.0, 0.0));
        let inner = |x: f32, y: f32| (0.2..0.8).contains(&x) && (0.2..0.8).contains(&y);
        let (ratio, rms) = against_laplacian(&particles, &acc, nu, inner);
        eprintln!("dx = {dx}: viscous acceleration / nu lap v = {ratio:.4}, RMS error {rms:.4}");
        assert!((ratio - 1.0).abs() < 0.01, "dx = {dx}: {ratio}");
        assert!(rms < 0.02, "dx = {dx}: RMS {rms}");
    }
}

/// The same cell beside its free-slip walls, which carry the fluid's velocity reflected,
/// v_f - 2 (v_f . n) n: in the band within 2h of them, where part of each support lies in the
/// wall, the viscous acceleration's projection on nu lap v within 8 % and its RMS error below 3
/// times |nu lap v|, and over the whole cell the viscous dissipation sum_i m_i v_i . a_i within
/// 3 % of the exact one, at 40 and 80 particles across (measured: +4.5 %, +5.5 %; RMS 1.53, 2.40,
/// most of it in the corners, where the wall's single normal is diagonal; dissipation +1.9 %,
/// +1.5 %). Without a wall share the velocity normal to a wall, which grows from it, meets a
/// one-sided sum: -27 %, RMS 4.34 and 8.66, and the dissipation 10.6 % and 5.0 % low.
#[test]
fn laminar_viscosity_gives_the_laplacian_beside_free_slip_walls() {
    let nu = 1.0;
    for dx in [0.025, 0.0125] {
        let (particles, acc) =
            viscous_accelerations(&common::taylor_green(dx, 1000.0 * nu, 1.0, 0.0));
        let band = 4.0 * dx as f32;
        let inner = |x: f32| (band..1.0 - band).contains(&x);
        let (ratio, rms) = against_laplacian(&particles, &acc, nu, |x, y| !(inner(x) && inner(y)));
        let (mut dissipation, mut exact) = (0.0, 0.0);
        for (p, a) in particles
            .iter()
            .zip(&acc)
            .filter(|(p, _)| p.phase() == WATER)
        {
            let (v, lap) = (p.vel.map(|v| v as f64), laplacian(p, nu));
            dissipation += p.mass as f64 * (v[0] * a[0] as f64 + v[1] * a[1] as f64);
            exact += p.mass as f64 * (v[0] * lap[0] + v[1] * lap[1]);
        }
        let dissipation = dissipation / exact;
        eprintln!("dx = {dx}: the cell's viscous dissipation / exact = {dissipation:.4}");
        assert!(
            (dissipation - 1.0).abs() < 0.03,
            "dx = {dx}: dissipation {dissipation}"
        );
        eprintln!(
            "dx = {dx}: beside the walls, viscous acceleration / nu lap v = {ratio:.4}, RMS error {rms:.4}"
        );
        assert!((ratio - 1.0).abs() < 0.08, "dx = {dx}: {ratio}");
        assert!(rms < 3.0, "dx = {dx}: RMS {rms}");
    }
}

/// Water (mu 10) under air (mu 1) at y = 0.5 in a closed unit tank, sheared as u = (0, x - 0.5):
/// a rotation plus a strain, with shear stress tau_xy = mu (du/dy + dv/dx) = mu in each fluid.
/// The viscous force on a band 0.6 wide and 0.3 deep about the interface (6 dx beyond it, and
/// 8 dx from the walls) is the difference of the stresses on its faces, (mu_air - mu_water) 0.6
/// = -5.4 N/m along x (its pairs inside cancel): within 8 %, the square lattice's own error
/// (this kernel's fourth moment there carries 0.959 of the continuum's shear stress; measured:
/// -5.058, -6.3 %). A stress of mu grad v alone (Morris et al.'s form) carries mu du/dy = 0
/// through the faces and gives no force.
#[test]
fn laminar_viscosity_carries_the_shear_stress_across_a_change_of_viscosity() {
    let json = serde_json::json!({
        "name": "sheared_layers",
        "domain": { "min": [-0.1, -0.1], "max": [1.1, 1.1] },
        "particle_spacing": 0.025, "smoothing_ratio": 2.0, "kernel": "wendland_c2",
        "gravity": [0.0, 0.0], "background_pressure": 1000.0,
        "materials": {
            "water": {
                "kind": "water", "density": 1000.0, "viscosity": 10.0, "sound_speed": 10.0,
                "viscosity_alpha": 0.0
            },
            "air": { "kind": "air", "density": 100.0, "viscosity": 1.0, "viscosity_alpha": 0.0 }
        },
        "bodies": [
            { "material": "air", "rectangle": { "min": [0.0, 0.5], "max": [1.0, 1.0] } },
            { "material": "water", "rectangle": { "min": [0.0, 0.0], "max": [1.0, 1.0] } }
        ],
        "walls": [ common::closed_tank() ],
        "run": { "end_time": 1.0, "cfl": 0.25, "output_interval": 0.1 }
    });
    let mut scene = sph3::parse_scene(&json.to_string(), "sheared_layers.json").unwrap();
    for p in scene
        .particles
        .iter_mut()
        .filter(|p| p.phase() == WATER || p.phase() == AIR)
    {
        p.vel = [0.0, p.pos[0] - 0.5];
    }
    let (particles, acc) = viscous_accelerations(&scene);
    let band = |p: &Particle| (0.2..0.8).contains(&p.pos[0]) && (0.35..0.65).contains(&p.pos[1]);
    let force: [f64; 2] = (particles.iter().zip(&acc))
        .filter(|(p, _)| (p.phase() == WATER || p.phase() == AIR) && band(p))
        .fold([0.0; 2], |f, (p, a)| {
            [
                f[0] + p.mass as f64 * a[0] as f64,
                f[1] + p.mass as f64 * a[1] as f64,
            ]
        });
    let expected = (1.0 - 10.0) * 0.6;
    eprintln!("force on the band {force:?} N/m against ({expected}, 0)");
    assert!((force[0] / expected - 1.0).abs() < 0.08, "{force:?}");
    assert!(force[1].abs() < 0.02 * expected.abs(), "{force:?}");
}

/// The Taylor-Green cell at nu = 1 (Re = 0.5), where the viscous limit sets the step, runs
/// healthy for 1 s; its kinetic energy stays below 1 % of its start from 0.2 s on (what is left
/// is the start's sound, 0.4 % at most) and ends below 0.1 % (measured 1.8e-7). At the
/// Laplacian's step limit, 0.125 h^2 / nu, the central force's velocity along the pairs grows
/// instead.
#[test]
fn a_taylor_green_cell_decays_stably_at_the_viscous_step_limit() {
    let scene = common::taylor_green(0.025, 1000.0, 0.5, 0.0);
    let energy = |ps: &[Particle]| -> f64 {
        (ps.iter().filter(|p| p.phase() == WATER))
            .map(|p| 0.5 * p.mass as f64 * (p.vel[0] as f64).hypot(p.vel[1] as f64).powi(2))
            .sum()
    };
    let mut sim = Simulation::new(scene, BackendChoice::Cpu).unwrap();
    let start = energy(&sim.particles().unwrap());
    for k in 1..=10 {
        let t = 0.1 * k as f64;
        sim.advance_to(t).unwrap();
        assert_eq!(sim.health().unwrap().bad, HEALTHY);
        let e = energy(&sim.particles().unwrap()) / start;
        eprintln!("t = {t:.1}: kinetic energy / start {e:.3e}");
        if k >= 2 {
            assert!(e < 0.01, "t = {t:.1}: {e}");
        }
        if k == 10 {
            assert!(e < 1e-3, "t = {t:.1}: {e}");
        }
    }
}
