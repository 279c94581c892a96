"""The one exception the LTL parsers raise."""

from __future__ import annotations


class LTLSyntaxError(ValueError):
    """A formula text that does not parse.

    ``position`` is the 0-based character offset in ``text`` where the problem
    was found (``len(text)`` for an unexpected end), so tools can point at it.
    """

    def __init__(self, message: str, text: str, position: int, *, syntax: str = "ltl"):
        self.message = message
        self.text = text
        self.position = max(0, min(position, len(text)))
        self.syntax = syntax
        super().__init__(f"{syntax} syntax error at position {self.position}: {message}")

    def pointer(self) -> str:
        """The offending text with a caret under the error position."""
        line = self.text.replace("\n", " ")
        return f"{line}\n{' ' * self.position}^"
