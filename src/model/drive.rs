//! Voltage waveforms that drive the PZT.
//!
//! A sine for synthetic-jet operation, a step for the pressure-jump mode, and any user
//! function of time. The coupled solver samples the waveform at both ends of a step
//! and applies the mean (Crank–Nicolson).

use crate::error::{ModelError, Result, require_non_negative};
use std::fmt;
use std::sync::Arc;

/// Drive voltage as a function of time.
#[derive(Clone)]
pub enum Waveform {
    /// No drive (free response).
    Off,
    /// V(t) = amplitude·sin(2π·frequency·t), starting from rest at t = 0.
    Sine {
        /// Amplitude, V.
        amplitude: f64,
        /// Frequency, Hz.
        frequency: f64,
    },
    /// V(t) = amplitude for t ≥ start, 0 before.
    Step {
        /// Amplitude, V.
        amplitude: f64,
        /// Switch-on time, s.
        start: f64,
    },
    /// Any function of time (seconds → volts).
    Custom(Arc<dyn Fn(f64) -> f64 + Send + Sync>),
}

impl fmt::Debug for Waveform {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Waveform::Off => write!(f, "Off"),
            Waveform::Sine {
                amplitude,
                frequency,
            } => {
                write!(
                    f,
                    "Sine {{ amplitude: {amplitude}, frequency: {frequency} }}"
                )
            }
            Waveform::Step { amplitude, start } => {
                write!(f, "Step {{ amplitude: {amplitude}, start: {start} }}")
            }
            Waveform::Custom(_) => write!(f, "Custom(..)"),
        }
    }
}

impl Waveform {
    /// Voltage at time t, V.
    pub fn voltage(&self, t: f64) -> f64 {
        match self {
            Waveform::Off => 0.0,
            Waveform::Sine {
                amplitude,
                frequency,
            } => amplitude * (2.0 * std::f64::consts::PI * frequency * t).sin(),
            Waveform::Step { amplitude, start } => {
                if t >= *start {
                    *amplitude
                } else {
                    0.0
                }
            }
            Waveform::Custom(f) => f(t),
        }
    }

    /// Checks the parameters are finite (frequency > 0, start ≥ 0).
    pub fn validate(&self) -> Result<()> {
        let finite = |name: &'static str, v: f64| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(ModelError::InvalidParameter {
                    name,
                    value: v,
                    allowed: "finite".into(),
                })
            }
        };
        match self {
            Waveform::Off | Waveform::Custom(_) => Ok(()),
            Waveform::Sine {
                amplitude,
                frequency,
            } => {
                finite("drive.amplitude", *amplitude)?;
                crate::error::require_positive("drive.frequency", *frequency).map(|_| ())
            }
            Waveform::Step { amplitude, start } => {
                finite("drive.amplitude", *amplitude)?;
                require_non_negative("drive.start", *start).map(|_| ())
            }
        }
    }
}
