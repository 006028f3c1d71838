//! Where and how command output goes, in one place: the `--format`,
//! `--output`, `--svg` and `--png` options ([`OutputArgs`]), a command's result as
//! table, CSV or JSON ([`Render`]), and the sink — stdout (a closed pipe
//! ends quietly; `-` names it explicitly) or a file written atomically (see
//! [`gearscope::atomic_write`]: a unique temporary file, fsync, rename; an
//! existing character device is written in place, other non-regular paths
//! are refused).
//!
//! Conventions: CSV is written through the `csv` crate (RFC 4180 quoting
//! where a field needs it, `\n` line ends), numbers as Rust prints them
//! (`{}`: the shortest text that reads back as the same `f64`), a missing
//! value as an empty field; JSON is pretty-printed with a final newline.
//! The result is buffered: the figure is written first, then the output,
//! so a failing `--svg` or `--png` leaves stdout empty.

use std::io::{self, Write};
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde::Serialize;

use super::CliError;

/// Output format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// Human-readable summary.
    Table,
    /// Comma-separated values (the main series).
    Csv,
    /// Everything, as JSON.
    Json,
}

/// The output options of the commands that write a result.
#[derive(Debug, Clone, Args)]
pub struct OutputArgs {
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
    /// Write the output to FILE instead of stdout.
    #[arg(long, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Also write a figure as SVG.
    #[arg(long, value_name = "FILE")]
    pub svg: Option<PathBuf>,
    /// Also write the figure as PNG (the SVG rendered at 2 px per unit, with the system's fonts).
    #[arg(long, value_name = "FILE")]
    pub png: Option<PathBuf>,
}

/// A command's result in the three formats.
pub trait Render {
    /// The table (human-readable).
    fn table(&self, out: &mut dyn Write) -> io::Result<()>;
    /// The CSV rows (with their header row).
    fn csv(&self, out: &mut Csv<'_>) -> Result<(), CliError>;
    /// The JSON document.
    fn json(&self, out: &mut dyn Write) -> Result<(), CliError>;
}

impl OutputArgs {
    /// Refuse outputs that cannot be written, before any computation
    /// (see [`super::check_output`], [`super::check_distinct`]).
    pub fn check(&self, inputs: &[PathBuf]) -> Result<(), CliError> {
        super::check_output(self.output.as_deref(), "--output")?;
        super::check_output(self.svg.as_deref(), "--svg")?;
        super::check_output(self.png.as_deref(), "--png")?;
        if self.png.is_some() && !gearscope::png::AVAILABLE {
            return Err(CliError::Input(format!(
                "--png: {}",
                gearscope::png::PngError::NotBuilt
            )));
        }
        let outs = [
            ("--output", self.output.as_deref()),
            ("--svg", self.svg.as_deref()),
            ("--png", self.png.as_deref()),
        ];
        super::check_distinct(&outs, inputs)
    }

    /// Write `result` in the chosen format to stdout or `--output`, and the
    /// figure `svg()` to `--svg` and as PNG to `--png` when asked for.
    pub fn emit(&self, result: &dyn Render, svg: impl Fn() -> String) -> Result<(), CliError> {
        self.write(result, Some(&svg))
    }

    /// [`OutputArgs::emit`] for a command that draws no figure (`--svg` and
    /// `--png` are accepted and ignored, as `--svg` always was).
    pub fn emit_without_figure(&self, result: &dyn Render) -> Result<(), CliError> {
        self.write(result, None)
    }

    fn write(&self, result: &dyn Render, svg: Option<&dyn Fn() -> String>) -> Result<(), CliError> {
        let mut out = Sink::new(self.output.as_deref());
        match self.format {
            Format::Table => result.table(&mut out)?,
            Format::Csv => {
                let mut csv = Csv::new(&mut out);
                result.csv(&mut csv)?;
                csv.finish()?;
            }
            Format::Json => result.json(&mut out)?,
        }
        if let Some(svg) = svg.filter(|_| self.svg.is_some() || self.png.is_some()) {
            let text = svg();
            if let Some(path) = &self.png {
                let png = gearscope::png::svg_to_png(&text)
                    .map_err(|e| CliError::Failure(format!("--png: {e}")))?;
                write_atomic(path, &png)?;
            }
            if let Some(path) = &self.svg {
                write_atomic(path, text.as_bytes())?;
            }
        }
        out.finish()
    }
}

/// `value` as pretty JSON with a final newline.
pub fn json(out: &mut dyn Write, value: &impl Serialize) -> Result<(), CliError> {
    serde_json::to_writer_pretty(&mut *out, value).map_err(CliError::failure)?;
    writeln!(out)?;
    Ok(())
}

/// CSV rows written through the `csv` crate.
pub struct Csv<'a> {
    writer: csv::Writer<&'a mut dyn Write>,
}

