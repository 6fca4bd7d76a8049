//! Experimental and benchmark references and the comparisons made their own way: Martin &
//! Moyce's dam-break front on their own clock, Bui et al.'s measured final surface of the
//! aluminium-rod collapse, and Hysing et al.'s rising bubble (`VALIDATION.md` sections 1, 3
//! and 5 of the project).

/// Martin & Moyce (1952), Table 2, a = 2.25 in: (T, Z) with T = t sqrt(2 g / a) and Z the front
/// over a, on their clock, which reads T = 1.19 at Z = 1.44 in every record.
pub const MARTIN_MOYCE: [(f64, f64); 15] = [
    (0.41, 1.11),
    (0.84, 1.22),
    (1.19, 1.44),
    (1.43, 1.67),
    (1.63, 1.89),
    (1.83, 2.11),
    (1.98, 2.33),
    (2.20, 2.56),
    (2.32, 2.78),
    (2.51, 3.00),
    (2.65, 3.22),
    (2.83, 3.44),
    (2.98, 3.67),
    (3.11, 3.89),
    (3.33, 4.11),
];

/// The point of Martin & Moyce's clock: every record reads T = 1.19 at Z = 1.44.
pub const CLOCK_POINT: (f64, f64) = (1.19, 1.44);

/// The table's times compared after the alignment, from 1.43 on.
pub const ALIGNED_FROM: f64 = 1.43;

/// A front compared with Martin & Moyce on their clock.
#[derive(Clone, Debug, PartialEq)]
pub struct AlignedFront {
    /// T added to the simulated clock so that it reads 1.19 where Z = 1.44.
    pub shift: f64,
    /// (T, relative error of Z) at the table's times from 1.43 on.
    pub errors: Vec<(f64, f64)>,
    pub rms: f64,
    pub max: f64,
    /// The largest Z - (1 + 2T) of the unshifted curve: Ritter's shallow-water front, which a
    /// front must stay behind (negative).
    pub ritter_margin: f64,
}

/// Linear interpolation of y at x in points sorted by x (None outside them).
fn at(points: &[(f64, f64)], x: f64) -> Option<f64> {
    points.windows(2).find_map(|w| {
        let ((x0, y0), (x1, y1)) = (w[0], w[1]);
        (x0 <= x && x <= x1 && x1 > x0).then(|| y0 + (y1 - y0) * (x - x0) / (x1 - x0))
    })
}

/// The first T at which the front (T, Z) reaches `z`.
fn first_reaching(front: &[(f64, f64)], z: f64) -> Option<f64> {
    front.windows(2).find_map(|w| {
        let ((t0, z0), (t1, z1)) = (w[0], w[1]);
        (z0 < z && z <= z1).then(|| t0 + (z - z0) / (z1 - z0) * (t1 - t0))
    })
}

/// Compares a simulated front, (T, Z) samples in time order, with Martin & Moyce on their clock:
/// the simulated clock is shifted to read 1.19 where the front reaches Z = 1.44, then Z is
/// compared at the table's times from 1.43 on. None if the front never reaches 1.44 or the
/// samples end before the table's last time.
pub fn aligned_front(front: &[(f64, f64)]) -> Option<AlignedFront> {
    let shift = CLOCK_POINT.0 - first_reaching(front, CLOCK_POINT.1)?;
    let errors = MARTIN_MOYCE
        .iter()
        .filter(|&&(t, _)| t >= ALIGNED_FROM)
        .map(|&(t, z)| at(front, t - shift).map(|zs| (t, (zs - z) / z)))
        .collect::<Option<Vec<_>>>()?;
    let rms = (errors.iter().map(|e| e.1 * e.1).sum::<f64>() / errors.len() as f64).sqrt();
    let max = errors.iter().map(|e| e.1.abs()).fold(0.0, f64::max);
    let ritter_margin = front
        .iter()
        .filter(|p| p.0 > 0.0)
        .map(|&(t, z)| z - (1.0 + 2.0 * t))
        .fold(f64::NEG_INFINITY, f64::max);
    Some(AlignedFront {
        shift,
        errors,
        rms,
        max,
        ritter_margin,
    })
}

