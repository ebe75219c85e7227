//! A small hand-written SVG line-plot writer: stacked panels sharing one x axis.

use std::fmt::Write;

/// One line of a panel.
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Stroke colour (any SVG colour).
    pub color: String,
    /// y values, one per x value of the figure.
    pub values: Vec<f64>,
}

/// One panel (its own y axis).
pub struct Panel {
    /// y axis label, with unit.
    pub y_label: String,
    /// The lines.
    pub series: Vec<Series>,
}

/// A figure: a title, a shared x axis and stacked panels.
pub struct Figure {
    /// Title above the first panel.
    pub title: String,
    /// x axis label, with unit.
    pub x_label: String,
    /// x values shared by every series.
    pub x: Vec<f64>,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// A colour-blind-friendly palette for series colours.
pub const PALETTE: [&str; 6] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9",
];

const WIDTH: f64 = 960.0;
const PANEL_H: f64 = 280.0;
const LEFT: f64 = 84.0;
const RIGHT: f64 = 24.0;
const TOP: f64 = 70.0;
const GAP: f64 = 62.0;
const BOTTOM: f64 = 56.0;
const FONT: &str = "DejaVu Sans, Helvetica, Arial, sans-serif";

/// Escapes text for XML content and attribute values.
pub fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

/// A "nice" tick step (1, 2 or 5 times a power of ten) giving about `target` intervals.
pub fn nice_step(range: f64, target: f64) -> f64 {
    let raw = (range / target).abs();
    if !raw.is_finite() || raw <= 0.0 {
        return 1.0;
    }
    let mag = 10f64.powf(raw.log10().floor());
    let f = raw / mag;
    let nice = if f <= 1.0 {
        1.0
    } else if f <= 2.0 {
        2.0
    } else if f <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Tick positions covering [lo, hi] with the given step.
fn ticks(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let mut v = Vec::new();
    let mut k = (lo / step).ceil();
    while k * step <= hi + step * 1e-9 && v.len() < 100 {
        let t = k * step;
        v.push(if t.abs() < step * 1e-9 { 0.0 } else { t });
        k += 1.0;
    }
    v
}

/// Formats a tick value with as many decimals as the step needs.
fn tick_label(v: f64, step: f64) -> String {
    let decimals = if step >= 1.0 {
        0
    } else {
        (-step.log10()).ceil() as usize
    };
    format!("{v:.decimals$}")
}

/// The finite range of all series in a panel, padded by 5 % (±1 when flat or empty).
fn y_range(p: &Panel) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for s in &p.series {
        for &v in s.values.iter().filter(|v| v.is_finite()) {
            lo = lo.min(v);
            hi = hi.max(v);
        }
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    if hi - lo < 1e-12 * (1.0 + lo.abs()) {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = 0.05 * (hi - lo);
    (lo - pad, hi + pad)
}

/// Indices to draw: per pixel column the first, minimum, maximum and last point, in order, so
/// peaks survive decimation of long series.
fn decimate(px: &[f64], values: &[f64]) -> Vec<usize> {
    let mut keep = Vec::new();
    let mut i = 0;
    while i < px.len() {
        let col = px[i].floor();
        let start = i;
        let (mut imin, mut imax) = (i, i);
        while i < px.len() && px[i].floor() == col {
            if values[i] < values[imin] {
                imin = i;
            }
            if values[i] > values[imax] {
                imax = i;
            }
            i += 1;
        }
        let mut idx = [start, imin, imax, i - 1];
        idx.sort_unstable();
        for k in idx {
            if keep.last() != Some(&k) {
                keep.push(k);
            }
        }
    }
    keep
}

/// Renders the figure as a standalone `<svg>` element (usable inline in HTML too).
pub fn render_svg(fig: &Figure) -> Result<String, String> {
    let n = fig.x.len();
    if n < 2 {
        return Err(format!(
            "figure {:?}: need at least 2 x values, got {n}",
            fig.title
        ));
    }
    for p in &fig.panels {
        for s in &p.series {
            if s.values.len() != n {
                return Err(format!(
                    "series {:?}: {} values for {n} x values",
                    s.label,
                    s.values.len()
                ));
            }
        }
    }
    let (x0, x1) = (fig.x[0], fig.x[n - 1]);
    if x1.partial_cmp(&x0) != Some(std::cmp::Ordering::Greater) {
        return Err(format!(
            "figure {:?}: x must increase (from {x0} to {x1})",
            fig.title
        ));
    }
    let np = fig.panels.len().max(1) as f64;
    let height = TOP + np * PANEL_H + (np - 1.0) * GAP + BOTTOM;
    let pw = WIDTH - LEFT - RIGHT;
    let sx = |x: f64| LEFT + (x - x0) / (x1 - x0) * pw;
    let xstep = nice_step(x1 - x0, 10.0);
    let xt = ticks(x0, x1, xstep);

    let mut o = String::new();
    let _ = writeln!(
        o,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{WIDTH}" height="{height}" viewBox="0 0 {WIDTH} {height}" font-family="{FONT}" font-size="13">"#
    );
    let _ = writeln!(
        o,
        r##"<rect x="0" y="0" width="{WIDTH}" height="{height}" fill="#ffffff"/>"##
    );
    let _ = writeln!(
        o,
        r##"<text x="{}" y="32" text-anchor="middle" font-size="18" font-weight="bold" fill="#222">{}</text>"##,
        LEFT + pw / 2.0,
        xml_escape(&fig.title)
    );
    let px: Vec<f64> = fig.x.iter().map(|&x| sx(x)).collect();
    for (pi, p) in fig.panels.iter().enumerate() {
        let top = TOP + pi as f64 * (PANEL_H + GAP);
        let bot = top + PANEL_H;
        let (lo, hi) = y_range(p);
        let sy = |y: f64| bot - (y - lo) / (hi - lo) * PANEL_H;
        let ystep = nice_step(hi - lo, 6.0);
        let _ = writeln!(o, r#"<g class="panel" id="panel{pi}">"#);
        let _ = writeln!(
            o,
            r#"<clipPath id="clip{pi}"><rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}"/></clipPath>"#
        );
        let _ = writeln!(
            o,
            r##"<rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}" fill="#fbfbfb" stroke="none"/>"##
        );
        // grid and ticks
        for &t in &ticks(lo, hi, ystep) {
            let y = sy(t);
            let _ = writeln!(
                o,
                r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#e3e3e3" stroke-width="1"/>"##,
                LEFT + pw
            );
            let _ = writeln!(
                o,
                r##"<line x1="{:.2}" y1="{y:.2}" x2="{LEFT}" y2="{y:.2}" stroke="#444" stroke-width="1"/>"##,
                LEFT - 5.0
            );
            let _ = writeln!(
                o,
                r##"<text x="{:.2}" y="{:.2}" text-anchor="end" fill="#333">{}</text>"##,
                LEFT - 8.0,
                y + 4.5,
                xml_escape(&tick_label(t, ystep))
            );
        }
        for &t in &xt {
            let x = sx(t);
            let _ = writeln!(
                o,
                r##"<line x1="{x:.2}" y1="{top}" x2="{x:.2}" y2="{bot}" stroke="#e3e3e3" stroke-width="1"/>"##
            );
            let _ = writeln!(
                o,
                r##"<line x1="{x:.2}" y1="{bot}" x2="{x:.2}" y2="{:.2}" stroke="#444" stroke-width="1"/>"##,
                bot + 5.0
            );
            let _ = writeln!(
                o,
                r##"<text x="{x:.2}" y="{:.2}" text-anchor="middle" fill="#333">{}</text>"##,
                bot + 19.0,
                xml_escape(&tick_label(t, xstep))
            );
        }
        // zero line when in range
        if lo < 0.0 && hi > 0.0 {
            let y = sy(0.0);
            let _ = writeln!(
                o,
                r##"<line x1="{LEFT}" y1="{y:.2}" x2="{:.2}" y2="{y:.2}" stroke="#9a9a9a" stroke-width="1" stroke-dasharray="4 3"/>"##,
                LEFT + pw
            );
        }
        // series
        for s in &p.series {
            let mut pts = String::new();
            for i in decimate(&px, &s.values) {
                let v = s.values[i];
                if v.is_finite() {
                    let _ = write!(pts, "{:.2},{:.2} ", px[i], sy(v));
                }
            }
            let _ = writeln!(
                o,
                r#"<polyline class="series" data-label="{}" clip-path="url(#clip{pi})" fill="none" stroke="{}" stroke-width="1.4" stroke-linejoin="round" points="{}"/>"#,
                xml_escape(&s.label),
                xml_escape(&s.color),
                pts.trim_end()
            );
        }
        // frame
        let _ = writeln!(
            o,
            r##"<rect x="{LEFT}" y="{top}" width="{pw}" height="{PANEL_H}" fill="none" stroke="#444" stroke-width="1"/>"##
        );
        // y label
        let cy = top + PANEL_H / 2.0;
        let _ = writeln!(
            o,
            r##"<text x="22" y="{cy:.2}" text-anchor="middle" transform="rotate(-90 22 {cy:.2})" font-size="14" fill="#222">{}</text>"##,
            xml_escape(&p.y_label)
        );
        // legend: one row above the panel, right-aligned, so it never hides data
        let widths: Vec<f64> = p
            .series
            .iter()
            .map(|s| 32.0 + s.label.chars().count() as f64 * 7.4 + 16.0)
            .collect();
        let mut lx = LEFT + pw - widths.iter().sum::<f64>();
        let ly = top - 9.0;
        let _ = writeln!(o, r#"<g class="legend">"#);
        for (s, w) in p.series.iter().zip(&widths) {
            let _ = writeln!(
                o,
                r##"<line x1="{:.2}" y1="{:.2}" x2="{:.2}" y2="{:.2}" stroke="{}" stroke-width="3"/><text x="{:.2}" y="{ly:.2}" fill="#222">{}</text>"##,
                lx,
                ly - 4.5,
                lx + 24.0,
                ly - 4.5,
                xml_escape(&s.color),
                lx + 30.0,
                xml_escape(&s.label)
            );
            lx += w;
        }
        let _ = writeln!(o, "</g>");
        let _ = writeln!(o, "</g>");
    }
    let last_bot = TOP + np * PANEL_H + (np - 1.0) * GAP;
    let _ = writeln!(
        o,
        r##"<text x="{:.2}" y="{:.2}" text-anchor="middle" font-size="14" fill="#222">{}</text>"##,
        LEFT + pw / 2.0,
        last_bot + 44.0,
        xml_escape(&fig.x_label)
    );
    o.push_str("</svg>\n");
    Ok(o)
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// Minimal well-formedness check: balanced tags, quoted attributes, no stray `<` or `&`.
    /// Returns the element names in document order.
    pub(crate) fn check_well_formed(xml: &str) -> Result<Vec<String>, String> {
        let mut stack: Vec<String> = Vec::new();
        let mut names = Vec::new();
        let b = xml.as_bytes();
        let mut i = 0;
        while i < b.len() {
            match b[i] {
                b'<' => {
                    let end = xml[i..].find('>').ok_or("unterminated tag")? + i;
                    let tag = &xml[i + 1..end];
                    if tag.contains('<') {
                        return Err(format!("'<' inside tag at {i}"));
                    }
                    if tag.starts_with('?') || tag.starts_with('!') {
                        i = end + 1;
                        continue;
                    }
                    if let Some(name) = tag.strip_prefix('/') {
                        let open = stack.pop().ok_or(format!("close </{name}> without open"))?;
                        if open != name.trim() {
                            return Err(format!("</{name}> closes <{open}>"));
                        }
                    } else {
                        let self_closing = tag.ends_with('/');
                        let body = tag.trim_end_matches('/');
                        let name = body
                            .split_whitespace()
                            .next()
                            .ok_or("empty tag")?
                            .to_string();
                        if !body.matches('"').count().is_multiple_of(2) {
                            return Err(format!("unbalanced quotes in <{name}>"));
                        }
                        names.push(name.clone());
                        if !self_closing {
                            stack.push(name);
                        }
                    }
                    i = end + 1;
                }
                b'&' => {
                    let semi = xml[i..].find(';').ok_or("bare '&'")? + i;
                    let ent = &xml[i + 1..semi];
                    if !["amp", "lt", "gt", "quot", "apos"].contains(&ent) && !ent.starts_with('#')
                    {
                        return Err(format!("unknown entity &{ent};"));
                    }
                    i = semi + 1;
                }
                b'>' if stack.is_empty() => return Err("text outside the root".into()),
                _ => i += 1,
            }
        }
        if let Some(open) = stack.pop() {
            return Err(format!("<{open}> never closed"));
        }
        Ok(names)
    }

    fn figure() -> Figure {
        let x: Vec<f64> = (0..=5000).map(|i| i as f64 * 2e-3).collect();
        let sine: Vec<f64> = x.iter().map(|t| (6.0 * t).sin()).collect();
        let mut spike = vec![0.0; x.len()];
        spike[2345] = 7.5;
        Figure {
            title: "Test <figure> & co".into(),
            x_label: "time, s".into(),
            panels: vec![
                Panel {
                    y_label: "position, mm".into(),
                    series: vec![
                        Series {
                            label: "sine".into(),
                            color: PALETTE[0].into(),
                            values: sine.clone(),
                        },
                        Series {
                            label: "spike".into(),
                            color: PALETTE[1].into(),
                            values: spike,
                        },
                    ],
                },
                Panel {
                    y_label: "acceleration, m/s2".into(),
                    series: vec![Series {
                        label: "cos".into(),
                        color: PALETTE[2].into(),
                        values: sine,
                    }],
                },
            ],
            x,
        }
    }

    #[test]
    fn svg_is_well_formed_with_one_polyline_per_series() {
        let svg = render_svg(&figure()).expect("render");
        let names = check_well_formed(&svg).expect("well-formed");
        assert_eq!(names.first().map(String::as_str), Some("svg"));
        assert_eq!(names.iter().filter(|n| *n == "polyline").count(), 3);
        for label in ["sine", "spike", "cos"] {
            assert!(
                svg.contains(&format!("data-label=\"{label}\"")),
                "missing series {label}"
            );
        }
        assert!(svg.contains("Test &lt;figure&gt; &amp; co"));
        assert_eq!(svg.matches("class=\"panel\"").count(), 2);
    }

    #[test]
    fn polylines_stay_in_the_canvas_and_keep_peaks() {
        let fig = figure();
        let svg = render_svg(&fig).expect("render");
        let spike_line = svg
            .lines()
            .find(|l| l.contains("data-label=\"spike\""))
            .expect("spike");
        let pts = spike_line
            .split("points=\"")
            .nth(1)
            .and_then(|s| s.split('"').next())
            .expect("points");
        let ys: Vec<f64> = pts
            .split_whitespace()
            .map(|p| {
                let (x, y) = p.split_once(',').expect("pair");
                let x: f64 = x.parse().expect("x");
                assert!(
                    (LEFT..=WIDTH - RIGHT).contains(&x),
                    "x {x} outside the plot"
                );
                y.parse().expect("y")
            })
            .collect();
        // decimated far below 5001 points, but the one-sample spike (the panel max) survives
        assert!(ys.len() < 4 * 900, "{} points", ys.len());
        let top = ys.iter().cloned().fold(f64::INFINITY, f64::min);
        assert!(
            top < TOP + 0.1 * PANEL_H,
            "spike lost: highest point at y = {top}"
        );
    }

    #[test]
    fn rejects_mismatched_lengths_and_nice_steps_are_nice() {
        let mut fig = figure();
        fig.panels[0].series[0].values.pop();
        assert!(render_svg(&fig).is_err());
        assert_eq!(nice_step(10.0, 10.0), 1.0);
        assert_eq!(nice_step(7.3, 6.0), 2.0);
        assert!((nice_step(0.031, 6.0) - 0.01).abs() < 1e-15);
        assert!((nice_step(0.024, 6.0) - 0.005).abs() < 1e-15);
    }
}
