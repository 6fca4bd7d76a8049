//! The WGSL kernel sources, assembled with `common.wgsl` (and `neighbours.wgsl`), and naga
//! reflection of their bindings: the declared access of each buffer, and which buffers each
//! entry point uses. The GPU's layouts and the layout tests both read it.

use naga::valid::GlobalUse;
use naga::{AddressSpace, StorageAccess};

use crate::buffers::Access;

/// Shared declarations, prepended to every kernel file except `scan.wgsl`.
pub const COMMON: &str = include_str!("../../shaders/common.wgsl");

/// Neighbour-loop helpers, prepended after `COMMON` to the kernels that loop over neighbours.
pub const NEIGHBOURS: &str = include_str!("../../shaders/neighbours.wgsl");

/// What a kernel file is assembled with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Prelude {
    /// The file stands alone.
    None,
    /// `common.wgsl` first.
    Common,
    /// `common.wgsl` and `neighbours.wgsl` first.
    Neighbours,
}

/// Every kernel file: (file stem, source, prelude).
pub const KERNELS: &[(&str, &str, Prelude)] = &[
    (
        "hash",
        include_str!("../../shaders/hash.wgsl"),
        Prelude::Common,
    ),
    (
        "scan",
        include_str!("../../shaders/scan.wgsl"),
        Prelude::None,
    ),
    (
        "walls",
        include_str!("../../shaders/walls.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "density",
        include_str!("../../shaders/density.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "momentum",
        include_str!("../../shaders/momentum.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "shift",
        include_str!("../../shaders/shift.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "surface",
        include_str!("../../shaders/surface.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "soil",
        include_str!("../../shaders/soil.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "drag",
        include_str!("../../shaders/drag.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "timestep",
        include_str!("../../shaders/timestep.wgsl"),
        Prelude::Common,
    ),
    (
        "heads",
        include_str!("../../shaders/heads.wgsl"),
        Prelude::Neighbours,
    ),
    (
        "integrate",
        include_str!("../../shaders/integrate.wgsl"),
        Prelude::Common,
    ),
    (
        "health",
        include_str!("../../shaders/health.wgsl"),
        Prelude::Common,
    ),
];

/// Full WGSL source of a kernel file.
pub fn source(stem: &str) -> Option<String> {
    KERNELS
        .iter()
        .find(|k| k.0 == stem)
        .map(|&(_, src, prelude)| match prelude {
            Prelude::None => src.to_string(),
            Prelude::Common => format!("{COMMON}\n{src}"),
            Prelude::Neighbours => format!("{COMMON}\n{NEIGHBOURS}\n{src}"),
        })
}

/// A buffer binding of a kernel file, by global name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Binding {
    pub name: String,
    pub binding: u32,
    pub access: Access,
}

/// A parsed and validated kernel file.
pub struct Reflection {
    pub module: naga::Module,
    info: naga::valid::ModuleInfo,
}

/// Parses and validates a kernel's WGSL with naga.
pub fn parse(stem: &str) -> Result<Reflection, String> {
    let src = source(stem).ok_or_else(|| format!("no kernel `{stem}`"))?;
    let module = naga::front::wgsl::parse_str(&src)
        .map_err(|e| format!("{stem}.wgsl: {}", e.emit_to_string(&src)))?;
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| format!("{stem}.wgsl: {}", e.emit_to_string(&src)))?;
    Ok(Reflection { module, info })
}

impl Reflection {
    /// The group-0 buffer bindings the file declares, sorted by binding index.
    pub fn bindings(&self) -> Vec<Binding> {
        self.bindings_where(|_| true)
    }

    /// The bindings entry point `entry` uses, sorted by binding index, and of those the ones it
    /// writes (stores or atomics).
    pub fn entry_bindings(&self, entry: &str) -> Option<(Vec<Binding>, Vec<String>)> {
        let index = self
            .module
            .entry_points
            .iter()
            .position(|e| e.name == entry)?;
        let uses = self.info.get_entry_point(index);
        let used = self.bindings_where(|h| !uses[h].is_empty());
        let written = self
            .bindings_where(|h| uses[h].intersects(GlobalUse::WRITE | GlobalUse::ATOMIC))
            .into_iter()
            .map(|b| b.name)
            .collect();
        Some((used, written))
    }

    /// Entry point names of the file.
    pub fn entry_points(&self) -> Vec<String> {
        let eps = &self.module.entry_points;
        eps.iter().map(|e| e.name.clone()).collect()
    }

    fn bindings_where(
        &self,
        keep: impl Fn(naga::Handle<naga::GlobalVariable>) -> bool,
    ) -> Vec<Binding> {
        let mut out: Vec<Binding> = self
            .module
            .global_variables
            .iter()
            .filter(|&(h, _)| keep(h))
            .filter_map(|(_, g)| {
                let rb = g.binding.as_ref()?;
                let access = match g.space {
                    AddressSpace::Uniform => Access::Uniform,
                    AddressSpace::Storage { access } if access.contains(StorageAccess::STORE) => {
                        Access::ReadWrite
                    }
                    AddressSpace::Storage { .. } => Access::ReadOnly,
                    _ => return None,
                };
                debug_assert_eq!(rb.group, 0);
                Some(Binding {
                    name: g.name.clone().unwrap_or_default(),
                    binding: rb.binding,
                    access,
                })
            })
            .collect();
        out.sort_by_key(|b| b.binding);
        out
    }
}
