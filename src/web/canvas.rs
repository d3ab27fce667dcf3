//! The page's canvases, reached through web-sys: a canvas by id, its backing store sized
//! to the CSS size × `devicePixelRatio` with the drawing scaled to match (so charts are
//! crisp on a 2× screen while every coordinate, in Rust and in the page, stays in CSS
//! pixels), and a plotters drawing area on it in CSS pixels.

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, IntoDrawingArea};
use plotters_canvas::CanvasBackend;
use wasm_bindgen::{JsCast, JsError};
use web_sys::{CanvasRenderingContext2d, HtmlCanvasElement};

/// Attributes keeping a canvas's authored size (its `width`/`height` in the page), read
/// once: it gives the aspect ratio and the size used while the canvas is not laid out.
const AUTHORED_W: &str = "data-css-width";
const AUTHORED_H: &str = "data-css-height";

/// A canvas made ready for drawing in CSS pixels.
pub(crate) struct Fitted {
    /// The canvas.
    pub canvas: HtmlCanvasElement,
    /// Its size in CSS pixels (what drawing and pointer mapping use).
    pub css: (u32, u32),
    /// Backing pixels per CSS pixel.
    pub dpr: f64,
    /// Whether the backing store was resized (which clears it) by this call.
    pub resized: bool,
}

fn js(e: wasm_bindgen::JsValue) -> JsError {
    JsError::new(&format!("{e:?}"))
}

/// The canvas with id `id` in the page.
pub(crate) fn canvas_by_id(id: &str) -> Result<HtmlCanvasElement, JsError> {
    web_sys::window()
        .and_then(|w| w.document())
        .and_then(|d| d.get_element_by_id(id))
        .and_then(|e| e.dyn_into::<HtmlCanvasElement>().ok())
        .ok_or_else(|| JsError::new(&format!("no canvas with id `{id}`")))
}

/// The display's `devicePixelRatio` (1 when unknown; at most 4, so a huge zoom cannot
/// ask for an enormous backing store).
pub(crate) fn device_pixel_ratio() -> f64 {
    let r = web_sys::window().map_or(1.0, |w| w.device_pixel_ratio());
    if r.is_finite() && r > 0.0 {
        r.min(4.0)
    } else {
        1.0
    }
}

fn authored(canvas: &HtmlCanvasElement) -> (f64, f64) {
    let read = |a: &str| {
        canvas
            .get_attribute(a)
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|v| v.is_finite() && *v >= 1.0)
    };
    if let (Some(w), Some(h)) = (read(AUTHORED_W), read(AUTHORED_H)) {
        return (w, h);
    }
    let (w, h) = (canvas.width().max(1) as f64, canvas.height().max(1) as f64);
    // Failing to record it only means reading the attributes again next time.
    let _ = canvas.set_attribute(AUTHORED_W, &w.to_string());
    let _ = canvas.set_attribute(AUTHORED_H, &h.to_string());
    (w, h)
}

/// The CSS size (width, height) and the backing size (width, height) the canvas should
/// have: its CSS width (the authored width while it is not laid out) at the authored
/// aspect ratio, and that × `devicePixelRatio`.
fn target(canvas: &HtmlCanvasElement, dpr: f64) -> ((f64, f64), (u32, u32)) {
    let (aw, ah) = authored(canvas);
    let client = canvas.client_width();
    let css_w = if client > 0 { client as f64 } else { aw };
    let css_h = (css_w * ah / aw).round().max(1.0);
    (
        (css_w, css_h),
        (
            (css_w * dpr).round().max(1.0) as u32,
            (css_h * dpr).round().max(1.0) as u32,
        ),
    )
}

/// Whether the canvas `id` must be fitted again (its CSS size or the display's
/// `devicePixelRatio` changed since it was last fitted).
pub(crate) fn needs_fit(id: &str) -> Result<bool, JsError> {
    let canvas = canvas_by_id(id)?;
    let (_, (bw, bh)) = target(&canvas, device_pixel_ratio());
    Ok(canvas.width() != bw || canvas.height() != bh)
}

/// Size the canvas `id` (see [`target`]), scale its context from CSS to backing pixels
/// and clear it. Only a change of size reallocates the backing store.
pub(crate) fn fit(id: &str) -> Result<Fitted, JsError> {
    let canvas = canvas_by_id(id)?;
    let dpr = device_pixel_ratio();
    let ((css_w, css_h), (bw, bh)) = target(&canvas, dpr);
    let resized = canvas.width() != bw || canvas.height() != bh;
    if resized {
        canvas.set_width(bw);
        canvas.set_height(bh);
    }
    let context = canvas
        .get_context("2d")
        .map_err(js)?
        .and_then(|c| c.dyn_into::<CanvasRenderingContext2d>().ok())
        .ok_or_else(|| JsError::new(&format!("canvas `{id}` has no 2D context")))?;
    context
        .set_transform(bw as f64 / css_w, 0.0, 0.0, bh as f64 / css_h, 0.0, 0.0)
        .map_err(js)?;
    context.clear_rect(0.0, 0.0, css_w, css_h);
    Ok(Fitted {
        canvas,
        css: (css_w as u32, css_h as u32),
        dpr,
        resized,
    })
}

/// A plotters drawing area on the page's canvas `id`, fitted (see [`fit`]), in CSS
/// pixels: the canvas backend's root spans the backing store, and the area is its
/// top-left CSS-sized part, which the scaled context stretches over the whole store. The
/// flag says whether the canvas was resized (and so cleared) by this call.
pub(crate) fn area(id: &str) -> Result<(DrawingArea<CanvasBackend, Shift>, bool), JsError> {
    let f = fit(id)?;
    let backend = CanvasBackend::with_canvas_object(f.canvas)
        .ok_or_else(|| JsError::new(&format!("canvas `{id}` has no 2D context")))?;
    Ok((backend.into_drawing_area().shrink((0, 0), f.css), f.resized))
}
