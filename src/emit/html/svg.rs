//! Inline SVG for report.html: a figure with its `<title>`, and a drawing panel that maps
//! model coordinates (m) to the page at a fixed scale. Coordinates are written with three
//! decimals, so the same report gives the same bytes.

use std::fmt::Write as _;

/// `v` with at most three decimals, no trailing zeros, never `-0` ([`crate::numbers::drawing`]).
pub use crate::numbers::drawing as num;

/// Text for HTML and SVG: `&`, `<`, `>` and `"` escaped.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// One SVG figure: a `<figure>` holding an `<svg>` with a `<title>` and a `<desc>`, drawn in
/// a `width` × `height` view box that scales down to the page's width.
pub struct Figure {
    id: String,
    title: String,
    desc: String,
    width: f64,
    height: f64,
    attributes: String,
    pub body: String,
}

impl Figure {
    pub fn new(id: &str, title: &str, width: f64, height: f64) -> Figure {
        Figure {
            id: id.to_string(),
            title: title.to_string(),
            desc: String::new(),
            width,
            height,
            attributes: String::new(),
            body: String::new(),
        }
    }

    /// A longer description for screen readers.
    pub fn describe(mut self, desc: &str) -> Figure {
        self.desc = desc.to_string();
        self
    }

    /// An extra attribute of the `<svg>` element, e.g. the drawing's scale.
    pub fn attribute(&mut self, name: &str, value: &str) {
        let _ = write!(self.attributes, " {name}=\"{}\"", esc(value));
    }

    pub fn push(&mut self, s: &str) {
        self.body.push_str(s);
    }

    /// A line of text at (x, y); `anchor` `start`, `middle` or `end`.
    pub fn text(&mut self, x: f64, y: f64, anchor: &str, class: &str, text: &str) {
        let _ = write!(
            self.body,
            "<text x=\"{}\" y=\"{}\" text-anchor=\"{anchor}\" class=\"{class}\">{}</text>",
            num(x),
            num(y),
            esc(text)
        );
    }

    pub fn line(&mut self, a: (f64, f64), b: (f64, f64), class: &str) {
        let _ = write!(
            self.body,
            "<line x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\" class=\"{class}\"/>",
            num(a.0),
            num(a.1),
            num(b.0),
            num(b.1)
        );
    }

    /// A rectangle with extra attributes (`data-*`).
    pub fn rect(&mut self, r: Rect, class: &str, data: &str) {
        let _ = write!(
            self.body,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" class=\"{class}\"{data}/>",
            num(r.x),
            num(r.y),
            num(r.w),
            num(r.h)
        );
    }

    /// A dimension line from `a` to `b` with arrow heads and its `label` beside it (the
    /// paper's drawing style); `offset` moves the label off the line (px, perpendicular).
    pub fn dimension(&mut self, a: (f64, f64), b: (f64, f64), label: &str, offset: f64) {
        self.line(a, b, "dim");
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-9);
        let (ux, uy) = (dx / len, dy / len);
        for (p, s) in [(a, 1.0), (b, -1.0)] {
            let tip = p;
            let back = (p.0 + s * ux * 5.0, p.1 + s * uy * 5.0);
            let _ = write!(
                self.body,
                "<path d=\"M{} {}L{} {}L{} {}Z\" class=\"arrow\"/>",
                num(tip.0),
                num(tip.1),
                num(back.0 - uy * 2.0),
                num(back.1 + ux * 2.0),
                num(back.0 + uy * 2.0),
                num(back.1 - ux * 2.0)
            );
        }
        let mid = ((a.0 + b.0) / 2.0 - uy * offset, (a.1 + b.1) / 2.0 + ux * offset);
        if uy.abs() > ux.abs() {
            // A vertical dimension: the text turned along it.
            let _ = write!(
                self.body,
                "<text x=\"{x}\" y=\"{y}\" text-anchor=\"middle\" class=\"dimtext\" transform=\"rotate(-90 {x} {y})\">{}</text>",
                esc(label),
                x = num(mid.0),
                y = num(mid.1)
            );
        } else {
            self.text(mid.0, mid.1, "middle", "dimtext", label);
        }
    }

    /// The figure's HTML, with its caption.
    pub fn finish(self, caption: &str) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "<figure id=\"{id}\"><svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {w} {h}\" width=\"{w}\" height=\"{h}\" role=\"img\" aria-labelledby=\"{id}-t {id}-d\"{attrs}><title id=\"{id}-t\">{title}</title><desc id=\"{id}-d\">{desc}</desc>{body}</svg><figcaption>{caption}</figcaption></figure>",
            id = esc(&self.id),
            w = num(self.width),
            h = num(self.height),
            attrs = self.attributes,
            title = esc(&self.title),
            desc = esc(&self.desc),
            body = self.body,
            caption = caption,
        );
        out
    }
}

/// A rectangle on the page, px.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    pub x: f64,
    pub y: f64,
    pub w: f64,
    pub h: f64,
}

impl Rect {
    pub fn centre(&self) -> (f64, f64) {
        (self.x + self.w / 2.0, self.y + self.h / 2.0)
    }
}

/// A view of the model drawn to scale: the model axis `across` runs to the right; the model
/// axis `down` runs up the page when `up` (y in the front and side views), else down it (z in
/// the top view, as in third-angle projection). `origin` is the page position of the view's
/// top-left corner, the box `lo`..`hi` fills the view; `scale` is px per m.
#[derive(Debug, Clone, Copy)]
pub struct Panel {
    pub across: usize,
    pub down: usize,
    pub up: bool,
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    pub origin: (f64, f64),
    pub scale: f64,
}

impl Panel {
    /// The panel's size on the page, px.
    pub fn size(&self) -> (f64, f64) {
        (
            (self.hi[self.across] - self.lo[self.across]) * self.scale,
            (self.hi[self.down] - self.lo[self.down]) * self.scale,
        )
    }

    /// A model point on the page.
    pub fn point(&self, p: [f64; 3]) -> (f64, f64) {
        let x = self.origin.0 + (p[self.across] - self.lo[self.across]) * self.scale;
        let y = if self.up {
            self.origin.1 + (self.hi[self.down] - p[self.down]) * self.scale
        } else {
            self.origin.1 + (p[self.down] - self.lo[self.down]) * self.scale
        };
        (x, y)
    }

    /// A model box (lowest and highest corner) on the page.
    pub fn rect(&self, lo: [f64; 3], hi: [f64; 3]) -> Rect {
        let (a, b) = (self.point(lo), self.point(hi));
        Rect { x: a.0.min(b.0), y: a.1.min(b.1), w: (b.0 - a.0).abs(), h: (b.1 - a.1).abs() }
    }
}

/// A box's lowest and highest corner (x, y, z), m.
pub type Corners = ([f64; 3], [f64; 3]);

/// The lowest and highest corner of boxes, or a 1 mm box at the origin when there are none.
pub fn extent(boxes: impl IntoIterator<Item = Corners>) -> Corners {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for (a, b) in boxes {
        for k in 0..3 {
            lo[k] = lo[k].min(a[k]);
            hi[k] = hi[k].max(b[k]);
        }
    }
    if lo.iter().chain(&hi).all(|v| v.is_finite()) {
        (lo, hi)
    } else {
        ([0.0; 3], [1e-3; 3])
    }
}
