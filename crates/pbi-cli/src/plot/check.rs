//! The figure of a guideline check.

use super::{COLOURS, legend};
use anyhow::{Result, anyhow};
use plotters::prelude::*;
use std::path::Path;

/// A guideline check: one bar per mode and load case with a computed peak (of the response
/// factor R for ISO 10137), its limit as an orange bar across it, a failing bar red; with the
/// models run, the guideline's peak times PBI/MF as a black diamond.
pub fn check(path: &Path, report: &pbi_study::check::CheckReport) -> Result<()> {
    render!(path, (1000, 640), draw_check(report))
}

fn draw_check<DB: DrawingBackend>(
    area: DrawingArea<DB, plotters::coord::Shift>,
    c: &pbi_study::check::CheckReport,
) -> Result<()>
where
    DB::ErrorType: 'static,
{
    let iso = c.report.guideline == pbi_guidelines::Guideline::Iso10137;
    let value = |k: &pbi_guidelines::Check| -> Option<f64> {
        if iso {
            k.quantities
                .iter()
                .find(|q| q.symbol == "R")
                .map(|q| q.value)
        } else {
            k.peak_accel_m_s2
        }
    };
    let bars: Vec<&pbi_guidelines::Check> = c
        .report
        .checks
        .iter()
        .filter(|k| value(k).is_some())
        .collect();
    let with = |k: &pbi_guidelines::Check| {
        c.interaction
            .iter()
            .find(|i| i.mode == k.mode)
            .and_then(|i| i.pbi_over_mf)
            .filter(|_| !iso)
            .zip(k.peak_accel_m_s2)
            .map(|(r, p)| r * p)
    };
    let top = bars
        .iter()
        .flat_map(|k| [value(k), k.limit, with(k)])
        .flatten()
        .fold(0.0f64, f64::max);
    area.fill(&WHITE).map_err(|e| anyhow!("{e}"))?;
    let title = format!("{} — {}", c.report.guideline.name(), c.scenario);
    let area = area
        .titled(&title, ("sans-serif", 20))
        .map_err(|e| anyhow!("{e}"))?;
    let n = bars.len().max(1);
    let labels: Vec<String> = bars
        .iter()
        .map(|k| {
            format!(
                "mode {} ({:.2} Hz): {}",
                k.mode, k.frequency_hz, k.load_case
            )
        })
        .collect();
    let mut chart = ChartBuilder::on(&area)
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(-0.5..n as f64 - 0.5, 0.0..(1.15 * top).max(1e-9))
        .map_err(|e| anyhow!("{e}"))?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels(0)
        .y_desc(if iso {
            "response factor R [-]"
        } else {
            "peak acceleration [m/s²]"
        })
        .label_style(("sans-serif", 15))
        .draw()
        .map_err(|e| anyhow!("{e}"))?;
    let pass = RGBColor(120, 144, 156);
    let fail = COLOURS[1];
    let limit = RGBColor(255, 127, 14);
    chart
        .draw_series(bars.iter().enumerate().map(|(i, k)| {
            let x = i as f64;
            let colour = if k.verdict == pbi_guidelines::Verdict::Fail {
                fail
            } else {
                pass
            };
            Rectangle::new(
                [(x - 0.3, 0.0), (x + 0.3, value(k).unwrap_or(0.0))],
                colour.filled(),
            )
        }))
        .map_err(|e| anyhow!("{e}"))?
        .label("guideline (red: fails)")
        .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 16, y + 5)], pass.filled()));
    chart
        .draw_series(bars.iter().enumerate().filter_map(|(i, k)| {
            let x = i as f64;
            k.limit.map(|l| {
                PathElement::new(vec![(x - 0.42, l), (x + 0.42, l)], limit.stroke_width(4))
            })
        }))
        .map_err(|e| anyhow!("{e}"))?
        .label(if iso {
            "limit (multiple of the base curve)"
        } else {
            "limit"
        })
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], limit.stroke_width(4)));
    if bars.iter().any(|k| with(k).is_some()) {
        chart
            .draw_series(bars.iter().enumerate().filter_map(|(i, k)| {
                with(k).map(|v| {
                    EmptyElement::at((i as f64, v))
                        + Polygon::new(vec![(0, -8), (8, 0), (0, 8), (-8, 0)], BLACK.filled())
                })
            }))
            .map_err(|e| anyhow!("{e}"))?
            .label("guideline × PBI/MF (walkers at resonance)")
            .legend(|(x, y)| {
                EmptyElement::at((x + 10, y))
                    + Polygon::new(vec![(0, -6), (6, 0), (0, 6), (-6, 0)], BLACK.filled())
            });
    }
    // Each bar's label inside the plot, upright along it, so long load cases stay readable.
    chart
        .draw_series(bars.iter().enumerate().map(|(i, _)| {
            Text::new(
                labels[i].clone(),
                (i as f64 - 0.28, 0.02 * top),
                ("sans-serif", 13)
                    .into_font()
                    .transform(FontTransform::Rotate270)
                    .color(&BLACK),
            )
        }))
        .map_err(|e| anyhow!("{e}"))?;
    legend(&mut chart, SeriesLabelPosition::UpperRight)?;
    area.present().map_err(|e| anyhow!("{e}"))?;
    Ok(())
}
