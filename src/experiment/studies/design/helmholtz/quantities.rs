//! The `helmholtz_orifice` headline numbers: both radii of every geometry and the
//! ratio (the model's and Eq. 33's).

use super::HelmholtzOrificeResult;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::design::in_study;
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(
    file: &ExperimentFile,
    _: &DesignSpec,
    r: &HelmholtzOrificeResult,
) -> Vec<Quantity> {
    in_study(file, |prefix| prefixed(prefix, r))
}

/// The quantities, ids under `prefix`.
fn prefixed(prefix: &str, r: &HelmholtzOrificeResult) -> Vec<Quantity> {
    let mut quantities = vec![];
    for row in &r.rows {
        let tag = match row.g_um {
            Some(g) => format!("g{}um", sig(g, 4).replace('.', "p")),
            None => "crook".into(),
        };
        quantities.push(Quantity::new(
            format!("{prefix}.helmholtz_radius_{tag}_um"),
            row.helmholtz * 1e6,
            "µm",
        ));
        quantities.push(Quantity::new(
            format!("{prefix}.velocity_optimal_radius_{tag}_um"),
            row.optimal * 1e6,
            "µm",
        ));
        if let Some(c) = &row.confirmed {
            quantities.push(Quantity::new(
                format!("{prefix}.confirmed_optimal_radius_{tag}_um"),
                c.radius * 1e6,
                "µm",
            ));
            quantities.push(Quantity::new(
                format!("{prefix}.confirmed_correction_factor_{tag}"),
                c.radius / row.eq27,
                "-",
            ));
            quantities.push(Quantity::new(
                format!("{prefix}.confirmed_iterations_{tag}"),
                c.iterations as f64,
                "-",
            ));
        }
    }
    let mean_ratio = r.mean_ratio();
    quantities.push(Quantity::new(
        format!("{prefix}.optimum_to_helmholtz_ratio"),
        mean_ratio,
        "-",
    ));
    quantities.push(Quantity::new(
        format!("{prefix}.velocity_optimum_to_helmholtz_ratio"),
        r.correction_factor * mean_ratio,
        "-",
    ));
    quantities
}
