//! Steady seepage under a sheet pile on a grid: the head's equation div (k grad H) = 0 in a box
//! of isotropic ground (homogeneous, or of a conductivity that varies from cell to cell: layered
//! ground) with an impermeable floor and sides and an impermeable pile, the head given on the
//! ground's surface on each side of the pile; and Terzaghi's prism criterion for piping from
//! it. The reference the sheet-pile case's pore pressures and critical head are
//! compared with (`VALIDATION.md` section 4).
//!
//! Finite volumes on square cells (a five-point stencil, each face's conductance the harmonic
//! mean of its two cells' conductivities, which carries the flux across a change of
//! conductivity exactly), solved by conjugate gradients in f64 for the normalised head
//! phi = (H - H_down) / (H_up - H_down), which the equation's linearity makes independent of the
//! head loss (and of the conductivity's scale).

use crate::case::{Quantity, Scene};
use crate::observe::{Select, gradient, probe};
use crate::state::{Particle, WATER};

/// The sand of a sheet-pile box: x in [0, width], y in [0, depth] (the sand surface), with the
/// pile occupying x in `pile` = [x0, x1] from its `tip` up through the surface. The upstream
/// head acts on the surface at x < x0, the downstream one at x > x1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SheetPileBox {
    pub width: f64,
    pub depth: f64,
    pub pile: [f64; 2],
    pub tip: f64,
}

impl SheetPileBox {
    /// The pile's embedment below the sand surface.
    pub fn embedment(&self) -> f64 {
        self.depth - self.tip
    }
}

/// The normalised head on a grid of square cells (NaN inside the pile).
#[derive(Clone, Debug)]
pub struct Seepage {
    pub geometry: SheetPileBox,
    pub cell: f64,
    nx: usize,
    ny: usize,
    phi: Vec<f64>,
}

impl Seepage {
    /// Solves for homogeneous ground on cells of size `cell` (at least 8 across the pile's
    /// embedment; the box and the pile's edges need not fall on cell edges: a cell whose centre
    /// is in the pile is pile, and a pile thinner than a cell that stands between two cells'
    /// centres cuts their face).
    pub fn solve(geometry: SheetPileBox, cell: f64) -> Seepage {
        Self::solve_with(geometry, cell, |_, _| 1.0)
    }

