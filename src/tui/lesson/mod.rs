//! Lessons on screen: the info panel ([`panel`]) that says what the screen
//! shows and what to look for.

pub mod panel;
