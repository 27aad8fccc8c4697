//! The pressure-jump actuator design problem as a geometric program.
//!
//! # Variables
//! Orifice radius R_o, orifice length l, cavity height H, diaphragm radius R_d and
//! diaphragm thickness t_d are free (positive). The PZT is tied to the diaphragm by the
//! template device's proportions (R_p/R_d and t_p/t_d: the paper's 43/50 and 1.22 for the
//! pressure-jump device), and is driven by a voltage step at a fixed field E = V/t_p, so
//! the drive voltage scales with t_p. The cavity is the cylinder V = πR_d²H of the
//! paper's devices. Two auxiliary variables: U, the velocity being maximised (U is held
//! below both estimates, so the GP maximises min(Eq. 26, Eq. 24)), and, with the exact
//! slow-root puff time, s, an upper bound on that time.
//!
//! # Model (every piece a monomial or posynomial)
//! * Diaphragm: w̄ = C_w·E·R_d²/t_d under the drive, w̄/p = C_p·R_d⁴/t_d³ under a
//!   pressure, f₁ = C_f·t_d/R_d² ([`PlateLaws`]).
//! * Pressure jump: Eq. 29, ΔP = P_a·w̄/H. With `back_pressure` the cavity's own
//!   pressure pushes back on the plate: w̄ = w̄_free − (w̄/p)·ΔP, so
//!   ΔP = P_a·w̄_free/(H + P_a·C_p·R_d⁴/t_d³) — still a monomial over a posynomial.
//!   It is the quasi-static compression before any outflow: an upper bound on ΔP.
//! * Velocity: Eq. 26 (viscous), Ū = R_o²ΔP/(8ρ_aνl), capped (with `inviscid_cap`) by
//!   Eq. 24, Ū = ΔP/(ρ_aωl) with ω of Eq. 13.
//! * Damping ratio of Eq. 17/19: ζ = (3ν/R_o²)/ω_n = 2√3·ν/√(kT)·R_o⁻³·l^½·R_d·H^½
//!   (ζ = 1 is Eq. 20, the Helmholtz condition).
//! * Puff time constant: the slow root of Eq. 17, τ = 1/(λ − √(λ² − ω_n²)), is not a
//!   posynomial. Two ways to use it (`PuffTimeModel`):
//!   - `QuasiSteady`: its ζ ≫ 1 limit τ_qs = 2λ/ω_n² = 8νlV/(πR_o⁴kT), the Poiseuille
//!     emptying time, a monomial. τ/τ_qs = 1/(2ζ²(1 − √(1 − 1/ζ²))) lies in [½, 1], so
//!     τ_qs is a conservative bound, exact as ζ → ∞ and twice the true value at ζ = 1.
//!     Below ζ = 1/√2 it would undercut the oscillation's envelope 1/λ, so the
//!     constraint is imposed on both τ_qs and 1/λ.
//!   - `SlowRoot`: exact. τ ≤ s ⇔ s·ω_n² ≥ λ and 2sλ ≤ 1 + s²ω_n² (square the
//!     definition); the second is a signomial and is solved by a sequence of GPs that
//!     replace 1 + s²ω_n² by its monomial under-estimate at the last point
//!     (condensation, [`Posynomial::condense`]). Each step is conservative, so every
//!     iterate is feasible and the velocity rises monotonically to a KKT point. With
//!     1/λ ≤ s it also covers ζ < 1 (oscillating: the envelope decays as e^{−λt}).
//! * Diaphragm response time: τ_d = k_d/ω₁ with ω₁ = 2πf₁ of the critically damped
//!   mode 1 (the device's damping is `damping_factor` × critical), k_d from the file.
//!
//! # Requirements (each optional)
//! ζ ≥ ζ_min; orifice diameter ≤ d_max; diaphragm diameter ≤ the array pitch;
//! Kn = λ_mfp/(2R_o) ≤ Kn_max; (R_o/R_d)² ≤ ε; l ≥ k·R_o; τ + τ_d ≤ T_max;
//! f₁ ≥ f_min; centre deflection (free) ≤ α·t_d; w̄ (free) ≤ β·H (Eq. 29 is first
//! order in w̄/H); drive voltage ≤ V_max; lower/upper bounds on every size; fixed sizes.
//! The two deflection limits use the unloaded (free) deflection, which is larger than
//! the loaded one: conservative, and monomial.
//!
//! Every constraint also has its physical form ([`DesignConstraint::physical`]),
//! evaluated from `theory.rs` and `demands.rs` on a [`Performance`]: the brute force
//! and the tests use it to check the GP's exponents and coefficients.

