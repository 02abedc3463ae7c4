//! Wavefront OBJ meshes with their MTL diffuse colours, read as the `tobj` crate reads
//! them: files of the usual subset in parallel (`obj/parallel.rs`, which gives tobj's
//! models bit for bit), any other file, and every error, by tobj itself.
//!
//! Faces are triangulated (fans) and the per-corner `v/vt/vn` triples are unified into
//! single-indexed vertices (tobj's `single_index`), so that positions, normals and uvs
//! share one index as [`TriangleMesh`] wants. The OBJ's objects and groups are merged
//! *per material*: one [`ObjGroup`] per `usemtl` material (and one for faces without a
//! material), carrying the material's `Kd` when the MTL file gives it. Normals or uvs
//! that only some faces of a group have are dropped for that group.

use super::{MeshError, MeshReport, TriangleMesh};
use crate::input::{self, InputError, Kind};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::io::{BufRead, Read};
use std::path::{Path, PathBuf};

mod parallel;

/// The most `o`, `g` and `usemtl` statements an OBJ file may have: each can start a
/// model of its own in the reader, a few hundred bytes before it has any triangle.
pub const MAX_OBJ_GROUPS: u64 = 1 << 16;

/// The meshes of an OBJ file, one per material.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjScene {
    /// The per-material groups, in order of their material index (no material last).
    pub groups: Vec<ObjGroup>,
    /// What validation dropped, over the whole file.
    pub report: MeshReport,
    /// Why the MTL library could not be read, when the OBJ names one that fails; the
    /// groups then have no colours.
    pub mtl_error: Option<String>,
    /// The MTL libraries the OBJ names (read or tried), resolved against its folder.
    pub mtl_files: Vec<PathBuf>,
}

/// The triangles of an OBJ file that share a material.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjGroup {
    /// The MTL material's name, `None` for faces without `usemtl`.
    pub material: Option<String>,
    /// The material's diffuse colour `Kd` (linear RGB, as MTL specifies it), if given.
    pub diffuse: Option<[f64; 3]>,
    /// The triangles.
    pub mesh: TriangleMesh,
}

/// Reads the OBJ file at `path`; `mtllib` files are found relative to its folder. At
/// most [`crate::scene::DEFAULT_TRIANGLES`] triangles (see [`load_obj_within`]).
pub fn load_obj(path: &Path) -> Result<ObjScene, MeshError> {
    load_obj_within(path, crate::scene::DEFAULT_TRIANGLES)
}

/// [`load_obj`] refusing, as it reads, a file of more than `max_triangles` triangles or
/// vertices (or more than [`MAX_OBJ_GROUPS`] groups), so that the reader's memory stays
/// within the budget. The files are opened through [`crate::input`].
pub fn load_obj_within(path: &Path, max_triangles: u64) -> Result<ObjScene, MeshError> {
    let f = input::open(path, Kind::MESH)
        .map_err(|e| MeshError::new(format!("cannot open {}: {e}", path.display())))?;
    // Blocks of 1 MiB, or the whole file in one when it is smaller: the buffer is
    // zeroed before its first read (`Input` reads into initialised bytes), and a
    // Cornell box's small meshes would each pay for a whole mebibyte.
    let block = (f.len_hint().saturating_add(1)).min(1 << 20) as usize;
    read_obj_within(
        std::io::BufReader::with_capacity(block, f),
        path.parent(),
        max_triangles,
    )
}

/// Counts, as the reader consumes them, what the lines of an OBJ file will cost once
/// parsed (triangles of `f` and `l` statements, vertex lines, groups), and stops the
/// read once a count passes its limit: tobj keeps everything until the end of the file,
/// so the check cannot wait for it. A token is a run of bytes between blanks.
#[derive(Debug, Default)]
struct Census {
    max_triangles: u64,
    triangles: u64,
    vertices: u64,
    groups: u64,
    /// Tokens seen on the current line, and whether a token is being read.
    tokens: u64,
    in_token: bool,
    /// The first token of the line, as far as it matters (`f`, `l`, `v`, `vt`, `vn`,
    /// `o`, `g`, `usemtl`), and whether it was longer.
    head: [u8; 6],
    head_len: usize,
    /// Why the read was stopped.
    over: Option<String>,
}

