//! The `[design]` table: which design study, the requirements, the fabrication
//! bounds and the settings of its checks.

use super::{
    DesignConfirmationSpec, DesignPowerSpec, ExperimentFile, KindTable, RangeSpec, WaveformKind,
};
use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// Which design study a `[design]` table runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DesignStudy {
    /// The Helmholtz-limited orifice of fixed geometries vs Eqs. 20, 27 and 33.
    HelmholtzOrifice,
    /// The full actuator problem, its simulated check and brute-force check.
    Actuator,
    /// Pareto fronts: optimal velocity vs the response-time bound and vs ζ_min.
    Pareto,
}

/// `[design]`: a design optimisation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignSpec {
    /// Which study.
    pub study: DesignStudy,
    /// Puff time in the response-time requirement: `quasi_steady` (the monomial
    /// 8νlV/(πR_o⁴kT), one GP) or `slow_root` (exact slow root of Eq. 17, sequential GP).
    #[serde(default = "default_puff_time")]
    pub puff_time: crate::design::PuffTimeModel,
    /// Let the cavity pressure push back on the diaphragm in the pressure jump.
    #[serde(default = "default_true")]
    pub back_pressure: bool,
    /// Cap the velocity estimate by the inviscid Eq. 24 (the paper's heuristic min).
    #[serde(default = "default_true")]
    pub inviscid_cap: bool,
    /// Flight conditions the wall-unit requirements refer to.
    pub flight: Option<DesignFlightSpec>,
    /// The requirements.
    #[serde(default)]
    pub requirements: DesignRequirementsSpec,
    /// Fabrication bounds.
    #[serde(default)]
    pub bounds: DesignBoundsSpec,
    /// `helmholtz_orifice` study: the geometries.
    pub helmholtz: Option<DesignHelmholtzSpec>,
    /// `pareto` study: the sweeps.
    pub pareto: Option<DesignParetoSpec>,
    /// `actuator` study: simulate the optimum with the coupled model.
    pub verification: Option<DesignVerificationSpec>,
    /// `actuator` study: brute-force check on a zooming log-grid.
    pub brute_force: Option<DesignBruteForceSpec>,
    /// The sequential GP that confirms the optimum in simulation (needs
    /// `[design.verification]`).
    pub confirmation: Option<DesignConfirmationSpec>,
    /// `actuator` study: the array's power budget (needs `[design.confirmation]` and
    /// `[design.flight]`).
    pub power: Option<DesignPowerSpec>,
    /// Most GPs of the slow-root refinement.
    #[serde(default = "default_refinements")]
    pub max_refinements: usize,
    /// Change of ln(velocity) between two refinements that ends it.
    #[serde(default = "default_refinement_tolerance")]
    pub refinement_tolerance: f64,
}

fn default_puff_time() -> crate::design::PuffTimeModel {
    crate::design::PuffTimeModel::QuasiSteady
}

fn default_true() -> bool {
    true
}

fn default_refinements() -> usize {
    50
}

fn default_refinement_tolerance() -> f64 {
    1e-9
}

/// `[design.flight]`: flight conditions (the paper's: 300 m/s, 10 m/s, 15 mm²/s).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignFlightSpec {
    /// Freestream velocity U∞, m/s.
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity ν, mm²/s (also used for the gas in the actuator).
    pub kinematic_viscosity_mm2_per_s: f64,
}

