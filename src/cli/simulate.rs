//! `rotorcrack simulate`: time response at constant speed or over a linear speed ramp, with
//! breathing cracks, gravity and unbalance; CSV of the samples, a plot of orbit, signal and
//! spectrum.

use std::io::Write;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use rotorcrack::analysis::stations;
use rotorcrack::analysis::transient::{
    self, InitialState, SimulationOptions, TransientOptions, sensors,
};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::plot::{self, Panel, Profile};
use rotorcrack::signal::{amplitude_spectrum, order_amplitude};
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    model: ModelArg,
    #[command(flatten)]
    out: OutputArgs,
    /// Simulated time [s] [default: 1, with --tap 4].
    #[arg(long)]
    duration: Option<f64>,
    /// Constant spin speed [rpm] [default: 3000, with --tap 0].
    #[arg(long, conflicts_with = "ramp_rpm")]
    speed_rpm: Option<f64>,
    /// Linear speed ramp START:STOP over the duration [rpm] (spin-up or run-down).
    #[arg(long)]
    ramp_rpm: Option<String>,
    /// Internal time step [s] (fixed; Newmark average acceleration) [default: 1e-4, with --tap
    /// 2e-5, which keeps the integrator's period error below 1e-4 up to 300 Hz].
    #[arg(long)]
    step: Option<f64>,
    /// Unbalance m·e at the first disk (midspan without disks) [kg m] [default: 1e-4, with
    /// --tap 0].
    #[arg(long)]
    unbalance_kg_m: Option<f64>,
    /// Rayleigh damping ratio fitted at the first two bending frequencies; overrides the model
    /// file's [damping] section (0: that section, else the bearings' damping only).
    #[arg(long, default_value_t = 0.0)]
    damping_ratio: f64,
    /// Switch gravity (along −Y) off; without it a breathing crack does not breathe.
    #[arg(long)]
    no_gravity: bool,
    /// Integrate a Craig–Bampton reduced model with N fixed-interface modes (0: the full
    /// finite-element model): the cracked elements, bearings, unbalance and the first station
    /// stay physical DOFs, so breathing, bearing forces and the recorded signals stay exact
    /// there; 1X/2X/3X amplitudes within 0.5 % of the full model up to half its N-th natural
    /// frequency.
    #[arg(long, default_value_t = 0)]
    reduced_modes: usize,
    /// Add a crack POSITION:DEPTH_RATIO:ORIENTATION_DEG (position as a fraction of the length;
    /// repeat for several), on top of the model file's cracks.
    #[arg(long)]
    crack: Vec<String>,
    /// Tap (impact) test: a hammer blow at t = 0 (a half-sine force pulse of --tap-duration-s,
    /// 1 ms unless told; 0 s makes it an ideal impulse), then free decay, recorded at the disks'
    /// first station and the bearings; at rest unless --speed-rpm is given. Its CSV is what
    /// `spectrum` turns into the resonances `identify` fits.
    #[arg(long)]
    tap: bool,
    /// Where the tap hits, as a fraction of the length [default: the first disk, else midspan].
    #[arg(long, requires = "tap")]
    tap_position: Option<f64>,
    /// Impulse of the tap [N s].
    #[arg(long, requires = "tap", default_value_t = 0.1)]
    tap_impulse_n_s: f64,
    /// Duration of the tap's half-sine force pulse [s] (a hammer tip: content up to about
    /// 1.5 / duration; 0: one ideal impulse, which also rings the mesh's highest modes).
    #[arg(long, requires = "tap", default_value_t = 1e-3)]
    tap_duration_s: f64,
    /// Direction of the tap, from +Y towards +Z [deg] (45: both bending planes rung alike).
    #[arg(long, requires = "tap", default_value_t = 45.0)]
    tap_direction_deg: f64,
    /// Keep every N-th internal step in the output [default: 1, with --tap 10].
    #[arg(long)]
    sample_every: Option<usize>,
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

