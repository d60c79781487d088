"""Reusable symbolic building blocks: DH transforms, elementary rotations, frames."""
