//! The test oracle for [`PlateStepper`]: the eager step it replaced, kept for the tests
//! only. There `commit` advanced the state in a pass of its own and `begin_step` formed
//! w^{n+1} − wⁿ in a third (after the solve, plain loops); now, on grids of
//! [`super::LAZY_COMMIT_PAIRS`] pairs or more, the commit is applied as the next forward
//! substitution reaches each pair, on every grid the offset by wⁿ is stored by the backward
//! substitution, and both substitutions are unrolled by three pairs. The arithmetic is the
//! same, so this module's tests hold coupled, vacuum and ring-down runs of both to the last
//! bit at every step, with eager and lazy commits.
//!
//! A stepper uses the oracle when it is built inside [`with_reference`] (a thread-local
//! request, so that an [`crate::model::actuator::Actuator`] built there gets one without a
//! way to reach its plate).

use super::{Loads, PlateStepper};
use crate::model::lanes::Lanes;
use std::cell::Cell;

thread_local! {
    static REQUESTED: Cell<bool> = const { Cell::new(false) };
}

/// True inside [`with_reference`]: [`PlateStepper::new`] then builds an oracle stepper.
pub(super) fn requested() -> bool {
    REQUESTED.with(Cell::get)
}

/// Runs `build` with every [`PlateStepper`] it builds on this thread using the oracle.
pub(crate) fn with_reference<T>(build: impl FnOnce() -> T) -> T {
    REQUESTED.with(|r| r.set(true));
    let built = build();
    REQUESTED.with(|r| r.set(false));
    built
}

impl PlateStepper {
    /// [`PlateStepper::begin_step`] as it was: the right-hand side, the plain solve, then
    /// w^{n+1} − wⁿ and its volume in a pass of their own.
    pub(super) fn begin_step_reference(&mut self) {
        let mut free: Vec<Lanes> = self.nodes.iter().map(|node| node.rhs()).collect();
        let mut middle = self.middle.rhs().to_array();
        self.solver.solve_in_place_plain(&mut free, &mut middle);
        let mut volume = Lanes::default();
        for (f, node) in free.iter().zip(&mut self.nodes) {
            node.free = *f - node.w;
            volume = volume + node.area * node.free;
        }
        self.middle.free = Lanes::from(middle) - self.middle.w;
        self.free_volume = (volume + self.middle.area * self.middle.free).sum();
    }

    /// [`PlateStepper::commit`] as it was: the state advanced at once.
    pub(super) fn commit_reference(&mut self, pressure: f64, voltage: f64) {
        self.apply(Loads::new(pressure, voltage));
        let volume = self.trial_swept_volume(pressure, voltage);
        self.volume_rate = self.two_over_dt.top() * (volume - self.volume) - self.volume_rate;
        self.volume = volume;
    }
}

#[cfg(test)]
mod tests {
    use super::with_reference;
    use crate::model::actuator::{Actuator, Environment, SimulationConfig};
    use crate::model::device::Device;
    use crate::model::drive::Waveform;
    use crate::model::plate::{Plate, PlateStepper};

    /// Steps of each compared run (issue 11's verification asks for 10⁴).
    const STEPS: usize = 10_000;
    /// Every this many steps the full profiles are compared too (O(N) each).
    const PROFILE_EVERY: usize = 97;

    /// The Crook device's configuration at N_d = N_o = `n`, Δt = 2.5 µs.
    fn crook_config(n: usize, environment: Environment) -> SimulationConfig {
        let mut config = SimulationConfig::new(2.5e-6);
        (config.diaphragm_nodes, config.orifice_nodes) = (n, n);
        config.environment = environment;
        config
    }

    /// The Crook device's resonant sine drive at its reference voltage.
    fn crook_drive() -> Waveform {
        Waveform::Sine {
            amplitude: Device::crook().reference_voltage(),
            frequency: 1364.0,
        }
    }

    /// The plate's observable state: profiles (natural order, both accessors), centre,
    /// swept volume and its rate.
    fn observed(plate: &PlateStepper) -> (Vec<f64>, Vec<f64>, [f64; 3]) {
        let (w, v) = (plate.deflection(), plate.velocity());
        let (mut w_into, mut v_into) = (vec![f64::NAN; w.len()], vec![f64::NAN; v.len()]);
        plate.deflection_into(&mut w_into);
        plate.velocity_into(&mut v_into);
        assert_eq!((&w, &v), (&w_into, &v_into), "the `_into` accessors");
        let scalars = [
            plate.centre_deflection(),
            plate.swept_volume(),
            plate.swept_volume_rate(),
        ];
        (w, v, scalars)
    }

