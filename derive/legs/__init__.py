"""Leg classes: one derivation module per structure of a three-revolute leg."""
