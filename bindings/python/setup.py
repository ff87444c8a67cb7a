"""Builds the cffi extension spam._spam_cffi against an existing libspam build.

    SPAM_LIBRARY_DIR=/path/to/build SPAM_INCLUDE_DIR=/path/to/libspam/include \
        pip install --no-build-isolation ./bindings/python

Metadata lives in pyproject.toml; see README.md.
"""
from setuptools import setup

setup(cffi_modules=["spam/_build.py:ffibuilder"])
