//! The frequency-response computation: the settling time from the slowest free decay,
//! the time-domain sweep of the coupled actuator and its refined peaks, the linearity
//! and settling checks, the linearised models on a fine grid, and the lumped
//! two-oscillator estimate.

use crate::analysis::frequency_response::{ResponsePoint, ResponseSettings, steady_response};
use crate::analysis::linear_response::{Coupling, linear_response, resonator_gain};
use crate::analysis::search::golden_max;
use crate::closed_form::helmholtz::oscillating_root;
use crate::complex::Complex as C;
use crate::error::ModelError;
use crate::experiment::load::drive_amplitude;
use crate::experiment::spec::{FrequencyResponseSpec, GridSpec, RangeSpec};
use crate::experiment::studies::common::{config, modes, par_map};
use crate::experiment::{Context, StudyError};
use crate::model::actuator::{Environment, SimulationConfig};
use crate::model::cavity::CavityProcess;
use crate::model::device::Device;
use crate::model::modal::Mode;
use crate::model::plate::Plate;
use crate::theory;
use serde::Serialize;
use std::f64::consts::PI;

/// Every number the frequency-response study found (SI units, frequencies in Hz).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyResponseResult {
    /// The device's name.
    pub device_name: String,
    /// Orifice radius and length, cavity height, m.
    pub sizes: (f64, f64, f64),
    /// Drive amplitude, V.
    pub amplitude: f64,
    /// Plate mode 1: eigenfrequency, damping ratio, decay rate ζω_n (1/s).
    pub plate: (f64, f64, f64),
    /// Plate mode 2's eigenfrequency, when the grid has it.
    pub mode2_hz: Option<f64>,
    /// The resonator's own numbers.
    pub resonator: Resonator,
    /// Settling time of every run, s.
    pub settle: f64,
    /// Time steps at the lowest and the highest drive frequency, s.
    pub dt_slow: f64,
    /// See `dt_slow`.
    pub dt_fast: f64,
    /// The swept drive frequencies.
    pub frequencies: Vec<f64>,
    /// The steady response at each.
    pub sweep: Vec<ResponsePoint>,
    /// The diaphragm's volume velocity over the orifice area at each, m/s.
    pub diaphragm: Vec<f64>,
    /// The jet's largest peak, refined.
    pub main_peak: Peak,
    /// The jet's other local maxima (at sweep points), largest first.
    pub further_jet_peaks: Vec<Peak>,
    /// The diaphragm's plate-like peak, refined (value over the orifice area).
    pub diaphragm_peak: Option<Peak>,
    /// Time-domain over linearised jet amplitude at the jet peak, full and 1/10 drive.
    pub linearity: [f64; 2],
    /// Relative change of the peaks with a longer settling: (Hz, jet?, change).
    pub settle_changes: Vec<(f64, bool, f64)>,
    /// The fine grid of the linearised models.
    pub fine: Vec<f64>,
    /// The linearised models on it.
    pub linear: Vec<LinearPoint>,
    /// Peaks of the linearised models: coupled jet and diaphragm, one-way jet, vacuum
    /// diaphragm, resonator gain.
    pub linear_peaks: LinearPeaks,
    /// Lumped two-oscillator estimate.
    pub lumped: Lumped,
    /// The device's own warnings.
    pub device_warnings: Vec<String>,
}

/// A refined peak.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Peak {
    /// Hz.
    pub frequency: f64,
    /// The peak value (m/s).
    pub value: f64,
}

/// The linearised models at one frequency, velocity amplitudes m/s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearPoint {
    /// Jet, coupled.
    pub coupled_jet: f64,
    /// Diaphragm volume velocity / orifice area, coupled.
    pub coupled_diaphragm: f64,
    /// Jet, one-way (vacuum plate drives the resonator).
    pub oneway_jet: f64,
    /// Diaphragm, plate in vacuum.
    pub vacuum_diaphragm: f64,
    /// The resonator's jet/volume-velocity gain.
    pub gain: f64,
}

/// The peaks of the linearised models.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LinearPeaks {
    /// Coupled jet.
    pub jet: Option<Peak>,
    /// Coupled diaphragm (the plate-like mode).
    pub diaphragm: Option<Peak>,
    /// One-way jet.
    pub oneway_jet: Option<Peak>,
    /// Plate in vacuum.
    pub vacuum_diaphragm: Option<Peak>,
    /// Resonator gain.
    pub gain: Option<Peak>,
}

