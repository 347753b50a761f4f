//! `rotorcrack identify`: fit one open crack (position and depth) to measured standstill
//! frequencies, with standard deviations and the alternatives the data cannot rule out.

use std::io::Write;
use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use rotorcrack::Result;
use rotorcrack::identify::{IdentifyOptions, Measurements, identify_one_crack};

use super::common::*;

#[derive(Args)]
pub struct IdentifyArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Measurement file (JSON: relative_std, cracked_hz, optional healthy_hz and speed_rpm).
    #[arg(long)]
    measured: PathBuf,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Draw the cost (log10 χ²) over position × depth with the estimate (black) and the
    /// alternatives (white) marked, to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(a: IdentifyArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    let measured = Measurements::from_path(&a.measured)?;
    let start = Instant::now();
    let id = identify_one_crack(&file, &measured, &IdentifyOptions::default())?;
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
                title: "log10 χ²".into(),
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
            }],
            path,
        )?;
    }
    if a.json {
        let mut doc = serde_json::to_value(&id).expect("plain data");
        doc["model"] = label.into();
        doc["wall_s"] = wall.into();
        print_json(&doc);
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
    let show = |out: &mut std::io::StdoutLock,
                what: &str,
                c: &rotorcrack::identify::CrackEstimate| {
        let flag = |ok: bool| if ok { "" } else { " (not identifiable)" };
        let _ = writeln!(
            out,
            "{what}: position {:.4} ± {:.4} of L{}, depth α/R {:.4} ± {:.4}{}, orientation: not identifiable \
             from the frequencies of one open crack",
            c.position,
            c.position_std,
            flag(c.identifiable.position),
            c.depth_ratio,
            c.depth_ratio_std,
            flag(c.identifiable.depth_ratio)
        );
    };
    show(&mut out, "crack", &id.cracks[0]);
    for alt in &id.alternatives {
        show(
            &mut out,
            &format!("alternative (residual RMS {:.3})", alt.residual_rms),
            &alt.cracks[0],
        );
    }
    let _ = writeln!(
        out,
        "{:>6} {:>14} {:>14}",
        "mode", "measured_hz", "fitted_hz"
    );
    for (i, (m, f)) in id.measured_hz.iter().zip(&id.fitted_hz).enumerate() {
        let _ = writeln!(out, "{:>6} {m:>14.5} {f:>14.5}", i + 1);
    }
    for w in &id.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    Ok(())
}
