//! Voltage waveforms that drive the PZT.
//!
//! A sine for synthetic-jet operation, a step for the pressure-jump mode, the periodic
//! and intermittent drives of practical actuators (square, burst, pulse train), a
//! tabulated waveform (t, V) — e.g. read from a CSV file by `crate::input` — and any
//! user function of time. The coupled solver samples the waveform at both ends of a
//! step and applies the mean (Crank–Nicolson); a discontinuity (step, square edge,
//! instantaneous pulse edge) is therefore felt as its mean over the step it falls in.
//!
//! Definitions (A = amplitude, f = frequency, T = period, t in s, V in volts):
//! * **Sine**: V = A sin(2πft), for all t.
//! * **Step**: V = A for t ≥ start, 0 before.
//! * **Square**: bipolar, V = +A while the phase ft mod 1 is below `duty`, −A for
//!   the rest of each period (zero mean at duty ½, the sine's ±A swing), for all t.
//! * **Burst**: `cycles` = N whole cycles of A sin(2πf(t − t_k)) starting at each
//!   t_k = start + kT (k = 0, 1, …), 0 in between and before `start`; N/f ≤ T.
//!   With N/f = T it is the sine delayed by `start`.
//! * **Pulse train**: trapezoidal pulses from t = 0, the SPICE `PULSE` convention
//!   (Berkeley SPICE 3 user's manual, independent sources): within each period a
//!   linear rise over `rise` from 0 to A, a flat top of duration `width`, a linear fall
//!   over `fall`, then 0 until the next period; `rise = fall = 0` gives instantaneous
//!   edges. 0 before t = 0; rise + width + fall ≤ T.
//! * **Tabulated**: linear interpolation between the samples (tᵢ, Vᵢ), holding the
//!   first value before t₀ and the last after t_N (no extrapolation, no periodic
//!   repetition: a table of one cycle drives one cycle, then holds).

use crate::error::{ModelError, Result, require_non_negative, require_positive};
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
    /// Bipolar square wave ([`SquareWave`]).
    Square(SquareWave),
    /// Sine bursts ([`Burst`]).
    Burst(Burst),
    /// Trapezoidal pulses ([`PulseTrain`]).
    PulseTrain(PulseTrain),
    /// Linear interpolation in a table, holding the end values outside it.
    Tabulated(Arc<WaveformTable>),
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
            Waveform::Square(w) => write!(f, "{w:?}"),
            Waveform::Burst(w) => write!(f, "{w:?}"),
            Waveform::PulseTrain(w) => write!(f, "{w:?}"),
            Waveform::Tabulated(table) => write!(f, "{table:?}"),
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
            Waveform::Square(w) => w.voltage(t),
            Waveform::Burst(w) => w.voltage(t),
            Waveform::PulseTrain(w) => w.voltage(t),
            Waveform::Tabulated(table) => table.voltage(t),
            Waveform::Custom(f) => f(t),
        }
    }

    /// Checks the parameters: finite amplitudes, frequencies and periods > 0,
    /// 0 < duty < 1, cycles ≥ 1 with cycles/frequency ≤ period, times ≥ 0 and a pulse
    /// (rise + width + fall) that fits in its period.
    pub fn validate(&self) -> Result<()> {
        match self {
            Waveform::Off | Waveform::Custom(_) => Ok(()),
            Waveform::Sine {
                amplitude,
                frequency,
            } => {
                finite("drive.amplitude", *amplitude)?;
                require_positive("drive.frequency", *frequency).map(|_| ())
            }
            Waveform::Step { amplitude, start } => {
                finite("drive.amplitude", *amplitude)?;
                require_non_negative("drive.start", *start).map(|_| ())
            }
            Waveform::Square(w) => w.validate(),
            Waveform::Burst(w) => w.validate(),
            Waveform::PulseTrain(w) => w.validate(),
            Waveform::Tabulated(table) => table.validate(),
        }
    }
}

fn invalid(name: &'static str, value: f64, allowed: String) -> ModelError {
    ModelError::InvalidParameter {
        name,
        value,
        allowed,
    }
}

fn finite(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(invalid(name, v, "finite".into()))
    }
}

/// Bipolar square wave: V = +amplitude while the phase (frequency·t) mod 1 is below
/// `duty`, −amplitude for the rest of each period, for all t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SquareWave {
    /// Amplitude, V.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency: f64,
    /// Fraction of the period at +amplitude, in (0, 1).
    pub duty: f64,
}

