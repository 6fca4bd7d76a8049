use sph3::backend::Backend;
use sph3::cpu::CpuBackend;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let t: f64 = std::env::args().nth(2).unwrap().parse().unwrap();
    let scene = sph3::load_scene(&path).unwrap();
    let mut b = CpuBackend::new(&scene);
    let mut tt = 0.0;
    while tt < t - 1e-9 {
        b.advance(0.05).unwrap();
        tt += 0.05;
        let mut v: Vec<_> = b.particles.iter().filter(|p| p.phase == 0).collect();
        v.sort_by(|a, b| (b.vel[0].hypot(b.vel[1])).total_cmp(&a.vel[0].hypot(a.vel[1])));
        let p = v[0];
        println!(
            "t {tt:.2} fastest {:.5} {:.5} v {:.4} {:.4} rho {:.2} p {:.1}",
            p.pos[0], p.pos[1], p.vel[0], p.vel[1], p.rho, p.p
        );
    }
}
