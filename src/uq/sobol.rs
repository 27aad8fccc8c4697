//! Sobol sensitivity indices from the runs of a [`SaltelliDesign`].
//!
//! With f_A, f_B, f_ABi the outputs on A, B and A_B^(i) (rows j = 1…N) and V the variance of
//! the outputs on A and B together:
//!
//! * first order (Saltelli et al. 2010, Table 2 (b)):
//!   S_i = (1/N) Σ_j f_B,j (f_ABi,j − f_A,j) / V;
//! * total (Jansen 1999, "Analysis of variance designs for model output", Comput. Phys.
//!   Commun. 117, 35–43; Saltelli et al. 2010, Table 2 (f)):
//!   S_Ti = (1/(2N)) Σ_j (f_A,j − f_ABi,j)² / V.
//!
//! The outputs are centred on their mean first: it leaves both estimators' expectations
//! unchanged and removes the variance a large mean adds to the first-order sum (a
//! frequency of 4·10⁵ Hz scattered by 10⁴ Hz would otherwise drown S_i in noise).
//!
//! Confidence intervals: the percentile bootstrap (Efron & Tibshirani 1993, §13.3): rows j
//! resampled with replacement (A, B and every A_B^(i) keep their row together), every index
//! recomputed, and the α/2 and 1 − α/2 quantiles of the replicates taken ([`Bootstrap`];
//! 95 % and 1000 resamples by default, seeded). For a scrambled Sobol design the rows are
//! not independent and the true error is smaller, so the interval is conservative there.
//!
//! [`MIN_BASE_SAMPLES`] = 64: the intervals' widths fall as N^(−1/2) (at N = 1024 the tests
//! measure mean 95 % widths of 0.05–0.18 on Ishigami's indices), so at N = 64 they are
//! 0.2–0.7, a good part of the index range [0, 1]; fewer rows than that and a ranking of the
//! parameters means nothing, and the bootstrap draws its percentiles from too few distinct
//! rows to trust.
//!
//! A row of the design whose output is missing in any of its d + 2 runs (a failed or
//! unmeasurable sample) is left out of every estimate and reported in
//! [`SobolIndices::rows_dropped`].

use super::sampling::SaltelliDesign;
use super::{Result, UqError, require_level};
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;
use statrs::statistics::{Data, OrderStatistics};

/// Fewest base samples N accepted (module docs).
pub const MIN_BASE_SAMPLES: usize = 64;
/// Fewest bootstrap resamples accepted: at 95 % each tail then holds ≥ 5 replicates.
pub const MIN_RESAMPLES: usize = 200;

/// Settings of the percentile bootstrap.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bootstrap {
    /// Number of resamples.
    pub resamples: usize,
    /// Confidence level of the intervals, e.g. 0.95.
    pub level: f64,
    /// Seed of the resampling.
    pub seed: u64,
}

impl Default for Bootstrap {
    fn default() -> Self {
        Bootstrap {
            resamples: 1000,
            level: 0.95,
            seed: 0,
        }
    }
}

/// An index with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IndexEstimate {
    /// The estimate from every usable row.
    pub value: f64,
    /// Lower end of the bootstrap interval.
    pub lower: f64,
    /// Upper end of the bootstrap interval.
    pub upper: f64,
}

impl IndexEstimate {
    /// Whether `x` lies in the interval.
    pub fn covers(&self, x: f64) -> bool {
        self.lower <= x && x <= self.upper
    }

    /// Width of the interval.
    pub fn width(&self) -> f64 {
        self.upper - self.lower
    }
}

/// First-order and total indices of one output.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SobolIndices {
    /// S_i, one per parameter.
    pub first_order: Vec<IndexEstimate>,
    /// S_Ti, one per parameter.
    pub total: Vec<IndexEstimate>,
    /// Variance of the output over A and B.
    pub variance: f64,
    /// Confidence level of the intervals.
    pub level: f64,
    /// Base rows used.
    pub rows_used: usize,
    /// Base rows left out because an output was missing.
    pub rows_dropped: Vec<usize>,
}

/// The outputs of a design split into its blocks, usable rows only.
#[derive(Debug, Clone)]
struct Blocks {
    f_a: Vec<f64>,
    f_b: Vec<f64>,
    f_ab: Vec<Vec<f64>>,
}

fn blocks(design: &SaltelliDesign, outputs: &[Option<f64>]) -> Result<(Blocks, Vec<usize>)> {
    let (n, d) = (design.base_samples(), design.dimension());
    if outputs.len() != design.run_count() {
        return Err(UqError::Length {
            what: "outputs of the Saltelli design",
            expected: design.run_count(),
            got: outputs.len(),
        });
    }
    let value = |block: usize, j: usize| outputs[block * n + j].filter(|v| v.is_finite());
    let (usable, dropped): (Vec<usize>, Vec<usize>) =
        (0..n).partition(|&j| (0..d + 2).all(|b| value(b, j).is_some()));
    if usable.len() < MIN_BASE_SAMPLES {
        return Err(UqError::TooFewUsable {
            what: "Sobol indices".into(),
            usable: usable.len(),
            total: n,
            minimum: MIN_BASE_SAMPLES,
        });
    }
    let column = |block: usize| -> Vec<f64> {
        usable
            .iter()
            .map(|&j| value(block, j).unwrap_or(f64::NAN))
            .collect()
    };
    let mut f = Blocks {
        f_a: column(0),
        f_b: column(1),
        f_ab: (0..d).map(|i| column(2 + i)).collect(),
    };
    let count = 2 * usable.len();
    let mean = f.f_a.iter().chain(&f.f_b).sum::<f64>() / count as f64;
    for v in f
        .f_a
        .iter_mut()
        .chain(&mut f.f_b)
        .chain(f.f_ab.iter_mut().flatten())
    {
        *v -= mean;
    }
    Ok((f, dropped))
}

