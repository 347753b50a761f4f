//! The forward model of the fit: parameters → cracked rotor → the model frequencies matched to
//! the measured peaks, the weighted residuals, and their Jacobian.
//!
//! Parameters, in order: for each crack its position (fraction of the length), depth ratio
//! α/R and, when fitted, orientation θ \[rad\]; then, when fitted, the uniform temperature rise
//! \[K\]. Residuals are relative frequency shifts weighted by their uncertainty,
//! $r_i = (\omega_i(p)/\omega_{i,0} - \tilde\omega_i/\tilde\omega_{i,0})/\sigma_i$, with the measured
//! baseline $\tilde\omega_{i,0}$ when given, else the model's healthy frequencies at the file's
//! temperature.
//!
//! **Jacobian from eigenvalue sensitivities.** At standstill the modes are real and
//! $d\lambda_i/dp = \phi_i^T(\partial K/\partial p - \lambda_i\,\partial M/\partial p)\phi_i /
//! \phi_i^T M\phi_i$ with $\lambda = \omega^2$ (Fox & Kapoor 1968). $\partial K/\partial p$ and
//! $\partial M/\partial p$ are central differences of the *assembled band matrices* (rotors built
//! at $p \pm h$, no eigen-solve), so one Jacobian costs one eigen-solve instead of $2m + 1$.
//! The formula needs simple eigenvalues and one mesh: when a matched mode is one of a repeated
//! pair, when the perturbed meshes differ in size (a crack element moving across a node), or for
//! spinning data (complex modes), the Jacobian falls back to central differences of the
//! eigen-solves.

use crate::analysis::modal::{ModalResult, Solver, analyse};
use crate::crack::depth_orientation::{
    DEFAULT_DEPTH_RANGE, DEFAULT_RESOLUTION, DepthOrientationTable,
};
use crate::crack::flexibility::{CrackCompliance, Opening, crack_compliance_cached};
use crate::error::{Error, Result};
use crate::linalg::banded::Banded;
use crate::model::definition::CrackDefinition;
use crate::model::rotor::Rotor;
use crate::section::ShaftMaterial;
use crate::units::RAD_S_PER_RPM;

use super::measurement::{MeasuredPeak, Measurements, PlaneLabel, WhirlLabel, plane_of, whirl_of};

/// Lowest and highest temperature rise searched \[K\] (the constituents' property polynomials are
/// fitted over roughly 300–1100 K).
pub const TEMPERATURE_RISE_BOUNDS_K: (f64, f64) = (-100.0, 800.0);

/// Which unknowns are fitted.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Parameterisation {
    /// Number of cracks.
    pub cracks: usize,
    /// Fit each crack's orientation (else θ = 180°, fully open).
    pub orientation: bool,
    /// Fit a uniform temperature rise.
    pub temperature: bool,
    /// Largest depth ratio searched.
    pub max_depth: f64,
}

impl Parameterisation {
    /// Unknowns per crack.
    pub fn per_crack(&self) -> usize {
        2 + usize::from(self.orientation)
    }

    /// Number of unknowns.
    pub fn len(&self) -> usize {
        self.cracks * self.per_crack() + usize::from(self.temperature)
    }

    /// True when nothing is fitted.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Box bounds (lower, upper).
    pub fn bounds(&self) -> (Vec<f64>, Vec<f64>) {
        let (mut lo, mut hi) = (Vec::new(), Vec::new());
        for _ in 0..self.cracks {
            lo.extend([1e-3, 0.0]);
            hi.extend([1.0 - 1e-3, self.max_depth]);
            if self.orientation {
                lo.push(0.0);
                hi.push(std::f64::consts::TAU);
            }
        }
        if self.temperature {
            lo.push(TEMPERATURE_RISE_BOUNDS_K.0);
            hi.push(TEMPERATURE_RISE_BOUNDS_K.1);
        }
        (lo, hi)
    }

