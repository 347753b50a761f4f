//! Project tasks (the cargo-xtask convention; `cargo xtask` is an alias in `.cargo/config.toml`).
//!
//! * `cargo xtask fmu`: build the FMU's shared library and package `target/fmu/RotorCrack.fmu`
//!   (modelDescription.xml from the variable table, `binaries/linux64/RotorCrack.so`,
//!   `resources/paper_rotor.toml`, `documentation/index.html`).
//! * `cargo xtask test`: every test: `cargo test --release --workspace`, then the FMU is
//!   packaged and checked with fmpy (pinned, installed into `target/fmu-venv`) by
//!   `fmu/tests/test_fmpy.py`.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use rotorcrack_fmu::variables::{
    self, Causality, DEFAULT_EXPERIMENT, MODEL_IDENTIFIER, VARIABLES, model_description,
};

type Result<T> = std::result::Result<T, String>;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives in the workspace")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("target"))
}

fn run(cmd: &mut Command) -> Result<()> {
    let shown = format!("{cmd:?}");
    let status = cmd
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot run {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed ({status})"))
    }
}

fn cargo() -> Command {
    Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()))
}

fn documentation() -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let causality = match v.causality {
            Causality::Parameter => "parameter (fixed)",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.vr,
            v.unit.unwrap_or(""),
            v.description
                .replace('&', "&amp;")
                .replace('<', "&lt;")
        ));
    }
    let (t0, t1, h) = DEFAULT_EXPERIMENT;
    format!(
        r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{MODEL_IDENTIFIER}</title></head><body>
<h1>{MODEL_IDENTIFIER}: cracked functionally graded rotor (FMI 2.0 co-simulation)</h1>
<p>Equation of motion on the free DOFs of a Timoshenko finite-element rotor (4 DOFs per node,
v, w along Y, Z; rotations β, Γ about Y, Z; spin Ω about +X):
M q'' + (C + C<sub>s</sub> + Ω G) q' + (K(φ) + Ω' K<sub>st</sub>) q = F<sub>unbalance</sub> + F<sub>gravity</sub> + F<sub>ext</sub>,
φ = ∫Ω dt. Every crack's orientation is θ<sub>0</sub> + φ; its stiffness follows the breathing
law (partial opening under gravity by default). Newmark average acceleration with a fixed
internal step no longer than <code>max_internal_step_s</code>, dividing each communication step.
SI units throughout.</p>
<p>Inputs are held over a communication step; a first derivative of <code>speed_rad_s</code>
set with fmi2SetRealInputDerivatives turns the step into a speed ramp (with the Ω' terms of the
gyroscopic and unbalance forces). GUID {}; default experiment {t0}–{t1} s, step {h} s.</p>
<table border="1" cellpadding="3"><tr><th>name</th><th>vr</th><th>causality</th><th>unit</th><th>description</th></tr>
{rows}</table></body></html>
"#,
        variables::guid()
    )
}

/// Build the shared library and write target/fmu/RotorCrack.fmu; returns its path.
fn package_fmu() -> Result<PathBuf> {
    run(cargo().args(["build", "--release", "--package", "rotorcrack-fmu"]))?;
    let target = target_dir();
    let so = target.join("release/librotorcrack_fmu.so");
    let binary = std::fs::read(&so).map_err(|e| format!("{}: {e}", so.display()))?;
    let model_toml = root().join("examples/models/paper_rotor.toml");
    let model = std::fs::read(&model_toml).map_err(|e| format!("{}: {e}", model_toml.display()))?;
    let files: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            model_description().into_bytes(),
        ),
        (format!("binaries/linux64/{MODEL_IDENTIFIER}.so"), binary),
        ("resources/paper_rotor.toml".into(), model),
        (
            "documentation/index.html".into(),
            documentation().into_bytes(),
        ),
    ];
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let path = out_dir.join(format!("{MODEL_IDENTIFIER}.fmu"));
    let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in files {
        // names use forward slashes and no leading folder, as FMI requires
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    println!("wrote {}", path.display());
    Ok(path)
}

fn python() -> Result<PathBuf> {
    for candidate in ["python3", "python"] {
        if Command::new(candidate)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
        {
            return Ok(candidate.into());
        }
    }
    Err(
        "the FMU tests need Python 3 with the venv module (fmpy is installed from PyPI into \
         target/fmu-venv): install it, e.g. `apt-get install python3 python3-venv`"
            .into(),
    )
}

/// A virtual environment under target/ with the pinned packages of fmu/tests/requirements.txt.
fn venv() -> Result<PathBuf> {
    let dir = target_dir().join("fmu-venv");
    let py = dir.join("bin/python");
    let requirements = root().join("fmu/tests/requirements.txt");
    let wanted = std::fs::read_to_string(&requirements)
        .map_err(|e| format!("{}: {e}", requirements.display()))?;
    let marker = dir.join("installed-requirements.txt");
    if std::fs::read_to_string(&marker).ok().as_deref() == Some(wanted.as_str()) && py.exists() {
        return Ok(py);
    }
    run(Command::new(python()?).arg("-m").arg("venv").arg(&dir)).map_err(|e| {
        format!(
            "{e}: creating the virtual environment {} needs Python's venv module \
             (Debian: apt-get install python3-venv)",
            dir.display()
        )
    })?;
    run(Command::new(&py)
        .args([
            "-m",
            "pip",
            "install",
            "--quiet",
            "--disable-pip-version-check",
            "-r",
        ])
        .arg(&requirements))?;
    std::fs::write(&marker, wanted).map_err(|e| format!("{}: {e}", marker.display()))?;
    Ok(py)
}

fn test() -> Result<()> {
    run(cargo().args(["test", "--release", "--workspace"]))?;
    let fmu = package_fmu()?;
    let py = venv()?;
    let bin = target_dir().join("release/rotorcrack");
    if !bin.exists() {
        run(cargo().args(["build", "--release", "--bin", "rotorcrack"]))?;
    }
    run(Command::new(&py)
        .args(["-m", "pytest", "-q", "-p", "no:cacheprovider", "fmu/tests"])
        .env("ROTORCRACK_FMU", &fmu)
        .env("ROTORCRACK_BIN", &bin))
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "fmu" => package_fmu().map(|_| ()),
        "test" => test(),
        _ => Err("usage: cargo xtask fmu | test\n  fmu   package target/fmu/RotorCrack.fmu\n  test  run every test (Rust and the FMU through fmpy)".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
