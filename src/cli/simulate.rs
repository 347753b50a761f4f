//! `rotorcrack simulate`: time response at constant speed or over a linear speed ramp, with
//! breathing cracks, gravity and unbalance; CSV of the samples, a plot of orbit, signal and
//! spectrum.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use rotorcrack::analysis::stations;
use rotorcrack::plot::{self, Panel, Profile};
use rotorcrack::rotor::CrackDefinition;
use rotorcrack::signal::{amplitude_spectrum, order_amplitude};
use rotorcrack::transient::{self, InitialState, SimulationOptions, TransientOptions};
use rotorcrack::unbalance::Unbalance;
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Simulated time [s].
    #[arg(long, default_value_t = 1.0)]
    duration: f64,
    /// Constant spin speed [rpm].
    #[arg(long, default_value_t = 3000.0, conflicts_with = "ramp_rpm")]
    speed_rpm: f64,
    /// Linear speed ramp START:STOP over the duration [rpm] (spin-up or run-down).
    #[arg(long)]
    ramp_rpm: Option<String>,
    /// Internal time step [s] (fixed; Newmark average acceleration).
    #[arg(long, default_value_t = 1e-4)]
    step: f64,
    /// Unbalance m·e at the first disk (midspan without disks) [kg m].
    #[arg(long, default_value_t = 1e-4)]
    unbalance_kg_m: f64,
    /// Rayleigh damping ratio fitted at the first two bending frequencies (0: bearings only).
    #[arg(long, default_value_t = 0.0)]
    damping_ratio: f64,
    /// Switch gravity (along −Y) off; without it a breathing crack does not breathe.
    #[arg(long)]
    no_gravity: bool,
    /// Add a crack POSITION:DEPTH_RATIO:ORIENTATION_DEG (position as a fraction of the length;
    /// repeat for several), on top of the model file's cracks.
    #[arg(long)]
    crack: Vec<String>,
    /// Keep every N-th internal step in the output.
    #[arg(long, default_value_t = 1)]
    sample_every: usize,
    /// Write the samples as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Draw orbit, time signal and spectrum of the first station to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print a JSON summary instead of text.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Parse `POSITION:DEPTH:ORIENTATION_DEG` into a crack on a shaft of `length_m`.
pub fn parse_crack(text: &str, length_m: f64) -> Result<CrackDefinition> {
    let bad = |why: &str| Error::invalid("--crack", text, why.to_string());
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad("expected POSITION:DEPTH_RATIO:ORIENTATION_DEG, e.g. 0.35:0.5:0"))?;
    if parts.len() != 3 {
        return Err(bad(
            "expected POSITION:DEPTH_RATIO:ORIENTATION_DEG, e.g. 0.35:0.5:0",
        ));
    }
    Ok(CrackDefinition {
        position_m: parts[0] * length_m,
        depth_ratio: parts[1],
        orientation_rad: parts[2].to_radians(),
    })
}

pub fn parse_ramp(text: &str) -> Result<(f64, f64)> {
    let bad = || Error::invalid("--ramp-rpm", text, "expected START:STOP [rpm], both >= 0");
    let parts: Vec<f64> = text
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<std::result::Result<_, _>>()
        .map_err(|_| bad())?;
    match parts[..] {
        [a, b] if a.is_finite() && b.is_finite() && a >= 0.0 && b >= 0.0 => Ok((a, b)),
        _ => Err(bad()),
    }
}

