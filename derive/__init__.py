"""parloco_gen's derivation side (SymPy + jinja2). Never imported by the runtime package."""
