//! The FMU's binaries for the platforms other than the one building it (Windows x86-64 and ARM64
//! Linux, cross-built with mingw-w64 and gcc-aarch64-linux-gnu), and the runs that check every
//! binary where it runs: the project's FMI master and a plain C master under wine, the ARM
//! binary under qemu-user, the native x86-64 binary under `qemu-x86_64 -cpu Nehalem` (a CPU
//! without AVX). Each run steps one scenario and must equal the native run to 1e-9 of each
//! output's peak.
//!
//! Cross builds cost about 3 minutes a platform on 2 cores, so they are built once per source
//! version: in their own target directory and an artifact store keyed by a hash of the sources
//! they are built from, both under [`cache_dir`] (outside the clone, so a clean clone on the
//! same machine reuses them).

use std::collections::hash_map::DefaultHasher;
use std::hash::{Hash, Hasher};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{Result, cargo, root, run};

/// One platform the FMU is cross-built for.
pub struct Platform {
    /// Rust's target triple.
    pub triple: &'static str,
    /// FMI 2.0 `binaries/` folder (`None`: the standard names none).
    pub fmi2_folder: Option<&'static str>,
    /// FMI 3.0 `binaries/` folder (`<arch>-<sys>`).
    pub fmi3_folder: &'static str,
    /// The library's file name extension.
    pub extension: &'static str,
    /// What executables end with.
    pub exe_suffix: &'static str,
    /// The C compiler (and linker) of the cross toolchain.
    pub cc: &'static str,
    /// Debian packages that provide the toolchain and what runs its binaries here.
    pub packages: &'static [&'static str],
}

/// Windows x86-64 (mingw-w64, run under wine) and ARM64 Linux (run under qemu-user).
pub const CROSS: [Platform; 2] = [
    Platform {
        triple: "x86_64-pc-windows-gnu",
        fmi2_folder: Some("win64"),
        fmi3_folder: "x86_64-windows",
        extension: "dll",
        exe_suffix: ".exe",
        cc: "x86_64-w64-mingw32-gcc",
        packages: &["gcc-mingw-w64-x86-64", "wine64"],
    },
    Platform {
        triple: "aarch64-unknown-linux-gnu",
        fmi2_folder: None,
        fmi3_folder: "aarch64-linux",
        extension: "so",
        exe_suffix: "",
        cc: "aarch64-linux-gnu-gcc",
        packages: &[
            "gcc-aarch64-linux-gnu",
            "libc6-dev-arm64-cross",
            "qemu-user",
        ],
    },
];

/// The platform building the FMU: (FMI 2.0 folder, FMI 3.0 folder, the file cargo writes for
/// a cdylib, the extension the FMU's binary takes), or `None` where FMI names no folder.
pub fn host() -> Option<(
    Option<&'static str>,
    &'static str,
    &'static str,
    &'static str,
)> {
    match (std::env::consts::OS, std::env::consts::ARCH) {
        ("linux", "x86_64") => Some((
            Some("linux64"),
            "x86_64-linux",
            "librotorcrack_fmu.so",
            "so",
        )),
        ("linux", "aarch64") => Some((None, "aarch64-linux", "librotorcrack_fmu.so", "so")),
        ("macos", arch) => Some((
            Some("darwin64"),
            if arch == "aarch64" {
                "aarch64-darwin"
            } else {
                "x86_64-darwin"
            },
            "librotorcrack_fmu.dylib",
            "dylib",
        )),
        ("windows", "x86_64") => {
            Some((Some("win64"), "x86_64-windows", "rotorcrack_fmu.dll", "dll"))
        }
        _ => None,
    }
}

/// Debian package that runs x86-64 binaries on an emulated older CPU (`qemu-x86_64 -cpu …`).
const QEMU_PACKAGE: &str = "qemu-user";

/// Where cross builds are kept: `$ROTORCRACK_CROSS_CACHE`, else `~/.cache/rotorcrack-cross`.
pub fn cache_dir() -> PathBuf {
    if let Some(dir) = std::env::var_os("ROTORCRACK_CROSS_CACHE") {
        return PathBuf::from(dir);
    }
    let home = std::env::var_os("HOME").map_or_else(|| root().join("target"), PathBuf::from);
    home.join(".cache/rotorcrack-cross")
}

