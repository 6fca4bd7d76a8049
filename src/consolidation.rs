//! Terzaghi's one-dimensional consolidation: the closed form a saturated layer's transient of
//! pore pressure is compared with (the consolidation case, `docs/validation.md`).
//!
//! A layer of depth H, drained at its top and standing on an impermeable floor, loaded at
//! t = 0 by its own buoyant weight gamma' (started with no effective stress). Undrained, the
//! load goes to the pore water in the ratio B = m_v / (m_v + S) (m_v = 1 / M the skeleton's
//! oedometric compliance, S the pore water's storage); the excess then drains with
//! c_v = k / (gamma_w (m_v + S)). Its initial excess grows linearly with depth, B gamma' z, and
//! Terzaghi's series for that start is sum A_m sin(M_m zeta) exp(-M_m^2 T_v), zeta = z / H,
//! T_v = c_v t / H^2, M_m = (2m + 1) pi / 2, A_m = 2 int_0^1 zeta sin(M_m zeta) d zeta =
//! 2 (-1)^m / M_m^2.

use std::f64::consts::PI;

use crate::case::Scene;
use crate::observe::{water_pressure_across, water_unit_weight};
use crate::state::{Particle, SOIL, WATER};

/// Terms of the series kept: the smallest time factor read (1e-4) leaves exp(-M^2 T) of the
/// last below 1e-10.
const TERMS: usize = 400;

/// (M_m, A_m) of the series for an initial excess growing linearly to 1 at the floor.
fn terms() -> impl Iterator<Item = (f64, f64)> {
    (0..TERMS).map(|m| {
        let mm = (2 * m + 1) as f64 * PI / 2.0;
        let sign = if m % 2 == 0 { 1.0 } else { -1.0 };
        (mm, 2.0 * sign / (mm * mm))
    })
}

/// Terzaghi's excess at relative depth `zeta` (0 at the drained top, 1 at the floor) at time
/// factor `tv`, relative to the initial excess at the floor.
pub fn excess(zeta: f64, tv: f64) -> f64 {
    terms()
        .map(|(mm, a)| a * (mm * zeta).sin() * (-mm * mm * tv).exp())
        .sum()
}

/// The layer's mean excess at time factor `tv` relative to its initial mean (1/2 of the
/// floor's): 1 - U(T_v), U the average degree of consolidation.
pub fn mean_excess(tv: f64) -> f64 {
    terms()
        .map(|(mm, a)| a / mm * (-mm * mm * tv).exp())
        .sum::<f64>()
        / 0.5
}

/// A saturated layer's consolidation constants, SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layer {
    /// Depth H, m.
    pub depth: f64,
    /// Buoyant unit weight gamma' = (1 - n)(rho_s - rho_w) g, N/m^3.
    pub buoyant_weight: f64,
    /// Oedometric compliance m_v = 1 / M, M = K + 4G/3, 1/Pa.
    pub compliance: f64,
    /// The pore water's storage S = n / (rho_w c0^2): the weakly compressible water's, 1/Pa.
    pub storage: f64,
    /// Hydraulic conductivity k, m/s.
    pub conductivity: f64,
    /// Unit weight of water gamma_w, N/m^3.
    pub water_weight: f64,
}

impl Layer {
    /// The layer of `scene`'s first soil and first water, `depth` deep; None without both or
    /// where the soil has no pore water coupling.
    pub fn of(scene: &Scene, depth: f64) -> Option<Layer> {
        let soil = scene.first_of(SOIL)?;
        let water = scene.first_of(WATER)?;
        let model = soil.soil?;
        let seepage = model.seepage?;
        let g = scene.gravity[0].hypot(scene.gravity[1]);
        let n = seepage.porosity;
        Some(Layer {
            depth,
            buoyant_weight: (1.0 - n) * (seepage.grain_density - water.rho0) * g,
            compliance: 1.0 / model.constrained_modulus(),
            storage: n / (water.rho0 * water.c0 * water.c0),
            conductivity: seepage.conductivity,
            water_weight: water.rho0 * g,
        })
    }

    /// Skempton's B of the layer: the share of a sudden load the pore water takes.
    pub fn skempton_b(&self) -> f64 {
        self.compliance / (self.compliance + self.storage)
    }

