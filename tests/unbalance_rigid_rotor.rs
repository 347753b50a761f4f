//! Frequency-domain unbalance response (`rotorcrack::analysis::unbalance`) against the closed form of a
//! rigid rotor on two identical damped isotropic bearings (e.g. Friswell et al., *Dynamics of
//! Rotating Machines*, §3.5): an unbalance u at the centre excites only the cylindrical mode,
//! whose steady response is
//! v̂ = uΩ² / (2k − m Ω² + 2iΩc), ŵ = −i v̂
//! (v = Re(v̂ e^{iΩt})), with m the total mass. The shaft is made 10⁴ times stiffer than steel;
//! its residual flexibility (≈ 4e-6 of the bearing stiffness) and the rounding of so stiff a
//! matrix perturb the effective stiffness at the 1e-5 level, and near resonance the response
//! amplifies that by 2k/|2k − mΩ² + 2iΩc|; above resonance the inertial load mΩ² bends the
//! shaft by the same small flexibility (a bearing node then differs from the disk by ~mΩ²/2k
//! times it). The tolerance is 1e-5 times the larger of these factors and 1. Measured: 4e-5 at
//! 0.97 Ω_c (factor 6.6), 1.4e-5 at a bearing node at 4 Ω_c (factor 16); with a shaft ten times
//! stiffer still, every deviation fell 4–10× (checked), so they are the shaft's flexibility.

use faer::c64;
use rotorcrack::analysis::unbalance::{Unbalance, steady_state};

use crate::common::*;

#[test]
fn centre_unbalance_of_a_rigid_rotor_matches_the_closed_form() {
    let (k, c) = (1.0e6, 400.0);
    let (rotor, m_tot) = rigid_rotor(vec![(0.0, bearing(k, c, 0.0)), (1.0, bearing(k, c, 0.0))]);
    let node = rotor.disk_nodes[0];
    let u = 2e-4;
    let critical = (2.0 * k / m_tot).sqrt();
    for speed in [
        0.3 * critical,
        0.97 * critical,
        critical,
        1.6 * critical,
        4.0 * critical,
    ] {
        let res = steady_state(
            &rotor,
            &[Unbalance {
                node,
                amount_kg_m: u,
                phase_rad: 0.0,
            }],
            None,
            speed,
        )
        .unwrap();
        let exact = c64::new(u * speed * speed, 0.0)
            / c64::new(2.0 * k - m_tot * speed * speed, 2.0 * speed * c);
        let v = res.displacement[rotor.reduced(node, 0).unwrap()];
        let w = res.displacement[rotor.reduced(node, 1).unwrap()];
        let dynamic = c64::new(2.0 * k - m_tot * speed * speed, 2.0 * speed * c).norm();
        let tol = 1e-5
            * (2.0 * k / dynamic)
                .max(m_tot * speed * speed / (2.0 * k))
                .max(1.0);
        let rel = |a: c64, b: c64| (a - b).norm() / b.norm();
        assert!(rel(v, exact) < tol, "Ω = {speed}: v {v} vs {exact}");
        assert!(
            rel(w, exact * c64::new(0.0, -1.0)) < tol,
            "Ω = {speed}: w {w}"
        );
        // every node moves alike (no tilt): the bearing nodes too
        let vb = res.displacement[rotor.reduced(0, 0).unwrap()];
        assert!(rel(vb, exact) < tol, "bearing node {vb} vs {exact}");
    }
}

#[test]
fn a_speed_sweep_assembled_once_equals_one_assembly_per_speed() {
    // `unbalance::run` assembles M, C + C_s and K once and adds each speed's iΩ²G while the LU
    // is filled; `steady_state` assembles T(iΩ) at each speed: the same numbers up to rounding
    use rotorcrack::analysis::damping::RayleighDamping;
    use rotorcrack::analysis::unbalance::{UnbalanceOptions, run};
    let rotor =
        rotorcrack::model::rotor::Rotor::new(rotorcrack::paper::paper_rotor(5.0, 0.0).unwrap())
            .unwrap();
    let speeds: Vec<f64> = (1..=12).map(|k| 150.0 * k as f64).collect();
    let options = UnbalanceOptions::at_reference_node(&rotor, speeds.clone(), 1e-4, 0.02);
    let swept = run(&rotor, &options).unwrap();
    let cs = RayleighDamping::fit(&rotor, 0.02)
        .unwrap()
        .matrix(&rotor)
        .unwrap();
    let node = rotor.disk_nodes[0];
    let dof = rotor.reduced(node, 0).unwrap();
    for (k, &speed) in speeds.iter().enumerate() {
        let one = steady_state(&rotor, &options.unbalance, Some(&cs), speed).unwrap();
        let z = one.displacement[dof];
        let got = &swept.response[k][0].v;
        assert!(
            (got.amplitude - z.norm()).abs() <= 1e-12 * z.norm(),
            "{speed}: {} vs {}",
            got.amplitude,
            z.norm()
        );
        assert!((got.phase_deg - z.arg().to_degrees()).abs() < 1e-9);
    }
}
