//! Seed a crack in the default rotor, ring the rotor down after a kick at the disk with the
//! time-domain core, pick the resonance peaks of the disk's v and w signals, identify the crack
//! from them and print the truth against the estimate.
//!
//! `cargo run --release --example identify_from_spectrum`

use rotorcrack::analysis::identify::{self, IdentifyOptions, Measurements};
use rotorcrack::analysis::transient::ring_down::RingDown;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::signal::PeakOptions;

fn main() -> rotorcrack::Result<()> {
    // the default rotor with its disk off midspan, so that the two sides are told apart
    let mut file = ModelFile::default_model();
    file.disks[0].position = Some(0.4);
    let (position, depth_ratio) = (0.3, 0.6);
    let mut def = file.definition()?;
    def.cracks.push(CrackDefinition {
        position_m: position * def.length_m,
        depth_ratio,
        orientation_rad: std::f64::consts::PI, // open (a notch at standstill)
    });
    def.crack_model.breathing = rotorcrack::crack::breathing::BreathingLaw::Open;
    let rotor = Rotor::new(def)?;

    // kick at the disk, then 8 s of free decay with 0.02 % damping, sampled at 2.5 kHz
    let test = RingDown::default();
    let signals = test.run(&rotor)?;

    // peaks of each signal, as `rotorcrack spectrum --json` would print them; the integrator's
    // own period error is taken out (a real measurement has none)
    let options = PeakOptions {
        min_relative: 1e-3,
        min_frequency_hz: 10.0,
        max_peaks: 4,
    };
    let measured = Measurements::from_sensor_peaks(&test.sensor_peaks(&signals, &options)?);
    println!("peaks (Hz, plane):");
    for p in &measured.peaks {
        println!(
            "  {:>10.4} ± {:.4}  {:?}",
            p.cracked_hz,
            p.std_hz.unwrap_or(0.0),
            p.plane
        );
    }

    let id = identify::run(&file.build()?, &measured, &IdentifyOptions::default())?;
    let c = &id.cracks[0];
    println!(
        "truth:    position {position:.4} L, depth α/R {depth_ratio:.4}\n\
         estimate: position {:.4} ± {:.4} L, depth α/R {:.4} ± {:.4} \
         (residual RMS {:.2}, {} eigen-solves)",
        c.position,
        c.position_std,
        c.depth_ratio,
        c.depth_ratio_std,
        id.residual_rms,
        id.forward_solves
    );
    for a in &id.alternatives {
        println!(
            "alternative: position {:.4}, depth {:.4} (residual RMS {:.2})",
            a.cracks[0].position, a.cracks[0].depth_ratio, a.residual_rms
        );
    }
    Ok(())
}
