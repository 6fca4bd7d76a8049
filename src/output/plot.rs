//! Line plots as SVG, on log-log axes (error against wall time in `benches/accuracy.rs`) or
//! linear ones (the sheet pile's head ramp): decade or round ticks, one polyline per series
//! with its markers, a legend. Text is SVG text, so no font library is involved.

use std::fmt::Write;

/// One line of points, drawn in order.
pub struct Series {
    pub label: String,
    pub points: Vec<(f64, f64)>,
}

const COLOURS: [&str; 6] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#17becf",
];

/// How an axis maps values: by decades, or evenly.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Scale {
    Log,
    Linear,
}

/// An axis: its scale, range and labelled ticks.
struct Axis {
    scale: Scale,
    lo: f64,
    hi: f64,
    ticks: Vec<(f64, String)>,
}

impl Axis {
    fn new(scale: Scale, values: impl Iterator<Item = f64> + Clone) -> Axis {
        match scale {
            Scale::Log => {
                let (a, b) = decades(values);
                let mut ticks = Vec::new();
                for k in a..=b {
                    ticks.push((10f64.powi(k), tick_label(k)));
                    // Over one or two decades, 2 and 5 times each decade too.
                    if b - a <= 2 && k < b {
                        for m in [2.0, 5.0] {
                            let v = m * 10f64.powi(k);
                            ticks.push((v, format!("{v}")));
                        }
                    }
                }
                Axis {
                    scale,
                    lo: 10f64.powi(a),
                    hi: 10f64.powi(b),
                    ticks,
                }
            }
            Scale::Linear => {
                let (lo, hi) = (values.filter(|v| v.is_finite()))
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                        (a.min(v), b.max(v))
                    });
                let (lo, hi) = match (lo.is_finite(), hi > lo) {
                    (false, _) => (0.0, 1.0),
                    (true, false) => (lo - 0.5, lo + 0.5),
                    (true, true) => (lo, hi),
                };
                // A round step giving 4 to 10 ticks.
                let raw = (hi - lo) / 5.0;
                let mag = 10f64.powf(raw.log10().floor());
                let step = [1.0, 2.0, 5.0, 10.0]
                    .into_iter()
                    .map(|m| m * mag)
                    .find(|&s| s >= raw)
                    .unwrap_or(10.0 * mag);
                let (a, b) = ((lo / step).floor(), (hi / step).ceil());
                let digits = (-(step.log10().floor()) as i32).max(0) as usize;
                let ticks = (a as i64..=b as i64)
                    .map(|k| {
                        let v = k as f64 * step;
                        (v, format!("{v:.digits$}"))
                    })
                    .collect();
                Axis {
                    scale,
                    lo: a * step,
                    hi: b * step,
                    ticks,
                }
            }
        }
    }

    /// Position of `v` along the axis, 0 at `lo` and 1 at `hi`.
    fn at(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Log => (v.log10() - self.lo.log10()) / (self.hi.log10() - self.lo.log10()),
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
        }
    }

    fn shows(&self, v: f64) -> bool {
        v.is_finite() && (self.scale == Scale::Linear || v > 0.0)
    }
}

/// Decade range [lo, hi] (powers of ten) covering the positive values.
fn decades(values: impl Iterator<Item = f64>) -> (i32, i32) {
    let (lo, hi) = values
        .filter(|v| v.is_finite() && *v > 0.0)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !lo.is_finite() {
        return (0, 1);
    }
    let (a, b) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    (a, b.max(a + 1))
}

