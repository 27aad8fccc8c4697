//! The actuator linearised about rest and solved in the frequency domain: the same
//! discretised plate, the isothermal cavity and an exact (Womersley) orifice, with e^{iωt}
//! phasors (a Maxwell-slip orifice by [`crate::closed_form::slip`]). It is the small-amplitude limit the time-domain frequency sweeps must
//! approach, and it separates the two oscillators the actuator is made of (plate mode 1
//! and the cavity–orifice Helmholtz resonator) by switching the cavity's back-reaction
//! on the plate off ([`Coupling::OneWay`]) or looking at the resonator alone
//! ([`resonator_gain`]). Used by the `frequency_response` study and its tests.

use crate::closed_form::slip::SlipWomersley;
use crate::closed_form::womersley::Womersley;
use crate::error::ModelError;
use crate::model::device::Device;
use crate::model::plate::Plate;
use nalgebra::{Complex, DMatrix, DVector};
use std::f64::consts::PI;

/// How the linearised frequency-domain model treats the cavity pressure on the plate.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// The cavity pressure acts back on the plate (the actuator).
    Coupled,
    /// The plate moves as in vacuum and drives the resonator as a volume source.
    OneWay,
}

/// Amplitudes of the linearised steady response at one frequency.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearResponse {
    /// Drive frequency, Hz.
    pub frequency: f64,
    /// Jet velocity amplitude: outlet cross-section mean Ū₂ (Eq. 10 linearised), m/s.
    pub jet_velocity: f64,
    /// Diaphragm volume-velocity amplitude |dV/dt| divided by the orifice area, m/s:
    /// the jet velocity an incompressible cavity would give.
    pub diaphragm_velocity: f64,
    /// Cavity pressure amplitude, Pa.
    pub cavity_pressure: f64,
}

/// The cavity and orifice at one frequency: the orifice admittance Y(ω) (Womersley mean
/// velocity per unit pressure gradient) and D = (V₀/kT)iω + ρ_a πR_o² Y/l, so that a
/// diaphragm volume velocity Q gives p = ρ_a Q/D and the outlet jet Ū₂ = Y p/l − l iω p/(2ρ_a kT).
struct CavityOrifice {
    admittance: Complex<f64>,
    iw: Complex<f64>,
    denominator: Complex<f64>,
    length: f64,
    area: f64,
    density: f64,
    kt: f64,
}

impl CavityOrifice {
    fn new(device: &Device, omega: f64) -> Result<CavityOrifice, ModelError> {
        let air = device.air;
        let flow = Womersley::new(
            device.orifice.radius,
            air.ambient_density,
            air.kinematic_viscosity,
            omega,
            1.0,
        )?;
        // A slip wall (if any) by the Robin-wall closed form; no slip stays Womersley's.
        let y = match device.orifice_slip {
            None => flow.mean_velocity_phasor(),
            Some(_) => SlipWomersley::new(flow, device.slip_length())?.mean_velocity_phasor(),
        };
        let admittance = Complex::new(y.re, y.im);
        let length = device.orifice.length;
        let area = PI * device.orifice.radius.powi(2);
        let iw = Complex::new(0.0, omega);
        let denominator = iw * (device.cavity_volume() / air.kt())
            + admittance * (air.ambient_density * area / length);
        Ok(CavityOrifice {
            admittance,
            iw,
            denominator,
            length,
            area,
            density: air.ambient_density,
            kt: air.kt(),
        })
    }

    /// Cavity pressure phasor for a diaphragm volume velocity `q`.
    fn pressure(&self, q: Complex<f64>) -> Complex<f64> {
        q * self.density / self.denominator
    }

    /// Outlet jet velocity phasor Ū₂ (Eq. 10 linearised) for a cavity pressure `p`.
    fn jet(&self, p: Complex<f64>) -> Complex<f64> {
        self.admittance * p / self.length
            - self.iw * p * (self.length / (2.0 * self.density * self.kt))
    }
}

/// Linearised steady response of `device` (plate on `nodes` nodes) to a sine of
/// `amplitude` V at `frequency` Hz.
///
/// With e^{iωt} phasors, the plate (K − ω²M + iωC)w = f_p V − a p, the isothermal cavity
/// (V₀/kT) iω p = ρ_a(iω aᵀw − πR_o²Ū₁) and the orifice Ū₁ = Y(ω) p/l, Y the Womersley
/// mean velocity per unit pressure gradient (the linearised Eq. 11), give
/// p = ρ_a iω aᵀw / D with D = (V₀/kT)iω + ρ_a πR_o² Y/l: a rank-one term
/// (ρ_a iω/D) a aᵀ added to the plate's dynamic stiffness. The jet is the outlet mean
/// of Eq. 10 linearised, Ū₂ = Ū₁ − l iω p/(2ρ_a kT).
pub fn linear_response(
    device: &Device,
    nodes: usize,
    amplitude: f64,
    frequency: f64,
    coupling: Coupling,
) -> Result<LinearResponse, ModelError> {
    let plate = Plate::new(device.plate_spec(nodes))?;
    let n = plate.n_free();
    let omega = 2.0 * PI * frequency;
    let resonator = CavityOrifice::new(device, omega)?;
    let iw = resonator.iw;
    let back = match coupling {
        Coupling::Coupled => iw * resonator.density / resonator.denominator,
        Coupling::OneWay => Complex::new(0.0, 0.0),
    };
    let a = plate.area();
    let k = plate.stiffness();
    let m = plate.mass();
    let c = plate.damping();
    let matrix = DMatrix::from_fn(n, n, |i, j| {
        let mut x = Complex::new(k.get(i, j), 0.0) + back * (a[i] * a[j]);
        if i == j {
            x += Complex::new(-omega * omega * m[i], omega * c[i]);
        }
        x
    });
    let load = plate.piezo_load();
    let rhs = DVector::from_fn(n, |i, _| Complex::new(load[i] * amplitude, 0.0));
    let w = matrix
        .lu()
        .solve(&rhs)
        .ok_or_else(|| ModelError::Singular("linearised coupled plate matrix".into()))?;
    let volume: Complex<f64> = (0..n).map(|i| w[i] * a[i]).sum();
    let q = iw * volume;
    let p = resonator.pressure(q);
    Ok(LinearResponse {
        frequency,
        jet_velocity: resonator.jet(p).norm(),
        diaphragm_velocity: q.norm() / resonator.area,
        cavity_pressure: p.norm(),
    })
}

/// Jet velocity per diaphragm volume velocity of the cavity–orifice resonator alone,
/// Ū₂/(Q/πR_o²) (dimensionless; 1 at low frequency, where the cavity passes the volume on).
pub fn resonator_gain(device: &Device, frequency: f64) -> Result<f64, ModelError> {
    let omega = 2.0 * PI * frequency;
    let resonator = CavityOrifice::new(device, omega)?;
    let p = resonator.pressure(Complex::new(1.0, 0.0));
    Ok((resonator.jet(p) * resonator.area).norm())
}