/// The lumped two-oscillator estimate: plate mode 1 as a piston on the cavity's air
/// spring, the orifice slug on the same spring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Lumped {
    /// γ: the plate's mode-1 volume compliance over the cavity's V₀/P_a.
    pub gamma: f64,
    /// The lower coupled mode, Hz.
    pub lower: f64,
    /// The upper coupled mode, Hz.
    pub upper: f64,
    /// The plate with the orifice closed, f_n√(1+γ), Hz.
    pub closed_cavity_hz: f64,
    /// The orifice radius at which Eq. 13 equals the plate's eigenfrequency, m.
    pub matching_radius: f64,
}

/// The Helmholtz resonator's own numbers at the device's orifice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Resonator {
    /// Eq. 13 (plug flow, inviscid), Hz.
    pub eq13_hz: f64,
    /// Eq. 21 damped frequency and decay rate (parabolic profile), if oscillating.
    pub eq21: Option<(f64, f64)>,
    /// Exact linear resonator (Womersley) damped frequency and decay rate, if found.
    pub exact: Option<(f64, f64)>,
    /// Womersley number R_o√(ω/ν) at Eq. 13.
    pub womersley: f64,
    /// Decay rate used for settling, 1/s.
    pub decay: f64,
}

/// The resonator's numbers at the device's orifice, and the decay rate it settles with.
pub(super) fn resonator(device: &Device) -> Result<Resonator, ModelError> {
    let (air, r, l, v) = (
        &device.air,
        device.orifice.radius,
        device.orifice.length,
        device.cavity_volume(),
    );
    let eq13_hz = theory::helmholtz_frequency_hz(air, r, l, v)?;
    let eq21 = theory::damped_helmholtz_oscillation(air, r, l, v)?
        .map(|o| (o.angular_frequency / (2.0 * PI), o.decay_rate));
    let omega13 = 2.0 * PI * eq13_hz;
    // Newton from Eq. 21's root, or from the inviscid one when Eq. 21 has none.
    let guess = match eq21 {
        Some((f, lambda)) => C::new(-lambda, 2.0 * PI * f),
        None => C::new(-theory::viscous_decay_rate(air, r)?, omega13),
    };
    let exact = oscillating_root(air, r, l, v, guess).map(|s| (s.im / (2.0 * PI), -s.re));
    let decay = match (exact, eq21) {
        (Some((_, lambda)), _) | (None, Some((_, lambda))) => lambda,
        // Overdamped: the slow root of Eq. 19 sets how long the cavity takes to settle.
        (None, None) => theory::puff_time_constant(air, r, l, v)?
            .map_or(theory::viscous_decay_rate(air, r)?, |tau| 1.0 / tau),
    };
    Ok(Resonator {
        eq13_hz,
        eq21,
        exact,
        womersley: r * (omega13 / air.kinematic_viscosity).sqrt(),
        decay,
    })
}

/// Local maxima of a sampled curve (interior points only), as bracket index triples.
fn local_maxima(ys: &[f64]) -> Vec<usize> {
    (1..ys.len().saturating_sub(1))
        .filter(|&i| ys[i] > ys[i - 1] && ys[i] >= ys[i + 1])
        .collect()
}

/// The device, drive and numerics of every run.
struct Runs<'a> {
    ctx: &'a Context<'a>,
    spec: &'a FrequencyResponseSpec,
    device: Device,
    grid: GridSpec,
    process: CavityProcess,
    amplitude: f64,
    /// The faster of the two oscillators, Hz: the time step resolves it.
    f_fast: f64,
    settings: ResponseSettings,
}

impl Runs<'_> {
    /// Time step: the drive period and both oscillators' periods resolved.
    fn config_at(&self, hz: f64) -> SimulationConfig {
        config(
            &self.grid,
            1.0 / (self.grid.steps_per_period as f64 * hz.max(self.f_fast)),
            Environment::Coupled,
            self.process,
        )
    }

    fn run_at(&self, hz: f64, s: ResponseSettings) -> Result<ResponsePoint, StudyError> {
        let stop = || self.ctx.cancelled();
        steady_response(
            &self.device,
            self.config_at(hz),
            self.amplitude,
            hz,
            s,
            &stop,
        )
        .map_err(|e| self.ctx.model_error(e))
    }
}

