//! Runs hot paths in a loop (for `perf record` and quick timing); not a documented example.
fn main() {
    let rotor = rotorcrack::model::file::ModelFile::default_model()
        .build()
        .unwrap();
    let which = std::env::args().nth(1).unwrap_or_default();
    if which == "lfc" || which == "lfc-after-dense" {
        if which == "lfc-after-dense" {
            let _ = rotorcrack::analysis::modal::analyse(
                &rotor,
                300.0,
                8,
                rotorcrack::analysis::modal::Solver::Dense,
            )
            .unwrap();
        }
        use rotorcrack::crack::flexibility::{FlexibilityOptions, Opening, crack_compliance};
        let m = rotorcrack::paper::graded_material(5.0, 0.0);
        let o = FlexibilityOptions::default();
        let t = std::time::Instant::now();
        for i in 0..2000 {
            let d = 0.6 + 0.0 * i as f64;
            std::hint::black_box(crack_compliance(&m, 0.05, d, Opening::Full, &o).unwrap());
        }
        println!("{:.1} µs per LFC", t.elapsed().as_secs_f64() / 2000.0 * 1e6);
        return;
    }
    if let Some(rest) = which.strip_prefix("transient") {
        // `transient[-reduced][-held|-ramp|-modal]`: 20 simulated seconds at 10 kHz of the
        // bench's cracked rotor; `-held` changes the speed every 1 ms (an FMU master's held
        // input), `-ramp` at every step; `-modal` takes the held-speed run in modal
        // coordinates (`run_held`)
        let how = |w: &str| rest.contains(w);
        transient(
            &rotor,
            how("reduced"),
            how("held"),
            how("ramp"),
            how("modal"),
        );
        return;
    }
    if which == "campbell" {
        let speeds: Vec<f64> = (0..50).map(|i| 3141.6 * i as f64 / 49.0).collect();
        for orders in [vec![1.0], vec![]] {
            let opts = rotorcrack::analysis::campbell::CampbellOptions {
                speeds_rad_s: speeds.clone(),
                orders: orders.clone(),
                ..Default::default()
            };
            let c = rotorcrack::analysis::campbell::run(&rotor, &opts).unwrap();
            println!("full solves: {}", c.full_solves);
            let t = std::time::Instant::now();
            for _ in 0..10 {
                rotorcrack::analysis::campbell::run(&rotor, &opts).unwrap();
            }
            println!(
                "campbell 50 speeds, orders {orders:?}: {:.1} ms",
                t.elapsed().as_secs_f64() / 10.0 * 1e3
            );
        }
        return;
    }
    let t = std::time::Instant::now();
    for _ in 0..2000 {
        let speed = if which == "damped" { 300.0 } else { 0.0 };
        let _ = rotorcrack::analysis::modal::analyse(
            &rotor,
            speed,
            8,
            rotorcrack::analysis::modal::Solver::Krylov,
        )
        .unwrap();
    }
    println!(
        "{:.1} µs per modal",
        t.elapsed().as_secs_f64() / 2000.0 * 1e6
    );
}

fn transient(
    rotor: &rotorcrack::model::rotor::Rotor,
    reduced: bool,
    held: bool,
    ramp: bool,
    modal: bool,
) {
    use rotorcrack::analysis::transient::{
        InitialState, SimulationOptions, Simulator, SpeedSegment,
    };
    let mut def = rotor.definition.clone();
    def.cracks
        .push(rotorcrack::model::definition::CrackDefinition {
            position_m: 0.35 * def.length_m,
            depth_ratio: 0.5,
            orientation_rad: 0.0,
        });
    let cracked = rotorcrack::model::rotor::Rotor::new(def).unwrap();
    let speed = 2470.0 * std::f64::consts::PI / 30.0;
    let options = SimulationOptions {
        gravity: true,
        unbalance: vec![rotorcrack::analysis::unbalance::Unbalance {
            node: rotorcrack::analysis::stations::reference_node(&cracked),
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: speed,
        reduced_modes: if reduced { 8 } else { 0 },
        ..Default::default()
    };
    let mut sim = Simulator::new(&cracked, options).unwrap();
    // the ramp's acceleration [rad/s²]: RAMP_RATE, else 500 (28.8 is 500 → 6000 rpm in 20 s)
    let ramp_rate: f64 = std::env::var("RAMP_RATE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(500.0);
    let t = std::time::Instant::now();
    let steps = 200_000;
    if modal {
        sim.run_held(1e-4, steps, speed, [0.0, 0.0], 0, |_| Ok(()))
            .unwrap();
    }
    for k in 0..if modal { 0 } else { steps } {
        let segment = if ramp {
            SpeedSegment {
                start_rad_s: speed + ramp_rate * 1e-4 * k as f64,
                acceleration_rad_s2: ramp_rate,
            }
        } else if held {
            SpeedSegment::constant(speed + (k / 10) as f64 * 1e-3)
        } else {
            SpeedSegment::constant(speed)
        };
        sim.step(1e-4, segment, [0.0, 0.0]).unwrap();
    }
    println!(
        "{:.3} µs per step ({} coordinates, {} factorisations)",
        t.elapsed().as_secs_f64() / steps as f64 * 1e6,
        sim.dof_count(),
        sim.factorisation_count()
    );
}
