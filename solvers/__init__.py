"""egtakit's built-in solver plugins, one module per algorithm family.

Each module registers its solvers through the ``egta`` entry-point group, exactly as
a third-party package would (see ``pyproject.toml``).
"""
