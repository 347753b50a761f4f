//! The recorded samples of a run as named sensor columns: the table `rotorcrack simulate --csv`
//! writes and the Python package returns, one place for the names and their units.
//!
//! Columns, in order: `time_s`, `speed_rad_s`, `angle_rad`; the first station (`disk1`, or
//! `midspan` on a shaft without disks, [`crate::analysis::stations::named`]) as `<s>_v_m`,
//! `<s>_w_m`, `<s>_vdot_m_s`, `<s>_wdot_m_s`; every bearing N as `bearingN_v_m`, `bearingN_w_m`,
//! `bearingN_force_v_n`, `bearingN_force_w_n`; every crack N as `crackN_opening` (the breathing
//! law's open fraction in [0, 1]).

use super::Outputs;
use crate::analysis::columns::Column;
use crate::analysis::stations;
use crate::model::rotor::Rotor;

/// The samples of a run on `rotor` as columns, in the order of the module documentation.
pub fn columns(rotor: &Rotor, samples: &[Outputs]) -> Vec<Column> {
    let probe = &stations::named(rotor)[0].name;
    let column = |name: String, f: &dyn Fn(&Outputs) -> f64| {
        Column::new(name, samples.iter().map(f).collect())
    };
    let mut out = vec![
        column("time_s".into(), &|o| o.time_s),
        column("speed_rad_s".into(), &|o| o.speed_rad_s),
        column("angle_rad".into(), &|o| o.angle_rad),
        column(format!("{probe}_v_m"), &|o| o.probe_displacement_m[0]),
        column(format!("{probe}_w_m"), &|o| o.probe_displacement_m[1]),
        column(format!("{probe}_vdot_m_s"), &|o| o.probe_velocity_m_s[0]),
        column(format!("{probe}_wdot_m_s"), &|o| o.probe_velocity_m_s[1]),
    ];
    for b in 0..rotor.bearing_nodes.len() {
        let n = b + 1;
        out.push(column(format!("bearing{n}_v_m"), &|o| {
            o.bearing_displacement_m[b][0]
        }));
        out.push(column(format!("bearing{n}_w_m"), &|o| {
            o.bearing_displacement_m[b][1]
        }));
        out.push(column(format!("bearing{n}_force_v_n"), &|o| {
            o.bearing_force_n[b][0]
        }));
        out.push(column(format!("bearing{n}_force_w_n"), &|o| {
            o.bearing_force_n[b][1]
        }));
    }
    for c in 0..rotor.cracks.len() {
        out.push(column(format!("crack{}_opening", c + 1), &|o| {
            o.crack_opening[c]
        }));
    }
    out
}