/// Runs the frequency-response study.
pub fn compute(
    ctx: &Context<'_>,
    spec: &FrequencyResponseSpec,
) -> Result<FrequencyResponseResult, StudyError> {
    let f = &ctx.experiment.file;
    let device = ctx.device()?;
    let grid = f.grid;
    let amplitude = drive_amplitude(&f.drive, &device);
    let modal = modes(ctx, &device, &grid, 2.min(grid.diaphragm_nodes - 1))?;
    let mode1 = modal.fundamental().clone();
    let f_n = mode1.frequency_hz;
    let plate_decay = mode1.damping_ratio * 2.0 * PI * f_n;
    let mode2_hz = modal.modes.get(1).map(|m| m.frequency_hz);
    let res = resonator(&device).map_err(|e| ctx.model_error(e))?;
    let slowest = plate_decay.min(res.decay);
    if !(slowest.is_finite() && slowest > 0.0) {
        return Err(ctx.analysis_error(format!(
            "no positive decay rate to settle on (plate {plate_decay:e} 1/s, Helmholtz {:e} 1/s)",
            res.decay
        )));
    }
    let settle = spec.settle_e_folds / slowest;
    let runs = Runs {
        ctx,
        spec,
        device: device.clone(),
        grid,
        process: ctx.cavity_process()?,
        amplitude,
        f_fast: f_n.max(res.eq13_hz),
        settings: ResponseSettings {
            settle_time: settle,
            periods: spec.periods,
        },
    };
    let freqs = spec.frequency_hz.values();
    let lumped = lumped(ctx, &device, &grid, &mode1, res.eq13_hz)?;
    let swept = runs.sweep(&freqs, lumped.upper)?;
    let linearity = runs.linearity(swept.main_peak.frequency)?;
    let settle_changes = runs.settle_check(&swept)?;
    // Eight times the sweep's density (the progress total counts on it).
    let fine = RangeSpec {
        points: 8 * freqs.len(),
        ..spec.frequency_hz
    }
    .values();
    let (linear, linear_peaks) = runs.linearised(&fine, lumped.upper)?;
    Ok(FrequencyResponseResult {
        device_name: device.name.clone(),
        sizes: (
            device.orifice.radius,
            device.orifice.length,
            device.cavity_height,
        ),
        amplitude,
        plate: (f_n, mode1.damping_ratio, plate_decay),
        mode2_hz,
        resonator: res,
        settle,
        dt_slow: runs.config_at(spec.frequency_hz.from).dt,
        dt_fast: runs.config_at(spec.frequency_hz.to).dt,
        frequencies: freqs,
        diaphragm: swept.diaphragm,
        sweep: swept.points,
        main_peak: swept.main_peak,
        further_jet_peaks: swept.further_jet_peaks,
        diaphragm_peak: swept.diaphragm_peak,
        linearity,
        settle_changes,
        fine,
        linear,
        linear_peaks,
        lumped,
        device_warnings: device.warnings().into_iter().map(|w| w.message).collect(),
    })
}

/// Lumped two-oscillator estimate: plate mode 1 as a piston of volume compliance
/// C_p = (aᵀφ)²/(m₁ω₁²) on the cavity's isothermal air spring C_c = V₀/P_a, the
/// orifice slug (inviscid, Eq. 13) on the same spring.
fn lumped(
    ctx: &Context<'_>,
    device: &Device,
    grid: &GridSpec,
    mode1: &Mode,
    eq13_hz: f64,
) -> Result<Lumped, StudyError> {
    let f_n = mode1.frequency_hz;
    let plate =
        Plate::new(device.plate_spec(grid.diaphragm_nodes)).map_err(|e| ctx.model_error(e))?;
    let a_phi: f64 = plate
        .area()
        .iter()
        .zip(&mode1.shape)
        .map(|(a, p)| a * p)
        .sum();
    let w_p = 2.0 * PI * f_n;
    let c_plate = a_phi * a_phi / (mode1.modal_mass * w_p * w_p);
    let c_cavity = device.cavity_volume() / device.air.ambient_pressure;
    let gamma = c_plate / c_cavity;
    let w_h = 2.0 * PI * eq13_hz;
    let sum = w_p * w_p * (1.0 + gamma) + w_h * w_h;
    let disc = (sum * sum - 4.0 * w_p * w_p * w_h * w_h).max(0.0).sqrt();
    Ok(Lumped {
        gamma,
        lower: ((sum - disc) / 2.0).sqrt() / (2.0 * PI),
        upper: ((sum + disc) / 2.0).sqrt() / (2.0 * PI),
        closed_cavity_hz: f_n * (1.0 + gamma).sqrt(),
        // The orifice radius at which Eq. 13 equals the plate's eigenfrequency (the paper's
        // "diaphragm frequency equal to the Helmholtz frequency").
        matching_radius: device.orifice.radius * f_n / eq13_hz,
    })
}

