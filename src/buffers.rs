//! Every buffer the passes bind, described once: its key, its WGSL name (the field name), its
//! binding index (the key's position in the list), its element type and how many elements a
//! scene needs. The GPU's buffer plan, the CPU backend's state ([`Buffers`]), the tests' loading
//! and read-back all go through it; `tests/shaders.rs` checks every WGSL declaration against it.

use std::mem::size_of;

use bytemuck::Zeroable;

use crate::records::RecordKind;
use crate::state::{Carry, Control, Dispatch, Head, Health, Params, Particle, Pore, Rate, Soil};

/// How many elements a buffer holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Count {
    /// One value.
    One,
    /// One per particle, walls included.
    Particles,
    /// One per grid cell.
    Cells,
    /// One per workgroup of the reductions over the moving particles.
    Partials,
    /// One per particle in a scene with the record set's phase, else a single unused record.
    Records(RecordKind),
    /// One per particle in a scene whose soil and water exchange drag, else a single one.
    Coupled,
    /// One per particle in a scene with surface tension, else a single one.
    Capillary,
    /// One per head zone (at least one).
    Heads,
}

/// How a kernel file declares a binding.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    Uniform,
    ReadOnly,
    ReadWrite,
}

/// The element counts of a scene's buffers.
#[derive(Clone, Debug, Default)]
pub struct Sizes {
    pub particles: usize,
    pub cells: usize,
    pub partials: usize,
    /// The record sets the scene carries.
    pub records: Vec<RecordKind>,
    /// Whether its soil and water exchange drag (`Scene::drag`).
    pub coupled: bool,
    /// Whether its water-air interface carries surface tension (`Scene::has_surface_tension`).
    pub capillary: bool,
    /// Head zones.
    pub heads: usize,
}

impl Sizes {
    /// Elements of a buffer of this count rule (at least one: no binding may be empty).
    pub fn count(&self, count: Count) -> usize {
        match count {
            Count::One => 1,
            Count::Particles => self.particles,
            Count::Cells => self.cells,
            Count::Partials => self.partials,
            Count::Records(kind) if self.records.contains(&kind) => self.particles,
            Count::Records(_) => 1,
            Count::Coupled if self.coupled => self.particles,
            Count::Coupled => 1,
            Count::Capillary if self.capillary => self.particles,
            Count::Capillary => 1,
            Count::Heads => self.heads,
        }
        .max(1)
    }
}