fn tick_label(k: i32) -> String {
    if (-3..=3).contains(&k) {
        format!("{}", 10f64.powi(k))
    } else {
        format!("1e{k}")
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// An SVG document plotting `series` on log-log axes.
pub fn loglog_svg(title: &str, x_label: &str, y_label: &str, series: &[Series]) -> String {
    svg(title, x_label, y_label, series, [Scale::Log, Scale::Log])
}

/// An SVG document plotting `series` with the axes' `scales` ([x, y]).
pub fn svg(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    scales: [Scale; 2],
) -> String {
    let (w, h) = (720.0, 480.0);
    let (left, right, top, bottom) = (80.0, 200.0, 40.0, 60.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let all = || series.iter().flat_map(|s| s.points.iter());
    let xa = Axis::new(scales[0], all().map(|p| p.0));
    let ya = Axis::new(scales[1], all().map(|p| p.1));
    let sx = |x: f64| left + pw * xa.at(x);
    let sy = |y: f64| top + ph * (1.0 - ya.at(y));

    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="24" text-anchor="middle" font-size="15">{}</text>"#,
        left + pw / 2.0,
        escape(title)
    );
    for (v, label) in &xa.ticks {
        let x = sx(*v);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{}" stroke="#ddd"/><text x="{x:.1}" y="{}" text-anchor="middle">{}</text>"##,
            top + ph,
            top + ph + 18.0,
            label
        );
    }
    for (v, label) in &ya.ticks {
        let y = sy(*v);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" y1="{y:.1}" x2="{}" y2="{y:.1}" stroke="#ddd"/><text x="{}" y="{:.1}" text-anchor="end">{}</text>"##,
            left + pw,
            left - 6.0,
            y + 4.0,
            label
        );
    }
    let _ = writeln!(
        svg,
        r#"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="black"/>"#
    );
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        left + pw / 2.0,
        h - 14.0,
        escape(x_label)
    );
    let _ = writeln!(
        svg,
        r#"<text transform="translate(18 {}) rotate(-90)" text-anchor="middle">{}</text>"#,
        top + ph / 2.0,
        escape(y_label)
    );
    for (k, s) in series.iter().enumerate() {
        let c = COLOURS[k % COLOURS.len()];
        let pts: Vec<(f64, f64)> = s
            .points
            .iter()
            .filter(|p| xa.shows(p.0) && ya.shows(p.1))
            .map(|p| (sx(p.0), sy(p.1)))
            .collect();
        let path: Vec<String> = pts
            .iter()
            .map(|p| format!("{:.1},{:.1}", p.0, p.1))
            .collect();
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="1.5"/>"#,
            path.join(" ")
        );
        // Markers where the points are few enough to tell apart.
        if pts.len() <= 60 {
            for p in &pts {
                let _ = writeln!(
                    svg,
                    r#"<circle cx="{:.1}" cy="{:.1}" r="3.5" fill="{c}"/>"#,
                    p.0, p.1
                );
            }
        }
        let ly = top + 16.0 + 20.0 * k as f64;
        let lx = left + pw + 14.0;
        let _ = writeln!(
            svg,
            r#"<circle cx="{lx}" cy="{}" r="4" fill="{c}"/><text x="{}" y="{ly}">{}</text>"#,
            ly - 4.0,
            lx + 10.0,
            escape(&s.label)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Least-squares slope of log y against log x: the order p of y ~ x^p.
pub fn loglog_slope(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| p.0 > 0.0 && p.1 > 0.0)
        .map(|p| (p.0.ln(), p.1.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let (mx, my) = logs
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p.0 / n, b + p.1 / n));
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let pts: Vec<(f64, f64)> = (1..6)
            .map(|k| (k as f64, 3.0 * (k as f64).powi(-2)))
            .collect();
        assert!((loglog_slope(&pts).unwrap() + 2.0).abs() < 1e-12);
    }

    #[test]
    fn svg_has_every_series_and_point() {
        let s = [
            Series {
                label: "a<b".into(),
                points: vec![(1.0, 0.1), (10.0, 0.01)],
            },
            Series {
                label: "c".into(),
                points: vec![(2.0, 0.05)],
            },
        ];
        let svg = loglog_svg("t", "x", "y", &s);
        assert_eq!(svg.matches("<polyline").count(), 2);
        assert_eq!(svg.matches("<circle").count(), 3 + 2);
        assert!(svg.contains("a&lt;b") && svg.ends_with("</svg>\n"));
    }

    #[test]
    fn linear_axes_take_round_ticks_around_the_data() {
        let a = Axis::new(Scale::Linear, [0.13, 1.07].into_iter());
        let labels: Vec<&str> = a.ticks.iter().map(|t| t.1.as_str()).collect();
        assert_eq!(labels, ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0", "1.2"]);
        assert!(a.at(0.0).abs() < 1e-12 && (a.at(1.2) - 1.0).abs() < 1e-12);
        let s = [Series {
            label: "h".into(),
            points: vec![(0.0, -1.0), (2.0, 3.0)],
        }];
        let svg = svg("t", "x", "y", &s, [Scale::Linear, Scale::Linear]);
        assert_eq!(svg.matches("<circle").count(), 2 + 1);
    }
}
