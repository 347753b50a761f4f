//! The assembled rotor: mesh, shaft elements, disks, bearings, end conditions and the global
//! matrices $M$, $G$, $K$, $C$ on the free degrees of freedom.
//!
//! Global index of node $i$, local DOF $a$ is $4i + a$; element $e$ joins nodes $e$ and $e+1$.
//! Constrained DOFs are removed (not penalised). Matrices are assembled straight into band
//! storage (half-bandwidth 7: an element couples two neighbouring nodes), so memory and
//! assembly time grow linearly with the mesh; dense copies are made only for the dense reference
//! solver.

use std::sync::Arc;

use crate::element::DOF_PER_NODE;
use crate::element::bearing::BearingCoefficients;
use crate::element::shaft::ElementMatrix;
use crate::element::shaft::ShaftElement;
use crate::error::{Error, Result};
use crate::linalg::banded::{Band, BandAssembler, Banded};
use crate::linalg::complex_band::QuadraticBand;
use crate::memory;
use crate::model::definition::{EndCondition, RotorDefinition};
use crate::model::geometry::ElementSections;
use crate::model::geometry::{self, Segment, Tube};
use crate::model::mesh;
use crate::model::placed_crack::{
    ComplianceSource, PlacedCrack, cracked_element_stiffness, place_cracks, validate_cracks,
};
use crate::section::SectionProperties;

/// Global matrices at one speed, on the free DOFs, in band storage (all four in one band).
#[derive(Debug, Clone)]
pub struct SystemMatrices {
    /// Mass $M$ (symmetric positive definite; shared with the rotor, speed-independent).
    pub mass: Arc<Banded>,
    /// Stiffness $K$ (symmetric unless the bearings are cross-coupled asymmetrically).
    pub stiffness: Banded,
    /// Damping $C$.
    pub damping: Banded,
    /// Gyroscopic $G$ (skew-symmetric); the term in the equation of motion is $\Omega G \dot q$.
    pub gyroscopic: Arc<Banded>,
    /// Spin speed these matrices belong to [rad/s].
    pub speed_rad_s: f64,
    /// Band containing every nonzero of all four matrices.
    pub band: Band,
}

/// An assembled rotor-bearing model.
#[derive(Debug, Clone)]
pub struct Rotor {
    /// The definition the rotor was built from.
    pub definition: RotorDefinition,
    /// Node positions \[m\].
    pub nodes_m: Vec<f64>,
    /// Section of the first element's body (for the uniform shorthand, the shaft's only one).
    pub section: SectionProperties,
    /// The shaft's segments (the uniform shorthand as one).
    pub shaft: Vec<Segment>,
    /// Sections of every element, left to right.
    pub element_sections: Vec<ElementSections>,
    /// Node index of each disk (same order as the definition).
    pub disk_nodes: Vec<usize>,
    /// Node index of each bearing (same order as the definition).
    pub bearing_nodes: Vec<usize>,
    /// Global DOF index of each free (unconstrained) DOF.
    pub free_dofs: Vec<usize>,
    /// Cracks with their element and local position.
    pub cracks: Vec<PlacedCrack>,
    /// Remarks about the model (e.g. cracks closer than the non-interaction distance).
    pub warnings: Vec<String>,
    reduced_index: Vec<Option<usize>>,
    band: Band,
    mass: Arc<Banded>,
    gyroscopic: Arc<Banded>,
    /// shaft elements with their cracks, without the bearings
    shaft_stiffness: Banded,
}

impl Rotor {
    /// Validate the definition, mesh the shaft and assemble the speed-independent matrices.
    pub fn new(definition: RotorDefinition) -> Result<Self> {
        Self::with_compliance(definition, None)
    }

