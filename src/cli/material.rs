//! `rotorcrack material`: graded property profiles and the effective section.

use std::path::PathBuf;

use clap::Args;
use serde_json::json;

use rotorcrack::Result;
use rotorcrack::plot;
use rotorcrack::section::{GradationLaw, SectionProperties, ShaftMaterial};

use super::common::*;

#[derive(Args)]
pub struct MaterialArgs {
    #[command(flatten)]
    model: ModelArg,
    /// Gradient indices for the profile plot/JSON, comma separated.
    #[arg(long, default_value = "0.5,1,3,5", value_delimiter = ',')]
    gradient_indices: Vec<f64>,
    /// Temperature rises above 300 K for the profile plot/JSON [K], comma separated.
    #[arg(long, default_value = "0,300,600", value_delimiter = ',')]
    temperature_rises_k: Vec<f64>,
    /// Print one JSON document instead of a table.
    #[arg(long)]
    json: bool,
    /// Draw E(r) and ν(r) profiles to this .png or .svg file.
    #[arg(long)]
    plot: Option<PathBuf>,
}

pub fn run(a: MaterialArgs) -> Result<()> {
    let (file, label) = load(&a.model)?;
    let def = file.definition()?;
    let section = SectionProperties::new(&def.material, 0.5 * def.diameter_m, def.shear)?;
    let radii: Vec<f64> = (0..=40).map(|i| i as f64 / 40.0).collect();
    // profiles for the requested (k, ΔT) pairs, on the model's constituents and law
    let mut profiles = Vec::new();
    if let ShaftMaterial::Graded(g) = &def.material {
        for &k in &a.gradient_indices {
            if g.law == GradationLaw::Exponential && k != a.gradient_indices[0] {
                continue;
            }
            for &dt in &a.temperature_rises_k {
                let mut gm = (**g).clone();
                gm.gradient_index = k;
                gm.temperature_k = rotorcrack::material::REFERENCE_TEMPERATURE_K + dt;
                gm.validate()?;
                let pts: Vec<_> = radii.iter().map(|&s| gm.local(s)).collect();
                profiles.push((k, dt, pts));
            }
        }
    } else {
        let p = def.material.local(0.0);
        profiles.push((f64::NAN, 0.0, vec![p; radii.len()]));
    }
    if let Some(path) = &a.plot {
        let label_of = |k: f64, dt: f64| {
            if k.is_nan() {
                "homogeneous".to_string()
            } else {
                format!("k = {k}, ΔT = {dt} K")
            }
        };
        // colour by gradient index, line pattern by temperature rise
        let ks: Vec<f64> = profiles.iter().fold(Vec::new(), |mut v, p| {
            if !v.iter().any(|k: &f64| k.to_bits() == p.0.to_bits()) {
                v.push(p.0);
            }
            v
        });
        let rises: Vec<f64> = profiles.iter().fold(Vec::new(), |mut v, p| {
            if !v.iter().any(|t: &f64| t.to_bits() == p.1.to_bits()) {
                v.push(p.1);
            }
            v
        });
        let look = |k: f64, dt: f64| {
            let colour = ks
                .iter()
                .position(|x| x.to_bits() == k.to_bits())
                .unwrap_or(0);
            let round = rises
                .iter()
                .position(|x| x.to_bits() == dt.to_bits())
                .unwrap_or(0);
            (ks.len() <= plot::PALETTE.len() && rises.len() <= 3).then_some(plot::Look {
                colour,
                dash: [plot::Dash::Solid, plot::Dash::Dashed, plot::Dash::Dotted][round],
            })
        };
        let e: Vec<plot::Profile> = profiles
            .iter()
            .map(|(k, dt, p)| plot::Profile {
                markers: false,
                look: look(*k, *dt),
                label: label_of(*k, *dt),
                points: radii
                    .iter()
                    .zip(p)
                    .map(|(r, q)| (*r, q.youngs_modulus_pa / 1e9))
                    .collect(),
            })
            .collect();
        let nu: Vec<plot::Profile> = profiles
            .iter()
            .map(|(k, dt, p)| plot::Profile {
                markers: false,
                look: look(*k, *dt),
                label: label_of(*k, *dt),
                points: radii
                    .iter()
                    .zip(p)
                    .map(|(r, q)| (*r, q.poisson_ratio))
                    .collect(),
            })
            .collect();
        plot::profiles(e, nu, path)?;
    }
    if a.json {
        let profs: Vec<_> = profiles
            .iter()
            .map(|(k, dt, p)| {
                json!({
                    "gradient_index": if k.is_nan() { None } else { Some(*k) },
                    "temperature_rise_k": dt,
                    "r_over_radius": radii,
                    "youngs_modulus_pa": p.iter().map(|q| q.youngs_modulus_pa).collect::<Vec<_>>(),
                    "poisson_ratio": p.iter().map(|q| q.poisson_ratio).collect::<Vec<_>>(),
                    "density_kg_m3": p.iter().map(|q| q.density_kg_m3).collect::<Vec<_>>(),
                })
            })
            .collect();
        let doc = json!({"model": label, "section": section, "kappa_ga_n": section.kappa_ga_n(), "profiles": profs});
        print_json(&doc);
        return Ok(());
    }
    println!("model: {label}");
    println!("effective section (radius {} m):", section.radius_m);
    println!("  EA   = {:.6e} N", section.ea_n);
    println!("  EI   = {:.6e} N m²", section.ei_n_m2);
    println!(
        "  κGA  = {:.6e} N (κ = {:.5}, mean ν = {:.5})",
        section.kappa_ga_n(),
        section.shear_coefficient,
        section.mean_poisson_ratio
    );
    println!("  ρA   = {:.6} kg/m", section.mass_per_length_kg_m);
    println!(
        "  ρI_d = {:.6e} kg m",
        section.diametral_inertia_per_length_kg_m
    );
    println!("model material through the radius:");
    println!(
        "{:>8} {:>12} {:>10} {:>12}",
        "r/R", "E [GPa]", "ν [-]", "ρ [kg/m³]"
    );
    for s in [0.0, 0.25, 0.5, 0.75, 1.0] {
        let p = def.material.local(s);
        println!(
            "{s:>8.2} {:>12.3} {:>10.4} {:>12.1}",
            p.youngs_modulus_pa / 1e9,
            p.poisson_ratio,
            p.density_kg_m3
        );
    }
    Ok(())
}
