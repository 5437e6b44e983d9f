"""The one exception type for bad input, so the CLI can report it in a single line."""


class InputError(ValueError):
    """Bad user input: the message names the offending item."""
