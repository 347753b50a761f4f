//! Interactive HTML reports (feature `report`): one self-contained page per command, or the
//! whole study (`rotorcrack report`), that opens in any browser without a network.
//!
//! The figures are built with plotly.rs and written as plotly.js figure documents (JSON);
//! plotly.js itself is embedded in the page once. The page records its own health for
//! automated checks: `<body data-plots-expected="N" data-plots-rendered="M">`, and every
//! script error or `console.error` is shown in a visible box (`#report-errors`) and counted in
//! `data-errors`.
//!
//! Rooms: [`rotor_drawing`] (the rotor as built), [`campbell`] (Campbell diagram and
//! stability), [`modes`] (animated mode shapes), [`response`] (unbalance Bode plot, time
//! response), [`cracks`] (crack maps and the identification).

use std::fmt::Write as _;
use std::path::Path;

use plotly::Plot;
use plotly::color::Rgb;
use serde_json::Value;

use crate::error::{Error, Result};

pub mod campbell;
pub mod cracks;
pub mod modes;
pub mod orders;
pub mod response;
pub mod rotor_drawing;

/// rpm per rad/s.
pub(crate) use crate::units::RPM_PER_RAD_S;

/// Colour `i` of the shared colour-blind-safe palette ([`crate::plot::PALETTE`]), cycling.
pub(crate) fn colour(i: usize) -> Rgb {
    let c = crate::plot::PALETTE[i % crate::plot::PALETTE.len()];
    Rgb::new(c.0, c.1, c.2)
}

/// The grey of the rotor's structure (shaft, disks) in the drawings.
pub(crate) fn grey() -> Rgb {
    Rgb::new(120, 120, 120)
}

/// One interactive figure: a plotly.js figure document (data, layout, config, frames).
#[derive(Debug, Clone)]
pub struct Figure {
    document: Value,
    height_px: u32,
}

impl Figure {
    /// The figure of a plotly.rs [`Plot`], drawn `height_px` high and as wide as the page.
    pub fn from_plot(plot: &Plot, height_px: u32) -> Result<Self> {
        let mut document: Value = serde_json::from_str(&plot.to_json())
            .map_err(|e| Error::plot(format!("plotly figure as JSON: {e}")))?;
        document["config"] = serde_json::json!({"responsive": true, "displaylogo": false});
        Ok(Self {
            document,
            height_px,
        })
    }

    /// Set a layout attribute that plotly.rs does not type (e.g. `updatemenus`, `sliders`).
    pub fn set_layout(&mut self, key: &str, value: Value) {
        self.document["layout"][key] = value;
    }

    /// The figure document.
    pub fn document(&self) -> &Value {
        &self.document
    }
}

/// A table of text cells.
#[derive(Debug, Clone, Default)]
pub struct Table {
    /// Column headings.
    pub header: Vec<String>,
    /// Rows of cells, each as long as `header`.
    pub rows: Vec<Vec<String>>,
}

/// One section of a report: a heading, paragraphs, an optional table and figures.
#[derive(Debug, Clone, Default)]
pub struct Section {
    /// Anchor of the section in the page (letters, digits, `-`).
    pub anchor: String,
    /// Heading.
    pub heading: String,
    /// Paragraphs of plain text (escaped when written).
    pub paragraphs: Vec<String>,
    /// A table under the paragraphs.
    pub table: Option<Table>,
    /// Figures, in order.
    pub figures: Vec<Figure>,
}

/// A whole page.
#[derive(Debug, Clone)]
pub struct Report {
    title: String,
    subtitle: String,
    sections: Vec<Section>,
}

