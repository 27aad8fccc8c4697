//! The paper's analytic theory of the cavity–orifice system (Eqs. 13–33).
//!
//! Pure functions of SI values. Each one cites the equation of Lockerby & Carpenter it
//! implements. The gas enters as [`Air`] (ν = `kinematic_viscosity`, kT = [`Air::kt`],
//! ρ_a = `ambient_density`, P_a = `ambient_pressure`). The cavity volume V is an input;
//! the paper's devices use V = πR_d²H ([`cylindrical_cavity_volume`]).
//!
//! Every function that takes a size validates it and returns [`Result`]: a non-finite or
//! non-positive size gives [`ModelError::InvalidParameter`] naming the parameter
//! (`orifice_radius`, `orifice_length`, `cavity_volume`, …). The only infallible items
//! are the fixed numbers ([`optimum_to_threshold_radius_ratio`] and the scaling
//! exponents), which take no input.
//!
//! # Two inertias
//! Eq. 13 (and with it Eqs. 24 and 27) is the plug-flow Helmholtz frequency
//! ω = √(πR_o²kT/(lV)). Eqs. 14–21 assume a parabolic profile, whose inertia is 4/3 of the
//! plug's, so the undamped frequency of the oscillator of Eq. 17 is
//! ω_n = √(3πR_o²kT/(4lV)) = √(3/4)·ω. That is why the damped frequency α of Eq. 21 tends
//! to √(3/4) times Eq. 13 for a large orifice, and why the ratio of Eq. 27 to Eq. 20 is
//! (64/12)^(1/6) and not a round number.
//!
//! # The oscillator of Eq. 17
//! Eq. 17 reads P̈ + 2λṖ + ω_n²(P − P_a) = 0 with λ = 3ν/R_o² and ω_n as above. Its
//! damping ratio is ζ = λ/ω_n; ζ = 1 is exactly the Helmholtz condition, Eq. 20.

use crate::error::{ModelError, Result, require_non_negative, require_positive};
use crate::model::air::Air;
use std::f64::consts::PI;

/// The paper's correction factor c of Eq. 27 and Eqs. 32–33: the numerical optimum orifice
/// radius is 1.14 times Eq. 27 at every scale g (Fig. 7).
pub const PAPER_CORRECTION_FACTOR: f64 = 1.14;

/// Relative tolerance on the damping ratio within which a system counts as critically
/// damped: |ζ − 1| ≤ this.
pub const CRITICAL_DAMPING_TOLERANCE: f64 = 1e-9;

/// Eq. 28: exponent of the pressure jump ΔP in Ū_opt ∝ ΔP (V/l²)^(1/3).
pub const OPTIMAL_VELOCITY_PRESSURE_JUMP_EXPONENT: f64 = 1.0;
/// Eq. 28: exponent of the cavity volume V in Ū_opt.
pub const OPTIMAL_VELOCITY_CAVITY_VOLUME_EXPONENT: f64 = 1.0 / 3.0;
/// Eqs. 28 and 30: exponent of the orifice length l in Ū_opt.
pub const OPTIMAL_VELOCITY_ORIFICE_LENGTH_EXPONENT: f64 = -2.0 / 3.0;
/// Eq. 30: exponent of the mean diaphragm deflection w̄_max in Ū_opt ∝ w̄ (R_d/(lH))^(2/3).
pub const OPTIMAL_VELOCITY_DEFLECTION_EXPONENT: f64 = 1.0;
/// Eq. 30: exponent of the diaphragm radius R_d in Ū_opt.
pub const OPTIMAL_VELOCITY_DIAPHRAGM_RADIUS_EXPONENT: f64 = 2.0 / 3.0;
/// Eq. 30: exponent of the cavity height H in Ū_opt.
pub const OPTIMAL_VELOCITY_CAVITY_HEIGHT_EXPONENT: f64 = -2.0 / 3.0;
/// Eq. 31: Ū_opt ∝ g^(1/3) when every length scales with g and w̄_max ∝ g.
pub const OPTIMAL_VELOCITY_SCALE_EXPONENT: f64 = 1.0 / 3.0;
/// Eqs. 20 and 27: R ∝ (lV)^(1/6) ∝ g^(4/6), so the threshold and optimal orifice radii
/// grow as g^(2/3), not as g.
pub const ORIFICE_RADIUS_SCALE_EXPONENT: f64 = 2.0 / 3.0;

