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
//!
//! On grids of [`LAZY_COMMIT_PAIRS`] pairs or more the committed step is applied lazily:
//! [`PlateStepper::commit`] records the step's loads and the next
//! [`PlateStepper::begin_step`] advances each pair's state as its forward substitution
//! reaches it, one pass over the state instead of two. The accessors see the committed
//! state either way (the same arithmetic on the fly while a commit is pending).
//!
//! On those grids the step's unloaded swept volume ∫(w^{n+1} − wⁿ)dA, the one value of the
//! plate the pressure balance waits for, is also summed from the right-hand sides:
//! aᵀ(A⁻¹r − wⁿ) = z_pᵀr − aᵀwⁿ, A symmetric and z_p = A⁻¹a the response to a unit pressure.
//! The balance then waits for neither substitution, whose result only the next step needs:
//! −4.5 % coupled at N_d = N_o = 80 (best blocks 0.636 → 0.607 µs), 9–12 % for the plate alone.
//! On the eager grids (N_d < 30), where every shipped study but Fig. 2 runs, the volume is
//! still summed from the solved state: the other sum rounds differently (the difference of
//! two terms ~50 times the result at the Crook device's Δt), and though it was 3 % faster at
//! N = 20 (0.2221 → 0.2152 µs), the design studies' sequential GP turned that round-off into
//! other iterates within its tolerance (simulation counts and fourth digits).

use super::Plate;
use crate::error::{Result, require_positive};
use crate::model::lanes::Lanes;
use crate::model::twisted_penta::TwistedPenta;

#[cfg(test)]
mod reference;

/// Pairs from which [`PlateStepper::commit`] is lazy (module documentation). The lazy
/// commit takes fewer instructions on every grid (at N_d = N_o = 20, 2 542 against 2 595 a
/// coupled step, callgrind), but it moves the state's update from the end of the step into
/// `begin_step`, on the path of the pressure balance that waits for the orifice; on small
/// grids that costs more than it saves. Best blocks of 10⁵ steps (Crook device, coupled,
/// lazy against eager), with `begin_step` after the orifice's linearisation: 0.2804 against
/// 0.2732 µs at N = 20 (9 pairs), 0.3628 against 0.3611 µs at 30 (14 pairs), 0.4463
/// against 0.4499 µs at 40 (19 pairs), 0.7969 against 0.8158 µs at 80; the plate alone
/// gains from 30 on (0.1156 against 0.1199 µs). Re-measured with `begin_step` between the
/// orifice's factorisation and back substitution (the actuator's order now), 2·10⁴-step
/// runs: 0.2304 against 0.2281 µs at 20, 0.2982 both at 30, so the threshold stands.
pub const LAZY_COMMIT_PAIRS: usize = 14;

/// Per-node constants of a step and the state, for a pair of nodes (zero for a padding
/// row). The state is the committed one, or the one before it while a commit is pending.
#[derive(Debug, Clone, Copy, Default)]
struct PairNode {
    /// 2·(2M/Δt² + C/Δt): with A the CN matrix, the right-hand matrix is this minus A.
    twice_diag: Lanes,
    /// 2M/Δt.
    two_m_over_dt: Lanes,
    /// Nodal areas (the swept volume's quadrature weights).
    area: Lanes,
    /// Responses of w^{n+1} to a unit step-mean pressure and voltage.
    pressure_response: Lanes,
    voltage_response: Lanes,
    /// Deflection and velocity.
    w: Lanes,
    v: Lanes,
    /// The unloaded part of w^{n+1} (see [`PlateStepper::begin_step`]), and the solve's
    /// values in between: kept with the rest of the pair so that each loop of a step walks
    /// one array of states.
    free: Lanes,
}

/// The step-mean net pressure (Pa) and voltage (V) of a committed step, in both lanes (a
/// pending commit's are splatted once, not by each `begin_step` that applies them).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Loads {
    pressure: Lanes,
    voltage: Lanes,
}

