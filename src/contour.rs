//! The outline of a material from its particles: the level 1/2 of its volume fraction
//! c(x) = sum_j V_j W(x - x_j) / lattice_sum over the material's particles (1 inside a body
//! filled on the lattice, 0 away from it), traced by marching squares on a grid of half a
//! spacing. Its length is the perimeter the `circularity` observer compares with the circle of
//! the same area (Hysing et al. 2009's shape measure of a rising bubble).

use crate::kernel::{kernel_norm, kernel_w, lattice_sum};

/// Length of the level-1/2 contour of the volume fraction of `points` (each with its volume
/// V_j, m^2), for spacing `dx`, smoothing length `h` and kernel `kind`; 0 without points.
pub fn perimeter(points: &[([f64; 2], f64)], dx: f64, h: f64, kind: u32) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let (lo, hi) = points.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), (p, _)| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1])],
                [hi[0].max(p[0]), hi[1].max(p[1])],
            )
        },
    );
    let support = 2.0 * h;
    let g = 0.5 * dx;
    let origin = [lo[0] - support - g, lo[1] - support - g];
    let nx = ((hi[0] - lo[0] + 2.0 * support) / g).ceil() as usize + 3;
    let ny = ((hi[1] - lo[1] + 2.0 * support) / g).ceil() as usize + 3;
    // The fraction on the grid's nodes, each particle scattered to the nodes in its support.
    let norm = kernel_norm(h as f32, kind);
    let scale = 1.0 / lattice_sum(dx as f32, h as f32, kind) as f64;
    let mut c = vec![0.0f64; nx * ny];
    let reach = (support / g).ceil() as i64;
    for (p, v) in points {
        let (ci, cj) = (
            ((p[0] - origin[0]) / g).round() as i64,
            ((p[1] - origin[1]) / g).round() as i64,
        );
        for j in (cj - reach).max(0)..=(cj + reach).min(ny as i64 - 1) {
            for i in (ci - reach).max(0)..=(ci + reach).min(nx as i64 - 1) {
                let x = origin[0] + i as f64 * g - p[0];
                let y = origin[1] + j as f64 * g - p[1];
                let r = (x * x + y * y).sqrt();
                if r < support {
                    let w = kernel_w(r as f32, h as f32, norm, kind) as f64;
                    c[j as usize * nx + i as usize] += v * w * scale;
                }
            }
        }
    }
    let at = |i: usize, j: usize| c[j * nx + i] - 0.5;
    // Marching squares: in each cell, the crossings on its edges (linear between corners),
    // joined in pairs; a saddle (all four edges crossed) is joined by the centre's sign.
    let mut length = 0.0;
    for j in 0..ny - 1 {
        for i in 0..nx - 1 {
            let v = [at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)];
            let corner = [[0.0, 0.0], [g, 0.0], [g, g], [0.0, g]];
            let mut cross = Vec::with_capacity(4);
            for e in 0..4 {
                let (a, b) = (v[e], v[(e + 1) % 4]);
                if (a < 0.0) != (b < 0.0) {
                    let t = a / (a - b);
                    let (p, q) = (corner[e], corner[(e + 1) % 4]);
                    cross.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
                }
            }
            let seg =
                |a: [f64; 2], b: [f64; 2]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt();
            match cross.len() {
                2 => length += seg(cross[0], cross[1]),
                4 => {
                    // Edges 0..3 crossed in order; the centre decides which corners connect.
                    let centre = v.iter().sum::<f64>() / 4.0;
                    if (centre < 0.0) == (v[0] < 0.0) {
                        length += seg(cross[0], cross[1]) + seg(cross[2], cross[3]);
                    } else {
                        length += seg(cross[3], cross[0]) + seg(cross[1], cross[2]);
                    }
                }
                _ => {}
            }
        }
    }
    length
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::KERNEL_WENDLAND_C2;

    /// Lattice sites ((i + 1/2) dx, (j + 1/2) dx) inside a shape, each with volume dx^2.
    fn filled(dx: f64, n: i64, inside: impl Fn(f64, f64) -> bool) -> Vec<([f64; 2], f64)> {
        let mut out = Vec::new();
        for j in -n..n {
            for i in -n..n {
                let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
                if inside(x, y) {
                    out.push(([x, y], dx * dx));
                }
            }
        }
        out
    }

    /// A disc of radius R filled on the lattice at R / dx = 20 (Hysing's test case 1 at 40
    /// particles per diameter): the contour's length within 1 % of 2 pi R (+0.6 %, the
    /// lattice's staircase showing through the smoothing); a square's within
    /// 3 % of its own (the smoothed fraction rounds its corners, with a radius of about 2 dx:
    /// 2.2 % short at a side of 40 dx).
    #[test]
    fn a_disc_and_a_square_have_their_perimeters() {
        let (dx, r) = (0.0125, 0.25);
        let disc = filled(dx, 40, |x, y| x * x + y * y < r * r);
        let p = perimeter(&disc, dx, 2.0 * dx, KERNEL_WENDLAND_C2);
        let exact = 2.0 * std::f64::consts::PI * r;
        assert!((p / exact - 1.0).abs() < 0.01, "disc: {p} against {exact}");
        let square = filled(dx, 40, |x, y| x.abs() < r && y.abs() < r);
        let p = perimeter(&square, dx, 2.0 * dx, KERNEL_WENDLAND_C2);
        assert!(
            (p / (8.0 * r) - 1.0).abs() < 0.03,
            "square: {p} against {}",
            8.0 * r
        );
        assert!(p < 8.0 * r, "square: {p} against {}", 8.0 * r);
        assert_eq!(perimeter(&[], dx, 2.0 * dx, KERNEL_WENDLAND_C2), 0.0);
    }
}
