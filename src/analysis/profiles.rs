//! Profiles w(r) of the diaphragm and u(r) of the orifice at chosen times, recorded by
//! an [`Observer`] plugged into a run (the core's time loop stays free of recording).

use crate::model::actuator::{Actuator, Observer, Sample};

/// Profiles at one instant.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ProfileSnapshot {
    /// Time of the step that reached or passed the requested time, s.
    pub time: f64,
    /// Diaphragm node radii (edge included), m.
    pub plate_radii: Vec<f64>,
    /// Deflection at those radii, m.
    pub deflection: Vec<f64>,
    /// Orifice node radii (wall included), m; empty in vacuum.
    pub orifice_radii: Vec<f64>,
    /// Inlet velocity profile u₁ at those radii, m/s.
    pub velocity: Vec<f64>,
}

/// Records a [`ProfileSnapshot`] at the first step at or after each requested time.
#[derive(Debug, Clone, Default)]
pub struct ProfileRecorder {
    times: Vec<f64>,
    next: usize,
    /// The recorded snapshots, in time order.
    pub snapshots: Vec<ProfileSnapshot>,
}

impl ProfileRecorder {
    /// A recorder for `times` (s, any order).
    pub fn new(mut times: Vec<f64>) -> Self {
        times.retain(|t| t.is_finite());
        times.sort_by(f64::total_cmp);
        ProfileRecorder {
            times,
            next: 0,
            snapshots: vec![],
        }
    }
}

impl Observer for ProfileRecorder {
    fn observe(&mut self, sample: &Sample, actuator: &Actuator) {
        while self.next < self.times.len() && sample.time >= self.times[self.next] {
            let (plate_radii, deflection) = actuator.deflection_profile();
            let (orifice_radii, velocity) = actuator
                .orifice()
                .map(|o| (o.radii().to_vec(), o.profile()))
                .unwrap_or_default();
            self.snapshots.push(ProfileSnapshot {
                time: sample.time,
                plate_radii,
                deflection,
                orifice_radii,
                velocity,
            });
            self.next += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::actuator::SimulationConfig;
    use crate::model::device::Device;
    use crate::model::drive::Waveform;

    #[test]
    fn records_profiles_at_the_requested_times() {
        let device = Device::crook();
        let v = device.reference_voltage();
        let mut a = Actuator::new(device, SimulationConfig::new(2.5e-6)).unwrap();
        let mut rec = ProfileRecorder::new(vec![0.5e-3, 0.1e-3]);
        a.run(
            &Waveform::Sine {
                amplitude: v,
                frequency: 1364.0,
            },
            0.6e-3,
            &mut rec,
        )
        .unwrap();
        assert_eq!(rec.snapshots.len(), 2);
        let s = &rec.snapshots[1];
        assert!((s.time - 0.5e-3).abs() <= 2.5e-6);
        assert_eq!(s.deflection.len(), s.plate_radii.len());
        assert_eq!(*s.deflection.last().unwrap(), 0.0, "clamped edge");
        assert_eq!(s.velocity.len(), 20);
        assert_eq!(*s.velocity.last().unwrap(), 0.0, "no slip");
        assert!(s.deflection[0].abs() > 0.0 && s.velocity[0].abs() > 0.0);
    }
}
