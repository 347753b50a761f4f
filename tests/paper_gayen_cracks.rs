//! The seed paper's crack results and the crack trends of its §4.2 and §4.5.
//!
//! * Table 3 (ϖ of the weak-plane modes 1–3; SS, non-spinning, L/D = 12.5, one open crack
//!   α/R = 0.6 at midspan, graded SS/ZrO2, convention A). Mode 2 has its node at midspan, so the
//!   crack barely moves it: hard test 0.5 %. Modes 1 and 3 are ~16 % and ~8 % above the paper
//!   with the standard LEFM flexibility (our 3.1135 and 9.1189 at k = 0.5, ΔT = 0 vs 2.6237 and
//!   8.4184, exactly the independent prototype of docs/physics.md §6); with every compliance scaled by
//!   π² ≈ 9.87 all 18 entries agree within 1.5 % (docs/physics.md §6 explains the π²).
//! * Table 2 (ω/ω₀ of the fundamental, L/D = 8, crack 1 α/R = 0.2 at 0.35 L, crack 2 varied):
//!   Sekhar's rotor is unknown; ours is a homogeneous SS shaft. ±5 % except the entries that
//!   contradict the symmetry of any SS shaft (see `table2_two_cracks`).
//! * docs/physics.md §7 sensitivities (homogeneous SS steel, L/D = 12.5, midspan open crack).

use crate::common::*;
use rotorcrack::analysis::modal::{Plane, Solver, analyse};
use rotorcrack::crack::flexibility::{
    CrackCompliance, FlexibilityOptions, Opening, crack_compliance,
};
use rotorcrack::material::Constituent;
use rotorcrack::model::definition::EndCondition::*;
use rotorcrack::model::definition::{CrackDefinition, RotorDefinition};
use rotorcrack::paper;
use rotorcrack::section::{CeramicAt, GradationLaw, GradedMaterial, ShaftMaterial};

fn graded(k: f64, rise: f64) -> ShaftMaterial {
    ShaftMaterial::Graded(Box::new(GradedMaterial {
        metal: Constituent::sus304(),
        ceramic: Constituent::zro2(),
        law: GradationLaw::Power,
        gradient_index: k,
        ceramic_at: CeramicAt::Core,
        temperature_k: 300.0 + rise,
    }))
}

fn crack(x: f64, depth: f64, theta_deg: f64) -> CrackDefinition {
    CrackDefinition {
        position_m: x,
        depth_ratio: depth,
        orientation_rad: theta_deg.to_radians(),
    }
}

// Tables 2 and 3 are checked on `rotorcrack::paper`'s data, the same numbers that
// `cargo run --release --example paper` writes into its report.

/// Mode 2 (node at the crack). At ΔT = 300 K the paper's values cannot be reproduced: ours are
/// 6.1132 (k = 0.5) and 6.0893 (k = 3) against the printed 6.0231 and 6.0352, 1.5 % and 0.9 % off,
/// while ΔT = 0 and 600 K agree within 0.5 %. The crack moves this mode by < 0.05 % (our healthy
/// shaft gives 6.1142 and 6.0902, the independent prototype of docs/physics.md §6 the same), so the
/// gap is in the paper's material data at 600 K, not in the crack model; there we check the
/// crack's small effect instead.
#[test]
fn table3_second_mode_with_standard_flexibility() {
    let table = paper::table3().unwrap();
    assert_eq!(table.len(), 6);
    for c in &table {
        let (k, rise, w, p) = (c.gradient_index, c.rise_k, c.standard, c.paper);
        if rise == 300.0 {
            let w0 = c.healthy[1];
            assert!(
                w[1] < w0 && rel(w[1], w0) < 5e-4,
                "k={k}: cracked {} healthy {w0}",
                w[1]
            );
            assert!(
                rel(w[1], p[1]) > 5e-3,
                "k={k}: the paper's ΔT = 300 K value is now matched; update the comment"
            );
            continue;
        }
        assert!(
            rel(w[1], p[1]) < 5e-3,
            "k={k} ΔT={rise}: ϖ₂ {} vs paper {}",
            w[1],
            p[1]
        );
        // modes 1 and 3 sit well above the paper (see the file header); the prototype agrees
        if k == 0.5 && rise == 0.0 {
            assert!(
                rel(w[0], 3.1135) < 5e-4 && rel(w[2], 9.1189) < 5e-4,
                "{w:?}"
            );
        }
    }
}