impl Census {
    fn head(&self) -> &[u8] {
        if self.head_len > self.head.len() {
            b""
        } else {
            &self.head[..self.head_len]
        }
    }

    fn feed(&mut self, bytes: &[u8]) {
        let mut rest = bytes;
        while !rest.is_empty() {
            let end = rest.iter().position(|&b| b == b'\n');
            let line = &rest[..end.unwrap_or(rest.len())];
            // Past a line's second token only the corners of `f` and `l` count, and
            // those are counted in bulk.
            let line = if self.tokens < 2 {
                self.feed_line(line)
            } else {
                line
            };
            if matches!(self.head(), b"f" | b"l") {
                self.feed_corners(line);
            }
            let Some(end) = end else { break };
            self.tokens = 0;
            self.in_token = false;
            self.head_len = 0;
            rest = &rest[end + 1..];
        }
    }

    /// Bytes of an `f` or `l` line past its second token: [`Census::feed_line`] without
    /// a branch per byte.
    fn feed_corners(&mut self, bytes: &[u8]) {
        let blank = |b: u8| matches!(b, b' ' | b'\t' | b'\r');
        let Some((&first, rest)) = bytes.split_first() else {
            return;
        };
        let starts = u64::from(!self.in_token && !blank(first))
            + bytes
                .iter()
                .zip(rest)
                .map(|(&a, &b)| u64::from(blank(a) & !blank(b)))
                .sum::<u64>();
        self.in_token = !blank(bytes[bytes.len() - 1]);
        if starts == 0 {
            return;
        }
        // Tokens `n` with `n ≥ from` add a triangle each.
        let from = if self.head() == b"f" { 4 } else { 3 };
        let (old, new) = (self.tokens, self.tokens + starts);
        self.tokens = new;
        self.triangles += new.saturating_sub(old.max(from - 1));
    }

    /// Bytes of one line (no `\n`), as far as they came, up to the start of its second
    /// token; returns the rest.
    fn feed_line<'b>(&mut self, bytes: &'b [u8]) -> &'b [u8] {
        for (i, &b) in bytes.iter().enumerate() {
            match b {
                b' ' | b'\t' | b'\r' => self.in_token = false,
                _ => {
                    if !self.in_token {
                        self.in_token = true;
                        self.tokens += 1;
                        self.token_starts();
                        if self.tokens == 2 {
                            return &bytes[i + 1..];
                        }
                    }
                    if let Some(slot) = self.head.get_mut(self.head_len) {
                        *slot = b;
                    }
                    self.head_len += 1;
                }
            }
        }
        &[]
    }

    /// A new token, the `tokens`-th of the line, starts.
    fn token_starts(&mut self) {
        let n = self.tokens;
        match self.head() {
            // `f a b c d …` is a fan of (vertices − 2) triangles, `l a b c …` becomes one
            // (degenerate) triangle per segment.
            b"f" if n >= 4 => self.triangles += 1,
            b"l" if n >= 3 => self.triangles += 1,
            b"v" | b"vt" | b"vn" if n == 2 => self.vertices += 1,
            b"o" | b"g" | b"usemtl" if n == 2 => self.groups += 1,
            _ => {}
        }
    }

    /// Counts the lines `text` (which starts at a line's start and ends at one's end) on
    /// the current rayon pool, and checks the limits after them: the counts of
    /// [`Census::feed`], which keeps no state across a line break, so they add up.
    fn add(&mut self, text: &[u8]) {
        let [t, v, g] = Census::lines(text);
        self.triangles += t;
        self.vertices += v;
        self.groups += g;
        self.check();
    }

    /// The counts of whole lines `text`, halved at a line break while large.
    fn lines(text: &[u8]) -> [u64; 3] {
        const SERIAL: usize = 1 << 16;
        let half = text.len() / 2;
        let cut = text[half..].iter().position(|&b| b == b'\n');
        match cut {
            Some(i) if text.len() > SERIAL => {
                let (a, b) = text.split_at(half + i + 1);
                let (x, y) = rayon::join(|| Census::lines(a), || Census::lines(b));
                [x[0] + y[0], x[1] + y[1], x[2] + y[2]]
            }
            _ => {
                let mut c = Census::default();
                c.feed(text);
                [c.triangles, c.vertices, c.groups]
            }
        }
    }

    /// Stops the read once a count is past its limit. Called after whole lines (feeding
    /// only counts): the message depends on the counts alone, and a limit passed stays
    /// passed, so it is the one a check after every token would leave.
    fn check(&mut self) {
        let max = self.max_triangles;
        if self.triangles > max {
            self.over = Some(format!(
                "more than {max} triangles, over the triangle budget ({max})"
            ));
        } else if self.vertices > max.saturating_mul(3) {
            self.over = Some(format!(
                "more than {} vertex lines (`v`, `vt`, `vn`), over three times the triangle budget",
                max.saturating_mul(3)
            ));
        } else if self.groups > MAX_OBJ_GROUPS {
            self.over = Some(format!(
                "more than {MAX_OBJ_GROUPS} `o`, `g` and `usemtl` statements"
            ));
        }
    }
}

