//! Seeded sample designs on the unit hypercube, and the Saltelli design of Sobol indices.
//!
//! Two methods give points u ∈ (0, 1)^d, mapped to parameter values by each parameter's
//! inverse CDF ([`Distribution::quantile`]):
//!
//! * [`SamplingMethod::MonteCarlo`]: independent uniforms from PCG64 (`rand_pcg::Pcg64`,
//!   O'Neill's PCG-XSL-RR 128/64, a portable, seedable generator with a specified output
//!   stream), via rand's `Open01` so that no variate is 0 or 1. Same seed → same numbers, bit
//!   for bit, on every platform (rand's conversion is pinned by Cargo.lock; the tests pin
//!   the first values).
//! * [`SamplingMethod::Sobol`]: the Sobol sequence with Joe & Kuo's direction numbers and
//!   hash-based Owen scrambling (Burley 2020, "Practical Hash-based Owen Scrambling", JCGT
//!   9(4)), from the `sobol_burley` crate, seeded. Its values carry 23 bits (an f32); the
//!   digits below are filled with an independent uniform from PCG64 — exactly what Owen's
//!   nested uniform scrambling does with the digits beyond a net's resolution — so each
//!   point is uniform in its elementary cell, never 0, and full f64 precision reaches the
//!   inverse CDF. Limits: 2¹⁶ points and 256 dimensions (the crate's tables). A scrambled
//!   Sobol design is a randomised quasi-Monte Carlo design: unbiased, with an error that
//!   falls faster than N^(−1/2) for smooth models; its balance is best at N a power of 2.
//!
//! Why Sobol and not Latin hypercube: a Latin hypercube stratifies each parameter alone,
//! a Sobol net every low-dimensional projection, which is what the Saltelli estimators
//! integrate; a maintained, dependency-free crate provides it with seeding.
//!
//! The Saltelli design (Saltelli et al. 2010, "Variance based sensitivity analysis of model
//! output. Design and estimator for the total sensitivity index", Comput. Phys. Commun. 181,
//! 259–270, §3): two independent N × d matrices A and B (the first and last d columns of one
//! N × 2d design) and, for each parameter i, A_B^(i) = A with its column i taken from B:
//! N(d + 2) runs, laid out as A, B, A_B^(1), …, A_B^(d), N rows each.

use super::distribution::Distribution;
use super::sobol::MIN_BASE_SAMPLES;
use super::{Result, UqError};
use rand::distr::Open01;
use rand::{RngExt, SeedableRng};
use rand_pcg::Pcg64;

/// Largest number of points of the Sobol design (the `sobol_burley` tables).
pub const MAX_SOBOL_POINTS: usize = 1 << 16;
/// Largest number of dimensions of the Sobol design.
pub const MAX_SOBOL_DIMENSIONS: usize = sobol_burley::NUM_DIMENSIONS as usize;
/// Resolution of a `sobol_burley` value, 2⁻²³ (it is an f32 in [0, 1)).
const SOBOL_RESOLUTION: f64 = 1.0 / (1u32 << 23) as f64;

/// How points are placed in the unit hypercube.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SamplingMethod {
    /// Independent uniforms (PCG64).
    MonteCarlo,
    /// Owen-scrambled Sobol sequence.
    Sobol,
}

/// A matrix of samples, one row per sample, one column per parameter (row-major).
#[derive(Debug, Clone, PartialEq)]
pub struct SampleMatrix {
    columns: usize,
    values: Vec<f64>,
}

impl SampleMatrix {
    /// A matrix of `columns` columns from row-major `values`.
    pub fn from_rows(columns: usize, values: Vec<f64>) -> Result<SampleMatrix> {
        if columns == 0 || !values.len().is_multiple_of(columns) {
            return Err(UqError::Length {
                what: "sample matrix values (a whole number of rows)",
                expected: columns.max(1) * (values.len() / columns.max(1)),
                got: values.len(),
            });
        }
        Ok(SampleMatrix { columns, values })
    }

    /// Number of samples.
    pub fn rows(&self) -> usize {
        self.values.len() / self.columns
    }

    /// Number of parameters.
    pub fn columns(&self) -> usize {
        self.columns
    }

