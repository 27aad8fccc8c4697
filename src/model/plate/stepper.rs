//! Crank–Nicolson time integration of the plate with a factored, constant matrix.
//!
//! With v = ẇ and the trapezoidal rule for both, eliminating v^{n+1} gives
//! (2M/Δt² + C/Δt + K/2) w^{n+1} = (2M/Δt² + C/Δt − K/2) w^n + (2M/Δt) v^n + F̄,
//! F̄ the step-average load. The load is affine in the mean net pressure p̄ and the
//! mean voltage V̄, so the responses to unit p̄ and V̄ are precomputed and a coupling
//! iteration over the cavity pressure costs no extra solve.
//!
//! The matrix is factored once as a twisted LDLᵀ ([`TwistedPenta`]): a step's solve is two
//! half-length chains in the two lanes of [`Lanes`]. The state and the per-node constants
//! are stored in its pair layout (the two middle nodes as one more pair), so that every
//! loop of a step is two-wide, with no gathers; [`PlateStepper::deflection`] returns the
//! natural order.

use super::Plate;
use crate::error::{Result, require_positive};
use crate::model::lanes::Lanes;
use crate::model::twisted_penta::TwistedPenta;

/// Per-node constants of a step, for a pair of nodes (zero for a padding row).
#[derive(Debug, Clone, Copy, Default)]
struct NodePair {
    /// 2·(2M/Δt² + C/Δt): with A the CN matrix, the right-hand matrix is this minus A.
    twice_diag: Lanes,
    /// 2M/Δt.
    two_m_over_dt: Lanes,
    /// Nodal areas (the swept volume's quadrature weights).
    area: Lanes,
    /// Responses of w^{n+1} to a unit step-mean pressure and voltage.
    pressure_response: Lanes,
    voltage_response: Lanes,
}

/// Crank–Nicolson time integration of the plate (see the module documentation).
#[derive(Debug, Clone)]
pub struct PlateStepper {
    plate: Plate,
    dt: f64,
    two_over_dt: f64,
    solver: TwistedPenta,
    /// The constants of the pairs and of the two middle nodes.
    pairs: Vec<NodePair>,
    middle: NodePair,
    pressure_volume: f64,
    voltage_volume: f64,
    /// Committed deflection and velocity at the free nodes, by pairs and middle nodes.
    w: Vec<Lanes>,
    v: Vec<Lanes>,
    w_middle: Lanes,
    v_middle: Lanes,
    /// The unloaded part of w^{n+1} (see [`Self::begin_step`]).
    free: Vec<Lanes>,
    free_middle: Lanes,
    free_volume: f64,
    /// ∫w dA and ∫ẇ dA of the committed state, kept in O(1) per step.
    volume: f64,
    volume_rate: f64,
}

impl PlateStepper {
    /// Builds the stepper for time step `dt` (s), starting at rest.
    pub fn new(plate: Plate, dt: f64) -> Result<PlateStepper> {
        require_positive("time_step", dt)?;
        let n = plate.n_free();
        let m_dt2: Vec<f64> = (0..n)
            .map(|i| 2.0 * plate.mass[i] / (dt * dt) + plate.damping[i] / dt)
            .collect();
        let a = plate.stiffness.scaled_plus_diag(0.5, 1.0, &m_dt2);
        let ldl = a.factor()?;
        let solver = TwistedPenta::new(&a)?;
        let twice_diag: Vec<f64> = m_dt2.iter().map(|x| 2.0 * x).collect();
        let two_m_over_dt: Vec<f64> = plate.mass.iter().map(|m| 2.0 * m / dt).collect();
        let mut pressure_response = plate.area.clone();
        ldl.solve_in_place(&mut pressure_response);
        let mut voltage_response = plate.piezo_load.clone();
        ldl.solve_in_place(&mut voltage_response);
        let pressure_volume = plate.swept_volume(&pressure_response);
        let voltage_volume = plate.swept_volume(&voltage_response);
        let layout = solver.layout();
        let columns = [
            &twice_diag,
            &two_m_over_dt,
            &plate.area,
            &pressure_response,
            &voltage_response,
        ];
        let split = |x: &Vec<f64>| (layout.pairs_of(x), layout.middle_of(x));
        let [d2, m2, area, zp, zv] = columns.map(split);
        let pairs = (0..layout.pairs)
            .map(|p| NodePair {
                twice_diag: d2.0[p],
                two_m_over_dt: m2.0[p],
                area: area.0[p],
                pressure_response: zp.0[p],
                voltage_response: zv.0[p],
            })
            .collect();
        let middle = NodePair {
            twice_diag: d2.1,
            two_m_over_dt: m2.1,
            area: area.1,
            pressure_response: zp.1,
            voltage_response: zv.1,
        };
        let zero = vec![Lanes::default(); layout.pairs];
        Ok(PlateStepper {
            plate,
            dt,
            two_over_dt: 2.0 / dt,
            pairs,
            middle,
            pressure_volume,
            voltage_volume,
            w: zero.clone(),
            v: zero.clone(),
            w_middle: Lanes::default(),
            v_middle: Lanes::default(),
            free: zero,
            free_middle: Lanes::default(),
            free_volume: 0.0,
            volume: 0.0,
            volume_rate: 0.0,
            solver,
        })
    }

