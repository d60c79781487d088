"""Stance kinematics of any robot whose legs are three revolute joints and a point foot."""