use crate::demands;
use crate::design::DesignError;
use crate::design::gp::{GeometricProgram, GpError, GpSolution, Monomial, Posynomial};
use crate::design::plate_law::{PlateLaws, PlateResponse, resized};
use crate::error::{ModelError, Result as ModelResult};
use crate::model::device::Device;
use crate::theory;
use std::f64::consts::PI;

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

/// The design problem: requirements, plate laws and the constraint list.
#[derive(Debug)]
pub struct DesignProblem {
    /// The requirements.
    pub requirements: Requirements,
    /// The diaphragm's monomial laws.
    pub laws: PlateLaws,
    constraints: Vec<DesignConstraint>,
    /// A constraint relaxed to g ≤ e^δ (name, δ): finite-difference checks of duals.
    relaxation: Option<(String, f64)>,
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
}

impl DesignSolution {
    /// The active requirements and bounds (model constraints left out).
    pub fn active(&self) -> impl Iterator<Item = &ConstraintReport> {
        self.constraints
            .iter()
            .filter(|c| c.active && c.kind != ConstraintKind::Model)
    }

    /// The report of constraint `name`.
    pub fn constraint(&self, name: &str) -> Option<&ConstraintReport> {
        self.constraints.iter().find(|c| c.name == name)
    }
}

fn um(x: f64) -> String {
    crate::format::sig(x * 1e6, 4)
}

fn num(x: f64) -> String {
    crate::format::sig(x, 4)
}

impl DesignProblem {
    /// Builds the problem: plate laws from the solver and the constraint list.
    pub fn new(requirements: Requirements) -> Result<DesignProblem, DesignError> {
        requirements.template.validate()?;
        let laws = PlateLaws::from_solver(&requirements.template, requirements.diaphragm_nodes)?;
        Ok(DesignProblem::with_laws(requirements, laws))
    }

    /// The problem with plate laws already computed (for sweeps over requirements that
    /// keep the template and the node count).
    pub fn with_laws(requirements: Requirements, laws: PlateLaws) -> DesignProblem {
        let mut p = DesignProblem {
            requirements,
            laws,
            constraints: vec![],
            relaxation: None,
        };
        p.constraints = p.build_constraints();
        p
    }

    /// The same problem with constraint `name` relaxed from g ≤ 1 to g ≤ e^δ; the change
    /// of ln(velocity) over δ is what the constraint's dual predicts.
    pub fn with_relaxation(mut self, name: &str, delta: f64) -> DesignProblem {
        self.relaxation = Some((name.to_string(), delta));
        self
    }

    /// The constraints (the slow-root model's condensed one at its initial point).
    pub fn constraints(&self) -> &[DesignConstraint] {
        &self.constraints
    }

    /// Number of GP variables.
    pub fn n(&self) -> usize {
        match self.requirements.puff_time {
            PuffTimeModel::QuasiSteady => U + 1,
            PuffTimeModel::SlowRoot => S + 1,
        }
    }

    fn mono(&self, c: f64, powers: &[(usize, f64)]) -> Monomial {
        Monomial::with_powers(self.n(), c, powers)
    }

    /// 1 + s²ω_n² as a posynomial (slow-root model).
    fn slow_root_denominator(&self) -> Posynomial {
        let kt = self.requirements.template.air.kt();
        Posynomial::sum(vec![
            self.mono(1.0, &[]),
            self.mono(
                0.75 * kt,
                &[(S, 2.0), (RO, 2.0), (L, -1.0), (RD, -2.0), (H, -1.0)],
            ),
        ])
    }

