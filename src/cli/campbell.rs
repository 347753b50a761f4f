//! `rotorcrack campbell`: speed sweep, critical speeds, stability threshold.

use std::fmt::Write as _;
use std::path::Path;

use clap::Args;
use serde_json::json;

use rotorcrack::Result;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::plot;

use super::common::*;

#[derive(Args)]
pub struct CampbellArgs {
    #[command(flatten)]
    model: ModelArg,
    #[command(flatten)]
    out: OutputArgs,
    /// Speed grid START:STOP:COUNT [rpm] [default: 61 speeds from 0 to 30000 rpm, or to the end
    /// of the shortest bearing coefficient table].
    #[arg(long)]
    speeds_rpm: Option<rotorcrack::analysis::grid::Grid>,
    /// Number of modes to track.
    #[arg(long, default_value_t = 8)]
    modes: usize,
    /// Excitation orders for critical speeds, comma separated (1 = synchronous 1X).
    #[arg(long, default_value = "1", value_delimiter = ',')]
    orders: Vec<f64>,
    /// Eigen-solver.
    #[arg(long, value_enum, default_value_t = SolverArg::Krylov)]
    solver: SolverArg,
}

fn whirl_name(w: rotorcrack::analysis::modal::Whirl) -> String {
    format!("{w:?}").to_lowercase()
}

pub fn run(a: CampbellArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    super::timings::mark("read model");
    let rotor = file.build()?;
    super::timings::mark("build rotor");
    let speeds_rpm = a
        .speeds_rpm
        .unwrap_or_else(|| rotorcrack::analysis::grid::default_campbell_speeds_rpm(&rotor))
        .points();
    let speeds: Vec<f64> = speeds_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect();
    let opts = CampbellOptions {
        speeds_rad_s: speeds,
        modes: a.modes,
        orders: a.orders.clone(),
        solver: a.solver.into(),
    };
    let res = campbell::run(&rotor, &opts)?;
    super::timings::mark("solve");
    let to_rpm = |v: f64| v / RAD_S_PER_RPM;
    if let Some(path) = &a.out.csv {
        write_campbell_csv(path, &speeds_rpm, &res)?;
    }
    if let Some(path) = &a.out.plot {
        plot::campbell(
            &res,
            &a.orders,
            &format!("Campbell diagram: {}", short_label(&label)),
            path,
        )?;
    }
    if let Some(path) = &a.out.html {
        let section = rotorcrack::report::campbell::section(&res, &a.orders)?;
        write_html(path, "campbell", &label, &rotor, vec![section])?;
    }
    if a.out.json {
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
    if a.out.csv.as_deref().is_some_and(super::common::is_stdout) {
        // the CSV on standard output stands alone
        for w in &res.warnings {
            eprintln!("warning: {w}");
        }
        return Ok(());
    }
    // the table is built in one string and written at once: standard output flushes at every
    // line otherwise (a write call per speed)
    let mut out = String::new();
    let _ = writeln!(out, "model: {label}");
    let _ = writeln!(
        out,
        "{} speeds from {} to {} rpm, {} tracked modes",
        speeds_rpm.len(),
        speeds_rpm[0],
        speeds_rpm[speeds_rpm.len() - 1],
        res.modes.len()
    );
    let _ = write!(out, "{:>10}", "rpm");
    for i in 0..res.modes.len() {
        let _ = write!(out, " {:>13}", format!("mode {} [Hz]", i + 1));
    }
    out.push('\n');
    for (k, s) in speeds_rpm.iter().enumerate() {
        let _ = write!(out, "{s:>10.1}");
        for m in &res.modes {
            let tag = match m.whirl[k] {
                rotorcrack::analysis::modal::Whirl::Forward => "F",
                rotorcrack::analysis::modal::Whirl::Backward => "B",
                rotorcrack::analysis::modal::Whirl::None => " ",
            };
            let _ = write!(
                out,
                " {:>12.3}{tag}",
                m.frequency_rad_s[k] / (2.0 * std::f64::consts::PI)
            );
        }
        out.push('\n');
    }
    let _ = writeln!(out, "(F forward, B backward whirl)");
    if res.crossings.is_empty() {
        let _ = writeln!(
            out,
            "no crossing with the excitation orders {:?} in the range",
            a.orders
        );
    }
    for c in &res.crossings {
        let _ = writeln!(
            out,
            "crossing: mode {} ({}) with {}X at {:.2} rpm",
            c.mode + 1,
            whirl_name(c.whirl),
            c.order,
            to_rpm(c.speed_rad_s)
        );
    }
    // writing to a String cannot fail
    let _ = match res.stability_threshold_rad_s {
        Some(s) if res.unstable_at_start => {
            writeln!(out, "stability: already unstable at {:.2} rpm", to_rpm(s))
        }
        Some(s) => writeln!(out, "stability threshold: {:.2} rpm", to_rpm(s)),
        None => writeln!(out, "stability: no negative log decrement in the range"),
    };
    print!("{out}");
    for w in &res.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

fn write_campbell_csv(
    path: &Path,
    speeds_rpm: &[f64],
    res: &rotorcrack::analysis::campbell::Campbell,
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
    write_text(path, &out)
}
