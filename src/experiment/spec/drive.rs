//! The `[drive]` table: waveform, amplitude (a field across the PZT or a voltage) and
//! the frequency of a sine, given in Hz or named after a resonance of the plate; its
//! checks, and the model waveform it describes.

use crate::experiment::check::Checker;
use crate::experiment::spelling::nearest;
use crate::model::device::{DRIVE_FIELD, Device};
use crate::model::drive::{Burst, PulseTrain, SquareWave, Waveform, WaveformTable};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Waveforms of the drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveformKind {
    /// Sinusoid (synthetic jet).
    #[default]
    Sine,
    /// Voltage step at t = 0 (pressure jump).
    Step,
    /// Bipolar square wave at the drive frequency (`duty`, default ½).
    Square,
    /// `burst_cycles` sine cycles every `burst_period_ms` (`simulate` only).
    Burst,
    /// Trapezoidal pulses (`pulse_*` keys, SPICE PULSE; `simulate` only).
    PulseTrain,
    /// Samples (t, V) read from the CSV file `csv`, linearly interpolated
    /// (`simulate` only).
    Tabulated,
}

impl WaveformKind {
    /// The name used in files.
    pub fn name(self) -> &'static str {
        match self {
            WaveformKind::Sine => "sine",
            WaveformKind::Step => "step",
            WaveformKind::Square => "square",
            WaveformKind::Burst => "burst",
            WaveformKind::PulseTrain => "pulse_train",
            WaveformKind::Tabulated => "tabulated",
        }
    }
}

/// Which "resonance" a sine drive runs at, or a frequency in Hz. Written as a number
/// or a name; deserialized by hand so a misspelt name gets the list of names.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(untagged)]
pub enum FrequencySpec {
    /// A frequency, Hz.
    Hz(f64),
    /// A named resonance of the device's plate (computed).
    Named(NamedFrequency),
}

/// Resonances a drive can be tied to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NamedFrequency {
    /// The undamped eigenfrequency of plate mode 1.
    Eigenfrequency,
    /// The deflection-response peak of the damped plate in vacuum, ≈ f_n√(1−2ζ²).
    DeflectionPeak,
}

impl<'de> Deserialize<'de> for FrequencySpec {
    fn deserialize<D: serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct FrequencyVisitor;
        impl serde::de::Visitor<'_> for FrequencyVisitor {
            type Value = FrequencySpec;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a frequency in Hz or one of \"eigenfrequency\", \"deflection_peak\"")
            }
            fn visit_f64<E: serde::de::Error>(self, v: f64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v))
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v as f64))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<FrequencySpec, E> {
                Ok(FrequencySpec::Hz(v as f64))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<FrequencySpec, E> {
                const NAMES: [(&str, NamedFrequency); 2] = [
                    ("eigenfrequency", NamedFrequency::Eigenfrequency),
                    ("deflection_peak", NamedFrequency::DeflectionPeak),
                ];
                if let Some((_, named)) = NAMES.iter().find(|(n, _)| *n == v) {
                    return Ok(FrequencySpec::Named(*named));
                }
                let hint = nearest(v, NAMES.iter().map(|(n, _)| *n))
                    .map_or(String::new(), |n| format!("; did you mean \"{n}\"?"));
                Err(E::custom(format!(
                    "is \"{v}\"; must be a frequency in Hz or one of \"eigenfrequency\", \"deflection_peak\"{hint}"
                )))
            }
        }
        deserializer.deserialize_any(FrequencyVisitor)
    }
}

/// Drive settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveSpec {
    /// Waveform.
    #[serde(default)]
    pub waveform: WaveformKind,
    /// Amplitude as the electric field across the PZT, V/µm (preferred: it keeps the
    /// deflection ∝ g across scales).
    pub field_v_per_um: Option<f64>,
    /// Amplitude in volts (alternative to the field).
    pub amplitude_v: Option<f64>,
    /// Frequency of a sine drive (and of a square wave, and of the sine in a burst).
    pub frequency: Option<FrequencySpec>,
    /// Square wave: fraction of the period at +A, in (0, 1) (default 0.5).
    pub duty: Option<f64>,
    /// Burst: whole sine cycles per burst.
    pub burst_cycles: Option<u32>,
    /// Burst: repetition period, ms.
    pub burst_period_ms: Option<f64>,
    /// Pulse train: flat-top duration, µs.
    pub pulse_width_us: Option<f64>,
    /// Pulse train: repetition period, µs.
    pub pulse_period_us: Option<f64>,
    /// Pulse train: rise time, µs (default 0).
    pub pulse_rise_us: Option<f64>,
    /// Pulse train: fall time, µs (default 0).
    pub pulse_fall_us: Option<f64>,
    /// Tabulated: the CSV file of (t, V) samples, relative to the experiment file.
    pub csv: Option<String>,
}

impl Default for DriveSpec {
    fn default() -> Self {
        DriveSpec {
            waveform: WaveformKind::Sine,
            field_v_per_um: None,
            amplitude_v: None,
            frequency: None,
            duty: None,
            burst_cycles: None,
            burst_period_ms: None,
            pulse_width_us: None,
            pulse_period_us: None,
            pulse_rise_us: None,
            pulse_fall_us: None,
            csv: None,
        }
    }
}

