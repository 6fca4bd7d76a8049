//! Regions of the case geometry and their filling with particles on a square lattice.
//!
//! The lattice is anchored at the origin: site (i, j) sits at ((i + 1/2) dx, (j + 1/2) dx), so a
//! tank whose inner faces lie on multiples of dx gets fluid and wall layers exactly dx apart.

use super::schema::{Circle, Rect};

/// A region to fill.
#[derive(Debug, Clone)]
pub enum Region {
    Rect(Rect),
    Polygon(Vec<[f64; 2]>),
    Circle(Circle),
    /// The walls of a tank around `inner`: `thickness` thick on the sides and floor, and on top
    /// unless `open_top`.
    Tank {
        inner: Rect,
        thickness: f64,
        open_top: bool,
    },
    /// A thin wall: the sites strictly within half its thickness of its centre line (its
    /// particles stand beside it, [`ThinWall::faces`]).
    Thin(ThinWall),
}

/// A thin impermeable wall (a sheet pile, a cut-off wall, a gate): a straight centre line from
/// `from` to `to` and a `thickness` that need not be a multiple of the spacing. No pair of
/// particles interacts across its centre line; each face is a band of wall particles on the
/// lattice, 2h deep behind it, that only the particles on that face's side see
/// (`kernel::sees`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThinWall {
    pub from: [f64; 2],
    pub to: [f64; 2],
    pub thickness: f64,
}

impl ThinWall {
    /// Its length and unit direction.
    fn axis(&self) -> (f64, [f64; 2]) {
        let d = [self.to[0] - self.from[0], self.to[1] - self.from[1]];
        let len = (d[0] * d[0] + d[1] * d[1]).sqrt();
        (len, [d[0] / len, d[1] / len])
    }

    /// The distance of `p` along the centre line from `from`, and across it (positive on the
    /// left, where (to - from) x (p - from) > 0).
    pub fn coordinates(&self, p: [f64; 2]) -> (f64, f64) {
        let (_, u) = self.axis();
        let r = [p[0] - self.from[0], p[1] - self.from[1]];
        (r[0] * u[0] + r[1] * u[1], u[0] * r[1] - u[1] * r[0])
    }

    /// Whether a point `across` from the centre line lies in the wall's thickness: strictly
    /// within half of it, to a billionth (a lattice site on a face stays in front of it, on
    /// every machine alike).
    fn holds(&self, across: f64) -> bool {
        across.abs() < 0.5 * self.thickness * (1.0 - 1e-9)
    }

    /// The lattice sites of its faces' particles: behind each face (the face half the
    /// thickness from the centre line), less than `depth` from it (the kernel's support 2h),
    /// between its ends, and past the centre line up to `depth` beyond its ends too (what the
    /// wall hides there from a particle beside an end), inside `domain`.
    pub fn faces(&self, lattice: &Lattice, depth: f64, domain: &Rect) -> Vec<FaceSite> {
        let (len, _) = self.axis();
        let half = 0.5 * self.thickness;
        let reach = half + 2.0 * depth;
        let lo = [0, 1].map(|k| (self.from[k].min(self.to[k]) - reach).max(domain.min[k]));
        let hi = [0, 1].map(|k| (self.from[k].max(self.to[k]) + reach).min(domain.max[k]));
        let mut out = Vec::new();
        for side in 0..2u32 {
            // The left face's sites lie right of it: in the thickness (its own half, between
            // the ends), or past the centre line within depth of the face.
            let sign = if side == 0 { 1.0 } else { -1.0 };
            for j in lattice.first(lo[1])..=lattice.last(hi[1]) {
                for i in lattice.first(lo[0])..=lattice.last(hi[0]) {
                    let pos = [(i as f64 + 0.5) * lattice.dx, (j as f64 + 0.5) * lattice.dx];
                    let (along, across) = self.coordinates(pos);
                    // Past the centre line to a billionth of the spacing (a site on it is in
                    // both faces' own halves).
                    let far = sign * across < -1e-9 * lattice.dx;
                    let kept = if far {
                        (-depth..=len + depth).contains(&along) && half - sign * across < depth
                    } else {
                        (0.0..=len).contains(&along) && self.holds(across)
                    };
                    if kept {
                        let site = (i, j);
                        out.push(FaceSite {
                            site,
                            pos,
                            side,
                            far,
                        });
                    }
                }
            }
        }
        out
    }
}