/// `[design.requirements]`: every requirement is optional; a missing one is not imposed.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignRequirementsSpec {
    /// ζ ≥ this (1: the Helmholtz condition, Eq. 20).
    pub min_damping_ratio: Option<f64>,
    /// Orifice diameter ≤ this many wall units ν/v* (paper: 40).
    pub max_orifice_diameter_wall_units: Option<f64>,
    /// Diaphragm diameter ≤ this many wall units (the array pitch; streak spacing 100).
    pub max_diaphragm_diameter_wall_units: Option<f64>,
    /// Kn = λ/(2R_o) ≤ this (continuum: 0.01).
    pub max_knudsen: Option<f64>,
    /// Orifice-to-cap area ratio (R_o/R_d)² ≤ this.
    pub max_area_ratio: Option<f64>,
    /// l ≥ this × R_o (fully developed flow).
    pub min_length_to_radius: Option<f64>,
    /// Puff time + diaphragm response time ≤ this many burst periods.
    pub max_response_time_burst_periods: Option<f64>,
    /// k_d of the diaphragm response time τ_d = k_d/ω₁ (radians of mode 1).
    pub diaphragm_response_radians: Option<f64>,
    /// Mode-1 frequency ≥ this many burst frequencies.
    pub min_mode1_frequency_burst_multiples: Option<f64>,
    /// Free centre deflection ≤ this × t_d (small-deflection plate theory).
    pub max_deflection_to_thickness: Option<f64>,
    /// Free mean deflection ≤ this × H (Eq. 29 is first order in w̄/H).
    pub max_compression: Option<f64>,
    /// Drive step E·t_p ≤ this, V.
    pub max_drive_voltage_v: Option<f64>,
}

/// `[design.bounds]`: fabrication bounds `[min, max]`, µm.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBoundsSpec {
    /// Orifice radius R_o, µm.
    pub orifice_radius_um: Option<[f64; 2]>,
    /// Orifice length l, µm.
    pub orifice_length_um: Option<[f64; 2]>,
    /// Cavity height H, µm.
    pub cavity_height_um: Option<[f64; 2]>,
    /// Diaphragm radius R_d, µm.
    pub diaphragm_radius_um: Option<[f64; 2]>,
    /// Diaphragm thickness t_d, µm.
    pub diaphragm_thickness_um: Option<[f64; 2]>,
}

/// `[design.helmholtz]`: fixed geometries whose orifice is chosen.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignHelmholtzSpec {
    /// Scales g of the pressure-jump device, µm (Fig. 7's list).
    pub g_um: Vec<f64>,
    /// Also the Crook et al. device.
    #[serde(default)]
    pub crook: bool,
    /// The numerical correction factor c of the velocity-optimal radius (Eq. 33).
    pub correction_factor: f64,
    /// Other values of c for which the Eq. 33 ratio is also reported (sensitivity).
    #[serde(default)]
    pub sensitivity_correction_factors: Vec<f64>,
}

/// `[design.pareto]`: the two sweeps.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignParetoSpec {
    /// Response-time bounds, burst periods.
    pub response_time_burst_periods: RangeSpec,
    /// Minimum damping ratios ζ_min.
    pub min_damping_ratio: RangeSpec,
}

/// `[design.verification]`: the coupled simulation of the optimum.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignVerificationSpec {
    /// Simulated time, multiples of the model's response time.
    pub duration_response_times: f64,
    /// Time steps per shortest time scale (default: grid.steps_per_period).
    pub steps_per_time_scale: Option<usize>,
    /// Inflow after the peak tolerated, as a fraction of the peak (numerical noise):
    /// no inflow means min Ū after the peak ≥ −this × Ū_peak.
    #[serde(default)]
    pub inflow_tolerance: f64,
    /// A full run lasts at least this many periods 2π/ω_n of Eq. 13 (the first inflow
    /// lobe of a barely oscillating cavity comes late).
    #[serde(default = "default_inflow_periods")]
    pub inflow_periods: f64,
    /// Most time steps of one coupled run (none: no limit); a design whose run would be
    /// longer is not simulated (a Pareto point stays unconfirmed with the reason).
    #[serde(default)]
    pub max_steps_per_run: Option<u64>,
}

fn default_inflow_periods() -> f64 {
    4.0
}

/// `[design.brute_force]`: the grid search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignBruteForceSpec {
    /// Log-spaced points per free variable and level.
    pub points_per_axis: usize,
    /// Zoom levels.
    pub levels: usize,
    /// Box width ratio between two levels.
    pub shrink: f64,
}

