//! Pieces every command shares: the model argument, the solver choice, number grids, JSON.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use rotorcrack::analysis::grid::Grid;
use rotorcrack::analysis::modal::Solver;
use rotorcrack::model::file::ModelFile;
use rotorcrack::{Error, Result};

pub use rotorcrack::units::RAD_S_PER_RPM;

#[derive(Args)]
pub struct ModelArg {
    /// Model file (.toml or .json), or a ROSS saved rotor. Without it, the embedded paper rotor
    /// is used.
    model: Option<PathBuf>,
}

/// The outputs of a command besides its table on standard output: the same four flags on
/// every command that writes all four (what each holds is in the command's `--help`).
#[derive(Args)]
pub struct OutputArgs {
    /// Write the results as CSV to this file (`-`: standard output).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Draw the command's figure to this .png or .svg file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Write the command's interactive page to this .html file; it opens offline in any
    /// browser.
    #[arg(long)]
    pub html: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum SolverArg {
    Krylov,
    Dense,
}

impl From<SolverArg> for Solver {
    fn from(s: SolverArg) -> Self {
        match s {
            SolverArg::Krylov => Solver::Krylov,
            SolverArg::Dense => Solver::Dense,
        }
    }
}

pub fn print_json(doc: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(doc).expect("JSON of plain values")
    );
}

pub fn load(arg: &ModelArg) -> Result<(ModelFile, String)> {
    load_model_path(arg.model.clone())
}

/// The model at `path`, or the embedded one without a path, with its label.
pub fn load_model_path(path: Option<PathBuf>) -> Result<(ModelFile, String)> {
    match &path {
        Some(p) => Ok((ModelFile::from_path(p)?, p.display().to_string())),
        None => Ok((
            ModelFile::default_model(),
            rotorcrack::model::load::DEFAULT_MODEL_LABEL.into(),
        )),
    }
}

/// Whether `path` is `-`, the conventional name of standard output.
pub fn is_stdout(path: &std::path::Path) -> bool {
    path.as_os_str() == "-"
}

/// Write `text` to `path` (`-`: standard output); the error names the file.
pub fn write_text(path: &std::path::Path, text: &str) -> Result<()> {
    if is_stdout(path) {
        use std::io::Write;
        return std::io::stdout()
            .lock()
            .write_all(text.as_bytes())
            .map_err(|e| Error::Io {
                path: "standard output".into(),
                source: e,
            });
    }
    std::fs::write(path, text).map_err(|e| Error::Io {
        path: path.display().to_string(),
        source: e,
    })
}

/// A model's label for titles: its file name, or the paper rotor's description.
pub fn short_label(label: &str) -> String {
    std::path::Path::new(label)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .filter(|_| !label.starts_with("embedded"))
        .unwrap_or_else(|| "paper rotor (k = 5, ΔT = 0 K)".into())
}

/// `--html`: one command's interactive page, the rotor drawn first, then the command's own
/// sections.
pub fn write_html(
    path: &std::path::Path,
    command: &str,
    label: &str,
    rotor: &rotorcrack::model::rotor::Rotor,
    sections: Vec<rotorcrack::report::Section>,
) -> Result<()> {
    let mut page = rotorcrack::report::Report::new(
        &format!("rotorcrack {command}: {}", short_label(label)),
        &format!("model: {label}"),
    );
    page.push(rotorcrack::report::rotor_drawing::section(
        rotor,
        &short_label(label),
    )?);
    for s in sections {
        page.push(s);
    }
    page.write(path)
}

pub fn check_speed_rpm(field: &str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(Error::invalid(
            field,
            v,
            "speed must be finite and >= 0 rpm",
        ))
    }
}

pub fn parse_grid(text: &str) -> Result<Vec<f64>> {
    parse_range("--speeds-rpm", text, 0.0)
}

/// The values of the grid `text` (START:STOP:COUNT, or one value) of the argument `flag`; START ≥ `min`.
pub fn parse_range(flag: &str, text: &str, min: f64) -> Result<Vec<f64>> {
    Ok(Grid::parse(flag, text, min)?.points())
}

/// Median, minimum and maximum time of one call of `f` [s]: each sample runs `f` as often as
/// fits in about 2 ms, so that short jobs are not dominated by timer resolution.
pub fn time_it(repeat: usize, mut f: impl FnMut() -> Result<()>) -> Result<(f64, f64, f64)> {
    let start = Instant::now();
    f()?; // warm-up, and a first estimate of the cost
    let once = start.elapsed().as_secs_f64();
    let batch = ((2e-3 / once.max(1e-9)) as usize).clamp(1, 10_000);
    let mut t = Vec::with_capacity(repeat);
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        for _ in 0..batch {
            f()?;
        }
        t.push(start.elapsed().as_secs_f64() / batch as f64);
    }
    t.sort_by(f64::total_cmp);
    Ok((t[t.len() / 2], t[0], t[t.len() - 1]))
}

/// Median, minimum and maximum time of `job`, and the median over samples of the speed-up
/// `scale` × t(`baseline`) / t(`job`), the two timed in turn `repeat` times (after a warm-up of
/// each), so that the speed-up compares runs made under the same load of the machine.
pub fn time_against(
    repeat: usize,
    mut job: impl FnMut() -> Result<()>,
    mut baseline: impl FnMut() -> Result<()>,
    scale: f64,
) -> Result<(f64, f64, f64, f64)> {
    let timed = |f: &mut dyn FnMut() -> Result<()>| -> Result<f64> {
        let start = Instant::now();
        f()?;
        Ok(start.elapsed().as_secs_f64())
    };
    timed(&mut job)?;
    timed(&mut baseline)?;
    let (mut t, mut ratio) = (Vec::with_capacity(repeat), Vec::with_capacity(repeat));
    for _ in 0..repeat.max(1) {
        let b = timed(&mut baseline)?;
        let j = timed(&mut job)?;
        t.push(j);
        ratio.push(scale * b / j.max(1e-12));
    }
    t.sort_by(f64::total_cmp);
    ratio.sort_by(f64::total_cmp);
    Ok((t[t.len() / 2], t[0], t[t.len() - 1], ratio[ratio.len() / 2]))
}
