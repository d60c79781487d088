"""Leg classes: one derivation module per structure of a three-revolute leg (poe.py for what
every leg shares, rprr.py, general_3r.py), and module.py for the runtime-kernel C module."""