/// A lattice site of a thin wall's face particle: its `side` (0 the left face, 1 the right),
/// and whether it lies past the centre line (`far`: seen only where the wall hides it) or in
/// the wall's own half (seen from that side always).
#[derive(Debug, Clone, Copy)]
pub struct FaceSite {
    pub site: (i64, i64),
    pub pos: [f64; 2],
    pub side: u32,
    pub far: bool,
}

impl Region {
    /// Bounding box (min, max).
    pub fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        match self {
            Region::Rect(r) => (r.min, r.max),
            Region::Polygon(p) => {
                let mut lo = [f64::INFINITY; 2];
                let mut hi = [f64::NEG_INFINITY; 2];
                for v in p {
                    for k in 0..2 {
                        lo[k] = lo[k].min(v[k]);
                        hi[k] = hi[k].max(v[k]);
                    }
                }
                (lo, hi)
            }
            Region::Circle(c) => (
                [c.center[0] - c.radius, c.center[1] - c.radius],
                [c.center[0] + c.radius, c.center[1] + c.radius],
            ),
            Region::Tank {
                inner,
                thickness,
                open_top,
            } => {
                let top = if *open_top { 0.0 } else { *thickness };
                (
                    [inner.min[0] - thickness, inner.min[1] - thickness],
                    [inner.max[0] + thickness, inner.max[1] + top],
                )
            }
            Region::Thin(w) => {
                let half = 0.5 * w.thickness;
                (
                    [0, 1].map(|k| w.from[k].min(w.to[k]) - half),
                    [0, 1].map(|k| w.from[k].max(w.to[k]) + half),
                )
            }
        }
    }

    /// Area of the region, m^2 (a polygon's by the shoelace formula, as if simple).
    pub fn area(&self) -> f64 {
        let rect = |lo: [f64; 2], hi: [f64; 2]| (hi[0] - lo[0]) * (hi[1] - lo[1]);
        match self {
            Region::Rect(r) => rect(r.min, r.max),
            Region::Polygon(p) => {
                let n = p.len();
                let twice: f64 = (0..n)
                    .map(|i| {
                        let (a, b) = (p[i], p[(i + 1) % n]);
                        a[0] * b[1] - b[0] * a[1]
                    })
                    .sum();
                0.5 * twice.abs()
            }
            Region::Circle(c) => std::f64::consts::PI * c.radius * c.radius,
            Region::Tank { inner, .. } => {
                let (lo, hi) = self.bounds();
                rect(lo, hi) - rect(inner.min, inner.max)
            }
            Region::Thin(w) => w.axis().0 * w.thickness,
        }
    }

    /// True if `p` lies in the region.
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Region::Rect(r) => in_rect(r, p),
            Region::Polygon(poly) => in_polygon(poly, p),
            Region::Circle(c) => {
                let (dx, dy) = (p[0] - c.center[0], p[1] - c.center[1]);
                dx * dx + dy * dy <= c.radius * c.radius
            }
            Region::Tank { inner, .. } => {
                let (lo, hi) = self.bounds();
                in_rect(&Rect { min: lo, max: hi }, p) && !in_rect(inner, p)
            }
            Region::Thin(w) => {
                let (along, across) = w.coordinates(p);
                (0.0..=w.axis().0).contains(&along) && w.holds(across)
            }
        }
    }
}

fn in_rect(r: &Rect, p: [f64; 2]) -> bool {
    p[0] >= r.min[0] && p[0] <= r.max[0] && p[1] >= r.min[1] && p[1] <= r.max[1]
}

