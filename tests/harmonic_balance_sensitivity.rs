//! Derivatives of the harmonic balance by the implicit function theorem
//! (`harmonic_balance::sensitivity`) against central differences of whole balance solves, for
//! each kind of parameter an identification fits: a crack's depth, orientation and position (its
//! element moves with it), a bearing stiffness scale and the damping ratio.

use faer::c64;
use rotorcrack::analysis::harmonic_balance::sensitivity::ParameterChange;
use rotorcrack::analysis::harmonic_balance::{HarmonicBalanceOptions, LoadCase, Problem};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::{CrackDefinition, RotorDefinition};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::units::rad_s_of_rpm;

/// (x/L, α/R, θ [rad], bearing stiffness scale, damping ratio)
type Parameters = [f64; 5];

fn rotor_at(p: &Parameters) -> (Rotor, f64) {
    let mut def: RotorDefinition = ModelFile::default_model().definition().unwrap();
    for (_, b) in def.bearings.iter_mut() {
        for c in b.coefficients.iter_mut() {
            c.stiffness_n_m *= p[3];
        }
    }
    def.cracks.push(CrackDefinition {
        position_m: p[0] * def.length_m,
        depth_ratio: p[1],
        orientation_rad: p[2],
    });
    (Rotor::new(def).unwrap(), p[4])
}

fn options(damping: f64) -> HarmonicBalanceOptions {
    let mut o = HarmonicBalanceOptions::new(Vec::new(), damping);
    o.harmonics = 5;
    o
}

fn cases(rotor: &Rotor) -> Vec<LoadCase> {
    vec![
        LoadCase {
            gravity: true,
            unbalance: Vec::new(),
        },
        LoadCase {
            gravity: false,
            unbalance: vec![Unbalance {
                node: stations::reference_node(rotor),
                amount_kg_m: 1e-4,
                phase_rad: 0.7,
            }],
        },
    ]
}

/// Every parameter's IFT derivative equals the central difference of whole solves (step 1e-4)
/// at the disk, orders 0–3, at 1500 rpm, near 2X resonance (2480 rpm) and above the first
/// critical speed (5500 rpm), within 2e-4 of the derivative's largest component. Measured: depth
/// 1e-8, orientation 6e-10, bearing scale 5e-7, damping 6e-6. The position's residual difference
/// is strongly curved (its element's nodes move under a fixed displacement vector: at step 1e-4
/// the IFT was 1–12 % off, at 1e-5 1e-4, at 1e-6 1e-7 at 2480 rpm and at most 1.5e-4 over
/// these speeds), so it takes step 1e-6.
#[test]
fn ift_derivatives_equal_differences_of_whole_solves() {
    let base: Parameters = [0.35, 0.3, 0.7, 1.0, 0.02];
    let (rotor, damping) = rotor_at(&base);
    let problem = Problem::new(&rotor, &options(damping)).unwrap();
    let cases = cases(&rotor);
    let disk = stations::reference_node(&rotor);
    let dof = rotor.reduced(disk, 0).unwrap();
    let mut failures = Vec::new();
    for (k, name) in [
        "position",
        "depth",
        "orientation",
        "bearing scale",
        "damping",
    ]
    .iter()
    .enumerate()
    {
        // the residual at a fixed solution is strongly curved in the crack's position (its
        // element's nodes move under a fixed displacement vector): a short step there
        let h = if k == 0 { 1e-6 } else { 1e-4 };
        let at = |step: f64| {
            let mut plus = base;
            let mut minus = base;
            plus[k] += 0.5 * step;
            minus[k] -= 0.5 * step;
            (rotor_at(&plus), rotor_at(&minus))
        };
        let ((rp, dp), (rm, dm)) = at(h);
        assert_eq!(rp.dof_count(), rotor.dof_count(), "{name}");
        let (pp, pm) = (
            Problem::new(&rp, &options(dp)).unwrap(),
            Problem::new(&rm, &options(dm)).unwrap(),
        );
        let change = ParameterChange {
            plus: &pp,
            minus: &pm,
            step: h,
        };
        for rpm in [1500.0, 2480.0, 5500.0] {
            let speed = rad_s_of_rpm(rpm);
            let (solutions, derivatives) = problem
                .solve_cases_with_derivatives(speed, &cases, std::slice::from_ref(&change))
                .unwrap();
            // the base solution satisfies its own residual
            for (case, sol) in cases.iter().zip(&solutions) {
                let r = problem.residual(speed, &sol.harmonics, case).unwrap();
                let f: f64 = problem
                    .residual(
                        speed,
                        &vec![vec![c64::new(0.0, 0.0); rotor.dof_count()]; 6],
                        case,
                    )
                    .unwrap()
                    .iter()
                    .flatten()
                    .map(|v| v.norm_sqr())
                    .sum::<f64>()
                    .sqrt();
                let norm: f64 = r.iter().flatten().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
                assert!(norm <= 1e-9 * f, "{name} {rpm}: residual {norm:e} of {f:e}");
            }
            let ((fp, fdp), (fm, fdm)) = at(1e-4);
            let sp = Problem::new(&fp, &options(fdp))
                .unwrap()
                .solve_cases(speed, &cases)
                .unwrap();
            let sm = Problem::new(&fm, &options(fdm))
                .unwrap()
                .solve_cases(speed, &cases)
                .unwrap();
            for c in 0..cases.len() {
                let ift: Vec<c64> = (0..=3).map(|o| derivatives[0][c].order(dof, o)).collect();
                let fd: Vec<c64> = (0..=3)
                    .map(|o| (sp[c].order(dof, o) - sm[c].order(dof, o)) / 1e-4)
                    .collect();
                let scale = fd.iter().map(|v| v.norm()).fold(0.0, f64::max);
                let error = ift
                    .iter()
                    .zip(&fd)
                    .map(|(a, b)| (a - b).norm())
                    .fold(0.0, f64::max);
                println!(
                    "{name} at {rpm} rpm, case {c}: |dX| {scale:.3e}, IFT − FD {:.1e}",
                    error / scale.max(1e-300)
                );
                if error > 2e-4 * scale {
                    failures.push(format!("{name} at {rpm} rpm, case {c}: {ift:?} vs {fd:?}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Problems of another size are refused by name, not misread.
#[test]
fn a_change_of_mesh_is_refused() {
    let (rotor, damping) = rotor_at(&[0.35, 0.3, 0.7, 1.0, 0.02]);
    let mut def = ModelFile::default_model().definition().unwrap();
    def.elements = 30;
    let other = Rotor::new(def).unwrap();
    let problem = Problem::new(&rotor, &options(damping)).unwrap();
    let coarse = Problem::new(&other, &options(damping)).unwrap();
    let change = ParameterChange {
        plus: &coarse,
        minus: &coarse,
        step: 1e-4,
    };
    let e = problem
        .solve_cases_with_derivatives(100.0, &cases(&rotor), &[change])
        .unwrap_err()
        .to_string();
    assert!(e.contains("changes[0]"), "{e}");
}
