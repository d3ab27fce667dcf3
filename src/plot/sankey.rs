//! The Sankey diagram of a lap's energy: its layout in pixels ([`sankey_layout`]: bars,
//! bands and labels placed clear of each other, wrapped to fit), its drawing and its SVG.

use super::{message, svg, PlotError, PlotResult, FONT, PALETTE};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

/// A box on a chart, in pixels from the top-left corner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PxBox {
    /// Left edge, px.
    pub x: f64,
    /// Top edge, px.
    pub y: f64,
    /// Width, px.
    pub w: f64,
    /// Height, px.
    pub h: f64,
}

impl PxBox {
    /// Whether the two boxes share any area (touching edges do not count).
    pub fn intersects(&self, o: &PxBox) -> bool {
        self.x < o.x + o.w && o.x < self.x + self.w && self.y < o.y + o.h && o.y < self.y + self.h
    }

    /// Whether the box lies inside a `w`×`h` area.
    pub fn inside(&self, w: f64, h: f64) -> bool {
        self.x >= 0.0 && self.y >= 0.0 && self.x + self.w <= w && self.y + self.h <= h
    }
}

/// One node of a laid-out Sankey diagram.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SankeyNode {
    /// Its name (`motor loss`).
    pub name: String,
    /// The energy through it, J.
    pub energy_j: f64,
    /// Its share of the sources' energy, %.
    pub share_pct: f64,
    /// Its column (0: the sources).
    pub column: usize,
    /// Its bar.
    pub bar: PxBox,
    /// Its label's box (every line of it), placed clear of every other label and bar.
    pub label: PxBox,
    /// The label's lines, top to bottom.
    pub lines: Vec<String>,
}

/// A Sankey diagram laid out in pixels: the nodes with their bars and label boxes, and
/// one band per link (a closed outline, px).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SankeyLayout {
    /// The nodes, in order of first appearance in the links.
    pub nodes: Vec<SankeyNode>,
    /// Each positive link's band: its upper edge from left to right, then its lower edge
    /// from right to left.
    pub bands: Vec<Vec<(f64, f64)>>,
    /// Each band's nodes (from, to), as indices into `nodes`: a node's label may lie over
    /// its own bands, never over another's.
    pub band_nodes: Vec<(usize, usize)>,
    /// The labels' font size, px (their line height is 2 px more).
    pub font_px: f64,
}

/// The Sankey labels' font size on an area `width_px` wide: 11 px; 9 px below 440 px and
/// 8 px below 380 px (a phone), where the columns stand closer.
pub fn sankey_font_px(width_px: f64) -> f64 {
    if width_px < 380.0 {
        8.0
    } else if width_px < 440.0 {
        9.0
    } else {
        SANKEY_FONT_PX
    }
}

/// Font size of the Sankey labels on a chart 440 px wide or more, px.
const SANKEY_FONT_PX: f64 = 11.0;

/// Whether a band (as [`SankeyLayout::bands`] holds it) covers any of the box `b`.
pub fn band_overlaps(band: &[(f64, f64)], b: &PxBox) -> bool {
    let n = band.len() / 2;
    if n < 2 {
        return false;
    }
    let (upper, lower) = (&band[..n], &band[n..]);
    let at = |edge: &[(f64, f64)], x: f64| -> f64 {
        // The edge's height at `x` (the edge is monotone in x, either way).
        for w in edge.windows(2) {
            let ((xa, ya), (xb, yb)) = (w[0], w[1]);
            let (lo, hi) = (xa.min(xb), xa.max(xb));
            if x >= lo && x <= hi {
                return if hi - lo < 1e-12 {
                    ya.min(yb)
                } else {
                    ya + (yb - ya) * (x - xa) / (xb - xa)
                };
            }
        }
        f64::NAN
    };
    let (x0, x1) = (upper[0].0, upper[n - 1].0);
    let (from, to) = (b.x.max(x0), (b.x + b.w).min(x1));
    if from >= to {
        return false;
    }
    let xs = std::iter::once(from)
        .chain(upper.iter().map(|p| p.0).filter(|&x| x > from && x < to))
        .chain(std::iter::once(to));
    xs.into_iter().any(|x| {
        let (yu, yl) = (at(upper, x), at(lower, x));
        yu.is_finite() && yl.is_finite() && yu < b.y + b.h && yl > b.y
    })
}

