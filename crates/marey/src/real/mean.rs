//! (to be written: mean)
