//! (to be written: axis_angle)
