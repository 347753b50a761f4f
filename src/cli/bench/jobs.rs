//! The benchmark jobs, one function per topic. Each sets up its data once and returns the jobs
//! whose closures own it. Targets are the figures promised in the issues that asked for the
//! work (docs/performance.md); a job without a target is reported for comparison only.

use std::f64::consts::PI;

use rotorcrack::Result;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::identify::damage_map::Regularisation;
use rotorcrack::analysis::identify::{
    self, CrackCount, DamageMapOptions, IdentifyOptions, Measurements,
};
use rotorcrack::analysis::modal::{Solver, analyse};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::sweep::{self, SweepGrid};
use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator, SpeedSegment};
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::crack::compliance_table::ComplianceTable;
use rotorcrack::crack::depth_orientation::{
    DEFAULT_DEPTH_RANGE, DEFAULT_RESOLUTION, DepthOrientationTable,
};
use rotorcrack::crack::flexibility::{
    FlexibilityOptions, Opening, crack_compliance, crack_compliance_cached,
};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::rotor::Rotor;

use super::Job;
use crate::cli::common::RAD_S_PER_RPM;

const MICROSECOND: f64 = 1e-6;
const MILLISECOND: f64 = 1e-3;

fn crack_at(
    rotor: &Rotor,
    position: f64,
    depth_ratio: f64,
    orientation_rad: f64,
) -> CrackDefinition {
    CrackDefinition {
        position_m: position * rotor.definition.length_m,
        depth_ratio,
        orientation_rad,
    }
}

/// Crack-face flexibility: direct quadrature, the memo and the two tables.
pub fn crack(_rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let m = rotorcrack::paper::graded_material(5.0, 0.0);
    let o = FlexibilityOptions::default();
    let partial = Opening::Partial {
        orientation_rad: 120f64.to_radians(),
    };
    let table = ComplianceTable::open(&m, 0.05, &o, 48)?;
    let plane = DepthOrientationTable::new(&m, 0.05, &o, DEFAULT_DEPTH_RANGE, DEFAULT_RESOLUTION)?;
    let mut k = 0usize;
    let (m1, m2, m3, m4, m5) = (m.clone(), m.clone(), m.clone(), m.clone(), m);
    Ok(vec![
        // the direct quadrature has no target of its own: the ≤ 50 µs asked of a crack's
        // compliance is met by the memo and the tables the models use (the jobs below)
        Job::new(
            "crack LFC matrix, fully open, direct quadrature (graded, 16×16 Gauss)",
            None,
            move || crack_compliance(&m1, 0.05, 0.6, Opening::Full, &o).map(|_| ()),
        ),
        Job::new(
            "crack LFC matrix, partial opening θ = 120°, direct quadrature",
            None,
            move || crack_compliance(&m2, 0.05, 0.6, partial, &o).map(|_| ()),
        ),
        Job::new(
            "crack LFC matrix, partial opening, repeated (memo hit)",
            Some(50.0 * MICROSECOND),
            move || crack_compliance_cached(&m3, 0.05, 0.6, partial, &o).map(|_| ()),
        ),
        Job::new(
            "crack LFC matrix, fully open, from the 48-point depth table",
            Some(50.0 * MICROSECOND),
            move || table.at(0.6).map(|_| ()),
        ),
        Job::new("building that table (48 quadratures)", None, move || {
            ComplianceTable::open(&m4, 0.05, &o, 48).map(|_| ())
        })
        .repeat_at_most(5),
        Job::new(
            "crack LFC matrix, partly open, from the depth × orientation table",
            Some(5.0 * MICROSECOND),
            move || {
                // a new (depth, θ) each call, on the partly open piece
                k += 1;
                let depth = 0.3 + 0.6 * ((k * 7919) % 1000) as f64 / 1000.0;
                let theta = 1.0 + 0.8 * ((k * 104_729) % 1000) as f64 / 1000.0;
                plane.at(depth, theta).map(|_| ())
            },
        ),
        Job::new(
            "building that table (40 × 80 nodes, all cores)",
            None,
            move || {
                DepthOrientationTable::new(&m5, 0.05, &o, DEFAULT_DEPTH_RANGE, DEFAULT_RESOLUTION)
                    .map(|_| ())
            },
        )
        .repeat_at_most(3),
    ])
}