/// Declares the buffers: the [`Buf`] keys with their facts, and [`Buffers`], the CPU backend's
/// state with one field per buffer (single values for `Count::One`).
macro_rules! buffers {
    (
        single { $( $(#[doc = $sdoc:literal])* $skey:ident $sfield:ident: $sty:ty; )* }
        arrays { $( $(#[doc = $adoc:literal])* $akey:ident $afield:ident: [$aty:ty] = $count:expr; )* }
    ) => {
        /// A buffer bound by the passes; its position in [`Buf::ALL`] is its binding index.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        pub enum Buf { $($skey,)* $($akey,)* }

        impl Buf {
            /// Every buffer, in binding order.
            pub const ALL: &'static [Buf] = &[$(Buf::$skey,)* $(Buf::$akey,)*];

            /// The WGSL variable name.
            pub fn name(self) -> &'static str {
                match self { $(Buf::$skey => stringify!($sfield),)* $(Buf::$akey => stringify!($afield),)* }
            }

            /// Bytes per element.
            pub fn elem_bytes(self) -> usize {
                match self { $(Buf::$skey => size_of::<$sty>(),)* $(Buf::$akey => size_of::<$aty>(),)* }
            }

            /// How many elements it holds.
            pub fn count(self) -> Count {
                match self { $(Buf::$skey => Count::One,)* $(Buf::$akey => $count,)* }
            }
        }

        /// The CPU backend's buffers, laid out as the GPU's, one field per [`Buf`].
        #[derive(Clone)]
        pub struct Buffers {
            $($(#[doc = $sdoc])* pub $sfield: $sty,)*
            $($(#[doc = $adoc])* pub $afield: Vec<$aty>,)*
        }

        impl Buffers {
            /// Zeroed buffers of the sizes a scene needs.
            pub fn zeroed(sizes: &Sizes) -> Self {
                Buffers {
                    $($sfield: <$sty>::zeroed(),)*
                    $($afield: vec![<$aty>::zeroed(); sizes.count($count)],)*
                }
            }

            /// The bytes of a buffer.
            pub fn bytes(&self, buf: Buf) -> &[u8] {
                match buf {
                    $(Buf::$skey => bytemuck::bytes_of(&self.$sfield),)*
                    $(Buf::$akey => bytemuck::cast_slice(&self.$afield),)*
                }
            }

            /// The bytes of a buffer, to write.
            pub fn bytes_mut(&mut self, buf: Buf) -> &mut [u8] {
                match buf {
                    $(Buf::$skey => bytemuck::bytes_of_mut(&mut self.$sfield),)*
                    $(Buf::$akey => bytemuck::cast_slice_mut(&mut self.$afield),)*
                }
            }
        }
    };
}

buffers! {
    single {
        /// Uniform parameters: grid, kernel, materials; written once.
        Params params: Params;
        /// The step's dt and the chunk's clock, advanced by `dt_final`.
        Control control: Control;
        /// The health check's result, reduced by `health_final`.
        Health health: Health;
        /// The range the current pass runs over (on the GPU, one uniform per pass).
        Dispatch dispatch: Dispatch;
    }
    arrays {
        /// Position, velocity, density, pressure, mass and phase of every particle.
        Particles particles: [Particle] = Count::Particles;
        /// Acceleration and density rate from `momentum` and `continuity`.
        Rates rates: [Rate] = Count::Particles;
        /// Soil stress records (walls: the stress and velocity mirrored from the soil).
        Soil soil: [Soil] = Count::Records(RecordKind::Soil);
        /// The part of each step's displacement and density change f32 could not take (`drift`).
        Carry carry: [Carry] = Count::Particles;
        /// The cell of each particle, from `count_cells`.
        ParticleCell particle_cell: [u32] = Count::Particles;
        /// Particles per cell.
        CellCount cell_count: [u32] = Count::Cells;
        /// The first slot of each cell in `sorted`: the exclusive scan of the counts.
        CellStart cell_start: [u32] = Count::Cells;
        /// Scatter cursors, a copy of the cell starts before `scatter_cells`.
        CellCursor cell_cursor: [u32] = Count::Cells;
        /// Particle ids in cell order, ascending in each cell.
        Sorted sorted: [u32] = Count::Particles;
        /// The normalised density of Eq. (5) before `commit_density` writes it.
        RhoScratch rho_scratch: [f32] = Count::Particles;
        /// Per-workgroup step limits of `dt_partial`.
        DtPartials dt_partials: [f32] = Count::Partials;
        /// Per-workgroup health of `health_partial`.
        HealthPartials health_partials: [Health] = Count::Partials;
        /// beta = sum_j kappa_ij / m_i, each soil and water particle's drag rate (1/s).
        DragRate drag_rate: [f32] = Count::Coupled;
        /// The velocity each soil and water particle takes from the drag in a step.
        DragDv drag_dv: [[f32; 2]] = Count::Coupled;
        /// The head zones with their levels over the current advance (written by the host).
        Heads heads: [Head] = Count::Heads;
        /// Each fluid particle's gradient of the other fluid's colour (`colour_gradient`).
        ColourGrad colour_grad: [[f32; 2]] = Count::Capillary;
        /// Each fluid particle's porosity and the skeleton's flux at it (`pore_state`), each
        /// soil and fluid particle's own-layer sum of V W (`own_volume_sum`).
        Pore pore: [Pore] = Count::Records(RecordKind::Pore);
    }
}

impl Buf {
    /// The binding index in every kernel file that declares it.
    pub fn binding(self) -> u32 {
        Buf::ALL.iter().position(|&b| b == self).expect("listed") as u32
    }

    /// The buffer a WGSL variable name declares.
    pub fn named(name: &str) -> Option<Buf> {
        Buf::ALL.iter().copied().find(|b| b.name() == name)
    }

    /// True for the uniform blocks (the rest are storage buffers).
    pub fn uniform(self) -> bool {
        matches!(self, Buf::Params | Buf::Dispatch)
    }

    /// Bytes of this buffer in a scene of `sizes`.
    pub fn bytes(self, sizes: &Sizes) -> u64 {
        (self.elem_bytes() * sizes.count(self.count())) as u64
    }
}
