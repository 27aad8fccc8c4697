//! The vocabulary of the design problem: variable indices, the design vector, the
//! requirements, the constraints' kinds and forms, the physical performance of a
//! design, and the solution.

use crate::design::gp::Posynomial;
use crate::model::device::Device;

/// Index of R_o in the variable vector.
pub const RO: usize = 0;
/// Index of l.
pub const L: usize = 1;
/// Index of H.
pub const H: usize = 2;
/// Index of R_d.
pub const RD: usize = 3;
/// Index of t_d.
pub const TD: usize = 4;
/// Index of the velocity variable U.
pub const U: usize = 5;
/// Index of the puff-time bound s (slow-root model only).
pub const S: usize = 6;
/// Number of physical design variables.
pub const DESIGN_VARIABLES: usize = 5;

/// Names of the design variables, in index order.
pub const VARIABLE_NAMES: [&str; DESIGN_VARIABLES] = [
    "orifice_radius",
    "orifice_length",
    "cavity_height",
    "diaphragm_radius",
    "diaphragm_thickness",
];

/// ζ below 1 by less than this counts as critically damped (an optimum on ζ ≥ 1 meets it
/// to Clarabel's tolerance, ~1e-9, not exactly).
pub const OSCILLATION_TOLERANCE: f64 = 1e-6;

/// Relative closeness to the bound at which a constraint counts as active.
pub const ACTIVE_TOLERANCE: f64 = 1e-4;

/// The five sizes of a design, m.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DesignVector {
    /// Orifice radius R_o, m.
    pub orifice_radius: f64,
    /// Orifice length l (lid thickness), m.
    pub orifice_length: f64,
    /// Cavity height H, m.
    pub cavity_height: f64,
    /// Diaphragm radius R_d, m.
    pub diaphragm_radius: f64,
    /// Diaphragm thickness t_d, m.
    pub diaphragm_thickness: f64,
}

impl DesignVector {
    /// In index order.
    pub fn to_array(&self) -> [f64; DESIGN_VARIABLES] {
        [
            self.orifice_radius,
            self.orifice_length,
            self.cavity_height,
            self.diaphragm_radius,
            self.diaphragm_thickness,
        ]
    }

    /// From the first five entries of `x`.
    pub fn from_slice(x: &[f64]) -> DesignVector {
        DesignVector {
            orifice_radius: x[RO],
            orifice_length: x[L],
            cavity_height: x[H],
            diaphragm_radius: x[RD],
            diaphragm_thickness: x[TD],
        }
    }
}

/// Which puff time enters the response-time requirement (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PuffTimeModel {
    /// τ_qs = 8νlV/(πR_o⁴kT) (and the envelope 1/λ): one GP, conservative.
    QuasiSteady,
    /// The exact slow root of Eq. 17, by sequential condensation.
    SlowRoot,
}

/// Lower and upper bounds (m) of the five sizes, in index order.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct Bounds {
    /// Lower bounds.
    pub lower: [Option<f64>; DESIGN_VARIABLES],
    /// Upper bounds.
    pub upper: [Option<f64>; DESIGN_VARIABLES],
}

