//! Rotating and damped rotors against analytic solutions written independently of the FE code.
//!
//! 1. Rigid disk on a massless Euler–Bernoulli shaft (offset disk, so translation and tilt
//!    couple): forward/backward whirl frequencies from the quartic
//!    $(k_{11}-m\omega^2)(k_{22}-I_d\omega^2+I_p\Omega\omega)-k_{12}^2=0$ in the complex coordinates
//!    $u=v+iw$, $\phi=\Gamma-i\beta$ (positive roots forward, negative backward), with the SS-beam
//!    influence coefficients $a^2b^2/(3EIL)$, $ab(b-a)/(3EIL)$, $(a^2-ab+b^2)/(3EIL)$.
//! 2. Rigid rotor on damped bearings: cylindrical mode $m s^2 + 2cs + 2k = 0$ and conical mode
//!    $I_t s^2 + (c_r - i\Omega I_p)s + k_r = 0$, which checks the real parts (log decrements), not
//!    only frequencies, for both the Krylov and the dense solver.
//! 3. docs/physics.md §3 gate values (independent prototype): disk 20 kg, Id 0.5, Ip 1.0 kg m².

use crate::common::*;
use faer::c64;
use rotorcrack::analysis::modal::{Solver, Whirl, analyse};
use rotorcrack::material::IsotropicProperties;
use rotorcrack::model::definition::EndCondition::*;
use rotorcrack::section::ShaftMaterial;

#[test]
fn offset_disk_on_massless_shaft_matches_gyroscopic_quartic() {
    let OffsetDisk {
        k11,
        k12,
        k22,
        m,
        id,
        ip,
        rotor,
    } = offset_disk();
    for speed in [0.0, 300.0, 1500.0] {
        let quartic = |w: f64| (k11 - m * w * w) * (k22 - id * w * w + ip * speed * w) - k12 * k12;
        let r = roots(quartic, -20000.0, 20000.0, 200_000);
        assert_eq!(r.len(), 4, "quartic roots {r:?}");
        let mut fw: Vec<f64> = r.iter().filter(|w| **w > 0.0).copied().collect();
        let mut bw: Vec<f64> = r.iter().filter(|w| **w < 0.0).map(|w| -w).collect();
        fw.sort_by(f64::total_cmp);
        bw.sort_by(f64::total_cmp);
        let res = analyse(&rotor, speed, 4, Solver::Krylov).unwrap();
        let mut got_fw: Vec<f64> = Vec::new();
        let mut got_bw: Vec<f64> = Vec::new();
        for md in &res.modes {
            match md.whirl {
                Whirl::Forward => got_fw.push(md.frequency_rad_s),
                Whirl::Backward => got_bw.push(md.frequency_rad_s),
                Whirl::None => {
                    assert_eq!(speed, 0.0, "planar mode while spinning");
                    got_fw.push(md.frequency_rad_s);
                    got_bw.push(md.frequency_rad_s);
                }
            }
        }
        if speed == 0.0 {
            got_fw.dedup_by(|x, y| rel(*x, *y) < 1e-9);
            got_bw = got_fw.clone();
        }
        for (g, want) in got_fw.iter().zip(&fw) {
            assert!(rel(*g, *want) < 2e-4, "Ω={speed}: FW {g} vs {want}");
        }
        for (g, want) in got_bw.iter().zip(&bw) {
            assert!(rel(*g, *want) < 2e-4, "Ω={speed}: BW {g} vs {want}");
        }
    }
}