    /// As [`Rotor::new`], taking each crack's compliance from `source` (depth ratio, opening →
    /// crack-frame compliance) when given, e.g. an interpolation table in a fit; otherwise from
    /// the memoised direct quadrature. Later [`Rotor::system_at_rotation`] calls use the
    /// quadrature.
    pub fn with_compliance(
        definition: RotorDefinition,
        source: Option<ComplianceSource>,
    ) -> Result<Self> {
        let d = &definition;
        use crate::physical_ranges as ranges;
        if d.is_uniform() {
            ranges::within("shaft.diameter_m", d.diameter_m, ranges::LENGTH_M, "m")?;
            ranges::within("shaft.length_m", d.length_m, ranges::LENGTH_M, "m")?;
        }
        let shaft = d.shaft_segments();
        for (i, seg) in shaft.iter().enumerate() {
            if !d.is_uniform() {
                seg.validate(i)?;
            }
        }
        let starts = geometry::segment_starts(&shaft);
        let total = starts[shaft.len()];
        if !d.is_uniform() && (total - d.length_m).abs() > 1e-9 * total {
            return Err(Error::invalid(
                "shaft.length_m",
                d.length_m,
                format!("must equal the segments' total length, {total} m"),
            ));
        }
        // one section per cylindrical segment, computed once and shared by the segments with
        // the same tubes (a cone is evaluated per element)
        type Sections = (SectionProperties, Vec<SectionProperties>);
        let mut cylinders: Vec<Option<Sections>> = Vec::with_capacity(shaft.len());
        for (i, seg) in shaft.iter().enumerate() {
            let tubes = std::iter::once(&seg.body).chain(&seg.layers);
            if tubes.clone().any(Tube::is_conical) {
                cylinders.push(None);
                continue;
            }
            let same = (0..i).find(|&j| {
                cylinders[j].is_some() && shaft[j].body == seg.body && shaft[j].layers == seg.layers
            });
            let sections = match same {
                Some(j) => cylinders[j].clone(),
                None => {
                    let body = seg.body.section_at(0.0, d.shear)?;
                    let layers = seg
                        .layers
                        .iter()
                        .map(|l| l.section_at(0.0, d.shear))
                        .collect::<Result<Vec<_>>>()?;
                    Some((body, layers))
                }
            };
            cylinders.push(sections);
        }
        for (i, (x, disk)) in d.disks.iter().enumerate() {
            check_station(&format!("disk[{i}].position"), *x, d.length_m)?;
            ranges::at_most(
                format!("disk[{i}].mass_kg"),
                disk.mass_kg,
                ranges::MAX_MASS_KG,
                "kg",
            )?;
            for (name, v) in [
                ("polar_inertia_kg_m2", disk.polar_inertia_kg_m2),
                ("diametral_inertia_kg_m2", disk.diametral_inertia_kg_m2),
            ] {
                ranges::at_most(
                    format!("disk[{i}].{name}"),
                    v,
                    ranges::MAX_INERTIA_KG_M2,
                    "kg m²",
                )?;
            }
        }
        for (i, (x, b)) in d.bearings.iter().enumerate() {
            check_station(&format!("bearing[{i}].position"), *x, d.length_m)?;
            for (t, c) in b.coefficients.iter().enumerate() {
                let at = if b.coefficients.len() > 1 {
                    format!("bearing[{i}] at table row {t}")
                } else {
                    format!("bearing[{i}]")
                };
                for &v in c.stiffness_n_m.iter() {
                    ranges::magnitude_at_most(
                        format!("{at} stiffness"),
                        v,
                        ranges::MAX_BEARING_STIFFNESS_N_M,
                        "N/m",
                    )?;
                }
                for &v in c.damping_ns_m.iter() {
                    ranges::magnitude_at_most(
                        format!("{at} damping"),
                        v,
                        ranges::MAX_BEARING_DAMPING_N_S_M,
                        "N s/m",
                    )?;
                }
            }
            for &v in b.mass_kg.iter().chain(b.mass_table_kg.iter().flatten()) {
                ranges::magnitude_at_most(
                    format!("bearing[{i}] added mass"),
                    v,
                    ranges::MAX_BEARING_MASS_KG,
                    "kg",
                )?;
            }
        }
        let stations: Vec<f64> = d
            .disks
            .iter()
            .map(|p| p.0)
            .chain(d.bearings.iter().map(|p| p.0))
            .collect();
        let mut warnings = validate_cracks(d, &shaft, &starts)?;
        for (i, seg) in shaft.iter().enumerate() {
            for tube in std::iter::once(&seg.body).chain(&seg.layers) {
                if let crate::section::ShaftMaterial::Homogeneous(p) = &tube.material {
                    let field = if d.is_uniform() {
                        "material".to_string()
                    } else {
                        format!("shaft.segment[{i}].material")
                    };
                    for w in p.typical_warnings(&field) {
                        if !warnings.contains(&w) {
                            warnings.push(w);
                        }
                    }
                }
            }
        }
        // a beam model needs a shaft longer than it is thick (1.25 mm of a 0.1 m shaft is a
        // disk, whose "modes" come out above 1 MHz)
        let total_length: f64 = shaft.iter().map(|s| s.length_m).sum();
        let thickest = shaft
            .iter()
            .flat_map(|s| s.body.outer_diameter_m)
            .fold(0.0, f64::max);
        if total_length < crate::physical_ranges::MIN_SLENDERNESS * thickest {
            warnings.push(format!(
                "the shaft is {} m long and up to {} m thick: shorter than {} diameters, it \
                 is no beam, and the beam model's frequencies do not describe it",
                crate::units::readable(total_length),
                crate::units::readable(thickest),
                crate::physical_ranges::MIN_SLENDERNESS
            ));
        }
        let requested = shaft
            .iter()
            .fold(0usize, |n, s| n.saturating_add(s.elements));
        let max = crate::physical_ranges::MAX_ELEMENTS;
        if requested > max {
            return Err(Error::invalid(
                if d.segments.is_empty() {
                    "shaft.elements"
                } else {
                    "shaft.segment elements (in all)"
                },
                requested,
                format!(
                    "at most {max} elements (a Timoshenko mesh finer than any rotor needs: 25 \
                     converge the paper rotor's first mode to 1e-4)"
                ),
            ));
        }
        check_memory(
            requested,
            requested
                .saturating_add(1 + shaft.len() + stations.len())
                .saturating_add(2usize.saturating_mul(d.cracks.len())),
        )?;
        let crack_positions: Vec<f64> = d.cracks.iter().map(|c| c.position_m).collect();
        let pieces: Vec<(f64, usize)> = shaft.iter().map(|s| (s.length_m, s.elements)).collect();
        let (nodes_m, crack_sites) = mesh::segmented_nodes(&pieces, &stations, &crack_positions)?;
        let element_sections = (0..nodes_m.len() - 1)
            .map(|e| {
                let (i, t) = geometry::locate(&starts, 0.5 * (nodes_m[e] + nodes_m[e + 1]));
                let (body, layers) = match &cylinders[i] {
                    Some((b, l)) => (*b, l.clone()),
                    None => (
                        shaft[i].body.section_at(t, d.shear)?,
                        shaft[i]
                            .layers
                            .iter()
                            .map(|l| l.section_at(t, d.shear))
                            .collect::<Result<Vec<_>>>()?,
                    ),
                };
                Ok(ElementSections {
                    segment: i,
                    body,
                    layers,
                })
            })
            .collect::<Result<Vec<_>>>()?;
        let section = element_sections[0].body;
        let n_nodes = nodes_m.len();
        let n_all = n_nodes * DOF_PER_NODE;

        let disk_nodes: Vec<usize> = d
            .disks
            .iter()
            .map(|(x, _)| mesh::nearest_node(&nodes_m, *x))
            .collect();
        let bearing_nodes: Vec<usize> = d
            .bearings
            .iter()
            .map(|(x, _)| mesh::nearest_node(&nodes_m, *x))
            .collect();

        // constraints
        let mut fixed = vec![false; n_all];
        for (end, node) in [(d.ends[0], 0), (d.ends[1], n_nodes - 1)] {
            let dofs: &[usize] = match end {
                EndCondition::Free => &[],
                EndCondition::SimplySupported => &[0, 1],
                EndCondition::Clamped => &[0, 1, 2, 3],
            };
            for &a in dofs {
                fixed[node * DOF_PER_NODE + a] = true;
            }
        }
        let free_dofs: Vec<usize> = (0..n_all).filter(|&i| !fixed[i]).collect();
        if free_dofs.is_empty() {
            return Err(Error::invalid(
                "shaft.elements",
                d.elements,
                "the end conditions fix every DOF of this mesh (one element clamped at both \
                 ends): nothing can move; use more elements",
            ));
        }
        let mut reduced_index = vec![None; n_all];
        for (r, &g) in free_dofs.iter().enumerate() {
            reduced_index[g] = Some(r);
        }
        let n = free_dofs.len();
        let cracks = place_cracks(d, &shaft, &starts, &crack_sites, &element_sections, source)?;
        let element = |e: usize| -> Result<[ElementMatrix; 3]> {
            element_matrices(d, &shaft, &nodes_m, &element_sections, &cracks, e, source)
        };
        // The band: an element couples the free DOFs of its two nodes (disks lie inside one
        // node, bearings couple v and w of one node: offset 1), so the half-bandwidth is the
        // widest spread of reduced indices over an element's eight DOFs (7 inside the mesh).
        let spread = (0..n_nodes - 1)
            .map(|e| {
                let free = (0..8).filter_map(|a| reduced_index[e * DOF_PER_NODE + a]);
                let (lo, hi) = free.fold((usize::MAX, 0), |(lo, hi), r| (lo.min(r), hi.max(r)));
                hi.saturating_sub(lo)
            })
            .fold(1, usize::max);
        let band = Band {
            lower: spread,
            upper: spread,
        };
        let mut mass = BandAssembler::new(n, band);
        let mut gyroscopic = BandAssembler::new(n, band);
        let mut shaft_stiffness = BandAssembler::new(n, band);
        for e in 0..n_nodes - 1 {
            let [ke, me, ge] = element(e)?;
            let mut result = Ok(());
            for_free_pairs(&reduced_index, e * DOF_PER_NODE, 8, |a, b, ra, rb| {
                for (target, m) in [
                    (&mut shaft_stiffness, &ke),
                    (&mut mass, &me),
                    (&mut gyroscopic, &ge),
                ] {
                    if m[(a, b)] != 0.0 && result.is_ok() {
                        result = target.add(ra, rb, m[(a, b)]);
                    }
                }
            });
            result?;
        }
        // bearings' and seals' constant added mass, on the node's v and w (a mass that depends
        // on speed is added per speed by `Rotor::mass_at`)
        for ((_, b), &node) in d
            .bearings
            .iter()
            .zip(&bearing_nodes)
            .filter(|((_, b), _)| !b.has_speed_dependent_mass())
        {
            for r in 0..2 {
                for c in 0..2 {
                    let m = b.mass_kg[(r, c)];
                    if let (Some(ra), Some(rb), true) = (
                        reduced_index[node * DOF_PER_NODE + r],
                        reduced_index[node * DOF_PER_NODE + c],
                        m != 0.0,
                    ) {
                        mass.add(ra, rb, m)?;
                    }
                }
            }
        }
        for ((_, disk), &node) in d.disks.iter().zip(&disk_nodes) {
            let (md, gd) = (disk.mass(), disk.gyroscopic());
            let mut result = Ok(());
            for_free_pairs(&reduced_index, node * DOF_PER_NODE, 4, |a, b, ra, rb| {
                for (target, m) in [(&mut mass, &md), (&mut gyroscopic, &gd)] {
                    if m[(a, b)] != 0.0 && result.is_ok() {
                        result = target.add(ra, rb, m[(a, b)]);
                    }
                }
            });
            result?;
        }
        Ok(Self {
            band,
            nodes_m,
            section,
            shaft,
            element_sections,
            disk_nodes,
            bearing_nodes,
            free_dofs,
            reduced_index,
            mass: Arc::new(mass.finish()),
            gyroscopic: Arc::new(gyroscopic.finish()),
            shaft_stiffness: shaft_stiffness.finish(),
            cracks,
            warnings,
            definition,
        })
    }

