//! (to be written: spline)
