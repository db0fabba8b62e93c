"""The recognizers' errors, below everything else in the package (``base`` and
``signal`` raise them; import them from :mod:`.base`, the contract)."""


class RecognizerError(Exception):
    """A recognizer could not run (bad settings, unusable sound...)."""


class Cancelled(RecognizerError):
    """The caller asked the recognizer to stop."""


class TextNeeded(RecognizerError):
    """The recognizer aligns the spoken text and was given none (the editor then
    asks for it)."""
