//! Inverse kinematics (in progress).