    /// Number of free DOFs (size of the reduced matrices).
    pub fn dof_count(&self) -> usize {
        self.free_dofs.len()
    }

    /// Number of mesh nodes.
    pub fn node_count(&self) -> usize {
        self.nodes_m.len()
    }

    /// Number of shaft elements.
    pub fn element_count(&self) -> usize {
        self.nodes_m.len() - 1
    }

    /// Stiffness matrix of shaft element `e` as assembled (its cracks and layers in), on
    /// $[v_1, w_1, \beta_1, \Gamma_1, v_2, w_2, \beta_2, \Gamma_2]$; the reduced index of each
    /// of those DOFs is [`Rotor::element_dofs`].
    pub fn element_stiffness(&self, e: usize) -> Result<ElementMatrix> {
        if e >= self.element_count() {
            return Err(Error::invalid(
                "element",
                e,
                format!("the mesh has {} elements", self.element_count()),
            ));
        }
        let [ke, _, _] = element_matrices(
            &self.definition,
            &self.shaft,
            &self.nodes_m,
            &self.element_sections,
            &self.cracks,
            e,
            None,
        )?;
        Ok(ke)
    }

    /// Reduced indices of the eight DOFs of element `e` (None: constrained).
    pub fn element_dofs(&self, e: usize) -> [Option<usize>; 8] {
        std::array::from_fn(|a| {
            self.reduced_index
                .get(e * DOF_PER_NODE + a)
                .copied()
                .flatten()
        })
    }

