//! `rotorcrack sweep`: crack maps, the lowest natural frequencies (ratio to the rotor without the
//! crack) over a grid of crack positions, depths, orientations and temperature rises.

use std::io::Write;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;

use rotorcrack::analysis::sweep::{self, SweepGrid};
use rotorcrack::plot::{self, HeatPanel, subscript};
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct SweepArgs {
    #[command(flatten)]
    model: ModelArg,
    #[command(flatten)]
    out: OutputArgs,
    /// Crack positions START:STOP:COUNT or one value, fractions of the length in (0, 1).
    #[arg(long, default_value = "0.05:0.95:19")]
    crack_position: String,
    /// Depth ratios α/R START:STOP:COUNT or one value in [0, 0.95].
    #[arg(long, default_value = "0.1:0.8:8")]
    depth_ratio: String,
    /// Orientations θ START:STOP:COUNT or one value [deg] (default: the fully open 180°).
    #[arg(long)]
    orientation_deg: Option<String>,
    /// Temperature rises START:STOP:COUNT or one value [K] (graded shafts; default: the model's).
    #[arg(long)]
    temperature_rise_k: Option<String>,
    /// Lowest modes to report.
    #[arg(long, default_value_t = 4)]
    modes: usize,
    /// With --plot: draw about this many contour lines at round ratios on each map.
    #[arg(long, default_value_t = 0)]
    contours: usize,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn grid_or(flag: &str, text: Option<&str>, min: f64, default: f64) -> Result<Vec<f64>> {
    match text {
        Some(t) => parse_range(flag, t, min),
        None => Ok(vec![default]),
    }
}

pub fn run(a: SweepArgs) -> Result<()> {
    let positions = parse_range("--crack-position", &a.crack_position, 0.0)?;
    let depth_ratios = parse_range("--depth-ratio", &a.depth_ratio, 0.0)?;
    let orientations_deg = grid_or(
        "--orientation-deg",
        a.orientation_deg.as_deref(),
        f64::MIN,
        180.0,
    )?;
    let (file, label) = load(&a.model)?;
    let model_rise = file.material.temperature_rise_k.unwrap_or(0.0);
    let temperature_rises_k = grid_or(
        "--temperature-rise-k",
        a.temperature_rise_k.as_deref(),
        -299.0,
        model_rise,
    )?;
    if a.modes == 0 {
        return Err(Error::invalid("--modes", 0, "ask for at least one mode"));
    }
    let grid = SweepGrid {
        positions,
        depth_ratios,
        orientations_deg,
        temperature_rises_k,
        modes: a.modes,
    };
    let total = grid.positions.len()
        * grid.depth_ratios.len()
        * grid.orientations_deg.len()
        * grid.temperature_rises_k.len();
    let bar = if a.quiet || a.out.json {
        ProgressBar::hidden()
    } else {
        let b = ProgressBar::new(total as u64);
        b.set_style(
            ProgressStyle::with_template("{bar:40} {pos}/{len} grid points, {eta} left")
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        b
    };
    let start = Instant::now();
    let rotor = file.build()?;
    let map = sweep::run_with_progress(&rotor, &grid, &|done, _| bar.set_position(done as u64))?;
    let wall = start.elapsed().as_secs_f64();
    bar.finish_and_clear();
    if let Some(path) = &a.out.csv {
        let mut text = String::from("position,depth_ratio,orientation_deg,temperature_rise_k");
        for m in 1..=a.modes {
            text.push_str(&format!(",ratio_{m}"));
        }
        for m in 1..=a.modes {
            text.push_str(&format!(",frequency_hz_{m}"));
        }
        text.push('\n');
        for p in &map.points {
            text.push_str(&format!(
                "{},{},{},{}",
                p.position, p.depth_ratio, p.orientation_deg, p.temperature_rise_k
            ));
            for r in &p.ratios {
                text.push_str(&format!(",{r:?}"));
            }
            for f in &p.frequencies_hz {
                text.push_str(&format!(",{f:?}"));
            }
            text.push('\n');
        }
        write_text(path, &text)?;
    }
    if let Some(path) = &a.out.plot {
        let (nx, ny) = (grid.positions.len(), grid.depth_ratios.len());
        let panels = (0..a.modes.min(4))
            .map(|m| HeatPanel {
                title: format!("mode {}: frequency ratio", m + 1),
                value_label: format!("ω{0} / ω{0} healthy [-]", subscript(m + 1)),
                x_label: "crack position x/L [-]".into(),
                y_label: "depth ratio α/R [-]".into(),
                xs: grid.positions.clone(),
                ys: grid.depth_ratios.clone(),
                values: (0..ny)
                    .map(|j| (0..nx).map(|i| map.points[j * nx + i].ratios[m]).collect())
                    .collect(),
                marks: Vec::new(),
                contours: a.contours,
            })
            .collect();
        plot::heatmaps(panels, path)?;
    }
    if let Some(path) = &a.out.html {
        let section = rotorcrack::report::cracks::map_section(&map, &grid, a.modes.min(4))?;
        write_html(path, "sweep", &label, &rotor, vec![section])?;
    }
    if a.out.json {
        print_json(&json!({
            "model": label,
            "modes": a.modes,
            "healthy_hz": map.healthy_hz,
            "temperature_rises_k": grid.temperature_rises_k,
            "points": map.points,
            "grid_points": total,
            "wall_s": wall,
        }));
        return Ok(());
    }
    if a.out.csv.as_deref().is_some_and(super::common::is_stdout) {
        // the CSV on standard output stands alone
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    let _ = writeln!(
        out,
        "model: {label}\n{total} grid points in {wall:.2} s ({:.0} per second, {} threads)",
        total as f64 / wall,
        rayon::current_num_threads()
    );
    for (t, h) in grid.temperature_rises_k.iter().zip(&map.healthy_hz) {
        let list: Vec<String> = h.iter().map(|f| format!("{f:.4}")).collect();
        let _ = writeln!(
            out,
            "without the crack (ΔT = {t} K): {} Hz",
            list.join(", ")
        );
    }
    let _ = write!(
        out,
        "{:>9} {:>7} {:>8} {:>7}",
        "position", "depth", "θ [deg]", "ΔT [K]"
    );
    for m in 1..=a.modes {
        let _ = write!(out, " {:>10}", format!("ratio_{m}"));
    }
    let _ = writeln!(out);
    for p in &map.points {
        let _ = write!(
            out,
            "{:>9.4} {:>7.3} {:>8.1} {:>7.1}",
            p.position, p.depth_ratio, p.orientation_deg, p.temperature_rise_k
        );
        for r in &p.ratios {
            let _ = write!(out, " {r:>10.6}");
        }
        let _ = writeln!(out);
    }
    Ok(())
}
