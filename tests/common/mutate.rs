//! Mutations of a model or measurement document, as a user's typo or a broken tool would make
//! them: a number set to an extreme, a key removed, a value's type changed, an array entry
//! dropped or repeated. Used by the fuzz of the faces (`tests/fuzz_faces.rs`) and by the
//! `model_mutation` cargo-fuzz target, which includes this file.
//!
//! A document is a `toml::Value` (JSON files are read into one too); a mutation is addressed by
//! indices that are reduced modulo the number of places it can apply to, so any integers make
//! a valid mutation.

use toml::Value;

/// Extremes a number is set to (floats; counts and integers get [`EXTREME_INTEGERS`]).
pub const EXTREME_FLOATS: [f64; 16] = [
    0.0,
    -0.0,
    -1.0,
    1e-300,
    -1e-300,
    1e-30,
    1e-12,
    1e-6,
    1e6,
    1e12,
    1e30,
    1e308,
    -1e308,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::NAN,
];

/// Extremes an integer is set to.
pub const EXTREME_INTEGERS: [i64; 8] = [0, -1, 1, 2, 1_000_000, 1 << 40, i64::MAX, i64::MIN];

/// One change to a document.
#[derive(Clone, Copy, Debug)]
pub enum Mutation {
    /// The `leaf`-th number (any depth, document order) set to the `extreme`-th extreme.
    Extreme { leaf: usize, extreme: usize },
    /// The `leaf`-th number multiplied by 10^`power` (power in −40..=40), or negated for 0.
    Scale { leaf: usize, power: i32 },
    /// The `key`-th key of any table removed.
    RemoveKey { key: usize },
    /// The `key`-th value replaced by a value of another type (`kind` picks which).
    ChangeType { key: usize, kind: usize },
    /// The `array`-th array loses its `entry`-th entry, or repeats it (`repeat`).
    Array {
        array: usize,
        entry: usize,
        repeat: bool,
    },
}

impl Mutation {
    /// The mutation that four numbers pick (any numbers pick one): `kind` mod 9 weighs
    /// extremes 4, scalings 2 and the other changes 1 each.
    pub fn from_numbers(kind: u8, a: usize, b: usize, flag: bool) -> Self {
        match kind % 9 {
            0..=3 => Mutation::Extreme {
                leaf: a,
                extreme: b,
            },
            4 | 5 => Mutation::Scale {
                leaf: a,
                power: (b % 81) as i32 - 40,
            },
            6 => Mutation::RemoveKey { key: a },
            7 => Mutation::ChangeType { key: a, kind: b },
            _ => Mutation::Array {
                array: a,
                entry: b,
                repeat: flag,
            },
        }
    }
}

/// Every path to a value in the document, in document order; `numbers_only` keeps the
/// numeric leaves (inside arrays too), else the values that have a key.
fn paths(value: &Value, numbers_only: bool) -> Vec<Vec<Step>> {
    let mut out = Vec::new();
    walk(value, &mut Vec::new(), numbers_only, &mut out);
    out
}

#[derive(Clone, Debug)]
enum Step {
    Key(String),
    Index(usize),
}

