//! `marey`: the command line.
fn main() {}
