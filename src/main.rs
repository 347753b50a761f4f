//! `rotorcrack` command-line interface. Every command runs on the embedded default model (the
//! paper's §4.4 rotor) unless a model file is given.

use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use serde_json::json;

use rotorcrack::campbell::{CampbellOptions, campbell};
use rotorcrack::modal::{Solver, analyse, frequency_parameter};
use rotorcrack::model::ModelFile;
use rotorcrack::plot;
use rotorcrack::rotor::Rotor;
use rotorcrack::section::{GradationLaw, SectionProperties, ShaftMaterial};
use rotorcrack::{Error, Result};

const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

#[derive(Parser)]
#[command(
    name = "rotorcrack",
    version,
    about = "Cracked functionally graded rotor-bearing systems: modal and Campbell analysis"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Natural whirl frequencies, log decrements and whirl directions at one spin speed.
    Modal(ModalArgs),
    /// Campbell diagram over a speed range: tracked modes, critical speeds, stability threshold.
    Campbell(CampbellArgs),
    /// Graded material: E, ν, ρ through the radius and the effective section properties (paper Fig. 2).
    Material(MaterialArgs),
    /// Nondimensional local flexibility coefficients of a crack in the paper's SS/ZrO2 shaft
    /// (paper §4.2, Fig. 3), one point or a sweep.
    Lfc(LfcArgs),
    /// Time the eigen-solvers on the model and print the figures.
    Bench(BenchArgs),
}

#[derive(Args)]
struct ModelArg {
    /// Model file (.toml or .json). Without it, the embedded paper rotor is used.
    model: Option<PathBuf>,
}

#[derive(Args)]
struct ModalArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Spin speed [rpm].
    #[arg(long, default_value_t = 0.0)]
    speed_rpm: f64,
    /// Number of modes to report.
    #[arg(long, default_value_t = 8)]
    modes: usize,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Eigen-solver: krylov (banded shift-invert, default) or dense (reference).
    #[arg(long, value_enum, default_value_t = SolverArg::Krylov)]
    solver: SolverArg,
    /// With --json: add each mode's complex shape per node (v, w [m], β, Γ [rad] as [re, im],
    /// normalised so that the largest translation is 1).
    #[arg(long)]
    shapes: bool,
}

#[derive(Args)]
struct CampbellArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Speed grid START:STOP:COUNT [rpm].
    #[arg(long, default_value = "0:30000:61")]
    speeds_rpm: String,
    /// Number of modes to track.
    #[arg(long, default_value_t = 8)]
    modes: usize,
    /// Excitation orders for critical speeds, comma separated (1 = synchronous 1X).
    #[arg(long, default_value = "1", value_delimiter = ',')]
    orders: Vec<f64>,
    /// Write the diagram as CSV to this file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Draw the diagram to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Eigen-solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Krylov)]
    solver: SolverArg,
}

#[derive(Args)]
struct MaterialArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Gradient indices for the profile plot/JSON, comma separated.
    #[arg(long, default_value = "0.5,1,3,5", value_delimiter = ',')]
    gradient_indices: Vec<f64>,
    /// Temperature rises above 300 K for the profile plot/JSON [K], comma separated.
    #[arg(long, default_value = "0,300,600", value_delimiter = ',')]
    temperature_rises_k: Vec<f64>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Draw E(r) and ν(r) profiles to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

