//! (to be written: complex)
