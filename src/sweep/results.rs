//! A sweep's results file: one JSON line per finished run, read back to
//! resume (`read_existing`), walked line by line without loading it whole, and
//! the shards that split a sweep across machines.

use super::ResultLine;
use crate::{Error, Result};
use std::collections::HashSet;
use std::io::BufRead;
use std::path::Path;

/// `K/N`: run only the runs whose index mod N is K.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    pub k: u64,
    pub n: u64,
}

impl std::str::FromStr for Shard {
    type Err = String;
    fn from_str(s: &str) -> std::result::Result<Shard, String> {
        let err = || format!("`{s}`: a shard is K/N with 0 <= K < N, e.g. 0/4");
        let (k, n) = s.split_once('/').ok_or_else(err)?;
        let (k, n) = (
            k.trim().parse::<u64>().map_err(|_| err())?,
            n.trim().parse::<u64>().map_err(|_| err())?,
        );
        if n == 0 || k >= n {
            return Err(err());
        }
        Ok(Shard { k, n })
    }
}

/// What a results file already holds.
#[derive(Debug, Default)]
pub struct Existing {
    /// The run ids, as the numbers their 16 hex digits spell.
    pub run_ids: HashSet<u64>,
    /// Byte length of the complete lines; anything after is a torn last line.
    pub valid_len: u64,
    /// Whether the file ends in a torn (unterminated) line.
    pub torn: bool,
}

/// Read the run ids of `path` (missing file: none). A complete line that is
/// not a result line is an error naming the file and line; an unterminated
/// last line (a write cut short) is reported as torn.
pub fn read_existing(path: &Path) -> Result<Existing> {
    let mut run_ids = HashSet::new();
    let (valid_len, torn) = match for_each_line(path, |_, line| {
        // Ours are 16 hex digits; another id matches no run of ours.
        if let Ok(id) = u64::from_str_radix(&line.run_id, 16) {
            run_ids.insert(id);
        }
        Ok(())
    }) {
        Err(Error::Read { source, .. }) if source.kind() == std::io::ErrorKind::NotFound => {
            (0, false)
        }
        r => r?,
    };
    Ok(Existing {
        run_ids,
        valid_len,
        torn,
    })
}

/// How every result line starts (its first field is the run id).
pub(super) const LINE_START: &str = "{\"run_id\":\"";

/// Call `f` with the 1-based number and content of every complete line of
/// results file `path`; returns the byte length of the complete lines and
/// whether an unterminated (torn) last line follows them.
pub fn for_each_line(
    path: &Path,
    mut f: impl FnMut(usize, ResultLine) -> Result<()>,
) -> Result<(u64, bool)> {
    let read_err = |source| Error::Read {
        path: path.to_path_buf(),
        source,
    };
    let file = std::fs::File::open(path).map_err(read_err)?;
    let mut reader = std::io::BufReader::new(file);
    let mut line = Vec::new();
    let (mut number, mut valid_len) = (0, 0);
    loop {
        line.clear();
        // A line is bounded as a file is: a results file of NUL bytes or
        // one endless line is an error, not memory without end.
        let cap = crate::input::Kind::ResultLine.cap();
        let n = std::io::Read::take(&mut reader, cap + 1)
            .read_until(b'\n', &mut line)
            .map_err(read_err)?;
        if n == 0 {
            return Ok((valid_len, false));
        }
        if n as u64 > cap && line.last() != Some(&b'\n') {
            return Err(Error::Json {
                path: path.to_path_buf(),
                line: number + 1,
                column: 1,
                message: format!(
                    "not a sweep result line: {}",
                    crate::input::Kind::ResultLine.too_large()
                ),
            });
        }
        if line.last() != Some(&b'\n') {
            // A run cut short leaves the start of a line of ours; anything
            // else (100 NUL bytes, another file) is not ours to cut.
            let start = LINE_START.as_bytes();
            let ours = (line.starts_with(start) || start.starts_with(&line))
                && !line.iter().any(|&b| b < b' ');
            if !ours {
                return Err(Error::Json {
                    path: path.to_path_buf(),
                    line: number + 1,
                    column: 1,
                    message: format!(
                        "not a sweep result line: an unterminated last line that does not start with {LINE_START}"
                    ),
                });
            }
            return Ok((valid_len, true));
        }
        number += 1;
        f(number, parse_line(path, number, &line)?)?;
        valid_len += n as u64;
    }
}

/// Parse line `number` (1-based) of results file `path`.
pub fn parse_line(path: &Path, number: usize, line: &[u8]) -> Result<ResultLine> {
    serde_json::from_slice(line).map_err(|e| match Error::json(path, &e) {
        Error::Json {
            path,
            column,
            message,
            ..
        } => Error::Json {
            path,
            line: number,
            column,
            message: format!("not a sweep result line: {message}"),
        },
        e => e,
    })
}
