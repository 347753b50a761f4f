//! The guide's table of FMU variables (docs/guide.md, "The FMU") against the variable table the
//! FMU is built from (`rotorcrack_fmu::variables::VARIABLES`): every variable is documented, and
//! every name the table shows is a variable. A row may cover a family: `crack2.*` or
//! `bearing2.…` stands for every variable of that prefix, and `probe1.v_m` … `probe4.w_m` for
//! the variables that differ from a shown one only in their numbers.

use std::collections::BTreeSet;

use rotorcrack_fmu::variables::VARIABLES;

/// The backticked words of the first column of the guide's FMU variable table.
fn documented_names() -> Vec<String> {
    let guide = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/guide.md"))
        .expect("docs/guide.md");
    let section = guide
        .split("\n## The FMU\n")
        .nth(1)
        .expect("the guide has a section \"The FMU\"");
    let table = section
        .split("| variable | causality | unit | meaning |")
        .nth(1)
        .expect("the FMU section has the variable table");
    let mut names = Vec::new();
    for row in table.lines().skip(2) {
        if !row.starts_with('|') {
            break;
        }
        let first = row.split('|').nth(1).unwrap_or_default();
        names.extend(
            first
                .split('`')
                .skip(1)
                .step_by(2)
                .map(|s| s.trim().to_string()),
        );
    }
    names
}

/// `name` with every run of digits replaced by `#`: the family it belongs to.
fn family(name: &str) -> String {
    let mut out = String::new();
    let mut in_digits = false;
    for c in name.chars() {
        if c.is_ascii_digit() {
            if !in_digits {
                out.push('#');
            }
            in_digits = true;
        } else {
            out.push(c);
            in_digits = false;
        }
    }
    out
}

/// The prefix a wildcard name covers (`crack2.*` → `crack2.`), if it is one.
fn wildcard(name: &str) -> Option<&str> {
    name.strip_suffix('*')
        .or_else(|| name.strip_suffix('…'))
        .filter(|p| p.ends_with('.'))
}

#[test]
fn every_fmu_variable_is_in_the_guide_and_the_guide_names_only_variables() {
    let shown = documented_names();
    assert!(shown.len() > 20, "the table shows {} names", shown.len());
    let families: BTreeSet<String> = shown
        .iter()
        .filter(|n| wildcard(n).is_none())
        .map(|n| family(n))
        .collect();
    let prefixes: Vec<String> = shown
        .iter()
        .filter_map(|n| wildcard(n))
        .map(family)
        .collect();
    let undocumented: Vec<&str> = VARIABLES
        .iter()
        .map(|v| v.name)
        .filter(|name| {
            !shown.iter().any(|s| s == name)
                && !families.contains(&family(name))
                && !prefixes
                    .iter()
                    .any(|p| family(name).starts_with(p.as_str()))
        })
        .collect();
    assert!(
        undocumented.is_empty(),
        "variables missing from the guide's FMU table: {undocumented:?}"
    );
    let unknown: Vec<&String> = shown
        .iter()
        .filter(|s| match wildcard(s) {
            Some(prefix) => !VARIABLES.iter().any(|v| v.name.starts_with(prefix)),
            None => !VARIABLES.iter().any(|v| v.name == s.as_str()),
        })
        .collect();
    assert!(
        unknown.is_empty(),
        "the guide's FMU table names what the FMU does not have: {unknown:?}"
    );
}

#[test]
fn families_and_wildcards_are_read_as_documented() {
    assert_eq!(family("probe12.v_m"), "probe#.v_m");
    assert_eq!(wildcard("crack2.*"), Some("crack2."));
    assert_eq!(wildcard("bearing2.…"), Some("bearing2."));
    assert_eq!(wildcard("disk.v_m"), None);
}
