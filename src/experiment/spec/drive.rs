//! The `[drive]` table: waveform, amplitude (a field across the PZT or a voltage) and
//! the frequency of a sine, given in Hz or named after a resonance of the plate; its
//! checks, and the model waveform it describes.

use crate::experiment::check::Checker;
use crate::experiment::spelling::nearest;
use crate::model::device::{DRIVE_FIELD, Device};
use crate::model::drive::Waveform;
use serde::{Deserialize, Serialize};

/// Waveforms of the drive.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WaveformKind {
    /// Sinusoid (synthetic jet).
    #[default]
    Sine,
    /// Voltage step at t = 0 (pressure jump).
    Step,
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
    /// Frequency of a sine drive.
    pub frequency: Option<FrequencySpec>,
}

impl Default for DriveSpec {
    fn default() -> Self {
        DriveSpec {
            waveform: WaveformKind::Sine,
            field_v_per_um: None,
            amplitude_v: None,
            frequency: None,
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
    }

    /// A study kind's demand on the waveform: `why` says what the kind drives
    /// ("a crossing study drives a synthetic jet").
    pub fn require_waveform(&self, c: &mut Checker<'_>, waveform: WaveformKind, why: &str) {
        if self.waveform != waveform {
            let name = match waveform {
                WaveformKind::Sine => "sine",
                WaveformKind::Step => "step",
            };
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

/// The waveform of a drive at a resolved frequency (Hz; ignored for a step).
pub fn waveform(drive: &DriveSpec, amplitude: f64, frequency: f64) -> Waveform {
    match drive.waveform {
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
