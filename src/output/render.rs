//! PNG snapshots of particles coloured by a field (`sph3 run --render FIELD`): discs of one
//! spacing on a white background, walls in grey, and under the domain a legend strip with the
//! field's name and unit, the time, a length scale bar, and for a scalar field a colour bar
//! spanning its 1st to 99th percentile (`font.rs` draws the text; no system font libraries).

use std::path::Path;

use super::font;
use crate::case::Scene;
use crate::error::{Error, Result};
use crate::snapshot::Snapshot;
use crate::state::{FACE_MASK, FACE_SHIFT, SOIL, WATER, is_moving, is_wall};

/// Height of the legend strip under the domain, pixels.
pub const LEGEND: usize = 40;

/// Names the CLI takes for fields, and the field each selects.
const ALIASES: [(&str, &str); 3] = [
    ("p", "pressure"),
    ("rho", "density"),
    ("shear_rate", "shear_strain_rate"),
];

/// The fields a scene can be drawn by: `material`, `speed`, and every scalar field of its
/// frames (pressure, density, phase and its record sets' fields).
pub fn fields(scene: &Scene) -> Vec<&'static str> {
    let snapshot = Snapshot {
        particles: scene.particles[..1].to_vec(),
        records: scene.records.iter().map(|set| set.select(&[0])).collect(),
    };
    let scalars = snapshot.columns().into_iter().filter(|c| c.components == 1);
    ["material", "speed"]
        .into_iter()
        .chain(scalars.map(|c| c.name))
        .collect()
}

/// The field `name` (or an alias of it: p, rho, shear_rate) selects in `scene`, or an error
/// listing the fields it has.
pub fn field(scene: &Scene, name: &str) -> Result<&'static str> {
    let name = ALIASES.iter().find(|a| a.0 == name).map_or(name, |a| a.1);
    let known = fields(scene);
    known
        .iter()
        .copied()
        .find(|&f| f == name)
        .ok_or_else(|| Error::Case {
            path: "--render".into(),
            field: name.into(),
            message: format!(
                "unknown field; `{}` can be drawn by {}",
                scene.name,
                known.join(", ")
            ),
        })
}

/// An RGB image.
pub struct Image {
    pub width: usize,
    pub height: usize,
    pub rgb: Vec<u8>,
}

impl Image {
    fn new(width: usize, height: usize) -> Self {
        Image {
            width,
            height,
            rgb: vec![255; 3 * width * height],
        }
    }

    fn put(&mut self, x: i64, y: i64, c: [u8; 3]) {
        if x >= 0 && y >= 0 && (x as usize) < self.width && (y as usize) < self.height {
            let k = 3 * (y as usize * self.width + x as usize);
            self.rgb[k..k + 3].copy_from_slice(&c);
        }
    }

    fn rect(&mut self, x: i64, y: i64, w: i64, h: i64, c: [u8; 3]) {
        for yy in y..y + h {
            for xx in x..x + w {
                self.put(xx, yy, c);
            }
        }
    }

    fn disc(&mut self, cx: f64, cy: f64, r: f64, c: [u8; 3]) {
        let r = r.max(0.5);
        let (x0, x1) = ((cx - r).floor() as i64, (cx + r).ceil() as i64);
        let (y0, y1) = ((cy - r).floor() as i64, (cy + r).ceil() as i64);
        for y in y0..=y1 {
            for x in x0..=x1 {
                let (dx, dy) = (x as f64 + 0.5 - cx, y as f64 + 0.5 - cy);
                if dx * dx + dy * dy <= r * r {
                    self.put(x, y, c);
                }
            }
        }
    }

    /// Draws `s` in black with its top-left corner at (x, y); returns the x after it.
    fn text(&mut self, x: i64, y: i64, scale: i64, s: &str) -> i64 {
        let mut cx = x;
        for ch in s.chars() {
            if let Some(rows) = font::glyph(ch) {
                for (j, row) in rows.iter().enumerate() {
                    for i in 0..5 {
                        if row & (0x10 >> i) != 0 {
                            let (px, py) = (cx + i * scale, y + j as i64 * scale);
                            self.rect(px, py, scale, scale, [0; 3]);
                        }
                    }
                }
            }
            cx += font::advance(scale);
        }
        cx
    }
}

