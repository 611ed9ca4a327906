"""Typed errors of the bag core; every message names the file (or bag) and the reason."""

from __future__ import annotations


class BagError(Exception):
    """Base class: a bag that cannot be replayed as asked."""


class BagFormatError(BagError):
    """Unreadable, corrupt, truncated or unsupported bag layout."""


class UnsupportedSerializationError(BagFormatError):
    """A topic is serialized in a format other than CDR (ROS 2) or ROS 1."""


class InconsistentBagError(BagError):
    """``metadata.yaml`` disagrees with the storage files (raised only when asked to be strict)."""


class MissingTopicError(BagError):
    """Topics that were asked for by name are not in the bag."""