    /// c_v = k / (gamma_w (m_v + S)), m^2/s.
    pub fn c_v(&self) -> f64 {
        self.conductivity / (self.water_weight * (self.compliance + self.storage))
    }

    /// T_v = c_v t / H^2 at time `t`.
    pub fn time_factor(&self, t: f64) -> f64 {
        self.c_v() * t / (self.depth * self.depth)
    }

    /// The time at time factor `tv`, s.
    pub fn time_at(&self, tv: f64) -> f64 {
        tv * self.depth * self.depth / self.c_v()
    }

    /// The initial excess at the floor, B gamma' H, Pa.
    pub fn initial_floor_excess(&self) -> f64 {
        self.skempton_b() * self.buoyant_weight * self.depth
    }

    /// The average degree of consolidation a run's excess `profile` (Pa, sampled evenly over
    /// the depth) shows: 1 - its mean over the initial mean, B gamma' H / 2.
    pub fn degree_of_consolidation(&self, profile: &[f64]) -> f64 {
        let mean = profile.iter().sum::<f64>() / profile.len() as f64;
        1.0 - mean / (0.5 * self.initial_floor_excess())
    }

    /// The final settlement gamma' H^2 / 2M, m.
    pub fn final_settlement(&self) -> f64 {
        self.compliance * self.buoyant_weight * self.depth * self.depth / 2.0
    }

    /// The settlement from the undrained start to time `t` (the undrained compression, 1 - B
    /// of the final settlement, is the start's): B gamma' H^2 / 2M (1 - mean excess), m.
    pub fn settlement_since_start(&self, t: f64) -> f64 {
        self.final_settlement() * self.skempton_b() * (1.0 - mean_excess(self.time_factor(t)))
    }
}

/// A run's excess pore pressure at each of `depths` below the layer's surface (its top at
/// height `surface` standing on the floor at y = 0): the pore water's pressure probed at each of
/// `columns` (x) and averaged, less the hydrostatic pressure under the free water's initial
/// `level`, Pa.
pub fn excess_profile(
    scene: &Scene,
    particles: &[Particle],
    surface: f64,
    level: f64,
    depths: &[f64],
    columns: &[f64],
) -> Vec<f64> {
    let rho_g = water_unit_weight(scene);
    depths
        .iter()
        .map(|&z| {
            let y = surface - z;
            water_pressure_across(scene, particles, columns, y) - rho_g * (level - y)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_series_starts_from_the_linear_excess_and_drains() {
        for zeta in [0.1, 0.5, 0.9] {
            assert!((excess(zeta, 1e-6) - zeta).abs() < 1e-3, "{zeta}");
        }
        assert!((mean_excess(1e-6) - 1.0).abs() < 1e-3);
        // The fundamental term alone after T_v = 1: A_0 / M_0 exp(-M_0^2) / (1/2).
        let m0 = PI / 2.0;
        let one_term = 2.0 * (2.0 / (m0 * m0)) / m0 * (-m0 * m0).exp();
        assert!((mean_excess(1.0) - one_term).abs() < 1e-6);
        // The drained top holds no excess.
        assert!(excess(0.0, 0.2).abs() < 1e-12);
    }

    #[test]
    fn a_layer_with_stiff_water_takes_the_whole_load() {
        let layer = Layer {
            depth: 0.1,
            buoyant_weight: 9517.6,
            compliance: 7.43e-7,
            storage: 0.0,
            conductivity: 2e-4,
            water_weight: 9810.0,
        };
        assert_eq!(layer.skempton_b(), 1.0);
        assert!((layer.c_v() - 2e-4 / (9810.0 * 7.43e-7)).abs() < 1e-12);
        assert!((layer.time_at(layer.time_factor(0.3)) - 0.3).abs() < 1e-12);
        assert!((layer.settlement_since_start(1e3) - layer.final_settlement()).abs() < 1e-12);
        assert!(layer.settlement_since_start(0.0).abs() < 1e-6 * layer.final_settlement());
        // The initial excess sampled at the middles of 40 equal slices: nothing drained yet.
        let start: Vec<f64> = (0..40)
            .map(|k| layer.initial_floor_excess() * (k as f64 + 0.5) / 40.0)
            .collect();
        assert!(layer.degree_of_consolidation(&start).abs() < 1e-12);
    }
}
