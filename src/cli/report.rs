//! `rotorcrack report`: the whole study of one model on one interactive page: the rotor, its
//! modes and mode shapes, the Campbell diagram and stability, the unbalance response, a crack
//! map and, given measurements, the identification.

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::identify::{self, IdentifyOptions, Measurements};
use rotorcrack::analysis::modal::{self, ModalOptions};
use rotorcrack::analysis::sweep::{self, SweepGrid};
use rotorcrack::analysis::unbalance::{self, UnbalanceOptions};
use rotorcrack::report::{self, Report};
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct ReportArgs {
    #[command(flatten)]
    model: ModelArg,
    /// The page to write (.html; opens offline in any browser).
    #[arg(long, default_value = "report.html")]
    html: PathBuf,
    /// Modes of the modal table, the mode shapes and the Campbell diagram.
    #[arg(long, default_value_t = 6)]
    modes: usize,
    /// Spin speed of the modal table and the mode shapes [rpm].
    #[arg(long, default_value_t = 0.0)]
    speed_rpm: f64,
    /// Speed grid of the Campbell diagram START:STOP:COUNT [rpm] [default: 61 speeds from 0
    /// to 30000 rpm, or to the end of the shortest bearing coefficient table].
    #[arg(long)]
    speeds_rpm: Option<String>,
    /// Excitation orders of the Campbell diagram, comma separated.
    #[arg(long, default_value = "1,2", value_delimiter = ',')]
    orders: Vec<f64>,
    /// Speed grid of the unbalance response START:STOP:COUNT or one value [rpm].
    #[arg(long, default_value = "500:15000:146")]
    unbalance_speeds_rpm: String,
    /// Unbalance m·e at the first disk (midspan without disks) [kg m].
    #[arg(long, default_value_t = 1e-4)]
    unbalance_kg_m: f64,
    /// Crack positions of the crack map START:STOP:COUNT or one value, fractions of the length.
    #[arg(long, default_value = "0.05:0.95:19")]
    crack_position: String,
    /// Depth ratios α/R of the crack map START:STOP:COUNT or one value [default: 8 depths from 0.1 to 0.8,
    /// or to 90 % of the thinnest wall of a hollow shaft, 1 − r_i/r_o].
    #[arg(long)]
    depth_ratio: Option<String>,
    /// Measurement file (as for `identify --measured`): adds the identification of one crack.
    #[arg(long)]
    measured: Option<PathBuf>,
}

pub fn run(a: ReportArgs) -> Result<()> {
    check_speed_rpm("--speed-rpm", a.speed_rpm)?;
    if a.modes == 0 {
        return Err(Error::invalid("--modes", 0, "ask for at least one mode"));
    }
    if !a.unbalance_kg_m.is_finite() {
        return Err(Error::invalid(
            "--unbalance-kg-m",
            a.unbalance_kg_m,
            "must be finite",
        ));
    }
    let unbalance_rpm = parse_range("--unbalance-speeds-rpm", &a.unbalance_speeds_rpm, 0.0)?;
    let positions = parse_range("--crack-position", &a.crack_position, 0.0)?;
    // read the measurements before the long analyses, so that a bad file fails at once
    let measured = a
        .measured
        .as_ref()
        .map(|p| Measurements::from_path(p))
        .transpose()?;
    let start = Instant::now();
    let (file, label) = load(&a.model)?;
    let model_rise = file.material.temperature_rise_k.unwrap_or(0.0);
    let rotor = file.build()?;
    let depth_ratios = match &a.depth_ratio {
        Some(text) => parse_range("--depth-ratio", text, 0.0)?,
        None => {
            // a crack may not reach the bore: stay inside the thinnest wall
            let wall = rotor
                .shaft
                .iter()
                .flat_map(|s| {
                    (0..2).map(|e| 1.0 - s.body.inner_diameter_m[e] / s.body.outer_diameter_m[e])
                })
                .fold(1.0f64, f64::min);
            let stop = 0.8f64.min(0.9 * wall);
            // eight even steps up to `stop` (0.1, 0.2, … 0.8 on a solid shaft)
            (1..=8).map(|i| stop * i as f64 / 8.0).collect()
        }
    };
    let campbell_rpm = match &a.speeds_rpm {
        Some(text) => parse_grid(text)?,
        None => rotorcrack::analysis::grid::default_campbell_speeds_rpm(&rotor).points(),
    };
    let name = short_label(&label);
    let mut page = Report::new(
        &format!("rotorcrack report: {name}"),
        &format!("model: {label}"),
    );
    page.push(report::rotor_drawing::section(&rotor, &name)?);

    let modes = modal::run(
        &rotor,
        &ModalOptions {
            speed_rad_s: a.speed_rpm * RAD_S_PER_RPM,
            modes: a.modes,
            solver: modal::Solver::Krylov,
        },
    )?;
    page.push(report::modes::section(&rotor, &modes, a.modes)?);

    let campbell = campbell::run(
        &rotor,
        &CampbellOptions {
            speeds_rad_s: campbell_rpm.iter().map(|s| s * RAD_S_PER_RPM).collect(),
            modes: a.modes,
            orders: a.orders.clone(),
            solver: modal::Solver::Krylov,
        },
    )?;
    page.push(report::campbell::section(&campbell, &a.orders)?);

    let options = UnbalanceOptions::at_reference_node(
        &rotor,
        unbalance_rpm.iter().map(|r| r * RAD_S_PER_RPM).collect(),
        a.unbalance_kg_m,
        0.0,
    );
    let node = options.unbalance[0].node;
    let response = unbalance::run(&rotor, &options)?;
    let at = response
        .stations
        .iter()
        .find(|s| s.node == node)
        .map(|s| format!("{} (node {node})", s.name))
        .unwrap_or_else(|| format!("node {node}"));
    page.push(report::response::unbalance_section(
        &response,
        a.unbalance_kg_m,
        &at,
    )?);

    let grid = SweepGrid {
        positions,
        depth_ratios,
        orientations_deg: vec![180.0],
        temperature_rises_k: vec![model_rise],
        modes: a.modes.min(3),
    };
    let map = sweep::run(&rotor, &grid)?;
    page.push(report::cracks::map_section(&map, &grid, 3)?);

    if let Some(m) = &measured {
        let id = identify::run(&rotor, m, &IdentifyOptions::default())?;
        page.push(super::identify::identification_section(&id, m)?);
    }
    page.write(&a.html)?;
    println!(
        "wrote {}: {} figures in {:.1} s (open it in any browser; it needs no network)",
        a.html.display(),
        page.figure_count(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}
