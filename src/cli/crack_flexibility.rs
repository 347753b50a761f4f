//! `rotorcrack lfc`: nondimensional crack flexibility coefficients.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use rotorcrack::plot;
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct LfcArgs {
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
    /// Sweep the depth START:STOP:COUNT or one value for each of --gradient-indices (paper Fig. 3a).
    #[arg(long)]
    sweep_depth: Option<String>,
    /// Sweep θ START:STOP:COUNT or one value [deg] for each of --temperature-rises-k (paper Fig. 3b).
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
pub enum PlaneArg {
    Stress,
    Strain,
}

fn c_bar_json(c: &rotorcrack::crack::flexibility::CrackCompliance) -> serde_json::Value {
    json!({"c11": c.c11, "c22": c.c22, "c33": c.c33, "c34": c.c34, "c44": c.c44})
}

pub fn run(a: LfcArgs) -> Result<()> {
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
        write_text(path, &out)?;
    }
    if let Some(path) = &a.plot {
        let curves = |pick: fn(&rotorcrack::crack::flexibility::CrackCompliance) -> f64| {
            let mut labels: Vec<String> = sweep.iter().map(|s| s.0.clone()).collect();
            labels.dedup();
            labels
                .into_iter()
                .map(|l| plot::Profile {
                    markers: false,
                    look: None,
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
                    title: "C̄₁₁ (shear force along η), nondimensional".into(),
                    x_label: x_label.into(),
                    y_label: "π E(SS) R · C₁₁ [-]".into(),
                    curves: curves(|c| c.c11),
                },
                plot::Panel {
                    title: "C̄₄₄ (opening moment about ξ), nondimensional".into(),
                    x_label: x_label.into(),
                    y_label: "π E(SS) R³ · C₄₄ [-]".into(),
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
