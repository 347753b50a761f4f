//! Project tasks (the cargo-xtask convention; `cargo xtask` is an alias in `.cargo/config.toml`).
//!
//! * `cargo xtask fmu`: build the FMU's shared library and package `target/fmu/RotorCrack.fmu`
//!   (FMI 2.0: modelDescription.xml from the variable table, `binaries/linux64/RotorCrack.so`,
//!   `resources/paper_rotor.toml`, `documentation/index.html`) and
//!   `target/fmu/RotorCrack-fmi3.fmu` (FMI 3.0: its modelDescription.xml from the same table, the
//!   same library under `binaries/x86_64-linux/`, which exports both APIs). The libraries for
//!   Windows x86-64 (`win64`, `x86_64-windows`) and ARM64 Linux (`aarch64-linux`, FMI 3.0 only)
//!   go in beside it when their cross toolchains are installed ([`platforms`]). The files beside
//!   the libraries are written by the FMU crate's `describe` tool; this task links no project
//!   crate.
//! * `cargo xtask test`: every test: headless Chromium and the cross toolchains are installed
//!   when missing (Debian's packages: Chromium for the browser test of the HTML pages, mingw-w64,
//!   the ARM gcc, wine and qemu-user for the platform runs), `cargo test --release --workspace`
//!   (all but the Python crate, which has no Rust tests), then the FMU is packaged with every
//!   platform's binary and checked with fmpy (pinned, installed into `target/fmu-venv`) by
//!   `fmu/tests/test_fmpy.py`, the Python package (python/) is built by maturin into the same
//!   venv and checked by `python/tests`, the FMU is stepped on every platform (wine, qemu;
//!   [`platform_runs::check`]), then every command of the README's `sh` blocks is run as written
//!   (in `target/readme-run/`, see [`readme_commands`]).

mod platform_runs;
mod platforms;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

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

/// Build the FMU's shared library and write target/fmu/RotorCrack.fmu (FMI 2.0) and
/// target/fmu/RotorCrack-fmi3.fmu (FMI 3.0, the same library); returns their paths.
///
/// With `with_python`, the Python extension is built in the same cargo call: the two faces that
/// run inside other people's processes then share one feature set of the lean library (no
/// command line, no plots), which is compiled once, and `pip install ./python` finds it built.
/// Built apart, each resolves the features of the shared crates its own way (pyo3's build
/// dependencies turn on more of `syn`, numpy more of `matrixmultiply`), and the library and
/// much under it are compiled again for each.
///
/// What the archives hold besides the library (descriptions, documentation, the default
/// model) the FMU crate writes itself (its `describe` tool), so this task links none of the
/// project's crates and builds in seconds.
fn package_fmu(with_python: bool, cross: &[platforms::Built]) -> Result<(PathBuf, PathBuf)> {
    let mut build = cargo();
    build.args(["build", "--release", "--package", "rotorcrack-fmu"]);
    if with_python {
        build.args(["--package", "rotorcrack-python"]);
    }
    run(&mut build)?;
    let target = target_dir();
    let described = target.join("fmu/described");
    let _ = std::fs::remove_dir_all(&described);
    run(Command::new(target.join("release/describe")).arg(&described))?;
    let read = |name: &str| {
        let path = described.join(name);
        std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))
    };
    let id = String::from_utf8(read("model_identifier.txt")?)
        .map_err(|e| format!("model_identifier.txt: {e}"))?;
    let (host_fmi2, host_fmi3, cdylib, extension) = platforms::host()
        .ok_or("FMI names no binaries/ folder for the platform building the FMU")?;
    let host_library = target.join("release").join(cdylib);
    // (FMI 2.0 folder, FMI 3.0 folder, extension, library file) of every platform
    let mut binaries = vec![(host_fmi2, host_fmi3, extension, host_library)];
    for b in cross {
        binaries.push((
            b.platform.fmi2_folder,
            b.platform.fmi3_folder,
            b.platform.extension,
            b.library.clone(),
        ));
    }
    let model = read("resources/paper_rotor.toml")?;
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    let mut files2 = vec![(
        "modelDescription.xml".to_string(),
        read("fmi2/modelDescription.xml")?,
    )];
    let mut files3 = vec![(
        "modelDescription.xml".to_string(),
        read("fmi3/modelDescription.xml")?,
    )];
    for (fmi2, fmi3, ext, library) in &binaries {
        let bytes = std::fs::read(library).map_err(|e| format!("{}: {e}", library.display()))?;
        if let Some(folder) = fmi2 {
            files2.push((format!("binaries/{folder}/{id}.{ext}"), bytes.clone()));
        }
        files3.push((format!("binaries/{fmi3}/{id}.{ext}"), bytes));
    }
    for (files, version) in [(&mut files2, "fmi2"), (&mut files3, "fmi3")] {
        files.push(("resources/paper_rotor.toml".into(), model.clone()));
        files.push((
            "documentation/index.html".into(),
            read(&format!("{version}/documentation/index.html"))?,
        ));
    }
    let fmi2 = write_fmu(&out_dir.join(format!("{id}.fmu")), files2)?;
    let fmi3 = write_fmu(&out_dir.join(format!("{id}-fmi3.fmu")), files3)?;
    Ok((fmi2, fmi3))
}