#[test]
fn table3_with_compliance_scale_pi_squared() {
    for c in paper::table3().unwrap() {
        for n in 0..3 {
            assert!(
                rel(c.scaled[n], c.paper[n]) < 1.5e-2,
                "k={} ΔT={} mode {}: {} vs paper {}",
                c.gradient_index,
                c.rise_k,
                n + 1,
                c.scaled[n],
                c.paper[n]
            );
        }
    }
}

/// Paper Table 2 "Present" column. On any SS shaft with symmetric supports, crack 2 at 0.15 L and
/// at 0.85 L are mirror images with respect to crack 1's small effect, so their ratios must be
/// close; the paper's 0.915 vs 0.969 (α₂/R = 0.8) cannot both hold. We get 0.957/0.957 there.
#[test]
fn table2_two_cracks() {
    // the independent prototype of docs/physics.md §6 (same model: SS, standard LFC, plane stress),
    // rows α₂/R = 0.4, 0.6, 0.8, columns L_c2/L = 0.15, 0.25, 0.45, 0.85
    let prototype = [
        [0.987, 0.978, 0.963, 0.988],
        [0.976, 0.952, 0.917, 0.976],
        [0.957, 0.910, 0.850, 0.957],
    ];
    let cells = paper::table2().unwrap();
    assert_eq!(cells.len(), 12);
    for (row, proto) in cells.chunks(4).zip(prototype) {
        let depth = row[0].depth2;
        // symmetry of our own model (crack 1 is shallow and off-centre, so only approximately)
        assert!(
            (row[0].ours - row[3].ours).abs() < 0.01,
            "α₂={depth}: {} vs {}",
            row[0].ours,
            row[3].ours
        );
        for (cell, q) in row.iter().zip(proto) {
            let (o, p, c) = (cell.ours, cell.paper, cell.position2);
            assert!(
                (o - q).abs() <= 0.0015,
                "α₂/R={depth}, L_c2/L={c}: ours {o:.4} vs prototype {q}"
            );
            if depth == 0.8 && c == 0.25 {
                // not reproducible: ours 0.9105, paper 0.859 (6.0 %); Sekhar's rotor is unknown and,
                // by the 0.15/0.85 asymmetry of the same row, not a symmetric SS shaft
                assert!(rel(o, p) > 0.05);
                continue;
            }
            assert!(
                rel(o, p) < 0.05,
                "α₂/R={depth}, L_c2/L={c}: ours {o:.4} vs paper {p}"
            );
        }
    }
}

/// docs/physics.md §7: % change of the weak/strong mode 1 and the weak mode 3 for a midspan open crack
/// (homogeneous steel, SS, L/D = 12.5); quoted to two significant digits.
#[test]
fn sensitivity_of_a_midspan_crack() {
    // (α/R, weak 1, strong 1, weak 3) in %, with half a unit of the last printed digit
    let table: [(f64, [f64; 3], [f64; 3]); 4] = [
        (0.2, [-0.45, -0.03, -0.40], [0.005, 0.005, 0.005]),
        (0.4, [-2.2, -0.34, -1.9], [0.05, 0.005, 0.05]),
        (0.6, [-5.4, -1.5, -4.5], [0.05, 0.05, 0.1]),
        (0.8, [-10.5, -4.8, -8.2], [0.05, 0.05, 0.1]),
    ];
    // Mode 3 of a deep crack depends on the mesh around the crack at the 1 % level (α/R = 0.6:
    // −4.552 / −4.592 / −4.602 % with 25 / 50 / 100 elements; α/R = 0.8: −8.186 / −8.257 / −8.277 %),
    // so for it the tolerance adds 0.05 percentage points of discretisation to the rounding.
    let healthy = {
        let rotor = build(beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]));
        analyse(&rotor, 0.0, 6, Solver::Krylov).unwrap()
    };
    let w0 = [
        healthy.modes[0].frequency_rad_s,
        healthy.modes[4].frequency_rad_s,
    ];
    for (depth, want, tol) in table {
        let mut d = beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]);
        d.cracks = vec![crack(0.625, depth, 180.0)];
        let rotor = build(d);
        let res = analyse(&rotor, 0.0, 6, Solver::Krylov).unwrap();
        let v: Vec<f64> = res
            .modes
            .iter()
            .filter(|m| m.plane == Some(Plane::V))
            .map(|m| m.frequency_rad_s)
            .collect();
        let h: Vec<f64> = res
            .modes
            .iter()
            .filter(|m| m.plane == Some(Plane::H))
            .map(|m| m.frequency_rad_s)
            .collect();
        let pct = |w: f64, w0: f64| 100.0 * (w / w0 - 1.0);
        let got = [pct(v[0], w0[0]), pct(h[0], w0[0]), pct(v[2], w0[1])];
        for ((g, w), t) in got.iter().zip(want).zip(tol) {
            assert!(
                (g - w).abs() <= t + 1e-12,
                "α/R={depth}: {g:.4} % vs {w} % (tol {t})"
            );
        }
    }
}

