//! Text: cleaning user strings for XML, contact labels, and `<text>` elements.

use super::layout::px;
use super::PictureContact;
use crate::math::Real;
use svg::node::element::Text;

/// The contact's legend label, or a default one.
pub(super) fn contact_label(c: &PictureContact, k: usize) -> String {
    let l = clean_text(&c.label);
    if l.trim().is_empty() {
        format!("c{}", k + 1)
    } else {
        l.trim().to_string()
    }
}

/// Text without characters XML forbids (control characters become spaces).
pub(super) fn clean_text(s: &str) -> String {
    s.chars()
        .map(|c| if c.is_control() { ' ' } else { c })
        .filter(|c| !matches!(c, '\u{FFFE}' | '\u{FFFF}'))
        .collect()
}

/// A rough width of a text line, in pixels.
pub(super) fn text_width(s: &str, font: Real) -> Real {
    0.6 * font * s.chars().count() as Real
}

/// A `<text>` element.
pub(super) fn text(content: &str, x: Real, y: Real, font: Real, anchor: &str) -> Text {
    Text::new(content)
        .set("x", px(x))
        .set("y", px(y))
        .set("font-size", font)
        .set("text-anchor", anchor)
        .set("fill", "#000000")
}