    /// Names of the unknowns, in order (`crack1.position`, `crack1.depth_ratio`, …).
    pub fn names(&self) -> Vec<String> {
        let mut out = Vec::with_capacity(self.len());
        for c in 1..=self.cracks {
            out.push(format!("crack{c}.position"));
            out.push(format!("crack{c}.depth_ratio"));
            if self.orientation {
                out.push(format!("crack{c}.orientation_rad"));
            }
        }
        if self.temperature {
            out.push("temperature_rise_k".to_string());
        }
        out
    }

    /// (position, depth ratio, orientation \[rad\]) of crack `c`.
    pub fn crack(&self, p: &[f64], c: usize) -> (f64, f64, f64) {
        let k = c * self.per_crack();
        let theta = if self.orientation {
            p[k + 2]
        } else {
            std::f64::consts::PI
        };
        (p[k], p[k + 1], theta)
    }

    /// Fitted temperature rise \[K\] (None when not fitted).
    pub fn temperature(&self, p: &[f64]) -> Option<f64> {
        self.temperature.then(|| p[self.len() - 1])
    }
}

/// The measured peaks grouped by speed, with their targets and weights.
#[derive(Debug, Clone)]
pub struct Targets {
    /// The peaks, in file order.
    pub peaks: Vec<MeasuredPeak>,
    /// Distinct speeds [rad/s], ascending.
    pub speeds_rad_s: Vec<f64>,
    /// Measured ratio cracked / baseline of each peak.
    pub target: Vec<f64>,
    /// Standard deviation of each ratio.
    pub sigma: Vec<f64>,
    /// Model frequency of each peak without the fitted cracks, at the file's temperature \[Hz\].
    pub baseline_hz: Vec<f64>,
}

/// One forward evaluation: the cracked rotor, its matched frequencies [Hz], its modes by speed.
#[derive(Debug)]
struct Evaluated {
    rotor: Rotor,
    hz: Vec<f64>,
    results: BySpeed,
}

/// The forward problem.
#[derive(Debug)]
pub struct Forward<'a> {
    /// The healthy rotor model (its own cracks stay in).
    pub rotor: &'a Rotor,
    /// The unknowns.
    pub param: Parameterisation,
    /// What was measured.
    pub targets: Targets,
    /// Temperature rise of the model itself [K].
    base_rise_k: f64,
    /// Eigen-solves so far.
    pub solves: std::sync::atomic::AtomicUsize,
    /// The last few evaluations (parameters' bits → rotor and modal results): the optimiser
    /// asks for the Jacobian at the point whose residuals it has just evaluated, and the
    /// sensitivities need that point's modes; a hit saves the eigen-solve.
    recent: std::sync::Mutex<Vec<(Vec<u64>, std::sync::Arc<Evaluated>)>>,
    /// Depth × orientation compliance table for the cracks' compliances (see
    /// [`Forward::orientation_table`]).
    table: Option<std::sync::Arc<DepthOrientationTable>>,
}

/// Model frequency [Hz] of each peak, matched by speed and label (see the measurement module).
pub(super) fn match_peaks(
    peaks: &[MeasuredPeak],
    results: &[(f64, ModalResult)],
) -> Result<Vec<usize>> {
    let mut out = vec![0; peaks.len()];
    for (speed_rpm, res) in results {
        let mut idx: Vec<usize> = (0..peaks.len())
            .filter(|&i| peaks[i].speed_rpm == *speed_rpm)
            .collect();
        idx.sort_by(|&a, &b| peaks[a].cracked_hz.total_cmp(&peaks[b].cracked_hz));
        let labels = mode_labels(res);
        // peaks without a mode number take the next mode of their kind
        let mut used: Vec<(Kind, usize)> = Vec::new();
        for &i in &idx {
            let p = &peaks[i];
            let rank = match p.mode {
                Some(m) => m.saturating_sub(1),
                None => {
                    let kind = (p.plane, p.whirl);
                    match used.iter_mut().find(|(k, _)| *k == kind) {
                        Some((_, n)) => {
                            *n += 1;
                            *n - 1
                        }
                        None => {
                            used.push((kind, 1));
                            0
                        }
                    }
                }
            };
            let Some(&j) = of_kind(p, &labels).get(rank) else {
                return Err(Error::unsolvable(format!(
                    "the model has fewer matching modes than the measured peaks at {speed_rpm} rpm \
                     (peak at {} Hz is number {} of its kind)",
                    p.cracked_hz,
                    rank + 1
                )));
            };
            out[i] = j;
        }
    }
    Ok(out)
}

