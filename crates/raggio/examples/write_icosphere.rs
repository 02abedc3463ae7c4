//! Writes the unit icosphere as a binary little-endian PLY: the benchmark's mesh
//! (`bench/run.sh` loads the same file into raggio, Mitsuba 3 and Embree).
//!
//! ```text
//! cargo run --release -p raggio --example write_icosphere -- OUT.ply [LEVEL]   # default 8
//! ```
//!
//! Level 8 is 1 310 720 triangles and 655 362 vertices. Only positions (`float x y z`)
//! and faces (`list uchar uint vertex_indices`) are written: without normals every
//! renderer shades the facets flat, so the images compare without depending on how
//! each one interpolates normals, and the file is the smallest the formats allow.

use std::io::{BufWriter, Write};
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let (Some(out), level) = (args.next(), args.next()) else {
        eprintln!("usage: write_icosphere OUT.ply [LEVEL]");
        return ExitCode::from(2);
    };
    let level = match level.as_deref().map(str::parse::<u32>) {
        None => 8,
        Some(Ok(l)) => l,
        Some(Err(e)) => {
            eprintln!("write_icosphere: bad level: {e}");
            return ExitCode::from(2);
        }
    };
    match write(&out, level) {
        Ok((v, t)) => {
            println!("{out}: icosphere level {level}, {v} vertices, {t} triangles");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("write_icosphere: {out}: {e}");
            ExitCode::FAILURE
        }
    }
}

/// Writes the file; returns the vertex and triangle counts.
fn write(path: &str, level: u32) -> Result<(usize, usize), Box<dyn std::error::Error>> {
    let mesh = raggio::mesh::icosphere::icosphere(level)?;
    let (pos, tris) = (mesh.positions(), mesh.indices());
    // Written to a temporary name and renamed, so an interrupted run leaves no
    // truncated mesh for the next run to trust.
    let tmp = format!("{path}.tmp");
    let mut w = BufWriter::new(std::fs::File::create(&tmp)?);
    write!(
        w,
        "ply\nformat binary_little_endian 1.0\ncomment raggio icosphere level {level}\n\
         element vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
        pos.len(),
        tris.len()
    )?;
    for p in pos {
        for c in p {
            w.write_all(&c.to_le_bytes())?;
        }
    }
    for t in tris {
        w.write_all(&[3])?;
        for i in t {
            w.write_all(&i.to_le_bytes())?;
        }
    }
    w.into_inner()?.sync_all()?;
    std::fs::rename(&tmp, path)?;
    Ok((pos.len(), tris.len()))
}
