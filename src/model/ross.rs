//! ROSS saved rotors (`Rotor.save`, TOML or JSON; ROSS 2.x) in and out.
//!
//! **In** ([`from_text`]): one table per element, `"<Class>_<tag>"`; the class prefix decides.
//! * `ShaftElement`: `L`, `idl`, `odl`, `idr`, `odr` (a cone when left ≠ right), `n` (left
//!   node), `material` {`rho`, `E`, `G_s`} (ν = E/(2G) − 1), `shear_method_calc`. Elements on
//!   the same `n` are concentric layers: the innermost is the segment's body (what a crack
//!   cuts), the others its layers. A conical element becomes a segment of
//!   [`CONE_SUBDIVISION`] staircase elements.
//! * `DiskElement`: `n`, `m`, `Id`, `Ip`. `BearingElement`, `SealElement`: `n` and the
//!   coefficients `kxx kxy kyx kyy cxx cxy cyx cyy mxx mxy myx myy` with `frequency` \[rad/s\],
//!   single values or tables (the axial `kzz czz mzz` do not act on the lateral model).
//! * ROSS's x, y, z (axis) map to rotorcrack's Y, Z, X (a cyclic permutation: the same
//!   handedness), so `kxx` is `kvv_n_m`, `kxy` is `kvw_n_m`, and so on.
//! * Refused with their names, never dropped: other element kinds (point masses, magnetic,
//!   ball or roller bearings, ...), bearings linked to another node (`n_link`), axial force or
//!   torque on an element, element Rayleigh damping (`alpha`, `beta`), elements without shear
//!   effects, rotary inertia or gyroscopic terms (rotorcrack's element always has all three),
//!   A material keeps its E and G as given (`shear_modulus_pa`): ν = E/(2G) − 1 may lie
//!   outside (0, 0.5) for the mass-only layers real files contain.
//!
//! **Out** ([`to_toml`]): one `ShaftElement` per mesh element (layers as further elements on
//! the same `n`), disks, bearings and seals on their nodes, in the form `Rotor.load` reads.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use serde_json::Value;

use crate::error::{Error, Result};
use crate::model::file::{
    BearingSpec, Coefficient, DiameterSpec, DiskSpec, EndsSpec, LayerSpec, MaterialKind,
    MaterialSpec, ModelFile, SegmentSpec, ShaftSpec, ShearSpec,
};
use crate::section::ShaftMaterial;
use crate::units::rpm_of_rad_s;

/// Staircase elements per conical ROSS element (the midpoint rule's O(h²) error: 1/64 of one
/// element's).
pub const CONE_SUBDIVISION: i64 = 8;

/// Whether `text` (TOML or JSON) is a ROSS saved rotor: it has `ross_version` or element tables
/// named `ShaftElement_…`.
pub fn is_ross(value: &Value) -> bool {
    value.as_object().is_some_and(|o| {
        o.contains_key("ross_version") || o.keys().any(|k| k.starts_with("ShaftElement_"))
    })
}

/// Parse TOML or JSON text into a generic value (for [`is_ross`] and [`from_value`]).
pub fn parse(text: &str, json: bool) -> Result<Value> {
    if json {
        serde_json::from_str(text).map_err(|e| Error::model_file(e.to_string()))
    } else {
        let v: toml::Value = toml::from_str(text).map_err(|e| Error::model_file(e.to_string()))?;
        serde_json::to_value(v).map_err(|e| Error::model_file(e.to_string()))
    }
}

/// A ROSS saved rotor (TOML or JSON text) as a rotorcrack model file.
pub fn from_text(text: &str, json: bool) -> Result<ModelFile> {
    from_value(&parse(text, json)?)
}

fn field<'a>(table: &'a Value, key: &str, name: &str) -> Result<&'a Value> {
    table
        .get(key)
        .ok_or_else(|| Error::model_file(format!("ROSS element {name:?}: no field {key:?}")))
}

fn number(table: &Value, key: &str, name: &str) -> Result<f64> {
    let v = field(table, key, name)?;
    v.as_f64().ok_or_else(|| {
        Error::model_file(format!(
            "ROSS element {name:?}: {key} = {v} is not a number"
        ))
    })
}

