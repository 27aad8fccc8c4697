//! A yield — successes among trials — and its binomial confidence interval.
//!
//! * Wilson score interval (Wilson 1927, JASA 22, 209–212), closed form:
//!   (p̂ + z²/2n ± z√(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n), z = Φ⁻¹(1 − α/2). Its coverage is
//!   close to the nominal level on average even near 0 and 1, where the Wald interval
//!   p̂ ± z√(p̂(1 − p̂)/n) collapses (Brown, Cai & DasGupta 2001, Stat. Sci. 16, 101–133).
//! * Clopper–Pearson (1934, Biometrika 26, 404–413), exact: the p at which the binomial
//!   tails of x equal α/2, i.e. the beta quantiles B⁻¹(α/2; x, n − x + 1) and
//!   B⁻¹(1 − α/2; x + 1, n − x), by statrs' inverse regularised incomplete beta (AS 64/109).
//!   Its coverage is never below the level: conservative.
//!
//! A tolerance study reports the Wilson interval (the one whose coverage is nominal, and
//! closed form); the Clopper–Pearson interval is there for a guaranteed ("at least") bound.

use super::{Result, UqError, require_level};
use statrs::distribution::{ContinuousCDF, Normal};
use statrs::function::beta::inv_beta_reg;

/// Successes among trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Proportion {
    /// Trials that passed.
    pub successes: u64,
    /// All trials.
    pub trials: u64,
}

/// A confidence interval of a proportion.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    /// Lower end.
    pub lower: f64,
    /// Upper end.
    pub upper: f64,
    /// Confidence level.
    pub level: f64,
}

impl Interval {
    /// Whether `p` lies in the interval.
    pub fn covers(&self, p: f64) -> bool {
        self.lower <= p && p <= self.upper
    }
}

impl Proportion {
    /// `successes` of `trials` (at least one trial, successes ≤ trials).
    pub fn new(successes: u64, trials: u64) -> Result<Proportion> {
        if trials == 0 || successes > trials {
            return Err(UqError::SampleCount {
                what: "trials of a yield",
                value: trials as usize,
                allowed: format!(">= 1 and >= the successes ({successes})"),
            });
        }
        Ok(Proportion { successes, trials })
    }

    /// The observed fraction p̂ = x/n.
    pub fn fraction(&self) -> f64 {
        self.successes as f64 / self.trials as f64
    }

    /// The Wilson score interval at `level` (module docs).
    pub fn wilson(&self, level: f64) -> Result<Interval> {
        let level = require_level(level)?;
        let z = Normal::standard().inverse_cdf(0.5 + 0.5 * level);
        let n = self.trials as f64;
        let p = self.fraction();
        let z2n = z * z / n;
        let centre = (p + 0.5 * z2n) / (1.0 + z2n);
        let half = z / (1.0 + z2n) * (p * (1.0 - p) / n + 0.25 * z2n / n).sqrt();
        Ok(Interval {
            lower: (centre - half).max(0.0),
            upper: (centre + half).min(1.0),
            level,
        })
    }

    /// The Clopper–Pearson interval at `level` (module docs).
    pub fn clopper_pearson(&self, level: f64) -> Result<Interval> {
        let level = require_level(level)?;
        let alpha = 1.0 - level;
        let (x, n) = (self.successes as f64, self.trials as f64);
        let lower = if self.successes == 0 {
            0.0
        } else {
            inv_beta_reg(x, n - x + 1.0, alpha / 2.0)
        };
        let upper = if self.successes == self.trials {
            1.0
        } else {
            inv_beta_reg(x + 1.0, n - x, 1.0 - alpha / 2.0)
        };
        Ok(Interval {
            lower,
            upper,
            level,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// P(X ≥ x) and P(X ≤ x) for X ~ Binomial(n, p), by direct summation of the pmf.
    fn binomial_tails(x: u64, n: u64, p: f64) -> (f64, f64) {
        let ln_choose =
            |k: u64| -> f64 { (1..=k).map(|i| ((n - k + i) as f64 / i as f64).ln()).sum() };
        let pmf =
            |k: u64| (ln_choose(k) + k as f64 * p.ln() + (n - k) as f64 * (1.0 - p).ln()).exp();
        ((x..=n).map(pmf).sum(), (0..=x).map(pmf).sum())
    }

    #[test]
    fn clopper_pearson_bounds_make_the_binomial_tails_equal_alpha_over_two() {
        for (x, n) in [(1, 10), (5, 10), (9, 10), (37, 50), (980, 1000), (3, 400)] {
            let ci = Proportion::new(x, n)
                .unwrap()
                .clopper_pearson(0.95)
                .unwrap();
            let (upper_tail, _) = binomial_tails(x, n, ci.lower);
            let (_, lower_tail) = binomial_tails(x, n, ci.upper);
            assert!(
                (upper_tail - 0.025).abs() < 1e-9,
                "{x}/{n}: P(X>={x}; {}) = {upper_tail}",
                ci.lower
            );
            assert!(
                (lower_tail - 0.025).abs() < 1e-9,
                "{x}/{n}: P(X<={x}; {}) = {lower_tail}",
                ci.upper
            );
        }
    }

    #[test]
    fn intervals_match_closed_forms_and_published_values() {
        // x = 0 and x = n: the Clopper–Pearson bounds are 1 − (α/2)^(1/n) and (α/2)^(1/n).
        let n = 20;
        let none = Proportion::new(0, n)
            .unwrap()
            .clopper_pearson(0.95)
            .unwrap();
        assert!((none.upper - (1.0 - 0.025_f64.powf(1.0 / 20.0))).abs() < 1e-12);
        let all = Proportion::new(n, n)
            .unwrap()
            .clopper_pearson(0.95)
            .unwrap();
        assert!((all.lower - 0.025_f64.powf(1.0 / 20.0)).abs() < 1e-12);
        // 5 of 10 at 95 %: Clopper–Pearson [0.187086, 0.812914], Wilson [0.236593, 0.763407]
        // (Brown, Cai & DasGupta 2001; any statistics package).
        let half = Proportion::new(5, 10).unwrap();
        let cp = half.clopper_pearson(0.95).unwrap();
        let w = half.wilson(0.95).unwrap();
        assert!(
            (cp.lower - 0.187_086).abs() < 1e-6 && (cp.upper - 0.812_914).abs() < 1e-6,
            "{cp:?}"
        );
        assert!(
            (w.lower - 0.236_593).abs() < 1e-6 && (w.upper - 0.763_407).abs() < 1e-6,
            "{w:?}"
        );
        // Wilson at x = n keeps a lower bound below 1: n/(n + z²).
        let w = Proportion::new(n, n).unwrap().wilson(0.95).unwrap();
        let z2 = 1.959_963_984_540_054_f64.powi(2);
        assert!((w.lower - 20.0 / (20.0 + z2)).abs() < 1e-12 && w.upper == 1.0);
        assert!(Proportion::new(3, 2).is_err() && half.wilson(1.0).is_err());
    }
}
