//! Breathing cracks as a low-rank change of the stiffness matrix.
//!
//! Every cracked element's stiffness is $\mathcal T X(\varphi) \mathcal T^T$ with a 4×4 kernel $X$
//! (flexibility method, see [`crate::crack::element`]), so turning the shaft by φ changes the
//! global stiffness by $U_e\,\Delta X_e(\varphi)\,U_e^T$ with $U_e = P_e \mathcal T$ ($n \times 4$,
//! $P_e$ the element's free DOFs) and $\Delta X_e = X_e(\varphi) - X_e(0)$: rank 4 per cracked
//! element, whatever the breathing law. The partly open compliance comes from a per-crack
//! [`OrientationTable`] (error < 1e-7 of the open value), so one evaluation costs well under a
//! microsecond instead of a crack-face quadrature.
//!
//! The turn itself costs no inverse. The rotation $T_\varphi$ from the fixed frame to a frame
//! turned by φ is $\mathrm{diag}(Q, Q)$ with a plane rotation Q, and the cantilever flexibility
//! $C_0$ and the load transfer $B(d)$ are built of 2 × 2 blocks $pI + qJ$ (J the quarter turn), which
//! commute with Q. So with crack c at $\theta_c = \theta_{0,c} + \varphi$,
//! $C_e(\varphi) = T_\varphi^T\big[C_0 + \sum_c B_c^T T_{\theta_{0,c}}^T C_c(\theta_c) T_{\theta_{0,c}} B_c\big]T_\varphi$
//! and $X(\varphi) = T_\varphi^T Y(\varphi) T_\varphi$, where Y depends on φ only through the crack
//! states; $X_{uc} = C_0^{-1}$ is unchanged by the turn. Hence
//! $\Delta X(\varphi) = T_\varphi^T\,(Y - X_{uc})\,T_\varphi + (X_{uc} - X_0)$, and $Y - X_{uc}$ is
//! zero for closed cracks and a constant made once for open ones: a 4 × 4 inverse is needed only
//! while a crack is partly open.

use nalgebra::{Matrix4, SMatrix};

use crate::crack::breathing::{BreathingLaw, CrackState, element_kernel};
use crate::crack::element::{CrackInElement, equilibrium_matrix, kernel_of};
use crate::crack::flexibility::{
    CrackCompliance, Opening, crack_compliance_tube_cached, crack_frame_rotation,
};
use crate::crack::orientation::{OrientationTable, default_resolution};
use crate::element::DOF_PER_NODE;
use crate::element::shaft::ShaftElement;
use crate::error::{Error, Result};
use crate::model::rotor::Rotor;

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
    /// $T_{\theta_0}$, the crack frame at zero rotation (None for θ₀ = 0, the identity)
    frame0: Option<Matrix4<f64>>,
    /// $X_{uc} - Y_{open}$ of this crack alone (the scalar laws' change when it is open)
    open_change: Matrix4<f64>,
}