impl SquareWave {
    /// Voltage at time t, V.
    pub fn voltage(&self, t: f64) -> f64 {
        if (self.frequency * t).rem_euclid(1.0) < self.duty {
            self.amplitude
        } else {
            -self.amplitude
        }
    }

    /// Checks a finite amplitude, frequency > 0 and 0 < duty < 1.
    pub fn validate(&self) -> Result<()> {
        finite("drive.amplitude", self.amplitude)?;
        require_positive("drive.frequency", self.frequency)?;
        if self.duty.is_finite() && self.duty > 0.0 && self.duty < 1.0 {
            Ok(())
        } else {
            Err(invalid("drive.duty", self.duty, "in (0, 1)".into()))
        }
    }
}

/// `cycles` whole cycles of amplitude·sin(2π·frequency·(t − t_k)) from each
/// t_k = start + k·period, 0 in between and before `start`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Burst {
    /// Amplitude, V.
    pub amplitude: f64,
    /// Frequency of the sine inside a burst, Hz.
    pub frequency: f64,
    /// Whole sine cycles per burst, ≥ 1.
    pub cycles: u32,
    /// Burst repetition period, s (≥ cycles/frequency).
    pub period: f64,
    /// Start of the first burst, s.
    pub start: f64,
}

impl Burst {
    /// Voltage at time t, V.
    pub fn voltage(&self, t: f64) -> f64 {
        let tau = t - self.start;
        if tau < 0.0 {
            return 0.0;
        }
        let within = tau - (tau / self.period).floor() * self.period;
        if within < f64::from(self.cycles) / self.frequency {
            self.amplitude * (2.0 * std::f64::consts::PI * self.frequency * within).sin()
        } else {
            0.0
        }
    }

    /// Checks a finite amplitude, frequency and period > 0, start ≥ 0 and
    /// 1 ≤ cycles ≤ period·frequency (bursts that do not overlap).
    pub fn validate(&self) -> Result<()> {
        finite("drive.amplitude", self.amplitude)?;
        require_positive("drive.frequency", self.frequency)?;
        require_positive("drive.burst_period", self.period)?;
        require_non_negative("drive.start", self.start)?;
        let fitting = (self.period * self.frequency * (1.0 + 1e-12)).floor();
        if self.cycles == 0 || f64::from(self.cycles) > fitting {
            return Err(invalid(
                "drive.cycles",
                f64::from(self.cycles),
                format!(
                    "an integer in [1, burst_period × frequency = {}]: the bursts must not overlap",
                    crate::format::sig(self.period * self.frequency, 6)
                ),
            ));
        }
        Ok(())
    }
}

/// Trapezoidal pulses of height `amplitude` every `period` from t = 0, SPICE PULSE
/// with V1 = 0 and no delay: rise over `rise`, flat top for `width`, fall over `fall`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PulseTrain {
    /// Pulse height, V.
    pub amplitude: f64,
    /// Flat-top duration, s.
    pub width: f64,
    /// Pulse repetition period, s.
    pub period: f64,
    /// Rise time 0 → amplitude, s (0: instantaneous).
    pub rise: f64,
    /// Fall time amplitude → 0, s (0: instantaneous).
    pub fall: f64,
}

impl PulseTrain {
    /// Voltage at time t, V.
    pub fn voltage(&self, t: f64) -> f64 {
        if t < 0.0 {
            return 0.0;
        }
        let (a, rise, top) = (self.amplitude, self.rise, self.rise + self.width);
        let s = t - (t / self.period).floor() * self.period;
        if s < rise {
            a * s / rise
        } else if s < top {
            a
        } else if s < top + self.fall {
            a * (1.0 - (s - top) / self.fall)
        } else {
            0.0
        }
    }

    /// Checks a finite amplitude, width and period > 0, rise and fall ≥ 0, and
    /// rise + width + fall ≤ period.
    pub fn validate(&self) -> Result<()> {
        finite("drive.amplitude", self.amplitude)?;
        require_positive("drive.width", self.width)?;
        require_positive("drive.period", self.period)?;
        require_non_negative("drive.rise_time", self.rise)?;
        require_non_negative("drive.fall_time", self.fall)?;
        let busy = self.rise + self.width + self.fall;
        if busy > self.period {
            return Err(invalid(
                "drive.period",
                self.period,
                format!(
                    ">= rise_time + width + fall_time = {} s: a pulse must fit in its period",
                    crate::error::short(busy)
                ),
            ));
        }
        Ok(())
    }
}

/// Samples (tᵢ, Vᵢ) of a tabulated waveform: at least two, finite, times strictly
/// increasing. Evaluated by linear interpolation, holding the end values outside.
#[derive(Clone, PartialEq)]
pub struct WaveformTable {
    times: Vec<f64>,
    volts: Vec<f64>,
}

