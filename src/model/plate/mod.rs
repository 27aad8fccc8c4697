//! The axisymmetric diaphragm + PZT plate (paper Eqs. 1–3), discretised in space.
//!
//! Kirchhoff plate clamped at R_d (w = 0, ∂w/∂r = 0), symmetric at r = 0, with the
//! laminate section over r < R_p and the bare diaphragm outside. w is positive *into*
//! the cavity, so a positive deflection sweeps volume out of it.
//!
//! **Discretisation (variational finite differences).** Deflections live at nodes; the
//! slope φ = ∂w/∂r lives on the faces between nodes, φ = (w_{i+1} − w_i)/(r_{i+1} − r_i).
//! At node i the curvatures are centred differences, κ_r = (φ₊ − φ₋)/Δ_i and
//! κ_θ = (φ₊ + φ₋)/(2r_i) (at the centre κ_θ = κ_r, at the clamped edge the mirrored
//! ghost node makes φ₊ = −φ₋). The stiffness matrix is the Hessian of the discrete
//! bending energy Σ_i a_i B_i (κ_r² + 2ν_i κ_r κ_θ + κ_θ²)/2, a_i the annular area of
//! node i's dual cell. Inside each region it reduces to second-order centred
//! differences of B∇⁴w (Eq. 3); it is symmetric, and the interface conditions of the
//! paper (continuity of w, slope, radial moment and shear at R_p) are the natural
//! conditions of the energy, so they need no special stencil.
//!
//! **The grid puts R_p on a face.** The inner region has nodes i·h₁ with
//! R_p = (k + ½)h₁, the outer region nodes R_p + (j − ½)h₂ up to R_d; k is chosen so
//! that h₁ ≈ h₂ (they differ by O(h/N), so the slope at the interface face is still
//! second-order accurate). Then every dual cell is of one material, and the piezo line
//! moment at R_p acts exactly on the interface face: its load is
//! −2πR_p M_p ∂φ(R_p)/∂w, the discrete form of the work of the uniform moment
//! ∫_{r<R_p} M_p(κ_r + κ_θ) dA = 2πR_p M_p φ(R_p) (summation by parts shows the two
//! agree exactly on this grid). A full-coverage PZT (R_p = R_d) puts the moment on the
//! clamped edge, where it does no work.

use crate::error::{ModelError, Result, require_grid, require_non_negative, require_positive};
use crate::model::banded::SymPenta;
use crate::model::laminate::SectionProperties;
use std::f64::consts::PI;

mod stepper;

pub use stepper::PlateStepper;

/// Smallest and largest node counts accepted (centre and clamped edge included).
pub const MIN_NODES: usize = 4;
/// See [`MIN_NODES`].
pub const MAX_NODES: usize = 200_000;

/// Everything the plate solver needs, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateSpec {
    /// Clamped radius R_d, m.
    pub radius: f64,
    /// Radius of the PZT disk R_p, m (0: bare plate; R_d: full coverage).
    pub piezo_radius: f64,
    /// Section for r < R_p (the laminate).
    pub inner: SectionProperties,
    /// Section for r > R_p (the bare diaphragm).
    pub outer: SectionProperties,
    /// Structural damping d, N·s/m³ (force per area per velocity).
    pub damping: f64,
    /// Piezo-induced moment per volt, N·m/m/V.
    pub moment_per_volt: f64,
    /// Number of radial nodes N_d, centre and edge included.
    pub n_nodes: usize,
}

impl PlateSpec {
    /// Validates the numbers; see [`ModelError::InvalidParameter`].
    pub fn validate(&self) -> Result<()> {
        require_positive("diaphragm_radius", self.radius)?;
        require_non_negative("piezo_radius", self.piezo_radius)?;
        if self.piezo_radius > self.radius {
            return Err(ModelError::InvalidParameter {
                name: "piezo_radius",
                value: self.piezo_radius,
                allowed: format!("<= diaphragm_radius ({:e} m)", self.radius),
            });
        }
        for s in [&self.inner, &self.outer] {
            require_positive("flexural_rigidity", s.rigidity)?;
            require_positive("mass_per_area", s.mass_per_area)?;
            if !(s.poisson_ratio.is_finite() && s.poisson_ratio > -1.0 && s.poisson_ratio < 0.5) {
                return Err(ModelError::InvalidParameter {
                    name: "poisson_ratio",
                    value: s.poisson_ratio,
                    allowed: "in (-1, 0.5)".into(),
                });
            }
        }
        require_non_negative("structural_damping", self.damping)?;
        if !self.moment_per_volt.is_finite() {
            return Err(ModelError::InvalidParameter {
                name: "piezo_moment_per_volt",
                value: self.moment_per_volt,
                allowed: "finite".into(),
            });
        }
        require_grid("diaphragm_nodes", self.n_nodes, MIN_NODES, MAX_NODES)?;
        Ok(())
    }