    /// Reduced index of global DOF `4·node + local`, if it is free.
    pub fn reduced(&self, node: usize, local: usize) -> Option<usize> {
        self.reduced_index
            .get(node * DOF_PER_NODE + local)
            .copied()
            .flatten()
    }

    /// Mass matrix in band storage (speed-independent).
    pub fn mass_band(&self) -> &Banded {
        &self.mass
    }

    /// Gyroscopic matrix in band storage (speed-independent; multiply by Ω).
    pub fn gyroscopic_band(&self) -> &Banded {
        &self.gyroscopic
    }

    /// Stiffness $K$ (shaft with cracks at their orientation, plus bearings) and bearing damping
    /// $C$ at `speed_rad_s`, in band storage.
    pub fn stiffness_damping_band(&self, speed_rad_s: f64) -> Result<(Banded, Banded)> {
        crate::physical_ranges::speed("speed", speed_rad_s)?;
        let mut stiffness = self.shaft_stiffness.clone();
        let mut damping = Banded::zeros(self.dof_count(), self.band);
        for (ra, rb, k, c) in self.bearing_entries(speed_rad_s)? {
            stiffness.add(ra, rb, k)?;
            damping.add(ra, rb, c)?;
        }
        Ok((stiffness, damping))
    }

    /// The bearings' contributions at `speed_rad_s`: (row, column, stiffness [N/m], damping
    /// [N s/m]) on the free DOFs (v, w of each bearing node that is not constrained).
    fn bearing_entries(&self, speed_rad_s: f64) -> Result<Vec<(usize, usize, f64, f64)>> {
        let mut out = Vec::with_capacity(4 * self.bearing_nodes.len());
        for ((_, bearing), &node) in self.definition.bearings.iter().zip(&self.bearing_nodes) {
            let BearingCoefficients {
                stiffness_n_m: kb,
                damping_ns_m: cb,
            } = bearing.at(speed_rad_s)?;
            for a in 0..2 {
                for b in 0..2 {
                    if let (Some(ra), Some(rb)) = (self.reduced(node, a), self.reduced(node, b)) {
                        out.push((ra, rb, kb[(a, b)], cb[(a, b)]));
                    }
                }
            }
        }
        Ok(out)
    }

