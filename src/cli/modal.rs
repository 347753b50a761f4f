//! `rotorcrack modal`: the modes at one speed.

use clap::Args;
use serde_json::json;

use rotorcrack::Result;
use rotorcrack::analysis::modal::{self, ModalOptions, frequency_parameter};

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
    /// normalised so that the largest translation is 1); without --json it is a usage error.
    #[arg(long, requires = "json")]
    shapes: bool,
    /// Draw each mode's deflected shaft, both planes, with the disks, bearings and cracks, to
    /// this .png or .svg file.
    #[arg(long)]
    plot_shapes: Option<std::path::PathBuf>,
    /// Write an interactive page (rotor drawing, modal table, animated mode shapes) to this
    /// .html file; it opens offline in any browser.
    #[arg(long)]
    html: Option<std::path::PathBuf>,
}

/// `--plot-shapes`: per mode, the shape's real part (the deflection when the largest
/// translation peaks) and its negated imaginary part (a quarter period later) in both planes.
fn plot_shapes(
    rotor: &rotorcrack::model::rotor::Rotor,
    res: &modal::ModalResult,
    speed_rpm: f64,
    path: &std::path::Path,
) -> Result<()> {
    use rotorcrack::plot::{Panel, Profile, RotorSketch};
    let x = &rotor.nodes_m;
    let panels = res
        .modes
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let along = |dof: usize, part: &dyn Fn(faer::c64) -> f64| Profile {
                markers: false,
                look: None,
                label: String::new(),
                points: x
                    .iter()
                    .zip(m.shape.chunks_exact(4))
                    .map(|(x, d)| (*x, part(d[dof])))
                    .collect(),
            };
            let named = |mut p: Profile, label: &str| {
                p.label = label.into();
                p
            };
            // a whirling mode's shape is complex: show it at t = 0 and a quarter period later
            let whirls = m
                .shape
                .chunks_exact(4)
                .any(|d| d[0].im.abs().max(d[1].im.abs()) > 1e-6);
            let kind = rotorcrack::report::modes::describe(m);
            Panel {
                title: if speed_rpm > 0.0 {
                    format!(
                        "mode {}: {:.2} Hz, {kind} ({speed_rpm} rpm)",
                        i + 1,
                        m.frequency_hz
                    )
                } else {
                    format!("mode {}: {:.2} Hz, {kind}", i + 1, m.frequency_hz)
                },
                x_label: "position x [m]".into(),
                y_label: "deflection [-] (largest 1)".into(),
                curves: if whirls {
                    vec![
                        named(along(0, &|z| z.re), "v (Y), t = 0"),
                        named(along(1, &|z| z.re), "w (Z), t = 0"),
                        named(along(0, &|z| -z.im), "v (Y), t = T/4"),
                        named(along(1, &|z| -z.im), "w (Z), t = T/4"),
                    ]
                } else {
                    // a planar mode: the shape is real, one instant says all
                    vec![
                        named(along(0, &|z| z.re), "v (Y)"),
                        named(along(1, &|z| z.re), "w (Z)"),
                    ]
                },
            }
        })
        .collect();
    let def = &rotor.definition;
    let sketch = RotorSketch {
        length_m: def.length_m,
        disks_m: rotor.disk_nodes.iter().map(|&n| x[n]).collect(),
        bearings_m: rotor.bearing_nodes.iter().map(|&n| x[n]).collect(),
        cracks_m: def.cracks.iter().map(|c| c.position_m).collect(),
    };
    rotorcrack::plot::mode_shapes(panels, &sketch, path)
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
    if let Some(path) = &a.plot_shapes {
        plot_shapes(&rotor, &res, a.speed_rpm, path)?;
    }
    if let Some(path) = &a.html {
        let section = rotorcrack::report::modes::section(&rotor, &res, res.modes.len())?;
        write_html(path, "modal", &label, &rotor, vec![section])?;
    }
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
            (Some(rotorcrack::analysis::modal::Plane::V), _) => "V".to_string(),
            (Some(rotorcrack::analysis::modal::Plane::H), _) => "H".to_string(),
            (Some(_), Some(deg)) => format!("{deg:.1}°"),
            _ => "-".to_string(),
        };
        println!(
            "{:>4} {:>12} {:>13} {:>12.4e} {:>10} {:>9.4} {:>9} {:>10.4}",
            i + 1,
            rotorcrack::units::readable_fixed(m.frequency_hz, 4),
            rotorcrack::units::readable_fixed(m.frequency_rad_s, 4),
            m.log_dec,
            format!("{:?}", m.whirl).to_lowercase(),
            m.whirl_index,
            plane,
            p
        );
    }
    for w in &res.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