/// Even-odd rule.
fn in_polygon(poly: &[[f64; 2]], p: [f64; 2]) -> bool {
    let mut inside = false;
    let n = poly.len();
    for i in 0..n {
        let a = poly[i];
        let b = poly[(i + n - 1) % n];
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The particle lattice of spacing `dx`.
#[derive(Debug, Clone, Copy)]
pub struct Lattice {
    pub dx: f64,
}

impl Lattice {
    pub fn new(dx: f64) -> Self {
        Lattice { dx }
    }

    /// Index of the first site at or above `v`.
    pub(super) fn first(&self, v: f64) -> i64 {
        (v / self.dx - 0.5).ceil() as i64
    }

    /// Index of the last site at or below `v`.
    pub(super) fn last(&self, v: f64) -> i64 {
        (v / self.dx - 0.5).floor() as i64
    }

    /// Site ranges a row `j` of `region` needs tested: its bounding box's, less a tank's inside.
    fn row_spans(&self, region: &Region, j: i64) -> [(i64, i64); 2] {
        let (lo, hi) = region.bounds();
        let (i0, i1) = (self.first(lo[0]), self.last(hi[0]));
        if let Region::Tank { inner, .. } = region {
            let y = (j as f64 + 0.5) * self.dx;
            if y > inner.min[1] && y < inner.max[1] {
                // Sites strictly inside the inner rectangle are no wall: test the sides only.
                let left = self.first(inner.min[0]) - 1;
                let right = self.last(inner.max[0]) + 1;
                if left < right {
                    return [(i0, left.min(i1)), (right.max(i0), i1)];
                }
            }
        }
        [(i0, i1), (1, 0)]
    }

    /// Lattice sites a visit of `region` tests.
    pub fn scanned(&self, region: &Region) -> u64 {
        let (lo, hi) = region.bounds();
        (self.first(lo[1])..=self.last(hi[1]))
            .map(|j| {
                let spans = self.row_spans(region, j);
                spans
                    .iter()
                    .map(|&(a, b)| (b - a + 1).max(0) as u64)
                    .sum::<u64>()
            })
            .sum()
    }

    /// Calls `site(index, position)` for the lattice sites inside `region`, row by row, and
    /// `progress(sites)` after each row with the sites it tested.
    pub fn visit(
        &self,
        region: &Region,
        mut site: impl FnMut((i64, i64), [f64; 2]),
        progress: &mut dyn FnMut(u64),
    ) {
        let (lo, hi) = region.bounds();
        let dx = self.dx;
        for j in self.first(lo[1])..=self.last(hi[1]) {
            let mut tested = 0;
            for (a, b) in self.row_spans(region, j) {
                for i in a..=b {
                    let pos = [(i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx];
                    if region.contains(pos) {
                        site((i, j), pos);
                    }
                }
                tested += (b - a + 1).max(0) as u64;
            }
            progress(tested);
        }
    }

    /// Lattice sites inside `region`, row by row, with their positions.
    pub fn fill(&self, region: &Region) -> Vec<((i64, i64), [f64; 2])> {
        let mut out = Vec::new();
        self.visit(region, |s, pos| out.push((s, pos)), &mut |_| {});
        out
    }
}

/// The lattice sites of a domain already claimed by a shape: one bit per site.
pub struct Taken {
    origin: (i64, i64),
    width: i64,
    height: i64,
    bits: Vec<u64>,
}

impl Taken {
    /// No site claimed in `domain` (and one site around it, for shapes on its edge).
    pub fn new(lattice: &Lattice, domain: &Rect) -> Self {
        let origin = (
            lattice.first(domain.min[0]) - 1,
            lattice.first(domain.min[1]) - 1,
        );
        let width = lattice.last(domain.max[0]) + 2 - origin.0;
        let height = lattice.last(domain.max[1]) + 2 - origin.1;
        let sites = (width.max(0) * height.max(0)) as usize;
        Taken {
            origin,
            width,
            height,
            bits: vec![0; sites.div_ceil(64)],
        }
    }

    /// Bytes a set over `domain` takes.
    pub fn bytes(lattice: &Lattice, domain: &Rect) -> u64 {
        let (w, h) = (
            (domain.max[0] - domain.min[0]) / lattice.dx + 3.0,
            (domain.max[1] - domain.min[1]) / lattice.dx + 3.0,
        );
        (w * h / 8.0) as u64
    }

    /// The word and bit of a site inside the domain.
    fn bit(&self, (i, j): (i64, i64)) -> Option<(usize, u64)> {
        let (x, y) = (i - self.origin.0, j - self.origin.1);
        if x < 0 || y < 0 || x >= self.width || y >= self.height {
            return None;
        }
        let k = (y * self.width + x) as usize;
        Some((k / 64, 1u64 << (k % 64)))
    }

    /// Whether a site inside the domain is unclaimed.
    pub fn is_free(&self, site: (i64, i64)) -> bool {
        self.bit(site)
            .is_some_and(|(word, bit)| self.bits[word] & bit == 0)
    }

    /// Claims a site; false if it was claimed before (or lies outside the domain).
    pub fn insert(&mut self, site: (i64, i64)) -> bool {
        let Some((word, bit)) = self.bit(site) else {
            return false;
        };
        let free = self.bits[word] & bit == 0;
        self.bits[word] |= bit;
        free
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rectangle_aligned_to_lattice_fills_exactly() {
        let l = Lattice::new(0.1);
        let r = Region::Rect(Rect {
            min: [0.0, 0.0],
            max: [1.0, 0.5],
        });
        assert_eq!(l.fill(&r).len(), 50);
    }

    #[test]
    fn tank_has_layers_on_three_sides() {
        let l = Lattice::new(0.1);
        let t = Region::Tank {
            inner: Rect {
                min: [0.0, 0.0],
                max: [1.0, 1.0],
            },
            thickness: 0.3,
            open_top: true,
        };
        // floor 16 x 3 plus two sides 3 x 10
        assert_eq!(l.fill(&t).len(), 16 * 3 + 2 * 30);
    }

    #[test]
    fn tank_visit_skips_the_inside_and_finds_the_same_sites() {
        let l = Lattice::new(0.1);
        let t = Region::Tank {
            inner: Rect {
                min: [0.0, 0.0],
                max: [1.0, 1.0],
            },
            thickness: 0.3,
            open_top: false,
        };
        let (lo, hi) = t.bounds();
        let mut all = Vec::new();
        for j in l.first(lo[1])..=l.last(hi[1]) {
            for i in l.first(lo[0])..=l.last(hi[0]) {
                let pos = [(i as f64 + 0.5) * 0.1, (j as f64 + 0.5) * 0.1];
                if t.contains(pos) {
                    all.push(((i, j), pos));
                }
            }
        }
        assert_eq!(l.fill(&t), all);
        assert!(l.scanned(&t) < 16 * 16 - 80, "{}", l.scanned(&t));
        assert!((t.area() - (1.6 * 1.6 - 1.0)).abs() < 1e-12);
    }

    #[test]
    fn taken_claims_each_site_once() {
        let l = Lattice::new(0.1);
        let domain = Rect {
            min: [-0.5, 0.0],
            max: [1.0, 1.0],
        };
        let mut taken = Taken::new(&l, &domain);
        assert!(taken.insert((-5, 0)) && taken.insert((9, 9)));
        assert!(!taken.insert((-5, 0)) && !taken.insert((9, 9)));
        assert!(taken.insert((0, 0)));
        assert!(!taken.insert((100, 0)), "outside");
    }

    #[test]
    fn polygon_triangle() {
        let l = Lattice::new(0.1);
        let p = Region::Polygon(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]]);
        let n = l.fill(&p).len();
        assert!((40..=60).contains(&n), "{n}");
        assert!((p.area() - 0.5).abs() < 1e-12);
    }
}
