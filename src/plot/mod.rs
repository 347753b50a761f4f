//! Plots (plotters): Campbell diagrams, line panels and colour maps, as PNG or SVG chosen by the
//! file extension. Every plot is drawn as SVG; a PNG is that SVG rasterised, anti-aliased, by
//! resvg. Text is set in the embedded DejaVu Sans font (no system fonts needed), colours come
//! from one colour-blind-safe palette (Okabe & Ito), tick labels are written as short as the
//! value allows ("5000", not "5000.0").

use std::path::Path;
use std::sync::Once;

use plotters::coord::Shift;
use plotters::prelude::*;

mod campbell;
mod contour;
mod heatmap;
mod orders;
mod panels;
mod shapes;

pub use campbell::campbell;
pub use heatmap::{HeatPanel, heatmaps};
pub use orders::order_tracks;
pub use panels::{Dash, Look, Panel, Profile, panels, profiles};
pub use shapes::{RotorSketch, mode_shapes};

use crate::error::{Error, Result};

use crate::units::RPM_PER_RAD_S;
const TWO_PI: f64 = 2.0 * std::f64::consts::PI;

fn register_font() {
    static FONT: Once = Once::new();
    FONT.call_once(|| {
        // The embedded font is valid TrueType; failure here would be a packaging bug.
        let _ = plotters::style::register_font(
            "sans-serif",
            FontStyle::Normal,
            dejavu::sans::regular(),
        );
    });
}

fn plot_err(e: impl std::fmt::Display) -> Error {
    Error::plot(e.to_string())
}

/// The Okabe–Ito palette (Okabe & Ito 2008, "Color Universal Design"), told apart with any of
/// the common colour-vision deficiencies: blue, vermillion, bluish green, reddish purple,
/// orange, sky blue, yellow, black.
pub const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(0, 0, 0),
];

/// The palette's colour for curve `i` (cycling).
fn pick(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// A tick label as short as the value allows: "5000", "0.25", "-3", "1e-6"; never "-0".
/// Values below 1e-15 in magnitude read as 0.
pub fn tick(v: f64) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    // an axis position computed as 0.05 − 0.05 lands at ±1e-18: that is zero (no plotted
    // quantity of this crate is read at 1e-15 of its unit)
    if v.abs() < 1e-15 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e6).contains(&a) {
        let t = format!("{v:.3e}");
        // 1.500e-6 -> 1.5e-6
        return match t.split_once('e') {
            Some((m, e)) => {
                let m = m.trim_end_matches('0').trim_end_matches('.');
                format!("{m}e{e}")
            }
            None => t,
        };
    }
    // round away the binary noise of the axis arithmetic (0.30000000000000004)
    let digits = (6 - a.log10().floor() as i32).clamp(0, 9) as usize;
    let t = format!("{v:.digits$}");
    let t = if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    };
    if t == "-0" { "0".into() } else { t }
}

/// Draw a `size` plot by `draw` onto an SVG canvas, written to `path` as SVG, or rasterised
/// (anti-aliased) to PNG by resvg with the embedded font.
fn render(
    path: &Path,
    size: (u32, u32),
    draw: impl FnOnce(DrawingArea<SVGBackend, Shift>) -> Result<()>,
) -> Result<()> {
    register_font();
    match format_of(path)? {
        Format::Svg => draw(SVGBackend::new(path, size).into_drawing_area()),
        Format::Png => {
            let mut svg = String::new();
            draw(SVGBackend::with_string(&mut svg, size).into_drawing_area())?;
            let png = rasterise(&svg)?;
            std::fs::write(path, png).map_err(|e| Error::Io {
                path: path.display().to_string(),
                source: e,
            })
        }
    }
}

/// The one font the rasteriser knows: the embedded DejaVu Sans, for every family the SVG asks
/// for (plotters writes `sans-serif`).
struct EmbeddedFont;

impl resvg::usvg::FontResolver for EmbeddedFont {
    fn select_font(&self, _: &resvg::usvg::Font) -> Option<resvg::usvg::FontKey> {
        Some(resvg::usvg::FontKey(0))
    }

    fn select_fallback(
        &self,
        _: char,
        _: &resvg::usvg::Font,
        _: &[resvg::usvg::FontKey],
    ) -> Option<resvg::usvg::FontKey> {
        None
    }

    fn load(&self, _: resvg::usvg::FontKey) -> Option<resvg::usvg::FontData> {
        Some(resvg::usvg::FontData::new(dejavu::sans::regular(), 0))
    }
}

/// The PNG of an SVG drawn by this module (resvg, white background, the embedded font).
fn rasterise(svg: &str) -> Result<Vec<u8>> {
    use resvg::{tiny_skia, usvg};
    let resolvers = usvg::Resolvers {
        font: &EmbeddedFont,
        ..usvg::Resolvers::default()
    };
    let tree =
        usvg::Tree::from_str(svg, &usvg::Options::default(), &resolvers).map_err(plot_err)?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| Error::plot("the picture has no area"))?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(plot_err)
}

/// Which file type a path asks for.
enum Format {
    Png,
    Svg,
}

fn format_of(path: &Path) -> Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase())
    {
        Some(e) if e == "png" => Ok(Format::Png),
        Some(e) if e == "svg" => Ok(Format::Svg),
        _ => Err(Error::invalid(
            "plot",
            path.display(),
            "the plot file must end in .png or .svg",
        )),
    }
}

/// `n` in Unicode subscript digits ("₁₂"), for labels such as ω₁.
pub fn subscript(n: usize) -> String {
    n.to_string()
        .chars()
        .map(|c| char::from_u32(0x2080 + c.to_digit(10).unwrap_or(0)).unwrap_or(c))
        .collect()
}

/// "1X", "2X", "0.5X" for an excitation order.
pub fn order_name(order: f64) -> String {
    format!("{}X", tick(order))
}

#[cfg(test)]
mod tests {
    use super::tick;

    #[test]
    fn ticks_are_short_and_never_minus_zero() {
        for (v, t) in [
            (5000.0, "5000"),
            (0.25, "0.25"),
            (-3.0, "-3"),
            (0.30000000000000004, "0.3"),
            (-1.735e-18, "0"),
            (-0.0, "0"),
            (1.5e-6, "1.5e-6"),
            (2.0e7, "2e7"),
            (12000.0, "12000"),
        ] {
            assert_eq!(tick(v), t, "{v}");
        }
    }
}
