//! `rotorcrack bench`: timings of the solvers on a model.

use clap::Args;

use rotorcrack::Result;
use rotorcrack::campbell::{CampbellOptions, campbell};
use rotorcrack::modal::{Solver, analyse};
use rotorcrack::rotor::Rotor;

use super::common::*;

mod scaling;

#[derive(Args)]
pub struct BenchArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Repetitions of each timed job.
    #[arg(long, default_value_t = 30)]
    repeat: usize,
    /// Only the scaling table: wall time and peak memory of 8 undamped and 8 damped modes of a
    /// plain shaft from 25 to 25 600 elements.
    #[arg(long)]
    scaling: bool,
}

pub fn run(a: BenchArgs) -> Result<()> {
    if a.scaling {
        return scaling::run(a.repeat.min(5));
    }
    let (file, label) = load(&a.model)?;
    let rotor: Rotor = file.build()?;
    println!(
        "model: {label}; {} free DOFs; {} repetitions; times are median [min]",
        rotor.dof_count(),
        a.repeat
    );
    let speed = 3000.0 * RAD_S_PER_RPM;
    let report = |name: &str, target: &str, (med, min): (f64, f64)| {
        println!(
            "{name:<52} {:>10.1} µs [{:>9.1}]  target {target}",
            med * 1e6,
            min * 1e6
        )
    };
    // (name, target, rotor, speed [rad/s], solver) of the modal jobs, run after the crack jobs
    let mut modal_jobs: Vec<(&str, &str, Rotor, f64, Solver)> = Vec::new();
    {
        use rotorcrack::crack::flexibility::{FlexibilityOptions, Opening, crack_compliance};
        let m = rotorcrack::paper::graded_material(5.0, 0.0);
        let o = FlexibilityOptions::default();
        let partial = Opening::Partial {
            orientation_rad: 120f64.to_radians(),
        };
        report(
            "crack LFC matrix, fully open (graded, 16×16 Gauss)",
            "≤ 50 µs",
            time_it(a.repeat, || {
                crack_compliance(&m, 0.05, 0.6, Opening::Full, &o).map(|_| ())
            })?,
        );
        report(
            "crack LFC matrix, partial opening, repeated (memo hit)",
            "≤ 50 µs",
            time_it(a.repeat, || {
                rotorcrack::crack::flexibility::crack_compliance_cached(&m, 0.05, 0.6, partial, &o)
                    .map(|_| ())
            })?,
        );
        let table = rotorcrack::crack::table::ComplianceTable::open(&m, 0.05, &o, 48)?;
        report(
            "crack LFC matrix, fully open, from the 48-point depth table",
            "≤ 50 µs",
            time_it(a.repeat, || table.at(0.6).map(|_| ()))?,
        );
        report(
            "building that table (48 quadratures)",
            "-",
            time_it(a.repeat.min(5), || {
                rotorcrack::crack::table::ComplianceTable::open(&m, 0.05, &o, 48).map(|_| ())
            })?,
        );
        let plane = rotorcrack::crack::depth_orientation::DepthOrientationTable::new(
            &m,
            0.05,
            &o,
            rotorcrack::crack::depth_orientation::DEFAULT_DEPTH_RANGE,
            rotorcrack::crack::depth_orientation::DEFAULT_RESOLUTION,
        )?;
        let mut k = 0usize;
        report(
            "crack LFC matrix, partly open, from the depth × orientation table",
            "≤ 5 µs",
            time_it(a.repeat, || {
                // a new (depth, θ) each call, on the partly open piece
                k += 1;
                let depth = 0.3 + 0.6 * ((k * 7919) % 1000) as f64 / 1000.0;
                let theta = 1.0 + 0.8 * ((k * 104_729) % 1000) as f64 / 1000.0;
                plane.at(depth, theta).map(|_| ())
            })?,
        );
        report(
            "building that table (40 × 80 nodes, 2 threads)",
            "-",
            time_it(a.repeat.min(3), || {
                rotorcrack::crack::depth_orientation::DepthOrientationTable::new(
                    &m,
                    0.05,
                    &o,
                    rotorcrack::crack::depth_orientation::DEFAULT_DEPTH_RANGE,
                    rotorcrack::crack::depth_orientation::DEFAULT_RESOLUTION,
                )
                .map(|_| ())
            })?,
        );
        report(
            "crack LFC matrix, partial opening θ = 120°",
            "≤ 50 µs",
            time_it(a.repeat, || {
                crack_compliance(&m, 0.05, 0.6, partial, &o).map(|_| ())
            })?,
        );
        let mut cracked_def = file.definition()?;
        cracked_def.cracks = vec![
            rotorcrack::rotor::CrackDefinition {
                position_m: 0.34 * 1.25,
                depth_ratio: 0.8,
                orientation_rad: std::f64::consts::PI,
            },
            rotorcrack::rotor::CrackDefinition {
                position_m: 0.5 * 1.25,
                depth_ratio: 0.8,
                orientation_rad: 2.0,
            },
        ];
        report(
            "build rotor with 2 cracks (mesh, LFCs, assembly)",
            "-",
            time_it(a.repeat, || Rotor::new(cracked_def.clone()).map(|_| ()))?,
        );
        let cracked = Rotor::new(cracked_def)?;
        modal_jobs.push((
            "cracked rotor (planes coupled): lowest 8 undamped (Lanczos)",
            "≈ uncracked",
            cracked.clone(),
            0.0,
            Solver::Krylov,
        ));
        modal_jobs.push((
            "cracked rotor: lowest 8 damped pairs at 3000 rpm",
            "≈ uncracked",
            cracked,
            speed,
            Solver::Krylov,
        ));
    }
    // the paper rotor's jobs first, the dense references last
    modal_jobs.splice(
        0..0,
        [
            (
                "lowest 8 undamped frequencies (Lanczos)",
                "≤ 200 µs",
                rotor.clone(),
                0.0,
                Solver::Krylov,
            ),
            (
                "lowest 8 damped gyroscopic pairs at 3000 rpm (Arnoldi)",
                "≤ 1 ms",
                rotor.clone(),
                speed,
                Solver::Krylov,
            ),
        ],
    );
    for (name, target, r, omega, solver) in &modal_jobs {
        report(
            name,
            target,
            time_it(a.repeat, || analyse(r, *omega, 8, *solver).map(|_| ()))?,
        );
    }
    for n in [50usize, 200] {
        let speeds: Vec<f64> = (0..n)
            .map(|i| 30000.0 * RAD_S_PER_RPM * i as f64 / (n - 1) as f64)
            .collect();
        let opts = CampbellOptions {
            modes: 8,
            orders: vec![1.0],
            solver: Solver::Krylov,
        };
        let full = campbell(&rotor, &speeds, &opts)?.full_solves;
        let target = if n == 50 { "≤ 25 ms" } else { "-" };
        report(
            &format!(
                "Campbell diagram, {n} speeds, 8 modes ({full} solved in full), {} threads",
                rayon::current_num_threads()
            ),
            target,
            time_it(a.repeat.min(10), || {
                campbell(&rotor, &speeds, &opts).map(|_| ())
            })?,
        );
        if n == 50 {
            let one = rayon::ThreadPoolBuilder::new()
                .num_threads(1)
                .build()
                .map_err(|e| rotorcrack::Error::Unsolvable(format!("thread pool: {e}")))?;
            report(
                "same, one thread (bit-identical result)",
                "-",
                one.install(|| {
                    time_it(a.repeat.min(10), || {
                        campbell(&rotor, &speeds, &opts).map(|_| ())
                    })
                })?,
            );
        }
    }
    time_response(&rotor, a.repeat, &report)?;
    identification(&file, a.repeat, &report)?;
    {
        use rotorcrack::sweep::{SweepGrid, crack_map};
        let grid = SweepGrid {
            positions: (1..=19).map(|i| i as f64 * 0.05).collect(),
            depth_ratios: (1..=8).map(|i| i as f64 * 0.1).collect(),
            orientations_deg: vec![180.0],
            temperature_rises_k: vec![0.0],
            modes: 4,
        };
        let t = time_it(a.repeat.min(5), || {
            crack_map(&file, &grid, &|_| {}).map(|_| ())
        })?;
        report(
            &format!(
                "crack map 19 × 8, 4 modes ({:.0} points/s, {} threads)",
                152.0 / t.0,
                rayon::current_num_threads()
            ),
            "-",
            t,
        );
    }
    let dense_jobs = [
        ("lowest 8 undamped frequencies (dense reference)", 0.0),
        ("lowest 8 damped pairs at 3000 rpm (dense, balanced)", speed),
    ];
    for (name, omega) in dense_jobs {
        report(
            name,
            "-",
            time_it(a.repeat.min(10), || {
                analyse(&rotor, omega, 8, Solver::Dense).map(|_| ())
            })?,
        );
    }
    Ok(())
}