/// Cross-build (or take from the store) the binaries of every platform whose toolchain is
/// installed; say which are left out and how to add them.
fn cross_binaries() -> Result<Vec<platforms::Built>> {
    let (ready, skipped) = platforms::available();
    for line in &skipped {
        println!("xtask: the FMU leaves out {line}");
    }
    let key = platforms::source_key()?;
    ready
        .into_iter()
        .map(|p| platforms::build(p, &key))
        .collect()
}

/// Zip `files` (name, bytes) into the FMU archive `path`.
fn write_fmu(path: &Path, files: Vec<(String, Vec<u8>)>) -> Result<PathBuf> {
    let file = std::fs::File::create(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let deflated = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    // The shared library is stored, not deflated (FMI allows both): every master unzips the FMU
    // before the first step, and inflating the 5 MB library took fmpy 20.6 ms against 4.8 ms
    // to copy it stored (medians of 15 extractions; the archive grows from 1.6 to 5.0 MB).
    // Fat LTO with one codegen unit made the library only 6 % smaller for a 4-minute build.
    let stored = deflated.compression_method(zip::CompressionMethod::Stored);
    for (name, bytes) in files {
        let options = if name.starts_with("binaries/") {
            stored
        } else {
            deflated
        };
        // names use forward slashes and no leading folder, as FMI requires
        zip.start_file(name.as_str(), options)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    println!("wrote {}", path.display());
    Ok(path.to_path_buf())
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
    run(pip_install(&py).arg("-r").arg(&requirements))?;
    std::fs::write(&marker, wanted).map_err(|e| format!("{}: {e}", marker.display()))?;
    Ok(py)
}

/// Headless Chromium for the browser test of the HTML pages: the one on the PATH, or Debian's
/// `chromium` package installed now (the CI machine runs as root; elsewhere, install it once).
fn chromium() -> Result<PathBuf> {
    let found = || {
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
            .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
            .find(|p| p.is_file())
    };
    if let Some(p) = found() {
        return Ok(p);
    }
    let install = || {
        run(Command::new("apt-get")
            .args(["install", "-y", "-q", "chromium"])
            .env("DEBIAN_FRONTEND", "noninteractive"))
    };
    // the package lists of a fresh machine may be missing or stale: refresh them once
    if install().is_err() {
        run(Command::new("apt-get").args(["update", "-q"]))?;
        install()?;
    }
    found().ok_or_else(|| {
        "the browser test needs headless Chromium (Debian: apt-get install chromium)".into()
    })
}

/// Run `step` and print how long it took (the phases of the test command, for CI's budget).
fn timed<T>(name: &str, step: impl FnOnce() -> Result<T>) -> Result<T> {
    let start = std::time::Instant::now();
    let out = step();
    println!("xtask: {name} in {:.0} s", start.elapsed().as_secs_f64());
    out
}

fn test() -> Result<()> {
    let browser = timed("browser", chromium)?;
    timed("cargo test", || {
        run(cargo()
            // the Python binding crate has no Rust tests (pytest checks it below, built by maturin
            // with its own features); leaving it out here saves compiling pyo3 and numpy twice
            .args([
                "test",
                "--release",
                "--workspace",
                "--exclude",
                "rotorcrack-python",
            ])
            .env("ROTORCRACK_CHROMIUM", &browser))
    })?;
    timed("cross toolchains", platforms::install_all)?;
    let cross = timed("cross builds", cross_binaries)?;
    let (fmu, fmu3) = timed("FMU and Python extension build", || {
        package_fmu(true, &cross)
    })?;
    let py = timed("venv", venv)?;
    let bin = target_dir().join("release/rotorcrack");
    if !bin.exists() {
        run(cargo().args(["build", "--release", "--bin", "rotorcrack"]))?;
    }
    timed("pip install ./python", || install_python_package(&py))?;
    timed("pytest", || {
        run(Command::new(&py)
            .args([
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:cacheprovider",
                "fmu/tests",
                "python/tests",
            ])
            .env("ROTORCRACK_FMU", &fmu)
            .env("ROTORCRACK_FMU3", &fmu3)
            .env("ROTORCRACK_BIN", &bin))
    })?;
    timed("platform runs", || {
        run(cargo().args([
            "build",
            "--release",
            "--package",
            "rotorcrack-fmi-master",
            "--bin",
            "fmi-run",
        ]))?;
        let master = target_dir().join("release/fmi-run");
        platform_runs::check(&fmu, &fmu3, &master, &py, &cross)
    })?;
    timed("README commands", || readme_commands(&bin))
}

/// Build the Python package (python/, maturin from the venv) and install it into the venv, as
/// `pip install ./python` does on a user's machine; cargo's cache under target/ makes a rebuild
/// of unchanged sources a matter of seconds.
fn install_python_package(py: &Path) -> Result<()> {
    let bin = py.parent().expect("the venv's bin folder");
    let path = std::env::join_paths(std::iter::once(bin.to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .map_err(|e| format!("PATH: {e}"))?;
    run(pip_install(py)
        .args([
            "--no-build-isolation",
            "--force-reinstall",
            "--no-deps",
            "./python",
        ])
        .env("PATH", path))
}

/// `python -m pip install` of the venv at `py`, quiet; the caller adds what to install.
fn pip_install(py: &Path) -> Command {
    let mut cmd = Command::new(py);
    cmd.args([
        "-m",
        "pip",
        "install",
        "--quiet",
        "--disable-pip-version-check",
    ]);
    cmd
}

/// The commands of the README's `sh` blocks, one per line (a trailing `\` continues it; a `#`
/// after a blank starts a comment).
fn readme_command_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    let mut pending = String::new();
    for line in text.lines() {
        let t = line.trim();
        if t.starts_with("```") {
            inside = t == "```sh";
            continue;
        }
        if !inside {
            continue;
        }
        let code = match t.find(" #") {
            Some(i) => &t[..i],
            None if t.starts_with('#') => "",
            None => t,
        };
        let code = code.trim();
        if let Some(head) = code.strip_suffix('\\') {
            pending.push_str(head.trim());
            pending.push(' ');
            continue;
        }
        pending.push_str(code);
        if !pending.trim().is_empty() {
            out.push(pending.trim().to_string());
        }
        pending.clear();
    }
    out
}

/// Run the README's commands as a newcomer would, from a scratch folder `target/readme-run/`
/// that links the repository's `examples`, `tests`, `docs` and `target` (so that the files they
/// name are found and the files they write land there). `cargo run --release -- …` runs the
/// binary the tests built and `cargo run --release --example X …` the built example (cargo
/// would rebuild with other features); `cargo xtask …` lines are this command and the FMU it
/// has just packaged, so they are not run again. Any failing command fails the test.
fn readme_commands(bin: &Path) -> Result<()> {
    let readme = root().join("README.md");
    let text = std::fs::read_to_string(&readme).map_err(|e| format!("README.md: {e}"))?;
    let commands = readme_command_lines(&text);
    if commands.is_empty() {
        return Err("README.md has no sh commands".into());
    }
    let dir = target_dir().join("readme-run");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for name in ["examples", "tests", "docs"] {
        std::os::unix::fs::symlink(root().join(name), dir.join(name))
            .map_err(|e| format!("link {name}: {e}"))?;
    }
    std::os::unix::fs::symlink(target_dir(), dir.join("target"))
        .map_err(|e| format!("link target: {e}"))?;
    let examples = target_dir().join("release/examples");
    let mut ran = 0;
    for command in &commands {
        if command.starts_with("cargo xtask") {
            println!("README: skipped `{command}` (this test command, or the FMU it packaged)");
            continue;
        }
        if command.starts_with("pip install ./python") {
            println!("README: skipped `{command}` (done into target/fmu-venv by this test)");
            continue;
        }
        let shell = if let Some(rest) = command.strip_prefix("cargo run --release -- ") {
            format!("{} {rest}", bin.display())
        } else if let Some(rest) = command.strip_prefix("cargo run --release --example ") {
            format!("{}/{rest}", examples.display())
        } else if let Some(rest) = command.strip_prefix("python ") {
            // the Python where `pip install ./python` put the package: the test venv
            format!(
                "{} {rest}",
                target_dir().join("fmu-venv/bin/python").display()
            )
        } else if command.starts_with("cargo ") {
            return Err(format!(
                "README command `{command}`: a cargo command this test does not know how to run"
            ));
        } else {
            command.clone()
        };
        let start = std::time::Instant::now();
        let out = Command::new("sh")
            .arg("-c")
            .arg(&shell)
            .current_dir(&dir)
            .output()
            .map_err(|e| format!("cannot run `{command}`: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "README command `{command}` failed ({}):\n{}",
                out.status,
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        println!(
            "README: ok in {:.2} s: `{command}`",
            start.elapsed().as_secs_f64()
        );
        ran += 1;
    }
    println!("README: {ran} commands ran as written in {}", dir.display());
    Ok(())
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "fmu" => {
            let host_only = std::env::args().nth(2).as_deref() == Some("--host-only");
            let cross = if host_only {
                Ok(Vec::new())
            } else {
                timed("cross builds", cross_binaries)
            };
            cross.and_then(|c| package_fmu(false, &c)).map(|_| ())
        }
        "test" => test(),
        "readme" => readme_commands(&target_dir().join("release/rotorcrack")),
        _ => Err("usage: cargo xtask fmu [--host-only] | test | readme\n  fmu     package target/fmu/RotorCrack.fmu (and -fmi3.fmu) with the binaries of every platform whose cross toolchain is installed (--host-only: this platform's alone)\n  test    run every test (Rust, the FMU through fmpy and libcosim, the README's commands)\n  readme  run the README's commands (after `test` has built the binaries)".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::readme_command_lines;

    #[test]
    fn commands_are_read_from_sh_blocks_with_continuations_and_comments() {
        let text = "intro\n```sh\ncargo run --release -- modal   # table\n# a comment\n\
                    cargo run --release -- identify a.toml \\\n    --measured b.json  # note\n```\n\
                    ```toml\nnot = \"a command\"\n```\n";
        assert_eq!(
            readme_command_lines(text),
            vec![
                "cargo run --release -- modal".to_string(),
                "cargo run --release -- identify a.toml --measured b.json".to_string(),
            ]
        );
    }
}
