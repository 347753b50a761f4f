//! `rotorcrack track`: order tracking of measured (or simulated) signals: the 1X … KX vectors of
//! every displacement sensor against speed, with a noise estimate per point, as a tracks file.

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, ValueEnum};

use rotorcrack::analysis::order_tracks::{Direction, Sensor};
use rotorcrack::analysis::stations;
use rotorcrack::order_tracking::{
    Channel, Envelope, TrackingOptions, angle_from_keyphasor, angle_from_speed, channel_of_column,
    track,
};
use rotorcrack::{Error, Result};

use super::common::*;
use super::spectrum::read_signals;

#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AngleFrom {
    /// The `angle_rad` column if there is one, else the keyphasor column, else the speed.
    Auto,
    /// The `angle_rad` column (the shaft angle, unwrapped; 0 at the keyphasor mark).
    Angle,
    /// Pulses of the keyphasor column (one rising edge per revolution at the mark).
    Keyphasor,
    /// The `speed_rad_s` or `speed_rpm` column, integrated (angle 0 at the first sample).
    Speed,
}

#[derive(Args)]
pub struct TrackArgs {
    /// CSV of signals: a time column [s] first, then the columns `simulate --csv` writes
    /// (`angle_rad`, `speed_rad_s`, `<sensor>_v_m`, `<sensor>_w_m`, …) and/or a keyphasor
    /// column; uniform sampling.
    signals: PathBuf,
    /// Write the tracks to this file: JSON for `.json`, CSV for `.csv`.
    #[arg(short = 'o', long)]
    output: Option<PathBuf>,
    /// Highest order tracked.
    #[arg(long, default_value_t = 5)]
    orders: u32,
    /// Whole revolutions per window (more: less noise, coarser in speed).
    #[arg(long, default_value_t = 4)]
    revolutions: usize,
    /// How a vector may change inside a window: linear (default; a run-up's changing 1X does not
    /// leak into the other orders) or constant (the plain DFT over whole revolutions).
    #[arg(long, value_enum, default_value = "linear")]
    envelope: EnvelopeArg,
    /// Where the shaft angle comes from.
    #[arg(long, value_enum, default_value_t = AngleFrom::Auto)]
    angle_from: AngleFrom,
    /// Name of the keyphasor column.
    #[arg(long, default_value = "keyphasor")]
    keyphasor_column: String,
    /// Model whose stations give the sensors' axial positions (sensors named as its stations:
    /// disk1, bearing1, …; `default` for the embedded rotor).
    #[arg(long)]
    model: Option<String>,
    /// Draw Bode and polar plots of one sensor to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The sensor drawn by --plot (default: the first).
    #[arg(long)]
    plot_sensor: Option<String>,
    /// Orders drawn in --plot and --html.
    #[arg(long, default_value_t = 3)]
    plot_orders: u32,
    /// Draw the cascade (waterfall) of one channel to this .png or .svg file: the spectra of
    /// windows of 16 revolutions against speed, log10 amplitude as colour, up to 4× the top
    /// speed (the orders run along f = k·n/60).
    #[arg(long)]
    cascade: Option<PathBuf>,
    /// The channel drawn by --cascade (a column name, default the first displacement column).
    #[arg(long)]
    cascade_column: Option<String>,
    /// Write an interactive page (Bode plots of every sensor, polar plot) to this .html file.
    #[arg(long)]
    html: Option<PathBuf>,
    /// Print the tracks file as JSON instead of a table.
    #[arg(long)]
    json: bool,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum EnvelopeArg {
    Linear,
    Constant,
}

pub fn run(a: TrackArgs) -> Result<()> {
    let signals = read_signals(&a.signals)?;
    let n = signals.columns.first().map_or(0, |c| c.len());
    let time: Vec<f64> = (0..n).map(|i| i as f64 * signals.dt).collect();
    let column = |name: &str| {
        signals
            .names
            .iter()
            .position(|c| c.trim().eq_ignore_ascii_case(name))
            .map(|i| &signals.columns[i])
    };
    let speed = || -> Option<Vec<f64>> {
        column("speed_rad_s")
            .cloned()
            .or_else(|| column("speed_rpm").map(|c| c.iter().map(|r| r * RAD_S_PER_RPM).collect()))
    };
    let missing = |what: &str| {
        Error::invalid(
            "--angle-from",
            what.to_string(),
            format!("{} has no such column", a.signals.display()),
        )
    };
    let (angle, how) = match a.angle_from {
        AngleFrom::Angle => (
            column("angle_rad")
                .ok_or_else(|| missing("angle (angle_rad)"))?
                .clone(),
            "shaft angle column",
        ),
        AngleFrom::Keyphasor => (
            angle_from_keyphasor(
                &time,
                column(&a.keyphasor_column).ok_or_else(|| missing("keyphasor"))?,
            )?,
            "keyphasor pulses",
        ),
        AngleFrom::Speed => (
            angle_from_speed(
                &time,
                &speed().ok_or_else(|| missing("speed (speed_rad_s or speed_rpm)"))?,
            ),
            "integrated speed",
        ),
        AngleFrom::Auto => {
            if let Some(c) = column("angle_rad") {
                (c.clone(), "shaft angle column")
            } else if let Some(k) = column(&a.keyphasor_column) {
                (angle_from_keyphasor(&time, k)?, "keyphasor pulses")
            } else if let Some(s) = speed() {
                (angle_from_speed(&time, &s), "integrated speed")
            } else {
                return Err(Error::invalid(
                    "signals",
                    a.signals.display(),
                    format!(
                        "need a shaft angle: an `angle_rad`, `{}`, `speed_rad_s` or `speed_rpm` column",
                        a.keyphasor_column
                    ),
                ));
            }
        }
    };
    let channels: Vec<Channel> = signals
        .names
        .iter()
        .zip(&signals.columns)
        .filter_map(|(name, c)| {
            channel_of_column(name).map(|(sensor, direction)| Channel {
                sensor,
                direction,
                samples_m: c.clone(),
            })
        })
        .collect();
    let mut sensors = Vec::new();
    if let Some(m) = &a.model {
        let arg = if m == "default" {
            None
        } else {
            Some(PathBuf::from(m))
        };
        let (file, _) = load_model_path(arg)?;
        let rotor = file.build()?;
        for st in stations::named(&rotor) {
            sensors.push(Sensor {
                name: st.name.clone(),
                position_m: Some(rotor.nodes_m[st.node]),
            });
        }
    }
    let options = TrackingOptions {
        revolutions: a.revolutions,
        max_order: a.orders,
        envelope: match a.envelope {
            EnvelopeArg::Linear => Envelope::Linear,
            EnvelopeArg::Constant => Envelope::Constant,
        },
    };
    let tracks = track(
        &time,
        &angle,
        &channels,
        &options,
        sensors,
        &format!(
            "order tracking of {} ({how}, {} revolution(s) per window)",
            a.signals.display(),
            a.revolutions
        ),
    )
    .map_err(|e| match e {
        Error::InvalidParameter {
            field,
            value,
            reason,
        } if field == "revolutions" || field == "max_order" => Error::InvalidParameter {
            field: if field == "revolutions" {
                "--revolutions".into()
            } else {
                "--orders".into()
            },
            value,
            reason,
        },
        other => other,
    })?;
    if let Some(path) = &a.output {
        write_text(path, &tracks.text_for(path))?;
    }
    let first = a
        .plot_sensor
        .clone()
        .or_else(|| tracks.sensors.first().map(|s| s.name.clone()))
        .unwrap_or_default();
    if let Some(path) = &a.plot {
        if tracks.sensor(&first).is_none() {
            return Err(Error::invalid(
                "--plot-sensor",
                &first,
                format!(
                    "the signals have the sensors {}",
                    tracks
                        .sensors
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        rotorcrack::plot::order_tracks(
            &tracks,
            &first,
            a.plot_orders,
            &format!("Order tracks at {first}"),
            path,
        )?;
    }
    if let Some(path) = &a.cascade {
        let (name, samples) = match &a.cascade_column {
            Some(c) => (
                c.clone(),
                column(c).ok_or_else(|| {
                    Error::invalid(
                        "--cascade-column",
                        c,
                        format!("{} has no such column", a.signals.display()),
                    )
                })?,
            ),
            None => signals
                .names
                .iter()
                .zip(&signals.columns)
                .find(|(n, _)| channel_of_column(n).is_some())
                .map(|(n, c)| (n.clone(), c))
                .ok_or_else(|| {
                    Error::invalid("--cascade", "no displacement column", "nothing to draw")
                })?,
        };
        let top_rpm = tracks
            .points
            .iter()
            .map(|p| p.speed_rpm)
            .fold(0.0, f64::max);
        let c = rotorcrack::order_tracking::cascade(
            &time,
            &angle,
            samples,
            16,
            400,
            4.0 * top_rpm / 60.0,
        )?;
        let peak = c
            .amplitudes
            .iter()
            .flatten()
            .fold(0.0f64, |m, v| m.max(*v))
            .max(1e-300);
        let values: Vec<Vec<f64>> = c
            .amplitudes
            .iter()
            .map(|row| row.iter().map(|v| v.max(peak * 1e-4).log10()).collect())
            .collect();
        rotorcrack::plot::heatmaps(
            vec![rotorcrack::plot::HeatPanel {
                title: format!("Cascade of {name}: spectra of 16-revolution windows"),
                x_label: "frequency [Hz]".into(),
                y_label: "speed [rpm]".into(),
                xs: c.frequencies_hz,
                ys: c.speeds_rpm,
                values,
                value_label: "log10 amplitude [m] (0-pk)".into(),
                marks: Vec::new(),
                contours: 0,
            }],
            path,
        )?;
    }
    if let Some(path) = &a.html {
        let mut page = rotorcrack::report::Report::new(
            "rotorcrack track",
            &format!("signals: {}", a.signals.display()),
        );
        page.push(rotorcrack::report::orders::section(
            &tracks,
            a.plot_orders,
            "Order tracks",
        )?);
        page.write(path)?;
    }
    if a.json {
        print_json(&serde_json::to_value(&tracks).expect("tracks serialise"));
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let windows = tracks
        .series(&first, Direction::V, 1)
        .len()
        .max(tracks.series(&first, Direction::W, 1).len());
    let _ = writeln!(
        out,
        "{}\n{} sensor(s), orders 1..{}, {windows} windows; kX = A cos(kφ + phase), φ from the keyphasor \
         mark; A [m] zero to peak, std per vector part",
        tracks.source,
        tracks.sensors.len(),
        a.orders
    );
    let direction = if tracks.series(&first, Direction::V, 1).is_empty() {
        Direction::W
    } else {
        Direction::V
    };
    let _ = writeln!(
        out,
        "{:>10} {:>12} {:>8} {:>10} {:>12} {:>8} {:>10}   ({first} {})",
        "speed_rpm",
        "1X [m]",
        "ph [deg]",
        "std [m]",
        "2X [m]",
        "ph [deg]",
        "std [m]",
        direction.name()
    );
    let one = tracks.series(&first, direction, 1);
    let two = tracks.series(&first, direction, 2);
    let step = (one.len() / 24).max(1);
    for (i, (p1, p2)) in one
        .iter()
        .zip(
            two.iter()
                .chain(std::iter::repeat(&(0.0, faer::c64::new(0.0, 0.0), 0.0))),
        )
        .enumerate()
    {
        if i % step != 0 && i + 1 != one.len() {
            continue;
        }
        let _ = writeln!(
            out,
            "{:>10.1} {:>12.4e} {:>8.2} {:>10.2e} {:>12.4e} {:>8.2} {:>10.2e}",
            p1.0,
            p1.1.norm(),
            p1.1.arg().to_degrees(),
            p1.2,
            p2.1.norm(),
            p2.1.arg().to_degrees(),
            p2.2
        );
    }
    if step > 1 {
        let _ = writeln!(
            out,
            "(every {step}th window shown; -o FILE for every sensor and order)"
        );
    }
    Ok(())
}
