//! PNG charts of a run's metrics: `plots/losses.png` and `plots/strength.png`.
//!
//! Text uses a font embedded in the binary (DejaVu Sans, `engine/assets/`), registered with
//! plotters' `ab_glyph` backend, so no system font or font library is needed. (When the
//! workspace also enables plotters' `ttf` feature, plotters draws with system fonts instead.)

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::Once;

use crate::atomic;
use crate::run::RunDir;
use crate::run::metrics::{self, IterationMetrics, MetricsError};
use plotters::coord::Shift;
use plotters::prelude::*;

const FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Why charts could not be drawn; always one line.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// The metrics could not be read.
    #[error(transparent)]
    Metrics(#[from] MetricsError),
    /// There is nothing to draw yet.
    #[error("{}: no metrics recorded yet", .0.display())]
    NoData(PathBuf),
    /// Drawing or encoding failed.
    #[error("{}: {message}", path.display())]
    Draw {
        /// The chart file.
        path: PathBuf,
        /// What failed.
        message: String,
    },
}

/// One line on a chart.
struct Series {
    name: String,
    color: RGBColor,
    points: Vec<(f64, f64)>,
}

type Area<'a> = DrawingArea<BitMapBackend<'a>, Shift>;
/// What drawing on an [`Area`] returns.
type Drawn =
    Result<(), DrawingAreaErrorKind<<BitMapBackend<'static> as DrawingBackend>::ErrorType>>;
/// What a chart's x axis shows.
type XAxis = fn(&IterationMetrics) -> f64;

/// Draws the charts of `run` into its `plots/` folder; returns the files written.
pub fn plot_run(run: &RunDir) -> Result<Vec<PathBuf>, PlotError> {
    let records = metrics::read(&run.metrics_jsonl())?;
    if records.is_empty() {
        return Err(PlotError::NoData(run.metrics_jsonl()));
    }
    plot_records(&records, &run.plots_dir())
}

/// Draws the charts of `records` into `dir` (created if missing); returns the files written.
pub fn plot_records(records: &[IterationMetrics], dir: &Path) -> Result<Vec<PathBuf>, PlotError> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|e| PlotError::Draw {
        path: dir.to_owned(),
        message: e.to_string(),
    })?;
    let losses = dir.join("losses.png");
    write_png(&losses, (1000, 600), |area| draw_losses(area, records))?;
    let strength = dir.join("strength.png");
    write_png(&strength, (1400, 1000), |area| draw_strength(area, records))?;
    Ok(vec![losses, strength])
}

/// Colours of [`line_chart`]'s lines, in order.
const PALETTE: [RGBColor; 8] = [
    RED,
    BLUE,
    GREEN,
    MAGENTA,
    CYAN,
    BLACK,
    RGBColor(255, 140, 0),
    RGBColor(128, 128, 128),
];

