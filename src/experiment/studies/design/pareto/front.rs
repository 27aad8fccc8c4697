//! One front of the Pareto study: the GP at every point, then the coupled model's
//! confirmation along it, with the nesting rule that spares the points it cannot meet.
//!
//! # Continuation
//! The sequential GP runs point after point along the front, each started from the last
//! design it confirmed (neighbouring problems share most of their fixed point, so a warm
//! start needs fewer iterations than the point's own GP optimum, which is the start when
//! there is no confirmed neighbour yet or the warm start fails).
//!
//! # Nesting
//! Along either sweep the requirements are nested: a tighter bound (a shorter response
//! time, a larger ζ_min) admits a subset of the designs a looser one admits, in the GP and
//! in simulation alike (the simulated puff and threshold of a design do not depend on the
//! bound). So once the sequential GP gave its "cannot meet" verdict
//! ([`DesignError::CoupledInfeasible`]) at a bound, every tighter bound is reported "not
//! attempted" with that looser bound named. This is an inference, not a run: the verdict
//! is the local method's (no step from its iterates repairs the violation), and the
//! inference is that the same method would not meet a tighter bound either. A numerical
//! failure (no convergence, a run over the step budget) says nothing about feasibility
//! and supports no inference.
//!
//! Where the sweep runs from loose to tight (ζ_min upwards) the inference simply ends the
//! walk. Where it runs from tight to loose (the response time upwards), the walk's first
//! confirmed point is preceded only by cold starts (no confirmed neighbour yet), so it is
//! found by bisection over the feasible points, cold starts all: a "cannot meet" verdict
//! moves the lower end up (everything below it is inferred), a confirmation the upper
//! end down; after a numerical failure the rest of the interval is walked point by
//! point as before. The walk then continues from that first confirmed point exactly as
//! without the rule, so where the inference holds (every skipped point would have failed
//! its cold start, as every point below 1.74 µs did in `design_pareto` when all were
//! run) every confirmed point is the one the plain walk confirms; the cold confirmations
//! the bisection found above it are discarded (their runs are counted at their points)
//! because there the walk starts warm.

use super::compute::{ConfirmedPoint, FrontPoint};
use crate::design::plate_law::PlateLaws;
use crate::design::problem::{DesignProblem, Requirements};
use crate::design::sequential::{self, Counter, SequentialSettings, WarmStart};
use crate::design::verify::SimulationSettings;
use crate::design::{DesignError, DesignSolution, GpError};
use crate::experiment::studies::design::design_error;
use crate::experiment::{Context, StudyError};
use rayon::prelude::*;
use std::collections::BTreeMap;

/// How a front's requirement tightens along its sweep, and how a bound is named.
pub(super) struct Sweep<'a> {
    /// The first point's requirement is the tightest (the response time swept upwards).
    pub(super) tighter_first: bool,
    /// The bound of point `i` in words, for the "not attempted" reason.
    pub(super) bound: &'a (dyn Fn(usize) -> String + Sync),
}

/// The sequential GP's outcome at one front point.
struct Attempt {
    confirmed: Option<ConfirmedPoint>,
    unconfirmed: Option<String>,
    /// The warm start it offers the next point.
    start: Option<WarmStart>,
    /// Coupled runs spent.
    runs: usize,
    /// It failed with the coupled model's "cannot meet" verdict (module docs).
    cannot_meet: bool,
}

impl Attempt {
    /// The point inferred from the looser bound `bound` the method cannot meet.
    fn not_attempted(bound: &str) -> Attempt {
        Attempt {
            confirmed: None,
            unconfirmed: Some(format!(
                "not attempted: the looser bound {bound} could not be met (an inference: a \
                 tighter bound admits a subset of the designs)"
            )),
            start: None,
            runs: 0,
            cannot_meet: true,
        }
    }
}