/// Distinct speeds of the peaks [rpm], ascending.
fn speeds_rpm(peaks: &[MeasuredPeak]) -> Vec<f64> {
    let mut s: Vec<f64> = peaks.iter().map(|p| p.speed_rpm).collect();
    s.sort_by(f64::total_cmp);
    s.dedup();
    s
}

/// Modes to compute at a speed for `k` peaks there (labelled peaks need the modes of one plane
/// or whirl, about every second one).
pub(super) fn modes_needed(k: usize, labelled: bool) -> usize {
    if labelled { 2 * k + 2 } else { k }
}

/// [`modes_needed`] for the peaks `here` (one speed): as many as the peaks or the highest mode
/// number a peak is pinned to.
pub(super) fn modes_for(here: &[&MeasuredPeak]) -> usize {
    let labelled = here.iter().any(|p| p.plane.is_some() || p.whirl.is_some());
    let k = here
        .iter()
        .filter_map(|p| p.mode)
        .fold(here.len(), usize::max);
    modes_needed(k, labelled)
}

/// The kind of a peak or a mode: its plane and whirl labels.
type Kind = (Option<PlaneLabel>, Option<WhirlLabel>);

/// Modes of the kind of `peak` (its plane or whirl label, or any) among `labels`.
fn of_kind(peak: &MeasuredPeak, labels: &[Kind]) -> Vec<usize> {
    (0..labels.len())
        .filter(|&j| match (peak.plane, peak.whirl) {
            (Some(plane), _) => labels[j].0 == Some(plane),
            (None, Some(whirl)) => labels[j].1 == Some(whirl),
            (None, None) => true,
        })
        .collect()
}

/// The labels of a result's modes as [`match_peaks`] sees them (the members of a repeated pair
/// count as one V and one H).
fn mode_labels(res: &ModalResult) -> Vec<Kind> {
    let mut toggle = false;
    res.modes
        .iter()
        .map(|m| {
            let plane = plane_of(m.plane, m.polarisation_deg).or_else(|| {
                toggle = !toggle;
                Some(if toggle { PlaneLabel::V } else { PlaneLabel::H })
            });
            (plane, whirl_of(m.whirl))
        })
        .collect()
}