/// An element that holds one or more cracks.
#[derive(Debug, Clone)]
pub struct CrackedElement {
    element: ShaftElement,
    /// reduced index of each of the 8 element DOFs (None if constrained)
    dofs: [Option<usize>; 8],
    t: SMatrix<f64, 8, 4>,
    cracks: Vec<Crack>,
    /// uncracked kernel $X_{uc}$ (the same in every frame)
    uncracked: Matrix4<f64>,
    /// $X_{uc} - X_0$: the kernel change while every crack is closed
    offset: Matrix4<f64>,
    /// $Y - X_{uc}$ with every crack fully open
    all_open: Matrix4<f64>,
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
                        Some(OrientationTable::for_tube_cached(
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
                        frame0: (c.definition.orientation_rad != 0.0)
                            .then(|| crack_frame_rotation(c.definition.orientation_rad)),
                        open_change: Matrix4::zeros(),
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            let el = CrackedElement {
                element,
                dofs,
                t: equilibrium_matrix(element.length_m),
                cracks,
                uncracked: kernel_of(&element, [])?,
                offset: Matrix4::zeros(),
                all_open: Matrix4::zeros(),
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
            let kernel0 = element_kernel(&el.element, law, states)?;
            elements.push(el.at_rest(kernel0)?);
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
        if self.elements.is_empty() {
            return Ok(());
        }
        let turn = crack_frame_rotation(rotation_rad);
        for (el, o) in self.elements.iter().zip(out.iter_mut()) {
            *o = el.kernel_change(self.law, rotation_rad, &turn)?;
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

impl Crack {
    /// This crack with crack-frame compliance `c` in the element, at zero rotation.
    fn in_element(&self, c: &CrackCompliance) -> CrackInElement {
        CrackInElement {
            compliance: match &self.frame0 {
                Some(t) => t.transpose() * c.matrix() * t,
                None => c.matrix(),
            },
            distance_from_node2_m: self.distance_from_node2_m,
        }
    }

    /// Partly open crack-frame compliance at θ (the open one without a table).
    fn partial_at(&self, theta: f64) -> CrackCompliance {
        self.table.as_ref().map_or(self.open, |t| t.at(theta))
    }
}

impl CrackedElement {
    /// This element with `kernel0` as its kernel at zero rotation (the state the rotor's
    /// stiffness matrix was built in), and the constant parts of its kernel change made.
    fn at_rest(mut self, kernel0: Matrix4<f64>) -> Result<Self> {
        self.offset = self.uncracked - kernel0;
        let open: Vec<CrackCompliance> = self.cracks.iter().map(|c| c.open).collect();
        self.all_open = self.turned_change(&open)?;
        for k in 0..self.cracks.len() {
            let alone = self.cracks[k].in_element(&self.cracks[k].open);
            self.cracks[k].open_change = self.uncracked - kernel_of(&self.element, [alone])?;
        }
        Ok(self)
    }

    /// $Y - X_{uc}$ for the cracks' crack-frame compliances `compliances` at zero rotation
    /// (exactly zero when every crack is closed).
    fn turned_change(&self, compliances: &[CrackCompliance]) -> Result<Matrix4<f64>> {
        if compliances.iter().all(|c| *c == CrackCompliance::default()) {
            return Ok(Matrix4::zeros());
        }
        let cracks = self.cracks.iter().zip(compliances);
        Ok(kernel_of(&self.element, cracks.map(|(k, c)| k.in_element(c)))? - self.uncracked)
    }

    /// $\Delta X(\varphi) = T_\varphi^T (Y - X_{uc}) T_\varphi + (X_{uc} - X_0)$ (module docs) with
    /// `turn` $= T_\varphi$, φ = `rotation_rad`.
    fn kernel_change(
        &self,
        law: BreathingLaw,
        rotation_rad: f64,
        turn: &Matrix4<f64>,
    ) -> Result<Matrix4<f64>> {
        let inner = match law {
            BreathingLaw::Open => self.all_open,
            BreathingLaw::Mayes | BreathingLaw::Switching => {
                let mut x = Matrix4::zeros();
                for c in &self.cracks {
                    let f = law
                        .opening_fraction(c.orientation0_rad + rotation_rad)
                        .unwrap_or(1.0);
                    if f != 0.0 {
                        x -= c.open_change * f;
                    }
                }
                x
            }
            BreathingLaw::Partial => {
                let mut states = [CrackCompliance::default(); 4];
                let many: Vec<CrackCompliance>;
                let states: &[CrackCompliance] = if self.cracks.len() <= states.len() {
                    for (s, c) in states.iter_mut().zip(&self.cracks) {
                        *s = c.partial_at(c.orientation0_rad + rotation_rad);
                    }
                    &states[..self.cracks.len()]
                } else {
                    many = self
                        .cracks
                        .iter()
                        .map(|c| c.partial_at(c.orientation0_rad + rotation_rad))
                        .collect();
                    &many
                };
                if states.iter().zip(&self.cracks).all(|(s, c)| *s == c.open) {
                    self.all_open
                } else {
                    self.turned_change(states)?
                }
            }
        };
        if inner == Matrix4::zeros() {
            return Ok(self.offset);
        }
        Ok(turn.transpose() * inner * turn + self.offset)
    }

    /// The kernel by direct evaluation at the turned orientations (what
    /// [`CrackedElement::kernel_change`] factors; kept for the test of that factoring).
    #[cfg(test)]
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::definition::CrackDefinition;
    use crate::model::file::ModelFile;

    /// The factored kernel change (one 4 × 4 turn, inverses only while partly open) is the
    /// direct one, $X(\varphi) - X_0$ from the crack states at the turned orientations, to
    /// rounding: every law, a crack whose mouth starts away from the closed position, and two
    /// cracks of different orientations in one element.
    #[test]
    fn turned_kernel_change_is_the_direct_one() {
        let base = ModelFile::default_model().build().unwrap();
        let l = base.definition.length_m;
        for law in [
            BreathingLaw::Partial,
            BreathingLaw::Mayes,
            BreathingLaw::Switching,
            BreathingLaw::Open,
        ] {
            let mut def = base.definition.clone();
            def.crack_model.breathing = law;
            for (x, depth, theta) in [(0.3 * l, 0.5, 0.0), (0.7 * l, 0.6, 1.1)] {
                def.cracks.push(CrackDefinition {
                    position_m: x,
                    depth_ratio: depth,
                    orientation_rad: theta,
                });
            }
            let rotor = Rotor::new(def).unwrap();
            let mut breathing = Breathing::new(&rotor).unwrap();
            assert_eq!(breathing.element_count(), 2);
            // the mesher gives each crack an element; an element with both cracks is made here
            let mut both = breathing.elements[0].clone();
            let mut second = breathing.elements[1].cracks[0].clone();
            second.distance_from_node2_m = 0.25 * both.element.length_m;
            both.cracks.push(second);
            let kernel0 = both.kernel(law, 0.0).unwrap();
            breathing.elements.push(both.at_rest(kernel0).unwrap());
            let mut worst: f64 = 0.0;
            let mut opened = 0;
            for k in 0..720 {
                let phi = -3.0 + 0.0131 * k as f64;
                let turn = crack_frame_rotation(phi);
                for el in &breathing.elements {
                    // X₀ = X_uc − offset
                    let direct = el.kernel(law, phi).unwrap() - (el.uncracked - el.offset);
                    let factored = el.kernel_change(law, phi, &turn).unwrap();
                    let scale = el.uncracked.norm();
                    worst = worst.max((direct - factored).norm() / scale);
                    if direct.norm() > 1e-3 * scale {
                        opened += 1;
                    }
                }
            }
            assert!(worst < 1e-13, "{law:?}: {worst:e}");
            // the sweep went through open states, not only the closed one
            assert!(opened > 200, "{law:?}: {opened}");
        }
    }
}