    fn build_constraints(&self) -> Vec<DesignConstraint> {
        let r = &self.requirements;
        let air = r.template.air;
        let (nu, kt, pa, rho) = (
            air.kinematic_viscosity,
            air.kt(),
            air.ambient_pressure,
            air.ambient_density,
        );
        let e = r.drive_field;
        let cw = self.laws.mean_deflection;
        let cw0 = self.laws.centre_deflection;
        let cp = self.laws.pressure_compliance;
        let cf = self.laws.frequency;
        let mut out = vec![];
        let mut push = |name: &str,
                        label: String,
                        kind: ConstraintKind,
                        gp: Posynomial,
                        gp_exact: bool,
                        physical: PhysicalRatio| {
            out.push(DesignConstraint {
                name: name.into(),
                label,
                kind,
                gp,
                equality: false,
                gp_exact,
                physical,
            });
        };
        use ConstraintKind::*;

        // U ≤ Eq. 26 with Eq. 29 (and the back pressure).
        let mut visc = vec![self.mono(
            8.0 * rho * nu / (pa * cw * e),
            &[
                (U, 1.0),
                (L, 1.0),
                (H, 1.0),
                (RO, -2.0),
                (RD, -2.0),
                (TD, 1.0),
            ],
        )];
        if r.back_pressure {
            visc.push(self.mono(
                8.0 * rho * nu * cp / (cw * e),
                &[(U, 1.0), (L, 1.0), (RO, -2.0), (RD, 2.0), (TD, -2.0)],
            ));
        }
        push(
            "viscous_velocity",
            "U <= viscous estimate (Eq. 26 with Eq. 29)".into(),
            Model,
            Posynomial::sum(visc),
            true,
            Box::new(|p, x| x[U] / p.viscous_velocity),
        );
        if r.inviscid_cap {
            let mut inv = vec![self.mono(
                rho * kt.sqrt() / (pa * cw * e),
                &[
                    (U, 1.0),
                    (RO, 1.0),
                    (L, 0.5),
                    (H, 0.5),
                    (RD, -3.0),
                    (TD, 1.0),
                ],
            )];
            if r.back_pressure {
                inv.push(self.mono(
                    rho * kt.sqrt() * cp / (cw * e),
                    &[
                        (U, 1.0),
                        (RO, 1.0),
                        (L, 0.5),
                        (H, -0.5),
                        (RD, 1.0),
                        (TD, -2.0),
                    ],
                ));
            }
            push(
                "inviscid_velocity",
                "U <= inviscid estimate (Eq. 24 with Eq. 29)".into(),
                Model,
                Posynomial::sum(inv),
                true,
                Box::new(|p, x| x[U] / p.inviscid_velocity),
            );
        }
        if let Some(z) = r.min_damping_ratio {
            push(
                "damping_ratio",
                format!("orifice damping ratio zeta (Eq. 19) >= {}", num(z)),
                Requirement,
                self.mono(
                    z * kt.sqrt() / (2.0 * 3f64.sqrt() * nu),
                    &[(RO, 3.0), (L, -0.5), (RD, -1.0), (H, -0.5)],
                )
                .into(),
                true,
                Box::new(move |p, _| z / p.damping_ratio),
            );
        }
        if let Some(d) = r.max_orifice_diameter {
            push(
                "orifice_diameter",
                format!("orifice diameter 2R_o <= {} µm", um(d)),
                Requirement,
                self.mono(2.0 / d, &[(RO, 1.0)]).into(),
                true,
                Box::new(move |p, _| 2.0 * p.design.orifice_radius / d),
            );
        }
        if let Some(d) = r.max_diaphragm_diameter {
            push(
                "diaphragm_diameter",
                format!("diaphragm diameter 2R_d <= array pitch {} µm", um(d)),
                Requirement,
                self.mono(2.0 / d, &[(RD, 1.0)]).into(),
                true,
                Box::new(move |p, _| 2.0 * p.design.diaphragm_radius / d),
            );
        }
        if let Some(k) = r.max_knudsen {
            push(
                "knudsen",
                format!("Knudsen number lambda/(2R_o) <= {}", num(k)),
                Requirement,
                self.mono(air.mean_free_path / (2.0 * k), &[(RO, -1.0)])
                    .into(),
                true,
                Box::new(move |p, _| p.knudsen / k),
            );
        }
        if let Some(eps) = r.max_area_ratio {
            push(
                "area_ratio",
                format!("orifice/cap area (R_o/R_d)^2 <= {}", num(eps)),
                Requirement,
                self.mono(1.0 / eps, &[(RO, 2.0), (RD, -2.0)]).into(),
                true,
                Box::new(move |p, _| p.area_ratio / eps),
            );
        }
        if let Some(k) = r.min_length_to_radius {
            push(
                "length_to_radius",
                format!("fully developed flow: l >= {} R_o", num(k)),
                Requirement,
                self.mono(k, &[(RO, 1.0), (L, -1.0)]).into(),
                true,
                Box::new(move |p, _| k / p.length_to_radius),
            );
        }
        if let Some(t) = r.max_response_time {
            let kd = r.diaphragm_response_radians;
            let tau_d = self.mono(kd / (2.0 * PI * cf * t), &[(RD, 2.0), (TD, -1.0)]);
            match r.puff_time {
                PuffTimeModel::QuasiSteady => {
                    push(
                        "response_time",
                        format!(
                            "puff time (quasi-steady, 8 nu l V/(pi R_o^4 kT)) + diaphragm time <= {} µs",
                            num(t * 1e6)
                        ),
                        Requirement,
                        Posynomial::sum(vec![
                            self.mono(
                                8.0 * nu / (kt * t),
                                &[(L, 1.0), (RD, 2.0), (H, 1.0), (RO, -4.0)],
                            ),
                            tau_d.clone(),
                        ]),
                        true,
                        Box::new(move |p, _| {
                            (p.puff_time_quasi_steady + p.diaphragm_response_time) / t
                        }),
                    );
                    push(
                        "response_time_envelope",
                        format!(
                            "oscillation envelope 1/lambda + diaphragm time <= {} µs",
                            num(t * 1e6)
                        ),
                        Requirement,
                        Posynomial::sum(vec![self.mono(1.0 / (3.0 * nu * t), &[(RO, 2.0)]), tau_d]),
                        true,
                        Box::new(move |p, _| (p.envelope_time + p.diaphragm_response_time) / t),
                    );
                }
                PuffTimeModel::SlowRoot => {
                    push(
                        "response_time",
                        format!(
                            "puff time (slow root of Eq. 17) + diaphragm time <= {} µs",
                            num(t * 1e6)
                        ),
                        Requirement,
                        Posynomial::sum(vec![self.mono(1.0 / t, &[(S, 1.0)]), tau_d]),
                        false,
                        Box::new(move |p, _| p.response_time / t),
                    );
                    push(
                        "puff_time_lower",
                        "slow root: s omega_n^2 >= lambda".into(),
                        Model,
                        self.mono(
                            4.0 * nu / kt,
                            &[(S, -1.0), (L, 1.0), (RD, 2.0), (H, 1.0), (RO, -4.0)],
                        )
                        .into(),
                        true,
                        Box::new(|p, x| 0.5 * p.puff_time_quasi_steady / x[S]),
                    );
                    push(
                        "puff_time_envelope",
                        "puff time bound s >= 1/lambda".into(),
                        Model,
                        self.mono(1.0 / (3.0 * nu), &[(RO, 2.0), (S, -1.0)]).into(),
                        true,
                        Box::new(|p, x| p.envelope_time / x[S]),
                    );
                    // Condensed at a neutral point; replaced at every refinement step.
                    let x0 = vec![1.0; self.n()];
                    push(
                        "puff_time_slow_root",
                        "slow root: 2 s lambda <= 1 + s^2 omega_n^2 (condensed)".into(),
                        Model,
                        self.condensed_slow_root(&x0),
                        false,
                        Box::new(|p, x| p.puff_time / x[S]),
                    );
                }
            }
        }
        if let Some(f) = r.min_mode1_frequency {
            push(
                "mode1_frequency",
                format!("diaphragm mode-1 frequency >= {} kHz", num(f * 1e-3)),
                Requirement,
                self.mono(f / cf, &[(RD, 2.0), (TD, -1.0)]).into(),
                true,
                Box::new(move |p, _| f / p.mode1_frequency_hz),
            );
        }
        if let Some(a) = r.max_deflection_to_thickness {
            push(
                "linearity",
                format!("linear plate: centre deflection <= {} t_d", num(a)),
                Requirement,
                self.mono(cw0 * e / a, &[(RD, 2.0), (TD, -2.0)]).into(),
                true,
                Box::new(move |p, _| p.free_centre_deflection / (a * p.design.diaphragm_thickness)),
            );
        }
        if let Some(b) = r.max_compression {
            push(
                "compression",
                format!(
                    "linear compression (Eq. 29): mean deflection <= {} H",
                    num(b)
                ),
                Requirement,
                self.mono(cw * e / b, &[(RD, 2.0), (TD, -1.0), (H, -1.0)])
                    .into(),
                true,
                Box::new(move |p, _| p.free_mean_deflection / (b * p.design.cavity_height)),
            );
        }
        if let Some(v) = r.max_drive_voltage {
            let tr = self.laws.piezo_thickness_ratio;
            push(
                "drive_voltage",
                format!("drive voltage E t_p <= {} V", num(v)),
                Requirement,
                self.mono(e * tr / v, &[(TD, 1.0)]).into(),
                true,
                Box::new(move |p, _| p.drive_voltage / v),
            );
        }
        let mut fixed = vec![];
        for (i, name) in VARIABLE_NAMES.iter().enumerate() {
            if let Some(v) = r.fixed[i] {
                fixed.push(DesignConstraint {
                    name: format!("{name}_fixed"),
                    label: format!("{name} = {} µm (fixed)", um(v)),
                    kind: Bound,
                    gp: self.mono(1.0 / v, &[(i, 1.0)]).into(),
                    equality: true,
                    gp_exact: true,
                    physical: Box::new(move |p, _| p.design.to_array()[i] / v),
                });
                continue;
            }
            if let Some(lo) = r.bounds.lower[i] {
                push(
                    &format!("{name}_min"),
                    format!("fabrication: {name} >= {} µm", um(lo)),
                    Bound,
                    self.mono(lo, &[(i, -1.0)]).into(),
                    true,
                    Box::new(move |p, _| lo / p.design.to_array()[i]),
                );
            }
            if let Some(hi) = r.bounds.upper[i] {
                push(
                    &format!("{name}_max"),
                    format!("fabrication: {name} <= {} µm", um(hi)),
                    Bound,
                    self.mono(1.0 / hi, &[(i, 1.0)]).into(),
                    true,
                    Box::new(move |p, _| p.design.to_array()[i] / hi),
                );
            }
        }
        out.extend(fixed);
        out
    }

