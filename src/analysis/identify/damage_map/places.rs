//! From the map to damaged places: contiguous runs of lost stiffness, their centre and the
//! crack depth that would lose as much.

use crate::crack::flexibility::{Opening, crack_compliance_tube_cached, fixed_frame};
use crate::error::Result;
use crate::model::rotor::Rotor;

use super::*;

/// Fractional stiffness loss $x = u/(1 + u)$ of an added flexibility ratio $u$.
pub(super) fn loss_of(u: f64) -> f64 {
    u / (1.0 + u)
}

/// A place from its run of flagged elements (`u`: the map's flexibility ratios).
pub(super) fn place(
    rotor: &Rotor,
    setup: &Setup,
    u: &[f64],
    run: &[ElementLoss],
) -> Result<DamagedPlace> {
    let length = rotor.definition.length_m;
    let (mut flex_v, mut flex_h, mut moment) = (0.0, 0.0, 0.0);
    let mut largest: f64 = 0.0;
    for el in run {
        let scale = setup.elements[el.element].scale;
        let (cv, ch) = (u[2 * el.element] * scale, u[2 * el.element + 1] * scale);
        flex_v += cv;
        flex_h += ch;
        moment += (cv + ch) * el.middle;
        largest = largest.max(el.loss_v).max(el.loss_h);
    }
    let weight = flex_v + flex_h;
    let position = if weight > 0.0 {
        moment / weight
    } else {
        run[0].middle
    };
    let first = &run[0];
    let last = &run[run.len() - 1];
    let extent = (
        first.middle - 0.5 * first.length,
        last.middle + 0.5 * last.length,
    );
    let equivalent_depth_ratio = equivalent_depth(rotor, position * length, weight)?;
    Ok(DamagedPlace {
        elements: (first.element, last.element),
        position,
        extent,
        largest_loss: largest,
        added_flexibility_v_rad_per_n_m: flex_v,
        added_flexibility_h_rad_per_n_m: flex_h,
        equivalent_depth_ratio,
        equivalent_orientation_deg: 180.0,
    })
}

/// Depth ratio of the open crack at `position_m` whose bending compliances (both planes)
/// add up to `flexibility` (bisection; the compliance grows with depth).
pub(super) fn equivalent_depth(
    rotor: &Rotor,
    position_m: f64,
    flexibility: f64,
) -> Result<Option<f64>> {
    let starts = crate::model::geometry::segment_starts(&rotor.shaft);
    let (segment, t) = crate::model::geometry::locate(&starts, position_m);
    let body = &rotor.shaft[segment].body;
    let (outer, inner) = body.diameters_at(t);
    let options = rotor.definition.crack_model.flexibility;
    let bending = |depth: f64| -> Result<f64> {
        let c = crack_compliance_tube_cached(
            &body.material,
            0.5 * outer,
            inner / outer,
            depth,
            Opening::Full,
            &options,
        )?;
        let f = fixed_frame(&c, std::f64::consts::PI);
        Ok(f[(2, 2)] + f[(3, 3)])
    };
    // a hollow section's crack must stop short of the bore
    let deepest = EQUIVALENT_DEPTH_MAX.min(1.0 - inner / outer - 1e-3);
    if bending(deepest)? < flexibility {
        return Ok(None);
    }
    let (mut lo, mut hi) = (0.0, deepest);
    while hi - lo > 1e-4 {
        let mid = 0.5 * (lo + hi);
        if bending(mid)? < flexibility {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(Some(0.5 * (lo + hi)))
}