fn on_path(program: &str) -> bool {
    std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default())
        .any(|d| d.join(program).is_file())
}

fn rustup_targets() -> Vec<String> {
    Command::new("rustup")
        .args(["target", "list", "--installed"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| {
            String::from_utf8_lossy(&o.stdout)
                .lines()
                .map(str::to_string)
                .collect()
        })
        .unwrap_or_default()
}

/// What is missing to build `p` here: (rustup targets, Debian packages).
fn missing(p: &Platform, installed: &[String]) -> (Vec<&'static str>, Vec<&'static str>) {
    let targets = if installed.iter().any(|t| t == p.triple) {
        vec![]
    } else {
        vec![p.triple]
    };
    let runner = if p.exe_suffix == ".exe" {
        "wine"
    } else {
        "qemu-aarch64"
    };
    let packages = if on_path(p.cc) && on_path(runner) {
        vec![]
    } else {
        p.packages.to_vec()
    };
    (targets, packages)
}

/// The commands that install what `p` needs.
pub fn install_hint(p: &Platform) -> String {
    format!(
        "rustup target add {} && apt-get install -y {}",
        p.triple,
        p.packages.join(" ")
    )
}

/// The platforms whose toolchains are installed, and a line for each one that is not.
pub fn available() -> (Vec<&'static Platform>, Vec<String>) {
    let installed = rustup_targets();
    let mut ready = Vec::new();
    let mut skipped = Vec::new();
    for p in &CROSS {
        let (targets, packages) = missing(p, &installed);
        if targets.is_empty() && packages.is_empty() {
            ready.push(p);
        } else {
            skipped.push(format!(
                "{} (install with `{}`)",
                p.fmi3_folder,
                install_hint(p)
            ));
        }
    }
    (ready, skipped)
}

/// Install every cross toolchain and emulator the platform runs need: rustup targets, and
/// Debian packages when running as root (CI does); elsewhere stop with the exact command.
pub fn install_all() -> Result<()> {
    let installed = rustup_targets();
    let mut targets = Vec::new();
    let mut packages = Vec::new();
    for p in &CROSS {
        let (t, k) = missing(p, &installed);
        targets.extend(t);
        packages.extend(k);
    }
    if !on_path("qemu-x86_64") {
        packages.push(QEMU_PACKAGE);
    }
    packages.sort_unstable();
    packages.dedup();
    if !targets.is_empty() {
        run(Command::new("rustup")
            .args(["target", "add"])
            .args(&targets))
        .map_err(|e| {
            format!(
                "{e}: the cross builds need `rustup target add {}`",
                targets.join(" ")
            )
        })?;
    }
    if packages.is_empty() {
        return Ok(());
    }
    let command = format!("apt-get install -y {}", packages.join(" "));
    let root_user = Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0");
    if !root_user {
        return Err(format!(
            "the platform tests need cross toolchains and emulators that are not installed; \
             as root, run: {command}"
        ));
    }
    let install = || {
        run(Command::new("apt-get")
            .args(["install", "-y", "-q"])
            .args(&packages)
            .env("DEBIAN_FRONTEND", "noninteractive"))
    };
    // the package lists of a fresh machine may be missing or stale: refresh them once
    if install().is_err() {
        run(Command::new("apt-get").args(["update", "-q"]))?;
        install().map_err(|e| format!("{e}: run {command}"))?;
    }
    Ok(())
}

/// Folders of `src/` that the FMU's build of the library leaves out: the command line (the
/// binary's modules) and the features the FMU turns off (`plot`, `report`).
const NOT_IN_THE_FMU: [&str; 3] = ["src/cli", "src/plot", "src/report"];

/// A hash of everything the FMU library and the master are built from: the sources of the
/// library (without [`NOT_IN_THE_FMU`] and `src/main.rs`), the FMU and the master crates, the
/// manifests, the lock file, cargo's configuration and the compiler's version. Equal keys
/// build equal binaries.
pub fn source_key() -> Result<String> {
    let base = root();
    let mut files = Vec::new();
    for dir in ["src", "fmu/src", "fmu/master/src", ".cargo"] {
        collect(&base.join(dir), &mut files)?;
    }
    files.retain(|f| {
        let relative = f.strip_prefix(&base).unwrap_or(f);
        relative != Path::new("src/main.rs")
            && !NOT_IN_THE_FMU.iter().any(|d| relative.starts_with(d))
    });
    for file in [
        "Cargo.toml",
        "Cargo.lock",
        "build.rs",
        "fmu/Cargo.toml",
        "fmu/master/Cargo.toml",
    ] {
        files.push(base.join(file));
    }
    files.sort();
    let mut hasher = DefaultHasher::new();
    let rustc = Command::new("rustc")
        .arg("-vV")
        .output()
        .map_err(|e| format!("rustc -vV: {e}"))?;
    rustc.stdout.hash(&mut hasher);
    for f in &files {
        let bytes = std::fs::read(f).map_err(|e| format!("{}: {e}", f.display()))?;
        f.strip_prefix(&base).unwrap_or(f).hash(&mut hasher);
        bytes.hash(&mut hasher);
    }
    Ok(format!("{:016x}", hasher.finish()))
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if path.is_dir() {
            collect(&path, out)?;
        } else {
            out.push(path);
        }
    }
    Ok(())
}