pub fn run(a: SimulateArgs) -> Result<()> {
    if !(a.duration.is_finite() && a.duration > 0.0) {
        return Err(Error::invalid("--duration", a.duration, "must be positive"));
    }
    if !(a.step.is_finite() && a.step > 0.0 && a.step <= a.duration) {
        return Err(Error::invalid(
            "--step",
            a.step,
            "must be positive and no longer than the duration",
        ));
    }
    if a.sample_every == 0 {
        return Err(Error::invalid("--sample-every", 0, "must be at least 1"));
    }
    let (start_rpm, stop_rpm) = match &a.ramp_rpm {
        Some(r) => parse_ramp(r)?,
        None => {
            check_speed_rpm("--speed-rpm", a.speed_rpm)?;
            (a.speed_rpm, a.speed_rpm)
        }
    };
    let (file, label) = load(&a.model)?;
    let mut def = file.definition()?;
    for c in &a.crack {
        def.cracks.push(parse_crack(c, def.length_m)?);
    }
    let rotor = rotorcrack::rotor::Rotor::new(def)?;
    let (w0, w1) = (start_rpm * RAD_S_PER_RPM, stop_rpm * RAD_S_PER_RPM);
    let node = stations::reference_node(&rotor);
    let options = TransientOptions {
        simulation: SimulationOptions {
            gravity: !a.no_gravity,
            unbalance: vec![Unbalance {
                node,
                amount_kg_m: a.unbalance_kg_m,
                phase_rad: 0.0,
            }],
            damping_ratio: a.damping_ratio,
            initial: InitialState::Static,
            initial_speed_rad_s: w0,
        },
        final_speed_rad_s: w1,
        duration_s: a.duration,
        step_s: a.step,
        sample_every: a.sample_every,
    };
    let bar = if a.quiet || a.json {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} steps, {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    let start = Instant::now();
    let recorded = transient::run_with_progress(&rotor, &options, &|done, planned| {
        bar.set_length(planned as u64);
        bar.set_position(done as u64);
    })
    .map_err(|e| match e {
        // name the command's flags rather than the library's fields
        Error::InvalidParameter {
            field,
            value,
            reason,
        } => Error::InvalidParameter {
            field: format!("--{}", field.trim_end_matches("_s").replace('_', "-")),
            value,
            reason,
        },
        other => other,
    })?;
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let (steps, h, accel) = (
        recorded.steps,
        recorded.step_s,
        recorded.acceleration_rad_s2,
    );
    let samples = recorded.samples;
    let dt = h * a.sample_every as f64;
    let v: Vec<f64> = samples.iter().map(|o| o.probe_displacement_m[0]).collect();
    let w: Vec<f64> = samples.iter().map(|o| o.probe_displacement_m[1]).collect();
    // orders of the rotation in the last half, over whole revolutions (constant speed only)
    let harmonics = if accel == 0.0 && w0 > 0.0 {
        let revs = (0.5 * a.duration * w0 / std::f64::consts::TAU).floor();
        let count = (revs * std::f64::consts::TAU / w0 / dt).round() as usize;
        (revs >= 1.0 && count >= 8 && count < samples.len()).then(|| {
            let tail = &samples[samples.len() - count..];
            let phi: Vec<f64> = tail.iter().map(|o| o.angle_rad).collect();
            let tv: Vec<f64> = tail.iter().map(|o| o.probe_displacement_m[0]).collect();
            [1.0, 2.0, 3.0].map(|k| order_amplitude(&phi, &tv, k))
        })
    } else {
        None
    };
    if let Some(path) = &a.csv {
        let mut text = String::from(
            "time_s,speed_rad_s,angle_rad,probe_v_m,probe_w_m,probe_vdot_m_s,probe_wdot_m_s",
        );
        for i in 0..rotor.bearing_nodes.len() {
            text.push_str(&format!(
                ",bearing{0}_force_v_n,bearing{0}_force_w_n",
                i + 1
            ));
        }
        for i in 0..rotor.cracks.len() {
            text.push_str(&format!(",crack{}_opening", i + 1));
        }
        text.push('\n');
        for o in &samples {
            text.push_str(&format!(
                "{},{},{},{:e},{:e},{:e},{:e}",
                o.time_s,
                o.speed_rad_s,
                o.angle_rad,
                o.probe_displacement_m[0],
                o.probe_displacement_m[1],
                o.probe_velocity_m_s[0],
                o.probe_velocity_m_s[1]
            ));
            for f in &o.bearing_force_n {
                text.push_str(&format!(",{:e},{:e}", f[0], f[1]));
            }
            for c in &o.crack_opening {
                text.push_str(&format!(",{c}"));
            }
            text.push('\n');
        }
        write_text(path, &text)?;
    }
    if let Some(path) = &a.plot {
        // spectrum of the second half (after the start transient)
        let half = samples.len() / 2;
        let spectrum = amplitude_spectrum(&v[half..], dt)?;
        let top_hz = (4.0 * w0.max(w1) / std::f64::consts::TAU).max(50.0);
        let points: Vec<(f64, f64)> = spectrum
            .frequencies_hz
            .iter()
            .zip(&spectrum.amplitudes)
            .filter(|(f, _)| **f <= top_hz)
            .map(|(f, a)| (*f, a.max(1e-16).log10()))
            .collect();
        let (lo, hi) = points
            .iter()
            .fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.1), h.max(p.1)));
        let mut spectrum_curves = vec![Profile {
            label: "v".into(),
            points,
        }];
        if accel == 0.0 && w0 > 0.0 {
            for k in 1..=3 {
                let f = k as f64 * w0 / std::f64::consts::TAU;
                spectrum_curves.push(Profile {
                    label: format!("{k}X"),
                    points: vec![(f, lo), (f, hi)],
                });
            }
        }
        let micro = |x: &f64| x * 1e6;
        plot::panels(
            vec![
                Panel {
                    title: "Orbit (probe node)".into(),
                    x_label: "w (Z) [µm]".into(),
                    y_label: "v (Y) [µm]".into(),
                    curves: vec![Profile {
                        label: "orbit".into(),
                        points: w.iter().map(micro).zip(v.iter().map(micro)).collect(),
                    }],
                },
                Panel {
                    title: "Time signal".into(),
                    x_label: "time [s]".into(),
                    y_label: "displacement [µm]".into(),
                    curves: vec![
                        Profile {
                            label: "v".into(),
                            points: samples
                                .iter()
                                .map(|o| o.time_s)
                                .zip(v.iter().map(micro))
                                .collect(),
                        },
                        Profile {
                            label: "w".into(),
                            points: samples
                                .iter()
                                .map(|o| o.time_s)
                                .zip(w.iter().map(micro))
                                .collect(),
                        },
                    ],
                },
                Panel {
                    title: "Spectrum of v (second half)".into(),
                    x_label: "frequency [Hz]".into(),
                    y_label: "log10 amplitude [m]".into(),
                    curves: spectrum_curves,
                },
            ],
            path,
        )?;
    }
    let max_amp = v
        .iter()
        .zip(&w)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    let last = samples.last().expect("at least the initial sample");
    if a.json {
        print_json(&json!({
            "model": label,
            "duration_s": a.duration,
            "time_step_s": h,
            "steps": steps,
            "speed_rpm": [start_rpm, stop_rpm],
            "probe_node": node,
            "gravity": !a.no_gravity,
            "unbalance_kg_m": a.unbalance_kg_m,
            "damping_ratio": a.damping_ratio,
            "cracks": rotor.cracks.len(),
            "wall_s": wall,
            "max_amplitude_m": max_amp,
            "harmonics_v_m": harmonics.map(|h| json!({"1x": h[0], "2x": h[1], "3x": h[2]})),
            "final": last,
            "warnings": rotor.warnings,
        }));
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\n{steps} steps of {h:e} s ({:.3} s wall with the set-up, {:.2} µs per step); speed {start_rpm}→{stop_rpm} rpm; \
         {} crack(s); gravity {}; unbalance {} kg·m at node {node}; damping ratio {}",
        wall,
        wall / steps as f64 * 1e6,
        rotor.cracks.len(),
        if a.no_gravity { "off" } else { "on" },
        a.unbalance_kg_m,
        a.damping_ratio
    );
    let _ = writeln!(
        out,
        "largest probe displacement |(v, w)|: {max_amp:.4e} m; final v = {:.4e} m, w = {:.4e} m",
        last.probe_displacement_m[0], last.probe_displacement_m[1]
    );
    if let Some(h) = harmonics {
        let _ = writeln!(
            out,
            "probe v, last half: 1X {:.4e} m, 2X {:.4e} m, 3X {:.4e} m",
            h[0], h[1], h[2]
        );
    }
    for w in &rotor.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    Ok(())
}
