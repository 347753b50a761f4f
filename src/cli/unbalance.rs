//! `rotorcrack unbalance`: steady unbalance response against speed (frequency domain), a Bode
//! plot of the disk and bearing amplitudes.

use std::io::Write;

use clap::Args;
use serde_json::json;

use rotorcrack::analysis::unbalance::{self, Phasor, UnbalanceOptions};
use rotorcrack::plot::{self, Panel, Profile};
use rotorcrack::{Error, Result};

use super::common::*;

#[derive(Args)]
pub struct UnbalanceArgs {
    #[command(flatten)]
    model: ModelArg,
    #[command(flatten)]
    out: OutputArgs,
    /// Speed grid START:STOP:COUNT or one value [rpm].
    #[arg(long, default_value_t = rotorcrack::analysis::grid::UNBALANCE_SPEEDS_RPM)]
    speeds_rpm: rotorcrack::analysis::grid::Grid,
    /// Unbalance m·e at the first disk (midspan without disks) [kg m].
    #[arg(long, default_value_t = 1e-4)]
    unbalance_kg_m: f64,
    /// Put the unbalance on this disk instead (1 = the first disk of the model).
    #[arg(long)]
    unbalance_disk: Option<usize>,
    /// Also report the response at this mesh node (0 = the left end; repeat for several).
    #[arg(long)]
    at_node: Vec<usize>,
    /// Rayleigh damping ratio fitted at the first two bending frequencies; overrides the model
    /// file's [damping] section (0: that section, else the bearings' damping only).
    #[arg(long, default_value_t = 0.0)]
    damping_ratio: f64,
}

