//! `rotorcrack modal`: the modes at one speed.

use clap::Args;
use serde_json::json;

use rotorcrack::Result;
use rotorcrack::modal::{self, ModalOptions, frequency_parameter};

use super::common::*;

#[derive(Args)]
pub struct ModalArgs {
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

pub fn run(a: ModalArgs) -> Result<()> {
    check_speed_rpm("--speed-rpm", a.speed_rpm)?;
    let (file, label) = load(&a.model)?;
    let rotor = file.build()?;
    let res = modal::run(
        &rotor,
        &ModalOptions {
            speed_rad_s: a.speed_rpm * RAD_S_PER_RPM,
            modes: a.modes,
            solver: a.solver.into(),
        },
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
        "{:>4} {:>12} {:>13} {:>12} {:>10} {:>9} {:>9} {:>10}",
        "mode", "freq [Hz]", "freq [rad/s]", "log dec", "whirl", "index", "plane", "ϖ [-]"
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
