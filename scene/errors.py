"""The error of a scene that cannot be used: the one exception every scene module raises."""

from __future__ import annotations


class SceneError(ValueError):
    """A scene that cannot be used; the message names the file, the field and the reason."""

    def __init__(self, origin: str, field: str, reason: str):
        self.origin, self.field, self.reason = origin, field, reason
        super().__init__(f"{origin}: {field}: {reason}")