/// A generous estimate of a text's width at the Sankey font size (wider than the common
/// sans-serif faces draw it, so a box holds its text).
pub fn label_width_px(text: &str) -> f64 {
    text.chars()
        .map(|c| match c {
            '0'..='9' => 7.0,
            ' ' | '.' | ',' | '(' | ')' | '-' | 'i' | 'l' | 'j' | 't' | 'f' | 'r' => 4.2,
            'm' | 'w' | 'M' | 'W' | '%' => 10.0,
            c if c.is_uppercase() => 8.0,
            _ => 6.8,
        })
        .sum()
}

/// An energy in words for a label: `96.3 kJ` or `850 J`.
fn energy_words(j: f64) -> String {
    if j.abs() >= 10_000.0 {
        format!("{:.1} kJ", j / 1000.0)
    } else if j.abs() < 0.5 {
        // Never a negative zero ("-0 J").
        "0 J".to_string()
    } else {
        format!("{j:.0} J")
    }
}

/// `word` cut into pieces no wider than `max_px`, each but the last ending in a hyphen
/// (`super-`, `capacitor`), at least three letters a piece; the word whole when it fits.
fn hyphenate(word: &str, max_px: f64) -> Vec<String> {
    if label_width_px(word) <= max_px || word.chars().count() < 6 {
        return vec![word.to_string()];
    }
    let chars: Vec<char> = word.chars().collect();
    let mut out = Vec::new();
    let mut start = 0;
    while start < chars.len() {
        let rest: String = chars[start..].iter().collect();
        if label_width_px(&rest) <= max_px || chars.len() - start < 6 {
            out.push(rest);
            break;
        }
        let mut end = start + 3;
        while end + 1 < chars.len() - 2 {
            let piece: String = chars[start..=end].iter().collect();
            if label_width_px(&format!("{piece}-")) > max_px {
                break;
            }
            end += 1;
        }
        out.push(format!("{}-", chars[start..end].iter().collect::<String>()));
        start = end;
    }
    out
}

/// Words of `name` wrapped to lines no wider than `max_px` (a word wider stays whole).
fn wrap(name: &str, max_px: f64) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    for word in name.split(' ') {
        match lines.last_mut() {
            Some(l) if label_width_px(&format!("{l} {word}")) <= max_px => {
                l.push(' ');
                l.push_str(word);
            }
            _ => lines.push(word.to_string()),
        }
    }
    lines
}