/// What the actuator must do, in SI units; `None` leaves a requirement out.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Requirements {
    /// Materials, PZT proportions, d31 and the gas; its sizes are only the reference of
    /// the plate laws.
    pub template: Device,
    /// Drive field E = V/t_p of the voltage step, V/m.
    pub drive_field: f64,
    /// Structural damping as a multiple of mode 1's critical damping.
    pub damping_factor: f64,
    /// Radial nodes of the plate (laws and simulation).
    pub diaphragm_nodes: usize,
    /// ζ ≥ this (1 = the Helmholtz condition, Eq. 20).
    pub min_damping_ratio: Option<f64>,
    /// 2R_o ≤ this, m.
    pub max_orifice_diameter: Option<f64>,
    /// 2R_d ≤ this (the array pitch), m.
    pub max_diaphragm_diameter: Option<f64>,
    /// λ_mfp/(2R_o) ≤ this.
    pub max_knudsen: Option<f64>,
    /// (R_o/R_d)² ≤ this.
    pub max_area_ratio: Option<f64>,
    /// l/R_o ≥ this.
    pub min_length_to_radius: Option<f64>,
    /// Puff time + diaphragm response time ≤ this, s.
    pub max_response_time: Option<f64>,
    /// k_d of the diaphragm response time τ_d = k_d/ω₁.
    pub diaphragm_response_radians: f64,
    /// f₁ ≥ this, Hz.
    pub min_mode1_frequency: Option<f64>,
    /// Free centre deflection / t_d ≤ this.
    pub max_deflection_to_thickness: Option<f64>,
    /// Free mean deflection / H ≤ this.
    pub max_compression: Option<f64>,
    /// E·t_p ≤ this, V.
    pub max_drive_voltage: Option<f64>,
    /// Fabrication bounds.
    pub bounds: Bounds,
    /// Sizes held fixed (m), in index order.
    pub fixed: [Option<f64>; DESIGN_VARIABLES],
    /// Puff-time model of the response-time requirement.
    pub puff_time: PuffTimeModel,
    /// Include the cavity's back pressure on the diaphragm in ΔP.
    pub back_pressure: bool,
    /// Cap the velocity by the inviscid estimate (Eq. 24).
    pub inviscid_cap: bool,
    /// Most GPs of the slow-root refinement.
    pub max_refinements: usize,
    /// Relative change of the velocity that ends the refinement.
    pub refinement_tolerance: f64,
}

/// What a constraint is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ConstraintKind {
    /// A requirement of the application.
    Requirement,
    /// A fabrication bound or a fixed size.
    Bound,
    /// Part of the model (velocity estimates, puff-time definition).
    Model,
    /// A step bound of the sequential GP (`design::sequential`), not a requirement.
    TrustRegion,
}

impl ConstraintKind {
    /// A requirement or a bound: what a designer asked for (not the model, not a
    /// trust region).
    pub fn is_design_requirement(self) -> bool {
        matches!(self, ConstraintKind::Requirement | ConstraintKind::Bound)
    }
}

/// Physical evaluation of a constraint: the ratio (≤ 1 when met) from a
/// [`Performance`] and the full variable vector (for the auxiliary variables).
pub type PhysicalRatio = Box<dyn Fn(&Performance, &[f64]) -> f64 + Send + Sync>;

/// A constraint of the design problem, in GP and physical form.
pub struct DesignConstraint {
    /// Stable identifier.
    pub name: String,
    /// Description with the bound, e.g. "orifice diameter 2R_o <= 60 um".
    pub label: String,
    /// Kind.
    pub kind: ConstraintKind,
    /// GP form: `gp` ≤ 1 (or = 1).
    pub gp: Posynomial,
    /// An equality.
    pub equality: bool,
    /// The GP form equals the physical ratio identically (not an approximation).
    pub gp_exact: bool,
    /// The physical ratio.
    pub physical: PhysicalRatio,
}

impl std::fmt::Debug for DesignConstraint {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("DesignConstraint")
            .field("name", &self.name)
            .field("label", &self.label)
            .field("kind", &self.kind)
            .field("gp", &self.gp)
            .finish()
    }
}

