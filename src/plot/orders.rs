//! Order tracks as monitoring systems draw them: Bode (amplitude and phase against speed) and
//! polar (the vector's tip against speed) plots of one sensor's 1X, 2X, 3X.

use std::path::Path;

use super::*;
use crate::analysis::order_tracks::{Direction, OrderTracks};
use crate::analysis::unbalance::unwrap_phase_deg;
use crate::error::Result;

/// Three panels for `sensor` of `tracks`: log10 amplitude of every order up to `max_order`
/// (v solid, w dashed, colour by order), the unwrapped phase of v, and the polar plot of v in
/// µm. `title` heads the first panel.
pub fn order_tracks(
    tracks: &OrderTracks,
    sensor: &str,
    max_order: u32,
    title: &str,
    path: &Path,
) -> Result<()> {
    let orders: Vec<u32> = tracks
        .orders()
        .into_iter()
        .filter(|k| *k <= max_order)
        .collect();
    let mut amplitude = Vec::new();
    let mut phase = Vec::new();
    let mut polar = Vec::new();
    for (slot, &k) in orders.iter().enumerate() {
        for direction in [Direction::V, Direction::W] {
            let series = tracks.series(sensor, direction, k);
            if series.is_empty() {
                continue;
            }
            let dash = if direction == Direction::V {
                Dash::Solid
            } else {
                Dash::Dashed
            };
            let look = Some(Look { colour: slot, dash });
            let label = format!("{} {}", order_name(k as f64), direction.name());
            amplitude.push(Profile {
                label: label.clone(),
                points: series
                    .iter()
                    .map(|(rpm, x, _)| (*rpm, x.norm().max(1e-30).log10()))
                    .collect(),
                markers: false,
                look,
            });
            if direction == Direction::V {
                let mut p: Vec<f64> = series
                    .iter()
                    .map(|(_, x, _)| x.arg().to_degrees())
                    .collect();
                unwrap_phase_deg(&mut p);
                phase.push(Profile {
                    label: label.clone(),
                    points: series
                        .iter()
                        .zip(p)
                        .map(|((rpm, _, _), p)| (*rpm, p))
                        .collect(),
                    markers: false,
                    look,
                });
                polar.push(Profile {
                    label,
                    points: series
                        .iter()
                        .map(|(_, x, _)| (x.re * 1e6, x.im * 1e6))
                        .collect(),
                    markers: false,
                    look,
                });
            }
        }
    }
    if amplitude.is_empty() {
        return Err(crate::Error::plot(format!(
            "the tracks hold nothing for sensor {sensor}"
        )));
    }
    panels(
        vec![
            Panel {
                title: title.into(),
                x_label: "speed [rpm]".into(),
                y_label: format!("log10 amplitude at {sensor} [m] (0-pk)"),
                curves: amplitude,
            },
            Panel {
                title: format!("Phase at {sensor} v, unwrapped"),
                x_label: "speed [rpm]".into(),
                y_label: "phase [deg] (kX = A cos(kφ + phase))".into(),
                curves: phase,
            },
            Panel {
                title: format!("Polar plot, {sensor} v"),
                x_label: "A cos(phase) [µm]".into(),
                y_label: "A sin(phase) [µm]".into(),
                curves: polar,
            },
        ],
        path,
    )
}
