//! (to be written: curves)
