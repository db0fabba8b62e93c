"""Importers and exporters of other tools' formats (none yet).

Part of the core: like ``model``, ``audio``, ``images`` and ``recognizers``
it may use ``model`` and never the UI (``textual``, ``rich``,
``textual_image``); the import-linter contracts in ``pyproject.toml`` hold
it to that.
"""