/// A reader that counts the lines tobj has consumed, so that its errors, which carry no
/// position, can be given the line they stopped at.
struct LineCounter<'a> {
    inner: &'a [u8],
    lines: usize,
}

impl Read for LineCounter<'_> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.lines += buf[..n].iter().filter(|&&b| b == b'\n').count();
        Ok(n)
    }
}

impl BufRead for LineCounter<'_> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        Ok(self.inner)
    }
    fn consume(&mut self, amt: usize) {
        let amt = amt.min(self.inner.len());
        self.lines += self.inner[..amt].iter().filter(|&&c| c == b'\n').count();
        self.inner = &self.inner[amt..];
    }
}

/// Reads an OBJ from `source`; `mtllib` names are resolved against `base` (no MTL is
/// read when `base` is `None`). At most [`crate::scene::DEFAULT_TRIANGLES`] triangles.
pub fn read_obj<R: BufRead>(source: R, base: Option<&Path>) -> Result<ObjScene, MeshError> {
    read_obj_within(source, base, crate::scene::DEFAULT_TRIANGLES)
}

/// [`read_obj`] within a budget of `max_triangles` (see [`load_obj_within`]).
pub fn read_obj_within<R: BufRead>(
    mut source: R,
    base: Option<&Path>,
    max_triangles: u64,
) -> Result<ObjScene, MeshError> {
    let census = || Census {
        max_triangles,
        ..Census::default()
    };
    // The whole file first, in the reader's blocks, its complete lines counted as they
    // come (in parallel) so that a file over the budget stops being read (after the
    // block that passed it; the line that did is then found again: tobj read line by
    // line, but a line across two of the reader's blocks was reported as the line
    // before).
    let mut counted = census();
    let mut counted_to = 0;
    let mut body = Vec::new();
    let mut failed = None;
    loop {
        let block = match source.fill_buf() {
            Ok([]) => break,
            Ok(block) => block,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => {
                failed = Some(InputError::from(e));
                break;
            }
        };
        let n = block.len();
        let start = body.len();
        body.extend_from_slice(block);
        source.consume(n);
        // The complete lines so far, counted in parallel. Only the new block can end a
        // line not yet counted, so only it is searched: a file without line breaks
        // must not be searched again from its end after every block.
        if let Some(end) = body[start..].iter().rposition(|&b| b == b'\n') {
            let end = start + end;
            counted.add(&body[counted_to..=end]);
            counted_to = end + 1;
            if counted.over.is_some() {
                break;
            }
        }
    }
    // The last line, without its `\n`.
    if counted.over.is_none() {
        counted.add(&body[counted_to..]);
    }
    if let Some(over) = counted.over {
        // The line whose token passed a limit.
        let mut c = census();
        let mut line_no = 0;
        for line in body.split_inclusive(|&b| b == b'\n') {
            c.feed(line);
            c.check();
            line_no += 1;
            if c.over.is_some() {
                break;
            }
        }
        return Err(MeshError {
            line: Some(line_no.max(1)),
            message: c.over.unwrap_or(over),
            array: None,
        });
    }
    if let Some(e) = failed {
        return Err(MeshError {
            line: Some(body.iter().filter(|&&b| b == b'\n').count().max(1)),
            message: e.to_string(),
            array: None,
        });
    }
    let libraries = Libraries::new(base);
    let load = |p: &Path| libraries.load(p);
    let (loaded, line) = match parallel::read(&body, parallel::CHUNK, &load) {
        Some(loaded) => (loaded, None),
        None => {
            libraries.forget();
            let mut reader = LineCounter {
                inner: &body[..],
                lines: 0,
            };
            let options = tobj::LoadOptions {
                triangulate: true,
                single_index: true,
                ..Default::default()
            };
            let loaded = tobj::load_obj_buf(&mut reader, &options, load);
            (loaded, Some(reader.lines.max(1)))
        }
    };
    let mtl_files = libraries.files.into_inner();
    if let Some(message) = libraries.refused.into_inner() {
        return Err(MeshError::new(message));
    }
    if let Some(e) = libraries.bad_value.into_inner() {
        return Err(e);
    }
    let (models, materials) = loaded.map_err(|e| MeshError {
        // The failing line has been consumed, newline included (unless it is the last).
        line,
        message: format!("invalid OBJ: {e}"),
        array: None,
    })?;
    let (materials, mtl_error) = match materials {
        Ok(m) => (m, None),
        Err(e) => (
            Vec::new(),
            Some(format!("cannot read the MTL library: {e}")),
        ),
    };
    // Merge models per material, Some(i) in index order, None last.
    let mut by_material: BTreeMap<(bool, usize), TriangleMesh> = BTreeMap::new();
    let mut report = MeshReport::default();
    for model in models {
        let m = model.mesh;
        let n = m.positions.len() / 3;
        let triples = |v: &[f32]| -> Vec<[f32; 3]> {
            v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect()
        };
        let positions = triples(&m.positions);
        let normals = (m.normals.len() == 3 * n && n > 0).then(|| triples(&m.normals));
        let uvs = (m.texcoords.len() == 2 * n && n > 0)
            .then(|| m.texcoords.chunks_exact(2).map(|c| [c[0], c[1]]).collect());
        let indices = m
            .indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let (mesh, r) = TriangleMesh::new(positions, normals, uvs, indices)?;
        report.degenerate += r.degenerate;
        let key = match m.material_id {
            Some(i) if i < materials.len() => (false, i),
            _ => (true, 0),
        };
        match by_material.get_mut(&key) {
            Some(existing) => existing.append(mesh)?,
            None => {
                by_material.insert(key, mesh);
            }
        }
    }
    let groups = by_material
        .into_iter()
        .map(|((none, i), mesh)| {
            let mat = (!none).then(|| &materials[i]);
            ObjGroup {
                material: mat.map(|m| m.name.clone()),
                diffuse: mat.and_then(|m| m.diffuse).map(|d| d.map(f64::from)),
                mesh,
            }
        })
        .collect();
    Ok(ObjScene {
        groups,
        report,
        mtl_error,
        mtl_files,
    })
}

