//! The driver plan as a page to print and mount (`mileage plan --out plan.html`): one A4
//! landscape sheet per lap plan, large type, an action per row with its place, landmark and
//! the speed and time to expect there; on a narrow screen (a phone on the dashboard) the
//! same rows as cards. Self-contained: no script, no external file.

use super::{DriverPlan, Outline};

/// Escape text for HTML.
fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The style: A4 landscape pages, a lap plan per page, cards below 600 px. The studio
/// serves the same text as `www/plan.css` (a test holds the two equal), which its plan links
/// to: the page's content-security policy refuses inline styles.
pub const PLAN_STYLE: &str = "\
@page { size: A4 landscape; margin: 12mm; }
body { font-family: system-ui, sans-serif; margin: 0; color: #000; }
section.lap { page-break-after: always; break-after: page; padding: 4mm; }
section.lap:last-of-type { page-break-after: auto; break-after: auto; }
section.checkpoints, section.debrief { padding: 4mm; }
h1 { font-size: 16pt; margin: 0 0 2mm; }
h2 { font-size: 14pt; margin: 0 0 3mm; }
table { border-collapse: collapse; width: 100%; font-size: 15pt; }
th, td { border-bottom: 1px solid #888; padding: 1.5mm 3mm; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.what { font-weight: 700; }
p.note { font-size: 10pt; color: #333; }
div.sheet { display: flex; gap: 4mm; align-items: flex-start; }
div.sheet table { flex: 1 1 auto; }
svg.map { flex: 0 0 62mm; width: 62mm; height: auto; }
table.checks { font-size: 12pt; }
table.checks td { vertical-align: top; }
@media (max-width: 600px) {
  table, thead, tbody, tr, td { display: block; width: auto; }
  thead { display: none; }
  tr { border: 2px solid #000; border-radius: 6px; margin: 0 0 8px; padding: 6px; }
  td { border: 0; padding: 2px 4px; font-size: 18px; }
  td.num { text-align: left; }
  div.sheet { display: block; }
  svg.map { width: 100%; }
}
";

/// The plan as one self-contained HTML page (its style inline).
pub fn plan_html(p: &DriverPlan) -> String {
    page(p, &format!("<style>\n{PLAN_STYLE}</style>"))
}

/// The plan as an HTML page whose style is the stylesheet at `href` (holding
/// [`PLAN_STYLE`]): the studio's, under a policy that refuses inline styles.
pub fn plan_html_linked(p: &DriverPlan, href: &str) -> String {
    page(
        p,
        &format!("<link rel=\"stylesheet\" href=\"{}\">", esc(href)),
    )
}

/// The lap's map as SVG: the track's outline, the lap line, each action's number at its
/// place (presentation attributes only: the page's policy refuses style attributes), and
/// north when the track knows it.
pub fn map_svg(o: &Outline, actions_m: &[f64]) -> String {
    if o.points.len() < 2 {
        return String::new();
    }
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for [e, n] in &o.points {
        x0 = x0.min(*e);
        x1 = x1.max(*e);
        y0 = y0.min(*n);
        y1 = y1.max(*n);
    }
    let (w, h) = (200.0, 200.0);
    let pad = 16.0;
    let scale = ((w - 2.0 * pad) / (x1 - x0).max(1.0)).min((h - 2.0 * pad) / (y1 - y0).max(1.0));
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    let xy = |[e, n]: [f64; 2]| (w / 2.0 + (e - cx) * scale, h / 2.0 - (n - cy) * scale);
    let mut s = format!(
        "<svg class=\"map\" viewBox=\"0 0 {w} {h}\" role=\"img\" aria-label=\"The lap with the actions numbered\" xmlns=\"http://www.w3.org/2000/svg\">\n<polyline fill=\"none\" stroke=\"#000\" stroke-width=\"2.5\" stroke-linejoin=\"round\" points=\""
    );
    for (k, p) in o.points.iter().enumerate() {
        let (x, y) = xy(*p);
        if k > 0 {
            s.push(' ');
        }
        s.push_str(&format!("{x:.1},{y:.1}"));
    }
    s.push_str("\"/>\n");
    // The lap line: a bar across the track at its start.
    let (a, b) = (xy(o.at(0.0)), xy(o.at(o.step_m)));
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len = (dx * dx + dy * dy).sqrt().max(1e-9);
    let (nx, ny) = (-dy / len * 7.0, dx / len * 7.0);
    s.push_str(&format!(
        "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#000\" stroke-width=\"3\"/>\n",
        a.0 - nx,
        a.1 - ny,
        a.0 + nx,
        a.1 + ny
    ));
    let mut placed: Vec<(f64, f64)> = Vec::new();
    for (k, p) in actions_m.iter().enumerate() {
        // A number that would cover an earlier one moves off the track, square to it.
        let (mut x, mut y) = xy(o.at(*p));
        let (u, v) = (xy(o.at(*p - o.step_m)), xy(o.at(*p + o.step_m)));
        let (dx, dy) = (v.0 - u.0, v.1 - u.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-9);
        let (nx, ny) = (-dy / len * 15.0, dx / len * 15.0);
        for _ in 0..3 {
            if placed.iter().all(|q| (q.0 - x).hypot(q.1 - y) >= 14.0) {
                break;
            }
            x += nx;
            y += ny;
        }
        placed.push((x, y));
        s.push_str(&format!(
            "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"7\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"1.5\"/><text x=\"{x:.1}\" y=\"{:.1}\" font-size=\"9\" font-weight=\"700\" text-anchor=\"middle\">{}</text>\n",
            y + 3.2,
            k + 1
        ));
    }
    if o.oriented {
        s.push_str("<text x=\"190\" y=\"14\" font-size=\"11\" text-anchor=\"middle\">N</text><line x1=\"190\" y1=\"30\" x2=\"190\" y2=\"17\" stroke=\"#000\" stroke-width=\"1.5\"/>\n");
    }
    s.push_str("</svg>\n");
    s
}

fn page(p: &DriverPlan, style: &str) -> String {
    let mut s = String::from("<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n");
    s.push_str(&format!(
        "<title>Driver plan: {} on {}</title>\n{style}</head><body>\n",
        esc(&p.design),
        esc(&p.track)
    ));
    for l in &p.laps {
        s.push_str("<section class=\"lap\">\n");
        s.push_str(&format!(
            "<h1>{} on {}</h1>\n<h2>{}: {:.1} s, from {:.1} km/h at the lap line</h2>\n",
            esc(&p.design),
            esc(&p.track),
            esc(&l.lap),
            l.lap_time_s,
            l.start_kmh
        ));
        s.push_str("<div class=\"sheet\">\n<table><thead><tr><th>#</th><th>at</th><th>do</th><th>where</th><th>expect</th><th>by</th></tr></thead><tbody>\n");
        for (k, a) in l.actions.iter().enumerate() {
            let what = match (a.kind, a.current_a, a.current_end_a) {
                ("motor on", Some(i), Some(j)) => format!("motor on {i:.1} A → {j:.1} A"),
                ("motor on", Some(i), None) => format!("motor on {i:.1} A"),
                ("brake", ..) => "brake for the stop".to_string(),
                _ => "coast".to_string(),
            };
            s.push_str(&format!(
                "<tr><td class=\"num\">{}</td><td class=\"num\">{:.0} m</td><td class=\"what\">{}</td><td>{}</td><td class=\"num\">{:.1} km/h</td><td class=\"num\">{:.1} s</td></tr>\n",
                k + 1,
                a.position_m,
                esc(&what),
                esc(&a.landmark),
                a.expected_speed_kmh,
                a.expected_time_s
            ));
        }
        s.push_str("</tbody></table>\n");
        let at: Vec<f64> = l.actions.iter().map(|a| a.position_m).collect();
        s.push_str(&map_svg(&p.outline, &at));
        s.push_str("</div>\n");
        if !l.feasible {
            s.push_str("<p class=\"note\">This lap is not valid as simulated: check it in the studio before driving it.</p>\n");
        }
        s.push_str("<p class=\"note\">Made by Mileage Studio from the design's strategy; speeds and times are the simulated lap's at each place.</p>\n</section>\n");
    }
    if !p.checkpoints.is_empty() {
        s.push_str(&format!(
            "<section class=\"checkpoints\">\n<h1>Ahead or behind: {} on {}</h1>\n<h2>At a checkpoint off the plan's time, the rest of the lap re-planned to finish when the plan does</h2>\n",
            esc(&p.design),
            esc(&p.track)
        ));
        s.push_str("<table class=\"checks\"><thead><tr><th>checkpoint</th><th>plan</th><th>off by</th><th>do</th><th>energy</th></tr></thead><tbody>\n");
        for c in &p.checkpoints {
            for (k, r) in c.cases.iter().enumerate() {
                let head = if k == 0 {
                    format!(
                        "<td>{:.0} m, {}</td><td class=\"num\">{:.1} s, {:.1} km/h</td>",
                        c.position_m,
                        esc(&c.landmark),
                        c.expected_time_s,
                        c.expected_speed_kmh
                    )
                } else {
                    "<td></td><td></td>".to_string()
                };
                let energy = if r.possible {
                    format!("{:+.1} %", r.energy_change_pct)
                } else {
                    "—".to_string()
                };
                s.push_str(&format!(
                    "<tr>{head}<td class=\"num\">{}</td><td class=\"what\">{}</td><td class=\"num\">{energy}</td></tr>\n",
                    esc(&super::offset_words(r.behind_s)),
                    esc(&r.change)
                ));
            }
        }
        s.push_str("</tbody></table>\n<p class=\"note\">Energy against the plan's lap. The re-plans keep what is driven before the checkpoint and search the rest again.</p>\n</section>\n");
    }
    if let Some(e) = &p.debrief_error {
        s.push_str(&format!(
            "<section class=\"debrief\">\n<h1>What the driver did</h1>\n<p>{}</p>\n</section>\n",
            esc(e)
        ));
    }
    if let Some(d) = &p.debrief {
        s.push_str(&format!(
            "<section class=\"debrief\">\n<h1>What the driver did: {}</h1>\n",
            esc(&d.log)
        ));
        for l in &d.laps {
            s.push_str(&format!("<h2>{}</h2>\n", esc(&l.words)));
            s.push_str("<table class=\"checks\"><thead><tr><th>plan</th><th>where</th><th>logged</th></tr></thead><tbody>\n");
            for w in &l.switches {
                let got = match (w.logged_m, w.late_m) {
                    (Some(x), Some(dm)) => format!("{x:.0} m ({dm:+.0} m)"),
                    _ => "not found".to_string(),
                };
                s.push_str(&format!(
                    "<tr><td class=\"what\">{} at {:.0} m</td><td>{}</td><td class=\"num\">{got}</td></tr>\n",
                    esc(w.kind),
                    w.plan_m,
                    esc(&w.landmark)
                ));
            }
            for h in &l.held {
                let got = h
                    .logged_current_a
                    .map_or("none".to_string(), |c| format!("{c:.1} A"));
                s.push_str(&format!(
                    "<tr><td class=\"what\">{:.1} A</td><td>{:.0}–{:.0} m</td><td class=\"num\">{got}</td></tr>\n",
                    h.plan_current_a, h.start_m, h.end_m
                ));
            }
            for g in &l.gaps {
                let got = match (g.behind_s, g.logged_speed_kmh) {
                    (Some(b), Some(v)) => format!("{b:+.1} s, {v:.1} km/h"),
                    _ => "not covered".to_string(),
                };
                s.push_str(&format!(
                    "<tr><td class=\"what\">{:.1} s, {:.1} km/h</td><td>{:.0} m, {}</td><td class=\"num\">{got}</td></tr>\n",
                    g.plan_time_s,
                    g.plan_speed_kmh,
                    g.position_m,
                    esc(&g.landmark)
                ));
            }
            s.push_str("</tbody></table>\n");
        }
        s.push_str("</section>\n");
    }
    s.push_str("</body></html>\n");
    s
}
