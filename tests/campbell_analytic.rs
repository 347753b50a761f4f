//! Campbell sweeps against analytic results.
//!
//! 1. Stability threshold of a rigid rotor on damped bearings with speed-proportional
//!    cross-coupled stiffness $k_{vw} = -k_{wv} = q_1\Omega$ (the classic destabilising seal/fluid
//!    force). In $u = v + iw$ the cylindrical mode obeys $m s^2 + 2cs + 2(k - iq) = 0$, which is
//!    neutrally stable at $q = c\,\omega_n$, $\omega_n = \sqrt{2k/m}$ (e.g. Childs,
//!    *Turbomachinery Rotordynamics*, 1993, §3), so $\Omega_{th} = c\,\omega_n/q_1$.
//! 2. Critical speeds of an offset rigid disk on a massless shaft: the quartic of
//!    `modal_rotating_analytic.rs` with $\omega = \Omega$ (forward) and $\omega = -\Omega$ (backward).

use crate::common::*;
use rotorcrack::analysis::campbell::{self, CampbellOptions};
use rotorcrack::analysis::modal::{Solver, Whirl};
use rotorcrack::element::bearing::{Bearing, BearingCoefficients};

fn speeds(lo: f64, hi: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

#[test]
fn threshold_with_speed_dependent_cross_coupling() {
    let (k, c, q1) = (1.0e6, 300.0, 60.0); // q = q1·Ω [N/m per rad/s]
    let table_top = 3000.0; // rad/s
    let b = Bearing {
        speeds_rad_s: vec![0.0, table_top],
        coefficients: vec![
            BearingCoefficients {
                stiffness_n_m: nalgebra::Matrix2::new(k, 0.0, 0.0, k),
                damping_ns_m: nalgebra::Matrix2::new(c, 0.0, 0.0, c),
            },
            BearingCoefficients {
                stiffness_n_m: nalgebra::Matrix2::new(k, q1 * table_top, -q1 * table_top, k),
                damping_ns_m: nalgebra::Matrix2::new(c, 0.0, 0.0, c),
            },
        ],
        mass_kg: nalgebra::Matrix2::zeros(),
        mass_table_kg: vec![],
    };
    let (rotor, m_tot) = rigid_rotor(vec![(0.0, b.clone()), (1.0, b)]);
    let omega_n = (2.0 * k / m_tot).sqrt();
    let analytic = c * omega_n / q1;
    for solver in [Solver::Krylov, Solver::Dense] {
        let opts = CampbellOptions {
            speeds_rad_s: speeds(0.0, table_top, 13),
            modes: 4,
            orders: vec![1.0],
            solver,
        };
        let res = campbell::run(&rotor, &opts).unwrap();
        let th = res
            .stability_threshold_rad_s
            .expect("unstable inside the range");
        assert!(!res.unstable_at_start);
        assert!(
            rel(th, analytic) < 1e-5,
            "{solver:?}: threshold {th} vs analytic {analytic}"
        );
    }
}

#[test]
fn constant_cross_coupling_is_stable_or_unstable_at_all_speeds() {
    let (k, c) = (1.0e6, 300.0);
    let (_, m_tot) = rigid_rotor(vec![]);
    let q_crit = c * (2.0 * k / m_tot).sqrt();
    for (q, unstable) in [(0.9 * q_crit, false), (1.1 * q_crit, true)] {
        let (rotor, _) = rigid_rotor(vec![(0.0, bearing(k, c, q)), (1.0, bearing(k, c, q))]);
        let res = campbell::run(
            &rotor,
            &CampbellOptions {
                speeds_rad_s: speeds(0.0, 1000.0, 6),
                modes: 4,
                ..Default::default()
            },
        )
        .unwrap();
        assert_eq!(res.unstable_at_start, unstable, "q/q_crit = {}", q / q_crit);
        assert_eq!(res.stability_threshold_rad_s.is_some(), unstable);
    }
}

#[test]
fn critical_speeds_of_offset_disk_match_quartic() {
    let OffsetDisk {
        k11,
        k12,
        k22,
        m,
        id,
        ip,
        rotor,
    } = offset_disk();
    let res = campbell::run(
        &rotor,
        &CampbellOptions {
            speeds_rad_s: speeds(0.0, 3000.0, 41),
            modes: 4,
            ..Default::default()
        },
    )
    .unwrap();
    // forward: (k11 − mΩ²)(k22 + (Ip − Id)Ω²) = k12²; backward: (k11 − mΩ²)(k22 − (Ip + Id)Ω²) = k12²
    let fw = |w: f64| (k11 - m * w * w) * (k22 + (ip - id) * w * w) - k12 * k12;
    let bw = |w: f64| (k11 - m * w * w) * (k22 - (ip + id) * w * w) - k12 * k12;
    let fw_roots = roots(fw, 0.0, 3000.0, 30_000);
    let bw_roots = roots(bw, 0.0, 3000.0, 30_000);
    assert_eq!(fw_roots.len(), 1);
    let critical = res.critical_speeds_rad_s();
    assert_eq!(critical.len(), 1, "{:?}", res.crossings);
    assert!(
        rel(critical[0], fw_roots[0]) < 2e-4,
        "FW critical {} vs {}",
        critical[0],
        fw_roots[0]
    );
    let got_bw: Vec<f64> = res
        .crossings
        .iter()
        .filter(|c| c.whirl == Whirl::Backward)
        .map(|c| c.speed_rad_s)
        .collect();
    assert_eq!(
        got_bw.len(),
        bw_roots.len(),
        "{:?} vs {bw_roots:?}",
        res.crossings
    );
    for (g, w) in got_bw.iter().zip(&bw_roots) {
        assert!(rel(*g, *w) < 2e-4, "BW crossing {g} vs {w}");
    }
    // tracked forward mode keeps its whirl across the sweep
    let fw_mode = res
        .crossings
        .iter()
        .find(|c| c.whirl == Whirl::Forward)
        .unwrap()
        .mode;
    assert!(
        res.modes[fw_mode].whirl[1..]
            .iter()
            .all(|w| *w == Whirl::Forward)
    );
}