#[derive(Args)]
struct LfcArgs {
    /// Crack depth α/R in [0, 1].
    #[arg(long, default_value_t = 0.8)]
    depth_ratio: f64,
    /// Gradient index k of the power law (ceramic core).
    #[arg(long, default_value_t = 5.0)]
    gradient_index: f64,
    /// Uniform temperature rise above 300 K [K].
    #[arg(long, default_value_t = 0.0)]
    temperature_rise_k: f64,
    /// The paper's θ [deg]: 180 = fully open, 0 = closed by the static load.
    #[arg(long, default_value_t = 180.0)]
    orientation_deg: f64,
    /// Plane stress (paper) or plane strain.
    #[arg(long, value_enum, default_value_t = PlaneArg::Stress)]
    plane: PlaneArg,
    /// Sweep the depth START:STOP:COUNT for each of --gradient-indices (paper Fig. 3a).
    #[arg(long)]
    sweep_depth: Option<String>,
    /// Sweep θ START:STOP:COUNT [deg] for each of --temperature-rises-k (paper Fig. 3b).
    #[arg(long)]
    sweep_orientation_deg: Option<String>,
    /// Gradient indices of a depth sweep.
    #[arg(long, default_value = "0.5,1,3,5", value_delimiter = ',')]
    gradient_indices: Vec<f64>,
    /// Temperature rises of an orientation sweep [K].
    #[arg(long, default_value = "0,300,600", value_delimiter = ',')]
    temperature_rises_k: Vec<f64>,
    /// Write a sweep as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Draw a sweep (C̄11 and C̄44) to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum PlaneArg {
    Stress,
    Strain,
}

#[derive(Args)]
struct BenchArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Repetitions of each timed job.
    #[arg(long, default_value_t = 30)]
    repeat: usize,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum SolverArg {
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

fn main() -> ExitCode {
    // Output piped into a program that stops reading (`| head`) is not an error of ours: leave
    // quietly instead of reporting println!'s broken-pipe panic.
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .map(String::as_str)
            .unwrap_or("");
        if text.contains("Broken pipe") {
            std::process::exit(0);
        }
        default_hook(info);
    }));
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Modal(a) => run_modal(a),
        Command::Campbell(a) => run_campbell(a),
        Command::Material(a) => run_material(a),
        Command::Lfc(a) => run_lfc(a),
        Command::Bench(a) => run_bench(a),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn print_json(doc: &serde_json::Value) {
    println!(
        "{}",
        serde_json::to_string_pretty(doc).expect("JSON of plain values")
    );
}

fn load(arg: &ModelArg) -> Result<(ModelFile, String)> {
    match &arg.model {
        Some(p) => Ok((ModelFile::from_path(p)?, p.display().to_string())),
        None => Ok((
            ModelFile::default_model(),
            "embedded default (paper §4.4 rotor, k = 5, ΔT = 0 K)".into(),
        )),
    }
}

