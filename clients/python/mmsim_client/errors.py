"""The one exception type of mmsim_client."""
from __future__ import annotations

from typing import Any, Mapping, Optional

__all__ = ["MmsimError"]


class MmsimError(Exception):
    """A request the server refused, or a headless run that failed.

    Attributes:
        code: the server's stable error code (``"out_of_range"``, ``"not_found"``, ...,
            protocol/README.md); ``"timeout"`` or ``"closed"`` when no reply came; for a
            headless run ``"bad_input"`` (exit 2), ``"assertion_failed"`` (exit 1) or
            ``"solver_failed"`` (exit 3).
        field: the input field that was wrong (``"kp[0]"``), or ``""``.
        message: the server's (or the binary's) message.
        reply: the server's whole error message, when there was one.
    """

    def __init__(self, code: str, field: Optional[str], message: str,
                 reply: Optional[Mapping[str, Any]] = None) -> None:
        super().__init__(f"{code}: {message}")
        self.code: str = code
        self.field: str = field or ""
        self.message: str = message
        self.reply: Optional[Mapping[str, Any]] = reply