/// Draws one chart of named lines (colours in a fixed order) into the PNG `path`; `y_range`
/// fixes the y axis, else it spans the data.
pub fn line_chart(
    path: &Path,
    (title, x_desc, y_desc): (&str, &str, &str),
    lines: &[(String, Vec<(f64, f64)>)],
    y_range: Option<Range<f64>>,
) -> Result<(), PlotError> {
    register_font();
    let series: Vec<Series> = lines
        .iter()
        .zip(PALETTE.iter().cycle())
        .map(|((name, points), &color)| series(name, color, points.clone()))
        .collect();
    write_png(path, (1000, 600), |area| {
        panel(area, title, x_desc, y_desc, &series, y_range)
    })
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // A failure here shows up as a drawing error on the first text.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Renders into a temporary PNG beside `path` and renames it over, so a reader never sees a
/// half-written chart. (The temporary keeps the `.png` extension the encoder needs.)
fn write_png(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(&Area) -> Drawn,
) -> Result<(), PlotError> {
    let fail = |message: String| PlotError::Draw {
        path: path.to_owned(),
        message,
    };
    let tmp = atomic::temp_path(path).with_extension("tmp.png");
    {
        let area = BitMapBackend::new(&tmp, size).into_drawing_area();
        let drawn = area
            .fill(&WHITE)
            .and_then(|()| draw(&area))
            .and_then(|()| area.present());
        if let Err(e) = drawn {
            let _ = std::fs::remove_file(&tmp);
            return Err(fail(e.to_string()));
        }
    }
    std::fs::rename(&tmp, path)
        .and_then(|()| atomic::sync_parent(path))
        .map_err(|e| fail(e.to_string()))
}

fn draw_losses(area: &Area, records: &[IterationMetrics]) -> Drawn {
    let by_iteration = |f: fn(&IterationMetrics) -> Option<f64>| points(records, iteration, f);
    let series = [
        series("total", RED, by_iteration(|r| r.loss_total)),
        series("value", BLUE, by_iteration(|r| r.loss_value)),
        series("policy", GREEN, by_iteration(|r| r.loss_policy)),
    ];
    panel(area, "Training loss", "iteration", "loss", &series, None)
}

fn draw_strength(area: &Area, records: &[IterationMetrics]) -> Drawn {
    let panels = area.split_evenly((2, 2));
    let axes: [(&str, XAxis); 2] = [("iteration", iteration), ("core-hours", |r| r.core_hours)];
    for (column, (x_name, x)) in axes.into_iter().enumerate() {
        let scores = [
            series(
                "vs previous",
                BLUE,
                points(records, x, |r| r.score_vs_previous),
            ),
            series("vs UCT", RED, points(records, x, |r| r.score_vs_uct)),
            series(
                "solver optimal",
                GREEN,
                points(records, x, |r| r.solver_optimal_share),
            ),
        ];
        let title = format!("Evaluation scores by {x_name}");
        panel(
            &panels[column],
            &title,
            x_name,
            "score",
            &scores,
            Some(0.0..1.0),
        )?;
        let elo = [series("Elo", MAGENTA, points(records, x, |r| r.elo))];
        let title = format!("Elo vs first checkpoint by {x_name}");
        panel(&panels[2 + column], &title, x_name, "Elo", &elo, None)?;
    }
    Ok(())
}

fn iteration(r: &IterationMetrics) -> f64 {
    r.iteration as f64
}

fn series(name: &str, color: RGBColor, points: Vec<(f64, f64)>) -> Series {
    Series {
        name: name.to_string(),
        color,
        points,
    }
}

/// The finite `(x, y)` pairs of the records that have a `y`.
fn points(
    records: &[IterationMetrics],
    x: XAxis,
    y: fn(&IterationMetrics) -> Option<f64>,
) -> Vec<(f64, f64)> {
    records
        .iter()
        .filter_map(|r| Some((x(r), y(r)?)))
        .filter(|(x, y)| x.is_finite() && y.is_finite())
        .collect()
}

/// A padded range over `values`, never empty.
fn span(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        (hi - lo) * 0.05
    } else {
        lo.abs().max(1.0) * 0.1
    };
    (lo - pad)..(hi + pad)
}

fn panel(
    area: &Area,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    series: &[Series],
    y_range: Option<Range<f64>>,
) -> Drawn {
    let all = || series.iter().flat_map(|s| s.points.iter());
    let x_range = span(all().map(|p| p.0));
    let y_range = y_range.unwrap_or_else(|| span(all().map(|p| p.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(title, (FAMILY, 24))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x_range.clone(), y_range.clone())?;
    let (x_span, y_span) = (x_range.end - x_range.start, y_range.end - y_range.start);
    let x_label = move |v: &f64| tick(*v, x_span);
    let y_label = move |v: &f64| tick(*v, y_span);
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_label_formatter(&x_label)
        .y_label_formatter(&y_label)
        .label_style((FAMILY, 14))
        .draw()?;
    let mut drawn = false;
    for s in series.iter().filter(|s| !s.points.is_empty()) {
        let color = s.color;
        chart
            .draw_series(LineSeries::new(
                s.points.iter().copied(),
                color.stroke_width(2),
            ))?
            .label(&s.name)
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 20, y)], color.stroke_width(2)));
        drawn = true;
    }
    if !drawn {
        let middle = (
            (x_range.start + x_range.end) / 2.0,
            (y_range.start + y_range.end) / 2.0,
        );
        let style = TextStyle::from((FAMILY, 20)).pos(text_anchor_center());
        chart.draw_series(std::iter::once(Text::new("no data yet", middle, style)))?;
        return Ok(());
    }
    chart
        .configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .label_font((FAMILY, 14))
        .draw()
}

/// A tick label with as many decimals as an axis spanning `span` needs.
fn tick(value: f64, span: f64) -> String {
    let decimals = (1.0 - span.log10().floor()).clamp(0.0, 6.0) as usize;
    format!("{value:.decimals$}")
}

fn text_anchor_center() -> plotters::style::text_anchor::Pos {
    use plotters::style::text_anchor::{HPos, Pos, VPos};
    Pos::new(HPos::Center, VPos::Center)
}