impl fmt::Debug for WaveformTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "Tabulated {{ samples: {}, t: [{}, {}] s }}",
            self.times.len(),
            self.times[0],
            self.times[self.times.len() - 1]
        )
    }
}

impl WaveformTable {
    /// A table of `times` (s) and `volts` (V); see the type's requirements.
    pub fn new(times: Vec<f64>, volts: Vec<f64>) -> Result<Self> {
        let table = WaveformTable { times, volts };
        table.validate()?;
        Ok(table)
    }

    fn validate(&self) -> Result<()> {
        let n = self.times.len();
        if n < 2 || self.volts.len() != n {
            return Err(invalid(
                "drive.table",
                n as f64,
                format!(
                    "at least 2 samples with one voltage per time ({n} times, {} voltages)",
                    self.volts.len()
                ),
            ));
        }
        for (i, (&t, &v)) in self.times.iter().zip(&self.volts).enumerate() {
            finite("drive.table.time", t)?;
            finite("drive.table.voltage", v)?;
            if i > 0 && t <= self.times[i - 1] {
                return Err(invalid(
                    "drive.table.time",
                    t,
                    format!(
                        "greater than the previous time {} s (sample {i}): times must increase",
                        self.times[i - 1]
                    ),
                ));
            }
        }
        Ok(())
    }

    /// Sample times, s (strictly increasing).
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Sample voltages, V.
    pub fn volts(&self) -> &[f64] {
        &self.volts
    }

