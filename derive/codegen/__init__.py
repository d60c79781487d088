"""Robot-agnostic code generation: specs, the C99 printer, CSE and the jinja2 environment."""
