//! Crack maps (`rotorcrack::analysis::sweep`): each grid point equals a direct solve of that cracked rotor,
//! the result does not depend on the number of threads, the symmetric paper rotor gives
//! mirror-symmetric maps, and frequencies fall with the temperature rise.

use rotorcrack::analysis::sweep::{self, SweepGrid};
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

fn grid() -> SweepGrid {
    SweepGrid {
        positions: vec![0.2, 0.35, 0.65, 0.8],
        depth_ratios: vec![0.3, 0.6],
        orientations_deg: vec![180.0, 60.0],
        temperature_rises_k: vec![0.0, 300.0],
        modes: 4,
    }
}

#[test]
fn grid_points_equal_direct_solves_and_threads_do_not_matter() {
    let file = ModelFile::default_model();
    let g = grid();
    let parallel = sweep::run(&file.build().unwrap(), &g).unwrap();
    let serial = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap()
        .install(|| sweep::run(&file.build().unwrap(), &g).unwrap());
    assert_eq!(parallel.points, serial.points);
    assert_eq!(parallel.points.len(), 4 * 2 * 2 * 2);
    // one point by hand: 0.65 L, α/R = 0.6, θ = 60°, ΔT = 300 K
    let p = parallel
        .points
        .iter()
        .find(|p| {
            p.position == 0.65
                && p.depth_ratio == 0.6
                && p.orientation_deg == 60.0
                && p.temperature_rise_k == 300.0
        })
        .unwrap();
    let mut hot = file.clone();
    hot.material.temperature_rise_k = Some(300.0);
    let mut def = hot.definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.65 * def.length_m,
        depth_ratio: 0.6,
        orientation_rad: 60f64.to_radians(),
    });
    let direct = rotorcrack::analysis::modal::analyse(
        &Rotor::new(def).unwrap(),
        0.0,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap();
    for (a, m) in p.frequencies_hz.iter().zip(&direct.modes) {
        assert_eq!(*a, m.frequency_hz);
    }
    assert!(
        p.ratios.iter().all(|r| *r < 1.0 && *r > 0.9),
        "{:?}",
        p.ratios
    );
    // the rise lowers the healthy frequencies (the graded shaft softens)
    assert!(parallel.healthy_hz[1][0] < 0.99 * parallel.healthy_hz[0][0]);
}

/// The paper rotor is symmetric (midspan disk, equal bearings at both ends): a crack at x and at
/// L − x gives the same frequencies, up to the mesh: the nodes are laid out from the left end, so
/// mirrored cracks sit in elements of slightly different lengths (measured: 2.7e-7 in the
/// ratios, three orders below a 0.1 % frequency measurement).
#[test]
fn symmetric_rotor_gives_mirror_symmetric_maps() {
    let file = ModelFile::default_model();
    let map = sweep::run(&file.build().unwrap(), &grid()).unwrap();
    let mut worst: f64 = 0.0;
    for p in &map.points {
        let q = map
            .points
            .iter()
            .find(|q| {
                (q.position - (1.0 - p.position)).abs() < 1e-12
                    && q.depth_ratio == p.depth_ratio
                    && q.orientation_deg == p.orientation_deg
                    && q.temperature_rise_k == p.temperature_rise_k
            })
            .unwrap();
        for (a, b) in p.ratios.iter().zip(&q.ratios) {
            worst = worst.max((a - b).abs());
        }
    }
    assert!(worst < 1e-6, "mirror asymmetry {worst:e}");
}

#[test]
fn bad_grids_are_refused() {
    let file = ModelFile::default_model();
    let mut g = grid();
    g.positions = vec![];
    assert!(sweep::run(&file.build().unwrap(), &g).is_err());
    let mut g = grid();
    g.positions = vec![1.2];
    let e = sweep::run(&file.build().unwrap(), &g)
        .unwrap_err()
        .to_string();
    assert!(e.contains("crack"), "{e}");
    let mut g = grid();
    g.modes = 0;
    assert!(sweep::run(&file.build().unwrap(), &g).is_err());
}
