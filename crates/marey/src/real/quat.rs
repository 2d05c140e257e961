//! (to be written: quat)
