//! Layer 1: every WGSL file parses and validates with naga, shared structs match the Rust
//! layout, and every entry point has a CPU twin of the same name.

use std::mem::{offset_of, size_of};

use naga::TypeInner;
use sph3::gpu::shaders;
use sph3::state::{
    self, Control, Health, KERNEL_WENDLAND_C2, MaterialParams, Params, Particle, Rate, Soil,
    WALL_FREE_SLIP, WALL_NO_SLIP,
};

fn struct_layout(module: &naga::Module, name: &str) -> Option<(u32, Vec<(String, u32)>)> {
    module.types.iter().find_map(|(_, ty)| {
        if ty.name.as_deref() != Some(name) {
            return None;
        }
        match &ty.inner {
            TypeInner::Struct { members, span } => Some((
                *span,
                members
                    .iter()
                    .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                    .collect(),
            )),
            _ => None,
        }
    })
}

#[test]
fn every_kernel_parses_and_validates() {
    for &(stem, _, _) in shaders::KERNELS {
        shaders::parse(stem).unwrap_or_else(|e| panic!("{e}"));
    }
}

#[test]
fn every_wgsl_file_is_listed() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/shaders");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let stem = path.file_stem().unwrap().to_str().unwrap().to_string();
        if path.extension().is_some_and(|e| e == "wgsl") && stem != "common" && stem != "neighbours"
        {
            assert!(
                shaders::KERNELS.iter().any(|k| k.0 == stem),
                "shaders/{stem}.wgsl is not in gpu::shaders::KERNELS"
            );
        }
    }
}

#[test]
fn shared_structs_match_rust_layout() {
    let module = shaders::parse("momentum").unwrap();
    type Layout = (&'static str, usize, Vec<(&'static str, usize)>);
    let expect: Vec<Layout> = vec![
        (
            "Particle",
            size_of::<Particle>(),
            vec![
                ("pos", offset_of!(Particle, pos)),
                ("vel", offset_of!(Particle, vel)),
                ("rho", offset_of!(Particle, rho)),
                ("p", offset_of!(Particle, p)),
                ("mass", offset_of!(Particle, mass)),
                ("phase", offset_of!(Particle, phase)),
            ],
        ),
        (
            "Rate",
            size_of::<Rate>(),
            vec![
                ("acc", offset_of!(Rate, acc)),
                ("drho", offset_of!(Rate, drho)),
                ("_pad", offset_of!(Rate, _pad)),
            ],
        ),
        (
            "MaterialParams",
            size_of::<MaterialParams>(),
            vec![
                ("rho0", offset_of!(MaterialParams, rho0)),
                ("c0", offset_of!(MaterialParams, c0)),
                ("stiffness", offset_of!(MaterialParams, stiffness)),
                ("alpha", offset_of!(MaterialParams, alpha)),
                ("delta", offset_of!(MaterialParams, delta)),
                ("bulk", offset_of!(MaterialParams, bulk)),
                ("shear", offset_of!(MaterialParams, shear)),
                ("alpha_phi", offset_of!(MaterialParams, alpha_phi)),
                ("k_c", offset_of!(MaterialParams, k_c)),
                ("alpha_psi", offset_of!(MaterialParams, alpha_psi)),
                ("art_stress", offset_of!(MaterialParams, art_stress)),
                ("inv_w_dx", offset_of!(MaterialParams, inv_w_dx)),
                ("damping", offset_of!(MaterialParams, damping)),
            ],
        ),
        (
            "Soil",
            size_of::<Soil>(),
            vec![
                ("stress", offset_of!(Soil, stress)),
                ("art", offset_of!(Soil, art)),
                ("plastic_strain", offset_of!(Soil, plastic_strain)),
                ("wall_vel", offset_of!(Soil, wall_vel)),
                ("shear_rate", offset_of!(Soil, shear_rate)),
            ],
        ),
        (
            "Params",
            size_of::<Params>(),
            vec![
                ("grid_origin", offset_of!(Params, grid_origin)),
                ("cell_size", offset_of!(Params, cell_size)),
                ("inv_cell_size", offset_of!(Params, inv_cell_size)),
                ("grid_dim", offset_of!(Params, grid_dim)),
                ("n_particles", offset_of!(Params, n_particles)),
                ("n_cells", offset_of!(Params, n_cells)),
                ("gravity", offset_of!(Params, gravity)),
                ("h", offset_of!(Params, h)),
                ("kernel_norm", offset_of!(Params, kernel_norm)),
                ("cfl", offset_of!(Params, cfl)),
                ("filter_interval", offset_of!(Params, filter_interval)),
                ("n_partials", offset_of!(Params, n_partials)),
                ("kernel", offset_of!(Params, kernel)),
                ("materials", offset_of!(Params, materials)),
                ("domain_max", offset_of!(Params, domain_max)),
                ("opaque_zero", offset_of!(Params, opaque_zero)),
            ],
        ),
        (
            "Health",
            size_of::<Health>(),
            vec![
                ("energy", offset_of!(Health, energy)),
                ("max_speed", offset_of!(Health, max_speed)),
                ("bad", offset_of!(Health, bad)),
            ],
        ),
        (
            "Control",
            size_of::<Control>(),
            vec![
                ("elapsed", offset_of!(Control, elapsed)),
                ("dt", offset_of!(Control, dt)),
                ("target_time", offset_of!(Control, target)),
                ("step", offset_of!(Control, step)),
            ],
        ),
    ];
    for (name, size, members) in expect {
        let (span, wgsl) = struct_layout(&module, name).unwrap_or_else(|| panic!("no {name}"));
        assert_eq!(span as usize, size, "size of {name}");
        for (field, offset) in members {
            let got = wgsl
                .iter()
                .find(|m| m.0 == field)
                .unwrap_or_else(|| panic!("{name}.{field} missing in WGSL"));
            assert_eq!(got.1 as usize, offset, "offset of {name}.{field}");
        }
    }
}

