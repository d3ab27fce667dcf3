//! The driver plan in the page (docs/model.md#the-driver-plan): the design's plan as the
//! sheet `mileage plan --out` writes, its style linked from the page's `plan.css`, for the
//! page to show and print.

use super::Studio;
use crate::error::Error;

impl Studio {
    /// The driver plan of the design on its track as a page (one A4 landscape sheet per
    /// lap plan when printed, cards on a phone) styled by the page's `plan.css`, or why
    /// there is none (a strategy that does not fit the track, a lap that does not finish),
    /// in words.
    pub fn driver_plan_html(&self) -> Result<String, Error> {
        let p = crate::plan::plan(&self.doc.design, &self.derived.track)?;
        Ok(crate::plan::plan_html_linked(&p, "plan.css"))
    }
}
