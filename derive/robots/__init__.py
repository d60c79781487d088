"""One module per robot family; each exposes ``module()`` returning a CModule."""