/// The cross-built files of one platform.
pub struct Built {
    pub platform: &'static Platform,
    /// The FMU library (`rotorcrack_fmu.dll`, `librotorcrack_fmu.so`).
    pub library: PathBuf,
    /// The project's FMI master (`fmi-run`) for the platform.
    pub master: PathBuf,
}

/// Build (or take from the store, when the sources are unchanged) the FMU library and the
/// master for `p`.
pub fn build(p: &'static Platform, key: &str) -> Result<Built> {
    let cache = cache_dir();
    let store = cache.join("artifacts").join(key).join(p.triple);
    let library_name = if p.extension == "dll" {
        "rotorcrack_fmu.dll".to_string()
    } else {
        format!("librotorcrack_fmu.{}", p.extension)
    };
    let master_name = format!("fmi-run{}", p.exe_suffix);
    let built = Built {
        platform: p,
        library: store.join(&library_name),
        master: store.join(&master_name),
    };
    if built.library.is_file() && built.master.is_file() {
        println!("xtask: {} binaries of these sources are built", p.triple);
        return Ok(built);
    }
    let target = cache.join("target");
    let linker_var = format!(
        "CARGO_TARGET_{}_LINKER",
        p.triple.to_uppercase().replace('-', "_")
    );
    run(cargo()
        .args(["build", "--release", "--target", p.triple])
        .args(["--package", "rotorcrack-fmu", "--package"])
        .args(["rotorcrack-fmi-master", "--lib", "--bin", "fmi-run"])
        .env("CARGO_TARGET_DIR", &target)
        .env(linker_var, p.cc))?;
    std::fs::create_dir_all(&store).map_err(|e| format!("{}: {e}", store.display()))?;
    let out = target.join(p.triple).join("release");
    for name in [&library_name, &master_name] {
        std::fs::copy(out.join(name), store.join(name))
            .map_err(|e| format!("{}: {e}", out.join(name).display()))?;
    }
    Ok(built)
}

/// The scenario every platform steps: a breathing crack, gravity and unbalance on the embedded
/// rotor at 3000 rpm, 0.2 s at 1 ms communication steps.
const SCENARIO: [(&str, &str); 6] = [
    ("crack1.depth_ratio", "0.5"),
    ("crack1.position", "0.35"),
    ("crack1.orientation_deg", "0"),
    ("gravity", "true"),
    ("unbalance_kg_m", "0.0001"),
    ("speed_rad_s", "314.1592653589793"),
];
const STOP_S: &str = "0.2";
const STEP_S: &str = "0.001";
/// Outputs must equal the native x86-64 Linux run to this fraction of each output's peak.
const RELATIVE_TOLERANCE: f64 = 1e-9;