    /// True when the PZT covers a strict annulus-bounded disk 0 < R_p < R_d.
    fn has_interface(&self) -> bool {
        let rel = self.piezo_radius / self.radius;
        rel > 1e-12 && rel < 1.0 - 1e-12
    }

    /// Section of the whole plate when it is homogeneous.
    fn uniform_section(&self) -> SectionProperties {
        if self.piezo_radius / self.radius >= 1.0 - 1e-12 {
            self.inner
        } else {
            self.outer
        }
    }
}

/// Node and face positions of the radial grid.
#[derive(Debug, Clone, PartialEq)]
pub struct PlateGrid {
    /// Node radii r_0 = 0 … r_{N−1} = R_d, m.
    pub nodes: Vec<f64>,
    /// Face radii between node i and i+1 (length N − 1), m.
    pub faces: Vec<f64>,
    /// Index k of the face at R_p (between nodes k and k+1), if the PZT ends inside.
    pub interface_face: Option<usize>,
}

impl PlateGrid {
    fn build(spec: &PlateSpec) -> PlateGrid {
        let n = spec.n_nodes;
        let rd = spec.radius;
        if !spec.has_interface() {
            let h = rd / (n - 1) as f64;
            let nodes: Vec<f64> = (0..n).map(|i| i as f64 * h).collect();
            let faces = (0..n - 1).map(|i| (i as f64 + 0.5) * h).collect();
            return PlateGrid {
                nodes,
                faces,
                interface_face: None,
            };
        }
        let rp = spec.piezo_radius;
        // k + 1 inner nodes (0..=k), m = n − 1 − k outer nodes; pick k so h1 ≈ h2.
        let spacing = |k: usize| {
            let h1 = rp / (k as f64 + 0.5);
            let h2 = (rd - rp) / ((n - 1 - k) as f64 - 0.5);
            (h1, h2)
        };
        let k = (0..=n - 2)
            .min_by(|&a, &b| {
                let ra = {
                    let (h1, h2) = spacing(a);
                    (h1 / h2).ln().abs()
                };
                let rb = {
                    let (h1, h2) = spacing(b);
                    (h1 / h2).ln().abs()
                };
                ra.total_cmp(&rb)
            })
            .unwrap_or(0);
        let (h1, h2) = spacing(k);
        let mut nodes = Vec::with_capacity(n);
        let mut faces = Vec::with_capacity(n - 1);
        for i in 0..=k {
            nodes.push(i as f64 * h1);
            faces.push(if i < k { (i as f64 + 0.5) * h1 } else { rp });
        }
        let m = n - 1 - k;
        for j in 1..=m {
            nodes.push(if j == m {
                rd
            } else {
                rp + (j as f64 - 0.5) * h2
            });
            if j < m {
                faces.push(rp + j as f64 * h2);
            }
        }
        PlateGrid {
            nodes,
            faces,
            interface_face: Some(k),
        }
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True if there are no nodes (never for a built grid).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
}

/// The semi-discrete plate: M ẅ + C ẇ + K w = a·p + f_p·V over the free nodes
/// (all but the clamped edge node).
#[derive(Debug, Clone)]
pub struct Plate {
    spec: PlateSpec,
    grid: PlateGrid,
    stiffness: SymPenta,
    mass: Vec<f64>,
    damping: Vec<f64>,
    area: Vec<f64>,
    piezo_load: Vec<f64>,
}

impl Plate {
    /// Assembles the operators for `spec`.
    // Long (≈95 lines): one pass over the control volumes assembling the lumped mass,
    // damping and area with the curvature stencils of the stiffness, then the piezo
    // load; split, each operator would walk the grid and its faces again.
    pub fn new(spec: PlateSpec) -> Result<Plate> {
        spec.validate()?;
        let grid = PlateGrid::build(&spec);
        let n_all = grid.len();
        let n_free = n_all - 1;
        let r = &grid.nodes;
        let f = &grid.faces;
        let rd = spec.radius;
        let section_at = |i: usize| -> SectionProperties {
            match grid.interface_face {
                Some(k) if i <= k => spec.inner,
                Some(_) => spec.outer,
                None => spec.uniform_section(),
            }
        };
        let mut stiffness = SymPenta::zeros(n_free);
        let mut mass = vec![0.0; n_free];
        let mut damping = vec![0.0; n_free];
        let mut area = vec![0.0; n_free];
        for i in 0..n_all {
            let s = section_at(i);
            let lo = if i == 0 { 0.0 } else { f[i - 1] };
            let hi = if i == n_all - 1 { rd } else { f[i] };
            let a = PI * (hi * hi - lo * lo);
            if i < n_free {
                // Quadrature weight of ∫(·)2πr dr: the trapezoid rule in r, i.e. the
                // dual-cell annulus, except at the centre where the Euler–Maclaurin end
                // correction gives πh²/6 instead of πh²/4 (∫w dA would otherwise carry
                // an O(h²) error of πh²w₀/12). Mass, damping, pressure load and swept
                // volume share these weights, so pressure work is p·dV exactly.
                let weight = if i == 0 {
                    PI * f[0] * f[0] * 2.0 / 3.0
                } else {
                    a
                };
                mass[i] = weight * s.mass_per_area;
                damping[i] = weight * spec.damping;
                area[i] = weight;
            }
            // Curvature stencils over nodes (i−1, i, i+1); index None = fixed node.
            let (kr, kt) = if i == 0 {
                let g = r[1] - r[0];
                let c = 1.0 / (g * f[0]);
                ([0.0, -c, c], [0.0, -c, c])
            } else if i == n_all - 1 {
                let g = r[i] - r[i - 1];
                let width = 2.0 * (rd - f[i - 1]);
                ([2.0 / (g * width), 0.0, 0.0], [0.0; 3])
            } else {
                let gm = r[i] - r[i - 1];
                let gp = r[i + 1] - r[i];
                let width = f[i] - f[i - 1];
                let c = 0.5 / r[i];
                (
                    [
                        1.0 / (gm * width),
                        -(1.0 / gp + 1.0 / gm) / width,
                        1.0 / (gp * width),
                    ],
                    [-c / gm, c * (1.0 / gm - 1.0 / gp), c / gp],
                )
            };
            let nu = s.poisson_ratio;
            let w = a * s.rigidity;
            for p in 0..3 {
                for q in 0..3 {
                    let (Some(ip), Some(iq)) = (dof(i, p, n_free), dof(i, q, n_free)) else {
                        continue;
                    };
                    if ip > iq {
                        continue; // symmetric storage: each off-diagonal pair once
                    }
                    let e = kr[p] * kr[q] + nu * (kr[p] * kt[q] + kt[p] * kr[q]) + kt[p] * kt[q];
                    stiffness.add(ip, iq, w * e);
                }
            }
        }
        let mut piezo_load = vec![0.0; n_free];
        if let Some(k) = grid.interface_face {
            let g = r[k + 1] - r[k];
            let c = 2.0 * PI * spec.piezo_radius * spec.moment_per_volt / g;
            piezo_load[k] += c;
            if k + 1 < n_free {
                piezo_load[k + 1] -= c;
            }
        }
        Ok(Plate {
            spec,
            grid,
            stiffness,
            mass,
            damping,
            area,
            piezo_load,
        })
    }

