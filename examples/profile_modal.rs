//! Runs hot paths in a loop (for `perf record` and quick timing); not a documented example.
fn main() {
    let rotor = rotorcrack::model::ModelFile::default_model()
        .build()
        .unwrap();
    let which = std::env::args().nth(1).unwrap_or_default();
    if which == "lfc" || which == "lfc-after-dense" {
        if which == "lfc-after-dense" {
            let _ = rotorcrack::modal::analyse(&rotor, 300.0, 8, rotorcrack::modal::Solver::Dense)
                .unwrap();
        }
        use rotorcrack::crack::flexibility::{FlexibilityOptions, Opening, crack_compliance};
        let m = rotorcrack::paper::graded_material(5.0, 0.0);
        let o = FlexibilityOptions::default();
        let t = std::time::Instant::now();
        for i in 0..2000 {
            let d = 0.6 + 0.0 * i as f64;
            std::hint::black_box(crack_compliance(&m, 0.05, d, Opening::Full, &o).unwrap());
        }
        println!("{:.1} µs per LFC", t.elapsed().as_secs_f64() / 2000.0 * 1e6);
        return;
    }
    if which == "campbell" {
        let speeds: Vec<f64> = (0..50).map(|i| 3141.6 * i as f64 / 49.0).collect();
        for orders in [vec![1.0], vec![]] {
            let opts = rotorcrack::campbell::CampbellOptions {
                speeds_rad_s: speeds.clone(),
                orders: orders.clone(),
                ..Default::default()
            };
            let c = rotorcrack::campbell::run(&rotor, &opts).unwrap();
            println!("full solves: {}", c.full_solves);
            let t = std::time::Instant::now();
            for _ in 0..10 {
                rotorcrack::campbell::run(&rotor, &opts).unwrap();
            }
            println!(
                "campbell 50 speeds, orders {orders:?}: {:.1} ms",
                t.elapsed().as_secs_f64() / 10.0 * 1e3
            );
        }
        return;
    }
    let t = std::time::Instant::now();
    for _ in 0..2000 {
        let speed = if which == "damped" { 300.0 } else { 0.0 };
        let _ = rotorcrack::modal::analyse(&rotor, speed, 8, rotorcrack::modal::Solver::Krylov)
            .unwrap();
    }
    println!(
        "{:.1} µs per modal",
        t.elapsed().as_secs_f64() / 2000.0 * 1e6
    );
}