    /// True when a bearing's or seal's added mass depends on speed: the mass matrix is then
    /// [`Rotor::mass_at`] a speed, not [`Rotor::mass_band`].
    pub fn has_speed_dependent_mass(&self) -> bool {
        self.definition
            .bearings
            .iter()
            .any(|(_, b)| b.has_speed_dependent_mass())
    }

    /// The mass matrix at `speed_rad_s`: [`Rotor::mass_band`] plus the speed-dependent added
    /// masses of bearings and seals (shared, not copied, when there are none).
    pub fn mass_at(&self, speed_rad_s: f64) -> Result<Arc<Banded>> {
        if !self.has_speed_dependent_mass() {
            return Ok(self.mass.clone());
        }
        let mut mass = (*self.mass).clone();
        for ((_, b), &node) in self.definition.bearings.iter().zip(&self.bearing_nodes) {
            if !b.has_speed_dependent_mass() {
                continue;
            }
            let m = b.mass_at(speed_rad_s);
            for r in 0..2 {
                for c in 0..2 {
                    if let (Some(ra), Some(rb)) = (self.reduced(node, r), self.reduced(node, c)) {
                        mass.add(ra, rb, m[(r, c)])?;
                    }
                }
            }
        }
        Ok(Arc::new(mass))
    }

    /// All matrices at spin speed `speed_rad_s` (bearing coefficients evaluated there).
    pub fn system(&self, speed_rad_s: f64) -> Result<SystemMatrices> {
        let (stiffness, damping) = self.stiffness_damping_band(speed_rad_s)?;
        Ok(SystemMatrices {
            mass: self.mass_at(speed_rad_s)?,
            stiffness,
            damping,
            gyroscopic: self.gyroscopic.clone(),
            speed_rad_s,
            band: self.band,
        })
    }

