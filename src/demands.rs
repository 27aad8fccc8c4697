//! Flight-scale demands of targeted turbulence control (paper section "Demands of
//! Targeted Control"), computed from the flight conditions in wall units, and the
//! Knudsen-number check of Eq. 6.
//!
//! # The burst period: what the paper's numbers imply
//! The paper states f⁺ = 0.04, f = 260 kHz, "approximately 25 µs" between bursts and
//! "almost 20 billion" actuations per second per m². These are not all consistent with
//! f⁺ = fν/v*² for a cyclic frequency f in Hz:
//!
//! * f⁺v*²/ν = 0.04·(10 m/s)²/(15 mm²/s) = 266 667 s⁻¹ (the paper's "260 kHz").
//! * Read as cycles per second, the period is 1/f = 3.75 µs (T⁺ = 1/f⁺ = 25 wall time
//!   units) and 4.44 million devices firing every 10 periods give 1.2 × 10¹¹ actuations/s:
//!   neither the paper's 25 µs nor its 20 billion.
//! * Read as an angular frequency, ω = 266 667 rad/s, the period is 2π/ω = 23.6 µs
//!   ("approximately 25 µs") and the actuation rate is 1.9 × 10¹⁰/s ("almost 20 billion").
//!
//! Only the angular reading reproduces all three stated numbers, so [`demands`] uses it:
//! [`TargetingAssumptions::burst_angular_frequency_wall_units`] = ω⁺ = ων/v*² = 0.04. The
//! literal "25" is 1/f⁺ = 25 wall time units, which also matches the paper's figure if
//! wall units were mistaken for microseconds; [`Demands::burst_period_cyclic_reading`]
//! keeps the cyclic reading (3.75 µs) for comparison.

use crate::error::{Result, require_positive};
use crate::model::air::Air;
use std::f64::consts::PI;

/// Upper Knudsen number of the continuum regime (Eq. 6 discussion): Kn < 0.01.
pub const CONTINUUM_KNUDSEN_LIMIT: f64 = 0.01;
/// Upper Knudsen number of the slip regime: 0.01 ≤ Kn < 0.1.
pub const SLIP_KNUDSEN_LIMIT: f64 = 0.1;
/// Upper Knudsen number of the transition regime: 0.1 ≤ Kn < 3; free-molecular above.
pub const TRANSITION_KNUDSEN_LIMIT: f64 = 3.0;

/// Flow conditions at the wall of an aircraft at cruise.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FlightConditions {
    /// Freestream velocity U∞, m/s (context only: the demands scale with wall units).
    pub freestream_velocity: f64,
    /// Friction velocity v*, m/s.
    pub friction_velocity: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
}

impl FlightConditions {
    /// The paper's flight-scale conditions: U∞ = 300 m/s, v* = 10 m/s, ν = 15 mm²/s.
    pub const PAPER: FlightConditions = FlightConditions {
        freestream_velocity: 300.0,
        friction_velocity: 10.0,
        kinematic_viscosity: 15e-6,
    };

    /// Checks every field is finite and positive.
    pub fn validate(&self) -> Result<()> {
        require_positive("freestream_velocity", self.freestream_velocity)?;
        require_positive("friction_velocity", self.friction_velocity)?;
        require_positive("kinematic_viscosity", self.kinematic_viscosity)?;
        Ok(())
    }
}

impl Default for FlightConditions {
    fn default() -> Self {
        FlightConditions::PAPER
    }
}

/// The wall-unit rules of targeted control that turn flight conditions into demands.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TargetingAssumptions {
    /// Mean spanwise streak spacing in wall units (paper: 100).
    pub streak_spacing_wall_units: f64,
    /// Streak length as a multiple of the spacing (paper: 10).
    pub streak_length_per_spacing: f64,
    /// Largest orifice diameter that targets single streaks, in wall units (paper: 40).
    pub max_orifice_diameter_wall_units: f64,
    /// Burst angular frequency in wall units, ω⁺ = ων/v*² (paper's "f⁺ = 0.04"; see the
    /// module doc for why it is taken as angular).
    pub burst_angular_frequency_wall_units: f64,
    /// Burst periods between two firings of one device (paper: 10).
    pub burst_periods_per_actuation: f64,
}

impl TargetingAssumptions {
    /// The paper's rules.
    pub const PAPER: TargetingAssumptions = TargetingAssumptions {
        streak_spacing_wall_units: 100.0,
        streak_length_per_spacing: 10.0,
        max_orifice_diameter_wall_units: 40.0,
        burst_angular_frequency_wall_units: 0.04,
        burst_periods_per_actuation: 10.0,
    };

    /// Checks every field is finite and positive.
    pub fn validate(&self) -> Result<()> {
        require_positive("streak_spacing_wall_units", self.streak_spacing_wall_units)?;
        require_positive("streak_length_per_spacing", self.streak_length_per_spacing)?;
        require_positive(
            "max_orifice_diameter_wall_units",
            self.max_orifice_diameter_wall_units,
        )?;
        require_positive(
            "burst_angular_frequency_wall_units",
            self.burst_angular_frequency_wall_units,
        )?;
        require_positive(
            "burst_periods_per_actuation",
            self.burst_periods_per_actuation,
        )?;
        Ok(())
    }
}

impl Default for TargetingAssumptions {
    fn default() -> Self {
        TargetingAssumptions::PAPER
    }
}