/// Bui et al. (2008), the measured final surface of the aluminium-rod collapse: (x, height) in
/// m from the back wall, digitised on their 5 cm grid (about 1 mm).
pub const BUI_SURFACE: [(f64, f64); 23] = [
    (0.0007, 0.1000),
    (0.0215, 0.0993),
    (0.0406, 0.0972),
    (0.0615, 0.0903),
    (0.0806, 0.0844),
    (0.1014, 0.0785),
    (0.1212, 0.0736),
    (0.1406, 0.0670),
    (0.1597, 0.0625),
    (0.1802, 0.0556),
    (0.1993, 0.0497),
    (0.2201, 0.0431),
    (0.2410, 0.0361),
    (0.2622, 0.0306),
    (0.2819, 0.0271),
    (0.3017, 0.0212),
    (0.3219, 0.0188),
    (0.3403, 0.0146),
    (0.3611, 0.0111),
    (0.3809, 0.0083),
    (0.4007, 0.0038),
    (0.4208, 0.0017),
    (0.4399, 0.0010),
];

/// Where the experiment's deposit is 5 mm deep, m.
pub const BUI_TOE: f64 = 0.395;

/// The edge of the undisturbed block at the end: a line from (0.02, 0.10) to (0.18, 0.00).
pub const BUI_BLOCK_EDGE: [(f64, f64); 2] = [(0.02, 0.10), (0.18, 0.0)];

/// That edge's angle from the floor, degrees (32.0).
pub fn bui_block_edge_angle() -> f64 {
    let [(x0, y0), (x1, y1)] = BUI_BLOCK_EDGE;
    ((y0 - y1) / (x1 - x0)).atan().to_degrees()
}

/// The stations of [`BUI_SURFACE`], m.
pub fn bui_stations() -> Vec<f64> {
    BUI_SURFACE.iter().map(|s| s.0).collect()
}

/// A surface compared with Bui et al.'s: (x, simulated - measured height) at each station, and
/// their RMS and largest magnitude (m).
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceError {
    pub errors: Vec<(f64, f64)>,
    pub rms: f64,
    pub max: f64,
}

/// Compares simulated surface heights at the stations of [`BUI_SURFACE`] (one per station, in
/// order) with the measured ones.
pub fn surface_error(heights: &[f64]) -> SurfaceError {
    let errors: Vec<(f64, f64)> = BUI_SURFACE
        .iter()
        .zip(heights)
        .map(|(&(x, h), &s)| (x, s - h))
        .collect();
    let rms = (errors.iter().map(|e| e.1 * e.1).sum::<f64>() / errors.len().max(1) as f64).sqrt();
    let max = errors.iter().map(|e| e.1.abs()).fold(0.0, f64::max);
    SurfaceError { errors, rms, max }
}

/// Hysing et al. (2009), test case 1: the maximum rise velocity (t, v), the minimum
/// circularity (t, c) and the centroid height at the end (t, y), in the benchmark's units.
pub const HYSING_TC1_MAX_RISE: (f64, f64) = (0.921, 0.2417);
pub const HYSING_TC1_MIN_CIRCULARITY: (f64, f64) = (1.904, 0.9013);
pub const HYSING_TC1_CENTROID_END: (f64, f64) = (3.0, 1.0813);

/// Hysing et al.'s test case 1 curves sampled about every 0.25 (t, centroid height) and (t, rise
/// velocity), read from their figures (as tabulated with the Lethe project's rising-bubble
/// example), for plots beside the benchmark quantities above.
pub const HYSING_TC1_CENTROID: [(f64, f64); 11] = [
    (0.24476, 0.514646),
    (0.49894, 0.554469),
    (0.75132, 0.608872),
    (0.99538, 0.670196),
    (1.2466, 0.728744),
    (1.49797, 0.785978),
    (1.75014, 0.838403),
    (1.99467, 0.888369),
    (2.24561, 0.936482),
    (2.49821, 0.984353),
    (2.74912, 1.032372),
];
pub const HYSING_TC1_RISE_VELOCITY: [(f64, f64); 11] = [
    (0.24535, 0.114461),
    (0.49537, 0.196094),
    (0.74679, 0.23631),
    (0.99191, 0.241153),
    (1.2424, 0.231292),
    (1.49542, 0.218334),
    (1.74728, 0.206795),
    (1.99275, 0.197974),
    (2.24447, 0.193075),
    (2.49706, 0.191356),
    (2.74796, 0.192096),
];

/// A rising bubble's record compared with Hysing et al.'s test case 1.
#[derive(Clone, Debug, PartialEq)]
pub struct BubbleComparison {
    /// The largest rise velocity and when: (t, v), and v's relative error.
    pub max_rise: (f64, f64),
    pub max_rise_error: f64,
    /// The smallest circularity and when: (t, c), and c's relative error.
    pub min_circularity: (f64, f64),
    pub min_circularity_error: f64,
    /// The centroid height at the record's last time (t, y), and y's relative error against the
    /// benchmark's at t = 3.
    pub centroid_end: (f64, f64),
    pub centroid_error: f64,
}

