//! Physics both backends and the case set-up share, so that neither backend imports the other:
//! the soil model's pointwise pieces, elastic energies, the scan's level sizes.

pub mod energy;
pub mod pore;
pub mod scan;
pub mod soil;
