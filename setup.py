from setuptools import setup

setup(cffi_modules=["src/parloco_gen/_build_ffi.py:ffibuilder"])
