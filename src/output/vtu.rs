//! VTK XML unstructured grid (`.vtu`) frames of particles as vertices, with raw appended binary
//! data, and the `.pvd` collection that ParaView opens as a time series.

use std::io::Write;
use std::path::Path;

use crate::error::{Error, Result};
use crate::state::{Particle, Soil};

/// One named per-particle field: 1 or 3 components of f32.
pub struct Field {
    pub name: &'static str,
    pub components: usize,
    pub values: Vec<f32>,
}

/// The standard fields of a particle frame; with soil records (one per particle, or none) also
/// the stress components, mean stress, plastic strain and max shear strain rate, so ParaView
/// shows the failure surface.
pub fn particle_fields(particles: &[Particle], soil: &[Soil]) -> Vec<Field> {
    let mut vel = Vec::with_capacity(3 * particles.len());
    for p in particles {
        vel.extend([p.vel[0], p.vel[1], 0.0]);
    }
    let mut fields = vec![
        Field {
            name: "velocity",
            components: 3,
            values: vel,
        },
        Field {
            name: "pressure",
            components: 1,
            values: particles.iter().map(|p| p.p).collect(),
        },
        Field {
            name: "density",
            components: 1,
            values: particles.iter().map(|p| p.rho).collect(),
        },
        Field {
            name: "phase",
            components: 1,
            values: particles.iter().map(|p| p.phase as f32).collect(),
        },
    ];
    if soil.len() == particles.len() && !soil.is_empty() {
        let scalar = |name, f: &dyn Fn(&Soil) -> f32| Field {
            name,
            components: 1,
            values: soil.iter().map(f).collect(),
        };
        fields.extend([
            scalar("stress_xx", &|s| s.stress[0]),
            scalar("stress_yy", &|s| s.stress[1]),
            scalar("stress_xy", &|s| s.stress[2]),
            scalar("stress_zz", &|s| s.stress[3]),
            scalar("mean_stress", &|s| -s.mean_pressure()),
            scalar("plastic_strain", &|s| s.plastic_strain),
            scalar("shear_strain_rate", &|s| s.shear_rate),
        ]);
    }
    fields
}

/// Writes particles as a `.vtu` file of vertex cells.
pub fn write_vtu(path: &Path, particles: &[Particle], fields: &[Field]) -> Result<()> {
    let n = particles.len();
    let mut points = Vec::with_capacity(3 * n);
    for p in particles {
        points.extend([p.pos[0], p.pos[1], 0.0]);
    }
    let connectivity: Vec<i32> = (0..n as i32).collect();
    let offsets: Vec<i32> = (1..=n as i32).collect();
    let types: Vec<u8> = vec![1; n]; // VTK_VERTEX

    let mut xml = String::new();
    let mut blobs: Vec<Vec<u8>> = Vec::new();
    let mut offset = 0usize;
    let mut array = |xml: &mut String, ty: &str, name: &str, comps: usize, bytes: Vec<u8>| {
        xml.push_str(&format!(
            "<DataArray type=\"{ty}\" Name=\"{name}\" NumberOfComponents=\"{comps}\" \
             format=\"appended\" offset=\"{offset}\"/>\n"
        ));
        offset += 4 + bytes.len();
        blobs.push(bytes);
    };
    xml.push_str(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" \
         byte_order=\"LittleEndian\" header_type=\"UInt32\">\n<UnstructuredGrid>\n",
    );
    xml.push_str(&format!(
        "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData>\n"
    ));
    for f in fields {
        array(
            &mut xml,
            "Float32",
            f.name,
            f.components,
            bytemuck::cast_slice(&f.values).to_vec(),
        );
    }
    xml.push_str("</PointData>\n<Points>\n");
    array(
        &mut xml,
        "Float32",
        "points",
        3,
        bytemuck::cast_slice(&points).to_vec(),
    );
    xml.push_str("</Points>\n<Cells>\n");
    array(
        &mut xml,
        "Int32",
        "connectivity",
        1,
        bytemuck::cast_slice(&connectivity).to_vec(),
    );
    array(
        &mut xml,
        "Int32",
        "offsets",
        1,
        bytemuck::cast_slice(&offsets).to_vec(),
    );
    array(&mut xml, "UInt8", "types", 1, types);
    xml.push_str("</Cells>\n</Piece>\n</UnstructuredGrid>\n<AppendedData encoding=\"raw\">\n_");

    let file = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
    let mut w = std::io::BufWriter::new(file);
    let io = |e| Error::io(path, e);
    w.write_all(xml.as_bytes()).map_err(io)?;
    for b in &blobs {
        w.write_all(&(b.len() as u32).to_le_bytes()).map_err(io)?;
        w.write_all(b).map_err(io)?;
    }
    w.write_all(b"\n</AppendedData>\n</VTKFile>\n")
        .map_err(io)?;
    w.flush().map_err(io)
}

/// Writes the `.pvd` collection listing frames (time, file name relative to the pvd).
pub fn write_pvd(path: &Path, frames: &[(f64, String)]) -> Result<()> {
    let mut s = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for (t, file) in frames {
        s.push_str(&format!(
            "<DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{file}\"/>\n"
        ));
    }
    s.push_str("</Collection>\n</VTKFile>\n");
    std::fs::write(path, s).map_err(|e| Error::io(path, e))
}
