//! Checkpoints: a run's whole state in one file, written atomically (to a temporary beside it,
//! then renamed), so that a run killed at any moment leaves the last one readable. The file is
//! a magic line, a JSON header line (format, version, case, the scene's fingerprint, time, the
//! run's own state, the buffers' names and sizes) and the buffers' bytes.

use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::backend::SavedBuffers;
use crate::buffers::Buf;
use crate::case::Scene;
use crate::error::{Error, Result};

const MAGIC: &str = "sph3 checkpoint";
const FORMAT: u32 = 1;

/// The file a run directory's checkpoint lives in.
pub fn path_in(dir: &Path) -> PathBuf {
    dir.join("checkpoint.sph3")
}

#[derive(Serialize, Deserialize)]
struct Header {
    format: u32,
    version: String,
    case: String,
    fingerprint: String,
    time: f64,
    run: serde_json::Value,
    buffers: Vec<(String, usize)>,
}

/// A run's state at a time: the simulation's buffers and what the run itself keeps (`run`).
pub struct Checkpoint {
    pub time: f64,
    pub run: serde_json::Value,
    pub buffers: SavedBuffers,
}

/// FNV-1a over the scene's parameter block and its initial particles: a checkpoint of another
/// case, or of this case edited, does not match.
pub fn fingerprint(scene: &Scene) -> String {
    let params = crate::params::params_for(scene);
    let mut h: u64 = 0xcbf29ce484222325;
    let bytes = bytemuck::bytes_of(&params).iter();
    for &b in bytes.chain(bytemuck::cast_slice::<_, u8>(&scene.particles)) {
        h = (h ^ b as u64).wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}

/// Writes `ck` of `scene` to `path` atomically.
pub fn write(path: &Path, scene: &Scene, ck: &Checkpoint) -> Result<()> {
    let header = Header {
        format: FORMAT,
        version: env!("CARGO_PKG_VERSION").into(),
        case: scene.name.clone(),
        fingerprint: fingerprint(scene),
        time: ck.time,
        run: ck.run.clone(),
        buffers: (ck.buffers.iter())
            .map(|(b, bytes)| (b.name().to_string(), bytes.len()))
            .collect(),
    };
    let tmp = path.with_extension("tmp");
    let io = |e| Error::io(&tmp, e);
    let file = std::fs::File::create(&tmp).map_err(io)?;
    let mut out = std::io::BufWriter::new(file);
    let json = serde_json::to_string(&header).expect("a header serialises");
    writeln!(out, "{MAGIC}\n{json}").map_err(io)?;
    for (_, bytes) in &ck.buffers {
        out.write_all(bytes).map_err(io)?;
    }
    let file = out.into_inner().map_err(|e| io(e.into_error()))?;
    file.sync_all().map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| Error::io(path, e))
}

/// Reads the checkpoint at `path`, refusing one of another case, of this case edited, or of
/// another version.
pub fn read(path: &Path, scene: &Scene) -> Result<Checkpoint> {
    let file = std::fs::File::open(path).map_err(|e| Error::io(path, e))?;
    let mut input = std::io::BufReader::new(file);
    let bad = |why: String| Error::Checkpoint(format!("{}: {why}", path.display()));
    let mut line = String::new();
    let mut next_line = |input: &mut std::io::BufReader<std::fs::File>| -> Result<String> {
        line.clear();
        input.read_line(&mut line).map_err(|e| Error::io(path, e))?;
        Ok(line.trim_end().to_string())
    };
    if next_line(&mut input)? != MAGIC {
        return Err(bad("not a checkpoint of sph3".into()));
    }
    let header: Header = serde_json::from_str(&next_line(&mut input)?)
        .map_err(|e| bad(format!("its header is damaged ({e})")))?;
    let version = env!("CARGO_PKG_VERSION");
    if header.format != FORMAT || header.version != version {
        return Err(bad(format!(
            "written by sph3 {} (format {}), this is {version} (format {FORMAT}): rerun the case",
            header.version, header.format
        )));
    }
    if header.case != scene.name || header.fingerprint != fingerprint(scene) {
        return Err(bad(format!(
            "of case `{}` as it was then, not of `{}` as it is now: rerun the case, or resume \
             with the case file it was written with",
            header.case, scene.name
        )));
    }
    let mut buffers = Vec::with_capacity(header.buffers.len());
    for (name, len) in &header.buffers {
        let buf = Buf::named(name).ok_or_else(|| bad(format!("unknown buffer `{name}`")))?;
        let mut bytes = vec![0u8; *len];
        (input.read_exact(&mut bytes))
            .map_err(|_| bad(format!("it ends inside buffer `{name}`")))?;
        buffers.push((buf, bytes));
    }
    Ok(Checkpoint {
        time: header.time,
        run: header.run,
        buffers,
    })
}
