//! (to be written: fastmath)