/// A design evaluated with the physical formulas (theory.rs, demands.rs, the plate laws).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Performance {
    /// The sizes.
    pub design: DesignVector,
    /// PZT radius, m.
    pub piezo_radius: f64,
    /// PZT thickness, m.
    pub piezo_thickness: f64,
    /// Step amplitude E·t_p, V.
    pub drive_voltage: f64,
    /// Cavity volume πR_d²H, m³.
    pub cavity_volume: f64,
    /// ζ of Eq. 17.
    pub damping_ratio: f64,
    /// Quasi-steady emptying time 8νlV/(πR_o⁴kT), s.
    pub puff_time_quasi_steady: f64,
    /// Decay time of the slowest pressure mode of Eq. 17, s: the slow root when
    /// overdamped, the envelope 1/λ when oscillating (continuous at ζ = 1).
    pub puff_time_slow_root: f64,
    /// ζ < 1: the cavity pressure oscillates (Helmholtz oscillation).
    pub oscillating: bool,
    /// Envelope decay time 1/λ = R_o²/(3ν), s.
    pub envelope_time: f64,
    /// The puff time the requirement uses, s: max(τ_qs, 1/λ) or the slow root.
    pub puff_time: f64,
    /// Mode-1 frequency, Hz.
    pub mode1_frequency_hz: f64,
    /// Critical damping of mode 1, N·s/m³.
    pub critical_damping: f64,
    /// τ_d = k_d/ω₁, s.
    pub diaphragm_response_time: f64,
    /// puff_time + diaphragm_response_time, s.
    pub response_time: f64,
    /// Unloaded mean deflection under the drive, m.
    pub free_mean_deflection: f64,
    /// Unloaded centre deflection, m.
    pub free_centre_deflection: f64,
    /// κ = P_a·(w̄/p)/H: cavity stiffness over plate stiffness (0 without back pressure).
    pub back_pressure_ratio: f64,
    /// Loaded mean deflection w̄_free/(1 + κ), m.
    pub mean_deflection: f64,
    /// Eq. 29 with the loaded deflection, Pa.
    pub pressure_jump: f64,
    /// Eq. 26, m/s.
    pub viscous_velocity: f64,
    /// Eq. 24, m/s.
    pub inviscid_velocity: f64,
    /// The estimate: Eq. 26, or min(Eq. 26, Eq. 24) with the inviscid cap, m/s.
    pub velocity: f64,
    /// Kn = λ/(2R_o).
    pub knudsen: f64,
    /// (R_o/R_d)².
    pub area_ratio: f64,
    /// l/R_o.
    pub length_to_radius: f64,
    /// Eq. 20 threshold radius for this cavity, m.
    pub helmholtz_radius: f64,
    /// Eq. 27 velocity-optimal radius for this cavity, m.
    pub velocity_optimal_radius: f64,
}

/// A constraint at the optimum.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ConstraintReport {
    /// Identifier.
    pub name: String,
    /// Description.
    pub label: String,
    /// Kind.
    pub kind: ConstraintKind,
    /// Physical ratio at the optimum (1 = on the bound).
    pub ratio: f64,
    /// Dual: % velocity gained per % relaxation of the bound (0 when inactive).
    pub sensitivity: f64,
    /// ratio ≥ 1 − [`ACTIVE_TOLERANCE`].
    pub active: bool,
}

/// The optimum design.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct DesignSolution {
    /// The sizes.
    pub design: DesignVector,
    /// Evaluated physically.
    pub performance: Performance,
    /// The GP's velocity U, m/s.
    pub gp_velocity: f64,
    /// Every constraint at the optimum.
    pub constraints: Vec<ConstraintReport>,
    /// GPs solved (1, or the slow-root refinement's count).
    pub gp_solves: usize,
    /// Interior-point iterations of the last GP.
    pub solver_iterations: u32,
    /// Puff-time model used.
    pub puff_time_model: PuffTimeModel,
    /// Whether the sensitivities are determined ([`DualRank`]).
    pub dual_rank: DualRank,
}

/// Whether an optimum's duals (its sensitivities) are unique. They are when the active
/// constraints' gradients in ln x are linearly independent. With more active constraints
/// than independent gradients (a degenerate vertex: say both velocity estimates active
/// where they cross, beside as many other active constraints as there are sizes) the duals
/// form a set; the solver returns one member, which one moves with round-off, and only
/// combinations of them are determined (README, "Design optimiser").
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub struct DualRank {
    /// Active constraints of every kind (model and trust-region ones included).
    pub active: usize,
    /// The rank of their gradients (relative tolerance [`DUAL_RANK_TOLERANCE`]).
    pub independent: usize,
    /// The GP's variables (the sizes, U, and the puff-time bound when it is one).
    pub unknowns: usize,
}

/// Singular values of the active constraints' gradient matrix below this fraction of the
/// largest count as zero in [`DualRank`].
pub const DUAL_RANK_TOLERANCE: f64 = 1e-9;

impl DualRank {
    /// True when each active constraint's dual is determined by itself.
    pub fn unique(&self) -> bool {
        self.independent == self.active
    }
}

impl DesignSolution {
    /// The active requirements and bounds (model constraints left out).
    pub fn active(&self) -> impl Iterator<Item = &ConstraintReport> {
        self.constraints
            .iter()
            .filter(|c| c.active && c.kind.is_design_requirement())
    }

    /// The report of constraint `name`.
    pub fn constraint(&self, name: &str) -> Option<&ConstraintReport> {
        self.constraints.iter().find(|c| c.name == name)
    }
}
