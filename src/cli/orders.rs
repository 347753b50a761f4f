//! `rotorcrack orders`: the 1X, 2X, 3X … order tracks a run-up would record, predicted by
//! harmonic balance of the breathing cracks, in the tracks format `track` writes.

use std::io::Write;
use std::path::PathBuf;

use clap::Args;

use rotorcrack::analysis::harmonic_balance::{
    self, DEFAULT_HARMONICS, HarmonicBalanceOptions, hill,
};
use rotorcrack::analysis::order_tracks::Direction;
use rotorcrack::analysis::stations;
use rotorcrack::analysis::unbalance::{Phasor, Unbalance};
use rotorcrack::{Error, Result};

use super::common::*;
use super::simulate::parse_crack;

#[derive(Args)]
pub struct OrdersArgs {
    #[command(flatten)]
    model: ModelArg,
    #[command(flatten)]
    out: OutputArgs,
    /// Write the tracks to this file: JSON for `.json`, CSV for `.csv` (the format of
    /// `rotorcrack track`).
    #[arg(short = 'o', long)]
    output: Option<PathBuf>,
    /// Speed grid START:STOP:COUNT or one value [rpm].
    #[arg(long, default_value = "300:6000:115")]
    speeds_rpm: rotorcrack::analysis::grid::Grid,
    /// Add a crack POSITION:DEPTH_RATIO:ORIENTATION_DEG (position as a fraction of the length;
    /// orientation of the crack's mouth from the closed position at zero shaft angle, the
    /// keyphasor mark; repeat for several), on top of the model file's cracks.
    #[arg(long)]
    crack: Vec<String>,
    /// Unbalance m·e at the first disk (midspan without disks) [kg m].
    #[arg(long, default_value_t = 1e-4)]
    unbalance_kg_m: f64,
    /// Angle of the unbalance from the keyphasor mark, from +Y towards +Z [deg].
    #[arg(long, default_value_t = 0.0)]
    unbalance_phase_deg: f64,
    /// Harmonics kept by the balance (the tracks hold 1X … HX).
    #[arg(long, default_value_t = DEFAULT_HARMONICS)]
    harmonics: usize,
    /// Rayleigh damping ratio fitted at the first two bending frequencies; overrides the model
    /// file's [damping] section (0: that section, else the bearings' damping only).
    #[arg(long, default_value_t = 0.0)]
    damping_ratio: f64,
    /// Switch gravity (along −Y) off; without it a breathing crack has no 2X.
    #[arg(long)]
    no_gravity: bool,
    /// Judge the stability of the periodic solution at every speed by Hill's method (Floquet
    /// exponents; a speed with an exponent of positive real part is unstable: a perturbation
    /// grows there).
    #[arg(long)]
    stability: bool,
    /// Undamped modes in the Ritz basis of Hill's method (the cracks' static responses are added).
    #[arg(long, default_value_t = hill::DEFAULT_HILL_MODES, requires = "stability")]
    stability_modes: usize,
    /// Harmonics of the Hill matrix (at most --harmonics).
    #[arg(long, default_value_t = hill::DEFAULT_HILL_HARMONICS, requires = "stability")]
    stability_harmonics: usize,
    /// Orders drawn in --plot and --html.
    #[arg(long, default_value_t = 3)]
    plot_orders: u32,
}

