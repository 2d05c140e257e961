//! (to be written: euler)
