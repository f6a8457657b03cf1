# The package's Python module (diff_drive_nav.mission: goals and their checks, used by the demo
# and the end-to-end tests). Installed by catkin_python_setup(); do not run it by hand.
from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["diff_drive_nav"], package_dir={"": "src"}))