fn check_speed_rpm(field: &str, v: f64) -> Result<()> {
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

fn run_modal(a: ModalArgs) -> Result<()> {
    check_speed_rpm("--speed-rpm", a.speed_rpm)?;
    let (file, label) = load(&a.model)?;
    let rotor = file.build()?;
    let res = analyse(
        &rotor,
        a.speed_rpm * RAD_S_PER_RPM,
        a.modes,
        a.solver.into(),
    )?;
    let params: Vec<f64> = res
        .modes
        .iter()
        .map(|m| frequency_parameter(&rotor, m.frequency_rad_s))
        .collect::<Result<_>>()?;
    if a.json {
        let modes: Vec<_> = res
            .modes
            .iter()
            .zip(&params)
            .enumerate()
            .map(|(i, (m, p))| {
                let shape: Option<Vec<serde_json::Value>> = a.shapes.then(|| {
                    rotor
                        .nodes_m
                        .iter()
                        .zip(m.shape.chunks_exact(4))
                        .map(|(x, d)| json!({"x_m": x, "v": [d[0].re, d[0].im], "w": [d[1].re, d[1].im], "beta": [d[2].re, d[2].im], "gamma": [d[3].re, d[3].im]}))
                        .collect()
                });
                json!({
                    "index": i + 1,
                    "shape": shape,
                    "frequency_hz": m.frequency_hz,
                    "frequency_rad_s": m.frequency_rad_s,
                    "log_dec": m.log_dec,
                    "damping_ratio": m.damping_ratio,
                    "whirl": m.whirl,
                    "whirl_index": m.whirl_index,
                    "plane": m.plane,
                    "polarisation_deg": m.polarisation_deg,
                    "frequency_parameter": p,
                })
            })
            .collect();
        let doc = json!({
            "model": label,
            "speed_rpm": a.speed_rpm,
            "dof": rotor.dof_count(),
            "nodes": rotor.node_count(),
            "modes": modes,
            "rigid_body_modes": res.rigid_body_modes,
            "warnings": res.warnings,
        });
        print_json(&doc);
        return Ok(());
    }
    println!("model: {label}");
    println!(
        "spin speed: {} rpm ({:.3} rad/s); {} nodes, {} free DOFs",
        a.speed_rpm,
        a.speed_rpm * RAD_S_PER_RPM,
        rotor.node_count(),
        rotor.dof_count()
    );
    println!(
        "{:>4} {:>12} {:>13} {:>12} {:>10} {:>9} {:>10}",
        "mode", "freq [Hz]", "freq [rad/s]", "log dec", "whirl", "index", "ϖ [-]"
    );
    for (i, (m, p)) in res.modes.iter().zip(&params).enumerate() {
        let plane = match (m.plane, m.polarisation_deg) {
            (Some(rotorcrack::modal::Plane::V), _) => "V".to_string(),
            (Some(rotorcrack::modal::Plane::H), _) => "H".to_string(),
            (Some(_), Some(deg)) => format!("{deg:.1}°"),
            _ => "-".to_string(),
        };
        println!(
            "{:>4} {:>12.4} {:>13.4} {:>12.4e} {:>10} {:>9.4} {:>9} {:>10.4}",
            i + 1,
            m.frequency_hz,
            m.frequency_rad_s,
            m.log_dec,
            format!("{:?}", m.whirl).to_lowercase(),
            m.whirl_index,
            plane,
            p
        );
    }
    for w in &res.warnings {
        println!("warning: {w}");
    }
    Ok(())
}

fn parse_grid(text: &str) -> Result<Vec<f64>> {
    parse_range("--speeds-rpm", text, 0.0)
}

fn parse_range(flag: &str, text: &str, min: f64) -> Result<Vec<f64>> {
    let bad = |why: &str| Error::invalid(flag, text, why.to_string());
    let parts: Vec<&str> = text.split(':').collect();
    if parts.len() != 3 {
        return Err(bad("expected START:STOP:COUNT, e.g. 0:30000:61"));
    }
    let start: f64 = parts[0]
        .trim()
        .parse()
        .map_err(|_| bad("START is not a number"))?;
    let stop: f64 = parts[1]
        .trim()
        .parse()
        .map_err(|_| bad("STOP is not a number"))?;
    let count: usize = parts[2]
        .trim()
        .parse()
        .map_err(|_| bad("COUNT is not a whole number"))?;
    if count < 2 {
        return Err(bad("COUNT must be at least 2"));
    }
    if !(start.is_finite() && stop.is_finite() && start >= min && stop > start) {
        return Err(bad(&format!("need {min} <= START < STOP")));
    }
    Ok((0..count)
        .map(|i| start + (stop - start) * i as f64 / (count - 1) as f64)
        .collect())
}

fn whirl_name(w: rotorcrack::modal::Whirl) -> String {
    format!("{w:?}").to_lowercase()
}

fn run_campbell(a: CampbellArgs) -> Result<()> {
    let speeds_rpm = parse_grid(&a.speeds_rpm)?;
    if a.orders.iter().any(|o| !(o.is_finite() && *o > 0.0)) {
        return Err(Error::invalid(
            "--orders",
            format!("{:?}", a.orders),
            "orders must be positive",
        ));
    }
    let (file, label) = load(&a.model)?;
    let rotor = file.build()?;
    let speeds: Vec<f64> = speeds_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect();
    let opts = CampbellOptions {
        modes: a.modes,
        orders: a.orders.clone(),
        solver: a.solver.into(),
    };
    let res = campbell(&rotor, &speeds, &opts)?;
    let to_rpm = |v: f64| v / RAD_S_PER_RPM;
    if let Some(path) = &a.csv {
        write_campbell_csv(path, &speeds_rpm, &res)?;
    }
    if let Some(path) = &a.plot {
        plot::campbell(
            &res,
            &a.orders,
            &format!("Campbell diagram: {}", short_label(&label)),
            path,
        )?;
    }
    if a.json {
        let modes: Vec<_> = res
            .modes
            .iter()
            .enumerate()
            .map(|(i, m)| {
                json!({
                    "index": i + 1,
                    "frequency_hz": m.frequency_rad_s.iter().map(|w| w / (2.0 * std::f64::consts::PI)).collect::<Vec<_>>(),
                    "log_dec": m.log_dec,
                    "whirl": m.whirl,
                    "plane": m.plane,
                    "tracking_mac": m.tracking_mac,
                })
            })
            .collect();
        let crossings: Vec<_> = res
            .crossings
            .iter()
            .map(|c| json!({"speed_rpm": to_rpm(c.speed_rad_s), "mode": c.mode + 1, "order": c.order, "whirl": c.whirl}))
            .collect();
        let doc = json!({
            "model": label,
            "speeds_rpm": speeds_rpm,
            "modes": modes,
            "critical_speeds_rpm": res.critical_speeds_rad_s().into_iter().map(to_rpm).collect::<Vec<_>>(),
            "crossings": crossings,
            "stability_threshold_rpm": res.stability_threshold_rad_s.map(to_rpm),
            "unstable_at_start": res.unstable_at_start,
            "warnings": res.warnings,
        });
        print_json(&doc);
        return Ok(());
    }
    println!("model: {label}");
    println!(
        "{} speeds from {} to {} rpm, {} tracked modes",
        speeds.len(),
        speeds_rpm[0],
        speeds_rpm[speeds_rpm.len() - 1],
        res.modes.len()
    );
    print!("{:>10}", "rpm");
    for i in 0..res.modes.len() {
        print!(" {:>13}", format!("mode {} [Hz]", i + 1));
    }
    println!();
    for (k, s) in speeds_rpm.iter().enumerate() {
        print!("{s:>10.1}");
        for m in &res.modes {
            let tag = match m.whirl[k] {
                rotorcrack::modal::Whirl::Forward => "F",
                rotorcrack::modal::Whirl::Backward => "B",
                rotorcrack::modal::Whirl::None => " ",
            };
            print!(
                " {:>12.3}{tag}",
                m.frequency_rad_s[k] / (2.0 * std::f64::consts::PI)
            );
        }
        println!();
    }
    println!("(F forward, B backward whirl)");
    if res.crossings.is_empty() {
        println!(
            "no crossing with the excitation orders {:?} in the range",
            a.orders
        );
    }
    for c in &res.crossings {
        println!(
            "crossing: mode {} ({}) with {}X at {:.2} rpm",
            c.mode + 1,
            whirl_name(c.whirl),
            c.order,
            to_rpm(c.speed_rad_s)
        );
    }
    match res.stability_threshold_rad_s {
        Some(s) if res.unstable_at_start => {
            println!("stability: already unstable at {:.2} rpm", to_rpm(s))
        }
        Some(s) => println!("stability threshold: {:.2} rpm", to_rpm(s)),
        None => println!("stability: no negative log decrement in the range"),
    }
    for w in &res.warnings {
        println!("warning: {w}");
    }
    Ok(())
}

fn short_label(label: &str) -> String {
    Path::new(label)
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .filter(|_| !label.starts_with("embedded"))
        .unwrap_or_else(|| "paper rotor (k = 5, ΔT = 0 K)".into())
}

fn write_campbell_csv(
    path: &Path,
    speeds_rpm: &[f64],
    res: &rotorcrack::campbell::Campbell,
) -> Result<()> {
    let mut out = String::from("speed_rpm");
    for i in 0..res.modes.len() {
        out.push_str(&format!(",mode{0}_hz,mode{0}_log_dec,mode{0}_whirl", i + 1));
    }
    out.push('\n');
    for (k, s) in speeds_rpm.iter().enumerate() {
        out.push_str(&format!("{s}"));
        for m in &res.modes {
            out.push_str(&format!(
                ",{},{},{}",
                m.frequency_rad_s[k] / (2.0 * std::f64::consts::PI),
                m.log_dec[k],
                whirl_name(m.whirl[k])
            ));
        }
        out.push('\n');
    }
    std::fs::write(path, out).map_err(|e| Error::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })
}