/// Lay out a Sankey diagram of energy links (from, to, J) on a `width_px`×`height_px`
/// area: sources on the left, each node a bar as tall as the energy through it, each
/// link a band of its energy; each node's label (name, energy, share) placed beside its
/// bar where it overlaps no other label and no bar, wrapped to fit between the columns,
/// moved up or down when it must be (a leader line then joins it to its bar).
/// Non-positive links are left out; `None` when nothing is left.
pub fn sankey_layout(
    width_px: f64,
    height_px: f64,
    links: &[(String, String, f64)],
) -> Option<SankeyLayout> {
    let links: Vec<&(String, String, f64)> = links
        .iter()
        .filter(|l| l.2.is_finite() && l.2 > 0.0)
        .collect();
    if links.is_empty() {
        return None;
    }
    let font_px = sankey_font_px(width_px);
    let line_px = font_px + 2.0;
    let scale_f = font_px / SANKEY_FONT_PX;
    let tw = |t: &str| label_width_px(t) * scale_f;
    // Nodes in order of first appearance, with depth = longest path from a source.
    let mut names: Vec<&str> = Vec::new();
    for l in &links {
        for n in [l.0.as_str(), l.1.as_str()] {
            if !names.contains(&n) {
                names.push(n);
            }
        }
    }
    let idx = |n: &str| names.iter().position(|x| *x == n).unwrap_or(0);
    let mut depth = vec![0usize; names.len()];
    for _ in 0..names.len() {
        for l in &links {
            let (a, b) = (idx(&l.0), idx(&l.1));
            depth[b] = depth[b].max(depth[a] + 1);
        }
    }
    let inflow = |k: usize| -> f64 { links.iter().filter(|l| idx(&l.1) == k).map(|l| l.2).sum() };
    let outflow = |k: usize| -> f64 { links.iter().filter(|l| idx(&l.0) == k).map(|l| l.2).sum() };
    let value: Vec<f64> = (0..names.len())
        .map(|k| inflow(k).max(outflow(k)))
        .collect();
    let source_total: f64 = (0..names.len())
        .filter(|&k| depth[k] == 0)
        .map(|k| value[k])
        .sum();
    let share: Vec<f64> = value
        .iter()
        .map(|v| 100.0 * v / source_total.max(1e-9))
        .collect();
    let detail: Vec<String> = (0..names.len())
        .map(|k| format!("{} · {:.1} %", energy_words(value[k]), share[k]))
        .collect();
    let columns = depth.iter().copied().max().unwrap_or(0) + 1;
    let (w, h) = (width_px, height_px);
    let (top, bottom, left, node_w, gap, pad) = (26.0, 6.0, 8.0, 10.0, 6.0, 4.0);
    // The last column's labels sit to its right: room for the widest of them.
    // Two lines each (name over figures) when they stack in the height, else one line.
    let last: Vec<usize> = (0..names.len())
        .filter(|&k| depth[k] == columns - 1)
        .collect();
    let two_lines_fit = 2.0 * line_px * last.len() as f64 <= h - top - bottom - 8.0;
    let last_label_w = last
        .iter()
        .map(|&k| {
            if two_lines_fit {
                tw(names[k]).max(tw(&detail[k]))
            } else {
                tw(&format!("{} {}", names[k], detail[k]))
            }
        })
        .fold(0.0, f64::max)
        + 2.0 * pad
        + 4.0;
    let span = (w - left - node_w - last_label_w).max(node_w);
    let col_x = |d: usize| left + d as f64 * span / (columns - 1).max(1) as f64;
    // Scale: the fullest column fits the height.
    let scale = (0..columns)
        .map(|d| {
            let n = (0..names.len()).filter(|&k| depth[k] == d).count() as f64;
            let total: f64 = (0..names.len())
                .filter(|&k| depth[k] == d)
                .map(|k| value[k])
                .sum();
            (h - top - bottom - gap * (n - 1.0).max(0.0)) / total.max(1e-9)
        })
        .fold(f64::INFINITY, f64::min)
        .max(0.0);
    let mut y = vec![0.0; names.len()];
    for d in 0..columns {
        let mut at = top;
        for k in (0..names.len()).filter(|&k| depth[k] == d) {
            y[k] = at;
            at += value[k] * scale + gap;
        }
    }
    let bars: Vec<PxBox> = (0..names.len())
        .map(|k| PxBox {
            x: col_x(depth[k]),
            y: y[k],
            w: node_w,
            h: (value[k] * scale).max(1.0),
        })
        .collect();
    // Bands.
    let mut out_at = y.clone();
    let mut in_at = y.clone();
    let mut bands = Vec::new();
    let mut band_nodes = Vec::new();
    for l in &links {
        let (a, b) = (idx(&l.0), idx(&l.1));
        band_nodes.push((a, b));
        let th = l.2 * scale;
        let (x0, x1) = (col_x(depth[a]) + node_w, col_x(depth[b]));
        let (s0, t0) = (out_at[a], in_at[b]);
        out_at[a] += th;
        in_at[b] += th;
        let steps = 24;
        let curve = |ya: f64, yb: f64| -> Vec<(f64, f64)> {
            (0..=steps)
                .map(|s| {
                    let u = s as f64 / steps as f64;
                    let f = u * u * (3.0 - 2.0 * u);
                    (x0 + (x1 - x0) * u, ya + (yb - ya) * f)
                })
                .collect()
        };
        let mut pts = curve(s0, t0);
        let mut lower = curve(s0 + th, t0 + th);
        lower.reverse();
        pts.extend(lower);
        bands.push(pts);
    }
    // Labels: the biggest nodes first; each in the first free place near its bar.
    let mut order: Vec<usize> = (0..names.len()).collect();
    order.sort_by(|&a, &b| value[b].total_cmp(&value[a]));
    let mut placed: Vec<PxBox> = bars.clone();
    let mut labels: Vec<(PxBox, Vec<String>)> = vec![
        (
            PxBox {
                x: 0.0,
                y: 0.0,
                w: 0.0,
                h: 0.0
            },
            Vec::new()
        );
        names.len()
    ];
    // The last column's labels first: stacked in the order of their bars to its right
    // (nothing else is there), each as near its bar's middle as the others allow.
    let mut stack: Vec<(usize, Vec<String>, f64)> = last
        .iter()
        .map(|&k| {
            let lines = if two_lines_fit {
                vec![names[k].to_string(), detail[k].clone()]
            } else {
                vec![format!("{} {}", names[k], detail[k])]
            };
            let lh = line_px * lines.len() as f64;
            (k, lines, bars[k].y + 0.5 * bars[k].h - 0.5 * lh)
        })
        .collect();
    stack.sort_by(|a, b| a.2.total_cmp(&b.2));
    let mut floor = top;
    for item in stack.iter_mut() {
        item.2 = item.2.max(floor);
        floor = item.2 + line_px * item.1.len() as f64;
    }
    let mut ceiling = h - 1.0;
    for item in stack.iter_mut().rev() {
        let lh = line_px * item.1.len() as f64;
        item.2 = item.2.min(ceiling - lh).max(top);
        ceiling = item.2;
    }
    for (k, lines, y_top) in stack {
        let lw = lines.iter().map(|l| tw(l)).fold(0.0, f64::max);
        let b = PxBox {
            x: bars[k].x + bars[k].w + pad,
            y: y_top,
            w: lw,
            h: line_px * lines.len() as f64,
        };
        placed.push(b);
        labels[k] = (b, lines);
    }
    for &k in order.iter().filter(|&&k| depth[k] + 1 < columns) {
        let bar = bars[k];
        // Room beside the bar: up to the next column's bars, or the edge.
        let gap_room = if depth[k] + 1 < columns {
            col_x(depth[k] + 1) - (bar.x + bar.w) - 2.0 * pad
        } else {
            w - (bar.x + bar.w) - 2.0 * pad
        }
        .max(40.0);
        // The label's forms, widest first: one line; the name wrapped to the room between
        // the columns over the figures; one word a line over the energy over the share.
        let one = format!("{} {}", names[k], detail[k]);
        let mut wrapped = wrap(names[k], gap_room / scale_f);
        wrapped.push(detail[k].clone());
        let mut narrow: Vec<String> = names[k].split(' ').map(str::to_string).collect();
        narrow.push(energy_words(value[k]));
        narrow.push(format!("{:.1} %", share[k]));
        // Narrowest: long words hyphenated to the room, the figures on two lines.
        let mut hyphenated: Vec<String> = names[k]
            .split(' ')
            .flat_map(|word| hyphenate(word, gap_room / scale_f))
            .collect();
        hyphenated.push(energy_words(value[k]));
        hyphenated.push(format!("{:.1} %", share[k]));
        let forms = [vec![one], wrapped, narrow, hyphenated];
        // Between the columns beside the bar: to the right up to the next column's bars,
        // to the left back to the previous column's (a label never runs into the next
        // node); clear of every band but the node's own (a label beside another node's
        // band reads as that band's).
        let (right_end, left_end) = (
            col_x(depth[k] + 1) - pad,
            if depth[k] == 0 {
                0.0
            } else {
                col_x(depth[k] - 1) + node_w + pad
            },
        );
        let foreign: Vec<&Vec<(f64, f64)>> = bands
            .iter()
            .zip(&band_nodes)
            .filter(|(_, &(a, b))| a != k && b != k)
            .map(|(band, _)| band)
            .collect();
        let mut best: Option<(f64, PxBox, Vec<String>)> = None;
        // Three tries, each less strict: within the room and clear of other bands; within
        // the room; anywhere free of labels and bars.
        for (in_room, clear_of_bands) in [(true, true), (true, false), (false, false)] {
            for right in [true, false] {
                for lines in &forms {
                    let lw = lines.iter().map(|l| tw(l)).fold(0.0, f64::max);
                    let lh = line_px * lines.len() as f64;
                    let x = if right {
                        bar.x + bar.w + pad
                    } else {
                        bar.x - pad - lw
                    };
                    if in_room && (x + lw > right_end || x < left_end) {
                        continue;
                    }
                    let centre = bar.y + 0.5 * bar.h - 0.5 * lh;
                    // Offsets from the bar's middle, nearest first.
                    for step in 0..=(h as usize) {
                        let dy =
                            if step % 2 == 0 { 1.0 } else { -1.0 } * step.div_ceil(2) as f64 * 2.0;
                        let b = PxBox {
                            x,
                            y: centre + dy,
                            w: lw,
                            h: lh,
                        };
                        if b.y < top
                            || !b.inside(w, h)
                            || placed.iter().any(|p| p.intersects(&b))
                            || (clear_of_bands
                                && foreign.iter().any(|band| band_overlaps(band, &b)))
                        {
                            continue;
                        }
                        // Nearest to the bar's middle, on its right, in fewest lines.
                        let cost =
                            dy.abs() + if right { 0.0 } else { 30.0 } + 6.0 * lines.len() as f64;
                        if best.as_ref().is_none_or(|(c, _, _)| cost < *c) {
                            best = Some((cost, b, lines.clone()));
                        }
                        break;
                    }
                }
            }
            // Only where no place keeps clear of the other bands and columns (a very small
            // chart) is the label placed regardless of them.
            if best.is_some() {
                break;
            }
        }
        let (label, lines) = match best {
            Some((_, b, l)) => (b, l),
            // Nowhere free (a very small chart): beside the bar regardless.
            None => {
                let text = format!("{} {}", names[k], detail[k]);
                (
                    PxBox {
                        x: bar.x + bar.w + pad,
                        y: (bar.y + 0.5 * bar.h - 0.5 * line_px).max(top),
                        w: tw(&text),
                        h: line_px,
                    },
                    vec![text],
                )
            }
        };
        placed.push(label);
        labels[k] = (label, lines);
    }
    let nodes = (0..names.len())
        .map(|k| SankeyNode {
            name: names[k].to_string(),
            energy_j: value[k],
            share_pct: share[k],
            column: depth[k],
            bar: bars[k],
            label: labels[k].0,
            lines: labels[k].1.clone(),
        })
        .collect();
    Some(SankeyLayout {
        nodes,
        bands,
        band_nodes,
        font_px,
    })
}