/// `e` with the library's argument name renamed by `name` and its reason rewritten by
/// `reason` (other errors unchanged).
fn flag_names(e: Error, name: impl Fn(&str) -> String, reason: impl Fn(String) -> String) -> Error {
    match e {
        Error::InvalidParameter {
            field,
            value,
            reason: why,
        } => Error::InvalidParameter {
            field: name(&field),
            value,
            reason: reason(why),
        },
        other => other,
    }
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
    // a tap test rings at rest by default, longer and with a finer step (see the flags' help);
    // the library checks the values
    let defaults = transient::simulation::RunDefaults::of(a.tap);
    let duration = a.duration.unwrap_or(defaults.duration_s);
    let step = a.step.unwrap_or(defaults.step_s);
    let sample_every = a.sample_every.unwrap_or(defaults.sample_every);
    let unbalance_kg_m = a.unbalance_kg_m.unwrap_or(defaults.unbalance_kg_m);
    let (start_rpm, stop_rpm) = match &a.ramp_rpm {
        Some(r) => parse_ramp(r)?,
        None => {
            let rpm = a.speed_rpm.unwrap_or(defaults.speed_rpm);
            check_speed_rpm("--speed-rpm", rpm)?;
            (rpm, rpm)
        }
    };
    let (file, label) = load(&a.model)?;
    let mut def = file.definition()?;
    for c in &a.crack {
        def.cracks.push(parse_crack(c, def.length_m)?);
    }
    let rotor = rotorcrack::model::rotor::Rotor::new(def)?;
    let (w0, w1) = (start_rpm * RAD_S_PER_RPM, stop_rpm * RAD_S_PER_RPM);
    let node = stations::reference_node(&rotor);
    let first = &stations::named(&rotor)[0];
    let impulse = if a.tap {
        let blow = transient::Impulse::tap(
            &rotor,
            a.tap_position,
            a.tap_impulse_n_s,
            a.tap_duration_s,
            a.tap_direction_deg,
            duration,
        )
        .map_err(|e| {
            // name the command's flags (`--tap-position`) rather than the library's arguments
            flag_names(
                e,
                |f| format!("--{}", f.replace('_', "-")),
                |r| r.replace("the run's duration", "--duration"),
            )
        })?;
        Some(blow)
    } else {
        None
    };
    let options = TransientOptions {
        simulation: SimulationOptions {
            gravity: !a.no_gravity,
            unbalance: vec![Unbalance {
                node,
                amount_kg_m: unbalance_kg_m,
                phase_rad: 0.0,
            }],
            damping_ratio: a.damping_ratio,
            initial: InitialState::Static,
            initial_speed_rad_s: w0,
            reduced_modes: a.reduced_modes,
            ..Default::default()
        },
        final_speed_rad_s: w1,
        duration_s: duration,
        step_s: step,
        sample_every,
        impulse,
    };
    let bar = if a.quiet || a.out.json {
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
    .map_err(|e| {
        // name the command's flags (`--duration`) rather than the library's fields
        flag_names(
            e,
            |f| {
                if f.starts_with("unbalance[") {
                    // the one unbalance this command places
                    "--unbalance-kg-m".to_string()
                } else {
                    format!("--{}", f.trim_end_matches("_s").replace('_', "-"))
                }
            },
            |r| r,
        )
    })?;
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let (steps, h, accel, method) = (
        recorded.steps,
        recorded.step_s,
        recorded.acceleration_rad_s2,
        recorded.method,
    );
    let exact = method == transient::Propagation::MatrixExponential;
    let samples = recorded.samples;
    let dt = if exact { h } else { h * sample_every as f64 };
    let v: Vec<f64> = samples.iter().map(|o| o.probe_displacement_m[0]).collect();
    let w: Vec<f64> = samples.iter().map(|o| o.probe_displacement_m[1]).collect();
    // orders of the rotation in the last half, over whole revolutions (constant speed only)
    let harmonics = if accel == 0.0 && w0 > 0.0 {
        let revs = (0.5 * duration * w0 / std::f64::consts::TAU).floor();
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
    if let Some(path) = &a.out.csv {
        let text = rotorcrack::analysis::columns::to_csv(&sensors::columns(&rotor, &samples));
        write_text(path, &text)?;
    }
    if let Some(path) = &a.out.html {
        let section = rotorcrack::report::response::time_section(
            &rotorcrack::report::response::TimeSignals {
                station: &first.name,
                sample_interval_s: dt,
                v_m: &v,
                w_m: &w,
                speed_rpm: (accel == 0.0).then_some(start_rpm),
                tap: a.tap,
            },
        )?;
        write_html(path, "simulate", &label, &rotor, vec![section])?;
    }
    if let Some(path) = &a.out.plot {
        // a run: the spectrum of the second half (after the start transient), up to 4X; a tap:
        // of the whole decay, up to a little above its highest resonance
        let half = if a.tap { 0 } else { samples.len() / 2 };
        let spectrum = amplitude_spectrum(&v[half..], dt)?;
        let top_hz = if a.tap {
            let (_, peaks) = rotorcrack::signal::find_peaks(
                &v,
                dt,
                &rotorcrack::signal::PeakOptions::default(),
            )?;
            let highest = peaks.iter().map(|p| p.frequency_hz).fold(0.0, f64::max);
            if highest > 0.0 {
                (1.25 * highest).min(0.5 / dt)
            } else {
                0.5 / dt
            }
        } else {
            (4.0 * w0.max(w1) / std::f64::consts::TAU).max(50.0)
        };
        // a tap's orbit and signal: the first 0.2 s, where the decay can be seen; a run's
        // orbit: the last half, without the start-up spiral
        let shown = if a.tap {
            samples.len().min((0.2 / dt).ceil() as usize + 1)
        } else {
            samples.len()
        };
        let (v_shown, w_shown) = (&v[..shown], &w[..shown]);
        let orbit_from = if a.tap { 0 } else { samples.len() / 2 };
        let (v_orbit, w_orbit) = (&v_shown[orbit_from..], &w_shown[orbit_from..]);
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
            markers: false,
            look: None,
            label: "v".into(),
            points,
        }];
        if accel == 0.0 && w0 > 0.0 {
            for k in 1..=3 {
                let f = k as f64 * w0 / std::f64::consts::TAU;
                spectrum_curves.push(Profile {
                    markers: false,
                    look: None,
                    label: format!("{k}X"),
                    points: vec![(f, lo), (f, hi)],
                });
            }
        }
        let micro = |x: &f64| x * 1e6;
        plot::panels(
            vec![
                Panel {
                    title: if a.tap {
                        format!("Orbit at {} (first 0.2 s)", first.name)
                    } else {
                        format!("Orbit at {} (last half)", first.name)
                    },
                    x_label: "w (Z) [µm]".into(),
                    y_label: "v (Y) [µm]".into(),
                    curves: vec![Profile {
                        markers: false,
                        look: None,
                        label: "orbit".into(),
                        points: w_orbit
                            .iter()
                            .map(micro)
                            .zip(v_orbit.iter().map(micro))
                            .collect(),
                    }],
                },
                Panel {
                    title: if a.tap {
                        format!("Time signal at {} (first 0.2 s)", first.name)
                    } else {
                        format!("Time signal at {}", first.name)
                    },
                    x_label: "time [s]".into(),
                    y_label: "displacement [µm]".into(),
                    curves: vec![
                        Profile {
                            markers: false,
                            look: None,
                            label: "v".into(),
                            points: samples
                                .iter()
                                .map(|o| o.time_s)
                                .zip(v_shown.iter().map(micro))
                                .collect(),
                        },
                        Profile {
                            markers: false,
                            look: None,
                            label: "w".into(),
                            points: samples
                                .iter()
                                .map(|o| o.time_s)
                                .zip(w_shown.iter().map(micro))
                                .collect(),
                        },
                    ],
                },
                Panel {
                    title: if a.tap {
                        format!("Spectrum of {} v", first.name)
                    } else {
                        format!("Spectrum of {} v (second half)", first.name)
                    },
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
    // Newmark's average acceleration rings at (2/h)·atan(ωh/2): frequencies read from the
    // record are low by about (ωh)²/12
    let period_error = |f_hz: f64| {
        if exact {
            0.0
        } else {
            (std::f64::consts::TAU * f_hz * h).powi(2) / 12.0
        }
    };
    let at_node = format!(
        "{} (node {node}, x = {:.4} m)",
        first.name, rotor.nodes_m[node]
    );
    let tap = impulse.map(|i| {
        json!({
            "node": i.node,
            "position_m": rotor.nodes_m[i.node],
            "impulse_n_s": i.impulse_n_s,
            "pulse_duration_s": i.duration_s,
            "period_error_at_100_hz": period_error(100.0),
            "period_error_at_1000_hz": period_error(1000.0),
        })
    });
    if a.out.json {
        print_json(&json!({
            "model": label,
            "method": method,
            "duration_s": duration,
            "time_step_s": h,
            "steps": steps,
            "speed_rpm": [start_rpm, stop_rpm],
            "probe": first.name,
            "probe_node": node,
            "gravity": !a.no_gravity,
            "unbalance_kg_m": unbalance_kg_m,
            "damping_ratio": a.damping_ratio,
            "reduced_modes": a.reduced_modes,
            "cracks": rotor.cracks.len(),
            "tap": tap,
            "wall_s": wall,
            "max_amplitude_m": max_amp,
            "harmonics_v_m": harmonics.map(|h| json!({"1x": h[0], "2x": h[1], "3x": h[2]})),
            "final": last,
            "warnings": rotor.warnings,
        }));
        return Ok(());
    }
    // the CSV on standard output keeps it clean: the summary goes to standard error then
    let mut out: Box<dyn Write> = if a.out.csv.as_deref().is_some_and(is_stdout) {
        Box::new(std::io::stderr().lock())
    } else {
        Box::new(std::io::stdout().lock())
    };
    let _ = writeln!(
        out,
        "model: {label}\n{steps} steps of {h:e} s ({:.3} s wall with the set-up, {:.2} µs per step); speed {start_rpm}→{stop_rpm} rpm; \
         {} crack(s); gravity {}; unbalance {unbalance_kg_m} kg·m at {at_node}; damping ratio {}; {}",
        wall,
        wall / steps as f64 * 1e6,
        rotor.cracks.len(),
        if a.no_gravity { "off" } else { "on" },
        a.damping_ratio,
        if a.reduced_modes > 0 {
            format!(
                "Craig–Bampton reduced model with {} fixed-interface modes",
                a.reduced_modes
            )
        } else {
            "full finite-element model".to_string()
        }
    );
    if let Some(i) = impulse {
        let integration = if exact {
            "propagated exactly (matrix exponential of the time-invariant equations: no integrator \
             error in the frequencies)"
                .to_string()
        } else {
            format!(
                "integrated by Newmark, whose period error makes frequencies read from this record \
                 low by {:.1e} at 100 Hz, {:.1e} at 1 kHz (relative; --step sets it)",
                period_error(100.0),
                period_error(1000.0)
            )
        };
        let _ = writeln!(
            out,
            "tap: impulse ({:.4e}, {:.4e}) N·s along (Y, Z), a half-sine pulse of {} s from t = 0 at node {} \
             (x = {:.4} m); sensors {} and the bearings; {integration}",
            i.impulse_n_s[0],
            i.impulse_n_s[1],
            i.duration_s,
            i.node,
            rotor.nodes_m[i.node],
            first.name,
        );
    }
    let _ = writeln!(
        out,
        "largest displacement |(v, w)| at {}: {max_amp:.4e} m; final v = {:.4e} m, w = {:.4e} m",
        first.name, last.probe_displacement_m[0], last.probe_displacement_m[1]
    );
    if let Some(h) = harmonics {
        let _ = writeln!(
            out,
            "{} v, last half: 1X {:.4e} m, 2X {:.4e} m, 3X {:.4e} m",
            first.name, h[0], h[1], h[2]
        );
    }
    for w in &rotor.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