impl<'a> Csv<'a> {
    /// Rows to `out`.
    pub fn new(out: &'a mut dyn Write) -> Self {
        Csv {
            writer: csv::WriterBuilder::new()
                .terminator(csv::Terminator::Any(b'\n'))
                .flexible(false)
                .from_writer(out),
        }
    }

    /// One row of fields.
    pub fn row<I, F>(&mut self, fields: I) -> Result<(), CliError>
    where
        I: IntoIterator<Item = F>,
        F: AsRef<[u8]>,
    {
        self.writer.write_record(fields).map_err(csv_error)
    }

    /// Flush the rows out.
    pub fn finish(mut self) -> Result<(), CliError> {
        self.writer.flush().map_err(CliError::Io)
    }
}

/// A number as a CSV field (`{}`: it reads back exactly).
pub fn field(v: f64) -> String {
    v.to_string()
}

/// An optional value as a CSV field: empty when missing.
pub fn opt_field<T: ToString>(v: Option<T>) -> String {
    v.map_or(String::new(), |v| v.to_string())
}

fn csv_error(e: csv::Error) -> CliError {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => CliError::Io(e),
        other => CliError::Failure(format!("CSV: {other:?}")),
    }
}

/// A CSV table as read: the header row, then each record with its 1-based
/// line number.
pub struct CsvTable {
    /// The header's fields.
    pub head: Vec<String>,
    /// The records: (line, fields).
    pub rows: Vec<(u64, Vec<String>)>,
}

/// A CSV table read through the `csv` crate (fields trimmed, blank lines
/// skipped).
pub fn read_csv(text: &str) -> Result<CsvTable, String> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(text.as_bytes());
    let head = reader
        .headers()
        .map_err(|e| e.to_string())?
        .iter()
        .map(str::to_string)
        .collect();
    let mut rows = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|e| e.to_string())?;
        let line = record.position().map_or(0, |p| p.line());
        rows.push((line, record.iter().map(str::to_string).collect()));
    }
    Ok(CsvTable { head, rows })
}

/// A buffered output destination.
pub struct Sink {
    buf: Vec<u8>,
    path: Option<PathBuf>,
}

impl Sink {
    /// Output to `path`, or stdout when `None` or `-`.
    pub fn new(path: Option<&Path>) -> Self {
        Sink {
            buf: Vec::with_capacity(1 << 16),
            path: path.filter(|p| !is_stdout(p)).map(Path::to_path_buf),
        }
    }

    /// Write everything out.
    pub fn finish(self) -> Result<(), CliError> {
        match &self.path {
            None => {
                let mut out = io::stdout().lock();
                out.write_all(&self.buf)?;
                out.flush()?;
                Ok(())
            }
            Some(p) => write_atomic(p, &self.buf),
        }
    }
}

impl Write for Sink {
    fn write(&mut self, data: &[u8]) -> io::Result<usize> {
        self.buf.extend_from_slice(data);
        Ok(data.len())
    }
    fn flush(&mut self) -> io::Result<()> {
        Ok(())
    }
}

/// Whether `path` names stdout: `-`, `/dev/stdout`, `/dev/fd/1` or
/// `/proc/self/fd/1`. These are written through the process's own stdout,
/// whatever it is (a terminal, a pipe, a file opened by the shell: written at
/// its offset, `>>` appends), never replaced.
pub fn is_stdout(path: &Path) -> bool {
    ["-", "/dev/stdout", "/dev/fd/1", "/proc/self/fd/1"]
        .iter()
        .any(|s| path.as_os_str() == *s)
}

/// Write `data` to `path` atomically, or to stdout for `-` (see the module
/// conventions).
pub fn write_atomic(path: &Path, data: &[u8]) -> Result<(), CliError> {
    if is_stdout(path) {
        let mut out = io::stdout().lock();
        out.write_all(data)?;
        out.flush()?;
        return Ok(());
    }
    gearscope::atomic_write::write_atomic(path, data).map_err(|e| match e {
        gearscope::atomic_write::WriteError::NotRegular { .. } => CliError::input(e),
        other => CliError::failure(other),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_quotes_only_what_needs_it_and_reads_back() {
        let mut buf = Vec::new();
        let mut csv = Csv::new(&mut buf);
        csv.row(["a", "b,c", "", "say \"hi\""]).unwrap();
        csv.row([field(0.1), field(1e-7), opt_field::<f64>(None), field(-2.0)])
            .unwrap();
        csv.finish().unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert_eq!(text, "a,\"b,c\",,\"say \"\"hi\"\"\"\n0.1,0.0000001,,-2\n");
        let CsvTable { head, rows } = read_csv(&text).unwrap();
        assert_eq!(head, ["a", "b,c", "", "say \"hi\""]);
        assert_eq!(
            rows,
            [(
                2,
                vec!["0.1".into(), "0.0000001".into(), String::new(), "-2".into()]
            )]
        );
    }
}
