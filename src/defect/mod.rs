//! Discrete defects: wheel flats and rail joints (paper §3.1, §4), and the geometric filter of a
//! rigid wheel rolling over any profile.
//!
//! Profiles here are *indentations* `r_p(x)` (m, positive where material is missing from the
//! running surface — a dip in the rail or a flat on the wheel), as the excitation convention of
//! the crate. A raised running surface (the far side of a step-up joint) is a negative
//! indentation. The wheel cannot follow features sharper than its own curvature: the input it
//! actually receives is the trajectory of its centre, [`geometric_filter`]. A [`Passage`]
//! describes how a defect is traversed (speed, arrival, duration, sample spacing).

mod filter;
mod flat;
mod joint;
mod passage;

pub use filter::{geometric_filter, Profile, ProfileSpec};
pub use flat::{MeasuredFlat, MeasuredFlatSpec, WheelFlat, WheelFlatBuilder};
pub use joint::{RailJoint, RailJointBuilder};
pub use passage::{Passage, PassageBuilder};
