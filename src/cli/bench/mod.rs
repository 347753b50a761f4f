//! `rotorcrack bench`: timings of the solvers on a model, as a table of jobs.
//!
//! Every job is a name, a target (a number of seconds, or none) and a function timed by
//! [`time_it`]; the table prints the median and minimum time and whether the median meets the
//! target. `--check` makes a missed target an error (exit status 1), for a machine that is
//! not shared. A job may instead be judged against a baseline timed in the same run
//! ([`Job::against`]): the two are sampled in turn, so that a machine that slows down or speeds
//! up during the run slows both, and the verdict is on the median of the per-sample speed-ups.
//! The jobs are set up by the functions of [`jobs`], one per topic; [`processes`] times whole
//! processes of the binary itself (start-up, parsing, output included).

use clap::Args;

use rotorcrack::model::rotor::Rotor;
use rotorcrack::{Error, Result};

use super::common::*;

mod jobs;
mod processes;
mod scaling;

#[derive(Args)]
pub struct BenchArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Repetitions of each timed job.
    #[arg(long, default_value_t = 30)]
    repeat: usize,
    /// Only the scaling table: wall time and peak memory of 8 undamped and 8 damped modes of a
    /// plain shaft from 25 to 25 600 elements.
    #[arg(long)]
    scaling: bool,
    /// Only the jobs whose name contains this text.
    #[arg(long)]
    only: Option<String>,
    /// Exit with an error when a median misses its target.
    #[arg(long)]
    check: bool,
}

/// One timed job.
pub struct Job<'a> {
    /// What is timed (shown in the table).
    pub name: String,
    /// Target for the median time [s] (None: reported only).
    pub target_s: Option<f64>,
    /// Largest number of samples (expensive jobs take fewer than `--repeat`).
    pub max_repeat: usize,
    /// The work of one sample.
    pub run: Box<dyn FnMut() -> Result<()> + 'a>,
    /// A baseline to beat by a factor instead of a time target.
    pub baseline: Option<Baseline<'a>>,
    /// Judge the target on the slowest sample instead of the median ("in every run").
    pub every_run: bool,
}

/// What a job is compared with: `run`'s time times `scale` against the job's time (e.g. 10 for
/// a baseline of 1 simulated second against a job of 10), to be at least `speedup` times it.
pub struct Baseline<'a> {
    /// Shown in the target column.
    pub label: String,
    pub scale: f64,
    pub speedup: f64,
    pub run: Box<dyn FnMut() -> Result<()> + 'a>,
}

impl<'a> Job<'a> {
    /// A job with a target in seconds.
    pub fn new(
        name: impl Into<String>,
        target_s: Option<f64>,
        run: impl FnMut() -> Result<()> + 'a,
    ) -> Self {
        Self {
            name: name.into(),
            target_s,
            max_repeat: usize::MAX,
            run: Box::new(run),
            baseline: None,
            every_run: false,
        }
    }

    /// A job that must be at least `speedup` times faster than `baseline` (whose time is
    /// multiplied by `scale` first), both timed in turn in the same run.
    pub fn against(
        name: impl Into<String>,
        label: impl Into<String>,
        speedup: f64,
        scale: f64,
        baseline: impl FnMut() -> Result<()> + 'a,
        run: impl FnMut() -> Result<()> + 'a,
    ) -> Self {
        let mut job = Self::new(name, None, run);
        job.baseline = Some(Baseline {
            label: label.into(),
            scale,
            speedup,
            run: Box::new(baseline),
        });
        job
    }

    /// The target holds for every sample (the maximum), not only the median.
    pub fn in_every_run(mut self) -> Self {
        self.every_run = true;
        self
    }

    /// At most `n` samples.
    pub fn repeat_at_most(mut self, n: usize) -> Self {
        self.max_repeat = n;
        self
    }
}

/// A function that sets up the jobs of one topic on the model.
type Topic = for<'r> fn(&'r Rotor) -> Result<Vec<Job<'r>>>;

/// A time in the unit that reads best.
fn seconds(t: f64) -> String {
    if t < 1e-3 {
        format!("{:.1} µs", t * 1e6)
    } else if t < 1.0 {
        format!("{:.2} ms", t * 1e3)
    } else {
        format!("{t:.3} s")
    }
}

pub fn run(a: BenchArgs) -> Result<()> {
    if a.scaling {
        return scaling::run(a.repeat.min(5));
    }
    let (file, label) = load(&a.model)?;
    let rotor: Rotor = file.build()?;
    println!(
        "model: {label}; {} free DOFs; {} repetitions; {} threads",
        rotor.dof_count(),
        a.repeat,
        rayon::current_num_threads()
    );
    println!(
        "{:<70} {:>11} {:>11} {:>11} {:>16}  verdict",
        "job", "median", "min", "max", "target"
    );
    let mut missed = Vec::new();
    let topics: [Topic; 9] = [
        jobs::crack,
        jobs::modal,
        jobs::campbell,
        jobs::time_response,
        jobs::identification,
        jobs::sweep,
        jobs::real_rotors,
        jobs::running_machine,
        processes::whole_processes,
    ];
    for topic in topics {
        for mut job in topic(&rotor)? {
            if a.only
                .as_ref()
                .is_some_and(|o| !job.name.contains(o.as_str()))
            {
                continue;
            }
            let repeat = a.repeat.min(job.max_repeat);
            let (median, min, max, target, verdict) = if let Some(base) = job.baseline.as_mut() {
                let (median, min, max, ratio) =
                    time_against(repeat, &mut job.run, &mut base.run, base.scale)?;
                // a factor below 1 is a slowdown allowed ("0.5× constant speed": at most 2×)
                let target = if base.speedup < 1.0 {
                    format!("{}× {}", base.speedup, base.label)
                } else {
                    format!("{:.0}× {}", base.speedup, base.label)
                };
                let verdict = if ratio >= base.speedup {
                    format!("met ({ratio:.1}×)")
                } else {
                    missed.push(format!(
                        "{}: {ratio:.1}× < {:.0}× {}",
                        job.name, base.speedup, base.label
                    ));
                    format!("MISSED ({ratio:.1}×)")
                };
                (median, min, max, target, verdict)
            } else {
                let (median, min, max) = time_it(repeat, &mut job.run)?;
                // the median, or the slowest sample for a target that holds in every run
                let (judged, which) = if job.every_run {
                    (max, "max")
                } else {
                    (median, "median")
                };
                let (target, verdict) = match job.target_s {
                    Some(t) if judged <= t => (seconds(t), "met".to_string()),
                    Some(t) => {
                        missed.push(format!(
                            "{}: {which} {} > {}",
                            job.name,
                            seconds(judged),
                            seconds(t)
                        ));
                        (seconds(t), format!("MISSED ({which})"))
                    }
                    None => ("-".to_string(), String::new()),
                };
                (median, min, max, target, verdict)
            };
            println!(
                "{:<70} {:>11} {:>11} {:>11} {:>16}  {verdict}",
                job.name,
                seconds(median),
                seconds(min),
                seconds(max),
                target
            );
        }
    }
    if a.check && !missed.is_empty() {
        return Err(Error::unsolvable(format!(
            "{} benchmark target(s) missed: {}",
            missed.len(),
            missed.join("; ")
        )));
    }
    Ok(())
}
