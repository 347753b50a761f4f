//! Unit conversions at the faces. Inside, every quantity is SI (speeds in rad/s); users and
//! model files give speeds in rpm, and this is the one place that converts them.

/// rad/s per rpm (2π rad per revolution, 60 s per minute).
pub const RAD_S_PER_RPM: f64 = std::f64::consts::PI / 30.0;

/// rpm per rad/s.
pub const RPM_PER_RAD_S: f64 = 30.0 / std::f64::consts::PI;

/// rad/s of a speed in rpm as the model file's speed tables are read: `rpm·π/30`. It can differ
/// from `rpm · RAD_S_PER_RPM` in the last bit; the tables keep this form so that every stored
/// model gives the same numbers as before.
pub fn rad_s_of_rpm(rpm: f64) -> f64 {
    rpm * std::f64::consts::PI / 30.0
}

/// rpm of a speed in rad/s as ROSS files are written: `ω·30/π` (the inverse of
/// [`rad_s_of_rpm`], to the same last-bit remark).
pub fn rpm_of_rad_s(speed_rad_s: f64) -> f64 {
    speed_rad_s * 30.0 / std::f64::consts::PI
}

/// A number as people read it: as is between 1e-3 and 1e6 in magnitude (and 0), in exponent
/// form outside, so a value of 1e308 never prints as 309 digits.
pub fn readable(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// `v` with `decimals` decimals, or in exponent form (the same decimals) outside 1e-3–1e6 in
/// magnitude: a table cell that never runs to hundreds of digits.
pub fn readable_fixed(v: f64, decimals: usize) -> String {
    if v == 0.0 || !v.is_finite() || (1e-3..1e6).contains(&v.abs()) {
        format!("{v:.decimals$}")
    } else {
        format!("{v:.decimals$e}")
    }
}
