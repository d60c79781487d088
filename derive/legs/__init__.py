"""Leg classes: each module turns a leg model into closed forms (FunctionSpecs)."""
