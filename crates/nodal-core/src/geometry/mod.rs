//! Implicit geometry: domains given by a signed distance `φ` (`φ < 0` inside).
