//! (to be written: squad)
