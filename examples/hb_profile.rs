//! Profile target: one harmonic-balance speed solved many times (`perf record` on it).
use rotorcrack::analysis::harmonic_balance::{HarmonicBalanceOptions, Problem};
use rotorcrack::analysis::stations;
use rotorcrack::analysis::unbalance::Unbalance;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
fn main() {
    let mut def = ModelFile::default_model().definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.35 * def.length_m,
        depth_ratio: 0.5,
        orientation_rad: 0.0,
    });
    let rotor = Rotor::new(def).unwrap();
    let mut o = HarmonicBalanceOptions::new(vec![], 0.02);
    o.unbalance = vec![Unbalance {
        node: stations::reference_node(&rotor),
        amount_kg_m: 1e-4,
        phase_rad: 0.0,
    }];
    let p = Problem::new(&rotor, &o).unwrap();
    let t = std::time::Instant::now();
    for k in 0..5000 {
        p.solve(258.0 + 1e-3 * k as f64).unwrap();
    }
    println!(
        "{:.1} µs per speed",
        t.elapsed().as_secs_f64() / 5000.0 * 1e6
    );
}
