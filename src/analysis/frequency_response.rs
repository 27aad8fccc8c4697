//! Frequency response and ring-down of a simulated actuator (paper Fig. 2).
//!
//! The steady-state response at one drive frequency is measured by running the
//! coupled model from rest until the slowest transient has decayed, then fitting
//! a·sin ωt + b·cos ωt + c to each output by least squares over a whole number of drive
//! periods (a fit, not a zero-crossing count: exact for a pure sinusoid whatever the
//! sampling, and insensitive to the small higher harmonics of the nonlinear orifice).
//!
//! "Resonance" of a damped plate is not one number (DESIGN.md §3): the undamped
//! eigenfrequency f_n, the peak of the *velocity* (volume-rate) response — which for
//! viscous damping sits at f_n — the peak of the *deflection* response, lower by about
//! √(1 − 2ζ²), and the ring-down frequency f_n√(1 − ζ²). All four are computed.

use crate::error::Result;
use crate::model::actuator::{Actuator, Sample, SimulationConfig};
use crate::model::device::Device;
use crate::model::drive::Waveform;
use crate::model::modal::modal_analysis;
use crate::model::plate::Plate;
use std::f64::consts::PI;

/// Amplitudes of the steady-state response at one frequency.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResponsePoint {
    /// Drive frequency, Hz.
    pub frequency: f64,
    /// Amplitude of the centre deflection, m.
    pub centre_deflection: f64,
    /// Amplitude of the rate of swept volume, m³/s.
    pub volume_rate: f64,
    /// Amplitude of the jet velocity's fundamental, m/s (0 in vacuum).
    pub jet_velocity: f64,
    /// Largest jet velocity over the measured periods, m/s.
    pub jet_velocity_max: f64,
}

/// How long to run and measure.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResponseSettings {
    /// Settling time before measuring, s.
    pub settle_time: f64,
    /// Number of drive periods measured.
    pub periods: usize,
}

impl ResponseSettings {
    /// Settling long enough for a transient of decay rate `decay_rate` (1/s) to fall
    /// by e^-12, then `periods` periods.
    pub fn for_decay_rate(decay_rate: f64, periods: usize) -> ResponseSettings {
        ResponseSettings {
            settle_time: 12.0 / decay_rate,
            periods,
        }
    }
}

/// The least-squares fit x ≈ a sin ωt + b cos ωt + c of several outputs, accumulated one
/// sample at a time (the normal equations): no history is kept, however many samples
/// the measured periods hold.
struct SineFit<const K: usize> {
    omega: f64,
    normal: nalgebra::Matrix3<f64>,
    rhs: [nalgebra::Vector3<f64>; K],
}

impl<const K: usize> SineFit<K> {
    fn new(omega: f64) -> Self {
        SineFit {
            omega,
            normal: nalgebra::Matrix3::zeros(),
            rhs: [nalgebra::Vector3::zeros(); K],
        }
    }

    /// Adds the outputs `xs` sampled at `t`.
    fn push(&mut self, t: f64, xs: [f64; K]) {
        let basis = nalgebra::Vector3::new((self.omega * t).sin(), (self.omega * t).cos(), 1.0);
        self.normal += basis * basis.transpose();
        for (r, x) in self.rhs.iter_mut().zip(xs) {
            *r += basis * x;
        }
    }

    /// The fitted amplitude √(a² + b²) of each output (NaN when singular).
    fn amplitudes(&self) -> [f64; K] {
        let lu = self.normal.lu();
        self.rhs.map(|r| match lu.solve(&r) {
            Some(c) => c[0].hypot(c[1]),
            None => f64::NAN,
        })
    }
}

/// Steady-state response of `device` to a sine of `amplitude` V at `frequency` Hz.
/// `stop` is polled during the run ([`Actuator::run_cancellable`]).
pub fn steady_response(
    device: &Device,
    config: SimulationConfig,
    amplitude: f64,
    frequency: f64,
    settings: ResponseSettings,
    stop: &dyn Fn() -> bool,
) -> Result<ResponsePoint> {
    let mut actuator = Actuator::new(device.clone(), config)?;
    let drive = Waveform::Sine {
        amplitude,
        frequency,
    };
    let t_measure = settings.settle_time;
    let t_end = t_measure + settings.periods as f64 / frequency;
    let mut fit = SineFit::<3>::new(2.0 * PI * frequency);
    let mut jet_max = f64::NEG_INFINITY;
    actuator.run_cancellable(
        &drive,
        t_end,
        &mut |s: &Sample, _: &Actuator| {
            if s.time >= t_measure {
                fit.push(
                    s.time,
                    [s.centre_deflection, s.swept_volume_rate, s.jet_velocity],
                );
                jet_max = jet_max.max(s.jet_velocity);
            }
        },
        stop,
    )?;
    let [centre_deflection, volume_rate, jet_velocity] = fit.amplitudes();
    Ok(ResponsePoint {
        frequency,
        centre_deflection,
        volume_rate,
        jet_velocity,
        jet_velocity_max: jet_max,
    })
}

/// Free ring-down of the fundamental mode: starts from the mode-1 shape at rest with
/// no drive and returns the damped frequency from the mean period between upward zero
/// crossings of the centre deflection, Hz.
pub fn ring_down_frequency(
    device: &Device,
    config: SimulationConfig,
    cycles: usize,
    stop: &dyn Fn() -> bool,
) -> Result<f64> {
    let plate = Plate::new(device.plate_spec(config.diaphragm_nodes))?;
    let modal = modal_analysis(&plate, 1)?;
    let mode = modal.fundamental();
    let n = plate.n_free();
    let mut actuator = Actuator::new(device.clone(), config)?;
    let scale = 1e-3 * device.diaphragm.thickness;
    let w: Vec<f64> = mode.shape[..n].iter().map(|x| x * scale).collect();
    actuator.set_diaphragm_state(&w, &vec![0.0; n])?;
    let mut crossings = vec![];
    let mut prev = (0.0, w[0]);
    let t_end = (cycles as f64 + 1.5) / mode.frequency_hz;
    actuator.run_cancellable(
        &Waveform::Off,
        t_end,
        &mut |s: &Sample, _: &Actuator| {
            let (t0, x0) = prev;
            let x1 = s.centre_deflection;
            if x0 < 0.0 && x1 >= 0.0 {
                crossings.push(t0 + (s.time - t0) * (-x0) / (x1 - x0));
            }
            prev = (s.time, x1);
        },
        stop,
    )?;
    if crossings.len() < 2 {
        return Ok(f64::NAN);
    }
    let periods = (crossings.len() - 1) as f64;
    Ok(periods / (crossings[crossings.len() - 1] - crossings[0]))
}
