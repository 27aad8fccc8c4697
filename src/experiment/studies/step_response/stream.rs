//! The measurements of one step response, taken on the full-rate stream of samples as
//! the run produces them, so that memory does not grow with the number of steps: only
//! the plotted series is stored (every `stride`-th sample, uniformly — the CSV is a
//! u(t) boundary condition), and everything the metrics need is kept online.
//!
//! Every measurement is the one a stored history would give, to the last bit (the same
//! operations in the same order): the puff ([`PuffTracker`]), the volumes out and back
//! in after the peak, the puff's duration at a level relative to the peak, and the
//! zero crossings and lobe extremes of the oscillation after it. Whatever is measured
//! "after the peak" restarts when a higher peak comes. The duration's rise crossing is
//! the last sample below the level before the peak: a stack of the samples that could
//! still be it ([`RiseCandidates`]), which holds the rise from the level to the peak.

use crate::experiment::studies::common::puff::PuffTracker;
use std::f64::consts::PI;

/// Most rise candidates kept: the samples of a puff's rise from its level to its peak
/// at full rate (a few hundred at the default Δt). Beyond it the rise is not measured.
pub const RISE_CAP: usize = 1 << 20;
/// Most oscillation lobes kept (a run shows a handful; the fit needs two).
pub const LOBE_CAP: usize = 1 << 16;

/// Bytes of one rise candidate (two samples).
pub const RISE_CANDIDATE_BYTES: f64 = 32.0;

/// The online measurements of one run.
#[derive(Debug, Clone)]
pub struct StepRecord {
    stride: usize,
    level_fraction: f64,
    area: f64,
    floor: f64,
    /// Samples seen.
    count: usize,
    previous: (f64, f64),
    /// The plotted series (t µs, Ū m/s).
    pub points: Vec<[f64; 2]>,
    /// The puff.
    pub puff: PuffTracker,
    peak_index: usize,
    /// Volume pushed out, m³ (over the whole run).
    pub outflow: f64,
    /// Volume drawn in after the peak, m³.
    pub inflow: f64,
    rise: RiseCandidates,
    rise_crossing: Option<f64>,
    fall_crossing: Option<f64>,
    oscillation: Lobes,
}

impl StepRecord {
    /// A run through an orifice of `radius` (m), keeping every `stride`-th sample, with
    /// the puff duration taken at `level_fraction` of the peak and lobes below `floor` of
    /// the peak left out.
    pub fn new(radius: f64, stride: usize, level_fraction: f64, floor: f64) -> StepRecord {
        StepRecord {
            stride: stride.max(1),
            level_fraction,
            area: PI * radius * radius,
            floor,
            count: 0,
            previous: (f64::NAN, f64::NAN),
            points: vec![],
            puff: PuffTracker::new(),
            peak_index: 0,
            outflow: 0.0,
            inflow: 0.0,
            rise: RiseCandidates::default(),
            rise_crossing: None,
            fall_crossing: None,
            oscillation: Lobes::default(),
        }
    }

    /// Takes the next sample (times increasing).
    pub fn push(&mut self, t: f64, u: f64) {
        let i = self.count;
        if i.is_multiple_of(self.stride) {
            self.points.push([t * 1e6, u]);
        }
        if i > 0 {
            self.segment(self.previous, (t, u));
        }
        let peak_time = self.puff.peak_time;
        self.puff.push(t, u);
        let level = self.level_fraction * self.puff.peak;
        self.rise.link(i, (t, u));
        if self.puff.peak_time != peak_time || i == 0 {
            // A new peak (or the first sample, where the search starts): everything
            // measured after the peak starts again.
            self.peak_index = i;
            self.inflow = 0.0;
            self.fall_crossing = None;
            self.oscillation = Lobes::default();
            self.rise_crossing = self.rise.last_below(level);
        } else if u < level {
            self.rise.restart();
        }
        self.rise.push(i, (t, u));
        self.previous = (t, u);
        self.count += 1;
    }

    /// The segment from sample i − 1 to sample i (i = `count`).
    fn segment(&mut self, (t0, u0): (f64, f64), (t1, u1): (f64, f64)) {
        let flux = 0.5 * (u0 + u1) * (t1 - t0) * self.area;
        let after_peak = self.count > self.peak_index;
        if flux >= 0.0 {
            self.outflow += flux;
        } else if after_peak {
            self.inflow -= flux;
        }
        if after_peak {
            let level = self.level_fraction * self.puff.peak;
            if self.fall_crossing.is_none() && u0 >= level && u1 < level {
                self.fall_crossing = Some(crossing(t0, u0, t1, u1, level));
            }
            self.oscillation
                .push((t0, u0), (t1, u1), self.floor * self.puff.peak);
        }
    }

