//! The replay memory in a checkpoint (`replay.bin`): the frame ring, the
//! prioritized replay (its transitions, sum tree and largest priority) and
//! the learner's newest frame, so that a resumed run replays exactly what an
//! uninterrupted one would. Little-endian, behind a magic and a version;
//! a file that is truncated, of another version, or made with another
//! replay capacity or observation is an error naming it.

use crate::{Error, Result};
use std::io::Write;
use std::path::Path;

const MAGIC: &[u8; 8] = b"GQREPLAY";
const VERSION: u32 = 1;

/// Appends little-endian values to a byte buffer.
#[derive(Default)]
pub(crate) struct Writer {
    pub(crate) bytes: Vec<u8>,
}

impl Writer {
    pub(crate) fn new() -> Self {
        let mut w = Writer::default();
        w.bytes.extend_from_slice(MAGIC);
        w.bytes.extend_from_slice(&VERSION.to_le_bytes());
        w
    }

    pub(crate) fn u64(&mut self, x: u64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub(crate) fn f64(&mut self, x: f64) {
        self.bytes.extend_from_slice(&x.to_le_bytes());
    }

    pub(crate) fn raw(&mut self, x: &[u8]) {
        self.bytes.extend_from_slice(x);
    }

    pub(crate) fn f32s(&mut self, xs: &[f32]) {
        self.bytes.reserve(4 * xs.len());
        for x in xs {
            self.bytes.extend_from_slice(&x.to_le_bytes());
        }
    }

    pub(crate) fn f64s(&mut self, xs: &[f64]) {
        self.bytes.reserve(8 * xs.len());
        for x in xs {
            self.bytes.extend_from_slice(&x.to_le_bytes());
        }
    }

    pub(crate) fn u64s(&mut self, xs: &[u64]) {
        self.bytes.reserve(8 * xs.len());
        for x in xs {
            self.bytes.extend_from_slice(&x.to_le_bytes());
        }
    }

    /// Writes the buffer to `path` (inside a checkpoint folder that is
    /// itself swapped in whole).
    pub(crate) fn save(&self, path: &Path) -> Result<()> {
        let mut f = std::fs::File::create(path).map_err(|e| Error::io(path, e))?;
        f.write_all(&self.bytes).map_err(|e| Error::io(path, e))?;
        f.sync_all().map_err(|e| Error::io(path, e))
    }
}

/// Reads what a [`Writer`] wrote, with errors naming the file.
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
    path: &'a Path,
}

impl<'a> Reader<'a> {
    pub(crate) fn new(bytes: &'a [u8], path: &'a Path) -> Result<Self> {
        let mut r = Reader { bytes, at: 0, path };
        if r.take(8)? != MAGIC {
            return Err(r.error("not a gundamq replay memory"));
        }
        let version = u32::from_le_bytes(r.take(4)?.try_into().expect("4 bytes"));
        if version != VERSION {
            return Err(r.error(format!("replay memory version {version}, this build reads {VERSION}")));
        }
        Ok(r)
    }

    pub(crate) fn error(&self, reason: impl std::fmt::Display) -> Error {
        Error::model_file(self.path, reason.to_string())
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8]> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let Some(end) = end else {
            return Err(self.error(format!("truncated at byte {} (wanted {n} more)", self.at)));
        };
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    pub(crate) fn u64(&mut self) -> Result<u64> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }

    /// A count that must equal `expected` (a size of this run's config).
    pub(crate) fn size(&mut self, what: &str, expected: usize) -> Result<()> {
        let got = self.u64()?;
        if got != expected as u64 {
            return Err(self.error(format!(
                "{what} is {got} in the file but {expected} in this run: resume with the replay capacity and \
                 observation it was made with"
            )));
        }
        Ok(())
    }

    /// A count of at most `max`.
    pub(crate) fn count(&mut self, what: &str, max: usize) -> Result<usize> {
        let got = self.u64()?;
        if got > max as u64 {
            return Err(self.error(format!("{what} {got} exceeds {max}")));
        }
        Ok(got as usize)
    }

    pub(crate) fn f64(&mut self) -> Result<f64> {
        Ok(f64::from_le_bytes(self.take(8)?.try_into().expect("8 bytes")))
    }

    pub(crate) fn raw_into(&mut self, out: &mut [u8]) -> Result<()> {
        out.copy_from_slice(self.take(out.len())?);
        Ok(())
    }

    pub(crate) fn f32s_into(&mut self, out: &mut [f32]) -> Result<()> {
        let src = self.take(4 * out.len())?;
        for (o, c) in out.iter_mut().zip(src.chunks_exact(4)) {
            *o = f32::from_le_bytes(c.try_into().expect("4 bytes"));
        }
        Ok(())
    }

    pub(crate) fn f64s_into(&mut self, out: &mut [f64]) -> Result<()> {
        let src = self.take(8 * out.len())?;
        for (o, c) in out.iter_mut().zip(src.chunks_exact(8)) {
            *o = f64::from_le_bytes(c.try_into().expect("8 bytes"));
        }
        Ok(())
    }

    pub(crate) fn u64s_into(&mut self, out: &mut [u64]) -> Result<()> {
        let src = self.take(8 * out.len())?;
        for (o, c) in out.iter_mut().zip(src.chunks_exact(8)) {
            *o = u64::from_le_bytes(c.try_into().expect("8 bytes"));
        }
        Ok(())
    }

    /// The file must end here.
    pub(crate) fn finish(&self) -> Result<()> {
        if self.at != self.bytes.len() {
            return Err(self.error(format!("{} bytes left over", self.bytes.len() - self.at)));
        }
        Ok(())
    }
}