    /// $T(\lambda) = \lambda^2 M + \lambda (C + \Omega G) + K$ at `speed_rad_s` in band storage
    /// (the matrices of [`Rotor::system`] combined).
    pub fn quadratic_band(&self, speed_rad_s: f64) -> Result<QuadraticBand> {
        crate::physical_ranges::speed("speed", speed_rad_s)?;
        let (stiffness, bearing_damping) = self.stiffness_damping_band(speed_rad_s)?;
        let damping = Banded::combination(&[
            (1.0, &bearing_damping),
            (speed_rad_s, self.gyroscopic_band()),
        ])?;
        QuadraticBand::new((*self.mass_at(speed_rad_s)?).clone(), damping, stiffness)
    }

    /// System matrices with the shaft turned by `rotation_rad` from its reference position:
    /// every crack's orientation becomes θ₀ + φ (paper Eq. 7 with φ = Ωt), and its element
    /// stiffness follows the chosen breathing law. Mass, gyroscopic, damping and bearing matrices
    /// are those of [`Rotor::system`] (fixed-frame model, isotropic shaft section).
    pub fn system_at_rotation(
        &self,
        speed_rad_s: f64,
        rotation_rad: f64,
    ) -> Result<SystemMatrices> {
        if !rotation_rad.is_finite() {
            return Err(Error::invalid("rotation", rotation_rad, "must be finite"));
        }
        let mut sys = self.system(speed_rad_s)?;
        if rotation_rad == 0.0 {
            return Ok(sys);
        }
        let mut elements: Vec<usize> = self.cracks.iter().map(|c| c.element).collect();
        elements.sort_unstable();
        elements.dedup();
        for e in elements {
            let el = ShaftElement {
                length_m: self.nodes_m[e + 1] - self.nodes_m[e],
                section: self.element_sections[e].body,
            };
            let here: Vec<&PlacedCrack> = self.cracks.iter().filter(|c| c.element == e).collect();
            let k_ref = cracked_element_stiffness(&el, &here, &self.definition, &self.shaft, None)?;
            let turned: Vec<PlacedCrack> = here
                .iter()
                .map(|c| {
                    let mut c = **c;
                    c.definition.orientation_rad += rotation_rad;
                    c
                })
                .collect();
            let k_now = cracked_element_stiffness(
                &el,
                &turned.iter().collect::<Vec<_>>(),
                &self.definition,
                &self.shaft,
                None,
            )?;
            let mut result = Ok(());
            for_free_pairs(&self.reduced_index, e * DOF_PER_NODE, 8, |a, b, ra, rb| {
                let delta = k_now[(a, b)] - k_ref[(a, b)];
                if delta != 0.0 && result.is_ok() {
                    result = sys.stiffness.add(ra, rb, delta);
                }
            });
            result?;
        }
        Ok(sys)
    }

    /// Expand a reduced vector to all DOFs (constrained DOFs are zero).
    pub fn expand<T: Copy + Default>(&self, reduced: &[T]) -> Vec<T> {
        let mut full = vec![T::default(); self.node_count() * DOF_PER_NODE];
        for (r, &g) in self.free_dofs.iter().enumerate() {
            full[g] = reduced[r];
        }
        full
    }

    /// The free-DOF part of a full vector (inverse of [`Rotor::expand`]).
    pub fn restrict<T: Copy>(&self, full: &[T]) -> Vec<T> {
        self.free_dofs.iter().map(|&g| full[g]).collect()
    }

    /// Remarks about analysing at `speeds_rad_s`: bearing or seal coefficient tables that
    /// are extrapolated at some of them (one line per bearing).
    pub fn speed_warnings(&self, speeds_rad_s: &[f64]) -> Vec<String> {
        let rpm = crate::units::rpm_of_rad_s;
        self.definition
            .bearings
            .iter()
            .enumerate()
            .filter_map(|(i, (_, b))| {
                let outside: Vec<f64> = speeds_rad_s
                    .iter()
                    .copied()
                    .filter(|&w| b.outside_table(w))
                    .collect();
                let (first, last) = (outside.first()?, outside.last()?);
                let at = if outside.len() == 1 {
                    format!("{:.1} rpm is", rpm(*first))
                } else {
                    format!(
                        "{} of the speeds ({:.1}..{:.1} rpm) are",
                        outside.len(),
                        rpm(*first),
                        rpm(*last)
                    )
                };
                Some(format!(
                    "bearing[{i}]: {at} outside its coefficient table ({:.1}..{:.1} rpm): the \
                     coefficients there are extrapolated from the end of the table",
                    rpm(b.speeds_rad_s[0]),
                    rpm(b.speeds_rad_s[b.speeds_rad_s.len() - 1])
                ))
            })
            .collect()
    }