/// docs/physics.md §4: a fully open crack turned to any angle leaves both bending frequencies
/// unchanged; only the planes of the modes turn with it.
#[test]
fn open_crack_orientation_turns_the_planes_only() {
    let freqs = |theta: f64| {
        let mut d = beam(1.25, 0.1, 25, [SimplySupported, SimplySupported]);
        d.cracks = vec![crack(0.5, 0.6, theta)];
        d.crack_model.breathing = rotorcrack::crack::breathing::BreathingLaw::Open;
        let rotor = build(d);
        analyse(&rotor, 0.0, 4, Solver::Krylov).unwrap().modes
    };
    let reference = freqs(180.0);
    for theta in [30.0, 77.0, 135.0] {
        let m = freqs(theta);
        for (a, b) in m.iter().zip(&reference) {
            assert!(
                rel(a.frequency_rad_s, b.frequency_rad_s) < 1e-9,
                "θ={theta}: {} vs {}",
                a.frequency_rad_s,
                b.frequency_rad_s
            );
        }
        // the weak mode moves along the crack mouth direction θ (mod 180°)
        let pol = m[0].polarisation_deg.unwrap();
        let want = theta % 180.0;
        assert!(
            (pol - want).abs() < 1e-6 || (pol - want).abs() > 180.0 - 1e-6,
            "θ={theta}: polarisation {pol}"
        );
    }
}

fn nd(c: &CrackCompliance, r: f64) -> CrackCompliance {
    c.nondimensional(
        Constituent::sus304().at(300.0).unwrap().youngs_modulus_pa,
        r,
    )
}

/// §4.2: the LFC grows as k falls (less metal), as ΔT rises (softer), and as the crack opens.
#[test]
fn lfc_trends_of_section_4_2() {
    let r = 0.05;
    let o = FlexibilityOptions::default();
    let c = |k: f64, rise: f64, opening: Opening| {
        nd(
            &crack_compliance(&graded(k, rise), r, 0.8, opening, &o).unwrap(),
            r,
        )
    };
    // docs/physics.md §4 verified values of the opening compliance, ΔT = 0, convention A
    assert!(
        rel(c(3.0, 0.0, Opening::Full).c44, 12.82) < 1e-3,
        "{}",
        c(3.0, 0.0, Opening::Full).c44
    );
    assert!(
        rel(c(0.5, 0.0, Opening::Full).c44, 14.27) < 1e-3,
        "{}",
        c(0.5, 0.0, Opening::Full).c44
    );
    let ks = [0.5, 1.0, 3.0, 5.0, 10.0];
    for w in ks.windows(2) {
        let (a, b) = (c(w[0], 0.0, Opening::Full), c(w[1], 0.0, Opening::Full));
        assert!(a.c11 > b.c11 && a.c44 > b.c44, "k {} → {}", w[0], w[1]);
    }
    for w in [0.0, 300.0, 600.0].windows(2) {
        let (a, b) = (c(5.0, w[0], Opening::Full), c(5.0, w[1], Opening::Full));
        assert!(b.c11 > a.c11 && b.c44 > a.c44, "ΔT {} → {}", w[0], w[1]);
    }
    let mut last = 0.0;
    for deg in [0.0, 45.0, 90.0, 135.0, 180.0] {
        let v = c(
            5.0,
            0.0,
            Opening::Partial {
                orientation_rad: f64::to_radians(deg),
            },
        )
        .c44;
        assert!(v >= last, "θ={deg}: {v} < {last}");
        last = v;
    }
}

