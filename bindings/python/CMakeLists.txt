# Python package: configured in the Python issue