/// A perceptually ordered blue-to-yellow ramp (viridis at five stops), t in [0, 1].
fn ramp(t: f32) -> [u8; 3] {
    const STOPS: [[f32; 3]; 5] = [
        [68.0, 1.0, 84.0],
        [59.0, 82.0, 139.0],
        [33.0, 145.0, 140.0],
        [94.0, 201.0, 98.0],
        [253.0, 231.0, 37.0],
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f32;
    let mut c = [0u8; 3];
    for (i, ci) in c.iter_mut().enumerate() {
        *ci = (STOPS[k][i] + f * (STOPS[k + 1][i] - STOPS[k][i])).round() as u8;
    }
    c
}

/// Colours of the materials of each phase, in the order of their ids: browns for soils, blues
/// for waters, pale blues and violets for airs.
const SOIL_COLOURS: [[u8; 3]; 4] = [
    [170, 120, 60],
    [105, 75, 45],
    [215, 185, 110],
    [150, 90, 90],
];
const WATER_COLOURS: [[u8; 3]; 4] = [
    [40, 110, 220],
    [20, 55, 140],
    [90, 180, 240],
    [40, 160, 160],
];
const AIR_COLOURS: [[u8; 3]; 4] = [
    [200, 230, 255],
    [225, 205, 250],
    [235, 240, 200],
    [190, 250, 230],
];
const WALL_COLOUR: [u8; 3] = [150, 150, 150];

/// Each material's colour, by id: the k-th material of a phase takes the k-th colour of its
/// phase's list.
fn material_colours(scene: &Scene) -> Vec<[u8; 3]> {
    let mut rank = [0usize; 3];
    (scene.materials.iter())
        .map(|m| {
            let colours = match m.phase {
                SOIL => &SOIL_COLOURS,
                WATER => &WATER_COLOURS,
                _ => &AIR_COLOURS,
            };
            let k = &mut rank[m.phase as usize];
            *k += 1;
            colours[(*k - 1) % colours.len()]
        })
        .collect()
}

/// Colour range of a scalar field: its 1st to 99th percentile, so that a few extreme particles
/// (the sheared layer on a floor, a splash) do not wash out the rest; values beyond are drawn
/// in the end colours. Infinite bounds when no value is finite.
fn colour_range(mut values: Vec<f32>) -> (f32, f32) {
    values.retain(|v| v.is_finite());
    if values.is_empty() {
        return (f32::INFINITY, f32::NEG_INFINITY);
    }
    values.sort_by(f32::total_cmp);
    let at = |q: f64| values[((values.len() - 1) as f64 * q).round() as usize];
    (at(0.01), at(0.99))
}

/// The field's label: its name in words and its unit.
fn label(name: &str, unit: &str) -> String {
    let words = name.replace('_', " ");
    match unit {
        "" => words,
        unit => format!("{words} ({unit})"),
    }
}

/// Simulated time as a label, to four decimals without trailing zeros.
fn time_label(t: f64) -> String {
    let digits = format!("{t:.4}");
    let digits = digits.trim_end_matches('0').trim_end_matches('.');
    format!("t = {digits} s")
}

/// The longest length of 1, 2 or 5 times a power of ten that `max_px` pixels show at
/// `px_per_m`, in metres and as its label.
fn scale_length(px_per_m: f64, max_px: f64) -> (f64, String) {
    let most = max_px / px_per_m;
    let exponent = (most.log10() + 1e-9).floor() as i32;
    let decade = 10f64.powi(exponent);
    let k = [5.0, 2.0, 1.0]
        .into_iter()
        .find(|&k| k * decade <= most * (1.0 + 1e-9))
        .unwrap_or(1.0);
    let decimals = (-exponent).max(0) as usize;
    (k * decade, format!("{:.*} m", decimals, k * decade))
}

/// Draws the particles of `scene`'s domain `width` pixels wide, coloured by `field` (one of
/// [`fields`]), with the legend strip under them; `time` is the snapshot's simulated time.
pub fn render(scene: &Scene, snapshot: &Snapshot, field: &str, time: f64, width: usize) -> Image {
    let d = &scene.domain;
    let (w_m, h_m) = (d.max[0] - d.min[0], d.max[1] - d.min[1]);
    let scale = width as f64 / w_m;
    let plot_h = (h_m * scale).ceil() as usize;
    let mut img = Image::new(width, plot_h + LEGEND);
    let column = (field != "material")
        .then(|| snapshot.column(field))
        .flatten();
    let particles = &snapshot.particles;
    let value = |i: usize| {
        let p = &particles[i];
        let c = column.as_ref()?;
        (is_moving(p.phase()) && c.phase.is_none_or(|ph| ph == p.phase())).then(|| c.values[i])
    };
    let values: Vec<Option<f32>> = (0..particles.len()).map(value).collect();
    let (lo, hi) = colour_range(values.iter().flatten().copied().collect());
    let span = if hi > lo { hi - lo } else { 1.0 };
    let r = 0.5 * scene.dx * scale;
    // The particles that carry the field last, so that a layer without it (the pore water
    // over a soil's strain rate) does not hide it.
    let (carrying, rest): (Vec<usize>, Vec<usize>) =
        (0..particles.len()).partition(|&i| values[i].is_some());
    let palette = material_colours(scene);
    for i in rest.into_iter().chain(carrying) {
        let p = &particles[i];
        // A thin wall's faces' particles share their sites: the wall is drawn as a line below.
        let face = (p.tag >> FACE_SHIFT) & FACE_MASK != 0;
        if !(is_moving(p.phase()) || is_wall(p.phase())) || face {
            continue;
        }
        let c = match values[i] {
            Some(v) => ramp(((v - lo) / span).clamp(0.0, 1.0)),
            None if is_wall(p.phase()) => WALL_COLOUR,
            None => palette[p.material() as usize],
        };
        let x = (p.pos[0] as f64 - d.min[0]) * scale;
        let y = (d.max[1] - p.pos[1] as f64) * scale;
        img.disc(x, y, r, c);
    }

    // Thin walls: their centre lines at their thickness, at least 3 px.
    for wall in scene.thin_walls() {
        let px = |q: [f64; 2]| [(q[0] - d.min[0]) * scale, (d.max[1] - q[1]) * scale];
        let (a, b) = (px(wall.from), px(wall.to));
        let len = (b[0] - a[0]).hypot(b[1] - a[1]);
        let steps = (2.0 * len).ceil().max(1.0) as usize;
        let radius = (0.5 * wall.thickness * scale).max(1.5);
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let at = [a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])];
            img.disc(at[0], at[1], radius, WALL_COLOUR);
        }
    }

    // Legend: the field and the time on the first row; the scale bar, then the colour bar and
    // its range (or the materials' colours) on the second.
    let (w, top) = (width as i64, plot_h as i64);
    let unit = column.as_ref().map_or("", |c| c.unit);
    img.text(6, top + 4, 2, &label(field, unit));
    let time = time_label(time);
    img.text(w - 6 - font::width(&time, 2), top + 4, 2, &time);
    let row = top + 24;
    let (length, length_label) = scale_length(scale, (w / 8) as f64);
    let bar_px = (length * scale).round() as i64;
    img.rect(6, row + 6, bar_px, 2, [0; 3]);
    img.rect(6, row + 2, 2, 10, [0; 3]);
    img.rect(6 + bar_px - 2, row + 2, 2, 10, [0; 3]);
    img.text(12 + bar_px, row + 3, 1, &length_label);
    match column {
        Some(_) if lo.is_finite() => {
            for x in 0..w / 2 {
                let c = ramp(x as f32 / (w / 2) as f32);
                img.rect(w / 4 + x, row, 1, 12, c);
            }
            let lo = format!("{lo:.3e}");
            img.text(w / 4 - 4 - font::width(&lo, 1), row + 3, 1, &lo);
            img.text(3 * w / 4 + 4, row + 3, 1, &format!("{hi:.3e}"));
        }
        Some(_) => {
            img.text(w / 4, row + 3, 1, "no particle carries this field");
        }
        None => {
            let mut x = w / 4;
            for (m, &colour) in scene.materials.iter().zip(&palette) {
                img.rect(x, row + 2, 10, 10, colour);
                x = img.text(x + 14, row + 3, 1, &m.name) + 12;
            }
            img.rect(x, row + 2, 10, 10, WALL_COLOUR);
            img.text(x + 14, row + 3, 1, "walls");
        }
    }
    img
}