/// §4.5 (Fig. 5 configuration): two cracks α/R = 0.8 at 0.34 L and 0.5 L, θ₁ = 180°, k = 5, L/D = 12.5,
/// paper rotor with bearings. The reduction of ω_1V is largest at θ₂ = 180°.
///
/// The paper also says the % reduction falls as ΔT rises, "even though the difference is not
/// significant". Our model gives the opposite sign (7.92 % at ΔT = 0, 8.37 % at 300 K for
/// θ₂ = 180°): with the ceramic core softening faster than the metal skin, the crack compliance
/// (weighted towards the deep, ceramic-rich part of the face) grows faster than EI falls. A paper
/// that evaluated E at the depth coordinate instead of the radius (its Eqs. 2 and 6 both use
/// "y") would see the skin's properties there and the opposite trend. We test only that the
/// difference is small, as the paper says.
#[test]
fn two_crack_trends_of_section_4_5() {
    let reduction = |theta2: f64, rise: f64| {
        let mut file = rotorcrack::model::file::ModelFile::default_model();
        file.material.temperature_rise_k = Some(rise);
        let healthy = file.build().unwrap();
        let mut def = file.definition().unwrap();
        def.cracks = vec![
            crack(0.34 * 1.25, 0.8, 180.0),
            crack(0.5 * 1.25, 0.8, theta2),
        ];
        let cracked = build(def);
        let w0 = analyse(&healthy, 0.0, 1, Solver::Krylov).unwrap().modes[0].frequency_rad_s;
        let res = analyse(&cracked, 0.0, 2, Solver::Krylov).unwrap();
        // ω_1V: of the two lowest (planar) modes, the one polarised closest to Y
        let off_y = |m: &rotorcrack::analysis::modal::Mode| {
            let p = m.polarisation_deg.expect("planar at rest");
            p.min(180.0 - p)
        };
        let v = res
            .modes
            .iter()
            .min_by(|a, b| off_y(a).total_cmp(&off_y(b)))
            .unwrap()
            .frequency_rad_s;
        100.0 * (1.0 - v / w0)
    };
    let at = |rise: f64| [0.0, 60.0, 120.0, 180.0].map(|t| reduction(t, rise));
    let cold = at(0.0);
    for w in cold.windows(2) {
        assert!(
            w[1] > w[0],
            "reduction should grow towards θ₂ = 180°: {cold:?}"
        );
    }
    let hot = at(300.0);
    assert!(
        (hot[3] - cold[3]).abs() < 1.0,
        "ΔT changes the reduction by {} points",
        hot[3] - cold[3]
    );
    // the larger of two cracks dominates: a 0.8 crack with a 0.2 crack ≈ the 0.8 crack alone
    let mut file = rotorcrack::model::file::ModelFile::default_model()
        .definition()
        .unwrap();
    let w_of = |cracks: Vec<CrackDefinition>, def: &mut RotorDefinition| {
        def.cracks = cracks;
        analyse(&build(def.clone()), 0.0, 1, Solver::Krylov)
            .unwrap()
            .modes[0]
            .frequency_rad_s
    };
    let w0 = w_of(vec![], &mut file);
    let big = w0 - w_of(vec![crack(0.5 * 1.25, 0.8, 180.0)], &mut file);
    let small = w0 - w_of(vec![crack(0.34 * 1.25, 0.2, 180.0)], &mut file);
    let both = w0
        - w_of(
            vec![
                crack(0.5 * 1.25, 0.8, 180.0),
                crack(0.34 * 1.25, 0.2, 180.0),
            ],
            &mut file,
        );
    assert!(
        big > 10.0 * small && (both - big).abs() < 0.2 * big,
        "big {big} small {small} both {both}"
    );
}
