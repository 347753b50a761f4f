//! Probes anywhere along the shaft (issue 15): the translation between nodes, interpolated with
//! the Timoshenko element's shape functions, equals the node values at the nodes and follows
//! the static sag of a coarse mesh to what a four-times finer mesh computes.

use rotorcrack::analysis::stations::Probe;
use rotorcrack::analysis::transient::{InitialState, SimulationOptions, Simulator};
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;

fn sagged(elements: usize) -> (Rotor, Vec<f64>) {
    let mut def = ModelFile::default_model().definition().unwrap();
    def.elements = elements;
    let rotor = Rotor::new(def).unwrap();
    let sim = Simulator::new(
        &rotor,
        SimulationOptions {
            gravity: true,
            unbalance: vec![],
            damping_ratio: 0.0,
            initial: InitialState::Static,
            initial_speed_rad_s: 0.0,
            ..Default::default()
        },
    )
    .unwrap();
    let q = sim.state().displacement.clone();
    (rotor, q)
}

#[test]
fn probes_between_nodes_follow_the_static_sag() {
    let (coarse, q) = sagged(25);
    let (fine, qf) = sagged(100);
    // at the nodes: the node values themselves
    for (n, &x) in coarse.nodes_m.iter().enumerate() {
        let probe = Probe::at(&coarse, x).unwrap();
        // what a reduced model must keep for this reading: the node alone
        assert_eq!(probe.nodes(), vec![n], "probe at node {n}");
        let p = probe.displacement_m(&q);
        let node = [0, 1].map(|k| coarse.reduced(n, k).map_or(0.0, |i| q[i]));
        assert!((p[0] - node[0]).abs() <= 1e-15 && (p[1] - node[1]).abs() <= 1e-15);
    }
    // between them: the coarse mesh's interpolation against the fine mesh, and against a
    // straight line between the coarse nodes
    let sag = q.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let (mut worst, mut worst_linear) = (0.0f64, 0.0f64);
    for w in coarse.nodes_m.windows(2).enumerate() {
        let (e, pair) = w;
        let x = 0.5 * (pair[0] + pair[1]);
        let probe = Probe::at(&coarse, x).unwrap();
        assert_eq!(probe.nodes(), vec![e, e + 1], "probe inside element {e}");
        let here = probe.displacement_m(&q)[0];
        let reference = Probe::at(&fine, x).unwrap().displacement_m(&qf)[0];
        let v = |n: usize| coarse.reduced(n, 0).map_or(0.0, |i| q[i]);
        let linear = 0.5 * (v(e) + v(e + 1));
        worst = worst.max((here - reference).abs());
        worst_linear = worst_linear.max((linear - reference).abs());
    }
    eprintln!(
        "static sag {sag:.3e} m; midpoint error, shape functions {:.2e}, straight line {:.2e} (of the sag)",
        worst / sag,
        worst_linear / sag
    );
    assert!(worst < 1e-4 * sag, "{worst} of {sag}");
    assert!(worst_linear > 10.0 * worst, "{worst_linear} vs {worst}");
}

#[test]
fn a_probe_off_the_shaft_is_refused() {
    let (rotor, _) = sagged(25);
    for x in [-1e-3, rotor.definition.length_m + 1e-3, f64::NAN] {
        let e = Probe::at(&rotor, x).unwrap_err().to_string();
        assert!(e.contains("probe position"), "{e}");
    }
}
