//! Breathing cracks as a low-rank change of the stiffness matrix.
//!
//! Every cracked element's stiffness is $\mathcal T X(\varphi) \mathcal T^T$ with a 4×4 kernel $X$
//! (flexibility method, see [`crate::crack::element`]), so turning the shaft by φ changes the
//! global stiffness by $U_e\,\Delta X_e(\varphi)\,U_e^T$ with $U_e = P_e \mathcal T$ ($n \times 4$,
//! $P_e$ the element's free DOFs) and $\Delta X_e = X_e(\varphi) - X_e(0)$: rank 4 per cracked
//! element, whatever the breathing law. The partly open compliance comes from a per-crack
//! [`OrientationTable`] (error < 1e-7 of the open value), so one evaluation costs well under a
//! microsecond instead of a crack-face quadrature.

use nalgebra::{Matrix4, SMatrix};

use crate::crack::breathing::{BreathingLaw, CrackState, element_kernel};
use crate::crack::element::equilibrium_matrix;
use crate::crack::flexibility::{CrackCompliance, Opening, crack_compliance_tube_cached};
use crate::crack::orientation::{OrientationTable, default_resolution};
use crate::element::DOF_PER_NODE;
use crate::element::shaft::ShaftElement;
use crate::error::{Error, Result};
use crate::rotor::Rotor;

/// One crack inside a cracked element.
#[derive(Debug, Clone)]
struct Crack {
    /// index in [`Rotor::cracks`]
    index: usize,
    orientation0_rad: f64,
    distance_from_node2_m: f64,
    open: CrackCompliance,
    /// partly open compliance against θ (partial law only)
    table: Option<OrientationTable>,
}

/// An element that holds one or more cracks.
#[derive(Debug, Clone)]
pub struct CrackedElement {
    element: ShaftElement,
    /// reduced index of each of the 8 element DOFs (None if constrained)
    dofs: [Option<usize>; 8],
    t: SMatrix<f64, 8, 4>,
    cracks: Vec<Crack>,
    /// kernel at zero rotation (the state the rotor's stiffness matrix was built in)
    kernel0: Matrix4<f64>,
}

/// All cracked elements of a rotor, with their breathing law.
#[derive(Debug, Clone)]
pub struct Breathing {
    law: BreathingLaw,
    elements: Vec<CrackedElement>,
    crack_count: usize,
}