pub fn run(a: UnbalanceArgs) -> Result<()> {
    let speeds_rpm = a.speeds_rpm.points();
    if !a.unbalance_kg_m.is_finite() {
        return Err(Error::invalid(
            "--unbalance-kg-m",
            a.unbalance_kg_m,
            "must be finite",
        ));
    }
    let (file, label) = load(&a.model)?;
    super::timings::mark("read model");
    let rotor = file.build()?;
    super::timings::mark("build rotor");
    let mut options = UnbalanceOptions::at_reference_node(
        &rotor,
        speeds_rpm.iter().map(|r| r * RAD_S_PER_RPM).collect(),
        a.unbalance_kg_m,
        a.damping_ratio,
    );
    if let Some(k) = a.unbalance_disk {
        options.unbalance[0].node = match k.checked_sub(1).and_then(|i| rotor.disk_nodes.get(i)) {
            Some(&n) => n,
            None => {
                return Err(Error::invalid(
                    "--unbalance-disk",
                    k,
                    format!(
                        "the model has {} disk(s), numbered from 1",
                        rotor.disk_nodes.len()
                    ),
                ));
            }
        };
    }
    for &n in &a.at_node {
        if n >= rotor.node_count() {
            return Err(Error::invalid(
                "--at-node",
                n,
                format!("the mesh has nodes 0..{}", rotor.node_count() - 1),
            ));
        }
    }
    options.extra_nodes = a.at_node.clone();
    let node = options.unbalance[0].node;
    let result = unbalance::run(&rotor, &options)?;
    super::timings::mark("solve");
    let stations: Vec<(String, usize, Option<usize>)> = result
        .stations
        .iter()
        .map(|s| (s.name.clone(), s.node, s.bearing))
        .collect();
    // stations are named: node numbers move when a crack adds a node
    let at = match stations.iter().find(|(_, n, _)| *n == node) {
        Some((name, n, _)) => format!("{name} (node {n})"),
        None => format!("node {node}"),
    };
    // rows[speed][station] = (v, w, force v, force w)
    let rows: Vec<Vec<[Phasor; 4]>> = result
        .response
        .iter()
        .map(|row| {
            row.iter()
                .map(|r| [r.v, r.w, r.force_v, r.force_w])
                .collect()
        })
        .collect();
    if let Some(path) = &a.out.csv {
        let text = rotorcrack::analysis::columns::to_csv(&result.columns(&speeds_rpm));
        write_text(path, &text)?;
    }
    if let Some(path) = &a.out.plot {
        let curve = |k: usize, which: usize, f: &dyn Fn(&Phasor) -> f64| Profile {
            markers: false,
            look: None,
            label: format!("{} {}", stations[k].0, ["v", "w"][which]),
            points: speeds_rpm
                .iter()
                .zip(&rows)
                .map(|(s, r)| (*s, f(&r[k][which])))
                .collect(),
        };
        let amp = |p: &Phasor| p.amplitude.max(1e-30).log10();
        let phase = |p: &Phasor| p.phase_deg;
        let mut amplitude_curves = Vec::new();
        let mut phase_curves = Vec::new();
        for k in 0..stations.len() {
            for which in 0..2 {
                amplitude_curves.push(curve(k, which, &amp));
                if k == 0 {
                    let mut c = curve(k, which, &phase);
                    // a continuous phase lag, not jumps at ±180°
                    let mut phases: Vec<f64> = c.points.iter().map(|p| p.1).collect();
                    unbalance::unwrap_phase_deg(&mut phases);
                    for (p, unwrapped) in c.points.iter_mut().zip(phases) {
                        p.1 = unwrapped;
                    }
                    phase_curves.push(c);
                }
            }
        }
        plot::panels(
            vec![
                Panel {
                    title: format!("Unbalance response, {} kg·m at {at}", a.unbalance_kg_m),
                    x_label: "speed [rpm]".into(),
                    y_label: "log10 amplitude [m]".into(),
                    curves: amplitude_curves,
                },
                Panel {
                    title: format!("Phase at {}", stations[0].0),
                    x_label: "speed [rpm]".into(),
                    y_label: "phase [deg]".into(),
                    curves: phase_curves,
                },
            ],
            path,
        )?;
    }
    if let Some(path) = &a.out.html {
        let section =
            rotorcrack::report::response::unbalance_section(&result, a.unbalance_kg_m, &at)?;
        write_html(path, "unbalance", &label, &rotor, vec![section])?;
    }
    if a.out.json {
        let points: Vec<_> = speeds_rpm
            .iter()
            .zip(&rows)
            .map(|(rpm, row)| {
                let st: Vec<_> = stations
                    .iter()
                    .zip(row)
                    .map(|((name, n, b), p)| {
                        let mut o = json!({"name": name, "node": n,
                            "v": {"amplitude_m": p[0].amplitude, "phase_deg": p[0].phase_deg},
                            "w": {"amplitude_m": p[1].amplitude, "phase_deg": p[1].phase_deg}});
                        if b.is_some() {
                            o["force_v"] =
                                json!({"amplitude_n": p[2].amplitude, "phase_deg": p[2].phase_deg});
                            o["force_w"] =
                                json!({"amplitude_n": p[3].amplitude, "phase_deg": p[3].phase_deg});
                        }
                        o
                    })
                    .collect();
                json!({"speed_rpm": rpm, "stations": st})
            })
            .collect();
        print_json(&json!({
            "model": label, "unbalance_kg_m": a.unbalance_kg_m, "unbalance_node": node,
            "damping_ratio": a.damping_ratio, "points": points, "warnings": result.warnings,
        }));
        return Ok(());
    }
    if a.out.csv.as_deref().is_some_and(super::common::is_stdout) {
        // the CSV on standard output stands alone
        for w in &result.warnings {
            eprintln!("warning: {w}");
        }
        return Ok(());
    }
    // one buffer for the table: standard output flushes at every line otherwise (a write
    // call per speed)
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    let _ = writeln!(
        out,
        "model: {label}\nunbalance {} kg·m at {at}; damping ratio {}; amplitude [m] and phase [deg]; \
         v(t) = A cos(Ωt + φ)",
        a.unbalance_kg_m, a.damping_ratio
    );
    let name0 = &stations[0].0;
    let _ = writeln!(
        out,
        "{:>10} {:>12} {:>9} {:>12} {:>9} {:>14}",
        "speed_rpm",
        format!("{name0}_v"),
        "phase",
        format!("{name0}_w"),
        "phase",
        "max bearing F"
    );
    for (rpm, row) in speeds_rpm.iter().zip(&rows) {
        let fmax = stations
            .iter()
            .zip(row)
            .filter(|((_, _, b), _)| b.is_some())
            .map(|(_, p)| p[2].amplitude.max(p[3].amplitude))
            .fold(0.0, f64::max);
        let _ = writeln!(
            out,
            "{rpm:>10.1} {:>12.4e} {:>9.2} {:>12.4e} {:>9.2} {:>12.4e} N",
            row[0][0].amplitude,
            row[0][0].phase_deg,
            row[0][1].amplitude,
            row[0][1].phase_deg,
            fmax
        );
    }
    let _ = out.flush();
    drop(out);
    for w in &result.warnings {
        eprintln!("warning: {w}");
    }
    Ok(())
}
