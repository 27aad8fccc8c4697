//! The constraints of the design problem, in GP and physical form, built in groups:
//! the velocity estimates, the orifice and cavity requirements, the response time,
//! the diaphragm's limits and the fabrication bounds. Their order is the program's
//! (and the duals'): the groups append in the order listed.

use super::{
    ConstraintKind, DesignConstraint, DesignProblem, H, L, PhysicalRatio, PuffTimeModel, RD, RO, S,
    TD, U, VARIABLE_NAMES,
};
use crate::design::gp::Posynomial;
use ConstraintKind::*;
use std::f64::consts::PI;

fn um(x: f64) -> String {
    crate::format::sig(x * 1e6, 4)
}

fn num(x: f64) -> String {
    crate::format::sig(x, 4)
}

/// The constraint list as it is built.
#[derive(Default)]
struct List(Vec<DesignConstraint>);

impl List {
    /// Appends a requirement whose GP form is the monomial `gp` ≤ 1, exactly.
    fn requirement(
        &mut self,
        name: &str,
        label: String,
        gp: crate::design::gp::Monomial,
        physical: PhysicalRatio,
    ) {
        self.push(name, label, Requirement, gp.into(), true, physical);
    }

    /// Appends an inequality g ≤ 1.
    fn push(
        &mut self,
        name: &str,
        label: String,
        kind: ConstraintKind,
        gp: Posynomial,
        gp_exact: bool,
        physical: PhysicalRatio,
    ) {
        self.0.push(DesignConstraint {
            name: name.into(),
            label,
            kind,
            gp,
            equality: false,
            gp_exact,
            physical,
        });
    }
}

impl DesignProblem {
    /// Every constraint of the requirements, in program order.
    pub(super) fn build_constraints(&self) -> Vec<DesignConstraint> {
        let mut c = List::default();
        self.velocity_estimates(&mut c);
        self.orifice_and_cavity(&mut c);
        if let Some(t) = self.requirements.max_response_time {
            match self.requirements.puff_time {
                PuffTimeModel::QuasiSteady => self.quasi_steady_response_time(&mut c, t),
                PuffTimeModel::SlowRoot => self.slow_root_response_time(&mut c, t),
            }
        }
        self.diaphragm_limits(&mut c);
        self.sizes(&mut c);
        self.apply_corrections(&mut c.0);
        c.0
    }

    /// U ≤ Eq. 26 with Eq. 29 (and the back pressure), and ≤ Eq. 24 with the cap.
    fn velocity_estimates(&self, c: &mut List) {
        let r = &self.requirements;
        let air = r.template.air;
        let (nu, kt, pa, rho) = (
            air.kinematic_viscosity,
            air.kt(),
            air.ambient_pressure,
            air.ambient_density,
        );
        let e = r.drive_field;
        let (cw, cp) = (self.laws.mean_deflection, self.laws.pressure_compliance);
        let mut visc = vec![self.mono(
            8.0 * rho * nu / (pa * cw * e),
            &[
                (U, 1.0),
                (L, 1.0),
                (H, 1.0),
                (RO, -2.0),
                (RD, -2.0),
                (TD, 1.0),
            ],
        )];
        if r.back_pressure {
            visc.push(self.mono(
                8.0 * rho * nu * cp / (cw * e),
                &[(U, 1.0), (L, 1.0), (RO, -2.0), (RD, 2.0), (TD, -2.0)],
            ));
        }
        c.push(
            "viscous_velocity",
            "U <= viscous estimate (Eq. 26 with Eq. 29)".into(),
            Model,
            Posynomial::sum(visc),
            true,
            Box::new(|p, x| x[U] / p.viscous_velocity),
        );
        if r.inviscid_cap {
            let mut inv = vec![self.mono(
                rho * kt.sqrt() / (pa * cw * e),
                &[
                    (U, 1.0),
                    (RO, 1.0),
                    (L, 0.5),
                    (H, 0.5),
                    (RD, -3.0),
                    (TD, 1.0),
                ],
            )];
            if r.back_pressure {
                inv.push(self.mono(
                    rho * kt.sqrt() * cp / (cw * e),
                    &[
                        (U, 1.0),
                        (RO, 1.0),
                        (L, 0.5),
                        (H, -0.5),
                        (RD, 1.0),
                        (TD, -2.0),
                    ],
                ));
            }
            c.push(
                "inviscid_velocity",
                "U <= inviscid estimate (Eq. 24 with Eq. 29)".into(),
                Model,
                Posynomial::sum(inv),
                true,
                Box::new(|p, x| x[U] / p.inviscid_velocity),
            );
        }
    }