    /// How long Ū stays at or above the level around the peak (None when it does not
    /// rise through it before the peak and fall through it after, or when the rise was
    /// longer than [`RISE_CAP`] samples).
    pub fn puff_duration(&self) -> Option<f64> {
        self.rise_crossing
            .zip(self.fall_crossing)
            .map(|(a, b)| b - a)
    }

    /// True when the rise to the peak held more candidates than [`RISE_CAP`].
    pub fn rise_truncated(&self) -> bool {
        self.rise.truncated
    }

    /// Frequency and decay rate of the oscillation after the peak, and the lobes
    /// used: zero crossings give the half periods, the extremes of the lobes between
    /// them the decay (log-linear fit). None with fewer than two lobes above the floor.
    pub fn oscillation(&self) -> Option<(f64, f64, usize)> {
        self.oscillation.measure()
    }
}

/// Time where the segment (t0, u0)–(t1, u1) crosses `level`.
pub fn crossing(t0: f64, u0: f64, t1: f64, u1: f64, level: f64) -> f64 {
    t0 + (t1 - t0) * (level - u0) / (u1 - u0)
}

/// A rise candidate: its index, its sample and the sample after it.
type Candidate = (usize, (f64, f64), Option<(f64, f64)>);

/// The samples that may still be the last one below the puff level before the peak:
/// the strict suffix minima of the samples since the last one below the current level
/// (a later sample ≤ an earlier one makes it irrelevant), each with its successor.
#[derive(Debug, Clone, Default)]
struct RiseCandidates {
    /// (index, sample, next sample), values strictly increasing.
    stack: Vec<Candidate>,
    truncated: bool,
}

impl RiseCandidates {
    /// Gives the top its successor when sample `i` follows it.
    fn link(&mut self, i: usize, sample: (f64, f64)) {
        if let Some(top) = self.stack.last_mut()
            && top.0 + 1 == i
        {
            top.2 = Some(sample);
        }
    }

    /// Adds sample `i`, dropping the candidates it makes irrelevant.
    fn push(&mut self, i: usize, sample: (f64, f64)) {
        while self.stack.last().is_some_and(|top| top.1.1 >= sample.1) {
            self.stack.pop();
        }
        if self.stack.len() >= RISE_CAP {
            self.truncated = true;
            self.stack.drain(..RISE_CAP / 2);
        }
        self.stack.push((i, sample, None));
    }

    /// A sample below every level to come: no earlier one can be the crossing.
    fn restart(&mut self) {
        self.stack.clear();
    }

    /// The crossing of `level` by the segment from the last candidate below it to its
    /// successor; the candidates under it can no longer be the crossing (the level only
    /// grows) and are dropped.
    fn last_below(&mut self, level: f64) -> Option<f64> {
        let below = self.stack.partition_point(|c| c.1.1 < level);
        if below == 0 || self.truncated {
            return None;
        }
        let (_, (t0, u0), next) = self.stack[below - 1];
        self.stack.drain(..below - 1);
        next.filter(|(_, u1)| *u1 >= level)
            .map(|(t1, u1)| crossing(t0, u0, t1, u1, level))
    }
}

/// Zero crossings and lobe extremes after the peak, up to the first lobe below the
/// floor (nothing after it is used).
#[derive(Debug, Clone)]
struct Lobes {
    crossings: Vec<f64>,
    lobes: Vec<(f64, f64)>,
    extreme: (f64, f64),
    /// The last lobe is below the floor: nothing more is recorded.
    below_floor: bool,
}

impl Default for Lobes {
    fn default() -> Self {
        Lobes {
            crossings: vec![],
            lobes: vec![],
            extreme: (f64::NAN, 0.0),
            below_floor: false,
        }
    }
}