/// One front: the GP at every point (in parallel), then, with confirmation, the
/// sequential GP along it (module docs).
pub(super) fn front(
    ctx: &Context<'_>,
    reqs: &[Requirements],
    laws: PlateLaws,
    confirmation: Option<(&SimulationSettings, &SequentialSettings)>,
    sweep: &Sweep<'_>,
) -> Result<Vec<FrontPoint>, StudyError> {
    let solved: Vec<(DesignProblem, Result<DesignSolution, DesignError>)> = reqs
        .par_iter()
        .map(|r| {
            let problem = DesignProblem::with_laws(r.clone(), laws);
            let solution = problem.solve();
            (problem, solution)
        })
        .collect();
    let mut feasible = Vec::with_capacity(solved.len());
    for (i, (_, solution)) in solved.iter().enumerate() {
        match solution {
            Ok(s) => feasible.push((i, s)),
            Err(DesignError::Program(GpError::Infeasible { .. })) => {}
            Err(e) => return Err(design_error(ctx.experiment, e.clone())),
        }
    }
    // Progress: a point per sequential GP run (a discarded probe's rerun counts once
    // more, up to the front's size), the rest at the end.
    let reported = std::cell::Cell::new(0u64);
    let mut attempts = match confirmation {
        Some((sim, seq)) => {
            let attempt = |pos: usize, warm: Option<&WarmStart>| {
                ctx.check_cancelled()?;
                let (i, gp) = feasible[pos];
                let a = confirm_point(&solved[i].0, gp, warm, sim, seq);
                if reported.get() < reqs.len() as u64 {
                    reported.set(reported.get() + 1);
                    ctx.progress.advance(1);
                }
                Ok(a)
            };
            let bound = |pos: usize| (sweep.bound)(feasible[pos].0);
            confirm_front(feasible.len(), sweep.tighter_first, &attempt, &bound)?
                .into_iter()
                .map(|(pos, a)| (feasible[pos].0, a))
                .collect()
        }
        None => BTreeMap::new(),
    };
    let points = solved
        .into_iter()
        .enumerate()
        .map(|(i, (_, solution))| match solution {
            Ok(s) => {
                let a = attempts.remove(&i);
                FrontPoint {
                    solution: Some(s),
                    infeasible: None,
                    runs: a.as_ref().map(|a| a.runs),
                    confirmed: a.as_ref().and_then(|a| a.confirmed.clone()),
                    unconfirmed: a.and_then(|a| a.unconfirmed),
                }
            }
            Err(e) => FrontPoint {
                solution: None,
                infeasible: Some(e.to_string()),
                confirmed: None,
                unconfirmed: None,
                runs: None,
            },
        })
        .collect();
    ctx.progress.advance(reqs.len() as u64 - reported.get());
    Ok(points)
}

/// What a front point's sequential GP is: position (among the feasible points) and warm
/// start to outcome, or the error that ends the study (a stop request).
type Attempts<'a> = dyn Fn(usize, Option<&WarmStart>) -> Result<Attempt, StudyError> + 'a;

/// The sequential GP at each of `n` feasible points, by position: the walk of the
/// module docs, after the bisection when the sweep starts at its tightest point.
/// `bound(pos)` names a point's bound.
fn confirm_front(
    n: usize,
    tighter_first: bool,
    attempt: &Attempts<'_>,
    bound: &dyn Fn(usize) -> String,
) -> Result<BTreeMap<usize, Attempt>, StudyError> {
    let (first, mut done, mut search_runs) = if tighter_first {
        first_confirmed(n, attempt)?
    } else {
        (0, BTreeMap::new(), BTreeMap::new())
    };
    let mut warm: Option<WarmStart> = None;
    let mut failed: Option<usize> = None;
    for pos in first..n {
        let a = match (failed, done.remove(&pos)) {
            (Some(f), _) => Attempt::not_attempted(&bound(f)),
            // The bisection's cold confirmation of the walk's first point: the walk's own.
            (None, Some(a)) => a,
            (None, None) => {
                let mut a = attempt(pos, warm.as_ref())?;
                a.runs += search_runs.remove(&pos).unwrap_or(0);
                a
            }
        };
        warm = a.start.or(warm);
        if a.cannot_meet && !tighter_first {
            failed = failed.or(Some(pos));
        }
        done.insert(pos, a);
    }
    // Below the first confirmed point: the probes, and the inferences from them (every
    // point the bisection skipped lies below a probe with the verdict).
    for pos in 0..first {
        if done.contains_key(&pos) {
            continue;
        }
        let looser = (pos + 1..first).find(|q| done.get(q).is_some_and(|a| a.cannot_meet));
        let a = match looser {
            Some(q) => Attempt::not_attempted(&bound(q)),
            None => attempt(pos, None)?,
        };
        done.insert(pos, a);
    }
    Ok(done)
}