    /// Linear interpolation at t; the first (last) voltage before (after) the table.
    pub fn voltage(&self, t: f64) -> f64 {
        let n = self.times.len();
        // Index of the first sample strictly after t.
        let after = self.times.partition_point(|&ti| ti <= t);
        if after == 0 {
            return self.volts[0];
        }
        if after == n {
            return self.volts[n - 1];
        }
        let (t0, t1) = (self.times[after - 1], self.times[after]);
        let (v0, v1) = (self.volts[after - 1], self.volts[after]);
        v0 + (v1 - v0) * ((t - t0) / (t1 - t0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn assert_close(a: f64, b: f64, what: &str) {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{what}: {a} vs {b}"
        );
    }

    #[test]
    fn square_wave_is_bipolar_with_its_duty() {
        let w = Waveform::Square(SquareWave {
            amplitude: 3.0,
            frequency: 1e3,
            duty: 0.25,
        });
        w.validate().unwrap();
        for (t, v) in [
            (0.1e-3, 3.0),
            (0.24e-3, 3.0),
            (0.26e-3, -3.0),
            (0.9e-3, -3.0),
        ] {
            assert_eq!(w.voltage(t), v, "t = {t}");
            assert_eq!(w.voltage(t + 7e-3), v, "periodic at t = {t}");
        }
        // The mean over a period is A(2·duty − 1).
        let n = 100_000;
        let mean: f64 = (0..n)
            .map(|i| w.voltage((i as f64 + 0.5) / n as f64 * 1e-3))
            .sum::<f64>()
            / n as f64;
        assert!((mean - 3.0 * (2.0 * 0.25 - 1.0)).abs() < 1e-3, "{mean}");
    }

    #[test]
    fn burst_is_n_sine_cycles_every_period() {
        let (f, start, period) = (2e3, 1e-3, 5e-3);
        let w = Waveform::Burst(Burst {
            amplitude: 2.0,
            frequency: f,
            cycles: 3,
            period,
            start,
        });
        w.validate().unwrap();
        assert_eq!(w.voltage(0.5e-3), 0.0);
        for k in 0..3 {
            for s in [0.1e-3, 0.6e-3, 1.4e-3] {
                let t = start + k as f64 * period + s;
                assert_close(
                    w.voltage(t),
                    2.0 * (2.0 * PI * f * s).sin(),
                    "inside a burst",
                );
            }
            // After N/f = 1.5 ms the burst is over until the next period.
            assert_eq!(w.voltage(start + k as f64 * period + 2e-3), 0.0);
        }
        // N/f = T: the delayed sine.
        let continuous = Waveform::Burst(Burst {
            amplitude: 2.0,
            frequency: f,
            cycles: 10,
            period,
            start,
        });
        for t in [1.3e-3, 4.7e-3, 9.1e-3] {
            assert!(
                (continuous.voltage(t) - 2.0 * (2.0 * PI * f * (t - start)).sin()).abs() < 1e-9
            );
        }
    }

    #[test]
    fn pulse_train_follows_spice_pulse() {
        let w = Waveform::PulseTrain(PulseTrain {
            amplitude: 10.0,
            width: 2e-6,
            period: 10e-6,
            rise: 1e-6,
            fall: 0.5e-6,
        });
        w.validate().unwrap();
        for (s, v) in [
            (0.25e-6, 2.5),
            (0.5e-6, 5.0),
            (1.5e-6, 10.0),
            (3.25e-6, 5.0),
            (4e-6, 0.0),
        ] {
            assert_close(w.voltage(s), v, "first pulse");
            assert_close(w.voltage(s + 30e-6), v, "fourth pulse");
        }
        assert_eq!(w.voltage(-1e-6), 0.0);
        let sharp = Waveform::PulseTrain(PulseTrain {
            amplitude: 10.0,
            width: 2e-6,
            period: 10e-6,
            rise: 0.0,
            fall: 0.0,
        });
        assert_eq!(sharp.voltage(0.0), 10.0);
        assert_eq!(sharp.voltage(1.999e-6), 10.0);
        assert_eq!(sharp.voltage(2.001e-6), 0.0);
    }

    #[test]
    fn table_interpolates_linearly_and_holds_its_ends() {
        let table = WaveformTable::new(vec![0.0, 1.0, 3.0], vec![0.0, 2.0, -2.0]).unwrap();
        let w = Waveform::Tabulated(Arc::new(table));
        assert_eq!(w.voltage(-5.0), 0.0);
        assert_eq!(w.voltage(0.5), 1.0);
        assert_eq!(w.voltage(1.0), 2.0);
        assert_eq!(w.voltage(2.0), 0.0);
        assert_eq!(w.voltage(3.0), -2.0);
        assert_eq!(w.voltage(10.0), -2.0);
        assert!(format!("{w:?}").contains("samples: 3"));
    }

    fn square(frequency: f64, duty: f64) -> Waveform {
        Waveform::Square(SquareWave {
            amplitude: 1.0,
            frequency,
            duty,
        })
    }

    fn burst(cycles: u32, period: f64, start: f64) -> Waveform {
        Waveform::Burst(Burst {
            amplitude: 1.0,
            frequency: 1e3,
            cycles,
            period,
            start,
        })
    }

    fn pulse(amplitude: f64, width: f64, rise: f64, fall: f64) -> Waveform {
        Waveform::PulseTrain(PulseTrain {
            amplitude,
            width,
            period: 1.0,
            rise,
            fall,
        })
    }

    #[test]
    fn invalid_parameters_name_themselves_and_their_range() {
        let cases = [
            (square(1.0, 1.0), "drive.duty"),
            (square(1.0, 0.0), "drive.duty"),
            (square(0.0, 0.5), "drive.frequency"),
            (burst(0, 1e-2, 0.0), "drive.cycles"),
            (burst(11, 1e-2, 0.0), "bursts must not overlap"),
            (burst(1, -1.0, 0.0), "drive.burst_period"),
            (burst(1, 1.0, -1.0), "drive.start"),
            (pulse(1.0, 0.0, 0.0, 0.0), "drive.width"),
            (pulse(1.0, 0.5, 0.3, 0.3), "pulse must fit"),
            (pulse(f64::NAN, 0.5, 0.0, 0.0), "drive.amplitude"),
            (pulse(1.0, 0.5, -0.1, 0.0), "drive.rise_time"),
            (pulse(1.0, 0.5, 0.0, f64::INFINITY), "drive.fall_time"),
        ];
        for (w, needle) in cases {
            let e = w.validate().unwrap_err().to_string();
            assert!(e.contains(needle), "{w:?}: {e}");
        }
        // Ten 1 kHz cycles fill a 10 ms period exactly: allowed.
        burst(10, 1e-2, 0.0).validate().unwrap();
    }

    #[test]
    fn invalid_tables_say_what_is_wrong() {
        for (t, v, needle) in [
            (vec![0.0], vec![1.0], "at least 2 samples"),
            (vec![0.0, 1.0], vec![1.0], "one voltage per time"),
            (vec![0.0, 0.0], vec![1.0, 2.0], "times must increase"),
            (vec![0.0, f64::NAN], vec![1.0, 2.0], "drive.table.time"),
            (
                vec![0.0, 1.0],
                vec![1.0, f64::INFINITY],
                "drive.table.voltage",
            ),
        ] {
            let e = WaveformTable::new(t, v).unwrap_err().to_string();
            assert!(e.contains(needle), "{e}");
        }
    }
}