/// Rigid rotor on two damped bearings: cylindrical and conical modes with log decrements.
#[test]
fn rigid_rotor_on_damped_bearings_log_decrements() {
    let (l, dia) = (0.5_f64, 0.05_f64);
    let (k, c) = (1.0e6, 400.0);
    let rho = 7800.0;
    let e = 2.1e15; // 1e4 × steel: shaft flexibility changes ω by ~1e-7
    let pi = std::f64::consts::PI;
    let (md, ip_d, id_d) = (8.0, 0.02, 0.012);
    let mut def = beam(l, dia, 20, [Free, Free]);
    def.material = ShaftMaterial::Homogeneous(IsotropicProperties {
        youngs_modulus_pa: e,
        poisson_ratio: 0.3,
        density_kg_m3: rho,
    });
    def.disks = vec![(0.5 * l, disk(md, ip_d, id_d))];
    def.bearings = vec![(0.0, bearing(k, c, 0.0)), (l, bearing(k, c, 0.0))];
    let rotor = build(def);
    let area = pi * dia * dia / 4.0;
    let i_sec = pi * dia.powi(4) / 64.0;
    let m_tot = md + rho * area * l;
    let i_t = id_d + rho * area * l.powi(3) / 12.0 + rho * i_sec * l;
    let i_p = ip_d + 2.0 * rho * i_sec * l;
    let (k_r, c_r) = (2.0 * k * (l / 2.0).powi(2), 2.0 * c * (l / 2.0).powi(2));
    for speed in [0.0, 800.0] {
        // cylindrical: m s² + 2c s + 2k = 0 (no gyroscopic coupling)
        let sc = quadratic(
            c64::new(m_tot, 0.0),
            c64::new(2.0 * c, 0.0),
            c64::new(2.0 * k, 0.0),
        );
        // conical: I_t s² + (c_r − iΩI_p) s + k_r = 0; Im s > 0 forward, Im s < 0 backward
        let sk = quadratic(
            c64::new(i_t, 0.0),
            c64::new(c_r, -speed * i_p),
            c64::new(k_r, 0.0),
        );
        let mut expected: Vec<(f64, f64, Option<Whirl>)> = Vec::new();
        for s in sc.iter().chain(&sk) {
            let conical = sk.contains(s);
            let whirl = if !conical || speed == 0.0 {
                None
            } else if s.im > 0.0 {
                Some(Whirl::Forward)
            } else {
                Some(Whirl::Backward)
            };
            let s = if s.im < 0.0 { s.conj() } else { *s };
            expected.push((s.im, -2.0 * pi * s.re / s.im, whirl));
        }
        expected.sort_by(|a, b| a.0.total_cmp(&b.0));
        for solver in [Solver::Krylov, Solver::Dense] {
            let res = analyse(&rotor, speed, 4, solver).unwrap();
            assert_eq!(res.modes.len(), 4);
            for (mode, (w, dec, whirl)) in res.modes.iter().zip(&expected) {
                assert!(
                    rel(mode.frequency_rad_s, *w) < 1e-5,
                    "{solver:?} Ω={speed}: ω {} vs {w}",
                    mode.frequency_rad_s
                );
                assert!(
                    rel(mode.log_dec, *dec) < 1e-5,
                    "{solver:?} Ω={speed}: δ {} vs {dec}",
                    mode.log_dec
                );
                if let Some(wh) = whirl {
                    assert_eq!(mode.whirl, *wh, "{solver:?} Ω={speed} mode at {w}");
                }
            }
        }
    }
}

fn quadratic(a: c64, b: c64, c: c64) -> [c64; 2] {
    let disc = (b * b - c64::new(4.0, 0.0) * a * c).sqrt();
    [
        (-b + disc) / (c64::new(2.0, 0.0) * a),
        (-b - disc) / (c64::new(2.0, 0.0) * a),
    ]
}

/// docs/physics.md §3 gate test: forward whirl rises, backward falls (values from the independent
/// prototype, quoted to 5 significant digits).
#[test]
fn gyroscopic_gate_values() {
    let mut def = beam(1.25, 0.1, 20, [SimplySupported, SimplySupported]);
    def.disks = vec![(5.0 / 20.0 * 1.25, disk(20.0, 1.0, 0.5))];
    let rotor = build(def);
    let still = analyse(&rotor, 0.0, 2, Solver::Krylov).unwrap();
    assert!(
        rel(still.modes[0].frequency_rad_s, 710.76) < 1e-5,
        "{}",
        still.modes[0].frequency_rad_s
    );
    let spin = analyse(&rotor, 2000.0, 2, Solver::Krylov).unwrap();
    let (bw, fw) = (&spin.modes[0], &spin.modes[1]);
    assert_eq!(bw.whirl, Whirl::Backward);
    assert_eq!(fw.whirl, Whirl::Forward);
    assert!(
        rel(bw.frequency_rad_s, 641.81) < 1e-5,
        "BW {}",
        bw.frequency_rad_s
    );
    assert!(
        rel(fw.frequency_rad_s, 776.24) < 1e-5,
        "FW {}",
        fw.frequency_rad_s
    );
    // undamped: log decrements vanish
    assert!(bw.log_dec.abs() < 1e-8 && fw.log_dec.abs() < 1e-8);
}

/// The Krylov solver agrees with the dense oracle on the default paper rotor at speed.
#[test]
fn krylov_matches_dense_on_paper_rotor() {
    let rotor = rotorcrack::model::file::ModelFile::default_model()
        .build()
        .unwrap();
    for speed in [0.0, 1000.0, 5000.0] {
        let a = analyse(&rotor, speed, 8, Solver::Krylov).unwrap();
        let b = analyse(&rotor, speed, 8, Solver::Dense).unwrap();
        for (x, y) in a.modes.iter().zip(&b.modes) {
            assert!(
                rel(x.frequency_rad_s, y.frequency_rad_s) < 1e-9,
                "Ω={speed}: {} vs {}",
                x.frequency_rad_s,
                y.frequency_rad_s
            );
            assert_eq!(x.whirl, y.whirl);
        }
    }
}
