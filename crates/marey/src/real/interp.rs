//! (to be written: interp)