fn run_material(a: MaterialArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    let def = file.definition()?;
    let section = SectionProperties::new(&def.material, 0.5 * def.diameter_m, def.shear)?;
    let radii: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
    // profiles for the requested (k, ΔT) pairs, on the model's constituents and law
    let mut profiles = Vec::new();
    if let ShaftMaterial::Graded(g) = &def.material {
        for &k in &a.gradient_indices {
            if g.law == GradationLaw::Exponential && k != a.gradient_indices[0] {
                continue;
            }
            for &dt in &a.temperature_rises_k {
                let mut gm = (**g).clone();
                gm.gradient_index = k;
                gm.temperature_k = rotorcrack::material::REFERENCE_TEMPERATURE_K + dt;
                gm.validate()?;
                let pts: Vec<_> = radii.iter().map(|&s| gm.local(s)).collect();
                profiles.push((k, dt, pts));
            }
        }
    } else {
        let p = def.material.local(0.0);
        profiles.push((f64::NAN, 0.0, vec![p; radii.len()]));
    }
    if let Some(path) = &a.plot {
        let label_of = |k: f64, dt: f64| {
            if k.is_nan() {
                "homogeneous".to_string()
            } else {
                format!("k = {k}, ΔT = {dt} K")
            }
        };
        let e: Vec<plot::Profile> = profiles
            .iter()
            .map(|(k, dt, p)| plot::Profile {
                label: label_of(*k, *dt),
                points: radii
                    .iter()
                    .zip(p)
                    .map(|(r, q)| (*r, q.youngs_modulus_pa / 1e9))
                    .collect(),
            })
            .collect();
        let nu: Vec<plot::Profile> = profiles
            .iter()
            .map(|(k, dt, p)| plot::Profile {
                label: label_of(*k, *dt),
                points: radii
                    .iter()
                    .zip(p)
                    .map(|(r, q)| (*r, q.poisson_ratio))
                    .collect(),
            })
            .collect();
        plot::profiles(e, nu, path)?;
    }
    if a.json {
        let profs: Vec<_> = profiles
            .iter()
            .map(|(k, dt, p)| {
                json!({
                    "gradient_index": if k.is_nan() { None } else { Some(*k) },
                    "temperature_rise_k": dt,
                    "r_over_radius": radii,
                    "youngs_modulus_pa": p.iter().map(|q| q.youngs_modulus_pa).collect::<Vec<_>>(),
                    "poisson_ratio": p.iter().map(|q| q.poisson_ratio).collect::<Vec<_>>(),
                    "density_kg_m3": p.iter().map(|q| q.density_kg_m3).collect::<Vec<_>>(),
                })
            })
            .collect();
        let doc = json!({"model": label, "section": section, "kappa_ga_n": section.kappa_ga_n(), "profiles": profs});
        print_json(&doc);
        return Ok(());
    }
    println!("model: {label}");
    println!("effective section (radius {} m):", section.radius_m);
    println!("  EA   = {:.6e} N", section.ea_n);
    println!("  EI   = {:.6e} N m²", section.ei_n_m2);
    println!(
        "  κGA  = {:.6e} N (κ = {:.5}, mean ν = {:.5})",
        section.kappa_ga_n(),
        section.shear_coefficient,
        section.mean_poisson_ratio
    );
    println!("  ρA   = {:.6} kg/m", section.mass_per_length_kg_m);
    println!(
        "  ρI_d = {:.6e} kg m",
        section.diametral_inertia_per_length_kg_m
    );
    println!("model material through the radius:");
    println!(
        "{:>8} {:>12} {:>10} {:>12}",
        "r/R", "E [GPa]", "ν [-]", "ρ [kg/m³]"
    );
    for s in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let p = def.material.local(s);
        println!(
            "{s:>8.2} {:>12.3} {:>10.4} {:>12.1}",
            p.youngs_modulus_pa / 1e9,
            p.poisson_ratio,
            p.density_kg_m3
        );
    }
    Ok(())
}