    /// Sample `i`.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.values[i * self.columns..(i + 1) * self.columns]
    }

    /// Every sample, in order.
    pub fn iter_rows(&self) -> impl Iterator<Item = &[f64]> {
        self.values.chunks_exact(self.columns)
    }

    /// Column `j` as a vector.
    pub fn column(&self, j: usize) -> Vec<f64> {
        self.iter_rows().map(|r| r[j]).collect()
    }

    /// Maps unit samples to parameter values, column j through `distributions[j]`.
    pub fn to_parameters(&self, distributions: &[Distribution]) -> Result<SampleMatrix> {
        if distributions.len() != self.columns {
            return Err(UqError::Length {
                what: "distributions (one per column)",
                expected: self.columns,
                got: distributions.len(),
            });
        }
        let values = self
            .iter_rows()
            .flat_map(|row| row.iter().zip(distributions).map(|(&u, d)| d.quantile(u)))
            .collect();
        Ok(SampleMatrix {
            columns: self.columns,
            values,
        })
    }
}

/// `rows` points in (0, 1)^`columns` by `method`, from `seed`.
pub fn unit_samples(
    method: SamplingMethod,
    rows: usize,
    columns: usize,
    seed: u64,
) -> Result<SampleMatrix> {
    if columns == 0 {
        return Err(UqError::SampleCount {
            what: "parameters (columns) of a design",
            value: 0,
            allowed: "at least 1".into(),
        });
    }
    let mut rng = Pcg64::seed_from_u64(seed);
    let values = match method {
        SamplingMethod::MonteCarlo => {
            let mut values = sample_buffer("unit samples", rows, columns)?;
            values.extend((0..rows * columns).map(|_| rng.sample::<f64, _>(Open01)));
            values
        }
        SamplingMethod::Sobol => {
            check_sobol(rows, columns)?;
            // The Sobol seed is the 64-bit seed folded to the crate's 32 bits.
            let sobol_seed = (seed ^ (seed >> 32)) as u32;
            let mut values = sample_buffer("unit samples", rows, columns)?;
            for i in 0..rows as u32 {
                for j in 0..columns as u32 {
                    let coarse = f64::from(sobol_burley::sample(i, j, sobol_seed));
                    let fine: f64 = rng.sample(Open01);
                    values.push(coarse + SOBOL_RESOLUTION * fine);
                }
            }
            values
        }
    };
    Ok(SampleMatrix { columns, values })
}

/// An empty buffer with room for `rows × columns` values: the product checked and the
/// memory reserved fallibly, so a huge count is an error, not an abort.
fn sample_buffer(what: &'static str, rows: usize, columns: usize) -> Result<Vec<f64>> {
    let too_large = |reason: String| UqError::TooLarge {
        what,
        rows,
        columns,
        reason,
    };
    let len = rows
        .checked_mul(columns)
        .ok_or_else(|| too_large("the element count overflows".into()))?;
    let mut values = Vec::new();
    values
        .try_reserve_exact(len)
        .map_err(|e| too_large(e.to_string()))?;
    Ok(values)
}

fn check_sobol(rows: usize, columns: usize) -> Result<()> {
    if rows > MAX_SOBOL_POINTS {
        return Err(UqError::SampleCount {
            what: "points of a Sobol design",
            value: rows,
            allowed: format!(
                "[1, {MAX_SOBOL_POINTS}] (the sequence's tables); use monte_carlo beyond"
            ),
        });
    }
    if columns > MAX_SOBOL_DIMENSIONS {
        return Err(UqError::SampleCount {
            what: "dimensions of a Sobol design",
            value: columns,
            allowed: format!("[1, {MAX_SOBOL_DIMENSIONS}]"),
        });
    }
    Ok(())
}

/// The Saltelli design of N base samples in d parameters (module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliDesign {
    base_samples: usize,
    dimension: usize,
    runs: SampleMatrix,
}

