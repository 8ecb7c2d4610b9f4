//! The checks on a mold's settings before anything is built: positive sizes, key and core
//! clearances that take up the printer's tolerance, keys and bolts that fit the mold wall.

use super::{at, keys, mold_error};
use crate::diagnostic::{Error, Span};
use crate::model::MoldSettings;

pub(super) fn check_settings(name: &str, span: Span, s: &MoldSettings) -> Result<(), Error> {
    let positive = [
        ("wall", s.wall, s.spans.wall),
        ("key", s.key, s.spans.key),
        ("sprue", s.sprue, s.spans.sprue),
        ("vent", s.vent, s.spans.vent),
        ("core_print", s.core_print, s.spans.core_print),
        ("core_clearance", s.core_clearance, s.spans.core_clearance),
        ("bolt", s.bolt, s.spans.bolt),
    ];
    for (setting, v, sp) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(mold_error(
                at(sp, s, span),
                format!("the mold of `{name}` needs a positive `{setting}`, not {} mm", v * 1e3),
                "here",
                format!("set `{setting}` to a positive length"),
            ));
        }
    }
    if !(s.clearance.is_finite() && s.clearance > 0.0) {
        return Err(mold_error(
            at(s.spans.clearance, s, span),
            format!("the mold of `{name}` needs a positive clearance, not {} mm", s.clearance * 1e3),
            "here",
            "a key's socket is its pin grown by the clearance".into(),
        ));
    }
    if s.clearance < 2.0 * s.tolerance * (1.0 - 1e-9) {
        return Err(mold_error(
            at(s.spans.clearance.or(s.spans.tolerance), s, span),
            format!(
                "the {} mm registration clearance of `{name}` does not take up the printer's ±{} mm tolerance",
                s.clearance * 1e3,
                s.tolerance * 1e3
            ),
            "the clearance",
            format!(
                "a pin printed {t} mm oversize in a socket printed {t} mm undersize needs a clearance of at least {} \
                 mm: make `clearance` at least that",
                crate::numbers::fixed(2.0 * s.tolerance * 1e3, 3),
                t = s.tolerance * 1e3
            ),
        ));
    }
    if s.core_clearance < 2.0 * s.tolerance * (1.0 - 1e-9) {
        return Err(mold_error(
            at(s.spans.core_clearance.or(s.spans.tolerance), s, span),
            format!(
                "the {} mm core clearance of `{name}` does not take up the printer's ±{} mm tolerance",
                s.core_clearance * 1e3,
                s.tolerance * 1e3
            ),
            "the core clearance",
            format!(
                "a core's print {t} mm oversize in a seat {t} mm undersize needs a clearance of at least {} mm: make \
                 `core_clearance` at least that",
                crate::numbers::fixed(2.0 * s.tolerance * 1e3, 3),
                t = s.tolerance * 1e3
            ),
        ));
    }
    let tip = keys::pin_tip() * s.key;
    if tip < s.printed_wall * (1.0 - 1e-9) {
        return Err(mold_error(
            at(s.spans.key.or(s.spans.printed_wall), s, span),
            format!("the {} mm registration keys of `{name}` end in {} mm pins, thinner than the {} mm printed-wall minimum",
                s.key * 1e3, crate::numbers::fixed(tip * 1e3, 3),
                s.printed_wall * 1e3
            ),
            "the key",
            format!("make `key` at least {} mm", crate::numbers::fixed(s.printed_wall / keys::pin_tip() * 1e3, 3)),
        ));
    }
    let needed = s.key + 2.0 * s.clearance + 2.0 * s.printed_wall;
    if needed > s.wall {
        return Err(mold_error(
            at(s.spans.wall.or(s.spans.key), s, span),
            format!("a {} mm mold wall cannot hold the {} mm registration keys of `{name}`", s.wall * 1e3, s.key * 1e3),
            "the mold wall",
            format!(
                "the key, its clearance on both sides and a {} mm printed wall each side need {} mm: make `wall` at \
                 least that, or `key` at most {} mm",
                s.printed_wall * 1e3,
                crate::numbers::fixed(needed * 1e3, 3),
                crate::numbers::fixed((s.wall - 2.0 * s.clearance - 2.0 * s.printed_wall) * 1e3, 3)
            ),
        ));
    }
    let bolt_needs = s.bolt + 2.0 * s.clearance + 2.0 * s.printed_wall;
    if bolt_needs > s.wall * (1.0 + 1e-9) {
        return Err(mold_error(
            at(s.spans.bolt.or(s.spans.wall), s, span),
            format!("a {} mm mold wall cannot hold the {} mm clamping bolts of `{name}`", s.wall * 1e3, s.bolt * 1e3),
            if s.spans.bolt.is_some() { "the bolt" } else { "the mold wall" },
            format!(
                "a bolt's hole ({} mm clearance on each side) and a {} mm printed wall each side need {} mm: make \
                 `wall` at least that, or `bolt` at most {} mm",
                s.clearance * 1e3,
                s.printed_wall * 1e3,
                crate::numbers::fixed(bolt_needs * 1e3, 3),
                crate::numbers::fixed((s.wall - 2.0 * s.clearance - 2.0 * s.printed_wall) * 1e3, 3)
            ),
        ));
    }
    Ok(())
}
