//! The test oracle for [`PlateStepper`]: the eager step it replaced, kept for the tests
//! only. There `commit` advanced the state in a pass of its own and `begin_step` formed
//! w^{n+1} − wⁿ in a third (after the solve, plain loops); now, on grids of
//! [`super::LAZY_COMMIT_PAIRS`] pairs or more, the commit is applied as the next forward
//! substitution reaches each pair, on every grid the offset by wⁿ is stored by the backward
//! substitution, both substitutions are unrolled by three pairs, and on the lazy grids the
//! unloaded swept volume is summed from the right-hand sides (z_pᵀr − aᵀwⁿ) instead of from
//! the solved w^{n+1} − wⁿ. On the eager grids the arithmetic is the same, and this module's
//! tests hold coupled, vacuum and ring-down runs equal to the oracle's to the last bit at
//! every step. On the lazy grids the solve's arithmetic is the same (in vacuum the profiles
//! are the oracle's to the bit) but the swept volume rounds differently, and through the
//! cavity pressure so does every coupled value: there the tests hold every sample within
//! 1e-12 of its scale and the profiles within 1e-11 (`tests::SAMPLE_TOLERANCE`,
//! `tests::TOLERANCE`), and check the volume identity itself.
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
    use crate::model::actuator::{Actuator, Environment, Sample, SimulationConfig};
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

    /// Largest difference of a sample's value from the oracle's allowed, relative to its
    /// scale (see [`Excursions`]): issue 11's 1e-12 over 10⁴ steps.
    const SAMPLE_TOLERANCE: f64 = 1e-12;
    /// The same for the plate's profiles and accessors (see [`assert_states_agree`]). On the
    /// lazy grids, whose swept volume rounds differently from the oracle's, the largest
    /// difference measured is 1.7e-12 (the velocity profile of the coupled N_d = 80 run, at
    /// step 6596): round-off fed back through the cavity and kept by the undamped velocity
    /// recurrence.
    const TOLERANCE: f64 = 1e-11;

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

    /// Largest |x| of a profile.
    fn largest(x: &[f64]) -> f64 {
        x.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
    }

    /// |x| of a profile, node by node (for ∫|w|dA).
    fn abs(x: &[f64]) -> Vec<f64> {
        x.iter().map(|x| x.abs()).collect()
    }

    /// Asserts that `gap` is within `tolerance` of `scale` (`what` names the value, built only
    /// on failure); returns the gap relative to the scale.
    fn held(gap: f64, scale: f64, tolerance: f64, what: impl Fn() -> String) -> f64 {
        assert!(
            gap <= tolerance * scale,
            "{}: differs by {gap:e} (scale {scale:e})",
            what()
        );
        if scale > 0.0 { gap / scale } else { 0.0 }
    }

    /// Asserts that two profiles agree within [`TOLERANCE`] of `scale`; returns the largest
    /// difference relative to it.
    fn assert_profiles_agree(fast: &[f64], oracle: &[f64], scale: f64, what: &str) -> f64 {
        let gap = fast
            .iter()
            .zip(oracle)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        held(gap, scale, TOLERANCE, || what.to_string())
    }

    /// Asserts that two steppers' observable states agree within [`TOLERANCE`]: the
    /// deflection of its largest value so far (`scales` keeps it and ∫|w|dA's over the
    /// calls of a run), the velocity of 2/Δt times that (the trapezoidal rule
    /// makes a deflection's rounding δ a velocity's 2δ/Δt, and it stays in the state), the
    /// centre deflection like the deflection, the swept volume of ∫|w|dA and its rate of
    /// 2/Δt times that. Returns the largest relative difference.
    fn assert_states_agree(
        fast: &PlateStepper,
        oracle: &PlateStepper,
        scales: &mut [f64; 2],
        what: &str,
    ) -> f64 {
        let ((w, v, [c, vol, rate]), (w_o, v_o, [c_o, vol_o, rate_o])) =
            (observed(fast), observed(oracle));
        let two_over_dt = 2.0 / oracle.dt();
        scales[0] = scales[0].max(largest(&w_o));
        scales[1] = scales[1].max(oracle.plate().swept_volume(&abs(&w_o)));
        let [w_scale, volume_scale] = *scales;
        let scalars = [
            (c, c_o, w_scale, "centre deflection"),
            (vol, vol_o, volume_scale, "swept volume"),
            (rate, rate_o, two_over_dt * volume_scale, "its rate"),
        ];
        let mut worst = assert_profiles_agree(&w, &w_o, w_scale, &format!("{what}: deflection"))
            .max(assert_profiles_agree(
                &v,
                &v_o,
                two_over_dt * w_scale,
                &format!("{what}: velocity"),
            ));
        for (x, y, scale, name) in scalars {
            let gap = (x - y).abs();
            let relative = held(gap, scale, TOLERANCE, || {
                format!("{what}: {name} {x:e} vs oracle {y:e}")
            });
            worst = worst.max(relative);
        }
        worst
    }

    /// The fields of a sample, with their names.
    fn fields(s: &Sample) -> [(f64, &'static str); 12] {
        [
            (s.time, "time"),
            (s.voltage, "voltage"),
            (s.jet_velocity, "jet velocity"),
            (s.inlet_velocity, "inlet velocity"),
            (s.centre_deflection, "centre deflection"),
            (s.mean_deflection, "mean deflection"),
            (s.swept_volume, "swept volume"),
            (s.swept_volume_rate, "its rate"),
            (s.cavity_pressure, "cavity pressure"),
            (s.cavity_density, "cavity density"),
            (s.cavity_mass, "cavity mass"),
            (s.mass_flow, "mass flow"),
        ]
    }

    /// Where [`fields`] has the swept volume and its rate.
    const SWEPT_VOLUME: usize = 6;
    const SWEPT_VOLUME_RATE: usize = 7;

    /// Each sample field's scale so far: the larger of its magnitude and its excursion from
    /// its initial value (so that a value crossing zero is held to its range, not to its
    /// rounding near zero); the swept volume's rate is held to 2/Δt times the swept
    /// volume's, as the plate's velocity is in [`assert_states_agree`].
    struct Excursions {
        initial: [f64; 12],
        range: [f64; 12],
        two_over_dt: f64,
    }

    impl Excursions {
        fn new(initial: &Sample, dt: f64) -> Excursions {
            Excursions {
                initial: fields(initial).map(|(x, _)| x),
                range: [0.0; 12],
                two_over_dt: 2.0 / dt,
            }
        }

        /// Asserts that `fast` agrees with `oracle` within [`SAMPLE_TOLERANCE`] of each field's
        /// scale so far; returns the largest relative difference.
        fn assert_agree(&mut self, fast: &Sample, oracle: &Sample, step: usize) -> f64 {
            let mut worst = 0.0_f64;
            let pairs = fields(fast).into_iter().zip(fields(oracle));
            for (i, ((x, name), (y, _))) in pairs.enumerate() {
                self.range[i] = self.range[i].max((y - self.initial[i]).abs()).max(y.abs());
                let scale = match i {
                    SWEPT_VOLUME_RATE => self.two_over_dt * self.range[SWEPT_VOLUME],
                    _ => self.range[i],
                };
                let gap = (x - y).abs();
                let relative = held(gap, scale, SAMPLE_TOLERANCE, || {
                    format!("step {step}: {name} {x:e} vs oracle {y:e}")
                });
                worst = worst.max(relative);
            }
            worst
        }
    }

    /// Runs a fast and an oracle actuator side by side (`prepare` applied to both first) and
    /// asserts that every sample agrees within [`SAMPLE_TOLERANCE`], and every
    /// [`PROFILE_EVERY`] steps the plate's state within [`TOLERANCE`]; on an eager grid, that
    /// all of them are the same to the bit. Returns the oracle's largest |centre deflection|,
    /// so that the caller can check the run moved the plate.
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
        let mut excursions = Excursions::new(oracle.sample(), config.dt);
        let (mut largest, mut worst, mut scales) = (0.0_f64, 0.0_f64, [0.0; 2]);
        for n in 0..STEPS {
            let a = *fast.step(drive).expect("stable");
            let b = *oracle.step(drive).expect("stable");
            worst = worst.max(excursions.assert_agree(&a, &b, n));
            largest = largest.max(b.centre_deflection.abs());
            if n % PROFILE_EVERY == 0 {
                let what = format!("step {n}");
                worst = worst.max(assert_states_agree(
                    fast.plate(),
                    oracle.plate(),
                    &mut scales,
                    &what,
                ));
            }
        }
        let end = assert_states_agree(fast.plate(), oracle.plate(), &mut scales, "the end");
        worst = worst.max(end);
        if !fast.plate().lazy {
            assert_eq!(
                worst, 0.0,
                "an eager grid's run is the oracle's bit for bit"
            );
        }
        println!("largest relative difference from the oracle: {worst:e}");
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
    fn coupled_runs_agree_with_the_oracle() {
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
    fn vacuum_run_agrees_with_the_oracle() {
        for n in [20, 37] {
            let config = crook_config(n, Environment::Vacuum);
            let moved = compare(Device::crook(), config, &crook_drive(), |_| {});
            assert!(moved > 1e-7, "N = {n}: the plate moved ({moved:e} m)");
        }
    }

    /// A ring-down from a static deflection set with `set_state`, undriven, coupled and in
    /// vacuum.
    #[test]
    fn ring_down_from_a_set_state_agrees_with_the_oracle() {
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

    /// The unloaded swept volume `begin_step` sums from the right-hand sides, z_pᵀr − aᵀwⁿ,
    /// is ∫(w^{n+1} − wⁿ)dA of the state it solves, at every step of driven and loaded runs
    /// with eager and lazy commits, to round-off in the two terms (∫|wⁿ|dA ~ 50 times the
    /// difference at this Δt).
    #[test]
    fn the_unloaded_volume_from_the_right_hand_sides_is_that_of_the_solve() {
        let mut worst = 0.0_f64;
        for nodes in [20, 23, 80] {
            let plate = Plate::new(Device::crook().plate_spec(nodes)).expect("plate");
            let mut s = PlateStepper::new(plate, 2.5e-6).expect("stepper");
            for k in 0..2000 {
                s.begin_step();
                let layout = s.solver.layout();
                let free = layout.natural(s.nodes.iter().map(|n| n.free), s.middle.free);
                let (w, _) = s.committed();
                let w = layout.natural(w.map(|(w, _)| w), s.middle.w);
                let scale = s.plate().swept_volume(&abs(&w)) + s.plate().swept_volume(&abs(&free));
                let gap = (s.free_volume - s.plate().swept_volume(&free)).abs();
                assert!(
                    gap <= 1e-14 * scale,
                    "{nodes} nodes, step {k}: {gap:e} of {scale:e}"
                );
                worst = worst.max(gap / scale);
                let phase = 2.0 * std::f64::consts::PI * 1364.0 * 2.5e-6 * k as f64;
                s.commit(200.0 * phase.cos(), 20.0 * phase.sin());
            }
        }
        println!("largest difference {worst:e} of ∫|wⁿ|dA + ∫|w^(n+1) − wⁿ|dA");
    }

    /// The stepper alone, with the calls in orders the actuator does not use: `set_state`
    /// while a commit is pending, two commits without a step between them, two
    /// `begin_step`s without a commit.
    #[test]
    fn unusual_call_orders_agree_with_the_oracle() {
        for nodes in [23, 41] {
            unusual_call_orders(nodes);
        }
    }

    /// [`unusual_call_orders_agree_with_the_oracle`] on a grid of `nodes` nodes.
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
        let worst = assert_states_agree(&fast, &oracle, &mut [0.0; 2], &format!("{nodes} nodes"));
        if !fast.lazy {
            assert_eq!(
                worst, 0.0,
                "{nodes} nodes: an eager grid is the oracle's bit for bit"
            );
        }
        assert!(fast.centre_deflection() != 0.0);
    }
}