    /// 2sλ/m̂ with m̂ the condensation of 1 + s²ω_n² at `x`.
    fn condensed_slow_root(&self, x: &[f64]) -> Posynomial {
        let nu = self.requirements.template.air.kinematic_viscosity;
        let numerator = self.mono(6.0 * nu, &[(S, 1.0), (RO, -2.0)]);
        numerator
            .over(&self.slow_root_denominator().condense(x))
            .into()
    }

    /// Physical evaluation of a design with the plate laws.
    pub fn evaluate(&self, x: &DesignVector) -> ModelResult<Performance> {
        let plate = self.laws.predict(x.diaphragm_radius, x.diaphragm_thickness);
        self.evaluate_with_plate(x, &plate)
    }

    /// Physical evaluation with a given plate response (e.g. from the solver itself).
    pub fn evaluate_with_plate(
        &self,
        x: &DesignVector,
        plate: &PlateResponse,
    ) -> ModelResult<Performance> {
        let r = &self.requirements;
        let air = r.template.air;
        let (ro, l, h, rd, td) = (
            x.orifice_radius,
            x.orifice_length,
            x.cavity_height,
            x.diaphragm_radius,
            x.diaphragm_thickness,
        );
        let volume = theory::cylindrical_cavity_volume(rd, h)?;
        let zeta = theory::damping_ratio(&air, ro, l, volume)?;
        let lambda = theory::viscous_decay_rate(&air, ro)?;
        let omega_n = theory::orifice_oscillator_natural_frequency(&air, ro, l, volume)?;
        let tau_qs = 2.0 * lambda / (omega_n * omega_n);
        let envelope = 1.0 / lambda;
        let tau_slow = theory::puff_time_constant(&air, ro, l, volume)?.unwrap_or(envelope);
        let puff = match r.puff_time {
            PuffTimeModel::QuasiSteady => tau_qs.max(envelope),
            PuffTimeModel::SlowRoot => tau_slow,
        };
        let f1 = plate.mode1_frequency_hz;
        let tau_d = r.diaphragm_response_radians / (2.0 * PI * f1);
        let w_free = plate.mean_deflection_per_field * r.drive_field;
        let w0_free = plate.centre_deflection_per_field * r.drive_field;
        let kappa = if r.back_pressure {
            air.ambient_pressure * plate.mean_deflection_per_pressure / h
        } else {
            0.0
        };
        let w = w_free / (1.0 + kappa);
        let dp = theory::pressure_jump(&air, w, h)?;
        let visc = theory::viscous_peak_velocity(&air, ro, l, dp)?;
        let inv = theory::inviscid_peak_velocity(&air, ro, l, volume, dp)?;
        let velocity = if r.inviscid_cap { visc.min(inv) } else { visc };
        let piezo_thickness = self.laws.piezo_thickness_ratio * td;
        Ok(Performance {
            design: *x,
            piezo_radius: self.laws.piezo_radius_ratio * rd,
            piezo_thickness,
            drive_voltage: r.drive_field * piezo_thickness,
            cavity_volume: volume,
            damping_ratio: zeta,
            puff_time_quasi_steady: tau_qs,
            puff_time_slow_root: tau_slow,
            // An optimum on ζ ≥ 1 sits there to the solver's tolerance, not exactly.
            oscillating: zeta < 1.0 - OSCILLATION_TOLERANCE,
            envelope_time: envelope,
            puff_time: puff,
            mode1_frequency_hz: f1,
            critical_damping: plate.critical_damping,
            diaphragm_response_time: tau_d,
            response_time: puff + tau_d,
            free_mean_deflection: w_free,
            free_centre_deflection: w0_free,
            back_pressure_ratio: kappa,
            mean_deflection: w,
            pressure_jump: dp,
            viscous_velocity: visc,
            inviscid_velocity: inv,
            velocity,
            knudsen: demands::knudsen_number(&air, 2.0 * ro)?,
            area_ratio: (ro / rd).powi(2),
            length_to_radius: l / ro,
            helmholtz_radius: theory::helmholtz_threshold_radius(&air, l, volume)?,
            velocity_optimal_radius: theory::optimal_orifice_radius(&air, l, volume)?,
        })
    }

