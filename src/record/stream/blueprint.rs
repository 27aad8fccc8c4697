//! The layout the viewer opens on: one tab per study (its figure on top, the
//! representative run below, the text last) and the summary.

use super::{Recorder, StudyLayout, TIME_TIMELINE};
use rerun::blueprint::{
    BarChartView, Blueprint, ContainerLike, Grid, Horizontal, Tabs, TextDocumentView, TimePanel,
    TimeSeriesView, Vertical,
};

impl Recorder {
    /// The timeline the viewer opens on: the first figure panel's, since the study's
    /// own figure matters more than the representative run (which is on `time`).
    fn first_timeline(&self) -> String {
        self.layouts
            .iter()
            .flat_map(|l| l.panels.iter())
            .map(|(_, _, t)| t.clone())
            .next()
            .unwrap_or_else(|| TIME_TIMELINE.to_string())
    }

    pub(super) fn blueprint(&self) -> Blueprint {
        let mut tabs: Vec<ContainerLike> = self.layouts.iter().map(study_tab).collect();
        tabs.push(
            TextDocumentView::new("all studies: paper vs reproduced")
                .with_origin("summary")
                .into(),
        );
        Blueprint::new(Tabs::new(tabs))
            .with_time_panel(TimePanel::new().with_timeline(self.first_timeline()))
    }
}

/// A study's tab: the figure on top and largest, the representative run below, text
/// last.
fn study_tab(l: &StudyLayout) -> ContainerLike {
    let mut figure: Vec<ContainerLike> = l
        .panels
        .iter()
        .map(|(title, origin, _)| {
            TimeSeriesView::new(title.clone())
                .with_origin(origin.as_str())
                .into()
        })
        .collect();
    figure.extend(l.bar_charts.iter().map(|(title, path)| {
        BarChartView::new(title.clone())
            .with_origin(path.as_str())
            .into()
    }));
    let plots = if l.simulation { run_views(l) } else { vec![] };
    let mut texts: Vec<ContainerLike> = vec![
        TextDocumentView::new(format!("{}: headline numbers", l.id))
            .with_origin(format!("{}/headline_numbers", l.id).as_str())
            .into(),
        TextDocumentView::new(format!("{}: about", l.id))
            .with_origin(format!("{}/about", l.id).as_str())
            .into(),
    ];
    if l.simulation {
        texts.push(
            TextDocumentView::new(format!("{}: representative run", l.id))
                .with_origin(format!("{}/simulation/notes", l.id).as_str())
                .into(),
        );
    }
    let mut column: Vec<ContainerLike> = vec![];
    let mut shares = vec![];
    if !figure.is_empty() {
        column.push(Grid::new(figure).into());
        shares.push(3.0);
    }
    if !plots.is_empty() {
        column.push(Horizontal::new(plots).into());
        shares.push(2.0);
    }
    column.push(Horizontal::new(texts).into());
    shares.push(2.0);
    Vertical::new(column)
        .with_row_shares(shares)
        .with_name(format!("{}: {}", l.id, l.title))
        .into()
}

/// The representative run's views: one time series per unit (no axis mixes µm with
/// volts or pascals), and the profiles as bar charts.
fn run_views(l: &StudyLayout) -> Vec<ContainerLike> {
    let base = format!("{}/simulation", l.id);
    let mut signals = vec![
        (
            "deflection w(0), w̄ (µm)",
            vec!["centre_deflection", "mean_deflection"],
        ),
        ("drive voltage V (V)", vec!["drive_voltage"]),
    ];
    if l.orifice {
        signals.insert(0, ("jet velocity Ū (m/s)", vec!["jet_velocity"]));
        signals.insert(
            1,
            (
                "cavity gauge pressure P_c − P_a (Pa)",
                vec!["cavity_pressure"],
            ),
        );
    }
    let mut plots: Vec<ContainerLike> = vec![];
    for (what, leaves) in signals {
        let contents: Vec<String> = leaves
            .iter()
            .map(|leaf| format!("+ /{base}/{leaf}"))
            .collect();
        plots.push(
            TimeSeriesView::new(format!("{}: representative run, {what} vs time", l.id))
                .with_origin(base.as_str())
                .with_contents(contents)
                .into(),
        );
    }
    plots.push(
        BarChartView::new(format!("{}: diaphragm deflection w (µm) vs r (mm)", l.id))
            .with_origin(format!("{base}/diaphragm_profile").as_str())
            .into(),
    );
    if l.orifice {
        plots.push(
            BarChartView::new(format!(
                "{}: orifice inlet velocity u₁ (m/s) vs r (µm)",
                l.id
            ))
            .with_origin(format!("{base}/orifice_profile").as_str())
            .into(),
        );
    }
    plots
}
