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
        let k = interface_index(rp, rd, n);
        let (h1, h2) = interface_spacings(rp, rd, n, k);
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

/// The inner and outer grid spacings h₁ = R_p/(k + ½), h₂ = (R_d − R_p)/(n − 1 − k − ½)
/// when the face at R_p is face k of an n-node grid (k + 1 inner nodes 0..=k, n − 1 − k
/// outer ones), m.
fn interface_spacings(rp: f64, rd: f64, n: usize, k: usize) -> (f64, f64) {
    let h1 = rp / (k as f64 + 0.5);
    let h2 = (rd - rp) / ((n - 1 - k) as f64 - 0.5);
    (h1, h2)
}

/// The face k ∈ 0..=n−2 at R_p: the one whose spacings are closest in ratio, least
/// |ln(h₁/h₂)| (the first of equals).
///
/// h₁/h₂ falls strictly with k, so the misfit falls to its least value next to the crossing
/// h₁ = h₂, at k* = R_p(n − 1)/R_d − ½, and rises after it: the least is at ⌊k*⌋ or ⌈k*⌉,
/// and only those and one neighbour on each side (against the rounding of k*) are compared,
/// instead of all n − 1 faces at two logarithms a comparison. Any other face's ratio is off
/// by a factor of at least 1 + 1/n from theirs, far beyond round-off, so the choice is that
/// of the full search (the tests compare the two).
fn interface_index(rp: f64, rd: f64, n: usize) -> usize {
    let misfit = |k: usize| {
        let (h1, h2) = interface_spacings(rp, rd, n, k);
        (h1 / h2).ln().abs()
    };
    let crossing = (rp * (n - 1) as f64 / rd - 0.5).floor();
    // 0 ≤ R_p/R_d ≤ 1, so the crossing is within [−1, n − 2] and the casts are exact.
    let first = (crossing.max(1.0) - 1.0) as usize;
    let last = ((crossing + 2.0).max(0.0) as usize).min(n - 2);
    (first.min(last)..=last)
        .min_by(|&a, &b| misfit(a).total_cmp(&misfit(b)))
        .unwrap_or(0)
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
    /// Assembles the operators for `spec`: one pass over the control volumes assembling the
    /// lumped mass, damping and area with the curvature stencils of the stiffness, then the
    /// piezo load.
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
            let (kr, kt) = curvature_stencils(&grid, rd, i);
            add_bending_energy(&mut stiffness, i, a * s.rigidity, s.poisson_ratio, kr, kt);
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

/// The curvature stencils κ_r and κ_θ of node i over nodes (i−1, i, i+1) (module
/// documentation; a fixed or absent node's entry is zero).
fn curvature_stencils(grid: &PlateGrid, rd: f64, i: usize) -> ([f64; 3], [f64; 3]) {
    let (r, f) = (&grid.nodes, &grid.faces);
    if i == 0 {
        let g = r[1] - r[0];
        let c = 1.0 / (g * f[0]);
        ([0.0, -c, c], [0.0, -c, c])
    } else if i == r.len() - 1 {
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
    }
}

/// Adds node i's term of the discrete bending energy, weight `w` = a_i B_i, to the
/// stiffness: w·(κ_r[p]κ_r[q] + ν(κ_r[p]κ_θ[q] + κ_θ[p]κ_r[q]) + κ_θ[p]κ_θ[q]) for each pair
/// of stencil positions p ≤ q on free unknowns (symmetric storage: each off-diagonal pair
/// once). Written into the diagonals directly, since the free unknowns of the positions
/// (i−1, i, i+1) are known: the centre has no i−1, and the edge node is fixed, so only
/// its i−1 is free. Each entry gets its terms in ascending i, as before.
fn add_bending_energy(k: &mut SymPenta, i: usize, w: f64, nu: f64, kr: [f64; 3], kt: [f64; 3]) {
    let term = |p: usize, q: usize| {
        let e = kr[p] * kr[q] + nu * (kr[p] * kt[q] + kt[p] * kr[q]) + kt[p] * kt[q];
        w * e
    };
    let n_free = k.len();
    // Which of positions i (1) and i+1 (2) are free unknowns.
    let (own, next) = (i < n_free, i + 1 < n_free);
    if i >= 1 {
        k.diag[i - 1] += term(0, 0);
        if own {
            k.upper1[i - 1] += term(0, 1);
        }
        if next {
            k.upper2[i - 1] += term(0, 2);
        }
    }
    if own {
        k.diag[i] += term(1, 1);
        if next {
            k.upper1[i] += term(1, 2);
            k.diag[i + 1] += term(2, 2);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::device::Device;

    /// Maps stencil position p (0: i−1, 1: i, 2: i+1) of node i to a free unknown,
    /// folding the mirror ghosts: at the centre the ghost of node −1 is node 1, at the
    /// edge the ghost beyond R_d is node N−2 (already folded into the edge stencil).
    fn dof(i: usize, p: usize, n_free: usize) -> Option<usize> {
        let j = (i + p).checked_sub(1)?;
        (j < n_free).then_some(j)
    }

    /// The stiffness assembled as before [`add_bending_energy`]: every pair of stencil
    /// positions through [`SymPenta::add`].
    fn stiffness_by_add(plate: &Plate) -> SymPenta {
        let (spec, grid) = (plate.spec(), plate.grid());
        let (n_all, n_free) = (grid.len(), plate.n_free());
        let f = &grid.faces;
        let mut stiffness = SymPenta::zeros(n_free);
        for i in 0..n_all {
            let s = match grid.interface_face {
                Some(k) if i <= k => spec.inner,
                Some(_) => spec.outer,
                None => spec.uniform_section(),
            };
            let lo = if i == 0 { 0.0 } else { f[i - 1] };
            let hi = if i == n_all - 1 { spec.radius } else { f[i] };
            let w = PI * (hi * hi - lo * lo) * s.rigidity;
            let (kr, kt) = curvature_stencils(grid, spec.radius, i);
            let nu = s.poisson_ratio;
            for p in 0..3 {
                for q in 0..3 {
                    let (Some(ip), Some(iq)) = (dof(i, p, n_free), dof(i, q, n_free)) else {
                        continue;
                    };
                    if ip > iq {
                        continue;
                    }
                    let e = kr[p] * kr[q] + nu * (kr[p] * kt[q] + kt[p] * kr[q]) + kt[p] * kt[q];
                    stiffness.add(ip, iq, w * e);
                }
            }
        }
        stiffness
    }

    /// The interface face by the full search it replaced: every face, two logarithms a
    /// comparison.
    fn interface_index_by_full_search(rp: f64, rd: f64, n: usize) -> usize {
        let misfit = |k: usize| {
            let (h1, h2) = interface_spacings(rp, rd, n, k);
            (h1 / h2).ln().abs()
        };
        (0..=n - 2)
            .min_by(|&a, &b| misfit(a).total_cmp(&misfit(b)))
            .unwrap_or(0)
    }

    #[test]
    fn interface_search_is_the_full_search() {
        let rd = 12.7e-3;
        for n in [MIN_NODES, 5, 7, 20, 21, 64, 100, 257, 1000] {
            for j in 1..600 {
                // R_p/R_d over (0, 1), and the grid's own crossings (R_p/R_d = (k + ½)/(n − 1),
                // where two faces tie in exact arithmetic) and ulps either side of them.
                let rel = j as f64 / 600.0;
                let k = (j % (n - 1)) as f64;
                let tie = (k + 0.5) / (n - 1) as f64;
                for rp in [
                    rel * rd,
                    tie * rd,
                    (tie * rd).next_up(),
                    (tie * rd).next_down(),
                ] {
                    if !(rp > 0.0 && rp < rd) {
                        continue;
                    }
                    assert_eq!(
                        interface_index(rp, rd, n),
                        interface_index_by_full_search(rp, rd, n),
                        "n = {n}, R_p = {rp:e}"
                    );
                }
            }
        }
    }

    #[test]
    fn stiffness_is_the_one_assembled_by_add() {
        let crook = Device::crook();
        for n in [MIN_NODES, 5, 20, 37, 100] {
            for rel in [0.0, 0.3, 0.8661, 1.0] {
                let mut spec = crook.plate_spec(n);
                spec.piezo_radius = rel * spec.radius;
                let plate = Plate::new(spec).expect("plate");
                assert_eq!(
                    plate.stiffness(),
                    &stiffness_by_add(&plate),
                    "n = {n}, {rel}"
                );
            }
        }
    }
}