    /// The full GP variable vector of a design at its own performance (U = the
    /// estimate, s = the puff time): the point where every model constraint holds.
    pub fn consistent_point(&self, perf: &Performance) -> Vec<f64> {
        let mut x = perf.design.to_array().to_vec();
        x.push(perf.velocity);
        if self.requirements.puff_time == PuffTimeModel::SlowRoot {
            x.push(perf.puff_time);
        }
        x
    }

    /// Whether a design meets every requirement and bound (physical forms), with a
    /// relative slack `tolerance`.
    pub fn is_feasible(&self, perf: &Performance, tolerance: f64) -> bool {
        // The consistent point on the stack: this runs millions of times in the grid.
        let mut x = [0.0; S + 1];
        x[..DESIGN_VARIABLES].copy_from_slice(&perf.design.to_array());
        x[U] = perf.velocity;
        x[S] = perf.puff_time;
        let x = &x[..self.n()];
        self.constraints
            .iter()
            .filter(|c| c.kind != ConstraintKind::Model)
            .all(|c| {
                let v = (c.physical)(perf, x);
                if c.equality {
                    (v - 1.0).abs() <= tolerance
                } else {
                    v <= 1.0 + tolerance
                }
            })
    }

    fn program(&self, condense_at: Option<&[f64]>, skip: &[&str]) -> GeometricProgram {
        let mut names: Vec<String> = VARIABLE_NAMES.iter().map(|s| s.to_string()).collect();
        names.push("velocity".into());
        if self.requirements.puff_time == PuffTimeModel::SlowRoot {
            names.push("puff_time_bound".into());
        }
        let mut gp = GeometricProgram::new(names);
        gp.minimise(self.mono(1.0, &[(U, -1.0)]).into());
        for c in &self.constraints {
            if skip.contains(&c.name.as_str()) {
                continue;
            }
            let mut lhs = match (c.name.as_str(), condense_at) {
                ("puff_time_slow_root", Some(x)) => self.condensed_slow_root(x),
                _ => c.gp.clone(),
            };
            if let Some((name, delta)) = &self.relaxation
                && *name == c.name
            {
                lhs = lhs.times(&self.mono((-delta).exp(), &[]));
            }
            if c.equality {
                gp.equal_one(&c.name, &c.label, lhs.terms[0].clone());
            } else {
                gp.at_most_one(&c.name, &c.label, lhs);
            }
        }
        gp
    }

