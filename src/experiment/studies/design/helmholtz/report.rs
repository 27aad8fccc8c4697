//! The `helmholtz_orifice` report: the radii of every geometry against Eqs. 20/32 and
//! 27, what the ratio is, and its sensitivity to c; and the warning when Clarabel
//! strays from the equations.

use super::HelmholtzOrificeResult;
use crate::experiment::spec::{DesignSpec, ExperimentFile};
use crate::experiment::studies::common::sig;
use crate::experiment::studies::common::table::Table;
use crate::experiment::studies::design::SOLVER_RESOLUTION;
use std::fmt::Write;

/// The Markdown section.
pub fn report(_: &ExperimentFile, _: &DesignSpec, r: &HelmholtzOrificeResult) -> String {
    let c = r.correction_factor;
    let (model_ratio, paper_ratio) = (r.model_ratio, r.paper_ratio);
    let (worst_eq20, worst_eq27) = r.worst_differences();
    let mean_ratio = r.mean_ratio();
    let mut report_md = format!(
        "For each fixed geometry only R_o is free. Clarabel maximises U subject to U <= Eq. 26 and U <= Eq. 24 \
         (so without further limits it lands on their crossing, Eq. 27) and, for the Helmholtz-limited orifice, \
         zeta >= {} (Eq. 19; zeta = 1 is Eq. 20, zeta >= zeta_min is Eq. 32 with c = zeta_min^(-1/3)). \
         The pressure jump does not move either radius (it scales both estimates alike), so the back pressure \
         is left out here.\n\n",
        sig(r.zeta, 3)
    );
    let mut table = Table::new([
        "geometry",
        "Helmholtz-limited R_o, GP (µm)",
        "Eq. 20/32 (µm)",
        "velocity-optimal R_o, GP (µm)",
        "Eq. 27 (µm)",
        "c x Eq. 27 (µm)",
        "GP ratio",
        "c x GP ratio",
    ]);
    for row in &r.rows {
        let ratio = row.optimal / row.helmholtz;
        table.row([
            match row.g_um {
                Some(g) => format!("g = {} µm", sig(g, 4)),
                None => "Crook et al.".to_string(),
            },
            sig(row.helmholtz * 1e6, 5),
            sig(row.eq20 * 1e6, 5),
            sig(row.optimal * 1e6, 5),
            sig(row.eq27 * 1e6, 5),
            sig(c * row.eq27 * 1e6, 5),
            sig(ratio, 5),
            sig(c * ratio, 4),
        ]);
    }
    report_md.push_str(&table.to_string());
    let _ = write!(
        report_md,
        "\nThe GP reproduces Eq. 20/32 to {:.0e} and Eq. 27 to {:.0e} (relative, worst geometry; Clarabel's tolerance): the Helmholtz-limited \
         orifice is the constraint zeta >= zeta_min made active, and the velocity-optimal one is the crossing of \
         Eqs. 24 and 26. Their ratio is (64/12)^(1/6) = {} at every scale (the model's; both radii grow as \
         (lV)^(1/6)). The paper's Eq. 33 puts its numerical correction c = {} (Fig. 7: the simulated optimum is c \
         times Eq. 27) on the velocity optimum: c x {} = {}, the paper's \"1.5 > 1\". A Helmholtz-limited \
         orifice is therefore 1/{} = {} of the velocity-optimal one. The value of c is the paper's, from the file; \
         the `fig7` study measures its own c from simulations (`fig7.correction_factor`), and with that c the \
         ratio is that c times {}.\n",
        worst_eq20.max(1e-12),
        worst_eq27.max(1e-12),
        sig(model_ratio, 5),
        sig(c, 3),
        sig(model_ratio, 4),
        sig(paper_ratio, 4),
        sig(paper_ratio, 4),
        sig(1.0 / paper_ratio, 3),
        sig(model_ratio, 4)
    );

    if !r.sensitivity_correction_factors.is_empty() {
        report_md.push_str(
            "\nSensitivity of the Eq. 33 ratio to c (the GP ratio itself does not depend on it):\n\n",
        );
        let mut table = Table::new(["c", "c x ratio", "Helmholtz / velocity-optimal"]);
        for &ci in std::iter::once(&c).chain(&r.sensitivity_correction_factors) {
            table.row([
                sig(ci, 3),
                sig(ci * mean_ratio, 4),
                sig(1.0 / (ci * mean_ratio), 3),
            ]);
        }
        report_md.push_str(&table.to_string());
    }
    confirmed(&mut report_md, r);
    report_md
}

/// The velocity-optimal orifices the coupled model confirms (the sequential GP), as
/// c = R_o / Eq. 27: Fig. 7's curve by another route.
fn confirmed(md: &mut String, r: &HelmholtzOrificeResult) {
    if r.rows.iter().all(|row| row.confirmed.is_none()) {
        return;
    }
    md.push_str(
        "\n**The velocity optimum the coupled model confirms** (sequential GP from Clarabel's velocity-optimal \
         orifice: simulate, fit U_sim/U_26 and U_sim/U_24 as local monomials in R_o, re-solve within a trust \
         region, until R_o and U_sim change by < 0.5 %). Its c = R_o / Eq. 27 is the fig7 study's numerical \
         optimum found by another route (compare with fig7.correction_factor_g*):\n\n\
         | geometry | Eq. 27 (µm) | confirmed R_o (µm) | c = R_o / Eq. 27 | simulated peak U (m/s) | iterations | simulations |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for row in &r.rows {
        let Some(c) = &row.confirmed else { continue };
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {} |",
            row.g_um
                .map_or("Crook et al.".into(), |g| format!("g = {} µm", sig(g, 4))),
            sig(row.eq27 * 1e6, 4),
            sig(c.radius * 1e6, 4),
            sig(c.radius / row.eq27, 4),
            sig(c.velocity, 4),
            c.iterations,
            c.simulations
        );
    }
}

/// The warning when Clarabel's radii differ from the equations by more than its
/// resolution.
pub fn warnings(_: &ExperimentFile, _: &DesignSpec, r: &HelmholtzOrificeResult) -> Vec<String> {
    let (worst_eq20, worst_eq27) = r.worst_differences();
    if worst_eq20 > SOLVER_RESOLUTION || worst_eq27 > SOLVER_RESOLUTION {
        vec![format!(
            "Clarabel's radii differ from Eq. 20/27 by {worst_eq20:.1e} / {worst_eq27:.1e} (relative)"
        )]
    } else {
        vec![]
    }
}
