//! The recorded outputs and the CSV file.

use crate::cosim::Io;
use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::Path;

/// One row per communication point (time, then every instance's outputs), kept in memory
/// and written at the end so that the loop does no I/O.
pub struct Recorder {
    header: Vec<String>,
    keep: bool,
    rows: Vec<f64>,
}

impl Recorder {
    /// Room for `n_rows` rows of `header.len()` values; `keep = false` records nothing.
    pub fn new(header: Vec<String>, keep: bool, n_rows: usize) -> Recorder {
        let width = header.len();
        Recorder {
            header,
            keep,
            rows: Vec::with_capacity(if keep { width * n_rows } else { 0 }),
        }
    }

    /// Append the row of time `t`: Reals, Integers, Booleans (0/1) of every instance.
    pub fn record(&mut self, t: f64, ios: &[Io]) {
        if !self.keep {
            return;
        }
        let row = &mut self.rows;
        row.push(t);
        for io in ios {
            row.extend_from_slice(&io.real);
            row.extend(io.int.iter().map(|&v| v as f64));
            row.extend(io.bool_.iter().map(|&v| if v != 0 { 1.0 } else { 0.0 }));
        }
    }

    /// Write the CSV: integral values as integers, others in shortest round-trip form.
    pub fn write_csv(&self, out: &Path) -> Result<(), String> {
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| format!("{}: {e}", parent.display()))?;
        }
        let f = File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
        let mut w = BufWriter::new(f);
        let io_err = |e: std::io::Error| format!("{}: {e}", out.display());
        writeln!(w, "{}", self.header.join(",")).map_err(io_err)?;
        let mut line = String::new();
        for row in self.rows.chunks(self.header.len()) {
            line.clear();
            for (j, v) in row.iter().enumerate() {
                if j > 0 {
                    line.push(',');
                }
                if v.fract() == 0.0 && v.abs() < 1e15 {
                    let _ = write!(line, "{}", *v as i64);
                } else {
                    let _ = write!(line, "{v:?}");
                }
            }
            line.push('\n');
            w.write_all(line.as_bytes()).map_err(io_err)?;
        }
        w.flush().map_err(io_err)
    }
}
