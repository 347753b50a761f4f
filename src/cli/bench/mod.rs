//! `rotorcrack bench`: timings of the solvers on a model, as a table of jobs.
//!
//! Every job is a name, a target (a number of seconds, or none) and a function timed by
//! [`time_it`]; the table prints the median and minimum time and whether the median meets the
//! target. `--check` makes a missed target an error (exit status 1), for a machine that is
//! not shared. The jobs are set up by the functions of [`jobs`], one per topic.

use clap::Args;

use rotorcrack::rotor::Rotor;
use rotorcrack::{Error, Result};

use super::common::*;

mod jobs;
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
        }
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
        "{:<70} {:>11} {:>11} {:>11}  verdict",
        "job", "median", "min", "target"
    );
    let mut missed = Vec::new();
    let topics: [Topic; 7] = [
        jobs::crack,
        jobs::modal,
        jobs::campbell,
        jobs::time_response,
        jobs::identification,
        jobs::sweep,
        jobs::real_rotors,
    ];
    for topic in topics {
        for mut job in topic(&rotor)? {
            if a.only
                .as_ref()
                .is_some_and(|o| !job.name.contains(o.as_str()))
            {
                continue;
            }
            let (median, min) = time_it(a.repeat.min(job.max_repeat), &mut job.run)?;
            let (target, verdict) = match job.target_s {
                Some(t) if median <= t => (seconds(t), "met"),
                Some(t) => {
                    missed.push(format!(
                        "{}: {} > {}",
                        job.name,
                        seconds(median),
                        seconds(t)
                    ));
                    (seconds(t), "MISSED")
                }
                None => ("-".to_string(), ""),
            };
            println!(
                "{:<70} {:>11} {:>11} {:>11}  {verdict}",
                job.name,
                seconds(median),
                seconds(min),
                target
            );
        }
    }
    if a.check && !missed.is_empty() {
        return Err(Error::Unsolvable(format!(
            "{} benchmark target(s) missed: {}",
            missed.len(),
            missed.join("; ")
        )));
    }
    Ok(())
}