/// Pin every peak without a mode number to a mode of the healthy `rotor`: per speed and label,
/// the order-keeping pairing of the peaks (ascending) with the model's modes of that label that
/// minimises Σ (ln f_peak − ln f_mode)² (dynamic programming over skip-or-pair). With as many
/// modes as peaks and small shifts this is the pairing in order; a mode the test did not see
/// (struck at its node, say) is skipped instead of shifting every higher pairing onto the wrong
/// mode. A speed or label whose peaks already carry mode numbers is left as given.
pub(super) fn assign_mode_numbers(rotor: &Rotor, peaks: &mut [MeasuredPeak]) -> Result<()> {
    /// Modes beyond the peaks' count the pairing may reach.
    const SPARE_MODES: usize = 3;
    for s in speeds_rpm(peaks) {
        let here: Vec<usize> = (0..peaks.len())
            .filter(|&i| peaks[i].speed_rpm == s && peaks[i].mode.is_none())
            .collect();
        if here.is_empty() {
            continue;
        }
        let refs: Vec<&MeasuredPeak> = here.iter().map(|&i| &peaks[i]).collect();
        let labelled = refs.iter().any(|p| p.plane.is_some() || p.whirl.is_some());
        let count = modes_needed(refs.len() + SPARE_MODES, labelled);
        let res = analyse(rotor, s * RAD_S_PER_RPM, count, Solver::Krylov)?;
        let labels = mode_labels(&res);
        // groups of peaks of one kind
        let key = |p: &MeasuredPeak| (p.plane, p.whirl);
        let mut kinds: Vec<Kind> = Vec::new();
        for &i in &here {
            if !kinds.contains(&key(&peaks[i])) {
                kinds.push(key(&peaks[i]));
            }
        }
        for kind in kinds {
            let mut group: Vec<usize> = here
                .iter()
                .copied()
                .filter(|&i| key(&peaks[i]) == kind)
                .collect();
            group.sort_by(|&a, &b| peaks[a].cracked_hz.total_cmp(&peaks[b].cracked_hz));
            let modes = of_kind(&peaks[group[0]], &labels);
            let (n, m) = (group.len(), modes.len());
            if m < n {
                continue; // match_peaks reports the shortage
            }
            // cost[i][j]: best pairing of the first i peaks within the first j modes
            let c = |i: usize, j: usize| {
                let f = res.modes[modes[j]].frequency_hz.max(1e-300);
                (peaks[group[i]].cracked_hz.max(1e-300) / f).ln().powi(2)
            };
            let mut cost = vec![vec![f64::INFINITY; m + 1]; n + 1];
            cost[0].iter_mut().for_each(|x| *x = 0.0);
            for i in 1..=n {
                for j in i..=m {
                    cost[i][j] = cost[i][j - 1].min(cost[i - 1][j - 1] + c(i - 1, j - 1));
                }
            }
            let (mut i, mut j) = (n, m);
            while i > 0 {
                if j > i && cost[i][j] == cost[i][j - 1] {
                    j -= 1;
                } else {
                    peaks[group[i - 1]].mode = Some(j);
                    i -= 1;
                    j -= 1;
                }
            }
        }
    }
    Ok(())
}

/// Modal results by speed [rpm].
type BySpeed = Vec<(f64, ModalResult)>;

/// The modal results at every speed of `peaks` and the matched frequencies [Hz].
fn solve(rotor: &Rotor, peaks: &[MeasuredPeak]) -> Result<(BySpeed, Vec<f64>)> {
    let mut results = Vec::new();
    for s in speeds_rpm(peaks) {
        let here: Vec<&MeasuredPeak> = peaks.iter().filter(|p| p.speed_rpm == s).collect();
        let count = modes_for(&here);
        results.push((s, analyse(rotor, s * RAD_S_PER_RPM, count, Solver::Krylov)?));
    }
    let matched = match_peaks(peaks, &results)?;
    let hz = peaks
        .iter()
        .zip(&matched)
        .map(|(p, &j)| {
            let (_, res) = results
                .iter()
                .find(|(s, _)| *s == p.speed_rpm)
                .expect("every speed was solved");
            res.modes[j].frequency_hz
        })
        .collect();
    Ok((results, hz))
}

impl<'a> Forward<'a> {
    /// Set up the problem: validate, solve the healthy model once for the baselines.
    pub fn new(
        rotor: &'a Rotor,
        measured: &Measurements,
        param: Parameterisation,
    ) -> Result<(Self, Vec<String>)> {
        Self::with_others(rotor, measured, param, param.len().max(1))
    }

