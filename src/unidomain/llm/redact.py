"""The one redaction of the LLM layer: API keys never reach a message, log, trace or file.

Every key the layer reads is registered here (`register_secret`). `redact` replaces the
registered values, `Bearer ...` tokens, `Authorization:` header values and `sk-...` shaped
keys with `***`. It runs where server text enters the layer (every TransportError), on every
record of the `unidomain.llm` logger (a filter), and on every trace line and summary the
ledger writes.
"""

from __future__ import annotations

import logging
import re
import threading
from collections.abc import Iterable

MASK = "***"
_MIN_SECRET = 4  # shorter values would mask ordinary words
_SHAPES = (
    # Authorization header values, as raw headers or echoed as JSON/dict items.
    re.compile(
        r"(?i)(authorization[\"']?\s*[:=]\s*[\"']?)(?:(?:bearer|basic|token)\s+)?"
        r"[^\s\"',;}\]\\]+"
    ),
    re.compile(r"(?i)(bearer\s+)[A-Za-z0-9._~+/=\-]+"),
    re.compile(r"()\bsk-[A-Za-z0-9_\-]{8,}"),
    # Credentials inside URLs: the userinfo of http://user:password@host/ ...
    re.compile(r"(?i)(\b[a-z][a-z0-9+.\-]*://)[^/\s@'\"<>]+(?=@)"),
    # ... and secret-looking query parameters (?api-key=..., &token=..., &sig=...).
    re.compile(
        r"(?i)([?&;](?:api[-_]?key|key|token|access[-_]?token|auth|authorization|secret|"
        r"client[-_]?secret|password|passwd|pwd|sig|signature|code)=)[^&#\s'\"<>]+"
    ),
)
_SECRET_PARAM = (
    r"api[-_]?key|key|token|access[-_]?token|auth|authorization|secret|client[-_]?secret|"
    r"password|passwd|pwd|sig|signature|code"
)
_secrets: set[str] = set()
_lock = threading.Lock()


def register_secret(value: str | None) -> None:
    """Remember `value` (an API key) so that every later message has it masked."""
    if value and len(value) >= _MIN_SECRET:
        with _lock:
            _secrets.add(value)


def register_url_secrets(url: str | None) -> None:
    """Register the credentials a URL carries (userinfo, secret query values) as secrets."""
    if not url:
        return
    from urllib.parse import parse_qsl, urlsplit

    try:
        parts = urlsplit(url)
    except ValueError:
        return
    register_secret(parts.password)
    if parts.password:
        register_secret(f"{parts.username}:{parts.password}")
    elif parts.username:
        register_secret(parts.username)  # a bare token as userinfo: http://TOKEN@host
    for name, value in parse_qsl(parts.query):
        if re.fullmatch(_SECRET_PARAM, name, flags=re.IGNORECASE):
            register_secret(value)


def redact(text: str, extra: Iterable[str] = ()) -> str:
    """`text` with registered secrets, `extra` values and key-shaped tokens replaced by ***."""
    with _lock:
        secrets = sorted(_secrets, key=len, reverse=True)
    for secret in [*secrets, *extra]:
        if secret and len(secret) >= _MIN_SECRET:
            text = text.replace(secret, MASK)
    for shape in _SHAPES:
        text = shape.sub(lambda m: f"{m.group(1)}{MASK}", text)
    return text


def redact_secrets_only(text: str) -> str:
    """`text` with only the registered key values masked (for model answers, kept verbatim)."""
    with _lock:
        secrets = sorted(_secrets, key=len, reverse=True)
    for secret in secrets:
        text = text.replace(secret, MASK)
    return text


class RedactingFilter(logging.Filter):
    """Masks keys in every record of the logger it is attached to."""

    def filter(self, record: logging.LogRecord) -> bool:
        """Render the message, mask it, keep the record."""
        message = record.getMessage()
        masked = redact(message)
        if masked != message or record.args:
            record.msg, record.args = masked, None
        return True


_FILTER = RedactingFilter()


def install(logger_name: str = "unidomain.llm") -> None:
    """Attach the filter to `logger_name` (idempotent)."""
    logger = logging.getLogger(logger_name)
    if _FILTER not in logger.filters:
        logger.addFilter(_FILTER)


install()
