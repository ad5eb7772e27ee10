"""Repository tooling of shcsnake: the committed summaries under ``reports/``, their
fingerprints, and the docs' generated blocks (``shcsnake docs``). Not part of the
simulation package: nothing under ``shcsnake`` imports it, except the ``docs`` command.
"""