/// Compares rows of (t, centroid height, rise velocity, circularity) with test case 1 (None
/// for an empty record).
pub fn hysing_tc1(rows: &[[f64; 4]]) -> Option<BubbleComparison> {
    let last = rows.last()?;
    let by = |k: usize, larger: bool| {
        let pick = |a: &&[f64; 4], b: &&[f64; 4]| a[k].total_cmp(&b[k]);
        let row = if larger {
            rows.iter().max_by(pick)
        } else {
            rows.iter().min_by(pick)
        };
        row.map(|r| (r[0], r[k]))
    };
    let (max_rise, min_circularity) = (by(2, true)?, by(3, false)?);
    let rel = |v: f64, reference: f64| v / reference - 1.0;
    Some(BubbleComparison {
        max_rise,
        max_rise_error: rel(max_rise.1, HYSING_TC1_MAX_RISE.1),
        min_circularity,
        min_circularity_error: rel(min_circularity.1, HYSING_TC1_MIN_CIRCULARITY.1),
        centroid_end: (last[0], last[1]),
        centroid_error: rel(last[1], HYSING_TC1_CENTROID_END.1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A record that passes through the benchmark's three points reads them back with no
    /// error; one 2 % slow everywhere reads -2 % on the peak.
    #[test]
    fn the_benchmark_points_read_back() {
        let rows = [
            [0.5, 0.55, 0.2, 0.99],
            [HYSING_TC1_MAX_RISE.0, 0.66, HYSING_TC1_MAX_RISE.1, 0.97],
            [
                HYSING_TC1_MIN_CIRCULARITY.0,
                0.88,
                0.2,
                HYSING_TC1_MIN_CIRCULARITY.1,
            ],
            [3.0, HYSING_TC1_CENTROID_END.1, 0.19, 0.905],
        ];
        let c = hysing_tc1(&rows).unwrap();
        assert_eq!(c.max_rise, HYSING_TC1_MAX_RISE);
        assert_eq!(c.min_circularity, HYSING_TC1_MIN_CIRCULARITY);
        assert_eq!(c.centroid_end, HYSING_TC1_CENTROID_END);
        assert!(c.max_rise_error.abs() < 1e-12 && c.centroid_error.abs() < 1e-12);
        let slow: Vec<[f64; 4]> = rows
            .iter()
            .map(|r| [r[0], r[1], 0.98 * r[2], r[3]])
            .collect();
        assert!((hysing_tc1(&slow).unwrap().max_rise_error + 0.02).abs() < 1e-12);
        assert!(hysing_tc1(&[]).is_none());
    }

    /// The table itself, read on its own clock, aligns with no shift and no error.
    #[test]
    fn the_experiment_aligns_with_itself() {
        let a = aligned_front(&MARTIN_MOYCE).unwrap();
        assert!(a.shift.abs() < 1e-12, "{}", a.shift);
        assert!(a.rms < 1e-12 && a.max < 1e-12);
        assert_eq!(a.errors.len(), 12);
        assert!(a.ritter_margin < 0.0);
    }

    /// A front running 0.2 in T behind the table is aligned back; one 3 % short in Z everywhere
    /// shows 3 %.
    #[test]
    fn a_late_release_is_shifted_away_and_a_short_front_is_not() {
        let late: Vec<(f64, f64)> = MARTIN_MOYCE.iter().map(|&(t, z)| (t + 0.2, z)).collect();
        let a = aligned_front(&late).unwrap();
        assert!((a.shift + 0.2).abs() < 1e-9 && a.rms < 1e-9);
        let short: Vec<(f64, f64)> = (0..400)
            .map(|k| {
                let t = k as f64 * 0.01;
                (t, 0.97 * at(&MARTIN_MOYCE, t.clamp(0.41, 3.33)).unwrap())
            })
            .collect();
        let a = aligned_front(&short).unwrap();
        assert!(a.max > 0.02, "{a:?}");
    }

    #[test]
    fn surface_errors_are_height_differences() {
        let heights: Vec<f64> = BUI_SURFACE.iter().map(|s| s.1 + 0.002).collect();
        let e = surface_error(&heights);
        assert!((e.rms - 0.002).abs() < 1e-12 && (e.max - 0.002).abs() < 1e-12);
    }
}
