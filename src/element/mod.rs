//! Finite elements of the rotor: Timoshenko shaft element, rigid disk, linear bearing.
//!
//! Degrees of freedom per node, in this order: $v$ (translation along Y), $w$ (translation along Z),
//! $\beta$ (rotation about Y), $\Gamma$ (rotation about Z). In the Euler–Bernoulli limit
//! $\Gamma = v'$ and $\beta = -w'$. Equation of motion: $M\ddot q + (C + \Omega G)\dot q + Kq = 0$
//! with $G$ skew-symmetric ($G = -G_{paper}$, docs/physics.md §3).

pub mod bearing;
pub mod disk;
pub mod shaft;

/// Number of degrees of freedom per node.
pub const DOF_PER_NODE: usize = 4;