    /// The damping ratio, the orifice and diaphragm diameters, the Knudsen number, the
    /// area ratio and fully developed flow.
    fn orifice_and_cavity(&self, c: &mut List) {
        let r = &self.requirements;
        let air = r.template.air;
        let (nu, kt) = (air.kinematic_viscosity, air.kt());
        if let Some(z) = r.min_damping_ratio {
            c.requirement(
                "damping_ratio",
                format!("orifice damping ratio zeta (Eq. 19) >= {}", num(z)),
                self.mono(
                    z * kt.sqrt() / (2.0 * 3f64.sqrt() * nu),
                    &[(RO, 3.0), (L, -0.5), (RD, -1.0), (H, -0.5)],
                ),
                Box::new(move |p, _| z / p.damping_ratio),
            );
        }
        if let Some(d) = r.max_orifice_diameter {
            c.requirement(
                "orifice_diameter",
                format!("orifice diameter 2R_o <= {} µm", um(d)),
                self.mono(2.0 / d, &[(RO, 1.0)]),
                Box::new(move |p, _| 2.0 * p.design.orifice_radius / d),
            );
        }
        if let Some(d) = r.max_diaphragm_diameter {
            c.requirement(
                "diaphragm_diameter",
                format!("diaphragm diameter 2R_d <= array pitch {} µm", um(d)),
                self.mono(2.0 / d, &[(RD, 1.0)]),
                Box::new(move |p, _| 2.0 * p.design.diaphragm_radius / d),
            );
        }
        if let Some(k) = r.max_knudsen {
            c.requirement(
                "knudsen",
                format!("Knudsen number lambda/(2R_o) <= {}", num(k)),
                self.mono(air.mean_free_path / (2.0 * k), &[(RO, -1.0)]),
                Box::new(move |p, _| p.knudsen / k),
            );
        }
        if let Some(eps) = r.max_area_ratio {
            c.requirement(
                "area_ratio",
                format!("orifice/cap area (R_o/R_d)^2 <= {}", num(eps)),
                self.mono(1.0 / eps, &[(RO, 2.0), (RD, -2.0)]),
                Box::new(move |p, _| p.area_ratio / eps),
            );
        }
        if let Some(k) = r.min_length_to_radius {
            c.requirement(
                "length_to_radius",
                format!("fully developed flow: l >= {} R_o", num(k)),
                self.mono(k, &[(RO, 1.0), (L, -1.0)]),
                Box::new(move |p, _| k / p.length_to_radius),
            );
        }
    }

    /// τ_d = k_d/ω₁ over the bound `t`, a monomial.
    fn diaphragm_time(&self, t: f64) -> crate::design::gp::Monomial {
        let kd = self.requirements.diaphragm_response_radians;
        self.mono(
            kd / (2.0 * PI * self.laws.frequency * t),
            &[(RD, 2.0), (TD, -1.0)],
        )
    }

    /// Puff time (quasi-steady τ_qs, and the envelope 1/λ) + diaphragm time ≤ `t`.
    fn quasi_steady_response_time(&self, c: &mut List, t: f64) {
        let air = self.requirements.template.air;
        let (nu, kt) = (air.kinematic_viscosity, air.kt());
        let tau_d = self.diaphragm_time(t);
        c.push(
            "response_time",
            format!(
                "puff time (quasi-steady, 8 nu l V/(pi R_o^4 kT)) + diaphragm time <= {} µs",
                num(t * 1e6)
            ),
            Requirement,
            Posynomial::sum(vec![
                self.mono(
                    8.0 * nu / (kt * t),
                    &[(L, 1.0), (RD, 2.0), (H, 1.0), (RO, -4.0)],
                ),
                tau_d.clone(),
            ]),
            true,
            Box::new(move |p, _| (p.puff_time_quasi_steady + p.diaphragm_response_time) / t),
        );
        c.push(
            "response_time_envelope",
            format!(
                "oscillation envelope 1/lambda + diaphragm time <= {} µs",
                num(t * 1e6)
            ),
            Requirement,
            Posynomial::sum(vec![self.mono(1.0 / (3.0 * nu * t), &[(RO, 2.0)]), tau_d]),
            true,
            Box::new(move |p, _| (p.envelope_time + p.diaphragm_response_time) / t),
        );
    }

    /// Puff time (exact slow root, bounded by s) + diaphragm time ≤ `t`, and the
    /// definition of s by condensation.
    fn slow_root_response_time(&self, c: &mut List, t: f64) {
        let air = self.requirements.template.air;
        let (nu, kt) = (air.kinematic_viscosity, air.kt());
        let tau_d = self.diaphragm_time(t);
        c.push(
            "response_time",
            format!(
                "puff time (slow root of Eq. 17) + diaphragm time <= {} µs",
                num(t * 1e6)
            ),
            Requirement,
            Posynomial::sum(vec![self.mono(1.0 / t, &[(S, 1.0)]), tau_d]),
            false,
            Box::new(move |p, _| p.response_time / t),
        );
        c.push(
            "puff_time_lower",
            "slow root: s omega_n^2 >= lambda".into(),
            Model,
            self.mono(
                4.0 * nu / kt,
                &[(S, -1.0), (L, 1.0), (RD, 2.0), (H, 1.0), (RO, -4.0)],
            )
            .into(),
            true,
            Box::new(|p, x| 0.5 * p.puff_time_quasi_steady / x[S]),
        );
        c.push(
            "puff_time_envelope",
            "puff time bound s >= 1/lambda".into(),
            Model,
            self.mono(1.0 / (3.0 * nu), &[(RO, 2.0), (S, -1.0)]).into(),
            true,
            Box::new(|p, x| p.envelope_time / x[S]),
        );
        // Condensed at a neutral point; replaced at every refinement step.
        let x0 = vec![1.0; self.n()];
        c.push(
            "puff_time_slow_root",
            "slow root: 2 s lambda <= 1 + s^2 omega_n^2 (condensed)".into(),
            Model,
            self.condensed_slow_root(&x0),
            false,
            Box::new(|p, x| p.puff_time / x[S]),
        );
    }