fn walk(value: &Value, path: &mut Vec<Step>, numbers_only: bool, out: &mut Vec<Vec<Step>>) {
    let is_number = matches!(value, Value::Integer(_) | Value::Float(_));
    let keyed = matches!(path.last(), Some(Step::Key(_)));
    if (numbers_only && is_number) || (!numbers_only && keyed) {
        out.push(path.clone());
    }
    match value {
        Value::Table(table) => {
            for (k, v) in table {
                path.push(Step::Key(k.clone()));
                walk(v, path, numbers_only, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                walk(v, path, numbers_only, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn arrays(value: &Value, path: &mut Vec<Step>, out: &mut Vec<Vec<Step>>) {
    match value {
        Value::Table(table) => {
            for (k, v) in table {
                path.push(Step::Key(k.clone()));
                arrays(v, path, out);
                path.pop();
            }
        }
        Value::Array(items) => {
            if !items.is_empty() {
                out.push(path.clone());
            }
            for (i, v) in items.iter().enumerate() {
                path.push(Step::Index(i));
                arrays(v, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(value: &'a mut Value, path: &[Step]) -> &'a mut Value {
    let mut v = value;
    for step in path {
        v = match step {
            Step::Key(k) => v.get_mut(k.as_str()).expect("path from walk"),
            Step::Index(i) => v.get_mut(*i).expect("path from walk"),
        };
    }
    v
}

/// Applies the mutation; returns a short description, or `None` when the document has no
/// place it applies to.
pub fn apply(doc: &mut Value, mutation: Mutation) -> Option<String> {
    match mutation {
        Mutation::Extreme { leaf, extreme } => {
            let all = paths(doc, true);
            let path = all.get(leaf % all.len().max(1))?;
            let v = at(doc, path);
            let new = match v {
                Value::Integer(_) => Value::Integer(EXTREME_INTEGERS[extreme % 8]),
                _ => Value::Float(EXTREME_FLOATS[extreme % EXTREME_FLOATS.len()]),
            };
            let text = format!("{} = {new}", show(path));
            *v = new;
            Some(text)
        }
        Mutation::Scale { leaf, power } => {
            let all = paths(doc, true);
            let path = all.get(leaf % all.len().max(1))?;
            let v = at(doc, path);
            let power = power.clamp(-40, 40);
            let new = match *v {
                Value::Integer(0) => Value::Integer(-1),
                Value::Integer(i) => Value::Integer(i.saturating_mul(
                    10i64.saturating_pow(u32::try_from(power.max(0)).unwrap_or(0).min(18)),
                )),
                Value::Float(0.0) => Value::Float(-1.0),
                Value::Float(x) => Value::Float(x * 10f64.powi(power)),
                _ => return None,
            };
            let text = format!("{} = {new}", show(path));
            *v = new;
            Some(text)
        }
        Mutation::RemoveKey { key } => {
            let all = paths(doc, false);
            let path = all.get(key % all.len().max(1))?.clone();
            let (last, parent) = path.split_last()?;
            let Step::Key(k) = last else { return None };
            let table = at(doc, parent).as_table_mut()?;
            table.remove(k);
            Some(format!("{} removed", show(&path)))
        }
        Mutation::ChangeType { key, kind } => {
            let all = paths(doc, false);
            let path = all.get(key % all.len().max(1))?;
            let new = match kind % 5 {
                0 => Value::String("x".into()),
                1 => Value::Boolean(true),
                2 => Value::Array(Vec::new()),
                3 => Value::Table(Default::default()),
                _ => Value::Float(1.5),
            };
            let text = format!("{} = {new}", show(path));
            *at(doc, path) = new;
            Some(text)
        }
        Mutation::Array {
            array,
            entry,
            repeat,
        } => {
            let mut all = Vec::new();
            arrays(doc, &mut Vec::new(), &mut all);
            let path = all.get(array % all.len().max(1))?;
            let items = at(doc, path).as_array_mut()?;
            let i = entry % items.len();
            if repeat {
                let copy = items[i].clone();
                items.insert(i, copy);
                Some(format!("{}[{i}] repeated", show(path)))
            } else {
                items.remove(i);
                Some(format!("{}[{i}] removed", show(path)))
            }
        }
    }
}

fn show(path: &[Step]) -> String {
    let mut s = String::new();
    for step in path {
        match step {
            Step::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Step::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// The document as TOML text (for model files) or JSON text (for measurement files, which
/// write a non-finite number as `null`).
pub fn to_text(doc: &Value, json: bool) -> String {
    if json {
        serde_json::to_string_pretty(doc).unwrap_or_else(|e| format!("{{\"unwritable\": \"{e}\"}}"))
    } else {
        toml::to_string(doc).unwrap_or_else(|e| format!("unwritable = \"{e}\""))
    }
}

/// A JSON document read as a `toml::Value` (null, absent from TOML, becomes the string "null").
pub fn from_json(text: &str) -> Value {
    fn convert(v: serde_json::Value) -> Value {
        match v {
            serde_json::Value::Null => Value::String("null".into()),
            serde_json::Value::Bool(b) => Value::Boolean(b),
            serde_json::Value::Number(n) => match n.as_i64() {
                Some(i) => Value::Integer(i),
                None => Value::Float(n.as_f64().unwrap_or(f64::NAN)),
            },
            serde_json::Value::String(s) => Value::String(s),
            serde_json::Value::Array(a) => Value::Array(a.into_iter().map(convert).collect()),
            serde_json::Value::Object(o) => {
                Value::Table(o.into_iter().map(|(k, v)| (k, convert(v))).collect())
            }
        }
    }
    convert(serde_json::from_str(text).expect("a shipped JSON file"))
}