/// The `const`s of common.wgsl equal their Rust twins.
#[test]
fn shared_constants_match_rust() {
    let module = shaders::parse("momentum").unwrap();
    // momentum.wgsl is assembled with common.wgsl and neighbours.wgsl.
    let expect = [
        ("WG", sph3::params::WORKGROUP),
        ("WATER", state::WATER),
        ("SOIL", state::SOIL),
        ("AIR", state::AIR),
        ("WALL_FREE_SLIP", WALL_FREE_SLIP),
        ("WALL_NO_SLIP", WALL_NO_SLIP),
        ("KERNEL_WENDLAND_C2", KERNEL_WENDLAND_C2),
        ("CELL_REACH", sph3::kernel::CELL_REACH),
        ("HEALTHY", state::HEALTHY),
        ("BAD_POSITION", state::BAD_POSITION),
        ("BAD_VELOCITY", state::BAD_VELOCITY),
        ("BAD_DENSITY", state::BAD_DENSITY),
        ("BAD_PRESSURE", state::BAD_PRESSURE),
        ("BAD_OUTSIDE", state::BAD_OUTSIDE),
        ("BAD_STRESS", state::BAD_STRESS),
    ];
    for (name, value) in expect {
        let (_, c) = module
            .constants
            .iter()
            .find(|(_, c)| c.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("no const {name} in common.wgsl"));
        match module.global_expressions[c.init] {
            naga::Expression::Literal(naga::Literal::U32(v)) => assert_eq!(v, value, "{name}"),
            ref e => panic!("const {name} is not a u32 literal: {e:?}"),
        }
    }
}

#[test]
fn every_entry_point_has_a_cpu_twin_of_the_same_name() {
    for &(stem, _, _) in shaders::KERNELS {
        let module = shaders::parse(stem).unwrap();
        let twin_path = format!("{}/src/cpu/{stem}.rs", env!("CARGO_MANIFEST_DIR"));
        let twin = std::fs::read_to_string(&twin_path)
            .unwrap_or_else(|_| panic!("shaders/{stem}.wgsl has no twin file src/cpu/{stem}.rs"));
        for ep in shaders::entry_points(&module) {
            assert!(
                twin.contains(&format!("pub fn {ep}(")),
                "entry point `{ep}` of shaders/{stem}.wgsl has no `pub fn {ep}` in src/cpu/{stem}.rs"
            );
        }
    }
}

#[test]
fn bindings_use_one_index_per_buffer_across_kernels() {
    let mut seen: std::collections::HashMap<String, u32> = Default::default();
    for &(stem, _, _) in shaders::KERNELS {
        if stem == "scan" {
            continue;
        }
        for b in shaders::bindings(&shaders::parse(stem).unwrap()) {
            let prev = *seen.entry(b.name.clone()).or_insert(b.binding);
            assert_eq!(
                prev, b.binding,
                "{stem}.wgsl binds `{}` at another index",
                b.name
            );
        }
    }
}