impl KindTable for DesignSpec {
    fn check(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        self.requirements.check(c);
        self.check_slip_knudsen(f, c);
        self.check_flight(c);
        self.bounds.check(c);
        c.count("design.max_refinements", self.max_refinements, 1, 10_000);
        c.positive(
            "design.refinement_tolerance",
            Some(self.refinement_tolerance),
        );
        if self.study != DesignStudy::HelmholtzOrifice {
            if f.drive.waveform != WaveformKind::Step || f.drive.field_v_per_um.is_none() {
                c.push(
                    "drive",
                    "a design study drives a pressure-jump actuator: waveform = \"step\" with field_v_per_um",
                );
            }
            if f.drive.amplitude_v.is_some() {
                c.push(
                    "drive.amplitude_v",
                    "the design scales the PZT, so the drive is a field (field_v_per_um), not a voltage",
                );
            }
        }
        self.check_helmholtz(c);
        self.check_pareto(c);
        if let Some(v) = &self.verification {
            v.check(c);
        }
        if let Some(bf) = &self.brute_force {
            bf.check(c, &self.bounds);
        }
        self.check_confirmation(c);
    }
}

impl DesignSpec {
    /// With a Maxwell-slip orifice (`device.orifice_slip`) the Knudsen bound may rise
    /// from the continuum 0.01 to first-order slip's validity
    /// ([`MAX_SLIP_KNUDSEN`](crate::model::orifice::slip::MAX_SLIP_KNUDSEN)), no further:
    /// beyond it the model the design optimises is not valid.
    fn check_slip_knudsen(&self, f: &ExperimentFile, c: &mut Checker<'_>) {
        use crate::model::orifice::slip::MAX_SLIP_KNUDSEN;
        if let Some(k) = self.requirements.max_knudsen
            && f.device.effective().orifice_slip.is_some()
            && k > MAX_SLIP_KNUDSEN
        {
            c.push(
                "design.requirements.max_knudsen",
                format!(
                    "is {k}; with device.orifice_slip it must be <= {MAX_SLIP_KNUDSEN} (first-order Maxwell slip holds in the slip regime, Kn < 0.1; beyond is the transition regime)"
                ),
            );
        }
    }

    /// `[design.confirmation]` needs `[design.verification]`; `[design.power]` needs the
    /// confirmation and belongs to the `actuator` study.
    fn check_confirmation(&self, c: &mut Checker<'_>) {
        if let Some(conf) = &self.confirmation {
            conf.check(c);
            if self.verification.is_none() {
                c.push(
                    "design.confirmation",
                    "the sequential GP simulates: it needs a [design.verification] table",
                );
            }
            if conf.local_search_step.is_some() && self.study != DesignStudy::Actuator {
                c.push(
                    "design.confirmation.local_search_step",
                    "only study = \"actuator\" runs the local search",
                );
            }
            if conf.compare_max_knudsen.is_some() && self.study != DesignStudy::Actuator {
                c.push(
                    "design.confirmation.compare_max_knudsen",
                    "only study = \"actuator\" runs the Knudsen-bound comparison",
                );
            }
        }
        if self.power.is_some() {
            if self.study != DesignStudy::Actuator {
                c.push(
                    "design.power",
                    "only study = \"actuator\" takes a [design.power] table",
                );
            } else if self.confirmation.is_none() {
                c.push(
                    "design.power",
                    "[design.power] works on the confirmed design: it needs [design.confirmation]",
                );
            }
        }
        if self.power.is_some() && self.flight.is_none() {
            c.push(
                "design.power",
                "the power budget compares with the drag at the flight conditions: it needs [design.flight]",
            );
        }
    }

