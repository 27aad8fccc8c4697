//! The representative run of a study as rerun entities: its signals over `time` and
//! the diaphragm and orifice profiles as bar charts that evolve with it.

use super::{RecordCounts, RecordError, Recorder, TIME_TIMELINE, rgb, serialization};
use crate::figure::palette_color;
use crate::record::trace::Trace;
use rerun::{BarChart, Scalars, SeriesLines, TextDocument, TimeColumn};

impl Recorder {
    pub(super) fn record_trace(
        &self,
        study: &str,
        trace: &Trace,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let base = format!("{study}/simulation");
        let mut notes = trace.plan.description.clone();
        notes.push_str(
            "\n\nThe profiles are bar charts over the radius r: scrub the `time` timeline to watch \
             them evolve. w(r) is the diaphragm deflection (positive into the cavity); u₁(r) is \
             the orifice inlet velocity profile (positive out of the cavity).",
        );
        self.rec
            .log_static(format!("{base}/notes"), &TextDocument::from_markdown(notes))?;
        self.record_signals(&base, trace, counts)?;
        self.record_profiles(&base, trace, counts)?;
        self.rec.reset_time();
        Ok(())
    }

    /// Ū, P_c − P_a (coupled runs), w(0), w̄ and V against `time`.
    fn record_signals(
        &self,
        base: &str,
        trace: &Trace,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let coupled = !trace.orifice_radii.is_empty();
        type Pick = fn(&crate::model::actuator::Sample, f64) -> f64;
        let mut signals: Vec<(&str, &str, Pick, usize)> = vec![
            (
                "centre_deflection",
                "w(0) centre deflection (µm)",
                |s, _| s.centre_deflection * 1e6,
                2,
            ),
            (
                "mean_deflection",
                "w̄ mean deflection = ΔV/(πR_d²) (µm)",
                |s, _| s.mean_deflection * 1e6,
                4,
            ),
            ("drive_voltage", "V drive voltage (V)", |s, _| s.voltage, 5),
        ];
        if coupled {
            signals.insert(
                0,
                (
                    "jet_velocity",
                    "Ū jet velocity, outlet cross-section mean (m/s)",
                    |s, _| s.jet_velocity,
                    0,
                ),
            );
            signals.insert(
                1,
                (
                    "cavity_pressure",
                    "P_c − P_a cavity gauge pressure (Pa)",
                    |s, pa| s.cavity_pressure - pa,
                    1,
                ),
            );
        }
        let times: Vec<f64> = trace.samples.iter().map(|s| s.time).collect();
        for (name, label, pick, color) in signals {
            let path = format!("{base}/{name}");
            self.rec.log_static(
                path.as_str(),
                &SeriesLines::new()
                    .with_names([label])
                    .with_colors([rgb(palette_color(color))])
                    .with_widths([2.0f32]),
            )?;
            let values = Scalars::new(
                trace
                    .samples
                    .iter()
                    .map(|s| pick(s, trace.ambient_pressure)),
            );
            self.rec.send_columns(
                path.as_str(),
                [TimeColumn::new_duration_secs(
                    TIME_TIMELINE,
                    times.iter().copied(),
                )],
                values.columns_of_unit_batches().map_err(serialization)?,
            )?;
            counts.series += 1;
            counts.scalars += times.len();
        }
        Ok(())
    }

    /// The diaphragm's w(r) and the orifice's u₁(r) at every frame, as bar charts.
    fn record_profiles(
        &self,
        base: &str,
        trace: &Trace,
        counts: &mut RecordCounts,
    ) -> Result<(), RecordError> {
        let coupled = !trace.orifice_radii.is_empty();
        let r_mm: Vec<f64> = trace.diaphragm_radii.iter().map(|r| r * 1e3).collect();
        let r_um: Vec<f64> = trace.orifice_radii.iter().map(|r| r * 1e6).collect();
        let width = |r: &[f64]| -> Vec<f32> {
            let dr = if r.len() > 1 {
                (r[r.len() - 1] - r[0]) / (r.len() - 1) as f64
            } else {
                1.0
            };
            vec![(0.9 * dr) as f32; r.len()]
        };
        let (w_widths, u_widths) = (width(&r_mm), width(&r_um));
        for frame in &trace.frames {
            self.rec.set_duration_secs(TIME_TIMELINE, frame.time);
            let w_um: Vec<f64> = frame.deflection.iter().map(|w| w * 1e6).collect();
            self.rec.log(
                format!("{base}/diaphragm_profile"),
                &BarChart::new(w_um)
                    .with_abscissa(r_mm.clone())
                    .with_widths(w_widths.clone())
                    .with_color(rgb(palette_color(2))),
            )?;
            if coupled {
                self.rec.log(
                    format!("{base}/orifice_profile"),
                    &BarChart::new(frame.orifice_velocity.clone())
                        .with_abscissa(r_um.clone())
                        .with_widths(u_widths.clone())
                        .with_color(rgb(palette_color(0))),
                )?;
            }
            counts.profiles += 1;
        }
        Ok(())
    }
}