impl Breathing {
    /// Tabulate every crack of `rotor` (a few tens of direct compliance evaluations per crack
    /// for the partial law, none for the others).
    pub fn new(rotor: &Rotor) -> Result<Self> {
        let def = &rotor.definition;
        let law = def.crack_model.breathing;
        let mut element_ids: Vec<usize> = rotor.cracks.iter().map(|c| c.element).collect();
        element_ids.sort_unstable();
        element_ids.dedup();
        let mut elements = Vec::with_capacity(element_ids.len());
        for e in element_ids {
            let element = ShaftElement {
                length_m: rotor.nodes_m[e + 1] - rotor.nodes_m[e],
                section: rotor.element_sections[e].body,
            };
            let mut dofs = [None; 8];
            for (a, d) in dofs.iter_mut().enumerate() {
                *d = rotor.reduced(e + a / DOF_PER_NODE, a % DOF_PER_NODE);
            }
            let cracks = rotor
                .cracks
                .iter()
                .enumerate()
                .filter(|(_, c)| c.element == e)
                .map(|(index, c)| {
                    let depth = c.definition.depth_ratio;
                    let table = if law == BreathingLaw::Partial {
                        Some(OrientationTable::for_tube(
                            &rotor.shaft[c.segment].body.material,
                            c.radius_m,
                            c.bore_ratio,
                            depth,
                            &def.crack_model.flexibility,
                            default_resolution(depth),
                        )?)
                    } else {
                        None
                    };
                    Ok(Crack {
                        index,
                        orientation0_rad: c.definition.orientation_rad,
                        distance_from_node2_m: c.distance_from_node2_m,
                        open: c.open_compliance,
                        table,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let mut el = CrackedElement {
                element,
                dofs,
                t: equilibrium_matrix(element.length_m),
                cracks,
                kernel0: Matrix4::zeros(),
            };
            // the kernel the rotor's stiffness matrix holds: direct quadrature at θ₀, so that
            // K(φ) = K_rotor + U (X_table(φ) − X₀) Uᵀ carries no table error of its own at φ = 0
            let states = el
                .cracks
                .iter()
                .map(|c| {
                    Ok(CrackState {
                        orientation_rad: c.orientation0_rad,
                        distance_from_node2_m: c.distance_from_node2_m,
                        open: c.open,
                        partial: if law == BreathingLaw::Partial {
                            let placed = &rotor.cracks[c.index];
                            crack_compliance_tube_cached(
                                &rotor.shaft[placed.segment].body.material,
                                placed.radius_m,
                                placed.bore_ratio,
                                placed.definition.depth_ratio,
                                Opening::Partial {
                                    orientation_rad: c.orientation0_rad,
                                },
                                &def.crack_model.flexibility,
                            )?
                        } else {
                            c.open
                        },
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            el.kernel0 = element_kernel(&el.element, law, states)?;
            elements.push(el);
        }
        Ok(Self {
            law,
            elements,
            crack_count: rotor.cracks.len(),
        })
    }

    /// The same cracks with every element DOF's index mapped by `map` (a free-DOF index to the
    /// index in another set of coordinates, e.g. a reduced model's, which must keep every DOF
    /// of the cracked elements).
    pub fn remapped(&self, map: impl Fn(usize) -> Option<usize>) -> Result<Self> {
        let mut out = self.clone();
        for el in &mut out.elements {
            for d in el.dofs.iter_mut() {
                if let Some(i) = *d {
                    *d = Some(map(i).ok_or_else(|| {
                        Error::numerical(
                            "breathing cracks",
                            format!("free DOF {i} of a cracked element has no coordinate"),
                        )
                    })?);
                }
            }
        }
        Ok(out)
    }

    /// Number of cracked elements (each adds rank 4 to the stiffness update).
    pub fn element_count(&self) -> usize {
        self.elements.len()
    }

    /// True when there is nothing to breathe.
    pub fn is_empty(&self) -> bool {
        self.elements.is_empty()
    }

    /// The $n \times 4m$ matrix $U = [P_1\mathcal T_1, \dots]$ as columns (dense, length `n` each).
    pub fn basis(&self, n: usize) -> Vec<Vec<f64>> {
        let mut cols = Vec::with_capacity(4 * self.elements.len());
        for el in &self.elements {
            for j in 0..4 {
                let mut col = vec![0.0; n];
                for (a, d) in el.dofs.iter().enumerate() {
                    if let Some(r) = d {
                        col[*r] += el.t[(a, j)];
                    }
                }
                cols.push(col);
            }
        }
        cols
    }

    /// $U^T x$ (length 4m).
    pub fn project(&self, x: &[f64], out: &mut [f64]) {
        for (k, el) in self.elements.iter().enumerate() {
            for j in 0..4 {
                let mut s = 0.0;
                for (a, d) in el.dofs.iter().enumerate() {
                    if let Some(r) = d {
                        s += el.t[(a, j)] * x[*r];
                    }
                }
                out[4 * k + j] = s;
            }
        }
    }

    /// $y \mathrel{+}= U c$ for a vector `c` of length 4m.
    pub fn lift_add(&self, c: &[f64], y: &mut [f64]) {
        for (k, el) in self.elements.iter().enumerate() {
            for (a, d) in el.dofs.iter().enumerate() {
                if let Some(r) = d {
                    let mut s = 0.0;
                    for j in 0..4 {
                        s += el.t[(a, j)] * c[4 * k + j];
                    }
                    y[*r] += s;
                }
            }
        }
    }

    /// Kernel changes $\Delta X_e(\varphi)$ of every cracked element with the shaft turned by
    /// `rotation_rad`, written into `out` (one 4×4 per element).
    pub fn kernel_changes(&self, rotation_rad: f64, out: &mut [Matrix4<f64>]) -> Result<()> {
        for (el, o) in self.elements.iter().zip(out.iter_mut()) {
            *o = el.kernel(self.law, rotation_rad)? - el.kernel0;
        }
        Ok(())
    }

    /// Opening of every crack in [0, 1] (in the rotor's crack order) at `rotation_rad`: the
    /// scalar law's $f(\theta)$, or the partly open mode-I compliance relative to the open one.
    pub fn openings(&self, rotation_rad: f64) -> Vec<f64> {
        let mut out = vec![0.0; self.crack_count];
        for el in &self.elements {
            for c in &el.cracks {
                let theta = c.orientation0_rad + rotation_rad;
                out[c.index] = match (&c.table, self.law.opening_fraction(theta)) {
                    (_, Some(f)) => f,
                    (Some(t), None) => t.opening(theta),
                    (None, None) => 1.0,
                };
            }
        }
        out
    }
}

impl CrackedElement {
    fn kernel(&self, law: BreathingLaw, rotation_rad: f64) -> Result<Matrix4<f64>> {
        let states = self.cracks.iter().map(|c| {
            let theta = c.orientation0_rad + rotation_rad;
            CrackState {
                orientation_rad: theta,
                distance_from_node2_m: c.distance_from_node2_m,
                open: c.open,
                partial: c.table.as_ref().map_or(c.open, |t| t.at(theta)),
            }
        });
        element_kernel(&self.element, law, states)
    }
}