    /// [`Forward::new`] for frequencies fitted beside other data (order tracks): `needed` is
    /// how many peaks the file must hold, as the unknowns need not all come from them.
    pub(super) fn with_others(
        rotor: &'a Rotor,
        measured: &Measurements,
        param: Parameterisation,
        needed: usize,
    ) -> Result<(Self, Vec<String>)> {
        let warnings = measured.validate(needed)?;
        if param.temperature && !matches!(rotor.definition.material, ShaftMaterial::Graded(_)) {
            return Err(Error::invalid(
                "--fit-temperature",
                "homogeneous material",
                "the model's material does not depend on temperature; fit temperature on a \
                 graded shaft",
            ));
        }
        let mut peaks = measured.all_peaks();
        assign_mode_numbers(rotor, &mut peaks)?;
        let (_, baseline_hz) = solve(rotor, &peaks)?;
        let (mut target, mut sigma) = (Vec::new(), Vec::new());
        for (p, f0) in peaks.iter().zip(&baseline_hz) {
            let rel_c = measured.std_of(p) / p.cracked_hz;
            match p.healthy_hz {
                Some(h) => {
                    let rel_h = measured.std_of(p) / h;
                    let t = p.cracked_hz / h;
                    target.push(t);
                    sigma.push(t * rel_c.hypot(rel_h));
                }
                None => {
                    let t = p.cracked_hz / f0;
                    target.push(t);
                    sigma.push(t * rel_c);
                }
            }
        }
        let speeds_rad_s = speeds_rpm(&peaks)
            .into_iter()
            .map(|s| s * RAD_S_PER_RPM)
            .collect();
        Ok((
            Self {
                rotor,
                param,
                targets: Targets {
                    peaks,
                    speeds_rad_s,
                    target,
                    sigma,
                    baseline_hz,
                },
                base_rise_k: rotor.definition.temperature_rise_k(),
                solves: std::sync::atomic::AtomicUsize::new(0),
                recent: std::sync::Mutex::new(Vec::new()),
                table: None,
            },
            warnings,
        ))
    }

    /// Two fitted cracks closer than one shaft diameter: outside the model's validity (it treats
    /// cracks as non-interacting), so such solutions are not reported.
    pub fn cracks_interact(&self, p: &[f64]) -> bool {
        let def = &self.rotor.definition;
        let (l, d) = (def.length_m, def.diameter_m);
        (0..self.param.cracks).any(|a| {
            (0..a).any(|b| {
                let (xa, _, _) = self.param.crack(p, a);
                let (xb, _, _) = self.param.crack(p, b);
                (xa - xb).abs() * l < d
            })
        })
    }

    /// The cracked rotor at parameters `p`.
    pub fn rotor(&self, p: &[f64]) -> Result<Rotor> {
        let mut def = match self.param.temperature(p) {
            Some(rise) => self
                .rotor
                .definition
                .at_temperature_rise(self.base_rise_k + rise)?,
            None => self.rotor.definition.clone(),
        };
        for c in 0..self.param.cracks {
            let (x, depth, theta) = self.param.crack(p, c);
            def.cracks.push(CrackDefinition {
                position_m: x * def.length_m,
                depth_ratio: depth,
                orientation_rad: theta,
            });
        }
        // the table holds the compliances of the uniform solid shaft's section only
        let Some(table) = self.table.as_deref().filter(|_| def.is_uniform()) else {
            return Rotor::new(def);
        };
        let (material, radius_m, options) = (
            def.material.clone(),
            0.5 * def.diameter_m,
            def.crack_model.flexibility,
        );
        let (lo, hi) = table.depth_range();
        let source = move |depth: f64, opening: Opening| -> Result<CrackCompliance> {
            if !(lo..=hi).contains(&depth) {
                return crack_compliance_cached(&material, radius_m, depth, opening, &options);
            }
            match opening {
                Opening::Full => table.at(depth, std::f64::consts::PI),
                Opening::Partial { orientation_rad } => table.at(depth, orientation_rad),
            }
        };
        Rotor::with_compliance(def, Some(&source))
    }

    /// The depth × orientation table worth building for this problem: when orientations are
    /// fitted at a fixed temperature, every iterate has a new (α, θ), whose direct quadrature
    /// (0.3–0.5 ms) would be the cost of the fit; the table (built once, 0.4 s on two cores)
    /// answers in ≈ 4 µs within 2e-7 of the open compliance. None when it does not apply.
    pub fn orientation_table(&self) -> Result<Option<DepthOrientationTable>> {
        if !self.param.orientation || self.param.temperature || !self.rotor.definition.is_uniform()
        {
            return Ok(None);
        }
        let def = &self.rotor.definition;
        DepthOrientationTable::new(
            &def.material,
            0.5 * def.diameter_m,
            &def.crack_model.flexibility,
            DEFAULT_DEPTH_RANGE,
            DEFAULT_RESOLUTION,
        )
        .map(Some)
    }