    /// Solves for ground of conductivity `k(x, y)` (any unit: only its ratios count), taken at
    /// each cell's centre.
    pub fn solve_with(geometry: SheetPileBox, cell: f64, k: impl Fn(f64, f64) -> f64) -> Seepage {
        let nx = (geometry.width / cell).round() as usize;
        let ny = (geometry.depth / cell).round() as usize;
        let centre = |i: usize, j: usize| ((i as f64 + 0.5) * cell, (j as f64 + 0.5) * cell);
        let solid: Vec<bool> = (0..nx * ny)
            .map(|k| {
                let (x, y) = centre(k % nx, k / nx);
                x > geometry.pile[0] && x < geometry.pile[1] && y > geometry.tip
            })
            .collect();
        let solid = &solid;
        let conductivity: Vec<f64> = (0..nx * ny)
            .map(|c| {
                let (x, y) = centre(c % nx, c / nx);
                k(x, y)
            })
            .collect();
        let k = &conductivity;
        // A face's conductance: the harmonic mean of its cells' (1 in homogeneous ground).
        let face = |a: usize, b: usize| 2.0 * k[a] * k[b] / (k[a] + k[b]);
        // Surface cells carry a Dirichlet face (half a cell away: conductance 2) with phi = 1
        // upstream, 0 downstream.
        let top = |i: usize| -> Option<f64> {
            let k = (ny - 1) * nx + i;
            if solid[k] {
                return None;
            }
            let (x, _) = centre(i, ny - 1);
            Some(if x < geometry.pile[0] { 1.0 } else { 0.0 })
        };
        // A pile thinner than a cell may stand between two cells' centres: their face is cut.
        let cut = |c: usize, m: usize| {
            let (a, b) = (centre(c % nx, c / nx), centre(m % nx, m / nx));
            a.1 > geometry.tip && geometry.pile[0] < a.0.max(b.0) && geometry.pile[1] > a.0.min(b.0)
        };
        let neighbours = move |c: usize| {
            let (i, j) = (c % nx, c / nx);
            let mut n = [usize::MAX; 4];
            if i > 0 {
                n[0] = c - 1;
            }
            if i + 1 < nx {
                n[1] = c + 1;
            }
            if j > 0 {
                n[2] = c - nx;
            }
            if j + 1 < ny {
                n[3] = c + nx;
            }
            n.into_iter()
                .filter(move |&m| m != usize::MAX && !solid[m] && !cut(c, m))
        };
        // A phi = b with A = -div (k grad), symmetric positive definite.
        let apply = |phi: &[f64], out: &mut [f64]| {
            for c in 0..nx * ny {
                if solid[c] {
                    out[c] = 0.0;
                    continue;
                }
                let mut s = 0.0;
                for m in neighbours(c) {
                    s += face(c, m) * (phi[c] - phi[m]);
                }
                if c >= (ny - 1) * nx && top(c % nx).is_some() {
                    s += 2.0 * k[c] * phi[c];
                }
                out[c] = s;
            }
        };
        let mut b = vec![0.0; nx * ny];
        for i in 0..nx {
            if let Some(v) = top(i) {
                let c = (ny - 1) * nx + i;
                b[c] = 2.0 * k[c] * v;
            }
        }
        let mut phi = vec![0.0; nx * ny];
        conjugate_gradients(&apply, &b, &mut phi, 1e-12);
        for (k, &s) in solid.iter().enumerate() {
            if s {
                phi[k] = f64::NAN;
            }
        }
        Seepage {
            geometry,
            cell,
            nx,
            ny,
            phi,
        }
    }

    /// Normalised head at a point of the sand: bilinear between cell centres and, above the top
    /// row, the surface's given head; corners in the pile left out (their weight shared by the
    /// others, as the no-flow face has it). NaN in the pile.
    pub fn phi(&self, x: f64, y: f64) -> f64 {
        let g = &self.geometry;
        if x > g.pile[0] && x < g.pile[1] && y > g.tip {
            return f64::NAN;
        }
        let fx = (x / self.cell - 0.5).clamp(0.0, (self.nx - 1) as f64);
        let i = (fx as usize).min(self.nx - 2);
        let a = fx - i as f64;
        // Rows: the cell centres, then the surface at y = depth.
        let top_centre = (self.ny as f64 - 0.5) * self.cell;
        let (j, b) = if y >= top_centre {
            (self.ny - 1, ((y - top_centre) / (0.5 * self.cell)).min(1.0))
        } else {
            let fy = (y / self.cell - 0.5).max(0.0);
            let j = (fy as usize).min(self.ny - 2);
            (j, fy - j as f64)
        };
        let at = |i: usize, j: usize| {
            // A corner across a pile thinner than a cell is left out, as one in the pile is.
            let (xc, yc) = ((i as f64 + 0.5) * self.cell, (j as f64 + 0.5) * self.cell);
            if yc > g.tip && g.pile[0] < x.max(xc) && g.pile[1] > x.min(xc) {
                return f64::NAN;
            }
            if j < self.ny {
                return self.phi[j * self.nx + i];
            }
            match xc {
                xc if xc < g.pile[0] => 1.0,
                xc if xc > g.pile[1] => 0.0,
                _ => f64::NAN,
            }
        };
        let corners = [
            ((1.0 - a) * (1.0 - b), at(i, j)),
            (a * (1.0 - b), at(i + 1, j)),
            ((1.0 - a) * b, at(i, j + 1)),
            (a * b, at(i + 1, j + 1)),
        ];
        let (mut sum, mut weight) = (0.0, 0.0);
        for (w, v) in corners {
            if v.is_finite() {
                sum += w * v;
                weight += w;
            }
        }
        if weight > 0.0 { sum / weight } else { f64::NAN }
    }

