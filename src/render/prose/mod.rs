//! The English of the toolkit, composed as [`Markup`](super::markup::Markup)
//! from typed values: derivation steps ([`steps`]), notes ([`notes`]) and
//! feedback on answers ([`feedback`]). Every format renders the same
//! markup, so the words exist once.

pub mod feedback;
pub mod notes;
pub mod steps;