impl Loads {
    #[inline(always)]
    fn new(pressure: f64, voltage: f64) -> Loads {
        Loads {
            pressure: Lanes::splat(pressure),
            voltage: Lanes::splat(voltage),
        }
    }
}

impl PairNode {
    /// The state at the end of a step with unloaded response `free` under `loads`
    /// (trapezoidal rule for ẇ = v), `two_over_dt` = 2/Δt.
    #[inline(always)]
    fn advanced(&self, free: Lanes, loads: Loads, two_over_dt: Lanes) -> (Lanes, Lanes) {
        let w =
            free + loads.pressure * self.pressure_response + loads.voltage * self.voltage_response;
        (w, two_over_dt * (w - self.w) - self.v)
    }

    /// [`Self::advanced`] of the pair's own unloaded response, stored.
    #[inline(always)]
    fn advance(&mut self, loads: Loads, two_over_dt: Lanes) {
        (self.w, self.v) = self.advanced(self.free, loads, two_over_dt);
    }

    /// The pair's place for the solve's values ([`TwistedPenta::solve_with`]).
    #[inline(always)]
    fn free_mut(&mut self) -> &mut Lanes {
        &mut self.free
    }

    /// The pair's right-hand side (2D₀)wⁿ + (2M/Δt)vⁿ (see [`PlateStepper::begin_step`]).
    #[inline(always)]
    fn rhs(&self) -> Lanes {
        self.twice_diag * self.w + self.two_m_over_dt * self.v
    }

    /// The pair's share of the unloaded swept volume z_pᵀr − aᵀwⁿ for its right-hand side
    /// `r` (see [`PlateStepper::begin_step`]).
    #[inline(always)]
    fn free_volume_term(&self, r: Lanes) -> Lanes {
        self.pressure_response * r - self.area * self.w
    }
}

/// ∫(w^{n+1} − wⁿ)dA of the unloaded part from the solved state (the eager grids' sum).
/// Two pairs an iteration and the odd one by a branch, summed in pair order: a plain loop
/// was compiled with a remainder loop ahead of the unrolled one, whose set-up cost more
/// than it saved at these lengths.
#[inline(always)]
fn solved_free_volume(nodes: &[PairNode], middle: &PairNode) -> f64 {
    let (pairs, odd) = nodes.as_chunks::<2>();
    let mut volume = Lanes::default();
    for [a, b] in pairs {
        volume = (volume + a.area * a.free) + b.area * b.free;
    }
    // `if let`: a loop over the zero or one left would be compiled as a loop.
    if let [node] = odd {
        volume = volume + node.area * node.free;
    }
    (volume + middle.area * middle.free).sum()
}

/// Adds `term` to the first of three accumulators and rotates them: three chains of a third
/// of the pairs each, and with the forward substitution unrolled by three pairs the
/// accumulators come back to their registers every iteration.
#[inline(always)]
fn rotate_add([a, b, c]: [Lanes; 3], term: Lanes) -> [Lanes; 3] {
    [b, c, a + term]
}