/// The MTL libraries of one OBJ file as its reader loads them, and what went wrong.
struct Libraries<'a> {
    /// The folder names are resolved against (no library is read without one).
    base: Option<&'a Path>,
    /// The libraries named (read or tried).
    files: RefCell<Vec<PathBuf>>,
    /// The first library that is there but must not be read (not a regular file, or too
    /// large): that is an error, where a missing library only loses the colours.
    refused: RefCell<Option<String>>,
    /// Each library is read once, however often `mtllib` names it, and all of one OBJ's
    /// libraries together within the MTL cap: 20 000 `mtllib` lines naming one library
    /// of 50 000 materials made a billion materials and aborted.
    bytes: std::cell::Cell<u64>,
    seen: RefCell<std::collections::HashSet<PathBuf>>,
    /// The first MTL value that fails validation: fatal, unlike an unreadable library.
    bad_value: RefCell<Option<MeshError>>,
}

impl<'a> Libraries<'a> {
    fn new(base: Option<&'a Path>) -> Libraries<'a> {
        Libraries {
            base,
            files: RefCell::default(),
            refused: RefCell::default(),
            bytes: std::cell::Cell::default(),
            seen: RefCell::default(),
            bad_value: RefCell::default(),
        }
    }

    /// Forgets every library loaded (before tobj reads the file again).
    fn forget(&self) {
        self.files.borrow_mut().clear();
        *self.refused.borrow_mut() = None;
        self.bytes.set(0);
        self.seen.borrow_mut().clear();
        *self.bad_value.borrow_mut() = None;
    }

    /// The library `p` names (tobj's material loader).
    fn load(&self, p: &Path) -> tobj::MTLLoadResult {
        let Some(dir) = self.base else {
            return Err(tobj::LoadError::OpenFileFailed);
        };
        let path = dir.join(p);
        if !self.seen.borrow_mut().insert(path.clone()) {
            return Ok((Vec::new(), Default::default()));
        }
        self.files.borrow_mut().push(path.clone());
        let refuse = |message: String| {
            self.refused.borrow_mut().get_or_insert(message);
            tobj::LoadError::OpenFileFailed
        };
        let bytes = input::read(&path, Kind::MTL).map_err(|e| match e {
            InputError::NotFound => tobj::LoadError::OpenFileFailed,
            e => refuse(format!("mtllib {}: {e}", path.display())),
        })?;
        self.bytes.set(self.bytes.get() + bytes.len() as u64);
        if self.bytes.get() > Kind::MTL.cap {
            return Err(refuse(format!(
                "mtllib {}: the MTL libraries of one OBJ file are larger than {} MiB together",
                path.display(),
                Kind::MTL.cap >> 20
            )));
        }
        // tobj reads MTL lines as text too; a stray Latin-1 byte in a comment should
        // not cost the colours.
        parse_mtl(p, &String::from_utf8_lossy(&bytes), &self.bad_value)
    }
}

/// Parses the MTL library `name` (as the OBJ's `mtllib` writes it) from its `text`,
/// after [`check_mtl`]; a value that fails is recorded in `bad` (naming the file, line
/// and keyword) and the library is not parsed.
fn parse_mtl(name: &Path, text: &str, bad: &RefCell<Option<MeshError>>) -> tobj::MTLLoadResult {
    if let Err((line, message)) = check_mtl(text) {
        let mut slot = bad.borrow_mut();
        if slot.is_none() {
            *slot = Some(MeshError::new(format!(
                "{}:{line}: {message}",
                name.display()
            )));
        }
        return Err(tobj::LoadError::MaterialParseError);
    }
    tobj::load_mtl_buf(&mut text.as_bytes())
}

/// Checks the values of an MTL file that raggio reads, as the scene's own values are
/// checked: `Kd` (the only MTL value a scene uses) must be three finite, non-negative
/// numbers. The other colour keywords tobj parses (`Ka`, `Ks`, `Ke`) must have three
/// values, since tobj panics on fewer (tobj 4.0.5, `parse_float3`); their values, and
/// every other keyword, are ignored. Numbers are read as tobj reads them, as 32-bit
/// floats, so `1e39` is as infinite as `1e400`. Returns the 1-based line and the message
/// of the first fault; tobj gives no lines, hence this scan of the text.
pub(crate) fn check_mtl(text: &str) -> Result<(), (usize, String)> {
    for (i, line) in text.lines().enumerate() {
        let mut words = line.split_whitespace();
        let Some(key @ ("Kd" | "Ka" | "Ks" | "Ke")) = words.next() else {
            continue;
        };
        let fail = |m: String| Err((i + 1, format!("{key}: {m}")));
        let values: Vec<&str> = words.take(3).collect();
        if values.len() < 3 {
            return fail(format!("expected 3 numbers r g b, found {}", values.len()));
        }
        if key != "Kd" {
            continue;
        }
        for v in values {
            let shown: String = v.chars().take(100).flat_map(char::escape_debug).collect();
            match v.parse::<f32>() {
                Err(_) => return fail(format!("expected a number, found `{shown}`")),
                Ok(x) if !x.is_finite() => {
                    return fail(format!(
                        "must be a finite number (MTL values are 32-bit floats), found {shown}"
                    ))
                }
                Ok(x) if x < 0.0 => {
                    return fail(format!(
                        "colour channels must not be negative, found {shown}"
                    ))
                }
                Ok(_) => {}
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The census one byte at a time, as it was written first: a token starts at a
    /// byte after a blank, the line's first token is its head.
    fn census_by_bytes(text: &[u8], max: u64) -> (u64, u64, u64, Option<String>) {
        let mut c = Census {
            max_triangles: max,
            ..Census::default()
        };
        for &b in text {
            match b {
                b'\n' => {
                    c.tokens = 0;
                    c.in_token = false;
                    c.head_len = 0;
                }
                b' ' | b'\t' | b'\r' => c.in_token = false,
                _ => {
                    if !c.in_token {
                        c.in_token = true;
                        c.tokens += 1;
                        c.token_starts();
                        // The limits after every token, as the census first did.
                        c.check();
                    }
                    if c.tokens == 1 {
                        if let Some(slot) = c.head.get_mut(c.head_len) {
                            *slot = b;
                        }
                        c.head_len += 1;
                    }
                }
            }
        }
        (c.triangles, c.vertices, c.groups, c.over)
    }

    proptest::proptest! {
        /// The census of text fed in pieces of any sizes is the byte-by-byte census:
        /// the same counts, and its check after them the verdict of a check after
        /// every token.
        #[test]
        fn the_census_in_pieces_is_the_census_by_bytes(
            lines in proptest::collection::vec(
                (proptest::sample::select(vec!["f", "l", "v", "vt", "vn", "o", "g", "usemtl",
                    "#", "fo", "usemtlx", ""]),
                 proptest::collection::vec(proptest::sample::select(vec![
                    "1", "22", " ", "\t", "\r", "  ", "a/b"]), 0..12)),
                0..30),
            cuts in proptest::collection::vec(1usize..40, 1..20),
            max in 0u64..30,
        ) {
            let text: String = lines
                .iter()
                .map(|(h, w)| format!("{h}{}\n", w.concat()))
                .collect();
            let bytes = text.as_bytes();
            let mut c = Census { max_triangles: max, ..Census::default() };
            let mut at = 0;
            for k in cuts.iter().cycle() {
                if at >= bytes.len() {
                    break;
                }
                let end = (at + k).min(bytes.len());
                c.feed(&bytes[at..end]);
                at = end;
            }
            c.check();
            proptest::prop_assert_eq!(
                (c.triangles, c.vertices, c.groups, c.over),
                census_by_bytes(bytes, max)
            );
        }
    }

    /// A file over the budget is refused at the line that passes it, whatever the
    /// blocks the reader hands over: the triangles of line 14, or the vertex lines of
    /// line 8, with its message.
    #[test]
    fn the_budget_names_the_line_that_passes_it() {
        let mut text = String::new();
        for i in 0..10 {
            text += &format!("v {i} 0 0\n");
        }
        for _ in 0..10 {
            text += "f 1 2 3 4\n";
        }
        for cap in [1, 5, 64, 1 << 20] {
            let read = |max| {
                let r = std::io::BufReader::with_capacity(cap, text.as_bytes());
                read_obj_within(r, None, max).unwrap_err()
            };
            // Budget 7: line 11 has triangles 1–2, … line 14 triangles 7–8.
            let e = read(7);
            assert_eq!(e.line, Some(14), "cap {cap}: {e:?}");
            assert!(e.message.starts_with("more than 7 triangles"), "{e:?}");
            // Budget 2: at most 6 vertex lines; the 7th is line 7, and the triangles
            // of line 11 come after it.
            let e = read(2);
            assert_eq!(e.line, Some(7), "cap {cap}: {e:?}");
            assert!(e.message.starts_with("more than 6 vertex lines"), "{e:?}");
        }
    }

    const OBJ: &str = "# two materials, a quad with normals and uvs, and a bare triangle
mtllib colours.mtl
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 2
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
o first
usemtl red
f 1/1/1 2/2/1 3/3/1 4/4/1
o second
usemtl blue
f 1 2 5
o third
usemtl red
f 2 3 5
";

    const MTL: &str = "newmtl red
Kd 0.8 0.1 0.1
newmtl blue
Kd 0.1 0.2 0.9
";

    #[test]
    fn groups_per_material_with_colours() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.obj"), OBJ).unwrap();
        std::fs::write(dir.path().join("colours.mtl"), MTL).unwrap();
        let s = load_obj(&dir.path().join("m.obj")).unwrap();
        assert_eq!(s.mtl_error, None);
        assert_eq!(s.groups.len(), 2);
        let red = s
            .groups
            .iter()
            .find(|g| g.material.as_deref() == Some("red"))
            .unwrap();
        let blue = s
            .groups
            .iter()
            .find(|g| g.material.as_deref() == Some("blue"))
            .unwrap();
        // f32 values widened: compare with the f32 roundings of the file's decimals.
        assert_eq!(red.diffuse, Some([0.8f32, 0.1, 0.1].map(f64::from)));
        assert_eq!(blue.diffuse, Some([0.1f32, 0.2, 0.9].map(f64::from)));
        // The quad (2 triangles) and the third object's triangle merge into red.
        assert_eq!(red.mesh.triangle_count(), 3);
        assert_eq!(blue.mesh.triangle_count(), 1);
        // Normals and uvs of the quad do not survive merging with the bare triangle.
        assert!(red.mesh.normals().is_none());
        assert_eq!(blue.mesh.bounds().unwrap().max.z, 2.0);
    }

    #[test]
    fn normals_and_uvs_kept_when_all_faces_have_them() {
        let src =
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\n";
        let s = read_obj(src.as_bytes(), None).unwrap();
        assert_eq!(s.groups.len(), 1);
        let m = &s.groups[0].mesh;
        assert_eq!(m.normals().unwrap()[0], [0.0, 0.0, 1.0]);
        assert_eq!(m.uvs().unwrap()[2], [1.0, 1.0]);
        assert_eq!(s.groups[0].material, None);
    }

    #[test]
    fn degenerate_faces_are_counted() {
        let src = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\nf 1 2 4\n";
        let s = read_obj(src.as_bytes(), None).unwrap();
        assert_eq!(s.report.degenerate, 2);
        assert_eq!(s.groups[0].mesh.triangle_count(), 1);
    }

    #[test]
    fn missing_mtl_is_reported_not_fatal() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("m.obj"), OBJ).unwrap();
        let s = load_obj(&dir.path().join("m.obj")).unwrap();
        assert!(s.mtl_error.is_some());
        assert!(s.groups.iter().all(|g| g.diffuse.is_none()));
    }

    #[test]
    fn bad_mtl_values_are_errors_naming_file_line_and_keyword() {
        let cases = [
            ("Kd nan 1 1", "mat.mtl:3: Kd: must be a finite number"),
            ("Kd 0.5 -1 1", "mat.mtl:3: Kd: colour channels must not be negative, found -1"),
            ("Kd 1 1 1e400", "mat.mtl:3: Kd: must be a finite number (MTL values are 32-bit floats), found 1e400"),
            ("Kd 1 1 1e39", "found 1e39"),
            ("Kd 1 1 inf", "found inf"),
            ("Kd 1 zz 1", "mat.mtl:3: Kd: expected a number, found `zz`"),
            ("Kd 1 1", "mat.mtl:3: Kd: expected 3 numbers r g b, found 2"),
            // tobj would panic on these (parse_float3 unwraps a short array).
            ("Ks 1", "mat.mtl:3: Ks: expected 3 numbers r g b, found 1"),
            ("  Ka", "mat.mtl:3: Ka: expected 3 numbers r g b, found 0"),
        ];
        let obj = "mtllib mat.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nusemtl a\nf 1 2 3\n";
        for (line, want) in cases {
            let dir = tempfile::tempdir().unwrap();
            std::fs::write(dir.path().join("m.obj"), obj).unwrap();
            let mtl = format!("# colours\nnewmtl a\n{line}\n");
            std::fs::write(dir.path().join("mat.mtl"), mtl).unwrap();
            let r = std::panic::catch_unwind(|| load_obj(&dir.path().join("m.obj")));
            let e = r
                .unwrap_or_else(|_| panic!("{line:?} panicked"))
                .expect_err(line);
            assert!(e.to_string().contains(want), "{line:?}: {e}");
            assert_eq!(e.line, None, "the OBJ's line is not at fault");
        }
    }

    #[test]
    fn a_library_named_many_times_is_read_once() {
        // 20 000 `mtllib` lines naming one library: its materials once, with their
        // colours (read 20 000 times they were a billion materials).
        let dir = tempfile::tempdir().unwrap();
        let mtl: String = (0..2000)
            .map(|i| format!("newmtl m{i}\nKd 0.{i} 0.5 0.5\n"))
            .collect();
        std::fs::write(dir.path().join("m.mtl"), mtl).unwrap();
        let obj = format!(
            "{}v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl m7\nf 1 2 3\n",
            "mtllib m.mtl\n".repeat(20_000)
        );
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let s = load_obj(&dir.path().join("m.obj")).unwrap();
        assert_eq!(s.mtl_files, [dir.path().join("m.mtl")]);
        assert_eq!(s.groups.len(), 1);
        assert_eq!(s.groups[0].material.as_deref(), Some("m7"));
        assert_eq!(s.groups[0].diffuse, Some([f64::from(0.7f32), 0.5, 0.5]));
    }

    #[test]
    fn the_libraries_of_one_obj_are_capped_together() {
        // Three distinct libraries of 6 MiB each (sparse comment files): each under the
        // cap, together over it.
        let dir = tempfile::tempdir().unwrap();
        let mut obj = String::new();
        for i in 0..3 {
            let name = format!("l{i}.mtl");
            let mut text = format!("newmtl a{i}\nKd 1 1 1\n#");
            text.push_str(&" ".repeat(6 << 20));
            std::fs::write(dir.path().join(&name), text).unwrap();
            obj.push_str(&format!("mtllib {name}\n"));
        }
        obj.push_str("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
        std::fs::write(dir.path().join("m.obj"), obj).unwrap();
        let e = load_obj(&dir.path().join("m.obj")).unwrap_err();
        assert!(
            e.to_string().contains(
                "l2.mtl: the MTL libraries of one OBJ file are larger than 16 MiB together"
            ),
            "{e}"
        );
    }

    #[test]
    fn good_mtl_values_and_ignored_keywords_pass() {
        let text = "newmtl a\nKd 0 1e30 3.4e38\nKs nan nan nan\nNs 1e400\nKd 1 2 3 extra\n";
        assert_eq!(check_mtl(text), Ok(()));
    }

    #[test]
    fn malformed_inputs_are_errors_with_lines_not_panics() {
        let bad = [
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n",
            "v 0 0 0\nv 1 zz 0\n",
            "v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n",
            "v 0 0 0\nf 1 2 -9\n",
            "vn 0 0\n",
        ];
        for (i, b) in bad.iter().enumerate() {
            let r = std::panic::catch_unwind(|| read_obj(b.as_bytes(), None));
            let r = r.unwrap_or_else(|_| panic!("input {i} panicked"));
            assert!(r.is_err(), "input {i} was accepted: {r:?}");
        }
        let e = read_obj(bad[1].as_bytes(), None).unwrap_err();
        assert_eq!(e.line, Some(2), "{e}");
        assert!(load_obj(Path::new("/nonexistent/x.obj")).is_err());
    }
}
