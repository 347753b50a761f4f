//! The FMU's binaries for the platforms other than the one building it (Windows x86-64 and ARM64
//! Linux, cross-built with mingw-w64 and gcc-aarch64-linux-gnu), the toolchains they need, and
//! where they are kept; [`crate::platform_runs`] runs them.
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
    /// Debian packages of the cross toolchain (what building needs).
    pub packages: &'static [&'static str],
    /// The program that runs the platform's binaries here, and its Debian package (what the
    /// platform runs of the test command need besides).
    pub runner: (&'static str, &'static str),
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
        packages: &["gcc-mingw-w64-x86-64"],
        runner: ("wine", "wine64"),
    },
    Platform {
        triple: "aarch64-unknown-linux-gnu",
        fmi2_folder: None,
        fmi3_folder: "aarch64-linux",
        extension: "so",
        exe_suffix: "",
        cc: "aarch64-linux-gnu-gcc",
        packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
        runner: ("qemu-aarch64", "qemu-user"),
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
    let packages = if on_path(p.cc) {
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
    let host_folder = host().map(|h| h.1);
    for p in CROSS.iter().filter(|p| Some(p.fmi3_folder) != host_folder) {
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
        if !on_path(p.runner.0) {
            packages.push(p.runner.1);
        }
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
