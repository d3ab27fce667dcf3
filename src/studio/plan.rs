//! The driver plan in the page (docs/model.md#the-driver-plan): the design's plan as the
//! sheet `mileage plan --out` writes, its style linked from the page's `plan.css`, for the
//! page to show and print.

use super::Studio;
use crate::error::Error;

impl Studio {
    /// The driver plan of the design on its track as a page (one A4 landscape sheet per
    /// lap plan when printed, cards on a phone) styled by the page's `plan.css`, or why
    /// there is none (a strategy that does not fit the track, a lap that does not finish),
    /// in words. With `ahead_behind`, the sheet of re-plans from three checkpoints for a car
    /// ahead or behind (about a second of computing); with a log loaded, what the driver
    /// did against the plan (or why the log cannot say).
    pub fn driver_plan_html(&self, ahead_behind: bool) -> Result<String, Error> {
        let (d, t) = (&self.doc.design, &self.derived.track);
        let mut p = crate::plan::plan(d, t)?;
        if ahead_behind {
            p = crate::plan::with_checkpoints(
                p,
                d,
                t,
                &crate::plan::recover::default_positions(t.length_m),
                &crate::plan::recover::DEFAULT_OFFSETS_S,
            )?;
        }
        match self.matched_log() {
            Some(Ok(m)) => match crate::plan::debrief(d, t, m) {
                Ok(db) => p.debrief = Some(db),
                Err(e) => {
                    p.debrief_error = Some(format!(
                        "The loaded log cannot be read against the plan: {e}"
                    ))
                }
            },
            Some(Err(e)) => {
                p.debrief_error = Some(format!("The loaded log does not fit this track: {e}"))
            }
            None => {}
        }
        Ok(crate::plan::plan_html_linked(&p, "plan.css"))
    }
}
