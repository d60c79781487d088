"""Stance kinematics of any robot whose legs are three revolute joints and a point foot: the
body pose from the legs in contact (fk: three legs, every sensing case; fit: three or more legs,
all sensed)."""
