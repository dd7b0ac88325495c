"""Every workaround sc2hrl needs to use pysc2 4.0.0 on current Python, in one place.

pysc2's last release (4.0.0, 2022) is stale on three points; nothing else in sc2hrl patches it:

1. ``pysc2/lib/colors.py`` calls ``random.shuffle(x, f)``; the second argument was removed in
   Python 3.11 (fixed on pysc2 master after the release, pysc2 issue #356). We restore the
   pre-3.11 two-argument form with the exact algorithm CPython 3.10 used, so palettes are
   the same as with the real pysc2 on 3.10. The one-argument form is untouched.
2. ``s2clientprotocol`` ships protobuf code generated for protobuf 3, which the C++/upb
   backends of protobuf >= 4 refuse (pysc2 issue #355). The pure-Python backend accepts it, so
   ``PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION=python`` must be set before the first protobuf
   import in the process. ``sc2hrl/__init__.py`` imports this module first for that reason.
   (Pinning protobuf 3.20 is not an option: TensorBoard needs protobuf >= 6.)
3. pysc2's run configs read absl flags; outside ``absl.app`` they raise
   ``UnparsedFlagAccessError``. :func:`ensure_absl_flags` marks the flags parsed.
"""

from __future__ import annotations

import os
import random
import sys

from absl import flags

os.environ.setdefault("PROTOCOL_BUFFERS_PYTHON_IMPLEMENTATION", "python")
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")  # pysc2 imports pygame, which prints a banner

_ORIG_SHUFFLE = random.Random.shuffle


def _shuffle(self, x, random=None):  # noqa: A002 - signature of Python <= 3.10
    """``Random.shuffle`` accepting the legacy ``random`` argument removed in Python 3.11."""
    if random is None:
        return _ORIG_SHUFFLE(self, x)
    for i in reversed(range(1, len(x))):
        j = int(random() * (i + 1))
        x[i], x[j] = x[j], x[i]
    return None


def _install_shuffle_shim() -> None:
    if sys.version_info >= (3, 11) and random.Random.shuffle is not _shuffle:
        random.Random.shuffle = _shuffle
        random.shuffle = random._inst.shuffle  # module-level alias bound to the global instance


_install_shuffle_shim()


def ensure_absl_flags() -> None:
    """Mark absl flags as parsed so pysc2's run configs can be used outside ``absl.app``."""
    if not flags.FLAGS.is_parsed():
        flags.FLAGS([sys.argv[0] if sys.argv else "sc2hrl"], known_only=True)


def protobuf_backend() -> str:
    """The protobuf backend in use ('python' when the workaround is active)."""
    # here, not at the top: the backend variable above must be set before protobuf's first import
    from google.protobuf.internal import api_implementation

    return api_implementation.Type()