/// What targeted control asks of an actuator array (SI units).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Demands {
    /// Wall unit ν/v*, m (paper: 1.5 µm).
    pub wall_unit: f64,
    /// Wall time unit ν/v*², s.
    pub wall_time_unit: f64,
    /// Mean spanwise streak spacing, m (paper: 150 µm).
    pub streak_spacing: f64,
    /// Streak length, m (paper: 1.5 mm).
    pub streak_length: f64,
    /// Largest orifice diameter, m (paper: 60 µm).
    pub max_orifice_diameter: f64,
    /// Burst angular frequency ω = ω⁺v*²/ν, rad/s (paper's "f = 260 kHz").
    pub burst_angular_frequency: f64,
    /// Burst frequency ω/(2π), Hz.
    pub burst_frequency_hz: f64,
    /// Mean time between bursts 2π/ω, s (paper: "approximately 25 µs"; 23.6 µs here).
    pub burst_period: f64,
    /// Burst period in wall time units, 2π/ω⁺.
    pub burst_period_wall_units: f64,
    /// The period if "f⁺ = 0.04" were a cyclic frequency, ν/(f⁺v*²), s (3.75 µs): kept for
    /// comparison, it matches neither the paper's 25 µs nor its 20 billion actuations.
    pub burst_period_cyclic_reading: f64,
    /// Devices per m² at spanwise pitch = streak spacing and streamwise pitch = streak
    /// length, 1/m² (paper: "in excess of four million").
    pub devices_per_square_metre: f64,
    /// Firings per second of one device (one every `burst_periods_per_actuation`), 1/s.
    pub actuations_per_second_per_device: f64,
    /// Firings per second of the 1 m² array, 1/(s·m²) (paper: "almost 20 billion").
    pub actuations_per_second_per_square_metre: f64,
}

/// Computes the demands of targeted control from flight conditions and targeting rules.
pub fn demands(flight: &FlightConditions, rules: &TargetingAssumptions) -> Result<Demands> {
    flight.validate()?;
    rules.validate()?;
    let v_star = flight.friction_velocity;
    let wall_unit = flight.kinematic_viscosity / v_star;
    let wall_time_unit = wall_unit / v_star;
    let streak_spacing = rules.streak_spacing_wall_units * wall_unit;
    let streak_length = rules.streak_length_per_spacing * streak_spacing;
    let burst_angular_frequency = rules.burst_angular_frequency_wall_units / wall_time_unit;
    let burst_period = 2.0 * PI / burst_angular_frequency;
    let devices_per_square_metre = 1.0 / (streak_spacing * streak_length);
    let actuations_per_second_per_device = 1.0 / (rules.burst_periods_per_actuation * burst_period);
    Ok(Demands {
        wall_unit,
        wall_time_unit,
        streak_spacing,
        streak_length,
        max_orifice_diameter: rules.max_orifice_diameter_wall_units * wall_unit,
        burst_angular_frequency,
        burst_frequency_hz: burst_angular_frequency / (2.0 * PI),
        burst_period,
        burst_period_wall_units: burst_period / wall_time_unit,
        burst_period_cyclic_reading: wall_time_unit / rules.burst_angular_frequency_wall_units,
        devices_per_square_metre,
        actuations_per_second_per_device,
        actuations_per_second_per_square_metre: devices_per_square_metre
            * actuations_per_second_per_device,
    })
}

/// The demands with the paper's targeting rules ([`TargetingAssumptions::PAPER`]).
pub fn flight_demands(flight: &FlightConditions) -> Result<Demands> {
    demands(flight, &TargetingAssumptions::PAPER)
}

/// Gas-rarefaction regime of a flow (classification after Eq. 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FlowRegime {
    /// Kn < 0.01: Navier–Stokes with no slip holds.
    Continuum,
    /// 0.01 ≤ Kn < 0.1: wall slip (Maxwell, Smoluchowski conditions).
    Slip,
    /// 0.1 ≤ Kn < 3: transition.
    Transition,
    /// Kn ≥ 3: free-molecular flow.
    FreeMolecular,
}

impl FlowRegime {
    /// Classifies a Knudsen number; a boundary value belongs to the more rarefied regime.
    pub fn from_knudsen(knudsen_number: f64) -> Result<Self> {
        let kn = require_positive("knudsen_number", knudsen_number)?;
        Ok(if kn < CONTINUUM_KNUDSEN_LIMIT {
            FlowRegime::Continuum
        } else if kn < SLIP_KNUDSEN_LIMIT {
            FlowRegime::Slip
        } else if kn < TRANSITION_KNUDSEN_LIMIT {
            FlowRegime::Transition
        } else {
            FlowRegime::FreeMolecular
        })
    }
}

/// Eq. 6: Knudsen number Kn = λ/L with L the orifice diameter, dimensionless.
pub fn knudsen_number(air: &Air, orifice_diameter: f64) -> Result<f64> {
    air.validate()?;
    Ok(air.mean_free_path / require_positive("orifice_diameter", orifice_diameter)?)
}

/// Eq. 6 and the regimes after it: the rarefaction regime of an orifice of this diameter.
pub fn orifice_flow_regime(air: &Air, orifice_diameter: f64) -> Result<FlowRegime> {
    FlowRegime::from_knudsen(knudsen_number(air, orifice_diameter)?)
}
