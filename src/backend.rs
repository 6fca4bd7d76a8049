//! The interface both backends (GPU and CPU reference) offer the driver.

use crate::error::Result;
use crate::state::Particle;

/// A simulation backend holding the particle state.
pub trait Backend {
    /// `gpu` or `cpu`.
    fn kind(&self) -> &'static str;
    /// Name of the device that runs the kernels.
    fn adapter(&self) -> String;
    /// Advances simulated time by `duration` seconds, stepping under the CFL limit and landing
    /// exactly on the end of the interval.
    fn advance(&mut self, duration: f64) -> Result<()>;
    /// Steps taken since the start (a small read-back on the GPU).
    fn steps(&mut self) -> Result<u64>;
    /// A copy of all particles, walls included (a read-back on the GPU).
    fn particles(&mut self) -> Result<Vec<Particle>>;
}
