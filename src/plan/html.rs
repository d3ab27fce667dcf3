//! The driver plan as a page to print and mount (`mileage plan --out plan.html`): one A4
//! landscape sheet per lap plan, large type, an action per row with its place, landmark and
//! the speed and time to expect there; on a narrow screen (a phone on the dashboard) the
//! same rows as cards. Self-contained: no script, no external file.

use super::DriverPlan;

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
h1 { font-size: 16pt; margin: 0 0 2mm; }
h2 { font-size: 14pt; margin: 0 0 3mm; }
table { border-collapse: collapse; width: 100%; font-size: 15pt; }
th, td { border-bottom: 1px solid #888; padding: 1.5mm 3mm; text-align: left; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.what { font-weight: 700; }
p.note { font-size: 10pt; color: #333; }
table.checks { font-size: 12pt; }
table.checks td { vertical-align: top; }
@media (max-width: 600px) {
  table, thead, tbody, tr, td { display: block; width: auto; }
  thead { display: none; }
  tr { border: 2px solid #000; border-radius: 6px; margin: 0 0 8px; padding: 6px; }
  td { border: 0; padding: 2px 4px; font-size: 18px; }
  td.num { text-align: left; }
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
        s.push_str("<table><thead><tr><th>#</th><th>at</th><th>do</th><th>where</th><th>expect</th><th>by</th></tr></thead><tbody>\n");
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
