//! The `[grid]` table: plate and orifice nodes and the time step (or the steps per
//! period a study derives it from), with the limits that keep a study within minutes.

use crate::experiment::check::Checker;
use serde::{Deserialize, Serialize};

/// Largest plate grid a file may ask for: the paper uses 20-80 nodes, and the studies'
/// linearised frequency responses are dense complex solves, O(N³) (0.28 s at 400
/// nodes, ~4 s at 1000: `experiment::estimate::LINEAR_RESPONSE_NODE3_S`).
pub const MAX_DIAPHRAGM_NODES: usize = 1000;

/// Largest orifice grid: every coupled step solves it a few times in O(N); 10 000
/// nodes is 500 times the paper's ~20 and keeps a study within minutes.
pub const MAX_ORIFICE_NODES: usize = 10_000;

/// Grid and time step.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridSpec {
    /// Plate nodes N_d.
    #[serde(default = "default_nodes")]
    pub diaphragm_nodes: usize,
    /// Orifice nodes N_o.
    #[serde(default = "default_nodes")]
    pub orifice_nodes: usize,
    /// Time step in µs (None: the study's default, from its time scales).
    pub dt_us: Option<f64>,
    /// Time steps per shortest period of interest when `dt_us` is not given.
    #[serde(default = "default_steps_per_period")]
    pub steps_per_period: usize,
}

fn default_nodes() -> usize {
    20
}

fn default_steps_per_period() -> usize {
    200
}

impl Default for GridSpec {
    fn default() -> Self {
        GridSpec {
            diaphragm_nodes: default_nodes(),
            orifice_nodes: default_nodes(),
            dt_us: None,
            steps_per_period: default_steps_per_period(),
        }
    }
}

impl GridSpec {
    /// Node counts and the time step within their limits.
    pub fn check(&self, c: &mut Checker<'_>) {
        let g = self;
        c.count(
            "grid.diaphragm_nodes",
            g.diaphragm_nodes,
            4,
            MAX_DIAPHRAGM_NODES,
        );
        c.count("grid.orifice_nodes", g.orifice_nodes, 4, MAX_ORIFICE_NODES);
        c.positive("grid.dt_us", g.dt_us);
        c.count("grid.steps_per_period", g.steps_per_period, 10, 1_000_000);
    }
}
