"""The shared key of a signed UDP input: a datagram is the message, a newline and the
HMAC-SHA256 of the message under the key, in 64 lowercase hex digits (docs/live.md)."""

from __future__ import annotations

import hashlib
import hmac
from pathlib import Path

from afford.errors import DataError
from afford.live.hand_message import MessageError
from afford.untrusted import read_bounded

TAG_BYTES = 65  # b"\n" + 64 hex digits
MIN_KEY = 16  # bytes: a shorter key can be guessed
MAX_KEY_FILE = 4096
NEW_KEY = "python3 -c 'import secrets; print(secrets.token_hex(32))' > afford.key"


def read_key(path: str | Path) -> bytes:
    """The key in `path`: its bytes without surrounding white space; DataError if too short."""
    key = read_bounded(path, MAX_KEY_FILE).strip()
    if len(key) < MIN_KEY:
        raise DataError(f"a key of {len(key)} bytes; a key has at least {MIN_KEY} (make one with: {NEW_KEY})",
                        file=str(path))
    return key


def _tag(message: bytes, key: bytes) -> bytes:
    return hmac.new(key, message, hashlib.sha256).hexdigest().encode("ascii")


def sign(message: bytes, key: bytes) -> bytes:
    """The datagram that carries `message` signed with `key`."""
    return message + b"\n" + _tag(message, key)


def looks_signed(data: bytes) -> bool:
    """Whether a datagram ends in a signature's newline and 64 characters."""
    return len(data) > TAG_BYTES and data[-TAG_BYTES] == 0x0A


def signed_message(data: bytes, key: bytes) -> bytes:
    """The message of a datagram signed with `key`; MessageError if unsigned or badly signed."""
    if not looks_signed(data):
        raise MessageError("not signed, and this input has a key: send the message, a newline and its "
                           "HMAC-SHA256 in hex (`afford send --key FILE` does)")
    message = data[:-TAG_BYTES]
    if not hmac.compare_digest(data[-TAG_BYTES + 1:], _tag(message, key)):
        raise MessageError("bad signature: not signed with this input's key")
    return message
