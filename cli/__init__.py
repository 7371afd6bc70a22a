"""The face of dqverify: the ``dqverify`` command line.

Nothing else in the package imports this room (a test enforces it); it imports the registry,
the algebra and the views, and writes every file they produce.  ``dqverify.cli.main:main`` is
the console script; ``python -m dqverify`` runs the same.
"""