/// A Sankey diagram of energy links (from, to, J) on `root`, as [`sankey_layout`] lays it
/// out: sources on the left, each node a bar as tall as the energy through it, each link
/// a band of its energy, every label clear of the others and of the bars.
pub fn sankey<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
    links: &[(String, String, f64)],
) -> PlotResult {
    root.fill(&WHITE)?;
    let (w, h) = root.dim_in_pixel();
    let Some(layout) = sankey_layout(w as f64, h as f64, links) else {
        return message(root, "no energy to draw");
    };
    root.draw(&Text::new(
        title.to_string(),
        (8, 6),
        (FONT, 14).into_font(),
    ))?;
    for (i, band) in layout.bands.iter().enumerate() {
        let pts: Vec<(i32, i32)> = band.iter().map(|&(x, y)| (x as i32, y as i32)).collect();
        let c = PALETTE[(i + 1) % PALETTE.len()];
        root.draw(&Polygon::new(pts, c.mix(0.35).filled()))?;
    }
    for n in &layout.nodes {
        let b = n.bar;
        root.draw(&Rectangle::new(
            [
                (b.x as i32, b.y as i32),
                ((b.x + b.w) as i32, (b.y + b.h) as i32),
            ],
            PALETTE[0].filled(),
        ))?;
        let l = n.label;
        // A label moved off its bar's height gets a leader line to it.
        if l.y > b.y + b.h || l.y + l.h < b.y {
            let (bx, lx) = if l.x >= b.x + b.w {
                (b.x + b.w, l.x - 1.0)
            } else {
                (b.x, l.x + l.w + 1.0)
            };
            root.draw(&PathElement::new(
                vec![
                    (bx as i32, (b.y + 0.5 * b.h) as i32),
                    (lx as i32, (l.y + 0.5 * l.h) as i32),
                ],
                RGBColor(150, 150, 150).stroke_width(1),
            ))?;
        }
        for (i, line) in n.lines.iter().enumerate() {
            root.draw(&Text::new(
                line.clone(),
                (
                    l.x as i32,
                    (l.y + 1.0 + (layout.font_px + 2.0) * i as f64) as i32,
                ),
                (FONT, layout.font_px).into_font(),
            ))?;
        }
    }
    Ok(())
}

/// A Sankey diagram as an SVG document.
pub fn sankey_svg(
    title: &str,
    links: &[(String, String, f64)],
    width: u32,
    height: u32,
) -> Result<String, PlotError> {
    svg(width, height, |root| sankey(root, title, links))
}