    /// Solves the design problem.
    pub fn solve(&self) -> Result<DesignSolution, DesignError> {
        match self.requirements.puff_time {
            PuffTimeModel::QuasiSteady => {
                let sol = self.program(None, &[]).solve()?;
                self.report(sol, 1)
            }
            PuffTimeModel::SlowRoot => self.solve_slow_root(),
        }
    }

    /// Sequential condensation for the exact slow root (module docs).
    fn solve_slow_root(&self) -> Result<DesignSolution, DesignError> {
        // Start from the quasi-steady design (feasible for the exact problem, since
        // τ_qs ≥ τ); if that is infeasible, from the design without the time limit.
        let mut start = self.requirements.clone();
        start.puff_time = PuffTimeModel::QuasiSteady;
        let qs = DesignProblem::with_laws(start, self.laws);
        let initial = match qs.program(None, &[]).solve() {
            Ok(s) => s,
            Err(GpError::Infeasible { .. }) => qs
                .program(None, &["response_time", "response_time_envelope"])
                .solve()?,
            Err(e) => return Err(e.into()),
        };
        let perf = self.evaluate(&DesignVector::from_slice(&initial.x))?;
        let mut point = self.consistent_point(&perf);
        let mut last: Option<GpSolution> = None;
        let mut solves = 1;
        for _ in 0..self.requirements.max_refinements.max(1) {
            let sol = self.program(Some(&point), &[]).solve()?;
            solves += 1;
            let done = last.as_ref().is_some_and(|prev| {
                ((sol.x[U] / prev.x[U]).ln()).abs() < self.requirements.refinement_tolerance
            });
            point = sol.x.clone();
            last = Some(sol);
            if done {
                break;
            }
        }
        let sol = last.ok_or_else(|| DesignError::Refinement("no GP was solved".into()))?;
        self.report(sol, solves)
    }