/// Prints one timing line: name, target, (median, minimum) [s].
type Report<'a> = &'a dyn Fn(&str, &str, (f64, f64));

/// One simulated second at a 10 kHz internal rate on `rotor` plus a breathing crack (α/R = 0.5
/// at 0.35 L, closed at t = 0), gravity and unbalance on, 2 % damping, at 2470 rpm (the 2X
/// subcritical resonance of the paper rotor); and the same second during a speed ramp, where
/// the effective matrix is refactorised every step.
fn time_response(rotor: &Rotor, repeat: usize, report: Report) -> Result<()> {
    use rotorcrack::rotor::CrackDefinition;
    use rotorcrack::transient::{InitialState, SimulationOptions, Simulator, SpeedSegment};
    use rotorcrack::unbalance::Unbalance;
    let mut def = rotor.definition.clone();
    def.cracks.push(CrackDefinition {
        position_m: 0.35 * def.length_m,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    let cracked = Rotor::new(def)?;
    let node = super::unbalance::unbalance_node(&cracked);
    let speed = 2470.0 * RAD_S_PER_RPM;
    let options = SimulationOptions {
        gravity: true,
        unbalance: vec![Unbalance {
            node,
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: speed,
    };
    let start = std::time::Instant::now();
    let sim = Simulator::new(&cracked, options)?;
    let setup = start.elapsed().as_secs_f64();
    let h = 1e-4;
    let steps = 10_000;
    let run = |segment: &dyn Fn(usize) -> SpeedSegment| {
        let mut s = sim.clone();
        for k in 0..steps {
            s.step(h, segment(k), [0.0, 0.0])?;
        }
        Ok(())
    };
    let constant = time_it(repeat.min(10), || run(&|_| SpeedSegment::constant(speed)))?;
    report(
        "time response, 1 s at 10 kHz, breathing crack+gravity+unbalance",
        "≤ 20 ms",
        constant,
    );
    report(
        "  per internal step",
        "-",
        (constant.0 / steps as f64, constant.1 / steps as f64),
    );
    let accel = 500.0;
    let ramp = time_it(repeat.min(5), || {
        run(&|k| SpeedSegment {
            start_rad_s: speed + accel * (k as f64 * h),
            acceleration_rad_s2: accel,
        })
    })?;
    report(
        "time response, 1 s at 10 kHz, speed ramp (refactorised every step)",
        "-",
        ramp,
    );
    report(
        "simulator set-up (crack table, damping fit, static state)",
        "-",
        (setup, setup),
    );
    Ok(())
}

/// Cracks identified from the 8 lowest standstill frequencies of the model, made by the forward
/// model itself: one open crack (0.3 L, α/R = 0.5), then two (0.25 L / 0.6 and 0.7 L / 0.4).
fn identification(
    file: &rotorcrack::model::ModelFile,
    repeat: usize,
    report: Report,
) -> Result<()> {
    use rotorcrack::identify::{CrackCount, IdentifyOptions, Measurements, identify};
    use rotorcrack::rotor::CrackDefinition;
    // (name, target, crack count, seeded (position, depth ratio))
    type Job = (&'static str, &'static str, CrackCount, Vec<(f64, f64)>);
    let jobs: [Job; 2] = [
        ("one crack", "≤ 0.3 s", CrackCount::One, vec![(0.3, 0.5)]),
        (
            "two cracks",
            "≤ 2 s",
            CrackCount::Two,
            vec![(0.25, 0.6), (0.7, 0.4)],
        ),
    ];
    for (name, target, count, seeded) in jobs {
        let mut def = file.definition()?;
        for (x, d) in seeded {
            def.cracks.push(CrackDefinition {
                position_m: x * def.length_m,
                depth_ratio: d,
                orientation_rad: std::f64::consts::PI,
            });
        }
        let cracked = rotorcrack::modal::analyse(&Rotor::new(def)?, 0.0, 8, Solver::Krylov)?;
        let m = Measurements {
            relative_std: 1e-3,
            cracked_hz: cracked.modes.iter().map(|m| m.frequency_hz).collect(),
            ..Default::default()
        };
        let options = IdentifyOptions {
            cracks: count,
            ..IdentifyOptions::default()
        };
        let solves = identify(file, &m, &options, &|_, _| {})?.forward_solves;
        let t = time_it(repeat.min(5), || {
            identify(file, &m, &options, &|_, _| {}).map(|_| ())
        })?;
        report(
            &format!(
                "identify {name} from 8 frequencies ({solves} solves, {:.0} µs each)",
                t.0 / solves as f64 * 1e6
            ),
            target,
            t,
        );
    }
    Ok(())
}