/// Median and minimum time of one call of `f` [s]: each sample runs `f` as often as fits in
/// about 2 ms, so that short jobs are not dominated by timer resolution.
fn time_it(repeat: usize, mut f: impl FnMut() -> Result<()>) -> Result<(f64, f64)> {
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
    Ok((t[t.len() / 2], t[0]))
}

fn run_bench(a: BenchArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    let rotor: Rotor = file.build()?;
    println!(
        "model: {label}; {} free DOFs; {} repetitions; times are median [min]",
        rotor.dof_count(),
        a.repeat
    );
    let speed = 3000.0 * RAD_S_PER_RPM;
    let report = |name: &str, target: &str, (med, min): (f64, f64)| {
        println!(
            "{name:<52} {:>10.1} µs [{:>9.1}]  target {target}",
            med * 1e6,
            min * 1e6
        )
    };
    // (name, target, rotor, speed [rad/s], solver) of the modal jobs, run after the crack jobs
    let mut modal_jobs: Vec<(&str, &str, Rotor, f64, Solver)> = Vec::new();
    {
        use rotorcrack::crack::flexibility::{FlexibilityOptions, Opening, crack_compliance};
        let m = rotorcrack::paper::graded_material(5.0, 0.0);
        let o = FlexibilityOptions::default();
        let partial = Opening::Partial {
            orientation_rad: 120f64.to_radians(),
        };
        report(
            "crack LFC matrix, fully open (graded, 16×16 Gauss)",
            "≤ 50 µs",
            time_it(a.repeat, || {
                crack_compliance(&m, 0.05, 0.6, Opening::Full, &o).map(|_| ())
            })?,
        );
        report(
            "crack LFC matrix, partial opening, repeated (memo hit)",
            "≤ 50 µs",
            time_it(a.repeat, || {
                rotorcrack::crack::flexibility::crack_compliance_cached(&m, 0.05, 0.6, partial, &o)
                    .map(|_| ())
            })?,
        );
        let table = rotorcrack::crack::table::ComplianceTable::open(&m, 0.05, &o, 48)?;
        report(
            "crack LFC matrix, fully open, from the 48-point depth table",
            "≤ 50 µs",
            time_it(a.repeat, || table.at(0.6).map(|_| ()))?,
        );
        report(
            "building that table (48 quadratures)",
            "-",
            time_it(a.repeat.min(5), || {
                rotorcrack::crack::table::ComplianceTable::open(&m, 0.05, &o, 48).map(|_| ())
            })?,
        );
        report(
            "crack LFC matrix, partial opening θ = 120°",
            "≤ 50 µs",
            time_it(a.repeat, || {
                crack_compliance(&m, 0.05, 0.6, partial, &o).map(|_| ())
            })?,
        );
        let mut cracked_def = file.definition()?;
        cracked_def.cracks = vec![
            rotorcrack::rotor::CrackDefinition {
                position_m: 0.34 * 1.25,
                depth_ratio: 0.8,
                orientation_rad: std::f64::consts::PI,
            },
            rotorcrack::rotor::CrackDefinition {
                position_m: 0.5 * 1.25,
                depth_ratio: 0.8,
                orientation_rad: 2.0,
            },
        ];
        report(
            "build rotor with 2 cracks (mesh, LFCs, assembly)",
            "-",
            time_it(a.repeat, || Rotor::new(cracked_def.clone()).map(|_| ()))?,
        );
        let cracked = Rotor::new(cracked_def)?;
        modal_jobs.push((
            "cracked rotor (planes coupled): lowest 8 undamped (Lanczos)",
            "≈ uncracked",
            cracked.clone(),
            0.0,
            Solver::Krylov,
        ));
        modal_jobs.push((
            "cracked rotor: lowest 8 damped pairs at 3000 rpm",
            "≈ uncracked",
            cracked,
            speed,
            Solver::Krylov,
        ));
    }
    // the paper rotor's jobs first, the dense references last
    modal_jobs.splice(
        0..0,
        [
            (
                "lowest 8 undamped frequencies (Lanczos)",
                "≤ 200 µs",
                rotor.clone(),
                0.0,
                Solver::Krylov,
            ),
            (
                "lowest 8 damped gyroscopic pairs at 3000 rpm (Arnoldi)",
                "≤ 1 ms",
                rotor.clone(),
                speed,
                Solver::Krylov,
            ),
        ],
    );
    for (name, target, r, omega, solver) in &modal_jobs {
        report(
            name,
            target,
            time_it(a.repeat, || analyse(r, *omega, 8, *solver).map(|_| ()))?,
        );
    }
    for n in [50usize, 200] {
        let speeds: Vec<f64> = (0..n)
            .map(|i| 30000.0 * RAD_S_PER_RPM * i as f64 / (n - 1) as f64)
            .collect();
        let opts = CampbellOptions {
            modes: 8,
            orders: vec![1.0],
            solver: Solver::Krylov,
        };
        let full = campbell(&rotor, &speeds, &opts)?.full_solves;
        let target = if n == 50 { "≤ 25 ms" } else { "-" };
        report(
            &format!("Campbell diagram, {n} speeds, 8 modes ({full} solved in full)"),
            target,
            time_it(a.repeat.min(10), || {
                campbell(&rotor, &speeds, &opts).map(|_| ())
            })?,
        );
    }
    let dense_jobs = [
        ("lowest 8 undamped frequencies (dense reference)", 0.0),
        ("lowest 8 damped pairs at 3000 rpm (dense, balanced)", speed),
    ];
    for (name, omega) in dense_jobs {
        report(
            name,
            "-",
            time_it(a.repeat.min(10), || {
                analyse(&rotor, omega, 8, Solver::Dense).map(|_| ())
            })?,
        );
    }
    Ok(())
}