fn optional_number(table: &Value, key: &str, name: &str) -> Result<Option<f64>> {
    match table.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(_) => number(table, key, name).map(Some),
    }
}

fn node(table: &Value, name: &str) -> Result<usize> {
    let n = number(table, "n", name)?;
    if !(n.is_finite() && n >= 0.0 && n.fract() == 0.0) {
        return Err(Error::model_file(format!(
            "ROSS element {name:?}: n = {n} is not a node index"
        )));
    }
    Ok(n as usize)
}

/// One ROSS shaft element.
struct Shaft {
    name: String,
    n: usize,
    length_m: f64,
    outer: [f64; 2],
    inner: [f64; 2],
    material: (String, f64, f64, f64),
}

/// A ROSS saved rotor (as a generic value) as a rotorcrack model file.
pub fn from_value(doc: &Value) -> Result<ModelFile> {
    let top = doc
        .as_object()
        .ok_or_else(|| Error::model_file("a ROSS file is a table of elements"))?;
    let mut shafts = Vec::new();
    let mut disks = Vec::new();
    let mut bearings = Vec::new();
    let mut shear: Option<String> = None;
    for (key, table) in top {
        if key == "ross_version" || key == "parameters" || key.starts_with('_') {
            continue;
        }
        let class = key.split('_').next().unwrap_or("");
        let name = key.as_str();
        match class {
            "ShaftElement" => {
                for (flag, what) in [
                    ("shear_effects", "shear effects"),
                    ("rotary_inertia", "rotary inertia"),
                    ("gyroscopic", "gyroscopic terms"),
                ] {
                    if table.get(flag).and_then(Value::as_bool) == Some(false) {
                        return Err(Error::model_file(format!(
                            "ROSS element {name:?}: {flag} = false; rotorcrack's Timoshenko \
                             element always includes {what}"
                        )));
                    }
                }
                for (k, what) in [
                    ("axial_force", "axial force"),
                    ("torque", "torque"),
                    ("alpha", "element Rayleigh damping"),
                    ("beta", "element Rayleigh damping"),
                ] {
                    if optional_number(table, k, name)?.is_some_and(|v| v != 0.0) {
                        return Err(Error::model_file(format!(
                            "ROSS element {name:?}: {k} ≠ 0 ({what}) is not modelled by \
                             rotorcrack"
                        )));
                    }
                }
                if let Some(m) = table.get("shear_method_calc").and_then(Value::as_str) {
                    let m = m.to_ascii_lowercase();
                    if m != "cowper" && m != "hutchinson" {
                        return Err(Error::model_file(format!(
                            "ROSS element {name:?}: shear_method_calc = {m:?}; rotorcrack has \
                             \"cowper\" and \"hutchinson\""
                        )));
                    }
                    match &shear {
                        Some(s) if *s != m => {
                            return Err(Error::model_file(format!(
                                "ROSS element {name:?}: shear_method_calc {m:?} differs from \
                                 another element's {s:?}; rotorcrack uses one rule per rotor"
                            )));
                        }
                        _ => shear = Some(m),
                    }
                }
                let mat = field(table, "material", name)?;
                let mat_name = mat
                    .get("name")
                    .and_then(Value::as_str)
                    .unwrap_or("material")
                    .to_string();
                let material = (
                    mat_name,
                    number(mat, "rho", name)?,
                    number(mat, "E", name)?,
                    number(mat, "G_s", name)?,
                );
                let (idl, odl) = (number(table, "idl", name)?, number(table, "odl", name)?);
                let idr = optional_number(table, "idr", name)?.unwrap_or(idl);
                let odr = optional_number(table, "odr", name)?.unwrap_or(odl);
                shafts.push(Shaft {
                    name: key.clone(),
                    n: node(table, name)?,
                    length_m: number(table, "L", name)?,
                    outer: [odl, odr],
                    inner: [idl, idr],
                    material,
                });
            }
            "DiskElement" => disks.push((
                node(table, name)?,
                number(table, "m", name)?,
                optional_number(table, "Ip", name)?.unwrap_or(0.0),
                optional_number(table, "Id", name)?.unwrap_or(0.0),
            )),
            "BearingElement" | "SealElement" => {
                if table.get("n_link").is_some_and(|v| !v.is_null()) {
                    return Err(Error::model_file(format!(
                        "ROSS element {name:?}: n_link (a bearing on another node or a \
                         support structure) is not modelled; rotorcrack's bearings connect a \
                         node to the ground"
                    )));
                }
                bearings.push((name.to_string(), class == "SealElement", table.clone()));
            }
            other => {
                return Err(Error::model_file(format!(
                    "ROSS element {name:?}: the element kind {other} cannot be represented in \
                     rotorcrack (shaft, disk, bearing and seal elements can)"
                )));
            }
        }
    }
    if shafts.is_empty() {
        return Err(Error::model_file("the ROSS file has no ShaftElement"));
    }
    shafts.sort_by_key(|s| s.n);
    // materials: one named table per distinct (name, rho, E, G)
    let mut materials: BTreeMap<String, MaterialSpec> = BTreeMap::new();
    let mut material_of = |m: &(String, f64, f64, f64), owner: &str| -> Result<String> {
        let (n, rho, e, g) = m;
        // G as given: ν = E/(2G) − 1 may lie outside (0, 0.5) for mass-only layers
        let spec = MaterialSpec::homogeneous_e_g(*e, *g, *rho);
        if let Err(err) = spec.build() {
            return Err(Error::model_file(format!(
                "ROSS element {owner:?}: material {n:?}: {err}"
            )));
        }
        let base: String = n
            .chars()
            .map(|c| if c.is_ascii_alphanumeric() { c } else { '_' })
            .collect();
        let mut key = base.clone();
        let mut k = 1;
        while let Some(existing) = materials.get(&key) {
            if existing.same_homogeneous(&spec) {
                return Ok(key);
            }
            k += 1;
            key = format!("{base}_{k}");
        }
        materials.insert(key.clone(), spec);
        Ok(key)
    };
    // segments: one per node pair; the innermost element is the body
    let mut segments = Vec::new();
    let mut node_x = vec![0.0];
    let mut i = 0;
    while i < shafts.len() {
        let n = shafts[i].n;
        if n != segments.len() {
            return Err(Error::model_file(format!(
                "ROSS element {:?}: node {n} follows node {}; shaft elements must cover \
                 nodes 0, 1, 2, … without gaps",
                shafts[i].name,
                segments.len().saturating_sub(1)
            )));
        }
        let mut group: Vec<&Shaft> = shafts[i..].iter().take_while(|s| s.n == n).collect();
        i += group.len();
        group.sort_by(|a, b| a.inner[0].total_cmp(&b.inner[0]));
        let body = group[0];
        for other in &group[1..] {
            if (other.length_m - body.length_m).abs() > 1e-9 * body.length_m {
                return Err(Error::model_file(format!(
                    "ROSS element {:?}: a layer on node {n} of length {} m, not the {} m of \
                     {:?}",
                    other.name, other.length_m, body.length_m, body.name
                )));
            }
        }
        let diameters = |s: &Shaft| {
            if s.outer[0] == s.outer[1] && s.inner[0] == s.inner[1] {
                DiameterSpec {
                    outer_diameter_m: Some(s.outer[0]),
                    inner_diameter_m: Some(s.inner[0]),
                    ..Default::default()
                }
            } else {
                DiameterSpec {
                    outer_diameter_left_m: Some(s.outer[0]),
                    outer_diameter_right_m: Some(s.outer[1]),
                    inner_diameter_left_m: Some(s.inner[0]),
                    inner_diameter_right_m: Some(s.inner[1]),
                    ..Default::default()
                }
            }
        };
        let conical = group
            .iter()
            .any(|s| s.outer[0] != s.outer[1] || s.inner[0] != s.inner[1]);
        segments.push(SegmentSpec {
            length_m: body.length_m,
            diameters: diameters(body),
            elements: Some(if conical { CONE_SUBDIVISION } else { 1 }),
            material: Some(material_of(&body.material, &body.name)?),
            layers: group[1..]
                .iter()
                .map(|s| {
                    Ok(LayerSpec {
                        diameters: diameters(s),
                        material: material_of(&s.material, &s.name)?,
                    })
                })
                .collect::<Result<Vec<_>>>()?,
        });
        node_x.push(node_x[node_x.len() - 1] + body.length_m);
    }
    let at_node = |n: usize, name: &str| -> Result<f64> {
        node_x.get(n).copied().ok_or_else(|| {
            Error::model_file(format!(
                "ROSS element {name:?}: node {n} is not on the shaft (nodes 0..{})",
                node_x.len() - 1
            ))
        })
    };
    let disk_specs = disks
        .iter()
        .map(|&(n, m, ip, id)| {
            Ok(DiskSpec {
                position: None,
                position_m: Some(at_node(n, "DiskElement")?),
                mass_kg: m,
                polar_inertia_kg_m2: ip,
                diametral_inertia_kg_m2: id,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    let bearing_specs = bearings
        .iter()
        .map(|(name, seal, t)| bearing_spec(name, *seal, t, &at_node))
        .collect::<Result<Vec<_>>>()?;
    let first = materials
        .get(segments[0].material.as_deref().unwrap_or_default())
        .cloned()
        .expect("the first segment's material was registered");
    Ok(ModelFile {
        damping: None,
        shaft: ShaftSpec {
            length_m: None,
            diameter_m: None,
            elements: None,
            shear_coefficient: shear.map(ShearSpec::Named),
            segments,
        },
        material: first,
        materials,
        disks: disk_specs,
        bearings: bearing_specs,
        ends: EndsSpec::default(),
        cracks: Vec::new(),
        crack_model: None,
    })
}

/// One ROSS bearing or seal table as a `[[bearing]]`.
fn bearing_spec(
    name: &str,
    seal: bool,
    t: &Value,
    at_node: &dyn Fn(usize, &str) -> Result<f64>,
) -> Result<BearingSpec> {
    let values = |key: &str| -> Result<Option<Vec<f64>>> {
        match t.get(key) {
            None | Some(Value::Null) => Ok(None),
            Some(Value::Array(a)) => a
                .iter()
                .map(|v| {
                    v.as_f64().ok_or_else(|| {
                        Error::model_file(format!("ROSS element {name:?}: {key} holds {v}"))
                    })
                })
                .collect::<Result<Vec<_>>>()
                .map(Some),
            Some(v) => v
                .as_f64()
                .map(|x| Some(vec![x]))
                .ok_or_else(|| Error::model_file(format!("ROSS element {name:?}: {key} = {v}"))),
        }
    };
    let frequency = values("frequency")?;
    let rows = frequency.as_ref().map_or(1, Vec::len);
    let tabulated = frequency.is_some();
    let coefficient = |key: &str| -> Result<Coefficient> {
        match values(key)? {
            None => Ok(Coefficient::Value(0.0)),
            Some(v) if v.len() == 1 => Ok(Coefficient::Value(v[0])),
            Some(v) if v.len() == rows && tabulated => Ok(Coefficient::Table(v)),
            Some(v) => Err(Error::model_file(format!(
                "ROSS element {name:?}: {key} has {} values for {rows} frequencies",
                v.len()
            ))),
        }
    };
    // a table of one speed is a constant
    let speeds_rpm = frequency
        .filter(|f| f.len() > 1)
        .map(|f| f.iter().map(|&w| rpm_of_rad_s(w)).collect());
    let as_constant = |c: Coefficient| match c {
        Coefficient::Table(v) if rows == 1 => Coefficient::Value(v[0]),
        other => other,
    };
    let n = node(t, name)?;
    let kyy = values("kyy")?;
    let cyy = values("cyy")?;
    Ok(BearingSpec {
        position: None,
        position_m: Some(at_node(n, name)?),
        speeds_rpm,
        kvv_n_m: as_constant(coefficient("kxx")?),
        kvw_n_m: as_constant(coefficient("kxy")?),
        kwv_n_m: as_constant(coefficient("kyx")?),
        // ROSS's kyy and cyy default to kxx and cxx when not given
        kww_n_m: as_constant(coefficient(if kyy.is_some() { "kyy" } else { "kxx" })?),
        cvv_ns_m: as_constant(coefficient("cxx")?),
        cvw_ns_m: as_constant(coefficient("cxy")?),
        cwv_ns_m: as_constant(coefficient("cyx")?),
        cww_ns_m: as_constant(coefficient(if cyy.is_some() { "cyy" } else { "cxx" })?),
        mvv_kg: as_constant(coefficient("mxx")?),
        mvw_kg: as_constant(coefficient("mxy")?),
        mwv_kg: as_constant(coefficient("myx")?),
        mww_kg: as_constant(coefficient(if values("myy")?.is_some() {
            "myy"
        } else {
            "mxx"
        })?),
        kind: seal.then(|| "seal".to_string()),
    })
}

/// The rotor as a ROSS 2.x saved file (TOML) that `ross.Rotor.load` reads: one shaft element
/// per mesh element (diameters at its two ends; layers on the same `n`), disks, bearings and
/// seals on their nodes. Graded materials, cracks and end conditions other than free have no
/// ROSS counterpart and are refused by name.
pub fn to_toml(file: &ModelFile) -> Result<String> {
    let rotor = file.build()?;
    if !rotor.cracks.is_empty() {
        return Err(Error::invalid(
            "crack",
            rotor.cracks.len(),
            "ROSS files hold no cracks of this model; export the healthy rotor",
        ));
    }
    if rotor
        .definition
        .ends
        .iter()
        .any(|e| *e != crate::model::definition::EndCondition::Free)
    {
        return Err(Error::invalid(
            "ends",
            "supported",
            "ROSS has no end conditions: model the supports as bearings",
        ));
    }
    let starts = crate::model::geometry::segment_starts(&rotor.shaft);
    let mut out = String::from("ross_version = \"2.3.0\"\n\n[parameters]\n\n");
    let mut k = 0;
    for e in 0..rotor.nodes_m.len() - 1 {
        let (x0, x1) = (rotor.nodes_m[e], rotor.nodes_m[e + 1]);
        let seg_index = rotor.element_sections[e].segment;
        let seg = &rotor.shaft[seg_index];
        let t = |x: f64| ((x - starts[seg_index]) / seg.length_m).clamp(0.0, 1.0);
        for tube in std::iter::once(&seg.body).chain(&seg.layers) {
            let (odl, idl) = tube.diameters_at(t(x0));
            let (odr, idr) = tube.diameters_at(t(x1));
            let ShaftMaterial::Homogeneous(p) = &tube.material else {
                return Err(Error::invalid(
                    "material",
                    "graded",
                    "ROSS has no graded material; export a homogeneous rotor",
                ));
            };
            let tag = format!("ShaftElement {k}");
            let _ = write!(
                out,
                "[\"ShaftElement_{tag}\"]\nL = {:?}\nidl = {idl:?}\nodl = {odl:?}\nidr = {idr:?}\n\
                 odr = {odr:?}\nn = {e}\naxial_force = 0\ntorque = 0\nshear_effects = true\n\
                 rotary_inertia = true\ngyroscopic = true\nshear_method_calc = \"{}\"\n\
                 tag = \"{tag}\"\nalpha = 0.0\nbeta = 0.0\n\n[\"ShaftElement_{tag}\".material]\n\
                 name = \"material\"\nrho = {:?}\nE = {:?}\nG_s = {:?}\ncolor = \"#525252\"\n\n",
                x1 - x0,
                match rotor.definition.shear {
                    crate::section::ShearCoefficient::Hutchinson => "hutchinson",
                    _ => "cowper",
                },
                p.density_kg_m3,
                p.youngs_modulus_pa,
                p.shear_modulus_pa()
            );
            k += 1;
        }
    }
    for (i, ((_, disk), node)) in rotor
        .definition
        .disks
        .iter()
        .zip(&rotor.disk_nodes)
        .enumerate()
    {
        let _ = write!(
            out,
            "[\"DiskElement_Disk {i}\"]\nn = {node}\nm = {:?}\nId = {:?}\nIp = {:?}\n\
             tag = \"Disk {i}\"\nscale_factor = 1\ncolor = \"Firebrick\"\n\n",
            disk.mass_kg, disk.diametral_inertia_kg_m2, disk.polar_inertia_kg_m2
        );
    }
    for (i, ((_, b), node)) in rotor
        .definition
        .bearings
        .iter()
        .zip(&rotor.bearing_nodes)
        .enumerate()
    {
        let seal = file
            .bearings
            .get(i)
            .and_then(|s| s.kind.as_deref())
            .is_some_and(|k| k == "seal");
        let class = if seal {
            "SealElement"
        } else {
            "BearingElement"
        };
        let _ = writeln!(out, "[\"{class}_Bearing {i}\"]");
        let list = |f: &dyn Fn(&crate::element::bearing::BearingCoefficients) -> f64| {
            let v: Vec<String> = b
                .coefficients
                .iter()
                .map(|c| format!("{:?}", f(c)))
                .collect();
            format!("[{}]", v.join(", "))
        };
        for (name, r, c, damping) in [
            ("kxx", 0, 0, false),
            ("kxy", 0, 1, false),
            ("kyx", 1, 0, false),
            ("kyy", 1, 1, false),
            ("cxx", 0, 0, true),
            ("cxy", 0, 1, true),
            ("cyx", 1, 0, true),
            ("cyy", 1, 1, true),
        ] {
            let _ = writeln!(
                out,
                "{name} = {}",
                list(&|x| if damping {
                    x.damping_ns_m[(r, c)]
                } else {
                    x.stiffness_n_m[(r, c)]
                })
            );
        }
        let rows = b.coefficients.len();
        for (name, r, c) in [("mxx", 0, 0), ("mxy", 0, 1), ("myx", 1, 0), ("myy", 1, 1)] {
            let v: Vec<String> = if b.mass_table_kg.len() == rows {
                b.mass_table_kg
                    .iter()
                    .map(|m| format!("{:?}", m[(r, c)]))
                    .collect()
            } else {
                vec![format!("{:?}", b.mass_kg[(r, c)]); rows]
            };
            let _ = writeln!(out, "{name} = [{}]", v.join(", "));
        }
        let zeros = vec!["0.0"; rows].join(", ");
        let _ = writeln!(out, "kzz = [{zeros}]\nczz = [{zeros}]\nmzz = [{zeros}]");
        let frequency: Vec<String> = if b.speeds_rad_s.is_empty() {
            vec!["0.0".into()]
        } else {
            b.speeds_rad_s.iter().map(|w| format!("{w:?}")).collect()
        };
        let _ = write!(
            out,
            "frequency = [{}]\nn = {node}\nscale_factor = 1\ntag = \"Bearing {i}\"\n\
             color = \"#355d7a\"\n\n",
            frequency.join(", ")
        );
    }
    Ok(out)
}

impl MaterialSpec {
    /// A homogeneous material table of E, G and ρ (as ROSS stores materials).
    pub fn homogeneous_e_g(
        youngs_modulus_pa: f64,
        shear_modulus_pa: f64,
        density_kg_m3: f64,
    ) -> Self {
        Self {
            kind: MaterialKind::Homogeneous,
            youngs_modulus_pa: Some(youngs_modulus_pa),
            poisson_ratio: None,
            shear_modulus_pa: Some(shear_modulus_pa),
            density_kg_m3: Some(density_kg_m3),
            metal: None,
            ceramic: None,
            metal_density_kg_m3: None,
            ceramic_density_kg_m3: None,
            law: None,
            gradient_index: None,
            ceramic_at: None,
            temperature_rise_k: None,
        }
    }

    fn same_homogeneous(&self, other: &Self) -> bool {
        self.kind == other.kind
            && self.youngs_modulus_pa == other.youngs_modulus_pa
            && self.poisson_ratio == other.poisson_ratio
            && self.shear_modulus_pa == other.shear_modulus_pa
            && self.density_kg_m3 == other.density_kg_m3
    }
}
