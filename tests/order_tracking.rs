//! Order tracking (`rotorcrack::order_tracking`) of the time core's run-up signals against the
//! harmonic balance of the same rotor at the windows' speeds: a slow run-up is a sequence of
//! periodic steady states, so the tracked 1X, 2X and 3X vectors are the balance's.

use faer::c64;
use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions};
use rotorcrack::analysis::order_tracks::Direction;
use rotorcrack::analysis::stations;
use rotorcrack::analysis::transient::{
    self, InitialState, SimulationOptions, TransientOptions, Unbalance,
};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::order_tracking::{Channel, TrackingOptions, track};
use rotorcrack::units::rad_s_of_rpm;

/// The embedded rotor with a crack α/R 0.5 at 0.35 L, `damping_ratio`, 1e-4 kg m at the disk,
/// run up from `from` to `to` rpm at `ramp_rpm_s` and tracked in windows of 4 revolutions:
/// every window's differences (order, rpm, |X_track − X_hb| / |X_hb|, the same over the largest
/// of the window's 1X, 2X, 3X) at the disk, v and w.
fn run_up_errors(
    ramp_rpm_s: f64,
    damping_ratio: f64,
    (from, to): (f64, f64),
    step_s: f64,
) -> Vec<(u32, f64, f64, f64)> {
    let mut def = ModelFile::default_model().definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.35 * def.length_m,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    let rotor = Rotor::new(def).unwrap();
    let node = stations::reference_node(&rotor);
    let unbalance = vec![Unbalance {
        node,
        amount_kg_m: 1e-4,
        phase_rad: 0.0,
    }];
    let options = TransientOptions {
        simulation: SimulationOptions {
            gravity: true,
            unbalance: unbalance.clone(),
            damping_ratio,
            initial: InitialState::Static,
            initial_speed_rad_s: rad_s_of_rpm(from),
            reduced_modes: 0,
            kept_nodes: Vec::new(),
        },
        final_speed_rad_s: rad_s_of_rpm(to),
        duration_s: (to - from) / ramp_rpm_s,
        step_s,
        sample_every: (5e-4 / step_s).round() as usize,
        impulse: None,
    };
    let run = transient::run(&rotor, &options).unwrap();
    let time: Vec<f64> = run.samples.iter().map(|o| o.time_s).collect();
    let angle: Vec<f64> = run.samples.iter().map(|o| o.angle_rad).collect();
    let channels: Vec<Channel> = [Direction::V, Direction::W]
        .into_iter()
        .map(|d| Channel {
            sensor: "disk1".into(),
            direction: d,
            samples_m: run
                .samples
                .iter()
                .map(|o| o.probe_displacement_m[d.index()])
                .collect(),
        })
        .collect();
    let tracking = TrackingOptions {
        revolutions: 4,
        max_order: 5,
        ..TrackingOptions::default()
    };
    let tracks = track(&time, &angle, &channels, &tracking, Vec::new(), "run-up").unwrap();
    let speeds: Vec<f64> = tracks
        .series("disk1", Direction::V, 1)
        .iter()
        .map(|p| p.0)
        .collect();
    let mut hb = HarmonicBalanceOptions::new(
        speeds.iter().map(|r| rad_s_of_rpm(*r)).collect(),
        damping_ratio,
    );
    hb.unbalance = unbalance;
    hb.harmonics = 6;
    let balance = harmonic_balance::run(&rotor, &hb).unwrap();
    let mut out = Vec::new();
    for d in [Direction::V, Direction::W] {
        for k in 1..=3u32 {
            for (s, p) in tracks.series("disk1", d, k).iter().enumerate() {
                let x: c64 = balance.orders[s][0][d.index()][k as usize];
                let largest = (1..=3)
                    .map(|j| balance.orders[s][0][d.index()][j].norm())
                    .fold(0.0, f64::max);
                out.push((
                    k,
                    p.0,
                    (p.1 - x).norm() / x.norm(),
                    (p.1 - x).norm() / largest,
                ));
            }
        }
    }
    out
}

/// With 5 % damping at 25 rpm/s (1300 → 3000 rpm in 68 s, through 1/3 and 1/2 of the first
/// critical speed, 1646 and 2469 rpm) from 1550 rpm on:
/// * 1X and 2X equal the balance's within 1 % of their own size at every window, both
///   resonances included;
/// * 3X within 1 % of its own size below 2200 rpm (its resonance at 1646 rpm included), and
///   within 1 % of the window's largest vector everywhere. Above 2200 rpm 3X falls to 1/200 of
///   2X, and the ramp's lag, which grows with the rate (measured at 2470 rpm: 37 %, 18 %, 9.2 % of
///   3X at 100, 50, 25 rpm/s), is then several per cent of 3X itself. The tracking of steady
///   signals is exact (`order_tracking` unit tests); this difference is the run-up's.
#[test]
fn slow_run_up_tracks_equal_harmonic_balance() {
    let all = run_up_errors(25.0, 0.05, (1300.0, 3000.0), 1e-4);
    let mut own = [(0.0, 0.0); 3];
    let mut of_largest: f64 = 0.0;
    for &(k, rpm, e, e_largest) in all.iter().filter(|p| p.1 >= 1550.0) {
        of_largest = of_largest.max(e_largest);
        if (k < 3 || rpm < 2200.0) && e > own[k as usize - 1].0 {
            own[k as usize - 1] = (e, rpm);
        }
    }
    println!(
        "25 rpm/s, ζ = 0.05: largest differences (1X, 2X, 3X below 2200 rpm) against their own \
         size, at rpm: {own:?}; against the window's largest vector: {of_largest:.2e}"
    );
    for (k, w) in own.iter().enumerate() {
        assert!(w.0 < 0.01, "{}X: {own:?}", k + 1);
    }
    assert!(of_largest < 0.01, "{of_largest}");
}