    /// Take the cracks' compliances from `table` (see [`Forward::orientation_table`]).
    pub fn use_table(&mut self, table: std::sync::Arc<DepthOrientationTable>) {
        self.table = Some(table);
    }

    /// Matched model frequencies \[Hz\] at `p` (one eigen-solve per speed).
    pub fn frequencies(&self, p: &[f64]) -> Result<Vec<f64>> {
        Ok(self.evaluate(p)?.hz.clone())
    }

    fn evaluate(&self, p: &[f64]) -> Result<std::sync::Arc<Evaluated>> {
        let key: Vec<u64> = p.iter().map(|v| v.to_bits()).collect();
        let lock = || self.recent.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, hit)) = lock().iter().find(|(k, _)| *k == key) {
            return Ok(hit.clone());
        }
        let rotor = self.rotor(p)?;
        self.solves
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let (results, hz) = solve(&rotor, &self.targets.peaks)?;
        let evaluated = std::sync::Arc::new(Evaluated { rotor, hz, results });
        let mut recent = lock();
        // a few entries: one per local fit running on a core, and the trial before it
        if recent.len() >= 8 {
            recent.remove(0);
        }
        recent.push((key, evaluated.clone()));
        Ok(evaluated)
    }

    /// Weighted residuals of model frequencies `hz`.
    pub fn residuals_of(&self, hz: &[f64]) -> Vec<f64> {
        let t = &self.targets;
        hz.iter()
            .zip(&t.baseline_hz)
            .zip(t.target.iter().zip(&t.sigma))
            .map(|((f, f0), (target, s))| (f / f0 - target) / s)
            .collect()
    }

    /// Weighted residuals at `p`.
    pub fn residuals(&self, p: &[f64]) -> Result<Vec<f64>> {
        Ok(self.residuals_of(&self.frequencies(p)?))
    }

    /// Is parameter `k` a crack position?
    fn is_position(&self, k: usize) -> bool {
        k < self.param.cracks * self.param.per_crack() && k.is_multiple_of(self.param.per_crack())
    }

    /// The two points of a central difference in parameter `k` with step `relative` × its box
    /// (one-sided at a bound).
    fn perturbed(&self, p: &[f64], k: usize, relative: f64) -> (Vec<f64>, Vec<f64>) {
        let (lo, hi) = self.param.bounds();
        let h = relative * (hi[k] - lo[k]).max(1e-3);
        let (mut a, mut b) = (p.to_vec(), p.to_vec());
        a[k] = (p[k] - h).max(lo[k]);
        b[k] = (p[k] + h).min(hi[k]);
        (a, b)
    }

    /// Jacobian of the matched frequencies [Hz per unit of each parameter], rows per peak.
    pub fn frequency_jacobian(&self, p: &[f64]) -> Result<Vec<Vec<f64>>> {
        match self.sensitivity_jacobian(p)? {
            Some(j) => Ok(j),
            None => self.difference_jacobian(p),
        }
    }

    /// By central differences of the eigen-solves.
    pub fn difference_jacobian(&self, p: &[f64]) -> Result<Vec<Vec<f64>>> {
        let m = p.len();
        let mut j = vec![vec![0.0; m]; self.targets.peaks.len()];
        for k in 0..m {
            let (a, b) = self.perturbed(p, k, 1e-5);
            let (fa, fb) = (self.frequencies(&a)?, self.frequencies(&b)?);
            for (row, (x, y)) in j.iter_mut().zip(fa.iter().zip(&fb)) {
                row[k] = (y - x) / (b[k] - a[k]);
            }
        }
        Ok(j)
    }

    /// By eigenvalue sensitivities (see the module documentation); `None` where they do not
    /// apply.
    pub fn sensitivity_jacobian(&self, p: &[f64]) -> Result<Option<Vec<Vec<f64>>>> {
        if self.targets.speeds_rad_s.iter().any(|s| *s != 0.0) {
            return Ok(None);
        }
        let evaluated = self.evaluate(p)?;
        let (rotor, results) = (&evaluated.rotor, &evaluated.results);
        let (_, res) = &results[0];
        let matched = match_peaks(&self.targets.peaks, results)?;
        // a member of a repeated pair has no derivative of its own
        if matched
            .iter()
            .any(|&j| res.modes[j].plane.is_none() && res.modes[j].polarisation_deg.is_none())
        {
            return Ok(None);
        }
        let sys = rotor.system(0.0)?;
        if sys.damping.max_abs() != 0.0 {
            return Ok(None); // damped modes are complex
        }
        let n = rotor.dof_count();
        // the matched shapes (real at standstill: normalised to a real largest translation)
        let shapes: Vec<Vec<f64>> = matched
            .iter()
            .map(|&j| {
                rotor
                    .restrict(&res.modes[j].shape)
                    .iter()
                    .map(|c| c.re)
                    .collect()
            })
            .collect();
        let quad = |a: &Banded, x: &[f64]| {
            let mut y = vec![0.0; n];
            a.mul_into(x, &mut y);
            x.iter().zip(&y).map(|(u, v)| u * v).sum::<f64>()
        };
        let modal_mass: Vec<f64> = shapes.iter().map(|x| quad(&sys.mass, x)).collect();
        let m = p.len();
        let mut jac = vec![vec![0.0; m]; matched.len()];
        for k in 0..m {
            // A crack position moves the two nodes of its element: the assembled matrices change
            // smoothly, but the change is local to two nodes, so K(x ± h) in the quadratic form of
            // the unperturbed shape carries high-mode content of order h² λ_max; the step is
            // kept small for positions (measured: 5e-4 relative error at 1e-5 of the length,
            // 5e-8 at 1e-7; the matrices' rounding is still 1e-11 there).
            let step = if self.is_position(k) { 1e-7 } else { 1e-5 };
            let (a, b) = self.perturbed(p, k, step);
            let (ra, rb) = (self.rotor(&a)?, self.rotor(&b)?);
            if ra.dof_count() != n || rb.dof_count() != n {
                return Ok(None);
            }
            let (sa, sb) = (ra.system(0.0)?, rb.system(0.0)?);
            let span = b[k] - a[k];
            let dk =
                Banded::combination(&[(1.0 / span, &sb.stiffness), (-1.0 / span, &sa.stiffness)])?;
            let dm = Banded::combination(&[(1.0 / span, &sb.mass), (-1.0 / span, &sa.mass)])?;
            for (i, (&j, x)) in matched.iter().zip(&shapes).enumerate() {
                let w = res.modes[j].frequency_rad_s;
                let dlambda = (quad(&dk, x) - w * w * quad(&dm, x)) / modal_mass[i];
                // ω = sqrt(λ), f = ω / 2π
                jac[i][k] = dlambda / (2.0 * w) / std::f64::consts::TAU;
            }
        }
        Ok(Some(jac))
    }

    /// Jacobian of the weighted residuals.
    pub fn residual_jacobian(&self, p: &[f64]) -> Result<Vec<Vec<f64>>> {
        let t = &self.targets;
        Ok(self
            .frequency_jacobian(p)?
            .into_iter()
            .enumerate()
            .map(|(i, row)| {
                row.into_iter()
                    .map(|d| d / t.baseline_hz[i] / t.sigma[i])
                    .collect()
            })
            .collect())
    }
}

/// argmin's view of the problem.
pub struct ArgminProblem<'a, 'b>(pub &'b Forward<'a>);

impl argmin::core::Operator for ArgminProblem<'_, '_> {
    type Param = Vec<f64>;
    type Output = Vec<f64>;
    fn apply(&self, p: &Vec<f64>) -> std::result::Result<Vec<f64>, argmin::core::Error> {
        Ok(self.0.residuals(p)?)
    }
}

impl argmin::core::Jacobian for ArgminProblem<'_, '_> {
    type Param = Vec<f64>;
    type Jacobian = Vec<Vec<f64>>;
    fn jacobian(&self, p: &Vec<f64>) -> std::result::Result<Vec<Vec<f64>>, argmin::core::Error> {
        Ok(self.0.residual_jacobian(p)?)
    }
}
