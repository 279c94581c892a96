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

    def pointer(self, width: int = 100) -> str:
        """The offending text with a caret under the error position.

        Texts longer than ``width`` are cut to a window around the position (``…`` marks a
        cut), so a 3 kB formula gives a readable two-line message, not a wall of text.
        """
        line = self.text.replace("\n", " ")
        pos = self.position
        if len(line) > width:
            start = max(0, min(pos - width // 2, len(line) - width))
            head = "…" if start > 0 else ""
            tail = "…" if start + width < len(line) else ""
            line, pos = head + line[start:start + width] + tail, pos - start + len(head)
        return f"{line}\n{' ' * pos}^"