    /// Mean normalised excess head on the base of Terzaghi's prism: the line at the pile's tip
    /// from its downstream face to half the embedment beyond it.
    pub fn prism_head(&self) -> f64 {
        let g = &self.geometry;
        let (x0, x1) = (g.pile[1], g.pile[1] + 0.5 * g.embedment());
        let n = 200;
        (0..n)
            .map(|k| self.phi(x0 + (k as f64 + 0.5) / n as f64 * (x1 - x0), g.tip))
            .sum::<f64>()
            / n as f64
    }

    /// Terzaghi's critical head loss: the prism's weight under water, gamma' D (D / 2), equals
    /// the uplift gamma_w h_a (D / 2) with h_a = h prism_head, so h_cr = i_cr D / prism_head
    /// (i_cr = gamma' / gamma_w).
    pub fn critical_head_loss(&self, i_cr: f64) -> f64 {
        i_cr * self.geometry.embedment() / self.prism_head()
    }

    /// Upward gradient, per unit head loss, over the top `thickness` of the sand at `x`
    /// downstream: phi at `depth - thickness` over `thickness`.
    pub fn exit_gradient(&self, x: f64, thickness: f64) -> f64 {
        let g = &self.geometry;
        (self.phi(x, g.depth - thickness) - self.phi(x, g.depth)) / thickness
    }
}

/// The pore-pressure error of a simulation of the box against the Laplace solution for head
/// loss `h` over the downstream piezometric level `level`, in units of rho_w |g| h, at each
/// lattice point ((i + 1/2) dx, (j + 1/2) dx) of the sand at least `clear` from the walls, the
/// floor and the pile (row by row).
pub fn pressure_field(
    seepage: &Seepage,
    scene: &Scene,
    particles: &[Particle],
    [h, level]: [f64; 2],
    clear: f64,
) -> Vec<f64> {
    let g = seepage.geometry;
    let rho_w = scene.first_of(WATER).map_or(f64::NAN, |m| m.rho0);
    let (dx, rho_g) = (scene.dx, rho_w * scene.gravity[1].abs());
    let n = |len: f64| (len / dx).round() as usize;
    let mut errs = Vec::new();
    for j in 0..n(g.depth) {
        for i in 0..n(g.width) {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            let off_pile = x < g.pile[0] - clear || x > g.pile[1] + clear || y < g.tip - clear;
            if x < clear || x > g.width - clear || y < clear || !off_pile {
                continue;
            }
            let p = probe(
                scene,
                particles,
                Select::Phase(WATER),
                Quantity::Pressure,
                [x, y],
            );
            let head = level + h * seepage.phi(x, y);
            errs.push((p - rho_g * (head - y)) / (rho_g * h));
        }
    }
    errs
}

/// Largest and RMS of [`pressure_field`], with the number of points.
pub fn pressure_error(
    seepage: &Seepage,
    scene: &Scene,
    particles: &[Particle],
    heads: [f64; 2],
    clear: f64,
) -> (f64, f64, usize) {
    let errs = pressure_field(seepage, scene, particles, heads, clear);
    let max = errs.iter().fold(0.0f64, |m, e| m.max(e.abs()));
    let rms = (errs.iter().map(|e| e * e).sum::<f64>() / errs.len() as f64).sqrt();
    (max, rms, errs.len())
}

