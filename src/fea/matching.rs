//! FEA-in-the-loop matching (placeholder).