    /// `[design.flight]`: needed by requirements in wall units or burst periods.
    fn check_flight(&self, c: &mut Checker<'_>) {
        let r = &self.requirements;
        let wall_units = r.max_orifice_diameter_wall_units.is_some()
            || r.max_diaphragm_diameter_wall_units.is_some()
            || r.max_response_time_burst_periods.is_some()
            || r.min_mode1_frequency_burst_multiples.is_some();
        match &self.flight {
            Some(fl) => {
                c.positive(
                    "design.flight.freestream_velocity",
                    Some(fl.freestream_velocity),
                );
                c.positive(
                    "design.flight.friction_velocity",
                    Some(fl.friction_velocity),
                );
                c.positive(
                    "design.flight.kinematic_viscosity_mm2_per_s",
                    Some(fl.kinematic_viscosity_mm2_per_s),
                );
            }
            None if wall_units => c.push(
                "design.flight",
                "requirements in wall units or burst periods need a [design.flight] table",
            ),
            None => {}
        }
        if r.max_response_time_burst_periods.is_some() && r.diaphragm_response_radians.is_none() {
            c.push(
                "design.requirements.diaphragm_response_radians",
                "the response-time requirement needs the diaphragm's k_d (tau_d = k_d/omega_1)",
            );
        }
    }

    /// `[design.helmholtz]`: required by, and only taken by, `helmholtz_orifice`.
    fn check_helmholtz(&self, c: &mut Checker<'_>) {
        let min_damping_ratio = self.requirements.min_damping_ratio;
        let table = self.helmholtz.as_ref();
        self.sub_table(
            c,
            ("helmholtz", DesignStudy::HelmholtzOrifice),
            table,
            |h, c| {
                if h.g_um.is_empty() && !h.crook {
                    c.push(
                        "design.helmholtz.g_um",
                        "list at least one scale (or crook = true)",
                    );
                }
                c.all_positive("design.helmholtz.g_um", &h.g_um);
                c.positive(
                    "design.helmholtz.correction_factor",
                    Some(h.correction_factor),
                );
                if min_damping_ratio.is_none() {
                    c.push(
                        "design.requirements.min_damping_ratio",
                        "the Helmholtz-limited orifice needs min_damping_ratio (1 = Eq. 20)",
                    );
                }
            },
        );
    }

    /// `[design.pareto]`: required by, and only taken by, `pareto`.
    fn check_pareto(&self, c: &mut Checker<'_>) {
        let table = self.pareto.as_ref();
        self.sub_table(c, ("pareto", DesignStudy::Pareto), table, |p, c| {
            p.response_time_burst_periods.check(
                c,
                "design.pareto.response_time_burst_periods",
                1e-6,
                1e6,
            );
            p.min_damping_ratio
                .check(c, "design.pareto.min_damping_ratio", 1e-6, 1e6);
        });
    }

    /// A `[design.<name>]` sub-table that `study` needs and no other study takes,
    /// checked by `check` when it is there.
    fn sub_table<T>(
        &self,
        c: &mut Checker<'_>,
        (name, study): (&str, DesignStudy),
        table: Option<&T>,
        check: impl FnOnce(&T, &mut Checker<'_>),
    ) {
        let study_name = match study {
            DesignStudy::HelmholtzOrifice => "helmholtz_orifice",
            DesignStudy::Actuator => "actuator",
            DesignStudy::Pareto => "pareto",
        };
        match (self.study == study, table) {
            (true, None) => c.push(
                format!("design.{name}"),
                format!("study = \"{study_name}\" needs a [design.{name}] table"),
            ),
            (true, Some(table)) => check(table, c),
            (false, Some(_)) => c.push(
                format!("design.{name}"),
                format!("only study = \"{study_name}\" takes a [design.{name}] table"),
            ),
            (false, None) => {}
        }
    }
}

impl DesignRequirementsSpec {
    /// Every requirement given is positive; ratios of sizes lie in (0, 1).
    fn check(&self, c: &mut Checker<'_>) {
        let r = self;
        for (name, v) in [
            ("min_damping_ratio", r.min_damping_ratio),
            (
                "max_orifice_diameter_wall_units",
                r.max_orifice_diameter_wall_units,
            ),
            (
                "max_diaphragm_diameter_wall_units",
                r.max_diaphragm_diameter_wall_units,
            ),
            ("max_knudsen", r.max_knudsen),
            ("min_length_to_radius", r.min_length_to_radius),
            (
                "max_response_time_burst_periods",
                r.max_response_time_burst_periods,
            ),
            ("diaphragm_response_radians", r.diaphragm_response_radians),
            (
                "min_mode1_frequency_burst_multiples",
                r.min_mode1_frequency_burst_multiples,
            ),
            ("max_deflection_to_thickness", r.max_deflection_to_thickness),
            ("max_drive_voltage_v", r.max_drive_voltage_v),
        ] {
            c.positive(&format!("design.requirements.{name}"), v);
        }
        for (name, v) in [
            ("max_area_ratio", r.max_area_ratio),
            ("max_compression", r.max_compression),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v > 0.0 && v < 1.0)
            {
                c.push(
                    format!("design.requirements.{name}"),
                    format!("is {v}; must be in (0, 1)"),
                );
            }
        }
    }
}