/// Roots of Eq. 19 are complex: the real part an oscillation frequency (rad/s), the
/// imaginary part a decay rate (1/s) for P ∝ e^{iωt}.
pub use crate::complex::Complex;

/// How the cavity pressure of Eq. 17 returns to ambient.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum HelmholtzRegime {
    /// ζ > 1: both roots of Eq. 19 purely imaginary; a single puff, no inflow.
    Overdamped,
    /// ζ = 1 (within [`CRITICAL_DAMPING_TOLERANCE`]): the Helmholtz threshold, Eq. 20.
    CriticallyDamped,
    /// ζ < 1: the roots have a real part; Helmholtz oscillation (Eq. 21).
    Oscillating,
}

impl HelmholtzRegime {
    /// Classifies a damping ratio ζ (see [`damping_ratio`]).
    #[inline]
    pub fn from_damping_ratio(damping_ratio: f64) -> Result<Self> {
        let zeta = require_positive("damping_ratio", damping_ratio)?;
        Ok(if (zeta - 1.0).abs() <= CRITICAL_DAMPING_TOLERANCE {
            HelmholtzRegime::CriticallyDamped
        } else if zeta > 1.0 {
            HelmholtzRegime::Overdamped
        } else {
            HelmholtzRegime::Oscillating
        })
    }
}

/// Frequency and decay rate of Helmholtz oscillation (Eq. 21).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DampedOscillation {
    /// Damped Helmholtz angular frequency α, rad/s.
    pub angular_frequency: f64,
    /// Decay rate λ = 3ν/R_o², 1/s (pressure amplitude ∝ e^{−λt}).
    pub decay_rate: f64,
}