    /// Every bearing's coefficients at `speed_rad_s` (definition order), interpolated in its
    /// speed table.
    pub fn bearing_coefficients_at(&self, speed_rad_s: f64) -> Result<Vec<BearingCoefficients>> {
        self.definition
            .bearings
            .iter()
            .map(|(_, b)| b.at(speed_rad_s))
            .collect()
    }

    /// True when nothing holds the shaft laterally (no bearing and no supported end).
    pub fn is_unsupported(&self) -> bool {
        self.definition.bearings.is_empty()
            && self
                .definition
                .ends
                .iter()
                .all(|e| *e == EndCondition::Free)
    }
}

/// Working memory per free DOF of a model and one analysis on it \[bytes\]: the three band
/// matrices of the rotor and the two of a speed (row and diagonal copies, 240 B each at
/// half-bandwidth 7), a band factorisation and a Krylov basis of a few dozen vectors, mode shapes.
pub const BYTES_PER_DOF: f64 = 4096.0;

/// Refuse, before anything is allocated, a mesh whose matrices and analysis would not fit in
/// memory (the need grows linearly with the number of nodes).
fn check_memory(elements: usize, max_nodes: usize) -> Result<()> {
    let dofs = (max_nodes as f64) * DOF_PER_NODE as f64;
    let needed = BYTES_PER_DOF * dofs;
    memory::check("shaft.elements", elements, "the model", needed).map_err(|e| {
        // the largest mesh that fits, for the message
        let fits = (memory::BUDGET_FRACTION * memory::available_bytes()
            / (BYTES_PER_DOF * DOF_PER_NODE as f64)) as usize;
        let extra_nodes = max_nodes.saturating_sub(elements);
        match e {
            Error::InvalidParameter {
                field,
                value,
                reason,
            } => Error::InvalidParameter {
                field,
                value,
                reason: format!(
                    "{reason}; use at most about {} elements",
                    fits.saturating_sub(extra_nodes)
                ),
            },
            other => other,
        }
    })
}

/// Stiffness (with its cracks), mass and gyroscopic matrices of shaft element `e`, its layers
/// added (they share the element's nodes, as ROSS's do).
fn element_matrices(
    d: &RotorDefinition,
    shaft: &[Segment],
    nodes_m: &[f64],
    element_sections: &[ElementSections],
    cracks: &[PlacedCrack],
    e: usize,
    source: Option<ComplianceSource>,
) -> Result<[ElementMatrix; 3]> {
    let length_m = nodes_m[e + 1] - nodes_m[e];
    let el = ShaftElement {
        length_m,
        section: element_sections[e].body,
    };
    let here: Vec<&PlacedCrack> = cracks.iter().filter(|c| c.element == e).collect();
    let mut ke = if here.is_empty() {
        el.stiffness()
    } else {
        cracked_element_stiffness(&el, &here, d, shaft, source)?
    };
    let (mut me, mut ge) = (el.mass(), el.gyroscopic());
    for layer in &element_sections[e].layers {
        let l = ShaftElement {
            length_m,
            section: *layer,
        };
        ke += l.stiffness();
        me += l.mass();
        ge += l.gyroscopic();
    }
    Ok([ke, me, ge])
}

/// Call `f(a, b, ra, rb)` for every pair of local DOFs `a`, `b` < `count` of the block starting
/// at global DOF `base` whose global DOFs are both free (`ra`, `rb` their reduced indices).
fn for_free_pairs(
    reduced_index: &[Option<usize>],
    base: usize,
    count: usize,
    mut f: impl FnMut(usize, usize, usize, usize),
) {
    for a in 0..count {
        let Some(ra) = reduced_index[base + a] else {
            continue;
        };
        for b in 0..count {
            if let Some(rb) = reduced_index[base + b] {
                f(a, b, ra, rb);
            }
        }
    }
}

fn check_station(field: &str, x_m: f64, length_m: f64) -> Result<()> {
    if !(x_m.is_finite() && x_m >= 0.0 && x_m <= length_m) {
        return Err(Error::invalid(
            field,
            x_m / length_m,
            "position must be a fraction of the length in [0, 1]",
        ));
    }
    Ok(())
}
