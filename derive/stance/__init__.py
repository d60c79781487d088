"""Stance kinematics for any robot: the body pose from the legs in contact."""
