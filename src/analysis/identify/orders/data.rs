//! The order vectors a fit uses: the tracks' points with their σ, by speed and sensor.

use faer::c64;

use crate::analysis::order_tracks::{Direction, OrderTracks};
use crate::error::{Error, Result};
use crate::units::rad_s_of_rpm;

/// The data as the fit uses them.
pub(super) struct Data {
    pub(super) speeds_rad_s: Vec<f64>,
    /// (speed index, sensor index, direction, order, measured vector, σ)
    pub(super) points: Vec<(usize, usize, Direction, usize, c64, f64)>,
    /// per sensor: its name and position (if given)
    pub(super) sensors: Vec<(String, Option<f64>)>,
}

impl Data {
    /// The points of orders 1..=`max_order`, each σ from its noise (at least `std_floor_m`) and
    /// `change_weight` times its change across the window (module docs of the fit).
    pub(super) fn new(
        tracks: &OrderTracks,
        max_order: u32,
        std_floor_m: f64,
        change_weight: f64,
    ) -> Result<Self> {
        let mut speeds: Vec<f64> = tracks
            .points
            .iter()
            .filter(|p| p.order <= max_order)
            .map(|p| p.speed_rpm)
            .collect();
        speeds.sort_by(f64::total_cmp);
        speeds.dedup();
        if speeds.is_empty() {
            return Err(Error::MeasurementFile(format!(
                "the tracks hold no vector of order 1..={}",
                max_order
            )));
        }
        let sensors: Vec<(String, Option<f64>)> = tracks
            .sensors
            .iter()
            .map(|s| (s.name.clone(), s.position_m))
            .collect();
        let mut points = Vec::new();
        for p in tracks.points.iter().filter(|p| p.order <= max_order) {
            // the noise, and the steady-state model's error on a run-up: the vector lags its
            // steady state by about its change over one window (module docs)
            let sigma = p.std_m.max(std_floor_m).hypot(change_weight * p.change_m);
            if sigma.is_nan() || sigma <= 0.0 {
                return Err(Error::MeasurementFile(format!(
                    "{} {} {}X at {} rpm has std_m = 0: give every point a noise estimate (or a \
                     floor, --orders-std-m)",
                    p.sensor,
                    p.direction.name(),
                    p.order,
                    p.speed_rpm
                )));
            }
            let s = speeds.partition_point(|v| *v < p.speed_rpm);
            let sensor = sensors
                .iter()
                .position(|(n, _)| *n == p.sensor)
                .expect("validated tracks list every sensor");
            points.push((s, sensor, p.direction, p.order as usize, p.vector(), sigma));
        }
        Ok(Self {
            speeds_rad_s: speeds.into_iter().map(rad_s_of_rpm).collect(),
            points,
            sensors,
        })
    }

    /// The same data at every `step`-th speed only.
    pub(super) fn thinned(&self, count: usize) -> Self {
        let n = self.speeds_rad_s.len();
        if count == 0 || n <= count {
            return Self {
                speeds_rad_s: self.speeds_rad_s.clone(),
                points: self.points.clone(),
                sensors: self.sensors.clone(),
            };
        }
        let keep: Vec<usize> = (0..count)
            .map(|i| (i * (n - 1)) / (count - 1).max(1))
            .collect();
        let mut index = vec![None; n];
        for (new, &old) in keep.iter().enumerate() {
            index[old] = Some(new);
        }
        Self {
            speeds_rad_s: keep.iter().map(|&i| self.speeds_rad_s[i]).collect(),
            points: self
                .points
                .iter()
                .filter_map(|p| index[p.0].map(|s| (s, p.1, p.2, p.3, p.4, p.5)))
                .collect(),
            sensors: self.sensors.clone(),
        }
    }
}
