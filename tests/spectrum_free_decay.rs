//! Spectral peaks of a simulated free decay against the eigen-solver: the signal path of crack
//! identification (time response → spectrum → natural frequencies) checked end to end.
//!
//! The paper rotor with an open crack turned to 60° (at rest) and 0.02 % Rayleigh damping is kicked
//! at the disk and rings down for 8 s; the peaks of the disk signals' spectra must match the
//! damped natural frequencies of `modal::analyse_system` within their reported uncertainty, once
//! the integrator's own frequency error is taken out: average acceleration rings at
//! (2/h)·atan(ωh/2), 2.2e-4 below ω at h = 1e-4 s (0.14 bin here, measured as such). The damping
//! is light so that the record is nearly steady: at 0.1 % the decay over the window widened the
//! first peak to 0.65 bin and biased it by 0.08 bin. The
//! crack splits the first pair by 1.2 Hz and polarises it, so the two sensors (v and w) see both
//! members. The record is long enough to resolve the split (0.125 Hz bins): with a 2 s record
//! (0.5 Hz bins) the two Hann main lobes overlap and the interpolated frequency was 0.2 bin off,
//! the documented limit of the interpolation (peaks closer than about four bins).

use rotorcrack::analysis::damping::RayleighDamping;
use rotorcrack::analysis::transient::ring_down::RingDown;
use rotorcrack::model::definition::CrackDefinition;
use rotorcrack::model::file::ModelFile;
use rotorcrack::model::rotor::Rotor;
use rotorcrack::signal::{PeakOptions, find_peaks};

#[test]
fn free_decay_peaks_match_the_damped_natural_frequencies() {
    let mut def = ModelFile::default_model().definition().unwrap();
    def.cracks.push(CrackDefinition {
        position_m: 0.3 * def.length_m,
        depth_ratio: 0.6,
        orientation_rad: 60f64.to_radians(),
    });
    def.crack_model.breathing = rotorcrack::crack::breathing::BreathingLaw::Open;
    let rotor = Rotor::new(def).unwrap();
    let zeta = 0.0002;
    // a 0.5 ms kick at the disk, 8 s sampled every 4 steps: 2500 Hz, 0.125 Hz resolution
    let test = RingDown {
        damping_ratio: zeta,
        ..RingDown::default()
    };
    assert_eq!(
        (test.step_s, test.sample_every, test.record_s),
        (1e-4, 4, 8.0)
    );
    let h = test.step_s;
    let signals = test.run(&rotor).unwrap();
    let (v, w, dt) = (signals.v_m, signals.w_m, signals.sample_interval_s);
    // reference: damped natural frequencies with the same structural damping
    let cs = RayleighDamping::fit(&rotor, zeta)
        .unwrap()
        .matrix(&rotor)
        .unwrap();
    let mut sys = rotor.system(0.0).unwrap();
    sys.damping =
        rotorcrack::linalg::banded::Banded::combination(&[(1.0, &sys.damping), (1.0, &cs)])
            .unwrap();
    let modes = rotorcrack::analysis::modal::analyse_system(
        &rotor,
        &sys,
        4,
        rotorcrack::analysis::modal::Solver::Krylov,
    )
    .unwrap()
    .modes;
    let options = PeakOptions {
        min_relative: 0.01,
        min_frequency_hz: 10.0,
        max_peaks: 8,
    };
    let mut found = Vec::new();
    for signal in [&v, &w] {
        found.extend(find_peaks(signal, dt, &options).unwrap().1);
    }
    // the first bending pair, split by the crack (modal frequencies 1 and 2)
    for m in &modes[..2] {
        let p = found
            .iter()
            .min_by(|a, b| {
                (a.frequency_hz - m.frequency_hz)
                    .abs()
                    .total_cmp(&(b.frequency_hz - m.frequency_hz).abs())
            })
            .unwrap();
        // the frequency the integrator rings at (undamped trapezoidal rule)
        let w = m.frequency_rad_s;
        let ringing_hz = m.frequency_hz * (2.0 / h * (w * h / 2.0).atan()) / w;
        let err = (p.frequency_hz - ringing_hz).abs();
        let bins = err / 0.125;
        eprintln!(
            "mode {:.4} Hz: peak {:.4} ± {:.4} Hz (error {err:.2e} Hz = {bins:.4} bin, SNR {:.0})",
            m.frequency_hz, p.frequency_hz, p.std_hz, p.snr
        );
        assert!(err <= 2.0 * p.std_hz, "{} Hz vs peak {p:?}", m.frequency_hz);
    }
    assert!(
        modes[1].frequency_hz - modes[0].frequency_hz > 4.0 * 0.125,
        "the crack splits the pair by more than a bin: {} {}",
        modes[0].frequency_hz,
        modes[1].frequency_hz
    );
}