/// The upward hydraulic gradient of a simulation over the top `2 dx` of the sand downstream, in
/// stations 2 dx wide from the pile's face to 2 dx from the wall: the centre and value of the
/// largest, and the value at the pile.
pub fn largest_exit_gradient(
    seepage: &Seepage,
    scene: &Scene,
    particles: &[Particle],
) -> (f64, f64, f64) {
    let (g, w) = (seepage.geometry, 2.0 * scene.dx);
    let (mut best, mut at_pile) = ((f64::NAN, f64::NEG_INFINITY), f64::NAN);
    let mut x = g.pile[1];
    while x + w <= g.width - w + 1e-9 {
        let i = gradient(scene, particles, [g.depth - w, g.depth], [x, x + w]);
        if at_pile.is_nan() {
            at_pile = i;
        }
        if i > best.1 {
            best = (x + 0.5 * w, i);
        }
        x += w;
    }
    (best.0, best.1, at_pile)
}

/// Solves A x = b for a symmetric positive definite A given as `apply`, from `x`, to a relative
/// residual `tol`.
fn conjugate_gradients(apply: &dyn Fn(&[f64], &mut [f64]), b: &[f64], x: &mut [f64], tol: f64) {
    let n = b.len();
    let dot = |u: &[f64], v: &[f64]| u.iter().zip(v).map(|(a, b)| a * b).sum::<f64>();
    let mut ax = vec![0.0; n];
    apply(x, &mut ax);
    let mut r: Vec<f64> = b.iter().zip(&ax).map(|(b, a)| b - a).collect();
    let mut p = r.clone();
    let mut rr = dot(&r, &r);
    let stop = tol * tol * dot(b, b);
    for _ in 0..10 * n {
        if rr <= stop {
            break;
        }
        apply(&p, &mut ax);
        let alpha = rr / dot(&p, &ax);
        for k in 0..n {
            x[k] += alpha * p[k];
            r[k] -= alpha * ax[k];
        }
        let next = dot(&r, &r);
        let beta = next / rr;
        rr = next;
        for k in 0..n {
            p[k] = r[k] + beta * p[k];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The sheet-pile box of the cases with a 20 mm pile.
    const SHEET_PILE: SheetPileBox = SheetPileBox {
        width: 0.8,
        depth: 0.3,
        pile: [0.39, 0.41],
        tip: 0.2,
    };

    /// A thin pile in deep ground against the closed form (the slit half-plane mapped by
    /// w = sqrt(z^2 + D^2), phi = 1/2 - Re(arcsin(w / D)) / pi downstream): the head 0.28518 at
    /// (D/2, -D) and 0.11123 at (D, -D/2) from the pile's foot, Terzaghi's factor h_cr / (i_cr D)
    /// = 2.8252. A pile two cells thick, or of no thickness between two columns of cells (their
    /// faces cut): the error is first order in the cell, the values at 40 cells per D within
    /// 2 %, and the factor extrapolated from 20 and 40 cells per D within 1.5 %.
    #[test]
    fn deep_ground_matches_the_closed_form() {
        for thick in [true, false] {
            deep_ground_at(thick);
        }
    }

    fn deep_ground_at(thick: bool) {
        let d = 0.1;
        let solve = |cells: f64| {
            let half = if thick { d / cells } else { 1e-9 };
            let g = SheetPileBox {
                width: 12.0 * d,
                depth: 6.0 * d,
                pile: [6.0 * d - half, 6.0 * d + half],
                tip: 5.0 * d,
            };
            Seepage::solve(g, d / cells)
        };
        let (coarse, fine) = (solve(20.0), solve(40.0));
        for (x, y, exact) in [(6.5 * d, 5.0 * d, 0.28518), (7.0 * d, 5.5 * d, 0.11123)] {
            let got = fine.phi(x, y);
            eprintln!("thick {thick}: phi({x}, {y}) = {got:.5}, exact {exact}");
            assert!(
                (got / exact - 1.0).abs() < 0.02,
                "thick {thick}: phi({x}, {y}) = {got:.5}, exact {exact}"
            );
        }
        let factor = |s: &Seepage| s.critical_head_loss(1.0) / d;
        let extrapolated = 2.0 * factor(&fine) - factor(&coarse);
        eprintln!(
            "thick {thick}: factor {:.4} (20 cells per D), {:.4} (40), extrapolated \
             {extrapolated:.4}",
            factor(&coarse),
            factor(&fine)
        );
        assert!(
            (extrapolated / 2.8252 - 1.0).abs() < 0.015,
            "thick {thick}: factor {:.4} (20 cells per D), {:.4} (40), extrapolated \
             {extrapolated:.4}",
            factor(&coarse),
            factor(&fine)
        );
    }

    /// The head is 1 upstream and 0 downstream at the surface, antisymmetric about the pile,
    /// and independent of the grid to a fraction of a percent.
    #[test]
    fn the_solution_is_antisymmetric_and_converged() {
        let g = SHEET_PILE;
        let coarse = Seepage::solve(g, 0.005);
        let fine = Seepage::solve(g, 0.0025);
        assert!((fine.phi(0.1, 0.3) - 1.0).abs() < 1e-9);
        assert!(fine.phi(0.7, 0.3).abs() < 1e-9);
        for (x, y) in [(0.2, 0.1), (0.45, 0.2), (0.3, 0.25), (0.05, 0.02)] {
            let (a, b) = (fine.phi(x, y), fine.phi(0.8 - x, y));
            assert!(
                (a + b - 1.0).abs() < 1e-6,
                "phi({x}, {y}) = {a}, mirrored {b}"
            );
            assert!(
                (a - coarse.phi(x, y)).abs() < 3e-3,
                "phi({x}, {y}) grid-dependent"
            );
        }
    }

    /// Layered ground: any constant conductivity gives the homogeneous solution; a layer below
    /// the pile's tip a million times less permeable leaves the ground above it as a box of that
    /// depth on an impermeable floor (to 1e-4); a layer ten times less permeable converges with
    /// the grid.
    #[test]
    fn layered_ground_meets_its_limits_and_converges() {
        let g = SHEET_PILE;
        let cell = 0.005;
        let plain = Seepage::solve(g, cell);
        let scaled = Seepage::solve_with(g, cell, |_, _| 3.0);
        let off = (plain.phi.iter().zip(&scaled.phi))
            .filter(|(a, _)| a.is_finite())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(
            off < 1e-9,
            "a constant conductivity of 3 moves phi by {off:e}"
        );
        let floor = 0.1;
        let sealed = Seepage::solve_with(g, cell, |_, y| if y < floor { 1e-6 } else { 1.0 });
        let shallow = Seepage::solve(
            SheetPileBox {
                depth: g.depth - floor,
                tip: g.tip - floor,
                ..g
            },
            cell,
        );
        for (x, y) in [(0.2, 0.15), (0.45, 0.12), (0.6, 0.25), (0.35, 0.2)] {
            let (a, b) = (sealed.phi(x, y), shallow.phi(x, y - floor));
            assert!((a - b).abs() < 1e-4, "phi({x}, {y}) = {a}, shallow box {b}");
        }
        // Ten times less permeable below y = 0.1: the solution converges with the grid as the
        // homogeneous one does (the conductance of a face across the change is exact for a
        // layer boundary on cell faces).
        let layered =
            |cell: f64| Seepage::solve_with(g, cell, |_, y| if y < floor { 0.1 } else { 1.0 });
        let (coarse, fine) = (layered(cell), layered(0.5 * cell));
        for (x, y) in [
            (0.2, 0.05),
            (0.2, 0.15),
            (0.45, 0.12),
            (0.6, 0.25),
            (0.35, 0.1),
        ] {
            let (a, b) = (coarse.phi(x, y), fine.phi(x, y));
            assert!(
                (a - b).abs() < 3e-3,
                "phi({x}, {y}) = {a} at {cell} m, {b} at half"
            );
        }
    }
}
