//! (to be written: align)
