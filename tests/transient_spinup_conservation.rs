//! Spin-up terms of the time-domain core checked by conservation laws of a free rotor (no
//! bearings, free ends, no gravity), which hold only if the angular-acceleration terms are right:
//!
//! * **Linear momentum with the unbalance.** The unbalance force is the inertial force of the
//!   eccentric mass u = me at angle φ: F_v = u(Ω² cos φ + Ω' sin φ) = d/dt(uΩ sin φ). So for a free
//!   rotor P_Y = 1_vᵀ M q' − uΩ sin φ and P_Z = 1_wᵀ M q' + uΩ cos φ stay constant through a
//!   spin-up. Without the Ω' parts of the force they drift by u·ΔΩ.
//! * **Angular momentum about Z (Noether).** The Lagrangian holds the gyroscopic term only through
//!   −Ω∫ρI_p Γ'β, so a rigid tilt of the V-plane (v = x, Γ = 1: the null vector r of K) is a
//!   symmetry, and p = rᵀ(M q' + Ω K_st q) is conserved even while Ω changes, with K_st the
//!   V-plane rows of G. Dropping the Ω' K_st q term (or taking the W-plane rows) breaks it by the
//!   size of Ω rᵀ K_st q, which the test shows is many times the tolerance.
//!
//!   The unbalance also has an angular momentum about Z, −x_d·uΩ sin φ (x_d: the disk's
//!   position), which belongs in p.
//!
//! Newmark's average acceleration integrates these balances by the trapezoidal rule, so they hold
//! to O(h²), not to round-off: the trapezoidal error on a quantity turning at Ω is about
//! (Ωh)²/12 of it. The test checks that each drift is below ten times that (with Ω = 3000 rad/s,
//! h = 2e-5 s) and falls about four-fold when h is halved. Measured: P_Y, P_Z 4.9e-3, 5.6e-3 of
//! uΩ = 15 kg m/s, p 2.9e-3 of a 1.45 kg m²/s gyroscopic part (ratios 3.2–3.6 on halving h).
//! With the Ω' K_st term removed, p drifts by 3.0e-2 at both steps: caught by both checks.

use rotorcrack::analysis::transient::{
    InitialState, SimulationOptions, Simulator, SpeedSegment, Unbalance,
};
use rotorcrack::element::bearing::Bearing;
use rotorcrack::model::definition::EndCondition;
use rotorcrack::model::rotor::Rotor;

fn free_rotor() -> Rotor {
    let mut def = crate::common::beam(1.0, 0.05, 20, [EndCondition::Free; 2]);
    def.disks = vec![(0.6, crate::common::disk(8.0, 0.08, 0.045))];
    def.bearings = Vec::<(f64, Bearing)>::new();
    crate::common::build(def)
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Largest drift of (P_Y, P_Z, p) over a kick and a spin-up 0 → 3000 rad/s at 30 000 rad/s²
/// with internal step `h`, and the largest |uΩ| and gyroscopic part |Ω rᵀK_st q| met.
fn drifts(h: f64) -> ([f64; 3], f64, f64) {
    let rotor = free_rotor();
    let n = rotor.dof_count();
    let disk = rotor.disk_nodes[0];
    let x_disk = rotor.nodes_m[disk];
    let (u, phase) = (5e-3, 0.4);
    let opts = SimulationOptions {
        gravity: false,
        unbalance: vec![Unbalance {
            node: disk,
            amount_kg_m: u,
            phase_rad: phase,
        }],
        damping_ratio: 0.0,
        initial: InitialState::Rest,
        initial_speed_rad_s: 0.0,
        ..Default::default()
    };
    let mut sim = Simulator::new(&rotor, opts).unwrap();
    // a lateral kick at rest first (1 ms), so that the shaft whirls and tilts as it spins up
    let kick = (1e-3 / h).round() as usize;
    for _ in 0..kick {
        sim.step(h, SpeedSegment::constant(0.0), [300.0, -200.0])
            .unwrap();
    }
    // translations along Y and Z, and the rigid V-plane tilt r (v = x, Γ = 1)
    let (mut ones_v, mut ones_w, mut tilt) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    for (r, &g) in rotor.free_dofs.iter().enumerate() {
        let (node, local) = (g / 4, g % 4);
        match local {
            0 => {
                ones_v[r] = 1.0;
                tilt[r] = rotor.nodes_m[node];
            }
            1 => ones_w[r] = 1.0,
            3 => tilt[r] = 1.0,
            _ => {}
        }
    }
    let m = rotor.mass_band();
    let g = rotor.gyroscopic_band();
    // r is zero on the W rows, so rᵀ K_st q = rᵀ G q (K_st: the V-plane rows of G)
    let momenta = |sim: &Simulator| {
        let st = sim.state();
        let mut mv = vec![0.0; n];
        m.mul_add(1.0, &st.velocity, &mut mv);
        let mut gq = vec![0.0; n];
        g.mul_add(1.0, &st.displacement, &mut gq);
        let (s, c) = (st.angle_rad + phase).sin_cos();
        let spin = st.speed_rad_s;
        let py = dot(&ones_v, &mv) - u * spin * s;
        let pz = dot(&ones_w, &mv) + u * spin * c;
        let gyro = spin * dot(&tilt, &gq);
        let p = dot(&tilt, &mv) + gyro - x_disk * u * spin * s;
        (py, pz, p, gyro)
    };
    sim.step(h, SpeedSegment::constant(0.0), [0.0, 0.0])
        .unwrap();
    let start = momenta(&sim);
    let accel = 30_000.0;
    let steps = (0.1 / h).round() as usize;
    let mut worst = [0.0f64; 3];
    let mut largest_gyro: f64 = 0.0;
    for k in 0..steps {
        let seg = SpeedSegment {
            start_rad_s: accel * (k as f64 * h),
            acceleration_rad_s2: accel,
        };
        sim.step(h, seg, [0.0, 0.0]).unwrap();
        let now = momenta(&sim);
        worst[0] = worst[0].max((now.0 - start.0).abs());
        worst[1] = worst[1].max((now.1 - start.1).abs());
        worst[2] = worst[2].max((now.2 - start.2).abs());
        largest_gyro = largest_gyro.max(now.3.abs());
    }
    let speed = sim.state().speed_rad_s;
    assert!((speed - 3000.0).abs() < 1e-6, "{speed}");
    (worst, u * speed, largest_gyro)
}

#[test]
fn free_rotor_keeps_its_momenta_through_a_spin_up() {
    let (coarse, u_omega, gyro) = drifts(2e-5);
    let (fine, _, _) = drifts(1e-5);
    eprintln!(
        "h = 2e-5: drift P_Y {:.2e}, P_Z {:.2e} kg m/s (uΩ = {u_omega:.2e}), p {:.2e} kg m²/s \
         (gyroscopic part up to {gyro:.2e}); h = 1e-5: {:.2e}, {:.2e}, {:.2e}",
        coarse[0], coarse[1], coarse[2], fine[0], fine[1], fine[2]
    );
    let trapezoid = (3000.0f64 * 2e-5).powi(2) / 12.0;
    for (i, what) in ["P_Y", "P_Z", "p"].iter().enumerate() {
        let scale = if i < 2 { u_omega } else { gyro };
        assert!(
            coarse[i] < 10.0 * trapezoid * scale,
            "{what}: drift {} vs {scale}",
            coarse[i]
        );
        let ratio = coarse[i] / fine[i];
        assert!(
            (3.0..5.5).contains(&ratio),
            "{what}: h² convergence ratio {ratio}"
        );
    }
}