/// Crank–Nicolson time integration of the plate (see the module documentation).
#[derive(Debug, Clone)]
pub struct PlateStepper {
    plate: Plate,
    dt: f64,
    /// 2/Δt in both lanes, splatted once for the run.
    two_over_dt: Lanes,
    solver: TwistedPenta,
    /// The constants and state of the pairs and of the two middle nodes.
    nodes: Vec<PairNode>,
    middle: PairNode,
    pressure_volume: f64,
    voltage_volume: f64,
    /// ∫(w^{n+1} − wⁿ)dA of the unloaded part (see [`Self::begin_step`]).
    free_volume: f64,
    /// The loads of a committed step not yet applied to the nodes' state.
    pending: Option<Loads>,
    /// Whether commits are lazy ([`LAZY_COMMIT_PAIRS`]).
    lazy: bool,
    /// ∫w dA and ∫ẇ dA of the committed state, kept in O(1) per step.
    volume: f64,
    volume_rate: f64,
    /// Step with the eager algorithm this one replaced (`reference`), for the tests.
    #[cfg(test)]
    reference: bool,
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
        let node = |d2: Lanes, m2: Lanes, area: Lanes, zp: Lanes, zv: Lanes| PairNode {
            twice_diag: d2,
            two_m_over_dt: m2,
            area,
            pressure_response: zp,
            voltage_response: zv,
            ..PairNode::default()
        };
        let nodes = (0..layout.pairs)
            .map(|p| node(d2.0[p], m2.0[p], area.0[p], zp.0[p], zv.0[p]))
            .collect();
        Ok(PlateStepper {
            plate,
            dt,
            two_over_dt: Lanes::splat(2.0 / dt),
            nodes,
            middle: node(d2.1, m2.1, area.1, zp.1, zv.1),
            pressure_volume,
            voltage_volume,
            free_volume: 0.0,
            pending: None,
            lazy: layout.pairs >= LAZY_COMMIT_PAIRS,
            volume: 0.0,
            volume_rate: 0.0,
            solver,
            #[cfg(test)]
            reference: reference::requested(),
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

    /// The committed deflection and velocity of the pairs and of the middle nodes.
    fn committed(&self) -> (impl Iterator<Item = (Lanes, Lanes)> + '_, (Lanes, Lanes)) {
        let (pending, two_over_dt) = (self.pending, self.two_over_dt);
        let state = move |node: &PairNode| match pending {
            Some(loads) => node.advanced(node.free, loads, two_over_dt),
            None => (node.w, node.v),
        };
        (self.nodes.iter().map(state), state(&self.middle))
    }

    /// Committed deflection at the free nodes (natural order, centre first), m.
    pub fn deflection(&self) -> Vec<f64> {
        let (pairs, (w_middle, _)) = self.committed();
        self.solver
            .layout()
            .natural(pairs.map(|(w, _)| w), w_middle)
    }

    /// Committed velocity at the free nodes (natural order, centre first), m/s.
    pub fn velocity(&self) -> Vec<f64> {
        let (pairs, (_, v_middle)) = self.committed();
        self.solver
            .layout()
            .natural(pairs.map(|(_, v)| v), v_middle)
    }

    /// [`Self::deflection`] written into `out` (length [`Plate::n_free`]), without
    /// allocating: for observers that read the state every step.
    pub fn deflection_into(&self, out: &mut [f64]) {
        let (pairs, (w_middle, _)) = self.committed();
        let layout = self.solver.layout();
        layout.natural_into(pairs.map(|(w, _)| w), w_middle, out);
    }

    /// [`Self::velocity`] written into `out` (length [`Plate::n_free`]), without
    /// allocating.
    pub fn velocity_into(&self, out: &mut [f64]) {
        let (pairs, (_, v_middle)) = self.committed();
        let layout = self.solver.layout();
        layout.natural_into(pairs.map(|(_, v)| v), v_middle, out);
    }

    /// Committed deflection of the centre node, m (O(1)).
    pub fn centre_deflection(&self) -> f64 {
        let layout = self.solver.layout();
        let p = layout.top_offset;
        let node = match self.nodes.get(p) {
            Some(node) if layout.middle > 0 => node,
            _ => &self.middle,
        };
        match self.pending {
            Some(loads) => node.advanced(node.free, loads, self.two_over_dt).0.top(),
            None => node.w.top(),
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
        let (w_pairs, v_pairs) = (layout.pairs_of(w), layout.pairs_of(v));
        for ((node, w), v) in self.nodes.iter_mut().zip(w_pairs).zip(v_pairs) {
            (node.w, node.v) = (w, v);
        }
        (self.middle.w, self.middle.v) = (layout.middle_of(w), layout.middle_of(v));
        self.pending = None;
        self.volume = self.plate.swept_volume(w);
        self.volume_rate = self.plate.swept_volume(v);
    }

    /// Starts a step: the unloaded part of w^{n+1}. Call once per step, before
    /// [`Self::trial_swept_volume`] and [`Self::commit`].
    ///
    /// (2D₀ − A)wⁿ + (2M/Δt)vⁿ solved with A gives A⁻¹(2D₀wⁿ + (2M/Δt)vⁿ) − wⁿ, with D₀
    /// the diagonal part of A: a diagonal product instead of a banded one. A pending
    /// commit is applied to each pair as the forward substitution reaches it.
    pub fn begin_step(&mut self) {
        #[cfg(test)]
        if self.reference {
            return self.begin_step_reference();
        }
        let two_over_dt = self.two_over_dt;
        let nodes = &mut self.nodes[..];
        let slot = PairNode::free_mut;
        let store = |node: &mut PairNode, x| node.free = x - node.w;
        if !self.lazy {
            // An eager grid never has a commit pending.
            let mut middle = self.middle.rhs().to_array();
            let rhs = |node: &mut PairNode| node.rhs();
            self.solver.solve_with(nodes, &mut middle, rhs, slot, store);
            self.middle.free = Lanes::from(middle) - self.middle.w;
            self.free_volume = solved_free_volume(nodes, &self.middle);
            return;
        }
        // On a lazy grid the unloaded volume comes from the right-hand sides (the module
        // documentation): three accumulators, so that its chain is a third of the pairs.
        let pending = self.pending.take();
        if let Some(loads) = pending {
            self.middle.advance(loads, two_over_dt);
        }
        let r = self.middle.rhs();
        let mut volume = [
            self.middle.free_volume_term(r),
            Lanes::default(),
            Lanes::default(),
        ];
        let mut middle = r.to_array();
        // Two loops, so that neither tests for the pending loads at every pair.
        if let Some(loads) = pending {
            let rhs = |node: &mut PairNode| {
                node.advance(loads, two_over_dt);
                let r = node.rhs();
                volume = rotate_add(volume, node.free_volume_term(r));
                r
            };
            self.solver.solve_with(nodes, &mut middle, rhs, slot, store);
        } else {
            let rhs = |node: &mut PairNode| {
                let r = node.rhs();
                volume = rotate_add(volume, node.free_volume_term(r));
                r
            };
            self.solver.solve_with(nodes, &mut middle, rhs, slot, store);
        }
        self.middle.free = Lanes::from(middle) - self.middle.w;
        let [a, b, c] = volume;
        self.free_volume = ((a + b) + c).sum();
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

    /// Ends the step with the final step-mean pressure and voltage. On a lazy grid O(1):
    /// the state's update waits for the next [`Self::begin_step`] (module documentation).
    pub fn commit(&mut self, pressure: f64, voltage: f64) {
        #[cfg(test)]
        if self.reference {
            return self.commit_reference(pressure, voltage);
        }
        let loads = Loads::new(pressure, voltage);
        if self.lazy {
            // A second commit without a step between them applies the first one now (an
            // eager grid never has one pending).
            if let Some(first) = self.pending.replace(loads) {
                self.apply(first);
            }
        } else {
            self.apply(loads);
        }
        // The same trapezoidal identity holds for the linear functional ∫(·)dA.
        let volume = self.trial_swept_volume(pressure, voltage);
        self.volume_rate = self.two_over_dt.top() * (volume - self.volume) - self.volume_rate;
        self.volume = volume;
    }

    /// Applies a committed step's loads to the nodes' state (a padding row's constants
    /// are zero, so its state stays zero).
    fn apply(&mut self, loads: Loads) {
        let two_over_dt = self.two_over_dt;
        // Two pairs an iteration: half the loop control.
        let (pairs, odd) = self.nodes.as_chunks_mut::<2>();
        for [a, b] in pairs {
            a.advance(loads, two_over_dt);
            b.advance(loads, two_over_dt);
        }
        if let [node] = odd {
            node.advance(loads, two_over_dt);
        }
        self.middle.advance(loads, two_over_dt);
    }
}
