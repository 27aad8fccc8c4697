//! The Figs. 3–4 headline numbers: the headline crossing, every crossing of every
//! model, and the drive frequency.

use super::CrossingResult;
use crate::experiment::spec::{CrossingSpec, ExperimentFile, IncompressibleModel};
use crate::output::results::Quantity;

/// The quantities.
pub fn quantities(file: &ExperimentFile, spec: &CrossingSpec, r: &CrossingResult) -> Vec<Quantity> {
    let id = &file.id;
    let mut quantities = vec![Quantity::new(
        super::headline_id(file, spec),
        r.headline,
        "mm",
    )];
    for (m, cs) in &r.crossings {
        let tag = match m {
            IncompressibleModel::Vacuum => "vacuum",
            IncompressibleModel::Coupled => "coupled",
            IncompressibleModel::StiffCavity => "stiff_cavity",
        };
        for (k, c) in cs.iter().enumerate() {
            let suffix = if k == 0 {
                String::new()
            } else {
                format!("_{}", k + 1)
            };
            quantities.push(Quantity::new(
                format!("{id}.crossing_{tag}{suffix}_mm"),
                *c,
                "mm",
            ));
        }
    }
    quantities.push(Quantity::new(
        format!("{id}.drive_frequency_hz"),
        r.frequency,
        "Hz",
    ));
    quantities
}
