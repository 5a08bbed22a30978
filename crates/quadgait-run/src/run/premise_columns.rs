//! The premise diagnostics ([`quadgait_core::analysis::premise`]) as columns appended to every sweep
//! row, so that every table shows whether its swings were in the air. Legs in the order
//! lf, lh, rf, rh; an empty cell is "not measured" (n/a), never 0.
//!
//! | column | meaning |
//! | --- | --- |
//! | `swing_n_<leg>` | mean toe force in swing (φ < π), N |
//! | `swing_touch_<leg>` | fraction of swing samples touching (N > `contact_threshold_n`) |
//! | `mid_swing_clear_mm_<leg>` | mean height of the toe's lowest point at mid-swing, mm |
//! | `contact_duty_<leg>`, `phase_duty_<leg>` | duty factor by toe force and by phase |
//! | `support_4`, `support_3`, `support_2`, `support_le1` | fraction of time on 4, 3, 2, ≤ 1 toes |
//! | `stance_slip_m_s` | mean horizontal speed of a touching stance toe |
//! | `servo_power_w` | mean Σ\|τ·q̇\| of the eight servos |
//! | `cost_of_transport` | servo_power_w / (m·g·v), empty unless the robot moved forward |
//! | `swing_unloaded` | 1 when every leg's swing is unloaded (≤ 0.1 N, touching ≤ 10 %) |

use quadgait_core::analysis::premise::{Duty, Premise};
use quadgait_core::model::Leg;
use quadgait_core::model::input::Malformed;

const PER_LEG: [&str; 5] = [
    "swing_n",
    "swing_touch",
    "mid_swing_clear_mm",
    "contact_duty",
    "phase_duty",
];
const SUPPORTS: [&str; 4] = ["support_4", "support_3", "support_2", "support_le1"];
const WHOLE_RUN: [&str; 4] = [
    "stance_slip_m_s",
    "servo_power_w",
    "cost_of_transport",
    "swing_unloaded",
];

/// The appended columns' names, in order.
pub fn premise_header() -> Vec<String> {
    let mut h = Vec::new();
    for name in PER_LEG {
        h.extend(Leg::ALL.iter().map(|l| format!("{name}_{}", l.name())));
    }
    h.extend(SUPPORTS.iter().chain(&WHOLE_RUN).map(|s| (*s).to_owned()));
    h
}

fn optional(v: Option<f64>, decimals: usize) -> String {
    v.map_or_else(String::new, |v| format!("{v:.decimals$}"))
}

/// A row's premise cells, in [`premise_header`] order.
pub fn premise_cells(p: &Premise) -> Vec<String> {
    let mut r = Vec::new();
    r.extend(p.swing_force_n.iter().map(|v| format!("{v:.4}")));
    r.extend(p.swing_touching.iter().map(|v| format!("{v:.4}")));
    r.extend(p.mid_swing_clearance_mm.iter().map(|v| optional(*v, 2)));
    r.extend(p.duty.contact.iter().map(|v| format!("{v:.4}")));
    r.extend(p.duty.phase.iter().map(|v| format!("{v:.4}")));
    r.extend(p.support_fraction.iter().map(|v| format!("{v:.4}")));
    r.push(optional(p.stance_slip_m_s, 5));
    r.push(optional(p.servo_power_w, 5));
    r.push(optional(p.cost_of_transport, 4));
    r.push(if p.swing_unloaded() { "1" } else { "0" }.into());
    r
}

/// Reads the premise cells back through `cell` (a column's text by name); `Ok(None)` when the
/// table has no premise columns.
pub fn premise_from_cells(
    cell: impl Fn(&str) -> Option<String>,
) -> Result<Option<Premise>, Malformed> {
    if cell("swing_unloaded").is_none() {
        return Ok(None);
    }
    let optional = |name: &str| -> Result<Option<f64>, Malformed> {
        let text = cell(name).ok_or_else(|| Malformed(format!("missing column {name}")))?;
        if text.is_empty() {
            return Ok(None);
        }
        text.parse::<f64>()
            .map(Some)
            .map_err(|_| Malformed(format!("column {name} is not a number")))
    };
    let number = |name: &str| -> Result<f64, Malformed> {
        optional(name)?.ok_or_else(|| Malformed(format!("column {name} is empty")))
    };
    let legs = |prefix: &str| -> Result<[f64; 4], Malformed> {
        let mut v = [0.0; 4];
        for (slot, leg) in v.iter_mut().zip(Leg::ALL) {
            *slot = number(&format!("{prefix}_{}", leg.name()))?;
        }
        Ok(v)
    };
    let mut clearance = [None; 4];
    for (slot, leg) in clearance.iter_mut().zip(Leg::ALL) {
        *slot = optional(&format!("mid_swing_clear_mm_{}", leg.name()))?;
    }
    let mut support_fraction = [0.0; 4];
    for (slot, name) in support_fraction.iter_mut().zip(SUPPORTS) {
        *slot = number(name)?;
    }
    Ok(Some(Premise {
        duty: Duty {
            contact: legs("contact_duty")?,
            phase: legs("phase_duty")?,
        },
        swing_force_n: legs("swing_n")?,
        swing_touching: legs("swing_touch")?,
        support_fraction,
        mid_swing_clearance_mm: clearance,
        // Not a column: `run` reports it; a table read back does not have it.
        mid_swing_hip_height_mm: [None; 4],
        stance_slip_m_s: optional("stance_slip_m_s")?,
        servo_power_w: optional("servo_power_w")?,
        cost_of_transport: optional("cost_of_transport")?,
    }))
}
