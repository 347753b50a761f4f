//! Where each sensor of a tracks file reads on a built rotor: a station of the same name, else
//! a probe at the sensor's axial position.

use faer::c64;

use crate::analysis::order_tracks::Direction;
use crate::analysis::stations::{self, Probe};
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;

/// Where a tracks sensor reads on a built rotor.
pub(super) enum Reading {
    Node(usize),
    Probe(Probe),
}

/// Where each of `sensors` reads on `rotor`: a station of the same name, else a probe at its
/// position.
pub(super) fn readings(rotor: &Rotor, sensors: &[(String, Option<f64>)]) -> Result<Vec<Reading>> {
    let named = stations::named(rotor);
    sensors
        .iter()
        .map(|(name, position)| {
            if let Some(st) = named.iter().find(|s| s.name == *name) {
                Ok(Reading::Node(st.node))
            } else if let Some(x) = position {
                Ok(Reading::Probe(Probe::at(rotor, *x)?))
            } else {
                Err(Error::MeasurementFile(format!(
                    "sensor {name} is no station of the model ({}) and has no position_m",
                    named
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )))
            }
        })
        .collect()
}

/// The reading in direction `d` of a complex vector on the free DOFs given by `x(dof)`.
pub(super) fn read_at(
    rotor: &Rotor,
    reading: &Reading,
    d: Direction,
    x: impl Fn(usize) -> c64,
) -> c64 {
    match reading {
        Reading::Node(n) => rotor.reduced(*n, d.index()).map_or(c64::new(0.0, 0.0), x),
        Reading::Probe(p) => {
            let v: Vec<c64> = (0..rotor.dof_count()).map(x).collect();
            let re: Vec<f64> = v.iter().map(|z| z.re).collect();
            let im: Vec<f64> = v.iter().map(|z| z.im).collect();
            c64::new(
                p.displacement_m(&re)[d.index()],
                p.displacement_m(&im)[d.index()],
            )
        }
    }
}