/// Escape text for HTML element content and attribute values.
pub fn escape_html(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// JSON safe inside a `<script>` element: no `</script>` or `<!--` can close it early, whatever
/// the labels (file names are user input) contain.
fn script_json(v: &Value) -> String {
    serde_json::to_string(v)
        .unwrap_or_else(|_| "null".into())
        .replace('<', "\\u003c")
}

/// plotly.js, from plotly.rs's embedded copy (its MathJax, which the pages do not use, left out).
fn plotly_js() -> String {
    let both = Plot::offline_js_sources();
    match both.find("</script>") {
        Some(end) => both[..end + "</script>".len()].to_string(),
        None => both,
    }
}

const STYLE: &str = "
body { font-family: system-ui, -apple-system, 'Segoe UI', 'DejaVu Sans', sans-serif; margin: 0; color: #222; background: #fafafa; }
header { background: #0b3954; color: #fff; padding: 1.2em 2em; }
header h1 { margin: 0; font-size: 1.6em; }
header p { margin: 0.3em 0 0; opacity: 0.85; }
nav { padding: 0.6em 2em; background: #eef2f5; border-bottom: 1px solid #d5dde3; }
nav a { margin-right: 1.2em; color: #0b3954; text-decoration: none; }
main { max-width: 1150px; margin: 0 auto; padding: 0 1.5em 3em; }
section { background: #fff; border: 1px solid #e2e6ea; border-radius: 6px; margin: 1.5em 0; padding: 0.5em 1.5em 1em; }
h2 { color: #0b3954; }
table { border-collapse: collapse; margin: 0.8em 0; font-size: 0.92em; }
th, td { border-bottom: 1px solid #e2e6ea; padding: 0.3em 0.8em; text-align: right; }
th:first-child, td:first-child { text-align: left; }
th { background: #f3f5f7; }
.figure { width: 100%; margin: 0.8em 0; }
#report-errors { background: #fde8e8; color: #8a1c1c; border: 1px solid #e0a0a0; padding: 0.8em; white-space: pre-wrap; }
footer { color: #777; font-size: 0.85em; text-align: center; padding: 1em; }
";

/// Collects script errors before anything else runs: shown on the page and counted in
/// `data-errors`, so that a person and a headless browser both see them.
const ERROR_TRAP: &str = "
(function () {
  const errors = [];
  function note(message) {
    errors.push(String(message));
    const box = document.getElementById('report-errors');
    if (box) { box.textContent = 'Errors on this page:\\n' + errors.join('\\n'); box.hidden = false; }
    document.body.dataset.errors = String(errors.length);
  }
  window.addEventListener('error', function (e) { note(e.message || e); });
  window.addEventListener('unhandledrejection', function (e) { note(e.reason); });
  const original = console.error;
  console.error = function () { note(Array.prototype.join.call(arguments, ' ')); original.apply(console, arguments); };
  window.reportError = note;
})();
";

/// Draws every figure of the page and counts the ones that finished in `data-plots-rendered`.
const DRAW: &str = "
(function () {
  const nodes = document.querySelectorAll('script.figure-data');
  let rendered = 0;
  nodes.forEach(function (node) {
    const figure = JSON.parse(node.textContent);
    Plotly.newPlot(node.dataset.target, figure).then(function () {
      rendered += 1;
      document.body.dataset.plotsRendered = String(rendered);
    }).catch(function (e) { window.reportError('figure ' + node.dataset.target + ': ' + e); });
  });
})();
";

impl Report {
    /// An empty page.
    pub fn new(title: &str, subtitle: &str) -> Self {
        Self {
            title: title.into(),
            subtitle: subtitle.into(),
            sections: Vec::new(),
        }
    }

    /// Append a section.
    pub fn push(&mut self, section: Section) {
        self.sections.push(section);
    }

    /// Number of figures on the page.
    pub fn figure_count(&self) -> usize {
        self.sections.iter().map(|s| s.figures.len()).sum()
    }

    /// The page as one HTML document (plotly.js inside, no external resources).
    pub fn to_html(&self) -> String {
        let mut body = String::new();
        let mut scripts = String::new();
        for s in &self.sections {
            let anchor = escape_html(&s.anchor);
            let _ = write!(
                body,
                "<section id=\"{anchor}\">\n<h2>{}</h2>\n",
                escape_html(&s.heading)
            );
            for p in &s.paragraphs {
                let _ = writeln!(body, "<p>{}</p>", escape_html(p));
            }
            if let Some(t) = &s.table {
                body.push_str("<table>\n<tr>");
                for h in &t.header {
                    let _ = write!(body, "<th>{}</th>", escape_html(h));
                }
                body.push_str("</tr>\n");
                for row in &t.rows {
                    body.push_str("<tr>");
                    for c in row {
                        let _ = write!(body, "<td>{}</td>", escape_html(c));
                    }
                    body.push_str("</tr>\n");
                }
                body.push_str("</table>\n");
            }
            for (k, f) in s.figures.iter().enumerate() {
                let id = format!("figure-{anchor}-{}", k + 1);
                let _ = writeln!(
                    body,
                    "<div class=\"figure\" id=\"{id}\" style=\"height:{}px\"></div>",
                    f.height_px
                );
                let _ = writeln!(
                    scripts,
                    "<script type=\"application/json\" class=\"figure-data\" data-target=\"{id}\">{}</script>",
                    script_json(&f.document)
                );
            }
            body.push_str("</section>\n");
        }
        let nav: String = self
            .sections
            .iter()
            .map(|s| {
                format!(
                    "<a href=\"#{}\">{}</a>",
                    escape_html(&s.anchor),
                    escape_html(&s.heading)
                )
            })
            .collect();
        format!(
            "<!doctype html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n\
             <title>{title}</title>\n<style>{STYLE}</style>\n</head>\n\
             <body data-plots-expected=\"{count}\" data-plots-rendered=\"0\" data-errors=\"0\">\n\
             <script>{ERROR_TRAP}</script>\n\
             <header><h1>{title}</h1><p>{subtitle}</p></header>\n<nav>{nav}</nav>\n<main>\n\
             <pre id=\"report-errors\" hidden></pre>\n{body}</main>\n\
             <footer>rotorcrack {version}: hover a curve for its values, drag to zoom, double-click to reset.</footer>\n\
             {plotly}\n{scripts}<script>{DRAW}</script>\n</body>\n</html>\n",
            title = escape_html(&self.title),
            subtitle = escape_html(&self.subtitle),
            count = self.figure_count(),
            version = env!("CARGO_PKG_VERSION"),
            plotly = plotly_js(),
        )
    }

    /// Write the page to `path`; the error names the file.
    pub fn write(&self, path: &Path) -> Result<()> {
        std::fs::write(path, self.to_html()).map_err(|e| Error::Io {
            path: path.display().to_string(),
            source: e,
        })
    }
}

/// A number for a table cell with `digits` significant digits ("1234", "0.0123", "1.2e-7").
pub(crate) fn cell(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return format!("{v}");
    }
    if v == 0.0 {
        return "0".into();
    }
    let magnitude = v.abs().log10().floor() as i32;
    if !(-3..6).contains(&magnitude) {
        // 1.000e-4 -> 1e-4, 1.500e-7 -> 1.5e-7
        let t = format!("{:.*e}", digits.saturating_sub(1), v);
        return match t.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => t,
        };
    }
    let decimals = (digits as i32 - 1 - magnitude).max(0) as usize;
    let t = format!("{v:.decimals$}");
    // 1.25000 -> 1.25: the digits asked for are at most, not a padding
    if t.contains('.') {
        t.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_cannot_close_the_script_or_inject_markup() {
        let mut plot = Plot::new();
        plot.add_trace(plotly::Scatter::new(vec![0.0, 1.0], vec![1.0, 2.0]).name("</script><b>"));
        let figure = Figure::from_plot(&plot, 300).unwrap();
        let mut report = Report::new("a <title>", "x & y");
        report.push(Section {
            anchor: "one".into(),
            heading: "<i>h</i>".into(),
            figures: vec![figure],
            ..Section::default()
        });
        let html = report.to_html();
        assert!(html.contains("a &lt;title&gt;") && html.contains("x &amp; y"));
        assert!(html.contains("&lt;i&gt;h&lt;/i&gt;"));
        assert!(!html.contains("</script><b>"));
        assert!(html.contains("\\u003c/script>\\u003cb>"));
        assert!(html.contains("data-plots-expected=\"1\""));
        // plotly.js inside (once), no external script or style
        assert!(html.contains("Plotly.newPlot(node.dataset.target"));
        assert!(html.len() > 1_000_000, "plotly.js is embedded");
        assert!(!html.contains("<script src") && !html.contains("<link"));
    }

    #[test]
    fn cells_are_short_and_keep_their_digits() {
        assert_eq!(cell(1234.5678, 4), "1235");
        assert_eq!(cell(0.012345, 3), "0.0123");
        assert_eq!(cell(1.5e-7, 2), "1.5e-7");
        assert_eq!(cell(1e-4, 4), "1e-4");
        assert_eq!(cell(-2.5e7, 3), "-2.5e7");
        assert_eq!(cell(-2.0, 3), "-2");
        assert_eq!(cell(1.25, 6), "1.25");
        assert_eq!(cell(0.0, 3), "0");
    }
}