impl Lobes {
    /// The segment (t0, u0)–(t1, u1); lobes at or below `floor` (m/s) end the record.
    fn push(&mut self, (t0, u0): (f64, f64), (t1, u1): (f64, f64), floor: f64) {
        if self.below_floor || self.lobes.len() >= LOBE_CAP {
            return;
        }
        if u1.abs() > self.extreme.1.abs() {
            self.extreme = (t1, u1);
        }
        if (u0 > 0.0) != (u1 > 0.0) {
            if !self.crossings.is_empty() {
                self.lobes.push(self.extreme);
                if self.extreme.1.abs() <= floor {
                    self.below_floor = true;
                    return;
                }
            }
            self.crossings.push(crossing(t0, u0, t1, u1, 0.0));
            self.extreme = (f64::NAN, 0.0);
        }
    }

    fn measure(&self) -> Option<(f64, f64, usize)> {
        let significant = self.lobes.len() - usize::from(self.below_floor);
        if significant < 2 {
            return None;
        }
        let half_periods: Vec<f64> = self.crossings[..=significant]
            .windows(2)
            .map(|w| w[1] - w[0])
            .collect();
        let alpha = PI / (half_periods.iter().sum::<f64>() / half_periods.len() as f64);
        // Least-squares slope of ln|lobe| against its time.
        let pts: Vec<(f64, f64)> = self.lobes[..significant]
            .iter()
            .map(|(t, u)| (*t, u.abs().ln()))
            .collect();
        let n = pts.len() as f64;
        let (mt, my) = pts
            .iter()
            .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
        let (sty, stt) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
            (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
        });
        Some((alpha, -sty / stt, significant))
    }
}

#[cfg(test)]
mod tests {
    //! The online measurements against the stored-history ones they replace (kept here
    //! as the oracle, as they were in `compute.rs`): equal to the last bit.
    use super::*;

    fn puff_duration(history: &[(f64, f64)], i_peak: usize, level: f64) -> Option<f64> {
        let rise = history[..=i_peak]
            .windows(2)
            .rev()
            .find(|w| w[0].1 < level && w[1].1 >= level)
            .map(|w| crossing(w[0].0, w[0].1, w[1].0, w[1].1, level));
        let fall = history[i_peak..]
            .windows(2)
            .find(|w| w[0].1 >= level && w[1].1 < level)
            .map(|w| crossing(w[0].0, w[0].1, w[1].0, w[1].1, level));
        rise.zip(fall).map(|(a, b)| b - a)
    }