impl SaltelliDesign {
    /// The design for `dimension` parameters with `base_samples` rows in A and B.
    pub fn new(
        method: SamplingMethod,
        base_samples: usize,
        dimension: usize,
        seed: u64,
    ) -> Result<SaltelliDesign> {
        if base_samples < MIN_BASE_SAMPLES {
            return Err(UqError::SampleCount {
                what: "base samples N of the Saltelli design",
                value: base_samples,
                allowed: format!("N >= {MIN_BASE_SAMPLES} (see uq::sobol::MIN_BASE_SAMPLES)"),
            });
        }
        let (n, d) = (base_samples, dimension);
        let too_large = |reason: &str| UqError::TooLarge {
            what: "the Saltelli design",
            rows: n,
            columns: d,
            reason: reason.into(),
        };
        let run_rows = d
            .checked_add(2)
            .and_then(|blocks| blocks.checked_mul(n))
            .ok_or_else(|| too_large("N·(d + 2) rows overflow"))?;
        let mut values = sample_buffer("the Saltelli design's runs", run_rows, d)?;
        let ab = unit_samples(
            method,
            n,
            d.checked_mul(2).ok_or_else(|| too_large("2d overflows"))?,
            seed,
        )?;
        values.extend(ab.iter_rows().flat_map(|r| r[..d].to_vec()));
        values.extend(ab.iter_rows().flat_map(|r| r[d..].to_vec()));
        for i in 0..d {
            for r in ab.iter_rows() {
                values.extend_from_slice(&r[..d]);
                let k = values.len() - d + i;
                values[k] = r[d + i];
            }
        }
        Ok(SaltelliDesign {
            base_samples: n,
            dimension: d,
            runs: SampleMatrix { columns: d, values },
        })
    }

    /// N, the rows of A and of B.
    pub fn base_samples(&self) -> usize {
        self.base_samples
    }

    /// d, the number of parameters.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// The N(d + 2) unit-cube runs: A, B, A_B^(1), …, A_B^(d).
    pub fn runs(&self) -> &SampleMatrix {
        &self.runs
    }

    /// Number of model runs, N(d + 2).
    pub fn run_count(&self) -> usize {
        self.runs.rows()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sample_matrix_too_large_to_hold_is_an_error_not_an_abort() {
        let e = unit_samples(SamplingMethod::MonteCarlo, usize::MAX / 2, 3, 1).unwrap_err();
        let message = e.to_string();
        assert!(matches!(e, UqError::TooLarge { .. }), "{message}");
        assert!(message.contains("overflows"), "{message}");
        // 2⁶¹ × 8 bytes passes the count but not the allocator (capacity overflow).
        let e = unit_samples(SamplingMethod::MonteCarlo, 1 << 61, 1, 1).unwrap_err();
        assert!(matches!(e, UqError::TooLarge { .. }), "{e}");
        assert!(e.to_string().contains("reduce the sample count"), "{e}");
        let e = SaltelliDesign::new(SamplingMethod::MonteCarlo, 1 << 40, 1 << 30, 1).unwrap_err();
        assert!(matches!(e, UqError::TooLarge { .. }), "{e}");
    }

    #[test]
    fn the_saltelli_blocks_share_columns_as_the_estimators_assume() {
        let d = SaltelliDesign::new(SamplingMethod::MonteCarlo, 64, 3, 7).expect("design");
        let runs = d.runs();
        assert_eq!(runs.rows(), 64 * 5);
        for j in 0..64 {
            let (a, b) = (runs.row(j), runs.row(64 + j));
            for i in 0..3 {
                let abi = runs.row((2 + i) * 64 + j);
                for k in 0..3 {
                    assert_eq!(abi[k], if k == i { b[k] } else { a[k] });
                }
            }
        }
    }

    #[test]
    fn sobol_points_are_stratified_and_in_the_open_cube() {
        // 2^10 points: every one of the 1024 intervals [k/1024, (k+1)/1024) of each
        // coordinate holds exactly one point (a (0, m, s)-net's one-dimensional projection).
        let s = unit_samples(SamplingMethod::Sobol, 1024, 5, 3).expect("design");
        for j in 0..5 {
            let mut seen = vec![false; 1024];
            for u in s.column(j) {
                assert!(u > 0.0 && u < 1.0);
                let k = (u * 1024.0) as usize;
                assert!(!seen[k], "interval {k} of column {j} holds two points");
                seen[k] = true;
            }
        }
        let e = unit_samples(SamplingMethod::Sobol, MAX_SOBOL_POINTS + 1, 2, 0)
            .expect_err("too many points");
        assert!(e.to_string().contains("65536"), "{e}");
    }
}