/// The bisection of the module docs over `n` feasible points (by position), cold
/// starts all: the position of the first confirmed point (`n` when none), the attempts
/// at and below it, and the runs of the cold confirmations above it (discarded).
#[allow(clippy::type_complexity)]
fn first_confirmed(
    n: usize,
    attempt: &Attempts<'_>,
) -> Result<(usize, BTreeMap<usize, Attempt>, BTreeMap<usize, usize>), StudyError> {
    let mut probed: BTreeMap<usize, Attempt> = BTreeMap::new();
    // Below `lo` every position failed its cold start or is inferred to; `hi` is the
    // lowest position confirmed so far.
    let (mut lo, mut hi) = (0, n);
    let mut walking = false;
    while lo < hi {
        let mid = if walking { lo } else { lo + (hi - lo) / 2 };
        let a = match probed.remove(&mid) {
            Some(a) => a,
            None => attempt(mid, None)?,
        };
        if a.confirmed.is_some() {
            hi = mid;
        } else if a.cannot_meet || walking {
            lo = mid + 1;
        } else {
            // A numerical failure: no inference from it; walk the interval instead.
            walking = true;
        }
        probed.insert(mid, a);
    }
    let above = probed.split_off(&(hi + 1));
    let search_runs = above.into_iter().map(|(p, a)| (p, a.runs)).collect();
    Ok((hi, probed, search_runs))
}