impl DesignBoundsSpec {
    /// The bounds as `(name, [min, max])`, in declaration order.
    fn named(&self) -> [(&'static str, Option<[f64; 2]>); 5] {
        [
            ("orifice_radius_um", self.orifice_radius_um),
            ("orifice_length_um", self.orifice_length_um),
            ("cavity_height_um", self.cavity_height_um),
            ("diaphragm_radius_um", self.diaphragm_radius_um),
            ("diaphragm_thickness_um", self.diaphragm_thickness_um),
        ]
    }

    /// Every bound given is `[min, max]` with 0 < min < max.
    fn check(&self, c: &mut Checker<'_>) {
        for (name, v) in self.named() {
            if let Some([lo, hi]) = v
                && !(lo.is_finite() && hi.is_finite() && lo > 0.0 && lo < hi)
            {
                c.push(
                    format!("design.bounds.{name}"),
                    format!("is [{lo}, {hi}]; must be [min, max] with 0 < min < max"),
                );
            }
        }
    }
}

impl DesignVerificationSpec {
    /// A positive duration, a sensible step count, a non-negative tolerance.
    fn check(&self, c: &mut Checker<'_>) {
        let v = self;
        c.positive(
            "design.verification.duration_response_times",
            Some(v.duration_response_times),
        );
        if let Some(n) = v.steps_per_time_scale {
            c.count("design.verification.steps_per_time_scale", n, 10, 1_000_000);
        }
        c.non_negative(
            "design.verification.inflow_tolerance",
            Some(v.inflow_tolerance),
        );
        c.within(
            "design.verification.inflow_periods",
            Some(v.inflow_periods),
            0.0,
            1000.0,
            " (periods of Eq. 13)",
        );
        if let Some(n) = v.max_steps_per_run {
            c.count(
                "design.verification.max_steps_per_run",
                usize::try_from(n).unwrap_or(usize::MAX),
                1_000,
                10_000_000_000,
            );
        }
    }
}

impl DesignBruteForceSpec {
    /// A grid of sensible size, a zoom in (0, 1), and bounds on every size to grid.
    fn check(&self, c: &mut Checker<'_>, bounds: &DesignBoundsSpec) {
        let bf = self;
        c.count(
            "design.brute_force.points_per_axis",
            bf.points_per_axis,
            2,
            200,
        );
        c.count("design.brute_force.levels", bf.levels, 1, 1000);
        if !(bf.shrink > 0.0 && bf.shrink < 1.0) {
            c.push(
                "design.brute_force.shrink",
                format!("is {}; must be in (0, 1)", bf.shrink),
            );
        }
        let missing: Vec<&str> = bounds
            .named()
            .iter()
            .filter(|(_, v)| v.is_none())
            .map(|(n, _)| *n)
            .collect();
        if !missing.is_empty() {
            c.push(
                "design.bounds",
                format!(
                    "the brute-force grid needs bounds on every size; missing: {}",
                    missing.join(", ")
                ),
            );
        }
    }
}