impl DriveSpec {
    /// One amplitude, of a sensible size; a frequency in Hz > 0.
    pub fn check(&self, c: &mut Checker<'_>) {
        let dr = self;
        if dr.field_v_per_um.is_some() && dr.amplitude_v.is_some() {
            c.push(
                "drive.amplitude_v",
                "give either field_v_per_um or amplitude_v, not both",
            );
        }
        for (name, v) in [
            ("drive.field_v_per_um", dr.field_v_per_um),
            ("drive.amplitude_v", dr.amplitude_v),
        ] {
            if let Some(v) = v
                && !(v.is_finite() && v.abs() <= 1e4)
            {
                c.push(
                    name,
                    format!("is {v}; must be finite with magnitude <= 1e4"),
                );
            }
        }
        if let Some(FrequencySpec::Hz(hz)) = dr.frequency {
            c.positive("drive.frequency", Some(hz));
        }
        self.check_shape(c);
    }

    /// The keys each waveform needs, and only those.
    fn check_shape(&self, c: &mut Checker<'_>) {
        let dr = self;
        let needs = |c: &mut Checker<'_>, key: &str, given: bool| {
            if !given {
                c.push(
                    format!("drive.{key}"),
                    format!("is missing; waveform = \"{}\" needs it", dr.waveform.name()),
                );
            }
        };
        match dr.waveform {
            WaveformKind::Burst => {
                needs(c, "burst_cycles", dr.burst_cycles.is_some());
                needs(c, "burst_period_ms", dr.burst_period_ms.is_some());
            }
            WaveformKind::PulseTrain => {
                needs(c, "pulse_width_us", dr.pulse_width_us.is_some());
                needs(c, "pulse_period_us", dr.pulse_period_us.is_some());
            }
            WaveformKind::Tabulated => {
                needs(c, "csv", dr.csv.is_some());
                if dr.field_v_per_um.is_some() || dr.amplitude_v.is_some() {
                    c.push(
                        "drive.waveform",
                        "a tabulated drive takes its volts from the CSV file: give no field_v_per_um or amplitude_v",
                    );
                }
            }
            _ => {}
        }
        if let Some(d) = dr.duty
            && !(d.is_finite() && d > 0.0 && d < 1.0)
        {
            c.push("drive.duty", format!("is {d}; must be in (0, 1)"));
        }
        if dr.burst_cycles == Some(0) {
            c.push("drive.burst_cycles", "is 0; must be >= 1");
        }
        for (key, v) in [
            ("drive.burst_period_ms", dr.burst_period_ms),
            ("drive.pulse_width_us", dr.pulse_width_us),
            ("drive.pulse_period_us", dr.pulse_period_us),
        ] {
            c.positive(key, v);
        }
        c.non_negative("drive.pulse_rise_us", dr.pulse_rise_us);
        c.non_negative("drive.pulse_fall_us", dr.pulse_fall_us);
    }

    /// A study kind's demand on the waveform: `why` says what the kind drives
    /// ("a crossing study drives a synthetic jet").
    pub fn require_waveform(&self, c: &mut Checker<'_>, waveform: WaveformKind, why: &str) {
        if self.waveform != waveform {
            let name = waveform.name();
            c.push(
                "drive.waveform",
                format!("{why}: waveform must be \"{name}\""),
            );
        }
    }
}

/// Drive amplitude in volts for `device`: the file's amplitude, or its field × t_p,
/// or the default field [`DRIVE_FIELD`] × t_p.
pub fn drive_amplitude(drive: &DriveSpec, device: &Device) -> f64 {
    match (drive.amplitude_v, drive.field_v_per_um) {
        (Some(v), _) => v,
        (None, Some(field)) => field * 1e6 * device.piezo.thickness,
        (None, None) => DRIVE_FIELD * device.piezo.thickness,
    }
}

/// The waveform of a drive at a resolved frequency (Hz; ignored for a step and a
/// pulse train). A tabulated drive is [`Waveform::Off`] here: it needs its table, which
/// [`waveform_with_table`] takes (the kinds other than `simulate` require a sine or a
/// step).
pub fn waveform(drive: &DriveSpec, amplitude: f64, frequency: f64) -> Waveform {
    waveform_with_table(drive, amplitude, frequency, None)
}

/// The waveform of a drive, a tabulated one from `table`.
pub fn waveform_with_table(
    drive: &DriveSpec,
    amplitude: f64,
    frequency: f64,
    table: Option<Arc<WaveformTable>>,
) -> Waveform {
    let us = |v: Option<f64>| v.unwrap_or(0.0) * 1e-6;
    match drive.waveform {
        WaveformKind::Square => Waveform::Square(SquareWave {
            amplitude,
            frequency,
            duty: drive.duty.unwrap_or(0.5),
        }),
        WaveformKind::Burst => Waveform::Burst(Burst {
            amplitude,
            frequency,
            cycles: drive.burst_cycles.unwrap_or(1),
            period: drive.burst_period_ms.unwrap_or(f64::NAN) * 1e-3,
            start: 0.0,
        }),
        WaveformKind::PulseTrain => Waveform::PulseTrain(PulseTrain {
            amplitude,
            width: us(drive.pulse_width_us),
            period: us(drive.pulse_period_us),
            rise: us(drive.pulse_rise_us),
            fall: us(drive.pulse_fall_us),
        }),
        WaveformKind::Tabulated => table.map_or(Waveform::Off, Waveform::Tabulated),
        WaveformKind::Sine => Waveform::Sine {
            amplitude,
            frequency,
        },
        WaveformKind::Step => Waveform::Step {
            amplitude,
            start: 0.0,
        },
    }
}