    /// Runs a fast and an oracle actuator side by side (`prepare` applied to both first) and
    /// asserts that every sample, and every [`PROFILE_EVERY`] steps the plate's profiles,
    /// are the same bit for bit. Returns the oracle's largest |centre deflection|, so that
    /// the caller can check the run moved the plate.
    fn compare(
        device: Device,
        config: SimulationConfig,
        drive: &Waveform,
        prepare: impl Fn(&mut Actuator),
    ) -> f64 {
        let mut fast = Actuator::new(device.clone(), config).expect("valid device");
        let mut oracle = with_reference(|| Actuator::new(device, config)).expect("valid device");
        assert!(oracle.plate().reference && !fast.plate().reference);
        prepare(&mut fast);
        prepare(&mut oracle);
        let mut largest = 0.0_f64;
        for n in 0..STEPS {
            let a = *fast.step(drive).expect("stable");
            let b = *oracle.step(drive).expect("stable");
            assert_eq!(a, b, "step {n}");
            largest = largest.max(b.centre_deflection.abs());
            if n % PROFILE_EVERY == 0 {
                assert_eq!(observed(fast.plate()), observed(oracle.plate()), "step {n}");
            }
        }
        assert_eq!(observed(fast.plate()), observed(oracle.plate()), "the end");
        largest
    }

    /// The grids of these tests cover both kinds of commit.
    #[test]
    fn the_tests_cover_the_eager_and_the_lazy_commit() {
        let lazy = |nodes: usize| {
            let plate = Plate::new(Device::crook().plate_spec(nodes)).expect("plate");
            PlateStepper::new(plate, 2.5e-6).expect("stepper").lazy
        };
        assert_eq!(
            [20, 21, 23, 37, 41, 80].map(lazy),
            [false, false, false, true, true, true]
        );
    }

    #[test]
    fn coupled_runs_match_the_oracle_bit_for_bit() {
        for n in [20, 21, 80] {
            let config = crook_config(n, Environment::Coupled);
            let moved = compare(Device::crook(), config, &crook_drive(), |_| {});
            assert!(moved > 1e-7, "N = {n}: the plate moved ({moved:e} m)");
        }
        let device = Device::pressure_jump(1e-6, 5.8e-6, 1.0, 20).expect("valid device");
        let drive = Waveform::Step {
            amplitude: device.reference_voltage(),
            start: 0.0,
        };
        let mut config = SimulationConfig::new(2e-9);
        (config.diaphragm_nodes, config.orifice_nodes) = (20, 20);
        let moved = compare(device, config, &drive, |_| {});
        assert!(moved > 0.0, "the pressure-jump plate moved");
    }

    #[test]
    fn vacuum_run_matches_the_oracle_bit_for_bit() {
        for n in [20, 37] {
            let config = crook_config(n, Environment::Vacuum);
            let moved = compare(Device::crook(), config, &crook_drive(), |_| {});
            assert!(moved > 1e-7, "N = {n}: the plate moved ({moved:e} m)");
        }
    }

    /// A ring-down from a static deflection set with `set_state`, undriven, coupled and in
    /// vacuum.
    #[test]
    fn ring_down_from_a_set_state_matches_the_oracle_bit_for_bit() {
        let cases = [(20, Environment::Coupled), (20, Environment::Vacuum)];
        for (n, environment) in cases.into_iter().chain([(80, Environment::Vacuum)]) {
            let config = crook_config(n, environment);
            let plate = Plate::new(Device::crook().plate_spec(n)).expect("plate");
            let w0 = plate.static_deflection(200.0, 0.0).expect("SPD");
            let v0 = vec![0.0; w0.len()];
            let moved = compare(Device::crook(), config, &Waveform::Off, |actuator| {
                actuator.set_diaphragm_state(&w0, &v0).expect("free nodes");
            });
            // The largest centre deflection after the first step is the ring-down's start.
            let start = w0[0].abs();
            assert!(
                moved > 0.5 * start && moved <= start,
                "{environment:?}: rings down from w(0) = {start:e} m, largest {moved:e} m"
            );
        }
    }

    /// The stepper alone, with the calls in orders the actuator does not use: `set_state`
    /// while a commit is pending, two commits without a step between them, two
    /// `begin_step`s without a commit.
    #[test]
    fn unusual_call_orders_match_the_oracle_bit_for_bit() {
        for nodes in [23, 41] {
            unusual_call_orders(nodes);
        }
    }

    /// [`unusual_call_orders_match_the_oracle_bit_for_bit`] on a grid of `nodes` nodes.
    fn unusual_call_orders(nodes: usize) {
        let build = || {
            let plate = Plate::new(Device::crook().plate_spec(nodes)).expect("plate");
            PlateStepper::new(plate, 2.5e-6).expect("stepper")
        };
        let (mut fast, mut oracle) = (build(), with_reference(build));
        assert!(oracle.reference && !fast.reference);
        let n = fast.plate().n_free();
        let w: Vec<f64> = (0..n).map(|i| 1e-7 * (0.3 * i as f64).cos()).collect();
        let v: Vec<f64> = (0..n).map(|i| 1e-3 * (0.2 * i as f64).sin()).collect();
        for s in [&mut fast, &mut oracle] {
            for k in 0..50 {
                s.begin_step();
                s.commit(100.0 * (0.1 * k as f64).sin(), 5.0);
            }
            s.set_state(&w, &v);
            s.begin_step();
            s.begin_step();
            s.commit(30.0, -2.0);
            s.commit(-10.0, 1.0);
            for k in 0..50 {
                s.begin_step();
                s.commit(50.0 * (0.2 * k as f64).cos(), 3.0);
            }
        }
        assert_eq!(observed(&fast), observed(&oracle), "{nodes} nodes");
        assert!(fast.centre_deflection() != 0.0);
    }
}
