//! `modelDescription.xml` of the FMI 2.0 and the FMI 3.0 FMU, written from the variable table
//! ([`crate::variables`]), and the GUID / instantiation token that ties a binary to it.

use std::fmt::Write;

use crate::variables::{
    Causality, DEFAULT_EXPERIMENT, Kind, LOG_CATEGORIES, MODEL_IDENTIFIER, Start, UNITS, VARIABLES,
    Variable, vr,
};

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The unit definitions, log categories and default experiment (the same in FMI 2.0 and 3.0).
fn common_sections(x: &mut String) {
    let _ = writeln!(x, "  <UnitDefinitions>");
    let names = ["kg", "m", "s", "K", "rad"];
    for (name, exps, factor) in UNITS {
        let mut attrs = String::new();
        for (n, e) in names.iter().zip(exps) {
            if *e != 0 {
                let _ = write!(attrs, r#" {n}="{e}""#);
            }
        }
        if *factor != 1.0 {
            let _ = write!(attrs, r#" factor="{}""#, num(*factor));
        }
        let _ = writeln!(
            x,
            r#"    <Unit name="{}"><BaseUnit{attrs}/></Unit>"#,
            xml_escape(name)
        );
    }
    let _ = writeln!(x, "  </UnitDefinitions>");
    let _ = writeln!(x, "  <LogCategories>");
    for (name, d) in LOG_CATEGORIES {
        let _ = writeln!(
            x,
            r#"    <Category name="{name}" description="{}"/>"#,
            xml_escape(d)
        );
    }
    let _ = writeln!(x, "  </LogCategories>");
    let (t0, t1, h) = DEFAULT_EXPERIMENT;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        num(t0),
        num(t1),
        num(h)
    );
}

/// ` unit=… relativeQuantity=… min=… max=…` of a variable (those it has), the same in FMI 2.0
/// and 3.0.
fn quantity_attributes(v: &Variable) -> String {
    let mut attrs = String::new();
    if let Some(u) = v.unit {
        let _ = write!(attrs, r#" unit="{}""#, xml_escape(u));
    }
    if v.relative {
        attrs.push_str(r#" relativeQuantity="true""#);
    }
    if let Some(m) = v.min {
        let _ = write!(attrs, r#" min="{}""#, num(m));
    }
    if let Some(m) = v.max {
        let _ = write!(attrs, r#" max="{}""#, num(m));
    }
    attrs
}

/// ` start="…"` of a variable with a start value (FMI 3.0 writes a String's as a child element).
fn start_attribute(v: &Variable) -> String {
    match v.start {
        Some(Start::Real(s)) => format!(r#" start="{}""#, num(s)),
        Some(Start::Boolean(b)) => format!(r#" start="{b}""#),
        Some(Start::String(s)) => format!(r#" start="{}""#, xml_escape(s)),
        None => String::new(),
    }
}

/// `modelDescription.xml` without the GUID (the GUID is a hash of this text).
fn description_body(guid: &str) -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{MODEL_IDENTIFIER}" guid="{guid}" description="Cracked functionally graded rotor-bearing system (Timoshenko FE, breathing cracks, gravity, unbalance, speed ramps), Newmark average acceleration on band matrices" generationTool="rotorcrack-fmu {}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>"#
    );
    common_sections(&mut x);
    let _ = writeln!(x, "  <ModelVariables>");
    for (i, v) in VARIABLES.iter().enumerate() {
        let (causality, variability, initial) = match v.causality {
            Causality::Parameter => ("parameter", "fixed", Some("exact")),
            Causality::Input => ("input", "continuous", None),
            Causality::Output => ("output", "continuous", Some("calculated")),
        };
        let initial = initial.map_or(String::new(), |i| format!(r#" initial="{i}""#));
        let _ = writeln!(
            x,
            r#"    <!-- index {} -->
    <ScalarVariable name="{}" valueReference="{}" causality="{causality}" variability="{variability}"{initial} description="{}">"#,
            i + 1,
            v.name,
            v.vr,
            xml_escape(v.description)
        );
        let mut attrs = quantity_attributes(v);
        attrs.push_str(&start_attribute(v));
        let tag = match v.kind {
            Kind::Real => "Real",
            Kind::Boolean => "Boolean",
            Kind::String => "String",
        };
        let _ = writeln!(x, "      <{tag}{attrs}/>\n    </ScalarVariable>");
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    let outputs: Vec<usize> = outputs().map(|(i, _)| i + 1).collect();
    // no output has direct feedthrough: each is a function of the state, which the inputs
    // change only through a step (so `dependencies=""` and a master finds no algebraic loop);
    // at initialisation the outputs depend on the parameters and start values, so the
    // attribute is left out there (meaning "on all of them")
    let no_feedthrough = r#" dependencies="""#;
    for (section, dependencies) in [("Outputs", no_feedthrough), ("InitialUnknowns", "")] {
        let _ = writeln!(x, "    <{section}>");
        for i in &outputs {
            let _ = writeln!(x, r#"      <Unknown index="{i}"{dependencies}/>"#);
        }
        let _ = writeln!(x, "    </{section}>");
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// GUID of this build: FNV-1a hash of the description (without its GUID), so any change of the
/// variable table changes it and an FMU never loads a binary built for other variables.
pub fn guid() -> String {
    hash_id(&description_body(""))
}

/// A GUID-formatted FNV-1a hash of `text`.
fn hash_id(text: &str) -> String {
    let mut h: u128 = 0x6c62272e07bb014262b821756295c58d;
    for b in text.bytes() {
        h ^= b as u128;
        h = h.wrapping_mul(0x0000000001000000000000000000013B);
    }
    let hex = format!("{h:032x}");
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &hex[0..8],
        &hex[8..12],
        &hex[12..16],
        &hex[16..20],
        &hex[20..32]
    )
}

/// The complete `modelDescription.xml`.
pub fn model_description() -> String {
    description_body(&guid())
}

/// The outputs' indices and value references.
fn outputs() -> impl Iterator<Item = (usize, &'static Variable)> {
    VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
}

/// The FMI 3.0 `modelDescription.xml` with instantiation token `token`: the same variables,
/// value references, units, bounds and start values as the FMI 2.0 one, as typed variables
/// (`Float64`, `Boolean`, `String`), plus the independent variable `time`.
fn description3_body(token: &str) -> String {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="3.0" modelName="{MODEL_IDENTIFIER}" instantiationToken="{token}" description="Cracked functionally graded rotor-bearing system (Timoshenko FE, breathing cracks, gravity, unbalance, speed ramps), Newmark average acceleration on band matrices" generationTool="rotorcrack-fmu {}" variableNamingConvention="structured">"#,
        env!("CARGO_PKG_VERSION")
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{MODEL_IDENTIFIER}" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>"#
    );
    common_sections(&mut x);
    let _ = writeln!(x, "  <ModelVariables>");
    let _ = writeln!(
        x,
        r#"    <Float64 name="time" valueReference="{}" causality="independent" variability="continuous" unit="s" description="Simulation time"/>"#,
        vr::TIME
    );
    for v in VARIABLES {
        let (causality, variability, initial) = match v.causality {
            Causality::Parameter => ("parameter", "fixed", Some("exact")),
            Causality::Input => ("input", "continuous", None),
            Causality::Output => ("output", "continuous", Some("calculated")),
        };
        let variability = if v.kind == Kind::Real {
            variability
        } else if variability == "continuous" {
            "discrete"
        } else {
            variability
        };
        let mut attrs = format!(
            r#" name="{}" valueReference="{}" causality="{causality}" variability="{variability}""#,
            v.name, v.vr
        );
        if let Some(i) = initial {
            let _ = write!(attrs, r#" initial="{i}""#);
        }
        attrs.push_str(&quantity_attributes(v));
        let description = xml_escape(v.description);
        match (v.kind, v.start) {
            (Kind::String, start) => {
                let start = match start {
                    Some(Start::String(s)) => xml_escape(s),
                    _ => String::new(),
                };
                let _ = writeln!(
                    x,
                    r#"    <String{attrs} description="{description}"><Start value="{start}"/></String>"#
                );
            }
            (kind, _) => {
                attrs.push_str(&start_attribute(v));
                let tag = if kind == Kind::Real {
                    "Float64"
                } else {
                    "Boolean"
                };
                let _ = writeln!(x, r#"    <{tag}{attrs} description="{description}"/>"#);
            }
        }
    }
    let _ = writeln!(x, "  </ModelVariables>");
    let _ = writeln!(x, "  <ModelStructure>");
    // as in FMI 2.0: no output depends directly on an input (dependencies=""); at
    // initialisation they depend on everything (no attribute)
    for (_, v) in outputs() {
        let _ = writeln!(
            x,
            r#"    <Output valueReference="{}" dependencies=""/>"#,
            v.vr
        );
    }
    for (_, v) in outputs() {
        let _ = writeln!(x, r#"    <InitialUnknown valueReference="{}"/>"#, v.vr);
    }
    let _ = writeln!(x, "  </ModelStructure>");
    let _ = writeln!(x, "</fmiModelDescription>");
    x
}

/// Instantiation token of this build's FMI 3.0 description: the FNV-1a hash of that
/// description (without its token), as [`guid`] is for FMI 2.0.
pub fn instantiation_token() -> String {
    hash_id(&description3_body(""))
}

/// The complete FMI 3.0 `modelDescription.xml`.
pub fn model_description3() -> String {
    description3_body(&instantiation_token())
}

/// `documentation/index.html` of the FMI 2.0 (`fmi3 = false`) or FMI 3.0 FMU: the model in
/// words and every variable of the table.
pub fn documentation(fmi3: bool) -> String {
    let mut rows = String::new();
    for v in VARIABLES {
        let causality = match v.causality {
            Causality::Parameter => "parameter (fixed)",
            Causality::Input => "input",
            Causality::Output => "output",
        };
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{causality}</td><td>{}</td><td>{}</td></tr>\n",
            v.name,
            v.vr,
            v.unit.unwrap_or(""),
            v.description
                .replace('&', "&amp;")
                .replace('<', "&lt;")
        ));
    }
    let (t0, t1, h) = DEFAULT_EXPERIMENT;
    let (version, id_name, ramps) = if fmi3 {
        (
            "3.0",
            "Instantiation token",
            "FMI 3.0 has no input derivatives: a speed ramp is a sequence of speed values (or \
             use the FMI 2.0 FMU, whose fmi2SetRealInputDerivatives ramps the speed within a \
             step). The independent variable <code>time</code> has value reference 1000.",
        )
    } else {
        (
            "2.0",
            "GUID",
            "A first derivative of <code>speed_rad_s</code> set with \
             fmi2SetRealInputDerivatives turns the step into a speed ramp (with the Ω' terms of \
             the gyroscopic and unbalance forces).",
        )
    };
    format!(
        r#"<!DOCTYPE html>
<html><head><meta charset="utf-8"><title>{MODEL_IDENTIFIER}</title></head><body>
<h1>{MODEL_IDENTIFIER}: cracked functionally graded rotor (FMI {version} co-simulation)</h1>
<p>Equation of motion on the free DOFs of a Timoshenko finite-element rotor (4 DOFs per node,
v, w along Y, Z; rotations β, Γ about Y, Z; spin Ω about +X):
M q'' + (C + C<sub>s</sub> + Ω G) q' + (K(φ) + Ω' K<sub>st</sub>) q = F<sub>unbalance</sub> + F<sub>gravity</sub> + F<sub>ext</sub>,
φ = ∫Ω dt. Every crack's orientation is θ<sub>0</sub> + φ; its stiffness follows the breathing
law (partial opening under gravity by default). Newmark average acceleration with a fixed
internal step no longer than <code>max_internal_step_s</code>, dividing each communication step.
SI units throughout.</p>
<p>Inputs are held over a communication step. {ramps} {id_name} {}; default experiment
{t0}–{t1} s, step {h} s.</p>
<table border="1" cellpadding="3"><tr><th>name</th><th>vr</th><th>causality</th><th>unit</th><th>description</th></tr>
{rows}</table></body></html>
"#,
        if fmi3 { instantiation_token() } else { guid() }
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn description_lists_every_variable_once() {
        let xml = model_description();
        for v in VARIABLES {
            assert_eq!(
                xml.matches(&format!(r#"name="{}""#, v.name)).count(),
                1,
                "{}",
                v.name
            );
            assert!(xml.contains(&format!(r#"valueReference="{}""#, v.vr)));
        }
        assert!(xml.contains(&guid()));
    }
}
