"""Builds the cffi extension spam._spam_cffi against an existing libspam build.

    SPAM_LIBRARY_DIR=/path/to/build SPAM_INCLUDE_DIR=/path/to/libspam/include \
        pip install --no-build-isolation ./bindings/python

The scene files of the source tree (share/scenes/*.opts) go into the package as spam/share/scenes, so that
spam.Simulation(scene=NAME) works from an installation too. Metadata lives in pyproject.toml; see README.md.
"""
import os
import shutil

from setuptools import setup
from setuptools.command.build_py import build_py

SCENES = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "share", "scenes")


class BuildPyWithScenes(build_py):
    def run(self):
        super().run()
        if os.path.isdir(SCENES):
            dest = os.path.join(self.build_lib, "spam", "share", "scenes")
            os.makedirs(dest, exist_ok=True)
            for name in sorted(os.listdir(SCENES)):
                if name.endswith(".opts"):
                    shutil.copy2(os.path.join(SCENES, name), dest)


setup(cffi_modules=["spam/_build.py:ffibuilder"], cmdclass={"build_py": BuildPyWithScenes})
