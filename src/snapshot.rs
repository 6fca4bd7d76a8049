//! A copy of the simulation state as a backend reads it back: the common particle records and
//! the per-phase record sets the scene carries, with the output fields of both.

use crate::records::{Column, Record, RecordSet};
use crate::state::{Particle, is_moving};

/// Particles (walls first, as in the scene) and the scene's per-phase record sets.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    pub particles: Vec<Particle>,
    pub records: Vec<RecordSet>,
}

impl Snapshot {
    /// The records of `T`'s kind, one per particle, if the scene carries them.
    pub fn records<T: Record>(&self) -> Option<&[T]> {
        self.records.iter().find_map(|set| set.get::<T>())
    }

    /// The particles of the materials (no walls, none removed), with their records: what a
    /// frame shows.
    pub fn moving(&self) -> Snapshot {
        let keep: Vec<usize> = (0..self.particles.len())
            .filter(|&i| is_moving(self.particles[i].phase()))
            .collect();
        Snapshot {
            particles: keep.iter().map(|&i| self.particles[i]).collect(),
            records: (self.records.iter())
                .filter(|set| set.len() == self.particles.len())
                .map(|set| set.select(&keep))
                .collect(),
        }
    }

    /// The output fields: velocity, pressure, density, phase and material id of every particle,
    /// then each record set's fields.
    pub fn columns(&self) -> Vec<Column> {
        let ps = &self.particles;
        let scalar = |name, unit, value: fn(&Particle) -> f32| Column {
            name,
            unit,
            components: 1,
            values: ps.iter().map(value).collect(),
            phase: None,
        };
        let mut out = vec![
            Column {
                name: "velocity",
                unit: "m/s",
                components: 3,
                values: ps.iter().flat_map(|p| [p.vel[0], p.vel[1], 0.0]).collect(),
                phase: None,
            },
            scalar("pressure", "Pa", |p| p.p),
            scalar("density", "kg/m^3", |p| p.rho),
            scalar("phase", "", |p| p.phase() as f32),
            scalar("material_id", "", |p| p.material() as f32),
        ];
        for set in self.records.iter().filter(|s| s.len() == ps.len()) {
            out.extend(set.columns());
        }
        out
    }

    /// The scalar field of this name (also `speed`, the velocity's magnitude).
    pub fn column(&self, name: &str) -> Option<Column> {
        if name == "speed" {
            return Some(Column {
                name: "speed",
                unit: "m/s",
                components: 1,
                values: self
                    .particles
                    .iter()
                    .map(|p| (p.vel[0] * p.vel[0] + p.vel[1] * p.vel[1]).sqrt())
                    .collect(),
                phase: None,
            });
        }
        self.columns()
            .into_iter()
            .find(|c| c.name == name && c.components == 1)
    }
}
