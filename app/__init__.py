"""rtdenoise.app: the front-end. The ``rtdenoise`` command line, the method registry behind ``denoise`` and
``bench``, the bench and its HTML report, the demo and ``info``.

It sits on top of everything: it reaches the core and every stage, and nothing below it imports it
(tests/test_cli.py::test_layering).
"""