    fn report(&self, sol: GpSolution, solves: usize) -> Result<DesignSolution, DesignError> {
        let design = DesignVector::from_slice(&sol.x);
        let performance = self.evaluate(&design)?;
        let constraints = self
            .constraints
            .iter()
            .zip(&sol.duals)
            .map(|(c, z)| {
                let ratio = (c.physical)(&performance, &sol.x);
                let active = ratio >= 1.0 - ACTIVE_TOLERANCE;
                ConstraintReport {
                    name: c.name.clone(),
                    label: c.label.clone(),
                    kind: c.kind,
                    ratio,
                    // An inactive constraint's dual is zero up to the solver's gap.
                    sensitivity: if active { *z } else { 0.0 },
                    active,
                }
            })
            .collect();
        Ok(DesignSolution {
            design,
            performance,
            gp_velocity: sol.x[U],
            constraints,
            gp_solves: solves,
            solver_iterations: sol.iterations,
            puff_time_model: self.requirements.puff_time,
        })
    }

    /// The device of a design: the template resized, with the cavity, the orifice and
    /// damping = `damping_factor` × the critical damping of its mode 1.
    pub fn device(&self, x: &DesignVector) -> ModelResult<Device> {
        let r = &self.requirements;
        let mut d = resized(&r.template, x.diaphragm_radius, x.diaphragm_thickness);
        d.name = "optimal design".into();
        d.cavity_height = x.cavity_height;
        d.orifice.radius = x.orifice_radius;
        d.orifice.length = x.orifice_length;
        d.diaphragm.damping = 0.0;
        d.validate()?;
        d.diaphragm.damping = r.damping_factor * d.critical_damping(r.diaphragm_nodes)?;
        Ok(d)
    }
}

impl From<ModelError> for DesignError {
    fn from(e: ModelError) -> Self {
        DesignError::Model(e)
    }
}
