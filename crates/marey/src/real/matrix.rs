//! (to be written: matrix)