/// Eigen-solves of the model, with and without two cracks, Krylov and the dense reference.
pub fn modal(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let speed = 3000.0 * RAD_S_PER_RPM;
    let mut def = rotor.definition.clone();
    def.cracks = vec![
        crack_at(rotor, 0.34, 0.8, PI),
        crack_at(rotor, 0.5, 0.8, 2.0),
    ];
    let cracked = Rotor::new(def.clone())?;
    let cracked2 = cracked.clone();
    let material = rotorcrack::paper::graded_material(5.0, 0.0);
    let options = FlexibilityOptions::default();
    Ok(vec![
        Job::new(
            "lowest 8 undamped frequencies (Lanczos)",
            Some(200.0 * MICROSECOND),
            move || analyse(rotor, 0.0, 8, Solver::Krylov).map(|_| ()),
        ),
        Job::new(
            "lowest 8 damped gyroscopic pairs at 3000 rpm (Arnoldi)",
            Some(MILLISECOND),
            move || analyse(rotor, speed, 8, Solver::Krylov).map(|_| ()),
        ),
        Job::new(
            "build rotor with 2 cracks (mesh, LFCs, assembly)",
            None,
            move || Rotor::new(def.clone()).map(|_| ()),
        ),
        Job::new(
            "cracked rotor (planes coupled): lowest 8 undamped (Lanczos)",
            Some(200.0 * MICROSECOND),
            move || analyse(&cracked, 0.0, 8, Solver::Krylov).map(|_| ()),
        ),
        Job::new(
            "cracked rotor: lowest 8 damped pairs at 3000 rpm",
            Some(MILLISECOND),
            move || analyse(&cracked2, speed, 8, Solver::Krylov).map(|_| ()),
        ),
        Job::new(
            "lowest 8 undamped frequencies (dense reference)",
            None,
            move || analyse(rotor, 0.0, 8, Solver::Dense).map(|_| ()),
        )
        .repeat_at_most(10),
        Job::new(
            "lowest 8 damped pairs at 3000 rpm (dense, balanced)",
            None,
            move || analyse(rotor, speed, 8, Solver::Dense).map(|_| ()),
        )
        .repeat_at_most(10),
        // the first job's quadrature again, now that faer's vector kernels have run in this
        // process: on a CPU with the SSE/AVX transition penalty, baseline (SSE) code after a
        // dirty upper register state would show here (docs/performance.md, "Instruction sets")
        Job::new(
            format!(
                "crack LFC matrix, fully open, direct quadrature, after the dense eigen-solves \
                 (kernels: {})",
                rotorcrack::linalg::cpu::kernels()
            ),
            None,
            move || crack_compliance(&material, 0.05, 0.6, Opening::Full, &options).map(|_| ()),
        ),
    ])
}

/// Campbell diagrams of 50 and 200 speeds, and 50 speeds on one thread.
pub fn campbell(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let options = |n: usize| CampbellOptions {
        speeds_rad_s: (0..n)
            .map(|i| 30000.0 * RAD_S_PER_RPM * i as f64 / (n - 1) as f64)
            .collect(),
        ..CampbellOptions::default()
    };
    let (o50, o200) = (options(50), options(200));
    let full = campbell::run(rotor, &o50)?.full_solves;
    let full200 = campbell::run(rotor, &o200)?.full_solves;
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .map_err(|e| rotorcrack::Error::unsolvable(format!("thread pool: {e}")))?;
    let o50_one = o50.clone();
    Ok(vec![
        Job::new(
            format!("Campbell diagram, 50 speeds, 8 modes ({full} solved in full)"),
            Some(25.0 * MILLISECOND),
            move || campbell::run(rotor, &o50).map(|_| ()),
        )
        .repeat_at_most(10),
        Job::new("same, one thread (bit-identical result)", None, move || {
            one.install(|| campbell::run(rotor, &o50_one).map(|_| ()))
        })
        .repeat_at_most(10),
        Job::new(
            format!("Campbell diagram, 200 speeds, 8 modes ({full200} solved in full)"),
            None,
            move || campbell::run(rotor, &o200).map(|_| ()),
        )
        .repeat_at_most(10),
    ])
}

