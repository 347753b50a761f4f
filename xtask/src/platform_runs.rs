//! The runs that check every binary of the FMUs where it runs: the project's FMI master and a
//! plain C master under wine on the Windows DLL, the ARM binary under qemu-aarch64, the native
//! x86-64 binary (and the CLI and the Python module) under `qemu-x86_64 -cpu Nehalem`, a CPU
//! without AVX. Each run steps one scenario and must equal the native run to 1e-9 of each
//! output's peak.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platforms::{Built, cache_dir};
use crate::{Result, root, run};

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
        let column = |t: &Table| t.rows.iter().map(|r| r[j]).collect::<Vec<_>>();
        let relative = relative_difference(&column(native), &column(other));
        if !within_tolerance(relative) {
            return Err(format!(
                "{what}: {name} differs from the native run by {relative:e} of its peak \
                 (allowed {RELATIVE_TOLERANCE:e})"
            ));
        }
        worst = worst.max(relative);
    }
    Ok(worst)
}

/// max |a − b| over max |a|: the largest difference as a fraction of the native values' peak
/// (0 when both are all zero, ∞ when only the native ones are; NaN when a value is NaN).
fn relative_difference(native: &[f64], other: &[f64]) -> f64 {
    let peak = native.iter().map(|v| v.abs()).fold(0.0, f64::max);
    // a NaN anywhere must stay NaN (f64::max would drop it and pass the run)
    let diff = native
        .iter()
        .zip(other)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, |m: f64, d| if d.is_nan() || d > m { d } else { m });
    match (peak > 0.0, diff == 0.0) {
        (true, _) => diff / peak,
        (false, true) => 0.0,
        (false, false) => f64::INFINITY,
    }
}

/// Whether a relative difference passes (NaN does not).
fn within_tolerance(relative: f64) -> bool {
    relative <= RELATIVE_TOLERANCE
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
    let relative = relative_difference(&a, &b);
    if !within_tolerance(relative) {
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
                    // the oldest 64-bit ARM core model (ARMv8.0, as in a Raspberry Pi 3): the
                    // binary must not need later extensions
                    Command::new("qemu-aarch64")
                        .args(["-cpu", "cortex-a53", "-L"])
                        .arg(sysroot)
                        .arg(&b.master)
                        .arg(fmu2)
                        .args([STOP_S, STEP_S, "--library"])
                        .arg(&library)
                        .args(&scenario),
                    "ARM64 Linux (qemu-aarch64)",
                )?;
                report.push(compare(
                    "ARM64 Linux on a Cortex-A53 (ARMv8.0), the project's master (qemu-aarch64)",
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn differences_are_fractions_of_the_native_peak_and_nan_fails() {
        assert_eq!(relative_difference(&[2.0, -4.0], &[2.0, -4.0]), 0.0);
        assert!((relative_difference(&[2.0, -4.0], &[2.0, -4.4]) - 0.1).abs() < 1e-12);
        assert_eq!(relative_difference(&[0.0, 0.0], &[0.0, 0.0]), 0.0);
        assert_eq!(relative_difference(&[0.0], &[1e-300]), f64::INFINITY);
        assert!(!within_tolerance(relative_difference(&[1.0], &[f64::NAN])));
        assert!(within_tolerance(1e-10) && !within_tolerance(2e-9));
        assert_eq!(numbers("x: [1.5, -2e-3] 7"), vec![1.5, -2e-3, 7.0]);
    }
}
