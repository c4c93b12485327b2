"""The cffi extension kiwidrive._kiwi, built against the libkiwidrive that
pkg-config finds (kiwidrive/_build.py); everything else is in
pyproject.toml."""
from setuptools import setup

setup(cffi_modules=["kiwidrive/_build.py:ffibuilder"])
