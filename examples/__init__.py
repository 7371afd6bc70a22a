"""The papers' examples as input files, shipped as package data of ``dqverify.examples``.

``importlib.resources.files("dqverify.examples") / "axyb-ex4.2.txt"`` finds them in a checkout and
in an installed wheel alike; ``dqverify solve --input examples/axyb-ex4.2.txt`` reads them directly.
"""