    /// The plate being integrated.
    pub fn plate(&self) -> &Plate {
        &self.plate
    }

    /// Time step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Committed deflection at the free nodes (natural order, centre first), m.
    pub fn deflection(&self) -> Vec<f64> {
        self.solver.layout().natural(&self.w, self.w_middle)
    }

    /// Committed velocity at the free nodes (natural order, centre first), m/s.
    pub fn velocity(&self) -> Vec<f64> {
        self.solver.layout().natural(&self.v, self.v_middle)
    }

    /// [`Self::deflection`] written into `out` (length [`Plate::n_free`]), without
    /// allocating: for observers that read the state every step.
    pub fn deflection_into(&self, out: &mut [f64]) {
        self.solver
            .layout()
            .natural_into(&self.w, self.w_middle, out);
    }

    /// [`Self::velocity`] written into `out` (length [`Plate::n_free`]), without
    /// allocating.
    pub fn velocity_into(&self, out: &mut [f64]) {
        self.solver
            .layout()
            .natural_into(&self.v, self.v_middle, out);
    }

    /// Committed deflection of the centre node, m (O(1)).
    pub fn centre_deflection(&self) -> f64 {
        let layout = self.solver.layout();
        match self.w.get(layout.top_offset) {
            Some(pair) if layout.middle > 0 => pair.top(),
            _ => self.w_middle.top(),
        }
    }

    /// Swept volume ∫w dA of the committed state, m³.
    pub fn swept_volume(&self) -> f64 {
        self.volume
    }

    /// Rate of swept volume ∫ẇ dA of the committed state, m³/s.
    pub fn swept_volume_rate(&self) -> f64 {
        self.volume_rate
    }

    /// Sets the state (e.g. a static deflection to start from).
    pub fn set_state(&mut self, w: &[f64], v: &[f64]) {
        let layout = self.solver.layout();
        (self.w, self.w_middle) = (layout.pairs_of(w), layout.middle_of(w));
        (self.v, self.v_middle) = (layout.pairs_of(v), layout.middle_of(v));
        self.volume = self.plate.swept_volume(w);
        self.volume_rate = self.plate.swept_volume(v);
    }

    /// Starts a step: the unloaded part of w^{n+1}. Call once per step, before
    /// [`Self::trial_swept_volume`] and [`Self::commit`].
    ///
    /// (2D₀ − A)wⁿ + (2M/Δt)vⁿ solved with A gives A⁻¹(2D₀wⁿ + (2M/Δt)vⁿ) − wⁿ, with D₀
    /// the diagonal part of A: a diagonal product instead of a banded one.
    pub fn begin_step(&mut self) {
        let rhs = |c: &NodePair, w: Lanes, v: Lanes| c.twice_diag * w + c.two_m_over_dt * v;
        let free = &mut self.free[..];
        // The right-hand side formed as the forward substitution reaches each pair.
        let state = self.w.iter().zip(&self.v);
        let pairs_rhs = self
            .pairs
            .iter()
            .zip(state)
            .map(|(c, (&w, &v))| rhs(c, w, v));
        let mut middle = rhs(&self.middle, self.w_middle, self.v_middle).to_array();
        self.solver.solve_from(free, pairs_rhs, &mut middle);
        let mut volume = Lanes::default();
        for ((f, c), &w) in free.iter_mut().zip(&self.pairs).zip(&self.w) {
            *f = *f - w;
            volume = volume + c.area * *f;
        }
        self.free_middle = Lanes::from(middle) - self.w_middle;
        self.free_volume = (volume + self.middle.area * self.free_middle).sum();
    }

    /// Swept volume at the end of the step for step-mean net pressure `pressure` (Pa)
    /// and step-mean voltage `voltage` (V), m³. O(1).
    pub fn trial_swept_volume(&self, pressure: f64, voltage: f64) -> f64 {
        self.free_volume + pressure * self.pressure_volume + voltage * self.voltage_volume
    }

    /// d(swept volume)/d(step-mean pressure) of [`Self::trial_swept_volume`], m³/Pa.
    pub fn swept_volume_per_pressure(&self) -> f64 {
        self.pressure_volume
    }

    /// Ends the step with the final step-mean pressure and voltage.
    pub fn commit(&mut self, pressure: f64, voltage: f64) {
        let two_over_dt = self.two_over_dt;
        // A padding row's constants are zero, so its state stays zero.
        let update = |c: &NodePair, free: Lanes, w: &mut Lanes, v: &mut Lanes| {
            let w_new = free + pressure * c.pressure_response + voltage * c.voltage_response;
            *v = two_over_dt * (w_new - *w) - *v;
            *w = w_new;
        };
        let state = self.w.iter_mut().zip(self.v.iter_mut());
        for ((w, v), (c, &free)) in state.zip(self.pairs.iter().zip(&self.free)) {
            update(c, free, w, v);
        }
        update(
            &self.middle,
            self.free_middle,
            &mut self.w_middle,
            &mut self.v_middle,
        );
        // The same trapezoidal identity holds for the linear functional ∫(·)dA.
        let volume = self.trial_swept_volume(pressure, voltage);
        self.volume_rate = two_over_dt * (volume - self.volume) - self.volume_rate;
        self.volume = volume;
    }
}
