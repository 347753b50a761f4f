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
}

pub fn run(a: IdentifyArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    let measured = Measurements::from_path(&a.measured)?;
    let start = Instant::now();
    let id = identify_one_crack(&file, &measured, &IdentifyOptions::default())?;
    let wall = start.elapsed().as_secs_f64();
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
