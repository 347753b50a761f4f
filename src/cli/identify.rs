//! `rotorcrack identify`: fit one or two cracks (position, depth, optionally orientation) and
//! optionally a temperature rise to measured frequencies, with standard deviations and the
//! alternatives the data cannot rule out.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use indicatif::{ProgressBar, ProgressStyle};
use rotorcrack::analysis::identify::{self, CrackCount, IdentifyOptions, Measurements};
use rotorcrack::{Error, Result as RcResult};

use super::common::*;

#[derive(Args)]
pub struct IdentifyArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Measurement file (JSON): the minimal form (relative_std, cracked_hz, optional healthy_hz
    /// and speed_rpm), the full form (peaks[] with std_hz, plane or whirl, speed_rpm) or the
    /// output of `rotorcrack spectrum --json`.
    #[arg(long, required_unless_present_any = ["batch", "orders"], conflicts_with = "batch")]
    measured: Option<PathBuf>,
    /// Fit the crack (position, depth, orientation) and the unbalance to a run-up's or
    /// coast-down's order tracks instead (the file `rotorcrack track` writes, .json or .csv;
    /// MODEL is then the healthy rotor; the orientation is always fitted). With --measured as
    /// well, the standstill frequencies are fitted together with the orders (one crack for both).
    #[arg(long, conflicts_with_all = ["batch", "map", "plot", "html", "fit_temperature", "fit_orientation"])]
    orders: Option<PathBuf>,
    /// With --orders and --measured: the shaft angle at which the machine stood for the tap test
    /// [deg from the keyphasor mark], so that the crack's orientation there is known; without it
    /// the crack is taken fully open at standstill, as --measured alone takes it.
    #[arg(long, requires_all = ["measured", "orders"])]
    standstill_angle_deg: Option<f64>,
    /// With --orders: the highest order fitted (1X … this).
    #[arg(long, default_value_t = 3)]
    max_order: u32,
    /// With --orders: a lower bound of every vector's σ [m] (needed when the file's std_m are 0,
    /// e.g. tracks predicted by `rotorcrack orders`).
    #[arg(long, default_value_t = 0.0)]
    orders_std_m: f64,
    /// With --orders: the model's Rayleigh damping ratio at the first two bending frequencies
    /// (the start value with --fit-damping).
    #[arg(long, default_value_t = 0.0)]
    damping_ratio: f64,
    /// With --orders: fit one stiffness scale per bearing as well (bearings known to ~10 %).
    #[arg(long, requires = "orders")]
    fit_bearings: bool,
    /// With --orders: fit the damping ratio as well.
    #[arg(long, requires = "orders")]
    fit_damping: bool,
    /// With --orders: weight of each vector's change across its tracking window (the tracks'
    /// change_m) in its σ: a run-up lags the steady-state model by about that much (0: noise only).
    #[arg(long, default_value_t = rotorcrack::analysis::identify::orders::DEFAULT_CHANGE_WEIGHT, requires = "orders")]
    change_weight: f64,
    /// With --orders: use at most this many speeds, evenly picked (0: all).
    #[arg(long, default_value_t = 64)]
    max_speeds: usize,
    /// Identify every measurement file (*.json) in this folder, one result line each (with
    /// --json: one JSON document per line, JSON Lines); a file that fails is reported and the
    /// others are still done (the exit status is then 1).
    #[arg(long, conflicts_with_all = ["plot", "map", "html"])]
    batch: Option<PathBuf>,
    /// Number of cracks: 1, 2 or auto (0, 1 or 2 by the Bayesian information criterion).
    #[arg(long, default_value = "1")]
    cracks: String,
    /// Fit a uniform temperature rise together with the cracks (graded shafts).
    #[arg(long)]
    fit_temperature: bool,
    /// Fit each crack's orientation too (partly open cracks; identifiable only when the planes
    /// of the rotor differ or the crack is partly open).
    #[arg(long)]
    fit_orientation: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Draw the cost (log10 χ²) over position × depth with the estimate (black) and the
    /// alternatives (white) marked (with --map: the loss per element), to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// With --plot: draw about this many contour lines of log10 χ² on the cost map.
    #[arg(long, default_value_t = 0)]
    contours: usize,
    /// Write an interactive page (rotor drawing, misfit map with the estimate and its standard
    /// deviations, measured against fitted frequencies) to this .html file.
    #[arg(long, conflicts_with = "map")]
    html: Option<PathBuf>,
    /// Instead of fitting cracks, map the stiffness loss of every element in each plane (an
    /// L1-sparse fit by clarabel, λ by the discrepancy principle) and list the damaged places
    /// with the equivalent open-crack depth (standstill peaks).
    #[arg(long)]
    map: bool,
}