    /// Mode-1 frequency, linear plate, linear compression, drive voltage.
    fn diaphragm_limits(&self, c: &mut List) {
        let r = &self.requirements;
        let e = r.drive_field;
        let (cw, cw0, cf) = (
            self.laws.mean_deflection,
            self.laws.centre_deflection,
            self.laws.frequency,
        );
        if let Some(f) = r.min_mode1_frequency {
            c.requirement(
                "mode1_frequency",
                format!("diaphragm mode-1 frequency >= {} kHz", num(f * 1e-3)),
                self.mono(f / cf, &[(RD, 2.0), (TD, -1.0)]),
                Box::new(move |p, _| f / p.mode1_frequency_hz),
            );
        }
        if let Some(a) = r.max_deflection_to_thickness {
            c.requirement(
                "linearity",
                format!("linear plate: centre deflection <= {} t_d", num(a)),
                self.mono(cw0 * e / a, &[(RD, 2.0), (TD, -2.0)]),
                Box::new(move |p, _| p.free_centre_deflection / (a * p.design.diaphragm_thickness)),
            );
        }
        if let Some(b) = r.max_compression {
            c.requirement(
                "compression",
                format!(
                    "linear compression (Eq. 29): mean deflection <= {} H",
                    num(b)
                ),
                self.mono(cw * e / b, &[(RD, 2.0), (TD, -1.0), (H, -1.0)]),
                Box::new(move |p, _| p.free_mean_deflection / (b * p.design.cavity_height)),
            );
        }
        if let Some(v) = r.max_drive_voltage {
            let tr = self.laws.piezo_thickness_ratio;
            c.requirement(
                "drive_voltage",
                format!("drive voltage E t_p <= {} V", num(v)),
                self.mono(e * tr / v, &[(TD, 1.0)]),
                Box::new(move |p, _| p.drive_voltage / v),
            );
        }
    }

    /// Fabrication bounds, then the fixed sizes (equalities) after every bound.
    fn sizes(&self, c: &mut List) {
        let r = &self.requirements;
        let mut fixed = vec![];
        for (i, name) in VARIABLE_NAMES.iter().enumerate() {
            if let Some(v) = r.fixed[i] {
                fixed.push(DesignConstraint {
                    name: format!("{name}_fixed"),
                    label: format!("{name} = {} µm (fixed)", um(v)),
                    kind: Bound,
                    gp: self.mono(1.0 / v, &[(i, 1.0)]).into(),
                    equality: true,
                    gp_exact: true,
                    physical: Box::new(move |p, _| p.design.to_array()[i] / v),
                });
                continue;
            }
            if let Some(lo) = r.bounds.lower[i] {
                c.push(
                    &format!("{name}_min"),
                    format!("fabrication: {name} >= {} µm", um(lo)),
                    Bound,
                    self.mono(lo, &[(i, -1.0)]).into(),
                    true,
                    Box::new(move |p, _| lo / p.design.to_array()[i]),
                );
            }
            if let Some(hi) = r.bounds.upper[i] {
                c.push(
                    &format!("{name}_max"),
                    format!("fabrication: {name} <= {} µm", um(hi)),
                    Bound,
                    self.mono(1.0 / hi, &[(i, 1.0)]).into(),
                    true,
                    Box::new(move |p, _| p.design.to_array()[i] / hi),
                );
            }
        }
        c.0.extend(fixed);
    }

    /// 1 + s²ω_n² as a posynomial (slow-root model).
    fn slow_root_denominator(&self) -> Posynomial {
        let kt = self.requirements.template.air.kt();
        Posynomial::sum(vec![
            self.mono(1.0, &[]),
            self.mono(
                0.75 * kt,
                &[(S, 2.0), (RO, 2.0), (L, -1.0), (RD, -2.0), (H, -1.0)],
            ),
        ])
    }

    /// 2sλ/m̂ with m̂ the condensation of 1 + s²ω_n² at `x`.
    pub(super) fn condensed_slow_root(&self, x: &[f64]) -> Posynomial {
        let nu = self.requirements.template.air.kinematic_viscosity;
        let numerator = self.mono(6.0 * nu, &[(S, 1.0), (RO, -2.0)]);
        numerator
            .over(&self.slow_root_denominator().condense(x))
            .into()
    }
}