    /// The specification the plate was built from.
    pub fn spec(&self) -> &PlateSpec {
        &self.spec
    }

    /// The radial grid.
    pub fn grid(&self) -> &PlateGrid {
        &self.grid
    }

    /// Stiffness matrix K over the free nodes, N/m.
    pub fn stiffness(&self) -> &SymPenta {
        &self.stiffness
    }

    /// Lumped nodal masses, kg.
    pub fn mass(&self) -> &[f64] {
        &self.mass
    }

    /// Lumped nodal damping, N·s/m.
    pub fn damping(&self) -> &[f64] {
        &self.damping
    }

    /// Nodal areas a_i (dual-cell annuli), m²: the load vector of a unit uniform
    /// pressure and the quadrature weights of the swept volume.
    pub fn area(&self) -> &[f64] {
        &self.area
    }

    /// Nodal load of 1 V on the PZT, N.
    pub fn piezo_load(&self) -> &[f64] {
        &self.piezo_load
    }

    /// Number of free nodes (unknowns).
    pub fn n_free(&self) -> usize {
        self.mass.len()
    }

    /// Swept volume ∫w dA of a deflection over the free nodes, m³.
    pub fn swept_volume(&self, w: &[f64]) -> f64 {
        self.area.iter().zip(w).map(|(a, w)| a * w).sum()
    }

    /// Mean deflection w̄ = swept volume / (πR_d²), m.
    pub fn mean_deflection(&self, w: &[f64]) -> f64 {
        self.swept_volume(w) / (PI * self.spec.radius.powi(2))
    }

    /// Static deflection under a uniform net pressure (Pa, pushing into the cavity)
    /// and a PZT voltage (V). Free nodes only; the edge node is zero.
    pub fn static_deflection(&self, pressure: f64, voltage: f64) -> Result<Vec<f64>> {
        let ldl = self.stiffness.factor()?;
        let mut w: Vec<f64> = (0..self.n_free())
            .map(|i| self.area[i] * pressure + self.piezo_load[i] * voltage)
            .collect();
        ldl.solve_in_place(&mut w);
        Ok(w)
    }
}

/// Maps stencil position p (0: i−1, 1: i, 2: i+1) of node i to a free unknown,
/// folding the mirror ghosts: at the centre the ghost of node −1 is node 1, at the
/// edge the ghost beyond R_d is node N−2 (already folded into the edge stencil).
fn dof(i: usize, p: usize, n_free: usize) -> Option<usize> {
    let j = (i + p).checked_sub(1)?;
    (j < n_free).then_some(j)
}
