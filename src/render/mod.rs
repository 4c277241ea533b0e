//! Top-down pictures (being written).
