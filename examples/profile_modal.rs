//! Runs the hot modal paths in a loop (for `perf record`); not part of the documented examples.
fn main() {
    let rotor = rotorcrack::model::ModelFile::default_model()
        .build()
        .unwrap();
    let which = std::env::args().nth(1).unwrap_or_default();
    if which == "campbell" {
        let speeds: Vec<f64> = (0..50).map(|i| 3141.6 * i as f64 / 49.0).collect();
        let opts = rotorcrack::campbell::CampbellOptions::default();
        for _ in 0..20 {
            rotorcrack::campbell::campbell(&rotor, &speeds, &opts).unwrap();
        }
        return;
    }
    for _ in 0..2000 {
        let speed = if which == "damped" { 300.0 } else { 0.0 };
        let _ = rotorcrack::modal::analyse(&rotor, speed, 8, rotorcrack::modal::Solver::Krylov)
            .unwrap();
    }
}