pub fn run(a: OrdersArgs) -> Result<()> {
    let speeds_rpm = a.speeds_rpm.points();
    if !a.unbalance_kg_m.is_finite() {
        return Err(Error::invalid(
            "--unbalance-kg-m",
            a.unbalance_kg_m,
            "must be finite",
        ));
    }
    if !a.unbalance_phase_deg.is_finite() {
        return Err(Error::invalid(
            "--unbalance-phase-deg",
            a.unbalance_phase_deg,
            "must be finite",
        ));
    }
    let (file, label) = load(&a.model)?;
    let mut def = file.definition()?;
    for c in &a.crack {
        def.cracks.push(parse_crack(c, def.length_m)?);
    }
    let rotor = rotorcrack::model::rotor::Rotor::new(def)?;
    let node = stations::reference_node(&rotor);
    let mut options = HarmonicBalanceOptions::new(
        speeds_rpm.iter().map(|r| r * RAD_S_PER_RPM).collect(),
        a.damping_ratio,
    );
    options.harmonics = a.harmonics;
    options.gravity = !a.no_gravity;
    if a.stability {
        options.stability = Some(hill::HillOptions {
            modes: a.stability_modes,
            harmonics: a.stability_harmonics.min(a.harmonics),
        });
    }
    if a.unbalance_kg_m != 0.0 {
        options.unbalance = vec![Unbalance {
            node,
            amount_kg_m: a.unbalance_kg_m,
            phase_rad: a.unbalance_phase_deg.to_radians(),
        }];
    }
    let start = std::time::Instant::now();
    let result = harmonic_balance::run(&rotor, &options).map_err(|e| match e {
        Error::InvalidParameter {
            field,
            value,
            reason,
        } if field == "harmonics" || field == "damping_ratio" => Error::InvalidParameter {
            field: format!("--{}", field.replace('_', "-")),
            value,
            reason,
        },
        Error::InvalidParameter {
            field,
            value,
            reason,
        } if field.starts_with("hill") => Error::InvalidParameter {
            field: format!("--stability-{}", field.trim_start_matches("hill ")),
            value,
            reason,
        },
        other => other,
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    let mut tracks = result.tracks(&rotor, &speeds_rpm);
    tracks.source = format!(
        "harmonic balance of {label}, H = {}, {} crack(s), {} kg·m at {}°, damping ratio {}",
        a.harmonics,
        rotor.cracks.len(),
        a.unbalance_kg_m,
        a.unbalance_phase_deg,
        a.damping_ratio
    );
    if let Some(path) = &a.output {
        write_text(path, &tracks.text_for(path))?;
    }
    if let Some(path) = &a.out.csv {
        write_text(path, &tracks.to_csv())?;
    }
    let first = &result.stations[0].name;
    if let Some(path) = &a.out.plot {
        rotorcrack::plot::order_tracks(
            &tracks,
            first,
            a.plot_orders,
            &format!("Orders at {first}, {} crack(s)", rotor.cracks.len()),
            path,
        )?;
    }
    if let Some(path) = &a.out.html {
        let section = rotorcrack::report::orders::section(
            &tracks,
            a.plot_orders,
            "Order tracks from harmonic balance",
        )?;
        write_html(path, "orders", &label, &rotor, vec![section])?;
    }
    if a.out.json {
        let mut doc = serde_json::to_value(&tracks).expect("tracks serialise");
        doc["model"] = label.clone().into();
        doc["warnings"] = serde_json::to_value(&result.warnings).expect("strings");
        print_json(&doc);
        return Ok(());
    }
    if a.out.csv.as_deref().is_some_and(super::common::is_stdout) {
        // the CSV on standard output stands alone
        for w in &result.warnings {
            eprintln!("warning: {w}");
        }
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\n{} crack(s); unbalance {} kg·m at {}°; damping ratio {}; H = {}; \
         {} speeds in {elapsed:.3} s\norders at {first}: kX = A cos(kφ + phase), φ from the keyphasor; \
         A [m] zero to peak",
        rotor.cracks.len(),
        a.unbalance_kg_m,
        a.unbalance_phase_deg,
        a.damping_ratio,
        a.harmonics,
        speeds_rpm.len()
    );
    let shown = a.harmonics.min(3);
    let mut head = format!("{:>10}", "speed_rpm");
    for k in 1..=shown {
        head.push_str(&format!(" {:>12} {:>8}", format!("{k}X v [m]"), "ph [deg]"));
    }
    let _ = writeln!(out, "{head}");
    let step = (speeds_rpm.len() / 24).max(1);
    for (i, rpm) in speeds_rpm.iter().enumerate() {
        if i % step != 0 && i + 1 != speeds_rpm.len() {
            continue;
        }
        let mut line = format!("{rpm:>10.1}");
        for k in 1..=shown {
            let p = Phasor::of(result.orders[i][0][Direction::V.index()][k]);
            line.push_str(&format!(" {:>12.4e} {:>8.2}", p.amplitude, p.phase_deg));
        }
        let _ = writeln!(out, "{line}");
    }
    if step > 1 {
        let _ = writeln!(
            out,
            "(every {step}th speed shown; -o FILE or --csv FILE for all speeds, sensors and orders)"
        );
    }
    if a.stability {
        let ranges = unstable_ranges(&speeds_rpm, &result.stability);
        if ranges.is_empty() {
            let _ = writeln!(
                out,
                "stability (Hill's method): stable at every speed; largest Floquet real part \
                 {:.4e} 1/s",
                result
                    .stability
                    .iter()
                    .map(|s| s.max_real_1_s)
                    .fold(f64::NEG_INFINITY, f64::max)
            );
        }
        for (from, to, rate) in ranges {
            let _ = writeln!(
                out,
                "UNSTABLE (Hill's method) from {from:.1} to {to:.1} rpm: a perturbation grows \
                 at up to {rate:.4} 1/s (parametric instability of the breathing crack)"
            );
        }
    }
    for w in &result.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

/// The speed ranges [rpm] whose grid speeds are all unstable, with the largest growth rate
/// in each.
fn unstable_ranges(speeds_rpm: &[f64], stability: &[hill::Stability]) -> Vec<(f64, f64, f64)> {
    let mut ranges: Vec<(f64, f64, f64)> = Vec::new();
    let mut open = false;
    for (rpm, s) in speeds_rpm.iter().zip(stability) {
        match (s.stable, open, ranges.last_mut()) {
            (false, true, Some(last)) => {
                last.1 = *rpm;
                last.2 = last.2.max(s.max_real_1_s);
            }
            (false, _, _) => {
                ranges.push((*rpm, *rpm, s.max_real_1_s));
                open = true;
            }
            (true, _, _) => open = false,
        }
    }
    ranges
}