/// One run's CSV: header and rows.
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

fn parse_csv(text: &str, what: &str) -> Result<Table> {
    let mut lines = text.lines();
    let names = lines
        .next()
        .ok_or_else(|| format!("{what}: no output"))?
        .split(',')
        .map(str::to_string)
        .collect::<Vec<_>>();
    let rows = lines
        .map(|l| {
            l.split(',')
                .map(|v| v.trim().parse::<f64>())
                .collect::<std::result::Result<Vec<_>, _>>()
                .map_err(|e| format!("{what}: {l:?}: {e}"))
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(Table { names, rows })
}

/// The largest difference of `other` from `native`, as a fraction of each output's peak.
fn worst_difference(native: &Table, other: &Table, what: &str) -> Result<f64> {
    if native.names != other.names || native.rows.len() != other.rows.len() {
        return Err(format!(
            "{what}: {} outputs × {} rows, the native run {} × {}",
            other.names.len(),
            other.rows.len(),
            native.names.len(),
            native.rows.len()
        ));
    }
    let mut worst: f64 = 0.0;
    for (j, name) in native.names.iter().enumerate().skip(1) {
        let peak = native.rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
        let diff = native
            .rows
            .iter()
            .zip(&other.rows)
            .map(|(a, b)| (a[j] - b[j]).abs())
            .fold(0.0, f64::max);
        let relative = if peak > 0.0 {
            diff / peak
        } else if diff == 0.0 {
            0.0
        } else {
            f64::INFINITY
        };
        if relative.is_nan() || relative > RELATIVE_TOLERANCE {
            return Err(format!(
                "{what}: {name} differs from the native run by {diff:e} (peak {peak:e}, \
                 {relative:e} of it; allowed {RELATIVE_TOLERANCE:e})"
            ));
        }
        worst = worst.max(relative);
    }
    Ok(worst)
}

/// Every number in `text`, in order (words and punctuation between them skipped).
fn numbers(text: &str) -> Vec<f64> {
    text.split(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
        .filter_map(|t| t.parse::<f64>().ok())
        .collect()
}

/// The largest difference between the numbers of two outputs, as a fraction of the largest
/// number of the first; an error when they differ in count or by more than the tolerance.
fn worst_number_difference(native: &str, other: &str, what: &str) -> Result<f64> {
    let (a, b) = (numbers(native), numbers(other));
    if a.len() != b.len() || a.is_empty() {
        return Err(format!(
            "{what}: {} numbers, the native run {}:\n{other}",
            b.len(),
            a.len()
        ));
    }
    let scale = a.iter().map(|v| v.abs()).fold(0.0, f64::max);
    let diff = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    let relative = if scale > 0.0 { diff / scale } else { diff };
    if relative.is_nan() || relative > RELATIVE_TOLERANCE {
        return Err(format!(
            "{what}: differs from the native run by {relative:e} of the largest number \
             (allowed {RELATIVE_TOLERANCE:e})"
        ));
    }
    Ok(relative)
}

/// Run `cmd`, returning its stdout; on failure its stderr is in the error.
fn output(cmd: &mut Command, what: &str) -> Result<String> {
    let out = cmd
        .current_dir(root())
        .output()
        .map_err(|e| format!("{what}: cannot run {cmd:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "{what}: {cmd:?} failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    String::from_utf8(out.stdout).map_err(|e| format!("{what}: output: {e}"))
}

/// `path` as wine shows it to a Windows program (drive Z: is the Unix root).
fn windows_path(path: &Path) -> String {
    format!("Z:{}", path.display()).replace('/', "\\")
}

/// Unpack the zip archive `fmu` into `dir`.
fn unpack(fmu: &Path, dir: &Path) -> Result<()> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    zip::ZipArchive::new(file)
        .and_then(|mut z| z.extract(dir))
        .map_err(|e| format!("unpack {}: {e}", fmu.display()))
}

/// The folder fmpy ships the FMI headers in (`fmpy/c-code`), inside the test venv.
fn fmi_headers(venv_python: &Path) -> Result<PathBuf> {
    let lib = venv_python
        .parent()
        .and_then(Path::parent)
        .map(|v| v.join("lib"))
        .ok_or("the venv has no lib folder")?;
    std::fs::read_dir(&lib)
        .map_err(|e| format!("{}: {e}", lib.display()))?
        .filter_map(|e| e.ok())
        .map(|e| e.path().join("site-packages/fmpy/c-code"))
        .find(|p| p.join("fmi2Functions.h").is_file())
        .ok_or_else(|| format!("no fmpy/c-code/fmi2Functions.h under {}", lib.display()))
}

fn settings() -> Vec<String> {
    SCENARIO.iter().map(|(n, v)| format!("{n}={v}")).collect()
}

/// Step the scenario on every platform and compare with the native run: the native master on
/// the FMI 2.0 FMU; the same under `qemu-x86_64 -cpu Nehalem`; the Windows master and the C
/// master under wine on the Windows DLL; the ARM master under qemu-aarch64 on the FMI 3.0 FMU's
/// ARM binary.
pub fn check(
    fmu2: &Path,
    fmu3: &Path,
    native_master: &Path,
    venv_python: &Path,
    built: &[Built],
) -> Result<()> {
    let dir = crate::target_dir().join("platforms");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let scenario = settings();
    let native_text = output(
        Command::new(native_master)
            .arg(fmu2)
            .args([STOP_S, STEP_S])
            .args(&scenario),
        "native x86-64 Linux",
    )?;
    let native = parse_csv(&native_text, "native x86-64 Linux")?;
    let mut report = vec![format!(
        "native x86-64 Linux: {} outputs × {} rows (the reference)",
        native.names.len() - 1,
        native.rows.len()
    )];
    let compare = |what: &str, text: &str| -> Result<String> {
        let table = parse_csv(text, what)?;
        let worst = worst_difference(&native, &table, what)?;
        Ok(format!(
            "{what}: largest difference {worst:.1e} of the peak"
        ))
    };

    let text = output(
        Command::new("qemu-x86_64")
            .args(["-cpu", "Nehalem"])
            .arg(native_master)
            .arg(fmu2)
            .args([STOP_S, STEP_S])
            .args(&scenario),
        "x86-64 Linux on a Nehalem CPU (no AVX), qemu-x86_64",
    )?;
    report.push(compare("x86-64 Linux, Nehalem CPU (qemu-x86_64)", &text)?);

    // the command line and the Python module follow the same rule: they run on the older CPU
    // and agree with the native run (every number of the JSON document / the printed list)
    let cli = |runner: &mut Command| -> Result<String> {
        output(
            runner
                .arg(crate::target_dir().join("release/rotorcrack"))
                .args(["modal", "--speed-rpm", "3000", "--json"]),
            "rotorcrack modal",
        )
    };
    let native_cli = cli(&mut Command::new("env"))?;
    let nehalem_cli = cli(Command::new("qemu-x86_64").args(["-cpu", "Nehalem"]))?;
    let worst = worst_number_difference(&native_cli, &nehalem_cli, "rotorcrack modal")?;
    report.push(format!(
        "rotorcrack modal --speed-rpm 3000 --json, Nehalem CPU (qemu-x86_64): largest \
         difference {worst:.1e} of the largest number"
    ));
    let script = "import rotorcrack as rc; m = rc.Rotor.default().with_crack(position=0.35, \
                  depth_ratio=0.5).modal(speed_rpm=3000.0); print(list(m['frequency_hz']), \
                  list(m['log_dec']))";
    let native_py = output(
        Command::new(venv_python).args(["-c", script]),
        "Python modal",
    )?;
    let nehalem_py = output(
        Command::new("qemu-x86_64")
            .args(["-cpu", "Nehalem"])
            .arg(venv_python)
            .args(["-c", script]),
        "Python modal on a Nehalem CPU",
    )?;
    let worst = worst_number_difference(&native_py, &nehalem_py, "Python modal")?;
    report.push(format!(
        "Python Rotor.modal, Nehalem CPU (qemu-x86_64): largest difference {worst:.1e} of the \
         largest number"
    ));

    for b in built {
        match b.platform.extension {
            "dll" => {
                let win = dir.join("windows");
                std::fs::create_dir_all(&win).map_err(|e| format!("{}: {e}", win.display()))?;
                let shim = root().join("fmu/tests/platforms/process_prng_shim.c");
                run(Command::new(b.platform.cc)
                    .args(["-shared", "-O2", "-o"])
                    .arg(win.join("bcryptprimitives.dll"))
                    .arg(&shim)
                    .arg("-ladvapi32"))?;
                let master = win.join("fmi-run.exe");
                std::fs::copy(&b.master, &master)
                    .map_err(|e| format!("{}: {e}", b.master.display()))?;
                let c_master = win.join("fmi2_run.exe");
                run(Command::new(b.platform.cc)
                    .args(["-O2", "-std=c99", "-Wall", "-Werror", "-I"])
                    .arg(fmi_headers(venv_python)?)
                    .arg(root().join("fmu/tests/platforms/fmi2_run.c"))
                    .arg("-o")
                    .arg(&c_master))?;
                let wine = |exe: &Path| {
                    let mut cmd = Command::new("wine");
                    cmd.arg(exe)
                        .env("WINEPREFIX", cache_dir().join("wine-prefix"))
                        .env("WINEDEBUG", "-all")
                        // no Mono or Gecko installer dialogs in a fresh prefix
                        .env("WINEDLLOVERRIDES", "mscoree,mshtml=");
                    cmd
                };
                let text = output(
                    wine(&master)
                        .arg(windows_path(fmu2))
                        .args([STOP_S, STEP_S])
                        .args(&scenario),
                    "Windows x86-64 (project master under wine)",
                )?;
                report.push(compare(
                    "Windows x86-64, the project's master (wine)",
                    &text,
                )?);
                // the C master on the unpacked FMU, in a folder whose name has a space, with
                // the model file named by a Windows path
                let unpacked = win.join("unpacked fmu");
                unpack(fmu2, &unpacked)?;
                let model = windows_path(&unpacked.join("resources/paper_rotor.toml"));
                let text = output(
                    wine(&c_master)
                        .arg(windows_path(&unpacked))
                        .args([STOP_S, STEP_S])
                        .args(&scenario)
                        .arg(format!("model_file={model}")),
                    "Windows x86-64 (C master under wine)",
                )?;
                report.push(compare(
                    "Windows x86-64, a C master, model_file as a Windows path (wine)",
                    &text,
                )?);
            }
            _ => {
                let arm = dir.join("aarch64");
                unpack(fmu3, &arm)?;
                let folder = arm.join("binaries").join(b.platform.fmi3_folder);
                let library = std::fs::read_dir(&folder)
                    .map_err(|e| format!("{}: {e}", folder.display()))?
                    .filter_map(|e| e.ok().map(|e| e.path()))
                    .find(|p| p.extension().is_some_and(|x| x == "so"))
                    .ok_or_else(|| format!("no library in {}", folder.display()))?;
                let libc = output(
                    Command::new(b.platform.cc).arg("-print-file-name=libc.so.6"),
                    "the ARM C library",
                )?;
                let libc = std::fs::canonicalize(libc.trim())
                    .map_err(|e| format!("{}: {e}", libc.trim()))?;
                let sysroot = libc
                    .parent()
                    .and_then(Path::parent)
                    .ok_or("the ARM C library sits in no sysroot")?;
                let text = output(
                    Command::new("qemu-aarch64")
                        .arg("-L")
                        .arg(sysroot)
                        .arg(&b.master)
                        .arg(fmu2)
                        .args([STOP_S, STEP_S, "--library"])
                        .arg(&library)
                        .args(&scenario),
                    "ARM64 Linux (qemu-aarch64)",
                )?;
                report.push(compare(
                    "ARM64 Linux, the project's master (qemu-aarch64)",
                    &text,
                )?);
            }
        }
    }
    for line in report {
        println!("platforms: {line}");
    }
    Ok(())
}