fn c_bar_json(c: &rotorcrack::crack::flexibility::CrackCompliance) -> serde_json::Value {
    json!({"c11": c.c11, "c22": c.c22, "c33": c.c33, "c34": c.c34, "c44": c.c44})
}

fn run_lfc(a: LfcArgs) -> Result<()> {
    use rotorcrack::crack::flexibility::{FlexibilityOptions, PlaneCondition};
    let options = FlexibilityOptions {
        plane: match a.plane {
            PlaneArg::Stress => PlaneCondition::Stress,
            PlaneArg::Strain => PlaneCondition::Strain,
        },
        ..Default::default()
    };
    let point = |k: f64,
                 rise: f64,
                 depth: f64,
                 theta: f64|
     -> Result<rotorcrack::crack::flexibility::CrackCompliance> {
        if !(k.is_finite() && k >= 0.0) {
            return Err(Error::invalid(
                "--gradient-index",
                k,
                "must be finite and >= 0",
            ));
        }
        if !(rise.is_finite() && rise > -rotorcrack::material::REFERENCE_TEMPERATURE_K) {
            return Err(Error::invalid(
                "--temperature-rise-k",
                rise,
                "300 K + rise must be > 0 K",
            ));
        }
        if !theta.is_finite() {
            return Err(Error::invalid("--orientation-deg", theta, "must be finite"));
        }
        rotorcrack::paper::lfc(k, rise, depth, theta, &options)
    };
    // (curve label, x, C̄)
    let mut sweep: Vec<(String, f64, rotorcrack::crack::flexibility::CrackCompliance)> = Vec::new();
    let (x_name, x_label) = if let Some(range) = &a.sweep_depth {
        for &k in &a.gradient_indices {
            for d in parse_range("--sweep-depth", range, 0.0)? {
                sweep.push((
                    format!("k = {k}"),
                    d,
                    point(k, a.temperature_rise_k, d, a.orientation_deg)?,
                ));
            }
        }
        ("depth_ratio", "crack depth α/R [-]")
    } else if let Some(range) = &a.sweep_orientation_deg {
        for &dt in &a.temperature_rises_k {
            for t in parse_range("--sweep-orientation-deg", range, -720.0)? {
                sweep.push((
                    format!("ΔT = {dt} K"),
                    t,
                    point(a.gradient_index, dt, a.depth_ratio, t)?,
                ));
            }
        }
        ("orientation_deg", "crack orientation θ [deg]")
    } else {
        let c = point(
            a.gradient_index,
            a.temperature_rise_k,
            a.depth_ratio,
            a.orientation_deg,
        )?;
        if a.json {
            let doc = json!({
                "depth_ratio": a.depth_ratio, "gradient_index": a.gradient_index,
                "temperature_rise_k": a.temperature_rise_k, "orientation_deg": a.orientation_deg,
                "radius_m": rotorcrack::paper::RADIUS_M, "c_bar": c_bar_json(&c),
            });
            print_json(&doc);
        } else {
            println!(
                "SS/ZrO2 shaft R = {} m, ceramic core, k = {}, ΔT = {} K, α/R = {}, θ = {}°",
                rotorcrack::paper::RADIUS_M,
                a.gradient_index,
                a.temperature_rise_k,
                a.depth_ratio,
                a.orientation_deg
            );
            println!("C̄ = πE_SS(300 K)R·C (shear) and πE_SS R³·C (moments):");
            println!("  c11 (shear F_η, mode II)          {:.6}", c.c11);
            println!("  c22 (shear F_ξ, mode III)         {:.6}", c.c22);
            println!("  c33 (edge moment M_η)             {:.6}", c.c33);
            println!("  c34 (moment coupling)             {:.6}", c.c34);
            println!("  c44 (opening moment M_ξ, mode I)  {:.6}", c.c44);
        }
        return Ok(());
    };
    if let Some(path) = &a.csv {
        let mut out = format!("curve,{x_name},c11,c22,c33,c34,c44\n");
        for (label, x, c) in &sweep {
            out.push_str(&format!(
                "{label},{x},{},{},{},{},{}\n",
                c.c11, c.c22, c.c33, c.c34, c.c44
            ));
        }
        std::fs::write(path, out).map_err(|e| Error::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })?;
    }
    if let Some(path) = &a.plot {
        let curves = |pick: fn(&rotorcrack::crack::flexibility::CrackCompliance) -> f64| {
            let mut labels: Vec<String> = sweep.iter().map(|s| s.0.clone()).collect();
            labels.dedup();
            labels
                .into_iter()
                .map(|l| plot::Profile {
                    points: sweep
                        .iter()
                        .filter(|s| s.0 == l)
                        .map(|s| (s.1, pick(&s.2)))
                        .collect(),
                    label: l,
                })
                .collect::<Vec<_>>()
        };
        plot::panels(
            vec![
                plot::Panel {
                    title: "C11 (shear F_η), nondimensional".into(),
                    x_label: x_label.into(),
                    y_label: "πE_SS R · C11 [-]".into(),
                    curves: curves(|c| c.c11),
                },
                plot::Panel {
                    title: "C44 (opening moment M_ξ), nondimensional".into(),
                    x_label: x_label.into(),
                    y_label: "πE_SS R³ · C44 [-]".into(),
                    curves: curves(|c| c.c44),
                },
            ],
            path,
        )?;
    }
    if a.json {
        let pts: Vec<_> = sweep
            .iter()
            .map(|(l, x, c)| json!({"curve": l, x_name: x, "c_bar": c_bar_json(c)}))
            .collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({"points": pts})).expect("JSON of plain values")
        );
    } else {
        println!(
            "{:>14} {:>16} {:>10} {:>10} {:>10} {:>10} {:>10}",
            "curve", x_name, "c11", "c22", "c33", "c34", "c44"
        );
        for (l, x, c) in &sweep {
            println!(
                "{l:>14} {x:>16.4} {:>10.5} {:>10.5} {:>10.5} {:>10.5} {:>10.5}",
                c.c11, c.c22, c.c33, c.c34, c.c44
            );
        }
    }
    Ok(())
}