    fn volumes(history: &[(f64, f64)], i_peak: usize, radius: f64) -> (f64, f64) {
        let area = PI * radius * radius;
        let (mut outflow, mut inflow) = (0.0, 0.0);
        for (i, w) in history.windows(2).enumerate() {
            let flux = 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0) * area;
            if flux >= 0.0 {
                outflow += flux;
            } else if i >= i_peak {
                inflow -= flux;
            }
        }
        (outflow, inflow)
    }

    fn measure_oscillation(
        history: &[(f64, f64)],
        from: usize,
        peak: f64,
        floor: f64,
    ) -> Option<(f64, f64, usize)> {
        let mut crossings = vec![];
        let mut lobes: Vec<(f64, f64)> = vec![];
        let mut extreme = (f64::NAN, 0.0f64);
        for w in history[from..].windows(2) {
            let ((t0, u0), (t1, u1)) = (w[0], w[1]);
            if u1.abs() > extreme.1.abs() {
                extreme = (t1, u1);
            }
            if (u0 > 0.0) != (u1 > 0.0) {
                if !crossings.is_empty() {
                    lobes.push(extreme);
                }
                crossings.push(crossing(t0, u0, t1, u1, 0.0));
                extreme = (f64::NAN, 0.0);
            }
        }
        let significant = lobes
            .iter()
            .take_while(|(_, u)| u.abs() > floor * peak)
            .count();
        if significant < 2 {
            return None;
        }
        let half_periods: Vec<f64> = crossings[..=significant]
            .windows(2)
            .map(|w| w[1] - w[0])
            .collect();
        let alpha = PI / (half_periods.iter().sum::<f64>() / half_periods.len() as f64);
        let pts: Vec<(f64, f64)> = lobes[..significant]
            .iter()
            .map(|(t, u)| (*t, u.abs().ln()))
            .collect();
        let n = pts.len() as f64;
        let (mt, my) = pts
            .iter()
            .fold((0.0, 0.0), |(a, b), (t, y)| (a + t / n, b + y / n));
        let (sty, stt) = pts.iter().fold((0.0, 0.0), |(a, b), (t, y)| {
            (a + (t - mt) * (y - my), b + (t - mt) * (t - mt))
        });
        Some((alpha, -sty / stt, significant))
    }

    /// Streams `history` and compares every measurement with the stored-history one.
    fn assert_same(history: &[(f64, f64)], stride: usize, level: f64, floor: f64) {
        let radius = 3.8e-6;
        let mut record = StepRecord::new(radius, stride, level, floor);
        let mut puff = PuffTracker::new();
        for &(t, u) in history {
            record.push(t, u);
            puff.push(t, u);
        }
        let i_peak = history
            .iter()
            .position(|&(t, _)| t == puff.peak_time)
            .unwrap_or(0);
        assert_eq!(record.puff, puff);
        let points: Vec<[f64; 2]> = history
            .iter()
            .step_by(stride)
            .map(|&(t, u)| [t * 1e6, u])
            .collect();
        assert_eq!(record.points, points);
        assert_eq!(
            (record.outflow, record.inflow),
            volumes(history, i_peak, radius)
        );
        assert_eq!(
            record.puff_duration(),
            puff_duration(history, i_peak, level * puff.peak)
        );
        assert_eq!(
            record.oscillation(),
            measure_oscillation(history, i_peak, puff.peak, floor)
        );
    }

    /// A puff: the step's dip, a rise with a wobble, a decaying oscillation.
    fn puff(n: usize, dt: f64, wobble: f64, decay: f64) -> Vec<(f64, f64)> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let dip = -0.02 * (-t / 2e-3).exp() * (t / 1e-3).min(1.0);
                let rise = (t / 0.01).powi(2) * (-(t / 0.01)).exp() * 7.4;
                let shake = wobble * (t * 2000.0).sin();
                let ring = (-decay * t).exp() * (t * 900.0).cos() * 0.3 * (t / 0.02).min(1.0);
                (t, dip + rise + shake + ring)
            })
            .collect()
    }

    #[test]
    fn online_measurements_equal_those_of_the_stored_history() {
        for (wobble, decay, level, floor) in [
            (0.0, 40.0, 0.5, 1e-6),
            (0.05, 40.0, 0.5, 1e-6),
            (0.2, 10.0, 0.3, 1e-2),
            (0.0, 400.0, 0.9, 1e-6),
            (0.3, 0.0, 0.5, 1e-6),
        ] {
            let h = puff(20_000, 1e-5, wobble, decay);
            for stride in [1, 7, 1000] {
                assert_same(&h, stride, level, floor);
            }
        }
        // Later, higher peaks restart everything measured after the peak.
        let h: Vec<(f64, f64)> = (0..5000)
            .map(|i| {
                let t = i as f64 * 1e-4;
                (t, (t * 30.0).sin() * (1.0 + t) + 0.1 * (t * 7.0).cos())
            })
            .collect();
        assert_same(&h, 3, 0.5, 1e-6);
        // Never above zero: the peak stays at t = 0.
        let h: Vec<(f64, f64)> = (0..100).map(|i| (i as f64, -(i as f64))).collect();
        assert_same(&h, 10, 0.5, 1e-6);
    }

    #[test]
    fn oscillation_is_measured_from_the_lobes() {
        let (alpha, lambda) = (2.0, 0.3);
        let mut record = StepRecord::new(1.0, 100, 0.5, 1e-6);
        for i in 0..20_000 {
            let t = i as f64 * 1e-3;
            record.push(t, (-lambda * t).exp() * (alpha * t).cos());
        }
        let (a, l, lobes) = record.oscillation().unwrap();
        assert!(lobes > 5);
        assert!((a / alpha - 1.0).abs() < 1e-3, "{a}");
        assert!((l / lambda - 1.0).abs() < 1e-2, "{l}");
    }

    #[test]
    fn a_monotone_rise_keeps_its_candidates_only() {
        // A rising ramp keeps the samples from the level (half the peak) up as
        // candidates; once the decay after the peak falls below the level, one is left.
        let mut record = StepRecord::new(1.0, 1, 0.5, 1e-6);
        for i in 0..1000 {
            record.push(i as f64, i as f64);
        }
        assert!(
            record.rise.stack.len() <= 502,
            "{}",
            record.rise.stack.len()
        );
        for i in 0..1000 {
            record.push(1000.0 + i as f64, 999.0 - i as f64);
        }
        assert_eq!(record.rise.stack.len(), 1);
        assert_eq!(record.puff_duration(), Some(1000.0));
    }
}
