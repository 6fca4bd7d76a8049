//! Per-phase record sets: a Pod record per particle that only scenes with that phase carry
//! (soil stress, the pore state of the fluid layer), stored beside the common particle records. Each kind names its buffer,
//! its phase and its output fields, so snapshots, frames, pictures and the last-good copies
//! handle every kind alike.

use bytemuck::Pod;

use crate::buffers::Buf;
use crate::state::{Pore, SOIL, Soil, WATER};

/// A kind of per-phase record set.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RecordKind {
    /// `state::Soil`: stress, artificial stress, plastic strain, shear rate; on walls the
    /// stress and velocity mirrored from the soil.
    Soil,
    /// `state::Pore`: each fluid particle's porosity and the skeleton's flux at it, in scenes
    /// whose soil and fluids exchange drag.
    Pore,
}

impl RecordKind {
    /// Every kind.
    pub const ALL: &'static [RecordKind] = &[RecordKind::Soil, RecordKind::Pore];

    /// The phase whose particles own the records (walls may carry values for it too).
    pub fn phase(self) -> u32 {
        match self {
            RecordKind::Soil => SOIL,
            RecordKind::Pore => WATER,
        }
    }

    /// The buffer that holds the records.
    pub fn buffer(self) -> Buf {
        match self {
            RecordKind::Soil => Buf::Soil,
            RecordKind::Pore => Buf::Pore,
        }
    }

    /// The output fields of one record set.
    fn fields(self, set: &RecordSet) -> Vec<Column> {
        match self {
            RecordKind::Soil => columns(set.get::<Soil>().expect("kind checked"), Soil::FIELDS),
            RecordKind::Pore => columns(set.get::<Pore>().expect("kind checked"), Pore::FIELDS),
        }
    }
}

/// An output field of a record type: name, unit ("" if dimensionless) and value.
pub type RecordField<T> = (&'static str, &'static str, fn(&T) -> f32);

/// A record type of a [`RecordKind`], with the scalar fields it shows in frames and pictures.
pub trait Record: Pod {
    const KIND: RecordKind;
    const FIELDS: &'static [RecordField<Self>];
}

impl Record for Soil {
    const KIND: RecordKind = RecordKind::Soil;
    const FIELDS: &'static [RecordField<Self>] = &[
        ("stress_xx", "Pa", |s| s.stress[0]),
        ("stress_yy", "Pa", |s| s.stress[1]),
        ("stress_xy", "Pa", |s| s.stress[2]),
        ("stress_zz", "Pa", |s| s.stress[3]),
        ("mean_stress", "Pa", |s| -s.mean_pressure()),
        ("plastic_strain", "", |s| s.plastic_strain),
        ("shear_strain_rate", "1/s", |s| s.shear_rate),
    ];
}

impl Record for Pore {
    const KIND: RecordKind = RecordKind::Pore;
    const FIELDS: &'static [RecordField<Self>] = &[("porosity", "", |p| p.porosity)];
}

/// One output field over a run of particles: name, unit, components per particle, values.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    pub name: &'static str,
    /// SI unit ("" for a dimensionless field).
    pub unit: &'static str,
    pub components: usize,
    pub values: Vec<f32>,
    /// The phase whose particles carry the field (None: every particle).
    pub phase: Option<u32>,
}

fn columns<T: Record>(records: &[T], fields: &[RecordField<T>]) -> Vec<Column> {
    fields
        .iter()
        .map(|&(name, unit, value)| Column {
            name,
            unit,
            components: 1,
            values: records.iter().map(value).collect(),
            phase: Some(T::KIND.phase()),
        })
        .collect()
}

/// The records of one kind, one per particle, as 32-bit words (every record is made of them).
#[derive(Clone, Debug, PartialEq)]
pub struct RecordSet {
    pub kind: RecordKind,
    words: Vec<u32>,
}

impl RecordSet {
    /// A record set of typed records.
    pub fn of<T: Record>(records: &[T]) -> Self {
        RecordSet {
            kind: T::KIND,
            words: bytemuck::pod_collect_to_vec(bytemuck::cast_slice::<T, u8>(records)),
        }
    }

    /// A record set of `kind` from its buffer's bytes.
    pub fn from_bytes(kind: RecordKind, bytes: &[u8]) -> Self {
        RecordSet {
            kind,
            words: bytemuck::pod_collect_to_vec(bytes),
        }
    }

    /// The records as `T`, if they are of `T`'s kind.
    pub fn get<T: Record>(&self) -> Option<&[T]> {
        (self.kind == T::KIND).then(|| bytemuck::cast_slice(&self.words))
    }

    /// The bytes of the records.
    pub fn bytes(&self) -> &[u8] {
        bytemuck::cast_slice(&self.words)
    }

    /// The records at `indices`, in that order.
    pub fn select(&self, indices: &[usize]) -> RecordSet {
        let per = self.kind.buffer().elem_bytes() / 4;
        let words = indices
            .iter()
            .flat_map(|&i| self.words[i * per..(i + 1) * per].iter().copied())
            .collect();
        RecordSet {
            kind: self.kind,
            words,
        }
    }

    /// Number of records.
    pub fn len(&self) -> usize {
        self.words.len() * 4 / self.kind.buffer().elem_bytes()
    }

    /// True without records.
    pub fn is_empty(&self) -> bool {
        self.words.is_empty()
    }

    /// The output fields of the records.
    pub fn columns(&self) -> Vec<Column> {
        self.kind.fields(self)
    }
}
