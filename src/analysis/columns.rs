//! Results as named columns, one value per row: what the CSV files of `simulate` and
//! `unbalance` hold and what the Python package returns as arrays, so both use the same names.
//! A name carries its unit as a suffix (`_m`, `_m_s`, `_n`, `_deg`, `_rad_s`, `_s`, `_rpm`).

/// One named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its name, the unit as a suffix.
    pub name: String,
    /// One value per row.
    pub values: Vec<f64>,
}

impl Column {
    /// A column named `name` of `values`.
    pub fn new(name: impl Into<String>, values: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            values,
        }
    }

    /// Displacements, velocities and forces (names ending `_m`, `_m_s`, `_n`) are printed in
    /// exponent form; they span many decades.
    fn exponent_form(&self) -> bool {
        ["_m", "_m_s", "_n"].iter().any(|s| self.name.ends_with(s))
    }
}

/// The columns as CSV text: a header line, then one line per row; every number printed so that
/// it reads back to the same bits. Columns shorter than the first leave their cells empty.
pub fn to_csv(columns: &[Column]) -> String {
    let rows = columns.first().map_or(0, |c| c.values.len());
    let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
    let mut text = names.join(",");
    text.push('\n');
    for i in 0..rows {
        for (k, c) in columns.iter().enumerate() {
            if k > 0 {
                text.push(',');
            }
            match c.values.get(i) {
                Some(v) if c.exponent_form() => text.push_str(&format!("{v:e}")),
                Some(v) => text.push_str(&format!("{v}")),
                None => {}
            }
        }
        text.push('\n');
    }
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_numbers_read_back_to_the_same_bits() {
        let cols = vec![
            Column::new("time_s", vec![0.1, 1.0 / 3.0]),
            Column::new(
                "disk1_v_m",
                vec![-1.234_567_890_123e-7, 2.0f64.sqrt() * 1e-9],
            ),
        ];
        let text = to_csv(&cols);
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("time_s,disk1_v_m"));
        let first = lines.next().unwrap();
        assert!(first.starts_with("0.1,-1.234567890123e-7"), "{first}");
        for i in 0..2 {
            let line = if i == 0 { first } else { lines.next().unwrap() };
            let row: Vec<f64> = line.split(',').map(|s| s.parse().unwrap()).collect();
            assert_eq!(row[0].to_bits(), cols[0].values[i].to_bits());
            assert_eq!(row[1].to_bits(), cols[1].values[i].to_bits());
        }
        assert_eq!(lines.next(), None);
    }
}
