//! The test oracle for [`Orifice::linearise`]: the algorithm it replaced, kept for the
//! tests only. There the mean's derivative was wᵀ of the solved derivative of the profile
//! (a second elimination and back substitution after the first solve, before the pressure
//! balance could start); now it is zᵀ(f′ − A′Δu) with the adjoint z = A⁻ᵀw, found beside
//! the first solve. And there the pivots were the continued fraction
//! q_p = 1/(d̃_p − c_p·q_{p−1}), now ratios of a continuant
//! ([`crate::model::tridiagonal`]). The two agree to round-off, and this module's test
//! holds the coupled runs of both to 1e-12 relative at every step.

use super::{Orifice, OrificeLinearisation, OrificeStepInput, Pending};
use crate::model::lanes::Lanes;

impl Orifice {
    /// Makes [`Orifice::linearise`] use the oracle's algorithm.
    pub(crate) fn use_reference_linearisation(&mut self) {
        self.reference = true;
    }

    /// [`Orifice::linearise`] as it was: one factorisation and two full solves, the mean's
    /// derivative from the second. The derivative of the profile is left eliminated, as
    /// [`Orifice::commit_linearised`] expects, and back-substituted into a copy for the
    /// mean (the same arithmetic as the back substitution the commit repeats).
    pub(super) fn linearise_reference(
        &mut self,
        input: &OrificeStepInput,
        density_slope: f64,
    ) -> OrificeLinearisation {
        let c = self.coefficients(input);
        let (x_mid, _) = self.factor_eliminate::<false>(&c);
        let d = self.slope_terms(&c, density_slope);
        let pairs = self.system.layout().pairs;
        let (stencil, u) = (&self.stencil[..pairs], &self.u[..=pairs]);
        let slope = &mut self.slope[..pairs];
        let mut mean = Lanes::default();
        self.system.substitute(&mut self.delta, x_mid, |p, delta| {
            let (s, u) = (&stencil[p], u[p]);
            mean = mean + s.weight * (u + delta);
            slope[p] = s.active * d.rhs(u, delta);
        });
        self.delta_middle = x_mid;
        let slope_mid_rhs = d.rhs(u[pairs], Lanes::splat(x_mid)).top();
        let s_mid = self.system.eliminate(slope, slope_mid_rhs);
        let mut solved = slope.to_vec();
        let mut mean_slope = Lanes::default();
        self.system.substitute(&mut solved, s_mid, |p, s| {
            mean_slope = mean_slope + stencil[p].weight * s;
        });
        self.slope_middle = s_mid;
        let mean = mean.sum() + self.middle_mean(x_mid);
        let mean_slope = mean_slope.sum() + self.middle_stencil[3] * s_mid;
        self.pending = Pending::Linearised { mean, mean_slope };
        OrificeLinearisation {
            step: self.output(input, &c, mean),
            mean_inlet_velocity_slope: mean_slope,
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::model::actuator::{Actuator, SimulationConfig};
    use crate::model::device::Device;
    use crate::model::drive::Waveform;
    use crate::model::orifice::{Orifice, OrificeStepInput};

    /// Agreement asked of the fast step against the oracle (issue 11's verification).
    const TOLERANCE: f64 = 1e-12;

    /// Runs `steps` steps of the device with the fast and the oracle linearisation side by
    /// side and returns the largest differences of the jet velocity (relative to the run's
    /// largest |Ū|, since Ū crosses zero) and of the cavity pressure (relative to itself),
    /// after checking both at every step.
    fn compare(
        device: Device,
        config: SimulationConfig,
        drive: Waveform,
        steps: usize,
    ) -> (f64, f64) {
        let mut fast = Actuator::new(device.clone(), config).expect("valid device");
        let mut oracle = Actuator::new(device, config).expect("valid device");
        oracle
            .orifice_mut()
            .expect("a coupled actuator has an orifice")
            .use_reference_linearisation();
        let mut samples = Vec::with_capacity(steps);
        for _ in 0..steps {
            let a = *fast.step(&drive).expect("stable");
            let b = *oracle.step(&drive).expect("stable");
            samples.push((a, b));
        }
        let jet_scale = samples
            .iter()
            .map(|(_, b)| b.jet_velocity.abs())
            .fold(0.0, f64::max);
        assert!(jet_scale > 0.0, "the run has a jet");
        let (mut jet, mut pressure) = (0.0_f64, 0.0_f64);
        for (n, (a, b)) in samples.iter().enumerate() {
            let dj = (a.jet_velocity - b.jet_velocity).abs() / jet_scale;
            let dp = (a.cavity_pressure - b.cavity_pressure).abs() / b.cavity_pressure.abs();
            assert!(
                dj <= TOLERANCE,
                "step {n}: Ū {} vs oracle {}",
                a.jet_velocity,
                b.jet_velocity
            );
            assert!(
                dp <= TOLERANCE,
                "step {n}: P_c {} vs oracle {}",
                a.cavity_pressure,
                b.cavity_pressure
            );
            (jet, pressure) = (jet.max(dj), pressure.max(dp));
        }
        (jet, pressure)
    }

    /// One linearisation of a developed Crook orifice flow by both algorithms: the same
    /// step, mean slope and, after commits at the same pressure change, profile, to
    /// round-off.
    #[test]
    fn one_linearisation_matches_the_oracle() {
        let device = Device::crook();
        let mut orifice = Orifice::new(device.orifice, device.air, 20, 2.5e-6).expect("valid");
        let kt = device.air.kt();
        let pressure = |n: usize| {
            let phase = 2.0 * std::f64::consts::PI * 1364.0 * 2.5e-6 * n as f64;
            device.air.ambient_pressure + 200.0 * phase.sin()
        };
        let input = |n: usize| OrificeStepInput {
            inlet_pressure_old: pressure(n),
            inlet_pressure_new: pressure(n + 1),
            inlet_density_old: pressure(n) / kt,
            inlet_density_new: pressure(n + 1) / kt,
        };
        for n in 0..300 {
            orifice.trial_step(&input(n));
            orifice.commit();
        }
        let mut oracle = orifice.clone();
        oracle.use_reference_linearisation();
        let fast = orifice.linearise(&input(300), 1.0 / kt);
        let slow = oracle.linearise(&input(300), 1.0 / kt);
        // The first solve differs only in the pivots' rounding (continuant against
        // continued fraction).
        for (x, y) in [
            (fast.step.mean_inlet_velocity, slow.step.mean_inlet_velocity),
            (fast.step.inlet_mass_flow, slow.step.inlet_mass_flow),
        ] {
            assert!(
                (x - y).abs() <= 1e-14 * y.abs(),
                "step {x:e} vs oracle {y:e}"
            );
        }
        let (a, b) = (
            fast.mean_inlet_velocity_slope,
            slow.mean_inlet_velocity_slope,
        );
        assert!(
            b != 0.0 && ((a - b) / b).abs() < 1e-13,
            "dŪ/dp {a:e} vs oracle {b:e}"
        );
        orifice.commit_linearised(3.0);
        oracle.commit_linearised(3.0);
        let scale = oracle.profile().iter().fold(0.0_f64, |m, u| m.max(u.abs()));
        for (x, y) in orifice.profile().iter().zip(oracle.profile()) {
            assert!(
                (x - y).abs() <= 1e-13 * scale,
                "profile {x:e} vs oracle {y:e}"
            );
        }
        assert!((orifice.mean_velocity() - oracle.mean_velocity()).abs() <= 1e-13 * scale);
    }

    /// The Crook device under its resonant sine.
    fn crook_at_resonance() -> (Device, Waveform) {
        let device = Device::crook();
        let drive = Waveform::Sine {
            amplitude: device.reference_voltage(),
            frequency: 1364.0,
        };
        (device, drive)
    }

    #[test]
    fn the_crook_device_agrees_with_the_oracle_at_every_step() {
        let (device, drive) = crook_at_resonance();
        let (jet, pressure) = compare(device, SimulationConfig::new(2.5e-6), drive, 10_000);
        println!("Crook: largest differences Ū {jet:e}, P_c {pressure:e} (relative)");
    }

    /// N_o = 80: the slope's elimination runs with the look-ahead (`LOOKAHEAD_PAIRS`).
    #[test]
    fn the_crook_device_on_a_long_grid_agrees_with_the_oracle_at_every_step() {
        let (device, drive) = crook_at_resonance();
        let mut config = SimulationConfig::new(2.5e-6);
        config.orifice_nodes = 80;
        let (jet, pressure) = compare(device, config, drive, 10_000);
        println!("Crook, N_o = 80: largest differences Ū {jet:e}, P_c {pressure:e} (relative)");
    }

    #[test]
    fn the_pressure_jump_device_agrees_with_the_oracle_at_every_step() {
        let device = Device::pressure_jump(1e-6, 5.8e-6, 1.0, 20).expect("valid device");
        let drive = Waveform::Step {
            amplitude: device.reference_voltage(),
            start: 0.0,
        };
        let (jet, pressure) = compare(device, SimulationConfig::new(2e-9), drive, 10_000);
        println!("g = 1 µm: largest differences Ū {jet:e}, P_c {pressure:e} (relative)");
    }
}