/// The local maximum of `ys` nearest (in log f) to the lumped estimate of the upper
/// mode: the plate-like coupled mode (plate mode 2 can be taller but is another mode).
fn nearest_plate_like(xs: &[f64], ys: &[f64], lumped_upper: f64) -> Option<usize> {
    local_maxima(ys).into_iter().min_by(|&a, &b| {
        let da = (xs[a] / lumped_upper).ln().abs();
        let db = (xs[b] / lumped_upper).ln().abs();
        da.total_cmp(&db)
    })
}

/// The time-domain sweep and its peaks.
struct Swept {
    points: Vec<ResponsePoint>,
    diaphragm: Vec<f64>,
    main_peak: Peak,
    further_jet_peaks: Vec<Peak>,
    diaphragm_peak: Option<Peak>,
}

impl Runs<'_> {
    /// The time-domain sweep; the two coupled modes' peaks refined, further jet maxima
    /// (higher plate modes) at their sweep point.
    fn sweep(&self, freqs: &[f64], lumped_upper: f64) -> Result<Swept, StudyError> {
        let ctx = self.ctx;
        let points = par_map(ctx, freqs, |&hz| self.run_at(hz, self.settings))?;
        let jet: Vec<f64> = points.iter().map(|p| p.jet_velocity).collect();
        let area_o = PI * self.device.orifice.radius.powi(2);
        let diaphragm: Vec<f64> = points.iter().map(|p| p.volume_rate / area_o).collect();
        let refine = |i: usize, pick: fn(&ResponsePoint) -> f64| -> Result<Peak, StudyError> {
            let (frequency, value) = golden_max(
                |hz| {
                    ctx.check_cancelled()?;
                    ctx.progress.advance(1);
                    self.run_at(hz, self.settings).map(|p| pick(&p))
                },
                freqs[i - 1],
                freqs[i + 1],
                self.spec.peak_tolerance_hz,
            )?;
            Ok(Peak { frequency, value })
        };
        ctx.check_cancelled()?;
        let jet_maxima = local_maxima(&jet);
        let diaphragm_max = nearest_plate_like(freqs, &diaphragm, lumped_upper);
        let main_index = jet_maxima
            .iter()
            .copied()
            .max_by(|&a, &b| jet[a].total_cmp(&jet[b]))
            .ok_or_else(|| {
                ctx.analysis_error("the jet velocity has no interior peak in the swept range")
            })?;
        let mut jobs: Vec<(usize, bool)> = vec![(main_index, true)];
        if let Some(i) = diaphragm_max {
            jobs.push((i, false));
        }
        let refined = par_map(ctx, &jobs, |&(i, is_jet)| {
            if is_jet {
                refine(i, |p| p.jet_velocity)
            } else {
                refine(i, |p| p.volume_rate)
            }
        })?;
        let mut further_jet_peaks: Vec<Peak> = jet_maxima
            .iter()
            .filter(|&&i| i != main_index)
            .map(|&i| Peak {
                frequency: freqs[i],
                value: jet[i],
            })
            .collect();
        further_jet_peaks.sort_by(|a, b| b.value.total_cmp(&a.value));
        let diaphragm_peak = refined.get(1).map(|p| Peak {
            frequency: p.frequency,
            value: p.value / area_o,
        });
        Ok(Swept {
            points,
            diaphragm,
            main_peak: refined[0],
            further_jet_peaks,
            diaphragm_peak,
        })
    }

    /// Linearity at the jet peak: time domain over the linearised model at the file's
    /// drive and at a tenth of it (what is left at small amplitude is discretisation).
    fn linearity(&self, hz: f64) -> Result<[f64; 2], StudyError> {
        let ctx = self.ctx;
        let ratios = par_map(ctx, &[1.0, 0.1], |&scale| {
            let td = steady_response(
                &self.device,
                self.config_at(hz),
                scale * self.amplitude,
                hz,
                self.settings,
                &|| ctx.cancelled(),
            )
            .map_err(|e| ctx.model_error(e))?;
            let fd = linear_response(
                &self.device,
                self.grid.diaphragm_nodes,
                scale * self.amplitude,
                hz,
                Coupling::Coupled,
            )
            .map_err(|e| ctx.model_error(e))?;
            Ok(td.jet_velocity / fd.jet_velocity)
        })?;
        Ok([ratios[0], ratios[1]])
    }

    /// Settling check at the peaks: their relative change with a longer settling.
    fn settle_check(&self, swept: &Swept) -> Result<Vec<(f64, bool, f64)>, StudyError> {
        if self.spec.settle_check_factor <= 1.0 {
            return Ok(vec![]);
        }
        let longer = ResponseSettings {
            settle_time: self.settings.settle_time * self.spec.settle_check_factor,
            periods: self.spec.periods,
        };
        let mut checks = vec![(swept.main_peak.frequency, true)];
        if let Some(p) = swept.diaphragm_peak {
            checks.push((p.frequency, false));
        }
        par_map(self.ctx, &checks, |&(hz, is_jet)| {
            let (a, b) = (self.run_at(hz, self.settings)?, self.run_at(hz, longer)?);
            let pick = |p: &ResponsePoint| {
                if is_jet {
                    p.jet_velocity
                } else {
                    p.volume_rate
                }
            };
            Ok((hz, is_jet, (pick(&b) - pick(&a)).abs() / pick(&b)))
        })
    }

    /// The frequency-domain models on the fine grid, and their peaks.
    fn linearised(
        &self,
        fine: &[f64],
        lumped_upper: f64,
    ) -> Result<(Vec<LinearPoint>, LinearPeaks), StudyError> {
        let ctx = self.ctx;
        let (device, nodes, amplitude) = (&self.device, self.grid.diaphragm_nodes, self.amplitude);
        // Each solve is dense (≈ 3 ms at 80 nodes, seconds at 1000): the stop request is
        // read before every one, so a cancel waits for one solve at most.
        let lin = |hz: f64, c: Coupling| {
            if ctx.cancelled() {
                return Err(ModelError::Cancelled { time: 0.0 });
            }
            linear_response(device, nodes, amplitude, hz, c)
        };
        let at = |hz: f64| -> Result<LinearPoint, ModelError> {
            let (coupled, oneway) = (lin(hz, Coupling::Coupled)?, lin(hz, Coupling::OneWay)?);
            Ok(LinearPoint {
                coupled_jet: coupled.jet_velocity,
                coupled_diaphragm: coupled.diaphragm_velocity,
                oneway_jet: oneway.jet_velocity,
                vacuum_diaphragm: oneway.diaphragm_velocity,
                gain: resonator_gain(device, hz)?,
            })
        };
        let linear = par_map(ctx, fine, |&hz| at(hz).map_err(|e| ctx.model_error(e)))?;
        // Largest local maximum, or with `near_plate_like` the one nearest the plate-like mode.
        let fine_peak = |pick: fn(&LinearPoint) -> f64,
                         near_plate_like: bool,
                         g: &dyn Fn(f64) -> Result<f64, ModelError>|
         -> Result<Option<Peak>, StudyError> {
            let ys: Vec<f64> = linear.iter().map(pick).collect();
            let index = if near_plate_like {
                nearest_plate_like(fine, &ys, lumped_upper)
            } else {
                local_maxima(&ys)
                    .into_iter()
                    .max_by(|&a, &b| ys[a].total_cmp(&ys[b]))
            };
            let Some(i) = index else {
                return Ok(None);
            };
            let (frequency, value) = golden_max(
                g,
                fine[i - 1],
                fine[i + 1],
                1e-3 * self.spec.peak_tolerance_hz,
            )
            .map_err(|e| ctx.model_error(e))?;
            Ok(Some(Peak { frequency, value }))
        };
        let peaks = LinearPeaks {
            jet: fine_peak(|p| p.coupled_jet, false, &|hz| {
                Ok(lin(hz, Coupling::Coupled)?.jet_velocity)
            })?,
            diaphragm: fine_peak(|p| p.coupled_diaphragm, true, &|hz| {
                Ok(lin(hz, Coupling::Coupled)?.diaphragm_velocity)
            })?,
            oneway_jet: fine_peak(|p| p.oneway_jet, false, &|hz| {
                Ok(lin(hz, Coupling::OneWay)?.jet_velocity)
            })?,
            vacuum_diaphragm: fine_peak(|p| p.vacuum_diaphragm, true, &|hz| {
                Ok(lin(hz, Coupling::OneWay)?.diaphragm_velocity)
            })?,
            gain: fine_peak(|p| p.gain, false, &|hz| resonator_gain(device, hz))?,
        };
        Ok((linear, peaks))
    }
}
