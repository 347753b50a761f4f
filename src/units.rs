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

/// A number as people read it: between 1e-3 and 1e6 in magnitude (and 0) as a decimal, in
/// exponent form outside, so a value of 1e308 never prints as 309 digits; at most 9
/// significant digits, so a computed 1999.9999999999998 reads 2000 (a typed value keeps its
/// digits up to 9).
pub fn readable(v: f64) -> String {
    readable_digits(v, 9)
}

/// [`readable`] with at most `digits` significant digits (3 for a diagnosis: "1.8e7 m").
pub fn readable_digits(v: f64, digits: usize) -> String {
    if !v.is_finite() || v == 0.0 {
        return format!("{v}");
    }
    // the significant digits in exponent form, trailing zeros dropped
    let decimals = digits.clamp(1, 17) - 1;
    let exponent_form = format!("{v:.decimals$e}");
    let (mantissa, exponent) = exponent_form
        .split_once('e')
        .unwrap_or((&exponent_form, "0"));
    let mantissa = if mantissa.contains('.') {
        mantissa.trim_end_matches('0').trim_end_matches('.')
    } else {
        mantissa
    };
    if (1e-3..1e6).contains(&v.abs()) {
        // the rounded value as a decimal
        let rounded: f64 = format!("{mantissa}e{exponent}").parse().unwrap_or(v);
        format!("{rounded}")
    } else {
        format!("{mantissa}e{exponent}")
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

#[cfg(test)]
mod tests {
    use super::readable;

    #[test]
    fn numbers_read_as_people_read_them() {
        for (v, shown) in [
            (1e308, "1e308"),
            (-1e-300, "-1e-300"),
            (1999.9999999999998, "2000"),
            (0.1 + 0.2, "0.3"),
            (5.000000000000022e20, "5e20"),
            (1.7513e7, "1.7513e7"),
            (1.25, "1.25"),
            (123456.789, "123456.789"),
            (0.0, "0"),
            (f64::NAN, "NaN"),
            (f64::NEG_INFINITY, "-inf"),
        ] {
            assert_eq!(readable(v), shown, "{v}");
        }
        assert_eq!(super::readable_digits(1.79829476e7, 2), "1.8e7");
        assert_eq!(super::readable_digits(0.721153846, 3), "0.721");
    }
}
