//! The pairs of grains (and of a grain and a wall) the step evaluates: their slots and
//! the merge that carries their history over a rebuild of the candidate list
//! ([`slot`]), the packed grain the pair loop reads ([`grain`]), the evaluation of each
//! pair, its contact and the law's response ([`evaluate`]) with its rolling resistance
//! ([`rolling`]) by its law ([`laws`]), and the incidence that sums
//! the pairs' forces per grain ([`incidence`]); the velocity the dashpots read
//! ([`dashpot`]).

mod dashpot;
mod evaluate;
mod grain;
mod incidence;
#[cfg(target_arch = "x86_64")]
pub mod lanes;
mod laws;
mod rolling;
mod slot;

pub use dashpot::{split_mobility, Dashpot, DashpotInput, Implicit};
pub use evaluate::{contained, evaluate, evaluate_all, geometry, PairContext, PairForce};
pub use grain::{Grain, GrainArrays};
pub use incidence::Incidence;
pub use laws::{Hertz, Linear, PairLaws};
pub use rolling::{carry, Epsd, NoRolling, Rolling, RollingInput, RollingStep};
pub use slot::{merge, ChordHistory, Chords, ChordsMut, History, NoChord, PairSlot};