/// Writes an image as an 8-bit RGB PNG.
pub fn write_png(path: &Path, img: &Image) -> Result<()> {
    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut enc = png::Encoder::new(
        std::io::BufWriter::new(file),
        img.width as u32,
        img.height as u32,
    );
    enc.set_color(png::ColorType::Rgb);
    enc.set_depth(png::BitDepth::Eight);
    let io = |e: png::EncodingError| Error::io(path, std::io::Error::other(e));
    let mut w = enc.write_header().map_err(io)?;
    w.write_image_data(&img.rgb).map_err(io)?;
    w.finish().map_err(io)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scale_bars_are_round_lengths() {
        assert_eq!(scale_length(1000.0, 100.0).1, "0.1 m");
        assert_eq!(scale_length(1000.0, 60.0).1, "0.05 m");
        assert_eq!(scale_length(3333.0, 100.0).1, "0.02 m");
        assert_eq!(scale_length(0.5, 100.0).1, "200 m");
        assert_eq!(time_label(0.3), "t = 0.3 s");
        assert_eq!(time_label(0.0125), "t = 0.0125 s");
        assert_eq!(label("shear_strain_rate", "1/s"), "shear strain rate (1/s)");
    }

    #[test]
    fn colour_range_skips_the_extreme_percent() {
        let mut v: Vec<f32> = (0..=100).map(|k| k as f32).collect();
        v.push(1e6);
        v.push(f32::NAN);
        assert_eq!(colour_range(v), (1.0, 100.0));
        assert_eq!(colour_range(vec![f32::NAN]).0, f32::INFINITY);
    }

    #[test]
    fn ramp_runs_from_dark_blue_to_yellow() {
        assert_eq!(ramp(0.0), [68, 1, 84]);
        assert_eq!(ramp(1.0), [253, 231, 37]);
        assert_eq!(ramp(f32::NAN), ramp(0.0));
    }
}