/// Checks the gas and the three sizes that Eqs. 13–21 share.
fn check_cavity(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<()> {
    air.validate()?;
    require_positive("orifice_radius", orifice_radius)?;
    require_positive("orifice_length", orifice_length)?;
    require_positive("cavity_volume", cavity_volume)?;
    Ok(())
}

/// Volume of a cylindrical cavity, V = πR_d²H, m³ (the paper's devices).
pub fn cylindrical_cavity_volume(diaphragm_radius: f64, cavity_height: f64) -> Result<f64> {
    require_positive("diaphragm_radius", diaphragm_radius)?;
    require_positive("cavity_height", cavity_height)?;
    Ok(PI * diaphragm_radius * diaphragm_radius * cavity_height)
}

/// Eq. 13: inviscid (plug-flow) Helmholtz angular frequency ω = √(πR_o²kT/(lV)), rad/s.
pub fn helmholtz_angular_frequency(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    check_cavity(air, orifice_radius, orifice_length, cavity_volume)?;
    Ok((PI * orifice_radius * orifice_radius * air.kt() / (orifice_length * cavity_volume)).sqrt())
}

/// Eq. 13 in Hz: ω/(2π).
pub fn helmholtz_frequency_hz(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    Ok(
        helmholtz_angular_frequency(air, orifice_radius, orifice_length, cavity_volume)?
            / (2.0 * PI),
    )
}

/// Eq. 17: undamped angular frequency of the parabolic-profile oscillator,
/// ω_n = √(3πR_o²kT/(4lV)) = √(3/4)·(Eq. 13), rad/s.
pub fn orifice_oscillator_natural_frequency(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    check_cavity(air, orifice_radius, orifice_length, cavity_volume)?;
    let stiffness = 3.0 * PI * orifice_radius * orifice_radius * air.kt()
        / (4.0 * orifice_length * cavity_volume);
    Ok(stiffness.sqrt())
}

/// Eqs. 17 and 21: viscous decay rate λ = 3ν/R_o², 1/s (half the damping coefficient 6ν/R_o²
/// of Eq. 17). Defined at any radius; it is the decay rate of Eq. 21 only when oscillating.
pub fn viscous_decay_rate(air: &Air, orifice_radius: f64) -> Result<f64> {
    air.validate()?;
    require_positive("orifice_radius", orifice_radius)?;
    Ok(3.0 * air.kinematic_viscosity / (orifice_radius * orifice_radius))
}

/// Eq. 17: damping ratio ζ = (3ν/R_o²)/√(3πR_o²kT/(4lV)), dimensionless.
///
/// ζ = 1 is Eq. 20's threshold: squaring, 9ν²/R_o⁴ = 3πR_o²kT/(4lV) ⇔ R_o⁶ = 12ν²lV/(πkT).
pub fn damping_ratio(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    let natural =
        orifice_oscillator_natural_frequency(air, orifice_radius, orifice_length, cavity_volume)?;
    Ok(viscous_decay_rate(air, orifice_radius)? / natural)
}

/// Eqs. 17/19: whether the cavity pressure oscillates (Helmholtz condition, Eq. 20).
pub fn helmholtz_regime(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<HelmholtzRegime> {
    HelmholtzRegime::from_damping_ratio(damping_ratio(
        air,
        orifice_radius,
        orifice_length,
        cavity_volume,
    )?)
}

/// Eq. 19: the two roots ω of the auxiliary equation ω² − (6ν/R_o²)iω − 3πR_o²kT/(4lV) = 0,
/// for P_c − P_a ∝ e^{iωt}; ω = iλ ± √(ω_n² − λ²).
///
/// Oscillating: `[α + iλ, −α + iλ]`. Overdamped: both purely imaginary,
/// `[i(λ + s), i(λ − s)]` with s = √(λ² − ω_n²); the second is the slow (puff) root.
/// Critically damped: both iλ. Every root has Im ω > 0 (decay).
pub fn auxiliary_equation_roots(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<[Complex; 2]> {
    let natural =
        orifice_oscillator_natural_frequency(air, orifice_radius, orifice_length, cavity_volume)?;
    let decay = viscous_decay_rate(air, orifice_radius)?;
    auxiliary_roots(natural, decay)
}

/// Eq. 19's roots ([`auxiliary_equation_roots`]) from ω_n (Eq. 17) and λ = 3ν/R_o², for a
/// caller that holds both already (the design evaluation of every grid point).
#[inline]
pub(crate) fn auxiliary_roots(natural: f64, decay: f64) -> Result<[Complex; 2]> {
    let regime = HelmholtzRegime::from_damping_ratio(decay / natural)?;
    let root = |re, im| Complex { re, im };
    Ok(match regime {
        HelmholtzRegime::Oscillating => {
            let alpha = ((natural - decay) * (natural + decay)).sqrt();
            [root(alpha, decay), root(-alpha, decay)]
        }
        HelmholtzRegime::CriticallyDamped => [root(0.0, decay), root(0.0, decay)],
        HelmholtzRegime::Overdamped => {
            let split = ((decay - natural) * (decay + natural)).sqrt();
            // λ − s written as ω_n²/(λ + s) to avoid cancellation when ζ ≫ 1.
            [
                root(0.0, decay + split),
                root(0.0, natural * natural / (decay + split)),
            ]
        }
    })
}

/// Eq. 17: time constant of the slow exponential (the puff) when not oscillating,
/// τ = 1/(λ − √(λ² − ω_n²)), s; `None` when oscillating (ζ < 1).
///
/// For ζ ≫ 1 it tends to 2λ/ω_n² = 8νlV/(πR_o⁴kT), the quasi-steady Poiseuille emptying
/// time of the cavity (Eq. 26's flow draining Eq. 16's pressure).
pub fn puff_time_constant(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<Option<f64>> {
    let roots = auxiliary_equation_roots(air, orifice_radius, orifice_length, cavity_volume)?;
    Ok(slow_root_time_constant(&roots))
}

/// Eq. 17's puff time constant ([`puff_time_constant`]) from Eq. 19's roots.
#[inline]
pub(crate) fn slow_root_time_constant([_, slow]: &[Complex; 2]) -> Option<f64> {
    // The roots are purely imaginary exactly when the system is not oscillating.
    (slow.re == 0.0).then(|| 1.0 / slow.im)
}

/// Eq. 20: the Helmholtz threshold radius R = (12ν²lV/(πkT))^(1/6), m. Helmholtz
/// oscillation occurs for R_o above it.
pub fn helmholtz_threshold_radius(
    air: &Air,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    sixth_root_radius(air, 12.0, orifice_length, cavity_volume)
}

/// Eq. 32: the Helmholtz condition with a factor c, c·(12ν²lV/(πkT))^(1/6), m.
///
/// The paper places c on the threshold in Eq. 32 but on the optimum in Eq. 33; this
/// function is the Eq. 32 form. Eq. 20 is c = 1.
pub fn helmholtz_threshold_radius_with_factor(
    air: &Air,
    orifice_length: f64,
    cavity_volume: f64,
    correction_factor: f64,
) -> Result<f64> {
    let c = require_positive("correction_factor", correction_factor)?;
    Ok(c * helmholtz_threshold_radius(air, orifice_length, cavity_volume)?)
}

/// (Nν²lV/(πkT))^(1/6): the common form of Eqs. 20 and 27.
fn sixth_root_radius(
    air: &Air,
    numeral: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<f64> {
    air.validate()?;
    require_positive("orifice_length", orifice_length)?;
    require_positive("cavity_volume", cavity_volume)?;
    let nu = air.kinematic_viscosity;
    Ok((numeral * nu * nu * orifice_length * cavity_volume / (PI * air.kt())).powf(1.0 / 6.0))
}

/// Eq. 21: damped Helmholtz frequency α = √(3πR_o²kT/(4lV) − 9ν²/R_o⁴) (rad/s) and decay
/// rate λ = 3ν/R_o² (1/s); `None` unless the Helmholtz condition (Eq. 20) holds strictly.
pub fn damped_helmholtz_oscillation(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
) -> Result<Option<DampedOscillation>> {
    let [first, _] = auxiliary_equation_roots(air, orifice_radius, orifice_length, cavity_volume)?;
    Ok((first.re > 0.0).then_some(DampedOscillation {
        angular_frequency: first.re,
        decay_rate: first.im,
    }))
}

/// Eq. 25: quasi-steady Poiseuille mean velocity Ū = ΠR_o²/(8ρ_aν), m/s, for a pressure
/// gradient Π = ΔP/l (Pa/m, ≥ 0).
pub fn quasi_steady_poiseuille_velocity(
    air: &Air,
    orifice_radius: f64,
    pressure_gradient: f64,
) -> Result<f64> {
    air.validate()?;
    require_positive("orifice_radius", orifice_radius)?;
    require_non_negative("pressure_gradient", pressure_gradient)?;
    Ok(pressure_gradient * orifice_radius * orifice_radius
        / (8.0 * air.ambient_density * air.kinematic_viscosity))
}

/// Eq. 24: inviscid peak mean velocity Ū_max = ΔP/(ρ_a ω l), m/s, with ω of Eq. 13.
pub fn inviscid_peak_velocity(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    cavity_volume: f64,
    pressure_jump: f64,
) -> Result<f64> {
    let omega = helmholtz_angular_frequency(air, orifice_radius, orifice_length, cavity_volume)?;
    require_non_negative("pressure_jump", pressure_jump)?;
    Ok(pressure_jump / (air.ambient_density * omega * orifice_length))
}

/// Eq. 26: viscous peak mean velocity Ū_max = R_o²ΔP/(8ρ_aνl), m/s (Eq. 25 with Π = ΔP/l).
pub fn viscous_peak_velocity(
    air: &Air,
    orifice_radius: f64,
    orifice_length: f64,
    pressure_jump: f64,
) -> Result<f64> {
    require_positive("orifice_length", orifice_length)?;
    require_non_negative("pressure_jump", pressure_jump)?;
    quasi_steady_poiseuille_velocity(air, orifice_radius, pressure_jump / orifice_length)
}

/// Eq. 27: optimal orifice radius R_opt = (64ν²lV/(πkT))^(1/6), m.
///
/// It is where Eqs. 24 and 26 agree: ΔP/(ρ_a ω l) = R²ΔP/(8ρ_aνl) ⇔ ωR² = 8ν; with
/// ω² = πR²kT/(lV) (Eq. 13), squaring gives πR⁶kT/(lV) = 64ν², i.e. R⁶ = 64ν²lV/(πkT).
/// Below it Eq. 26 is the smaller (viscosity limits), above it Eq. 24 (ωR² grows as R³).
pub fn optimal_orifice_radius(air: &Air, orifice_length: f64, cavity_volume: f64) -> Result<f64> {
    sixth_root_radius(air, 64.0, orifice_length, cavity_volume)
}

/// Eq. 27 with the correction factor c: c·(64ν²lV/(πkT))^(1/6), m. The paper's numerical
/// optimum is c = [`PAPER_CORRECTION_FACTOR`] = 1.14.
pub fn optimal_orifice_radius_with_factor(
    air: &Air,
    orifice_length: f64,
    cavity_volume: f64,
    correction_factor: f64,
) -> Result<f64> {
    let c = require_positive("correction_factor", correction_factor)?;
    Ok(c * optimal_orifice_radius(air, orifice_length, cavity_volume)?)
}

/// Eq. 29: pressure jump of an instantaneously deflected diaphragm, ΔP = P_a w̄_max/H, Pa
/// (the isothermal compression P_a H/(H − w̄) − P_a to first order in w̄/H).
///
/// `mean_deflection` w̄_max must be ≥ 0 and below `cavity_height` H.
pub fn pressure_jump(air: &Air, mean_deflection: f64, cavity_height: f64) -> Result<f64> {
    air.validate()?;
    let height = require_positive("cavity_height", cavity_height)?;
    let deflection = require_non_negative("mean_deflection", mean_deflection)?;
    if deflection >= height {
        return Err(ModelError::InvalidParameter {
            name: "mean_deflection",
            value: deflection,
            allowed: format!(">= 0 and < cavity_height ({height:e} m)"),
        });
    }
    Ok(air.ambient_pressure * deflection / height)
}

/// Eq. 28 in concrete form: Eq. 26 evaluated at R_opt of Eq. 27, m/s. It equals
/// Ū_opt = (ΔP/(2ρ_a))·(V/(πkTνl²))^(1/3) ∝ ΔP (V/l²)^(1/3).
pub fn optimal_peak_velocity(
    air: &Air,
    orifice_length: f64,
    cavity_volume: f64,
    pressure_jump: f64,
) -> Result<f64> {
    let radius = optimal_orifice_radius(air, orifice_length, cavity_volume)?;
    viscous_peak_velocity(air, radius, orifice_length, pressure_jump)
}

/// Eq. 31 generalised: the exponent p of Ū_opt ∝ g^p when every length (l, H, R_d) scales
/// with g and w̄_max ∝ g^a (`deflection_scale_exponent` = a), from the exponents of Eq. 30.
/// a = 1 gives the paper's 1/3.
pub fn optimal_velocity_scale_exponent(deflection_scale_exponent: f64) -> Result<f64> {
    if !deflection_scale_exponent.is_finite() {
        return Err(ModelError::InvalidParameter {
            name: "deflection_scale_exponent",
            value: deflection_scale_exponent,
            allowed: "finite".into(),
        });
    }
    Ok(
        deflection_scale_exponent * OPTIMAL_VELOCITY_DEFLECTION_EXPONENT
            + OPTIMAL_VELOCITY_DIAPHRAGM_RADIUS_EXPONENT
            + OPTIMAL_VELOCITY_ORIFICE_LENGTH_EXPONENT
            + OPTIMAL_VELOCITY_CAVITY_HEIGHT_EXPONENT,
    )
}

/// Eqs. 27/20: ratio of the optimal radius to the Helmholtz threshold, (64/12)^(1/6) ≈ 1.322.
pub fn optimum_to_threshold_radius_ratio() -> f64 {
    (64.0_f64 / 12.0).powf(1.0 / 6.0)
}

/// Eq. 33: c·(64/12)^(1/6), the factor by which a velocity-optimised orifice (Eq. 27 with
/// correction c) exceeds the Helmholtz threshold (Eq. 20); ≈ 1.507 for c = 1.14 (the
/// paper's "1.5 > 1").
pub fn velocity_optimum_to_threshold_ratio(correction_factor: f64) -> Result<f64> {
    let c = require_positive("correction_factor", correction_factor)?;
    Ok(c * optimum_to_threshold_radius_ratio())
}
