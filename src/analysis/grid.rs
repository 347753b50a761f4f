//! Evenly spaced grids of speeds, positions or depths, `START:STOP:COUNT` as users write them,
//! and the default speed grids of the analyses that sweep over speed. Every face (the command
//! line, Python) takes its defaults and its checks from here.

use std::fmt;
use std::str::FromStr;

use crate::error::{Error, Result};

/// Largest COUNT of a grid (found by fuzzing: 8·10⁸ speeds asked for 6.4 GB before any
/// analysis ran).
pub const MAX_GRID_POINTS: usize = 10_000_000;

/// `count` evenly spaced values from `start` to `stop`, both included.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    /// First value.
    pub start: f64,
    /// Last value.
    pub stop: f64,
    /// Number of values (≥ 1; one value has START = STOP).
    pub count: usize,
}

/// The speed grid of the unbalance response when none is given \[rpm\]: 500 to 15 000 in
/// steps of 100.
pub const UNBALANCE_SPEEDS_RPM: Grid = Grid {
    start: 500.0,
    stop: 15000.0,
    count: 146,
};

/// The speed grid of the Campbell diagram when none is given \[rpm\]: 0 to 30 000 in steps of
/// 500.
pub const CAMPBELL_SPEEDS_RPM: Grid = Grid {
    start: 0.0,
    stop: 30000.0,
    count: 61,
};

/// The Campbell grid when none is given, for `rotor` \[rpm\]: [`CAMPBELL_SPEEDS_RPM`], but
/// ending at the last speed of the shortest bearing coefficient table when that comes first
/// (beyond its table a bearing is extrapolated: the diagram ends where the data end).
pub fn default_campbell_speeds_rpm(rotor: &crate::model::rotor::Rotor) -> Grid {
    let stop = rotor
        .definition
        .bearings
        .iter()
        .filter_map(|(_, b)| {
            b.speeds_rad_s
                .last()
                .map(|s| s * 30.0 / std::f64::consts::PI)
        })
        .filter(|s| *s > 0.0)
        .fold(CAMPBELL_SPEEDS_RPM.stop, f64::min);
    Grid {
        stop,
        ..CAMPBELL_SPEEDS_RPM
    }
}

impl Grid {
    /// Read `START:STOP:COUNT`, or one value `V` (the grid of that one point); `field` names
    /// the argument in errors, and START must be at least `min`.
    pub fn parse(field: &str, text: &str, min: f64) -> Result<Self> {
        let bad = |why: &str| Error::invalid(field, text, why.to_string());
        let parts: Vec<&str> = text.split(':').collect();
        if parts.len() == 1 {
            let value: f64 = parts[0]
                .trim()
                .parse()
                .map_err(|_| bad("expected one number or START:STOP:COUNT, e.g. 0:30000:61"))?;
            let grid = Grid {
                start: value,
                stop: value,
                count: 1,
            };
            grid.check(field, text, min)?;
            return Ok(grid);
        }
        if parts.len() != 3 {
            return Err(bad(
                "expected START:STOP:COUNT, e.g. 0:30000:61, or one number",
            ));
        }
        let start: f64 = parts[0]
            .trim()
            .parse()
            .map_err(|_| bad("START is not a number"))?;
        let stop: f64 = parts[1]
            .trim()
            .parse()
            .map_err(|_| bad("STOP is not a number"))?;
        let count: usize = parts[2]
            .trim()
            .parse()
            .map_err(|_| bad("COUNT is not a whole number"))?;
        let grid = Grid { start, stop, count };
        grid.check(field, text, min)?;
        Ok(grid)
    }

    /// The checks of [`Grid::parse`] on a grid given as numbers (`shown` is how the field's
    /// value is written in the error).
    pub fn check(&self, field: &str, shown: &str, min: f64) -> Result<()> {
        let bad = |why: &str| Error::invalid(field, shown, why.to_string());
        if self.count == 1 {
            // one point: START = STOP
            return if self.start.is_finite() && self.start >= min && self.stop == self.start {
                Ok(())
            } else {
                Err(bad(&format!(
                    "one point needs START = STOP, finite and >= {min} (or give COUNT >= 2)"
                )))
            };
        }
        if self.count < 2 {
            return Err(bad("COUNT must be at least 1"));
        }
        if self.count > MAX_GRID_POINTS {
            return Err(bad(&format!(
                "COUNT must be at most {MAX_GRID_POINTS} (each point is a model solve)"
            )));
        }
        let (start, stop) = (self.start, self.stop);
        if !(start.is_finite() && stop.is_finite() && start >= min && stop > start) {
            return Err(bad(&format!("need {min} <= START < STOP")));
        }
        Ok(())
    }

    /// The values, `start + (stop − start)·i/(count − 1)`.
    pub fn points(&self) -> Vec<f64> {
        let (start, stop, count) = (self.start, self.stop, self.count);
        if count == 1 {
            return vec![start];
        }
        (0..count)
            .map(|i| start + (stop - start) * i as f64 / (count - 1) as f64)
            .collect()
    }
}

impl fmt::Display for Grid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.count == 1 {
            return write!(f, "{}", self.start);
        }
        write!(f, "{}:{}:{}", self.start, self.stop, self.count)
    }
}

/// A speed grid \[rpm\] from its text: START ≥ 0.
impl FromStr for Grid {
    type Err = Error;

    fn from_str(text: &str) -> Result<Self> {
        Grid::parse("speeds_rpm", text, 0.0)
    }
}

/// Every speed of a grid finite and ≥ 0, or the error naming the first that is not (the
/// frequency-domain analyses' check of `speeds_rad_s`).
pub(crate) fn check_speeds_rad_s(speeds_rad_s: &[f64]) -> crate::error::Result<()> {
    match speeds_rad_s.iter().find(|s| !(s.is_finite() && **s >= 0.0)) {
        Some(s) => Err(crate::error::Error::invalid(
            "speeds_rad_s",
            s,
            "speeds must be finite and >= 0",
        )),
        None => speeds_rad_s
            .iter()
            .try_for_each(|&s| crate::physical_ranges::speed("speeds_rad_s", s)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_grid_reads_back_as_written_and_refuses_what_it_cannot_be() {
        let g = Grid::parse("x", "500:15000:146", 0.0).unwrap();
        assert_eq!(g, UNBALANCE_SPEEDS_RPM);
        assert_eq!(g.to_string(), "500:15000:146");
        let p = g.points();
        assert_eq!((p[0], p[145], p.len()), (500.0, 15000.0, 146));
        assert_eq!(p[1], 600.0);
        for text in [
            "1:2", "a:2:3", "0:1:1", "2:1:5", "-1:1:3", "0:1:2.5", "0:inf:3",
        ] {
            assert!(Grid::parse("x", text, 0.0).is_err(), "{text}");
        }
        assert!(Grid::parse("x", "-720:720:5", -720.0).is_ok());
        // one value is the grid of that point, and reads back as written
        let one = Grid::parse("x", "90", 0.0).unwrap();
        assert_eq!(
            (one.points(), one.to_string()),
            (vec![90.0], "90".to_string())
        );
        for text in ["-1", "inf", "nan", "x", "0:1:0"] {
            assert!(Grid::parse("x", text, 0.0).is_err(), "{text}");
        }
    }
}