/// One JSON document of `result` with the model's name and the wall time \[s\] added.
fn print_with_model(result: &impl serde::Serialize, label: &str, wall_s: f64) {
    let mut doc = serde_json::to_value(result).expect("plain data");
    doc["model"] = label.into();
    doc["wall_s"] = wall_s.into();
    print_json(&doc);
}

/// The report's identification section, with each measured frequency's standard deviation.
pub fn identification_section(
    id: &identify::Identification,
    measured: &Measurements,
) -> RcResult<rotorcrack::report::Section> {
    let std_hz: Vec<f64> = measured
        .all_peaks()
        .iter()
        .map(|p| measured.std_of(p))
        .collect();
    rotorcrack::report::cracks::identification_section(id, &std_hz)
}

/// `identify --map`.
fn run_map(
    a: &IdentifyArgs,
    label: &str,
    rotor: &rotorcrack::model::rotor::Rotor,
    measured: &Measurements,
) -> RcResult<()> {
    let start = Instant::now();
    let map = identify::damage_map(rotor, measured, &identify::DamageMapOptions::default())?;
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = &a.plot {
        let stairs = |loss: &dyn Fn(&identify::damage_map::ElementLoss) -> f64| -> Vec<(f64, f64)> {
            map.elements
                .iter()
                .flat_map(|e| {
                    let (l, r) = (e.middle - 0.5 * e.length, e.middle + 0.5 * e.length);
                    [(l, loss(e)), (r, loss(e))]
                })
                .collect()
        };
        rotorcrack::plot::panels(
            vec![rotorcrack::plot::Panel {
                title: format!(
                    "stiffness loss per element ({} place{} flagged)",
                    map.places.len(),
                    if map.places.len() == 1 { "" } else { "s" }
                ),
                x_label: "position x/L [-]".into(),
                y_label: "stiffness loss [-]".into(),
                curves: vec![
                    rotorcrack::plot::Profile {
                        markers: false,
                        look: None,
                        label: "V plane (along Y)".into(),
                        points: stairs(&|e| e.loss_v),
                    },
                    rotorcrack::plot::Profile {
                        markers: false,
                        look: None,
                        label: "H plane (along Z)".into(),
                        points: stairs(&|e| e.loss_h),
                    },
                ],
            }],
            path,
        )?;
    }
    if a.json {
        print_with_model(&map, label, wall);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\ndamage map from {} standstill frequencies in {wall:.3} s: λ = {:.4e} ({}); \
         χ² {:.2} linear, {:.2} eigen-model, target {:.2}; {} linearisation(s)",
        map.frequencies,
        map.lambda,
        map.lambda_choice,
        map.chi2_linear,
        map.chi2,
        map.chi2_target,
        map.linearisations
    );
    let _ = writeln!(
        out,
        "{:>7} {:>7} {:>17} {:>17} {:>7}",
        "element", "x/L", "loss V ± std", "loss H ± std", "flagged"
    );
    for e in &map.elements {
        let _ = writeln!(
            out,
            "{:>7} {:>7.3} {:>8.4} ± {:<6.4} {:>8.4} ± {:<6.4} {:>7}",
            e.element,
            e.middle,
            e.loss_v,
            e.loss_v_std,
            e.loss_h,
            e.loss_h_std,
            if e.flagged { "*" } else { "" }
        );
    }
    if map.places.is_empty() {
        let _ = writeln!(out, "no damaged place: no loss stands above the noise");
    }
    for (i, p) in map.places.iter().enumerate() {
        let depth = match p.equivalent_depth_ratio {
            Some(d) => format!("{d:.3}"),
            None => "beyond 0.95".to_string(),
        };
        let _ = writeln!(
            out,
            "place {}: x/L {:.3} (elements {}–{}, {:.3}–{:.3} of L), largest loss {:.3}, added \
             flexibility V {:.3e} / H {:.3e} rad/(N m), equivalent open crack α/R {depth}",
            i + 1,
            p.position,
            p.elements.0,
            p.elements.1,
            p.extent.0,
            p.extent.1,
            p.largest_loss,
            p.added_flexibility_v_rad_per_n_m,
            p.added_flexibility_h_rad_per_n_m
        );
    }
    for w in &map.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

fn crack_count(text: &str) -> RcResult<CrackCount> {
    match text.trim() {
        "1" => Ok(CrackCount::One),
        "2" => Ok(CrackCount::Two),
        "auto" => Ok(CrackCount::Auto),
        other => Err(Error::invalid("--cracks", other, "expected 1, 2 or auto")),
    }
}

/// The measurement files of `folder`: its `*.json` files, sorted by name.
fn batch_files(folder: &std::path::Path) -> RcResult<Vec<PathBuf>> {
    let io = |e: std::io::Error| Error::Io {
        path: folder.display().to_string(),
        source: e,
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(folder)
        .map_err(io)?
        .map(|entry| entry.map(|e| e.path()))
        .collect::<std::io::Result<_>>()
        .map_err(io)?;
    files.retain(|p| {
        p.is_file()
            && p.extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("json"))
    });
    files.sort();
    if files.is_empty() {
        return Err(Error::invalid(
            "--batch",
            folder.display(),
            "the folder holds no measurement file (*.json)",
        ));
    }
    Ok(files)
}

/// An estimate with its standard deviation; a parameter the data do not determine gets no
/// number (the JSON keeps the fit's value).
fn value(identifiable: bool, v: f64, std: f64) -> String {
    if identifiable {
        format!("{v:.4} ± {std:.4}")
    } else {
        "not identifiable".to_string()
    }
}

/// One line of a batch's text output: the cracks found in `id`.
fn batch_line(id: &identify::Identification) -> String {
    if id.cracks.is_empty() {
        return format!("no crack (residual RMS {:.3})", id.residual_rms);
    }
    let cracks: Vec<String> = id
        .cracks
        .iter()
        .map(|c| {
            format!(
                "x/L {}, α/R {}",
                value(c.identifiable.position, c.position, c.position_std),
                value(c.identifiable.depth_ratio, c.depth_ratio, c.depth_ratio_std)
            )
        })
        .collect();
    format!(
        "{} (residual RMS {:.3})",
        cracks.join("; "),
        id.residual_rms
    )
}

/// `identify --batch DIR`.
fn run_batch(
    a: &IdentifyArgs,
    folder: &std::path::Path,
    label: &str,
    rotor: &rotorcrack::model::rotor::Rotor,
    options: &IdentifyOptions,
) -> RcResult<()> {
    let files = batch_files(folder)?;
    let bar = if a.quiet {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(files.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} files, {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    if !a.json {
        println!("model: {label}");
    }
    let mut failed = 0;
    for path in &files {
        let name = path.display().to_string();
        let start = Instant::now();
        let result = Measurements::from_path(path).and_then(|m| identify::run(rotor, &m, options));
        let wall = start.elapsed().as_secs_f64();
        let line = match (&result, a.json) {
            (Ok(id), true) => {
                let mut doc = serde_json::to_value(id).expect("plain data");
                doc["file"] = name.clone().into();
                doc["model"] = label.into();
                doc["wall_s"] = wall.into();
                serde_json::to_string(&doc).expect("plain data")
            }
            (Ok(id), false) => format!("{name}: {}", batch_line(id)),
            (Err(e), true) => {
                serde_json::json!({"file": name, "model": label, "error": e.to_string()})
                    .to_string()
            }
            (Err(e), false) => format!("{name}: error: {e}"),
        };
        failed += usize::from(result.is_err());
        bar.suspend(|| println!("{line}"));
        bar.inc(1);
    }
    bar.finish_and_clear();
    if failed > 0 {
        return Err(Error::invalid(
            "--batch",
            folder.display(),
            format!(
                "{failed} of {} measurement files failed (each is reported above)",
                files.len()
            ),
        ));
    }
    Ok(())
}

/// `identify --orders TRACKS`.
fn run_orders(
    a: &IdentifyArgs,
    path: &std::path::Path,
    label: &str,
    cracks: CrackCount,
) -> RcResult<()> {
    use rotorcrack::analysis::identify::orders::{self, OrderFitOptions};
    use rotorcrack::analysis::order_tracks::OrderTracks;
    let (file, _) = load(&a.model)?;
    let def = file.definition()?;
    let tracks = OrderTracks::read(path)?;
    let options = OrderFitOptions {
        max_order: a.max_order,
        damping_ratio: a.damping_ratio,
        cracks,
        std_floor_m: a.orders_std_m,
        change_weight: a.change_weight,
        fit_bearings: a.fit_bearings,
        fit_damping: a.fit_damping,
        max_speeds: a.max_speeds,
        frequencies: match &a.measured {
            Some(path) => Some(orders::StandstillFrequencies {
                measurements: Measurements::from_path(path)?,
                shaft_angle_rad: match a.standstill_angle_deg {
                    Some(deg) if !deg.is_finite() => {
                        return Err(Error::invalid(
                            "--standstill-angle-deg",
                            deg,
                            "must be finite",
                        ));
                    }
                    deg => deg.map(f64::to_radians),
                },
            }),
            None => None,
        },
        ..OrderFitOptions::default()
    };
    let start = Instant::now();
    let id = orders::run(&def, &tracks, &options).map_err(|e| match e {
        Error::InvalidParameter {
            field,
            value,
            reason,
        } if ["max_order", "std_floor_m", "cracks", "change_weight"].contains(&field.as_str()) => {
            Error::InvalidParameter {
                field: match field.as_str() {
                    "max_order" => "--max-order".into(),
                    "std_floor_m" => "--orders-std-m".into(),
                    "change_weight" => "--change-weight".into(),
                    _ => "--cracks".into(),
                },
                value,
                reason,
            }
        }
        other => other,
    })?;
    let wall = start.elapsed().as_secs_f64();
    if a.json {
        print_with_model(&id, label, wall);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\nfit to {} order vectors (orders 1..{}) at {} speeds from {}{} in {wall:.2} s \
         ({} model solves); χ² {:.1}, residual RMS {:.3}",
        (id.residuals - id.frequencies) / 2,
        a.max_order,
        id.speeds,
        path.display(),
        match &a.measured {
            Some(m) => format!(
                " and {} standstill frequencies from {}",
                id.frequencies,
                m.display()
            ),
            None => String::new(),
        },
        id.forward_solves,
        id.chi2,
        id.residual_rms
    );
    if id.cracks.is_empty() {
        let _ = writeln!(
            out,
            "no crack: the healthy rotor with its unbalance explains the data"
        );
    }
    for (i, c) in id.cracks.iter().enumerate() {
        let label = if id.cracks.len() > 1 {
            format!("crack {}", i + 1)
        } else {
            "crack".to_string()
        };
        let fine = |known: bool, v: f64, std: f64| {
            if known {
                format!("{v:.4} ± {std:.1e}")
            } else {
                "not identifiable".to_string()
            }
        };
        let _ = writeln!(
            out,
            "{label}: x/L {}, α/R {}, orientation {} (from the keyphasor mark at zero shaft angle)",
            fine(c.identifiable.position, c.position, c.position_std),
            fine(c.identifiable.depth_ratio, c.depth_ratio, c.depth_ratio_std),
            match (c.orientation_deg, c.orientation_deg_std) {
                (Some(t), Some(s)) => format!("{t:.2} ± {s:.1e} deg"),
                _ => "not identifiable".into(),
            }
        );
    }
    for u in &id.unbalance {
        let _ = writeln!(
            out,
            "unbalance at {}: {:.4e} kg·m at {:.1}° from the keyphasor mark",
            u.station, u.amount_kg_m, u.phase_deg
        );
    }
    for (b, (scale, std)) in id.bearing_scales.iter().enumerate() {
        let _ = writeln!(
            out,
            "bearing{} stiffness × {scale:.4} ± {std:.1e} (against the model file)",
            b + 1
        );
    }
    if let Some((zeta, std)) = id.damping_ratio {
        let _ = writeln!(out, "damping ratio {zeta:.5} ± {std:.1e}");
    }
    for alt in &id.alternatives {
        let cracks: Vec<String> = alt
            .cracks
            .iter()
            .map(|c| format!("x/L {:.4}, α/R {:.4}", c.position, c.depth_ratio))
            .collect();
        let _ = writeln!(
            out,
            "alternative within the 95 % χ² quantile: {} (χ² {:.1})",
            cracks.join("; "),
            alt.chi2
        );
    }
    for m in &id.model_selection {
        let _ = writeln!(
            out,
            "{} crack(s): χ² {:.1}, BIC {:.1}",
            m.cracks, m.chi2, m.bic
        );
    }
    let _ = writeln!(
        out,
        "standard deviations: the Cramér–Rao bound of these data at their stated noise"
    );
    for w in &id.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}

pub fn run(a: IdentifyArgs) -> RcResult<()> {
    let (file, label) = load(&a.model)?;
    let cracks = crack_count(&a.cracks)?;
    if let Some(path) = a.orders.clone() {
        return run_orders(&a, &path, &label, cracks);
    }
    let options = IdentifyOptions {
        cracks,
        fit_temperature: a.fit_temperature,
        fit_orientation: a.fit_orientation,
        ..IdentifyOptions::default()
    };
    if let Some(folder) = &a.batch {
        let rotor = file.build()?;
        return run_batch(&a, folder, &label, &rotor, &options);
    }
    let measured_path = a.measured.as_ref().ok_or_else(|| {
        Error::invalid(
            "--measured",
            "missing",
            "give --measured FILE or --batch DIR",
        )
    })?;
    let measured = Measurements::from_path(measured_path)?;
    let bar = if a.quiet || a.json || a.map {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(0);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} local fits, {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    let start = Instant::now();
    let rotor = file.build()?;
    if a.map {
        return run_map(&a, &label, &rotor, &measured);
    }
    let id = identify::run_with_progress(&rotor, &measured, &options, &|done, total| {
        bar.set_length(total as u64);
        bar.set_position(done as u64);
    })?;
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    if let Some(path) = &a.plot {
        let c = &id.cost_map;
        let marks = id
            .cracks
            .iter()
            .chain(id.alternatives.iter().flat_map(|alt| alt.cracks.iter()))
            .map(|k| (k.position, k.depth_ratio))
            .collect();
        rotorcrack::plot::heatmaps(
            vec![rotorcrack::plot::HeatPanel {
                title: "misfit of one crack at each grid point".into(),
                value_label: "log10 χ² [-]".into(),
                x_label: "crack position x/L [-]".into(),
                y_label: "depth ratio α/R [-]".into(),
                xs: c.positions.clone(),
                ys: c.depth_ratios.clone(),
                values: c
                    .chi2
                    .iter()
                    .map(|row| row.iter().map(|v| v.max(1e-300).log10()).collect())
                    .collect(),
                marks,
                contours: a.contours,
            }],
            path,
        )?;
    }
    if let Some(path) = &a.html {
        let section = identification_section(&id, &measured)?;
        write_html(path, "identify", &label, &rotor, vec![section])?;
    }
    if a.json {
        print_with_model(&id, &label, wall);
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\n{} frequencies fitted; {} forward solves in {wall:.2} s; residual RMS {:.3} \
         (≈ 1 when the noise is as stated)",
        id.measured_hz.len(),
        id.forward_solves,
        id.residual_rms
    );
    let fit_orientation = a.fit_orientation;
    let show = |out: &mut std::io::StdoutLock,
                what: &str,
                c: &rotorcrack::analysis::identify::CrackEstimate| {
        let orientation = match (c.orientation_deg, c.orientation_deg_std) {
            (Some(t), Some(s)) => format!("{t:.1} ± {s:.1}°"),
            _ if !fit_orientation => "180° (fully open; not fitted)".to_string(),
            _ => "not identifiable".to_string(),
        };
        let _ = writeln!(
            out,
            "{what}: position {} of L, depth α/R {}, orientation {orientation}",
            value(c.identifiable.position, c.position, c.position_std),
            value(c.identifiable.depth_ratio, c.depth_ratio, c.depth_ratio_std),
        );
    };
    if !id.map_starts.is_empty() {
        let at: Vec<String> = id
            .map_starts
            .iter()
            .map(|(x, d)| format!("{x:.3} L (α/R {d:.2})"))
            .collect();
        let _ = writeln!(
            out,
            "local fits started from the damage map's places at {} and the coarse grid",
            at.join(", ")
        );
    }
    if id.cracks.is_empty() {
        let _ = writeln!(out, "no crack: the healthy model explains the data best");
    }
    for (i, c) in id.cracks.iter().enumerate() {
        show(&mut out, &format!("crack {}", i + 1), c);
    }
    if let (Some(t), Some(s)) = (id.temperature_rise_k, id.temperature_rise_k_std) {
        let _ = writeln!(out, "temperature rise: {t:.1} ± {s:.1} K");
    }
    for alt in &id.alternatives {
        for (i, c) in alt.cracks.iter().enumerate() {
            show(
                &mut out,
                &format!(
                    "alternative (residual RMS {:.3}) crack {}",
                    alt.residual_rms,
                    i + 1
                ),
                c,
            );
        }
    }
    if id.model_selection.len() > 1 {
        for m in &id.model_selection {
            let _ = writeln!(
                out,
                "{} crack(s): χ² {:.3}, BIC {:.3}",
                m.cracks, m.chi2, m.bic
            );
        }
    }
    let _ = writeln!(
        out,
        "{:>6} {:>14} {:>14}",
        "peak", "measured_hz", "fitted_hz"
    );
    for (i, (m, f)) in id.measured_hz.iter().zip(&id.fitted_hz).enumerate() {
        let _ = writeln!(out, "{:>6} {m:>14.5} {f:>14.5}", i + 1);
    }
    for w in &id.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