/// Variance of f_A and f_B together over `rows` (unbiased).
fn variance(f_a: &[f64], f_b: &[f64], rows: &[usize]) -> f64 {
    let n = 2 * rows.len();
    let mean = rows.iter().map(|&j| f_a[j] + f_b[j]).sum::<f64>() / n as f64;
    let ss: f64 = rows
        .iter()
        .map(|&j| (f_a[j] - mean).powi(2) + (f_b[j] - mean).powi(2))
        .sum();
    ss / (n - 1) as f64
}

/// Saltelli 2010's first-order estimator over `rows`, as a fraction of `v`.
fn first_order(f_a: &[f64], f_b: &[f64], f_abi: &[f64], rows: &[usize], v: f64) -> f64 {
    let sum: f64 = rows.iter().map(|&j| f_b[j] * (f_abi[j] - f_a[j])).sum();
    sum / rows.len() as f64 / v
}

/// Jansen's total-effect estimator over `rows`, as a fraction of `v`.
fn total(f_a: &[f64], f_abi: &[f64], rows: &[usize], v: f64) -> f64 {
    let sum: f64 = rows.iter().map(|&j| (f_a[j] - f_abi[j]).powi(2)).sum();
    0.5 * sum / rows.len() as f64 / v
}

/// Every index over `rows`: S_1…S_d then S_T1…S_Td.
fn all_indices(f: &Blocks, rows: &[usize]) -> Vec<f64> {
    let v = variance(&f.f_a, &f.f_b, rows);
    let s1 = f
        .f_ab
        .iter()
        .map(|abi| first_order(&f.f_a, &f.f_b, abi, rows, v));
    let st = f.f_ab.iter().map(|abi| total(&f.f_a, abi, rows, v));
    s1.chain(st).collect()
}

fn check_variance(f: &Blocks, rows: &[usize]) -> Result<f64> {
    let v = variance(&f.f_a, &f.f_b, rows);
    if v > 0.0 && v.is_finite() {
        Ok(v)
    } else {
        Err(UqError::NoVariance {
            what: "the output".into(),
            variance: v,
        })
    }
}

/// S_i and S_Ti without intervals (convergence studies, quick looks).
pub fn point_estimates(
    design: &SaltelliDesign,
    outputs: &[Option<f64>],
) -> Result<(Vec<f64>, Vec<f64>)> {
    let (f, _) = blocks(design, outputs)?;
    let rows: Vec<usize> = (0..f.f_a.len()).collect();
    check_variance(&f, &rows)?;
    let mut s1 = all_indices(&f, &rows);
    let st = s1.split_off(design.dimension());
    Ok((s1, st))
}

/// Percentile-bootstrap intervals of every value `estimator` returns.
fn bootstrap_intervals(
    f: &Blocks,
    bootstrap: &Bootstrap,
    estimator: impl Fn(&Blocks, &[usize]) -> Vec<f64>,
) -> Vec<(f64, f64)> {
    let n = f.f_a.len();
    let mut replicates: Vec<Vec<f64>> = vec![];
    let mut rng = Pcg64::seed_from_u64(bootstrap.seed);
    let mut resample = vec![0; n];
    for _ in 0..bootstrap.resamples {
        for j in &mut resample {
            *j = rng.random_range(0..n);
        }
        let values = estimator(f, &resample);
        replicates.resize_with(values.len(), || Vec::with_capacity(bootstrap.resamples));
        for (reps, x) in replicates.iter_mut().zip(values) {
            reps.push(x);
        }
    }
    let alpha = 1.0 - bootstrap.level;
    replicates
        .into_iter()
        .map(|reps| {
            let mut data = Data::new(reps);
            (data.quantile(alpha / 2.0), data.quantile(1.0 - alpha / 2.0))
        })
        .collect()
}

/// S_i and S_Ti with percentile-bootstrap intervals.
pub fn sobol_indices(
    design: &SaltelliDesign,
    outputs: &[Option<f64>],
    bootstrap: &Bootstrap,
) -> Result<SobolIndices> {
    let level = require_level(bootstrap.level)?;
    if bootstrap.resamples < MIN_RESAMPLES {
        return Err(UqError::SampleCount {
            what: "bootstrap resamples",
            value: bootstrap.resamples,
            allowed: format!(">= {MIN_RESAMPLES} (each 95 % tail then holds >= 5 replicates)"),
        });
    }
    let (f, rows_dropped) = blocks(design, outputs)?;
    let rows: Vec<usize> = (0..f.f_a.len()).collect();
    let variance = check_variance(&f, &rows)?;
    let values = all_indices(&f, &rows);
    let intervals = bootstrap_intervals(&f, bootstrap, all_indices);
    let mut estimates: Vec<IndexEstimate> = values
        .into_iter()
        .zip(intervals)
        .map(|(value, (lower, upper))| IndexEstimate {
            value,
            lower,
            upper,
        })
        .collect();
    let total = estimates.split_off(design.dimension());
    Ok(SobolIndices {
        first_order: estimates,
        total,
        variance,
        level,
        rows_used: rows.len(),
        rows_dropped,
    })
}