/// The sequential GP of a front point, from `warm` when given (and from the point's own
/// GP optimum `gp` when that fails): the confirmed point, or why there is none (a point
/// the coupled model cannot meet stays on the GP's front with its reason), the warm
/// start it offers the next point, and the runs it took (both starts').
fn confirm_point(
    problem: &DesignProblem,
    gp: &DesignSolution,
    warm: Option<&WarmStart>,
    sim: &SimulationSettings,
    seq: &SequentialSettings,
) -> Attempt {
    let spent = Counter::default();
    let attempt = |start: Option<&WarmStart>| {
        let counter = Counter::default();
        let result = sequential::confirm_counted(problem, gp, start, sim, seq, None, &counter);
        spent.add(counter.get());
        result
    };
    let warm_result = warm.map(|w| attempt(Some(w)));
    let (result, warm_started) = match warm_result {
        Some(Ok(c)) => (Ok(c), true),
        _ => (attempt(None), false),
    };
    match result {
        Ok(c) => {
            let ratios = c.ratios(problem);
            Attempt {
                confirmed: Some(ConfirmedPoint {
                    design: c.design.design,
                    velocity: c.design.run.peak_velocity,
                    inflow_ratio: c.design.run.inflow_ratio(),
                    puff_duration: c.design.puff_duration(),
                    puff_ratio: ratios.puff,
                    damping_ratio: ratios.inflow,
                    iterations: c.iterations.len() - 1,
                    simulations: c.simulations,
                    warm_started,
                }),
                unconfirmed: None,
                start: Some(WarmStart::from_confirmed(&c)),
                runs: spent.get(),
                cannot_meet: false,
            }
        }
        Err(e) => Attempt {
            confirmed: None,
            cannot_meet: matches!(e, DesignError::CoupledInfeasible { .. }),
            unconfirmed: Some(e.to_string()),
            start: None,
            runs: spent.get(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::problem::{DESIGN_VARIABLES, DesignVector};
    use std::cell::RefCell;

    /// What a synthetic point gives.
    #[derive(Clone, Copy, PartialEq, Debug)]
    enum Outcome {
        Confirmed,
        CannotMeet,
        Numerical,
    }
    use Outcome::*;

    fn outcome(o: Outcome, runs: usize) -> Attempt {
        let start = WarmStart {
            design: DesignVector::from_slice(&[1e-5; DESIGN_VARIABLES]),
            threshold_radius: None,
        };
        let confirmed = ConfirmedPoint {
            design: start.design,
            velocity: 1.0,
            inflow_ratio: 0.0,
            puff_duration: 1e-6,
            puff_ratio: None,
            damping_ratio: None,
            iterations: 1,
            simulations: runs,
            warm_started: false,
        };
        Attempt {
            confirmed: (o == Confirmed).then_some(confirmed),
            unconfirmed: (o != Confirmed).then(|| format!("{o:?}")),
            start: (o == Confirmed).then_some(start),
            runs,
            cannot_meet: o == CannotMeet,
        }
    }

    /// The walk and bisection over `outcomes` (the same cold or warm): every point's
    /// unconfirmed reason (None: confirmed), and the calls made (position, warm).
    fn run(outcomes: &[Outcome], tighter_first: bool) -> (Vec<Option<String>>, Vec<(usize, bool)>) {
        let calls = RefCell::new(vec![]);
        let attempt = |pos: usize, warm: Option<&WarmStart>| {
            calls.borrow_mut().push((pos, warm.is_some()));
            Ok(outcome(outcomes[pos], 10))
        };
        let bound = |pos: usize| format!("#{pos}");
        let done = confirm_front(outcomes.len(), tighter_first, &attempt, &bound).expect("runs");
        assert_eq!(done.len(), outcomes.len());
        let reasons = done.into_values().map(|a| a.unconfirmed).collect();
        (reasons, calls.into_inner())
    }

    /// The plain walk (no rule): reasons and calls.
    fn plain(outcomes: &[Outcome]) -> Vec<Option<String>> {
        outcomes
            .iter()
            .map(|&o| (o != Confirmed).then(|| format!("{o:?}")))
            .collect()
    }

    #[test]
    fn the_tight_first_front_is_bisected_to_its_first_confirmed_point() {
        // The design_pareto pattern: 13 bounds the coupled model cannot meet below 27 it
        // meets, of 40.
        let outcomes: Vec<Outcome> = (0..40)
            .map(|i| if i < 13 { CannotMeet } else { Confirmed })
            .collect();
        let (reasons, calls) = run(&outcomes, true);
        // Every confirmed point as in the plain walk, each from the previous one's design
        // but the first, which is the bisection's cold start (not run twice).
        assert_eq!(reasons[13..], plain(&outcomes)[13..]);
        let warm: Vec<usize> = calls.iter().filter(|c| c.1).map(|c| c.0).collect();
        assert_eq!(warm, (14..40).collect::<Vec<_>>());
        assert_eq!(calls.iter().filter(|c| c.0 == 13).count(), 1);
        // Below it: at most ⌈log2 40⌉ = 6 cold probes in all, the rest inferred from a
        // looser probe with the verdict.
        let probes: Vec<_> = calls.iter().filter(|c| !c.1).collect();
        assert!(probes.len() <= 6, "{probes:?}");
        for (i, r) in reasons[..13].iter().enumerate() {
            let r = r.as_deref().expect("unconfirmed");
            if let Some(b) = r.strip_prefix("not attempted: the looser bound #") {
                let q: usize = b.split(' ').next().unwrap().parse().unwrap();
                assert!(q > i && q < 13 && calls.contains(&(q, false)), "{i}: {r}");
            } else {
                assert_eq!(r, "CannotMeet");
            }
        }
        assert!(
            reasons[..13]
                .iter()
                .flatten()
                .any(|r| r.starts_with("not attempted"))
        );
    }

    #[test]
    fn a_numerical_failure_supports_no_inference() {
        // Numerical failures at 10 and 11 (11 probed by the bisection): nothing below 11
        // is inferred from it, the rest of the interval is walked point by point.
        let outcomes: Vec<Outcome> = (0..24)
            .map(|i| match i {
                0..=9 => CannotMeet,
                10..=11 => Numerical,
                _ => Confirmed,
            })
            .collect();
        let (reasons, _) = run(&outcomes, true);
        assert_eq!(reasons[10..], plain(&outcomes)[10..]);
        assert_eq!(reasons[10].as_deref(), Some("Numerical"));
        // A numerical failure first: the walk's confirmed point after it is still found.
        let (reasons, _) = run(&[Numerical, Confirmed, Confirmed], true);
        assert_eq!(reasons, plain(&[Numerical, Confirmed, Confirmed]));
        let none = [CannotMeet; 5];
        let (reasons, calls) = run(&none, true);
        assert!(reasons.iter().all(Option::is_some));
        assert!(calls.len() <= 3, "{calls:?}");
    }

    #[test]
    fn the_loose_first_front_stops_at_its_first_verdict() {
        let outcomes = [
            Confirmed, Numerical, Confirmed, CannotMeet, Confirmed, Confirmed,
        ];
        let (reasons, calls) = run(&outcomes, false);
        // Through the numerical failure; from the verdict at 3 on, nothing is attempted.
        assert_eq!(reasons[..4], plain(&outcomes)[..4]);
        assert!(calls.iter().all(|c| c.0 <= 3));
        for r in &reasons[4..] {
            assert_eq!(
                r.as_deref()
                    .map(|r| r.starts_with("not attempted: the looser bound #3 ")),
                Some(true)
            );
        }
        // Warm from the last confirmed point after the first.
        assert_eq!(calls[..3], [(0, false), (1, true), (2, true)]);
    }
}
