//! Layer 1: every WGSL file parses and validates with naga, shared structs and constants match
//! the Rust side, every declared buffer is the buffer registry's at its binding index, every
//! entry point is a registry pass that binds exactly what it uses and has a CPU twin of the
//! same name.

use std::mem::{offset_of, size_of};

use naga::TypeInner;
use sph3::buffers::{Access, Buf};
use sph3::gpu::shaders;
use sph3::schedule::{self, Over};
use sph3::state::{
    self, Carry, Control, Dispatch, Head, Health, KERNEL_WENDLAND_C2, MaterialParams, Params,
    Particle, Pore, Rate, Soil, WALL_FREE_SLIP, WALL_NO_SLIP,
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
    let module = shaders::parse("momentum").unwrap().module;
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
                ("tag", offset_of!(Particle, tag)),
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
            "Head",
            size_of::<Head>(),
            vec![
                ("min", offset_of!(Head, min)),
                ("max", offset_of!(Head, max)),
                ("level", offset_of!(Head, level)),
                ("rate", offset_of!(Head, rate)),
                ("lattice_sum", offset_of!(Head, lattice_sum)),
                ("phase", offset_of!(Head, phase)),
            ],
        ),
        (
            "Carry",
            size_of::<Carry>(),
            vec![
                ("pos", offset_of!(Carry, pos)),
                ("rho", offset_of!(Carry, rho)),
                ("_pad", offset_of!(Carry, _pad)),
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
                ("viscosity", offset_of!(MaterialParams, viscosity)),
                ("resistivity", offset_of!(MaterialParams, resistivity)),
                ("buoyancy", offset_of!(MaterialParams, buoyancy)),
                ("kozeny_solid", offset_of!(MaterialParams, kozeny_solid)),
                ("shifting", offset_of!(MaterialParams, shifting)),
                ("other_rho0", offset_of!(MaterialParams, other_rho0)),
                (
                    "other_viscosity",
                    offset_of!(MaterialParams, other_viscosity),
                ),
                ("rigid", offset_of!(MaterialParams, rigid)),
                ("solid", offset_of!(MaterialParams, solid)),
            ],
        ),
        (
            "Pore",
            size_of::<Pore>(),
            vec![
                ("skeleton_vel", offset_of!(Pore, skeleton_vel)),
                ("porosity", offset_of!(Pore, porosity)),
                ("own_volume", offset_of!(Pore, own_volume)),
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
                ("dt_limit", offset_of!(Params, dt_limit)),
                ("open_sides", offset_of!(Params, open_sides)),
                ("n_heads", offset_of!(Params, n_heads)),
                (
                    "background_pressure",
                    offset_of!(Params, background_pressure),
                ),
                ("surface_tension", offset_of!(Params, surface_tension)),
                (
                    "interface_repulsion",
                    offset_of!(Params, interface_repulsion),
                ),
                ("drag", offset_of!(Params, drag)),
                ("wall_material", offset_of!(Params, wall_material)),
            ],
        ),
        (
            "Health",
            size_of::<Health>(),
            vec![
                ("energy", offset_of!(Health, energy)),
                ("max_speed", offset_of!(Health, max_speed)),
                ("bad", offset_of!(Health, bad)),
                ("removed", offset_of!(Health, removed)),
            ],
        ),
        (
            "Dispatch",
            size_of::<Dispatch>(),
            vec![
                ("start", offset_of!(Dispatch, start)),
                ("end", offset_of!(Dispatch, end)),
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

fn u32_const(module: &naga::Module, name: &str) -> u32 {
    let (_, c) = module
        .constants
        .iter()
        .find(|(_, c)| c.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no const {name}"));
    match module.global_expressions[c.init] {
        naga::Expression::Literal(naga::Literal::U32(v)) => v,
        ref e => panic!("const {name} is not a u32 literal: {e:?}"),
    }
}

/// The `const`s of common.wgsl and scan.wgsl equal their Rust twins.
#[test]
fn shared_constants_match_rust() {
    let module = shaders::parse("momentum").unwrap().module;
    // momentum.wgsl is assembled with common.wgsl and neighbours.wgsl.
    let expect = [
        ("WG", state::WORKGROUP),
        ("WATER", state::WATER),
        ("SOIL", state::SOIL),
        ("AIR", state::AIR),
        ("WALL_FREE_SLIP", WALL_FREE_SLIP),
        ("WALL_NO_SLIP", WALL_NO_SLIP),
        ("REMOVED", state::REMOVED),
        ("PHASES", state::PHASES),
        ("MAX_MATERIALS", state::MAX_MATERIALS as u32),
        ("PHASE_BITS", state::PHASE_BITS),
        ("PHASE_MASK", state::PHASE_MASK),
        ("OPEN_LEFT", state::OPEN_LEFT),
        ("OPEN_RIGHT", state::OPEN_RIGHT),
        ("OPEN_BOTTOM", state::OPEN_BOTTOM),
        ("OPEN_TOP", state::OPEN_TOP),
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
        assert_eq!(u32_const(&module, name), value, "{name}");
    }
    let scan = shaders::parse("scan").unwrap().module;
    assert_eq!(
        u32_const(&scan, "SCAN_WG") as usize,
        sph3::physics::scan::SCAN_BLOCK
    );
}

/// Every buffer a kernel file declares is the registry's buffer of that name, at its binding
/// index, uniform exactly where the registry says.
#[test]
fn declared_buffers_are_the_registry_buffers() {
    for &(stem, _, _) in shaders::KERNELS {
        if stem == "scan" {
            continue;
        }
        for b in shaders::parse(stem).unwrap().bindings() {
            let buf = Buf::named(&b.name).unwrap_or_else(|| {
                panic!("{stem}.wgsl declares `{}`, not a registry buffer", b.name)
            });
            assert_eq!(b.binding, buf.binding(), "{stem}.wgsl binds `{}`", b.name);
            assert_eq!(
                b.access == Access::Uniform,
                buf.uniform(),
                "{stem}.wgsl: `{}`",
                b.name
            );
        }
    }
}

/// Every entry point is a registry pass (the scan's two are its levels), and each pass binds
/// exactly the buffers its entry point uses, plus its range.
#[test]
fn every_pass_binds_exactly_what_its_entry_point_uses() {
    for &(stem, _, _) in shaders::KERNELS {
        let reflection = shaders::parse(stem).unwrap();
        for ep in reflection.entry_points() {
            let registered = schedule::all().any(|p| p.name == ep && p.shader == stem);
            let scan_level = stem == "scan" && (ep == "scan_blocks" || ep == "scan_add");
            assert!(
                registered || scan_level,
                "{stem}.wgsl: `{ep}` is no registry pass"
            );
        }
    }
    let mut wrong: Vec<String> = Vec::new();
    for pass in schedule::all().filter(|p| p.over != Over::ScanLevels) {
        let (used, _) = shaders::parse(pass.shader)
            .unwrap()
            .entry_bindings(pass.name)
            .unwrap_or_else(|| panic!("{}.wgsl has no entry `{}`", pass.shader, pass.name));
        let mut used: Vec<&str> = used.iter().map(|b| b.name.as_str()).collect();
        let mut listed: Vec<&str> = pass.binds.iter().map(|b| b.name()).collect();
        if pass.over != Over::One {
            listed.push(Buf::Dispatch.name());
        }
        used.sort();
        listed.sort();
        if listed != used {
            wrong.push(format!("`{}` lists {listed:?}, uses {used:?}", pass.name));
        }
    }
    assert!(
        wrong.is_empty(),
        "registry binds against the entry's use:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn every_entry_point_has_a_cpu_twin_of_the_same_name() {
    for &(stem, _, _) in shaders::KERNELS {
        let module = shaders::parse(stem).unwrap();
        let twin_path = format!("{}/src/cpu/{stem}.rs", env!("CARGO_MANIFEST_DIR"));
        let twin = std::fs::read_to_string(&twin_path)
            .unwrap_or_else(|_| panic!("shaders/{stem}.wgsl has no twin file src/cpu/{stem}.rs"));
        for ep in module.entry_points() {
            assert!(
                twin.contains(&format!("pub fn {ep}(")),
                "entry point `{ep}` of shaders/{stem}.wgsl has no `pub fn {ep}` in src/cpu/{stem}.rs"
            );
        }
    }
}

/// docs/architecture.md lists every registry pass and every buffer with its binding index.
#[test]
fn the_architecture_doc_lists_every_pass_and_buffer() {
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/architecture.md"))
        .unwrap();
    for pass in schedule::all() {
        let row = format!("| `{}` | {} |", pass.name, pass.shader);
        assert!(
            doc.contains(&row),
            "docs/architecture.md lacks the row `{row}`"
        );
    }
    for &buf in Buf::ALL {
        let row = format!("| `{}` | {} |", buf.name(), buf.binding());
        assert!(
            doc.contains(&row),
            "docs/architecture.md lacks the row `{row}`"
        );
    }
}