/// One simulated second at a 10 kHz internal rate on the model plus a breathing crack
/// (α/R = 0.5 at 0.35 L, closed at t = 0), gravity and unbalance on, 2 % damping, at 2470 rpm
/// (the 2X subcritical resonance of the paper rotor); the same second during a speed ramp,
/// where the effective matrix is refactorised every step; and the simulator's set-up.
pub fn time_response(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let mut def = rotor.definition.clone();
    def.cracks.push(crack_at(rotor, 0.35, 0.5, 0.0));
    let cracked = Rotor::new(def)?;
    // a 100-element plain shaft on two bearings with the same kind of crack
    let mut long_def = super::scaling::plain_shaft(100, true);
    long_def.cracks.push(CrackDefinition {
        position_m: 0.35,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    let long = Rotor::new(long_def)?;
    let speed = 2470.0 * RAD_S_PER_RPM;
    let options = move |rotor: &Rotor, reduced_modes: usize| SimulationOptions {
        gravity: true,
        unbalance: vec![Unbalance {
            node: stations::reference_node(rotor),
            amount_kg_m: 1e-4,
            phase_rad: 0.0,
        }],
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: speed,
        reduced_modes,
        ..Default::default()
    };
    let (h, steps, accel) = (1e-4, 10_000, 500.0);
    // how the speed goes over the second: held, ramped at an acceleration [rad/s²] (the step
    // matrix of a nearby speed corrected, refactorised when the corrections no longer cover the
    // change), or held for 1 ms at a time and then changed (a master that sets the speed at each
    // communication point of 1 ms)
    #[derive(Clone, Copy)]
    enum Speed {
        Constant,
        Ramp(f64),
        HeldPerMillisecond,
    }
    let second = |sim: Simulator, how: Speed| {
        move || {
            let mut s = sim.clone();
            for k in 0..steps {
                let segment = match how {
                    Speed::Ramp(accel) => SpeedSegment {
                        start_rad_s: speed + accel * (k as f64 * h),
                        acceleration_rad_s2: accel,
                    },
                    Speed::Constant => SpeedSegment::constant(speed),
                    Speed::HeldPerMillisecond => {
                        SpeedSegment::constant(speed + accel * 1e-3 * (k / 10) as f64)
                    }
                };
                s.step(h, segment, [0.0, 0.0])?;
            }
            Ok(())
        }
    };
    let held = |sim: Simulator, seconds: usize| {
        move || {
            let mut s = sim.clone();
            s.run_held(h, seconds * steps, speed, [0.0, 0.0], 0, |_| Ok(()))
        }
    };
    let full = Simulator::new(&cracked, options(&cracked, 0))?;
    let reduced = Simulator::new(&cracked, options(&cracked, 8))?;
    let reduced_for_setup = reduced.clone();
    let long_full = Simulator::new(&long, options(&long, 0))?;
    let long_reduced = Simulator::new(&long, options(&long, 8))?;
    let name = |sim: &Simulator, what: &str| {
        format!(
            "time response, 1 s at 10 kHz, {what} ({} coordinates)",
            sim.dof_count()
        )
    };
    Ok(vec![
        Job::new(
            "time response, 1 s at 10 kHz, breathing crack+gravity+unbalance",
            Some(20.0 * MILLISECOND),
            second(full.clone(), Speed::Constant),
        )
        .repeat_at_most(10),
        // issue 31: a ramped step within 2× of a constant-speed step, the two timed in turn
        Job::against(
            "time response, 1 s at 10 kHz, steep ramp (500 rad/s², 0.05 rad/s a step)",
            "constant speed",
            0.5,
            1.0,
            second(full.clone(), Speed::Constant),
            second(full.clone(), Speed::Ramp(accel)),
        )
        .repeat_at_most(5),
        Job::against(
            "time response, 1 s at 10 kHz, run-up 500 → 6000 rpm in 20 s (28.8 rad/s²)",
            "constant speed",
            0.5,
            1.0,
            second(full.clone(), Speed::Constant),
            second(full.clone(), Speed::Ramp(28.8)),
        )
        .repeat_at_most(5),
        Job::new(
            "time response, 1 s at 10 kHz, speed changed every 1 ms",
            None,
            second(full.clone(), Speed::HeldPerMillisecond),
        )
        .repeat_at_most(5),
        // the target: 10 times below the full model per simulated second, the two
        // timed in turn in the same run
        Job::against(
            name(&reduced, "Craig-Bampton, 8 modes"),
            "full",
            10.0,
            1.0,
            second(full.clone(), Speed::Constant),
            second(reduced.clone(), Speed::Constant),
        )
        .repeat_at_most(10),
        Job::new(
            name(&reduced, "Craig-Bampton, 8 modes, speed changed every 1 ms"),
            None,
            second(reduced.clone(), Speed::HeldPerMillisecond),
        )
        .repeat_at_most(5),
        Job::new(
            name(&long_full, "100-element shaft, full"),
            None,
            second(long_full.clone(), Speed::Constant),
        )
        .repeat_at_most(5),
        Job::against(
            name(&long_reduced, "100-element shaft, Craig-Bampton, 8 modes"),
            "full",
            10.0,
            1.0,
            second(long_full.clone(), Speed::Constant),
            second(long_reduced.clone(), Speed::Constant),
        )
        .repeat_at_most(10),
        // the held-speed run in modal coordinates (run_held), its eigen-solve included
        Job::against(
            name(&reduced, "Craig-Bampton, 8 modes, modal steps (run_held)"),
            "full",
            10.0,
            1.0,
            second(full, Speed::Constant),
            held(reduced.clone(), 1),
        )
        .repeat_at_most(10),
        Job::against(
            name(
                &long_reduced,
                "100-element shaft, Craig-Bampton, 8 modes, modal steps (run_held)",
            ),
            "full",
            10.0,
            1.0,
            second(long_full.clone(), Speed::Constant),
            held(long_reduced.clone(), 1),
        )
        .repeat_at_most(10),
        // the cost per simulated second once the eigen-solve is spread over a long run: 10 s,
        // against 10 × the full model's 1 s
        Job::against(
            "time response, 10 s at 10 kHz, 100-element shaft, Craig-Bampton, 8 modes, modal steps (run_held)",
            "full (per s)",
            10.0,
            10.0,
            second(long_full, Speed::Constant),
            held(long_reduced.clone(), 10),
        )
        .repeat_at_most(5),
        Job::new(
            "modal propagator of the 8-mode model (eigen-solve of the 2r state matrix, once per speed and step)",
            None,
            move || {
                let mut s = reduced_for_setup.clone();
                s.run_held(h, 1, speed, [0.0, 0.0], 0, |_| Ok(()))
            },
        )
        .repeat_at_most(10),
        Job::new(
            "simulator set-up (crack table, damping fit, static state)",
            None,
            move || Simulator::new(&cracked, options(&cracked, 0)).map(|_| ()),
        )
        .repeat_at_most(5),
        // issue 31: the reduced model's set-up (split, constraint modes, 12 fixed-interface
        // modes by band Lanczos, static vectors, projection) on the paper rotor meshed finer,
        // with a crack at 0.35 L: what an FMU pays at initialisation
        reduced_setup(100, Some(15.0 * MILLISECOND))?,
        reduced_setup(400, None)?,
    ])
}

/// The paper rotor with `elements` shaft elements and a crack (α/R 0.5) at 0.35 L.
fn paper_rotor_meshed(elements: i64) -> Result<Rotor> {
    let mut file = rotorcrack::model::file::ModelFile::default_model();
    file.shaft.elements = Some(elements);
    let mut def = file.build()?.definition;
    def.cracks.push(CrackDefinition {
        position_m: 0.35 * def.length_m,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    Rotor::new(def)
}

/// The set-up of a 12-mode reduced simulator of the paper rotor with `elements` elements.
fn reduced_setup(elements: i64, target_s: Option<f64>) -> Result<Job<'static>> {
    let rotor = paper_rotor_meshed(elements)?;
    let options = SimulationOptions {
        gravity: true,
        damping_ratio: 0.02,
        initial: InitialState::Static,
        initial_speed_rad_s: 1800.0 * RAD_S_PER_RPM,
        reduced_modes: 12,
        ..Default::default()
    };
    Ok(Job::new(
        format!(
            "reduced simulator set-up, 12 modes, paper rotor with {elements} elements ({} DOFs)",
            rotor.dof_count()
        ),
        target_s,
        move || Simulator::new(&rotor, options.clone()).map(|_| ()),
    )
    .repeat_at_most(5))
}

/// Cracks identified from the 8 lowest standstill frequencies of the model, made by the forward
/// model itself: one open crack (0.3 L, α/R = 0.5), then two (0.25 L / 0.6 and 0.7 L / 0.4).
pub fn identification(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    // (name, target [s], crack count, seeded (position, depth ratio))
    type Seeded = (&'static str, f64, CrackCount, Vec<(f64, f64)>);
    let seeded: [Seeded; 2] = [
        ("one crack", 0.3, CrackCount::One, vec![(0.3, 0.5)]),
        (
            "two cracks",
            2.0,
            CrackCount::Two,
            vec![(0.25, 0.6), (0.7, 0.4)],
        ),
    ];
    let mut jobs = Vec::new();
    for (name, target_s, count, cracks) in seeded {
        let mut def = rotor.definition.clone();
        for (x, d) in cracks {
            def.cracks.push(crack_at(rotor, x, d, PI));
        }
        let cracked = analyse(&Rotor::new(def)?, 0.0, 8, Solver::Krylov)?;
        let measured = Measurements {
            relative_std: 1e-3,
            cracked_hz: cracked.modes.iter().map(|m| m.frequency_hz).collect(),
            ..Default::default()
        };
        let options = IdentifyOptions {
            cracks: count,
            ..IdentifyOptions::default()
        };
        let solves = identify::run(rotor, &measured, &options)?.forward_solves;
        let grid_only = IdentifyOptions {
            map_starts: false,
            ..options.clone()
        };
        let measured_grid = measured.clone();
        jobs.push(
            Job::new(
                format!("identify {name} from 8 frequencies ({solves} eigen-solves)"),
                Some(target_s),
                move || identify::run(rotor, &measured, &options).map(|_| ()),
            )
            .repeat_at_most(5),
        );
        if count == CrackCount::Two {
            jobs.push(
                Job::new(
                    format!("identify {name} from 8 frequencies, grid starts only (no map)"),
                    None,
                    move || identify::run(rotor, &measured_grid, &grid_only).map(|_| ()),
                )
                .repeat_at_most(5),
            );
        }
    }
    // the damage map of the two-crack case from 16 frequencies
    let mut def = rotor.definition.clone();
    for (x, d) in [(0.25, 0.6), (0.7, 0.4)] {
        def.cracks.push(crack_at(rotor, x, d, PI));
    }
    let cracked = analyse(&Rotor::new(def)?, 0.0, 16, Solver::Krylov)?;
    let measured = Measurements {
        relative_std: 1e-3,
        cracked_hz: cracked.modes.iter().map(|m| m.frequency_hz).collect(),
        ..Default::default()
    };
    let full = identify::damage_map(rotor, &measured, &DamageMapOptions::default())?;
    let one_solve = DamageMapOptions {
        regularisation: Regularisation::Fixed(full.lambda),
        bootstrap_samples: 0,
        relinearisations: 0,
        ..DamageMapOptions::default()
    };
    let measured2 = measured.clone();
    jobs.push(Job::new(
        format!(
            "damage map, {} elements, 16 frequencies: sensitivities + one QP at a given λ",
            rotor.element_count()
        ),
        Some(20.0 * MILLISECOND),
        move || identify::damage_map(rotor, &measured, &one_solve).map(|_| ()),
    ));
    jobs.push(
        Job::new(
            format!(
                "damage map, whole (λ by discrepancy, {} linearisations, 40 bootstrap QPs)",
                full.linearisations
            ),
            None,
            move || {
                identify::damage_map(rotor, &measured2, &DamageMapOptions::default()).map(|_| ())
            },
        )
        .repeat_at_most(5),
    );
    Ok(jobs)
}

/// Real rotors: a 100-element ROSS file read, built and solved; the same shaft as segments
/// and as the uniform shorthand.
pub fn real_rotors(_rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    use rotorcrack::model::file::ModelFile;
    let shorthand = |elements: usize| {
        format!(
            "[shaft]\nlength_m = 1.5\ndiameter_m = 0.08\nelements = {elements}\n\
             [material]\nkind = \"homogeneous\"\nyoungs_modulus_pa = 2.1e11\n\
             poisson_ratio = 0.3\ndensity_kg_m3 = 7800.0\n\
             [[disk]]\nposition = 0.4\nmass_kg = 10.0\npolar_inertia_kg_m2 = 0.1\n\
             diametral_inertia_kg_m2 = 0.05\n\
             [[bearing]]\nposition = 0.0\nkvv_n_m = 1e7\nkww_n_m = 1.5e7\ncvv_ns_m = 1e3\n\
             cww_ns_m = 1e3\n\
             [[bearing]]\nposition = 1.0\nkvv_n_m = 1e7\nkww_n_m = 1.5e7\ncvv_ns_m = 1e3\n\
             cww_ns_m = 1e3\n"
        )
    };
    let ross_text = rotorcrack::model::ross::to_toml(&ModelFile::from_toml(&shorthand(100))?)?;
    let speed = 3000.0 * RAD_S_PER_RPM;
    let uniform = ModelFile::from_toml(&shorthand(100))?;
    // the same shaft as four segments meshed as the shorthand is (disk at 0.4 L = 0.6 m)
    let mut segmented = uniform.clone();
    segmented.shaft = ModelFile::from_toml(
        "[shaft]\n\
         [[shaft.segment]]\nlength_m = 0.3\nouter_diameter_m = 0.08\nelements = 20\n\
         [[shaft.segment]]\nlength_m = 0.3\nouter_diameter_m = 0.08\nelements = 20\n\
         [[shaft.segment]]\nlength_m = 0.45\nouter_diameter_m = 0.08\nelements = 30\n\
         [[shaft.segment]]\nlength_m = 0.45\nouter_diameter_m = 0.08\nelements = 30\n\
         [material]\nkind = \"homogeneous\"\nyoungs_modulus_pa = 2.1e11\n\
         poisson_ratio = 0.3\ndensity_kg_m3 = 7800.0\n",
    )?
    .shaft;
    let solve = move |f: &ModelFile| -> Result<()> {
        analyse(&f.build()?, speed, 8, Solver::Krylov).map(|_| ())
    };
    Ok(vec![
        Job::new(
            "ROSS file of 100 elements: read, build, 8 damped modes at 3000 rpm",
            Some(20.0 * MILLISECOND),
            move || {
                analyse(
                    &ModelFile::from_toml(&ross_text)?.build()?,
                    speed,
                    8,
                    Solver::Krylov,
                )
                .map(|_| ())
            },
        ),
        Job::new(
            "100 elements as the uniform shorthand: build + 8 damped modes",
            None,
            move || solve(&uniform),
        ),
        Job::new(
            "the same as four segments: build + 8 damped modes",
            None,
            move || solve(&segmented),
        ),
    ])
}

/// A 19 × 8 crack map of 4 modes.
pub fn sweep(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    let grid = SweepGrid {
        positions: (1..=19).map(|i| i as f64 * 0.05).collect(),
        depth_ratios: (1..=8).map(|i| i as f64 * 0.1).collect(),
        orientations_deg: vec![180.0],
        temperature_rises_k: vec![rotor.definition.temperature_rise_k()],
        modes: 4,
    };
    Ok(vec![
        Job::new("crack map 19 × 8 = 152 points, 4 modes", None, move || {
            sweep::run(rotor, &grid).map(|_| ())
        })
        .repeat_at_most(5),
    ])
}

/// A running machine: harmonic balance of one speed and of a run-up, the time core's cost of
/// the same steady state, and the identification from one run-up's order tracks.
pub fn running_machine(rotor: &Rotor) -> Result<Vec<Job<'_>>> {
    use rotorcrack::analysis::harmonic_balance::{self, HarmonicBalanceOptions, Problem};
    use rotorcrack::analysis::identify::orders::{self as from_orders, OrderFitOptions};
    let mut def = rotor.definition.clone();
    def.cracks.push(crack_at(rotor, 0.35, 0.5, 0.0));
    let cracked = Rotor::new(def.clone())?;
    let unbalance = vec![Unbalance {
        node: stations::reference_node(&cracked),
        amount_kg_m: 1e-4,
        phase_rad: 0.0,
    }];
    let speed = 2470.0 * RAD_S_PER_RPM;
    let mut one = HarmonicBalanceOptions::new(vec![speed], 0.02);
    one.unbalance = unbalance.clone();
    let run_up_rpm: Vec<f64> = (0..400)
        .map(|i| 500.0 + 5500.0 * i as f64 / 399.0)
        .collect();
    let mut run_up =
        HarmonicBalanceOptions::new(run_up_rpm.iter().map(|r| r * RAD_S_PER_RPM).collect(), 0.02);
    run_up.unbalance = unbalance.clone();
    // one run-up's tracks (64 speeds, 1X–3X at every station, 1 nm of noise stated) for the fit
    let track_rpm: Vec<f64> = (0..64).map(|i| 1000.0 + 2500.0 * i as f64 / 63.0).collect();
    let mut seeded_def = rotor.definition.clone();
    seeded_def.cracks.push(crack_at(rotor, 0.3, 0.2, 0.7));
    let seeded = Rotor::new(seeded_def)?;
    let mut o =
        HarmonicBalanceOptions::new(track_rpm.iter().map(|r| r * RAD_S_PER_RPM).collect(), 0.02);
    o.unbalance = vec![Unbalance {
        node: stations::reference_node(&seeded),
        amount_kg_m: 1e-4,
        phase_rad: 1.0,
    }];
    let mut tracks = harmonic_balance::run(&seeded, &o)?.tracks(&seeded, &track_rpm);
    tracks.points.retain(|p| p.order <= 3);
    for p in &mut tracks.points {
        p.std_m = 1e-9;
    }
    let healthy = rotor.definition.clone();
    let fit = OrderFitOptions {
        damping_ratio: 0.02,
        ..OrderFitOptions::default()
    };
    let sim = Simulator::new(
        &cracked,
        SimulationOptions {
            gravity: true,
            unbalance,
            damping_ratio: 0.02,
            initial: InitialState::Static,
            initial_speed_rad_s: speed,
            ..Default::default()
        },
    )?;
    let (cracked2, one2) = (cracked.clone(), one.clone());
    Ok(vec![
        Job::new(
            "harmonic balance, one speed, H = 5, breathing crack+gravity+unbalance",
            Some(100.0 * MICROSECOND),
            {
                // the problem borrows its rotor for the job's life: the bench process is short
                // and builds this once
                let leaked: &'static Rotor = Box::leak(Box::new(cracked.clone()));
                let problem = Problem::new(leaked, &one)?;
                move || problem.solve(speed).map(|_| ())
            },
        ),
        Job::new(
            "harmonic balance, its set-up (breathing tables, damping fit)",
            None,
            move || Problem::new(&cracked2, &one2).map(|_| ()),
        ),
        Job::new(
            "harmonic balance, 400-speed run-up, model built (orders at every station)",
            Some(50.0 * MILLISECOND),
            move || {
                let r = Rotor::new(def.clone())?;
                harmonic_balance::run(&r, &run_up).map(|_| ())
            },
        )
        .repeat_at_most(10),
        // the same steady state from the time core: ~2 s simulated from the static state until
        // the 2 % damped transient has decayed below 1e-4
        Job::new(
            "time core, one steady state (2 s simulated at 10 kHz), for comparison",
            None,
            move || {
                let mut s = sim.clone();
                s.run_held(1e-4, 20_000, speed, [0.0, 0.0], 0, |_| Ok(()))
            },
        )
        .repeat_at_most(3),
        Job::new(
            "identification from one run-up's order tracks (64 speeds, 1X-3X, 3 stations)",
            Some(5.0),
            move || from_orders::run(&healthy, &tracks, &fit).map(|_| ()),
        )
        .repeat_at_most(2),
    ])
}
